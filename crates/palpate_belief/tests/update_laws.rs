//! The laws of the belief update: weights sum to one after any
//! sequence of updates, ESS stays in [1, N], a contact observed on the true
//! pose raises the true pose's weight, a no-contact sweep removes the
//! particles whose object lies in its way, and the same seed gives the same
//! particles whatever the thread count.

mod common;

use common::{HALF_BOX, RADIUS, fixture, no_resampling, object_at, straight};
use palpate_belief::{Belief, BeliefParams, Evidence, update};
use palpate_geometry::math::Pose;
use palpate_geometry::rng::seeded_rng;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::RngExt;

/// `n` poses around `centre`: uniform offsets of up to `spread_m` on x and
/// y, 5 mm on z, any yaw.
fn cloud(centre: [f64; 3], spread_m: f64, n: usize, seed: u64) -> Vec<Pose> {
    let mut rng = seeded_rng(seed);
    (0..n)
        .map(|_| {
            let mut xyz = centre;
            xyz[0] += rng.random_range(-spread_m..spread_m);
            xyz[1] += rng.random_range(-spread_m..spread_m);
            xyz[2] += rng.random_range(-0.005..0.005);
            object_at(xyz, rng.random_range(-3.1..3.1))
        })
        .collect()
}

/// The finger approaches the object at `truth` along +x and stops with its
/// pad on the surface.
fn touch_evidence(truth: &Pose) -> Evidence {
    let t = truth.translation.vector;
    let stop_x = t.x - RADIUS - HALF_BOX;
    Evidence {
        traversed: straight([stop_x - 0.15, t.y, t.z], [stop_x, t.y, t.z], 60),
        contacts: vec![common::INDEX],
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: RngSeed::Fixed(41), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn contact_on_the_true_pose_raises_its_weight(
        x in 0.3..0.6f64, y in -0.2..0.2f64, z in 0.0..0.3f64, seed in 0u64..1000,
    ) {
        let f = fixture();
        let truth = object_at([x, y, z], 0.0);
        let mut poses = cloud([x, y, z], 0.03, 63, seed);
        poses.push(truth);
        let n = poses.len();
        let mut belief = Belief::from_particles(poses).unwrap();
        let report = update(
            &mut belief, &touch_evidence(&truth), &f.robot, &f.contact_model,
            &no_resampling(), &mut seeded_rng(seed),
        ).unwrap();
        prop_assert!(!report.collapsed);
        let w = belief.normalized_weights();
        // Before: 1/N. After: well above the average of the others.
        let others = (1.0 - w[n - 1]) / (n - 1) as f64;
        prop_assert!(w[n - 1] > 2.0 * others, "true {} vs others {}", w[n - 1], others);
    }

    #[test]
    fn a_no_contact_sweep_removes_the_particles_in_its_way(
        x in 0.3..0.6f64, y in -0.2..0.2f64, z in 0.0..0.3f64, seed in 0u64..1000,
    ) {
        let f = fixture();
        // Cluster A lies across the sweep line, cluster B 0.3 m to the side.
        let mut poses = cloud([x, y, z], 0.01, 40, seed);
        poses.extend(cloud([x, y + 0.3, z], 0.01, 40, seed + 1));
        let mut belief = Belief::from_particles(poses).unwrap();
        let evidence = Evidence {
            traversed: straight([x - 0.2, y, z], [x + 0.2, y, z], 80),
            contacts: vec![],
        };
        let report = update(
            &mut belief, &evidence, &f.robot, &f.contact_model,
            &no_resampling(), &mut seeded_rng(seed),
        ).unwrap();
        prop_assert!(!report.collapsed);
        let w = belief.normalized_weights();
        let in_the_way: f64 = w[..40].iter().sum();
        prop_assert!(in_the_way < 1e-6, "weight left in the way: {in_the_way}");
    }

    #[test]
    fn weights_stay_normalised_and_ess_bounded_over_any_sequence(
        seed in 0u64..1000, steps in 1usize..5,
    ) {
        let f = fixture();
        let n = 60;
        let mut belief = Belief::from_particles(cloud([0.4, 0.0, 0.1], 0.03, n, seed)).unwrap();
        let mut rng = seeded_rng(seed);
        let params = BeliefParams::default();
        for _ in 0..steps {
            let from: [f64; 3] = [0.2, rng.random_range(-0.08..0.08), rng.random_range(0.0..0.2)];
            let to: [f64; 3] = [rng.random_range(0.3..0.5), from[1], from[2]];
            let contacts = if rng.random::<bool>() { vec![common::INDEX] } else { vec![] };
            let evidence = Evidence { traversed: straight(from, to, 30), contacts };
            let report = update(&mut belief, &evidence, &f.robot, &f.contact_model, &params, &mut rng).unwrap();
            let sum: f64 = belief.normalized_weights().iter().sum();
            prop_assert!((sum - 1.0).abs() < 1e-9, "sum {sum}");
            prop_assert_eq!(belief.len(), n);
            prop_assert!(belief.log_weights().iter().all(|w| !w.is_nan()));
            for ess in [report.ess_before, report.ess_after, belief.effective_sample_size()] {
                prop_assert!((1.0..=n as f64).contains(&ess), "ess {ess}");
            }
        }
    }
}

#[test]
fn same_seed_same_particles_whatever_the_thread_count() {
    let f = fixture();
    let truth = object_at([0.4, 0.0, 0.1], 0.0);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut belief = Belief::from_particles(cloud([0.4, 0.0, 0.1], 0.03, 200, 3)).unwrap();
            let params = BeliefParams {
                resample_ess_fraction: 1.0,
                ..BeliefParams::default()
            };
            let report = update(
                &mut belief,
                &touch_evidence(&truth),
                &f.robot,
                &f.contact_model,
                &params,
                &mut seeded_rng(77),
            )
            .unwrap();
            assert!(report.resampled);
            belief
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(1));
}

#[test]
fn evidence_no_particle_explains_collapses_and_recovers() {
    let f = fixture();
    let mut belief = Belief::from_particles(cloud([0.4, 0.0, 0.1], 0.01, 100, 5)).unwrap();
    // A contact reported 0.5 m away from every particle.
    let evidence = Evidence {
        traversed: straight([0.0, 0.5, 0.1], [0.1, 0.5, 0.1], 10),
        contacts: vec![common::INDEX],
    };
    let report = update(
        &mut belief,
        &evidence,
        &f.robot,
        &f.contact_model,
        &BeliefParams::default(),
        &mut seeded_rng(1),
    )
    .unwrap();
    assert!(report.collapsed && report.resampled);
    assert_eq!(belief.len(), 100);
    assert!(
        belief
            .poses()
            .iter()
            .all(palpate_geometry::math::pose_is_finite)
    );
    let sum: f64 = belief.normalized_weights().iter().sum();
    assert!((sum - 1.0).abs() < 1e-12);
}

#[test]
fn bad_evidence_is_an_error_and_leaves_the_belief_alone() {
    let f = fixture();
    let mut belief = Belief::from_particles(cloud([0.4, 0.0, 0.1], 0.01, 10, 5)).unwrap();
    let before = belief.clone();
    let params = BeliefParams::default();
    let mut rng = seeded_rng(1);
    let empty = Evidence::default();
    assert!(
        update(
            &mut belief,
            &empty,
            &f.robot,
            &f.contact_model,
            &params,
            &mut rng
        )
        .is_err()
    );
    let unknown = Evidence {
        traversed: vec![vec![0.0; 3]],
        contacts: vec![palpate_kinematics::ChainId(7)],
    };
    let err = update(
        &mut belief,
        &unknown,
        &f.robot,
        &f.contact_model,
        &params,
        &mut rng,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            palpate_belief::BeliefError::UnknownChain { chain: 7, .. }
        ),
        "{err}"
    );
    let short = Evidence {
        traversed: vec![vec![0.0; 3], vec![0.0; 2]],
        contacts: vec![],
    };
    let err = update(
        &mut belief,
        &short,
        &f.robot,
        &f.contact_model,
        &params,
        &mut rng,
    )
    .unwrap_err();
    assert!(err.to_string().contains("configuration 1"), "{err}");
    assert_eq!(belief, before);
}
