//! Point-pair-feature voting (Drost et al. 2010, the descendant of
//! Hillenbrand & Fuchs' surflet pairs the paper cites).
//!
//! A pair of oriented points `(p1, n1), (p2, n2)` has the feature
//! `F = (|d|, angle(n1, d), angle(n2, d), angle(n1, n2))`, `d = p2 - p1`,
//! invariant under rigid motion. The model's pairs are hashed by quantised
//! feature once. For a scene reference point, every scene pair it forms looks
//! up the model pairs with the same feature; each match fixes the pose up to
//! the rotation `alpha` about the reference normal, so it votes for
//! (model reference point, alpha). The winning cell is a pose.

use palpate_geometry::{Pose, Real, Translation3, UnitQuaternion, Vector3};

use super::surface::Oriented;

/// Quantisation of the features.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Quantiser {
    /// Distance quantum (m).
    pub distance_step: Real,
    /// Number of distance bins (pairs longer than the diameter do not occur).
    pub distance_bins: usize,
    /// Angle quantum (rad), over [0, pi] for features and [-pi, pi) for alpha.
    pub angle_step: Real,
    /// Feature angle bins over [0, pi].
    pub feature_angle_bins: usize,
    /// Alpha bins over a full turn.
    pub alpha_bins: usize,
}

impl Quantiser {
    pub(crate) fn new(distance_step: Real, diameter: Real, angle_bins: usize) -> Self {
        let alpha_bins = angle_bins.max(2);
        let angle_step = std::f64::consts::TAU / alpha_bins as Real;
        Self {
            distance_step,
            distance_bins: (diameter / distance_step).ceil() as usize + 2,
            angle_step,
            feature_angle_bins: alpha_bins.div_ceil(2),
            alpha_bins,
        }
    }

    fn key_count(&self) -> usize {
        self.distance_bins * self.feature_angle_bins.pow(3)
    }

    /// Continuous bin coordinates of a feature (bin index = floor).
    fn coordinates(&self, f: &[Real; 4]) -> [Real; 4] {
        [
            f[0] / self.distance_step,
            f[1] / self.angle_step,
            f[2] / self.angle_step,
            f[3] / self.angle_step,
        ]
    }

    fn limits(&self) -> [usize; 4] {
        let a = self.feature_angle_bins;
        [self.distance_bins, a, a, a]
    }

    fn key(&self, bins: [usize; 4]) -> usize {
        let a = self.feature_angle_bins;
        ((bins[0] * a + bins[1]) * a + bins[2]) * a + bins[3]
    }

    /// The key of a feature's own bin, `None` when out of range.
    fn key_of(&self, f: &[Real; 4]) -> Option<usize> {
        let c = self.coordinates(f);
        let limits = self.limits();
        let mut bins = [0; 4];
        for k in 0..4 {
            let b = c[k].floor();
            if b.is_nan() || b < 0.0 {
                return None;
            }
            bins[k] = (b as usize).min(limits[k] - 1);
        }
        if c[0] as usize >= limits[0] {
            return None;
        }
        Some(self.key(bins))
    }

    /// The keys to look a scene feature up under: its own bin and, with
    /// `spread`, the neighbouring bin of each dimension whose value lies in
    /// the outer third of its bin (at most 16 keys).
    fn keys_near(&self, f: &[Real; 4], spread: bool, out: &mut Vec<usize>) {
        out.clear();
        let c = self.coordinates(f);
        let limits = self.limits();
        let mut options: [[Option<usize>; 2]; 4] = [[None; 2]; 4];
        for k in 0..4 {
            let b = c[k].floor();
            if b.is_nan() || b < 0.0 {
                return;
            }
            let own = (b as usize).min(limits[k] - 1);
            if k == 0 && b as usize >= limits[0] {
                return;
            }
            options[k][0] = Some(own);
            if spread {
                let frac = c[k] - b;
                if frac < 1.0 / 3.0 && own > 0 {
                    options[k][1] = Some(own - 1);
                } else if frac > 2.0 / 3.0 && own + 1 < limits[k] {
                    options[k][1] = Some(own + 1);
                }
            }
        }
        for a in options[0].iter().flatten() {
            for b in options[1].iter().flatten() {
                for c2 in options[2].iter().flatten() {
                    for d in options[3].iter().flatten() {
                        out.push(self.key([*a, *b, *c2, *d]));
                    }
                }
            }
        }
    }

    /// The alpha bin of a difference of two phases in (-pi, pi] (so in
    /// (-2 pi, 2 pi)); one branch instead of `rem_euclid`, which showed in
    /// profiles.
    fn alpha_bin(&self, alpha: Real) -> usize {
        let wrapped = if alpha < 0.0 {
            alpha + std::f64::consts::TAU
        } else {
            alpha
        };
        ((wrapped / self.angle_step) as usize).min(self.alpha_bins - 1)
    }

    /// The centre angle of an alpha bin.
    fn alpha_of_bin(&self, bin: usize) -> Real {
        (bin as Real + 0.5) * self.angle_step
    }
}

/// The angle between two vectors, robust near 0 and pi.
fn angle(u: &Vector3<Real>, v: &Vector3<Real>) -> Real {
    u.cross(v).norm().atan2(u.dot(v))
}

/// The point-pair feature of `(a, b)`; `None` for coincident points.
fn feature(a: &Oriented, b: &Oriented) -> Option<[Real; 4]> {
    let d = b.point - a.point;
    let length = d.norm();
    if length < 1e-9 {
        return None;
    }
    Some([
        length,
        angle(&a.normal, &d),
        angle(&b.normal, &d),
        angle(&a.normal, &b.normal),
    ])
}

/// The transform taking an oriented point to the origin with its normal on
/// +x (`canonical_from_frame`).
pub(crate) fn canonical(o: &Oriented) -> Pose {
    let rotation =
        UnitQuaternion::rotation_between(&o.normal, &Vector3::x()).unwrap_or_else(|| {
            // Antiparallel: any half turn about an axis normal to x.
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI)
        });
    let translation = -(rotation * o.point.coords);
    Pose::from_parts(Translation3::from(translation), rotation)
}

/// The angle of `p` about the canonical x axis of `frame`.
fn phase(frame: &Pose, p: &palpate_geometry::Point3<Real>) -> Real {
    let v = frame * p;
    v.z.atan2(v.y)
}

/// One model pair in the table.
#[derive(Debug, Clone, Copy)]
struct Entry {
    /// The model reference point.
    reference: u32,
    /// Its phase: the angle of the second point about the reference normal.
    phase: f32,
}

/// The model's hashed point pairs, built once per object and fit call.
pub(crate) struct PpfModel {
    quantiser: Quantiser,
    /// `canonical_from_object` of each model point.
    canonical: Vec<Pose>,
    /// Entries of key `k` are `entries[offsets[k]..offsets[k + 1]]`.
    offsets: Vec<u32>,
    entries: Vec<Entry>,
}

impl PpfModel {
    /// Hashes every ordered pair of `points` (object frame).
    pub(crate) fn new(points: &[Oriented], quantiser: Quantiser) -> Self {
        let canonical: Vec<Pose> = points.iter().map(canonical).collect();
        let mut keyed: Vec<(u32, Entry)> = Vec::with_capacity(points.len() * points.len());
        for (i, a) in points.iter().enumerate() {
            for (j, b) in points.iter().enumerate() {
                if i == j {
                    continue;
                }
                let Some(key) = feature(a, b).and_then(|f| quantiser.key_of(&f)) else {
                    continue;
                };
                keyed.push((
                    key as u32,
                    Entry {
                        reference: i as u32,
                        phase: phase(&canonical[i], &b.point) as f32,
                    },
                ));
            }
        }
        // Counting sort into compressed rows: stable, so entries keep pair order.
        let mut offsets = vec![0u32; quantiser.key_count() + 1];
        for (key, _) in &keyed {
            offsets[*key as usize + 1] += 1;
        }
        for k in 1..offsets.len() {
            offsets[k] += offsets[k - 1];
        }
        let mut cursor = offsets.clone();
        let mut entries = vec![
            Entry {
                reference: 0,
                phase: 0.0
            };
            keyed.len()
        ];
        for (key, entry) in keyed {
            let slot = &mut cursor[key as usize];
            entries[*slot as usize] = entry;
            *slot += 1;
        }
        Self {
            quantiser,
            canonical,
            offsets,
            entries,
        }
    }

    /// Number of model pairs in the table.
    pub(crate) fn pair_count(&self) -> usize {
        self.entries.len()
    }

    fn entries_of(&self, key: usize) -> &[Entry] {
        &self.entries[self.offsets[key] as usize..self.offsets[key + 1] as usize]
    }

    /// Votes for the scene reference point `reference` against the scene
    /// points `others` and returns the winning pose `world_from_object` with
    /// its vote count, `None` when nothing matched.
    pub(crate) fn vote(
        &self,
        reference: &Oriented,
        others: &[Oriented],
        spread: bool,
        scratch: &mut VoteScratch,
    ) -> Option<(Pose, u32)> {
        let scene_frame = canonical(reference);
        let VoteScratch { accumulator, keys } = scratch;
        self.clear(accumulator);
        for other in others {
            self.for_each_vote(reference, &scene_frame, other, spread, keys, |cell| {
                accumulator[cell] += 1;
            });
        }
        self.winner(accumulator, &scene_frame)
    }

    /// An accumulator of zero votes in every (model reference point,
    /// alpha) cell.
    pub(crate) fn clear(&self, accumulator: &mut Vec<u32>) {
        accumulator.clear();
        accumulator.resize(self.canonical.len() * self.quantiser.alpha_bins, 0);
    }

    /// Calls `vote` with the accumulator cell of every vote the pair
    /// (`reference`, `other`) casts; `scene_frame` is
    /// `canonical(reference)` and `keys` a buffer. A pair longer than the
    /// model, or of coincident points, casts none.
    #[inline]
    pub(crate) fn for_each_vote(
        &self,
        reference: &Oriented,
        scene_frame: &Pose,
        other: &Oriented,
        spread: bool,
        keys: &mut Vec<usize>,
        mut vote: impl FnMut(usize),
    ) {
        let q = &self.quantiser;
        let max_length = (q.distance_bins - 1) as Real * q.distance_step;
        let Some(f) = feature(reference, other) else {
            return;
        };
        if f[0] > max_length {
            return;
        }
        let scene_phase = phase(scene_frame, &other.point);
        q.keys_near(&f, spread, keys);
        for &key in keys.iter() {
            for entry in self.entries_of(key) {
                let bin = q.alpha_bin(Real::from(entry.phase) - scene_phase);
                vote(entry.reference as usize * q.alpha_bins + bin);
            }
        }
    }

    /// The pose `world_from_object` of the cell with the most votes (the
    /// lowest such cell), with its votes; `None` when there are none.
    /// `scene_frame` is the reference's `canonical`.
    pub(crate) fn winner(&self, accumulator: &[u32], scene_frame: &Pose) -> Option<(Pose, u32)> {
        let q = &self.quantiser;
        let (cell, &votes) = accumulator
            .iter()
            .enumerate()
            .max_by_key(|&(i, v)| (*v, usize::MAX - i))?;
        if votes == 0 {
            return None;
        }
        let model_reference = cell / q.alpha_bins;
        let alpha = q.alpha_of_bin(cell % q.alpha_bins);
        // object = canonical_m^-1 * Rx(alpha) * canonical_s * world.
        let spin = Pose::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
        );
        let object_from_world = self.canonical[model_reference].inverse() * spin * scene_frame;
        Some((object_from_world.inverse(), votes))
    }
}

/// Per-thread buffers of the voting, reused across reference points.
#[derive(Default)]
pub(crate) struct VoteScratch {
    pub(crate) accumulator: Vec<u32>,
    pub(crate) keys: Vec<usize>,
}

/// A pose hypothesis with its votes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    /// `world_from_object`.
    pub pose: Pose,
    /// Votes (of one reference point, or summed over a cluster).
    pub votes: u32,
}

/// Greedy pose clustering (Drost et al.): candidates by descending votes
/// join the first cluster whose leader is within both thresholds, else start
/// one. Returns clusters by descending summed votes, each with the
/// vote-weighted mean pose of its members.
pub(crate) fn cluster_poses(
    mut candidates: Vec<Candidate>,
    max_translation: Real,
    max_rotation: Real,
) -> Vec<Candidate> {
    candidates.sort_by_key(|c| std::cmp::Reverse(c.votes));
    let mut clusters: Vec<(Pose, Vec<Candidate>)> = Vec::new();
    for c in candidates {
        let joined = clusters.iter_mut().find(|(leader, _)| {
            (leader.translation.vector - c.pose.translation.vector).norm() <= max_translation
                && leader.rotation.angle_to(&c.pose.rotation) <= max_rotation
        });
        match joined {
            Some((_, members)) => members.push(c),
            None => clusters.push((c.pose, vec![c])),
        }
    }
    let mut out: Vec<Candidate> = clusters
        .into_iter()
        .map(|(leader, members)| {
            let votes: u32 = members.iter().map(|m| m.votes).sum();
            let mut t = Vector3::zeros();
            let mut q = palpate_geometry::nalgebra::Vector4::zeros();
            for m in &members {
                let w = Real::from(m.votes);
                t += w * m.pose.translation.vector;
                let mut c = m.pose.rotation.coords;
                if c.dot(&leader.rotation.coords) < 0.0 {
                    c = -c;
                }
                q += w * c;
            }
            let total = Real::from(votes.max(1));
            let rotation = UnitQuaternion::from_quaternion(palpate_geometry::Quaternion::from(q));
            Candidate {
                pose: Pose::from_parts(Translation3::from(t / total), rotation),
                votes,
            }
        })
        .collect();
    out.sort_by_key(|c| std::cmp::Reverse(c.votes));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::{Point3, pose_from_xyz_rpy};

    /// Oriented points on a rough asymmetric shape: three orthogonal patches
    /// of different sizes.
    fn asymmetric_cloud() -> Vec<Oriented> {
        let mut out = Vec::new();
        for i in 0..6 {
            for j in 0..4 {
                let (u, v) = (i as Real * 0.01, j as Real * 0.01);
                out.push(Oriented {
                    point: Point3::new(u, v, 0.0),
                    normal: -Vector3::z(),
                });
                out.push(Oriented {
                    point: Point3::new(u * 0.5, 0.0, v + 0.01),
                    normal: -Vector3::y(),
                });
                out.push(Oriented {
                    point: Point3::new(0.0, v * 1.5 + 0.01, u * 0.3 + 0.01),
                    normal: -Vector3::x(),
                });
            }
        }
        out
    }

    #[test]
    fn voting_recovers_a_rigid_motion() {
        let model = asymmetric_cloud();
        let quantiser = Quantiser::new(0.005, 0.1, 30);
        let table = PpfModel::new(&model, quantiser);
        assert!(table.pair_count() > 1000);
        let truth = pose_from_xyz_rpy([0.3, -0.2, 0.7], [0.4, -0.3, 2.0]);
        let scene: Vec<Oriented> = model
            .iter()
            .map(|o| Oriented {
                point: truth * o.point,
                normal: truth * o.normal,
            })
            .collect();
        let mut scratch = VoteScratch::default();
        let candidates: Vec<Candidate> = [0, 7, 30, 51]
            .iter()
            .filter_map(|&r| table.vote(&scene[r], &scene, true, &mut scratch))
            .map(|(pose, votes)| Candidate { pose, votes })
            .collect();
        let best = cluster_poses(candidates, 0.01, 0.21)[0];
        let error = best.pose.inverse() * truth;
        assert!(error.translation.vector.norm() < 0.01, "{error}");
        assert!(error.rotation.angle() < 0.15, "{error}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 64,
            rng_seed: proptest::test_runner::RngSeed::Fixed(11),
            ..proptest::prelude::ProptestConfig::default()
        })]

        /// The feature is invariant under rigid motion, and the canonical
        /// frame takes the point to the origin and its normal onto +x: the
        /// two laws the voting rests on.
        #[test]
        fn feature_is_rigid_invariant(
            a in proptest::array::uniform3(-0.1..0.1f64),
            b in proptest::array::uniform3(-0.1..0.1f64),
            na in proptest::array::uniform3(-1.0..1.0f64),
            nb in proptest::array::uniform3(-1.0..1.0f64),
            xyz in proptest::array::uniform3(-1.0..1.0f64),
            rpy in proptest::array::uniform3(-3.0..3.0f64),
        ) {
            let (Some(na), Some(nb)) = (Vector3::from(na).try_normalize(1e-3), Vector3::from(nb).try_normalize(1e-3)) else {
                return Ok(());
            };
            let p = Oriented { point: Point3::from(a), normal: na };
            let q = Oriented { point: Point3::from(b), normal: nb };
            let motion = pose_from_xyz_rpy(xyz, rpy);
            let moved = |o: &Oriented| Oriented { point: motion * o.point, normal: motion * o.normal };
            if let (Some(f), Some(g)) = (feature(&p, &q), feature(&moved(&p), &moved(&q))) {
                for k in 0..4 {
                    proptest::prop_assert!((f[k] - g[k]).abs() < 1e-9);
                }
            }
            let frame = canonical(&p);
            proptest::prop_assert!((frame * p.point).coords.norm() < 1e-12);
            proptest::prop_assert!((frame * p.normal - Vector3::x()).norm() < 1e-9);
        }
    }

    #[test]
    fn spread_keys_include_own_bin() {
        let q = Quantiser::new(0.01, 0.1, 30);
        let f = [0.0301, 0.01, 1.0, 3.1];
        let mut keys = Vec::new();
        q.keys_near(&f, true, &mut keys);
        assert!(keys.contains(&q.key_of(&f).unwrap()));
        assert!(keys.len() > 1 && keys.len() <= 16);
        q.keys_near(&f, false, &mut keys);
        assert_eq!(keys, vec![q.key_of(&f).unwrap()]);
    }
}
