//! The belief update of Section IV-D from what an execution reports.
//!
//! For each particle (the object at `world_from_object = p`):
//! - at every reading configuration before the stop, every observed sensor
//!   contributes `p(y = 0) = 1 - h` (it sensed nothing);
//! - at the stop, the sensors of chains that sensed contact contribute
//!   `p(y = 1) = h`, the others `1 - h` (every `1 - h` raised to
//!   `no_contact_exponent`, 1 by default);
//! - penetration: the robot is swept through the traversed configurations
//!   (every `sweep_spacing_m`) into a world voxel grid that counts, per
//!   voxel, the configurations at which it lies inside some link shrunk by
//!   `penetration_tolerance_m` (see `occupancy`). A particle whose object
//!   has a surface sample in a counted voxel would have been penetrated
//!   without a sensed contact: it gets `penetration_log_likelihood` times
//!   the largest count among its samples. At the stop, the links of the
//!   chains that sensed contact touch the object and are shrunk by the
//!   larger `contact_penetration_tolerance_m` instead (deeper is still a
//!   contradiction: the object does not move);
//! - touch: at the stop, each chain that sensed contact must have a link
//!   surface sample within `touch_tolerance_m` of the object, else the same
//!   penalty once (palpate's addition, see `BeliefParams::touch_tolerance_m`).
//!
//! Sensing faults (beyond the paper): when the observation model gives a
//! false- or missed-contact probability, each particle's likelihood is the
//! mixture of docs/faults.md (a report may be false, a touch may have gone
//! unreported), so that one wrong reading costs a particle a bounded factor
//! instead of the floor; at both probabilities 0 the scores are the above,
//! bit for bit.
//!
//! Probabilities are floored at `likelihood_floor` before the logarithm.
//! Reading configurations: the first, then each one at which some sensor
//! pad or link centre has moved `update_spacing_m` since the last one used,
//! and always the stop; evenly thinned to `update_max_configurations`.
//! Particles are scored in parallel with rayon; no randomness is involved
//! there, so the result does not depend on the thread count.
//!
//! Contacts with the environment must not be listed in `Evidence::contacts`
//! and must not trigger an update at all: Section IV-D skips the update for
//! them. Deciding which contacts touched the object is the orchestrator's
//! job (it knows which collider was hit).

use palpate_geometry::math::{Point3, Pose, Vector3};
use palpate_geometry::object_model::ObjectModel;
use palpate_kinematics::ChainId;
use palpate_observation::ContactModel;
use rand::Rng;
use rayon::prelude::*;

use crate::belief::Belief;
use crate::error::BeliefError;
use crate::occupancy::{PlacedShape, SweptOccupancy};
use crate::params::{BeliefParams, TouchReading};
use crate::reweight::{ParticleScore, UpdateReport};
use crate::robot::ObservedRobot;
use crate::samples::{Clusters, ObjectSamples, TOUCH_CLUSTER_M};

/// What an execution reports to the belief.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Evidence {
    /// The configurations visited, in order, up to and including the stop
    /// (the last entry).
    pub traversed: Vec<Vec<f64>>,
    /// The chains (of [`ObservedRobot::parts`]) that sensed contact WITH THE
    /// OBJECT at the stop; empty when the motion ended without one.
    pub contacts: Vec<ChainId>,
}

/// One sensor reading that can matter for some particle.
struct Reading {
    world_from_pad: Pose,
    /// True for a sensor whose chain sensed contact, at the stop.
    contacted: bool,
    /// With [`TouchReading::Chain`], for a contacted sensor: its chain's
    /// index in `Prepared::touch`, whose nearest link sample is read too.
    chain: Option<usize>,
}

/// Everything the per-particle score needs, computed once per update.
struct Prepared<'a> {
    object_model: &'a ObjectModel,
    /// The object's centroid (object frame), and how far from it the
    /// contact likelihood reaches: a pad further than the bounding radius
    /// plus d_max reads `h = 0`.
    centroid: Point3<f64>,
    reach_m: f64,
    readings: Vec<Reading>,
    /// The robot's swept volume, and the object samples tested against it.
    occupancy: SweptOccupancy,
    object: ObjectSamples,
    /// Per contacted chain, in the order of the evidence's contacts: the
    /// samples of its links at the stop (world), for the touch test and the
    /// chain reading; empty when neither runs.
    touch: Vec<Clusters>,
    /// The contribution shared by every particle: contacted sensors too far
    /// from every particle's object have `h = 0`.
    shared: ParticleScore,
    reading_configurations: usize,
    sweep_configurations: usize,
    /// What the contact report is, for the fault mixture.
    report: Report,
}

/// The contact report of an execution, as the fault mixture weighs it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Report {
    /// No chain sensed contact.
    NoContact,
    /// Chains sensed contact; `false_trip_ln` is the log-probability that
    /// a false trip would have produced this report at this stop (see
    /// [`with_faults`]), `-inf` when it cannot (two chains at once).
    Contact { false_trip_ln: f64 },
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
    let (scores, reading_configurations, sweep_configurations) =
        score_all(belief, evidence, robot, contact_model, params)?;
    let mut report = belief.apply_scores(&scores, params, rng);
    report.configurations_used = reading_configurations;
    report.sweep_configurations_used = sweep_configurations;
    Ok(report)
}

/// The per-particle scores [`update`] would apply, without touching the
/// belief: for diagnostics and logs (which particles contradict what).
///
/// # Errors
/// As [`update`].
pub fn score_particles(
    belief: &Belief,
    evidence: &Evidence,
    robot: &ObservedRobot,
    contact_model: &ContactModel,
    params: &BeliefParams,
) -> Result<Vec<ParticleScore>, BeliefError> {
    Ok(score_all(belief, evidence, robot, contact_model, params)?.0)
}

/// Scores in particle order, and the numbers of reading and sweep
/// configurations used.
fn score_all(
    belief: &Belief,
    evidence: &Evidence,
    robot: &ObservedRobot,
    contact_model: &ContactModel,
    params: &BeliefParams,
) -> Result<(Vec<ParticleScore>, usize, usize), BeliefError> {
    params.validate()?;
    let prepared = prepare(belief, evidence, robot, contact_model, params)?;
    let scores = belief
        .poses()
        .par_iter()
        .map(|pose| score(pose, &prepared, contact_model, params))
        .collect();
    Ok((
        scores,
        prepared.reading_configurations,
        prepared.sweep_configurations,
    ))
}

/// Indices of the configurations whose markers moved at least `spacing`
/// since the previous index kept, ascending, the first and the last always
/// kept, then evenly thinned to `max`.
fn select_configurations(markers: &[Vec<Point3<f64>>], spacing: f64, max: usize) -> Vec<usize> {
    let last = markers.len() - 1;
    let mut chosen = vec![0];
    for i in 1..last {
        let reference = &markers[*chosen.last().unwrap_or(&0)];
        let moved = markers[i]
            .iter()
            .zip(reference)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        if moved >= spacing {
            chosen.push(i);
        }
    }
    if last > 0 {
        chosen.push(last);
    }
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
    let contacted_groups = contacted_chains(evidence, robot)?;
    let poses = TraversedPoses::new(evidence, robot)?;
    let stop = evidence.traversed.len() - 1;
    let reading_configs = select_configurations(
        &poses.markers,
        params.update_spacing_m,
        params.update_max_configurations,
    );
    let sweep_configs = select_configurations(&poses.markers, params.sweep_spacing_m, usize::MAX);

    // The sphere holding every particle's object: readings and links outside
    // it (inflated by their reach) cannot matter to any particle.
    let object = contact_model.object().as_ref();
    let (centre, reach) = particle_reach(belief, object);
    let d_max = contact_model.params().d_max_m;
    let near_pad = |pad: &Pose| (pad.translation.vector - centre.coords).norm() <= reach + d_max;
    let (readings, shared) = readings_at(
        &reading_configs,
        stop,
        &contacted_groups,
        robot,
        &poses.pads,
        near_pad,
        params,
    );
    let occupancy = swept_occupancy(
        &sweep_configs,
        stop,
        &contacted_groups,
        robot,
        &poses.links,
        (centre, reach),
        params,
    );
    let touch_test = params.touch_tolerance_m >= 0.0;
    let chain_reading = params.touch_reading == TouchReading::Chain;
    let touch = if touch_test || chain_reading {
        touch_clusters(&contacted_groups, robot, &poses.links[stop])
    } else {
        Vec::new()
    };

    let samples = if occupancy.is_empty() {
        ObjectSamples::default()
    } else {
        // Cubes of edge `block_m` fit in balls of radius 0.87 `block_m`,
        // within the coarse mask's guarantee.
        ObjectSamples::new(object, params.object_sample_spacing_m, occupancy.block_m())
    };
    Ok(Prepared {
        object_model: object,
        centroid: object.centroid(),
        reach_m: object.bounding_radius() + d_max,
        readings,
        occupancy,
        object: samples,
        touch,
        shared,
        reading_configurations: reading_configs.len(),
        sweep_configurations: sweep_configs.len(),
        report: match contacted_groups.len() {
            0 => Report::NoContact,
            1 => Report::Contact {
                false_trip_ln: (contact_model.params().false_contact_probability
                    / (reading_configs.len() * robot.contact_chains) as f64)
                    .ln(),
            },
            _ => Report::Contact {
                false_trip_ln: f64::NEG_INFINITY,
            },
        },
    })
}

/// The chains the evidence reports, each once, in report order; an error
/// for a chain that is not one of the robot's contact chains.
fn contacted_chains(
    evidence: &Evidence,
    robot: &ObservedRobot,
) -> Result<Vec<ChainId>, BeliefError> {
    let parts = robot.parts.parts();
    let mut contacted = Vec::new();
    for &group in &evidence.contacts {
        if !parts.get(group.0).is_some_and(|p| p.contact) {
            return Err(BeliefError::UnknownChain {
                chain: group.0,
                known: parts
                    .iter()
                    .filter(|p| p.contact)
                    .map(|p| p.name.clone())
                    .collect(),
            });
        }
        if !contacted.contains(&group) {
            contacted.push(group);
        }
    }
    Ok(contacted)
}

/// Forward kinematics of every traversed configuration: the world poses of
/// the sensor pads and of the links with collision geometry, and the points
/// whose motion picks the configurations used.
struct TraversedPoses {
    /// Per configuration, per sensor: `world_from_pad`.
    pads: Vec<Vec<Pose>>,
    /// Per configuration, per sampled link: `world_from_link`.
    links: Vec<Vec<Pose>>,
    /// Per configuration: the pads' origins and the links' sample centres.
    markers: Vec<Vec<Point3<f64>>>,
}

impl TraversedPoses {
    fn new(evidence: &Evidence, robot: &ObservedRobot) -> Result<Self, BeliefError> {
        let model = &robot.model;
        let mut fk = model.new_scratch();
        let n = evidence.traversed.len();
        let (mut pads, mut links, mut markers) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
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
            links.push(l);
            markers.push(m);
        }
        Ok(Self {
            pads,
            links,
            markers,
        })
    }
}

/// The centre of the particles' object centroids and the radius of a ball
/// about it holding every particle's object.
fn particle_reach(belief: &Belief, object: &ObjectModel) -> (Point3<f64>, f64) {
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
    (centre, spread + object.bounding_radius())
}

/// The sensor readings that can matter for some particle (`near_pad`), and
/// the score every particle shares: a contacted sensor out of every
/// particle's reach reads the floor for all alike.
fn readings_at(
    configs: &[usize],
    stop: usize,
    contacted_groups: &[ChainId],
    robot: &ObservedRobot,
    pads: &[Vec<Pose>],
    near_pad: impl Fn(&Pose) -> bool,
    params: &BeliefParams,
) -> (Vec<Reading>, ParticleScore) {
    let mut readings = Vec::new();
    let mut shared = ParticleScore::default();
    for &c in configs {
        for (s, sensor) in robot.robot_sensors.iter().enumerate() {
            let contacted = c == stop && contacted_groups.contains(&sensor.group);
            let pad = pads[c][s];
            if near_pad(&pad) {
                // `touch` is built in the order of `contacted_groups`.
                let chain = (contacted && params.touch_reading == TouchReading::Chain)
                    .then(|| contacted_groups.iter().position(|g| *g == sensor.group))
                    .flatten();
                readings.push(Reading {
                    world_from_pad: pad,
                    contacted,
                    chain,
                });
            } else if contacted {
                // h = 0 for every particle: the floor, for all alike.
                shared.log_likelihood += params.likelihood_floor.ln();
                shared.contradictions += 1;
            }
            // A far non-contacted sensor has 1 - h = 1: nothing to add.
        }
    }
    (readings, shared)
}

/// The volume the links swept through over `configs`, within the ball
/// `(centre, reach)`; the links of a contacted chain at the stop get the
/// contact's penetration tolerance.
fn swept_occupancy(
    configs: &[usize],
    stop: usize,
    contacted_groups: &[ChainId],
    robot: &ObservedRobot,
    link_poses: &[Vec<Pose>],
    (centre, reach): (Point3<f64>, f64),
    params: &BeliefParams,
) -> SweptOccupancy {
    let touching = |k: usize| {
        robot.links[k]
            .group
            .is_some_and(|g| contacted_groups.contains(&g))
    };
    let mut occupancy =
        SweptOccupancy::new(centre, reach + params.sweep_voxel_m, params.sweep_voxel_m);
    for &c in configs {
        let mut shapes = Vec::new();
        for (k, link) in robot.links.iter().enumerate() {
            let world_from_link = &link_poses[c][k];
            let world_centre = world_from_link * link.samples.centre;
            if (world_centre - centre).norm() > reach + link.samples.radius {
                continue;
            }
            let tolerance = if c == stop && touching(k) {
                params.contact_penetration_tolerance_m
            } else {
                params.penetration_tolerance_m
            };
            shapes.extend(
                link.shapes
                    .iter()
                    .map(|shape| PlacedShape::new(world_from_link, shape, tolerance)),
            );
        }
        occupancy.add_configuration(c, &shapes);
    }
    occupancy.finish();
    occupancy
}

/// Per contacted chain: the samples of its links at the stop (world), for
/// the touch test and the chain reading.
fn touch_clusters(
    contacted_groups: &[ChainId],
    robot: &ObservedRobot,
    link_poses_at_stop: &[Pose],
) -> Vec<Clusters> {
    contacted_groups
        .iter()
        .map(|&g| {
            let points = (0..robot.links.len())
                .filter(|&k| robot.links[k].group == Some(g))
                .flat_map(|k| {
                    let pose = link_poses_at_stop[k];
                    robot.links[k].samples.points.iter().map(move |p| pose * p)
                })
                .collect();
            Clusters::new(points, TOUCH_CLUSTER_M)
        })
        .collect()
}

/// The contacted chains' link samples (`Prepared::touch`) against one
/// particle's object: the touch test, and with [`TouchReading::Chain`] the
/// distance of each chain's nearest sample, computed once and read by both
/// the chain's `h` and its touch test.
struct ChainDistances {
    object_from_world: Pose,
    /// With [`TouchReading::Chain`], per chain: its nearest sample's
    /// distance within `reach` (`None` beyond), once computed.
    nearest: Vec<Option<Option<f64>>>,
    /// How far `nearest` looks: `d_max`, or the touch tolerance if larger.
    reach: f64,
}

impl ChainDistances {
    fn new(
        world_from_object: &Pose,
        prepared: &Prepared<'_>,
        contact_model: &ContactModel,
        params: &BeliefParams,
    ) -> Self {
        let chain_reading = params.touch_reading == TouchReading::Chain;
        Self {
            object_from_world: world_from_object.inverse(),
            nearest: if chain_reading {
                vec![None; prepared.touch.len()]
            } else {
                Vec::new()
            },
            reach: contact_model.params().d_max_m.max(params.touch_tolerance_m),
        }
    }

    /// The distance from chain `k`'s nearest link sample to the surface (0
    /// inside), `None` beyond the reach. Only with [`TouchReading::Chain`].
    fn distance(&mut self, k: usize, prepared: &Prepared<'_>) -> Option<f64> {
        let (object_from_world, reach) = (&self.object_from_world, self.reach);
        *self.nearest[k].get_or_insert_with(|| {
            prepared.touch[k].nearest_distance(prepared.object_model, object_from_world, reach)
        })
    }

    /// Chain `k` has a link sample within `tolerance` of the surface, or
    /// inside it. With [`TouchReading::Chain`] the nearest distance already
    /// says so; otherwise the scan stops at the first such sample.
    fn touches(&mut self, k: usize, prepared: &Prepared<'_>, tolerance: f64) -> bool {
        if self.nearest.is_empty() {
            prepared.touch[k].touches(prepared.object_model, &self.object_from_world, tolerance)
        } else {
            self.distance(k, prepared).is_some_and(|d| d <= tolerance)
        }
    }
}

fn score(
    world_from_object: &Pose,
    prepared: &Prepared<'_>,
    contact_model: &ContactModel,
    params: &BeliefParams,
) -> ParticleScore {
    // `out` is the paper's score, summed in the order it always was; the
    // parts the fault mixture weighs apart are kept beside it: the
    // no-contact readings, the penetration, the evidence of the touch
    // (contacted sensors and touch test), and the contacted sensors read as
    // "no contact".
    let mut out = prepared.shared;
    let mut free_readings = ParticleScore::default();
    let mut penetration = ParticleScore::default();
    let mut touch = prepared.shared;
    let mut touch_as_free = ParticleScore::default();
    let floor = params.likelihood_floor;
    let centroid = world_from_object * prepared.centroid;
    // The contacted chains' link samples against this particle's object,
    // when some chain sensed contact.
    let mut chains = (!prepared.touch.is_empty())
        .then(|| ChainDistances::new(world_from_object, prepared, contact_model, params));
    for reading in &prepared.readings {
        // Beyond the object's radius plus d_max the likelihood is 0: skip
        // the query.
        let far =
            (reading.world_from_pad.translation.vector - centroid.coords).norm() > prepared.reach_m;
        let mut h = if far {
            0.0
        } else {
            contact_model.contact_likelihood(&reading.world_from_pad, world_from_object)
        };
        if let (Some(k), Some(chains)) = (reading.chain, chains.as_mut()) {
            let on_chain = chains
                .distance(k, prepared)
                .map_or(0.0, |d| contact_model.likelihood_at_distance(d));
            h = h.max(on_chain);
        }
        if reading.contacted {
            let term = reading_term(h, 1.0, floor);
            out.add(term);
            touch.add(term);
            touch_as_free.add(reading_term(1.0 - h, params.no_contact_exponent, floor));
        } else {
            let term = reading_term(1.0 - h, params.no_contact_exponent, floor);
            out.add(term);
            free_readings.add(term);
        }
    }
    if !prepared.occupancy.is_empty() {
        let penetrations = prepared
            .object
            .max_count(&prepared.occupancy, world_from_object);
        if penetrations > 0 {
            let term = ParticleScore {
                log_likelihood: f64::from(penetrations) * params.penetration_log_likelihood,
                contradictions: u32::from(penetrations),
            };
            out.add(term);
            penetration.add(term);
        }
    }
    // A negative tolerance disables the touch test.
    if params.touch_tolerance_m >= 0.0
        && let Some(chains) = chains.as_mut()
    {
        for k in 0..prepared.touch.len() {
            if !chains.touches(k, prepared, params.touch_tolerance_m) {
                let penalty = ParticleScore {
                    log_likelihood: params.penetration_log_likelihood,
                    contradictions: 1,
                };
                out.add(penalty);
                touch.add(penalty);
            }
        }
    }
    let observation = contact_model.params();
    if observation.models_faults() {
        out.log_likelihood = with_faults(
            &FaultTerms {
                free_readings: free_readings.log_likelihood,
                penetration: penetration.log_likelihood,
                touch: touch.log_likelihood,
                touch_as_free: touch_as_free.log_likelihood,
            },
            prepared.report,
            observation.false_contact_probability,
            observation.missed_contact_probability,
        );
    }
    out
}

/// The score of one reading of probability `p` raised to `exponent`: a
/// probability below the floor (or NaN, from a degenerate query) is floored
/// and counts as a contradiction.
fn reading_term(p: f64, exponent: f64, floor: f64) -> ParticleScore {
    if p.is_nan() || p < floor {
        ParticleScore {
            log_likelihood: exponent * floor.ln(),
            contradictions: u32::from(exponent > 0.0),
        }
    } else if p < 1.0 {
        ParticleScore {
            log_likelihood: exponent * p.ln(),
            contradictions: 0,
        }
    } else {
        ParticleScore::default()
    }
}

/// One particle's face-value log-likelihood, in the parts the fault
/// mixture weighs apart.
struct FaultTerms {
    /// The sensors that read no contact, at every reading configuration.
    free_readings: f64,
    /// The links passing through the object.
    penetration: f64,
    /// The contacted sensors and the touch test.
    touch: f64,
    /// The contacted sensors read as "no contact".
    touch_as_free: f64,
}

/// The log-likelihood of an execution's evidence under sensing faults
/// (docs/faults.md), from its face-value parts:
///
/// - a touch the sensors missed (probability `missed`) voids the no-contact
///   readings: `M(x) = ln((1 - missed) e^x + missed)`. It does not void the
///   penetration: the configurations are measured, so the robot never was
///   inside the real object, whatever its sensors said;
/// - a contact report is real with probability `1 - false_p`, or a false
///   trip, whose probability of stopping the robot at this reading and on
///   this chain is `false_trip_ln` (uniform over the readings and the
///   chains), after which nothing was touched:
///   `ln((1 - false_p) e^(M(free) + pen + touch) + e^(false_trip_ln + M(free + touch_as_free) + pen))`.
///
/// Without a contact report it is `M(free) + pen`.
fn with_faults(terms: &FaultTerms, report: Report, false_p: f64, missed: f64) -> f64 {
    let missed_mix = |x: f64| {
        if missed > 0.0 {
            log_add_exp((1.0 - missed).ln() + x, missed.ln())
        } else {
            x
        }
    };
    let free = missed_mix(terms.free_readings) + terms.penetration;
    match report {
        Report::NoContact => free,
        Report::Contact { false_trip_ln } => {
            let real = free + terms.touch;
            if false_p > 0.0 {
                log_add_exp(
                    (1.0 - false_p).ln() + real,
                    false_trip_ln
                        + missed_mix(terms.free_readings + terms.touch_as_free)
                        + terms.penetration,
                )
            } else {
                real
            }
        }
    }
}

/// `ln(e^a + e^b)`, stable for large magnitudes.
fn log_add_exp(a: f64, b: f64) -> f64 {
    let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
    if hi == f64::NEG_INFINITY {
        hi
    } else {
        hi + (lo - hi).exp().ln_1p()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn markers(xs: &[f64]) -> Vec<Vec<Point3<f64>>> {
        xs.iter().map(|&x| vec![Point3::new(x, 0.0, 0.0)]).collect()
    }

    #[test]
    fn selection_keeps_first_and_stop_and_respects_spacing() {
        let xs: Vec<f64> = (0..=100).map(|i| i as f64 * 0.001).collect();
        let chosen = select_configurations(&markers(&xs), 0.01, 100);
        assert_eq!(chosen.first(), Some(&0));
        assert_eq!(chosen.last(), Some(&100));
        assert_eq!(chosen.len(), 11);
        let one = select_configurations(&markers(&[0.0]), 0.01, 100);
        assert_eq!(one, vec![0]);
    }

    #[test]
    fn log_add_exp_is_stable_and_exact() {
        assert!((log_add_exp(0.0, 0.0) - 2f64.ln()).abs() < 1e-15);
        assert!((log_add_exp(-1000.0, -1000.0) - (-1000.0 + 2f64.ln())).abs() < 1e-12);
        assert_eq!(log_add_exp(f64::NEG_INFINITY, -3.0), -3.0);
        assert_eq!(
            log_add_exp(f64::NEG_INFINITY, f64::NEG_INFINITY),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn fault_mixture_is_bounded_below_and_face_value_without_faults() {
        // A particle contradicting every reading, and one explaining all.
        let bad = FaultTerms {
            free_readings: -500.0,
            penetration: 0.0,
            touch: -40.0,
            touch_as_free: -30.0,
        };
        let contact = Report::Contact {
            false_trip_ln: (0.05f64 / 40.0).ln(),
        };
        assert_eq!(with_faults(&bad, contact, 0.0, 0.0), -540.0);
        assert_eq!(with_faults(&bad, Report::NoContact, 0.0, 0.0), -500.0);
        let (f, m): (f64, f64) = (0.05, 0.05);
        let contacted = with_faults(&bad, contact, f, m);
        assert!(contacted >= (f / 40.0).ln() + m.ln() && contacted < 0.0);
        assert!((with_faults(&bad, Report::NoContact, f, m) - m.ln()).abs() < 1e-12);
        // The penetration stays at face value: the configurations were
        // measured, a missed touch cannot explain them.
        let through = FaultTerms {
            penetration: -13.8,
            ..bad
        };
        assert!((with_faults(&through, Report::NoContact, f, m) - (m.ln() - 13.8)).abs() < 1e-12);
        let good = FaultTerms {
            free_readings: 0.0,
            penetration: 0.0,
            touch: 0.0,
            touch_as_free: -30.0,
        };
        let clean = with_faults(&good, contact, f, m);
        assert!(
            (clean - (1.0 - f + f / 40.0 * m).ln()).abs() < 1e-6,
            "{clean}"
        );
        // Two chains at once cannot be one false trip.
        let two = Report::Contact {
            false_trip_ln: f64::NEG_INFINITY,
        };
        assert!((with_faults(&bad, two, f, m) - ((1.0 - f).ln() + m.ln() - 40.0)).abs() < 1e-9);
    }

    #[test]
    fn selection_thins_to_the_maximum() {
        let xs: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let chosen = select_configurations(&markers(&xs), 0.0, 7);
        assert_eq!(chosen.len(), 7);
        assert_eq!(chosen[0], 0);
        assert_eq!(chosen[6], 199);
    }
}
