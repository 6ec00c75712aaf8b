//! The exact signed distance against the two references it must agree with:
//! parry's `TriMesh` point projection signed by its pseudo-normal inside
//! test (what `ObjectModel` used before it had its own hierarchy), and the
//! least distance over every triangle by brute force. Seeded points inside,
//! outside, on and near the surface, near edges and vertices, and far away;
//! on the mug (`scenarios/objects/mug.obj`) when it exists, on a cylinder
//! and on a box always.

use std::path::Path;

use palpate_geometry::convert::{point_from_glam, point_to_glam};
use palpate_geometry::math::{Point3, Real, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_geometry::rng::{SeededRng, seeded_rng};
use parry3d_f64::query::PointQueryWithLocation;
use rand::RngExt;

fn models() -> Vec<ObjectModel> {
    let options = SdfOptions {
        cell_size_m: 0.004,
        margin_m: 0.02,
        ..SdfOptions::default()
    };
    let mut models = vec![
        ObjectModel::from_mesh(
            primitives::cylinder(0.04, 0.10, 40),
            Path::new("<cylinder>"),
            &options,
        )
        .unwrap(),
        ObjectModel::from_mesh(
            primitives::cuboid([0.05, 0.03, 0.02]),
            Path::new("<box>"),
            &options,
        )
        .unwrap(),
    ];
    let mug = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    if mug.exists() {
        models.push(ObjectModel::load(&mug, &options).unwrap());
    }
    models
}

/// parry's projection on the whole mesh, signed by parry's inside test.
fn parry_signed_distance(model: &ObjectModel, p: &Point3<Real>) -> Real {
    let (proj, _) = model
        .trimesh()
        .project_local_point_and_get_location(point_to_glam(p), true);
    let unsigned = (p - point_from_glam(proj.point)).norm();
    if proj.is_inside { -unsigned } else { unsigned }
}

/// The least distance from `p` to any triangle of the mesh.
fn brute_force_distance(model: &ObjectModel, p: &Point3<Real>) -> Real {
    let mesh = model.trimesh();
    let q = point_to_glam(p);
    (0..mesh.indices().len() as u32)
        .map(|t| {
            let (proj, _) = mesh
                .triangle(t)
                .project_local_point_and_get_location(q, true);
            (proj.point - q).length()
        })
        .fold(Real::INFINITY, Real::min)
}

fn random_unit(rng: &mut SeededRng) -> Vector3<Real> {
    loop {
        let v = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        if let Some(u) = v.try_normalize(1e-3) {
            return u;
        }
    }
}

/// Query points: surface samples pushed along their normal (inside and
/// outside, from 1e-9 m to 5 cm), mesh vertices and edge midpoints pushed
/// in a random direction (where the closest feature is a vertex or an
/// edge, and ties between triangles are the rule), and points in and far
/// beyond the bounding box.
fn query_points(model: &ObjectModel, rng: &mut SeededRng) -> Vec<Point3<Real>> {
    let mut points = Vec::new();
    for (p, n) in model.sample_surface(300, rng) {
        let magnitude = 10.0_f64.powf(rng.random_range(-9.0..-1.3));
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        points.push(p + n * (sign * magnitude));
    }
    let mesh = model.mesh();
    for _ in 0..300 {
        let t = mesh.triangles[rng.random_range(0..mesh.triangles.len())];
        let [a, b] = [t[0], t[rng.random_range(1..3)]].map(|i| mesh.vertices[i as usize]);
        let base = if rng.random_bool(0.5) {
            a
        } else {
            Point3::from((a.coords + b.coords) * 0.5)
        };
        let magnitude = 10.0_f64.powf(rng.random_range(-9.0..-2.0));
        points.push(base + random_unit(rng) * magnitude);
    }
    let (lo, hi) = model.mesh_bounds();
    for _ in 0..200 {
        let pad = if rng.random_bool(0.8) { 0.02 } else { 1.0 };
        points.push(Point3::from(Vector3::from_fn(|a, _| {
            rng.random_range(lo[a] - pad..hi[a] + pad)
        })));
    }
    points
}

#[test]
fn exact_distance_matches_parry_and_brute_force() {
    let mut rng = seeded_rng(0x5d_0014);
    for model in models() {
        for p in query_points(&model, &mut rng) {
            let (d, n) = model.exact_distance_and_normal(&p);
            let parry = parry_signed_distance(&model, &p);
            let brute = brute_force_distance(&model, &p);
            assert!(
                (d - parry).abs() <= 1e-12,
                "{}: {p}: {d} vs parry {parry}",
                model.source_path().display()
            );
            assert!(
                (d.abs() - brute).abs() <= 1e-12,
                "{}: {p}: {d} vs brute force {brute}",
                model.source_path().display()
            );
            assert!((n.norm() - 1.0).abs() < 1e-9, "{p}: normal {n}");
            assert_eq!(model.exact_signed_distance(&p), d);
        }
    }
}

#[test]
fn bounded_exact_query_agrees_or_reports_beyond() {
    let mut rng = seeded_rng(0x5d_0015);
    for model in models() {
        let (lo, hi) = model.mesh_bounds();
        for _ in 0..300 {
            // Outside the grid, where the within-query runs the exact one.
            let p = Point3::from(Vector3::from_fn(|a, _| {
                rng.random_range(lo[a] - 0.3..hi[a] + 0.3)
            }));
            if model.grid_contains(&p) {
                continue;
            }
            let max_dist = rng.random_range(0.0..0.3);
            let exact = model.exact_signed_distance(&p);
            match model.distance_and_normal_within(&p, max_dist) {
                Some((d, _)) => assert!(d == exact && d.abs() < max_dist, "{p}: {d}"),
                None => assert!(exact.abs() >= max_dist * (1.0 - 1e-12), "{p}: {exact}"),
            }
        }
    }
}
