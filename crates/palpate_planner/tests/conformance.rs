//! Conformance suite run against every planner of the crate on small 2-D
//! maps (OMPL's planner-conformance idea): it finds a path through a maze and
//! never through a wall (the returned path is checked densely), reports no
//! path when there is none, rejects invalid starts and goals, stops at its
//! deterministic budgets (the same way every run) and reports a passed
//! deadline as such, and gives the same path for the same seed whatever the
//! number of threads.

use palpate_geometry::rng::{SeededRng, seeded_rng};
use palpate_planner::{
    Budget, DiscreteMotionValidator, Limit, PathLength, PlanOutcome, Planner, Prm, PrmParams,
    Problem, RealVectorSpace, StateSpace, Termination, ValidityChecker,
};
use std::time::Duration;

/// Axis-aligned rectangular obstacles `[x0, x1] x [y0, y1]` in the unit
/// square.
#[derive(Debug, Clone)]
struct Map {
    walls: Vec<[f64; 4]>,
}

impl Map {
    fn free(&self, p: &[f64]) -> bool {
        self.walls
            .iter()
            .all(|w| !(w[0] <= p[0] && p[0] <= w[1] && w[2] <= p[1] && p[1] <= w[3]))
    }

    /// Three horizontal walls 3 cm thick with gaps alternating right, left,
    /// right: the only way up zig-zags.
    fn maze() -> Self {
        Self {
            walls: vec![
                [0.0, 0.8, 0.24, 0.27],
                [0.2, 1.0, 0.49, 0.52],
                [0.0, 0.8, 0.74, 0.77],
            ],
        }
    }

    /// A wall from side to side: the bottom and the top are disconnected.
    fn blocked() -> Self {
        Self {
            walls: vec![[0.0, 1.0, 0.48, 0.52]],
        }
    }
}

impl ValidityChecker for Map {
    type Scratch = ();
    fn new_scratch(&self) {}
    fn is_valid(&self, state: &[f64], (): &mut ()) -> bool {
        self.free(state)
    }
}

/// Motion resolution of the planners under test: a third of the walls'
/// thickness, so a checked motion cannot jump a wall.
const RESOLUTION: f64 = 0.01;

type Factory = fn(Map) -> Box<dyn Planner>;

fn unit_square() -> RealVectorSpace {
    RealVectorSpace::new(vec![0.0; 2], vec![1.0; 2]).unwrap()
}

fn prm(map: Map, params: PrmParams) -> Box<dyn Planner> {
    let motion = DiscreteMotionValidator::new(unit_square(), RESOLUTION);
    Box::new(Prm::new(unit_square(), map, motion, PathLength, params))
}

const K10: PrmParams = PrmParams {
    batch_nodes: 300,
    max_nodes: 1500,
    neighbours: 10,
    max_edge_distance: f64::INFINITY,
    validate_paths_only: false,
};

fn prm_k10(map: Map) -> Box<dyn Planner> {
    prm(map, K10)
}

fn prm_k10_paths_only(map: Map) -> Box<dyn Planner> {
    prm(
        map,
        PrmParams {
            validate_paths_only: true,
            ..K10
        },
    )
}

fn prm_short_edges(map: Map) -> Box<dyn Planner> {
    prm(
        map,
        PrmParams {
            batch_nodes: 200,
            max_nodes: 2000,
            neighbours: 15,
            max_edge_distance: 0.2,
            validate_paths_only: false,
        },
    )
}

const PLANNERS: [(&str, Factory); 3] = [
    ("prm_k10", prm_k10),
    ("prm_k10_paths_only", prm_k10_paths_only),
    ("prm_short_edges", prm_short_edges),
];

fn problem(start: [f64; 2], goal: [f64; 2]) -> Problem {
    Problem {
        start: start.to_vec(),
        goal: goal.to_vec(),
    }
}

/// Every state on every segment, 1 mm apart, is free.
fn assert_densely_free(map: &Map, path: &[Vec<f64>]) {
    let space = unit_square();
    let mut p = [0.0; 2];
    for pair in path.windows(2) {
        let n = (space.distance(&pair[0], &pair[1]) / 1e-3).ceil().max(1.0) as usize;
        for i in 0..=n {
            space.interpolate(&pair[0], &pair[1], i as f64 / n as f64, &mut p);
            assert!(map.free(&p), "path enters a wall at {p:?}");
        }
    }
}

fn solve(planner: &mut dyn Planner, problem: &Problem, rng: &mut SeededRng) -> PlanOutcome {
    planner.solve(problem, &Termination::none(), rng)
}

#[test]
fn finds_a_path_through_the_maze_never_through_a_wall() {
    for (name, make) in PLANNERS {
        let map = Map::maze();
        let mut planner = make(map.clone());
        let query = problem([0.1, 0.05], [0.1, 0.95]);
        let outcome = solve(planner.as_mut(), &query, &mut seeded_rng(1));
        let PlanOutcome::Found { path, cost } = outcome else {
            panic!("{name}: {outcome:?}");
        };
        assert_eq!(path.first(), Some(&query.start), "{name}");
        assert_eq!(path.last(), Some(&query.goal), "{name}");
        assert_densely_free(&map, &path);
        // The zig-zag is at least three crossings of ~0.7 m.
        assert!(
            cost > 2.0,
            "{name}: cost {cost} is shorter than any way through"
        );
    }
}

#[test]
fn empty_map_gives_a_near_straight_path() {
    for (name, make) in PLANNERS {
        let mut planner = make(Map { walls: vec![] });
        let outcome = solve(
            planner.as_mut(),
            &problem([0.1, 0.1], [0.9, 0.9]),
            &mut seeded_rng(2),
        );
        let PlanOutcome::Found { cost, .. } = outcome else {
            panic!("{name}: {outcome:?}");
        };
        assert!(cost < 1.2 * 0.8 * 2f64.sqrt(), "{name}: cost {cost}");
    }
}

#[test]
fn reports_no_path_when_there_is_none() {
    for (name, make) in PLANNERS {
        let map = Map::blocked();
        let mut planner = make(map);
        let outcome = solve(
            planner.as_mut(),
            &problem([0.5, 0.1], [0.5, 0.9]),
            &mut seeded_rng(3),
        );
        assert_eq!(outcome, PlanOutcome::NoPath, "{name}");
    }
}

#[test]
fn invalid_start_and_goal_are_outcomes() {
    for (name, make) in PLANNERS {
        let mut planner = make(Map::maze());
        let mut rng = seeded_rng(4);
        let in_wall = [0.5, 0.25];
        let free = [0.1, 0.05];
        let cases = [
            (problem(in_wall, free), PlanOutcome::InvalidStart),
            (problem(free, in_wall), PlanOutcome::InvalidGoal),
            (problem([1.5, 0.1], free), PlanOutcome::InvalidStart),
            (problem(free, [f64::NAN, 0.1]), PlanOutcome::InvalidGoal),
        ];
        for (query, expected) in cases {
            assert_eq!(
                solve(planner.as_mut(), &query, &mut rng),
                expected,
                "{name}: {query:?}"
            );
        }
        let short = Problem {
            start: vec![0.1],
            goal: free.to_vec(),
        };
        assert_eq!(
            solve(planner.as_mut(), &short, &mut rng),
            PlanOutcome::InvalidStart
        );
    }
}

#[test]
fn a_tight_iteration_cap_stops_without_a_path() {
    for (name, make) in PLANNERS {
        let mut planner = make(Map::maze());
        let termination = Termination::none().with_max_iterations(3);
        let query = problem([0.1, 0.05], [0.1, 0.95]);
        match planner.solve(&query, &termination, &mut seeded_rng(5)) {
            PlanOutcome::Approximate {
                path,
                distance_to_goal,
                limit,
            } => {
                assert_eq!(limit, ITERATIONS, "{name}");
                assert_eq!(path.first(), Some(&query.start), "{name}");
                assert!(distance_to_goal > 0.0, "{name}");
                assert_densely_free(&Map::maze(), &path);
            }
            PlanOutcome::Stopped { limit } => assert_eq!(limit, ITERATIONS, "{name}"),
            other => panic!("{name}: {other:?}"),
        }
        let zero = Termination::none().with_max_iterations(0);
        assert_eq!(
            planner.solve(&query, &zero, &mut seeded_rng(5)),
            PlanOutcome::Stopped { limit: ITERATIONS },
            "{name}"
        );
    }
}

const ITERATIONS: Limit = Limit::Budget(Budget::Iterations);

#[test]
fn a_motion_check_cap_stops_at_the_same_state_every_run() {
    for (name, make) in PLANNERS {
        let termination = Termination::none().with_max_motion_checks(20);
        let query = problem([0.1, 0.05], [0.1, 0.95]);
        let run = || make(Map::maze()).solve(&query, &termination, &mut seeded_rng(5));
        let first = run();
        match &first {
            PlanOutcome::Approximate { limit, .. } | PlanOutcome::Stopped { limit } => {
                assert_eq!(*limit, Limit::Budget(Budget::MotionChecks), "{name}");
            }
            other => panic!("{name}: {other:?}"),
        }
        assert_eq!(run(), first, "{name}");
    }
}

#[test]
fn a_passed_deadline_is_reported_as_the_deadline() {
    for (name, make) in PLANNERS {
        let mut planner = make(Map::maze());
        // Budgets that cannot be spent: only the deadline can stop it.
        let termination = Termination::after(Duration::ZERO)
            .with_max_iterations(usize::MAX)
            .with_max_motion_checks(usize::MAX);
        let query = problem([0.1, 0.05], [0.1, 0.95]);
        assert_eq!(
            planner.solve(&query, &termination, &mut seeded_rng(5)),
            PlanOutcome::Stopped {
                limit: Limit::Deadline
            },
            "{name}"
        );
    }
}

#[test]
fn same_seed_same_path_whatever_the_thread_count() {
    for (name, make) in PLANNERS {
        let query = problem([0.1, 0.05], [0.1, 0.95]);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| solve(make(Map::maze()).as_mut(), &query, &mut seeded_rng(6)))
        };
        let one = run(1);
        assert!(matches!(one, PlanOutcome::Found { .. }), "{name}: {one:?}");
        assert_eq!(one, run(3), "{name}");
        assert_eq!(one, run(1), "{name}");
    }
}

#[test]
fn roadmap_is_reused_across_queries() {
    let map = Map::maze();
    let params = PrmParams::default();
    let motion = DiscreteMotionValidator::new(unit_square(), RESOLUTION);
    let mut prm = Prm::new(unit_square(), map.clone(), motion, PathLength, params);
    let mut rng = seeded_rng(7);
    let first = solve(&mut prm, &problem([0.1, 0.05], [0.1, 0.95]), &mut rng);
    assert!(matches!(first, PlanOutcome::Found { .. }), "{first:?}");
    let samples = prm.roadmap_len();
    let motions = prm.cached_motions();
    assert!(motions > 0);
    // A second query between different states reuses the samples and the
    // motions validated for the first.
    let second = solve(&mut prm, &problem([0.9, 0.1], [0.5, 0.9]), &mut rng);
    let PlanOutcome::Found { path, .. } = second else {
        panic!("{second:?}");
    };
    assert_densely_free(&map, &path);
    assert_eq!(prm.roadmap_len(), samples);
    assert!(prm.cached_motions() >= motions / 2);
    // A new environment keeps the samples but re-checks them.
    prm.set_validity_checker(Map::blocked());
    assert_eq!(prm.roadmap_len(), samples);
    assert_eq!(prm.cached_motions(), 0);
    assert!(prm.valid_len() < samples);
}

/// After a new checker, a node's neighbours come from the lists of nearby
/// samples it kept (`Prm::set_validity_checker`); the search must be the
/// one a roadmap of the same samples built under that checker makes.
#[test]
fn a_rechecked_roadmap_searches_as_a_fresh_one_with_the_same_samples() {
    // One wall with a gap in the middle.
    let gap = Map {
        walls: vec![[0.0, 0.45, 0.48, 0.52], [0.55, 1.0, 0.48, 0.52]],
    };
    let fresh_prm = |map: Map| {
        let motion = DiscreteMotionValidator::new(unit_square(), RESOLUTION);
        Prm::new(unit_square(), map, motion, PathLength, K10)
    };
    let mut rechecked = fresh_prm(Map::maze());
    let first = solve(
        &mut rechecked,
        &problem([0.1, 0.05], [0.1, 0.95]),
        &mut seeded_rng(7),
    );
    assert!(matches!(first, PlanOutcome::Found { .. }), "{first:?}");
    let expansions_before = rechecked.stats().expansions;
    rechecked.set_validity_checker(gap.clone());
    // The same samples, drawn from the same stream, under the new map only.
    let mut fresh = fresh_prm(gap.clone());
    fresh.grow_roadmap(rechecked.roadmap_len(), &mut seeded_rng(7));
    let query = problem([0.2, 0.1], [0.8, 0.9]);
    let a = solve(&mut rechecked, &query, &mut seeded_rng(9));
    let b = solve(&mut fresh, &query, &mut seeded_rng(9));
    let PlanOutcome::Found { path, .. } = &a else {
        panic!("{a:?}");
    };
    assert_densely_free(&gap, path);
    assert_eq!(a, b);
    assert_eq!(
        rechecked.stats().expansions - expansions_before,
        fresh.stats().expansions
    );
}
