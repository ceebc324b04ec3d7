//! Plots as standalone SVG files (no dependency): line plots with axes, ticks, legend and
//! horizontal reference lines (limits, `ε`), and scene pictures (wireframes of bodies and
//! obstacles in a top and a side view at several instants).

mod scene;
mod svg;

pub use scene::{polyhedron_edges, SceneInstant, ScenePicture, Wireframe};
pub use svg::{grid_of_svgs, LinePlot, Series};
