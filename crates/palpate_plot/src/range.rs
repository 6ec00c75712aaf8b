//! Axis ranges: a [`Range`], the automatic range of some data (padded), and
//! round tick steps.

/// A closed range of an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end (`> lo`).
    pub hi: f64,
}

impl Range {
    /// Finite, with `lo < hi`.
    pub(crate) fn is_valid(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && self.lo < self.hi
    }

    /// `[lo, hi]` widened by 5% each side; a point gets a unit span,
    /// nothing (infinite bounds) `[0, 1]`.
    pub(crate) fn padded(lo: f64, hi: f64) -> Self {
        if !(lo.is_finite() && hi.is_finite()) {
            return Self { lo: 0.0, hi: 1.0 };
        }
        let span = hi - lo;
        if span <= f64::EPSILON * lo.abs().max(1.0) {
            return Self {
                lo: lo - 0.5,
                hi: hi + 0.5,
            };
        }
        Self {
            lo: lo - 0.05 * span,
            hi: hi + 0.05 * span,
        }
    }

    /// The range of `width` around the same centre.
    pub(crate) fn widened_to(self, width: f64) -> Self {
        let (c, half) = ((self.lo + self.hi) / 2.0, width / 2.0);
        Self {
            lo: c - half,
            hi: c + half,
        }
    }

    /// A round tick step giving about five ticks, and the decimals it needs.
    pub(crate) fn tick_step(self) -> (f64, usize) {
        let raw = (self.hi - self.lo) / 5.0;
        let magnitude = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * magnitude)
            .find(|&s| s >= raw)
            .unwrap_or(10.0 * magnitude);
        let decimals = (-step.log10().floor()).max(0.0) as usize;
        (step, decimals)
    }

    /// The multiples of `step` within the range.
    pub(crate) fn ticks(self, step: f64) -> Vec<f64> {
        let first = (self.lo / step).ceil() as i64;
        let last = (self.hi / step).floor() as i64;
        (first..=last).map(|k| k as f64 * step).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_within_the_range() {
        let r = Range { lo: 0.03, hi: 0.91 };
        let (step, decimals) = r.tick_step();
        assert_eq!((step, decimals), (0.2, 1));
        assert_eq!(r.ticks(step).len(), 4);
        let r = Range {
            lo: -120.0,
            hi: 480.0,
        };
        assert_eq!(r.tick_step(), (200.0, 0));
    }

    #[test]
    fn padding_handles_a_point_and_nothing() {
        assert_eq!(Range::padded(2.0, 2.0), Range { lo: 1.5, hi: 2.5 });
        assert_eq!(
            Range::padded(f64::INFINITY, f64::NEG_INFINITY),
            Range { lo: 0.0, hi: 1.0 }
        );
        assert_eq!(Range::padded(0.0, 10.0), Range { lo: -0.5, hi: 10.5 });
        assert!(!Range { lo: 1.0, hi: 1.0 }.is_valid());
        assert_eq!(
            Range { lo: 0.0, hi: 2.0 }.widened_to(4.0),
            Range { lo: -1.0, hi: 3.0 }
        );
    }
}
