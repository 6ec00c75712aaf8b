//! Figures as plain SVG text, with no system library and no dependency: a
//! [`Figure`] is a grid of [`Panel`]s, each with linear axes, ticks, a
//! legend and [`Layer`]s of points, lines, segments, bands or bars.
//!
//! Text is left to the SVG viewer (`<text>` elements in a generic
//! sans-serif font), so nothing here measures glyphs: no font library, no
//! fontconfig. The output is meant to be read back by tests as well as by
//! eyes: each panel is a `<g class="panel" data-title="...">`, each layer a
//! `<g class="layer" data-label="..." data-count="N">` holding its `N`
//! drawn marks (non-finite values are skipped and not counted).

use std::fmt::Write as _;

/// A closed range of an axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end (`> lo`).
    pub hi: f64,
}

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
    /// Separate straight segments, each with an arrow head when `arrows`.
    Segments {
        /// The segments, from and to.
        segments: Vec<[[f64; 2]; 2]>,
        /// Stroke width (px).
        width: f64,
        /// An arrow head at each segment's end.
        arrows: bool,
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

    /// The marks it draws: points, segments, bars, or the band's and the
    /// line's finite vertices.
    #[must_use]
    pub fn count(&self) -> usize {
        let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
        match &self.mark {
            Mark::Points { points, .. } | Mark::Line { points, .. } => {
                points.iter().filter(|p| finite(p)).count()
            }
            Mark::Segments { segments, .. } => segments
                .iter()
                .filter(|[a, b]| finite(a) && finite(b))
                .count(),
            Mark::Band { x, lo, hi } => band_vertices(x, lo, hi).len() / 2,
            Mark::Bars { bars } => bars.iter().filter(|b| bar_finite(b)).count(),
        }
    }

    /// Every finite point it covers, for the automatic ranges.
    fn extent(&self) -> Vec<[f64; 2]> {
        let mut out: Vec<[f64; 2]> = match &self.mark {
            Mark::Points { points, .. } | Mark::Line { points, .. } => points.clone(),
            Mark::Segments { segments, .. } => segments.iter().flatten().copied().collect(),
            Mark::Band { x, lo, hi } => band_vertices(x, lo, hi),
            Mark::Bars { bars } => bars
                .iter()
                .filter(|b| bar_finite(b))
                .flat_map(|b| [[b.lo, 0.0], [b.hi, b.height]])
                .collect(),
        };
        out.retain(|p| p[0].is_finite() && p[1].is_finite());
        out
    }
}

fn bar_finite(b: &Bar) -> bool {
    b.lo.is_finite() && b.hi.is_finite() && b.height.is_finite()
}

/// The band's polygon: the upper edge forwards, the lower edge backwards,
/// over the abscissae where all three values are finite.
fn band_vertices(x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<[f64; 2]> {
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

/// One chart: axes, ticks, labels, a legend and its layers.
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

/// A grid of panels, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Above the grid (none when empty).
    pub title: String,
    /// Panels per row (at least 1).
    pub columns: usize,
    /// Width of one panel (px).
    pub panel_width: f64,
    /// Height of one panel (px).
    pub panel_height: f64,
    /// One legend for the whole figure, in a row under its title (every
    /// distinct label and colour of its panels), instead of one per panel.
    pub shared_legend: bool,
    /// The panels.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// A figure of `columns` panels per row, each 420 x 360 px.
    #[must_use]
    pub fn new(title: impl Into<String>, columns: usize) -> Self {
        Self {
            title: title.into(),
            columns: columns.max(1),
            panel_width: 420.0,
            panel_height: 360.0,
            shared_legend: false,
            panels: Vec::new(),
        }
    }

    /// Every distinct (label, colour) of the panels' layers, in order of
    /// appearance, empty labels left out.
    fn legend_entries(&self) -> Vec<(&str, &str)> {
        let mut entries: Vec<(&str, &str)> = Vec::new();
        for layer in self.panels.iter().flat_map(|p| &p.layers) {
            let entry = (layer.label.as_str(), layer.colour.as_str());
            if !entry.0.is_empty() && !entries.contains(&entry) {
                entries.push(entry);
            }
        }
        entries
    }

    /// The figure as an SVG document.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let width = self.panel_width * columns as f64;
        let entries = if self.shared_legend {
            self.legend_entries()
        } else {
            Vec::new()
        };
        // Legend entries laid out left to right, wrapping at the width.
        let mut placed = Vec::with_capacity(entries.len());
        let (mut x, mut row) = (10.0, 0.0_f64);
        for (label, colour) in &entries {
            let w = 26.0 + 6.2 * label.chars().count() as f64;
            if x + w > width && x > 10.0 {
                (x, row) = (10.0, row + 1.0);
            }
            placed.push((x, row, *label, *colour));
            x += w;
        }
        let title_height = if self.title.is_empty() { 0.0 } else { 30.0 };
        let legend_rows = placed.last().map_or(0.0, |p| p.1 + 1.0);
        let header = title_height + 16.0 * legend_rows;
        let height = header + self.panel_height * rows as f64;
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="11">"#
        );
        let _ = writeln!(
            svg,
            r#"<rect x="0" y="0" width="{width:.0}" height="{height:.0}" fill="white"/>"#
        );
        if !self.title.is_empty() {
            let _ = writeln!(
                svg,
                r#"<text class="figure-title" x="{:.1}" y="20" text-anchor="middle" font-size="15">{}</text>"#,
                width / 2.0,
                escape(&self.title)
            );
        }
        if !placed.is_empty() {
            svg.push_str("<g class=\"legend\">\n");
            for (x, row, label, colour) in placed {
                let y = title_height + 12.0 + 16.0 * row;
                let _ = writeln!(
                    svg,
                    r#"<rect x="{x:.1}" y="{:.1}" width="12" height="8" fill="{}"/><text x="{:.1}" y="{y:.1}">{}</text>"#,
                    y - 8.0,
                    escape(colour),
                    x + 16.0,
                    escape(label)
                );
            }
            svg.push_str("</g>\n");
        }
        for (i, panel) in self.panels.iter().enumerate() {
            let x0 = self.panel_width * (i % columns) as f64;
            let y0 = header + self.panel_height * (i / columns) as f64;
            let legend = !self.shared_legend;
            panel.render(
                &mut svg,
                i,
                x0,
                y0,
                self.panel_width,
                self.panel_height,
                legend,
            );
        }
        svg.push_str("</svg>\n");
        svg
    }
}

/// Margins of a panel's plot area (px): left, right, top, bottom.
const MARGIN: [f64; 4] = [58.0, 14.0, 28.0, 42.0];

/// Maps data to pixels within a plot area.
struct Frame {
    x: Range,
    y: Range,
    left: f64,
    top: f64,
    width: f64,
    height: f64,
}

impl Frame {
    fn px(&self, p: [f64; 2]) -> (f64, f64) {
        (
            self.left + (p[0] - self.x.lo) / (self.x.hi - self.x.lo) * self.width,
            self.top + self.height - (p[1] - self.y.lo) / (self.y.hi - self.y.lo) * self.height,
        )
    }
}

impl Panel {
    fn ranges(&self, width: f64, height: f64) -> (Range, Range) {
        let points: Vec<[f64; 2]> = self.layers.iter().flat_map(Layer::extent).collect();
        let auto = |axis: usize| {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                    (l.min(p[axis]), h.max(p[axis]))
                });
            padded(lo, hi)
        };
        let mut x = self.x_range.filter(valid).unwrap_or_else(|| auto(0));
        let mut y = self.y_range.filter(valid).unwrap_or_else(|| auto(1));
        if self.equal_aspect {
            // Widen the narrower range about its centre so that a unit has
            // one length in pixels along both axes.
            let per_px = ((x.hi - x.lo) / width).max((y.hi - y.lo) / height);
            let widen = |r: Range, px: f64| {
                let (c, half) = ((r.lo + r.hi) / 2.0, per_px * px / 2.0);
                Range {
                    lo: c - half,
                    hi: c + half,
                }
            };
            x = widen(x, width);
            y = widen(y, height);
        }
        (x, y)
    }

    #[allow(clippy::too_many_arguments)]
    fn render(
        &self,
        svg: &mut String,
        index: usize,
        x0: f64,
        y0: f64,
        w: f64,
        h: f64,
        legend: bool,
    ) {
        let [ml, mr, mt, mb] = MARGIN;
        let (width, height) = (w - ml - mr, h - mt - mb);
        let (x, y) = self.ranges(width, height);
        let frame = Frame {
            x,
            y,
            left: x0 + ml,
            top: y0 + mt,
            width,
            height,
        };
        let _ = writeln!(
            svg,
            r#"<g class="panel" data-title="{}">"#,
            escape(&self.title)
        );
        let _ = writeln!(
            svg,
            r#"<text class="panel-title" x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12">{}</text>"#,
            frame.left + width / 2.0,
            y0 + 17.0,
            escape(&self.title)
        );
        let _ = writeln!(
            svg,
            r#"<clipPath id="clip-{index}"><rect x="{:.1}" y="{:.1}" width="{width:.1}" height="{height:.1}"/></clipPath>"#,
            frame.left, frame.top
        );
        self.axes(svg, &frame, x0, y0, h);
        let _ = writeln!(svg, r#"<g clip-path="url(#clip-{index})">"#);
        for layer in &self.layers {
            draw_layer(svg, layer, &frame);
        }
        svg.push_str("</g>\n");
        if legend {
            self.legend(svg, &frame);
        }
        let _ = writeln!(
            svg,
            r#"<rect x="{:.1}" y="{:.1}" width="{width:.1}" height="{height:.1}" fill="none" stroke="black"/>"#,
            frame.left, frame.top
        );
        svg.push_str("</g>\n");
    }

    fn axes(&self, svg: &mut String, frame: &Frame, x0: f64, y0: f64, h: f64) {
        let bottom = frame.top + frame.height;
        let (step, decimals) = tick_step(frame.x);
        for t in ticks(frame.x, step) {
            let (px, _) = frame.px([t, frame.y.lo]);
            let _ = writeln!(
                svg,
                r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{bottom:.1}" stroke="#e4e4e4"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{t:.decimals$}</text>"##,
                frame.top,
                bottom + 14.0
            );
        }
        let (step, decimals) = tick_step(frame.y);
        for t in ticks(frame.y, step) {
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
            y0 + h - 8.0,
            escape(&self.x_label)
        );
        let (lx, ly) = (x0 + 13.0, frame.top + frame.height / 2.0);
        let _ = writeln!(
            svg,
            r#"<text class="y-label" x="{lx:.1}" y="{ly:.1}" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"#,
            escape(&self.y_label)
        );
    }

    fn legend(&self, svg: &mut String, frame: &Frame) {
        let entries: Vec<&Layer> = self.layers.iter().filter(|l| !l.label.is_empty()).collect();
        if entries.is_empty() {
            return;
        }
        let longest = entries
            .iter()
            .map(|l| l.label.chars().count())
            .max()
            .unwrap_or(0);
        let (bw, bh) = (
            26.0 + 6.2 * longest as f64,
            6.0 + 14.0 * entries.len() as f64,
        );
        let (bx, by) = (frame.left + frame.width - bw - 4.0, frame.top + 4.0);
        let _ = writeln!(
            svg,
            r##"<g class="legend"><rect x="{bx:.1}" y="{by:.1}" width="{bw:.1}" height="{bh:.1}" fill="white" fill-opacity="0.85" stroke="#999"/>"##
        );
        for (k, layer) in entries.iter().enumerate() {
            let y = by + 12.0 + 14.0 * k as f64;
            let _ = writeln!(
                svg,
                r#"<rect x="{:.1}" y="{:.1}" width="12" height="8" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                bx + 5.0,
                y - 7.0,
                escape(&layer.colour),
                bx + 21.0,
                y,
                escape(&layer.label)
            );
        }
        svg.push_str("</g>\n");
    }
}

fn valid(r: &Range) -> bool {
    r.lo.is_finite() && r.hi.is_finite() && r.lo < r.hi
}

/// `[lo, hi]` widened by 5% each side; a point or nothing gets a unit span.
fn padded(lo: f64, hi: f64) -> Range {
    if !(lo.is_finite() && hi.is_finite()) {
        return Range { lo: 0.0, hi: 1.0 };
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(1.0) {
        return Range {
            lo: lo - 0.5,
            hi: hi + 0.5,
        };
    }
    Range {
        lo: lo - 0.05 * span,
        hi: hi + 0.05 * span,
    }
}

/// A round tick step giving about five ticks, and the decimals it needs.
fn tick_step(r: Range) -> (f64, usize) {
    let raw = (r.hi - r.lo) / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * magnitude);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    (step, decimals)
}

fn ticks(r: Range, step: f64) -> Vec<f64> {
    let first = (r.lo / step).ceil() as i64;
    let last = (r.hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn draw_layer(svg: &mut String, layer: &Layer, frame: &Frame) {
    let colour = escape(&layer.colour);
    let _ = writeln!(
        svg,
        r#"<g class="layer" data-label="{}" data-count="{}">"#,
        escape(&layer.label),
        layer.count()
    );
    let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
    match &layer.mark {
        Mark::Points {
            points,
            radius,
            shape,
            opacity,
        } => {
            for (k, p) in points.iter().enumerate() {
                if !finite(p) {
                    continue;
                }
                let (x, y) = frame.px(*p);
                let alpha = opacity.get(k).copied().unwrap_or(1.0).clamp(0.0, 1.0);
                let r = radius;
                let _ = match shape {
                    Shape::Circle => writeln!(
                        svg,
                        r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.1}" fill="{colour}" fill-opacity="{alpha:.3}"/>"#
                    ),
                    Shape::Ring => writeln!(
                        svg,
                        r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.1}" fill="none" stroke="{colour}" stroke-width="1.5" stroke-opacity="{alpha:.3}"/>"#
                    ),
                    Shape::Square => writeln!(
                        svg,
                        r#"<rect x="{:.2}" y="{:.2}" width="{:.1}" height="{:.1}" fill="{colour}" fill-opacity="{alpha:.3}"/>"#,
                        x - r,
                        y - r,
                        2.0 * r,
                        2.0 * r
                    ),
                    Shape::Cross => writeln!(
                        svg,
                        r#"<path d="M{:.2} {:.2}L{:.2} {:.2}M{:.2} {:.2}L{:.2} {:.2}" stroke="{colour}" stroke-width="2" stroke-opacity="{alpha:.3}"/>"#,
                        x - r,
                        y - r,
                        x + r,
                        y + r,
                        x - r,
                        y + r,
                        x + r,
                        y - r
                    ),
                };
            }
        }
        Mark::Line {
            points,
            width,
            dashed,
        } => {
            let mut d = String::new();
            let mut pen_down = false;
            for p in points {
                if !finite(p) {
                    pen_down = false;
                    continue;
                }
                let (x, y) = frame.px(*p);
                let _ = write!(d, "{}{x:.2} {y:.2}", if pen_down { "L" } else { "M" });
                pen_down = true;
            }
            let dash = if *dashed {
                r#" stroke-dasharray="5 3""#
            } else {
                ""
            };
            let _ = writeln!(
                svg,
                r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width:.1}"{dash}/>"#
            );
        }
        Mark::Segments {
            segments,
            width,
            arrows,
        } => {
            for [a, b] in segments {
                if !(finite(a) && finite(b)) {
                    continue;
                }
                let ((x1, y1), (x2, y2)) = (frame.px(*a), frame.px(*b));
                let mut d = format!("M{x1:.2} {y1:.2}L{x2:.2} {y2:.2}");
                let length = (x2 - x1).hypot(y2 - y1);
                if *arrows && length > 0.0 {
                    let (ux, uy) = ((x2 - x1) / length, (y2 - y1) / length);
                    let head = 6.0_f64.min(length);
                    for side in [-1.0, 1.0] {
                        let _ = write!(
                            d,
                            "M{x2:.2} {y2:.2}L{:.2} {:.2}",
                            x2 - head * ux + side * 0.5 * head * uy,
                            y2 - head * uy - side * 0.5 * head * ux
                        );
                    }
                }
                let _ = writeln!(
                    svg,
                    r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width:.1}"/>"#
                );
            }
        }
        Mark::Band { x, lo, hi } => {
            let vertices = band_vertices(x, lo, hi);
            if !vertices.is_empty() {
                let points: Vec<String> = vertices
                    .iter()
                    .map(|p| {
                        let (x, y) = frame.px(*p);
                        format!("{x:.2},{y:.2}")
                    })
                    .collect();
                let _ = writeln!(
                    svg,
                    r#"<polygon points="{}" fill="{colour}" fill-opacity="0.2" stroke="none"/>"#,
                    points.join(" ")
                );
            }
        }
        Mark::Bars { bars } => {
            for b in bars.iter().filter(|b| bar_finite(b)) {
                let (x1, y1) = frame.px([b.lo, b.height.max(0.0)]);
                let (x2, y2) = frame.px([b.hi, b.height.min(0.0)]);
                let _ = writeln!(
                    svg,
                    r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{colour}" fill-opacity="0.55" stroke="{colour}"/>"#,
                    x1.min(x2),
                    y1.min(y2),
                    (x2 - x1).abs(),
                    (y2 - y1).abs()
                );
            }
        }
    }
    svg.push_str("</g>\n");
}

/// Text made safe inside an XML element or a quoted attribute.
#[must_use]
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The panels' titles and, per panel, each layer's label and count, as
    /// an XML parser reads them.
    fn read(svg: &str) -> Vec<(String, Vec<(String, usize)>)> {
        let mut panels: Vec<(String, Vec<(String, usize)>)> = Vec::new();
        let parser = xml::reader::EventReader::from_str(svg);
        for event in parser {
            let event = event.expect("the SVG is well-formed XML");
            if let xml::reader::XmlEvent::StartElement {
                name, attributes, ..
            } = event
            {
                let attr = |key: &str| {
                    attributes
                        .iter()
                        .find(|a| a.name.local_name == key)
                        .map(|a| a.value.clone())
                };
                if name.local_name == "g" && attr("class").as_deref() == Some("panel") {
                    panels.push((attr("data-title").unwrap_or_default(), Vec::new()));
                }
                if name.local_name == "g" && attr("class").as_deref() == Some("layer") {
                    let count = attr("data-count").and_then(|c| c.parse().ok()).unwrap_or(0);
                    if let Some(panel) = panels.last_mut() {
                        panel
                            .1
                            .push((attr("data-label").unwrap_or_default(), count));
                    }
                }
            }
        }
        panels
    }

    #[test]
    fn a_figure_is_well_formed_svg_with_its_panels_and_counts() {
        let mut figure = Figure::new("a <test> & more", 2);
        figure.panels.push(Panel {
            title: "points & lines".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            equal_aspect: true,
            layers: vec![
                Layer::new(
                    "particles",
                    "#1f77b4",
                    Mark::Points {
                        points: vec![[0.0, 0.0], [1.0, 2.0], [f64::NAN, 1.0]],
                        radius: 2.0,
                        shape: Shape::Circle,
                        opacity: vec![0.5, 1.0, 1.0],
                    },
                ),
                Layer::new(
                    "path",
                    "black",
                    Mark::Line {
                        points: vec![[0.0, 0.0], [0.5, 0.5], [1.0, 0.0]],
                        width: 1.0,
                        dashed: true,
                    },
                ),
            ],
            ..Panel::default()
        });
        figure.panels.push(Panel {
            title: "bars".into(),
            layers: vec![
                Layer::new(
                    "",
                    "red",
                    Mark::Bars {
                        bars: vec![
                            Bar {
                                lo: 0.0,
                                hi: 1.0,
                                height: 3.0,
                            },
                            Bar {
                                lo: 1.0,
                                hi: 2.0,
                                height: 1.0,
                            },
                        ],
                    },
                ),
                Layer::new(
                    "band",
                    "green",
                    Mark::Band {
                        x: vec![0.0, 1.0, 2.0],
                        lo: vec![0.0, 0.5, 1.0],
                        hi: vec![1.0, 1.5, 2.0],
                    },
                ),
                Layer::new(
                    "arrows",
                    "blue",
                    Mark::Segments {
                        segments: vec![[[0.0, 0.0], [1.0, 1.0]]],
                        width: 1.0,
                        arrows: true,
                    },
                ),
            ],
            ..Panel::default()
        });
        let svg = figure.to_svg();
        assert_eq!(
            read(&svg),
            vec![
                (
                    "points & lines".into(),
                    vec![("particles".into(), 2), ("path".into(), 3)]
                ),
                (
                    "bars".into(),
                    vec![("".into(), 2), ("band".into(), 3), ("arrows".into(), 1)]
                ),
            ]
        );
        assert_eq!(svg.matches("<circle").count(), 2);
    }

    #[test]
    fn a_shared_legend_lists_each_entry_once() {
        let layer = |label: &str| {
            Layer::new(
                label,
                "red",
                Mark::Points {
                    points: vec![[0.0, 0.0]],
                    radius: 1.0,
                    shape: Shape::Circle,
                    opacity: Vec::new(),
                },
            )
        };
        let mut figure = Figure::new("shared", 2);
        figure.shared_legend = true;
        for _ in 0..2 {
            figure.panels.push(Panel {
                layers: vec![layer("dots"), layer("")],
                ..Panel::default()
            });
        }
        let svg = figure.to_svg();
        assert_eq!(svg.matches(">dots</text>").count(), 1, "{svg}");
        assert_eq!(svg.matches("class=\"legend\"").count(), 1);
    }

    #[test]
    fn an_empty_panel_still_has_axes() {
        let mut figure = Figure::new("", 1);
        figure.panels.push(Panel::default());
        let svg = figure.to_svg();
        assert_eq!(read(&svg), vec![(String::new(), Vec::new())]);
        assert!(svg.contains("<text"), "ticks are labelled");
    }

    #[test]
    fn ticks_are_round_and_within_the_range() {
        let r = Range { lo: 0.03, hi: 0.91 };
        let (step, decimals) = tick_step(r);
        assert_eq!((step, decimals), (0.2, 1));
        assert_eq!(ticks(r, step).len(), 4);
        let r = Range {
            lo: -120.0,
            hi: 480.0,
        };
        assert_eq!(tick_step(r), (200.0, 0));
    }
}
