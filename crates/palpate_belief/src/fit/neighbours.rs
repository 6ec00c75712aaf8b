//! Nearest-neighbour queries over a point set (kiddo 6 behind one small
//! interface, so that the rest of the fit does not speak its builder API).

use std::num::NonZeroUsize;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use palpate_geometry::{Point3, Real};

/// A k-d tree over points, answering with indices into the input slice.
pub(crate) struct PointIndex {
    tree: ImmutableKdTree<Real, 3>,
}

impl PointIndex {
    /// Builds the index; `None` for an empty set (kiddo rejects it).
    pub(crate) fn new(points: &[Point3<Real>]) -> Option<Self> {
        if points.is_empty() {
            return None;
        }
        let coords: Vec<[Real; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        ImmutableKdTree::new_from_slice(&coords)
            .ok()
            .map(|tree| Self { tree })
    }

    /// Indices of the `k` points nearest to `p` (including `p` itself when it
    /// is in the set), nearest first.
    pub(crate) fn k_nearest(&self, p: &Point3<Real>, k: NonZeroUsize) -> Vec<usize> {
        self.tree
            .query(&[p.x, p.y, p.z])
            .nearest_n::<SquaredEuclidean<Real>>(k)
            .execute()
            .into_iter()
            .map(|r| r.item as usize)
            .collect()
    }

    /// Indices of the points within `radius` of `p`, in no particular order.
    pub(crate) fn within(&self, p: &Point3<Real>, radius: Real) -> Vec<usize> {
        self.tree
            .query(&[p.x, p.y, p.z])
            .within::<SquaredEuclidean<Real>>(radius * radius)
            .unsorted()
            .execute()
            .into_iter()
            .map(|r| r.item as usize)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_neighbours() {
        let points: Vec<Point3<Real>> = (0..10).map(|i| Point3::new(i as Real, 0.0, 0.0)).collect();
        let index = PointIndex::new(&points).unwrap();
        let k = index.k_nearest(&Point3::new(3.1, 0.0, 0.0), NonZeroUsize::new(2).unwrap());
        assert_eq!(k, vec![3, 4]);
        let mut w = index.within(&Point3::new(5.0, 0.0, 0.0), 1.5);
        w.sort_unstable();
        assert_eq!(w, vec![4, 5, 6]);
        assert!(PointIndex::new(&[]).is_none());
    }
}
