//! The figure's one legend: every distinct (label, colour) of its panels'
//! layers, laid out off the data, in rows above the panels or in a column
//! to their right.

use std::fmt::Write as _;

use crate::panel::Panel;
use crate::svg::escape;

/// Height of a legend row (px).
const ROW: f64 = 16.0;

/// The entries of a legend, in order of appearance.
pub(crate) struct Legend<'a> {
    entries: Vec<(&'a str, &'a str)>,
}

/// Width of an entry: the swatch, a gap and about 6.2 px per character (the
/// viewer's sans-serif at 11 px; nothing here measures glyphs).
fn entry_width(label: &str) -> f64 {
    26.0 + 6.2 * label.chars().count() as f64
}

impl<'a> Legend<'a> {
    /// Every distinct (label, colour) of the panels' layers, empty labels
    /// left out.
    pub fn of(panels: &'a [Panel]) -> Self {
        let mut entries: Vec<(&str, &str)> = Vec::new();
        for layer in panels.iter().flat_map(|p| &p.layers) {
            let entry = (layer.label.as_str(), layer.colour.as_str());
            if !entry.0.is_empty() && !entries.contains(&entry) {
                entries.push(entry);
            }
        }
        Self { entries }
    }

    /// Rows filled left to right from `(10, top)`, wrapping at `width`:
    /// the SVG and the height they take (0 when there is no entry).
    pub fn rows(&self, width: f64, top: f64) -> (String, f64) {
        let mut placed = Vec::with_capacity(self.entries.len());
        let (mut x, mut row) = (10.0, 0.0_f64);
        for &(label, colour) in &self.entries {
            let w = entry_width(label);
            if x + w > width && x > 10.0 {
                (x, row) = (10.0, row + 1.0);
            }
            placed.push((x, top + ROW * row, label, colour));
            x += w;
        }
        let height = placed.last().map_or(0.0, |_| ROW * (row + 1.0));
        (self.write(&placed), height)
    }

    /// One entry a row from `(left + 10, top)`: the SVG and the width it
    /// takes (0 when there is no entry).
    pub fn column(&self, left: f64, top: f64) -> (String, f64) {
        let placed: Vec<_> = self
            .entries
            .iter()
            .enumerate()
            .map(|(k, &(label, colour))| (left + 10.0, top + ROW * k as f64, label, colour))
            .collect();
        let width = self
            .entries
            .iter()
            .map(|(label, _)| entry_width(label) + 20.0)
            .fold(0.0, f64::max);
        (self.write(&placed), width)
    }

    /// Each entry's swatch and text, its row's top at `y`.
    fn write(&self, placed: &[(f64, f64, &str, &str)]) -> String {
        if placed.is_empty() {
            return String::new();
        }
        let mut svg = String::from("<g class=\"legend\">\n");
        for &(x, y, label, colour) in placed {
            let _ = writeln!(
                svg,
                r#"<rect x="{x:.1}" y="{:.1}" width="12" height="8" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                y + 4.0,
                escape(colour),
                x + 16.0,
                y + 12.0,
                escape(label)
            );
        }
        svg.push_str("</g>\n");
        svg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layer::{Layer, Mark, Shape};

    fn panel(labels: &[&str]) -> Panel {
        Panel {
            layers: labels
                .iter()
                .map(|l| {
                    Layer::new(
                        *l,
                        "red",
                        Mark::Points {
                            points: vec![[0.0, 0.0]],
                            radius: 1.0,
                            shape: Shape::Circle,
                            opacity: Vec::new(),
                        },
                    )
                })
                .collect(),
            ..Panel::default()
        }
    }

    #[test]
    fn entries_are_distinct_and_rows_wrap() {
        let panels = [panel(&["dots", ""]), panel(&["dots", "more dots"])];
        let legend = Legend::of(&panels);
        assert_eq!(legend.entries, [("dots", "red"), ("more dots", "red")]);
        let (svg, height) = legend.rows(1000.0, 0.0);
        assert_eq!((svg.matches("<text").count(), height), (2, ROW));
        let (_, height) = legend.rows(80.0, 0.0);
        assert_eq!(height, 2.0 * ROW);
        let (svg, width) = legend.column(0.0, 0.0);
        assert_eq!(svg.matches("<text").count(), 2);
        assert!((width - (entry_width("more dots") + 20.0)).abs() < 1e-9);
        assert_eq!(Legend::of(&[]).rows(100.0, 0.0), (String::new(), 0.0));
    }
}
