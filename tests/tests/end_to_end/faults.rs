//! Sensing faults end to end (docs/faults.md), on the reduced setup: with a
//! false contact scheduled in every guarded execution the records say which
//! stops were false, the belief stays finite, and `palpate compare` pairs
//! the faulty run with the clean one and counts the faults; reports of
//! different studies are refused. A tracked object is looked at after every
//! withdrawal, and a glued one is seen not to move.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use palpate::records::Tracking;
use palpate::report::{IterationOutcome, TrialsReport};
use palpate::tracking::MIN_TRACKED_TRANSLATION_M;
use palpate_cli::compare::{CompareArgs, EQUIVALENCE_MARGIN, run as compare};
use palpate_cli::trials::{TrialsArgs, run};
use palpate_tests::{reduced_table, set, write_scenario};

fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("faults")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("test dir");
    dir
}

/// Runs `table`'s trials with ReGrasp alone, writing `dir/name.json`.
fn study(table: toml::Table, dir: &Path, name: &str, seed: u64) -> (PathBuf, TrialsReport) {
    study_of(table, dir, name, seed, &["regrasp"])
}

/// [`study`] with these `strategies`.
fn study_of(
    mut table: toml::Table,
    dir: &Path,
    name: &str,
    seed: u64,
    strategies: &[&str],
) -> (PathBuf, TrialsReport) {
    table.insert(
        "strategies".into(),
        toml::Value::Array(strategies.iter().map(|&s| s.into()).collect()),
    );
    let scenario = write_scenario(&table, dir, &format!("{name}.toml"));
    let out = dir.join(format!("{name}.json"));
    let args = TrialsArgs {
        seed: Some(seed),
        out: Some(out.clone()),
        ..TrialsArgs::for_scenario(&scenario)
    };
    run(&args, &AtomicBool::new(false)).unwrap_or_else(|e| panic!("{e}"));
    let report =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("a report");
    (out, report)
}

#[test]
fn false_contacts_are_recorded_survived_and_counted_by_compare() {
    let dir = test_dir("false_contacts");
    let clean = reduced_table(2, 3);
    let mut faulty = clean.clone();
    let mut faults = toml::Table::new();
    faults.insert("false_contact_probability".into(), 1.0.into());
    set(&mut faulty, "testbed", "faults", faults);
    set(&mut faulty, "observation", "false_contact_probability", 0.2);
    set(
        &mut faulty,
        "observation",
        "missed_contact_probability",
        0.05,
    );

    let (clean_path, _) = study(clean, &dir, "clean", 5);
    let (faulty_path, report) = study(faulty, &dir, "faulty", 5);
    let iterations: Vec<_> = report
        .trials
        .iter()
        .flat_map(|t| &t.strategies)
        .flat_map(|s| &s.iterations)
        .collect();
    let false_stops = iterations
        .iter()
        .filter(|it| it.scoring.false_contact)
        .count();
    assert!(false_stops > 0, "a false contact in every execution");
    for it in &iterations {
        if it.scoring.false_contact {
            assert!(
                matches!(it.outcome, IterationOutcome::ContactOnApproach { .. }),
                "{:?}",
                it.outcome
            );
        }
        if let Some(u) = &it.update {
            assert!(u.ess_before.is_finite() && u.ess_before >= 1.0, "{u:?}");
            assert!(u.ess_after.is_finite() && u.ess_after >= 1.0, "{u:?}");
        }
    }

    let (text, _) = compare(&CompareArgs {
        a: clean_path.clone(),
        b: faulty_path.clone(),
        strategies: Vec::new(),
        pairs: Vec::new(),
        equivalence_margin: EQUIVALENCE_MARGIN,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("trials paired: 2"), "{text}");
    assert!(text.contains("false contacts 0,"), "A has none: {text}");
    assert!(
        text.contains(&format!("false contacts {false_stops},")),
        "B has {false_stops}: {text}"
    );

    // Another master seed draws other trials: not a pair.
    let (other_path, _) = study(reduced_table(2, 3), &dir, "other", 6);
    let err = compare(&CompareArgs {
        a: clean_path,
        b: other_path,
        strategies: Vec::new(),
        pairs: Vec::new(),
        equivalence_margin: EQUIVALENCE_MARGIN,
    })
    .expect_err("different studies");
    assert!(err.to_string().contains("different studies"), "{err}");
    let unknown = compare(&CompareArgs {
        a: faulty_path.clone(),
        b: faulty_path.clone(),
        strategies: vec!["regrasp-ig".into()],
        pairs: Vec::new(),
        equivalence_margin: EQUIVALENCE_MARGIN,
    })
    .expect_err("a strategy neither ran");
    // A report is equivalent to itself: no discordant success, every
    // paired difference zero.
    let (same, _) = compare(&CompareArgs {
        a: faulty_path.clone(),
        b: faulty_path.clone(),
        strategies: Vec::new(),
        pairs: Vec::new(),
        equivalence_margin: EQUIVALENCE_MARGIN,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(same.contains("-> equivalent"), "{same}");
    assert!(!same.contains("not shown equivalent"), "{same}");
    assert!(
        unknown.to_string().contains("--strategy regrasp-ig"),
        "{unknown}"
    );

    // One strategy of A against another of B: the single attempt of the
    // clean study against ReGrasp under faults.
    let (both_path, _) = study_of(reduced_table(2, 3), &dir, "both", 5, &["single", "regrasp"]);
    let (text, _) = compare(&CompareArgs {
        a: both_path.clone(),
        b: faulty_path.clone(),
        strategies: Vec::new(),
        pairs: vec!["single:regrasp".into()],
        equivalence_margin: EQUIVALENCE_MARGIN,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let line = text
        .lines()
        .find(|l| l.starts_with("single:regrasp"))
        .unwrap_or_else(|| panic!("a line for the pair: {text}"));
    assert!(line.contains("/2"), "{line}");
    for bad in ["regrasp", "regrasp:regrasp-ig"] {
        let err = compare(&CompareArgs {
            a: both_path.clone(),
            b: faulty_path.clone(),
            strategies: Vec::new(),
            pairs: vec![bad.into()],
            equivalence_margin: EQUIVALENCE_MARGIN,
        })
        .expect_err("a malformed or unknown pair");
        assert!(err.to_string().contains("--pair"), "{err}");
    }
}

#[test]
fn a_tracked_object_is_looked_at_after_every_withdrawal() {
    let dir = test_dir("tracking");
    let mut glued = reduced_table(3, 3);
    glued.insert("track_object".into(), true.into());
    let mut free = glued.clone();
    let mut object = toml::Table::new();
    object.insert("mode".into(), "dynamic".into());
    object.insert("mass_kg".into(), 0.35.into());
    set(&mut free, "testbed", "object", object);

    let mut tracked = 0;
    for (name, table) in [("glued", glued), ("free", free)] {
        let (_, report) = study(table, &dir, name, 5);
        for it in report
            .trials
            .iter()
            .flat_map(|t| &t.strategies)
            .flat_map(|s| &s.iterations)
        {
            assert_eq!(
                it.withdrawal.is_some(),
                it.tracking.is_some(),
                "{name}: a look after each withdrawal, none without: {it:?}"
            );
            if let Some(Tracking::Seen(motion)) = &it.tracking {
                tracked += 1;
                assert!(motion.translation_m.is_finite() && motion.rotation_rad.is_finite());
                if name == "glued" {
                    // A still mug: what the camera sees move is noise.
                    assert!(
                        motion.translation_m < MIN_TRACKED_TRANSLATION_M,
                        "{motion:?}"
                    );
                }
            }
            if name == "glued" {
                assert!(it.scoring.object_displacement.is_none(), "glued");
            }
        }
    }
    assert!(
        tracked > 0,
        "some attempt failed and was followed by a look"
    );
}
