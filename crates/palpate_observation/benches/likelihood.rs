//! Cost of the contact likelihood and of J on the real mug
//! (`scenarios/objects/mug.obj`; a closed cylinder until it exists): one
//! pad 1 cm off the surface, facing it, against a batch of 1000 hypotheses
//! spread like a belief (2 cm, 10 deg per axis, seeded), and J for 4 pads x
//! 5 hypotheses. Criterion reports the time per batch; divide by 1000 for
//! the time per pad-hypothesis likelihood. Each is measured twice: wall
//! time, and the thread's CPU time (`cpu_time.rs`), which a machine shared
//! with other builds does not inflate.

mod cpu_time;

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

use criterion::measurement::Measurement;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use palpate_geometry::math::{Pose, Real, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_geometry::rng::{SeededRng, seeded_rng};
use palpate_observation::{ContactModel, ObservationParams};
use rand::RngExt;

fn object() -> ObjectModel {
    let mug = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    if mug.exists() {
        eprintln!("bench object: {}", mug.display());
        ObjectModel::load(&mug, &SdfOptions::default()).expect("mug loads")
    } else {
        eprintln!("bench object: procedural cylinder (no mug.obj yet)");
        ObjectModel::from_mesh(
            primitives::cylinder(0.04, 0.10, 64),
            Path::new("<cylinder>"),
            &SdfOptions::default(),
        )
        .expect("cylinder builds")
    }
}

/// A pad `offset` m off a random surface point, its +z facing the surface.
fn pad_near_surface(object: &ObjectModel, offset: Real, rng: &mut SeededRng) -> Pose {
    let (p, n) = object.sample_surface(1, rng)[0];
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &-n)
        .unwrap_or_else(UnitQuaternion::identity);
    Pose::from_parts(Translation3::from((p + n * offset).coords), rotation)
}

/// Hypotheses around the identity: uniform +-2 cm and +-10 deg per axis.
fn hypotheses(n: usize, rng: &mut SeededRng) -> Vec<Pose> {
    let angle = 10f64.to_radians();
    (0..n)
        .map(|_| {
            let t = Vector3::from_fn(|_, _| rng.random_range(-0.02..0.02));
            let r = Vector3::from_fn(|_, _| rng.random_range(-angle..angle));
            Pose::new(t, r)
        })
        .collect()
}

fn bench<M: Measurement + 'static>(c: &mut Criterion<M>, clock: &str) {
    let model = ContactModel::new(Arc::new(object()), ObservationParams::default()).unwrap();
    let mut rng = seeded_rng(21);
    let pad = pad_near_surface(model.object(), 0.01, &mut rng);
    let batch = hypotheses(1000, &mut rng);
    let mut out = vec![0.0; batch.len()];
    model.likelihoods(&pad, &batch, &mut out);
    let nonzero = out.iter().filter(|&&p| p > 0.0).count();
    eprintln!(
        "{nonzero} of {} hypotheses have a non-zero likelihood",
        batch.len()
    );
    // The fastest of many single batches: a batch (tens of us) that ran
    // without being preempted or sharing its core shows the uncontended
    // cost, which criterion's median on a busy machine does not.
    let fastest = (0..3000)
        .map(|_| {
            let start = std::time::Instant::now();
            model.likelihoods(black_box(&pad), black_box(&batch), &mut out);
            start.elapsed().as_secs_f64()
        })
        .fold(Real::INFINITY, Real::min);
    eprintln!(
        "fastest of 3000 batches: {:.1} ns per pad-hypothesis likelihood",
        fastest * 1e9 / batch.len() as Real
    );

    let mut group = c.benchmark_group(format!("likelihood_{clock}"));
    group.throughput(Throughput::Elements(batch.len() as u64));
    group.bench_function("one_pad_1000_hypotheses", |b| {
        b.iter(|| model.likelihoods(black_box(&pad), black_box(&batch), &mut out))
    });
    group.finish();

    let pads: Vec<Pose> = (0..4)
        .map(|_| pad_near_surface(model.object(), 0.01, &mut rng))
        .collect();
    let five = hypotheses(5, &mut rng);
    eprintln!(
        "J(4 pads, 5 hypotheses) = {:.4}",
        model.information_gain_factor(&pads, &five)
    );
    c.bench_function(
        &format!("information_gain_4_pads_5_hypotheses_{clock}"),
        |b| b.iter(|| model.information_gain_factor(black_box(&pads), black_box(&five))),
    );
}

fn bench_wall(c: &mut Criterion) {
    bench(c, "wall");
}

fn bench_cpu(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    bench(c, "cpu");
}

criterion_group!(wall, bench_wall);
criterion_group! {
    name = cpu;
    // Long samples: the CPU-time counter advances in scheduler ticks.
    config = Criterion::default()
        .with_measurement(cpu_time::ThreadCpuTime)
        .sample_size(10)
        .measurement_time(std::time::Duration::from_secs(20));
    targets = bench_cpu
}
criterion_main!(wall, cpu);
