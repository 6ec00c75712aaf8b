//! Plan times on the Justin scenario: a plain (ReGrasp, eq. 5) and an
//! information-gain (ReGrasp+IG, eq. 6) plan from the same belief, each from
//! a fresh planner (no roadmap reuse), with the default parameters and the
//! object's default 2 mm signed-distance grid.
//!
//! `cargo bench -p palpate_planner --bench plan`

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate_geometry::rng::seeded_rng;
use palpate_planner::reach::{PlannerParams, ReachOutcome, ReachPlanner};
use std::hint::black_box;

fn plans(c: &mut Criterion) {
    let justin = common::justin(0.002);
    let hypotheses = common::spread_hypotheses(&justin.environment.world_from_object);
    let mut group = c.benchmark_group("justin_reach");
    group.sample_size(20);
    for (name, information_gain) in [("plain", false), ("information_gain", true)] {
        let query = common::query(&justin, hypotheses.clone(), information_gain);
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                let mut planner = ReachPlanner::new(
                    justin.model.clone(),
                    &justin.parts,
                    PlannerParams::default(),
                )
                .unwrap();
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

criterion_group!(benches, plans);
criterion_main!(benches);
