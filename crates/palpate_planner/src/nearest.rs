//! Exact k-nearest-neighbour search in Euclidean spaces: a kd-tree over a
//! fixed set of points, answering the same neighbours, in the same order,
//! as a brute-force scan.
//!
//! The PRM asks for the `k` nearest valid roadmap states of every node A*
//! expands. A scan costs one distance per roadmap state, so at the authors'
//! 10,000 global samples a search expanding thousands of nodes spends
//! seconds on it; the tree visits a few hundred points per query instead.
//!
//! **Same answer as the scan, bit for bit.** Candidates are ranked by the
//! caller's own distance function (not a distance the tree recomputes in
//! another order) with ties broken by id, exactly as the scan ranks them.
//! The tree only decides which points need not be looked at, and it prunes a
//! subtree only when the gap to its splitting plane exceeds the current
//! bound by a relative slack far above rounding error, so no point the scan
//! would keep is skipped. Dimension is a runtime value: the robot decides it.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Leaves hold at most this many points: below it a scan beats descending.
const LEAF_SIZE: usize = 8;

/// Relative slack on the pruning test: a subtree is skipped only when its
/// plane is farther than `bound * (1 + SLACK)`, so that a distance rounded
/// a few ulps below the plane gap can never be lost.
const SLACK: f64 = 1e-9;

/// A kd-tree over `points` (each of the same dimension), identified by the
/// ids given at build time.
#[derive(Debug, Clone, Default)]
pub struct KdTree {
    /// Point ids in tree order: each node owns a contiguous range.
    ids: Vec<usize>,
    /// Coordinates, `dimension` per entry of `ids`, in the same order.
    coordinates: Vec<f64>,
    dimension: usize,
    nodes: Vec<Node>,
}

#[derive(Debug, Clone)]
enum Node {
    /// Points `start..end` of the tree order.
    Leaf { start: usize, end: usize },
    /// Points on the `low` side have `coordinate[axis] <= split`.
    Split {
        axis: usize,
        split: f64,
        low: usize,
        high: usize,
    },
}

/// A candidate neighbour, ordered by (distance, id): the heap's top is the
/// worst kept candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    distance: f64,
    id: usize,
}

impl Eq for Candidate {}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        self.distance
            .total_cmp(&other.distance)
            .then(self.id.cmp(&other.id))
    }
}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl KdTree {
    /// A tree over `(id, point)` pairs; every point has `dimension`
    /// coordinates.
    ///
    /// # Panics
    /// When a point has another number of coordinates.
    #[must_use]
    pub fn new<'a>(dimension: usize, points: impl IntoIterator<Item = (usize, &'a [f64])>) -> Self {
        let mut ids = Vec::new();
        let mut coordinates = Vec::new();
        for (id, point) in points {
            assert_eq!(point.len(), dimension, "point {id} has the wrong dimension");
            ids.push(id);
            coordinates.extend_from_slice(point);
        }
        // The tree is built over a permutation of the points, moved into
        // tree order once at the end.
        let mut builder = Builder {
            coordinates: &coordinates,
            dimension,
            order: (0..ids.len()).collect(),
            nodes: Vec::new(),
        };
        if !ids.is_empty() {
            builder.build(0, ids.len());
        }
        let Builder { order, nodes, .. } = builder;
        Self {
            ids: order.iter().map(|&i| ids[i]).collect(),
            coordinates: order
                .iter()
                .flat_map(|&i| &coordinates[i * dimension..(i + 1) * dimension])
                .copied()
                .collect(),
            dimension,
            nodes,
        }
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// True when the tree holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    fn point(&self, slot: usize) -> &[f64] {
        &self.coordinates[slot * self.dimension..(slot + 1) * self.dimension]
    }

    /// The `k` points nearest to `query` under `distance` (which must be the
    /// Euclidean distance, up to rounding), farther than `max_distance` left
    /// out and `exclude` never returned, ordered by (distance, id). Appends
    /// `(distance, id)` pairs to `out`.
    pub fn nearest(
        &self,
        query: &[f64],
        k: usize,
        max_distance: f64,
        exclude: usize,
        distance: impl Fn(&[f64], &[f64]) -> f64,
        out: &mut Vec<(f64, usize)>,
    ) {
        if k == 0 || self.nodes.is_empty() {
            return;
        }
        let mut heap = BinaryHeap::with_capacity(k + 1);
        let mut stack = vec![0];
        while let Some(index) = stack.pop() {
            let bound = if heap.len() == k {
                heap.peek().map_or(max_distance, |c: &Candidate| c.distance)
            } else {
                max_distance
            };
            match self.nodes[index] {
                Node::Leaf { start, end } => {
                    for slot in start..end {
                        let id = self.ids[slot];
                        if id == exclude {
                            continue;
                        }
                        let d = distance(query, self.point(slot));
                        if d > max_distance {
                            continue;
                        }
                        let candidate = Candidate { distance: d, id };
                        if heap.len() < k {
                            heap.push(candidate);
                        } else if heap.peek().is_some_and(|worst| candidate < *worst) {
                            heap.pop();
                            heap.push(candidate);
                        }
                    }
                }
                Node::Split {
                    axis,
                    split,
                    low,
                    high,
                } => {
                    let gap = query[axis] - split;
                    let (near, far) = if gap <= 0.0 { (low, high) } else { (high, low) };
                    // Pushed first, visited last: the far side only if the
                    // plane is within the bound (with slack, see SLACK).
                    if gap.abs() <= bound * (1.0 + SLACK) {
                        stack.push(far);
                    }
                    stack.push(near);
                }
            }
        }
        let mut found = heap.into_vec();
        found.sort_unstable();
        out.extend(found.into_iter().map(|c| (c.distance, c.id)));
    }
}

/// The tree's nodes over `order`, a permutation of the points (slot `s` of
/// the tree holds point `order[s]` of `coordinates`).
struct Builder<'a> {
    coordinates: &'a [f64],
    dimension: usize,
    order: Vec<usize>,
    nodes: Vec<Node>,
}

impl Builder<'_> {
    fn coordinate(&self, point: usize, axis: usize) -> f64 {
        self.coordinates[point * self.dimension + axis]
    }

    /// Builds the subtree over slots `start..end`; returns its node index.
    fn build(&mut self, start: usize, end: usize) -> usize {
        if end - start <= LEAF_SIZE || self.dimension == 0 {
            self.nodes.push(Node::Leaf { start, end });
            return self.nodes.len() - 1;
        }
        let axis = self.widest_axis(start, end);
        let middle = start + (end - start) / 2;
        // Slot `middle` gets the point of its rank along `axis`, smaller or
        // equal ones before it and larger or equal ones after.
        let (coordinates, dimension) = (self.coordinates, self.dimension);
        let along = |p: usize| coordinates[p * dimension + axis];
        self.order[start..end].select_nth_unstable_by(middle - start, |&a, &b| {
            along(a).total_cmp(&along(b)).then(a.cmp(&b))
        });
        let split = along(self.order[middle]);
        let index = self.nodes.len();
        // A placeholder, filled once both children exist.
        self.nodes.push(Node::Leaf { start, end });
        let low = self.build(start, middle + 1);
        let high = self.build(middle + 1, end);
        self.nodes[index] = Node::Split {
            axis,
            split,
            low,
            high,
        };
        index
    }

    /// The axis along which slots `start..end` spread the most.
    fn widest_axis(&self, start: usize, end: usize) -> usize {
        (0..self.dimension)
            .map(|axis| {
                let (lo, hi) = self.order[start..end].iter().fold(
                    (f64::INFINITY, f64::NEG_INFINITY),
                    |(lo, hi), &p| {
                        let v = self.coordinate(p, axis);
                        (lo.min(v), hi.max(v))
                    },
                );
                (hi - lo, axis)
            })
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
            .map_or(0, |(_, axis)| axis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::euclidean;
    use palpate_geometry::rng::seeded_rng;
    use rand::RngExt;

    /// The scan the tree must agree with: every point, ranked by
    /// (distance, id).
    fn scan(
        points: &[Vec<f64>],
        query: &[f64],
        k: usize,
        max_distance: f64,
        exclude: usize,
    ) -> Vec<(f64, usize)> {
        let mut all: Vec<(f64, usize)> = points
            .iter()
            .enumerate()
            .filter(|&(id, _)| id != exclude)
            .map(|(id, p)| (euclidean(query, p), id))
            .filter(|&(d, _)| d <= max_distance)
            .collect();
        all.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all
    }

    #[test]
    fn agrees_with_a_scan_on_random_points_bit_for_bit() {
        let mut rng = seeded_rng(14);
        for (dimension, n) in [(1, 50), (3, 400), (10, 2000), (21, 300)] {
            let points: Vec<Vec<f64>> = (0..n)
                .map(|_| {
                    (0..dimension)
                        .map(|_| rng.random_range(-2.0..2.0))
                        .collect()
                })
                .collect();
            let tree = KdTree::new(
                dimension,
                points.iter().enumerate().map(|(i, p)| (i, p.as_slice())),
            );
            assert_eq!(tree.len(), n);
            for trial in 0..60 {
                // Half the queries are roadmap points themselves (excluded),
                // as the PRM asks.
                let (query, exclude) = if trial % 2 == 0 {
                    let id = rng.random_range(0..n);
                    (points[id].clone(), id)
                } else {
                    (
                        (0..dimension)
                            .map(|_| rng.random_range(-2.5..2.5))
                            .collect(),
                        usize::MAX,
                    )
                };
                for (k, max_distance) in [(10, f64::INFINITY), (10, 1.0), (1, 0.3), (n + 5, 1.5)] {
                    let mut got = Vec::new();
                    tree.nearest(&query, k, max_distance, exclude, euclidean, &mut got);
                    assert_eq!(got, scan(&points, &query, k, max_distance, exclude));
                }
            }
        }
    }

    #[test]
    fn ties_and_duplicates_are_ranked_by_id() {
        // A lattice with repeated points: many equal distances.
        let mut points = Vec::new();
        for x in 0..6 {
            for y in 0..6 {
                points.push(vec![f64::from(x), f64::from(y)]);
                points.push(vec![f64::from(x), f64::from(y)]);
            }
        }
        let tree = KdTree::new(2, points.iter().enumerate().map(|(i, p)| (i, p.as_slice())));
        for query in [[2.0, 2.0], [2.5, 2.5], [0.0, 5.0], [3.0, 2.5]] {
            for k in [1, 3, 4, 9, 20] {
                let mut got = Vec::new();
                tree.nearest(&query, k, f64::INFINITY, 7, euclidean, &mut got);
                assert_eq!(got, scan(&points, &query, k, f64::INFINITY, 7));
            }
        }
    }

    #[test]
    fn an_empty_tree_or_k_zero_finds_nothing() {
        let tree = KdTree::new(3, std::iter::empty());
        assert!(tree.is_empty());
        let mut got = Vec::new();
        tree.nearest(&[0.0; 3], 5, f64::INFINITY, usize::MAX, euclidean, &mut got);
        let point = [1.0, 2.0, 3.0];
        let tree = KdTree::new(3, [(4, point.as_slice())]);
        tree.nearest(&[0.0; 3], 0, f64::INFINITY, usize::MAX, euclidean, &mut got);
        assert!(got.is_empty());
        tree.nearest(&[0.0; 3], 2, f64::INFINITY, usize::MAX, euclidean, &mut got);
        assert_eq!(got, vec![(euclidean(&[0.0; 3], &point), 4)]);
    }
}
