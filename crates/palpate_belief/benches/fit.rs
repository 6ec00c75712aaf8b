//! Building the initial belief from one 320x240 cloud of the scenario's mug
//! on a table (target: under 2 s on 2 cores), for several particle counts.
//! The object model (its signed-distance grid) is built once, outside the
//! measurement: the orchestrator builds it once per object.

#[path = "../tests/fit_support/mod.rs"]
mod fit_support;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fit_support::{BODY_HEIGHT, Camera, Scene, mug_on_table};
use palpate_belief::fit::{FitParams, fit_particles};
use palpate_geometry::Point3;
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::rng::seeded_rng;

fn bench_fit(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    // The scenario's default grid (2 mm cells, 0.10 m margin).
    let model = ObjectModel::load(&path, &SdfOptions::default()).expect("mug.obj");
    let truth = mug_on_table(0.6, -0.1, 2.0);
    let target = truth * Point3::new(0.0, 0.0, BODY_HEIGHT / 2.0);
    let camera = Camera::looking_at(
        target,
        0.8,
        30.0_f64.to_radians(),
        2.0 + std::f64::consts::FRAC_PI_2,
    );
    let cloud = Scene {
        mesh: model.mesh(),
        world_from_object: truth,
    }
    .render(&camera, 1);
    // Every pixel sees the table, the floor or the mug; grazing dropout
    // (mostly of the far floor) leaves about 62,000 points.
    assert!(cloud.len() > 320 * 240 / 2, "{} points", cloud.len());
    let params = FitParams::default();
    let mut group = c.benchmark_group("fit/initial_belief_320x240");
    group.sample_size(10);
    for n in [200usize, 1000, 5000, 10_000] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            let mut seed = 0;
            b.iter(|| {
                seed += 1;
                fit_particles(
                    &cloud,
                    &camera.eye,
                    &model,
                    n,
                    &params,
                    &mut seeded_rng(seed),
                )
                .expect("fit")
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_fit);
criterion_main!(benches);
