//! The hand as the search sees it: the palm and its finger chains (the
//! scenario's `[robot] palm` and the `finger` chains with a pad, the first
//! the thumb), points sampled on their collision surfaces, and the two
//! motions of a grasp: opening the fingers to a pre-grasp, and closing each
//! along one line in joint space until it first touches the object.
//!
//! Everything is measured in the object frame against the object's signed
//! distance grid (tens of ns a point), so a closure costs about a
//! millisecond and thousands of palm poses can be tried.

use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::object_model::ObjectModel;
use palpate_kinematics::{FkScratch, KinematicsError, LinkId, LinkSamples, Model, RobotParts};

/// How the fingers open and close.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerMotion {
    /// Proximal flexions of the pre-grasp tried, most closed first (rad):
    /// the first whose open hand clears the object is taken, so that the
    /// hand cages the object as tightly as its clearance allows.
    pub openings_rad: Vec<Real>,
    /// Middle-joint motion per unit of proximal motion while closing (the
    /// fingertips curl as the fingers swing in), tried in turn until the
    /// pads land on the surface: a little curl suits a wide object, more a
    /// narrow one.
    pub closing_ratios: Vec<Real>,
    /// Largest proximal closing motion (rad), within the joint's limit.
    pub max_closing_rad: Real,
    /// A finger touches when a sample point of its links is this close to
    /// the surface (m).
    pub contact_m: Real,
    /// Spacing of the sample points on the hand's links (m).
    pub spacing_m: Real,
}

impl Default for FingerMotion {
    fn default() -> Self {
        Self {
            openings_rad: vec![1.0, 0.8, 0.55, 0.3, 0.0],
            closing_ratios: vec![0.2, 0.6, 1.0],
            max_closing_rad: 1.4,
            contact_m: 5e-4,
            spacing_m: 0.003,
        }
    }
}

/// Sample points on one link's collision surfaces, with their bounding
/// sphere (link frame), which lets a far link be skipped in one lookup.
#[derive(Debug, Clone)]
struct LinkPoints {
    link: LinkId,
    points: Vec<Point3<Real>>,
    centre: Point3<Real>,
    radius: Real,
}

/// One finger chain.
#[derive(Debug, Clone)]
pub struct Finger {
    /// Its chain's name.
    pub name: String,
    /// Its actuated joints (indices in `q`).
    pub joints: Vec<usize>,
    /// The joint that swings it in (the second-to-last of its joints; the
    /// only one of a one-joint finger). Joints before it (abduction) stay
    /// at 0.
    pub proximal: usize,
    /// The joint that curls it (the last), if it has two or more.
    pub middle: Option<usize>,
    /// Its pad frame.
    pub pad: LinkId,
    /// Sample points of its links, in each link's frame.
    samples: Vec<LinkPoints>,
    /// Those of the links its middle joint moves (empty without one).
    curl_samples: Vec<LinkPoints>,
    /// The largest distance of a sample point from its proximal joint (m):
    /// no point moves faster than this per radian of a joint.
    reach_m: Real,
}

/// The palm and the fingers.
#[derive(Debug, Clone)]
pub struct Hand {
    /// The palm link: the grasp's `object_from_palm` is its frame.
    pub palm: LinkId,
    /// The fingers, the thumb first.
    pub fingers: Vec<Finger>,
    /// Sample points of the palm and of every hand link that is in no
    /// finger (the wrist), in each link's frame.
    rigid: Vec<LinkPoints>,
}

/// What a closure is measured against: the robot, the object, where the
/// palm is in the object's frame, and how the fingers move.
#[derive(Clone, Copy)]
pub struct Closing<'a> {
    /// The robot.
    pub model: &'a Model,
    /// The object, its grid in particular.
    pub object: &'a ObjectModel,
    /// The palm in the object frame.
    pub object_from_palm: &'a Pose,
    /// How the fingers open and close.
    pub motion: &'a FingerMotion,
}

impl Closing<'_> {
    /// The smallest signed distance of `links`' sample points at
    /// configuration `q` (`NEG_INFINITY` when `q` is not a configuration).
    fn clearance(&self, hand: &Hand, links: &[LinkPoints], fk: &mut FkScratch, q: &[Real]) -> Real {
        if self.model.forward_kinematics(q, fk).is_err() {
            return Real::NEG_INFINITY;
        }
        let object_from_world = hand.object_from_world(fk, self.object_from_palm);
        sampled_clearance(links, fk, &object_from_world, self.object)
    }
}

impl Hand {
    /// The hand of `parts`, its links sampled every `spacing_m`.
    ///
    /// # Errors
    /// When a link's collision geometry cannot be read.
    pub fn new(
        model: &Model,
        parts: &RobotParts,
        spacing_m: Real,
    ) -> Result<Self, KinematicsError> {
        let sample = |link: LinkId| -> Result<LinkPoints, KinematicsError> {
            Ok(
                match LinkSamples::from_shapes(model.link_collision(link)?, spacing_m) {
                    Some(s) => LinkPoints {
                        link,
                        points: s.points,
                        centre: s.centre,
                        radius: s.radius,
                    },
                    None => LinkPoints {
                        link,
                        points: Vec::new(),
                        centre: Point3::origin(),
                        radius: 0.0,
                    },
                },
            )
        };
        let mut fk = model.new_scratch();
        model.forward_kinematics(&vec![0.0; model.dof()], &mut fk)?;
        let mut fingers = Vec::new();
        let mut finger_links = Vec::new();
        for (part, pad) in parts.fingers() {
            let joints = part.chain.joints.clone();
            let (proximal, middle) = match joints.len() {
                0 => continue,
                1 => (joints[0], None),
                n => (joints[n - 2], Some(joints[n - 1])),
            };
            finger_links.extend(part.chain.links.iter().copied());
            let samples: Vec<_> = part
                .chain
                .links
                .iter()
                .map(|&l| sample(l))
                .collect::<Result<_, _>>()?;
            let moved = match middle {
                Some(j) => links_moved_by(model, j, &part.chain.links)?,
                None => Vec::new(),
            };
            let curl_samples = samples
                .iter()
                .filter(|l| moved.contains(&l.link))
                .cloned()
                .collect();
            let joint_origin = fk
                .world_from_link(model.actuated_joint(proximal).child)
                .translation
                .vector;
            let reach_m = samples
                .iter()
                .flat_map(|l| {
                    let world_from_link = *fk.world_from_link(l.link);
                    l.points
                        .iter()
                        .map(move |p| ((world_from_link * p).coords - joint_origin).norm())
                })
                .fold(0.0, Real::max);
            fingers.push(Finger {
                name: part.name.clone(),
                joints,
                proximal,
                middle,
                pad,
                samples,
                curl_samples,
                reach_m,
            });
        }
        let rigid = parts
            .parts()
            .iter()
            .filter(|p| p.role.is_hand())
            .flat_map(|p| p.chain.links.iter().copied())
            .chain(std::iter::once(parts.palm()))
            .filter(|l| !finger_links.contains(l))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .map(sample)
            .collect::<Result<_, _>>()?;
        Ok(Self {
            palm: parts.palm(),
            fingers,
            rigid,
        })
    }

    /// `q` with every finger joint at its pre-grasp for proximal flexion
    /// `opening` (clamped into each joint's limits): the proximal joint at
    /// `opening`, every other finger joint at 0 (or its nearest limit).
    #[must_use]
    pub fn open(&self, model: &Model, q: &[Real], opening: Real) -> Vec<Real> {
        let mut q = q.to_vec();
        for finger in &self.fingers {
            for &j in &finger.joints {
                let limits = &model.actuated_joint(j).limits;
                let v = if j == finger.proximal { opening } else { 0.0 };
                q[j] = v.clamp(limits.lower, limits.upper);
            }
        }
        q
    }

    /// The object frame's view of the configuration in `fk` with the palm
    /// at `object_from_palm`: `object_from_world`.
    #[must_use]
    pub fn object_from_world(&self, fk: &FkScratch, object_from_palm: &Pose) -> Pose {
        object_from_palm * fk.world_from_link(self.palm).inverse()
    }

    /// The smallest signed distance of any hand sample point (palm, wrist
    /// and fingers) from the object, and its smallest height above the
    /// table top `table_top_z` (world frame) with the object at
    /// `world_from_object`, at the configuration in `fk`.
    #[must_use]
    pub fn clearances(
        &self,
        fk: &FkScratch,
        object_from_world: &Pose,
        object: &ObjectModel,
        world_from_object: &Pose,
        table_top_z: Real,
    ) -> (Real, Real) {
        let mut object_m = Real::INFINITY;
        let mut table_m = Real::INFINITY;
        let sets = self
            .rigid
            .iter()
            .chain(self.fingers.iter().flat_map(|f| f.samples.iter()));
        for l in sets {
            let object_from_link = object_from_world * fk.world_from_link(l.link);
            for p in &l.points {
                let x = object_from_link * p;
                table_m = table_m.min((world_from_object * x).z - table_top_z);
                object_m = object_m.min(near_distance(object, &x));
            }
        }
        (object_m, table_m)
    }

    /// Closes every finger of `pregrasp` with middle-joint ratio `ratio`
    /// until it first touches the object: the grasp configuration.
    ///
    /// `None` when a finger closes on nothing.
    pub fn close(
        &self,
        closing: &Closing<'_>,
        fk: &mut FkScratch,
        pregrasp: &[Real],
        ratio: Real,
    ) -> Option<Vec<Real>> {
        let mut grasp = pregrasp.to_vec();
        for finger in &self.fingers {
            let s = self.touch(finger, closing, fk, pregrasp, ratio)?;
            apply_closing(&mut grasp, pregrasp, finger, ratio, s);
            self.curl(finger, closing, fk, &mut grasp);
        }
        Some(grasp)
    }

    /// After the first touch, when it was not the pad's: curls the finger's
    /// middle joint (the links it moves only, the rest stays where it
    /// touched) until those links touch too, as an underactuated finger
    /// wraps around an object once its base is stopped. Leaves `q` as it
    /// is when the pad already touches, the finger has no middle joint, or
    /// curling reaches the joint's limit first.
    fn curl(&self, finger: &Finger, closing: &Closing<'_>, fk: &mut FkScratch, q: &mut [Real]) {
        let Some(middle) = finger.middle else {
            return;
        };
        if finger.curl_samples.is_empty() {
            return;
        }
        let base = q.to_vec();
        if closing.clearance(self, &finger.curl_samples, fk, &base)
            <= 2.0 * closing.motion.contact_m
        {
            // The curling links themselves touched first.
            return;
        }
        let limit = closing.model.actuated_joint(middle).limits.upper - base[middle];
        let max_c = closing.motion.max_closing_rad.min(limit);
        let mut trial = base.clone();
        let at = |c: Real| {
            trial[middle] = base[middle] + c;
            closing.clearance(self, &finger.curl_samples, fk, &trial)
        };
        if let Some(c) = first_touch(at, max_c, finger.reach_m, closing.motion) {
            q[middle] = base[middle] + c;
        }
    }

    /// How far `finger` closes from `pregrasp` before it first touches (the
    /// surface need not be convex, so the first touch along the motion is
    /// wanted, not any): [`first_touch`].
    fn touch(
        &self,
        finger: &Finger,
        closing: &Closing<'_>,
        fk: &mut FkScratch,
        pregrasp: &[Real],
        ratio: Real,
    ) -> Option<Real> {
        let limit =
            closing.model.actuated_joint(finger.proximal).limits.upper - pregrasp[finger.proximal];
        let max_s = closing.motion.max_closing_rad.min(limit);
        let mut q = pregrasp.to_vec();
        let clearance = |s: Real| -> Real {
            apply_closing(&mut q, pregrasp, finger, ratio, s);
            closing.clearance(self, &finger.samples, fk, &q)
        };
        // The proximal and the middle joint both turn: a point moves at
        // most (1 + ratio) times the reach per radian.
        first_touch(
            clearance,
            max_s,
            (1.0 + ratio.abs()) * finger.reach_m,
            closing.motion,
        )
    }
}

/// Advances a closing motion `s` in `0..=max_s` until `clearance(s)` is
/// within a tenth of a millimetre of the contact distance: each step is
/// the clearance left divided by the fastest speed of a point (with a
/// margin for the grid's interpolation), so that no step passes through
/// the surface (conservative advancement). `None` when the motion ends
/// first.
fn first_touch(
    mut clearance: impl FnMut(Real) -> Real,
    max_s: Real,
    speed_m_per_rad: Real,
    motion: &FingerMotion,
) -> Option<Real> {
    /// The grid's trilinear distance may change up to this much faster
    /// than the true distance.
    const GRID_SLOPE: Real = 1.5;
    /// Steps before giving up (converging takes a few dozen).
    const MAX_STEPS: usize = 400;
    let speed = (speed_m_per_rad * GRID_SLOPE).max(1e-6);
    let mut s: Real = 0.0;
    for _ in 0..MAX_STEPS {
        let left = clearance(s) - motion.contact_m;
        if left <= 1e-4 {
            return Some(s);
        }
        if s >= max_s {
            return None;
        }
        s = (s + (left / speed).max(1e-5)).min(max_s);
    }
    None
}

/// `q` = `pregrasp` with `finger` closed by `s` along its line.
fn apply_closing(q: &mut [Real], pregrasp: &[Real], finger: &Finger, ratio: Real, s: Real) {
    q[finger.proximal] = pregrasp[finger.proximal] + s;
    if let Some(middle) = finger.middle {
        q[middle] = pregrasp[middle] + ratio * s;
    }
}

/// The smallest signed distance of the sample points of `links`, a link
/// whose bounding sphere cannot beat the smallest so far skipped after one
/// lookup (the links nearest by their spheres are measured first).
fn sampled_clearance(
    links: &[LinkPoints],
    fk: &FkScratch,
    object_from_world: &Pose,
    object: &ObjectModel,
) -> Real {
    let mut bounds: Vec<(Real, &LinkPoints, Pose)> = links
        .iter()
        .filter(|l| !l.points.is_empty())
        .map(|l| {
            let object_from_link = object_from_world * fk.world_from_link(l.link);
            (
                near_distance(object, &(object_from_link * l.centre)) - l.radius,
                l,
                object_from_link,
            )
        })
        .collect();
    bounds.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut m = Real::INFINITY;
    for (bound, l, object_from_link) in bounds {
        if bound >= m {
            break;
        }
        for p in &l.points {
            m = m.min(near_distance(object, &(object_from_link * p)));
        }
    }
    m
}

/// The signed distance of `p` from the object where it matters, near the
/// surface: the grid's value inside the grid, and outside it the grid's
/// margin, a lower bound of the true distance there
/// ([`ObjectModel::grid_margin_m`]). The exact mesh query a far point
/// would otherwise fall back to costs a hundred times a grid lookup, and
/// every threshold of the search is far below the margin.
fn near_distance(object: &ObjectModel, p: &Point3<Real>) -> Real {
    object
        .grid_distance(p)
        .unwrap_or_else(|| object.grid_margin_m())
}

/// The links of `chain` that actuated joint `joint` moves: those whose pose
/// changes when it does (mimic joints that follow it included).
fn links_moved_by(
    model: &Model,
    joint: usize,
    chain: &[LinkId],
) -> Result<Vec<LinkId>, KinematicsError> {
    let q = vec![0.0; model.dof()];
    let mut turned = q.clone();
    let limits = &model.actuated_joint(joint).limits;
    turned[joint] = (0.1_f64).clamp(limits.lower, limits.upper);
    if turned[joint] == 0.0 {
        turned[joint] = (-0.1_f64).clamp(limits.lower, limits.upper);
    }
    let (mut a, mut b) = (model.new_scratch(), model.new_scratch());
    model.forward_kinematics(&q, &mut a)?;
    model.forward_kinematics(&turned, &mut b)?;
    Ok(chain
        .iter()
        .copied()
        .filter(|&l| {
            let (pa, pb) = (a.world_from_link(l), b.world_from_link(l));
            (pa.translation.vector - pb.translation.vector).norm() > 1e-9
                || pa.rotation.angle_to(&pb.rotation) > 1e-9
        })
        .collect())
}
