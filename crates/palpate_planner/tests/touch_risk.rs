//! The touch-risk term on the Justin scenario: the touched fraction agrees
//! with the exact collision check where the answer is clear, a plan that
//! prices the risk rises less into the hypotheses than the plain plan on
//! the same roadmaps, and a malformed risk is a query error.

mod common;

use common::Justin;
use palpate_geometry::math::{Pose, Translation3};
use palpate_geometry::rng::seeded_rng;
use palpate_planner::ValidityChecker;
use palpate_planner::reach::{
    Collision, PlannerParams, ReachError, ReachPlan, ReachPlanner, ReachQuery, RobotGeometry,
    TOUCH_RISE_SAMPLES, TouchRisk, TouchRiskTerm, TouchScratch,
};
use std::sync::OnceLock;

fn scenario() -> &'static Justin {
    static JUSTIN: OnceLock<Justin> = OnceLock::new();
    JUSTIN.get_or_init(|| common::justin(0.004))
}

fn planner() -> ReachPlanner {
    let j = scenario();
    ReachPlanner::new(j.model.clone(), &j.parts, PlannerParams::default()).unwrap()
}

fn plan(planner: &mut ReachPlanner, query: &ReachQuery, seed: u64) -> ReachPlan {
    common::planned(planner, query, &scenario().environment, seed)
}

fn risk(hypotheses: Vec<Pose>, metres_per_touch: f64) -> TouchRisk {
    TouchRisk {
        object: scenario().environment.object.clone(),
        world_from_objects: hypotheses,
        metres_per_touch,
    }
}

#[test]
fn the_touched_fraction_agrees_with_the_exact_check_at_the_pregrasp() {
    let j = scenario();
    let p1 = j.environment.world_from_object;
    let goal = plan(&mut planner(), &common::query(j, vec![p1], false), 1).goal_configuration;
    let geometry = RobotGeometry::new(j.model.clone(), &j.parts, 3).unwrap();
    let mut fk = j.model.new_scratch();
    j.model.forward_kinematics(&goal, &mut fk).unwrap();
    let palm = fk.world_from_link(j.parts.palm()).translation.vector;
    let centroid = p1 * j.environment.object.centroid();
    let towards_palm = (palm - centroid.coords).normalize();
    let exact = |world_from_object: Pose| {
        let mut environment = j.environment.clone();
        environment.world_from_object = world_from_object;
        let checker = planner().checker(&environment);
        let mut scratch = checker.new_scratch();
        checker.first_collision(&goal, &mut scratch)
    };
    let fraction = |hypotheses: Vec<Pose>| {
        TouchRiskTerm::new(&geometry, risk(hypotheses, 1.0))
            .touched_fraction(&fk, &mut TouchScratch::default())
    };
    assert_eq!(exact(p1), None);
    assert_eq!(fraction(vec![p1]), 0.0);
    // The object moved towards the palm in 5 mm steps: the cover (inside
    // the primitives, short of their corners by up to 7 mm) first touches
    // within 1 cm after the exact shapes do, and never before.
    let moved = |step: usize| Translation3::from(towards_palm * 0.005 * step as f64) * p1;
    let first = |touches: &dyn Fn(Pose) -> bool| (0..40).find(|&k| touches(moved(k)));
    let exact_first = first(&|pose| matches!(exact(pose), Some(Collision::Object { .. })))
        .expect("the hand enters the moved mug");
    let cover_first = first(&|pose| fraction(vec![pose]) == 1.0).expect("the cover touches");
    assert!(
        (exact_first..=exact_first + 2).contains(&cover_first),
        "exact shapes first touch at step {exact_first}, the cover at {cover_first}"
    );
    let inside = moved(cover_first);
    assert_eq!(fraction(vec![p1, inside, p1, inside]), 0.5);
    assert_eq!(fraction(Vec::new()), 0.0);
}

#[test]
fn pricing_the_touch_risk_rises_less_into_the_hypotheses() {
    let j = scenario();
    let hypotheses = common::spread_hypotheses(&j.environment.world_from_object);
    let against = risk(hypotheses.clone(), 2.0);
    let (mut plain_rise, mut priced_rise) = (0.0, 0.0);
    for seed in 1..=4 {
        // A fresh planner per query: both search the same roadmaps.
        let plain = plan(
            &mut planner(),
            &common::query(j, hypotheses.clone(), false),
            seed,
        );
        let query = ReachQuery {
            touch_risk: Some(against.clone()),
            ..common::query(j, hypotheses.clone(), false)
        };
        let mut priced_planner = planner();
        let priced = plan(&mut priced_planner, &query, seed);
        let checker = priced_planner.checker(&j.environment);
        let mut scratch = checker.new_scratch();
        assert!(
            priced
                .path
                .iter()
                .all(|q| checker.is_valid(q, &mut scratch))
        );
        // The plan reports the rise it predicts; a plain plan has none.
        assert_eq!(
            priced.stats.touch_rise,
            Some(priced_planner.touch_rise(&priced.path, &against, TOUCH_RISE_SAMPLES))
        );
        assert_eq!(plain.stats.touch_rise, None);
        plain_rise += priced_planner.touch_rise(&plain.path, &against, 200);
        priced_rise += priced_planner.touch_rise(&priced.path, &against, 200);
    }
    assert!(
        priced_rise < plain_rise,
        "priced plans rise {priced_rise} into the hypotheses, plain ones {plain_rise}"
    );
}

#[test]
fn a_malformed_touch_risk_is_a_query_error() {
    let j = scenario();
    let p1 = j.environment.world_from_object;
    let mut nan = p1;
    nan.translation.vector.x = f64::NAN;
    for (bad, field) in [
        (risk(vec![p1], 0.0), "metres_per_touch"),
        (risk(vec![p1], f64::INFINITY), "metres_per_touch"),
        (risk(vec![p1, nan], 1.0), "world_from_objects[1]"),
    ] {
        let query = ReachQuery {
            touch_risk: Some(bad),
            ..common::query(j, vec![p1], false)
        };
        match planner().plan(&query, &j.environment, &mut seeded_rng(1)) {
            Err(ReachError::Query(message)) => {
                assert!(message.contains(field), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
}
