//! A layer as SVG elements: a `<g class="layer">` holding one element per
//! mark, placed by a [`Frame`].

use std::fmt::Write as _;

use crate::frame::Frame;
use crate::layer::{Layer, Mark, Shape, band_vertices, finite};
use crate::svg::escape;

/// Writes `layer` inside `frame` as a `<g class="layer" data-label=...
/// data-count=...>`.
pub(crate) fn draw_layer(svg: &mut String, layer: &Layer, frame: &Frame) {
    let colour = escape(&layer.colour);
    let _ = writeln!(
        svg,
        r#"<g class="layer" data-label="{}" data-count="{}">"#,
        escape(&layer.label),
        layer.count()
    );
    match &layer.mark {
        Mark::Points {
            points,
            radius,
            shape,
            opacity,
        } => {
            for (k, p) in points.iter().enumerate() {
                if finite(p) {
                    let alpha = opacity.get(k).copied().unwrap_or(1.0).clamp(0.0, 1.0);
                    point(svg, frame.px(*p), *radius, *shape, &colour, alpha);
                }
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
            let _ = writeln!(
                svg,
                r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width:.1}"{}/>"#,
                dash(*dashed)
            );
        }
        Mark::Polygons {
            outlines,
            width,
            dashed,
            fill_opacity,
        } => {
            for outline in outlines {
                let points = pixel_list(frame, outline.iter().filter(|p| finite(p)));
                if !points.is_empty() {
                    let _ = writeln!(
                        svg,
                        r#"<polygon points="{points}" fill="{colour}" fill-opacity="{:.2}" stroke="{colour}" stroke-width="{width:.1}"{}/>"#,
                        fill_opacity.clamp(0.0, 1.0),
                        dash(*dashed)
                    );
                }
            }
        }
        Mark::Segments {
            segments,
            width,
            arrows,
            opacity,
        } => {
            for (k, [a, b]) in segments.iter().enumerate() {
                if finite(a) && finite(b) {
                    let d = segment(frame.px(*a), frame.px(*b), *arrows);
                    let alpha = opacity.get(k).copied().unwrap_or(1.0).clamp(0.0, 1.0);
                    let _ = writeln!(
                        svg,
                        r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width:.1}" stroke-opacity="{alpha:.3}"/>"#
                    );
                }
            }
        }
        Mark::Band { x, lo, hi } => {
            let vertices = band_vertices(x, lo, hi);
            if !vertices.is_empty() {
                let _ = writeln!(
                    svg,
                    r#"<polygon points="{}" fill="{colour}" fill-opacity="0.2" stroke="none"/>"#,
                    pixel_list(frame, vertices.iter())
                );
            }
        }
        Mark::Bars { bars } => {
            for b in bars.iter().filter(|b| b.is_finite()) {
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

fn dash(dashed: bool) -> &'static str {
    if dashed {
        r#" stroke-dasharray="5 3""#
    } else {
        ""
    }
}

/// `x,y x,y ...` of the points in pixels, for a `<polygon>`.
fn pixel_list<'a>(frame: &Frame, points: impl Iterator<Item = &'a [f64; 2]>) -> String {
    points
        .map(|p| {
            let (x, y) = frame.px(*p);
            format!("{x:.2},{y:.2}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// One point mark at pixel `(x, y)`.
fn point(svg: &mut String, (x, y): (f64, f64), r: f64, shape: Shape, colour: &str, alpha: f64) {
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

/// The path of a segment between two pixels, with an arrow head at the
/// second when `arrow`.
fn segment((x1, y1): (f64, f64), (x2, y2): (f64, f64), arrow: bool) -> String {
    let mut d = format!("M{x1:.2} {y1:.2}L{x2:.2} {y2:.2}");
    let length = (x2 - x1).hypot(y2 - y1);
    if arrow && length > 0.0 {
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
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::range::Range;

    fn unit_frame() -> Frame {
        Frame {
            x: Range { lo: 0.0, hi: 1.0 },
            y: Range { lo: 0.0, hi: 1.0 },
            left: 0.0,
            top: 0.0,
            width: 100.0,
            height: 100.0,
        }
    }

    #[test]
    fn an_outline_is_one_closed_polygon_with_its_fill() {
        let mut svg = String::new();
        let layer = Layer::new(
            "hand",
            "#9467bd",
            Mark::Polygons {
                outlines: vec![vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]],
                width: 1.0,
                dashed: true,
                fill_opacity: 0.25,
            },
        );
        draw_layer(&mut svg, &layer, &unit_frame());
        assert_eq!(svg.matches("<polygon").count(), 1);
        assert!(
            svg.contains(r#"points="0.00,100.00 100.00,100.00 0.00,0.00""#),
            "{svg}"
        );
        assert!(svg.contains(r#"fill-opacity="0.25""#) && svg.contains("stroke-dasharray"));
    }

    #[test]
    fn each_point_keeps_its_own_opacity() {
        let mut svg = String::new();
        let layer = Layer::new(
            "dots",
            "red",
            Mark::Points {
                points: vec![[0.5, 0.5], [0.25, 0.25]],
                radius: 2.0,
                shape: Shape::Circle,
                opacity: vec![0.1, 1.0],
            },
        );
        draw_layer(&mut svg, &layer, &unit_frame());
        assert!(svg.contains(r#"fill-opacity="0.100""#) && svg.contains(r#"fill-opacity="1.000""#));
    }
}
