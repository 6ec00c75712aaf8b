//! Primitive contact wrenches: the edges of each linearised friction cone and
//! the wrenches they exert on the object.
//!
//! As GraspIt! builds them, edge `i` of `m` of a contact with unit inward
//! normal `n` and tangents `t1, t2` is `f_i = n + mu (cos a_i t1 + sin a_i
//! t2)` with `a_i = 2 pi i / m`, NOT normalised (so the normal component of
//! every edge is 1 and the cone's size grows with `mu`), and its wrench is
//! `[f_i, (p - c) x f_i / torque_scale]`.

use crate::contact::{Contact, QualityParams};
use crate::error::GraspError;
use palpate_geometry::math::Vector3;

/// Largest number of friction-cone edges accepted: more only slows the 6-D
/// hull (its size grows quickly with the number of points) for a cone that is
/// already within 0.1% of the circular one.
pub const MAX_EDGES: usize = 64;

/// Farthest a contact point may lie from [`QualityParams::center`], in
/// torque scales. The torque scale is the object's radius (palpate's and
/// GraspIt!'s convention), so every contact on the object is within 1; a
/// point a thousand radii away is not a contact on the object, and its
/// torques would swamp (or, near `1e300`, overflow) the forces.
pub const MAX_LEVER_TORQUE_SCALES: f64 = 1e3;

/// A 6-D wrench `[fx, fy, fz, tx, ty, tz]` with the torque divided by the
/// torque scale.
pub type Wrench = [f64; 6];

/// The tangent frame `(t1, t2)` of a unit normal `n`, deterministic in `n`:
/// `t1` is `n x e_j` normalised, with `e_j` the coordinate axis least aligned
/// with `n` (the first such on ties), and `t2 = n x t1`, so `(t1, t2, n)` is
/// right-handed and orthonormal.
#[must_use]
pub fn tangent_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let axis = (0..3)
        .min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
        .unwrap_or(0);
    let t1 = n.cross(&Vector3::ith(axis, 1.0)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

/// The `edges` edges of the linearised friction cone of unit normal `n`.
#[must_use]
pub fn friction_cone_edges(n: &Vector3<f64>, mu: f64, edges: usize) -> Vec<Vector3<f64>> {
    let (t1, t2) = tangent_basis(n);
    (0..edges)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / edges as f64;
            n + (t1 * a.cos() + t2 * a.sin()) * mu
        })
        .collect()
}

/// Checks the parameters: `mu` finite and `>= 0`, `3 <= edges <=
/// MAX_EDGES`, `center` finite, `torque_scale` finite and `> 0`.
///
/// # Errors
/// [`GraspError::Param`] naming the first bad field.
pub fn validate_params(params: &QualityParams) -> Result<(), GraspError> {
    let bad = |field, value, problem| {
        Err(GraspError::Param {
            field,
            value,
            problem,
        })
    };
    if !(params.mu.is_finite() && params.mu >= 0.0) {
        return bad("mu", params.mu, "must be finite and >= 0");
    }
    if params.edges < 3 {
        return bad("edges", params.edges as f64, "must be at least 3");
    }
    if params.edges > MAX_EDGES {
        return bad("edges", params.edges as f64, "must be at most 64");
    }
    if let Some(&x) = params.center.coords.iter().find(|x| !x.is_finite()) {
        return bad("center", x, "must be finite");
    }
    if !(params.torque_scale.is_finite() && params.torque_scale > 0.0) {
        return bad(
            "torque_scale",
            params.torque_scale,
            "must be finite and > 0",
        );
    }
    Ok(())
}

/// The unit inward normal of contact `index`.
///
/// # Errors
/// [`GraspError::Contact`] if the point is not finite or the normal is not
/// finite or (numerically) zero.
pub fn unit_normal(contact: &Contact, index: usize) -> Result<Vector3<f64>, GraspError> {
    let bad = |field, problem| {
        Err(GraspError::Contact {
            index,
            field,
            problem,
        })
    };
    if contact.point.coords.iter().any(|x| !x.is_finite()) {
        return bad("point", "must be finite");
    }
    if contact.normal.iter().any(|x| !x.is_finite()) {
        return bad("normal", "must be finite");
    }
    let norm = contact.normal.norm();
    if norm <= 1e-12 {
        return bad("normal", "must not be zero");
    }
    Ok(contact.normal / norm)
}

/// All primitive wrenches of the grasp, `params.edges` per contact, in
/// contact order. Every contact point must lie within
/// [`MAX_LEVER_TORQUE_SCALES`] torque scales of the centre.
///
/// # Errors
/// [`GraspError::Param`] or [`GraspError::Contact`] for bad input (see
/// [`validate_params`] and [`unit_normal`]).
pub fn primitive_wrenches(
    contacts: &[Contact],
    params: &QualityParams,
) -> Result<Vec<Wrench>, GraspError> {
    validate_params(params)?;
    let mut wrenches = Vec::with_capacity(contacts.len() * params.edges);
    for (index, contact) in contacts.iter().enumerate() {
        let n = unit_normal(contact, index)?;
        let lever = contact.point - params.center;
        if lever.norm() > MAX_LEVER_TORQUE_SCALES * params.torque_scale {
            return Err(GraspError::Contact {
                index,
                field: "point",
                problem: "lies more than 1000 torque scales from center (MAX_LEVER_TORQUE_SCALES): \
                          not a contact on the object",
            });
        }
        for f in friction_cone_edges(&n, params.mu, params.edges) {
            let torque = lever.cross(&f) / params.torque_scale;
            wrenches.push([f.x, f.y, f.z, torque.x, torque.y, torque.z]);
        }
    }
    Ok(wrenches)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use palpate_geometry::math::Point3;

    #[test]
    fn tangent_basis_is_orthonormal_and_right_handed() {
        for n in [
            Vector3::x(),
            -Vector3::y(),
            Vector3::new(0.3, -0.4, 0.866).normalize(),
            Vector3::new(1.0, 1.0, 1.0).normalize(),
        ] {
            let (t1, t2) = tangent_basis(&n);
            assert_relative_eq!(t1.norm(), 1.0, epsilon = 1e-15);
            assert_relative_eq!(t2.norm(), 1.0, epsilon = 1e-15);
            assert!(t1.dot(&n).abs() < 1e-15 && t2.dot(&n).abs() < 1e-15);
            assert_relative_eq!(t1.cross(&t2), n, epsilon = 1e-15);
        }
    }

    #[test]
    fn edges_have_unit_normal_component_and_tangential_length_mu() {
        let n = Vector3::new(0.0, 0.6, -0.8);
        let edges = friction_cone_edges(&n, 0.5, 8);
        assert_eq!(edges.len(), 8);
        for f in &edges {
            assert_relative_eq!(f.dot(&n), 1.0, epsilon = 1e-15);
            assert_relative_eq!((f - n).norm(), 0.5, epsilon = 1e-15);
        }
        // a_0 = 0: the first edge leans along t1.
        assert_relative_eq!(edges[0], n + tangent_basis(&n).0 * 0.5, epsilon = 1e-15);
    }

    #[test]
    fn wrench_is_force_and_scaled_lever_cross_force() {
        let params = QualityParams {
            mu: 0.0,
            edges: 3,
            center: Point3::new(0.0, 0.0, 1.0),
            torque_scale: 2.0,
        };
        let contact = Contact::new(Point3::new(1.0, 0.0, 1.0), Vector3::new(0.0, 3.0, 0.0));
        let w = primitive_wrenches(&[contact], &params).unwrap();
        // f = y, lever = x: torque = x cross y / 2 = z / 2.
        assert_eq!(w.len(), 3);
        assert_relative_eq!(w[0].as_slice(), [0.0, 1.0, 0.0, 0.0, 0.0, 0.5].as_slice());
    }

    #[test]
    fn bad_input_names_the_field() {
        let good = Contact::new(Point3::origin(), Vector3::z());
        let p = QualityParams::default();
        let err = |contacts: &[Contact], params: &QualityParams| {
            primitive_wrenches(contacts, params)
                .unwrap_err()
                .to_string()
        };
        let zero = Contact::new(Point3::origin(), Vector3::zeros());
        assert_eq!(
            err(&[good, zero], &p),
            "contacts[1].normal: must not be zero"
        );
        let nan = Contact::new(Point3::new(f64::NAN, 0.0, 0.0), Vector3::z());
        assert_eq!(err(&[nan], &p), "contacts[0].point: must be finite");
        let nan_normal = Contact::new(Point3::origin(), Vector3::new(0.0, f64::NAN, 1.0));
        assert_eq!(err(&[nan_normal], &p), "contacts[0].normal: must be finite");
        let far = Contact::new(Point3::new(1e300, 0.0, 0.0), Vector3::z());
        assert!(
            err(&[good, far], &p).starts_with("contacts[1].point: lies more than 1000"),
            "{}",
            err(&[good, far], &p)
        );
        let with = |f: fn(&mut QualityParams)| {
            let mut q = p.clone();
            f(&mut q);
            err(&[good], &q)
        };
        assert!(with(|q| q.mu = -0.1).starts_with("mu = -0.1"));
        assert!(with(|q| q.mu = f64::NAN).starts_with("mu = NaN"));
        assert!(with(|q| q.edges = 2).starts_with("edges = 2"));
        assert!(with(|q| q.edges = 65).starts_with("edges = 65"));
        assert!(with(|q| q.torque_scale = 0.0).starts_with("torque_scale = 0"));
        assert!(with(|q| q.center.y = f64::INFINITY).starts_with("center = inf"));
    }
}
