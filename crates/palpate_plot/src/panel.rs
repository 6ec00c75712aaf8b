//! One chart: a title, axes with ticks and labels, and its layers drawn
//! (clipped) inside the plot area, on ranges given or taken from the data.

use std::fmt::Write as _;

use crate::frame::Frame;
use crate::layer::Layer;
use crate::marks::draw_layer;
use crate::range::Range;
use crate::svg::escape;

/// One chart: axes, ticks, labels and its layers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Above the chart.
    pub title: String,
    /// Under the x axis.
    pub x_label: String,
    /// Beside the y axis.
    pub y_label: String,
    /// The x range (automatic from the data when `None`).
    pub x_range: Option<Range>,
    /// The y range (automatic from the data when `None`).
    pub y_range: Option<Range>,
    /// One unit along x is as long as one along y (a map).
    pub equal_aspect: bool,
    /// Drawn in order, the first underneath.
    pub layers: Vec<Layer>,
}

/// Margins of a panel's plot area (px): left, right, top, bottom.
const MARGIN: [f64; 4] = [58.0, 14.0, 28.0, 42.0];

/// Where a panel lies on the page (px) and its number (for its clip path).
pub(crate) struct Slot {
    pub index: usize,
    pub x0: f64,
    pub y0: f64,
    pub width: f64,
    pub height: f64,
}

impl Panel {
    /// The ranges drawn in a plot area of `width` x `height` px.
    fn ranges(&self, width: f64, height: f64) -> (Range, Range) {
        let points: Vec<[f64; 2]> = self.layers.iter().flat_map(Layer::extent).collect();
        let auto = |axis: usize| {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p[axis]), h.max(p[axis]))
                });
            Range::padded(lo, hi)
        };
        let x = self
            .x_range
            .filter(Range::is_valid)
            .unwrap_or_else(|| auto(0));
        let y = self
            .y_range
            .filter(Range::is_valid)
            .unwrap_or_else(|| auto(1));
        if !self.equal_aspect {
            return (x, y);
        }
        // Widen the narrower range about its centre so that a unit has one
        // length in pixels along both axes.
        let per_px = ((x.hi - x.lo) / width).max((y.hi - y.lo) / height);
        (x.widened_to(per_px * width), y.widened_to(per_px * height))
    }

    /// Writes the panel as a `<g class="panel" data-title=... data-x-range=
    /// "lo hi" data-y-range="lo hi">` (the ranges drawn) in `slot`.
    pub(crate) fn render(&self, svg: &mut String, slot: &Slot) {
        let [ml, mr, mt, mb] = MARGIN;
        let (width, height) = (slot.width - ml - mr, slot.height - mt - mb);
        let (x, y) = self.ranges(width, height);
        let frame = Frame {
            x,
            y,
            left: slot.x0 + ml,
            top: slot.y0 + mt,
            width,
            height,
        };
        let title = escape(&self.title);
        let _ = writeln!(
            svg,
            r#"<g class="panel" data-title="{title}" data-x-range="{} {}" data-y-range="{} {}">"#,
            x.lo, x.hi, y.lo, y.hi
        );
        let _ = writeln!(
            svg,
            r#"<text class="panel-title" x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12">{title}</text>"#,
            frame.left + width / 2.0,
            slot.y0 + 17.0,
        );
        let index = slot.index;
        let _ = writeln!(
            svg,
            r#"<clipPath id="clip-{index}"><rect x="{:.1}" y="{:.1}" width="{width:.1}" height="{height:.1}"/></clipPath>"#,
            frame.left, frame.top
        );
        self.axes(svg, &frame, slot);
        let _ = writeln!(svg, r#"<g clip-path="url(#clip-{index})">"#);
        for layer in &self.layers {
            draw_layer(svg, layer, &frame);
        }
        svg.push_str("</g>\n");
        let _ = writeln!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="{width:.1}" height="{height:.1}" fill="none" stroke="black"/>"#,
            frame.left, frame.top
        );
        svg.push_str("</g>\n");
    }

    fn axes(&self, svg: &mut String, frame: &Frame, slot: &Slot) {
        let bottom = frame.top + frame.height;
        let (step, decimals) = frame.x.tick_step();
        for t in frame.x.ticks(step) {
            let (px, _) = frame.px([t, frame.y.lo]);
            let _ = writeln!(
                svg,
                r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{bottom:.1}" stroke="#e4e4e4"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{t:.decimals$}</text>"##,
                frame.top,
                bottom + 14.0
            );
        }
        let (step, decimals) = frame.y.tick_step();
        for t in frame.y.ticks(step) {
            let (_, py) = frame.px([frame.x.lo, t]);
            let _ = writeln!(
                svg,
                r##"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end">{t:.decimals$}</text>"##,
                frame.left,
                frame.left + frame.width,
                frame.left - 4.0,
                py + 4.0
            );
        }
        let _ = writeln!(
            svg,
            r#"<text class="x-label" x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            frame.left + frame.width / 2.0,
            slot.y0 + slot.height - 8.0,
            escape(&self.x_label)
        );
        let (lx, ly) = (slot.x0 + 13.0, frame.top + frame.height / 2.0);
        let _ = writeln!(
            svg,
            r#"<text class="y-label" x="{lx:.1}" y="{ly:.1}" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"#,
            escape(&self.y_label)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layer::{Mark, Shape};

    fn dots(points: Vec<[f64; 2]>) -> Layer {
        Layer::new(
            "dots",
            "red",
            Mark::Points {
                points,
                radius: 1.0,
                shape: Shape::Circle,
                opacity: Vec::new(),
            },
        )
    }

    #[test]
    fn equal_aspect_widens_the_narrower_range() {
        let panel = Panel {
            layers: vec![dots(vec![[0.0, 0.0], [2.0, 1.0]])],
            x_range: Some(Range { lo: 0.0, hi: 2.0 }),
            y_range: Some(Range { lo: 0.0, hi: 1.0 }),
            equal_aspect: true,
            ..Panel::default()
        };
        let (x, y) = panel.ranges(200.0, 200.0);
        assert_eq!(
            (x, y),
            (Range { lo: 0.0, hi: 2.0 }, Range { lo: -0.5, hi: 1.5 })
        );
    }

    #[test]
    fn given_ranges_are_kept_and_others_follow_the_data() {
        let panel = Panel {
            layers: vec![dots(vec![[0.0, 0.0], [10.0, 20.0]])],
            x_range: Some(Range { lo: -1.0, hi: 1.0 }),
            ..Panel::default()
        };
        let (x, y) = panel.ranges(100.0, 100.0);
        assert_eq!(
            (x, y),
            (Range { lo: -1.0, hi: 1.0 }, Range { lo: -1.0, hi: 21.0 })
        );
    }
}
