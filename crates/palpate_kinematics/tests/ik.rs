//! Inverse kinematics: converges on targets known to be reachable (FK of a
//! random configuration), respects limits and inactive joints, and reports
//! targets far outside the workspace as unreachable.

mod common;

use palpate_geometry::math::{Pose, Translation3, UnitQuaternion};
use palpate_geometry::rng::seeded_rng;
use palpate_kinematics::{IkOptions, IkOutcome, IkProblem, Model, solve_ik};

fn random_q(model: &Model, seed: u64) -> Vec<f64> {
    let mut q = vec![0.0; model.dof()];
    model.random_configuration(&mut seeded_rng(seed), &mut q);
    q
}

#[test]
fn reaches_random_reachable_poses_of_the_panda_hand() {
    let model = common::load("panda_like.urdf");
    let tcp = model.link_index("panda_hand_tcp").unwrap();
    let arm: Vec<usize> = (0..7).collect();
    let options = IkOptions::default();
    let mut rng = seeded_rng(11);
    for trial in 0..10 {
        let goal_q = random_q(&model, 100 + trial);
        let target = model.world_from_link(&goal_q, tcp).unwrap();
        let mut seed = random_q(&model, 200 + trial);
        seed[7] = 0.02;
        let problem = IkProblem {
            link: tcp,
            link_from_tool: Pose::identity(),
            world_from_target: target,
            active_joints: arm.clone(),
            seed: seed.clone(),
        };
        let outcome = solve_ik(&model, &problem, &options, &mut rng).unwrap();
        let IkOutcome::Converged {
            q,
            position_error_m,
            angle_error_rad,
            ..
        } = outcome
        else {
            panic!("trial {trial}: {outcome:?}");
        };
        assert!(model.within_limits(&q), "trial {trial}: {q:?}");
        assert_eq!(
            q[7], seed[7],
            "the inactive finger joint is held at the seed"
        );
        // The reported errors are the real ones.
        let reached = model.world_from_link(&q, tcp).unwrap();
        let p = (reached.translation.vector - target.translation.vector).norm();
        let a = reached.rotation.angle_to(&target.rotation);
        assert!((p - position_error_m).abs() < 1e-12 && p <= options.position_tolerance_m);
        assert!((a - angle_error_rad).abs() < 1e-9 && a <= options.angle_tolerance_rad);
    }
}

#[test]
fn position_only_ik_moves_a_fingertip_with_a_tool_offset() {
    let model = common::load("tree_hand.urdf");
    let tip = model.link_index("index_tip").unwrap();
    let fingers: Vec<usize> = ["index_joint_0", "index_joint_1", "index_joint_2"]
        .iter()
        .map(|n| model.joint_index(n).unwrap())
        .collect();
    let link_from_tool = Pose::from_parts(
        Translation3::new(0.0, 0.0, 0.005),
        UnitQuaternion::identity(),
    );
    let options = IkOptions {
        orientation_weight: 0.0,
        ..IkOptions::default()
    };
    let mut rng = seeded_rng(12);
    for trial in 0..10 {
        let seed = random_q(&model, 300 + trial);
        let mut goal = seed.clone();
        for &j in &fingers {
            goal[j] = random_q(&model, 400 + trial)[j];
        }
        let target = model.world_from_link(&goal, tip).unwrap() * link_from_tool;
        let problem = IkProblem {
            link: tip,
            link_from_tool,
            world_from_target: target,
            active_joints: fingers.clone(),
            seed: seed.clone(),
        };
        let outcome = solve_ik(&model, &problem, &options, &mut rng).unwrap();
        let q = outcome
            .converged()
            .unwrap_or_else(|| panic!("trial {trial}: {outcome:?}"));
        for j in (0..model.dof()).filter(|j| !fingers.contains(j)) {
            assert_eq!(q[j], seed[j]);
        }
        let reached = model.world_from_link(q, tip).unwrap() * link_from_tool;
        assert!((reached.translation.vector - target.translation.vector).norm() <= 1e-4);
    }
}

#[test]
fn far_targets_are_unreachable_with_the_best_attempt() {
    let model = common::load("ur5_like.urdf");
    let ee = model.link_index("ee_link").unwrap();
    let target = Pose::from_parts(Translation3::new(5.0, 0.0, 0.5), UnitQuaternion::identity());
    let problem = IkProblem {
        link: ee,
        link_from_tool: Pose::identity(),
        world_from_target: target,
        active_joints: (0..6).collect(),
        seed: vec![0.0; 6],
    };
    let options = IkOptions {
        restarts: 3,
        ..IkOptions::default()
    };
    let outcome = solve_ik(&model, &problem, &options, &mut seeded_rng(13)).unwrap();
    let IkOutcome::Unreachable {
        best_q,
        position_error_m,
        ..
    } = outcome
    else {
        panic!("{outcome:?}");
    };
    // The UR5 reaches about 0.95 m: the best attempt stretches towards the
    // target and stays about 4 m short.
    assert!(
        position_error_m > 3.9 && position_error_m < 4.2,
        "{position_error_m}"
    );
    assert!(model.within_limits(&best_q));
    assert!(best_q.iter().all(|v| v.is_finite()));
}

#[test]
fn same_seed_same_solution() {
    let model = common::load("panda_like.urdf");
    let tcp = model.link_index("panda_hand_tcp").unwrap();
    let target = model.world_from_link(&random_q(&model, 1), tcp).unwrap();
    let problem = IkProblem {
        link: tcp,
        link_from_tool: Pose::identity(),
        world_from_target: target,
        active_joints: (0..7).collect(),
        seed: random_q(&model, 2),
    };
    let a = solve_ik(&model, &problem, &IkOptions::default(), &mut seeded_rng(5)).unwrap();
    let b = solve_ik(&model, &problem, &IkOptions::default(), &mut seeded_rng(5)).unwrap();
    assert_eq!(a, b);
}

#[test]
fn malformed_problems_are_errors() {
    let model = common::load("ur5_like.urdf");
    let ee = model.link_index("ee_link").unwrap();
    let good = IkProblem {
        link: ee,
        link_from_tool: Pose::identity(),
        world_from_target: Pose::identity(),
        active_joints: vec![0, 1],
        seed: vec![0.0; 6],
    };
    let solve = |p: &IkProblem, o: &IkOptions| solve_ik(&model, p, o, &mut seeded_rng(0));
    let o = IkOptions::default();
    assert!(
        solve(
            &IkProblem {
                seed: vec![0.0; 5],
                ..good.clone()
            },
            &o
        )
        .is_err()
    );
    assert!(
        solve(
            &IkProblem {
                seed: vec![f64::NAN; 6],
                ..good.clone()
            },
            &o
        )
        .is_err()
    );
    assert!(
        solve(
            &IkProblem {
                active_joints: vec![],
                ..good.clone()
            },
            &o
        )
        .is_err()
    );
    assert!(
        solve(
            &IkProblem {
                active_joints: vec![1, 1],
                ..good.clone()
            },
            &o
        )
        .is_err()
    );
    assert!(
        solve(
            &IkProblem {
                active_joints: vec![6],
                ..good.clone()
            },
            &o
        )
        .is_err()
    );
    let mut nan_target = Pose::identity();
    nan_target.translation.x = f64::NAN;
    let nan_problem = IkProblem {
        world_from_target: nan_target,
        ..good.clone()
    };
    assert!(solve(&nan_problem, &o).is_err());
    let bad_options = IkOptions {
        position_tolerance_m: 0.0,
        ..IkOptions::default()
    };
    assert!(solve(&good, &bad_options).is_err());
    assert!(solve(&good, &o).is_ok());
}

#[test]
fn justin_arm_reaches_random_palm_poses() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/robots/justin.urdf");
    let model = Model::from_urdf_path(&path).unwrap();
    let palm = model.link_index("palm").unwrap();
    let arm = model.chain_by_prefix("arm").unwrap().joints;
    let mut rng = seeded_rng(14);
    for trial in 0..10 {
        let seed = random_q(&model, 500 + trial);
        let mut goal = seed.clone();
        let other = random_q(&model, 600 + trial);
        for &j in &arm {
            goal[j] = other[j];
        }
        let problem = IkProblem {
            link: palm,
            link_from_tool: Pose::identity(),
            world_from_target: model.world_from_link(&goal, palm).unwrap(),
            active_joints: arm.clone(),
            seed,
        };
        let outcome = solve_ik(&model, &problem, &IkOptions::default(), &mut rng).unwrap();
        assert!(outcome.converged().is_some(), "trial {trial}: {outcome:?}");
    }
}
