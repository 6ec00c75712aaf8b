//! Figures as plain SVG text, with no system library and no dependency: a
//! [`Figure`] is a grid of [`Panel`]s, each with linear axes and ticks, and
//! [`Layer`]s of points, lines, segments, outlines, bands or bars; one
//! legend per figure, off the data ([`LegendPlace`]).
//!
//! Text is left to the SVG viewer (`<text>` elements in a generic
//! sans-serif font), so nothing here measures glyphs: no font library, no
//! fontconfig. The output is meant to be read back by tests as well as by
//! eyes: each panel is a `<g class="panel" data-title="..."
//! data-x-range="lo hi" data-y-range="lo hi">` (the ranges drawn), each layer a
//! `<g class="layer" data-label="..." data-count="N">` holding its `N`
//! drawn marks (non-finite values are skipped and not counted).
//!
//! The modules, each with one job: `layer` what a layer draws (the data),
//! `range` axis ranges and ticks, `frame` data to pixels, `marks` a layer
//! as SVG elements, `legend` the figure's legend, `panel` one chart,
//! `figure` the grid and the document, [`outline`] the convex outline of
//! points on a plane, `svg` text escaping.

mod figure;
mod frame;
mod layer;
mod legend;
mod marks;
pub mod outline;
mod panel;
mod range;
mod svg;

pub use figure::{Figure, LegendPlace};
pub use layer::{Bar, Layer, Mark, Shape};
pub use panel::Panel;
pub use range::Range;
pub use svg::escape;
