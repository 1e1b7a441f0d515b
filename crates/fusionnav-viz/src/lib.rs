//! Pictures of fusionnav maps, searches, paths and trajectories, as SVG and PNG.
//!
//! Every picture is one SVG document ([`svg::Svg`]); its PNG is that document rasterised by
//! resvg with the embedded font, so both show the same picture, text included.
//!
//! A [`Figure`] is a list of layers drawn in order over a map. Coordinates are grid units with y
//! up, as inside [`OccupancyGrid`]: the centre of cell (x, y) is (x + 0.5, y + 0.5). A figure of
//! a map ([`Figure::map`]) shows only the known part of it (every cell that is not unknown, with
//! a margin), axes in world metres (the map frame; along the grid's axes when the origin is
//! rotated), a scale bar, the title, and a legend of what is drawn.
//!
//! ```
//! use fusionnav::grid::{Cell, OccupancyGrid};
//! use fusionnav_viz::{Figure, palette};
//! let grid = OccupancyGrid::new(4, 3, 1.0).unwrap();
//! let mut fig = Figure::map(&grid);
//! fig.title("a path");
//! fig.path(&[Cell::new(0, 0), Cell::new(3, 2)], palette::PATH, "path");
//! let svg = fig.to_svg();
//! assert!(svg.starts_with("<svg") && svg.contains(">a path<") && svg.contains(">path<"));
//! let png = fig.to_png().unwrap();
//! assert_eq!(png.dimensions(), fig.size());
//! ```

pub mod animation;
pub mod chart;
pub mod episode;
pub mod experiment;
pub mod report;
pub mod svg;
pub mod tuning;
pub mod viewer;

use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid, Origin};
use image::RgbImage;
use std::path::Path;
use svg::{Anchor, Bounds, Svg};

/// An RGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color(pub u8, pub u8, pub u8);

impl Color {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }

    /// The colour `t` (0-1) of the way from `self` to `other`.
    ///
    /// ```
    /// use fusionnav_viz::Color;
    /// assert_eq!(Color(0, 0, 0).mix(Color(200, 100, 50), 0.5), Color(100, 50, 25));
    /// ```
    pub fn mix(self, other: Color, t: f64) -> Color {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let m = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * t).round() as u8;
        Color(m(self.0, other.0), m(self.1, other.1), m(self.2, other.2))
    }
}

/// The colours of every figure: each thing a figure can draw has its own.
pub mod palette {
    use super::Color;
    /// Free space.
    pub const FREE: Color = Color(255, 255, 255);
    /// Known static obstacles (paper: black cells).
    pub const OBSTACLE: Color = Color(0, 0, 0);
    /// Unknown cells of the map (a clear blue, unlike the grey of explored cells).
    pub const UNKNOWN: Color = Color(150, 175, 220);
    /// Cells expanded by a search (paper: gray cells).
    pub const EXPLORED: Color = Color(212, 212, 212);
    /// Obstacles the robot did not know (paper: gray cells in Figures 11-12).
    pub const UNKNOWN_OBSTACLE: Color = Color(110, 110, 110);
    /// Low end of the inflation / costmap ramp (far from obstacles).
    pub const INFLATED_LOW: Color = Color(255, 228, 242);
    /// High end of the inflation / costmap ramp (at the inscribed radius).
    pub const INFLATED_HIGH: Color = Color(196, 48, 150);
    /// Moving obstacles (paper: yellow cells).
    pub const MOVING: Color = Color(230, 190, 0);
    /// Start marker (paper: blue triangle).
    pub const START: Color = Color(30, 80, 220);
    /// Goal marker (paper: green circle).
    pub const GOAL: Color = Color(20, 170, 60);
    /// A planned path.
    pub const PATH: Color = Color(220, 30, 30);
    /// A second path to compare with.
    pub const PATH_B: Color = Color(30, 120, 230);
    /// Key nodes of a global path (hollow squares).
    pub const KEY_NODE: Color = Color(240, 120, 0);
    /// The local planner's sub-goal (diamond).
    pub const SUBGOAL: Color = Color(0, 185, 205);
    /// A driven trajectory (where it is not coloured by speed).
    pub const TRAJECTORY: Color = Color(140, 40, 180);
    /// Slow end of the speed ramp of a trajectory (navy).
    pub const SLOW: Color = Color(30, 30, 120);
    /// Middle of the speed ramp (teal).
    pub const MEDIUM: Color = Color(0, 150, 150);
    /// Fast end of the speed ramp (lime).
    pub const FAST: Color = Color(150, 220, 0);
    /// Events: collision, stuck.
    pub const ALERT: Color = Color(200, 0, 0);
    /// Events: replan, recovery.
    pub const EVENT: Color = Color(120, 60, 0);
}

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A triangle pointing up (the paper's start).
    Triangle,
    /// A filled circle (the paper's goal).
    Circle,
    /// A small hollow square (key nodes).
    Square,
    /// A diamond (the sub-goal).
    Diamond,
    /// An X (collisions and other events).
    Cross,
}

#[derive(Clone, Debug)]
enum Layer {
    Cells {
        cells: Vec<Cell>,
        fill: Color,
    },
    Ramp {
        cells: Vec<(Cell, f64)>,
        low: Color,
        high: Color,
    },
    Polyline {
        points: Vec<(f64, f64)>,
        stroke: Color,
        width_px: f64,
        opacity: f64,
    },
    Marker {
        at: (f64, f64),
        shape: Marker,
        fill: Color,
        size_px: f64,
    },
    Disc {
        center: (f64, f64),
        radius: f64,
        stroke: Color,
    },
    Note {
        at: (f64, f64),
        text: String,
    },
}

/// A legend entry: a swatch, or a ramp between two colours with its end labels.
#[derive(Clone, Debug)]
struct LegendEntry {
    label: String,
    /// One swatch, or several for a ramp.
    swatches: Vec<Color>,
}

/// A picture over a map.
#[derive(Clone, Debug)]
pub struct Figure {
    width: u32,
    height: u32,
    resolution: f64,
    origin: Origin,
    /// Shown cells: x0..x1, y0..y1 (exclusive ends).
    view: (u32, u32, u32, u32),
    cell_px: u32,
    axes: bool,
    title: Option<String>,
    layers: Vec<Layer>,
    legend: Vec<LegendEntry>,
}

/// The centre of a cell in grid units.
pub fn cell_center(c: Cell) -> (f64, f64) {
    (c.x as f64 + 0.5, c.y as f64 + 0.5)
}

/// Left margin (y tick labels and axis label) when axes are drawn, px.
const AXIS_LEFT: f64 = 62.0;
/// Below the map when axes are drawn (x tick labels and axis label), px.
const AXIS_BOTTOM: f64 = 36.0;
/// Right margin when axes are drawn (the last x tick label), px.
const AXIS_RIGHT: f64 = 18.0;
/// Height of the title row, px.
const TITLE_H: f64 = 26.0;
/// Height of a legend row, px.
const ROW_H: f64 = 18.0;

/// A "nice" step (1, 2 or 5 times a power of ten) giving about `n` steps over `range`.
pub fn nice_step(range: f64, n: f64) -> f64 {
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

/// A tick value as text: no more decimals than the step needs.
fn tick_label(v: f64, step: f64) -> String {
    let d = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let s = format!("{v:.d$}");
    if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_string()
    } else {
        s
    }
}

impl Figure {
    /// An empty canvas of `width` x `height` cells of 1 m, without axes; the pixel size per cell
    /// is chosen so the picture is about 600-1000 pixels across (at least 1, at most 24 pixels
    /// per cell).
    pub fn new(width: u32, height: u32) -> Self {
        let mut fig = Self {
            width,
            height,
            resolution: 1.0,
            origin: Origin::default(),
            view: (0, 0, width, height),
            cell_px: 1,
            axes: false,
            title: None,
            layers: Vec::new(),
            legend: Vec::new(),
        };
        fig.fit_cell_px();
        fig
    }

    fn fit_cell_px(&mut self) {
        let (x0, y0, x1, y1) = self.view;
        let longest = (x1 - x0).max(y1 - y0).max(1);
        self.cell_px = (1000 / longest).clamp(1, 24);
    }

    /// A figure of the grid: occupied cells black, unknown cells blue, cropped to the known area
    /// ([`crop_to_known`](Self::crop_to_known)), with world axes and a scale bar.
    pub fn map(grid: &OccupancyGrid) -> Self {
        let mut fig = Self::new(grid.width(), grid.height());
        fig.resolution = grid.resolution();
        fig.origin = grid.origin();
        fig.axes = true;
        let mut occupied = Vec::new();
        let mut unknown = Vec::new();
        for (i, s) in grid.states().iter().enumerate() {
            match s {
                CellState::Occupied => occupied.push(grid.cell_of(i)),
                CellState::Unknown => unknown.push(grid.cell_of(i)),
                CellState::Free => {}
            }
        }
        fig.cells(unknown, palette::UNKNOWN, "unknown");
        fig.cells(occupied, palette::OBSTACLE, "occupied");
        fig.crop_to_known(grid);
        fig
    }

    /// Shows only the cells that are not unknown, with a margin of 5 % of that area's larger
    /// side (at least 2 cells), clipped to the grid; the whole grid when every cell is unknown.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    /// let mut grid = OccupancyGrid::new(100, 100, 0.05).unwrap();
    /// for (i, s) in grid.states().to_vec().iter().enumerate() {
    ///     let c = grid.cell_of(i);
    ///     if !(40..60).contains(&c.x) || !(30..50).contains(&c.y) {
    ///         grid.set(c, CellState::Unknown);
    ///     }
    /// }
    /// let fig = fusionnav_viz::Figure::map(&grid);
    /// assert_eq!(fig.view(), (38, 28, 62, 52));
    /// ```
    pub fn crop_to_known(&mut self, grid: &OccupancyGrid) -> &mut Self {
        self.view = known_view(grid);
        self.fit_cell_px();
        self
    }

    /// Shows the whole grid.
    pub fn full_extent(&mut self) -> &mut Self {
        self.view = (0, 0, self.width, self.height);
        self.fit_cell_px();
        self
    }

    /// The cells shown: `(x0, y0, x1, y1)`, ends exclusive.
    pub fn view(&self) -> (u32, u32, u32, u32) {
        self.view
    }

    /// Pixels per cell.
    pub fn cell_px(&self) -> u32 {
        self.cell_px
    }

    /// Sets the pixels per cell (at least 1).
    pub fn set_cell_px(&mut self, px: u32) -> &mut Self {
        self.cell_px = px.max(1);
        self
    }

    /// Whether world axes and a scale bar are drawn (on for [`Figure::map`]).
    pub fn set_axes(&mut self, on: bool) -> &mut Self {
        self.axes = on;
        self
    }

    /// Sets the title.
    pub fn title(&mut self, title: impl Into<String>) -> &mut Self {
        self.title = Some(title.into());
        self
    }

    fn label(&mut self, label: &str, color: Color, ramp: Option<Color>) {
        let swatches = match ramp {
            Some(high) => (0..5).map(|k| color.mix(high, k as f64 / 4.0)).collect(),
            None => vec![color],
        };
        self.label_swatches(label, swatches);
    }

    fn label_swatches(&mut self, label: &str, swatches: Vec<Color>) {
        if !label.is_empty() && !self.legend.iter().any(|e| e.label == label) {
            self.legend.push(LegendEntry {
                label: label.to_string(),
                swatches,
            });
        }
    }

    /// Adds a legend entry without drawing anything, for shapes drawn by an overlay
    /// ([`to_svg_with`](Self::to_svg_with)); an empty or repeated label is ignored.
    pub fn legend_entry(&mut self, label: &str, color: Color) -> &mut Self {
        self.label(label, color, None);
        self
    }

    /// Adds a legend entry for a colour ramp: `ramp(t)` for t in 0-1, shown as five swatches.
    pub fn legend_ramp(&mut self, label: &str, ramp: impl Fn(f64) -> Color) -> &mut Self {
        self.label_swatches(label, (0..5).map(|k| ramp(k as f64 / 4.0)).collect());
        self
    }

    /// Fills cells; a non-empty label adds a legend entry when there is any cell.
    pub fn cells(&mut self, cells: Vec<Cell>, fill: Color, label: &str) -> &mut Self {
        if !cells.is_empty() {
            self.label(label, fill, None);
            self.layers.push(Layer::Cells { cells, fill });
        }
        self
    }

    /// Fills cells with a colour ramp: `(cell, t)`, `t` in 0-1 from `low` to `high` (quantised to
    /// 16 steps); a legend ramp entry when there is any cell.
    pub fn ramp_cells(
        &mut self,
        cells: Vec<(Cell, f64)>,
        low: Color,
        high: Color,
        label: &str,
    ) -> &mut Self {
        if !cells.is_empty() {
            self.label(label, low, Some(high));
            self.layers.push(Layer::Ramp { cells, low, high });
        }
        self
    }

    /// The inflation around the grid's obstacles as a ramp, Nav2's inflation layer's shape:
    /// free cells within `inscribed_m` of an obstacle at the ramp's top, then fading with the
    /// distance out to `inflation_m`.
    pub fn inflation(
        &mut self,
        grid: &OccupancyGrid,
        inscribed_m: f64,
        inflation_m: f64,
    ) -> &mut Self {
        let field = DistanceField::new(grid);
        let span = (inflation_m - inscribed_m).max(1e-9);
        let cells: Vec<(Cell, f64)> = (0..grid.len())
            .filter(|&i| grid.states()[i] == CellState::Free)
            .filter_map(|i| {
                let d = field.at_index(i);
                (d > 0.0 && d <= inflation_m).then(|| {
                    let t = if d <= inscribed_m {
                        1.0
                    } else {
                        0.85 * (1.0 - (d - inscribed_m) / span)
                    };
                    (grid.cell_of(i), t)
                })
            })
            .collect();
        self.ramp_cells(
            cells,
            palette::INFLATED_LOW,
            palette::INFLATED_HIGH,
            &if inflation_m > inscribed_m {
                format!("inflation (robot {inscribed_m:.2} m, out to {inflation_m:.2} m)")
            } else {
                format!("inflated by the robot radius, {inscribed_m:.2} m")
            },
        )
    }

    /// Draws a polyline through points in grid units.
    pub fn polyline(
        &mut self,
        points: Vec<(f64, f64)>,
        stroke: Color,
        width_px: f64,
        label: &str,
    ) -> &mut Self {
        self.polyline_faded(points, stroke, width_px, 1.0, label)
    }

    /// [`polyline`](Self::polyline) at `opacity` (0-1).
    pub fn polyline_faded(
        &mut self,
        points: Vec<(f64, f64)>,
        stroke: Color,
        width_px: f64,
        opacity: f64,
        label: &str,
    ) -> &mut Self {
        if points.len() >= 2 {
            self.label(label, stroke, None);
            self.layers.push(Layer::Polyline {
                points,
                stroke,
                width_px,
                opacity,
            });
        }
        self
    }

    /// Draws a path through cell centres.
    pub fn path(&mut self, cells: &[Cell], stroke: Color, label: &str) -> &mut Self {
        let width = self.line_px(0.35);
        self.polyline(
            cells.iter().map(|&c| cell_center(c)).collect(),
            stroke,
            width,
            label,
        )
    }

    /// A line width of `fraction` of a cell, at least 1.5 px and at most 6 px.
    pub fn line_px(&self, fraction: f64) -> f64 {
        (self.cell_px as f64 * fraction).clamp(1.5, 6.0)
    }

    /// Places a marker at a point in grid units.
    pub fn marker(&mut self, at: (f64, f64), shape: Marker, fill: Color, label: &str) -> &mut Self {
        self.label(label, fill, None);
        let size_px = match shape {
            Marker::Square | Marker::Diamond => (self.cell_px as f64 * 0.7).clamp(7.0, 14.0),
            _ => (self.cell_px as f64 * 1.2).clamp(10.0, 18.0),
        };
        self.layers.push(Layer::Marker {
            at,
            shape,
            fill,
            size_px,
        });
        self
    }

    /// A text note beside a point in grid units (e.g. an event's time), placed where it overlaps
    /// no other label; left out when there is no such place.
    pub fn note(&mut self, at: (f64, f64), text: impl Into<String>) -> &mut Self {
        self.layers.push(Layer::Note {
            at,
            text: text.into(),
        });
        self
    }

    /// The paper's start triangle and goal circle on two cells.
    pub fn start_goal(&mut self, start: Cell, goal: Cell) -> &mut Self {
        self.marker(
            cell_center(start),
            Marker::Triangle,
            palette::START,
            "start",
        );
        self.marker(cell_center(goal), Marker::Circle, palette::GOAL, "goal")
    }

    /// Draws a circle outline of `radius` grid units.
    pub fn disc(
        &mut self,
        center: (f64, f64),
        radius: f64,
        stroke: Color,
        label: &str,
    ) -> &mut Self {
        self.label(label, stroke, None);
        self.layers.push(Layer::Disc {
            center,
            radius,
            stroke,
        });
        self
    }

    fn margins(&self) -> (f64, f64) {
        let left = if self.axes { AXIS_LEFT } else { 0.0 };
        let title = if self.title.is_some() { TITLE_H } else { 0.0 };
        // Room above the map for the half of the top tick label that sticks out.
        let pad = if self.axes { 8.0 } else { 0.0 };
        (left, title + pad)
    }

    fn map_px(&self) -> (f64, f64) {
        let (x0, y0, x1, y1) = self.view;
        let s = self.cell_px as f64;
        ((x1 - x0) as f64 * s, (y1 - y0) as f64 * s)
    }

    /// A point in grid units (y up) as pixel coordinates of the document (y down).
    ///
    /// ```
    /// let mut fig = fusionnav_viz::Figure::new(4, 3);
    /// fig.set_cell_px(10);
    /// assert_eq!(fig.grid_to_px((0.5, 0.5)), (5.0, 25.0));
    /// ```
    pub fn grid_to_px(&self, p: (f64, f64)) -> (f64, f64) {
        let (left, top) = self.margins();
        let s = self.cell_px as f64;
        let (x0, _, _, y1) = self.view;
        (left + (p.0 - x0 as f64) * s, top + (y1 as f64 - p.1) * s)
    }

    /// The map area in document pixels.
    pub fn map_bounds(&self) -> Bounds {
        let (left, top) = self.margins();
        let (w, h) = self.map_px();
        Bounds {
            x0: left,
            y0: top,
            x1: left + w,
            y1: top + h,
        }
    }

    fn canvas_width(&self) -> f64 {
        let (left, _) = self.margins();
        let right = if self.axes { AXIS_RIGHT } else { 0.0 };
        let title = self
            .title
            .as_deref()
            .map_or(0.0, |t| svg::text_width(t, 15.0) + 12.0);
        (left + self.map_px().0 + right)
            .max(title)
            .max(if self.axes { 300.0 } else { 0.0 })
    }

    /// Legend rows below the map: (x, row) of each entry, wrapping at `w`, after the scale bar.
    fn legend_positions(&self, w: f64) -> Vec<(f64, f64)> {
        let first = if self.axes {
            4.0 + self.scale_bar_px().0 + 60.0
        } else {
            4.0
        };
        let (mut lx, mut row) = (first, 0.0);
        let mut out = Vec::with_capacity(self.legend.len());
        for e in &self.legend {
            let swatch = if e.swatches.len() > 1 { 40.0 } else { 12.0 };
            let ew = swatch + 8.0 + svg::text_width(&e.label, 12.0) + 14.0;
            if lx > 4.0 && lx + ew > w {
                lx = 4.0;
                row += ROW_H;
            }
            out.push((lx, row));
            lx += ew;
        }
        out
    }

    /// The scale bar: its length in pixels and in metres (a nice length near a fifth of the view).
    fn scale_bar_px(&self) -> (f64, f64) {
        let (x0, _, x1, _) = self.view;
        let width_m = (x1 - x0) as f64 * self.resolution;
        let mut m = nice_step(width_m, 5.0);
        let per_m = self.cell_px as f64 / self.resolution;
        while m * per_m > 200.0 && m > 1e-6 {
            m /= 2.0;
        }
        (m * per_m, m)
    }

    /// The size of the document in pixels (the PNG's too).
    pub fn size(&self) -> (u32, u32) {
        self.layout().size()
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        self.layout().to_svg()
    }

    /// The figure drawn into an [`Svg`] document.
    pub fn layout(&self) -> Svg {
        self.layout_with("")
    }

    /// [`to_svg`](Self::to_svg) with extra SVG markup drawn over the layers, in the document's
    /// pixel coordinates ([`grid_to_px`](Self::grid_to_px)), clipped to the map; the animation
    /// uses it.
    ///
    /// ```
    /// let fig = fusionnav_viz::Figure::new(4, 3);
    /// assert!(fig.to_svg_with("<circle r=\"3\"/>").contains("<circle r=\"3\"/>"));
    /// ```
    pub fn to_svg_with(&self, overlay: &str) -> String {
        self.layout_with(overlay).to_svg()
    }

    fn layout_with(&self, overlay: &str) -> Svg {
        let s = self.cell_px as f64;
        let mb = self.map_bounds();
        let (mw, mh) = self.map_px();
        let w = self.canvas_width();
        let below = if self.axes { AXIS_BOTTOM } else { 0.0 };
        let legend_pos = self.legend_positions(w);
        let rows = legend_pos
            .last()
            .map_or(if self.axes { 1.0 } else { 0.0 }, |p| p.1 / ROW_H + 1.0);
        let legend_h = if rows > 0.0 { rows * ROW_H + 8.0 } else { 0.0 };
        let h = mb.y1 + below + legend_h;
        let mut doc = Svg::new(w, h);
        doc.rect(
            0.0,
            0.0,
            doc.size().0 as f64,
            doc.size().1 as f64,
            palette::FREE,
        );
        if let Some(t) = &self.title {
            doc.text((4.0, 18.0), t, 15.0, Anchor::Start);
        }
        doc.raw(&format!(
            r#"<clipPath id="map-area"><rect x="{:.2}" y="{:.2}" width="{mw:.2}" height="{mh:.2}"/></clipPath>
<g clip-path="url(#map-area)">
"#,
            mb.x0, mb.y0
        ));
        doc.rect(mb.x0, mb.y0, mw, mh, palette::FREE);
        let mut notes = Vec::new();
        // Ramps (inflation, costmap) lie on free cells, under everything else.
        // Markers (start, goal, key nodes, events) over the lines.
        let ramps = self
            .layers
            .iter()
            .filter(|l| matches!(l, Layer::Ramp { .. }));
        let others = self
            .layers
            .iter()
            .filter(|l| !matches!(l, Layer::Ramp { .. } | Layer::Marker { .. }));
        let markers = self
            .layers
            .iter()
            .filter(|l| matches!(l, Layer::Marker { .. }));
        for layer in ramps.chain(others).chain(markers) {
            match layer {
                Layer::Cells { cells, fill } => {
                    doc.raw(&format!(r#"<g fill="{}">"#, fill.hex()));
                    self.cell_runs(&mut doc, cells);
                    doc.raw("</g>\n");
                }
                Layer::Ramp { cells, low, high } => {
                    for step in 0..16u32 {
                        let in_step: Vec<Cell> = cells
                            .iter()
                            .filter(|(_, t)| ((t.clamp(0.0, 1.0) * 15.0).round() as u32) == step)
                            .map(|(c, _)| *c)
                            .collect();
                        if !in_step.is_empty() {
                            let fill = low.mix(*high, step as f64 / 15.0);
                            doc.raw(&format!(r#"<g fill="{}">"#, fill.hex()));
                            self.cell_runs(&mut doc, &in_step);
                            doc.raw("</g>\n");
                        }
                    }
                }
                Layer::Polyline {
                    points,
                    stroke,
                    width_px,
                    opacity,
                } => {
                    let p: Vec<(f64, f64)> = points.iter().map(|&p| self.grid_to_px(p)).collect();
                    doc.polyline(&p, *stroke, *width_px, *opacity);
                }
                Layer::Marker {
                    at,
                    shape,
                    fill,
                    size_px,
                } => self.draw_marker(&mut doc, self.grid_to_px(*at), *shape, *fill, *size_px),
                Layer::Disc {
                    center,
                    radius,
                    stroke,
                } => {
                    doc.circle(
                        self.grid_to_px(*center),
                        radius * s,
                        None,
                        Some((*stroke, 1.5)),
                    );
                }
                Layer::Note { at, text } => notes.push((self.grid_to_px(*at), text)),
            }
        }
        doc.raw(overlay);
        doc.raw("</g>\n");
        doc.rect_outline(mb.x0, mb.y0, mw, mh, Color(68, 68, 68), 1.0);
        for (at, text) in notes {
            let d = 7.0;
            let c = [
                ((at.0 + d, at.1 - d), Anchor::Start),
                ((at.0 + d, at.1 + d + 8.0), Anchor::Start),
                ((at.0 - d, at.1 - d), Anchor::End),
                ((at.0 - d, at.1 + d + 8.0), Anchor::End),
                ((at.0, at.1 - 2.0 * d), Anchor::Middle),
                ((at.0, at.1 + 2.0 * d + 8.0), Anchor::Middle),
            ];
            doc.place_label(&c, text, 10.0, mb);
        }
        if self.axes {
            self.draw_axes(&mut doc);
        }
        let legend_top = mb.y1 + below + 6.0;
        if self.axes {
            let (bar, m) = self.scale_bar_px();
            let y = legend_top + 8.0;
            doc.rect(4.0, y - 3.0, bar, 6.0, palette::OBSTACLE);
            doc.line((4.0, y - 6.0), (4.0, y + 4.0), palette::OBSTACLE, 1.0);
            doc.line(
                (4.0 + bar, y - 6.0),
                (4.0 + bar, y + 4.0),
                palette::OBSTACLE,
                1.0,
            );
            doc.text(
                (10.0 + bar, y + 4.5),
                &format!("{} m", tick_label(m, m)),
                12.0,
                Anchor::Start,
            );
        }
        for (e, &(lx, row)) in self.legend.iter().zip(&legend_pos) {
            let ly = legend_top + row + 2.0;
            let sw = if e.swatches.len() > 1 {
                let w = 40.0 / e.swatches.len() as f64;
                for (k, c) in e.swatches.iter().enumerate() {
                    doc.rect(lx + k as f64 * w, ly, w, 12.0, *c);
                }
                40.0
            } else {
                doc.rect(lx, ly, 12.0, 12.0, e.swatches[0]);
                12.0
            };
            doc.rect_outline(lx, ly, sw, 12.0, Color(68, 68, 68), 0.5);
            doc.text((lx + sw + 5.0, ly + 10.5), &e.label, 12.0, Anchor::Start);
        }
        doc
    }

    /// Row runs of cells as rectangles (cells outside the view are dropped).
    fn cell_runs(&self, doc: &mut Svg, cells: &[Cell]) {
        let s = self.cell_px as f64;
        let (vx0, vy0, vx1, vy1) = self.view;
        let shown: Vec<Cell> = cells
            .iter()
            .copied()
            .filter(|c| c.x >= vx0 && c.x < vx1 && c.y >= vy0 && c.y < vy1)
            .collect();
        let mut out = String::new();
        for (y, x0, x1) in row_runs(&shown) {
            let (px, py) = self.grid_to_px((x0 as f64, y as f64 + 1.0));
            let _ = std::fmt::Write::write_fmt(
                &mut out,
                format_args!(
                    r#"<rect x="{px:.2}" y="{py:.2}" width="{:.2}" height="{s}"/>"#,
                    (x1 - x0 + 1) as f64 * s,
                ),
            );
        }
        out.push('\n');
        doc.raw(&out);
    }

    fn draw_marker(
        &self,
        doc: &mut Svg,
        (x, y): (f64, f64),
        shape: Marker,
        fill: Color,
        size: f64,
    ) {
        let r = size / 2.0;
        let white = Some((palette::FREE, 1.0));
        match shape {
            Marker::Circle => {
                doc.circle((x, y), r, Some(fill), white);
            }
            Marker::Square => {
                doc.raw(&format!(
                    r#"<rect x="{:.2}" y="{:.2}" width="{size:.2}" height="{size:.2}" fill="white" fill-opacity="0.6" stroke="{}" stroke-width="2"/>
"#,
                    x - r,
                    y - r,
                    fill.hex()
                ));
            }
            Marker::Diamond => {
                doc.polygon(
                    &[(x, y - r), (x + r, y), (x, y + r), (x - r, y)],
                    fill,
                    white,
                );
            }
            Marker::Triangle => {
                doc.polygon(&[(x, y - r), (x - r, y + r), (x + r, y + r)], fill, white);
            }
            Marker::Cross => {
                doc.line((x - r, y - r), (x + r, y + r), fill, 3.0);
                doc.line((x - r, y + r), (x + r, y - r), fill, 3.0);
            }
        }
    }

    /// Ticks in world metres along the map's bottom and left edges (along the grid's axes,
    /// from the origin, when the origin is rotated), the axis labels, no grid lines.
    fn draw_axes(&self, doc: &mut Svg) {
        let mb = self.map_bounds();
        let (vx0, vy0, vx1, vy1) = self.view;
        let rotated = self.origin.yaw.abs() > 1e-12;
        let (ox, oy) = if rotated {
            (0.0, 0.0)
        } else {
            (self.origin.x, self.origin.y)
        };
        let res = self.resolution;
        let axis = Color(60, 60, 60);
        // x: world x = ox + gx * res.
        let (a, b) = (ox + vx0 as f64 * res, ox + vx1 as f64 * res);
        let min_gap = svg::text_width("-00.0", 11.0) + 10.0;
        let mut step = nice_step(b - a, 6.0);
        while step / res * (self.cell_px as f64) < min_gap && step < 1e9 {
            step = nice_step(step * 2.5, 1.0);
        }
        let mut t = (a / step).ceil() * step;
        while t <= b + step * 1e-9 {
            let gx = (t - ox) / res;
            let (px, _) = self.grid_to_px((gx, 0.0));
            doc.line((px, mb.y1), (px, mb.y1 + 4.0), axis, 1.0);
            doc.text(
                (px, mb.y1 + 15.0),
                &tick_label(t, step),
                11.0,
                Anchor::Middle,
            );
            t += step;
        }
        let (a, b) = (oy + vy0 as f64 * res, oy + vy1 as f64 * res);
        let mut step = nice_step(b - a, 6.0);
        while step / res * (self.cell_px as f64) < 16.0 && step < 1e9 {
            step = nice_step(step * 2.5, 1.0);
        }
        let mut t = (a / step).ceil() * step;
        while t <= b + step * 1e-9 {
            let gy = (t - oy) / res;
            let (_, py) = self.grid_to_px((0.0, gy));
            doc.line((mb.x0 - 4.0, py), (mb.x0, py), axis, 1.0);
            doc.text(
                (mb.x0 - 6.0, py + 4.0),
                &tick_label(t, step),
                11.0,
                Anchor::End,
            );
            t += step;
        }
        let (xl, yl) = if rotated {
            (
                format!("grid x / m (origin yaw {:.3} rad applied)", self.origin.yaw),
                "grid y / m".to_string(),
            )
        } else {
            ("x / m (map frame)".to_string(), "y / m".to_string())
        };
        doc.text(
            ((mb.x0 + mb.x1) / 2.0, mb.y1 + 30.0),
            &xl,
            12.0,
            Anchor::Middle,
        );
        doc.text_rotated(
            (14.0, (mb.y0 + mb.y1) / 2.0),
            &yl,
            12.0,
            Anchor::Middle,
            -90.0,
        );
    }

    /// The figure as an RGB image: the SVG document rasterised.
    pub fn to_png(&self) -> Result<RgbImage, VizError> {
        self.layout().to_png()
    }

    /// Writes the figure as SVG or PNG, chosen by the file's extension (`.svg` or `.png`).
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        save_document(path, &self.layout())
    }
}

/// Writes a document to `path` as SVG or as its rasterised PNG, chosen by the extension (`.svg`
/// or `.png`, any case).
pub fn save_document(path: &Path, doc: &Svg) -> Result<(), VizError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("svg") => std::fs::write(path, doc.to_svg()).map_err(|e| VizError::Io(path.into(), e)),
        Some("png") => doc
            .to_png()?
            .save_with_format(path, image::ImageFormat::Png)
            .map_err(|e| VizError::Image(path.into(), e)),
        _ => Err(VizError::Extension(path.into())),
    }
}

/// Anything drawn as one SVG document, written as SVG or PNG by the file's extension.
pub trait Picture {
    /// The picture's document.
    fn document(&self) -> Svg;

    /// Writes the picture to `path` (`.svg`, or `.png` rasterised from the same document).
    fn save(&self, path: &Path) -> Result<(), VizError> {
        save_document(path, &self.document())
    }
}

impl Picture for Figure {
    fn document(&self) -> Svg {
        self.layout()
    }
}

impl Picture for chart::BarChart {
    fn document(&self) -> Svg {
        self.layout()
    }
}

impl Picture for chart::LineChart {
    fn document(&self) -> Svg {
        self.layout()
    }
}

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// Writing the file failed.
    #[error("cannot write {path}: {1}", path = .0.display())]
    Io(std::path::PathBuf, std::io::Error),
    /// Encoding the PNG failed.
    #[error("cannot encode {path}: {1}", path = .0.display())]
    Image(std::path::PathBuf, image::ImageError),
    /// The extension is neither `.svg` nor `.png`.
    #[error("{}: figure files must end in .svg or .png", .0.display())]
    Extension(std::path::PathBuf),
    /// An SVG document could not be parsed or rasterised.
    #[error("cannot render the SVG: {0}")]
    Svg(String),
    /// A report links to something other than a relative path inside its folder.
    #[error("`{0}`: a report may only link to relative paths inside its folder")]
    Link(String),
}

/// The cells that are not unknown, with a margin of 5 % of that area's larger side (at least
/// 2 cells), clipped to the grid: `(x0, y0, x1, y1)`, ends exclusive; the whole grid when every
/// cell is unknown.
pub fn known_view(grid: &OccupancyGrid) -> (u32, u32, u32, u32) {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (i, s) in grid.states().iter().enumerate() {
        if *s != CellState::Unknown {
            let c = grid.cell_of(i);
            x0 = x0.min(c.x);
            y0 = y0.min(c.y);
            x1 = x1.max(c.x + 1);
            y1 = y1.max(c.y + 1);
        }
    }
    if x0 > x1 {
        return (0, 0, grid.width(), grid.height());
    }
    let m = (((x1 - x0).max(y1 - y0) as f64 * 0.05).ceil() as u32).max(2);
    (
        x0.saturating_sub(m),
        y0.saturating_sub(m),
        (x1 + m).min(grid.width()),
        (y1 + m).min(grid.height()),
    )
}

/// Horizontal runs of cells, as (row, first column, last column), sorted.
fn row_runs(cells: &[Cell]) -> Vec<(u32, u32, u32)> {
    let mut sorted: Vec<(u32, u32)> = cells.iter().map(|c| (c.y, c.x)).collect();
    sorted.sort_unstable();
    sorted.dedup();
    let mut runs: Vec<(u32, u32, u32)> = Vec::new();
    for (y, x) in sorted {
        match runs.last_mut() {
            Some(r) if r.0 == y && r.2 + 1 == x => r.2 = x,
            _ => runs.push((y, x, x)),
        }
    }
    runs
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The map, the cells a search expanded (gray), its path (red polyline through `waypoints`, when
/// one was found), start triangle and goal circle: the paper's Figures 7-10 (a)/(b).
pub fn search_figure(
    grid: &OccupancyGrid,
    explored: Vec<Cell>,
    waypoints: Option<&[Cell]>,
    start: Cell,
    goal: Cell,
    title: &str,
) -> Figure {
    let mut fig = Figure::map(grid);
    fig.title(title);
    fig.cells(explored, palette::EXPLORED, "explored");
    if let Some(w) = waypoints {
        fig.path(w, palette::PATH, "path");
    }
    fig.start_goal(start, goal);
    fig
}

/// The grid as text, top row first (`.` free, `#` occupied, `?` unknown), with the path's cells
/// drawn as `*`, the start as `S` and the goal as `G` (first and last path cells).
///
/// ```
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(3, 2, 1.0).unwrap();
/// grid.set(Cell::new(1, 0), CellState::Occupied);
/// let path = [Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 0)];
/// assert_eq!(fusionnav_viz::text_picture(&grid, &path), ".*.\nS#G\n");
/// ```
pub fn text_picture(grid: &OccupancyGrid, path: &[Cell]) -> String {
    let w = grid.width() as usize;
    let mut chars: Vec<char> = grid.states().iter().map(|s| s.symbol()).collect();
    for &c in path {
        chars[grid.index(c)] = '*';
    }
    if let (Some(&s), Some(&g)) = (path.first(), path.last()) {
        chars[grid.index(s)] = 'S';
        chars[grid.index(g)] = 'G';
    }
    let mut out = String::with_capacity(chars.len() + grid.height() as usize);
    for row in chars.chunks(w).rev() {
        out.extend(row);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_merge_rows() {
        let cells = [
            Cell::new(2, 0),
            Cell::new(0, 0),
            Cell::new(1, 0),
            Cell::new(1, 1),
        ];
        assert_eq!(row_runs(&cells), vec![(0, 0, 2), (1, 1, 1)]);
    }

    #[test]
    fn png_colours_cells_in_the_right_place() {
        let mut grid = OccupancyGrid::new(3, 2, 1.0).unwrap();
        grid.set(Cell::new(2, 1), CellState::Occupied);
        let mut fig = Figure::map(&grid);
        fig.set_axes(false);
        fig.set_cell_px(4);
        let img = fig.to_png().unwrap();
        // Cell (2, 1) is the top-right cell: pixels x 8..12, y 0..4.
        assert_eq!(img.get_pixel(9, 1).0, [0, 0, 0]);
        assert_eq!(img.get_pixel(1, 6).0, [255, 255, 255]);
    }

    #[test]
    fn ticks_print_the_decimals_of_their_step() {
        assert_eq!(tick_label(2.5, 0.5), "2.5");
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(10.0, 5.0), "10");
        assert_eq!(tick_label(0.05, 0.05), "0.05");
    }
}
