//! Grasp synthesis for any closed mesh and any hand a scenario describes:
//! what `palpate grasp` runs.
//!
//! 1. **Search.** Palm poses around the object ([`poses`]): approach
//!    directions over the sphere (none from below the table), rolls about
//!    each, aim heights on the vertical through the centroid, and gaps
//!    between the palm and the object. At each, the hand opens to the most
//!    closed pre-grasp that clears the object and the table by
//!    [`SynthesisOptions::min_clearance_m`], and each finger closes along
//!    one line in joint space until it first touches the object
//!    ([`hand`]).
//! 2. **Score.** A closed grasp counts when every pad lies on the surface
//!    (within [`SynthesisOptions::tip_tolerance_m`]) and the pads' contacts
//!    are in force closure; its Ferrari-Canny quality, the pre-grasp's
//!    clearance, and, for the best by quality, its robustness: the
//!    fraction of [`Robustness::draws`] object poses perturbed at the
//!    scale of a belief after one touch (1 cm, 0.05 rad by default) at
//!    which the same pre-grasp still clears the object and the closed hand
//!    is still in force closure.
//! 3. **Rank and verify.** By robustness, then quality, then clearance; in
//!    that order each is checked as `palpate check` checks a scenario's
//!    grasp (IK from the start within the joint limits, the table, the
//!    cage, the pads on the surface: `scenario::verify`) until
//!    [`ReachRobustness::candidates`] (at least `top`) pass.
//! 4. **Reach.** Each verified grasp is planned to from the start, with
//!    the scenario's planner, at object poses perturbed at the scale of
//!    the camera's fitted belief ([`reach`]); the best `top` by
//!    robustness times reach are kept, ties in the order above.
//!
//! Deterministic: the poses come in a fixed order, the parallel
//! evaluation keeps it, and the perturbations are drawn from the seed.
//! Everything is measured against the object at its nominal pose; the
//! true pose of a trial is not involved.

mod block;
mod hand;
mod perturb;
mod poses;
mod reach;

use std::sync::Arc;

use palpate_geometry::math::{Point3, Pose, Real, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::pose_spec::PoseSpec;
use palpate_geometry::rng::{derive_seed, seeded_rng};
use palpate_kinematics::{FkScratch, IkOutcome, KinematicsError, Model, RobotParts};
use rayon::prelude::*;

pub use block::{render as render_block, replace as replace_block};
pub use hand::{Closing, FingerMotion, Hand};
pub use poses::{PalmPose, PoseGrid};
pub use reach::ReachRobustness;

use perturb::perturbation;
use reach::ReachCheck;

use crate::scenario::verify::{
    GraspCheckOptions, TipContact, check_grasp, fingertip_contacts, fingertip_quality,
};
use crate::scenario::{JointTable, Scenario, ScenarioError, joint_pairs};

/// How the grasp's robustness is measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Robustness {
    /// Perturbed object poses per grasp.
    pub draws: usize,
    /// Largest displacement of the object's centroid (m), uniform in a
    /// ball.
    pub linear_m: Real,
    /// Largest rotation about the centroid (rad), about a uniform axis.
    pub angular_rad: Real,
}

impl Default for Robustness {
    fn default() -> Self {
        Self {
            draws: 16,
            linear_m: 0.01,
            angular_rad: 0.05,
        }
    }
}

/// Everything the search can be told.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisOptions {
    /// The palm poses tried.
    pub poses: PoseGrid,
    /// How the fingers open and close.
    pub motion: FingerMotion,
    /// Smallest distance of the open hand from the object and the table
    /// (m). Default 0.005.
    pub min_clearance_m: Real,
    /// Largest distance of a closed pad from the surface (m): `palpate
    /// check`'s. Default 0.002.
    pub tip_tolerance_m: Real,
    /// The robustness measure.
    pub robustness: Robustness,
    /// The reach measure.
    pub reach: ReachRobustness,
    /// Grasps (the best by quality) whose robustness is measured. Default
    /// 48.
    pub shortlist: usize,
    /// Seed of the perturbations.
    pub seed: u64,
}

impl Default for SynthesisOptions {
    fn default() -> Self {
        Self {
            poses: PoseGrid::default(),
            motion: FingerMotion::default(),
            min_clearance_m: 0.005,
            tip_tolerance_m: 0.002,
            robustness: Robustness::default(),
            reach: ReachRobustness::default(),
            shortlist: 48,
            seed: 0,
        }
    }
}

/// A grasp the search found and verified.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesizedGrasp {
    /// The palm pose and how it was made.
    pub palm: PalmPose,
    /// The finger joints of the pre-grasp, by name.
    pub pregrasp: JointTable,
    /// The finger joints of the grasp, by name.
    pub grasp: JointTable,
    /// Ferrari-Canny quality at the nominal pose.
    pub epsilon: Real,
    /// Fraction of perturbed poses still grasped.
    pub robustness: Real,
    /// Fraction of perturbed poses the arm still gets a plan to
    /// ([`ReachRobustness`]).
    pub reach: Real,
    /// Smallest distance of the open hand from the object (m).
    pub clearance_m: Real,
}

impl SynthesizedGrasp {
    /// The scenario's grasp block for it.
    #[must_use]
    pub fn block(&self) -> String {
        render_block(&self.palm.object_from_palm, &self.pregrasp, &self.grasp)
    }
}

/// How many palm poses got how far: why no grasp was found, when none was.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tally {
    /// The object's narrowest extent across any direction (m).
    pub narrowest_m: Real,
    /// The widest the open hand gets between the thumb's pad and the
    /// nearest other pad (m).
    pub widest_opening_m: Real,
    /// Palm poses tried.
    pub poses: usize,
    /// Whose open hand cleared the object and the table.
    pub cleared: usize,
    /// Whose open hand also surrounded the object.
    pub caged: usize,
    /// Whose every finger then touched the object.
    pub closed: usize,
    /// Whose every pad lay on the surface.
    pub on_pads: usize,
    /// In force closure.
    pub force_closure: usize,
    /// Verified as `palpate check` verifies (IK, table, cage, pads).
    pub verified: usize,
    /// Refused by that verification.
    pub refused: usize,
}

impl Tally {
    /// Why no grasp was found, in words.
    #[must_use]
    pub fn why_none(&self) -> String {
        if self.narrowest_m >= self.widest_opening_m {
            return format!(
                "the object is wider than the hand opens: {:.3} m at its narrowest, the thumb's \
                 pad and the nearest other pad at most {:.3} m apart",
                self.narrowest_m, self.widest_opening_m
            );
        }
        let stage = if self.cleared == 0 {
            "no open hand clears the object and the table: the object is wider than the hand \
             opens, or too close to the table for the hand"
        } else if self.caged == 0 {
            "no open hand surrounds the object: the object is wider than the hand opens"
        } else if self.closed == 0 {
            "no closing hand touches the object with every finger: the object is too small or \
             too thin for the hand"
        } else if self.on_pads == 0 {
            "the fingers touch the object with their sides, never with every pad"
        } else if self.force_closure == 0 {
            "no closed hand is in force closure"
        } else {
            "every grasp in force closure failed the check (IK from the start, the table)"
        };
        format!("{stage} ({})", self.counts())
    }

    /// How far the palm poses got, in numbers.
    #[must_use]
    pub fn counts(&self) -> String {
        format!(
            "narrowest {:.3} m, widest opening {:.3} m; of {} palm poses: {} cleared, {} caged, {} closed, {} on the pads, {} in force \
             closure; {} verified, {} refused by the check",
            self.narrowest_m,
            self.widest_opening_m,
            self.poses,
            self.cleared,
            self.caged,
            self.closed,
            self.on_pads,
            self.force_closure,
            self.verified,
            self.refused
        )
    }
}

/// What a search found.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthesis {
    /// The verified grasps, best first (at most the `top` asked for).
    pub grasps: Vec<SynthesizedGrasp>,
    /// How far the palm poses got.
    pub tally: Tally,
}

/// Why the search could not run.
#[derive(Debug, thiserror::Error)]
pub enum SynthesisError {
    /// The scenario's robot or object is unusable.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Its kinematics failed.
    #[error("{path}: {source}")]
    Kinematics {
        /// The scenario file.
        path: std::path::PathBuf,
        /// What failed.
        source: KinematicsError,
    },
    /// The object's model could not be built.
    #[error("{path}: field `object.mesh`: {detail}")]
    Object {
        /// The scenario file.
        path: std::path::PathBuf,
        /// What failed.
        detail: String,
    },
    /// The planner could not be run on a grasp.
    #[error("{path}: field `planner`: {source}")]
    Reach {
        /// The scenario file.
        path: std::path::PathBuf,
        /// What failed.
        source: palpate_planner::reach::ReachError,
    },
    /// The hand cannot grasp at all.
    #[error("{path}: field `robot.chains`: {detail}")]
    Hand {
        /// The scenario file.
        path: std::path::PathBuf,
        /// What is missing.
        detail: String,
    },
}

/// A closed grasp at the nominal pose, before robustness and verification.
#[derive(Debug, Clone)]
struct Closed {
    palm: PalmPose,
    pregrasp: Vec<Real>,
    grasp: Vec<Real>,
    /// The closing ratio that gave it, which the robustness draws reuse.
    ratio: Real,
    epsilon: Real,
    clearance_m: Real,
}

/// How far one palm pose got.
enum Reached {
    Nothing,
    Cleared,
    Caged,
    Closed,
    OnPads,
    Held(Box<Closed>),
}

/// The shared inputs of the search.
struct Search<'a> {
    model: &'a Model,
    parts: &'a RobotParts,
    hand: &'a Hand,
    object: &'a ObjectModel,
    start: &'a [Real],
    world_from_object: Pose,
    table_top_z: Real,
    friction: Real,
    options: &'a SynthesisOptions,
}

/// Searches the scenario's hand and object for grasps; the best `top`
/// that pass the check, ranked.
///
/// # Errors
/// [`SynthesisError`] when the robot, the object or the hand cannot be
/// used; finding no grasp is an empty [`Synthesis::grasps`], with the
/// [`Tally`] saying why.
pub fn synthesize(
    scenario: &Scenario,
    options: &SynthesisOptions,
    top: usize,
) -> Result<Synthesis, SynthesisError> {
    let path = scenario.source.clone();
    let kinematics = |source| SynthesisError::Kinematics {
        path: path.clone(),
        source,
    };
    let model = scenario.robot_model()?;
    let parts = scenario.robot_parts(&model)?;
    let mesh = scenario.object_mesh()?;
    let sdf = SdfOptions {
        cell_size_m: 0.0025,
        // Every threshold of the search lies well within 5 cm of the surface.
        margin_m: 0.05,
        ..SdfOptions::default()
    };
    let object = Arc::new(
        ObjectModel::from_mesh(mesh, &scenario.object.mesh, &sdf).map_err(|e| {
            SynthesisError::Object {
                path: path.clone(),
                detail: e.to_string(),
            }
        })?,
    );
    let hand = Hand::new(&model, &parts, options.motion.spacing_m).map_err(kinematics)?;
    if hand.fingers.len() < 2 {
        return Err(SynthesisError::Hand {
            path,
            detail: "a grasp needs a thumb and at least one more finger chain with a pad".into(),
        });
    }
    let start = scenario.start_configuration(&model);
    let search = Search {
        model: &model,
        parts: &parts,
        hand: &hand,
        object: &object,
        start: &start,
        world_from_object: scenario.world_from_object(),
        table_top_z: scenario.table.top_z(),
        friction: scenario.object.friction,
        options,
    };
    let palm_approach = search.palm_approach().map_err(kinematics)?;
    let poses = poses::palm_poses(
        &options.poses,
        &object.mesh().vertices,
        &object.centroid(),
        &search.world_from_object,
        &palm_approach,
    );
    let mut tally = Tally {
        poses: poses.len(),
        narrowest_m: narrowest(&object.mesh().vertices),
        widest_opening_m: search.widest_opening().map_err(kinematics)?,
        ..Tally::default()
    };
    if tally.narrowest_m >= tally.widest_opening_m {
        return Ok(Synthesis {
            grasps: Vec::new(),
            tally,
        });
    }
    let reached: Vec<Reached> = poses
        .par_iter()
        .map_init(|| model.new_scratch(), |fk, palm| search.try_pose(fk, palm))
        .collect();
    let mut closed = Vec::new();
    for r in reached {
        let depth = match r {
            Reached::Nothing => 0,
            Reached::Cleared => 1,
            Reached::Caged => 2,
            Reached::Closed => 3,
            Reached::OnPads => 4,
            Reached::Held(c) => {
                closed.push(*c);
                5
            }
        };
        tally.cleared += usize::from(depth >= 1);
        tally.caged += usize::from(depth >= 2);
        tally.closed += usize::from(depth >= 3);
        tally.on_pads += usize::from(depth >= 4);
        tally.force_closure += usize::from(depth >= 5);
    }
    // Stable: equal qualities keep the poses' order.
    closed.sort_by(|a, b| b.epsilon.total_cmp(&a.epsilon));
    closed.truncate(options.shortlist);
    let robustness: Vec<Real> = closed
        .par_iter()
        .enumerate()
        .map_init(
            || model.new_scratch(),
            |fk, (i, c)| search.robustness(fk, c, derive_seed(options.seed, i as u64)),
        )
        .collect();
    let mut ranked: Vec<(Closed, Real)> = closed.into_iter().zip(robustness).collect();
    ranked.sort_by(|(a, ra), (b, rb)| {
        rb.total_cmp(ra)
            .then(b.epsilon.total_cmp(&a.epsilon))
            .then(b.clearance_m.total_cmp(&a.clearance_m))
    });
    let wanted = if options.reach.draws == 0 {
        top
    } else {
        top.max(options.reach.candidates)
    };
    let mut grasps = Vec::new();
    for (c, robustness) in ranked {
        if grasps.len() >= wanted {
            break;
        }
        let found = search.named(&c, robustness);
        if search.verified(scenario, &found).map_err(kinematics)? {
            tally.verified += 1;
            grasps.push(found);
        } else {
            tally.refused += 1;
        }
    }
    let reach = ReachCheck::new(
        scenario,
        &model,
        &parts,
        object.clone(),
        &start,
        &options.reach,
    );
    // Each grasp with its own planner and stream: the figures do not
    // depend on the order or the threads they are measured in.
    let reaches: Vec<Result<Real, SynthesisError>> = grasps
        .par_iter()
        .enumerate()
        .map(|(i, found)| {
            // As a trial's world reads the scenario's pre-grasp.
            let pregrasp = joint_pairs(&model, &found.pregrasp);
            reach
                .fraction(
                    &found.palm.object_from_palm,
                    &pregrasp,
                    derive_seed(derive_seed(options.seed, REACH_STREAM), i as u64),
                )
                .map_err(|source| SynthesisError::Reach {
                    path: path.clone(),
                    source,
                })
        })
        .collect();
    for (found, r) in grasps.iter_mut().zip(reaches) {
        found.reach = r?;
    }
    // Stable: equal products keep the order by robustness, quality and
    // clearance.
    grasps.sort_by(|a, b| (b.robustness * b.reach).total_cmp(&(a.robustness * a.reach)));
    grasps.truncate(top);
    Ok(Synthesis { grasps, tally })
}

/// The stream of the reach draws, apart from the robustness draws'.
const REACH_STREAM: u64 = 0x0072_6561_6368;

impl Search<'_> {
    /// The palm-frame direction from the palm towards the middle of the
    /// hand's cage (between the thumb's pad and the other pads) at the
    /// most closed pre-grasp: what each approach direction is aligned with.
    fn palm_approach(&self) -> Result<Vector3<Real>, KinematicsError> {
        let opening = self
            .options
            .motion
            .openings_rad
            .first()
            .copied()
            .unwrap_or(0.0);
        let q = self.hand.open(self.model, self.start, opening);
        let mut fk = self.model.new_scratch();
        self.model.forward_kinematics(&q, &mut fk)?;
        let palm_from_world = fk.world_from_link(self.hand.palm).inverse();
        let pad = |i: usize| {
            palm_from_world
                * Point3::from(
                    fk.world_from_link(self.hand.fingers[i].pad)
                        .translation
                        .vector,
                )
        };
        let others = (1..self.hand.fingers.len())
            .map(|i| pad(i).coords)
            .sum::<Vector3<Real>>()
            / (self.hand.fingers.len() - 1) as Real;
        let middle = 0.5 * (pad(0).coords + others);
        Ok(middle.try_normalize(1e-9).unwrap_or_else(Vector3::z))
    }

    /// The largest distance, over the pre-grasp openings, between the
    /// thumb's pad and the nearest other pad.
    fn widest_opening(&self) -> Result<Real, KinematicsError> {
        let mut fk = self.model.new_scratch();
        let mut widest: Real = 0.0;
        for &opening in &self.options.motion.openings_rad {
            let q = self.hand.open(self.model, self.start, opening);
            self.model.forward_kinematics(&q, &mut fk)?;
            let pad = |i: usize| {
                fk.world_from_link(self.hand.fingers[i].pad)
                    .translation
                    .vector
            };
            let nearest = (1..self.hand.fingers.len())
                .map(|i| (pad(i) - pad(0)).norm())
                .fold(Real::INFINITY, Real::min);
            widest = widest.max(nearest);
        }
        Ok(widest)
    }

    /// How far the palm pose `palm` gets at the nominal pose.
    fn try_pose(&self, fk: &mut FkScratch, palm: &PalmPose) -> Reached {
        let Some((pregrasp, clearance_m)) = self.open_hand(fk, &palm.object_from_palm) else {
            return Reached::Nothing;
        };
        if !self.cages(fk, &palm.object_from_palm) {
            return Reached::Cleared;
        }
        // The first closing ratio whose pads land on the surface in force
        // closure; how far the best of them got otherwise.
        let mut reached = Reached::Caged;
        for &ratio in &self.options.motion.closing_ratios {
            let Some((grasp, tips)) =
                self.closed_tips(fk, &pregrasp, &palm.object_from_palm, ratio)
            else {
                continue;
            };
            if !self.on_pads(&tips) {
                if matches!(reached, Reached::Caged) {
                    reached = Reached::Closed;
                }
                continue;
            }
            match fingertip_quality(&tips, self.object, self.friction) {
                Ok(q) if q.force_closure => {
                    return Reached::Held(Box::new(Closed {
                        palm: *palm,
                        pregrasp,
                        grasp,
                        ratio,
                        epsilon: q.epsilon,
                        clearance_m,
                    }));
                }
                _ => reached = Reached::OnPads,
            }
        }
        reached
    }

    /// The most closed pre-grasp whose hand clears the object and the
    /// table by the margin, with its clearance from the object.
    fn open_hand(&self, fk: &mut FkScratch, object_from_palm: &Pose) -> Option<(Vec<Real>, Real)> {
        let margin = self.options.min_clearance_m;
        self.options
            .motion
            .openings_rad
            .iter()
            .find_map(|&opening| {
                let q = self.hand.open(self.model, self.start, opening);
                self.model.forward_kinematics(&q, fk).ok()?;
                let object_from_world = self.hand.object_from_world(fk, object_from_palm);
                let (object_m, table_m) = self.hand.clearances(
                    fk,
                    &object_from_world,
                    self.object,
                    &self.world_from_object,
                    self.table_top_z,
                );
                (object_m >= margin && table_m >= margin).then_some((q, object_m))
            })
    }

    /// True when the object's centroid projects strictly between the
    /// thumb's pad and each other pad (as `palpate check` asks), at the
    /// configuration in `fk`.
    fn cages(&self, fk: &FkScratch, object_from_palm: &Pose) -> bool {
        let object_from_world = self.hand.object_from_world(fk, object_from_palm);
        let pad = |i: usize| {
            object_from_world
                * Point3::from(
                    fk.world_from_link(self.hand.fingers[i].pad)
                        .translation
                        .vector,
                )
        };
        let thumb = pad(0);
        let centre = self.object.centroid();
        (1..self.hand.fingers.len()).all(|i| {
            let d = pad(i) - thumb;
            let t = (centre - thumb).dot(&d) / d.norm_squared();
            t > 0.0 && t < 1.0
        })
    }

    /// Closes the hand from `pregrasp` against the object, seen from a palm
    /// at `object_from_palm` (the nominal pose's, or one of a perturbed
    /// pose); the grasp and its pads' contacts. `None` when a finger closes
    /// on nothing.
    fn closed_tips(
        &self,
        fk: &mut FkScratch,
        pregrasp: &[Real],
        object_from_palm: &Pose,
        ratio: Real,
    ) -> Option<(Vec<Real>, Vec<TipContact>)> {
        let closing = Closing {
            model: self.model,
            object: self.object,
            object_from_palm,
            motion: &self.options.motion,
        };
        let grasp = self.hand.close(&closing, fk, pregrasp, ratio)?;
        self.model.forward_kinematics(&grasp, fk).ok()?;
        let world_from_object = self.hand.object_from_world(fk, object_from_palm).inverse();
        let tips = fingertip_contacts(self.parts, fk, self.object, &world_from_object);
        Some((grasp, tips))
    }

    /// True when every pad lies on the surface.
    fn on_pads(&self, tips: &[TipContact]) -> bool {
        tips.iter()
            .all(|t| t.distance_m.abs() <= self.options.tip_tolerance_m)
    }

    /// The fraction of perturbed object poses at which `c`'s pre-grasp
    /// still clears the object and its closed hand is in force closure.
    fn robustness(&self, fk: &mut FkScratch, c: &Closed, seed: u64) -> Real {
        let spec = &self.options.robustness;
        if spec.draws == 0 {
            return 0.0;
        }
        let mut rng = seeded_rng(seed);
        let centroid = self.object.centroid();
        let mut held = 0;
        for _ in 0..spec.draws {
            let moved = perturbation(&mut rng, spec.linear_m, spec.angular_rad, &centroid);
            // The hand stays where it was planned for the nominal pose; in
            // the frame of the moved object it is at `moved^-1 * palm`.
            let object_from_palm = moved.inverse() * c.palm.object_from_palm;
            if self.model.forward_kinematics(&c.pregrasp, fk).is_err() {
                continue;
            }
            let object_from_world = self.hand.object_from_world(fk, &object_from_palm);
            let (object_m, _) = self.hand.clearances(
                fk,
                &object_from_world,
                self.object,
                &self.world_from_object,
                Real::NEG_INFINITY,
            );
            if object_m <= 0.0 {
                continue;
            }
            let Some((_, tips)) = self.closed_tips(fk, &c.pregrasp, &object_from_palm, c.ratio)
            else {
                continue;
            };
            if self.on_pads(&tips)
                && fingertip_quality(&tips, self.object, self.friction)
                    .is_ok_and(|q| q.force_closure)
            {
                held += 1;
            }
        }
        held as Real / spec.draws as Real
    }

    /// `c` with its finger joints named.
    fn named(&self, c: &Closed, robustness: Real) -> SynthesizedGrasp {
        let names = self.model.joint_names();
        let table = |q: &[Real]| -> JointTable {
            self.hand
                .fingers
                .iter()
                .flat_map(|f| f.joints.iter())
                .map(|&j| (names[j].clone(), q[j]))
                .collect()
        };
        SynthesizedGrasp {
            palm: c.palm,
            pregrasp: table(&c.pregrasp),
            grasp: table(&c.grasp),
            epsilon: c.epsilon,
            robustness,
            reach: 1.0,
            clearance_m: c.clearance_m,
        }
    }

    /// True when `palpate check` would accept `found` as the scenario's
    /// grasp.
    fn verified(
        &self,
        scenario: &Scenario,
        found: &SynthesizedGrasp,
    ) -> Result<bool, KinematicsError> {
        let mut with = scenario.clone();
        with.grasp.object_from_palm = PoseSpec::of(&found.palm.object_from_palm);
        with.grasp.pregrasp = found.pregrasp.clone();
        with.grasp.grasp = found.grasp.clone();
        let options = GraspCheckOptions::default();
        let check = check_grasp(&with, self.model, self.object, &options)?;
        Ok(matches!(check.ik, IkOutcome::Converged { .. }) && check.problems(&options).is_empty())
    }
}

/// The smallest extent of `vertices` along any of a spread of directions
/// over the sphere: how wide the object is at its narrowest.
fn narrowest(vertices: &[Point3<Real>]) -> Real {
    poses::sphere_directions(256)
        .iter()
        .map(|d| {
            let (lo, hi) = vertices
                .iter()
                .map(|v| v.coords.dot(d))
                .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                });
            hi - lo
        })
        .fold(Real::INFINITY, Real::min)
}
