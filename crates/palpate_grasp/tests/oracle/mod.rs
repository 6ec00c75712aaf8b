//! Brute-force references for epsilon, written independently of `src/hull.rs`
//! (no Quickhull, no shared helpers): facet enumeration over every 6-subset,
//! and a direction search for `min_u max_i <w_i, u>`.

// Each test binary uses its own subset of these references.
#![allow(dead_code, reason = "each test binary uses a different subset")]

use nalgebra::{Matrix6, Vector6};
use palpate_geometry::rng::seeded_rng;
use rand::RngExt;

/// Wrench type of the crate under test.
pub type W = [f64; 6];

fn norm(w: &W) -> f64 {
    w.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// epsilon by enumerating every hyperplane through 6 of the points: a
/// hyperplane with all points on one side is a facet hyperplane (it holds 6
/// affinely independent points of the boundary). epsilon is the least
/// distance of the origin to those hyperplanes when the origin is on the
/// inner side of all, else 0; 0 also when no 6 points span a hyperplane or
/// all points lie in one (the hull is flat). Cost C(n, 6): small n only.
pub fn epsilon_by_facet_enumeration(points: &[W]) -> f64 {
    let n = points.len();
    let scale = points.iter().map(norm).fold(0.0, f64::max);
    let tol = 1e-9 * scale;
    let mut best = f64::INFINITY;
    let mut subset = [0, 1, 2, 3, 4, 5];
    if n < 6 {
        return 0.0;
    }
    loop {
        if let Some((a, b)) = hyperplane_through(points, &subset, scale) {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for p in points {
                let d = a.dot(&Vector6::from_column_slice(p)) - b;
                lo = lo.min(d);
                hi = hi.max(d);
            }
            if hi <= tol && lo >= -tol {
                return 0.0;
            } else if hi <= tol {
                best = best.min(b);
            } else if lo >= -tol {
                best = best.min(-b);
            }
        }
        // Next 6-subset in lexicographic order.
        let mut i = 6;
        loop {
            if i == 0 {
                return if best.is_finite() && best > tol {
                    best
                } else {
                    0.0
                };
            }
            i -= 1;
            if subset[i] < n - 6 + i {
                break;
            }
        }
        subset[i] += 1;
        for j in i + 1..6 {
            subset[j] = subset[j - 1] + 1;
        }
    }
}

/// The unit-normal hyperplane `a . x = b` through the 6 points, from the
/// signed 6x6 minors of the 6x7 matrix `[x_i, -1]` (its null vector); `None`
/// when the points are affinely dependent.
fn hyperplane_through(
    points: &[W],
    subset: &[usize; 6],
    scale: f64,
) -> Option<(Vector6<f64>, f64)> {
    let row = |i: usize, k: usize| if k < 6 { points[subset[i]][k] } else { -1.0 };
    let mut v = [0.0; 7];
    for (skip, vk) in v.iter_mut().enumerate() {
        let m = Matrix6::from_fn(|i, j| row(i, if j < skip { j } else { j + 1 }));
        let sign = if skip % 2 == 0 { 1.0 } else { -1.0 };
        *vk = sign * m.determinant();
    }
    let a = Vector6::from_column_slice(&v[..6]);
    let na = a.norm();
    if na <= 1e-10 * scale.powi(5).max(1e-300) || na.is_nan() {
        return None;
    }
    Some((a / na, v[6] / na))
}

/// `min_u max_i <w_i, u>` over unit `u` by sampling 20,000 random directions
/// and refining the best 16 by a random local search with shrinking steps,
/// then polishing: the minimum sits where 6 wrenches are active, so among the
/// 12 wrenches most active at the best direction, every 6 define a candidate
/// `u` (`<w_i, u> = 1` for those 6), kept when no wrench exceeds 1 there.
/// Every value is that of a real direction, so the result converges to the
/// minimum from above. For a full-dimensional hull containing the origin this
/// is epsilon. Clamped at 0 (origin outside or on the boundary).
pub fn epsilon_by_direction_search(points: &[W], seed: u64) -> f64 {
    let mut rng = seeded_rng(seed);
    let support = |u: &[f64; 6]| {
        let nu = norm(u);
        points
            .iter()
            .map(|w| w.iter().zip(u).map(|(a, b)| a * b).sum::<f64>() / nu)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut gaussian = move || -> [f64; 6] {
        // Box-Muller, one coordinate per pair of uniforms.
        std::array::from_fn(|_| {
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
    };
    let mut starts: Vec<(f64, [f64; 6])> = (0..20_000)
        .map(|_| {
            let u = gaussian();
            (support(&u), u)
        })
        .collect();
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = f64::INFINITY;
    for &(mut value, mut u) in starts.iter().take(16) {
        let mut step = 0.2;
        let mut failures = 0;
        while step > 1e-10 {
            let g = gaussian();
            let nu = norm(&u);
            let candidate: [f64; 6] = std::array::from_fn(|k| u[k] / nu + step * g[k]);
            let v = support(&candidate);
            if v < value {
                value = v;
                u = candidate;
                failures = 0;
            } else {
                failures += 1;
                if failures == 100 {
                    step *= 0.5;
                    failures = 0;
                }
            }
        }
        if value > 0.0 {
            value = value.min(polish(points, &u));
        }
        best = best.min(value);
    }
    best.max(0.0)
}

/// The least support value over directions through 6 of the 12 wrenches most
/// active at `u` (see [`epsilon_by_direction_search`]).
fn polish(points: &[W], u: &[f64; 6]) -> f64 {
    let mut order: Vec<usize> = (0..points.len()).collect();
    let dot = |w: &W, v: &[f64]| w.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
    order.sort_by(|&i, &j| dot(&points[j], u).total_cmp(&dot(&points[i], u)));
    order.truncate(12);
    let k = order.len();
    let mut best = f64::INFINITY;
    for mask in 0u32..(1 << k) {
        if mask.count_ones() != 6 {
            continue;
        }
        let rows: Vec<usize> = (0..k)
            .filter(|b| mask >> b & 1 == 1)
            .map(|b| order[b])
            .collect();
        let m = Matrix6::from_fn(|i, j| points[rows[i]][j]);
        let Some(x) = m.lu().solve(&Vector6::repeat(1.0)) else {
            continue;
        };
        let supported = points.iter().all(|w| dot(w, x.as_slice()) <= 1.0 + 1e-9);
        if supported && x.norm().is_finite() && x.norm() > 0.0 {
            best = best.min(1.0 / x.norm());
        }
    }
    best
}
