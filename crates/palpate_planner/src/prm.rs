//! A multi-query probabilistic roadmap with lazy, parallel edge validation.
//!
//! - **Learning** ([`Prm::grow_roadmap`]) only samples states and checks
//!   their validity, in parallel. No edge is built.
//! - **Query** ([`Prm::solve`]) adds the start and goal, then runs lazy
//!   [`astar`] over the roadmap's k-nearest-neighbour graph. A node's
//!   neighbours are found and their motion costs computed (in parallel) only
//!   when A* expands the node, and a motion is validated only when A* selects
//!   the node it leads to (with a few speculative ones, in parallel);
//!   validated motions are cached. This is the incremental connection of
//!   Section IV-B.
//! - **Path validation** ([`PrmParams::validate_paths_only`], Lazy PRM after
//!   Bohlin and Kavraki, 2000): instead, A* assumes every unchecked motion
//!   valid, only the found path's motions are checked, and the search runs
//!   again without those found invalid until a path holds. The successors'
//!   costs are kept between these searches, and the expansion budget counts
//!   each node's first expansion in the query only (a search again re-reads
//!   kept costs). A dense roadmap (the authors' 10,000 samples) then checks
//!   tens of motions per search rather than one per expanded node.
//! - **Reuse**: [`Prm::clear_query`] drops the start and goal but keeps the
//!   samples and the validated motions, so the next query (re-planning after a
//!   touch) starts from the same roadmap. [`Prm::set_validity_checker`]
//!   swaps the environment (e.g. the object moved to a new most-likely pose):
//!   the samples stay, their validity is re-checked, the motion cache is
//!   dropped. Each node expanded since keeps the list of its nearest
//!   samples, valid or not, so that later searches under other checkers
//!   read its neighbours from the list instead of the kd-tree.
//!
//! Determinism: samples are drawn from the caller's generator in sequence,
//! and every parallel task is a pure function of its inputs whose results are
//! gathered in order, so the same seed gives the same path whatever the
//! number of threads.

use crate::astar::{Graph, SearchStatus, astar};
use crate::nearest::KdTree;
use crate::objective::Objective;
use crate::problem::{PlanOutcome, Planner, Problem, Termination};
use crate::space::StateSpace;
use crate::validity::{MotionValidator, ValidityChecker};
use palpate_geometry::rng::SeededRng;
use rayon::prelude::*;
use std::collections::HashMap;

/// Parameters of a [`Prm`].
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PrmParams {
    /// Samples drawn per roadmap growth (default 500).
    pub batch_nodes: usize,
    /// Roadmap capacity: when the search exhausts a roadmap of this many
    /// samples the query ends with [`PlanOutcome::NoPath`] (default 5000).
    pub max_nodes: usize,
    /// Neighbours tried from each expanded node: its `neighbours` nearest
    /// valid states in the space's distance (default 10).
    pub neighbours: usize,
    /// Neighbours farther than this are not tried (default infinite).
    pub max_edge_distance: f64,
    /// Check only the motions of found paths, searching again without the
    /// invalid ones (see the module documentation), rather than each motion
    /// when A* selects the node it leads to. Default false.
    pub validate_paths_only: bool,
}

impl Default for PrmParams {
    fn default() -> Self {
        Self {
            batch_nodes: 500,
            max_nodes: 5000,
            neighbours: 10,
            max_edge_distance: f64::INFINITY,
            validate_paths_only: false,
        }
    }
}

/// Counters of the work a [`Prm`] did since it was built.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PrmStats {
    /// States whose validity was checked (samples and query states).
    pub state_checks: usize,
    /// Motions validated with the motion validator.
    pub motion_checks: usize,
    /// A* node expansions.
    pub expansions: usize,
}

/// Node id of the query's start; the goal is [`GOAL`], roadmap sample `i` is
/// `FIRST_SAMPLE + i`. Fixed ids keep cached motions valid while the roadmap
/// grows.
const START: usize = 0;
const GOAL: usize = 1;
const FIRST_SAMPLE: usize = 2;

/// A multi-query PRM over the space `S`, with validity checker `V`, motion
/// validator `M` and objective `O` (see the module documentation).
#[derive(Debug)]
pub struct Prm<S, V, M, O> {
    space: S,
    checker: V,
    motion: M,
    objective: O,
    params: PrmParams,
    samples: Vec<Vec<f64>>,
    valid: Vec<bool>,
    /// The valid samples in a kd-tree, when the space is Euclidean (rebuilt
    /// whenever the samples or their validity change).
    index: Option<KdTree>,
    /// Every sample in a kd-tree, for the nearby lists: built when the first
    /// list is made (a roadmap never re-checked needs none), dropped when
    /// samples are added, kept when the validity changes.
    all_index: Option<KdTree>,
    /// Per expanded sample node: its [`NEARBY_PER_NEIGHBOUR`] x k nearest
    /// samples, valid or not, as `(distance, id)` in that order, and whether
    /// they are every sample within reach. Its k nearest valid samples under any
    /// checker are the first k valid of them (when there are k), so a
    /// re-plan against a new environment (`set_validity_checker`) reads its
    /// neighbours from here instead of searching the tree. Cleared when
    /// samples are added. Kept only once the checker has been replaced:
    /// a roadmap searched under one checker alone (a local pass) gains
    /// nothing from lists twice as long as it needs.
    nearby: HashMap<usize, (Vec<(f64, usize)>, bool)>,
    /// The checker has been replaced since the samples were drawn.
    rechecked: bool,
    query: Option<[Vec<f64>; 2]>,
    /// k-nearest lists of expanded nodes (cleared when the roadmap grows).
    neighbours: HashMap<usize, Vec<usize>>,
    /// Roadmap nodes that have a query node among their k nearest, so that
    /// the goal is reachable from the nodes it would have chosen itself.
    reverse: HashMap<usize, Vec<usize>>,
    /// Validated motions, keyed by (smaller id, larger id).
    motions: HashMap<(usize, usize), bool>,
    stats: PrmStats,
}

impl<S, V, M, O> Prm<S, V, M, O>
where
    S: StateSpace,
    V: ValidityChecker,
    M: MotionValidator,
    O: Objective,
{
    /// An empty roadmap.
    #[must_use]
    pub fn new(space: S, checker: V, motion: M, objective: O, params: PrmParams) -> Self {
        Self {
            space,
            checker,
            motion,
            objective,
            params,
            samples: Vec::new(),
            valid: Vec::new(),
            index: None,
            all_index: None,
            nearby: HashMap::new(),
            rechecked: false,
            query: None,
            neighbours: HashMap::new(),
            reverse: HashMap::new(),
            motions: HashMap::new(),
            stats: PrmStats::default(),
        }
    }

    /// The state space.
    #[must_use]
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The validity checker.
    #[must_use]
    pub fn checker(&self) -> &V {
        &self.checker
    }

    /// The objective.
    #[must_use]
    pub fn objective(&self) -> &O {
        &self.objective
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &PrmParams {
        &self.params
    }

    /// Work counters.
    #[must_use]
    pub fn stats(&self) -> PrmStats {
        self.stats
    }

    /// Number of roadmap samples (valid or not).
    #[must_use]
    pub fn roadmap_len(&self) -> usize {
        self.samples.len()
    }

    /// Number of valid roadmap samples.
    #[must_use]
    pub fn valid_len(&self) -> usize {
        self.valid.iter().filter(|&&v| v).count()
    }

    /// Number of motions validated and cached.
    #[must_use]
    pub fn cached_motions(&self) -> usize {
        self.motions.len()
    }

    /// Replaces the objective (e.g. new hypotheses for the information-gain
    /// cost). The roadmap and the motion cache stay: costs are never cached
    /// across queries.
    pub fn set_objective(&mut self, objective: O) {
        self.objective = objective;
    }

    /// Replaces the motion validator. The samples stay; the query and the
    /// motion cache are dropped.
    pub fn set_motion_validator(&mut self, motion: M) {
        self.motion = motion;
        self.clear_query();
        self.motions.clear();
    }

    /// Replaces the validity checker (the environment changed). The samples
    /// stay and are re-checked in parallel; the query and the motion cache
    /// are dropped.
    pub fn set_validity_checker(&mut self, checker: V) {
        self.checker = checker;
        self.rechecked = true;
        self.clear_query();
        self.motions.clear();
        self.valid = self.check_states(&self.samples);
        self.stats.state_checks += self.samples.len();
        self.rebuild_index();
    }

    /// Rebuilds the kd-tree of the valid samples (Euclidean spaces only).
    fn rebuild_index(&mut self) {
        self.index = self.space.is_euclidean().then(|| {
            KdTree::new(
                self.space.dimension(),
                self.valid
                    .iter()
                    .zip(&self.samples)
                    .enumerate()
                    .filter(|&(_, (&v, _))| v)
                    .map(|(i, (_, state))| (i + FIRST_SAMPLE, state.as_slice())),
            )
        });
    }

    /// Forgets the nearby lists and the tree they are made from: samples
    /// were added.
    fn forget_nearby(&mut self) {
        self.nearby.clear();
        self.all_index = None;
    }

    /// Draws `count` more samples from the space and checks their validity in
    /// parallel. Invalid samples are kept (they are re-checked when the
    /// environment changes) but never connected.
    pub fn grow_roadmap(&mut self, count: usize, rng: &mut SeededRng) {
        let dimension = self.space.dimension();
        let fresh: Vec<Vec<f64>> = (0..count)
            .map(|_| {
                let mut state = vec![0.0; dimension];
                self.space.sample_uniform(rng, &mut state);
                state
            })
            .collect();
        let valid = self.check_states(&fresh);
        self.stats.state_checks += fresh.len();
        self.samples.extend(fresh);
        self.valid.extend(valid);
        self.rebuild_index();
        self.forget_nearby();
        self.neighbours.clear();
        self.link_query();
    }

    /// Adds given states to the roadmap (e.g. the waypoints of a coarser path
    /// the local planner refines), checking their validity.
    pub fn add_states(&mut self, states: Vec<Vec<f64>>) {
        let valid = self.check_states(&states);
        self.stats.state_checks += states.len();
        self.samples.extend(states);
        self.valid.extend(valid);
        self.rebuild_index();
        self.forget_nearby();
        self.neighbours.clear();
        self.link_query();
    }

    /// Forgets the start and goal of the last query and every motion cached
    /// to or from them; the roadmap stays.
    pub fn clear_query(&mut self) {
        self.query = None;
        self.neighbours.clear();
        self.reverse.clear();
        self.motions.retain(|&(a, _), _| a >= FIRST_SAMPLE);
    }

    fn check_states(&self, states: &[Vec<f64>]) -> Vec<bool> {
        let checker = &self.checker;
        let space = &self.space;
        states
            .par_iter()
            .map_init(
                || checker.new_scratch(),
                |scratch, state| space.contains(state) && checker.is_valid(state, scratch),
            )
            .collect()
    }

    fn state(&self, id: usize) -> &[f64] {
        match (id, &self.query) {
            (START, Some(q)) => &q[0],
            (GOAL, Some(q)) => &q[1],
            _ => &self.samples[id - FIRST_SAMPLE],
        }
    }

    /// The `k` nearest valid nodes to `state` (query nodes included), within
    /// the maximum edge distance, ties broken by id. The kd-tree, when the
    /// space has one, gives the same nodes in the same order as the scan.
    fn nearest(&mut self, state: &[f64], exclude: usize) -> Vec<usize> {
        let query_ids = if self.query.is_some() {
            START..FIRST_SAMPLE
        } else {
            0..0
        };
        let k = self.params.neighbours;
        let max_distance = self.params.max_edge_distance;
        let mut candidates: Vec<(f64, usize)> = query_ids
            .filter(|&id| id != exclude)
            .map(|id| (self.space.distance(state, self.state(id)), id))
            .filter(|&(d, _)| d <= max_distance)
            .collect();
        // A sample node's neighbours come from its nearby list when it has
        // k valid samples (or every sample within reach); the query nodes'
        // states change with each query, so they always search.
        let from_nearby = if self.rechecked && exclude >= FIRST_SAMPLE {
            self.nearby_valid(exclude, state, k)
        } else {
            None
        };
        if let Some(valid) = from_nearby {
            candidates.extend(valid);
        } else if let Some(index) = &self.index {
            let distance = |a: &[f64], b: &[f64]| self.space.distance(a, b);
            index.nearest(state, k, max_distance, exclude, distance, &mut candidates);
        } else {
            candidates.extend(
                self.valid
                    .iter()
                    .enumerate()
                    .filter(|&(i, &v)| v && i + FIRST_SAMPLE != exclude)
                    .map(|(i, _)| {
                        (
                            self.space.distance(state, &self.samples[i]),
                            i + FIRST_SAMPLE,
                        )
                    })
                    .filter(|&(d, _)| d <= max_distance),
            );
        }
        let k = k.min(candidates.len());
        let order = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if k < candidates.len() && k > 0 {
            candidates.select_nth_unstable_by(k - 1, order);
        }
        candidates.truncate(k);
        candidates.sort_unstable_by(order);
        candidates.into_iter().map(|(_, id)| id).collect()
    }

    /// The first `k` valid samples of sample node `node`'s nearby list
    /// (made on first use) with their distances, or `None` when the list
    /// holds fewer and is not every sample within reach (or the space has
    /// no kd-tree).
    fn nearby_valid(&mut self, node: usize, state: &[f64], k: usize) -> Option<Vec<(f64, usize)>> {
        if !self.nearby.contains_key(&node) {
            if self.all_index.is_none() && self.space.is_euclidean() {
                self.all_index = Some(KdTree::new(
                    self.space.dimension(),
                    self.samples
                        .iter()
                        .enumerate()
                        .map(|(i, state)| (i + FIRST_SAMPLE, state.as_slice())),
                ));
            }
            let index = self.all_index.as_ref()?;
            let wanted = k.saturating_mul(NEARBY_PER_NEIGHBOUR);
            let mut found = Vec::with_capacity(wanted);
            let space = &self.space;
            index.nearest(
                state,
                wanted,
                self.params.max_edge_distance,
                node,
                |a, b| space.distance(a, b),
                &mut found,
            );
            let complete = found.len() < wanted;
            self.nearby.insert(node, (found, complete));
        }
        let (found, complete) = &self.nearby[&node];
        let valid: Vec<(f64, usize)> = found
            .iter()
            .copied()
            .filter(|&(_, id)| self.valid[id - FIRST_SAMPLE])
            .take(k)
            .collect();
        (valid.len() == k || *complete).then_some(valid)
    }

    /// Records, for the query nodes, which roadmap nodes they would connect
    /// to, so that those nodes offer the query node as a successor too.
    fn link_query(&mut self) {
        self.reverse.clear();
        if self.query.is_none() {
            return;
        }
        for q in [START, GOAL] {
            let state = self.state(q).to_vec();
            for id in self.nearest(&state, q) {
                self.reverse.entry(id).or_default().push(q);
            }
        }
    }

    /// Successors of `node`: neighbours with a finite motion cost (computed
    /// in parallel), without validating the motions; motions already known
    /// to be invalid are left out. Also records the heuristic of each.
    fn expand(&mut self, node: usize, heuristics: &mut HashMap<usize, f64>) -> Vec<(usize, f64)> {
        if !self.neighbours.contains_key(&node) {
            let state = self.state(node).to_vec();
            let mut list = self.nearest(&state, node);
            if let Some(extra) = self.reverse.get(&node) {
                list.extend(extra.iter().copied().filter(|&q| q != node));
            }
            list.sort_unstable();
            list.dedup();
            self.neighbours.insert(node, list);
        }
        let list = &self.neighbours[&node];
        let objective = &self.objective;
        let motions = &self.motions;
        let from = self.state(node);
        let goal = self.state(GOAL);
        let this = &*self;
        let results: Vec<(usize, f64, Option<f64>)> = list
            .par_iter()
            .map_init(
                || objective.new_scratch(),
                |scratch, &next| {
                    if motions.get(&motion_key(node, next)) == Some(&false) {
                        return (next, f64::INFINITY, None);
                    }
                    let to = this.state(next);
                    let cost = objective.motion_cost(from, to, scratch);
                    if !(cost.is_finite() && cost >= 0.0) {
                        return (next, f64::INFINITY, None);
                    }
                    let h = (!heuristics.contains_key(&next))
                        .then(|| objective.heuristic(to, goal, scratch));
                    (next, cost, h)
                },
            )
            .collect();
        let mut out = Vec::with_capacity(results.len());
        for (next, cost, h) in results {
            if let Some(h) = h {
                heuristics.insert(next, h);
            }
            if cost.is_finite() {
                out.push((next, cost));
            }
        }
        out
    }

    /// Validity of the motions `edges`, from the cache or checked in parallel
    /// (and cached).
    fn validate(&mut self, edges: &[(usize, usize)], valid: &mut Vec<bool>) {
        let (checker, motion, motions) = (&self.checker, &self.motion, &self.motions);
        let this = &*self;
        let results: Vec<(bool, bool)> = edges
            .par_iter()
            .map_init(
                || checker.new_scratch(),
                |scratch, &(a, b)| match motions.get(&motion_key(a, b)) {
                    Some(&known) => (known, false),
                    None => (
                        motion.check_motion(checker, this.state(a), this.state(b), scratch),
                        true,
                    ),
                },
            )
            .collect();
        valid.clear();
        for (&(a, b), (ok, fresh)) in edges.iter().zip(results) {
            if fresh {
                self.stats.motion_checks += 1;
                self.motions.insert(motion_key(a, b), ok);
            }
            valid.push(ok);
        }
    }

    /// True when the motion between nodes `a` and `b` was validated and
    /// found invalid.
    fn known_invalid(&self, a: usize, b: usize) -> bool {
        self.motions.get(&motion_key(a, b)) == Some(&false)
    }

    /// Motions of `path` (node ids) not validated yet.
    fn unchecked_motions(&self, path: &[usize]) -> usize {
        path.windows(2)
            .filter(|w| !self.motions.contains_key(&motion_key(w[0], w[1])))
            .count()
    }

    /// Checks the motions of `path` (node ids) in parallel, caching them;
    /// true when all are valid.
    fn path_is_valid(&mut self, path: &[usize]) -> bool {
        let edges: Vec<(usize, usize)> = path.windows(2).map(|w| (w[0], w[1])).collect();
        let mut valid = Vec::with_capacity(edges.len());
        self.validate(&edges, &mut valid);
        valid.iter().all(|&v| v)
    }

    fn valid_query_state(&self, state: &[f64]) -> bool {
        self.space.contains(state)
            && self
                .checker
                .is_valid(state, &mut self.checker.new_scratch())
    }
}

/// A nearby list holds this many times `k` samples: enough that `k` of
/// them are valid unless most of a node's surroundings collide (then the
/// tree of valid samples is searched).
const NEARBY_PER_NEIGHBOUR: usize = 2;

/// The cache key of the motion between nodes `a` and `b`, either way.
fn motion_key(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// The PRM seen as a graph for one query.
struct QueryGraph<'a, S, V, M, O> {
    prm: &'a mut Prm<S, V, M, O>,
    heuristics: HashMap<usize, f64>,
    /// Successors and their costs by expanded node, kept between the
    /// searches of one query under path validation (cleared when the
    /// roadmap grows).
    successors: HashMap<usize, Vec<(usize, f64)>>,
    /// The PRM's motion-check count when the query started: the budget
    /// counts the query's checks, over every roadmap growth.
    motion_checks_before: usize,
}

impl<S, V, M, O> Graph for QueryGraph<'_, S, V, M, O>
where
    S: StateSpace,
    V: ValidityChecker,
    M: MotionValidator,
    O: Objective,
{
    fn successors(&mut self, node: usize, out: &mut Vec<(usize, f64)>) {
        if !self.prm.params.validate_paths_only {
            out.extend(self.prm.expand(node, &mut self.heuristics));
            return;
        }
        if !self.successors.contains_key(&node) {
            let list = self.prm.expand(node, &mut self.heuristics);
            self.successors.insert(node, list);
        }
        // Motions found invalid since the list was made are left out.
        let prm = &*self.prm;
        out.extend(
            self.successors[&node]
                .iter()
                .filter(|&&(next, _)| !prm.known_invalid(node, next)),
        );
    }

    fn validate_edges(&mut self, edges: &[(usize, usize)], valid: &mut Vec<bool>) {
        if self.prm.params.validate_paths_only {
            // Optimistic: what is not known to be invalid is taken as valid;
            // the found path is checked afterwards (`Prm::solve`).
            valid.clear();
            valid.extend(edges.iter().map(|&(a, b)| !self.prm.known_invalid(a, b)));
            return;
        }
        self.prm.validate(edges, valid);
    }

    fn edges_validated(&self) -> usize {
        self.prm.stats.motion_checks - self.motion_checks_before
    }

    fn heuristic(&mut self, node: usize) -> f64 {
        if let Some(&h) = self.heuristics.get(&node) {
            return h;
        }
        let prm = &*self.prm;
        let mut scratch = prm.objective.new_scratch();
        let h = prm
            .objective
            .heuristic(prm.state(node), prm.state(GOAL), &mut scratch);
        self.heuristics.insert(node, h);
        h
    }
}

impl<S, V, M, O> Planner for Prm<S, V, M, O>
where
    S: StateSpace,
    V: ValidityChecker,
    M: MotionValidator,
    O: Objective,
{
    fn solve(
        &mut self,
        problem: &Problem,
        termination: &Termination,
        rng: &mut SeededRng,
    ) -> PlanOutcome {
        self.clear_query();
        self.stats.state_checks += 2;
        if !self.valid_query_state(&problem.start) {
            return PlanOutcome::InvalidStart;
        }
        if !self.valid_query_state(&problem.goal) {
            return PlanOutcome::InvalidGoal;
        }
        self.query = Some([problem.start.clone(), problem.goal.clone()]);
        if self.samples.is_empty() {
            let count = self.params.batch_nodes.min(self.params.max_nodes);
            self.grow_roadmap(count, rng);
        } else {
            self.link_query();
        }
        let mut iterations = 0;
        let motion_checks_before = self.stats.motion_checks;
        let mut heuristics = HashMap::new();
        let mut successors = HashMap::new();
        let paths_only = self.params.validate_paths_only;
        // Under path validation: nodes expanded before the last growth.
        let mut expanded_before_growth = 0;
        loop {
            let mut graph = QueryGraph {
                prm: self,
                heuristics: std::mem::take(&mut heuristics),
                successors: std::mem::take(&mut successors),
                motion_checks_before,
            };
            let result = astar(&mut graph, START, GOAL, termination, iterations);
            heuristics = std::mem::take(&mut graph.heuristics);
            successors = std::mem::take(&mut graph.successors);
            // Under path validation a search again re-expands kept nodes:
            // the budget counts each node once.
            iterations = if paths_only {
                expanded_before_growth + successors.len()
            } else {
                iterations + result.expansions
            };
            self.stats.expansions += result.expansions;
            let checks = |prm: &Self| prm.stats.motion_checks - motion_checks_before;
            match result.status {
                SearchStatus::Found { path, cost } => {
                    if paths_only {
                        // The budget holds the checks the path needs: a path
                        // that would reach it is not checked.
                        let unchecked = self.unchecked_motions(&path);
                        if let Some(limit) =
                            termination.reached(iterations, checks(self) + unchecked)
                        {
                            return PlanOutcome::Stopped { limit };
                        }
                        if !self.path_is_valid(&path) {
                            // Its invalid motions are cached now: search again.
                            continue;
                        }
                    }
                    let path = path.iter().map(|&id| self.state(id).to_vec()).collect();
                    return PlanOutcome::Found { path, cost };
                }
                // Under path validation the reached tree's motions are
                // unchecked: no approximate path is offered from it.
                SearchStatus::Stopped(limit) if paths_only => {
                    return PlanOutcome::Stopped { limit };
                }
                SearchStatus::Stopped(limit) => {
                    let goal = self.state(GOAL);
                    let best = result
                        .reached()
                        .into_iter()
                        .map(|id| (self.space.distance(self.state(id), goal), id))
                        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                    return match best {
                        Some((distance_to_goal, id)) if id != START => PlanOutcome::Approximate {
                            path: result
                                .path_to(id)
                                .unwrap_or_default()
                                .iter()
                                .map(|&n| self.state(n).to_vec())
                                .collect(),
                            distance_to_goal,
                            limit,
                        },
                        _ => PlanOutcome::Stopped { limit },
                    };
                }
                SearchStatus::Exhausted => {
                    let room = self.params.max_nodes.saturating_sub(self.samples.len());
                    if room == 0 {
                        return PlanOutcome::NoPath;
                    }
                    if let Some(limit) = termination.reached(iterations, checks(self)) {
                        return PlanOutcome::Stopped { limit };
                    }
                    self.grow_roadmap(self.params.batch_nodes.clamp(1, room), rng);
                    // New samples change the neighbour lists.
                    expanded_before_growth += successors.len();
                    successors.clear();
                }
            }
        }
    }
}
