//! Grasps whose quality is known in closed form, checked against the crate
//! and against the brute-force references in `oracle`.

mod oracle;

use palpate_geometry::math::{Point3, Vector3};
use palpate_grasp::hull::affine_rank;
use palpate_grasp::wrench::primitive_wrenches;
use palpate_grasp::{Contact, GraspQuality, QualityParams, evaluate};

/// A contact on the sphere of `radius` around `center` in direction `d`,
/// pushing toward the centre.
fn on_sphere(center: Point3<f64>, radius: f64, d: Vector3<f64>) -> Contact {
    let d = d.normalize();
    Contact::new(center + d * radius, -d)
}

fn params(mu: f64, edges: usize, center: Point3<f64>, torque_scale: f64) -> QualityParams {
    QualityParams {
        mu,
        edges,
        center,
        torque_scale,
    }
}

/// The four contacts at +-x and +-y of a sphere.
fn four_on_equator(center: Point3<f64>, radius: f64) -> Vec<Contact> {
    [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()]
        .into_iter()
        .map(|d| on_sphere(center, radius, d))
        .collect()
}

#[test]
fn two_antipodal_point_contacts_are_not_force_closure() {
    // With hard fingers nothing resists torque about the line through the
    // two contacts: every wrench has zero torque about x, rank 5.
    let c = Point3::origin();
    let contacts = [
        on_sphere(c, 0.05, Vector3::x()),
        on_sphere(c, 0.05, -Vector3::x()),
    ];
    let p = params(0.5, 8, c, 0.05);
    assert_eq!(affine_rank(&primitive_wrenches(&contacts, &p).unwrap()), 5);
    assert_eq!(evaluate(&contacts, &p).unwrap(), GraspQuality::NONE);
}

#[test]
fn antipodal_pairs_with_friction_are_force_closure() {
    let c = Point3::new(0.3, -0.1, 0.8);
    let p = params(0.5, 8, c, 0.05);
    let q = evaluate(&four_on_equator(c, 0.05), &p).unwrap();
    assert!(q.force_closure && q.epsilon > 0.1, "{q:?}");
    // Three contacts 120 degrees apart on the equator also close.
    let three: Vec<Contact> = (0..3)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / 3.0;
            on_sphere(c, 0.05, Vector3::new(a.cos(), a.sin(), 0.0))
        })
        .collect();
    let q3 = evaluate(&three, &p).unwrap();
    assert!(q3.force_closure && q3.epsilon > 0.0, "{q3:?}");
    let w = primitive_wrenches(&three, &p).unwrap();
    let reference = oracle::epsilon_by_direction_search(&w, 7);
    assert!(
        (q3.epsilon - reference).abs() < 1e-9 * reference,
        "{} vs {reference}",
        q3.epsilon
    );
}

#[test]
fn antipodal_pairs_without_friction_are_not_force_closure() {
    // Frictionless forces on a sphere pass through its centre: no torque at
    // all; the four distinct wrenches (+-x, +-y forces) span a plane.
    let c = Point3::new(0.3, -0.1, 0.8);
    let p = params(0.0, 8, c, 0.05);
    let contacts = four_on_equator(c, 0.05);
    assert_eq!(affine_rank(&primitive_wrenches(&contacts, &p).unwrap()), 2);
    assert_eq!(evaluate(&contacts, &p).unwrap(), GraspQuality::NONE);
}

#[test]
fn three_contacts_on_one_side_are_not_force_closure() {
    // Contacts at 45 degrees from the pole on the upper cap: every edge has
    // f_z <= -cos 45 + mu sin 45 < 0 for mu < 1, so f_z = 0 separates the
    // origin from the hull.
    let c = Point3::origin();
    let three: Vec<Contact> = (0..3)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / 3.0;
            on_sphere(c, 0.05, Vector3::new(a.cos(), a.sin(), 1.0))
        })
        .collect();
    let p = params(0.5, 8, c, 0.05);
    let w = primitive_wrenches(&three, &p).unwrap();
    assert_eq!(
        affine_rank(&w),
        6,
        "full-dimensional, yet the origin is outside"
    );
    assert!(w.iter().all(|w| w[2] < 0.0));
    assert_eq!(evaluate(&three, &p).unwrap(), GraspQuality::NONE);
    assert_eq!(oracle::epsilon_by_facet_enumeration(&w[..16]), 0.0);
}

/// Four contacts at +-x, +-y of a sphere of radius r about c, torque_scale
/// r, m = 4 edges: epsilon = mu / sqrt(3) for mu <= 1/2.
///
/// Derivation. Scale by r (it cancels: the lever p - c = -r n and the torque
/// is divided by r), so take r = 1, c = 0, p_k = -n_k. With m = 4 the edges
/// are n + mu t for t in {+-t1, +-t2}; our tangent frame gives {+-y, +-z} at
/// +-x and {+-x, +-z} at +-y. For u = (F, T) = (a, b, c, d, e, f),
/// <w, u> = <f, F + T x p> = <n, F> + mu <t, F + n x T>, as T x p = n x T is
/// tangent. So the support function h(u) = max_i <w_i, u> is the largest of
///   A (+x):  -a + mu max(|b + f|, |c - e|)
///   B (-x):   a + mu max(|b - f|, |c + e|)
///   C (+y):  -b + mu max(|a - f|, |c + d|)
///   D (-y):   b + mu max(|a + f|, |c - d|)
/// and epsilon = min over |u| = 1 of h(u) = 1 / R with R = max{|u| : h <= 1}.
///
/// Upper bound: u0 = (0, 0, 0, 1, 1, 1) / mu gives h = 1 from all four, so
/// R >= sqrt(3) / mu and epsilon <= mu / sqrt(3). (The hull's torque slice
/// a = b = c = 0 is the octahedron |d| + |e| + |f| <= mu.)
///
/// Lower bound: let h(u) <= 1 and B = 1/mu >= 2. The mirrors x -> -x,
/// y -> -y, z -> -z and the swap x <-> y map the grasp to itself and act on
/// u as (-a, b, c, d, -e, -f), (a, -b, c, -d, e, -f), (a, b, -c, -d, -e, f)
/// and (b, a, c, -e, -d, -f), preserving h and |u|; so take 0 <= a <= b and
/// c >= 0. Each line above splits into two constraints of the form
/// |x - y| <= s, |x + y| <= t, which give |y| <= (s + t) / 2 - ||x| - |t -
/// s| / 2|. Hence, with p = aB and q = bB:
///   |e| <= B - |c - p|   (from A, B: |c - e| <= (1 + a)B, |c + e| <= (1 - a)B)
///   |d| <= B - |c - q|   (from C, D)
///   |f| <= B - (p + b)   (f <= (1 - b)B - a from D and f >= b - (1 - a)B
///                         from B, and q + a >= p + b as b >= a, B >= 1)
/// while c <= B (add the two e constraints), b <= 1 (from D) and each bound
/// is in [0, B]. With (B - s)^2 = B^2 - s(2B - s) <= B^2 - sB for s in [0, B]:
///   |u|^2 <= 3B^2 + a^2 + b^2 + c^2 - B(|c - q| + |c - p| + p + b)
///         <= 3B^2 + (a^2 + b^2 - Bb) + (c^2 - Bc)   [|c - p| + p >= c]
///         <= 3B^2                                   [a <= b <= 1, B >= 2; c <= B]
/// so R <= sqrt(3) / mu and epsilon >= mu / sqrt(3).
#[test]
fn four_contact_grasp_epsilon_is_mu_over_sqrt3() {
    let center = Point3::new(0.1, -0.2, 0.3);
    let radius = 0.04;
    let contacts = four_on_equator(center, radius);
    for mu in [0.1, 0.3, 0.5] {
        let p = params(mu, 4, center, radius);
        let expected = mu / 3f64.sqrt();
        let q = evaluate(&contacts, &p).unwrap();
        assert!(q.force_closure);
        assert!(
            (q.epsilon - expected).abs() < 1e-9,
            "mu {mu}: {} vs {expected}",
            q.epsilon
        );
        let w = primitive_wrenches(&contacts, &p).unwrap();
        let enumerated = oracle::epsilon_by_facet_enumeration(&w);
        assert!(
            (enumerated - expected).abs() < 1e-9,
            "enumeration {enumerated}"
        );
        let searched = oracle::epsilon_by_direction_search(&w, 11);
        assert!(
            searched >= expected - 1e-12 && searched < expected * (1.0 + 1e-9),
            "direction search {searched} vs {expected}"
        );
    }
}

#[test]
fn more_edges_never_lower_the_four_contact_epsilon_much() {
    // 8 edges contain the 4-edge cones (same t1, t2 directions among them),
    // so epsilon can only grow; the circular cone bounds it above.
    let c = Point3::origin();
    let contacts = four_on_equator(c, 1.0);
    let four = evaluate(&contacts, &params(0.5, 4, c, 1.0))
        .unwrap()
        .epsilon;
    let eight = evaluate(&contacts, &params(0.5, 8, c, 1.0))
        .unwrap()
        .epsilon;
    let w = primitive_wrenches(&contacts, &params(0.5, 8, c, 1.0)).unwrap();
    let searched = oracle::epsilon_by_direction_search(&w, 5);
    assert!(eight >= four - 1e-12, "{eight} < {four}");
    assert!(
        (eight - searched).abs() < 1e-9 * searched,
        "{eight} vs {searched}"
    );
}
