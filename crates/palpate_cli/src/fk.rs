//! `palpate fk --urdf FILE --joints FILE.json`: the world pose of every
//! link for each joint vector of the input.
//!
//! Input: `{"joint_names": [...], "q": [[...], ...]}`: each row of `q`
//! gives the named joints' values in that order; actuated joints not named
//! stay 0 and must lie within their limits, and mimic joints follow their
//! leader. A mimic joint may be named (ROS joint states name both fingers
//! of a gripper): its value must then agree with its leader's, to
//! [`MIMIC_TOLERANCE`]. Output:
//! `{"samples": [{"links": {"<name>": {"position": [x, y, z],
//! "quaternion_wxyz": [w, x, y, z]}}}]}` (links sorted by name,
//! `w >= 0`).

use std::collections::BTreeMap;
use std::path::Path;

use palpate_geometry::math::quaternion_wxyz;
use palpate_kinematics::{JointMotion, Model};
use serde::{Deserialize, Serialize};

use crate::{CliError, read_input};

/// The joints file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointsInput {
    joint_names: Vec<String>,
    q: Vec<Vec<f64>>,
}

#[derive(Debug, Serialize)]
struct LinkPose {
    position: [f64; 3],
    quaternion_wxyz: [f64; 4],
}

#[derive(Debug, Serialize)]
struct Sample {
    links: BTreeMap<String, LinkPose>,
}

#[derive(Debug, Serialize)]
struct Output {
    samples: Vec<Sample>,
}

/// Runs the command: loads the URDF and the joints file, returns the JSON.
pub fn run(urdf: &Path, joints: &Path) -> Result<String, CliError> {
    let model = Model::from_urdf_path(urdf).map_err(|e| CliError::BadInput(e.to_string()))?;
    let text = read_input(joints)?;
    fk_json(&model, &text)
        .map_err(|reason| CliError::BadInput(format!("{}: {reason}", joints.display())))
}

/// Largest disagreement (rad or m) between a mimic joint's named value and
/// the value its leader gives it: rounding in a joint-state message, not a
/// different configuration.
pub const MIMIC_TOLERANCE: f64 = 1e-6;

/// What a column of the joints file sets.
#[derive(Debug, Clone, Copy)]
enum Column<'m> {
    /// An actuated joint: `q[index]`, within the joint's limits.
    Actuated(usize),
    /// A mimic joint (as ROS joint states name them): it must agree with
    /// `multiplier * q[leader] + offset`.
    Mimic {
        name: &'m str,
        leader: usize,
        multiplier: f64,
        offset: f64,
    },
}

/// The output JSON for the joints-file text `input`; the error says what
/// is wrong with the input (without the file name).
pub fn fk_json(model: &Model, input: &str) -> Result<String, String> {
    let input: JointsInput =
        serde_json::from_str(input).map_err(|e| format!("invalid joints JSON: {e}"))?;
    let columns = input
        .joint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            if input.joint_names[..k].contains(name) {
                return Err(format!("joint_names[{k}]: `{name}` is named twice"));
            }
            if let Some(i) = model.joint_index(name) {
                return Ok(Column::Actuated(i));
            }
            match model.joint(name) {
                Some(joint) => match joint.motion {
                    JointMotion::Mimic {
                        leader,
                        multiplier,
                        offset,
                    } => Ok(Column::Mimic {
                        name,
                        leader,
                        multiplier,
                        offset,
                    }),
                    _ => Err(format!(
                        "joint_names[{k}]: `{name}` is a fixed joint (it has no value)"
                    )),
                },
                None => Err(format!(
                    "joint_names[{k}]: `{name}` is not a joint of {}",
                    model.source()
                )),
            }
        })
        .collect::<Result<Vec<Column<'_>>, String>>()?;
    let mut scratch = model.new_scratch();
    let mut q = vec![0.0; model.dof()];
    let mut samples = Vec::with_capacity(input.q.len());
    for (row, values) in input.q.iter().enumerate() {
        if values.len() != columns.len() {
            return Err(format!(
                "q[{row}] has {} values but joint_names has {}",
                values.len(),
                columns.len()
            ));
        }
        q.fill(0.0);
        for (col, (column, &v)) in columns.iter().zip(values).enumerate() {
            if !v.is_finite() {
                return Err(format!("q[{row}][{col}] is not finite"));
            }
            if let Column::Actuated(i) = *column {
                let limits = &model.actuated_joint(i).limits;
                if !(limits.lower..=limits.upper).contains(&v) {
                    return Err(format!(
                        "q[{row}][{col}]: `{}` = {v} is outside the joint limits [{}, {}]",
                        model.joint_names()[i],
                        limits.lower,
                        limits.upper
                    ));
                }
                q[i] = v;
            }
        }
        // Mimic joints are compared once every leader of the row is set.
        for (col, (column, &v)) in columns.iter().zip(values).enumerate() {
            if let Column::Mimic {
                name,
                leader,
                multiplier,
                offset,
            } = *column
            {
                let implied = multiplier * q[leader] + offset;
                if (v - implied).abs() > MIMIC_TOLERANCE * (1.0 + implied.abs()) {
                    return Err(format!(
                        "q[{row}][{col}]: mimic joint `{name}` = {v} disagrees with its leader \
                         `{}` ({multiplier} * {} + {offset} = {implied})",
                        model.joint_names()[leader],
                        q[leader]
                    ));
                }
            }
        }
        model
            .forward_kinematics(&q, &mut scratch)
            .map_err(|e| e.to_string())?;
        let links = scratch
            .world_from_links()
            .iter()
            .enumerate()
            .map(|(l, pose)| {
                let t = pose.translation.vector;
                (
                    model.link_names()[l].clone(),
                    LinkPose {
                        position: [t.x, t.y, t.z],
                        quaternion_wxyz: quaternion_wxyz(&pose.rotation),
                    },
                )
            })
            .collect();
        samples.push(Sample { links });
    }
    serde_json::to_string(&Output { samples }).map_err(|e| e.to_string())
}
