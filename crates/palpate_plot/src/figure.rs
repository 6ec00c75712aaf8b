//! A figure: a title, one legend off the data and a grid of panels filled
//! row by row, written as one SVG document.

use std::fmt::Write as _;

use crate::legend::Legend;
use crate::panel::{Panel, Slot};
use crate::svg::escape;

/// Where a figure's one legend goes: never over a panel's data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPlace {
    /// In rows under the figure's title, above the panels (for many
    /// entries over a wide grid).
    #[default]
    Above,
    /// In a column to the right of the panels.
    Right,
}

/// A grid of panels, filled row by row, with one legend listing every
/// distinct label and colour of its panels' layers.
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
    /// Where the legend goes.
    pub legend: LegendPlace,
    /// The panels.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// A figure of `columns` panels per row, each 420 x 360 px, its legend
    /// above the panels.
    #[must_use]
    pub fn new(title: impl Into<String>, columns: usize) -> Self {
        Self {
            title: title.into(),
            columns: columns.max(1),
            panel_width: 420.0,
            panel_height: 360.0,
            legend: LegendPlace::Above,
            panels: Vec::new(),
        }
    }

    /// The figure as an SVG document.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let grid_width = self.panel_width * columns as f64;
        let title_height = if self.title.is_empty() { 0.0 } else { 30.0 };
        let legend = Legend::of(&self.panels);
        let (legend_svg, header, legend_width) = match self.legend {
            LegendPlace::Above => {
                let (svg, height) = legend.rows(grid_width, title_height);
                (svg, title_height + height, 0.0)
            }
            LegendPlace::Right => {
                let (svg, width) = legend.column(grid_width, title_height + 28.0);
                (svg, title_height, width)
            }
        };
        let width = grid_width + legend_width;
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
                grid_width / 2.0,
                escape(&self.title)
            );
        }
        svg.push_str(&legend_svg);
        for (index, panel) in self.panels.iter().enumerate() {
            let slot = Slot {
                index,
                x0: self.panel_width * (index % columns) as f64,
                y0: header + self.panel_height * (index / columns) as f64,
                width: self.panel_width,
                height: self.panel_height,
            };
            panel.render(&mut svg, &slot);
        }
        svg.push_str("</svg>\n");
        svg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layer::{Bar, Layer, Mark, Shape};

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

    fn dots(label: &str) -> Layer {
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
                        opacity: Vec::new(),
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
    fn the_legend_lists_each_entry_once_off_the_panels() {
        let mut figure = Figure::new("shared", 2);
        for _ in 0..2 {
            figure.panels.push(Panel {
                layers: vec![dots("dots"), dots("")],
                ..Panel::default()
            });
        }
        let above = figure.to_svg();
        assert_eq!(above.matches(">dots</text>").count(), 1, "{above}");
        assert_eq!(above.matches("class=\"legend\"").count(), 1);
        assert!(
            above.contains(r#"height="406""#),
            "title, a legend row, a row of panels"
        );
        figure.legend = LegendPlace::Right;
        let right = figure.to_svg();
        assert_eq!(right.matches(">dots</text>").count(), 1);
        // The grid keeps its place and the legend's column widens the page.
        assert!(right.contains(r#"width="911" height="390""#), "{right}");
        assert!(
            right.contains(r#"<rect x="850.0""#),
            "the swatch right of the grid"
        );
    }

    #[test]
    fn an_empty_panel_still_has_axes() {
        let mut figure = Figure::new("", 1);
        figure.panels.push(Panel::default());
        let svg = figure.to_svg();
        assert_eq!(read(&svg), vec![(String::new(), Vec::new())]);
        assert!(svg.contains("<text"), "ticks are labelled");
    }
}
