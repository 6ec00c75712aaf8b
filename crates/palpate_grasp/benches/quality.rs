//! Cost of one quality evaluation: 4 contacts x 8 friction-cone edges (32
//! wrenches in 6-D), a hand-like grasp on a 4 cm sphere with contacts spread
//! around it. Run: `cargo bench -p palpate_grasp --bench quality`.

use criterion::{Criterion, criterion_group, criterion_main};
use palpate_geometry::math::{Point3, Vector3};
use palpate_grasp::{Contact, QualityParams, evaluate};
use std::hint::black_box;

fn grasp() -> (Vec<Contact>, QualityParams) {
    let center = Point3::new(0.6, -0.1, 0.85);
    let radius = 0.04;
    // Thumb opposite three fingers, slightly irregular as a real grasp is.
    let directions = [
        Vector3::new(-1.0, 0.1, 0.05),
        Vector3::new(0.9, 0.4, 0.2),
        Vector3::new(0.95, -0.05, -0.1),
        Vector3::new(0.8, -0.5, 0.15),
    ];
    let contacts = directions
        .iter()
        .map(|d| {
            let d = d.normalize();
            Contact::new(center + d * radius, -d)
        })
        .collect();
    let params = QualityParams {
        mu: 0.4,
        edges: 8,
        center,
        torque_scale: radius,
    };
    (contacts, params)
}

fn quality(c: &mut Criterion) {
    let (contacts, params) = grasp();
    let q = evaluate(&contacts, &params).expect("valid grasp");
    assert!(q.force_closure, "the bench grasp should be force closure");
    c.bench_function("evaluate 4 contacts x 8 edges", |b| {
        b.iter(|| evaluate(black_box(&contacts), black_box(&params)))
    });
}

criterion_group!(benches, quality);
criterion_main!(benches);
