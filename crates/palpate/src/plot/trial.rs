//! The figure of a trial's trace: one panel per strategy run and iteration,
//! like the paper's Fig. 4, all on one frame of the table plane, each
//! titled with what happened.

use palpate_plot::{Figure, Layer, LegendPlace, Mark, Panel, Shape};

use super::label::{iteration_title, scenario_name};
use super::map::{
    centre, goal_pose, hand_outline, object_outline, opacity_by_weight, shared_frame,
};
use crate::trace::{IterationTrace, ParticleSample, TracePose, TrialTrace};

/// One colour per traced link: the palm, then the fingertips.
const LINK_COLOURS: [&str; 5] = ["#444444", "#9467bd", "#8c564b", "#e377c2", "#17becf"];
/// Length of a particle's yaw tick on the map (m).
const YAW_TICK_M: f64 = 0.012;
/// Length of a contact's normal arrow on the map (m).
const NORMAL_ARROW_M: f64 = 0.025;
/// Most cloud points drawn on a map (every n-th point of the cloud).
pub const CLOUD_POINTS: usize = 2_000;
/// The truth's colour (the outline, the cross, the yaw arrow).
const TRUTH: &str = "#2ca02c";
/// The hand's colour.
const HAND: &str = "#bcbd22";

/// The figure of a trace: a panel per iteration of each strategy run named
/// in `strategies` (all when empty), three to a row, on one frame.
#[must_use]
pub fn trace_figure(trace: &TrialTrace, strategies: &[String]) -> Figure {
    let mut figure = Figure::new(
        format!(
            "trial {} of {} (seed {}): the belief on the table plane, iteration by iteration",
            trace.trial,
            scenario_name(&trace.scenario),
            trace.seed
        ),
        3,
    );
    figure.panel_width = 460.0;
    figure.panel_height = 400.0;
    figure.legend = LegendPlace::Above;
    let runs: Vec<_> = trace
        .strategies
        .iter()
        .filter(|run| strategies.is_empty() || strategies.contains(&run.strategy))
        .collect();
    let frame = shared_frame(trace, runs.iter().flat_map(|run| &run.iterations));
    for run in runs {
        for (k, iteration) in run.iterations.iter().enumerate() {
            let mut panel = iteration_panel(trace, k == 0, iteration);
            panel.title = iteration_title(&run.strategy, k + 1, iteration);
            (panel.x_range, panel.y_range) = (Some(frame.0), Some(frame.1));
            figure.panels.push(panel);
        }
    }
    figure
}

fn yaw_tick(from: [f64; 2], yaw: f64, length: f64) -> [[f64; 2]; 2] {
    [
        from,
        [from[0] + length * yaw.cos(), from[1] + length * yaw.sin()],
    ]
}

/// The particles as points, their opacity by `weights` (scaled to their
/// range), and their yaw ticks.
fn particle_layers(
    trace: &TrialTrace,
    sample: &ParticleSample,
    weights: &[f64],
    label: &str,
    colour: &str,
) -> [Layer; 2] {
    let centres: Vec<[f64; 2]> = sample.poses.iter().map(|p| centre(trace, p)).collect();
    let opacity = opacity_by_weight(weights);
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
                opacity: opacity.clone(),
            },
        ),
        Layer::new(
            "",
            colour,
            Mark::Segments {
                segments: ticks,
                width: 0.6,
                arrows: false,
                opacity,
            },
        ),
    ]
}

fn outline(
    label: &str,
    colour: &str,
    outlines: Vec<Vec<[f64; 2]>>,
    dashed: bool,
    fill: f64,
) -> Layer {
    Layer::new(
        label,
        colour,
        Mark::Polygons {
            outlines,
            width: if dashed { 1.2 } else { 1.6 },
            dashed,
            fill_opacity: fill,
        },
    )
}

fn cloud_layer(trace: &TrialTrace) -> Layer {
    let stride = trace.cloud.len().div_ceil(CLOUD_POINTS).max(1);
    Layer::new(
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
    )
}

/// The outlines under everything else: the object at the truth, the hand
/// at the goal, the object at the goal.
fn outline_layers(
    trace: &TrialTrace,
    it: &IterationTrace,
    truth: Option<&TracePose>,
) -> Vec<Layer> {
    let mut layers = Vec::new();
    if let Some(truth) = truth {
        let vertices = object_outline(trace, truth);
        if !vertices.is_empty() {
            layers.push(outline(
                "object at the truth",
                TRUTH,
                vec![vertices],
                false,
                0.12,
            ));
        }
    }
    let hand = hand_outline(it);
    if !hand.is_empty() {
        layers.push(outline("hand at the goal", HAND, hand, false, 0.15));
    }
    if let Some(goal) = goal_pose(it) {
        let vertices = object_outline(trace, goal);
        if !vertices.is_empty() {
            layers.push(outline(
                "object at the goal",
                "#000000",
                vec![vertices],
                true,
                0.0,
            ));
        }
    }
    layers
}

/// The planned (dashed) and executed (solid, labelled by chain) paths of
/// the palm and the fingertips.
fn path_layers(trace: &TrialTrace, it: &IterationTrace) -> Vec<Layer> {
    let mut layers = Vec::new();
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
    layers
}

/// The contacts (object, table) as dots with an arrow along the normal
/// ending at the contact (the normal points into the touched body).
fn contact_layers(it: &IterationTrace) -> Vec<Layer> {
    let mut layers = Vec::new();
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
        layers.push(Layer::new(
            "",
            colour,
            Mark::Segments {
                segments: contacts
                    .iter()
                    .map(|c| {
                        let to = [c.point[0], c.point[1]];
                        let from = [
                            to[0] - NORMAL_ARROW_M * c.normal[0],
                            to[1] - NORMAL_ARROW_M * c.normal[1],
                        ];
                        [from, to]
                    })
                    .collect(),
                width: 1.2,
                arrows: true,
                opacity: Vec::new(),
            },
        ));
    }
    layers
}

/// The panel of one iteration (its title and frame set by the caller); the
/// camera's cloud in a run's first panel.
fn iteration_panel(trace: &TrialTrace, first: bool, it: &IterationTrace) -> Panel {
    let truth = trace.scoring.as_ref().map(|s| &s.true_pose);
    let mut layers = Vec::new();
    if first && !trace.cloud.is_empty() {
        layers.push(cloud_layer(trace));
    }
    layers.extend(outline_layers(trace, it, truth));
    // The belief after the update underneath, so that the particles before
    // it the touch weighed heaviest (most of them where the update moved
    // the belief) show on top; before the update, each particle is shaded
    // by the weight the touch gave it (its own weight without an update).
    if let Some(after) = &it.particles_after {
        layers.extend(particle_layers(
            trace,
            after,
            &after.weights,
            "particles after",
            "#ff7f0e",
        ));
    }
    let before_weights = it
        .touch_weights
        .as_deref()
        .unwrap_or(&it.particles_before.weights);
    layers.extend(particle_layers(
        trace,
        &it.particles_before,
        before_weights,
        "particles before",
        "#1f77b4",
    ));
    layers.extend(path_layers(trace, it));
    let hypotheses: Vec<[f64; 2]> = it.hypotheses.iter().map(|p| centre(trace, p)).collect();
    layers.push(Layer::new(
        "hypotheses",
        "#000000",
        Mark::Points {
            points: hypotheses,
            radius: 4.0,
            shape: Shape::Ring,
            opacity: Vec::new(),
        },
    ));
    if let Some(goal) = goal_pose(it) {
        layers.push(Layer::new(
            "goal",
            "#000000",
            Mark::Points {
                points: vec![centre(trace, goal)],
                radius: 3.0,
                shape: Shape::Square,
                opacity: Vec::new(),
            },
        ));
    }
    if let Some(truth) = truth {
        let at = centre(trace, truth);
        layers.push(Layer::new(
            "truth (scoring)",
            TRUTH,
            Mark::Points {
                points: vec![at],
                radius: 6.0,
                shape: Shape::Cross,
                opacity: Vec::new(),
            },
        ));
        layers.push(Layer::new(
            "",
            TRUTH,
            Mark::Segments {
                segments: vec![yaw_tick(at, truth.yaw(), 2.0 * YAW_TICK_M)],
                width: 2.0,
                arrows: true,
                opacity: Vec::new(),
            },
        ));
    }
    layers.extend(contact_layers(it));
    Panel {
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        equal_aspect: true,
        layers,
        ..Panel::default()
    }
}
