//! Line plots on `plotters`: a title, a frame with round ticks and light grid lines, axis
//! labels, the series (gaps at non-finite points), dashed horizontal reference lines labelled at
//! the right of the frame (limits, `ε`), and a legend column at the right.
//!
//! Layout at scale 1 (px): the frame is 460 × 325 at (70, 40) in a 720 × 420 plot; the legend
//! column widens the plot when a series name or reference label is long (about 7 px per
//! character at font size 12), so that no label is clipped.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::ticks::RoundTicks;
use super::{font, PlotError};

/// One line of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; an empty name has no legend entry (e.g. many lines of one kind, one of
    /// them named).
    pub name: String,
    /// Points `(x, y)` in data units, drawn in order.
    pub points: Vec<(f64, f64)>,
    /// Dashed line (for limits and references).
    pub dashed: bool,
}

impl Series {
    /// A solid line.
    pub fn line(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            dashed: false,
        }
    }

    /// A dashed line.
    pub fn dashed(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.to_string(),
            points,
            dashed: true,
        }
    }
}

/// A line plot: title, axis labels, series and horizontal reference lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis (with unit).
    pub x_label: String,
    /// Label of the y axis (with unit).
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Horizontal reference lines `(y, label)`, dashed grey.
    pub references: Vec<(f64, String)>,
}

const COLORS: [RGBColor; 8] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x17, 0xbe, 0xcf),
];
const GRID_COLOR: RGBColor = RGBColor(0xe0, 0xe0, 0xe0);
const REFERENCE_COLOR: RGBColor = RGBColor(0x88, 0x88, 0x88);
const REFERENCE_TEXT_COLOR: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Size of a plot at scale 1 without a widened legend column (px).
const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 420.0;
/// Margins of the frame at scale 1 (px): left (y tick labels and y label), right (reference
/// labels and legend, at least), top (title), bottom (x tick labels and x label).
const LEFT: f64 = 70.0;
const RIGHT: f64 = 190.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;
const FRAME_WIDTH: f64 = WIDTH - LEFT - RIGHT;
/// Space between the axis labels and the edges of the plot at scale 1 (px).
const AXIS_LABEL_MARGIN: f64 = 8.0;
/// Width of one character at font size 12, to size the legend column (px).
const CHARACTER_WIDTH: f64 = 7.0;

/// The runs of consecutive finite points: a non-finite point ends a line.
fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|p| !(p.0.is_finite() && p.1.is_finite()))
        .filter(|run| !run.is_empty())
}

/// The points of `run` that are vertices of its polyline in pixels (`pixel` maps a point to
/// the backend's integer pixel): a point on the same pixel as the one kept before it, or on the
/// straight pixel segment between its neighbours, draws nothing of its own and is left out, so
/// that the SVG is the same picture with fewer numbers (a 1 kHz torque curve is flat or straight
/// over most of its samples). Written here because plotters draws every point it is given.
fn pixel_vertices(
    run: &[(f64, f64)],
    pixel: impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<(f64, f64)> {
    let mut kept: Vec<((f64, f64), (i64, i64))> = Vec::with_capacity(run.len());
    for point in run {
        let (x, y) = pixel(point);
        let at = (i64::from(x), i64::from(y));
        if kept.last().is_some_and(|&(_, last)| last == at) {
            continue;
        }
        // The last kept point lies on the segment from the one before it to this one: drop it.
        if let [.., (_, a), (_, b)] = kept.as_slice() {
            let (u, v) = ((b.0 - a.0, b.1 - a.1), (at.0 - b.0, at.1 - b.1));
            let collinear = u.0 * v.1 - u.1 * v.0 == 0;
            let forward = u.0 * v.0 + u.1 * v.1 > 0;
            if collinear && forward {
                kept.pop();
            }
        }
        kept.push((*point, at));
    }
    kept.into_iter().map(|(point, _)| point).collect()
}

type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

impl LinePlot {
    /// A plot with a title and axis labels and nothing drawn yet.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            ..Self::default()
        }
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a horizontal reference line.
    pub fn with_reference(mut self, y: f64, label: &str) -> Self {
        self.references.push((y, label.to_string()));
        self
    }

    /// The plot as an SVG document. Non-finite points are skipped (they split a line), and so
    /// are non-finite reference lines.
    ///
    /// # Errors
    /// [`PlotError::Draw`] when `plotters` refuses an element.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, self.size(1.0)).into_drawing_area();
            root.fill(&WHITE)
                .and_then(|()| self.draw(&root, 1.0))
                .and_then(|()| root.present())
                .map_err(PlotError::draw(&self.title))?;
        }
        Ok(svg)
    }

    /// Offset of the legend from the right edge of the frame, at scale 1 (px): past the
    /// longest reference label.
    fn legend_offset(&self) -> f64 {
        let reference_label = self.references.iter().map(|r| r.1.chars().count()).max();
        16.0 + CHARACTER_WIDTH * reference_label.unwrap_or(0) as f64
    }

    /// Width and height of the plot at `scale` (px).
    fn size(&self, scale: f64) -> (u32, u32) {
        let longest = self.series.iter().map(|s| s.name.chars().count()).max();
        let legend = self.legend_offset() + 40.0 + CHARACTER_WIDTH * longest.unwrap_or(0) as f64;
        let width = LEFT + FRAME_WIDTH + RIGHT.max(legend);
        (
            (width * scale).ceil() as u32,
            (HEIGHT * scale).ceil() as u32,
        )
    }

    /// The data ranges `(x0, x1)` and `(y0, y1)` of the frame: every finite point and
    /// reference, `y` padded by 5 % of its span; an empty or flat range becomes one unit wide.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let points = || {
            self.series
                .iter()
                .flat_map(|s| finite_runs(&s.points))
                .flatten()
        };
        let references = self
            .references
            .iter()
            .map(|r| r.0)
            .filter(|v| v.is_finite());
        let range = |values: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            match (lo.is_finite(), hi - lo > 0.0) {
                (false, _) => (0.0, 1.0),
                (true, false) => (lo, lo + 1.0),
                (true, true) => (lo, hi),
            }
        };
        let x = range(&mut points().map(|p| p.0));
        let (y0, y1) = range(&mut points().map(|p| p.1).chain(references));
        let pad = 0.05 * (y1 - y0);
        (x, (y0 - pad, y1 + pad))
    }

    /// Draws the plot at `scale` into `area` (its top left corner is the plot's).
    fn draw(&self, area: &Area<'_>, scale: f64) -> DrawResult {
        let px = |v: f64| (v * scale).round() as i32;
        let centred = Pos::new(HPos::Center, VPos::Center);
        area.draw_text(
            &self.title,
            &font(15.0 * scale).pos(centred),
            (px(LEFT + FRAME_WIDTH / 2.0), px(17.0)),
        )?;
        let ((x0, x1), (y0, y1)) = self.ranges();
        let (frame_area, _) = area.split_horizontally(px(LEFT + FRAME_WIDTH));
        let (frame_area, _) = frame_area.split_vertically(px(HEIGHT));
        let mut chart = ChartBuilder::on(&frame_area)
            .margin_top(px(TOP))
            .margin_bottom(px(AXIS_LABEL_MARGIN))
            .margin_left(px(AXIS_LABEL_MARGIN))
            .x_label_area_size(px(BOTTOM - AXIS_LABEL_MARGIN))
            .y_label_area_size(px(LEFT - AXIS_LABEL_MARGIN))
            .build_cartesian_2d(RoundTicks::new(x0, x1), RoundTicks::new(y0, y1))?;
        chart
            .configure_mesh()
            .bold_line_style(GRID_COLOR.stroke_width(1))
            .light_line_style(TRANSPARENT)
            .axis_style(BLACK.stroke_width(1))
            .label_style(font(12.0 * scale))
            .axis_desc_style(font(12.0 * scale))
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .draw()?;
        chart
            .plotting_area()
            .draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;
        for (y, label) in self.references.iter().filter(|r| r.0.is_finite()) {
            let line = [(x0, *y), (x1, *y)];
            let style = REFERENCE_COLOR.stroke_width(1);
            chart.draw_series(DashedLineSeries::new(line, px(6.0), px(4.0), style))?;
            let text_style = font(12.0 * scale)
                .color(&REFERENCE_TEXT_COLOR)
                .pos(Pos::new(HPos::Left, VPos::Center));
            let text = Text::new(label.clone(), (px(6.0), 0), text_style);
            chart
                .plotting_area()
                .draw(&(EmptyElement::at((x1, *y)) + text))?;
        }
        let line_width = ((1.6 * scale).round() as u32).max(1);
        for (i, series) in self.series.iter().enumerate() {
            let style = COLORS[i % COLORS.len()].stroke_width(line_width);
            for run in finite_runs(&series.points) {
                let kept = pixel_vertices(run, |p| chart.backend_coord(p));
                let run = kept.into_iter();
                if series.dashed {
                    chart.draw_series(DashedLineSeries::new(run, px(5.0), px(3.0), style))?;
                } else {
                    chart.draw_series(LineSeries::new(run, style))?;
                }
            }
        }
        self.draw_legend(area, scale)
    }

    /// The legend column: per series a short line in its style and its name.
    fn draw_legend(&self, area: &Area<'_>, scale: f64) -> DrawResult {
        let px = |v: f64| (v * scale).round() as i32;
        let x = px(LEFT + FRAME_WIDTH + self.legend_offset());
        let text_style = font(12.0 * scale).pos(Pos::new(HPos::Left, VPos::Center));
        let line_width = ((2.0 * scale).round() as u32).max(1);
        let named = self
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.name.is_empty());
        for (row, (i, series)) in named.enumerate() {
            let y = px(TOP + 14.0 + 18.0 * row as f64);
            let style = COLORS[i % COLORS.len()].stroke_width(line_width);
            let line = [(x, y), (x + px(20.0), y)];
            if series.dashed {
                area.draw(&DashedPathElement::new(line, px(5.0), px(3.0), style))?;
            } else {
                area.draw(&PathElement::new(line, style))?;
            }
            area.draw(&Text::new(
                series.name.as_str(),
                (x + px(24.0), y),
                text_style.clone(),
            ))?;
        }
        Ok(())
    }
}

/// `plots` on one grid of `columns` (row by row) as one SVG document, each drawn at `scale`
/// (1 is the size of [`LinePlot::to_svg`]: fonts, lines and margins scale alike); the cell size
/// is the largest plot's.
///
/// # Errors
/// [`PlotError::Draw`] naming the plot that `plotters` could not draw.
pub fn grid_of_plots(plots: &[LinePlot], columns: usize, scale: f64) -> Result<String, PlotError> {
    let columns = columns.max(1);
    let rows = plots.len().div_ceil(columns).max(1);
    let (width, height) = plots
        .iter()
        .map(|p| p.size(scale))
        .fold((1, 1), |(w, h), (pw, ph)| (w.max(pw), h.max(ph)));
    let size = (width * columns as u32, height * rows as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let title = plots.first().map_or("", |p| p.title.as_str());
        root.fill(&WHITE).map_err(PlotError::draw(title))?;
        for (plot, cell) in plots.iter().zip(root.split_evenly((rows, columns))) {
            plot.draw(&cell, scale)
                .map_err(PlotError::draw(&plot.title))?;
        }
        root.present().map_err(PlotError::draw(title))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::super::polylines_in;
    use super::*;

    fn example() -> LinePlot {
        LinePlot::new("torque <joint 1>", "s [-]", "tau [N m]")
            .with(Series::line(
                "case A",
                vec![
                    (0.0, -1.0),
                    (0.5, 2.0),
                    (1.0, f64::NAN),
                    (1.5, 0.0),
                    (2.0, 1.0),
                ],
            ))
            .with(Series::dashed("case B", vec![(0.0, 0.0), (2.0, 1.0)]))
            .with_reference(3.0, "limit")
            .with_reference(f64::INFINITY, "none")
    }

    #[test]
    fn svg_is_well_formed_and_maps_the_data_into_the_frame() {
        let svg = example().to_svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("width=\"720\" height=\"420\""), "{svg}");
        assert!(svg.contains("torque &lt;joint 1&gt;"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        // Axis labels, legend entries and the finite reference's label; not the infinite one.
        for text in ["s [-]", "tau [N m]", "case A", "case B", "limit"] {
            assert!(svg.contains(&format!("\n{text}\n")), "{text}");
        }
        assert!(!svg.contains("\nnone\n"));
        // Case A: the NaN splits it into two lines, plus its legend line.
        let a = polylines_in(&svg, "#1F77B4");
        assert_eq!(a.len(), 3, "{a:?}");
        // Data x 0..2 spans the frame 70..530 px; y -1..3 padded by 5 % spans 40..365 px.
        let (left, right, top, bottom) = (70, 530, 40, 365);
        let first = &a[0];
        assert_eq!(first.len(), 2);
        assert!((first[0].0 - left).abs() <= 1, "{first:?}");
        assert!((a[1][1].0 - right).abs() <= 1, "{:?}", a[1]);
        let y_of = |y: f64| top as f64 + (3.2 - y) / 4.4 * (bottom - top) as f64;
        assert!((first[0].1 as f64 - y_of(-1.0)).abs() <= 1.5, "{first:?}");
        assert!((first[1].1 as f64 - y_of(2.0)).abs() <= 1.5, "{first:?}");
        // Case B is dashed: many short pieces, all inside the frame.
        let b = polylines_in(&svg, "#D62728");
        assert!(b.len() > 20, "{}", b.len());
        for (x, y) in b.iter().flatten().filter(|p| p.0 <= right + 1) {
            assert!((left - 1..=right + 1).contains(x) && (top - 1..=bottom + 1).contains(y));
        }
    }

    #[test]
    fn a_long_legend_widens_the_plot() {
        let long = "a legend entry of sixty characters, far too long to fit in..";
        let svg = example()
            .with(Series::line(long, vec![(0.0, 0.0), (1.0, 1.0)]))
            .to_svg()
            .unwrap();
        // 70 + 460 + (16 + 7 * 5 + 40 + 7 * 60) px.
        assert!(svg.contains("width=\"1041\""), "{}", &svg[..120]);
    }

    #[test]
    fn an_empty_plot_is_drawn_on_unit_ranges() {
        let svg = LinePlot::new("empty", "x", "y")
            .with(Series::line("nothing", vec![(f64::NAN, 1.0)]))
            .to_svg()
            .unwrap();
        assert!(svg.contains("\nempty\n") && !svg.contains("NaN"));
        assert_eq!(
            polylines_in(&svg, "#1F77B4").len(),
            1,
            "the legend line only"
        );
    }

    #[test]
    fn a_grid_places_scaled_plots_row_by_row() {
        let plots: Vec<LinePlot> = (0..3)
            .map(|k| {
                LinePlot::new(&format!("plot {k}"), "s", "y")
                    .with(Series::line("y", vec![(0.0, 0.0), (1.0, k as f64)]))
            })
            .collect();
        let svg = grid_of_plots(&plots, 2, 0.5).unwrap();
        // Cells of 360 x 210 px, 2 columns and 2 rows.
        assert!(
            svg.contains("width=\"720\" height=\"420\""),
            "{}",
            &svg[..120]
        );
        for k in 0..3 {
            assert!(svg.contains(&format!("\nplot {k}\n")));
        }
        // The third plot's title is centred over its frame in the second row.
        let title = svg
            .lines()
            .take_while(|l| !l.starts_with("plot 2"))
            .last()
            .unwrap();
        assert!(title.contains("x=\"150\" y=\"219\""), "{title}");
    }

    /// The kept vertices draw the same pixel path: every point left out lies on the pixel
    /// segment between the kept points around it (or on a kept point's pixel), the ends are
    /// kept, and a staircase of flat and sloped stretches loses most of its points.
    #[test]
    fn pixel_vertices_keep_the_pixel_path() {
        let pixel = |p: &(f64, f64)| ((p.0 * 3.0).round() as i32, (p.1 * 2.0).round() as i32);
        let mut rng = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let run: Vec<(f64, f64)> = (0..2000)
            .map(|k| {
                let x = k as f64 * 0.1;
                let y = match (k / 200) % 3 {
                    0 => 5.0,
                    1 => 5.0 + 0.05 * (k % 200) as f64,
                    _ => 3.0 * next(),
                };
                (x, y)
            })
            .collect();
        let kept = pixel_vertices(&run, pixel);
        assert_eq!(kept.first(), run.first());
        assert!(
            kept.len() < run.len() / 2,
            "{} of {}",
            kept.len(),
            run.len()
        );
        let kept_pixels: Vec<(i64, i64)> = kept
            .iter()
            .map(|p| {
                let (x, y) = pixel(p);
                (i64::from(x), i64::from(y))
            })
            .collect();
        let on_segment = |a: (i64, i64), b: (i64, i64), p: (i64, i64)| {
            let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
            let within = (p.0 - a.0) * (p.0 - b.0) <= 0 && (p.1 - a.1) * (p.1 - b.1) <= 0;
            cross == 0 && within
        };
        // Walk the run: each point is on the current kept segment (or its start pixel).
        let mut segment = 0;
        for point in &run {
            let (x, y) = pixel(point);
            let p = (i64::from(x), i64::from(y));
            while segment + 1 < kept_pixels.len()
                && !on_segment(kept_pixels[segment], kept_pixels[segment + 1], p)
            {
                segment += 1;
            }
            let last = kept_pixels[segment.min(kept_pixels.len() - 1)];
            assert!(
                segment + 1 < kept_pixels.len() || p == last,
                "{point:?} at {p:?} is off the kept path"
            );
        }
        assert_eq!(pixel(kept.last().unwrap()), pixel(run.last().unwrap()));
    }
}
