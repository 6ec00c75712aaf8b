//! What a figure draws: a [`Layer`] is one colour, one legend entry and one
//! [`Mark`] (points, a line, segments, an outline, a band or bars), with
//! how many marks it draws and the points it covers (for automatic ranges).

/// The shape of a point mark.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A filled disc.
    Circle,
    /// A diagonal cross.
    Cross,
    /// A filled square.
    Square,
    /// A ring (an unfilled circle).
    Ring,
}

/// One bar of a histogram: `[lo, hi]` along x, `0..height` along y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    /// Left edge.
    pub lo: f64,
    /// Right edge.
    pub hi: f64,
    /// Height.
    pub height: f64,
}

impl Bar {
    pub(crate) fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && self.height.is_finite()
    }
}

/// What a layer draws.
#[derive(Debug, Clone, PartialEq)]
pub enum Mark {
    /// One mark per point; `opacity` is per point (empty: all opaque).
    Points {
        /// The points.
        points: Vec<[f64; 2]>,
        /// Radius (px).
        radius: f64,
        /// The mark.
        shape: Shape,
        /// Opacity of each point in `[0, 1]`, or empty.
        opacity: Vec<f64>,
    },
    /// A polyline through the points (a break at each non-finite point).
    Line {
        /// The points, in order.
        points: Vec<[f64; 2]>,
        /// Stroke width (px).
        width: f64,
        /// Dashed rather than solid.
        dashed: bool,
    },
    /// Separate straight segments, each with an arrow head when `arrows`;
    /// `opacity` is per segment (empty: all opaque).
    Segments {
        /// The segments, from and to.
        segments: Vec<[[f64; 2]; 2]>,
        /// Stroke width (px).
        width: f64,
        /// An arrow head at each segment's end.
        arrows: bool,
        /// Opacity of each segment in `[0, 1]`, or empty.
        opacity: Vec<f64>,
    },
    /// Closed outlines, each through its vertices (an object's silhouette,
    /// a hand's links), filled at `fill_opacity` (0: not filled);
    /// non-finite vertices are left out.
    Polygons {
        /// Each outline's vertices, in order around it.
        outlines: Vec<Vec<[f64; 2]>>,
        /// Stroke width (px).
        width: f64,
        /// Dashed rather than solid.
        dashed: bool,
        /// Opacity of the fill in `[0, 1]`.
        fill_opacity: f64,
    },
    /// The region between `lo` and `hi` over `x` (a confidence band).
    Band {
        /// Abscissae, increasing.
        x: Vec<f64>,
        /// Lower edge at each `x`.
        lo: Vec<f64>,
        /// Upper edge at each `x`.
        hi: Vec<f64>,
    },
    /// Bars from zero (a histogram), drawn half transparent so that
    /// layers overlap readably.
    Bars {
        /// The bars.
        bars: Vec<Bar>,
    },
}

/// A set of marks of one colour, with its legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Its legend entry (none when empty).
    pub label: String,
    /// An SVG colour (`#1f77b4`, `black`).
    pub colour: String,
    /// What it draws.
    pub mark: Mark,
}

pub(crate) fn finite(p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

impl Layer {
    /// A layer.
    #[must_use]
    pub fn new(label: impl Into<String>, colour: impl Into<String>, mark: Mark) -> Self {
        Self {
            label: label.into(),
            colour: colour.into(),
            mark,
        }
    }

    /// The marks it draws: points, segments, outlines (with a finite
    /// vertex), bars, or the band's and the line's finite vertices.
    #[must_use]
    pub fn count(&self) -> usize {
        match &self.mark {
            Mark::Points { points, .. } | Mark::Line { points, .. } => {
                points.iter().filter(|p| finite(p)).count()
            }
            Mark::Polygons { outlines, .. } => {
                outlines.iter().filter(|o| o.iter().any(finite)).count()
            }
            Mark::Segments { segments, .. } => segments
                .iter()
                .filter(|[a, b]| finite(a) && finite(b))
                .count(),
            Mark::Band { x, lo, hi } => band_vertices(x, lo, hi).len() / 2,
            Mark::Bars { bars } => bars.iter().filter(|b| b.is_finite()).count(),
        }
    }

    /// Every finite point it covers, for the automatic ranges.
    pub(crate) fn extent(&self) -> Vec<[f64; 2]> {
        let mut out: Vec<[f64; 2]> = match &self.mark {
            Mark::Points { points, .. } | Mark::Line { points, .. } => points.clone(),
            Mark::Polygons { outlines, .. } => outlines.iter().flatten().copied().collect(),
            Mark::Segments { segments, .. } => segments.iter().flatten().copied().collect(),
            Mark::Band { x, lo, hi } => band_vertices(x, lo, hi),
            Mark::Bars { bars } => bars
                .iter()
                .filter(|b| b.is_finite())
                .flat_map(|b| [[b.lo, 0.0], [b.hi, b.height]])
                .collect(),
        };
        out.retain(finite);
        out
    }
}

/// The band's polygon: the upper edge forwards, the lower edge backwards,
/// over the abscissae where all three values are finite.
pub(crate) fn band_vertices(x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<[f64; 2]> {
    let kept: Vec<(f64, f64, f64)> = x
        .iter()
        .zip(lo)
        .zip(hi)
        .map(|((&x, &l), &h)| (x, l, h))
        .filter(|(x, l, h)| x.is_finite() && l.is_finite() && h.is_finite())
        .collect();
    kept.iter()
        .map(|&(x, _, h)| [x, h])
        .chain(kept.iter().rev().map(|&(x, l, _)| [x, l]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_extents_skip_non_finite_values() {
        let outline = Layer::new(
            "outline",
            "black",
            Mark::Polygons {
                outlines: vec![
                    vec![[0.0, 0.0], [1.0, 0.0], [f64::NAN, 2.0], [0.0, 1.0]],
                    vec![[f64::NAN, 0.0]],
                ],
                width: 1.0,
                dashed: false,
                fill_opacity: 0.0,
            },
        );
        assert_eq!(outline.count(), 1);
        assert_eq!(outline.extent().len(), 3);
        let band = Layer::new(
            "",
            "red",
            Mark::Band {
                x: vec![0.0, 1.0, 2.0],
                lo: vec![0.0, f64::INFINITY, 1.0],
                hi: vec![1.0, 1.5, 2.0],
            },
        );
        assert_eq!(band.count(), 2);
        assert_eq!(
            band.extent(),
            vec![[0.0, 1.0], [2.0, 2.0], [2.0, 1.0], [0.0, 0.0]]
        );
    }
}
