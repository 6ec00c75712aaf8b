//! The signed-distance grid against the exact mesh distance it stands for:
//! on the real mug (`scenarios/objects/mug.obj`) when it exists, and always
//! on a procedural closed cylinder. Prints the measured errors
//! (`cargo test -p palpate_geometry --test object_model_grid_error -- --nocapture`).
//!
//! Bounds: trilinear interpolation of a 1-Lipschitz field errs by at most
//! the weighted distance to the cell's corners, `sqrt(3)/2` cells at a
//! cell's centre; on smooth parts of the field far less. Where a pad can be
//! (outside, or touching within 1 mm) we require half a cell. Inside thin
//! walls the distance has a kink at the mid-surface, which only the
//! Lipschitz bound covers. Normals are discontinuous on the medial surfaces
//! of concave regions (the mug's inner bottom edge, the handle's roots), so
//! only their median and 90th percentile are bounded.

use std::path::Path;

use palpate_geometry::math::{Point3, Real, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_geometry::rng::seeded_rng;
use rand::RngExt;

/// Largest |grid - exact| (m) per band of exact signed distance.
#[derive(Default)]
struct Errors {
    /// -1 mm <= d <= 10 mm: where a touching or approaching pad is.
    near: Real,
    /// -4 mm <= d < -1 mm: inside the walls.
    wall: Real,
    /// 10 mm < d <= 100 mm: the rest of the observation range.
    far: Real,
    /// d < -4 mm (deep inside; only the sign matters to a likelihood).
    deep: Real,
    /// Angles (rad) between grid and exact normals at 1 mm <= d <= 10 mm.
    angles: Vec<Real>,
}

impl Errors {
    fn add(&mut self, model: &ObjectModel, q: &Point3<Real>) {
        let (exact, exact_n) = model.exact_distance_and_normal(q);
        let err = (model.signed_distance(q) - exact).abs();
        let band = match exact {
            d if (-0.001..=0.010).contains(&d) => &mut self.near,
            d if (-0.004..-0.001).contains(&d) => &mut self.wall,
            d if (0.010..=0.100).contains(&d) => &mut self.far,
            d if d < -0.004 => &mut self.deep,
            _ => return,
        };
        *band = band.max(err);
        if (0.001..=0.010).contains(&exact) {
            let (_, grid_n) = model.distance_and_normal(q);
            self.angles
                .push(grid_n.dot(&exact_n).clamp(-1.0, 1.0).acos());
        }
    }

    fn angle_quantile(&self, q: Real) -> Real {
        self.angles[((self.angles.len() - 1) as Real * q) as usize]
    }
}

fn measure(model: &ObjectModel, seed: u64) -> Errors {
    let mut rng = seeded_rng(seed);
    let mut errors = Errors::default();
    // Near the surface: surface samples pushed along their normal.
    for (p, n) in model.sample_surface(6000, &mut rng) {
        errors.add(model, &(p + n * rng.random_range(-0.005..0.012)));
    }
    // Everywhere in the grid.
    let (lo, hi) = model.grid_bounds();
    for _ in 0..6000 {
        let q = Point3::from(Vector3::from_fn(|a, _| rng.random_range(lo[a]..hi[a])));
        errors.add(model, &q);
    }
    errors.angles.sort_by(Real::total_cmp);
    errors
}

fn check(name: &str, model: &ObjectModel) {
    let cell = model.cell_size_m();
    let e = measure(model, 3);
    eprintln!(
        "{name}: grid {:?} ({:.1} MB), cell {:.1} mm; max |grid - exact|: \
         near (-1..10 mm) {:.3} mm, walls (-4..-1 mm) {:.3} mm, \
         far (10..100 mm) {:.3} mm, deep (< -4 mm) {:.3} mm; \
         normal angle at 1..10 mm: median {:.2} deg, p90 {:.2} deg, p99 {:.2} deg, max {:.1} deg",
        model.grid_dims(),
        model.grid_memory_bytes() as Real / 1e6,
        cell * 1e3,
        e.near * 1e3,
        e.wall * 1e3,
        e.far * 1e3,
        e.deep * 1e3,
        e.angle_quantile(0.5).to_degrees(),
        e.angle_quantile(0.9).to_degrees(),
        e.angle_quantile(0.99).to_degrees(),
        e.angle_quantile(1.0).to_degrees(),
    );
    let lipschitz = Real::sqrt(3.0) / 2.0 * cell;
    assert!(
        e.near < 0.5 * cell,
        "{name}: near-surface error {} m",
        e.near
    );
    assert!(e.wall < lipschitz, "{name}: in-wall error {} m", e.wall);
    assert!(e.far < cell, "{name}: far-field error {} m", e.far);
    assert!(
        e.angle_quantile(0.5) < 2f64.to_radians(),
        "{name}: normal median"
    );
    assert!(
        e.angle_quantile(0.9) < 10f64.to_radians(),
        "{name}: normal p90"
    );
}

#[test]
fn cylinder_grid_error_is_bounded() {
    let model = ObjectModel::from_mesh(
        primitives::cylinder(0.04, 0.10, 48),
        Path::new("<cylinder>"),
        &SdfOptions::default(),
    )
    .unwrap();
    check("cylinder r 40 mm h 100 mm", &model);
}

#[test]
fn mug_grid_error_is_bounded() {
    let mug = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    let model = ObjectModel::load(&mug, &SdfOptions::default()).unwrap();
    check("mug", &model);
}
