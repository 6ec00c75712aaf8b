//! Traces and their figures on the reduced setup:
//! `palpate trials --trace DIR` writes one trace per trial that reads back
//! as what was written; tracing changes no record (the traced run's records
//! are the untraced ones, timings aside); the trace holds what the record
//! says happened (iterations, contacts, cloud size, hypotheses); `palpate
//! plot` draws a trace as one Fig. 4-like panel per strategy run and
//! iteration and a report as its three panels, well-formed SVG with the
//! expected panels and point counts; a malformed trace is refused with a
//! message naming the file and the field (exit 2).

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use palpate::plot::{CLOUD_POINTS, REPORT_PANELS, iteration_title};
use palpate::report::{Setup, TrialsReport};
use palpate::study::trace_file;
use palpate::trace::{TRACE_FORMAT_VERSION, TRACE_PARTICLES, TrialTrace};
use palpate::trial::run_trial;
use palpate::world::World;
use palpate_cli::Outcome;
use palpate_cli::plot::{PlotArgs, run as plot};
use palpate_cli::trials::{TrialsArgs, run};
use palpate_tests::{REDUCED_PARTICLES, reduced_table, scenario_from_table, write_scenario};

/// A panel as an XML parser reads it: its title, its ranges
/// (`data-x-range`, `data-y-range`) and its layers' labels and mark counts.
struct Drawn {
    title: String,
    ranges: (String, String),
    layers: Vec<(String, usize)>,
}

/// The panels of an SVG (which must be well-formed).
fn panels(svg: &Path) -> Vec<Drawn> {
    let text = std::fs::read_to_string(svg).expect("the SVG was written");
    let mut panels: Vec<Drawn> = Vec::new();
    let mut root = None;
    for event in xml::reader::EventReader::from_str(&text) {
        let event = event.unwrap_or_else(|e| panic!("{}: not XML: {e}", svg.display()));
        if let xml::reader::XmlEvent::StartElement {
            name, attributes, ..
        } = event
        {
            root.get_or_insert_with(|| name.local_name.clone());
            let attr = |key: &str| {
                attributes
                    .iter()
                    .find(|a| a.name.local_name == key)
                    .map(|a| a.value.clone())
                    .unwrap_or_default()
            };
            match (name.local_name.as_str(), attr("class").as_str()) {
                ("g", "panel") => panels.push(Drawn {
                    title: attr("data-title"),
                    ranges: (attr("data-x-range"), attr("data-y-range")),
                    layers: Vec::new(),
                }),
                ("g", "layer") => {
                    let count = attr("data-count").parse().expect("a count");
                    panels
                        .last_mut()
                        .expect("a layer is in a panel")
                        .layers
                        .push((attr("data-label"), count));
                }
                _ => {}
            }
        }
    }
    assert_eq!(root.as_deref(), Some("svg"), "{}", svg.display());
    panels
}

fn count(layers: &[(String, usize)], label: &str) -> Option<usize> {
    layers.iter().find(|(l, _)| l == label).map(|(_, n)| *n)
}

fn plot_to(input: &Path, out: PathBuf) -> PathBuf {
    let args = PlotArgs {
        input: input.to_path_buf(),
        out: out.clone(),
        strategies: Vec::new(),
    };
    let (_, outcome) = plot(&args).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(outcome, Outcome::Ok);
    out
}

#[test]
fn traces_read_back_change_nothing_and_plot() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("trace");
    let _ = std::fs::remove_dir_all(&dir);
    let table = reduced_table(2, 2);
    let scenario = write_scenario(&table, &dir, "reduced.toml");
    let traces = dir.join("traces");
    let args = TrialsArgs {
        seed: Some(11),
        out: Some(dir.join("report.json")),
        trace: Some(traces.clone()),
        ..TrialsArgs::for_scenario(&scenario)
    };
    let (_, outcome) = run(&args, &AtomicBool::new(false)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(outcome, Outcome::Ok);
    let text = std::fs::read_to_string(dir.join("report.json")).expect("the report");
    let report: TrialsReport = serde_json::from_str(&text).expect("a report");

    let world = World::from_scenario(
        scenario_from_table(&table, &scenario).unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    for record in &report.trials {
        // Tracing observes only: the untraced trial gives the same record.
        let alone = run_trial(
            &world,
            &palpate_tests::scenario_strategies(world.scenario()),
            record.index - 1,
            11,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(alone.without_timings(), record.clone().without_timings());

        let path = trace_file(&traces, record.index);
        let trace = TrialTrace::read(&path).unwrap_or_else(|e| panic!("{e}"));
        // What was read is what was written, bit for bit.
        let rewritten = dir.join("rewritten.json");
        trace.write(&rewritten).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            std::fs::read(&rewritten).expect("rewritten"),
            std::fs::read(&path).expect("written")
        );
        assert_eq!(
            TrialTrace::read(&rewritten).unwrap_or_else(|e| panic!("{e}")),
            trace
        );

        assert_eq!(trace.format_version, TRACE_FORMAT_VERSION);
        assert_eq!((trace.trial, trace.seed), (record.index, 11));
        let Setup::Fitted { cloud_points, .. } = record.setup else {
            panic!("trial {} set up", record.index)
        };
        assert_eq!(trace.cloud.len(), cloud_points);
        assert!(trace.scoring.is_some(), "the truth, for scoring");
        assert_eq!(trace.strategies.len(), record.strategies.len());
        for (run, traced) in record.strategies.iter().zip(&trace.strategies) {
            assert_eq!(run.strategy, traced.strategy);
            assert_eq!(run.iterations.len(), traced.iterations.len());
            for (it, t) in run.iterations.iter().zip(&traced.iterations) {
                assert_eq!(it.contacts, t.contacts);
                assert_eq!(it.goal_hypothesis, t.goal_hypothesis);
                assert_eq!(it.update.is_some(), t.particles_after.is_some());
                let kept = TRACE_PARTICLES.min(REDUCED_PARTICLES as usize);
                assert_eq!(t.particles_before.poses.len(), kept);
                assert_eq!(t.particles_before.weights.len(), kept);
                assert_eq!(t.hypotheses.len(), world.scenario().belief.hypotheses);
                if let (Some(plan), Some(planned), Some(executed)) =
                    (&it.plan, &t.planned, &t.executed)
                {
                    let last = planned.times_secs.last().expect("a trajectory");
                    assert!((last - planned.times_secs[0] - plan.duration_secs).abs() < 1e-9);
                    assert_eq!(planned.link_positions.len(), trace.links.len());
                    for positions in &executed.link_positions {
                        assert_eq!(positions.len(), executed.configurations.len());
                    }
                } else {
                    assert!(it.plan.is_none() && t.planned.is_none());
                }
            }
        }

        let svg = plot_to(&path, dir.join(format!("trial-{}.svg", record.index)));
        let drawn = panels(&svg);
        let iterations: Vec<_> = trace
            .strategies
            .iter()
            .flat_map(|s| {
                s.iterations
                    .iter()
                    .enumerate()
                    .map(|(k, it)| (&s.strategy, k + 1, it))
            })
            .collect();
        let titles: Vec<String> = drawn.iter().map(|d| d.title.clone()).collect();
        let expected: Vec<String> = iterations
            .iter()
            .map(|(strategy, k, it)| iteration_title(strategy, *k, it))
            .collect();
        assert_eq!(titles, expected);
        // One frame for every panel, so that the belief's shrinking shows.
        assert!(
            drawn
                .iter()
                .all(|d| d.ranges == drawn[0].ranges && !d.ranges.0.is_empty())
        );
        assert!(!trace.object_hull.is_empty(), "the object's hull");
        for (d, ((_, _, it), (record_it, title))) in drawn.iter().zip(
            iterations.iter().zip(
                record
                    .strategies
                    .iter()
                    .flat_map(|s| &s.iterations)
                    .zip(&titles),
            ),
        ) {
            let layers = &d.layers;
            // The title says what happened and the goal's error.
            assert_eq!(it.outcome.as_ref(), Some(&record_it.outcome));
            assert_eq!(it.goal_error, record_it.scoring.goal_error);
            if let Some(error) = record_it.scoring.goal_error {
                assert!(
                    title.ends_with(&format!("goal error {:.1} cm", 100.0 * error.linear_m)),
                    "{title}"
                );
            }
            assert_eq!(
                count(layers, "particles before"),
                Some(it.particles_before.poses.len())
            );
            assert_eq!(
                count(layers, "particles after"),
                it.particles_after.as_ref().map(|s| s.poses.len())
            );
            // The touch's weights of the particles before, with an update.
            assert_eq!(
                it.touch_weights.as_ref().map(Vec::len),
                it.particles_after
                    .as_ref()
                    .map(|_| it.particles_before.poses.len())
            );
            assert_eq!(count(layers, "hypotheses"), Some(it.hypotheses.len()));
            assert_eq!(count(layers, "truth (scoring)"), Some(1));
            // One outline of the object at the truth and at the goal, one
            // of each of the hand's links at the goal.
            assert_eq!(count(layers, "object at the truth"), Some(1));
            if it.planned.is_some() {
                assert!(it.hand_at_goal.len() > 1, "the palm and the fingers");
                assert_eq!(
                    count(layers, "hand at the goal"),
                    Some(it.hand_at_goal.len())
                );
                assert_eq!(count(layers, "object at the goal"), Some(1));
            }
            let object_contacts = it.contacts.iter().filter(|c| c.with_object).count();
            assert_eq!(
                count(layers, "contacts (object)").unwrap_or(0),
                object_contacts
            );
        }
        let first = &drawn[0].layers;
        let stride = cloud_points.div_ceil(CLOUD_POINTS);
        assert_eq!(
            count(first, "camera cloud"),
            Some(cloud_points.div_ceil(stride))
        );
    }

    let svg = plot_to(&dir.join("report.json"), dir.join("report.svg"));
    let drawn = panels(&svg);
    let titles: Vec<&str> = drawn.iter().map(|d| d.title.as_str()).collect();
    assert_eq!(titles, REPORT_PANELS);
    for Drawn { layers, .. } in &drawn {
        for strategy in &report.strategies {
            assert!(
                count(layers, strategy).is_some(),
                "{strategy} in {layers:?}"
            );
        }
    }
    // A bar per strategy and number of iterations seen.
    for strategy in &report.strategies {
        let mut seen: Vec<usize> = report
            .trials
            .iter()
            .filter_map(|t| t.strategy(strategy).map(|s| s.iteration_count()))
            .collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(count(&drawn[1].layers, strategy), Some(seen.len()));
    }
}

#[test]
fn a_malformed_trace_is_refused_naming_the_file_and_the_field() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("trace_malformed");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a directory");
    let cases = [
        (
            "field.json",
            r#"{"format": "palpate-trace", "format_version": 1, "scenario": "s", "trial": "one"}"#,
            &["field.json", "trial"][..],
        ),
        (
            "version.json",
            r#"{"format": "palpate-trace", "format_version": 99}"#,
            &["version.json", "format_version"][..],
        ),
        (
            "neither.json",
            r#"{"x": 1}"#,
            &["neither.json", "format"][..],
        ),
        ("text.json", "not json", &["text.json", "not JSON"][..]),
    ];
    for (name, text, parts) in cases {
        let input = dir.join(name);
        std::fs::write(&input, text).expect("write");
        let out = dir.join(format!("{name}.svg"));
        let error = plot(&PlotArgs {
            input,
            out: out.clone(),
            strategies: Vec::new(),
        })
        .expect_err("refused");
        assert_eq!(error.exit_code(), 2);
        let message = error.to_string();
        for part in parts {
            assert!(message.contains(part), "`{part}` not in: {message}");
        }
        assert!(!out.exists(), "nothing drawn for {name}");
    }
}
