//! One belief update (Section IV-D) on the Justin robot and the mug: 5000
//! particles, 200 traversed configurations, 5 observed chains (the four
//! fingertips and the palm), the index finger reporting contact at the
//! stop (workload: `tests/common/justin.rs`). The target is under
//! 50 ms on 2 cores.

#[path = "../tests/common/justin.rs"]
mod justin;

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use palpate_belief::{BeliefParams, update};
use palpate_geometry::object_model::SdfOptions;
use palpate_geometry::rng::seeded_rng;

fn bench_update(c: &mut Criterion) {
    let w = justin::workload(justin::PARTICLES, SdfOptions::default().cell_size_m);
    let params = BeliefParams::default();
    // One run outside the timing, to say what the bench measures.
    let mut probe = w.belief.clone();
    let report = update(
        &mut probe,
        &w.evidence,
        &w.robot,
        &w.contact_model,
        &params,
        &mut seeded_rng(1),
    )
    .unwrap();
    eprintln!(
        "update bench: {} particles, {} traversed configurations ({} used), {} sensors, \
         {} link samples, {} rayon threads; report {report:?}",
        w.belief.len(),
        w.evidence.traversed.len(),
        report.configurations_used,
        w.robot.sensors().len(),
        w.robot.sample_count(),
        rayon::current_num_threads(),
    );
    c.bench_function("update_5000_particles_200_configurations_5_chains", |b| {
        b.iter_batched(
            || (w.belief.clone(), seeded_rng(1)),
            |(mut belief, mut rng)| {
                black_box(
                    update(
                        &mut belief,
                        &w.evidence,
                        &w.robot,
                        &w.contact_model,
                        &params,
                        &mut rng,
                    )
                    .unwrap(),
                );
                belief
            },
            BatchSize::LargeInput,
        );
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_update
}
criterion_main!(benches);
