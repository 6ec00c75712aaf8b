//! Plan times on the Justin scenario: a plain (ReGrasp, eq. 5) and an
//! information-gain (ReGrasp+IG, eq. 6) plan from the same belief, with the
//! object's default 2 mm signed-distance grid.
//!
//! - `justin_reach`: the default parameters, each plan from a fresh planner
//!   (no roadmap reuse).
//! - `justin_reach_authors_sizes`: the authors' 10,000 global and 1,000
//!   local nodes, re-planning with a planner whose global roadmap was built
//!   by a first plan (as a re-plan after a touch reuses it).
//!
//! Each plan is timed with the default lazy path validation and, as
//! `*_each_motion`, with every selected node's motion checked (the search
//! before it): both in the same run, for a before/after.
//!
//! - `justin_state_check`: one validity check of a 21-DoF configuration
//!   (FK, every primitive against table and mug, the self-collision pairs),
//!   over 1,000 configurations spread around the reach; the unit every
//!   roadmap sample and motion check is made of.
//!
//! `cargo bench -p palpate_planner --bench plan`

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate_geometry::rng::seeded_rng;
use palpate_planner::ValidityChecker;
use palpate_planner::reach::{PlannerParams, ReachOutcome, ReachPlanner};
use std::hint::black_box;
use std::sync::OnceLock;

/// The scenario, loaded once for every bench of the file (the mug's grid
/// takes a fraction of a second to build).
fn justin() -> &'static common::Justin {
    static JUSTIN: OnceLock<common::Justin> = OnceLock::new();
    JUSTIN.get_or_init(|| common::justin(0.002))
}

/// The plain and information-gain plans under `params`, with lazy path
/// validation and with every selected motion checked.
fn variants(params: PlannerParams) -> [(&'static str, bool, PlannerParams); 4] {
    let each_motion = PlannerParams {
        validate_paths_only: false,
        ..params.clone()
    };
    [
        ("plain", false, params.clone()),
        ("information_gain", true, params),
        ("plain_each_motion", false, each_motion.clone()),
        ("information_gain_each_motion", true, each_motion),
    ]
}

fn plans(c: &mut Criterion) {
    let justin = justin();
    let hypotheses = common::spread_hypotheses(&justin.environment.world_from_object);
    let mut group = c.benchmark_group("justin_reach");
    group.sample_size(20);
    for (name, information_gain, params) in variants(PlannerParams::default()) {
        let query = common::query(justin, hypotheses.clone(), information_gain);
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                let mut planner =
                    ReachPlanner::new(justin.model.clone(), &justin.parts, params.clone()).unwrap();
                let outcome = planner
                    .plan(&query, &justin.environment, &mut seeded_rng(seed))
                    .unwrap();
                assert!(matches!(outcome, ReachOutcome::Planned(_)), "{outcome:?}");
                black_box(outcome)
            });
        });
    }
    group.finish();
}

fn authors_sizes(c: &mut Criterion) {
    let justin = justin();
    let hypotheses = common::spread_hypotheses(&justin.environment.world_from_object);
    let authors = PlannerParams {
        global_nodes: 10_000,
        global_max_nodes: 40_000,
        local_nodes: 1_000,
        ..PlannerParams::default()
    };
    let mut group = c.benchmark_group("justin_reach_authors_sizes");
    group.sample_size(10);
    for (name, information_gain, params) in variants(authors) {
        let query = common::query(justin, hypotheses.clone(), information_gain);
        let mut planner = ReachPlanner::new(justin.model.clone(), &justin.parts, params).unwrap();
        let first = planner
            .plan(&query, &justin.environment, &mut seeded_rng(0))
            .unwrap();
        assert!(matches!(first, ReachOutcome::Planned(_)), "{first:?}");
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                let outcome = planner
                    .plan(&query, &justin.environment, &mut seeded_rng(seed))
                    .unwrap();
                match &outcome {
                    ReachOutcome::Planned(plan) => assert!(plan.stats.reused_roadmap),
                    other => panic!("{other:?}"),
                }
                black_box(outcome)
            });
        });
    }
    group.finish();
}

fn state_check(c: &mut Criterion) {
    let justin = justin();
    let planner = ReachPlanner::new(
        justin.model.clone(),
        &justin.parts,
        PlannerParams::default(),
    )
    .unwrap();
    let checker = planner.checker(&justin.environment);
    let mut scratch = checker.new_scratch();
    // Halfway between the start and a random configuration, per joint: near
    // the reach, where most roadmap samples are, some of them colliding.
    let model = planner.geometry().model();
    let mut rng = seeded_rng(1);
    let mut random = vec![0.0; model.dof()];
    let states: Vec<Vec<f64>> = (0..1000)
        .map(|_| {
            model.random_configuration(&mut rng, &mut random);
            justin
                .start
                .iter()
                .zip(&random)
                .map(|(s, r)| s + 0.5 * (r - s))
                .collect()
        })
        .collect();
    let mut next = 0;
    c.bench_function("justin_state_check", |b| {
        b.iter(|| {
            next = (next + 1) % states.len();
            black_box(checker.is_valid(&states[next], &mut scratch))
        });
    });
}

criterion_group!(benches, state_check, plans, authors_sizes);
criterion_main!(benches);
