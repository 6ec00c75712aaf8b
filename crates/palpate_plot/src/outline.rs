//! The convex outline of points on a plane: what an object or a hand looks
//! like from above, drawn as a [`crate::Mark::Polygons`].

/// The convex hull of the finite `points`, counter-clockwise from the
/// lowest-leftmost vertex, with no repeated or collinear vertex (Andrew's
/// monotone chain). Fewer than three distinct points give those points.
#[must_use]
pub fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut sorted: Vec<[f64; 2]> = points
        .iter()
        .copied()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .collect();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    // Twice the signed area of (o, a, b): positive for a left turn.
    let turn = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(sorted.len() + 1);
    // Pushes `p`, first dropping the vertices that would not turn left;
    // those at indices below `keep` stay.
    let push = |hull: &mut Vec<[f64; 2]>, keep: usize, p: [f64; 2]| {
        while hull.len() >= keep + 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    };
    // The lower chain left to right, then the upper chain back from the
    // rightmost vertex (which both share).
    for &p in &sorted {
        push(&mut hull, 0, p);
    }
    let keep = hull.len() - 1;
    for &p in sorted.iter().rev().skip(1) {
        push(&mut hull, keep, p);
    }
    // The upper chain ends at the first vertex.
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_with_inner_and_edge_points_gives_its_corners() {
        let points = [
            [1.0, 1.0],
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [2.0, 2.0],
            [0.0, 2.0],
            [0.5, 1.5],
            [2.0, 2.0],
            [f64::NAN, 9.0],
        ];
        assert_eq!(
            convex_hull(&points),
            vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
        );
    }

    #[test]
    fn degenerate_inputs_give_what_they_have() {
        assert!(convex_hull(&[]).is_empty());
        assert_eq!(convex_hull(&[[1.0, 1.0], [1.0, 1.0]]), vec![[1.0, 1.0]]);
        let line = convex_hull(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]);
        assert_eq!(line, vec![[0.0, 0.0], [2.0, 2.0]]);
    }

    #[test]
    fn every_point_lies_inside_the_hull() {
        // A deterministic cloud on a spiral.
        let points: Vec<[f64; 2]> = (0..200)
            .map(|k| {
                let t = f64::from(k) * 0.37;
                let r = 1.0 + 0.5 * (t * 1.7).sin();
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        let hull = convex_hull(&points);
        assert!(hull.len() >= 3);
        for p in &points {
            for (a, b) in hull.iter().zip(hull.iter().cycle().skip(1)) {
                let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
                assert!(cross >= -1e-12, "{p:?} outside edge {a:?}-{b:?}");
            }
        }
    }
}
