//! How much the approach decides a first attempt: for the first trials of
//! a study, plans to the same goal `p1` several times from the fitted
//! belief (the random stream moves on between plans, so each has its own
//! local roadmaps) and prints each plan's approach survival, the expected
//! success with the grasp model divided by the grasp model alone
//! (`palpate::expected_success`). The measurement behind `regrasp-esp`
//! (docs/information.md).
//!
//! `cargo run --release -p palpate --example approach_variety -- [STUDY_SEED] [TRIALS] [PLANS]`
//! (defaults: 6, the development set; 16 trials; 6 plans).

use std::path::Path;

use palpate::expected_success::SuccessModel;
use palpate::scenario::{Scenario, ScenarioOverride};
use palpate::trial::initial_belief;
use palpate::world::World;
use palpate_geometry::rng::{derive_seed, seeded_rng};
use palpate_planner::reach::ReachOutcome;

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("arguments are whole numbers"))
        .collect();
    let study_seed = args.first().copied().unwrap_or(6);
    let trials = args.get(1).copied().unwrap_or(16) as usize;
    let plans = args.get(2).copied().unwrap_or(6);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug_study.toml");
    let seed_override: ScenarioOverride = format!("study.seed={study_seed}")
        .parse()
        .expect("a valid override");
    let scenario =
        Scenario::load_with_overrides(&path, &[seed_override]).expect("the study scenario loads");
    let world = World::from_scenario(scenario).expect("its world builds");
    let scenario = world.scenario();
    for index in 0..trials.min(scenario.trials.len()) {
        // The setup's random stream, as `palpate::trial` derives it.
        let trial_seed = derive_seed(scenario.seed, scenario.trials[index].seed);
        let mut rng = seeded_rng(derive_seed(trial_seed, 0));
        let testbed = world.new_testbed().expect("a testbed");
        let Ok((belief, _)) = initial_belief(&world, &testbed, index, &mut rng) else {
            println!("trial {}: setup failed", index + 1);
            continue;
        };
        let hypotheses = belief.hypotheses(scenario.belief.hypotheses, &scenario.belief, &mut rng);
        let model = SuccessModel::new(&world, &belief, &mut rng).expect("a sample");
        let mut planner = world.new_planner().expect("a planner");
        let query = world.reach_query(
            world.start().to_vec(),
            hypotheses[0],
            hypotheses[1..].iter().copied(),
            belief.covariance_diagonal(),
        );
        let capture = model.capture_value(&hypotheses[0]);
        let survival: Vec<String> = (0..plans)
            .filter_map(|k| {
                let environment = world.environment(hypotheses[0]);
                match planner.plan(&query, &environment, &mut seeded_rng(100 + k)) {
                    Ok(ReachOutcome::Planned(plan)) => {
                        let value = model.capture_plan_value(&plan, &hypotheses[0]).ok()?;
                        Some(format!("{:.3}", value / capture.max(1e-12)))
                    }
                    _ => None,
                }
            })
            .collect();
        println!(
            "trial {}: grasp model at p1 {capture:.3}, approach survival per plan [{}]",
            index + 1,
            survival.join(", ")
        );
    }
}
