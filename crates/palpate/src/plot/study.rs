//! The figure of a study's report: success against the initial error per
//! strategy with 95% Wilson bands (equal bins between the smallest and the
//! largest error), the histograms of iterations per strategy, and the goal
//! error against the number of tactile updates before the iteration; one
//! legend, right of the panels.

use palpate_plot::{Bar, Figure, Layer, LegendPlace, Mark, Panel, Range, Shape};

use super::label::scenario_name;
use crate::report::TrialsReport;

/// One colour per strategy, in the report's order (more cycle).
const STRATEGY_COLOURS: [&str; 4] = ["#7f7f7f", "#1f77b4", "#2ca02c", "#d62728"];

fn strategy_colour(k: usize) -> &'static str {
    STRATEGY_COLOURS[k % STRATEGY_COLOURS.len()]
}

/// The titles of [`report_figure`]'s panels.
pub const REPORT_PANELS: [&str; 3] = [
    "success against initial error (95% Wilson bands)",
    "iterations per strategy",
    "goal error against tactile updates",
];

/// Bins of the initial error in [`report_figure`].
pub const ERROR_BINS: usize = 5;

/// The figure of a study's report: [`REPORT_PANELS`].
#[must_use]
pub fn report_figure(report: &TrialsReport) -> Figure {
    let mut figure = Figure::new(
        format!(
            "{} ({} trials, seed {})",
            scenario_name(&report.scenario),
            report.trials.len(),
            report.seed
        ),
        3,
    );
    figure.legend = LegendPlace::Right;
    figure.panels.push(success_panel(report));
    figure.panels.push(iterations_panel(report));
    figure.panels.push(goal_error_panel(report));
    figure
}

fn success_panel(report: &TrialsReport) -> Panel {
    let errors: Vec<f64> = report
        .trials
        .iter()
        .filter_map(|t| t.initial_error().map(|e| 100.0 * e.linear_m))
        .collect();
    let lo = errors.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = errors.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo < hi {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    };
    let edges: Vec<f64> = (0..=ERROR_BINS)
        .map(|k| lo + (hi - lo) * k as f64 / ERROR_BINS as f64)
        .collect();
    let mut layers = Vec::new();
    for (s, name) in report.strategies.iter().enumerate() {
        let points: Vec<(f64, bool)> = report
            .trials
            .iter()
            .filter_map(|t| {
                let error = t.initial_error()?;
                let run = t.strategy(name)?;
                Some((100.0 * error.linear_m, run.success))
            })
            .collect();
        let bins = palpate_stats::binned::binned_rate(&points, &edges, 0.95);
        let filled: Vec<_> = bins.iter().filter(|b| b.trials > 0).collect();
        let x: Vec<f64> = filled.iter().map(|b| (b.lo + b.hi) / 2.0).collect();
        let rate: Vec<[f64; 2]> = filled
            .iter()
            .zip(&x)
            .map(|(b, &x)| [x, b.successes as f64 / b.trials as f64])
            .collect();
        let colour = strategy_colour(s);
        layers.push(Layer::new(
            "",
            colour,
            Mark::Band {
                x: x.clone(),
                lo: filled.iter().map(|b| b.interval.lo).collect(),
                hi: filled.iter().map(|b| b.interval.hi).collect(),
            },
        ));
        layers.push(Layer::new(
            "",
            colour,
            Mark::Line {
                points: rate.clone(),
                width: 1.5,
                dashed: false,
            },
        ));
        layers.push(Layer::new(
            name.clone(),
            colour,
            Mark::Points {
                points: rate,
                radius: 3.0,
                shape: Shape::Circle,
                opacity: Vec::new(),
            },
        ));
    }
    Panel {
        title: REPORT_PANELS[0].into(),
        x_label: format!("initial error of p1 at the centroid (cm, {ERROR_BINS} bins)"),
        y_label: "success rate".into(),
        x_range: Some(Range {
            lo: lo - 0.02 * (hi - lo),
            hi: hi + 0.02 * (hi - lo),
        }),
        y_range: Some(Range {
            lo: -0.02,
            hi: 1.05,
        }),
        equal_aspect: false,
        layers,
    }
}

fn iterations_panel(report: &TrialsReport) -> Panel {
    let count = report.strategies.len().max(1) as f64;
    let width = 0.8 / count;
    let layers = report
        .strategies
        .iter()
        .enumerate()
        .map(|(s, name)| {
            let mut histogram: Vec<u64> = Vec::new();
            for run in report.trials.iter().filter_map(|t| t.strategy(name)) {
                let n = run.iteration_count();
                if histogram.len() <= n {
                    histogram.resize(n + 1, 0);
                }
                histogram[n] += 1;
            }
            let bars = histogram
                .iter()
                .enumerate()
                .filter(|(_, c)| **c > 0)
                .map(|(n, &c)| {
                    let lo = n as f64 - 0.4 + width * s as f64;
                    Bar {
                        lo,
                        hi: lo + width,
                        height: c as f64,
                    }
                })
                .collect();
            Layer::new(name.clone(), strategy_colour(s), Mark::Bars { bars })
        })
        .collect();
    Panel {
        title: REPORT_PANELS[1].into(),
        x_label: "iterations of the run".into(),
        y_label: "runs".into(),
        layers,
        ..Panel::default()
    }
}

fn goal_error_panel(report: &TrialsReport) -> Panel {
    let count = report.strategies.len().max(1) as f64;
    let mut layers = Vec::new();
    for (s, name) in report.strategies.iter().enumerate() {
        // Each strategy is shifted a little along x so that they do not
        // hide one another.
        let shift = 0.3 * (s as f64 / (count - 1.0).max(1.0) - 0.5);
        let mut points = Vec::new();
        let mut sums: Vec<(f64, usize)> = Vec::new();
        for run in report.trials.iter().filter_map(|t| t.strategy(name)) {
            let mut updates = 0_usize;
            for iteration in &run.iterations {
                if let Some(error) = iteration.scoring.goal_error {
                    let y = 100.0 * error.linear_m;
                    points.push([updates as f64 + shift, y]);
                    if sums.len() <= updates {
                        sums.resize(updates + 1, (0.0, 0));
                    }
                    sums[updates].0 += y;
                    sums[updates].1 += 1;
                }
                updates += usize::from(iteration.update.is_some());
            }
        }
        let means = sums
            .iter()
            .enumerate()
            .filter(|(_, (_, n))| *n > 0)
            .map(|(k, (sum, n))| [k as f64 + shift, sum / *n as f64])
            .collect();
        let colour = strategy_colour(s);
        layers.push(Layer::new(
            name.clone(),
            colour,
            Mark::Points {
                points,
                radius: 2.0,
                shape: Shape::Circle,
                opacity: vec![],
            },
        ));
        layers.push(Layer::new(
            "",
            colour,
            Mark::Line {
                points: means,
                width: 1.5,
                dashed: false,
            },
        ));
    }
    Panel {
        title: REPORT_PANELS[2].into(),
        x_label: "tactile updates before the iteration".into(),
        y_label: "goal error at the centroid (cm; line: mean)".into(),
        layers,
        ..Panel::default()
    }
}
