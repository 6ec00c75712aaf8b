//! Figures of a trial's trace and of a study's report, drawn with
//! [`palpate_plot`] (plain SVG).
//!
//! - [`trace_figure`]: one panel per strategy run and iteration, like the
//!   paper's Fig. 4: the particles projected on the table plane with their
//!   yaw (before the update, and after it when there was one), the
//!   hypotheses with the goal, the true pose (scoring only), the palm and
//!   fingertip paths (planned, dashed; executed, solid), the contacts with
//!   their normals, and in each run's first panel the camera's cloud (at
//!   most [`CLOUD_POINTS`] of it).
//! - [`report_figure`]: success against the initial error per strategy with
//!   95% Wilson bands (equal bins between the smallest and the largest
//!   error), the histograms of iterations per strategy, and the
//!   goal error against the number of tactile updates before the iteration.

use palpate_plot::{Bar, Figure, Layer, LegendPlace, Mark, Panel, Range, Shape};

use crate::report::TrialsReport;
use crate::trace::{IterationTrace, ParticleSample, TracePose, TrialTrace};

/// One colour per strategy, in the report's order (more cycle).
const STRATEGY_COLOURS: [&str; 4] = ["#7f7f7f", "#1f77b4", "#2ca02c", "#d62728"];
/// One colour per traced link: the palm, then the fingertips.
const LINK_COLOURS: [&str; 5] = ["#444444", "#9467bd", "#8c564b", "#e377c2", "#17becf"];
/// Length of a particle's yaw tick on the map (m).
const YAW_TICK_M: f64 = 0.012;
/// Length of a contact's normal arrow on the map (m).
const NORMAL_ARROW_M: f64 = 0.025;
/// Margin around the belief and the truth on a map (m).
const MAP_MARGIN_M: f64 = 0.05;
/// Most cloud points drawn on a map (every n-th point of the cloud).
pub const CLOUD_POINTS: usize = 2_000;

fn strategy_colour(k: usize) -> &'static str {
    STRATEGY_COLOURS[k % STRATEGY_COLOURS.len()]
}

/// The title of the panel of `strategy`'s iteration `iteration` (1-based).
#[must_use]
pub fn iteration_title(strategy: &str, iteration: usize) -> String {
    format!("{strategy}: iteration {iteration}")
}

/// The figure of a trace: a panel per iteration of each strategy run named
/// in `strategies` (all when empty), three to a row.
#[must_use]
pub fn trace_figure(trace: &TrialTrace, strategies: &[String]) -> Figure {
    let mut figure = Figure::new(
        format!(
            "trial {} ({}, seed {}): belief on the table plane",
            trace.trial, trace.scenario, trace.seed
        ),
        3,
    );
    for run in &trace.strategies {
        if !strategies.is_empty() && !strategies.contains(&run.strategy) {
            continue;
        }
        for (k, iteration) in run.iterations.iter().enumerate() {
            figure
                .panels
                .push(iteration_panel(trace, &run.strategy, k, iteration));
        }
    }
    figure
}

/// A particle's position on the map: its pose applied to the centroid.
fn centre(trace: &TrialTrace, pose: &TracePose) -> [f64; 2] {
    let c = pose.pose() * nalgebra::Point3::from(trace.object_centroid);
    [c.x, c.y]
}

fn yaw_tick(from: [f64; 2], yaw: f64, length: f64) -> [[f64; 2]; 2] {
    [
        from,
        [from[0] + length * yaw.cos(), from[1] + length * yaw.sin()],
    ]
}

/// The particles as points (opacity by weight relative to the heaviest)
/// and their yaw ticks.
fn particle_layers(
    trace: &TrialTrace,
    sample: &ParticleSample,
    label: &str,
    colour: &str,
) -> [Layer; 2] {
    let centres: Vec<[f64; 2]> = sample.poses.iter().map(|p| centre(trace, p)).collect();
    let heaviest = sample.weights.iter().copied().fold(0.0, f64::max);
    let opacity = sample
        .weights
        .iter()
        .map(|w| {
            if heaviest > 0.0 {
                0.15 + 0.85 * w / heaviest
            } else {
                1.0
            }
        })
        .collect();
    let ticks = sample
        .poses
        .iter()
        .zip(&centres)
        .map(|(p, c)| yaw_tick(*c, p.yaw(), YAW_TICK_M))
        .collect();
    [
        Layer::new(
            label,
            colour,
            Mark::Points {
                points: centres,
                radius: 2.2,
                shape: Shape::Circle,
                opacity,
            },
        ),
        Layer::new(
            "",
            colour,
            Mark::Segments {
                segments: ticks,
                width: 0.6,
                arrows: false,
            },
        ),
    ]
}

/// The map's ranges: the belief (before and after), the hypotheses and the
/// truth, with a margin; the paths are clipped to it.
fn map_ranges(trace: &TrialTrace, iteration: &IterationTrace) -> (Range, Range) {
    let mut points: Vec<[f64; 2]> = iteration
        .particles_before
        .poses
        .iter()
        .chain(iteration.particles_after.iter().flat_map(|s| &s.poses))
        .chain(&iteration.hypotheses)
        .chain(trace.scoring.iter().map(|s| &s.true_pose))
        .map(|p| centre(trace, p))
        .collect();
    points.extend(iteration.contacts.iter().map(|c| [c.point[0], c.point[1]]));
    points.retain(|p| p[0].is_finite() && p[1].is_finite());
    let bound = |axis: usize| {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[axis]), h.max(p[axis]))
            });
        if lo.is_finite() {
            Range {
                lo: lo - MAP_MARGIN_M,
                hi: hi + MAP_MARGIN_M,
            }
        } else {
            Range { lo: 0.0, hi: 1.0 }
        }
    };
    (bound(0), bound(1))
}

fn iteration_panel(trace: &TrialTrace, strategy: &str, k: usize, it: &IterationTrace) -> Panel {
    let (x_range, y_range) = map_ranges(trace, it);
    let mut layers = Vec::new();
    if k == 0 && !trace.cloud.is_empty() {
        let stride = trace.cloud.len().div_ceil(CLOUD_POINTS);
        layers.push(Layer::new(
            "camera cloud",
            "#c7c7c7",
            Mark::Points {
                points: trace
                    .cloud
                    .iter()
                    .step_by(stride)
                    .map(|p| [p[0], p[1]])
                    .collect(),
                radius: 0.8,
                shape: Shape::Circle,
                opacity: Vec::new(),
            },
        ));
    }
    layers.extend(particle_layers(
        trace,
        &it.particles_before,
        "particles before",
        "#1f77b4",
    ));
    if let Some(after) = &it.particles_after {
        layers.extend(particle_layers(trace, after, "particles after", "#ff7f0e"));
    }
    for (path, dashed) in [(&it.planned, true), (&it.executed, false)] {
        let Some(path) = path else { continue };
        for (l, positions) in path.link_positions.iter().enumerate() {
            let label = match (dashed, trace.links.get(l)) {
                (false, Some(link)) => link.chain.clone(),
                _ => String::new(),
            };
            layers.push(Layer::new(
                label,
                LINK_COLOURS[l % LINK_COLOURS.len()],
                Mark::Line {
                    points: positions.iter().map(|p| [p[0], p[1]]).collect(),
                    width: if dashed { 0.8 } else { 1.4 },
                    dashed,
                },
            ));
        }
    }
    let hypotheses: Vec<[f64; 2]> = it.hypotheses.iter().map(|p| centre(trace, p)).collect();
    layers.push(Layer::new(
        "hypotheses",
        "#000000",
        Mark::Points {
            points: hypotheses.clone(),
            radius: 4.0,
            shape: Shape::Ring,
            opacity: Vec::new(),
        },
    ));
    if let Some(goal) = it.goal_hypothesis.and_then(|g| hypotheses.get(g - 1)) {
        layers.push(Layer::new(
            "goal",
            "#000000",
            Mark::Points {
                points: vec![*goal],
                radius: 3.0,
                shape: Shape::Square,
                opacity: Vec::new(),
            },
        ));
    }
    if let Some(scoring) = &trace.scoring {
        let truth = centre(trace, &scoring.true_pose);
        layers.push(Layer::new(
            "truth (scoring)",
            "#2ca02c",
            Mark::Points {
                points: vec![truth],
                radius: 6.0,
                shape: Shape::Cross,
                opacity: Vec::new(),
            },
        ));
        layers.push(Layer::new(
            "",
            "#2ca02c",
            Mark::Segments {
                segments: vec![yaw_tick(truth, scoring.true_pose.yaw(), 2.0 * YAW_TICK_M)],
                width: 2.0,
                arrows: true,
            },
        ));
    }
    if !it.contacts.is_empty() {
        for (label, colour, with_object) in [
            ("contacts (object)", "#d62728", true),
            ("contacts (table)", "#8c564b", false),
        ] {
            let contacts: Vec<_> = it
                .contacts
                .iter()
                .filter(|c| c.with_object == with_object)
                .collect();
            if contacts.is_empty() {
                continue;
            }
            layers.push(Layer::new(
                label,
                colour,
                Mark::Points {
                    points: contacts.iter().map(|c| [c.point[0], c.point[1]]).collect(),
                    radius: 3.0,
                    shape: Shape::Circle,
                    opacity: Vec::new(),
                },
            ));
            // The normal points into the object: the arrow ends at the
            // contact.
            layers.push(Layer::new(
                "",
                colour,
                Mark::Segments {
                    segments: contacts
                        .iter()
                        .map(|c| {
                            let to = [c.point[0], c.point[1]];
                            [
                                [
                                    to[0] - NORMAL_ARROW_M * c.normal[0],
                                    to[1] - NORMAL_ARROW_M * c.normal[1],
                                ],
                                to,
                            ]
                        })
                        .collect(),
                    width: 1.2,
                    arrows: true,
                },
            ));
        }
    }
    Panel {
        title: iteration_title(strategy, k + 1),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        x_range: Some(x_range),
        y_range: Some(y_range),
        equal_aspect: true,
        layers,
    }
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
            report.scenario,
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
