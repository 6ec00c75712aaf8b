//! Is the scenario's grasp real? With the object at its nominal pose:
//! the grasp's fingertip frames lie on the object's surface, the pre-grasp
//! hand clears the object while caging it, IK puts the palm on the grasp
//! pose from the start configuration, and no link touches the table at the
//! start, pre-grasp or grasp configuration.
//!
//! Distances between links and the object or the table are measured on
//! points sampled over each link's collision surfaces (spacing chosen by
//! the caller), against the exact mesh distance (parry, through
//! `palpate_geometry::object_model`) and the table box's exact signed
//! distance. A link whose sampled clearance is positive can still graze by
//! at most the sagitta of the sample spacing; 2 mm spacing bounds that well
//! below a millimetre on our link sizes.

use palpate_geometry::math::{Point3, Pose, Real, Vector3};
use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::rng::seeded_rng;
use palpate_kinematics::{
    ChainRole, FkScratch, IkOptions, IkOutcome, IkProblem, KinematicsError, LinkId, LinkSamples,
    Model, RobotParts, solve_ik,
};

use palpate_grasp::{Contact, GraspError, GraspQuality, QualityParams, evaluate};

use super::{JointTable, Scenario, apply_joints};

/// Points on the collision surfaces of some links, in each link's frame
/// (the workspace's one sampler, [`LinkSamples`]).
#[derive(Debug, Clone)]
pub struct SampledLinks {
    links: Vec<(LinkId, Vec<Point3<Real>>)>,
}

/// The smallest distance of one set of links from an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// The link closest to the obstacle.
    pub link: String,
    /// Its sampled signed distance (m): negative when it penetrates.
    pub distance_m: Real,
}

impl SampledLinks {
    /// Samples the collision surfaces of `links` about every `spacing_m`.
    /// Links without collision geometry contribute no points.
    pub fn new(model: &Model, links: &[LinkId], spacing_m: Real) -> Result<Self, KinematicsError> {
        let links = links
            .iter()
            .map(|&link| {
                let points = LinkSamples::from_shapes(model.link_collision(link)?, spacing_m)
                    .map(|samples| samples.points)
                    .unwrap_or_default();
                Ok((link, points))
            })
            .collect::<Result<Vec<_>, KinematicsError>>()?;
        Ok(Self { links })
    }

    /// Total number of sample points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.links.iter().map(|(_, p)| p.len()).sum()
    }

    /// True when no link has a sample point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The smallest `signed_distance(world point)` per link at the
    /// configuration in `fk` (computed), for links with samples.
    pub fn per_link(
        &self,
        model: &Model,
        fk: &FkScratch,
        signed_distance: impl Fn(&Point3<Real>) -> Real,
    ) -> Vec<Clearance> {
        self.links
            .iter()
            .filter(|(_, p)| !p.is_empty())
            .map(|(link, points)| {
                let world_from_link = fk.world_from_link(*link);
                let distance_m = points
                    .iter()
                    .map(|p| signed_distance(&(world_from_link * p)))
                    .fold(Real::INFINITY, Real::min);
                Clearance {
                    link: model.link_name(*link).to_owned(),
                    distance_m,
                }
            })
            .collect()
    }

    /// The closest link, if any link has samples.
    pub fn min(
        &self,
        model: &Model,
        fk: &FkScratch,
        signed_distance: impl Fn(&Point3<Real>) -> Real,
    ) -> Option<Clearance> {
        self.per_link(model, fk, signed_distance)
            .into_iter()
            .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
    }
}

/// The hand's links: the palm link, then every link of the palm and finger
/// chains, in chain order.
#[must_use]
pub fn hand_links(parts: &RobotParts) -> Vec<LinkId> {
    let mut links = vec![parts.palm()];
    for part in parts.parts().iter().filter(|p| p.role.is_hand()) {
        links.extend(part.chain.links.iter().filter(|&&l| l != parts.palm()));
    }
    links
}

/// Every link of the model.
#[must_use]
pub fn all_links(model: &Model) -> Vec<LinkId> {
    (0..model.link_count()).map(LinkId).collect()
}

/// Where one fingertip frame is relative to the object's surface.
#[derive(Debug, Clone, PartialEq)]
pub struct TipContact {
    /// The finger.
    pub finger: String,
    /// Exact signed distance of the tip frame's origin from the surface (m).
    pub distance_m: Real,
    /// Cosine between the pad's outward normal (+z of the tip frame) and
    /// the surface normal pointing into the object: 1 when the pad presses
    /// straight onto the surface.
    pub pad_alignment: Real,
    /// The closest surface point to the tip (object frame).
    pub surface_point: Point3<Real>,
    /// The surface normal there, pointing into the object (object frame).
    pub inward_normal: Vector3<Real>,
}

/// The pads of the finger chains at the configuration in `fk`, in chain
/// order, measured against `object` placed at `world_from_object`.
#[must_use]
pub fn fingertip_contacts(
    parts: &RobotParts,
    fk: &FkScratch,
    object: &ObjectModel,
    world_from_object: &Pose,
) -> Vec<TipContact> {
    let object_from_world = world_from_object.inverse();
    parts
        .fingers()
        .map(|(finger, tip)| {
            let object_from_tip = object_from_world * fk.world_from_link(tip);
            let tip_point = Point3::from(object_from_tip.translation.vector);
            let (distance_m, outward) = object.exact_distance_and_normal(&tip_point);
            let pad_normal = object_from_tip.rotation * Vector3::z();
            TipContact {
                finger: finger.name.clone(),
                distance_m,
                pad_alignment: -pad_normal.dot(&outward),
                surface_point: tip_point - outward * distance_m,
                inward_normal: -outward,
            }
        })
        .collect()
}

/// How [`check_grasp`] measures.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspCheckOptions {
    /// Largest allowed distance of a grasp fingertip frame from the surface
    /// (m). Default 0.002.
    pub tip_tolerance_m: Real,
    /// Largest allowed penetration of any hand link into the object at the
    /// grasp (m): the pads touch the surface, so sampled points on them can
    /// sit a hair inside. Default 0.001.
    pub grasp_penetration_tolerance_m: Real,
    /// Sample spacing on the hand's links (m). Default 0.002.
    pub hand_spacing_m: Real,
    /// Sample spacing on all links for the table check (m). Default 0.01.
    pub robot_spacing_m: Real,
    /// IK options for the palm pose. Default: `IkOptions::default()`.
    pub ik: IkOptions,
    /// Seed of the IK restarts. Default 0.
    pub ik_seed: u64,
}

impl Default for GraspCheckOptions {
    fn default() -> Self {
        Self {
            tip_tolerance_m: 0.002,
            grasp_penetration_tolerance_m: 0.001,
            hand_spacing_m: 0.002,
            robot_spacing_m: 0.01,
            ik: IkOptions::default(),
            ik_seed: 0,
        }
    }
}

/// What [`check_grasp`] measured.
#[derive(Debug, Clone)]
pub struct GraspCheck {
    /// IK of the palm onto the grasp pose, arm joints only, seeded with the
    /// start configuration. Pre-grasp and grasp share this palm pose.
    pub ik: IkOutcome,
    /// The pre-grasp configuration (IK arm, pre-grasp fingers), or the
    /// start configuration with the pre-grasp fingers when IK failed.
    pub q_pregrasp: Vec<Real>,
    /// The grasp configuration, likewise.
    pub q_grasp: Vec<Real>,
    /// The fingertips at the grasp.
    pub grasp_tips: Vec<TipContact>,
    /// The fingertips at the pre-grasp.
    pub pregrasp_tips: Vec<TipContact>,
    /// Closest hand link to the object at the pre-grasp.
    pub pregrasp_clearance: Option<Clearance>,
    /// Closest hand link to the object at the grasp.
    pub grasp_clearance: Option<Clearance>,
    /// True when, at the pre-grasp, the object's centre projects between
    /// the thumb tip and each other fingertip (the hand surrounds it).
    pub pregrasp_cages: bool,
    /// Closest link to the table at the start, pre-grasp and grasp.
    pub table_clearance: [(String, Option<Clearance>); 3],
}

impl GraspCheck {
    /// Every claim that fails, as a sentence; empty when the grasp is real.
    #[must_use]
    pub fn problems(&self, options: &GraspCheckOptions) -> Vec<String> {
        let mut out = Vec::new();
        if let IkOutcome::Unreachable {
            position_error_m,
            angle_error_rad,
            ..
        } = &self.ik
        {
            out.push(format!(
                "IK does not reach the grasp palm pose from the start configuration \
                 (best: {position_error_m:.4} m, {angle_error_rad:.4} rad off)"
            ));
        }
        for tip in &self.grasp_tips {
            if tip.distance_m.abs() > options.tip_tolerance_m {
                out.push(format!(
                    "grasp: {} tip is {:.4} m from the object surface (tolerance {} m)",
                    tip.finger, tip.distance_m, options.tip_tolerance_m
                ));
            }
        }
        if let Some(c) = &self.grasp_clearance
            && c.distance_m < -options.grasp_penetration_tolerance_m
        {
            out.push(format!(
                "grasp: link {} penetrates the object by {:.4} m",
                c.link, -c.distance_m
            ));
        }
        match &self.pregrasp_clearance {
            Some(c) if c.distance_m <= 0.0 => {
                out.push(format!(
                    "pre-grasp: link {} touches the object ({:.4} m)",
                    c.link, c.distance_m
                ));
            }
            None => out.push("pre-grasp: the hand has no collision geometry".into()),
            _ => {}
        }
        if !self.pregrasp_cages {
            out.push("pre-grasp: the fingers do not surround the object".into());
        }
        for (phase, clearance) in &self.table_clearance {
            if let Some(c) = clearance
                && c.distance_m <= 0.0
            {
                out.push(format!(
                    "{phase}: link {} intersects the table ({:.4} m)",
                    c.link, c.distance_m
                ));
            }
        }
        out
    }
}

/// Ferrari-Canny quality of point contacts with friction `mu` at the
/// surface points nearest the fingertips, torques about the object's
/// centroid scaled by its bounding radius (palpate_grasp's convention).
pub fn fingertip_quality(
    tips: &[TipContact],
    object: &ObjectModel,
    mu: Real,
) -> Result<GraspQuality, GraspError> {
    let contacts: Vec<Contact> = tips
        .iter()
        .map(|t| Contact::new(t.surface_point, t.inward_normal))
        .collect();
    let params = QualityParams {
        mu,
        center: object.centroid(),
        torque_scale: object.bounding_radius(),
        ..QualityParams::default()
    };
    evaluate(&contacts, &params)
}

/// The configuration `base` with `fingers` applied.
#[must_use]
pub fn with_joints(model: &Model, base: &[Real], fingers: &JointTable) -> Vec<Real> {
    let mut q = base.to_vec();
    apply_joints(model, fingers, &mut q);
    q
}

/// IK of the palm onto `world_from_palm`, moving the arm chains' joints
/// only (not the torso), seeded with `start`.
pub fn reach_palm(
    model: &Model,
    parts: &RobotParts,
    start: &[Real],
    world_from_palm: &Pose,
    options: &IkOptions,
    seed: u64,
) -> Result<IkOutcome, KinematicsError> {
    let problem = IkProblem {
        link: parts.palm(),
        link_from_tool: Pose::identity(),
        world_from_target: *world_from_palm,
        active_joints: parts.joints_where(|role| role == ChainRole::Arm),
        seed: start.to_vec(),
    };
    solve_ik(model, &problem, options, &mut seeded_rng(seed))
}

/// Measures every claim of the module doc for `scenario`.
pub fn check_grasp(
    scenario: &Scenario,
    model: &Model,
    object: &ObjectModel,
    options: &GraspCheckOptions,
) -> Result<GraspCheck, KinematicsError> {
    let parts = RobotParts::resolve(model, &scenario.robot.palm, &scenario.robot.chains)?;
    let start = scenario.start_configuration(model);
    let world_from_object = scenario.world_from_object();
    let ik = reach_palm(
        model,
        &parts,
        &start,
        &scenario.world_from_grasp_palm(),
        &options.ik,
        options.ik_seed,
    )?;
    let arm_q = match &ik {
        IkOutcome::Converged { q, .. } => q.clone(),
        IkOutcome::Unreachable { best_q, .. } => best_q.clone(),
    };
    let q_pregrasp = with_joints(model, &arm_q, &scenario.grasp.pregrasp);
    let q_grasp = with_joints(model, &arm_q, &scenario.grasp.grasp);

    let hand = SampledLinks::new(model, &hand_links(&parts), options.hand_spacing_m)?;
    let robot = SampledLinks::new(model, &all_links(model), options.robot_spacing_m)?;
    let object_from_world = world_from_object.inverse();
    let object_distance = |p: &Point3<Real>| object.exact_signed_distance(&(object_from_world * p));
    let table = scenario.table;
    let table_distance = |p: &Point3<Real>| {
        palpate_geometry::object_model::primitives::box_signed_distance(
            &table.centre,
            &table.half_extents,
            p,
        )
    };

    let mut fk = model.new_scratch();
    model.forward_kinematics(&start, &mut fk)?;
    let table_start = robot.min(model, &fk, table_distance);

    model.forward_kinematics(&q_pregrasp, &mut fk)?;
    let pregrasp_tips = fingertip_contacts(&parts, &fk, object, &world_from_object);
    let pregrasp_clearance = hand.min(model, &fk, object_distance);
    let pregrasp_cages = cages(&parts, &fk, &(world_from_object * object.centroid()));
    let table_pregrasp = robot.min(model, &fk, table_distance);

    model.forward_kinematics(&q_grasp, &mut fk)?;
    let grasp_tips = fingertip_contacts(&parts, &fk, object, &world_from_object);
    let grasp_clearance = hand.min(model, &fk, object_distance);
    let table_grasp = robot.min(model, &fk, table_distance);

    Ok(GraspCheck {
        ik,
        q_pregrasp,
        q_grasp,
        grasp_tips,
        pregrasp_tips,
        pregrasp_clearance,
        grasp_clearance,
        pregrasp_cages,
        table_clearance: [
            ("start".into(), table_start),
            ("pre-grasp".into(), table_pregrasp),
            ("grasp".into(), table_grasp),
        ],
    })
}

/// True when `centre` projects strictly between the thumb's pad (the first
/// of [`RobotParts::fingers`]) and each other finger's pad.
fn cages(parts: &RobotParts, fk: &FkScratch, centre: &Point3<Real>) -> bool {
    let tip = |pad: LinkId| Point3::from(fk.world_from_link(pad).translation.vector);
    let mut pads = parts.fingers().map(|(_, pad)| tip(pad));
    let Some(thumb) = pads.next() else {
        return false;
    };
    pads.all(|other| {
        let d = other - thumb;
        let t = (centre - thumb).dot(&d) / d.norm_squared();
        t > 0.0 && t < 1.0
    })
}
