//! `palpate fk --urdf FILE --joints FILE.json`: the world pose of every
//! link for each joint vector of the input.
//!
//! Input: `{"joint_names": [...], "q": [[...], ...]}`: each row of `q`
//! gives the named joints' values in that order; actuated joints not named
//! stay 0 and mimic joints follow their leader. Output:
//! `{"samples": [{"links": {"<name>": {"position": [x, y, z],
//! "quaternion_wxyz": [w, x, y, z]}}}]}` (links sorted by name,
//! `w >= 0`).

use std::collections::BTreeMap;
use std::path::Path;

use palpate_geometry::math::quaternion_wxyz;
use palpate_kinematics::Model;
use serde::{Deserialize, Serialize};

use super::{CliError, read_input};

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

/// The output JSON for the joints-file text `input`; the error says what
/// is wrong with the input (without the file name).
pub fn fk_json(model: &Model, input: &str) -> Result<String, String> {
    let input: JointsInput =
        serde_json::from_str(input).map_err(|e| format!("invalid joints JSON: {e}"))?;
    let indices = input
        .joint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            if input.joint_names[..k].contains(name) {
                return Err(format!("joint_names[{k}]: `{name}` is named twice"));
            }
            model.joint_index(name).ok_or_else(|| {
                if model.joint(name).is_some() {
                    format!("joint_names[{k}]: `{name}` is not an actuated joint (fixed or mimic)")
                } else {
                    format!(
                        "joint_names[{k}]: `{name}` is not a joint of {}",
                        model.source()
                    )
                }
            })
        })
        .collect::<Result<Vec<usize>, String>>()?;
    let mut scratch = model.new_scratch();
    let mut q = vec![0.0; model.dof()];
    let mut samples = Vec::with_capacity(input.q.len());
    for (row, values) in input.q.iter().enumerate() {
        if values.len() != indices.len() {
            return Err(format!(
                "q[{row}] has {} values but joint_names has {}",
                values.len(),
                indices.len()
            ));
        }
        q.fill(0.0);
        for (col, (&i, &v)) in indices.iter().zip(values).enumerate() {
            if !v.is_finite() {
                return Err(format!("q[{row}][{col}] is not finite"));
            }
            q[i] = v;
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
