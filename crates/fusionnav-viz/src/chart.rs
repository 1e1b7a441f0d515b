//! Bar charts and line charts, each one SVG document (title, axes, tick labels, value labels and
//! a legend) whose PNG is the same document rasterised: the same picture, text included.
//!
//! ```
//! use fusionnav_viz::chart::{BarChart, LineChart};
//! use fusionnav_viz::palette;
//! let mut bars = BarChart::new("Path length", "length / m", vec!["A*-DWA".into(), "A*-GA-DWA".into()]);
//! bars.series("paper", palette::PATH_B, vec![Some(40.46), Some(34.76)]);
//! bars.series("ours", palette::PATH, vec![Some(38.8), None]); // None: no bar (e.g. a failed run)
//! assert!(bars.to_svg().contains(">40.5<")); // value labels: 3 significant digits by default
//! bars.value_decimals(2);
//! let svg = bars.to_svg();
//! assert!(svg.contains(">40.46<") && svg.contains(">paper<") && svg.contains(">n/a<"));
//! assert_eq!(bars.to_png().unwrap().dimensions(), bars.size());
//!
//! let mut lines = LineChart::new("GA convergence", "generation", "fitness");
//! lines.series("best", palette::GOAL, vec![(0.0, 5.0), (1.0, 4.0), (2.0, 3.5)]);
//! assert!(lines.to_svg().contains("<polyline"));
//! assert_eq!(lines.to_png().unwrap().dimensions(), lines.size());
//! ```

use crate::svg::{text_width, Anchor, Bounds, Svg};
use crate::{save_document, Color, VizError};
use image::RgbImage;
use std::path::Path;

/// Colours for series, in order, when the caller has no better choice.
pub const SERIES_COLORS: [Color; 6] = [
    Color(31, 119, 180),
    Color(255, 127, 14),
    Color(44, 160, 44),
    Color(214, 39, 40),
    Color(148, 103, 189),
    Color(140, 86, 75),
];

const AXIS: Color = Color(60, 60, 60);
const GRID: Color = Color(225, 225, 225);
const WHITE: Color = Color(255, 255, 255);

use crate::nice_step;

/// The axis range `(lo, hi, step)` covering `lo..hi` with nice ticks.
fn nice_range(lo: f64, hi: f64) -> (f64, f64, f64) {
    let (lo, hi) = if hi - lo > 0.0 {
        (lo, hi)
    } else {
        (lo, lo + 1.0)
    };
    let step = nice_step(hi - lo, 6.0);
    let lo = (lo / step).floor() * step;
    let hi = (hi / step).ceil() * step;
    (lo, hi, step)
}

/// A number for a tick or value label: as many decimals as its size needs.
pub fn format_value(v: f64) -> String {
    let a = v.abs();
    if a >= 1e6 {
        format!("{v:.3e}")
    } else if a >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// A one-pixel line in the axis colour.
fn axis_line(doc: &mut Svg, a: (f64, f64), b: (f64, f64)) {
    doc.line(a, b, AXIS, 1.0);
}

/// Legend rows: the (x, y offset) of each entry from `x`, wrapping at `max_w`, and the height.
fn legend_layout(entries: &[(&str, Color)], x: f64, max_w: f64) -> (Vec<(f64, f64)>, f64) {
    if entries.is_empty() {
        return (Vec::new(), 0.0);
    }
    let (mut lx, mut ly) = (x, 0.0);
    let mut out = Vec::with_capacity(entries.len());
    for (name, _) in entries {
        let w = 20.0 + text_width(name, 12.0) + 14.0;
        if lx > x && lx + w > x + max_w {
            lx = x;
            ly += 18.0;
        }
        out.push((lx, ly));
        lx += w;
    }
    (out, ly + 18.0)
}

/// The top of the plot area below a title and a legend of `entries` wrapping at `plot_w`.
fn header_height(entries: &[(&str, Color)], left: f64, plot_w: f64) -> f64 {
    36.0 + legend_layout(entries, left, plot_w).1 + 8.0
}

/// Draws the title and, below it, the legend from `left`, wrapping at `plot_w`.
fn header(doc: &mut Svg, title: &str, entries: &[(&str, Color)], left: f64, plot_w: f64) {
    doc.text((left.min(8.0), 20.0), title, 15.0, Anchor::Start);
    let (pos, _) = legend_layout(entries, left, plot_w);
    for ((name, color), (lx, dy)) in entries.iter().zip(pos) {
        let ly = 30.0 + dy;
        doc.rect(lx, ly, 14.0, 12.0, *color);
        doc.text((lx + 19.0, ly + 10.5), name, 12.0, Anchor::Start);
    }
}

/// The y axis of the plot area `(left, width, top, height)` over `(lo, hi, step)`: a grid line,
/// a tick and a label per step, and the rotated axis label at the left.
fn y_axis(
    doc: &mut Svg,
    (left, plot_w, top, plot_h): (f64, f64, f64, f64),
    (lo, hi, step): (f64, f64, f64),
    label: &str,
) {
    let bottom = top + plot_h;
    let mut t = lo;
    while t <= hi + step * 1e-6 {
        let y = bottom - (t - lo) / (hi - lo) * plot_h;
        doc.line((left, y), (left + plot_w, y), GRID, 1.0);
        axis_line(doc, (left - 5.0, y), (left, y));
        doc.text((left - 8.0, y + 4.0), &format_value(t), 11.0, Anchor::End);
        t += step;
    }
    doc.text_rotated(
        (16.0, top + plot_h / 2.0),
        label,
        12.0,
        Anchor::Middle,
        -90.0,
    );
}

/// One series of a [`BarChart`]: a value (or none) per category.
#[derive(Clone, Debug)]
struct BarSeries {
    name: String,
    color: Color,
    values: Vec<Option<f64>>,
}

/// Grouped bars: one group per category, one bar per series, with value labels, a y axis with
/// ticks, the category labels below and a legend above.
#[derive(Clone, Debug)]
pub struct BarChart {
    title: String,
    y_label: String,
    categories: Vec<String>,
    series: Vec<BarSeries>,
    value_labels: bool,
    decimals: Option<usize>,
}

impl BarChart {
    /// A chart with these category labels along the x axis and no series yet.
    pub fn new(
        title: impl Into<String>,
        y_label: impl Into<String>,
        categories: Vec<String>,
    ) -> Self {
        Self {
            title: title.into(),
            y_label: y_label.into(),
            categories,
            series: Vec::new(),
            value_labels: true,
            decimals: None,
        }
    }

    /// Adds a series: `values[i]` is the bar of category `i` (`None` or a non-finite value: no
    /// bar, labelled "n/a"); missing values count as `None`, extra ones are ignored.
    pub fn series(
        &mut self,
        name: impl Into<String>,
        color: Color,
        values: Vec<Option<f64>>,
    ) -> &mut Self {
        self.series.push(BarSeries {
            name: name.into(),
            color,
            values,
        });
        self
    }

    /// Whether each bar's value is printed above it (SVG only; default true).
    pub fn value_labels(&mut self, on: bool) -> &mut Self {
        self.value_labels = on;
        self
    }

    /// Prints value labels with this many decimals (default: by size, see [`format_value`]).
    pub fn value_decimals(&mut self, decimals: usize) -> &mut Self {
        self.decimals = Some(decimals.min(12));
        self
    }

    /// Width and height in pixels (the same for SVG and PNG).
    pub fn size(&self) -> (u32, u32) {
        self.layout().size()
    }

    fn value(&self, s: usize, c: usize) -> Option<f64> {
        self.series[s]
            .values
            .get(c)
            .copied()
            .flatten()
            .filter(|v| v.is_finite())
    }

    fn value_text(&self, v: f64) -> String {
        match self.decimals {
            Some(d) => format!("{v:.d$}"),
            None => format_value(v),
        }
    }

    /// The chart drawn into an SVG document. Bars are at least as wide as their value labels,
    /// so the labels of neighbouring bars never overlap; category labels too long for their
    /// group are set vertically.
    pub fn layout(&self) -> Svg {
        const VALUE_SIZE: f64 = 9.0;
        let ns = self.series.len().max(1) as f64;
        let nc = self.categories.len().max(1) as f64;
        let widest_value = if self.value_labels {
            (0..self.series.len())
                .flat_map(|s| (0..self.categories.len()).map(move |c| (s, c)))
                .map(|(s, c)| match self.value(s, c) {
                    Some(v) => text_width(&self.value_text(v), VALUE_SIZE),
                    None => text_width("n/a", VALUE_SIZE),
                })
                .fold(0.0, f64::max)
        } else {
            0.0
        };
        let bar_w = (if ns <= 2.0 { 26.0 } else { 18.0f64 }).max(widest_value + 3.0);
        let group_w = ns * bar_w + 22.0;
        let plot_w = (nc * group_w).max(420.0);
        let group_w = plot_w / nc;
        let longest = self
            .categories
            .iter()
            .map(|c| text_width(c, 11.0))
            .fold(0.0, f64::max);
        let vertical = longest > group_w - 6.0;
        let label_h = if vertical { longest + 14.0 } else { 20.0 };
        let left = 72.0;
        let right = 16.0;
        let entries: Vec<(&str, Color)> = self
            .series
            .iter()
            .map(|s| (s.name.as_str(), s.color))
            .collect();
        let top = header_height(&entries, left, plot_w);
        let plot_h = 260.0;
        let bottom = top + plot_h;
        let width = (left + plot_w + right).max(text_width(&self.title, 15.0) + 16.0);
        let height = bottom + label_h + 12.0;
        let mut doc = Svg::new(width, height);
        doc.rect(0.0, 0.0, width.ceil(), height.ceil(), WHITE);
        header(&mut doc, &self.title, &entries, left, plot_w);
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for s in 0..self.series.len() {
            for c in 0..self.categories.len() {
                if let Some(v) = self.value(s, c) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        let (lo, hi, step) = nice_range(lo, hi * 1.08);
        let y_of = |v: f64| bottom - (v - lo) / (hi - lo) * plot_h;
        y_axis(
            &mut doc,
            (left, plot_w, top, plot_h),
            (lo, hi, step),
            &self.y_label,
        );
        let zero = y_of(0.0);
        for (c, name) in self.categories.iter().enumerate() {
            let gx = left + c as f64 * group_w;
            let x0 = gx + (group_w - ns * bar_w) / 2.0;
            for (s, series) in self.series.iter().enumerate() {
                let x = x0 + s as f64 * bar_w;
                match self.value(s, c) {
                    Some(v) => {
                        let (y, h) = if v >= 0.0 {
                            (y_of(v), zero - y_of(v))
                        } else {
                            (zero, y_of(v) - zero)
                        };
                        doc.rect(x + 1.0, y, bar_w - 2.0, h.max(1.0), series.color);
                        if self.value_labels {
                            let ly = if v >= 0.0 { y - 3.0 } else { y + h + 10.0 };
                            doc.text(
                                (x + bar_w / 2.0, ly),
                                &self.value_text(v),
                                VALUE_SIZE,
                                Anchor::Middle,
                            );
                        }
                    }
                    None => {
                        if self.value_labels {
                            doc.text(
                                (x + bar_w / 2.0, zero - 3.0),
                                "n/a",
                                VALUE_SIZE,
                                Anchor::Middle,
                            );
                        }
                    }
                }
            }
            let cx = gx + group_w / 2.0;
            if vertical {
                doc.text_rotated((cx + 4.0, bottom + 10.0), name, 11.0, Anchor::End, -90.0);
            } else {
                doc.text((cx, bottom + 16.0), name, 11.0, Anchor::Middle);
            }
            axis_line(&mut doc, (cx, bottom), (cx, bottom + 4.0));
        }
        axis_line(&mut doc, (left, top), (left, bottom));
        axis_line(&mut doc, (left, zero), (left + plot_w, zero));
        doc
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        self.layout().to_svg()
    }

    /// The chart rasterised (the SVG document's picture, text included).
    pub fn to_png(&self) -> Result<RgbImage, VizError> {
        self.layout().to_png()
    }

    /// Writes SVG or PNG, chosen by the extension (`.svg` or `.png`).
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        save_document(path, &self.layout())
    }
}

/// One series of a [`LineChart`].
#[derive(Clone, Debug)]
struct LineSeries {
    name: String,
    color: Color,
    points: Vec<(f64, f64)>,
}

/// Lines through (x, y) points with dots at the points, both axes with ticks, and a legend:
/// e.g. a GA's best, mean and worst fitness per generation.
#[derive(Clone, Debug)]
pub struct LineChart {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<LineSeries>,
    y_range: Option<(f64, f64)>,
}

impl LineChart {
    /// A chart with these labels and no series yet.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            y_range: None,
        }
    }

    /// Adds a series; points with a non-finite coordinate are left out.
    pub fn series(
        &mut self,
        name: impl Into<String>,
        color: Color,
        points: Vec<(f64, f64)>,
    ) -> &mut Self {
        self.series.push(LineSeries {
            name: name.into(),
            color,
            points: points
                .into_iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect(),
        });
        self
    }

    /// Fixes the y axis to `lo..hi` (rounded out to ticks); lines leaving it are clipped at the
    /// plot's edge. Without it the axis covers every point. Ignored unless `lo < hi`, both finite.
    pub fn y_range(&mut self, lo: f64, hi: f64) -> &mut Self {
        self.y_range = (lo.is_finite() && hi.is_finite() && lo < hi).then_some((lo, hi));
        self
    }

    /// Width and height in pixels (the same for SVG and PNG).
    pub fn size(&self) -> (u32, u32) {
        self.layout().size()
    }

    /// The chart drawn into an SVG document.
    pub fn layout(&self) -> Svg {
        let (left, right, plot_w, plot_h) = (72.0, 20.0, 520.0, 280.0);
        let entries: Vec<(&str, Color)> = self
            .series
            .iter()
            .map(|s| (s.name.as_str(), s.color))
            .collect();
        let top = header_height(&entries, left, plot_w);
        let bottom = top + plot_h;
        let width = (left + plot_w + right).max(text_width(&self.title, 15.0) + 16.0);
        let height = bottom + 44.0;
        let mut doc = Svg::new(width, height);
        doc.rect(0.0, 0.0, width.ceil(), height.ceil(), WHITE);
        header(&mut doc, &self.title, &entries, left, plot_w);
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        let fold = |f: fn(&(f64, f64)) -> f64| {
            pts()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                })
        };
        let (mut x_lo, mut x_hi) = fold(|p| p.0);
        if x_lo > x_hi {
            (x_lo, x_hi) = (0.0, 1.0);
        }
        let (y_lo, y_hi) = match self.y_range {
            Some(r) => r,
            None => {
                let (a, b) = fold(|p| p.1);
                if a > b {
                    (0.0, 1.0)
                } else {
                    let pad = (b - a) * 0.05;
                    (a - pad, b + pad)
                }
            }
        };
        let (x_lo, x_hi, x_step) = nice_range(x_lo, x_hi);
        let (y_lo, y_hi, y_step) = nice_range(y_lo, y_hi);
        let x_of = |x: f64| left + (x - x_lo) / (x_hi - x_lo) * plot_w;
        let y_of = |y: f64| bottom - (y - y_lo) / (y_hi - y_lo) * plot_h;
        y_axis(
            &mut doc,
            (left, plot_w, top, plot_h),
            (y_lo, y_hi, y_step),
            &self.y_label,
        );
        let mut t = x_lo;
        while t <= x_hi + x_step * 1e-6 {
            let x = x_of(t);
            axis_line(&mut doc, (x, bottom), (x, bottom + 5.0));
            doc.text((x, bottom + 18.0), &format_value(t), 11.0, Anchor::Middle);
            t += x_step;
        }
        doc.text(
            (left + plot_w / 2.0, bottom + 36.0),
            &self.x_label,
            12.0,
            Anchor::Middle,
        );
        axis_line(&mut doc, (left, top), (left, bottom));
        axis_line(&mut doc, (left, bottom), (left + plot_w, bottom));
        let clip = Bounds {
            x0: left,
            y0: top,
            x1: left + plot_w,
            y1: bottom,
        };
        doc.raw(&format!(
            r#"<clipPath id="plot-area"><rect x="{:.2}" y="{:.2}" width="{plot_w:.2}" height="{plot_h:.2}"/></clipPath>
<g clip-path="url(#plot-area)">
"#,
            clip.x0, clip.y0
        ));
        for s in &self.series {
            let points: Vec<(f64, f64)> = s.points.iter().map(|p| (x_of(p.0), y_of(p.1))).collect();
            for &p in &points {
                if p.1 >= top - 0.5 && p.1 <= bottom + 0.5 {
                    doc.circle(p, 3.0, Some(s.color), None);
                }
            }
            doc.polyline(&points, s.color, 2.0, 1.0);
        }
        doc.raw("</g>\n");
        doc
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        self.layout().to_svg()
    }

    /// The chart rasterised (the SVG document's picture, text included).
    pub fn to_png(&self) -> Result<RgbImage, VizError> {
        self.layout().to_png()
    }

    /// Writes SVG or PNG, chosen by the extension (`.svg` or `.png`).
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        save_document(path, &self.layout())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ticks() {
        assert_eq!(nice_range(0.0, 37.0), (0.0, 40.0, 10.0));
        assert_eq!(nice_range(0.0, 260.23).2, 50.0);
        let (lo, hi, step) = nice_range(3.0, 3.0);
        assert!((lo - 3.0).abs() < 1e-9 && (hi - 4.0).abs() < 1e-9 && (step - 0.2).abs() < 1e-12);
    }

    #[test]
    fn bars_are_drawn_in_their_colour_and_none_is_no_bar() {
        let mut c = BarChart::new("t", "y", vec!["a".into(), "b".into()]);
        c.series("s", Color(200, 0, 0), vec![Some(10.0), None]);
        let img = c.to_png().unwrap();
        let red = img.pixels().filter(|p| p.0 == [200, 0, 0]).count();
        assert!(red > 100);
        // Only category a has a bar: every red pixel lies in the left half of the plot.
        let (w, _) = c.size();
        assert!(img
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0 == [200, 0, 0])
            .all(|(x, _, _)| (x as f64) < 72.0 + (w as f64 - 88.0) / 2.0));
        assert!(c.to_svg().contains("n/a"));
    }

    #[test]
    fn value_labels_of_neighbouring_bars_never_overlap() {
        let mut c = BarChart::new(
            "Table 9",
            "time / s",
            vec![
                "astar-dwa".into(),
                "m-astar-dwa".into(),
                "astar-ga-dwa".into(),
            ],
        );
        c.value_decimals(2);
        c.series(
            "paper",
            SERIES_COLORS[0],
            vec![Some(1234.56), Some(40.46), Some(34.76)],
        );
        c.series(
            "ours",
            SERIES_COLORS[1],
            vec![Some(1233.21), Some(39.99), None],
        );
        c.series(
            "third",
            SERIES_COLORS[2],
            vec![Some(1200.0), Some(41.0), Some(35.5)],
        );
        let doc = c.layout();
        assert!(crate::svg::overlapping(doc.labels(), 0.0).is_empty());
    }
}
