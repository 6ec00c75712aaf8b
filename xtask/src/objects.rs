//! `cargo xtask objects`: generates a family of everyday objects
//! (`docs/objects.md`) as closed, consistently oriented, self-intersection
//! free triangle meshes, written to `scenarios/objects/<name>.obj`: mugs
//! and cups, a jug, a saucepan ([`cups`]), bottles, a can, a spray bottle
//! ([`bottles`]), a bowl ([`bowl`]), a box, a T-block and a drill
//! ([`blocks`]).
//!
//! Every object is one closed surface by construction, never a union of
//! overlapping parts: a solid of revolution ([`revolve`]) with tubes
//! stitched into holes cut in its grid ([`tube`], the mug's way of joining
//! a handle), or an extruded outline ([`extrude`]). The task checks every
//! mesh (closed, oriented outwards, no two triangles crossing, standing on
//! a flat bottom at `z = 0` over which its centroid lies) before it writes
//! any, and fails naming the object that does not pass.
//!
//! Object frame of every mesh: metres, origin at the centre of the bottom
//! face (on the axis for the round ones, the centre of the bottom face's
//! bounding rectangle for the others), `z` up, resting on `z = 0`. The
//! output is deterministic: no randomness, fixed parameters, fixed
//! formatting.

mod blocks;
mod bottles;
mod bowl;
mod cups;
mod extrude;
mod revolve;
mod tube;

use std::path::PathBuf;

use anyhow::{Context, bail};
use palpate_geometry::math::Point3;
use palpate_geometry::mesh::{MeshFormat, TriangleMesh};
use palpate_geometry::topology::Topology;

use crate::mesh_topology::{check_closed_oriented, self_intersections};

/// Arguments of `cargo xtask objects`.
#[derive(Debug, clap::Args)]
pub struct ObjectsArgs {
    /// Directory to write `<name>.obj` into (relative paths are taken from
    /// the workspace root).
    #[arg(long, default_value = "scenarios/objects")]
    out_dir: PathBuf,
}

/// Most triangles a mesh may have: the physics and the fit load them.
pub const MAX_TRIANGLES: usize = 20_000;

/// One generated object.
#[derive(Debug, Clone)]
pub struct Object {
    /// File stem: `scenarios/objects/<name>.obj`.
    pub name: &'static str,
    /// What it is, for the file's header and the docs.
    pub what: &'static str,
    /// Whether the object is a solid of revolution about `z` (false: it
    /// has a handle, spout, nozzle or unequal sides).
    pub symmetric: bool,
    /// Width of the part a hand closes around (m).
    pub grip_m: f64,
    /// The parameters it was built from, as the header records them.
    pub params: String,
    /// The mesh.
    pub mesh: TriangleMesh,
}

/// Builds one object, naming it in any error.
fn object<P: std::fmt::Debug>(
    name: &'static str,
    what: &'static str,
    symmetric: bool,
    grip_m: f64,
    params: &P,
    build: impl Fn(&P) -> anyhow::Result<TriangleMesh>,
) -> anyhow::Result<Object> {
    let mesh = build(params).with_context(|| format!("building {name}"))?;
    Ok(Object {
        name,
        what,
        symmetric,
        grip_m,
        params: format!("{params:?}"),
        mesh,
    })
}

/// The whole family, in the order of `docs/objects.md`.
pub fn family() -> anyhow::Result<Vec<Object>> {
    use blocks::{BoxParams, DrillParams, TBlockParams};
    use bottles::{CanParams, SprayBottleParams};
    use cups::{CupParams, SaucepanParams};
    let tall = CupParams::tall_mug();
    let espresso = CupParams::espresso_cup();
    let wide = CupParams::wide_mug();
    let jug = CupParams::jug();
    let spray = SprayBottleParams::default();
    let drill = DrillParams::default();
    Ok(vec![
        object(
            "tall_mug",
            "tall mug with a round handle",
            false,
            2.0 * tall.vessel.outer_radius_m,
            &tall,
            cups::build_cup,
        )?,
        object(
            "espresso_cup",
            "espresso cup with a small loop handle",
            false,
            2.0 * espresso.vessel.outer_radius_m,
            &espresso,
            cups::build_cup,
        )?,
        object(
            "wide_mug",
            "wide, low mug with a square-ish handle",
            false,
            2.0 * wide.vessel.outer_radius_m,
            &wide,
            cups::build_cup,
        )?,
        object(
            "jug",
            "jug with a pouring lip and a big handle",
            false,
            2.0 * jug.vessel.outer_radius_m,
            &jug,
            cups::build_cup,
        )?,
        object(
            "saucepan",
            "saucepan with a long, slightly rising handle",
            false,
            0.031,
            &SaucepanParams::default(),
            cups::build_saucepan,
        )?,
        object(
            "wine_bottle",
            "wine bottle, capped",
            true,
            2.0 * bottles::wine_bottle().radius_m,
            &bottles::wine_bottle(),
            crate::bottle::build,
        )?,
        object(
            "squat_bottle",
            "short, wide bottle with a wide neck, capped",
            true,
            2.0 * bottles::squat_bottle().radius_m,
            &bottles::squat_bottle(),
            crate::bottle::build,
        )?,
        object(
            "can",
            "drinks can: concave bottom on a ring, rims, recessed lid",
            true,
            2.0 * CanParams::default().radius_m,
            &CanParams::default(),
            bottles::build_can,
        )?,
        object(
            "spray_bottle",
            "trigger spray bottle: nozzle and trigger on +x",
            false,
            2.0 * spray.radius_m,
            &spray,
            bottles::build_spray_bottle,
        )?,
        object(
            "bowl",
            "thick-walled bowl on a flat base",
            true,
            2.0 * bowl::BowlParams::default().rim_radius_m,
            &bowl::BowlParams::default(),
            bowl::build_bowl,
        )?,
        object(
            "cereal_box",
            "cereal box with rounded upright edges",
            false,
            BoxParams::default().depth_m,
            &BoxParams::default(),
            blocks::build_box,
        )?,
        object(
            "t_block",
            "T-block lying flat, bar towards +y",
            false,
            TBlockParams::default().bar_width_m,
            &TBlockParams::default(),
            blocks::build_t_block,
        )?,
        object(
            "drill",
            "cordless drill: base, grip leaning back, barrel and chuck on +x",
            false,
            drill.grip_width_m,
            &drill,
            blocks::build_drill,
        )?,
    ])
}

/// What the checks found of a mesh that passed them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Edge topology (vertices, edges, triangles).
    pub topology: Topology,
    /// Enclosed volume (m^3).
    pub volume_m3: f64,
    /// Bounding box size (m).
    pub size_m: [f64; 3],
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [x, y, z] = self.size_m.map(|s| s * 100.0);
        write!(
            f,
            "{} vertices, {} triangles, genus {}, volume {:.4e} m^3, {x:.1} x {y:.1} x {z:.1} cm",
            self.topology.vertices,
            self.topology.faces,
            self.topology.genus(),
            self.volume_m3
        )
    }
}

/// The cheap checks (closed, oriented outwards, small enough) and the
/// numbers the header and docs give.
fn summary(mesh: &TriangleMesh) -> anyhow::Result<Summary> {
    let topology = check_closed_oriented(mesh)?;
    let volume_m3 = mesh.signed_volume();
    if volume_m3 <= 0.0 {
        bail!("faces point inwards (volume {volume_m3:.3e} m^3)");
    }
    if topology.faces > MAX_TRIANGLES {
        bail!("{} triangles, more than {MAX_TRIANGLES}", topology.faces);
    }
    let (lo, hi) = mesh.bounds();
    Ok(Summary {
        topology,
        volume_m3,
        size_m: [hi.x - lo.x, hi.y - lo.y, hi.z - lo.z],
    })
}

/// The convex hull of points in the plane, anticlockwise (Andrew's
/// monotone chain; collinear points dropped).
fn convex_hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// How far inside the convex hull of the mesh's vertices on `z = 0` the
/// centroid's projection lies (m; negative outside): the margin by which
/// the object stands. Fails if the lowest vertex is not at `z = 0`.
pub fn standing_margin(mesh: &TriangleMesh) -> anyhow::Result<f64> {
    let (lo, _) = mesh.bounds();
    if lo.z != 0.0 {
        bail!("the lowest vertex is at z = {}, not 0", lo.z);
    }
    let footprint: Vec<(f64, f64)> = mesh
        .vertices
        .iter()
        .filter(|v| v.z == 0.0)
        .map(|v| (v.x, v.y))
        .collect();
    let hull = convex_hull(footprint);
    if hull.len() < 3 {
        bail!("fewer than 3 vertices span the bottom at z = 0");
    }
    let c: Point3<f64> = mesh.volume_centroid();
    let n = hull.len();
    let margin = (0..n)
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            let (ex, ey) = (b.0 - a.0, b.1 - a.1);
            // Positive on the hull's inner (left) side.
            (ex * (c.y - a.1) - ey * (c.x - a.0)) / ex.hypot(ey)
        })
        .fold(f64::INFINITY, f64::min);
    Ok(margin)
}

/// Every check an object must pass before the task writes it: closed,
/// consistently oriented outwards, no more than [`MAX_TRIANGLES`], no two
/// triangles crossing, standing on `z = 0` with its centroid at least
/// 5 mm inside the footprint.
pub fn check(object: &Object) -> anyhow::Result<Summary> {
    let mesh = &object.mesh;
    let s =
        summary(mesh).with_context(|| format!("{} is not a closed outward mesh", object.name))?;
    let hits = self_intersections(mesh);
    if !hits.is_empty() {
        bail!(
            "{}: {} pairs of triangles intersect, e.g. {:?}",
            object.name,
            hits.len(),
            &hits[..hits.len().min(5)]
        );
    }
    let margin =
        standing_margin(mesh).with_context(|| format!("{} does not stand", object.name))?;
    if margin < 0.005 {
        bail!(
            "{}: the centroid is {:.1} mm inside its footprint, not 5",
            object.name,
            margin * 1e3
        );
    }
    Ok(s)
}

/// The OBJ text of an object (a header with its parameters and summary)
/// and the summary. Fails if the text does not load back as a closed,
/// outward mesh (what the physics and the fit will read).
pub fn obj_text(object: &Object) -> anyhow::Result<(String, Summary)> {
    let s = summary(&object.mesh).with_context(|| object.name.to_string())?;
    let header = format!(
        "palpate object `{}`: {}.\n\
         Generated by `cargo xtask objects` (docs/objects.md); do not edit.\n\
         Object frame: metres, origin at the centre of the bottom face, z up, resting on z = 0.\n\
         Symmetric about z: {}; grip (the part a hand closes around): {:.1} cm.\n\
         {}\n{s}",
        object.name,
        object.what,
        if object.symmetric { "yes" } else { "no" },
        object.grip_m * 100.0,
        object.params
    );
    let text = object.mesh.to_obj_string(&header);
    let origin = PathBuf::from(format!("{}.obj", object.name));
    let loaded = TriangleMesh::from_bytes(text.as_bytes(), MeshFormat::Obj, &origin)?;
    summary(&loaded).with_context(|| format!("{} as written", object.name))?;
    Ok((text, s))
}

/// Builds and checks every object, then writes them all to `args.out_dir`.
pub fn run(args: &ObjectsArgs) -> anyhow::Result<()> {
    let objects = family()?;
    let mut texts = Vec::with_capacity(objects.len());
    for object in &objects {
        check(object)?;
        texts.push(obj_text(object)?);
    }
    for (object, (text, s)) in objects.iter().zip(&texts) {
        let out = args.out_dir.join(format!("{}.obj", object.name));
        crate::generated::write(&out, text, &s.to_string())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn objects() -> Vec<Object> {
        family().unwrap()
    }

    #[test]
    fn the_family_is_complete_with_unique_names() {
        let objects = objects();
        assert!(objects.len() >= 12, "{} objects", objects.len());
        let mut names: Vec<_> = objects.iter().map(|o| o.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), objects.len());
        // None takes the name of the scenarios' own mug and bottle.
        assert!(!names.contains(&"mug") && !names.contains(&"bottle"));
        let asymmetric = objects.iter().filter(|o| !o.symmetric).count();
        assert!(2 * asymmetric >= objects.len(), "{asymmetric} asymmetric");
    }

    #[test]
    fn every_object_passes_the_checks_the_task_runs() {
        for object in objects() {
            let s = check(&object).unwrap_or_else(|e| panic!("{e:#}"));
            // One connected surface, a sphere or a handle's torus.
            assert!(
                (0..=1).contains(&s.topology.genus()),
                "{}: {s}",
                object.name
            );
        }
    }

    #[test]
    fn every_object_stands_on_a_flat_bottom() {
        for object in objects() {
            let margin = standing_margin(&object.mesh).unwrap();
            assert!(margin > 0.005, "{}: margin {margin}", object.name);
            // The faces on the table all face straight down.
            let mesh = &object.mesh;
            let flat = (0..mesh.triangles.len())
                .filter(|&t| {
                    mesh.triangles[t]
                        .iter()
                        .all(|&i| mesh.vertices[i as usize].z == 0.0)
                })
                .inspect(|&t| assert!(mesh.triangle_normal(t).z < -0.999_999, "{}", object.name))
                .count();
            assert!(flat >= 1, "{} has no face on the table", object.name);
        }
    }

    #[test]
    fn sizes_fit_a_hand() {
        for object in objects() {
            let s = summary(&object.mesh).unwrap();
            for (axis, extent) in s.size_m.iter().enumerate() {
                assert!(
                    (0.02..=0.30).contains(extent),
                    "{}: extent {extent} along axis {axis}",
                    object.name
                );
            }
            assert!(
                (0.03..=0.09).contains(&object.grip_m),
                "{}: grip {}",
                object.name,
                object.grip_m
            );
            assert!(s.topology.faces <= MAX_TRIANGLES, "{}", object.name);
        }
    }

    #[test]
    fn symmetric_ones_are_round_and_the_others_are_not() {
        for object in objects() {
            let c = object.mesh.volume_centroid();
            let off_axis = c.x.hypot(c.y);
            let s = summary(&object.mesh).unwrap();
            let unequal = (s.size_m[0] - s.size_m[1]).abs();
            if object.symmetric {
                assert!(
                    off_axis < 1e-9 && unequal < 1e-9,
                    "{}: {c} {s}",
                    object.name
                );
            } else {
                assert!(
                    off_axis > 0.002 || unequal > 0.005,
                    "{}: {c} {s}",
                    object.name
                );
            }
        }
    }

    #[test]
    fn the_hull_of_a_square_with_inner_points() {
        let hull = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.0),
        ]);
        assert_eq!(hull, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }

    #[test]
    fn committed_meshes_are_up_to_date_and_load_closed() {
        let dir = crate::workspace::project_root().join("scenarios/objects");
        for object in objects() {
            let path = dir.join(format!("{}.obj", object.name));
            let committed = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}: run `cargo xtask objects`", path.display()));
            let (generated, _) = obj_text(&object).unwrap();
            assert!(
                committed == generated,
                "{} is stale: run `cargo xtask objects`",
                path.display()
            );
            let loaded = TriangleMesh::load(&path).unwrap();
            check_closed_oriented(&loaded).unwrap();
            assert!(loaded.signed_volume() > 0.0);
        }
    }
}
