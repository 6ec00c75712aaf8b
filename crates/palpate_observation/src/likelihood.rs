//! The contact likelihood of Section IV-A: for a sensor pad at a pose and the
//! object at a hypothesis pose, `p(y = 1) = eta exp(-lambda d)` when the pad
//! lies within `d_max` of the surface and faces it, else 0; and `h(x, p_i)`,
//! the likelihoods of all pads stacked.

use std::sync::Arc;

use palpate_geometry::math::{Pose, Real, Vector3};
use palpate_geometry::object_model::ObjectModel;

use crate::error::ObservationError;
use crate::params::ObservationParams;

/// The observation model of one object: shared, immutable, `Send + Sync`.
#[derive(Debug, Clone)]
pub struct ContactModel {
    pub(crate) object: Arc<ObjectModel>,
    pub(crate) params: ObservationParams,
}

impl ContactModel {
    /// The model of `object` with `params` (validated).
    ///
    /// The object's grid should cover `d_max` around the surface
    /// ([`palpate_geometry::object_model::SdfOptions::margin_m`] `>=`
    /// `d_max_m`, true of the defaults); where it does not, the likelihood
    /// falls back to a bounded exact mesh query: still correct, but slower.
    pub fn new(
        object: Arc<ObjectModel>,
        params: ObservationParams,
    ) -> Result<Self, ObservationError> {
        params.validate()?;
        Ok(Self { object, params })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &ObservationParams {
        &self.params
    }

    /// The object.
    #[must_use]
    pub fn object(&self) -> &Arc<ObjectModel> {
        &self.object
    }

    /// The likelihood of a pad at `object_from_pad` (pad origin and its
    /// outward normal, object frame). Penetration (`d < 0`) is clamped to
    /// `d = 0`: the surest contact, likelihood `eta`, never above it.
    #[inline]
    fn likelihood_in_object_frame(
        &self,
        pad_origin: &palpate_geometry::math::Point3<Real>,
        pad_normal: &Vector3<Real>,
    ) -> Real {
        match self
            .object
            .distance_and_normal_within(pad_origin, self.params.d_max_m)
        {
            Some((d, surface_normal)) if pad_normal.dot(&surface_normal) < 0.0 => {
                self.params.eta * (-self.params.lambda * d.max(0.0)).exp()
            }
            _ => 0.0,
        }
    }

    /// `p(y = 1 | x, p)` for one pad (`world_from_pad`: origin on the pad,
    /// +z its outward normal) and the object at `world_from_object`. Both
    /// normals are compared in the object frame. A non-finite pose gives 0.
    #[must_use]
    pub fn contact_likelihood(&self, world_from_pad: &Pose, world_from_object: &Pose) -> Real {
        let origin = world_from_pad.translation.vector.into();
        let normal = world_from_pad.rotation * Vector3::z();
        let object_origin = world_from_object.inverse_transform_point(&origin);
        let object_normal = world_from_object.inverse_transform_vector(&normal);
        self.likelihood_in_object_frame(&object_origin, &object_normal)
    }

    /// The likelihood of one pad against every hypothesis pose of the
    /// object: `out[i] = p(y = 1 | pad, hypotheses[i])`. No allocation.
    ///
    /// # Panics
    /// If `out.len() != hypotheses.len()`.
    pub fn likelihoods(&self, world_from_pad: &Pose, hypotheses: &[Pose], out: &mut [Real]) {
        assert_eq!(out.len(), hypotheses.len(), "one output per hypothesis");
        let origin = world_from_pad.translation.vector.into();
        let normal = world_from_pad.rotation * Vector3::z();
        for (o, world_from_object) in out.iter_mut().zip(hypotheses) {
            let object_origin = world_from_object.inverse_transform_point(&origin);
            let object_normal = world_from_object.inverse_transform_vector(&normal);
            *o = self.likelihood_in_object_frame(&object_origin, &object_normal);
        }
    }

    /// `h(x, p)`: the likelihood of every pad (`pads`, in sensor order) with
    /// the object at `hypothesis`. No allocation.
    ///
    /// # Panics
    /// If `out.len() != pads.len()`.
    pub fn expected_observation(&self, pads: &[Pose], hypothesis: &Pose, out: &mut [Real]) {
        assert_eq!(out.len(), pads.len(), "one output per pad");
        for (o, pad) in out.iter_mut().zip(pads) {
            *o = self.contact_likelihood(pad, hypothesis);
        }
    }
}
