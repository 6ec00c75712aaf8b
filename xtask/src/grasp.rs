//! `cargo xtask grasp --scenario FILE [--design FILE]`: computes a
//! scenario's precomputed grasp for its robot's hand and its object, and
//! writes it into the scenario file between the `# BEGIN grasp` and
//! `# END grasp` lines.
//!
//! The hand is the scenario's: its palm link (`[robot] palm`) and its finger
//! chains with a pad (`[[robot.chains]]`, role `finger`), the first of them
//! the thumb. Of a finger's actuated joints, the last two flex it (proximal,
//! then middle; a one-joint finger has only the proximal) and any before
//! them (abduction) stay at 0; mimic joints follow their leader.
//!
//! The procedure (documented in `docs/robot.md`, parameters in
//! [`GraspDesign`], read from `--design` or defaulted to the mug's):
//! 1. The palm pose in the object frame is chosen, not searched: a side
//!    grasp of the object's body from the robot's side, tilted
//!    `tilt_rad` down, the pinch axis (palm x, thumb to fingers) along the
//!    object's y axis (for the mug, its handle (+x) is then behind it, away
//!    from the hand). The palm sits `standoff_m` back from the aim point on
//!    the object's axis along its normal.
//! 2. Pre-grasp: the thumb's proximal joint at `pregrasp_thumb_rad`, the
//!    other fingers' at `pregrasp_finger_rad`, every other finger joint at
//!    0: the open hand around the object.
//! 3. Each finger closes from the pre-grasp along one line in joint space
//!    (proximal `+s`, middle `+closing_ratio * s`, a distal joint follows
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
use palpate_kinematics::{ChainSpec, Model, RobotParts};
use serde::Deserialize;

const BEGIN: &str = "# BEGIN grasp";
const END: &str = "# END grasp";

/// Arguments of `cargo xtask grasp`.
#[derive(Debug, clap::Args)]
pub struct GraspArgs {
    /// The scenario file to update (relative to the workspace root): its
    /// `[robot]` (URDF, palm, chains) and `[object]` mesh are used.
    #[arg(long, default_value = "scenarios/justin_mug.toml")]
    scenario: PathBuf,
    /// A TOML file of [`GraspDesign`] fields (relative to the workspace
    /// root); fields left out keep the mug's defaults.
    #[arg(long)]
    design: Option<PathBuf>,
    /// Print the block instead of writing it into the scenario.
    #[arg(long)]
    dry_run: bool,
}

/// The parts of a scenario file the grasp needs (the rest is ignored:
/// xtask does not depend on the `palpate` crate).
#[derive(Debug, Deserialize)]
struct ScenarioInputs {
    robot: RobotInputs,
    object: ObjectInputs,
}

#[derive(Debug, Deserialize)]
struct RobotInputs {
    urdf: PathBuf,
    palm: String,
    chains: Vec<ChainSpec>,
}

#[derive(Debug, Deserialize)]
struct ObjectInputs {
    mesh: PathBuf,
}

/// The scenario's robot model, its parts and its object, paths resolved
/// against the scenario file's directory.
pub fn load_inputs(scenario: &Path) -> anyhow::Result<(Model, RobotParts, ObjectModel)> {
    let text = std::fs::read_to_string(scenario)
        .with_context(|| format!("reading {}", scenario.display()))?;
    let inputs: ScenarioInputs =
        toml::from_str(&text).with_context(|| format!("parsing {}", scenario.display()))?;
    let dir = scenario.parent().unwrap_or(Path::new("."));
    let model = Model::from_urdf_path(&dir.join(&inputs.robot.urdf))?;
    let parts = RobotParts::resolve(&model, &inputs.robot.palm, &inputs.robot.chains)?;
    let object = ObjectModel::load(&dir.join(&inputs.object.mesh), &coarse_sdf())?;
    Ok((model, parts, object))
}

/// The chosen grasp geometry.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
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
    let root = crate::workspace::project_root();
    let (model, parts, object) = load_inputs(&root.join(&args.scenario))?;
    let design = match &args.design {
        None => GraspDesign::default(),
        Some(file) => {
            let path = root.join(file);
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("reading {}", path.display()))?;
            toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?
        }
    };
    let grasp = compute(&model, &parts, &object, &design)?;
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

/// One finger of the hand: its name, its actuated joints (in `q`), the
/// proximal and middle flexion joints among them, its pad and its links.
struct Finger<'a> {
    name: &'a str,
    joints: &'a [usize],
    proximal: usize,
    middle: Option<usize>,
    pad: palpate_kinematics::LinkId,
    links: &'a [palpate_kinematics::LinkId],
}

/// The finger chains with a pad, in chain order (the thumb first).
fn fingers(parts: &RobotParts) -> anyhow::Result<Vec<Finger<'_>>> {
    let fingers: Vec<Finger<'_>> = parts
        .fingers()
        .map(|(part, pad)| {
            let joints = part.chain.joints.as_slice();
            let n = joints.len();
            let (proximal, middle) = match n {
                1 => (joints[0], None),
                _ => (joints[n - 2], Some(joints[n - 1])),
            };
            Finger {
                name: &part.name,
                joints,
                proximal,
                middle,
                pad,
                links: &part.chain.links,
            }
        })
        .collect();
    if fingers.is_empty() {
        bail!("the scenario's robot has no finger chain with a pad");
    }
    Ok(fingers)
}

/// Computes the grasp of `design` for the hand of `parts` (see the module
/// doc).
pub fn compute(
    model: &Model,
    parts: &RobotParts,
    object: &ObjectModel,
    design: &GraspDesign,
) -> anyhow::Result<Grasp> {
    let object_from_palm = design.object_from_palm();
    let palm = parts.palm();
    let fingers = fingers(parts)?;
    let mut q = vec![0.0; model.dof()];
    let mut pregrasp = Vec::new();
    for (k, finger) in fingers.iter().enumerate() {
        let proximal = if k == 0 {
            design.pregrasp_thumb_rad
        } else {
            design.pregrasp_finger_rad
        };
        for &j in finger.joints {
            let v = if j == finger.proximal { proximal } else { 0.0 };
            q[j] = v;
            pregrasp.push((model.joint_names()[j].clone(), v));
        }
    }
    let mut fk = model.new_scratch();
    let mut grasp_q = q.clone();
    let mut tip_distances_m = Vec::new();
    for finger in &fingers {
        let name = finger.name;
        let mut shapes = Vec::new();
        for &link in finger.links {
            for s in model.link_parry_shapes(link)? {
                shapes.push((link, s.link_from_shape * s.shape_from_parry, s.shape));
            }
        }
        let tip = finger.pad;
        let (j1, j2) = (finger.proximal, finger.middle);
        let start1 = q[j1];
        // (clearance of the finger's links from the object, tip distance)
        let mut at = |s: Real| -> anyhow::Result<(Real, Real)> {
            let mut trial = q.clone();
            trial[j1] = start1 + s;
            if let Some(j2) = j2 {
                trial[j2] = q[j2] + design.closing_ratio * s;
            }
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
                .map_err(|e| anyhow::anyhow!("{name}: distance query unsupported: {e:?}"))?;
                clearance = clearance.min(d.distance);
            }
            let object_from_tip = object_from_world * fk.world_from_link(tip);
            let tip_distance =
                object.exact_signed_distance(&Point3::from(object_from_tip.translation.vector));
            Ok((clearance, tip_distance))
        };
        if at(0.0)?.0 <= design.contact_m {
            bail!("{name}: the pre-grasp finger already touches the object");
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
                "{name}: closing by {max_s:.4} rad (up to the joint limit) does not reach the object"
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
        if let Some(j2) = j2 {
            grasp_q[j2] = q[j2] + design.closing_ratio * lo;
        }
        tip_distances_m.push((name.to_owned(), at(lo)?.1));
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

    fn inputs() -> (Model, RobotParts, ObjectModel) {
        load_inputs(&crate::workspace::project_root().join("scenarios/justin_mug.toml")).unwrap()
    }

    #[test]
    fn every_tip_closes_onto_the_surface() {
        let (model, parts, object) = inputs();
        let grasp = compute(&model, &parts, &object, &GraspDesign::default()).unwrap();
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
        let (model, parts, object) = inputs();
        let grasp = compute(&model, &parts, &object, &GraspDesign::default()).unwrap();
        let path = crate::workspace::project_root().join("scenarios/justin_mug.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains(&render_block(&grasp)),
            "{} is stale: run `cargo xtask grasp`",
            path.display()
        );
    }

    #[test]
    fn the_second_scenario_holds_the_grasp_of_its_design() {
        let root = crate::workspace::project_root();
        let path = root.join("scenarios/iiwa_barrett_bottle.toml");
        let (model, parts, object) = load_inputs(&path).unwrap();
        let design_text =
            std::fs::read_to_string(root.join("scenarios/grasps/iiwa_barrett_bottle.toml"))
                .unwrap();
        let design: GraspDesign = toml::from_str(&design_text).unwrap();
        let grasp = compute(&model, &parts, &object, &design).unwrap();
        // The thumb and the two fingers of the three-fingered hand.
        let fingers: Vec<&str> = grasp
            .tip_distances_m
            .iter()
            .map(|(f, _)| f.as_str())
            .collect();
        assert_eq!(fingers, ["thumb", "finger_1", "finger_2"]);
        for (finger, d) in &grasp.tip_distances_m {
            assert!((0.0..0.001).contains(d), "{finger}: {d}");
        }
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains(&render_block(&grasp)),
            "{} is stale: run `cargo xtask grasp --scenario scenarios/iiwa_barrett_bottle.toml \
             --design scenarios/grasps/iiwa_barrett_bottle.toml`",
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
