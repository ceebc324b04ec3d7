//! Scene pictures: wireframes of robot bodies and obstacles, projected onto a top view (x–y)
//! and a side view (x–z), at several instants side by side, as one SVG document.
//!
//! One column per instant, one row per view; every panel of a row has the same scale (equal in
//! both axes) so that positions compare across instants. Drawn with straight line segments
//! only, no hidden-line removal.

use std::fmt::Write;

use nalgebra::Vector3;

use crate::geometry::ConvexPolyhedron;
use crate::spatial::Pose;

/// Line segments in world coordinates (m), drawn in one style.
#[derive(Debug, Clone, PartialEq)]
pub struct Wireframe {
    /// Legend text (wireframes with the same label share one legend entry).
    pub label: String,
    /// Stroke colour (SVG colour, e.g. `#1f77b4`).
    pub color: String,
    /// Stroke width (px).
    pub width: f64,
    /// Dashed stroke.
    pub dashed: bool,
    /// The segments `[a, b]` (m).
    pub segments: Vec<[Vector3<f64>; 2]>,
}

impl Wireframe {
    /// A solid wireframe.
    pub fn new(label: &str, color: &str, width: f64, segments: Vec<[Vector3<f64>; 2]>) -> Self {
        Self {
            label: label.to_string(),
            color: color.to_string(),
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
    pub fn polyline(label: &str, color: &str, width: f64, points: &[Vector3<f64>]) -> Self {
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

const PANEL: f64 = 250.0;
const GAP: f64 = 16.0;
const LEFT: f64 = 30.0;
const TOP: f64 = 60.0;
const ROW_TITLE: f64 = 22.0;
const LEGEND: f64 = 200.0;

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A round length for a scale bar of at most `max` (m).
fn bar_length(max: f64) -> f64 {
    let magnitude = 10f64.powf(max.log10().floor());
    [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&l| l <= max)
        .unwrap_or(magnitude)
}

impl ScenePicture {
    /// The picture as an SVG document. Non-finite points are skipped.
    pub fn to_svg(&self) -> String {
        let all = self
            .background
            .iter()
            .chain(self.instants.iter().flat_map(|i| i.wires.iter()))
            .flat_map(|w| w.segments.iter().flat_map(|s| s.iter()))
            .filter(|p| p.iter().all(|x| x.is_finite()));
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for p in all {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if !lo.iter().all(|x| x.is_finite()) {
            lo = Vector3::repeat(-1.0);
            hi = Vector3::repeat(1.0);
        }
        let centre = (lo + hi) * 0.5;
        let span = (hi - lo).max().max(0.1) * 1.1;
        let scale = PANEL / span;
        let columns = self.instants.len().max(1);
        let width = LEFT + columns as f64 * (PANEL + GAP) + LEGEND;
        let height = TOP + 2.0 * (PANEL + GAP + ROW_TITLE) + 30.0;
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(
            svg,
            r#"<rect x="0" y="0" width="{width}" height="{height}" fill="white"/>"#
        );
        let _ = writeln!(
            svg,
            r#"<text x="{LEFT}" y="24" font-size="15">{}</text>"#,
            escape(&self.title)
        );
        // (row title, horizontal axis index, vertical axis index)
        let views = [
            ("top view: x to the right, y up", 0usize, 1usize),
            ("side view: x to the right, z up", 0, 2),
        ];
        for (row, (title, h, v)) in views.iter().enumerate() {
            let y0 = TOP + row as f64 * (PANEL + GAP + ROW_TITLE);
            let _ = writeln!(
                svg,
                r##"<text x="{LEFT}" y="{:.1}" fill="#333">{}</text>"##,
                y0 + 14.0,
                escape(title)
            );
            let top = y0 + ROW_TITLE;
            for (col, instant) in self.instants.iter().enumerate() {
                let left = LEFT + col as f64 * (PANEL + GAP);
                let map = |p: &Vector3<f64>| {
                    (
                        left + PANEL / 2.0 + (p[*h] - centre[*h]) * scale,
                        top + PANEL / 2.0 - (p[*v] - centre[*v]) * scale,
                    )
                };
                let _ = writeln!(
                    svg,
                    r##"<rect x="{left:.1}" y="{top:.1}" width="{PANEL}" height="{PANEL}" fill="#fafafa" stroke="#999"/>"##
                );
                if row == 0 {
                    let _ = writeln!(
                        svg,
                        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="13">{}</text>"#,
                        left + PANEL / 2.0,
                        TOP - 8.0,
                        escape(&instant.label)
                    );
                }
                for wire in self.background.iter().chain(&instant.wires) {
                    let mut d = String::new();
                    for [a, b] in &wire.segments {
                        if a.iter().chain(b.iter()).all(|x| x.is_finite()) {
                            let (ax, ay) = map(a);
                            let (bx, by) = map(b);
                            let _ = write!(d, "M{ax:.1} {ay:.1}L{bx:.1} {by:.1}");
                        }
                    }
                    if d.is_empty() {
                        continue;
                    }
                    let dash = if wire.dashed {
                        r#" stroke-dasharray="4 3""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        svg,
                        r#"<path d="{d}" fill="none" stroke="{}" stroke-width="{}" stroke-linecap="round"{dash}/>"#,
                        escape(&wire.color),
                        wire.width
                    );
                }
            }
            // Scale bar under the first panel of the row.
            let bar = bar_length(span * 0.4);
            let bx = LEFT + 8.0;
            let by = top + PANEL - 10.0;
            let _ = writeln!(
                svg,
                r#"<path d="M{bx:.1} {by:.1}h{:.1}" stroke="black" stroke-width="2"/><text x="{:.1}" y="{:.1}">{} m</text>"#,
                bar * scale,
                bx,
                by - 5.0,
                bar
            );
        }
        // Legend.
        let lx = LEFT + columns as f64 * (PANEL + GAP) + 10.0;
        let mut seen: Vec<(&str, &str, bool)> = Vec::new();
        for wire in self
            .background
            .iter()
            .chain(self.instants.iter().flat_map(|i| i.wires.iter()))
        {
            if !seen.iter().any(|(l, _, _)| *l == wire.label) {
                seen.push((&wire.label, &wire.color, wire.dashed));
            }
        }
        for (k, (label, color, dashed)) in seen.iter().enumerate() {
            let ly = TOP + 20.0 + 18.0 * k as f64;
            let dash = if *dashed {
                r#" stroke-dasharray="4 3""#
            } else {
                ""
            };
            let _ = writeln!(
                svg,
                r#"<path d="M{lx:.1} {ly:.1}h20" stroke="{}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{}</text>"#,
                escape(color),
                lx + 26.0,
                ly + 4.0,
                escape(label)
            );
        }
        svg.push_str("</svg>\n");
        svg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_has_twelve_edges_and_the_svg_is_balanced() {
        let cube = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.2, 0.3)).unwrap();
        let edges = polyhedron_edges(&cube, &Pose::from_translation(Vector3::new(1.0, 0.0, 0.0)));
        assert_eq!(edges.len(), 12);
        for [a, b] in &edges {
            let d = (a - b).abs();
            // An edge is parallel to one axis.
            assert_eq!(d.iter().filter(|x| **x > 1e-12).count(), 1);
        }
        let picture = ScenePicture {
            title: "box <1>".into(),
            instants: vec![
                SceneInstant {
                    label: "t = 0 s".into(),
                    wires: vec![Wireframe::new("box", "#d62728", 1.0, edges.clone())],
                },
                SceneInstant {
                    label: "t = 1 s".into(),
                    wires: vec![Wireframe::new("box", "#d62728", 1.0, edges)],
                },
            ],
            background: Vec::new(),
        };
        let svg = picture.to_svg();
        assert!(svg.contains("box &lt;1&gt;"));
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
        // 2 instants x 2 views, one path each, plus 2 scale bars and 1 legend entry.
        assert_eq!(svg.matches("<path").count(), 4 + 2 + 1);
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn a_tube_has_three_edges_per_lateral_face() {
        let tube =
            ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.2), 0.05, 8).unwrap();
        assert_eq!(polyhedron_edges(&tube, &Pose::identity()).len(), 24);
    }
}
