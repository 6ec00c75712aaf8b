//! Laws of the quality and of the hull, as property tests with fixed seeds:
//! invariance under permuting contacts and under scaling the whole grasp,
//! torque_scale acting on the torque part only, epsilon never negative, the
//! hull containing its input, the hull's epsilon agreeing with brute-force
//! facet enumeration on small and degenerate (lattice) point sets, the lazy
//! (fast) epsilon agreeing with the full hull's on grasps and point sets,
//! and flat wrench sets (rank below 6) never in force closure.

mod oracle;

use palpate_geometry::math::{Point3, Vector3};
use palpate_grasp::hull::{HullError, affine_rank, convex_hull};
use palpate_grasp::wrench::primitive_wrenches;
use palpate_grasp::{Contact, GraspQuality, QualityParams, evaluate, quality_of_wrenches};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

/// A grasp of 2..=5 contacts on a sphere (radius 2-10 cm) around a random
/// centre, normals pointing roughly inward, random mu and edge count.
fn grasp() -> impl Strategy<Value = (Vec<Contact>, QualityParams)> {
    let contact = (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-0.3..0.3f64),
    );
    (
        prop::collection::vec(contact, 2..=5),
        prop::array::uniform3(-1.0..1.0f64),
        0.02..0.1f64,
        0.0..1.0f64,
        3usize..=8,
    )
        .prop_map(|(raw, c, radius, mu, edges)| {
            let center = Point3::from(Vector3::from(c));
            let contacts = raw
                .into_iter()
                .map(|(d, noise)| {
                    let d = Vector3::from(d) + Vector3::new(1e-3, 0.0, 0.0);
                    let d = d.normalize();
                    Contact::new(center + d * radius, -d + Vector3::from(noise))
                })
                .collect();
            let params = QualityParams {
                mu,
                edges,
                center,
                torque_scale: radius,
            };
            (contacts, params)
        })
}

/// Random 6-D points: continuous in [-1, 1]^6, or on the lattice
/// {-1, 0, 1}^6 (many coplanar and repeated points), shifted so the origin
/// is sometimes outside.
fn points6(count: std::ops::Range<usize>) -> impl Strategy<Value = Vec<[f64; 6]>> {
    let continuous = prop::collection::vec(prop::array::uniform6(-1.0..1.0f64), count.clone());
    let lattice = prop::collection::vec(prop::array::uniform6(-1i8..=1), count)
        .prop_map(|ps| ps.into_iter().map(|p| p.map(f64::from)).collect());
    (
        prop_oneof![continuous, lattice],
        prop::array::uniform6(-0.4..0.4f64),
    )
        .prop_map(|(ps, shift): (Vec<[f64; 6]>, [f64; 6])| {
            ps.into_iter()
                .map(|p| std::array::from_fn(|k| p[k] + shift[k]))
                .collect()
        })
}

proptest! {
    #![proptest_config(config(64, 0x6a5b_0001))]

    #[test]
    fn permuting_contacts_keeps_epsilon((contacts, params) in grasp(), rotate in 0usize..5) {
        let q = evaluate(&contacts, &params).unwrap();
        let mut permuted = contacts.clone();
        permuted.reverse();
        let r = rotate % permuted.len();
        permuted.rotate_left(r);
        let p = evaluate(&permuted, &params).unwrap();
        prop_assert!((q.epsilon - p.epsilon).abs() < 1e-9, "{q:?} vs {p:?}");
        prop_assert_eq!(q.force_closure, p.force_closure);
    }

    #[test]
    fn epsilon_is_never_negative((contacts, params) in grasp()) {
        let q = evaluate(&contacts, &params).unwrap();
        prop_assert!(q.epsilon.is_finite() && q.epsilon >= 0.0);
        prop_assert_eq!(q.force_closure, q.epsilon > 0.0);
    }

    #[test]
    fn torque_scale_scales_only_the_torque((contacts, params) in grasp(), s in 0.1..10.0f64) {
        let base = primitive_wrenches(&contacts, &params).unwrap();
        let scaled_params = QualityParams { torque_scale: params.torque_scale * s, ..params.clone() };
        let scaled = primitive_wrenches(&contacts, &scaled_params).unwrap();
        for (a, b) in base.iter().zip(&scaled) {
            for k in 0..3 {
                prop_assert_eq!(a[k], b[k]);
            }
            for k in 3..6 {
                prop_assert!((a[k] / s - b[k]).abs() <= 1e-12 * (1.0 + a[k].abs()));
            }
        }
    }

    #[test]
    fn scaling_the_whole_grasp_keeps_epsilon((contacts, params) in grasp(), k in 0.1..10.0f64) {
        let q = evaluate(&contacts, &params).unwrap();
        let scaled: Vec<Contact> = contacts
            .iter()
            .map(|c| Contact::new(Point3::from(c.point.coords * k), c.normal))
            .collect();
        let scaled_params = QualityParams {
            center: Point3::from(params.center.coords * k),
            torque_scale: params.torque_scale * k,
            ..params.clone()
        };
        let p = evaluate(&scaled, &scaled_params).unwrap();
        prop_assert!((q.epsilon - p.epsilon).abs() < 1e-9, "{q:?} vs {p:?}");
    }
}

proptest! {
    #![proptest_config(config(96, 0x6a5b_0002))]

    #[test]
    fn hull_contains_every_input_point(points in points6(7..40)) {
        match convex_hull(&points) {
            Ok(hull) => {
                let tol = 10.0 * hull.tolerance();
                prop_assert!(hull.facets().len() >= 7);
                for f in hull.facets() {
                    let norm: f64 = f.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
                    prop_assert!((norm - 1.0).abs() < 1e-12);
                    for p in &points {
                        prop_assert!(f.distance(p) <= tol, "point {p:?} above facet {f:?}");
                    }
                    for &v in &f.vertices {
                        prop_assert!(f.distance(&points[v]).abs() <= tol);
                    }
                }
            }
            Err(HullError::LowerDimensional { affine_rank: r, .. }) => {
                prop_assert!(r < 6);
                prop_assert_eq!(r, affine_rank(&points));
            }
            Err(e) => prop_assert!(false, "hull failed: {e}"),
        }
    }

    #[test]
    fn hull_epsilon_matches_facet_enumeration(points in points6(7..13)) {
        let q = quality_of_wrenches(&points).unwrap();
        let reference = oracle::epsilon_by_facet_enumeration(&points);
        prop_assert!((q.epsilon - reference).abs() < 1e-9, "hull {} vs enumeration {reference}", q.epsilon);
    }
}

proptest! {
    #![proptest_config(config(16, 0x6a5b_0003))]

    #[test]
    fn no_direction_beats_the_hull((contacts, params) in grasp(), seed in any::<u64>()) {
        // Every facet value is the support of a real direction, so the hull
        // is exact iff no direction has a lower support: a missed facet would
        // show up here as a search result below the hull's epsilon.
        let q = evaluate(&contacts, &params).unwrap();
        let w = primitive_wrenches(&contacts, &params).unwrap();
        let searched = oracle::epsilon_by_direction_search(&w, seed);
        prop_assert!(searched >= q.epsilon - 1e-9, "search {searched} below hull {}", q.epsilon);
        // The search converges from above and can stall a little high (up to
        // ~4% seen over 300 random grasps), so the other side is loose.
        if q.force_closure {
            prop_assert!(searched <= q.epsilon * 1.05, "search {searched} far above {}", q.epsilon);
        } else if affine_rank(&w) == 6 {
            // (On flat sets the search stalls slightly above its minimum of
            // at most 0, so only full-dimensional ones are checked.)
            prop_assert!(searched < 1e-6, "search found {searched} without force closure");
        }
    }
}

#[test]
fn four_contacts_eight_edges_match_the_direction_search() {
    // The bench's case size (32 wrenches): too many subsets to enumerate, so
    // the independent reference is the direction search.
    let center = Point3::new(0.6, -0.1, 0.85);
    let contacts: Vec<Contact> = [
        Vector3::new(-1.0, 0.1, 0.05),
        Vector3::new(0.9, 0.4, 0.2),
        Vector3::new(0.95, -0.05, -0.1),
        Vector3::new(0.8, -0.5, 0.15),
    ]
    .iter()
    .map(|d| Contact::new(center + d.normalize() * 0.04, -d.normalize()))
    .collect();
    let params = QualityParams {
        mu: 0.4,
        edges: 8,
        center,
        torque_scale: 0.04,
    };
    let q = evaluate(&contacts, &params).unwrap();
    let w = primitive_wrenches(&contacts, &params).unwrap();
    let reference = oracle::epsilon_by_direction_search(&w, 3);
    assert!(q.force_closure);
    assert!(
        (q.epsilon - reference).abs() < 1e-9,
        "{} vs {reference}",
        q.epsilon
    );
}

/// The epsilon as it was computed before `min_facet_support`: the full hull
/// of every wrench, then the support value of each facet normal (0 when the
/// hull is flat).
fn epsilon_by_full_hull(points: &[[f64; 6]]) -> f64 {
    let hull = match convex_hull(points) {
        Ok(hull) => hull,
        Err(HullError::LowerDimensional { .. }) => return 0.0,
        Err(e) => panic!("hull failed: {e}"),
    };
    let support = |u: &[f64; 6]| {
        points
            .iter()
            .map(|p| p.iter().zip(u).map(|(a, b)| a * b).sum::<f64>())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    hull.facets()
        .iter()
        .map(|f| support(&f.normal))
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

/// A grasp of 2..=12 contacts spread around a sphere, as `grasp` but with
/// more contacts, so the lazy hull leaves many wrenches out.
fn many_contact_grasp() -> impl Strategy<Value = (Vec<Contact>, QualityParams)> {
    (
        prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 2..=12),
        0.0..1.0f64,
        3usize..=8,
    )
        .prop_map(|(raw, mu, edges)| grasp_on_sphere(&raw, 0.05, mu, edges))
}

/// Contacts in the directions `raw` (nudged off the origin) on a sphere of
/// `radius` about the origin, pushing inwards, and their quality
/// parameters (torques scaled by the radius).
fn grasp_on_sphere(
    raw: &[[f64; 3]],
    radius: f64,
    mu: f64,
    edges: usize,
) -> (Vec<Contact>, QualityParams) {
    let contacts = raw
        .iter()
        .map(|&d| {
            let d = (Vector3::from(d) + Vector3::new(1e-3, 0.0, 0.0)).normalize();
            Contact::new(Point3::from(d * radius), -d)
        })
        .collect();
    let params = QualityParams {
        mu,
        edges,
        center: Point3::origin(),
        torque_scale: radius,
    };
    (contacts, params)
}

proptest! {
    #![proptest_config(config(96, 0x6a5b_0004))]

    #[test]
    fn lazy_epsilon_matches_the_full_hull_on_grasps((contacts, params) in many_contact_grasp()) {
        let w = primitive_wrenches(&contacts, &params).unwrap();
        let q = quality_of_wrenches(&w).unwrap();
        let reference = epsilon_by_full_hull(&w);
        let scale = w.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
        prop_assert!((q.epsilon - reference).abs() <= 1e-9 * scale, "lazy {} vs full {reference}", q.epsilon);
    }

    #[test]
    fn lazy_epsilon_matches_the_full_hull_on_points(points in points6(7..80)) {
        let q = quality_of_wrenches(&points).unwrap();
        let reference = epsilon_by_full_hull(&points);
        prop_assert!((q.epsilon - reference).abs() <= 1e-8, "lazy {} vs full {reference}", q.epsilon);
    }
}

/// A grasp of exactly 4 contacts x 8 edges (the bench's size) on a sphere,
/// mu 0.2..1.0: the case the lazy hull is tuned for.
fn four_by_eight_grasp() -> impl Strategy<Value = (Vec<Contact>, QualityParams)> {
    (
        prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 4),
        0.2..1.0f64,
        0.02..0.1f64,
    )
        .prop_map(|(raw, mu, radius)| grasp_on_sphere(&raw, radius, mu, 8))
}

/// Points spanning a random affine subspace of 1..=5 dimensions of 6-D
/// (a random offset plus combinations of `rank` random directions), as
/// coplanar or otherwise flat wrench sets are: no interior.
fn flat_points() -> impl Strategy<Value = Vec<[f64; 6]>> {
    (1usize..=5).prop_flat_map(|rank| {
        (
            prop::array::uniform6(-0.5..0.5f64),
            prop::collection::vec(prop::array::uniform6(-1.0..1.0f64), rank),
            prop::collection::vec(prop::collection::vec(-1.0..1.0f64, rank), 7..40),
        )
            .prop_map(|(offset, directions, weights)| {
                weights
                    .iter()
                    .map(|w| {
                        std::array::from_fn(|k| {
                            offset[k] + directions.iter().zip(w).map(|(d, a)| a * d[k]).sum::<f64>()
                        })
                    })
                    .collect()
            })
    })
}

proptest! {
    #![proptest_config(config(128, 0x6a5b_0005))]

    #[test]
    fn fast_epsilon_matches_the_full_hull_at_four_by_eight((contacts, params) in four_by_eight_grasp()) {
        let w = primitive_wrenches(&contacts, &params).unwrap();
        let q = quality_of_wrenches(&w).unwrap();
        let reference = epsilon_by_full_hull(&w);
        prop_assert!((q.epsilon - reference).abs() <= 1e-9, "fast {} vs full {reference}", q.epsilon);
        prop_assert_eq!(q.force_closure, q.epsilon > 0.0);
    }

    #[test]
    fn flat_wrench_sets_have_no_force_closure(points in flat_points()) {
        prop_assert!(affine_rank(&points) < 6);
        prop_assert_eq!(quality_of_wrenches(&points).unwrap(), GraspQuality::NONE);
        prop_assert_eq!(epsilon_by_full_hull(&points), 0.0);
    }
}
