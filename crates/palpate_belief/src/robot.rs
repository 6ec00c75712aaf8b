//! The robot as the update sees it, built once: its model and parts, the
//! observed sensors (the parts' pads), and surface samples of every link,
//! each tagged with the chain a contact report would give for it.

use std::sync::Arc;

use palpate_kinematics::{ChainId, CollisionShape, LinkId, LinkSamples, Model, RobotParts};
use palpate_observation::Sensor;

use crate::error::BeliefError;

/// One link with collision geometry: its samples and its contact group.
#[derive(Debug, Clone)]
pub(crate) struct RobotLink {
    pub(crate) link: LinkId,
    /// The link's collision primitives (link frame), for the swept volume.
    pub(crate) shapes: Vec<CollisionShape>,
    /// Surface samples, for the touch test and the motion of the link.
    pub(crate) samples: LinkSamples,
    /// The contact chain a touch on it reports, `None` for links no
    /// contact chain covers (e.g. the base), which can never report one.
    pub(crate) group: Option<ChainId>,
}

/// One observed sensor resolved against the model.
#[derive(Debug, Clone)]
pub(crate) struct RobotSensor {
    pub(crate) link: LinkId,
    /// The sensor's chain.
    pub(crate) group: ChainId,
}

/// The robot model, its observed sensors, and sample points on every link's
/// collision primitives (link frame), built once per robot.
#[derive(Debug, Clone)]
pub struct ObservedRobot {
    pub(crate) model: Arc<Model>,
    pub(crate) parts: Arc<RobotParts>,
    pub(crate) sensors: Vec<Sensor>,
    pub(crate) robot_sensors: Vec<RobotSensor>,
    pub(crate) links: Vec<RobotLink>,
    /// Number of chains that report contacts.
    pub(crate) contact_chains: usize,
}

impl ObservedRobot {
    /// The robot `model` with its `parts`: one sensor per pad
    /// ([`Sensor::pads`]), links grouped by the contact chain a touch on them
    /// reports ([`RobotParts::contact_chain_of_link`]), and every link's
    /// collision surface sampled `sample_spacing_m` apart (see
    /// [`LinkSamples`]).
    ///
    /// # Errors
    /// A link's collision geometry that fails to load (a missing mesh
    /// file), or a non-positive spacing.
    pub fn new(
        model: Arc<Model>,
        parts: Arc<RobotParts>,
        sample_spacing_m: f64,
    ) -> Result<Self, BeliefError> {
        if !(sample_spacing_m.is_finite() && sample_spacing_m > 0.0) {
            return Err(BeliefError::BadParameter {
                field: "link_sample_spacing_m",
                value: sample_spacing_m,
                reason: "must be finite and > 0",
            });
        }
        let sensors = Sensor::pads(&model, &parts);
        let robot_sensors = parts
            .pads()
            .map(|(part, link)| RobotSensor {
                link,
                group: part.id,
            })
            .collect();
        let contact_chains = parts.parts().iter().filter(|p| p.contact).count();

        let mut links = Vec::new();
        for index in 0..model.link_count() {
            let link = LinkId(index);
            let shapes = model.link_collision(link)?;
            if let Some(samples) = LinkSamples::from_shapes(shapes, sample_spacing_m) {
                links.push(RobotLink {
                    link,
                    shapes: shapes.to_vec(),
                    samples,
                    group: parts.contact_chain_of_link(link),
                });
            }
        }
        Ok(Self {
            model,
            parts,
            sensors,
            robot_sensors,
            links,
            contact_chains,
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

    /// The robot's parts: the chains a contact report names.
    #[must_use]
    pub fn parts(&self) -> &Arc<RobotParts> {
        &self.parts
    }

    /// Total number of link sample points.
    #[must_use]
    pub fn sample_count(&self) -> usize {
        self.links.iter().map(|l| l.samples.points.len()).sum()
    }
}
