//! What choosing a goal costs per iteration, from the belief of Table I's
//! trial 1 on the shipped scenario, each from a fresh planner:
//! - `plain`: one plan to `p1` (ReGrasp's iteration);
//! - `expected_success`: a plan to each of the `k` hypotheses and the
//!   expected success of each (`regrasp-es` after a touch);
//! - `capture`: the capture value of the `palpate::trial::CAPTURE_POOL`
//!   goals, plans to the best up to `palpate::trial::CAPTURE_PLANS` and the
//!   expected success of each (`regrasp-esc`'s and `regrasp-esp`'s
//!   iteration after a touch);
//! - `paths`: `palpate::trial::CAPTURE_PLANS` plans to `p1` and the
//!   expected success of each (`regrasp-esp`'s iteration before a touch);
//! - `touch_risk`: a draw for the touch risk and one plan to `p1` that
//!   prices it (`regrasp-tr`'s iteration before a touch);
//! - `touch_risk_capture`: the capture value of the pool's goals and one
//!   plan that prices the touch risk to the best (`regrasp-tr`'s iteration
//!   after a touch).
//!
//! The steps are those of `palpate::trial` composed from the same public
//! parts; the belief is the fitted one (before any touch), whose plans and
//! scorings cost what they cost after one.
//!
//! `cargo bench -p palpate --bench goal_choice`

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate::expected_success::{SuccessModel, draw_particles};
use palpate::scenario::Scenario;
use palpate::trial::{CAPTURE_PLANS, CAPTURE_POOL, initial_belief};
use palpate::world::World;
use palpate_belief::Belief;
use palpate_geometry::math::Pose;
use palpate_geometry::rng::{SeededRng, seeded_rng};
use palpate_planner::reach::{ReachOutcome, ReachPlan, ReachQuery, TouchRisk};

fn plan(
    world: &World,
    belief: &Belief,
    goal: Pose,
    others: &[Pose],
    seed: u64,
) -> Option<Box<ReachPlan>> {
    plan_priced(world, belief, goal, others, None, seed)
}

/// [`plan`], with the touch risk priced when `touch_risk` is given.
fn plan_priced(
    world: &World,
    belief: &Belief,
    goal: Pose,
    others: &[Pose],
    touch_risk: Option<TouchRisk>,
    seed: u64,
) -> Option<Box<ReachPlan>> {
    let query = ReachQuery {
        touch_risk,
        ..world.reach_query(
            world.start().to_vec(),
            goal,
            others.iter().copied(),
            belief.covariance_diagonal(),
        )
    };
    let mut planner = world.new_planner().ok()?;
    match planner.plan(&query, &world.environment(goal), &mut seeded_rng(seed)) {
        Ok(ReachOutcome::Planned(found)) => Some(found),
        _ => None,
    }
}

/// The capture pool (the hypotheses, then draws from the belief) and its
/// order by capture value, best first (equal values keep pool order), as
/// `palpate::trial` ranks it.
fn ranked_pool(
    model: &SuccessModel<'_>,
    belief: &Belief,
    hypotheses: &[Pose],
    rng: &mut SeededRng,
) -> (Vec<Pose>, Vec<usize>) {
    let draws = draw_particles(belief, CAPTURE_POOL - hypotheses.len(), rng).expect("draws");
    let pool: Vec<Pose> = hypotheses.iter().chain(draws.poses()).copied().collect();
    let values: Vec<f64> = pool.iter().map(|g| model.capture_value(g)).collect();
    let mut order: Vec<usize> = (0..pool.len()).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    (pool, order)
}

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
    let mut seed = 0;
    group.bench_function("plain", |b| {
        b.iter(|| {
            seed += 1;
            black_box(plan(&world, &belief, hypotheses[0], &hypotheses[1..], seed))
        });
    });
    group.bench_function("expected_success", |b| {
        b.iter(|| {
            seed += 1;
            let plans: Vec<_> = (0..hypotheses.len())
                .filter_map(|i| plan(&world, &belief, hypotheses[i], &hypotheses, seed + i as u64))
                .collect();
            let model =
                SuccessModel::new(&world, &belief, &mut seeded_rng(seed)).expect("a sample");
            let values: Vec<f64> = plans
                .iter()
                .map(|p| model.plan_value(p).expect("scores"))
                .collect();
            black_box(values)
        });
    });
    group.bench_function("capture", |b| {
        b.iter(|| {
            seed += 1;
            let mut rng = seeded_rng(seed);
            let model = SuccessModel::new(&world, &belief, &mut rng).expect("a sample");
            let (pool, order) = ranked_pool(&model, &belief, &hypotheses, &mut rng);
            let mut plans = Vec::new();
            for &i in &order {
                if plans.len() >= CAPTURE_PLANS {
                    break;
                }
                if let Some(p) = plan(&world, &belief, pool[i], &hypotheses, seed + i as u64) {
                    plans.push((p, pool[i]));
                }
            }
            let values: Vec<f64> = plans
                .iter()
                .map(|(p, g)| model.capture_plan_value(p, g).expect("scores"))
                .collect();
            black_box(values)
        });
    });
    group.bench_function("paths", |b| {
        b.iter(|| {
            seed += 1;
            let plans: Vec<_> = (0..CAPTURE_PLANS as u64)
                .filter_map(|k| plan(&world, &belief, hypotheses[0], &hypotheses[1..], seed + k))
                .collect();
            let model =
                SuccessModel::new(&world, &belief, &mut seeded_rng(seed)).expect("a sample");
            let values: Vec<f64> = plans
                .iter()
                .map(|p| model.capture_plan_value(p, &hypotheses[0]).expect("scores"))
                .collect();
            black_box(values)
        });
    });
    group.bench_function("touch_risk", |b| {
        b.iter(|| {
            seed += 1;
            let risk = world
                .touch_risk(&belief, &mut seeded_rng(seed))
                .expect("a draw");
            black_box(plan_priced(
                &world,
                &belief,
                hypotheses[0],
                &hypotheses[1..],
                Some(risk),
                seed,
            ))
        });
    });
    group.bench_function("touch_risk_capture", |b| {
        b.iter(|| {
            seed += 1;
            let mut rng = seeded_rng(seed);
            let model = SuccessModel::new(&world, &belief, &mut rng).expect("a sample");
            let (pool, order) = ranked_pool(&model, &belief, &hypotheses, &mut rng);
            let best = order[0];
            let risk = world.touch_risk(&belief, &mut rng).expect("a draw");
            black_box(plan_priced(
                &world,
                &belief,
                pool[best],
                &hypotheses,
                Some(risk),
                seed,
            ))
        });
    });
    group.finish();
}

criterion_group!(benches, goal_choice);
criterion_main!(benches);
