//! The robot as the update sees it, built once: its model, the observed
//! sensors, and surface samples of every link, each tagged with the contact
//! name (chain) a contact report would give for it.

use std::sync::Arc;

use palpate_kinematics::{CollisionShape, LinkId, Model};
use palpate_observation::Sensor;

use crate::error::BeliefError;
use crate::link_samples::LinkSamples;

/// One link with collision geometry: its samples and its contact group.
#[derive(Debug, Clone)]
pub(crate) struct RobotLink {
    pub(crate) link: LinkId,
    /// The link's collision primitives (link frame), for the swept volume.
    pub(crate) shapes: Vec<CollisionShape>,
    /// Surface samples, for the touch test and the motion of the link.
    pub(crate) samples: LinkSamples,
    /// Index into `ObservedRobot::contact_names`, `None` for links no chain
    /// covers (e.g. the base), which can never report a contact.
    pub(crate) group: Option<usize>,
}

/// One observed sensor resolved against the model.
#[derive(Debug, Clone)]
pub(crate) struct RobotSensor {
    pub(crate) link: LinkId,
    /// Index into `ObservedRobot::contact_names` of the sensor's chain.
    pub(crate) group: usize,
}

/// The robot model, its observed sensors, and sample points on every link's
/// collision primitives (link frame), built once per robot.
#[derive(Debug, Clone)]
pub struct ObservedRobot {
    pub(crate) model: Arc<Model>,
    pub(crate) sensors: Vec<Sensor>,
    pub(crate) robot_sensors: Vec<RobotSensor>,
    pub(crate) links: Vec<RobotLink>,
    pub(crate) contact_names: Vec<String>,
}

impl ObservedRobot {
    /// Resolves `sensors` (their links and chains) in `model`, groups the
    /// links by the chains named in `contact_chains` (each found with
    /// [`Model::chain_by_prefix`], e.g. `torso, arm, palm, thumb, ...`: the
    /// names a contact report uses), and samples every link's collision
    /// surface `sample_spacing_m` apart (see [`LinkSamples`]).
    ///
    /// # Errors
    /// A sensor's link or chain unknown, a chain name the model cannot
    /// resolve, a link's collision geometry that fails to load (a missing
    /// mesh file), or a non-positive spacing.
    pub fn new(
        model: Arc<Model>,
        sensors: Vec<Sensor>,
        contact_chains: &[&str],
        sample_spacing_m: f64,
    ) -> Result<Self, BeliefError> {
        if !(sample_spacing_m.is_finite() && sample_spacing_m > 0.0) {
            return Err(BeliefError::BadParameter {
                field: "link_sample_spacing_m",
                value: sample_spacing_m,
                reason: "must be finite and > 0",
            });
        }
        let chains = model.chains_by_prefix(contact_chains)?;
        let contact_names: Vec<String> = chains.iter().map(|c| c.name.clone()).collect();
        let group_of = |link: LinkId| chains.iter().position(|c| c.contains_link(link));

        let mut robot_sensors = Vec::with_capacity(sensors.len());
        for sensor in &sensors {
            let link =
                model
                    .link_index(&sensor.link)
                    .ok_or_else(|| BeliefError::UnknownSensorLink {
                        sensor: sensor.name.clone(),
                        link: sensor.link.clone(),
                    })?;
            let group = contact_names
                .iter()
                .position(|n| *n == sensor.chain)
                .ok_or_else(|| BeliefError::UnknownChain {
                    name: sensor.chain.clone(),
                    known: contact_names.clone(),
                })?;
            robot_sensors.push(RobotSensor { link, group });
        }

        let mut links = Vec::new();
        for index in 0..model.link_count() {
            let link = LinkId(index);
            let shapes = model.link_collision(link)?;
            if let Some(samples) = LinkSamples::from_shapes(shapes, sample_spacing_m) {
                links.push(RobotLink {
                    link,
                    shapes: shapes.to_vec(),
                    samples,
                    group: group_of(link),
                });
            }
        }
        Ok(Self {
            model,
            sensors,
            robot_sensors,
            links,
            contact_names,
        })
    }

    /// The robot model.
    #[must_use]
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The observed sensors, in the order given.
    #[must_use]
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// The contact names (chains) the robot can report, in the order given.
    #[must_use]
    pub fn contact_names(&self) -> &[String] {
        &self.contact_names
    }

    /// Total number of link sample points.
    #[must_use]
    pub fn sample_count(&self) -> usize {
        self.links.iter().map(|l| l.samples.points.len()).sum()
    }
}
