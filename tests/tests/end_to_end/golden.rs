//! The golden record: trial 1 of the shipped scenario on the reduced setup,
//! as `palpate trial 1` prints it with the wall-clock plan times zeroed, is
//! committed in `tests/golden/trial-1.json` and compared exactly, so that a
//! change in results shows in review as a change of that file
//! (docs/records.md, "The golden record").
//!
//! When the results change on purpose, regenerate it and commit the diff:
//!
//!     PALPATE_UPDATE_GOLDEN=1 cargo nextest run -p palpate_tests golden

use std::path::PathBuf;

use palpate::report::TrialRecord;
use palpate_cli::package_path::PackagePathArgs;
use palpate_cli::trial::{TrialArgs, run};
use palpate_tests::{
    REDUCED_GLOBAL_MAX_NODES, REDUCED_GLOBAL_NODES, REDUCED_LOCAL_NODES, REDUCED_PARTICLES,
    reference_scenario_path,
};
use serde_json::Value;

/// Set to rewrite the golden file instead of comparing with it.
const UPDATE: &str = "PALPATE_UPDATE_GOLDEN";
/// How to regenerate the file, for the failure message.
const REGENERATE: &str = "PALPATE_UPDATE_GOLDEN=1 cargo nextest run -p palpate_tests golden";
/// Differences listed in a failure, the shallowest first (the count says
/// how many more).
const SHOWN: usize = 12;

fn golden_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden/trial-1.json")
}

/// The `--set` overrides of the golden setup: the reduced setup of the
/// other end-to-end tests (`palpate_tests::reduced_table`) with at most
/// three iterations, every shipped strategy, and a
/// wall-clock safety net far above a plan's time so that no plan depends on
/// the machine's speed (the deterministic budgets still bound each plan).
fn overrides() -> Vec<String> {
    vec![
        "max_iterations=3".into(),
        format!(
            "strategies=[{}]",
            palpate::strategies::Registry::shipped()
                .names()
                .map(|s| format!("\"{s}\""))
                .collect::<Vec<_>>()
                .join(",")
        ),
        format!("belief.particles={REDUCED_PARTICLES}"),
        format!("planner.global_nodes={REDUCED_GLOBAL_NODES}"),
        format!("planner.global_max_nodes={REDUCED_GLOBAL_MAX_NODES}"),
        format!("planner.local_nodes={REDUCED_LOCAL_NODES}"),
        "planner.deadline_secs=600".into(),
    ]
}

/// Trial 1's record through `palpate trial`, timings zeroed, pretty JSON
/// with a final newline.
fn record_now() -> String {
    let args = TrialArgs {
        scenario: reference_scenario_path(),
        overrides: overrides()
            .iter()
            .map(|o| o.parse().unwrap_or_else(|e| panic!("{e}")))
            .collect(),
        packages: PackagePathArgs::default(),
        seed: None,
        trace: None,
        trial: "1".into(),
    };
    let (json, _) = run(&args).unwrap_or_else(|e| panic!("{e}"));
    let record: TrialRecord = serde_json::from_str(&json).expect("palpate trial prints a record");
    let mut text = serde_json::to_string_pretty(&record.without_timings()).expect("serialises");
    text.push('\n');
    text
}

/// Where `a` and `b` differ: one line per differing leaf (or length, or
/// key present on one side only), named by its path in the record.
fn differences(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (key, va) in x {
                let p = format!("{path}.{key}");
                match y.get(key) {
                    Some(vb) => differences(&p, va, vb, out),
                    None => out.push(format!("{p}: golden {}, now absent", short(va))),
                }
            }
            for (key, vb) in y.iter().filter(|(k, _)| !x.contains_key(*k)) {
                out.push(format!("{path}.{key}: golden absent, now {}", short(vb)));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                // A strategy's record is named too: `strategies[1 regrasp]`.
                let p = match va.get("strategy").and_then(Value::as_str) {
                    Some(name) => format!("{path}[{i} {name}]"),
                    None => format!("{path}[{i}]"),
                };
                differences(&p, va, vb, out);
            }
            if x.len() != y.len() {
                out.push(format!(
                    "{path}: golden {} elements, now {}",
                    x.len(),
                    y.len()
                ));
            }
        }
        _ if a != b => out.push(format!("{path}: golden {}, now {}", short(a), short(b))),
        _ => {}
    }
}

/// A value as compact JSON, cut to a line.
fn short(v: &Value) -> String {
    let text = v.to_string();
    match text.char_indices().nth(80) {
        Some((cut, _)) => format!("{}...", &text[..cut]),
        None => text,
    }
}

#[test]
fn trial_1_matches_the_golden_record() {
    let now = record_now();
    let path = golden_path();
    if std::env::var_os(UPDATE).is_some() {
        std::fs::create_dir_all(path.parent().expect("a directory")).expect("mkdir");
        std::fs::write(&path, &now).expect("the golden record can be written");
        eprintln!("wrote {}", path.display());
        return;
    }
    let golden = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; write it with {REGENERATE}", path.display()));
    if golden == now {
        return;
    }
    let parse = |text: &str| -> Value { serde_json::from_str(text).expect("a record is JSON") };
    let mut found = Vec::new();
    differences("record", &parse(&golden), &parse(&now), &mut found);
    if found.is_empty() {
        found.push("the same values, written differently".into());
    }
    // The shallowest first: a strategy's end or quality before its contacts.
    found.sort_by_key(|d| {
        d.split(':')
            .next()
            .map_or(0, |p| p.matches(['.', '[']).count())
    });
    let more = found.len().saturating_sub(SHOWN);
    found.truncate(SHOWN);
    panic!(
        "trial 1's record differs from {} (the setup: palpate trial 1 --set {}), \
         the shallowest fields first:\n  {}{}\n\
         If the change is intended, regenerate the file and commit it with the change:\n    {REGENERATE}",
        path.display(),
        overrides().join(" --set "),
        found.join("\n  "),
        if more > 0 {
            format!("\n  ... and {more} more")
        } else {
            String::new()
        },
    );
}

#[test]
fn differences_name_their_paths() {
    let a: Value = serde_json::json!({"x": [1, {"y": 0.5, "strategy": "s"}], "gone": 1});
    let b: Value = serde_json::json!({"x": [1, {"y": 0.25, "strategy": "s"}, 3], "new": "s"});
    let mut found = Vec::new();
    differences("record", &a, &b, &mut found);
    assert_eq!(
        found,
        [
            "record.gone: golden 1, now absent",
            "record.x[1 s].y: golden 0.5, now 0.25",
            "record.x: golden 2 elements, now 3",
            "record.new: golden absent, now \"s\"",
        ]
    );
}
