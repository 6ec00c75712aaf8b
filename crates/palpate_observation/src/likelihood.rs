//! The contact likelihood of Section IV-A: for a sensor pad at a pose and the
//! object at a hypothesis pose, `p(y = 1) = eta exp(-lambda d)` when the pad
//! lies within `d_max` of the surface and faces it, else 0; and `h(x, p_i)`,
//! the likelihoods of all pads stacked.

use std::sync::Arc;

use palpate_geometry::math::{Point3, Pose, Real, Vector3};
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

    /// `eta exp(-lambda d)` for a surface `d` away (`d <= 0`, inside, reads
    /// as 0: `eta`), and 0 beyond `d_max`: the likelihood as a function of
    /// the distance alone, without the pad's test that it faces the surface
    /// (for a contact read on a link rather than on a pad).
    #[must_use]
    pub fn likelihood_at_distance(&self, d: Real) -> Real {
        if d > self.params.d_max_m {
            0.0
        } else {
            decay(self.params.eta, self.params.lambda, d)
        }
    }

    /// `p(y = 1 | x, p)` for one pad (`world_from_pad`: origin on the pad,
    /// +z its outward normal) and the object at `world_from_object`. Both
    /// normals are compared in the object frame. A non-finite pose gives 0.
    #[must_use]
    pub fn contact_likelihood(&self, world_from_pad: &Pose, world_from_object: &Pose) -> Real {
        Pad::new(self, world_from_pad).likelihood(world_from_object)
    }

    /// The likelihood of one pad against every hypothesis pose of the
    /// object: `out[i] = p(y = 1 | pad, hypotheses[i])`. No allocation.
    ///
    /// # Panics
    /// If `out.len() != hypotheses.len()`.
    pub fn likelihoods(&self, world_from_pad: &Pose, hypotheses: &[Pose], out: &mut [Real]) {
        assert_eq!(out.len(), hypotheses.len(), "one output per hypothesis");
        let pad = Pad::new(self, world_from_pad);
        for (o, world_from_object) in out.iter_mut().zip(hypotheses) {
            *o = pad.likelihood(world_from_object);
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

/// One pad against many hypotheses, with everything that does not depend on
/// the hypothesis read once (the loop then touches only the grid).
struct Pad<'a> {
    object: &'a ObjectModel,
    origin: Point3<Real>,
    normal: Vector3<Real>,
    eta: Real,
    lambda: Real,
    d_max: Real,
}

impl<'a> Pad<'a> {
    #[inline]
    fn new(model: &'a ContactModel, world_from_pad: &Pose) -> Self {
        Self {
            object: &model.object,
            origin: world_from_pad.translation.vector.into(),
            normal: world_from_pad.rotation * Vector3::z(),
            eta: model.params.eta,
            lambda: model.params.lambda,
            d_max: model.params.d_max_m,
        }
    }

    /// The likelihood with the object at `world_from_object`: the pad moved
    /// into the object frame, where the grid lives. Penetration (`d < 0`)
    /// is clamped to `d = 0`: the surest contact, likelihood `eta`, never
    /// above it.
    #[inline]
    fn likelihood(&self, world_from_object: &Pose) -> Real {
        let origin = world_from_object.inverse_transform_point(&self.origin);
        let normal = world_from_object.inverse_transform_vector(&self.normal);
        // Only the sign of <n_pad, n_surface> matters: the raw gradient
        // saves normalising it.
        match self
            .object
            .distance_and_gradient_within(&origin, self.d_max)
        {
            Some((d, gradient)) if normal.dot(&gradient) < 0.0 => decay(self.eta, self.lambda, d),
            _ => 0.0,
        }
    }
}

/// `eta exp(-lambda d)`, with a penetration (`d < 0`) clamped to `d = 0`:
/// the surest contact, likelihood `eta`, never above it.
#[inline]
fn decay(eta: Real, lambda: Real, d: Real) -> Real {
    eta * (-lambda * d.max(0.0)).exp()
}
