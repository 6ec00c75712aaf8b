//! The Justin-and-mug workload shared by the update bench and the Justin
//! tests: the index fingertip approaches along its pad normal (25 cm) and
//! stops where the mug, placed against its pad, is touched, so the
//! last part of the motion happens within reach of every particle, as in a
//! reach-to-grasp that touches.
//! Particles: the nominal pose jittered by 1.5 cm and 0.15 rad (1 sigma)
//! per axis.

#![allow(dead_code, reason = "each bench and test binary uses part of it")]

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Matrix6xX};
use palpate_belief::tangent::retract;
use palpate_belief::{Belief, BeliefParams, Evidence, ObservedRobot};
use palpate_geometry::math::{Point3, Pose, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::rng::seeded_rng;
use palpate_kinematics::{ChainSpec, Model, RobotParts};
use palpate_observation::{ContactModel, ObservationParams};
use rand::RngExt;
use rand_distr::StandardNormal;

/// Number of particles of the bench.
pub const PARTICLES: usize = 5000;
/// Number of traversed configurations of the bench.
pub const CONFIGURATIONS: usize = 200;

/// Everything one update needs.
pub struct Workload {
    /// The particles.
    pub belief: Belief,
    /// The motion and the contact at its end.
    pub evidence: Evidence,
    /// Justin with 5 observed sensors.
    pub robot: ObservedRobot,
    /// The mug's contact model (default observation parameters but the
    /// authors' eta).
    pub contact_model: ContactModel,
    /// The mug's nominal pose (where it touches the index pad at the stop).
    pub nominal: Pose,
    /// The model.
    pub model: Arc<Model>,
}

/// Builds the workload with `particles` particles (seeded) and the mug's
/// signed-distance grid at `cell_size_m` (the bench uses the default 2 mm;
/// tests use a coarser grid that builds faster).
pub fn workload(particles: usize, cell_size_m: f64) -> Workload {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let model = Arc::new(Model::from_urdf_path(&root.join("robots/justin.urdf")).unwrap());
    let options = SdfOptions {
        cell_size_m,
        ..SdfOptions::default()
    };
    let object = ObjectModel::load(&root.join("objects/mug.obj"), &options).unwrap();
    // The scenario's parts, with a pad on the palm as well: five sensors.
    let text = std::fs::read_to_string(root.join("justin_mug.toml")).unwrap();
    let doc: toml::Value = toml::from_str(&text).unwrap();
    let mut chains: Vec<ChainSpec> = doc["robot"]["chains"].clone().try_into().unwrap();
    for chain in &mut chains {
        if chain.name == "palm" {
            chain.pad = Some("palm".into());
        }
    }
    let palm = doc["robot"]["palm"].as_str().unwrap();
    let parts = Arc::new(RobotParts::resolve(&model, palm, &chains).unwrap());
    // The authors' normaliser eta = 1 - exp(-lambda d_max), as the tests'
    // fixture: with eta = 1 the no-contact terms 1 - h would penalise every
    // pose whose surface passed within a few cm of a pad
    // (docs/belief.md#the-1---h-terms-and-eta).
    let mut observation = ObservationParams::default();
    observation.eta = observation.authors_eta();
    let contact_model = ContactModel::new(Arc::new(object), observation).unwrap();
    let params = BeliefParams::default();
    let index = parts.id("index").unwrap();
    let robot = ObservedRobot::new(model.clone(), parts, params.link_sample_spacing_m).unwrap();

    // End: arm bent forward, fingers straight. The approach is the index
    // pad's retreat from the end along its outward normal, 25 cm in 5 mm
    // steps of the 7 arm joints (damped least squares, orientation held),
    // played backwards and resampled to CONFIGURATIONS configurations.
    let dof = model.dof();
    let mut q_end = vec![0.0; dof];
    for (name, value) in [
        ("torso_joint_2", 0.3),
        ("arm_joint_2", 0.8),
        ("arm_joint_4", -1.2),
        ("arm_joint_6", 0.6),
    ] {
        q_end[model.joint_index(name).unwrap()] = value;
    }
    let tip = model.link_index("index_tip").unwrap();
    let world_from_tip = model.world_from_link(&q_end, tip).unwrap();
    let normal = world_from_tip.rotation * Vector3::z();
    let arm = robot
        .parts()
        .part(robot.parts().id("arm").unwrap())
        .chain
        .joints
        .clone();
    let mut fk = model.new_scratch();
    let mut jacobian = Matrix6xX::zeros(dof);
    let mut path = vec![q_end.clone()];
    let mut q = q_end.clone();
    for _ in 0..50 {
        model.forward_kinematics(&q, &mut fk).unwrap();
        model.jacobian(&fk, tip, &Point3::origin(), &mut jacobian);
        let j_arm = DMatrix::from_fn(6, arm.len(), |r, c| jacobian[(r, arm[c])]);
        let mut twist = DVector::zeros(6);
        for a in 0..3 {
            twist[a] = -0.005 * normal[a];
        }
        let damped = &j_arm * j_arm.transpose() + DMatrix::identity(6, 6) * 1e-6;
        let dq = j_arm.transpose() * damped.lu().solve(&twist).unwrap();
        for (c, &joint) in arm.iter().enumerate() {
            q[joint] += dq[c];
        }
        path.push(q.clone());
    }
    path.reverse();
    let traversed: Vec<Vec<f64>> = (0..CONFIGURATIONS)
        .map(|i| {
            let s = i as f64 / (CONFIGURATIONS - 1) as f64 * (path.len() - 1) as f64;
            let k = (s.floor() as usize).min(path.len() - 2);
            let t = s - k as f64;
            path[k]
                .iter()
                .zip(&path[k + 1])
                .map(|(a, b)| a + t * (b - a))
                .collect()
        })
        .collect();

    // The mug with its outer wall on the index pad at the end, opposite its
    // handle: its axis along the finger, 4 cm (the radius) beyond the pad
    // along the pad's normal, its bottom 5 cm (half its height) back.
    let along = world_from_tip.rotation * Vector3::x();
    let along = (along - along.dot(&normal) * normal).normalize();
    let rotation = UnitQuaternion::from_basis_unchecked(&[normal, along.cross(&normal), along]);
    let bottom = world_from_tip.translation.vector + 0.04 * normal - 0.05 * along;
    let nominal = Pose::from_parts(Translation3::from(bottom), rotation);
    let mut rng = seeded_rng(2024);
    let poses: Vec<Pose> = (0..particles)
        .map(|_| {
            let e: [f64; 6] = std::array::from_fn(|j| {
                let s = if j < 3 { 0.015 } else { 0.15 };
                s * rng.sample::<f64, _>(StandardNormal)
            });
            retract(&nominal, &e)
        })
        .collect();
    Workload {
        belief: Belief::from_particles(poses).unwrap(),
        evidence: Evidence {
            traversed,
            contacts: vec![index],
        },
        robot,
        contact_model,
        nominal,
        model,
    }
}
