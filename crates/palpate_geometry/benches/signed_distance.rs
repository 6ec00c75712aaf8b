//! Signed-distance query cost of an `ObjectModel`: the grid lookup against
//! the exact mesh query it replaces, on the real mug when
//! `scenarios/objects/mug.obj` exists (else a closed cylinder), at points
//! within -5..+50 mm of the surface.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use palpate_geometry::math::{Point3, Real};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_geometry::rng::seeded_rng;

fn model() -> ObjectModel {
    let mug = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    if mug.exists() {
        eprintln!("bench object: {}", mug.display());
        ObjectModel::load(&mug, &SdfOptions::default()).expect("mug loads")
    } else {
        eprintln!("bench object: procedural cylinder (no mug.obj yet)");
        let mesh = primitives::cylinder(0.04, 0.10, 64);
        ObjectModel::from_mesh(mesh, Path::new("<cylinder>"), &SdfOptions::default())
            .expect("cylinder builds")
    }
}

/// Query points near the surface: surface samples pushed along their
/// normal by -5..+50 mm.
fn query_points(model: &ObjectModel, n: usize) -> Vec<Point3<Real>> {
    use rand::RngExt;
    let mut rng = seeded_rng(11);
    model
        .sample_surface(n, &mut rng)
        .into_iter()
        .map(|(p, normal)| p + normal * rng.random_range(-0.005..0.05))
        .collect()
}

fn bench(c: &mut Criterion) {
    let model = model();
    let points = query_points(&model, 1000);
    let mut group = c.benchmark_group("object_model_1000_points");
    group.bench_function("signed_distance_grid", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|p| model.signed_distance(black_box(p)))
                .sum::<Real>()
        })
    });
    group.bench_function("distance_and_normal_grid", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|p| model.distance_and_normal(black_box(p)).1.x)
                .sum::<Real>()
        })
    });
    group.bench_function("exact_signed_distance", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|p| model.exact_signed_distance(black_box(p)))
                .sum::<Real>()
        })
    });
    group.finish();
    c.bench_function("object_model_build", |b| {
        b.iter(|| {
            ObjectModel::from_mesh(
                model.mesh().clone(),
                model.source_path(),
                &SdfOptions::default(),
            )
            .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
