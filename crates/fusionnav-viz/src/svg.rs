//! The one drawing stack: an SVG document built element by element, and its PNG rasterised by
//! `resvg` (tiny-skia) with the font embedded in this crate, so the PNG shows the same picture as
//! the SVG, text included.
//!
//! Every figure, chart and animation of this crate draws into an [`Svg`]. Coordinates are SVG
//! pixels (y down). Text is set in DejaVu Sans ([`FONT_FAMILY`], embedded; see
//! `assets/fonts/SOURCE.md`), and every text element's box is kept ([`Svg::labels`]) so layouts
//! can avoid overlapping labels ([`Svg::place_label`]) and tests can check that none overlap.
//!
//! ```
//! use fusionnav_viz::svg::{Anchor, Svg};
//! use fusionnav_viz::Color;
//! let mut doc = Svg::new(120.0, 40.0);
//! doc.rect(0.0, 0.0, 120.0, 40.0, Color(255, 255, 255));
//! doc.text((4.0, 20.0), "Hello", 14.0, Anchor::Start);
//! let png = doc.to_png().unwrap();
//! assert_eq!(png.dimensions(), (120, 40));
//! // The text is in the PNG: dark pixels in the text's box.
//! let b = doc.labels()[0];
//! assert!(png.enumerate_pixels().any(|(x, y, p)| b.contains(x as f64, y as f64) && p.0[0] < 100));
//! ```

use crate::{escape, Color, VizError};
use image::RgbImage;
use std::fmt::Write as _;
use std::sync::{Arc, OnceLock};

/// The embedded font: DejaVu Sans 2.37 (Bitstream Vera licence, `assets/fonts/LICENSE-DejaVu`).
pub const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The font family every text element names.
pub const FONT_FAMILY: &str = "DejaVu Sans";

/// Horizontal text alignment at the given point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// An axis-aligned box in SVG pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl Bounds {
    /// Whether two boxes share interior area (touching edges do not count).
    ///
    /// ```
    /// use fusionnav_viz::svg::Bounds;
    /// let a = Bounds { x0: 0.0, y0: 0.0, x1: 10.0, y1: 10.0 };
    /// assert!(a.overlaps(&Bounds { x0: 9.0, y0: 9.0, x1: 12.0, y1: 12.0 }));
    /// assert!(!a.overlaps(&Bounds { x0: 10.0, y0: 0.0, x1: 12.0, y1: 10.0 }));
    /// ```
    pub fn overlaps(&self, o: &Bounds) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether the point lies inside.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }

    /// The box grown by `m` on every side.
    pub fn grown(&self, m: f64) -> Bounds {
        Bounds {
            x0: self.x0 - m,
            y0: self.y0 - m,
            x1: self.x1 + m,
            y1: self.y1 + m,
        }
    }
}

fn face() -> Option<ttf_parser::Face<'static>> {
    ttf_parser::Face::parse(FONT, 0).ok()
}

/// Width in pixels of `text` set in the embedded font at `size` px (sum of the glyph advances;
/// the layouts of this crate use it to place labels).
///
/// ```
/// let w = fusionnav_viz::svg::text_width("0000", 10.0);
/// assert!((w - 4.0 * 6.362).abs() < 0.01); // DejaVu Sans digits: 1303 of 2048 units
/// ```
pub fn text_width(text: &str, size: f64) -> f64 {
    let Some(face) = face() else {
        return 0.6 * size * text.chars().count() as f64;
    };
    let upem = face.units_per_em() as f64;
    let units: f64 = text
        .chars()
        .map(|c| {
            face.glyph_index(c)
                .and_then(|g| face.glyph_hor_advance(g))
                .unwrap_or(1233) as f64
        })
        .sum();
    units * size / upem
}

/// The box of a text element: baseline at `at.1`, ascent 0.93 and descent 0.24 of `size`
/// (DejaVu Sans' line box, as resvg lays it out), aligned by `anchor`, rotated by `rotate`
/// degrees (clockwise, as SVG) about `at`.
pub fn text_bounds(at: (f64, f64), text: &str, size: f64, anchor: Anchor, rotate: f64) -> Bounds {
    let w = text_width(text, size);
    let x0 = match anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => -w / 2.0,
        Anchor::End => -w,
    };
    let corners = [
        (x0, -0.93 * size),
        (x0 + w, -0.93 * size),
        (x0, 0.24 * size),
        (x0 + w, 0.24 * size),
    ];
    let (s, c) = rotate.to_radians().sin_cos();
    let mut b = Bounds {
        x0: f64::INFINITY,
        y0: f64::INFINITY,
        x1: f64::NEG_INFINITY,
        y1: f64::NEG_INFINITY,
    };
    for (x, y) in corners {
        let (rx, ry) = (at.0 + x * c - y * s, at.1 + x * s + y * c);
        b.x0 = b.x0.min(rx);
        b.x1 = b.x1.max(rx);
        b.y0 = b.y0.min(ry);
        b.y1 = b.y1.max(ry);
    }
    b
}

/// An SVG document under construction.
#[derive(Clone, Debug)]
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
    labels: Vec<Bounds>,
}

fn pts(points: &[(f64, f64)]) -> String {
    let mut s = String::with_capacity(points.len() * 12);
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{:.2},{:.2}", p.0, p.1);
    }
    s
}

impl Svg {
    /// An empty document of `width` x `height` pixels.
    pub fn new(width: f64, height: f64) -> Self {
        Self {
            width: width.ceil().max(1.0),
            height: height.ceil().max(1.0),
            body: String::new(),
            labels: Vec::new(),
        }
    }

    /// Width and height in pixels (also the PNG's).
    pub fn size(&self) -> (u32, u32) {
        (self.width as u32, self.height as u32)
    }

    /// A filled rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: Color) -> &mut Self {
        let _ = writeln!(
            self.body,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}"/>"#,
            fill.hex()
        );
        self
    }

    /// A rectangle outline.
    pub fn rect_outline(&mut self, x: f64, y: f64, w: f64, h: f64, stroke: Color, width: f64) {
        let _ = writeln!(
            self.body,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="none" stroke="{}" stroke-width="{width:.2}"/>"#,
            stroke.hex()
        );
    }

    /// A straight line.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: Color, width: f64) -> &mut Self {
        let _ = writeln!(
            self.body,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="{width:.2}"/>"#,
            a.0,
            a.1,
            b.0,
            b.1,
            stroke.hex()
        );
        self
    }

    /// An open polyline with round joins and caps, at `opacity` (0-1).
    pub fn polyline(
        &mut self,
        points: &[(f64, f64)],
        stroke: Color,
        width: f64,
        opacity: f64,
    ) -> &mut Self {
        if points.len() < 2 {
            return self;
        }
        let op = if opacity < 1.0 {
            format!(r#" stroke-opacity="{:.3}""#, opacity.max(0.0))
        } else {
            String::new()
        };
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linejoin="round" stroke-linecap="round"{op}/>"#,
            pts(points),
            stroke.hex()
        );
        self
    }

    /// A circle, filled and/or outlined.
    pub fn circle(
        &mut self,
        c: (f64, f64),
        r: f64,
        fill: Option<Color>,
        stroke: Option<(Color, f64)>,
    ) -> &mut Self {
        let fill = fill.map_or("none".to_string(), |f| f.hex());
        let stroke = stroke.map_or(String::new(), |(s, w)| {
            format!(r#" stroke="{}" stroke-width="{w:.2}""#, s.hex())
        });
        let _ = writeln!(
            self.body,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{r:.2}" fill="{fill}"{stroke}/>"#,
            c.0, c.1
        );
        self
    }

    /// A closed polygon, filled, with an outline.
    pub fn polygon(
        &mut self,
        points: &[(f64, f64)],
        fill: Color,
        stroke: Option<(Color, f64)>,
    ) -> &mut Self {
        let stroke = stroke.map_or(String::new(), |(s, w)| {
            format!(r#" stroke="{}" stroke-width="{w:.2}""#, s.hex())
        });
        let _ = writeln!(
            self.body,
            r#"<polygon points="{}" fill="{}"{stroke}/>"#,
            pts(points),
            fill.hex()
        );
        self
    }

    /// A text element (black), its box recorded in [`labels`](Self::labels); returns the box.
    pub fn text(&mut self, at: (f64, f64), text: &str, size: f64, anchor: Anchor) -> Bounds {
        self.text_rotated(at, text, size, anchor, 0.0)
    }

    /// A text element rotated by `rotate` degrees (clockwise) about `at`.
    pub fn text_rotated(
        &mut self,
        at: (f64, f64),
        text: &str,
        size: f64,
        anchor: Anchor,
        rotate: f64,
    ) -> Bounds {
        let a = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let transform = if rotate != 0.0 {
            format!(r#" transform="rotate({rotate} {:.2} {:.2})""#, at.0, at.1)
        } else {
            String::new()
        };
        let _ = writeln!(
            self.body,
            r#"<text x="{:.2}" y="{:.2}" font-size="{size}" text-anchor="{a}"{transform}>{}</text>"#,
            at.0,
            at.1,
            escape(text)
        );
        let b = text_bounds(at, text, size, anchor, rotate);
        self.labels.push(b);
        b
    }

    /// Places `text` at the first of `candidates` (each a point and an anchor) whose box stays
    /// inside `area` and overlaps no label placed so far (with a 1 px gap); returns the box, or
    /// `None` (and draws nothing) when every candidate collides.
    pub fn place_label(
        &mut self,
        candidates: &[((f64, f64), Anchor)],
        text: &str,
        size: f64,
        area: Bounds,
    ) -> Option<Bounds> {
        for &(at, anchor) in candidates {
            let b = text_bounds(at, text, size, anchor, 0.0);
            let inside = b.x0 >= area.x0 && b.x1 <= area.x1 && b.y0 >= area.y0 && b.y1 <= area.y1;
            if inside && !self.labels.iter().any(|l| l.grown(1.0).overlaps(&b)) {
                return Some(self.text(at, text, size, anchor));
            }
        }
        None
    }

    /// Appends raw SVG markup (groups, clip paths, animations) as it is.
    pub fn raw(&mut self, markup: &str) -> &mut Self {
        self.body.push_str(markup);
        self
    }

    /// The box of every text element, in drawing order.
    pub fn labels(&self) -> &[Bounds] {
        &self.labels
    }

    /// The document as SVG text.
    pub fn to_svg(&self) -> String {
        let mut out = String::with_capacity(self.body.len() + 300);
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="{FONT_FAMILY}, sans-serif" font-size="12">"#,
            w = self.width,
            h = self.height
        );
        out.push_str(&self.body);
        out.push_str("</svg>\n");
        out
    }

    /// The document rasterised by resvg at one pixel per SVG unit, on white.
    pub fn to_png(&self) -> Result<RgbImage, VizError> {
        rasterise(&self.to_svg())
    }
}

fn options() -> &'static resvg::usvg::Options<'static> {
    static OPTIONS: OnceLock<resvg::usvg::Options<'static>> = OnceLock::new();
    OPTIONS.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(FONT.to_vec());
        resvg::usvg::Options {
            font_family: FONT_FAMILY.to_string(),
            fontdb: Arc::new(db),
            ..resvg::usvg::Options::default()
        }
    })
}

/// Parses an SVG document with the embedded font (no system font, no file or network access).
pub fn parse(svg: &str) -> Result<resvg::usvg::Tree, VizError> {
    resvg::usvg::Tree::from_str(svg, options()).map_err(|e| VizError::Svg(e.to_string()))
}

/// Rasterises an SVG document (any, e.g. one read back from a file) at its own size, on white.
pub fn rasterise(svg: &str) -> Result<RgbImage, VizError> {
    let tree = parse(svg)?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| VizError::Svg(format!("empty size {size:?}")))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    // Opaque on white: the premultiplied colour is the colour.
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    RgbImage::from_raw(size.width(), size.height(), rgb)
        .ok_or_else(|| VizError::Svg("pixel buffer of the wrong size".into()))
}

/// The boxes of the text elements of an SVG document as resvg lays them out with the embedded
/// font (glyph outlines, in document pixels): the independent measure that tests compare
/// labels with.
pub fn rendered_text_boxes(svg: &str) -> Result<Vec<(String, Bounds)>, VizError> {
    fn walk(g: &resvg::usvg::Group, out: &mut Vec<(String, Bounds)>) {
        for n in g.children() {
            match n {
                resvg::usvg::Node::Group(g) => walk(g, out),
                resvg::usvg::Node::Text(t) => {
                    let r = t.abs_bounding_box();
                    let s: String = t.chunks().iter().map(|c| c.text()).collect();
                    out.push((
                        s,
                        Bounds {
                            x0: r.left() as f64,
                            y0: r.top() as f64,
                            x1: r.right() as f64,
                            y1: r.bottom() as f64,
                        },
                    ));
                }
                _ => {}
            }
        }
    }
    let tree = parse(svg)?;
    let mut out = Vec::new();
    walk(tree.root(), &mut out);
    Ok(out)
}

/// Pairs of text boxes (by index) that overlap by more than `tolerance` pixels each way.
pub fn overlapping(boxes: &[Bounds], tolerance: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for i in 0..boxes.len() {
        for j in i + 1..boxes.len() {
            if boxes[i]
                .grown(-tolerance)
                .overlaps(&boxes[j].grown(-tolerance))
            {
                out.push((i, j));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measured_boxes_hold_the_rendered_glyphs() {
        let mut doc = Svg::new(300.0, 120.0);
        doc.text((10.0, 30.0), "Navigation time / s", 13.0, Anchor::Start);
        doc.text((150.0, 60.0), "40.46", 9.0, Anchor::Middle);
        doc.text_rotated((20.0, 110.0), "y label", 12.0, Anchor::Middle, -90.0);
        let rendered = rendered_text_boxes(&doc.to_svg()).unwrap();
        assert_eq!(rendered.len(), 3);
        for ((_, r), m) in rendered.iter().zip(doc.labels()) {
            // The estimate holds the glyphs, within a pixel.
            assert!(m.grown(1.0).contains(r.x0, r.y0), "{m:?} vs {r:?}");
            assert!(m.grown(1.0).contains(r.x1, r.y1), "{m:?} vs {r:?}");
        }
    }

    #[test]
    fn labels_placed_around_each_other() {
        let mut doc = Svg::new(200.0, 100.0);
        let area = Bounds {
            x0: 0.0,
            y0: 0.0,
            x1: 200.0,
            y1: 100.0,
        };
        let at = (100.0, 50.0);
        let c = [
            (at, Anchor::Start),
            ((at.0, at.1 + 14.0), Anchor::Start),
            ((at.0, at.1 - 14.0), Anchor::Start),
        ];
        for _ in 0..3 {
            assert!(doc.place_label(&c, "replan 1.0 s", 10.0, area).is_some());
        }
        assert!(doc.place_label(&c, "replan 1.0 s", 10.0, area).is_none());
        assert!(overlapping(doc.labels(), 0.0).is_empty());
    }
}
