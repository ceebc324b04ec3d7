//! Plots as standalone SVG files (no dependency): line plots with axes, ticks, legend and
//! horizontal reference lines (limits, `ε`).

mod svg;

pub use svg::{LinePlot, Series};
