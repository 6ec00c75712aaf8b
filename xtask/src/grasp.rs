//! `cargo xtask grasp`: computes the scenario's precomputed grasp and
//! writes it into the scenario file between the `# BEGIN grasp` and
//! `# END grasp` lines.
//!
//! The procedure (documented in `docs/robot.md`, parameters in
//! [`GraspDesign`]):
//! 1. The palm pose in the object frame is chosen, not searched: a side
//!    grasp of the mug body from the robot's side, tilted 30 degrees down,
//!    the pinch axis (palm x, thumb to fingers) along the mug's y axis, so
//!    the handle (+x) is behind the mug, away from the hand. The palm sits
//!    `standoff_m` back from the contact point on the mug axis along its
//!    normal.
//! 2. Pre-grasp: the fingers' proximal joints at `pregrasp_*_rad`, the
//!    others at 0: the open hand around the mug.
//! 3. Each finger closes from the pre-grasp along one line in joint space
//!    (proximal `+s`, middle `+closing_ratio * s`, the distal joint follows
//!    by its mimic tag) until it first touches the mesh: a march in small
//!    steps, then bisection, on the exact distance (parry) between the
//!    finger links' collision primitives and the mesh. The finger stops
//!    where it touches, as a real one would; its tip frame then lies on the
//!    surface up to the pad's roundness (reported, and checked below 2 mm
//!    by `palpate check` and the test `grasp_is_real`).
//!
//! Everything runs in the object frame, so the object's pose on the table
//! does not enter; `palpate check` and the test `grasp_is_real` then verify
//! the result at the scenario's nominal pose.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use palpate_geometry::convert::pose_to_glam;
use palpate_geometry::math::{Point3, Pose, Real, Translation3, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_kinematics::{CollisionGeometry, LinkId, Model};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Shape};

const BEGIN: &str = "# BEGIN grasp";
const END: &str = "# END grasp";
const FINGERS: [&str; 4] = ["thumb", "index", "middle", "ring"];

/// Arguments of `cargo xtask grasp`.
#[derive(Debug, clap::Args)]
pub struct GraspArgs {
    /// The scenario file to update (relative to the workspace root).
    #[arg(long, default_value = "scenarios/justin_mug.toml")]
    scenario: PathBuf,
    /// The robot (relative to the workspace root).
    #[arg(long, default_value = "scenarios/robots/justin.urdf")]
    urdf: PathBuf,
    /// The object mesh (relative to the workspace root).
    #[arg(long, default_value = "scenarios/objects/mug.obj")]
    mesh: PathBuf,
    /// Print the block instead of writing it into the scenario.
    #[arg(long)]
    dry_run: bool,
}

/// The chosen grasp geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspDesign {
    /// Tilt of the palm normal below the horizontal (rad). Default 20 deg:
    /// the wrist stays 11 cm above the table while the index and ring
    /// fingertips, 3.2 cm apart along the palm, land only 1.1 cm off the
    /// pinch plane (pads within 13 deg of the surface normal).
    pub tilt_rad: Real,
    /// Height of the middle finger's aim point on the mug axis (m).
    /// Default 0.06 (index and ring 3 cm above and below, all on the body).
    pub contact_height_m: Real,
    /// Distance of the palm frame from the aim point along the palm normal
    /// (m). Default 0.157: the fingertips of the stretched-out closing
    /// fingers are that far from the palm when they reach the mug's radius.
    pub standoff_m: Real,
    /// Thumb proximal flexion of the pre-grasp (rad). Default 40 deg.
    pub pregrasp_thumb_rad: Real,
    /// Finger proximal flexion of the pre-grasp (rad). Default 45 deg.
    pub pregrasp_finger_rad: Real,
    /// Middle-joint motion per unit of proximal motion while closing.
    /// Default 0.15 (the fingertips curl slightly while the fingers swing in).
    pub closing_ratio: Real,
    /// Largest proximal closing motion searched (rad). Default 50 deg.
    pub max_closing_rad: Real,
    /// Step of the march along the closing motion before bisection (rad).
    /// Default 0.25 deg: the tip moves under 1 mm per step, finer than the
    /// mug's 5 mm wall.
    pub march_step_rad: Real,
    /// The finger touches when its links are this close to the mesh (m).
    /// Default 1e-6.
    pub contact_m: Real,
    /// Bisection stops when the closing interval is this small (rad).
    /// Default 1e-7 (the tip then moves less than 0.02 um).
    pub angle_tolerance_rad: Real,
}

impl Default for GraspDesign {
    fn default() -> Self {
        Self {
            tilt_rad: 20f64.to_radians(),
            contact_height_m: 0.06,
            standoff_m: 0.157,
            pregrasp_thumb_rad: 40f64.to_radians(),
            pregrasp_finger_rad: 45f64.to_radians(),
            closing_ratio: 0.15,
            max_closing_rad: 50f64.to_radians(),
            march_step_rad: 0.25f64.to_radians(),
            contact_m: 1e-6,
            angle_tolerance_rad: 1e-7,
        }
    }
}

impl GraspDesign {
    /// The palm pose in the object frame: palm x (towards the fingers)
    /// along object +y, palm z (its normal) forward (+x) and down by the
    /// tilt, palm y completing the frame (upwards and forwards).
    #[must_use]
    pub fn object_from_palm(&self) -> Pose {
        let (s, c) = self.tilt_rad.sin_cos();
        let x = Vector3::new(0.0, 1.0, 0.0);
        let y = Vector3::new(s, 0.0, c);
        let z = Vector3::new(c, 0.0, -s);
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[x, y, z]),
        ));
        let origin = Vector3::new(0.0, 0.0, self.contact_height_m) - self.standoff_m * z;
        Pose::from_parts(Translation3::from(origin), rotation)
    }
}

/// The grasp: palm pose and the two finger tables, in joint order.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// The palm in the object frame.
    pub object_from_palm: Pose,
    /// Pre-grasp finger joints (name, value).
    pub pregrasp: Vec<(String, Real)>,
    /// Grasp finger joints (name, value).
    pub grasp: Vec<(String, Real)>,
    /// Final signed distance of each fingertip (m).
    pub tip_distances_m: Vec<(String, Real)>,
}

/// Runs the task.
pub fn run(args: &GraspArgs) -> anyhow::Result<()> {
    let root = crate::project_root();
    let model = Model::from_urdf_path(&root.join(&args.urdf))?;
    let mesh_path = root.join(&args.mesh);
    let object = ObjectModel::load(&mesh_path, &coarse_sdf())?;
    let grasp = compute(&model, &object, &GraspDesign::default())?;
    for (finger, d) in &grasp.tip_distances_m {
        println!("{finger} tip: {:+.6} m from the surface", d);
    }
    let block = render_block(&grasp);
    if args.dry_run {
        print!("{block}");
        return Ok(());
    }
    let path = root.join(&args.scenario);
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    std::fs::write(&path, replace_block(&text, &block, &path)?)
        .with_context(|| format!("writing {}", path.display()))?;
    println!("updated the grasp in {}", path.display());
    Ok(())
}

/// Exact distances only are used: a coarse grid keeps the model cheap.
fn coarse_sdf() -> SdfOptions {
    SdfOptions {
        cell_size_m: 0.005,
        margin_m: 0.01,
        ..SdfOptions::default()
    }
}

/// Computes the grasp of `design` (see the module doc).
pub fn compute(model: &Model, object: &ObjectModel, design: &GraspDesign) -> anyhow::Result<Grasp> {
    let object_from_palm = design.object_from_palm();
    let palm = model.require_link("palm")?;
    let mut q = vec![0.0; model.dof()];
    let joint = |name: String| -> anyhow::Result<usize> {
        model
            .joint_index(&name)
            .with_context(|| format!("the robot has no actuated joint {name}"))
    };
    let mut pregrasp = Vec::new();
    for finger in FINGERS {
        let proximal = if finger == "thumb" {
            design.pregrasp_thumb_rad
        } else {
            design.pregrasp_finger_rad
        };
        for (k, v) in [(0, 0.0), (1, proximal), (2, 0.0)] {
            let name = format!("{finger}_joint_{k}");
            q[joint(name.clone())?] = v;
            pregrasp.push((name, v));
        }
    }
    let mut fk = model.new_scratch();
    let mut grasp_q = q.clone();
    let mut tip_distances_m = Vec::new();
    for finger in FINGERS {
        let shapes = finger_shapes(model, finger)?;
        let tip = model.require_link(&format!("{finger}_tip"))?;
        let (j1, j2) = (
            joint(format!("{finger}_joint_1"))?,
            joint(format!("{finger}_joint_2"))?,
        );
        let (start1, start2) = (q[j1], q[j2]);
        // (clearance of the finger's links from the object, tip distance)
        let mut at = |s: Real| -> anyhow::Result<(Real, Real)> {
            let mut trial = q.clone();
            trial[j1] = start1 + s;
            trial[j2] = start2 + design.closing_ratio * s;
            model.forward_kinematics(&trial, &mut fk)?;
            let object_from_world = object_from_palm * fk.world_from_link(palm).inverse();
            let mut clearance = Real::INFINITY;
            for (link, link_from_shape, shape) in &shapes {
                let object_from_shape =
                    object_from_world * fk.world_from_link(*link) * link_from_shape;
                let d = parry3d_f64::query::distance(
                    &pose_to_glam(&object_from_shape),
                    shape.as_ref(),
                    &pose_to_glam(&Pose::identity()),
                    object.trimesh(),
                )
                .map_err(|e| anyhow::anyhow!("{finger}: distance query unsupported: {e:?}"))?;
                clearance = clearance.min(d.distance);
            }
            let object_from_tip = object_from_world * fk.world_from_link(tip);
            let tip_distance =
                object.exact_signed_distance(&Point3::from(object_from_tip.translation.vector));
            Ok((clearance, tip_distance))
        };
        if at(0.0)?.0 <= design.contact_m {
            bail!("{finger}: the pre-grasp finger already touches the object");
        }
        // March until the finger first touches the object (the mug is
        // hollow and has a handle: the clearance is not monotone along the
        // closing motion, so plain bisection over the whole range could
        // pick a far contact), then bisect within that step.
        let limit = model.actuated_joint(j1).limits.upper - start1;
        let max_s = design.max_closing_rad.min(limit);
        let (mut lo, mut hi) = (0.0, None);
        while lo < max_s {
            let next = (lo + design.march_step_rad).min(max_s);
            if at(next)?.0 <= design.contact_m {
                hi = Some(next);
                break;
            }
            lo = next;
        }
        let Some(mut hi) = hi else {
            bail!(
                "{finger}: closing by {max_s:.4} rad (up to the joint limit) does not reach the object"
            );
        };
        while hi - lo > design.angle_tolerance_rad {
            let mid = 0.5 * (lo + hi);
            if at(mid)?.0 > design.contact_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        grasp_q[j1] = start1 + lo;
        grasp_q[j2] = start2 + design.closing_ratio * lo;
        tip_distances_m.push((finger.to_owned(), at(lo)?.1));
    }
    let grasp = pregrasp
        .iter()
        .map(|(name, _)| {
            (
                name.clone(),
                grasp_q[model.joint_index(name).expect("checked above")],
            )
        })
        .collect();
    Ok(Grasp {
        object_from_palm,
        pregrasp,
        grasp,
        tip_distances_m,
    })
}

/// One collision primitive of a finger: its link, `link_from_shape`, and
/// the parry shape.
type FingerShape = (LinkId, Pose, Box<dyn Shape>);

/// A finger's collision primitives.
/// URDF cylinders and capsules lie along z, parry's along y: the shape
/// pose carries the rotation.
fn finger_shapes(model: &Model, finger: &str) -> anyhow::Result<Vec<FingerShape>> {
    let z_from_y = Pose::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
    let mut out: Vec<FingerShape> = Vec::new();
    for link in model.chain_by_prefix(finger)?.links {
        for shape in model.link_collision(link)? {
            let pose = shape.link_from_shape;
            match &shape.geometry {
                CollisionGeometry::Box { half_extents } => out.push((
                    link,
                    pose,
                    Box::new(Cuboid::new(palpate_geometry::convert::vec_to_glam(
                        half_extents,
                    ))),
                )),
                CollisionGeometry::Cylinder { radius, length } => {
                    out.push((
                        link,
                        pose * z_from_y,
                        Box::new(Cylinder::new(length / 2.0, *radius)),
                    ));
                }
                CollisionGeometry::Capsule { radius, length } => {
                    out.push((
                        link,
                        pose * z_from_y,
                        Box::new(Capsule::new_y(length / 2.0, *radius)),
                    ));
                }
                CollisionGeometry::Sphere { radius } => {
                    out.push((link, pose, Box::new(Ball::new(*radius))))
                }
                CollisionGeometry::Mesh { file, .. } => {
                    bail!(
                        "{finger}: mesh collision geometry ({}) is not supported here",
                        file.display()
                    )
                }
            }
        }
    }
    Ok(out)
}

/// The scenario text between (and including) the markers.
#[must_use]
pub fn render_block(grasp: &Grasp) -> String {
    use std::fmt::Write;
    let t = grasp.object_from_palm.translation.vector;
    // `+ 0.0` turns a negative zero into a positive one for stable text.
    let (roll, pitch, yaw) = grasp.object_from_palm.rotation.euler_angles();
    let (roll, pitch, yaw) = (roll + 0.0, pitch + 0.0, yaw + 0.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{BEGIN}: written by `cargo xtask grasp` (docs/robot.md); do not edit by hand."
    );
    let _ = writeln!(out, "[grasp]");
    let _ = writeln!(
        out,
        "object_from_palm = {{ xyz = [{:.7}, {:.7}, {:.7}], rpy = [{:.7}, {:.7}, {:.7}] }}",
        t.x, t.y, t.z, roll, pitch, yaw
    );
    for (table, joints) in [("pregrasp", &grasp.pregrasp), ("grasp", &grasp.grasp)] {
        let _ = writeln!(out, "\n[grasp.{table}]");
        for (name, v) in joints {
            let _ = writeln!(out, "{name} = {v:.7}");
        }
    }
    let _ = writeln!(out, "{END}");
    out
}

/// `text` with the marked block replaced by `block`.
fn replace_block(text: &str, block: &str, path: &Path) -> anyhow::Result<String> {
    let (Some(begin), Some(end)) = (text.find(BEGIN), text.find(END)) else {
        bail!("{}: no `{BEGIN}` ... `{END}` block", path.display());
    };
    if end < begin {
        bail!("{}: `{END}` comes before `{BEGIN}`", path.display());
    }
    let end_of_line = text[end..].find('\n').map_or(text.len(), |i| end + i + 1);
    Ok(format!("{}{block}{}", &text[..begin], &text[end_of_line..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs() -> (Model, ObjectModel) {
        let root = crate::project_root();
        let model = Model::from_urdf_path(&root.join("scenarios/robots/justin.urdf")).unwrap();
        let object =
            ObjectModel::load(&root.join("scenarios/objects/mug.obj"), &coarse_sdf()).unwrap();
        (model, object)
    }

    #[test]
    fn every_tip_closes_onto_the_surface() {
        let (model, object) = inputs();
        let grasp = compute(&model, &object, &GraspDesign::default()).unwrap();
        assert_eq!(grasp.tip_distances_m.len(), 4);
        // Each finger stopped at its first touch: the tip frame lies on the
        // surface up to the rounded pad's offset, well within 2 mm.
        for (finger, d) in &grasp.tip_distances_m {
            assert!((0.0..0.002).contains(d), "{finger}: {d}");
        }
        // The fingers closed (moved) from the pre-grasp.
        for ((name, pre), (_, closed)) in grasp.pregrasp.iter().zip(&grasp.grasp) {
            if name.ends_with("_1") {
                assert!(closed > pre, "{name}: {pre} -> {closed}");
            }
        }
    }

    #[test]
    fn the_committed_scenario_holds_the_computed_grasp() {
        let (model, object) = inputs();
        let grasp = compute(&model, &object, &GraspDesign::default()).unwrap();
        let path = crate::project_root().join("scenarios/justin_mug.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains(&render_block(&grasp)),
            "{} is stale: run `cargo xtask grasp`",
            path.display()
        );
    }

    #[test]
    fn a_block_is_replaced_in_place() {
        let text = "a = 1\n# BEGIN grasp old\nx = 2\n# END grasp\nb = 3\n";
        let out = replace_block(text, "# BEGIN grasp\nnew\n# END grasp\n", Path::new("t")).unwrap();
        assert_eq!(out, "a = 1\n# BEGIN grasp\nnew\n# END grasp\nb = 3\n");
        assert!(replace_block("no markers", "", Path::new("t")).is_err());
    }
}
