//! The belief update of Section IV-D from what an execution reports.
//!
//! For each particle (the object at `world_from_object = p`):
//! - at every used traversed configuration before the stop, every observed
//!   sensor contributes `p(y = 0) = 1 - h` (it sensed nothing);
//! - at the stop, the sensors of chains that sensed contact contribute
//!   `p(y = 1) = h`, the others `1 - h` (every `1 - h` raised to
//!   `no_contact_exponent`, 1 by default);
//! - every used configuration at which some robot link would penetrate the
//!   object (a link sample with signed distance below
//!   `-penetration_tolerance_m`) without a sensed contact adds
//!   `penetration_log_likelihood`; at the stop, links of the chains that
//!   sensed contact touch the object and may overlap it by up to
//!   `contact_penetration_tolerance_m` (deeper is still a contradiction: the
//!   object does not move);
//! - at the stop, each chain that sensed contact must have a link sample
//!   within `touch_tolerance_m` of the object, else the same penalty
//!   (palpate's addition, see `BeliefParams::touch_tolerance_m`).
//!
//! Probabilities are floored at `likelihood_floor` before the logarithm.
//! Used configurations: the first, then each one at which some sensor pad
//! or link centre has moved `update_spacing_m` since the last one used, and
//! always the stop; evenly thinned to `update_max_configurations`.
//! Particles are scored in parallel with rayon; no randomness is involved
//! there, so the result does not depend on the thread count.
//!
//! Contacts with the environment must not be listed in `Evidence::contacts`
//! and must not trigger an update at all: Section IV-D skips the update for
//! them. Deciding which contacts touched the object is the orchestrator's
//! job (it knows which collider was hit).

use palpate_geometry::math::{Point3, Pose, Vector3};
use palpate_geometry::object_model::ObjectModel;
use palpate_observation::ContactModel;
use rand::Rng;
use rayon::prelude::*;

use crate::belief::Belief;
use crate::error::BeliefError;
use crate::params::BeliefParams;
use crate::reweight::{ParticleScore, UpdateReport};
use crate::robot::ObservedRobot;

/// What an execution reports to the belief.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Evidence {
    /// The configurations visited, in order, up to and including the stop
    /// (the last entry).
    pub traversed: Vec<Vec<f64>>,
    /// The chains (contact names of [`ObservedRobot::contact_names`]) that
    /// sensed contact WITH THE OBJECT at the stop; empty when the motion
    /// ended without one.
    pub contacts: Vec<String>,
}

/// One sensor reading that can matter for some particle.
struct Reading {
    world_from_pad: Pose,
    /// True for a sensor whose chain sensed contact, at the stop.
    contacted: bool,
}

/// A link's samples in world coordinates at one configuration.
struct PlacedLink {
    points: Vec<Point3<f64>>,
    centre: Point3<f64>,
    radius: f64,
    /// Penetration deeper than this (m) contradicts the evidence.
    tolerance: f64,
}

/// Everything the per-particle score needs, computed once per update.
struct Prepared<'a> {
    object: &'a ObjectModel,
    readings: Vec<Reading>,
    /// Per used configuration: the links near enough to some particle's
    /// object to penetrate it, each with its tolerance.
    penetration: Vec<Vec<PlacedLink>>,
    /// Per contacted chain: its links at the stop near some particle.
    touch: Vec<Vec<PlacedLink>>,
    /// The contribution shared by every particle: contacted sensors too far
    /// from every particle's object have `h = 0`.
    shared: ParticleScore,
}

/// The update of Section IV-D: scores every particle against `evidence`,
/// multiplies the weights, normalises, and resamples + roughens when the ESS
/// falls below the threshold (see [`Belief::apply_scores`], which also
/// documents the recovery from a collapse).
///
/// # Errors
/// Invalid params, an empty `traversed`, a configuration of the wrong length
/// or not finite, or a contact name the robot does not know. The belief is
/// unchanged on error.
pub fn update<R: Rng + ?Sized>(
    belief: &mut Belief,
    evidence: &Evidence,
    robot: &ObservedRobot,
    contact_model: &ContactModel,
    params: &BeliefParams,
    rng: &mut R,
) -> Result<UpdateReport, BeliefError> {
    params.validate()?;
    let prepared = prepare(belief, evidence, robot, contact_model, params)?;
    let used = prepared.penetration.len();
    let scores: Vec<ParticleScore> = belief
        .poses()
        .par_iter()
        .map(|pose| score(pose, &prepared, contact_model, params))
        .collect();
    let mut report = belief.apply_scores(&scores, params, rng);
    report.configurations_used = used;
    Ok(report)
}

/// Indices of the traversed configurations the update uses (see the module
/// doc), ascending, the last always included.
fn select_configurations(markers: &[Vec<Point3<f64>>], params: &BeliefParams) -> Vec<usize> {
    let last = markers.len() - 1;
    let mut chosen = vec![0];
    for i in 1..last {
        let reference = &markers[*chosen.last().unwrap_or(&0)];
        let moved = markers[i]
            .iter()
            .zip(reference)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        if moved >= params.update_spacing_m {
            chosen.push(i);
        }
    }
    if last > 0 {
        chosen.push(last);
    }
    let max = params.update_max_configurations;
    if chosen.len() > max {
        // Even thinning that keeps the stop (and the first when max > 1).
        let n = chosen.len();
        chosen = (0..max)
            .map(|j| {
                if max == 1 {
                    n - 1
                } else {
                    (j * (n - 1) + (max - 1) / 2) / (max - 1)
                }
            })
            .map(|k| chosen[k])
            .collect();
        chosen.dedup();
    }
    chosen
}

fn prepare<'a>(
    belief: &Belief,
    evidence: &Evidence,
    robot: &ObservedRobot,
    contact_model: &'a ContactModel,
    params: &BeliefParams,
) -> Result<Prepared<'a>, BeliefError> {
    if evidence.traversed.is_empty() {
        return Err(BeliefError::NoConfigurations);
    }
    let mut contacted_groups = Vec::new();
    for name in &evidence.contacts {
        let group = robot
            .contact_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| BeliefError::UnknownChain {
                name: name.clone(),
                known: robot.contact_names.clone(),
            })?;
        if !contacted_groups.contains(&group) {
            contacted_groups.push(group);
        }
    }

    // Forward kinematics of every traversed configuration: the world poses
    // of the sensor pads and of the links with samples.
    let model = &robot.model;
    let mut fk = model.new_scratch();
    let mut pads = Vec::with_capacity(evidence.traversed.len());
    let mut link_poses = Vec::with_capacity(evidence.traversed.len());
    let mut markers = Vec::with_capacity(evidence.traversed.len());
    for (index, q) in evidence.traversed.iter().enumerate() {
        model
            .forward_kinematics(q, &mut fk)
            .map_err(|source| BeliefError::Configuration { index, source })?;
        let p: Vec<Pose> = robot
            .robot_sensors
            .iter()
            .map(|s| *fk.world_from_link(s.link))
            .collect();
        let l: Vec<Pose> = robot
            .links
            .iter()
            .map(|l| *fk.world_from_link(l.link))
            .collect();
        let mut m: Vec<Point3<f64>> = p.iter().map(|t| t.translation.vector.into()).collect();
        m.extend(
            l.iter()
                .zip(&robot.links)
                .map(|(t, link)| t * link.samples.centre),
        );
        pads.push(p);
        link_poses.push(l);
        markers.push(m);
    }
    let chosen = select_configurations(&markers, params);
    let stop = evidence.traversed.len() - 1;

    // The sphere holding every particle's object: readings and links outside
    // it (inflated by their reach) cannot matter to any particle.
    let object = contact_model.object().as_ref();
    let centroids: Vec<Point3<f64>> = belief
        .poses()
        .iter()
        .map(|p| p * object.centroid())
        .collect();
    let centre = Point3::from(
        centroids.iter().map(|c| c.coords).sum::<Vector3<f64>>() / centroids.len() as f64,
    );
    let spread = centroids
        .iter()
        .map(|c| (c - centre).norm())
        .fold(0.0, f64::max);
    let reach = spread + object.bounding_radius();
    let link_slack = params
        .penetration_tolerance_m
        .max(params.touch_tolerance_m)
        .max(0.0);
    let d_max = contact_model.params().d_max_m;

    let place = |c: usize, k: usize| -> Option<PlacedLink> {
        let link = &robot.links[k];
        let pose = &link_poses[c][k];
        let world_centre = pose * link.samples.centre;
        let touching = c == stop && link.group.is_some_and(|g| contacted_groups.contains(&g));
        let tolerance = if touching {
            params.contact_penetration_tolerance_m
        } else {
            params.penetration_tolerance_m
        };
        ((world_centre - centre).norm() <= reach + link.samples.radius + link_slack).then(|| {
            PlacedLink {
                points: link.samples.points.iter().map(|p| pose * p).collect(),
                centre: world_centre,
                radius: link.samples.radius,
                tolerance,
            }
        })
    };

    let mut readings = Vec::new();
    let mut shared = ParticleScore::default();
    let mut penetration = Vec::with_capacity(chosen.len());
    for &c in &chosen {
        let at_stop = c == stop;
        for (s, sensor) in robot.robot_sensors.iter().enumerate() {
            let contacted = at_stop && contacted_groups.contains(&sensor.group);
            let pad = pads[c][s];
            let near = (pad.translation.vector - centre.coords).norm() <= reach + d_max;
            if near {
                readings.push(Reading {
                    world_from_pad: pad,
                    contacted,
                });
            } else if contacted {
                // h = 0 for every particle: the floor, for all alike.
                shared.log_likelihood += params.likelihood_floor.ln();
                shared.contradictions += 1;
            }
            // A far non-contacted sensor has 1 - h = 1: nothing to add.
        }
        penetration.push((0..robot.links.len()).filter_map(|k| place(c, k)).collect());
    }
    let touch = if params.touch_tolerance_m >= 0.0 {
        contacted_groups
            .iter()
            .map(|&g| {
                (0..robot.links.len())
                    .filter(|&k| robot.links[k].group == Some(g))
                    .filter_map(|k| place(stop, k))
                    .collect()
            })
            .collect()
    } else {
        Vec::new()
    };
    Ok(Prepared {
        object,
        readings,
        penetration,
        touch,
        shared,
    })
}

/// The smallest signed distance of a placed link's samples to the object
/// at `object_from_world`, or `None` when provably above `threshold`.
/// Stops at the first sample below `stop_below`.
fn min_distance_below(
    link: &PlacedLink,
    object: &ObjectModel,
    object_from_world: &Pose,
    threshold: f64,
    stop_below: f64,
) -> Option<f64> {
    let centroid = object.centroid();
    let c = object_from_world * link.centre;
    if (c - centroid).norm() > object.bounding_radius() + link.radius + threshold.max(0.0) {
        return None;
    }
    // The signed distance is 1-Lipschitz: if the link's centre is further
    // than its radius (plus a grid cell of interpolation slack), no sample
    // can be within `threshold`.
    if object.grid_contains(&c)
        && object.signed_distance(&c) > link.radius + threshold + object.cell_size_m()
    {
        return None;
    }
    let (lo, hi) = object.mesh_bounds();
    let slack = threshold.max(0.0);
    let mut best: Option<f64> = None;
    for p in &link.points {
        let q = object_from_world * p;
        // Outside the mesh's box inflated by the threshold, the distance
        // exceeds the threshold: no query needed.
        if (0..3).any(|a| q[a] < lo[a] - slack || q[a] > hi[a] + slack) {
            continue;
        }
        let d = object.signed_distance(&q);
        if d <= threshold && best.is_none_or(|b| d < b) {
            best = Some(d);
            if d < stop_below {
                break;
            }
        }
    }
    best
}

fn score(
    world_from_object: &Pose,
    prepared: &Prepared<'_>,
    contact_model: &ContactModel,
    params: &BeliefParams,
) -> ParticleScore {
    let mut out = prepared.shared;
    let floor = params.likelihood_floor;
    for reading in &prepared.readings {
        let h = contact_model.contact_likelihood(&reading.world_from_pad, world_from_object);
        let (p, exponent) = if reading.contacted {
            (h, 1.0)
        } else {
            (1.0 - h, params.no_contact_exponent)
        };
        // A NaN from a degenerate query counts as a contradiction too.
        if p.is_nan() || p < floor {
            if exponent > 0.0 {
                out.contradictions += 1;
            }
            out.log_likelihood += exponent * floor.ln();
        } else {
            out.log_likelihood += exponent * p.ln();
        }
    }
    let object_from_world = world_from_object.inverse();
    let object = prepared.object;
    for links in &prepared.penetration {
        let penetrates = links.iter().any(|l| {
            min_distance_below(l, object, &object_from_world, -l.tolerance, -l.tolerance).is_some()
        });
        if penetrates {
            out.contradictions += 1;
            out.log_likelihood += params.penetration_log_likelihood;
        }
    }
    let touch = params.touch_tolerance_m;
    for links in &prepared.touch {
        let touches = links
            .iter()
            .any(|l| min_distance_below(l, object, &object_from_world, touch, touch).is_some());
        if !touches {
            out.contradictions += 1;
            out.log_likelihood += params.penetration_log_likelihood;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn markers(xs: &[f64]) -> Vec<Vec<Point3<f64>>> {
        xs.iter().map(|&x| vec![Point3::new(x, 0.0, 0.0)]).collect()
    }

    #[test]
    fn selection_keeps_first_and_stop_and_respects_spacing() {
        let params = BeliefParams {
            update_spacing_m: 0.01,
            ..BeliefParams::default()
        };
        let xs: Vec<f64> = (0..=100).map(|i| i as f64 * 0.001).collect();
        let chosen = select_configurations(&markers(&xs), &params);
        assert_eq!(chosen.first(), Some(&0));
        assert_eq!(chosen.last(), Some(&100));
        assert_eq!(chosen.len(), 11);
        let one = select_configurations(&markers(&[0.0]), &params);
        assert_eq!(one, vec![0]);
    }

    #[test]
    fn selection_thins_to_the_maximum() {
        let params = BeliefParams {
            update_spacing_m: 0.0,
            update_max_configurations: 7,
            ..BeliefParams::default()
        };
        let xs: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let chosen = select_configurations(&markers(&xs), &params);
        assert_eq!(chosen.len(), 7);
        assert_eq!(chosen[0], 0);
        assert_eq!(chosen[6], 199);
    }
}
