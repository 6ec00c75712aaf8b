//! Sensors resolved against a robot model: the link of each sensor, and the
//! world poses of their pads from forward kinematics, in the order of `h`.

use palpate_geometry::math::Pose;
use palpate_kinematics::{FkScratch, LinkId, Model};

use crate::error::ObservationError;
use crate::params::Sensor;

/// The links of a sensor list in one robot model, in list order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SensorLinks {
    links: Vec<LinkId>,
}

impl SensorLinks {
    /// Looks up every sensor's link in `model`.
    ///
    /// # Errors
    /// [`ObservationError::InvalidSensors`] for an empty list or a name
    /// given twice; [`ObservationError::UnknownLink`] naming the first
    /// sensor whose link the model lacks.
    pub fn resolve(model: &Model, sensors: &[Sensor]) -> Result<Self, ObservationError> {
        if sensors.is_empty() {
            return Err(ObservationError::InvalidSensors {
                reason: "no sensor: give a chain a `pad`".into(),
            });
        }
        for (i, s) in sensors.iter().enumerate() {
            if sensors[..i].iter().any(|t| t.name == s.name) {
                return Err(ObservationError::InvalidSensors {
                    reason: format!("sensor name {} appears twice", s.name),
                });
            }
        }
        let links = sensors
            .iter()
            .map(|s| {
                model
                    .link_index(&s.link)
                    .ok_or_else(|| ObservationError::UnknownLink {
                        sensor: s.name.clone(),
                        link: s.link.clone(),
                        model: model.source().to_owned(),
                    })
            })
            .collect::<Result<_, _>>()?;
        Ok(Self { links })
    }

    /// The links, one per sensor.
    #[must_use]
    pub fn links(&self) -> &[LinkId] {
        &self.links
    }

    /// Number of sensors.
    #[must_use]
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// True when there are no sensors.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    /// Writes `world_from_pad` of every sensor for the configuration `fk`
    /// holds into `out` (no allocation).
    ///
    /// # Panics
    /// If `out.len() != self.len()`, or `fk` belongs to another model.
    pub fn pad_poses(&self, fk: &FkScratch, out: &mut [Pose]) {
        assert_eq!(out.len(), self.links.len(), "one pad pose per sensor");
        for (pose, &link) in out.iter_mut().zip(&self.links) {
            *pose = *fk.world_from_link(link);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const URDF: &str = r#"<robot name="r">
      <link name="base"/><link name="tip"/>
      <joint name="j" type="revolute">
        <parent link="base"/><child link="tip"/>
        <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="10" velocity="1"/>
      </joint></robot>"#;

    fn sensor(link: &str) -> Sensor {
        Sensor {
            name: link.into(),
            chain: "finger".into(),
            link: link.into(),
        }
    }

    #[test]
    fn resolves_links_and_reads_pad_poses() {
        let model = Model::from_urdf_str(URDF, None).unwrap();
        let links = SensorLinks::resolve(&model, &[sensor("tip")]).unwrap();
        let mut fk = model.new_scratch();
        model.forward_kinematics(&[0.2], &mut fk).unwrap();
        let mut out = [Pose::identity()];
        links.pad_poses(&fk, &mut out);
        assert!((out[0].translation.z - 0.5).abs() < 1e-12);
        assert!((out[0].rotation.angle() - 0.2).abs() < 1e-12);
    }

    #[test]
    fn unknown_link_names_the_sensor() {
        let model = Model::from_urdf_str(URDF, None).unwrap();
        let err = SensorLinks::resolve(&model, &[sensor("tip"), sensor("pad")]).unwrap_err();
        assert!(err.to_string().contains("pad"), "{err}");
    }

    #[test]
    fn empty_or_duplicate_sensors_are_rejected() {
        let model = Model::from_urdf_str(URDF, None).unwrap();
        assert!(SensorLinks::resolve(&model, &[]).is_err());
        let err = SensorLinks::resolve(&model, &[sensor("tip"), sensor("tip")]).unwrap_err();
        assert!(err.to_string().contains("twice"), "{err}");
    }
}
