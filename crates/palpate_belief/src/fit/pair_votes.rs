//! The votes of every pair of the subsampled scene, cast once per fit call
//! instead of once per fit.
//!
//! Each full fit votes with a dozen reference points against a random
//! subset of the subsampled scene, and on a mug seen at the reference
//! setup that scene holds ~107 points (95-120) for a subset of 100: the
//! 200 fits of a call vote the same ~11,000 ordered pairs about 20 times
//! each. What
//! a pair votes for (its accumulator cells) depends on the pair alone, so
//! [`PairVotes`] computes each pair's cells once and a fit adds them up.
//! The counts, and so the winner, are those of [`PpfModel::vote`]: the
//! same cells, added in another order, and integer sums do not depend on
//! the order.

use rayon::prelude::*;

use super::ppf::{PpfModel, VoteScratch, canonical};
use super::surface::Oriented;
use palpate_geometry::Pose;

/// Most accumulator cells a table holds (4 bytes each): the table is built
/// only while it stays below this (64 MiB), else the fits vote directly.
pub(crate) const MAX_CELLS: usize = 1 << 24;

/// Every ordered pair's votes over a scene of `points` points.
pub(crate) struct PairVotes {
    points: usize,
    /// The cells of pair `(r, o)` are `cells[offsets[i]..offsets[i + 1]]`,
    /// `i = r * points + o`.
    offsets: Vec<usize>,
    cells: Vec<u32>,
}

impl PairVotes {
    /// The table of `scene`'s pairs under `ppf`, or `None` when it would
    /// hold more than `max_cells` cells.
    pub(crate) fn new(
        ppf: &PpfModel,
        scene: &[Oriented],
        spread: bool,
        max_cells: usize,
    ) -> Option<Self> {
        let points = scene.len();
        let rows: Vec<(Vec<usize>, Vec<u32>)> = scene
            .par_iter()
            .map_init(Vec::new, |keys, reference| {
                let frame = canonical(reference);
                let mut ends = Vec::with_capacity(points);
                let mut cells = Vec::new();
                for other in scene {
                    ppf.for_each_vote(reference, &frame, other, spread, keys, |cell| {
                        // Cells number model points (at most 65,535) times
                        // alpha bins: far below 2^32.
                        cells.push(cell as u32);
                    });
                    ends.push(cells.len());
                }
                (ends, cells)
            })
            .collect();
        if rows.iter().map(|(_, cells)| cells.len()).sum::<usize>() > max_cells {
            return None;
        }
        let mut offsets = Vec::with_capacity(points * points + 1);
        let mut all = Vec::new();
        offsets.push(0);
        for (ends, cells) in rows {
            let base = all.len();
            offsets.extend(ends.iter().map(|end| base + end));
            all.extend(cells);
        }
        Some(Self {
            points,
            offsets,
            cells: all,
        })
    }

    /// [`PpfModel::vote`] for the scene point `reference` against the scene
    /// points `others` (indices into the table's scene), with the same
    /// result.
    pub(crate) fn vote(
        &self,
        ppf: &PpfModel,
        scene: &[Oriented],
        reference: usize,
        others: &[usize],
        scratch: &mut VoteScratch,
    ) -> Option<(Pose, u32)> {
        let accumulator = &mut scratch.accumulator;
        ppf.clear(accumulator);
        for &other in others {
            let pair = reference * self.points + other;
            for &cell in &self.cells[self.offsets[pair]..self.offsets[pair + 1]] {
                accumulator[cell as usize] += 1;
            }
        }
        ppf.winner(accumulator, &canonical(&scene[reference]))
    }

    /// Whether building a table for a scene of `points` points pays: each
    /// pair must be voted more than twice by the call's fits on average
    /// (`pair_votes` ordered pairs voted in all).
    pub(crate) fn pays(points: usize, pair_votes: usize) -> bool {
        2 * points * points < pair_votes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::ppf::Quantiser;
    use palpate_geometry::rng::seeded_rng;
    use palpate_geometry::{Point3, Real, Vector3, pose_from_xyz_rpy};
    use rand::RngExt;

    /// Oriented points on a bumpy sphere: many distinct features.
    fn cloud(n: usize, seed: u64) -> Vec<Oriented> {
        let mut rng = seeded_rng(seed);
        (0..n)
            .map(|_| {
                let v: Vector3<Real> = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                let normal = v.try_normalize(1e-3).unwrap_or_else(Vector3::z);
                let radius = 0.04 + 0.01 * (3.0 * normal.x).sin();
                Oriented {
                    point: Point3::from(normal * radius),
                    normal,
                }
            })
            .collect()
    }

    /// The table's votes are the direct votes, winner and count, for
    /// random subsets of the scene and both settings of `spread`.
    #[test]
    fn votes_equal_the_direct_votes() {
        let model = cloud(60, 1);
        let ppf = PpfModel::new(&model, Quantiser::new(0.008, 0.1, 30));
        let motion = pose_from_xyz_rpy([0.5, -0.1, 0.8], [0.3, -0.2, 1.1]);
        let scene: Vec<Oriented> = cloud(40, 2)
            .iter()
            .map(|o| Oriented {
                point: motion * o.point,
                normal: motion * o.normal,
            })
            .collect();
        let mut rng = seeded_rng(3);
        let mut scratch = VoteScratch::default();
        for spread in [false, true] {
            let table = PairVotes::new(&ppf, &scene, spread, MAX_CELLS).unwrap();
            let mut matched = 0;
            for _ in 0..20 {
                let others: Vec<usize> =
                    (0..scene.len()).filter(|_| rng.random_bool(0.7)).collect();
                let points: Vec<Oriented> = others.iter().map(|&i| scene[i]).collect();
                for (k, &reference) in others.iter().take(5).enumerate() {
                    let direct = ppf.vote(&points[k], &points, spread, &mut scratch);
                    let tabled = table.vote(&ppf, &scene, reference, &others, &mut scratch);
                    assert_eq!(direct.map(|(_, v)| v), tabled.map(|(_, v)| v));
                    assert_eq!(direct.map(|(p, _)| p), tabled.map(|(p, _)| p));
                    matched += usize::from(direct.is_some());
                }
            }
            assert!(matched > 50, "{matched} votes found something");
        }
    }

    #[test]
    fn a_table_over_its_cap_is_not_built() {
        let model = cloud(30, 4);
        let ppf = PpfModel::new(&model, Quantiser::new(0.008, 0.1, 30));
        let scene = cloud(20, 5);
        let full = PairVotes::new(&ppf, &scene, true, MAX_CELLS).unwrap();
        assert!(!full.cells.is_empty());
        assert!(PairVotes::new(&ppf, &scene, true, full.cells.len() - 1).is_none());
        assert!(PairVotes::new(&ppf, &scene, true, full.cells.len()).is_some());
    }

    #[test]
    fn a_table_pays_only_for_pairs_voted_more_than_twice() {
        assert!(PairVotes::pays(100, 200 * 12 * 100));
        assert!(!PairVotes::pays(400, 200 * 12 * 100));
    }
}
