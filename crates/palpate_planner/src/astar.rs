//! Lazy A* over any graph that can list a node's successors on demand.
//!
//! The graph is asked for successors (with edge costs) only when A* expands a
//! node, and an edge is validated only when A* selects the node it leads to
//! for expansion (lazy weighted A*: an edge found invalid is dropped and the
//! node is reached through another parent, if any). This is what lets the
//! PRM connect and validate its edges lazily during the query (Section IV-B:
//! "we incrementally build connections between neighbouring nodes during the
//! query phase") and check far fewer motions than it connects.
//!
//! The [`SPECULATION`] best open entries after the selected one are
//! validated in the same call, so that a graph can check them in parallel;
//! the number is a constant, not the thread count, so the search is the same
//! whatever the number of threads.

use crate::problem::{Limit, Termination};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

/// A graph A* can search. Nodes are `usize` ids.
pub trait Graph {
    /// Appends to `out` the successors of `node` with the cost of the edge to
    /// each (finite, non-negative). Called once per expanded node.
    fn successors(&mut self, node: usize, out: &mut Vec<(usize, f64)>);

    /// Estimated cost from `node` to the goal (0 for the goal). A* returns a
    /// minimum-cost path when this never overestimates.
    fn heuristic(&mut self, node: usize) -> f64;

    /// Writes into `valid` whether each edge `(from, to)` of `edges` is
    /// valid. The default accepts every edge (a graph whose successors are
    /// valid by construction).
    fn validate_edges(&mut self, edges: &[(usize, usize)], valid: &mut Vec<bool>) {
        valid.clear();
        valid.resize(edges.len(), true);
    }

    /// Edge validations this graph has run for the current search (cache
    /// hits excluded), counted against [`Termination::max_motion_checks`].
    /// The default, 0, suits a graph whose edges need no validation.
    fn edges_validated(&self) -> usize {
        0
    }
}

/// Open entries validated together with the selected one (see the module
/// documentation).
pub const SPECULATION: usize = 3;

/// How an A* search ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SearchStatus {
    /// The goal was reached: the node ids from start to goal and the cost.
    Found {
        /// Node ids, start first, goal last.
        path: Vec<usize>,
        /// Sum of the edge costs.
        cost: f64,
    },
    /// Every node reachable from the start was expanded; the goal is not
    /// among them.
    Exhausted,
    /// The termination condition stopped the search at this limit.
    Stopped(Limit),
}

/// The result of [`astar`]: how it ended and the search tree it grew.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// How the search ended.
    pub status: SearchStatus,
    /// Number of node expansions.
    pub expansions: usize,
    /// Parent and cost-to-come of every expanded node (reached through a
    /// validated edge).
    tree: HashMap<usize, (usize, f64)>,
    start: usize,
}

impl SearchResult {
    /// The nodes the search expanded or selected (start included), in
    /// ascending id order.
    #[must_use]
    pub fn reached(&self) -> Vec<usize> {
        let mut nodes: Vec<usize> = self.tree.keys().copied().collect();
        nodes.sort_unstable();
        nodes
    }

    /// The path from the start to `node` through validated edges, if `node`
    /// was reached.
    #[must_use]
    pub fn path_to(&self, node: usize) -> Option<Vec<usize>> {
        self.tree.get(&node)?;
        let mut path = vec![node];
        let mut at = node;
        while at != self.start {
            at = self.tree[&at].0;
            path.push(at);
        }
        path.reverse();
        Some(path)
    }

    /// Cost-to-come of `node`, if it was reached.
    #[must_use]
    pub fn cost_to(&self, node: usize) -> Option<f64> {
        self.tree.get(&node).map(|&(_, g)| g)
    }
}

/// An open-list entry ordered by smallest `f`, then largest `g` (deeper
/// first), then smallest id and parent, so that the search order is fully
/// determined.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    f: f64,
    g: f64,
    node: usize,
    parent: usize,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.node.cmp(&self.node))
            .then(other.parent.cmp(&self.parent))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Lazy A* from `start` to `goal` over `graph`, stopping when
/// `termination` is reached (counting node expansions as iterations,
/// starting from `iterations_spent`, and [`Graph::edges_validated`] as motion
/// checks). The limits are tested before each expansion.
///
/// A node is expanded once, through the cheapest entry whose edge is valid
/// when it is selected; with a consistent heuristic the returned path is of
/// minimum cost among valid paths, with an admissible but inconsistent one it
/// may not be (closing nodes on first expansion keeps lazy validation
/// cheap).
pub fn astar<G: Graph + ?Sized>(
    graph: &mut G,
    start: usize,
    goal: usize,
    termination: &Termination,
    iterations_spent: usize,
) -> SearchResult {
    let mut tree: HashMap<usize, (usize, f64)> = HashMap::new();
    let mut open = BinaryHeap::from([Entry {
        f: graph.heuristic(start),
        g: 0.0,
        node: start,
        parent: start,
    }]);
    let mut successors = Vec::new();
    let mut batch: Vec<Entry> = Vec::with_capacity(SPECULATION + 1);
    let mut edges = Vec::with_capacity(SPECULATION + 1);
    let mut valid = Vec::with_capacity(SPECULATION + 1);
    let mut expansions = 0;
    let status = loop {
        // The best entry for a node not yet expanded, and the next few.
        batch.clear();
        while batch.len() <= SPECULATION {
            match open.pop() {
                Some(e) if tree.contains_key(&e.node) => {}
                Some(e) => batch.push(e),
                None => break,
            }
        }
        let Some(&entry) = batch.first() else {
            break SearchStatus::Exhausted;
        };
        edges.clear();
        edges.extend(
            batch
                .iter()
                .filter(|e| e.node != start)
                .map(|e| (e.parent, e.node)),
        );
        graph.validate_edges(&edges, &mut valid);
        let entry_valid = entry.node == start || valid[0];
        // The speculated entries go back; their validity is the graph's to
        // remember.
        open.extend(batch.drain(1..));
        if !entry_valid {
            continue;
        }
        tree.insert(entry.node, (entry.parent, entry.g));
        if entry.node == goal {
            break SearchStatus::Found {
                path: Vec::new(),
                cost: entry.g,
            };
        }
        if let Some(limit) =
            termination.reached(iterations_spent + expansions, graph.edges_validated())
        {
            break SearchStatus::Stopped(limit);
        }
        expansions += 1;
        successors.clear();
        graph.successors(entry.node, &mut successors);
        for &(next, cost) in &successors {
            debug_assert!(cost >= 0.0 && cost.is_finite(), "edge cost {cost}");
            if tree.contains_key(&next) {
                continue;
            }
            let g = entry.g + cost;
            open.push(Entry {
                f: g + graph.heuristic(next),
                g,
                node: next,
                parent: entry.node,
            });
        }
    };
    let mut result = SearchResult {
        status,
        expansions,
        tree,
        start,
    };
    if let SearchStatus::Found { cost, .. } = result.status {
        let path = result.path_to(goal).unwrap_or_default();
        result.status = SearchStatus::Found { path, cost };
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Budget;
    use proptest::prelude::*;
    use proptest::test_runner::RngSeed;

    /// An explicit weighted digraph with a given heuristic.
    struct Explicit {
        edges: Vec<Vec<(usize, f64)>>,
        h: Vec<f64>,
    }

    impl Graph for Explicit {
        fn successors(&mut self, node: usize, out: &mut Vec<(usize, f64)>) {
            out.extend_from_slice(&self.edges[node]);
        }
        fn heuristic(&mut self, node: usize) -> f64 {
            self.h[node]
        }
    }

    fn dijkstra(edges: &[Vec<(usize, f64)>], start: usize, goal: usize) -> Option<f64> {
        let mut graph = Explicit {
            edges: edges.to_vec(),
            h: vec![0.0; edges.len()],
        };
        match astar(&mut graph, start, goal, &Termination::none(), 0).status {
            SearchStatus::Found { cost, .. } => Some(cost),
            _ => None,
        }
    }

    #[test]
    fn finds_the_cheaper_detour() {
        // 0 -> 1 -> 3 costs 2 + 2; 0 -> 2 -> 3 costs 1 + 1.5.
        let edges = vec![
            vec![(1, 2.0), (2, 1.0)],
            vec![(3, 2.0)],
            vec![(3, 1.5)],
            vec![],
        ];
        let mut graph = Explicit {
            edges,
            h: vec![2.0, 1.0, 1.0, 0.0],
        };
        let result = astar(&mut graph, 0, 3, &Termination::none(), 0);
        assert_eq!(
            result.status,
            SearchStatus::Found {
                path: vec![0, 2, 3],
                cost: 2.5
            }
        );
    }

    /// Rejects the edges listed.
    struct Blocked {
        inner: Explicit,
        blocked: Vec<(usize, usize)>,
        validated: usize,
    }

    impl Graph for Blocked {
        fn successors(&mut self, node: usize, out: &mut Vec<(usize, f64)>) {
            self.inner.successors(node, out);
        }
        fn heuristic(&mut self, node: usize) -> f64 {
            self.inner.heuristic(node)
        }
        fn validate_edges(&mut self, edges: &[(usize, usize)], valid: &mut Vec<bool>) {
            self.validated += edges.len();
            valid.clear();
            valid.extend(edges.iter().map(|e| !self.blocked.contains(e)));
        }
        fn edges_validated(&self) -> usize {
            self.validated
        }
    }

    #[test]
    fn an_invalid_edge_is_routed_around_lazily() {
        let edges = vec![
            vec![(1, 2.0), (2, 1.0)],
            vec![(3, 2.0)],
            vec![(3, 1.5)],
            vec![],
        ];
        let mut graph = Blocked {
            inner: Explicit {
                edges,
                h: vec![0.0; 4],
            },
            blocked: vec![(2, 3)],
            validated: 0,
        };
        let result = astar(&mut graph, 0, 3, &Termination::none(), 0);
        assert_eq!(
            result.status,
            SearchStatus::Found {
                path: vec![0, 1, 3],
                cost: 4.0
            }
        );
        // Node 2 is reached through 0 but cannot reach 3.
        assert_eq!(result.path_to(2), Some(vec![0, 2]));
        assert!(graph.validated > 0);
    }

    #[test]
    fn disconnected_goal_exhausts() {
        let mut graph = Explicit {
            edges: vec![vec![(1, 1.0)], vec![(0, 1.0)], vec![]],
            h: vec![0.0; 3],
        };
        let result = astar(&mut graph, 0, 2, &Termination::none(), 0);
        assert_eq!(result.status, SearchStatus::Exhausted);
        assert_eq!(result.reached(), vec![0, 1]);
        assert_eq!(result.path_to(1), Some(vec![0, 1]));
    }

    /// A chain `0 -> 1 -> ... -> n - 1` of unit edges.
    fn chain(n: usize) -> Vec<Vec<(usize, f64)>> {
        (0..n)
            .map(|i| {
                if i + 1 < n {
                    vec![(i + 1, 1.0)]
                } else {
                    vec![]
                }
            })
            .collect()
    }

    #[test]
    fn iteration_cap_stops() {
        let n = 50;
        let edges = chain(n);
        let mut graph = Explicit {
            edges,
            h: vec![0.0; n],
        };
        let result = astar(
            &mut graph,
            0,
            n - 1,
            &Termination::none().with_max_iterations(5),
            0,
        );
        assert_eq!(
            result.status,
            SearchStatus::Stopped(Limit::Budget(Budget::Iterations))
        );
        assert_eq!(result.expansions, 5);
    }

    #[test]
    fn motion_check_cap_stops() {
        let n = 50;
        let edges = chain(n);
        let mut graph = Blocked {
            inner: Explicit {
                edges,
                h: vec![0.0; n],
            },
            blocked: Vec::new(),
            validated: 0,
        };
        let result = astar(
            &mut graph,
            0,
            n - 1,
            &Termination::none().with_max_motion_checks(4),
            0,
        );
        assert_eq!(
            result.status,
            SearchStatus::Stopped(Limit::Budget(Budget::MotionChecks))
        );
        // One edge per selection on a chain: the fourth validation is that
        // of node 4, which is then not expanded.
        assert_eq!((graph.validated, result.expansions), (4, 4));
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: RngSeed::Fixed(9), ..ProptestConfig::default() })]
        /// With an admissible heuristic (a fraction of the true cost-to-go)
        /// A* finds the same cost as Dijkstra.
        #[test]
        fn admissible_heuristic_is_optimal(
            raw in proptest::collection::vec((0usize..12, 0usize..12, 0.1..10.0f64), 10..60),
            fraction in 0.0..1.0f64,
        ) {
            let n = 12;
            let mut edges = vec![Vec::new(); n];
            for &(a, b, w) in &raw {
                edges[a].push((b, w));
            }
            let goal = n - 1;
            let h: Vec<f64> = (0..n)
                .map(|s| fraction * dijkstra(&edges, s, goal).unwrap_or(0.0))
                .collect();
            let best = dijkstra(&edges, 0, goal);
            let mut graph = Explicit { edges, h };
            let found = match astar(&mut graph, 0, goal, &Termination::none(), 0).status {
                SearchStatus::Found { cost, .. } => Some(cost),
                _ => None,
            };
            match (best, found) {
                (Some(a), Some(b)) => prop_assert!((a - b).abs() < 1e-9),
                (None, None) => {}
                other => prop_assert!(false, "{other:?}"),
            }
        }
    }
}
