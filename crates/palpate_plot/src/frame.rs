//! A plot area: maps data coordinates to the SVG's pixels.

use crate::range::Range;

/// The data ranges of a plot area and where it lies on the page (px).
pub(crate) struct Frame {
    pub x: Range,
    pub y: Range,
    pub left: f64,
    pub top: f64,
    pub width: f64,
    pub height: f64,
}

impl Frame {
    /// The pixel of a data point (y grows downwards on the page).
    pub fn px(&self, p: [f64; 2]) -> (f64, f64) {
        (
            self.left + (p[0] - self.x.lo) / (self.x.hi - self.x.lo) * self.width,
            self.top + self.height - (p[1] - self.y.lo) / (self.y.hi - self.y.lo) * self.height,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_map_to_the_area_s_corners() {
        let frame = Frame {
            x: Range { lo: 0.0, hi: 2.0 },
            y: Range { lo: -1.0, hi: 1.0 },
            left: 10.0,
            top: 20.0,
            width: 100.0,
            height: 50.0,
        };
        assert_eq!(frame.px([0.0, -1.0]), (10.0, 70.0));
        assert_eq!(frame.px([2.0, 1.0]), (110.0, 20.0));
    }
}
