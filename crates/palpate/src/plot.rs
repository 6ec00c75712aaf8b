//! Figures of a trial's trace and of a study's report, drawn with
//! [`palpate_plot`] (plain SVG): [`trace_figure`] tells a trial iteration
//! by iteration on the table plane, [`report_figure`] sums a study up.
//!
//! - `label`: the figures' words (what an iteration did, a scenario's name);
//! - `map`: what the trace's poses and outlines look like from above (the
//!   object's centroid and outline at a pose, the hand's outline), the one
//!   frame of a figure, opacity by weight;
//! - `trial`: the trace's panels;
//! - `study`: the report's three panels.

mod label;
mod map;
mod study;
mod trial;

pub use label::iteration_title;
pub use study::{ERROR_BINS, REPORT_PANELS, report_figure};
pub use trial::{CLOUD_POINTS, trace_figure};
