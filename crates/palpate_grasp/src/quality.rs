//! The Ferrari-Canny L1 quality and the force-closure test.

use crate::contact::{Contact, QualityParams};
use crate::error::GraspError;
use crate::hull::{HullError, min_facet_support};
use crate::wrench::{Wrench, primitive_wrenches};

/// Relative tolerance of the force-closure test: the origin counts as
/// strictly inside the wrench hull when its distance to every facet exceeds
/// this fraction of the largest primitive wrench's norm.
pub const FORCE_CLOSURE_REL_TOLERANCE: f64 = 1e-9;

/// The quality of a grasp.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspQuality {
    /// The origin of wrench space is strictly inside the hull of the
    /// primitive wrenches: the grasp resists any external wrench.
    pub force_closure: bool,
    /// Ferrari-Canny L1 quality: radius of the largest ball around the origin
    /// inside the hull of the primitive wrenches (force units; torques are
    /// divided by the torque scale). 0 without force closure.
    pub epsilon: f64,
}

impl GraspQuality {
    /// The quality of a grasp without force closure.
    pub const NONE: Self = Self {
        force_closure: false,
        epsilon: 0.0,
    };
}

/// The Ferrari-Canny L1 quality and force closure of `contacts`.
///
/// No contacts, or contacts whose wrenches span fewer than 6 dimensions (two
/// point contacts, frictionless contacts on a sphere) give
/// [`GraspQuality::NONE`]: the origin cannot be strictly inside a flat hull.
///
/// # Errors
/// [`GraspError::Param`] / [`GraspError::Contact`] for bad input, naming the
/// field; [`GraspError::Hull`] if the hull construction fails numerically.
pub fn evaluate(contacts: &[Contact], params: &QualityParams) -> Result<GraspQuality, GraspError> {
    let wrenches = primitive_wrenches(contacts, params)?;
    quality_of_wrenches(&wrenches)
}

/// The quality of an explicit set of primitive wrenches (finite).
///
/// epsilon is the minimum over the hull's facets of the origin's distance to
/// the facet hyperplane, when the origin is on the inner side of all of them
/// by more than the tolerance. Each facet's offset is re-measured as the
/// largest projection of any wrench on its normal, so a rounding error in the
/// hull can only enlarge the offset to a true supporting value: the result is
/// `min_u max_i <w_i, u>` over the facet normals `u`
/// ([`crate::hull::min_facet_support`], which finds it without the hull of
/// every wrench: near-linear in the number of contacts).
///
/// # Errors
/// [`GraspError::Hull`] if the hull construction fails numerically or a
/// wrench is not finite.
pub fn quality_of_wrenches(wrenches: &[Wrench]) -> Result<GraspQuality, GraspError> {
    let epsilon = match min_facet_support(wrenches) {
        Ok(epsilon) => epsilon,
        Err(HullError::LowerDimensional { .. }) => return Ok(GraspQuality::NONE),
        Err(e) => return Err(GraspError::Hull(e)),
    };
    let largest = wrenches
        .iter()
        .map(|w| dot6(w, w).sqrt())
        .fold(0.0_f64, f64::max);
    if epsilon > FORCE_CLOSURE_REL_TOLERANCE * largest {
        Ok(GraspQuality {
            force_closure: true,
            epsilon,
        })
    } else {
        Ok(GraspQuality::NONE)
    }
}

fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_contacts_is_no_closure() {
        let q = evaluate(&[], &QualityParams::default()).unwrap();
        assert_eq!(q, GraspQuality::NONE);
    }

    #[test]
    fn cross_polytope_epsilon_is_its_inradius() {
        // Vertices +-s_k e_k: facets sum_k sigma_k x_k / s_k = 1, at distance
        // 1 / sqrt(sum 1 / s_k^2) from the origin.
        let s = [1.0, 2.0, 0.5, 1.0, 3.0, 1.5];
        let mut wrenches = Vec::new();
        for k in 0..6 {
            for sign in [1.0, -1.0] {
                let mut w = [0.0; 6];
                w[k] = sign * s[k];
                wrenches.push(w);
            }
        }
        let q = quality_of_wrenches(&wrenches).unwrap();
        let expected = 1.0 / s.iter().map(|x| 1.0 / (x * x)).sum::<f64>().sqrt();
        assert!(q.force_closure);
        assert!(
            (q.epsilon - expected).abs() < 1e-12,
            "{} vs {expected}",
            q.epsilon
        );
    }

    #[test]
    fn origin_on_a_facet_is_no_closure() {
        // A full-dimensional simplex with the origin as one vertex.
        let mut wrenches = vec![[0.0; 6]];
        for k in 0..6 {
            let mut w = [0.0; 6];
            w[k] = 1.0;
            wrenches.push(w);
        }
        assert_eq!(quality_of_wrenches(&wrenches).unwrap(), GraspQuality::NONE);
    }
}
