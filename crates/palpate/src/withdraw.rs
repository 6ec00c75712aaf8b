//! The withdrawal after an unexpected observation, as a joint path the
//! testbed executes: back along the configurations the approach traversed,
//! to the start ([`WithdrawPolicy::Start`], the paper's) or over the
//! approach's last [`RETREAT_FRACTION`] of executed time only
//! ([`WithdrawPolicy::Retreat`]); [`WithdrawPolicy::Retarget`] goes back to
//! the start when it does not re-target. docs/information.md, "Withdraw
//! policies", says why.

use palpate_geometry::math::Real;

use crate::records::WithdrawPolicy;

/// The part of the approach's executed trajectory time that
/// [`WithdrawPolicy::Retreat`] undoes. A fraction of the approach's own
/// time rather than a fixed distance: it scales with how far the approach
/// went, so a touch early on a short approach does not send the robot back
/// past its start, and it always lands on a configuration the approach
/// passed (collision-free then, under the belief it was planned with).
/// 30% is the last part of the motion, where the hand nears the object;
/// it was not tuned.
pub const RETREAT_FRACTION: Real = 0.3;

/// How far (rad, any joint) the withdrawal path may leave the traversed
/// configurations when they are thinned to a few waypoints. The trajectory
/// stops at every waypoint (rest-to-rest), so the trace's hundreds of
/// configurations, 10 ms apart, would make the withdrawal crawl; the trace
/// also carries the PD law's tracking lag, and at 0.01 rad the thinned path
/// kept about 30 waypoints and took 1.7 times the approach's time, at
/// 0.02 rad about 20 and 1.35 times (one reduced trial).
pub const PATH_TOLERANCE_RAD: Real = 0.02;

/// How close (rad, every joint) the executed withdrawal must end to its
/// target to count as arrived; otherwise the robot is set there. A finger
/// joint still lagged its target by 0.025 rad when a withdrawal's
/// trajectory ended (the PD law settling); 0.03 rad stays inside the
/// testbed's 0.05 rad check of a trajectory's first waypoint, so the next
/// plan, which starts at the target, can be executed.
pub const ARRIVAL_TOLERANCE_RAD: Real = 0.03;

/// The withdrawal path for `policy` from `current` (the measured
/// configuration, the hand already re-opened) back along `traversed` (the
/// approach's `(trajectory time, q)`, in time order, its first the
/// approach's start), ending at the target: `start` for
/// [`WithdrawPolicy::Start`], the configuration the approach passed at
/// `(1 - RETREAT_FRACTION)` of its executed time for
/// [`WithdrawPolicy::Retreat`]. Returns the path (at least two states) and
/// its target.
///
/// # Panics
/// If `traversed` is empty (an execution always records its start).
#[must_use]
pub fn path_back(
    traversed: &[(Real, Vec<Real>)],
    policy: WithdrawPolicy,
    current: &[Real],
    start: &[Real],
) -> (Vec<Vec<Real>>, Vec<Real>) {
    assert!(!traversed.is_empty(), "an execution records its start");
    let t_stop = traversed.last().map_or(0.0, |(t, _)| *t);
    let (kept, target): (Vec<Vec<Real>>, Vec<Real>) = match policy {
        // `teleport` never asks for a path (the trial sets the robot on the
        // start); were it asked, the path would be `start`'s. `retarget`
        // asks for one when it does not re-target: back to the start.
        WithdrawPolicy::Teleport | WithdrawPolicy::Start | WithdrawPolicy::Retarget => (
            traversed.iter().map(|(_, q)| q.clone()).collect(),
            start.to_vec(),
        ),
        WithdrawPolicy::Retreat => {
            let t_cut = (1.0 - RETREAT_FRACTION) * t_stop;
            let target = configuration_at(traversed, t_cut);
            let mut kept = vec![target.clone()];
            kept.extend(
                traversed
                    .iter()
                    .filter(|(t, _)| *t > t_cut)
                    .map(|(_, q)| q.clone()),
            );
            (kept, target)
        }
    };
    // Reversed: from where the robot is back to the target. The approach's
    // own start and stop are replaced by the target and the measured
    // configuration, which they are within the testbed's tracking error of.
    let mut path: Vec<Vec<Real>> = kept.into_iter().rev().collect();
    path[0] = current.to_vec();
    path.push(target.clone());
    (thin(&path, PATH_TOLERANCE_RAD), target)
}

/// Whether `reached` is within [`ARRIVAL_TOLERANCE_RAD`] of `target` at
/// every joint.
#[must_use]
pub fn arrived(reached: &[Real], target: &[Real]) -> bool {
    reached
        .iter()
        .zip(target)
        .all(|(a, b)| (a - b).abs() <= ARRIVAL_TOLERANCE_RAD)
}

/// The configuration of `traversed` at time `t`, linear between records.
fn configuration_at(traversed: &[(Real, Vec<Real>)], t: Real) -> Vec<Real> {
    let after = traversed.iter().position(|(ti, _)| *ti >= t);
    match after {
        None => traversed.last().map(|(_, q)| q.clone()).unwrap_or_default(),
        Some(0) => traversed[0].1.clone(),
        Some(k) => {
            let ((t0, a), (t1, b)) = (&traversed[k - 1], &traversed[k]);
            let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
            a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
        }
    }
}

/// `path` thinned to the states without which a straight segment would
/// leave it by more than `tolerance` at some joint (Douglas-Peucker with
/// the largest per-joint deviation); the ends are kept.
fn thin(path: &[Vec<Real>], tolerance: Real) -> Vec<Vec<Real>> {
    let mut keep = vec![false; path.len()];
    keep[0] = true;
    keep[path.len() - 1] = true;
    let mut spans = vec![(0, path.len() - 1)];
    while let Some((i, j)) = spans.pop() {
        let (a, b) = (&path[i], &path[j]);
        let worst = (i + 1..j)
            .map(|k| (k, deviation(&path[k], a, b)))
            .max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((k, d)) = worst
            && d > tolerance
        {
            keep[k] = true;
            spans.push((i, k));
            spans.push((k, j));
        }
    }
    path.iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(q, _)| q.clone())
        .collect()
}

/// The largest per-joint distance from `q` to its closest point on the
/// segment `a`-`b` (closest in the Euclidean joint metric).
fn deviation(q: &[Real], a: &[Real], b: &[Real]) -> Real {
    let ab: Real = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum();
    let s = if ab > 0.0 {
        let aq: Real = a
            .iter()
            .zip(b)
            .zip(q)
            .map(|((x, y), z)| (y - x) * (z - x))
            .sum();
        (aq / ab).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a.iter()
        .zip(b)
        .zip(q)
        .map(|((x, y), z)| (x + s * (y - x) - z).abs())
        .fold(0.0, Real::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight approach from 0 to 1 on one joint, then 0 to 1 on the
    /// other, recorded every 0.1 s.
    fn l_shaped() -> Vec<(Real, Vec<Real>)> {
        (0..=20)
            .map(|k| {
                let t = Real::from(k) * 0.1;
                let q = if k <= 10 {
                    vec![Real::from(k) * 0.1, 0.0]
                } else {
                    vec![1.0, Real::from(k - 10) * 0.1]
                };
                (t, q)
            })
            .collect()
    }

    #[test]
    fn start_goes_back_through_the_corner_only() {
        let traversed = l_shaped();
        let current = vec![1.001, 1.0];
        let (path, target) = path_back(&traversed, WithdrawPolicy::Start, &current, &[0.0, 0.0]);
        assert_eq!(target, vec![0.0, 0.0]);
        assert_eq!(path, vec![current, vec![1.0, 0.0], vec![0.0, 0.0]]);
    }

    #[test]
    fn retreat_undoes_the_last_part_of_the_time() {
        let traversed = l_shaped();
        let current = vec![1.0, 1.0];
        let (path, target) = path_back(&traversed, WithdrawPolicy::Retreat, &current, &[0.0, 0.0]);
        // 70% of 2 s is 1.4 s: 0.4 along the second joint.
        assert!((target[0] - 1.0).abs() < 1e-12 && (target[1] - 0.4).abs() < 1e-12);
        assert_eq!(path.len(), 2, "{path:?}");
        assert_eq!(path[0], current);
        assert_eq!(path[1], target);
    }

    #[test]
    fn arrival_is_within_the_tolerance_at_every_joint() {
        let (inside, outside) = (ARRIVAL_TOLERANCE_RAD * 0.9, ARRIVAL_TOLERANCE_RAD * 1.1);
        assert!(arrived(&[-inside, inside], &[0.0, 0.0]));
        assert!(!arrived(&[0.0, outside], &[0.0, 0.0]));
        assert!(!arrived(&[-outside, 0.0], &[0.0, 0.0]));
    }
}
