//! The trace of one trial: what happened, iteration by iteration, in enough
//! detail to draw it (`palpate plot`) or replay it: the hypotheses, a
//! fixed-size subsample of the particles before and after each update, the
//! planned and the executed trajectories with the palm and fingertip world
//! positions, the contacts, how each iteration ended, the weight the
//! iteration's touch gave each sampled particle, the hand's outline at the
//! goal, and once per trial the camera's cloud, the object's convex hull
//! and, marked as scoring only, the true pose and each goal's error. The
//! format is versioned ([`TRACE_FORMAT_VERSION`]) and described in
//! `docs/trace.md`; the fields added since version 1 was first written have
//! defaults, so that older traces still read.
//!
//! Tracing only observes: it draws no random number, changes no belief and
//! no record, so a traced trial's record is the untraced one's, bit for bit.

use std::path::Path;

use palpate_belief::{Belief, ParticleScore, log_sum_exp};
use palpate_geometry::math::{Point3, Pose, Real};
use palpate_kinematics::{JointTrajectory, LinkId, LinkSamples};
use serde::{Deserialize, Serialize};

use crate::report::{ContactRecord, IterationOutcome, IterationRecord, PoseError};
use crate::world::World;

/// The value of [`TrialTrace::format`].
pub const TRACE_FORMAT: &str = "palpate-trace";
/// The version of the trace format, raised whenever a field changes meaning
/// or disappears.
pub const TRACE_FORMAT_VERSION: u32 = 1;
/// Particles in each subsample of the belief (all of them when the belief
/// has fewer).
pub const TRACE_PARTICLES: usize = 200;
/// Spacing of the samples on the hand's link surfaces whose hull is the
/// hand's outline at the goal (m).
const HAND_SAMPLE_SPACING_M: Real = 0.01;

/// A pose as a translation and a unit quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TracePose {
    /// Translation (m).
    pub t: [Real; 3],
    /// Rotation as a unit quaternion `[x, y, z, w]`.
    pub q: [Real; 4],
}

impl TracePose {
    /// The pose's record.
    #[must_use]
    pub fn of(pose: &Pose) -> Self {
        let q = pose.rotation.quaternion().coords;
        Self {
            t: pose.translation.vector.into(),
            q: [q.x, q.y, q.z, q.w],
        }
    }

    /// The pose it records.
    #[must_use]
    pub fn pose(&self) -> Pose {
        let [x, y, z, w] = self.q;
        Pose::from_parts(
            nalgebra::Translation3::new(self.t[0], self.t[1], self.t[2]),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        )
    }

    /// Heading of the pose's x axis in the world's horizontal plane (rad).
    #[must_use]
    pub fn yaw(&self) -> Real {
        let x = self.pose().rotation * nalgebra::Vector3::x();
        x.y.atan2(x.x)
    }
}

/// A link of the hand whose world position the trace follows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TracedLink {
    /// The chain's name (`[[robot.chains]]`).
    pub chain: String,
    /// The link's name in the URDF.
    pub link: String,
}

/// What only the truth can tell; never seen by the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TraceScoring {
    /// The object's true pose, `world_from_object`.
    pub true_pose: TracePose,
}

/// The trace of one trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialTrace {
    /// Always [`TRACE_FORMAT`].
    pub format: String,
    /// [`TRACE_FORMAT_VERSION`].
    pub format_version: u32,
    /// The scenario file.
    pub scenario: String,
    /// The trial, 1-based.
    pub trial: usize,
    /// The run's master seed.
    pub seed: u64,
    /// The robot's URDF, as the scenario resolved it, made absolute (for a
    /// replay; a relative path is read from the trace file's directory).
    pub robot_urdf: String,
    /// The object's mesh, as [`Self::robot_urdf`].
    pub object_mesh: String,
    /// The actuated joints, in the order of every configuration.
    pub joint_names: Vec<String>,
    /// The links whose positions each path holds: the palm, then each
    /// tactile sensor's link.
    pub links: Vec<TracedLink>,
    /// The object's volume centroid in its own frame (m): a particle's
    /// position on the plots is its pose applied to it.
    pub object_centroid: [Real; 3],
    /// The vertices of the convex hull of the object's mesh, in its own
    /// frame (m): its outline on the table plane at a pose is the hull of
    /// their projections. Empty in traces written before it existed.
    #[serde(default)]
    pub object_hull: Vec<[Real; 3]>,
    /// The table box: centre and half extents (m, world frame).
    pub table_centre: [Real; 3],
    /// Half extents of the table box (m).
    pub table_half_extents: [Real; 3],
    /// The camera's cloud in the world frame as the robot believes it (the
    /// miscalibrated camera pose); empty when the capture failed.
    pub cloud: Vec<[Real; 3]>,
    /// Scoring only: `None` when the setup failed before the truth was read.
    pub scoring: Option<TraceScoring>,
    /// One per strategy run, in the report's order; empty when the setup
    /// failed.
    pub strategies: Vec<StrategyTrace>,
}

/// The trace of one strategy's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategyTrace {
    /// The strategy's name (`single`, `regrasp`, ...).
    pub strategy: String,
    /// One per iteration, as in the record.
    pub iterations: Vec<IterationTrace>,
}

/// The trace of one iteration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationTrace {
    /// The hypotheses `p1..pk` drawn at the iteration's start.
    pub hypotheses: Vec<TracePose>,
    /// The hypothesis (1-based) the executed plan went to; `None` when
    /// nothing was planned.
    pub goal_hypothesis: Option<usize>,
    /// The belief at the iteration's start.
    pub particles_before: ParticleSample,
    /// The trajectory executed (as planned); `None` when nothing was planned.
    pub planned: Option<PathTrace>,
    /// What the robot traversed up to the guard (or to the end).
    pub executed: Option<PathTrace>,
    /// The contacts of the iteration, as in the record.
    pub contacts: Vec<ContactRecord>,
    /// The belief after the update; `None` when there was none.
    pub particles_after: Option<ParticleSample>,
    /// How the iteration ended, as in the record; `None` in traces written
    /// before it existed.
    #[serde(default)]
    pub outcome: Option<IterationOutcome>,
    /// Scoring only: the goal's error, as in the record's
    /// `scoring.goal_error`.
    #[serde(default)]
    pub goal_error: Option<PoseError>,
    /// The weight the iteration's update gave each particle of
    /// `particles_before` (their prior weight times the evidence's
    /// likelihood, normalised over the whole belief, before any
    /// resampling): what the touch said of each. `None` without an update.
    #[serde(default)]
    pub touch_weights: Option<Vec<Real>>,
    /// The hand at the goal: for each of the hand's links (the palm's, then
    /// the fingers', sampled every 1 cm on their collision surfaces), the
    /// vertices of the convex hull of its samples at the planned
    /// trajectory's last configuration, world frame (m). Empty when nothing
    /// was planned.
    #[serde(default)]
    pub hand_at_goal: Vec<Vec<[Real; 3]>>,
}

/// A fixed-size subsample of a belief: the particles at evenly spaced
/// indices (no random draw), each with its weight in the whole belief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSample {
    /// Particles in the whole belief.
    pub count: usize,
    /// The whole belief's effective sample size.
    pub ess: Real,
    /// Index in the belief of each particle kept.
    pub indices: Vec<usize>,
    /// Their poses, `world_from_object`.
    pub poses: Vec<TracePose>,
    /// Their normalised weights in the whole belief (summing to 1 over all
    /// `count` particles, not over the subsample).
    pub weights: Vec<Real>,
}

impl ParticleSample {
    /// [`TRACE_PARTICLES`] particles of `belief` at evenly spaced indices.
    #[must_use]
    pub fn of(belief: &Belief) -> Self {
        let count = belief.len();
        let kept = count.min(TRACE_PARTICLES);
        let indices: Vec<usize> = (0..kept).map(|k| k * count / kept.max(1)).collect();
        let weights = belief.normalized_weights();
        Self {
            count,
            ess: belief.effective_sample_size(),
            poses: indices
                .iter()
                .map(|&i| TracePose::of(&belief.poses()[i]))
                .collect(),
            weights: indices.iter().map(|&i| weights[i]).collect(),
            indices,
        }
    }
}

/// A timed path in joint space with the world positions of the traced links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathTrace {
    /// Time of each configuration (s, trajectory time).
    pub times_secs: Vec<Real>,
    /// The configurations (rad, the order of `joint_names`).
    pub configurations: Vec<Vec<Real>>,
    /// For each traced link (the order of `links`), its world position at
    /// each configuration (m).
    pub link_positions: Vec<Vec<[Real; 3]>>,
}

impl PathTrace {
    fn new(
        world: &World,
        links: &[LinkId],
        times: Vec<Real>,
        configurations: Vec<Vec<Real>>,
    ) -> Self {
        let model = world.model();
        let mut scratch = model.new_scratch();
        let mut link_positions = vec![Vec::with_capacity(configurations.len()); links.len()];
        for q in &configurations {
            // The configurations are the planner's or the testbed's, finite
            // and of the model's size; a failure leaves a gap, never a panic.
            if model.forward_kinematics(q, &mut scratch).is_err() {
                continue;
            }
            for (positions, &link) in link_positions.iter_mut().zip(links) {
                positions.push(scratch.world_from_link(link).translation.vector.into());
            }
        }
        Self {
            times_secs: times,
            configurations,
            link_positions,
        }
    }
}

/// `path` made absolute against the working directory (as it was when the
/// scenario was read), so that a trace names its files wherever it is read.
fn absolute(path: &Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

/// The vertices of the convex hull of `points`, in input order; the points
/// themselves when they span no volume (the hull cannot be built).
fn hull_vertices(points: Vec<[Real; 3]>) -> Vec<[Real; 3]> {
    let Ok(hull) = palpate_grasp::hull::convex_hull(&points) else {
        return points;
    };
    let mut on_hull = vec![false; points.len()];
    for facet in hull.facets() {
        for &v in &facet.vertices {
            on_hull[v] = true;
        }
    }
    points
        .into_iter()
        .zip(on_hull)
        .filter_map(|(p, kept)| kept.then_some(p))
        .collect()
}

/// The links a trace follows: the palm link, then each sensor's.
fn traced_links(world: &World) -> Vec<TracedLink> {
    let (model, parts) = (world.model(), world.parts());
    let palm_link = model.link_name(parts.palm()).to_owned();
    let palm = TracedLink {
        // A palm link in no chain is named after itself.
        chain: parts
            .chain_of_link(parts.palm())
            .map_or_else(|| palm_link.clone(), |c| parts.name(c).to_owned()),
        link: palm_link,
    };
    std::iter::once(palm)
        .chain(world.observed_robot().sensors().iter().map(|s| TracedLink {
            chain: s.chain.clone(),
            link: s.link.clone(),
        }))
        .collect()
}

impl TrialTrace {
    /// The trace of trial `trial` (1-based) before anything ran: the
    /// header, no cloud, no truth, no strategy.
    #[must_use]
    pub fn new(world: &World, trial: usize, seed: u64) -> Self {
        let scenario = world.scenario();
        Self {
            format: TRACE_FORMAT.into(),
            format_version: TRACE_FORMAT_VERSION,
            scenario: scenario.source.display().to_string(),
            trial,
            seed,
            robot_urdf: absolute(&scenario.robot.urdf),
            object_mesh: absolute(&scenario.object.mesh),
            joint_names: world.model().joint_names().to_vec(),
            links: traced_links(world),
            object_centroid: world.object().centroid().coords.into(),
            object_hull: hull_vertices(
                world
                    .object()
                    .mesh()
                    .vertices
                    .iter()
                    .map(|v| v.coords.into())
                    .collect(),
            ),
            table_centre: scenario.table.centre,
            table_half_extents: scenario.table.half_extents,
            cloud: Vec::new(),
            scoring: None,
            strategies: Vec::new(),
        }
    }

    /// Writes the trace as compact JSON.
    ///
    /// # Errors
    /// The file's name and what the system said.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let json = serde_json::to_string(self)
            .map_err(|e| format!("{}: cannot serialise the trace: {e}", path.display()))?;
        std::fs::write(path, json).map_err(|e| format!("{}: cannot write: {e}", path.display()))
    }

    /// Reads a trace, checking its format and version.
    ///
    /// # Errors
    /// The file's name and what is wrong (serde names the field and the
    /// line).
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses a trace from JSON text, checking its format and version.
    ///
    /// # Errors
    /// What is wrong (the field and the line, or the format).
    pub fn parse(text: &str) -> Result<Self, String> {
        #[derive(Deserialize)]
        struct Header {
            format: Option<String>,
            format_version: Option<u32>,
        }
        let header: Header = serde_json::from_str(text).map_err(|e| format!("not a trace: {e}"))?;
        if header.format.as_deref() != Some(TRACE_FORMAT) {
            return Err(format!("not a trace: `format` is not \"{TRACE_FORMAT}\""));
        }
        if header.format_version != Some(TRACE_FORMAT_VERSION) {
            return Err(format!(
                "`format_version` is {:?}; this palpate reads version {TRACE_FORMAT_VERSION}",
                header.format_version
            ));
        }
        let mut deserializer = serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(&mut deserializer)
            .map_err(|e| format!("malformed trace: field `{}`: {}", e.path(), e.inner()))
    }
}

/// Records one strategy's run as it goes; [`crate::trial`] calls it at a
/// few points of the loop.
pub(crate) struct StrategyTracer {
    links: Vec<LinkId>,
    /// The hand's links (the palm's and the fingers') with their surface
    /// samples in the link frame.
    hand: Vec<(LinkId, Vec<Point3<Real>>)>,
    trace: StrategyTrace,
}

/// The palm link and every link of the hand's chains, each with its
/// surface samples (link frame); a link without collision geometry, or
/// whose geometry cannot be read, is left out of the outline.
fn hand_samples(world: &World) -> Vec<(LinkId, Vec<Point3<Real>>)> {
    let (model, parts) = (world.model(), world.parts());
    let mut links = vec![parts.palm()];
    for part in parts.parts().iter().filter(|p| p.role.is_hand()) {
        links.extend(part.chain.links.iter().filter(|l| **l != parts.palm()));
    }
    links
        .into_iter()
        .filter_map(|link| {
            let shapes = model.link_collision(link).ok()?;
            let samples = LinkSamples::from_shapes(shapes, HAND_SAMPLE_SPACING_M)?;
            Some((link, samples.points))
        })
        .collect()
}

impl StrategyTracer {
    pub(crate) fn new(world: &World, strategy: &str) -> Self {
        let model = world.model();
        Self {
            links: traced_links(world)
                .iter()
                .filter_map(|l| model.link_index(&l.link))
                .collect(),
            hand: hand_samples(world),
            trace: StrategyTrace {
                strategy: strategy.into(),
                iterations: Vec::new(),
            },
        }
    }

    /// An iteration starts from `belief` with these hypotheses.
    pub(crate) fn begin(&mut self, belief: &Belief, hypotheses: &[Pose]) {
        self.trace.iterations.push(IterationTrace {
            hypotheses: hypotheses.iter().map(TracePose::of).collect(),
            goal_hypothesis: None,
            particles_before: ParticleSample::of(belief),
            planned: None,
            executed: None,
            contacts: Vec::new(),
            particles_after: None,
            outcome: None,
            goal_error: None,
            touch_weights: None,
            hand_at_goal: Vec::new(),
        });
    }

    /// Each hand link's hull at `q` (world frame); empty when `q` is not a
    /// configuration of the model.
    fn hand_at(&self, world: &World, q: &[Real]) -> Vec<Vec<[Real; 3]>> {
        let model = world.model();
        let mut scratch = model.new_scratch();
        if model.forward_kinematics(q, &mut scratch).is_err() {
            return Vec::new();
        }
        self.hand
            .iter()
            .map(|(link, points)| {
                let world_from_link = scratch.world_from_link(*link);
                hull_vertices(
                    points
                        .iter()
                        .map(|p| (world_from_link * p).coords.into())
                        .collect(),
                )
            })
            .collect()
    }

    /// The trajectory about to be executed and what was traversed of it.
    pub(crate) fn executed(
        &mut self,
        world: &World,
        planned: &JointTrajectory,
        traversed: &[(Real, Vec<Real>)],
    ) {
        let hand = planned
            .configurations
            .last()
            .map_or_else(Vec::new, |q| self.hand_at(world, q));
        let links = &self.links;
        if let Some(it) = self.trace.iterations.last_mut() {
            it.hand_at_goal = hand;
            it.planned = Some(PathTrace::new(
                world,
                links,
                planned.times_secs.clone(),
                planned.configurations.clone(),
            ));
            it.executed = Some(PathTrace::new(
                world,
                links,
                traversed.iter().map(|(t, _)| *t).collect(),
                traversed.iter().map(|(_, q)| q.clone()).collect(),
            ));
        }
    }

    /// The update is about to apply `scores` to `belief` (the iteration's
    /// starting belief), a contradicted particle's non-finite likelihood
    /// counting as `penetration_log_likelihood` as the update counts it.
    pub(crate) fn touched(
        &mut self,
        belief: &Belief,
        scores: &[ParticleScore],
        penetration_log_likelihood: Real,
    ) {
        let Some(it) = self.trace.iterations.last_mut() else {
            return;
        };
        let log: Vec<Real> = belief
            .log_weights()
            .iter()
            .zip(scores)
            .map(|(w, s)| {
                w + if s.log_likelihood.is_finite() {
                    s.log_likelihood
                } else {
                    penetration_log_likelihood
                }
            })
            .collect();
        let total = log_sum_exp(&log);
        it.touch_weights = Some(
            it.particles_before
                .indices
                .iter()
                .map(|&i| log.get(i).map_or(0.0, |l| (l - total).exp()))
                .collect(),
        );
    }

    /// The iteration ended with this record and this belief.
    pub(crate) fn end(&mut self, belief: &Belief, rec: &IterationRecord) {
        if let Some(it) = self.trace.iterations.last_mut() {
            it.goal_hypothesis = rec.goal_hypothesis;
            it.outcome = Some(rec.outcome.clone());
            it.goal_error = rec.scoring.goal_error;
            it.contacts.clone_from(&rec.contacts);
            it.particles_after = rec.update.map(|_| ParticleSample::of(belief));
        }
    }

    pub(crate) fn finish(self) -> StrategyTrace {
        self.trace
    }
}
