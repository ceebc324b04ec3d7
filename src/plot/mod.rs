//! Plots as standalone SVG documents, drawn with `plotters` on its SVG backend: line plots with
//! axes, round ticks, legend and horizontal reference lines (limits, `ε`), grids of line plots,
//! and scene pictures (wireframes of bodies and obstacles in a top and a side view at several
//! instants).
//!
//! Text is written as SVG `<text>` elements (the viewer's sans-serif font); sizes are in SVG
//! pixels, and the backend places every point on whole pixels.

mod line_plot;
mod scene;
mod ticks;

pub use line_plot::{grid_of_plots, LinePlot, Series};
pub use plotters::style::RGBColor;
pub use scene::{polyhedron_edges, SceneInstant, ScenePicture, Wireframe};

use plotters::drawing::DrawingAreaErrorKind;
use thiserror::Error;

/// Why a plot could not be drawn.
#[derive(Debug, Error)]
pub enum PlotError {
    /// `plotters` refused to draw an element of the plot or picture titled `title` (its SVG
    /// backend writes into memory, so this is a layout or font error rather than I/O).
    #[error("cannot draw the plot `{title}`: {source}")]
    Draw {
        /// The title of the plot or picture.
        title: String,
        /// The error of `plotters`.
        #[source]
        source: DrawingAreaErrorKind<std::io::Error>,
    },
}

impl PlotError {
    /// A [`PlotError::Draw`] of the plot titled `title`.
    fn draw(title: &str) -> impl FnOnce(DrawingAreaErrorKind<std::io::Error>) -> Self + '_ {
        move |source| PlotError::Draw {
            title: title.to_string(),
            source,
        }
    }
}

/// A `plotters` text style of `family` sans-serif whose SVG `font-size` is `size` px (the SVG
/// backend writes `font-size` as the requested size divided by 1.24).
fn font(size: f64) -> plotters::style::TextStyle<'static> {
    use plotters::style::IntoFont;
    ("sans-serif", size * 1.24).into_font().into()
}

/// The points of every `<polyline>` stroked in `color` (`#RRGGBB`, as the SVG backend writes
/// it), in pixels.
#[cfg(test)]
fn polylines_in(svg: &str, color: &str) -> Vec<Vec<(i32, i32)>> {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&format!("stroke=\"{color}\"")))
        .map(|l| {
            let points = l
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            points
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}
