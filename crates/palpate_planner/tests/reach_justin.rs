//! The reach-to-grasp planner on the Justin scenario
//! (`scenarios/justin_mug.toml`): it reaches the pre-grasp, never touches the
//! table or the mug at `p1` (checked at 1 cm workspace resolution against an
//! independent oracle), respects the velocity limits, prefers informative
//! paths with information gain, is deterministic for a seed (also when a
//! tight budget cuts it short), reports a spent budget and the wall-clock
//! safety net as distinct outcomes, and answers an unreachable goal with an
//! outcome.

mod common;

use common::Justin;
use palpate_geometry::math::{Point3, Pose, pose_from_xyz_rpy};
use palpate_geometry::metrics::{rotation_angle, translation_distance};
use palpate_geometry::rng::seeded_rng;
use palpate_kinematics::{FkScratch, IkOptions, IkProblem, LinkId, LinkSamples, solve_ik};
use palpate_planner::reach::{
    PlannerParams, ReachError, ReachOutcome, ReachPlan, ReachPlanner, ReachQuery,
};
use palpate_planner::{Budget, ValidityChecker};
use std::sync::OnceLock;

fn scenario() -> &'static Justin {
    static JUSTIN: OnceLock<Justin> = OnceLock::new();
    // A 4 mm grid builds faster in the dev profile than the default 2 mm.
    JUSTIN.get_or_init(|| common::justin(0.004))
}

fn planner() -> ReachPlanner {
    ReachPlanner::new(
        scenario().model.clone(),
        &scenario().parts,
        PlannerParams::default(),
    )
    .unwrap()
}

fn plan(planner: &mut ReachPlanner, query: &ReachQuery, seed: u64) -> ReachPlan {
    common::planned(planner, query, &scenario().environment, seed)
}

fn nominal_query(information_gain: bool) -> ReachQuery {
    let j = scenario();
    common::query(
        j,
        common::spread_hypotheses(&j.environment.world_from_object),
        information_gain,
    )
}

/// Points on the surface of every collision primitive, about 5 mm apart,
/// in link frames (the workspace's surface sampler, which the planner does
/// not use: it checks parry shapes): the oracle's model of the robot.
fn surface_points() -> Vec<(LinkId, Point3<f64>)> {
    let model = &scenario().model;
    let mut out = Vec::new();
    for l in 0..model.link_count() {
        let link = LinkId(l);
        let shapes = model.link_collision(link).unwrap();
        if let Some(samples) = LinkSamples::from_shapes(shapes, 0.005) {
            out.extend(samples.points.into_iter().map(|p| (link, p)));
        }
    }
    out
}

/// World positions of the oracle's points at `q`.
fn world_points(
    q: &[f64],
    points: &[(LinkId, Point3<f64>)],
    fk: &mut FkScratch,
) -> Vec<Point3<f64>> {
    scenario().model.forward_kinematics(q, fk).unwrap();
    points
        .iter()
        .map(|(l, p)| fk.world_from_link(*l) * p)
        .collect()
}

/// The oracle: no surface point inside the table box or inside the mug at
/// p1 (exact mesh distance, not the planner's grid).
fn touches_environment(world: &[Point3<f64>]) -> Option<String> {
    let env = &scenario().environment;
    let object = &env.object;
    for p in world {
        let in_table = env.world_from_table.inverse_transform_point(p);
        if (0..3).all(|k| in_table[k].abs() < env.table_half_extents[k]) {
            return Some(format!("{p} is inside the table"));
        }
        let in_object = env.world_from_object.inverse_transform_point(p);
        if (in_object - object.centroid()).norm() <= object.bounding_radius()
            && object.exact_signed_distance(&in_object) < 0.0
        {
            return Some(format!("{p} is inside the mug"));
        }
    }
    None
}

/// Walks every segment of `path` in steps that move no oracle point more
/// than 1 cm (halving the step until that holds) and checks every state.
fn assert_collision_free_at_1cm(path: &[Vec<f64>]) {
    let points = surface_points();
    let checker = planner().checker(&scenario().environment);
    let mut scratch = checker.new_scratch();
    let mut fk = scenario().model.new_scratch();
    let lerp = |a: &[f64], b: &[f64], t: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
    };
    for pair in path.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let mut t = 0.0;
        let mut here = world_points(a, &points, &mut fk);
        let mut dt: f64 = 0.05;
        while t < 1.0 {
            let next_t = (t + dt).min(1.0);
            let q = lerp(a, b, next_t);
            let there = world_points(&q, &points, &mut fk);
            let moved = here
                .iter()
                .zip(&there)
                .map(|(p, r)| (p - r).norm())
                .fold(0.0, f64::max);
            if moved > 0.01 {
                dt /= 2.0;
                continue;
            }
            if let Some(why) = touches_environment(&there) {
                panic!("collision at t = {next_t} of a segment: {why}");
            }
            // Self-collision has no independent oracle here: the planner's
            // own (exact, parry) test is re-run at the dense states.
            assert!(
                checker.is_valid(&q, &mut scratch),
                "{:?}",
                checker.first_collision(&q, &mut scratch)
            );
            t = next_t;
            here = there;
            dt *= 1.5;
        }
    }
}

fn palm(q: &[f64]) -> Pose {
    let model = &scenario().model;
    model
        .world_from_link(q, model.link_index("palm").unwrap())
        .unwrap()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 24,
        rng_seed: proptest::test_runner::RngSeed::Fixed(12),
        ..proptest::prelude::ProptestConfig::default()
    })]
    /// The workspace bound behind the 1 cm motion resolution: no surface
    /// point of any collision primitive moves farther than `sum_i R_i |dq_i|`.
    #[test]
    fn displacement_radii_bound_every_point(seed in 0u64..1000, scale in 0.01..0.4f64) {
        use rand::RngExt;
        let model = &scenario().model;
        let mut rng = seeded_rng(seed);
        let mut a = vec![0.0; model.dof()];
        model.random_configuration(&mut rng, &mut a);
        let b: Vec<f64> = a.iter().map(|v| v + scale * rng.random_range(-1.0..1.0)).collect();
        let points = surface_points();
        let mut fk = model.new_scratch();
        let (pa, pb) = (world_points(&a, &points, &mut fk), world_points(&b, &points, &mut fk));
        let moved = pa.iter().zip(&pb).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
        let radii = planner().geometry().displacement_radii().to_vec();
        let bound: f64 = radii.iter().zip(a.iter().zip(&b)).map(|(r, (x, y))| r * (y - x).abs()).sum();
        proptest::prop_assert!(moved <= bound + 1e-12, "moved {} > bound {}", moved, bound);
    }
}

#[test]
fn plan_reaches_the_pregrasp_collision_free_within_limits() {
    let query = nominal_query(false);
    let mut planner = planner();
    let plan = plan(&mut planner, &query, 1);
    // The default budgets and deadline do not bind on the nominal query.
    assert_eq!(plan.stats.local_budget_exhausted, 0);
    assert!(!plan.stats.deadline_fired);
    let trajectory = &plan.trajectory;
    let model = &scenario().model;
    trajectory.validate(model.dof()).unwrap();
    assert_eq!(trajectory.configurations[0], query.start);
    let end = trajectory.configurations.last().unwrap();
    assert_eq!(end, &plan.goal_configuration);
    let reached = palm(end);
    assert!(translation_distance(&reached, &query.world_from_palm_goal) < 1e-3);
    assert!(rotation_angle(&reached.rotation, &query.world_from_palm_goal.rotation) < 1e-2);
    for &(i, v) in &scenario().pregrasp {
        assert!((end[i] - v).abs() < 1e-12, "hand joint {i}");
    }
    assert_collision_free_at_1cm(&plan.path);
    // The trajectory's samples lie on the path's straight segments, so the
    // path check covers the trajectory; its speeds respect the limits.
    let scale = PlannerParams::default().velocity_scale;
    for (t, q) in trajectory
        .times_secs
        .windows(2)
        .zip(trajectory.configurations.windows(2))
    {
        for (i, limit) in model.velocity_limits().iter().enumerate() {
            let speed = (q[1][i] - q[0][i]).abs() / (t[1] - t[0]);
            assert!(speed <= scale * limit * (1.0 + 1e-9), "joint {i}: {speed}");
        }
    }
}

#[test]
fn information_gain_plan_is_more_informative() {
    let j = scenario();
    let hypotheses = common::spread_hypotheses(&j.environment.world_from_object);
    let mut planner = planner();
    let plain = plan(
        &mut planner,
        &common::query(j, hypotheses.clone(), false),
        2,
    );
    let informed = plan(&mut planner, &common::query(j, hypotheses.clone(), true), 2);
    let sum = |path: &[Vec<f64>]| planner.information_sum(path, &j.information, &hypotheses, 50);
    let (plain_j, informed_j) = (sum(&plain.path), sum(&informed.path));
    assert!(
        informed_j < plain_j,
        "sum of J along the IG path {informed_j} is not below the plain path's {plain_j}"
    );
    assert_collision_free_at_1cm(&informed.path);
}

#[test]
fn planning_is_deterministic_for_a_seed() {
    let query = nominal_query(true);
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let a = one_thread.install(|| plan(&mut planner(), &query, 7));
    // From the test's own thread, outside any pool: `plan` enters the
    // global pool once for the whole plan. The same plan either way.
    let b = plan(&mut planner(), &query, 7);
    assert_eq!(a.path, b.path);
    assert_eq!(a.trajectory, b.trajectory);
}

#[test]
fn replanning_reuses_the_roadmap() {
    let j = scenario();
    let mut planner = planner();
    let first = plan(&mut planner, &nominal_query(false), 3);
    assert!(!first.stats.reused_roadmap);
    // After a touch: the object's most likely pose moved 2 cm.
    let moved = pose_from_xyz_rpy([0.0, 0.02, 0.0], [0.0; 3]) * j.environment.world_from_object;
    let mut environment = j.environment.clone();
    environment.world_from_object = moved;
    let query = common::query(j, common::spread_hypotheses(&moved), false);
    match planner
        .plan(&query, &environment, &mut seeded_rng(4))
        .unwrap()
    {
        ReachOutcome::Planned(second) => {
            assert!(second.stats.reused_roadmap);
            assert_eq!(second.stats.global_samples.0, first.stats.global_samples.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unreachable_goal_is_an_outcome() {
    let mut query = nominal_query(false);
    query.world_from_palm_goal = pose_from_xyz_rpy([3.0, 0.0, 1.0], [0.0; 3]);
    let mut params = PlannerParams::default();
    params.ik.restarts = 3;
    let mut planner =
        ReachPlanner::new(scenario().model.clone(), &scenario().parts, params).unwrap();
    match planner
        .plan(&query, &scenario().environment, &mut seeded_rng(5))
        .unwrap()
    {
        ReachOutcome::GoalUnreachable {
            position_error_m, ..
        } => assert!(position_error_m > 1.0),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_queries_are_errors_and_a_colliding_start_an_outcome() {
    let mut planner = planner();
    let env = &scenario().environment;
    let mut query = nominal_query(false);
    query.start[3] = f64::NAN;
    assert!(matches!(
        planner.plan(&query, env, &mut seeded_rng(6)),
        Err(ReachError::Query(m)) if m.contains("start[3]")
    ));
    let mut query = nominal_query(false);
    query.hypotheses.clear();
    assert!(matches!(
        planner.plan(&query, env, &mut seeded_rng(6)),
        Err(ReachError::Query(_))
    ));
    // A start with the palm inside the mug at p1 (by IK).
    let model = &scenario().model;
    let inside =
        scenario().environment.world_from_object * pose_from_xyz_rpy([0.0, 0.0, 0.05], [0.0; 3]);
    let problem = IkProblem {
        link: model.link_index("palm").unwrap(),
        link_from_tool: Pose::identity(),
        world_from_target: Pose::from_parts(
            inside.translation,
            nominal_query(false).world_from_palm_goal.rotation,
        ),
        active_joints: planner.geometry().global_joints().to_vec(),
        seed: nominal_query(false).start,
    };
    let outcome = solve_ik(model, &problem, &IkOptions::default(), &mut seeded_rng(6)).unwrap();
    let mut query = nominal_query(false);
    query.start = outcome
        .converged()
        .expect("the mug is within reach")
        .to_vec();
    let outcome = planner.plan(&query, env, &mut seeded_rng(6)).unwrap();
    assert!(
        matches!(outcome, ReachOutcome::InvalidStart { .. }),
        "{outcome:?}"
    );
}

#[test]
fn a_start_at_the_pregrasp_gives_a_trivial_plan() {
    let mut planner = planner();
    let first = plan(&mut planner, &nominal_query(false), 8);
    let mut query = nominal_query(false);
    query.start = first.goal_configuration.clone();
    let again = plan(&mut planner, &query, 9);
    let end = again.trajectory.configurations.last().unwrap();
    let reached = palm(end);
    assert!(translation_distance(&reached, &query.world_from_palm_goal) < 1e-3);
    again.trajectory.validate(scenario().model.dof()).unwrap();
    assert!(
        again.trajectory.duration_secs() < 1.0,
        "{}",
        again.trajectory.duration_secs()
    );
}

fn planner_with(params: PlannerParams) -> ReachPlanner {
    ReachPlanner::new(scenario().model.clone(), &scenario().parts, params).unwrap()
}

#[test]
fn a_tight_budget_gives_the_same_path_every_run() {
    // 40 expansions per search: enough for the global search of this query,
    // not for every local pass (measured), so the budget decides the path.
    let params = PlannerParams {
        max_expansions: 40,
        ..PlannerParams::default()
    };
    let query = nominal_query(true);
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let a = one_thread.install(|| plan(&mut planner_with(params.clone()), &query, 7));
    let b = plan(&mut planner_with(params), &query, 7);
    assert!(a.stats.local_budget_exhausted > 0, "{:?}", a.stats);
    assert!(!a.stats.deadline_fired);
    assert_eq!(
        a.stats.local_budget_exhausted,
        b.stats.local_budget_exhausted
    );
    assert_eq!(a.path, b.path);
    assert_eq!(a.trajectory, b.trajectory);
    assert_collision_free_at_1cm(&a.path);
}

#[test]
fn a_tiny_budget_is_exhausted_the_same_way_every_run() {
    let query = nominal_query(false);
    let cases = [
        (
            PlannerParams {
                max_expansions: 5,
                ..PlannerParams::default()
            },
            Budget::Iterations,
        ),
        (
            // Path validation checks only the found path's motions: 3 for
            // this query's global path, so 2 cannot be enough.
            PlannerParams {
                max_motion_checks: 2,
                ..PlannerParams::default()
            },
            Budget::MotionChecks,
        ),
        (
            PlannerParams {
                max_motion_checks: 5,
                validate_paths_only: false,
                ..PlannerParams::default()
            },
            Budget::MotionChecks,
        ),
    ];
    for (params, which) in cases {
        for _ in 0..2 {
            let outcome = planner_with(params.clone())
                .plan(&query, &scenario().environment, &mut seeded_rng(8))
                .unwrap();
            assert_eq!(outcome, ReachOutcome::BudgetExhausted { which });
        }
    }
}

#[test]
fn a_short_deadline_with_huge_budgets_fires_the_safety_net() {
    // IK alone takes longer than a nanosecond, so the global search starts
    // after the deadline, and no budget can be spent first.
    let params = PlannerParams {
        max_expansions: usize::MAX,
        max_motion_checks: usize::MAX,
        deadline_secs: 1e-9,
        ..PlannerParams::default()
    };
    let outcome = planner_with(params)
        .plan(
            &nominal_query(false),
            &scenario().environment,
            &mut seeded_rng(9),
        )
        .unwrap();
    assert_eq!(outcome, ReachOutcome::DeadlineExceeded);
}
