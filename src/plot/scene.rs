//! Scene pictures: wireframes of robot bodies and obstacles, projected onto a top view (x–y)
//! and a side view (x–z), at several instants side by side, as one SVG document.
//!
//! One column per instant, one row per view; every panel is a `plotters` chart with the same
//! data range (equal in both axes and in every panel), so that positions compare across views
//! and instants. Drawn with straight line segments only, no hidden-line removal; segments that
//! continue one another are drawn as one polyline.

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{font, PlotError};
use crate::geometry::ConvexPolyhedron;
use crate::spatial::Pose;

/// Line segments in world coordinates (m), drawn in one style.
#[derive(Debug, Clone, PartialEq)]
pub struct Wireframe {
    /// Legend text (wireframes with the same label share one legend entry).
    pub label: String,
    /// Stroke colour.
    pub color: RGBColor,
    /// Stroke width (px).
    pub width: u32,
    /// Dashed stroke.
    pub dashed: bool,
    /// The segments `[a, b]` (m).
    pub segments: Vec<[Vector3<f64>; 2]>,
}

impl Wireframe {
    /// A solid wireframe.
    pub fn new(label: &str, color: RGBColor, width: u32, segments: Vec<[Vector3<f64>; 2]>) -> Self {
        Self {
            label: label.to_string(),
            color,
            width,
            dashed: false,
            segments,
        }
    }

    /// The same, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// A polyline through `points` (m).
    pub fn polyline(label: &str, color: RGBColor, width: u32, points: &[Vector3<f64>]) -> Self {
        let segments = points.windows(2).map(|w| [w[0], w[1]]).collect();
        Self::new(label, color, width, segments)
    }
}

/// What is drawn at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SceneInstant {
    /// Column title, e.g. `t = 0.52 s`.
    pub label: String,
    /// The wireframes.
    pub wires: Vec<Wireframe>,
}

/// A scene at several instants in a top and a side view.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScenePicture {
    /// Title above the picture.
    pub title: String,
    /// One column per instant.
    pub instants: Vec<SceneInstant>,
    /// Drawn in every panel under the instant's wireframes (e.g. the tip's whole path).
    pub background: Vec<Wireframe>,
}

/// The edges of `poly` placed at `pose`, in world coordinates: every pair of vertices that
/// share at least two faces.
pub fn polyhedron_edges(poly: &ConvexPolyhedron, pose: &Pose<f64>) -> Vec<[Vector3<f64>; 2]> {
    let vertices = poly.vertices();
    let scale = vertices.iter().map(|v| v.norm()).fold(1.0f64, f64::max);
    let tol = 1e-7 * scale;
    let faces: Vec<Vec<usize>> = vertices
        .iter()
        .map(|v| {
            poly.normals()
                .iter()
                .zip(poly.offsets())
                .enumerate()
                .filter(|(_, (n, b))| (n.dot(v) - *b).abs() <= tol)
                .map(|(i, _)| i)
                .collect()
        })
        .collect();
    let world: Vec<Vector3<f64>> = vertices.iter().map(|v| pose.transform_point(v)).collect();
    let mut edges = Vec::new();
    for a in 0..vertices.len() {
        for b in a + 1..vertices.len() {
            let shared = faces[a].iter().filter(|f| faces[b].contains(f)).count();
            if shared >= 2 {
                edges.push([world[a], world[b]]);
            }
        }
    }
    edges
}

/// Layout (px): square panels with gaps, margins, the title of a row, the legend column.
const PANEL: f64 = 250.0;
const GAP: f64 = 16.0;
const LEFT: f64 = 30.0;
const TOP: f64 = 60.0;
const ROW_TITLE: f64 = 22.0;
const LEGEND: f64 = 200.0;
const PANEL_FILL: RGBColor = RGBColor(0xfa, 0xfa, 0xfa);
const PANEL_BORDER: RGBColor = RGBColor(0x99, 0x99, 0x99);
const ROW_TITLE_COLOR: RGBColor = RGBColor(0x33, 0x33, 0x33);
/// (row title, horizontal axis index, vertical axis index)
const VIEWS: [(&str, usize, usize); 2] = [
    ("top view: x to the right, y up", 0, 1),
    ("side view: x to the right, z up", 0, 2),
];

type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A round length for a scale bar of at most `max` (m).
fn bar_length(max: f64) -> f64 {
    let magnitude = 10f64.powf(max.log10().floor());
    [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&l| l <= max)
        .unwrap_or(magnitude)
}

/// The finite segments projected onto axes `h` and `v` (m), as polylines: a segment that starts
/// where the previous one ends continues its polyline.
fn polylines(segments: &[[Vector3<f64>; 2]], h: usize, v: usize) -> Vec<Vec<(f64, f64)>> {
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut end: Option<Vector3<f64>> = None;
    for [a, b] in segments {
        if !a.iter().chain(b.iter()).all(|x| x.is_finite()) {
            end = None;
            continue;
        }
        match (end, lines.last_mut()) {
            (Some(e), Some(line)) if e == *a => line.push((b[h], b[v])),
            _ => lines.push(vec![(a[h], a[v]), (b[h], b[v])]),
        }
        end = Some(*b);
    }
    lines
}

/// The region every panel shows: a square of side `span` (m) around `centre`.
struct View {
    centre: Vector3<f64>,
    span: f64,
}

impl View {
    /// The bounding box of every finite point, 10 % larger and at least 0.11 m wide (a cube
    /// from -1 to 1 m when there is none).
    fn of<'a>(points: impl Iterator<Item = &'a Vector3<f64>>) -> Self {
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for p in points.filter(|p| p.iter().all(|x| x.is_finite())) {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if !lo.iter().all(|x| x.is_finite()) {
            lo = Vector3::repeat(-1.0);
            hi = Vector3::repeat(1.0);
        }
        Self {
            centre: (lo + hi) * 0.5,
            span: (hi - lo).max().max(0.1) * 1.1,
        }
    }

    /// Pixels per metre in a panel.
    fn scale(&self) -> f64 {
        PANEL / self.span
    }
}

impl ScenePicture {
    /// Every wireframe: the background first, then the instants' in order.
    fn wires(&self) -> impl Iterator<Item = &Wireframe> {
        self.background
            .iter()
            .chain(self.instants.iter().flat_map(|i| i.wires.iter()))
    }

    /// The picture as an SVG document. Non-finite points are skipped.
    ///
    /// # Errors
    /// [`PlotError::Draw`] when `plotters` refuses an element.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let view = View::of(
            self.wires()
                .flat_map(|w| w.segments.iter().flat_map(|s| s.iter())),
        );
        let columns = self.instants.len().max(1);
        let width = LEFT + columns as f64 * (PANEL + GAP) + LEGEND;
        let height = TOP + 2.0 * (PANEL + GAP + ROW_TITLE) + 30.0;
        let mut svg = String::new();
        {
            let size = (width.ceil() as u32, height.ceil() as u32);
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE)
                .and_then(|()| self.draw(&root, &view))
                .and_then(|()| root.present())
                .map_err(PlotError::draw(&self.title))?;
        }
        Ok(svg)
    }

    fn draw(&self, root: &Area<'_>, view: &View) -> DrawResult {
        let px = |v: f64| v.round() as i32;
        let left_centred = Pos::new(HPos::Left, VPos::Center);
        root.draw_text(
            &self.title,
            &font(15.0).pos(left_centred),
            (px(LEFT), px(19.0)),
        )?;
        for (row, (title, h, v)) in VIEWS.iter().enumerate() {
            let y0 = TOP + row as f64 * (PANEL + GAP + ROW_TITLE);
            let style = font(12.0).color(&ROW_TITLE_COLOR).pos(left_centred);
            root.draw_text(title, &style, (px(LEFT), px(y0 + 10.0)))?;
            let top = y0 + ROW_TITLE;
            for (col, instant) in self.instants.iter().enumerate() {
                let left = LEFT + col as f64 * (PANEL + GAP);
                let panel = root
                    .clone()
                    .shrink((px(left), px(top)), (px(PANEL), px(PANEL)));
                self.draw_panel(&panel, instant, view, (*h, *v))?;
                if row == 0 {
                    let style = font(13.0).pos(Pos::new(HPos::Center, VPos::Center));
                    let at = (px(left + PANEL / 2.0), px(TOP - 12.0));
                    root.draw_text(&instant.label, &style, at)?;
                }
            }
            // Scale bar in the first panel of the row.
            let bar = bar_length(view.span * 0.4);
            let (x, y) = (px(LEFT + 8.0), px(top + PANEL - 10.0));
            let line = [(x, y), (x + px(bar * view.scale()), y)];
            root.draw(&PathElement::new(line, BLACK.stroke_width(2)))?;
            let style = font(12.0).pos(Pos::new(HPos::Left, VPos::Bottom));
            root.draw_text(&format!("{bar} m"), &style, (x, y - 3))?;
        }
        self.draw_legend(root)
    }

    /// One panel: the background and the instant's wireframes projected onto axes `(h, v)`.
    fn draw_panel(
        &self,
        panel: &Area<'_>,
        instant: &SceneInstant,
        view: &View,
        (h, v): (usize, usize),
    ) -> DrawResult {
        let half = view.span / 2.0;
        let (ch, cv) = (view.centre[h], view.centre[v]);
        let chart = ChartBuilder::on(panel)
            .build_cartesian_2d(ch - half..ch + half, cv - half..cv + half)?;
        let area = chart.plotting_area();
        area.fill(&PANEL_FILL)?;
        for wire in self.background.iter().chain(&instant.wires) {
            let style = wire.color.stroke_width(wire.width);
            for line in polylines(&wire.segments, h, v) {
                if wire.dashed {
                    area.draw(&DashedPathElement::new(line, 4, 3, style))?;
                } else {
                    area.draw(&PathElement::new(line, style))?;
                }
            }
        }
        let corner = px_size(panel.dim_in_pixel());
        panel.draw(&Rectangle::new(
            [(0, 0), corner],
            PANEL_BORDER.stroke_width(1),
        ))
    }

    /// The legend column: one entry per label, in the style of its first wireframe.
    fn draw_legend(&self, root: &Area<'_>) -> DrawResult {
        let columns = self.instants.len().max(1);
        let x = (LEFT + columns as f64 * (PANEL + GAP) + 10.0).round() as i32;
        let mut seen: Vec<&Wireframe> = Vec::new();
        for wire in self.wires() {
            if !seen.iter().any(|w| w.label == wire.label) {
                seen.push(wire);
            }
        }
        let text_style = font(12.0).pos(Pos::new(HPos::Left, VPos::Center));
        for (k, wire) in seen.iter().enumerate() {
            let y = (TOP + 20.0 + 18.0 * k as f64).round() as i32;
            let style = wire.color.stroke_width(2);
            let line = [(x, y), (x + 20, y)];
            if wire.dashed {
                root.draw(&DashedPathElement::new(line, 4, 3, style))?;
            } else {
                root.draw(&PathElement::new(line, style))?;
            }
            root.draw(&Text::new(
                wire.label.as_str(),
                (x + 26, y),
                text_style.clone(),
            ))?;
        }
        Ok(())
    }
}

/// The bottom right pixel of an area of `(width, height)` pixels.
fn px_size((width, height): (u32, u32)) -> (i32, i32) {
    (width as i32 - 1, height as i32 - 1)
}

#[cfg(test)]
mod tests {
    use super::super::polylines_in;
    use super::*;

    const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);

    fn box_edges() -> Vec<[Vector3<f64>; 2]> {
        let cube = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.2, 0.3)).unwrap();
        polyhedron_edges(&cube, &Pose::from_translation(Vector3::new(1.0, 0.0, 0.0)))
    }

    /// Width and height of the bounding box of `points` (px).
    fn extent<'a>(points: impl Iterator<Item = &'a (i32, i32)> + Clone) -> (i32, i32) {
        let xs = points.clone().map(|p| p.0);
        let ys = points.map(|p| p.1);
        (
            xs.clone().max().unwrap() - xs.min().unwrap(),
            ys.clone().max().unwrap() - ys.min().unwrap(),
        )
    }

    #[test]
    fn a_box_has_twelve_edges_drawn_to_scale_in_every_panel() {
        let edges = box_edges();
        assert_eq!(edges.len(), 12);
        for [a, b] in &edges {
            let d = (a - b).abs();
            // An edge is parallel to one axis.
            assert_eq!(d.iter().filter(|x| **x > 1e-12).count(), 1);
        }
        let instant = |label: &str| SceneInstant {
            label: label.into(),
            wires: vec![Wireframe::new("box", RED, 1, box_edges())],
        };
        let picture = ScenePicture {
            title: "box <1>".into(),
            instants: vec![instant("t = 0 s"), instant("t = 1 s")],
            background: Vec::new(),
        };
        let svg = picture.to_svg().unwrap();
        assert!(svg.contains("box &lt;1&gt;"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
        assert!(!svg.contains("NaN"));
        // 2 columns of 250 px panels and the legend: 30 + 2 * 266 + 200 px.
        assert!(svg.contains("width=\"762\""), "{}", &svg[..100]);
        for text in ["t = 0 s", "t = 1 s", "top view", "side view", "0.2 m"] {
            assert!(svg.contains(text), "{text}");
        }
        assert_eq!(svg.matches("\nbox\n").count(), 1, "one legend entry");
        // The box spans 0.2 x 0.4 x 0.6 m; a panel shows 0.66 m on its pixels 0..=249.
        let lines = polylines_in(&svg, "#D62728");
        let in_panel = |left: i32, top: i32| {
            lines.iter().flatten().filter(move |p| {
                (left..left + 250).contains(&p.0) && (top..top + 250).contains(&p.1)
            })
        };
        let scale = 249.0 / 0.66;
        let expected = |a: f64, b: f64| ((a * scale).round() as i32, (b * scale).round() as i32);
        for left in [30, 296] {
            let (w, h) = extent(in_panel(left, 82));
            let (ew, eh) = expected(0.2, 0.4);
            assert!(
                (w - ew).abs() <= 1 && (h - eh).abs() <= 1,
                "top view {w} x {h}"
            );
            let (w, h) = extent(in_panel(left, 82 + 288));
            let (ew, eh) = expected(0.2, 0.6);
            assert!(
                (w - ew).abs() <= 1 && (h - eh).abs() <= 1,
                "side view {w} x {h}"
            );
        }
        // Every edge point is in one of the 4 panels (the legend line is at x >= 562).
        let drawn: usize = [(30, 82), (296, 82), (30, 370), (296, 370)]
            .iter()
            .map(|&(l, t)| in_panel(l, t).count())
            .sum();
        let total = lines.iter().flatten().filter(|p| p.0 < 562).count();
        assert_eq!(drawn, total);
    }

    #[test]
    fn a_polyline_is_one_element_and_non_finite_points_split_it() {
        let points: Vec<Vector3<f64>> = (0..5)
            .map(|k| Vector3::new(k as f64 * 0.1, 0.0, (k as f64).sin() * 0.1))
            .collect();
        let mut broken = points.clone();
        broken.push(Vector3::new(f64::NAN, 0.0, 0.0));
        broken.extend(points.iter().map(|p| p + Vector3::new(0.0, 0.2, 0.0)));
        assert_eq!(
            polylines(&Wireframe::polyline("", RED, 1, &points).segments, 0, 2).len(),
            1
        );
        let split = polylines(&Wireframe::polyline("", RED, 1, &broken).segments, 0, 1);
        assert_eq!(split.len(), 2);
        assert_eq!(split[0].len(), 5);
        assert_eq!(
            split[1],
            points.iter().map(|p| (p.x, 0.2)).collect::<Vec<_>>()
        );
    }

    #[test]
    fn a_tube_has_three_edges_per_lateral_face() {
        let tube =
            ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.2), 0.05, 8).unwrap();
        assert_eq!(polyhedron_edges(&tube, &Pose::identity()).len(), 24);
    }
}
