//! A small SVG line-plot writer.

use std::fmt::Write;

/// One line of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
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

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];
const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 420.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 190.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;

/// Round tick step for a span.
fn tick_step(span: f64) -> f64 {
    let raw = span / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let r = raw / magnitude;
    let nice = if r < 1.5 {
        1.0
    } else if r < 3.0 {
        2.0
    } else if r < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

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

    /// The plot as an SVG document. Non-finite points are skipped.
    pub fn to_svg(&self) -> String {
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).map(|p| p.0));
        let ys = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).map(|p| p.1))
            .chain(
                self.references
                    .iter()
                    .map(|r| r.0)
                    .filter(|v| v.is_finite()),
            );
        let (mut x0, mut x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (mut y0, mut y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if !x0.is_finite() {
            (x0, x1) = (0.0, 1.0);
        }
        if !y0.is_finite() {
            (y0, y1) = (0.0, 1.0);
        }
        if x1 - x0 <= 0.0 {
            x1 = x0 + 1.0;
        }
        if y1 - y0 <= 0.0 {
            y1 = y0 + 1.0;
        }
        let pad = 0.05 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        // The legend column grows with the longest series name (about 7 px per character at
        // font size 12), so that no label is clipped.
        let longest = self
            .series
            .iter()
            .map(|s| s.name.chars().count())
            .max()
            .unwrap_or(0);
        let reference_labels = self.references.iter().map(|r| r.1.chars().count()).max();
        let legend_x = 16.0 + 7.0 * reference_labels.unwrap_or(0) as f64;
        let right = RIGHT.max(legend_x + 40.0 + 7.0 * longest as f64);
        let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        let width = LEFT + pw + right;
        let px = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
        let py = |y: f64| TOP + (1.0 - (y - y0) / (y1 - y0)) * ph;

        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{HEIGHT}" viewBox="0 0 {width} {HEIGHT}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(
            svg,
            r#"<rect x="0" y="0" width="{width}" height="{HEIGHT}" fill="white"/>"#
        );
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
            LEFT + pw / 2.0,
            escape(&self.title)
        );
        // Grid and ticks.
        let sx = tick_step(x1 - x0);
        let mut x = (x0 / sx).ceil() * sx;
        while x <= x1 + 1e-12 * sx {
            let _ = writeln!(
                svg,
                r##"<line x1="{0:.2}" y1="{1:.2}" x2="{0:.2}" y2="{2:.2}" stroke="#e0e0e0"/><text x="{0:.2}" y="{3:.2}" text-anchor="middle">{4}</text>"##,
                px(x),
                TOP,
                TOP + ph,
                TOP + ph + 16.0,
                format_tick(x, sx)
            );
            x += sx;
        }
        let sy = tick_step(y1 - y0);
        let mut y = (y0 / sy).ceil() * sy;
        while y <= y1 + 1e-12 * sy {
            let _ = writeln!(
                svg,
                r##"<line x1="{0:.2}" y1="{1:.2}" x2="{2:.2}" y2="{1:.2}" stroke="#e0e0e0"/><text x="{3:.2}" y="{4:.2}" text-anchor="end">{5}</text>"##,
                LEFT,
                py(y),
                LEFT + pw,
                LEFT - 6.0,
                py(y) + 4.0,
                format_tick(y, sy)
            );
            y += sy;
        }
        let _ = writeln!(
            svg,
            r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            HEIGHT - 12.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            svg,
            r#"<text x="16" y="{0}" text-anchor="middle" transform="rotate(-90 16 {0})">{1}</text>"#,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
        for (y, label) in &self.references {
            if y.is_finite() {
                let _ = writeln!(
                    svg,
                    r##"<line x1="{LEFT}" y1="{0:.2}" x2="{1:.2}" y2="{0:.2}" stroke="#888" stroke-dasharray="6 4"/><text x="{2:.2}" y="{3:.2}" fill="#555">{4}</text>"##,
                    py(*y),
                    LEFT + pw,
                    LEFT + pw + 6.0,
                    py(*y) + 4.0,
                    escape(label)
                );
            }
        }
        for (i, s) in self.series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let mut d = String::new();
            let mut pen_down = false;
            for p in &s.points {
                if p.0.is_finite() && p.1.is_finite() {
                    let _ = write!(
                        d,
                        "{}{:.2} {:.2} ",
                        if pen_down { "L" } else { "M" },
                        px(p.0),
                        py(p.1)
                    );
                    pen_down = true;
                } else {
                    pen_down = false;
                }
            }
            let dash = if s.dashed {
                r#" stroke-dasharray="5 3""#
            } else {
                ""
            };
            let _ = writeln!(
                svg,
                r#"<path d="{}" fill="none" stroke="{color}" stroke-width="1.6"{dash}/>"#,
                d.trim_end()
            );
            let ly = TOP + 14.0 + 18.0 * i as f64;
            let _ = writeln!(
                svg,
                r#"<line x1="{0:.2}" y1="{1:.2}" x2="{2:.2}" y2="{1:.2}" stroke="{color}" stroke-width="2"{dash}/><text x="{3:.2}" y="{4:.2}">{5}</text>"#,
                LEFT + pw + legend_x,
                ly,
                LEFT + pw + legend_x + 20.0,
                LEFT + pw + legend_x + 24.0,
                ly + 4.0,
                escape(&s.name)
            );
        }
        svg.push_str("</svg>\n");
        svg
    }
}

fn format_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// SVG documents (as [`LinePlot::to_svg`] writes them) in one, on a grid of `columns` (row
/// by row), each scaled by `scale`; the cell size is the largest width and height.
pub fn grid_of_svgs(svgs: &[String], columns: usize, scale: f64) -> String {
    let size = |svg: &str, attribute: &str| -> f64 {
        let key = format!(" {attribute}=\"");
        svg.find(&key)
            .and_then(|i| {
                svg[i + key.len()..]
                    .split('"')
                    .next()
                    .and_then(|v| v.parse().ok())
            })
            .unwrap_or(400.0)
    };
    let w = svgs.iter().map(|s| size(s, "width")).fold(0.0, f64::max) * scale;
    let h = svgs.iter().map(|s| size(s, "height")).fold(0.0, f64::max) * scale;
    let rows = svgs.len().div_ceil(columns);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\">\n",
        w * columns as f64,
        h * rows as f64
    );
    for (k, svg) in svgs.iter().enumerate() {
        let (x, y) = ((k % columns) as f64 * w, (k / columns) as f64 * h);
        out.push_str(&format!(
            "<g transform=\"translate({x},{y}) scale({scale})\">{svg}</g>\n"
        ));
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_is_well_formed_and_maps_the_data() {
        let plot = LinePlot::new("torque <joint 1>", "s [-]", "tau [N m]")
            .with(Series::line(
                "case A",
                vec![(0.0, -1.0), (0.5, 2.0), (1.0, f64::NAN), (1.5, 0.0)],
            ))
            .with(Series::dashed("case B", vec![(0.0, 0.0), (1.5, 1.0)]))
            .with_reference(87.0, "limit");
        let svg = plot.to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        // Escaped title, two paths (the NaN splits the first into two pieces: two M commands).
        assert!(svg.contains("torque &lt;joint 1&gt;"));
        assert_eq!(svg.matches("<path").count(), 2);
        let first = svg.lines().find(|l| l.starts_with("<path")).unwrap();
        assert_eq!(first.matches('M').count(), 2);
        // Balanced tags: every opened element is closed or self-closed.
        let opened = svg.matches("<text").count();
        assert_eq!(opened, svg.matches("</text>").count());
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    #[test]
    fn ticks_are_round() {
        assert_eq!(tick_step(1.0), 0.2);
        assert_eq!(tick_step(170.0), 20.0);
        assert_eq!(tick_step(400.0), 50.0);
        assert_eq!(format_tick(0.30000000000000004, 0.1), "0.3");
    }
}
