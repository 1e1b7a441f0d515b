//! Bar charts and line charts, as SVG (with title, axis labels, tick labels, value labels and a
//! legend) and PNG (the same shapes without any text, so no font is needed).
//!
//! Both charts lay themselves out as a list of primitive shapes once, and both renderers draw
//! that list, so the PNG shows exactly the bars, lines, axes, ticks and legend swatches of the
//! SVG.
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
//! assert_eq!(bars.to_png().dimensions(), bars.size());
//!
//! let mut lines = LineChart::new("GA convergence", "generation", "fitness");
//! lines.series("best", palette::GOAL, vec![(0.0, 5.0), (1.0, 4.0), (2.0, 3.5)]);
//! assert!(lines.to_svg().contains("<polyline"));
//! assert_eq!(lines.to_png().dimensions(), lines.size());
//! ```

use crate::{escape, save_svg_or_png, Color, VizError};
use image::RgbImage;
use std::fmt::Write as _;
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
const CHAR_W: f64 = 6.6;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Anchor {
    Start,
    Middle,
    End,
}

#[derive(Clone, Debug)]
enum Shape {
    Rect {
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Color,
    },
    Line {
        a: (f64, f64),
        b: (f64, f64),
        color: Color,
        width: f64,
    },
    Polyline {
        points: Vec<(f64, f64)>,
        color: Color,
        width: f64,
        clip: (f64, f64, f64, f64),
    },
    Dot {
        at: (f64, f64),
        r: f64,
        color: Color,
    },
    Text {
        at: (f64, f64),
        text: String,
        size: f64,
        anchor: Anchor,
        rotate: f64,
    },
}

/// A laid-out chart: its size and shapes.
#[derive(Clone, Debug)]
struct Scene {
    width: u32,
    height: u32,
    shapes: Vec<Shape>,
}

impl Scene {
    fn to_svg(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"##,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(
            out,
            r##"<rect width="{}" height="{}" fill="#ffffff"/>"##,
            self.width, self.height
        );
        let mut clips = 0;
        for s in &self.shapes {
            match s {
                Shape::Rect { x, y, w, h, fill } => {
                    let _ = writeln!(
                        out,
                        r##"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}"/>"##,
                        fill.hex()
                    );
                }
                Shape::Line { a, b, color, width } => {
                    let _ = writeln!(
                        out,
                        r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="{width}"/>"##,
                        a.0,
                        a.1,
                        b.0,
                        b.1,
                        color.hex()
                    );
                }
                Shape::Polyline {
                    points,
                    color,
                    width,
                    clip,
                } => {
                    clips += 1;
                    let pts: Vec<String> = points
                        .iter()
                        .map(|p| format!("{:.2},{:.2}", p.0, p.1))
                        .collect();
                    let _ = writeln!(
                        out,
                        r##"<clipPath id="clip{clips}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath><polyline clip-path="url(#clip{clips})" points="{}" fill="none" stroke="{}" stroke-width="{width}" stroke-linejoin="round"/>"##,
                        clip.0,
                        clip.1,
                        clip.2 - clip.0,
                        clip.3 - clip.1,
                        pts.join(" "),
                        color.hex()
                    );
                }
                Shape::Dot { at, r, color } => {
                    let _ = writeln!(
                        out,
                        r##"<circle cx="{:.2}" cy="{:.2}" r="{r}" fill="{}"/>"##,
                        at.0,
                        at.1,
                        color.hex()
                    );
                }
                Shape::Text {
                    at,
                    text,
                    size,
                    anchor,
                    rotate,
                } => {
                    let anchor = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let transform = if *rotate != 0.0 {
                        format!(r##" transform="rotate({rotate} {:.2} {:.2})""##, at.0, at.1)
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        out,
                        r##"<text x="{:.2}" y="{:.2}" font-size="{size}" text-anchor="{anchor}"{transform}>{}</text>"##,
                        at.0,
                        at.1,
                        escape(text)
                    );
                }
            }
        }
        out.push_str("</svg>\n");
        out
    }

    fn to_png(&self) -> RgbImage {
        use imageproc::drawing::{draw_filled_circle_mut, draw_line_segment_mut};
        let mut img = RgbImage::from_pixel(self.width, self.height, WHITE.rgb());
        let (iw, ih) = (self.width as f64, self.height as f64);
        let thick = |img: &mut RgbImage, a: (f64, f64), b: (f64, f64), c: Color, w: f64| {
            let half = ((w - 1.0) / 2.0).round().max(0.0) as i32;
            for ox in -half..=half {
                for oy in -half..=half {
                    draw_line_segment_mut(
                        img,
                        ((a.0 + ox as f64) as f32, (a.1 + oy as f64) as f32),
                        ((b.0 + ox as f64) as f32, (b.1 + oy as f64) as f32),
                        c.rgb(),
                    );
                }
            }
        };
        for s in &self.shapes {
            match s {
                Shape::Rect { x, y, w, h, fill } => {
                    let x0 = x.round().clamp(0.0, iw) as u32;
                    let x1 = (x + w).round().clamp(0.0, iw) as u32;
                    let y0 = y.round().clamp(0.0, ih) as u32;
                    let y1 = (y + h).round().clamp(0.0, ih) as u32;
                    for py in y0..y1 {
                        for px in x0..x1 {
                            img.put_pixel(px, py, fill.rgb());
                        }
                    }
                }
                Shape::Line { a, b, color, width } => thick(&mut img, *a, *b, *color, *width),
                Shape::Polyline {
                    points,
                    color,
                    width,
                    clip,
                } => {
                    for seg in points.windows(2) {
                        if let Some((a, b)) = clip_segment(seg[0], seg[1], *clip) {
                            thick(&mut img, a, b, *color, *width);
                        }
                    }
                }
                Shape::Dot { at, r, color } => draw_filled_circle_mut(
                    &mut img,
                    (at.0.round() as i32, at.1.round() as i32),
                    r.round() as i32,
                    color.rgb(),
                ),
                Shape::Text { .. } => {}
            }
        }
        img
    }
}

/// Liang-Barsky: the part of segment `a`-`b` inside the rectangle `(x0, y0, x1, y1)`.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, y0, x1, y1): (f64, f64, f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Writes SVG or PNG by the extension.
fn save_scene(scene: &Scene, path: &Path) -> Result<(), VizError> {
    save_svg_or_png(path, || scene.to_svg(), || scene.to_png())
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `n` ticks over `range`.
fn nice_step(range: f64, n: f64) -> f64 {
    if !(range.is_finite() && range > 0.0) {
        return 1.0;
    }
    let raw = range / n;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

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

fn text(at: (f64, f64), s: &str, size: f64, anchor: Anchor, rotate: f64) -> Shape {
    Shape::Text {
        at,
        text: s.to_string(),
        size,
        anchor,
        rotate,
    }
}

/// A one-pixel line in the axis colour.
fn axis_line(a: (f64, f64), b: (f64, f64)) -> Shape {
    Shape::Line {
        a,
        b,
        color: AXIS,
        width: 1.0,
    }
}

/// The title and, below it, the legend from `left`, wrapping at `plot_w`; returns the top of
/// the plot area.
fn header(
    shapes: &mut Vec<Shape>,
    title: &str,
    entries: &[(&str, Color)],
    left: f64,
    plot_w: f64,
) -> f64 {
    shapes.push(text((left, 20.0), title, 15.0, Anchor::Start, 0.0));
    36.0 + legend(shapes, entries, left, 30.0, plot_w) + 8.0
}

/// The y axis of the plot area `(left, width, top, height)` over `(lo, hi, step)`: a grid line,
/// a tick and a label per step, and the rotated axis label at the left.
fn y_axis(
    shapes: &mut Vec<Shape>,
    (left, plot_w, top, plot_h): (f64, f64, f64, f64),
    (lo, hi, step): (f64, f64, f64),
    label: &str,
) {
    let bottom = top + plot_h;
    let mut t = lo;
    while t <= hi + step * 1e-6 {
        let y = bottom - (t - lo) / (hi - lo) * plot_h;
        shapes.push(Shape::Line {
            a: (left, y),
            b: (left + plot_w, y),
            color: GRID,
            width: 1.0,
        });
        shapes.push(axis_line((left - 5.0, y), (left, y)));
        shapes.push(text(
            (left - 8.0, y + 4.0),
            &format_value(t),
            11.0,
            Anchor::End,
            0.0,
        ));
        t += step;
    }
    shapes.push(text(
        (16.0, top + plot_h / 2.0),
        label,
        12.0,
        Anchor::Middle,
        -90.0,
    ));
}

/// Legend swatches in rows of at most `max_w` pixels from `(x, y)`; returns the height used.
fn legend(shapes: &mut Vec<Shape>, entries: &[(&str, Color)], x: f64, y: f64, max_w: f64) -> f64 {
    if entries.is_empty() {
        return 0.0;
    }
    let (mut lx, mut ly) = (x, y);
    for (name, color) in entries {
        let w = 20.0 + CHAR_W * name.chars().count() as f64 + 14.0;
        if lx > x && lx + w > x + max_w {
            lx = x;
            ly += 18.0;
        }
        shapes.push(Shape::Rect {
            x: lx,
            y: ly,
            w: 14.0,
            h: 12.0,
            fill: *color,
        });
        shapes.push(text((lx + 19.0, ly + 11.0), name, 12.0, Anchor::Start, 0.0));
        lx += w;
    }
    ly + 18.0 - y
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
        let s = self.layout();
        (s.width, s.height)
    }

    fn value(&self, s: usize, c: usize) -> Option<f64> {
        self.series[s]
            .values
            .get(c)
            .copied()
            .flatten()
            .filter(|v| v.is_finite())
    }

    fn layout(&self) -> Scene {
        let ns = self.series.len().max(1) as f64;
        let nc = self.categories.len().max(1) as f64;
        let bar_w = if ns <= 2.0 { 26.0 } else { 18.0 };
        let group_w = ns * bar_w + 22.0;
        let plot_w = (nc * group_w).max(420.0);
        let group_w = plot_w / nc;
        let longest = self
            .categories
            .iter()
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(0) as f64
            * CHAR_W;
        let rotate = longest > group_w - 4.0;
        let label_h = if rotate {
            longest * 0.574 + 16.0 // sin 35°
        } else {
            20.0
        };
        let left = 72.0;
        let right = 16.0;
        let width = (left + plot_w + right).ceil();
        let mut shapes = Vec::new();
        let entries: Vec<(&str, Color)> = self
            .series
            .iter()
            .map(|s| (s.name.as_str(), s.color))
            .collect();
        let top = header(&mut shapes, &self.title, &entries, left, plot_w);
        let plot_h = 260.0;
        let bottom = top + plot_h;
        let height = (bottom + label_h + 12.0).ceil();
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
            &mut shapes,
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
                        shapes.push(Shape::Rect {
                            x: x + 1.0,
                            y,
                            w: bar_w - 2.0,
                            h: h.max(1.0),
                            fill: series.color,
                        });
                        if self.value_labels {
                            let ly = if v >= 0.0 { y - 3.0 } else { y + h + 10.0 };
                            let label = match self.decimals {
                                Some(d) => format!("{v:.d$}"),
                                None => format_value(v),
                            };
                            shapes.push(text(
                                (x + bar_w / 2.0, ly),
                                &label,
                                9.0,
                                Anchor::Middle,
                                0.0,
                            ));
                        }
                    }
                    None => {
                        if self.value_labels {
                            shapes.push(text(
                                (x + bar_w / 2.0, zero - 3.0),
                                "n/a",
                                9.0,
                                Anchor::Middle,
                                0.0,
                            ));
                        }
                    }
                }
            }
            let cx = gx + group_w / 2.0;
            if rotate {
                shapes.push(text(
                    (cx + 4.0, bottom + 14.0),
                    name,
                    11.0,
                    Anchor::End,
                    -35.0,
                ));
            } else {
                shapes.push(text((cx, bottom + 16.0), name, 11.0, Anchor::Middle, 0.0));
            }
            shapes.push(axis_line((cx, bottom), (cx, bottom + 4.0)));
        }
        shapes.push(axis_line((left, top), (left, bottom)));
        shapes.push(axis_line((left, zero), (left + plot_w, zero)));
        Scene {
            width: width as u32,
            height: height as u32,
            shapes,
        }
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        self.layout().to_svg()
    }

    /// The chart's shapes as an RGB image of [`size`](Self::size), without text.
    pub fn to_png(&self) -> RgbImage {
        self.layout().to_png()
    }

    /// Writes SVG or PNG, chosen by the extension (`.svg` or `.png`).
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        save_scene(&self.layout(), path)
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
        let s = self.layout();
        (s.width, s.height)
    }

    fn layout(&self) -> Scene {
        let (left, right, plot_w, plot_h) = (72.0, 20.0, 520.0, 280.0);
        let mut shapes = Vec::new();
        let entries: Vec<(&str, Color)> = self
            .series
            .iter()
            .map(|s| (s.name.as_str(), s.color))
            .collect();
        let top = header(&mut shapes, &self.title, &entries, left, plot_w);
        let bottom = top + plot_h;
        let width = left + plot_w + right;
        let height = bottom + 44.0;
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
            &mut shapes,
            (left, plot_w, top, plot_h),
            (y_lo, y_hi, y_step),
            &self.y_label,
        );
        let mut t = x_lo;
        while t <= x_hi + x_step * 1e-6 {
            let x = x_of(t);
            shapes.push(axis_line((x, bottom), (x, bottom + 5.0)));
            shapes.push(text(
                (x, bottom + 18.0),
                &format_value(t),
                11.0,
                Anchor::Middle,
                0.0,
            ));
            t += x_step;
        }
        shapes.push(text(
            (left + plot_w / 2.0, bottom + 36.0),
            &self.x_label,
            12.0,
            Anchor::Middle,
            0.0,
        ));
        shapes.push(axis_line((left, top), (left, bottom)));
        shapes.push(axis_line((left, bottom), (left + plot_w, bottom)));
        let clip = (left, top, left + plot_w, bottom);
        for s in &self.series {
            let points: Vec<(f64, f64)> = s.points.iter().map(|p| (x_of(p.0), y_of(p.1))).collect();
            for &p in &points {
                if p.1 >= top - 0.5 && p.1 <= bottom + 0.5 {
                    shapes.push(Shape::Dot {
                        at: p,
                        r: 3.0,
                        color: s.color,
                    });
                }
            }
            shapes.push(Shape::Polyline {
                points,
                color: s.color,
                width: 2.0,
                clip,
            });
        }
        Scene {
            width: width as u32,
            height: height as u32,
            shapes,
        }
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        self.layout().to_svg()
    }

    /// The chart's shapes as an RGB image of [`size`](Self::size), without text.
    pub fn to_png(&self) -> RgbImage {
        self.layout().to_png()
    }

    /// Writes SVG or PNG, chosen by the extension (`.svg` or `.png`).
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        save_scene(&self.layout(), path)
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
    fn clipping() {
        let r = (0.0, 0.0, 10.0, 10.0);
        assert_eq!(
            clip_segment((-5.0, 5.0), (15.0, 5.0), r),
            Some(((0.0, 5.0), (10.0, 5.0)))
        );
        assert_eq!(clip_segment((-5.0, -5.0), (-1.0, 20.0), r), None);
    }

    #[test]
    fn bars_are_drawn_in_their_colour_and_none_is_no_bar() {
        let mut c = BarChart::new("t", "y", vec!["a".into(), "b".into()]);
        c.series("s", Color(200, 0, 0), vec![Some(10.0), None]);
        let img = c.to_png();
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
}
