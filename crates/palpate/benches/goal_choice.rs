//! What choosing a goal costs per iteration, from the belief of Table I's
//! trial 1 on the shipped scenario, each from a fresh planner, through the
//! goal choices themselves (`palpate::strategies`):
//! - `plain`: the most likely goal with the plain cost (ReGrasp's
//!   iteration);
//! - `information_gain`: the same with the paper's J (ReGrasp+IG's);
//! - `touch_risk`: the same pricing the touch risk (`regrasp-tr`'s before
//!   a touch);
//! - `touch_risk_capture`: the capture ranking of the pool and one plan
//!   pricing the touch risk (`regrasp-tr`'s after a touch);
//! - `capture_3`: the capture ranking, three plans and the expected
//!   success of each (a capture choice that weighs several plans).
//!
//! The belief is the fitted one (before any touch), whose plans and
//! scorings cost what they cost after one.
//!
//! `cargo bench -p palpate --bench goal_choice`

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate::scenario::Scenario;
use palpate::strategies::{ChoiceContext, CostTerm, Decision, GoalChoice};
use palpate::trial::initial_belief;
use palpate::world::World;
use palpate_geometry::rng::seeded_rng;

fn goal_choice(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
    let scenario = Scenario::load(&path).expect("the shipped scenario loads");
    let world = World::from_scenario(scenario).expect("its world builds");
    let testbed = world.new_testbed().expect("its testbed builds");
    let (belief, _) =
        initial_belief(&world, &testbed, 0, &mut seeded_rng(1)).expect("trial 1 fits");
    let params = &world.scenario().belief;
    let hypotheses = belief.hypotheses(params.hypotheses, params, &mut seeded_rng(2));
    let mut group = c.benchmark_group("goal_choice");
    group.sample_size(10);
    let cases = [
        ("plain", GoalChoice::MostLikely, CostTerm::Plain),
        (
            "information_gain",
            GoalChoice::MostLikely,
            CostTerm::InformationGain,
        ),
        ("touch_risk", GoalChoice::MostLikely, CostTerm::TouchRisk),
        (
            "touch_risk_capture",
            GoalChoice::BestCapture { plans: 1 },
            CostTerm::TouchRisk,
        ),
        (
            "capture_3",
            GoalChoice::BestCapture { plans: 3 },
            CostTerm::Plain,
        ),
    ];
    let mut seed = 0;
    for (name, choice, cost) in cases {
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                let mut planner = world.new_planner().expect("a planner");
                let mut rng = seeded_rng(seed);
                let mut ctx = ChoiceContext {
                    world: &world,
                    belief: &belief,
                    hypotheses: &hypotheses,
                    start: world.start(),
                    cost,
                    planner: &mut planner,
                    rng: &mut rng,
                };
                let mut decision = Decision::default();
                choice.choose(&mut ctx, &mut decision).expect("plans");
                black_box(decision.chosen.is_some())
            });
        });
    }
    group.finish();
}

criterion_group!(benches, goal_choice);
criterion_main!(benches);
