//! The table plane seen from above: where a pose puts the object's centroid
//! and its outline (the hull of its convex hull's projected vertices), the
//! hand's outline at a goal, the one frame shared by every panel of a
//! figure, and a particle's opacity by its weight.

use palpate_plot::Range;
use palpate_plot::outline::convex_hull;

use crate::trace::{IterationTrace, TracePose, TrialTrace};

/// Margin around what a map frames (m).
const MAP_MARGIN_M: f64 = 0.02;
/// Opacity of the lightest particle of a sample whose weights differ.
const LIGHTEST: f64 = 0.08;
/// Opacity of every particle of a sample whose weights are all equal.
const EQUAL_WEIGHTS: f64 = 0.5;

/// A point's world x, y.
fn plane(p: [f64; 3]) -> [f64; 2] {
    [p[0], p[1]]
}

/// The object's centroid at `pose`, on the table plane.
pub(crate) fn centre(trace: &TrialTrace, pose: &TracePose) -> [f64; 2] {
    let c = pose.pose() * nalgebra::Point3::from(trace.object_centroid);
    [c.x, c.y]
}

/// The object's outline at `pose` on the table plane: the convex hull of
/// its hull's vertices, projected. Empty when the trace holds no hull.
pub(crate) fn object_outline(trace: &TrialTrace, pose: &TracePose) -> Vec<[f64; 2]> {
    let pose = pose.pose();
    let projected: Vec<[f64; 2]> = trace
        .object_hull
        .iter()
        .map(|v| {
            let p = pose * nalgebra::Point3::from(*v);
            [p.x, p.y]
        })
        .collect();
    convex_hull(&projected)
}

/// The hand's outline at the iteration's goal on the table plane, one
/// convex outline per link; empty when nothing was planned.
pub(crate) fn hand_outline(it: &IterationTrace) -> Vec<Vec<[f64; 2]>> {
    it.hand_at_goal
        .iter()
        .map(|link| {
            let projected: Vec<[f64; 2]> = link.iter().copied().map(plane).collect();
            convex_hull(&projected)
        })
        .collect()
}

/// The pose the iteration's plan went to, when it was one of the
/// hypotheses.
pub(crate) fn goal_pose(it: &IterationTrace) -> Option<&TracePose> {
    it.goal_hypothesis
        .and_then(|g| g.checked_sub(1))
        .and_then(|g| it.hypotheses.get(g))
}

/// One frame for every panel of a figure: the particles (before and
/// after), the hypotheses, the truth, the contacts, and the object's and
/// the hand's outlines of every iteration drawn, with a margin; the paths
/// are clipped to it.
pub(crate) fn shared_frame<'a>(
    trace: &TrialTrace,
    iterations: impl Iterator<Item = &'a IterationTrace>,
) -> (Range, Range) {
    let mut points: Vec<[f64; 2]> = Vec::new();
    if let Some(scoring) = &trace.scoring {
        points.push(centre(trace, &scoring.true_pose));
        points.extend(object_outline(trace, &scoring.true_pose));
    }
    for it in iterations {
        let poses = it
            .particles_before
            .poses
            .iter()
            .chain(it.particles_after.iter().flat_map(|s| &s.poses))
            .chain(&it.hypotheses);
        points.extend(poses.map(|p| centre(trace, p)));
        points.extend(goal_pose(it).map_or_else(Vec::new, |g| object_outline(trace, g)));
        points.extend(hand_outline(it).into_iter().flatten());
        points.extend(it.contacts.iter().map(|c| plane(c.point)));
    }
    points.retain(|p| p[0].is_finite() && p[1].is_finite());
    let bound = |axis: usize| {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[axis]), h.max(p[axis]))
            });
        if lo.is_finite() {
            Range {
                lo: lo - MAP_MARGIN_M,
                hi: hi + MAP_MARGIN_M,
            }
        } else {
            Range { lo: 0.0, hi: 1.0 }
        }
    };
    (bound(0), bound(1))
}

/// Each weight's opacity, scaled to the sample's own range: the lightest
/// particle at [`LIGHTEST`], the heaviest opaque; all at [`EQUAL_WEIGHTS`]
/// when the weights are equal (a resampled belief), so that opacity never
/// suggests a difference the weights do not have.
pub(crate) fn opacity_by_weight(weights: &[f64]) -> Vec<f64> {
    let finite = weights.iter().copied().filter(|w| w.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    let span = hi - lo;
    if span.is_nan() || span <= 1e-9 * hi.abs() {
        return vec![EQUAL_WEIGHTS; weights.len()];
    }
    weights
        .iter()
        .map(|w| LIGHTEST + (1.0 - LIGHTEST) * ((w - lo) / span).clamp(0.0, 1.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opacity_spans_the_weights_own_range() {
        let alpha = opacity_by_weight(&[1e-6, 2e-6, 3e-6]);
        assert!((alpha[0] - LIGHTEST).abs() < 1e-12);
        assert!((alpha[1] - (LIGHTEST + 1.0) / 2.0).abs() < 1e-12);
        assert!((alpha[2] - 1.0).abs() < 1e-12);
        assert_eq!(opacity_by_weight(&[1e-4; 3]), vec![EQUAL_WEIGHTS; 3]);
        assert!(opacity_by_weight(&[]).is_empty());
    }
}
