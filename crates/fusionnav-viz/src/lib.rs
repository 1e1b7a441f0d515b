//! Pictures of fusionnav maps, searches, paths and trajectories, as SVG and PNG.
//!
//! A [`Figure`] is a list of layers drawn in order over a grid-sized canvas. Coordinates are grid
//! units with y up, as inside [`OccupancyGrid`]: the centre of cell (x, y) is (x + 0.5, y + 0.5).
//! The same figure renders to SVG (with title and legend) and to PNG (the drawing only: no text,
//! so no font is needed).
//!
//! ```
//! use fusionnav::grid::{Cell, OccupancyGrid};
//! use fusionnav_viz::{Figure, palette};
//! let grid = OccupancyGrid::new(4, 3, 1.0).unwrap();
//! let mut fig = Figure::map(&grid);
//! fig.path(&[Cell::new(0, 0), Cell::new(3, 2)], palette::PATH, "path");
//! let svg = fig.to_svg();
//! assert!(svg.starts_with("<svg"));
//! let png = fig.to_png();
//! assert_eq!((png.width(), png.height()), (4 * fig.cell_px(), 3 * fig.cell_px()));
//! ```

pub mod animation;
pub mod chart;
pub mod episode;
pub mod experiment;
pub mod report;
pub mod tuning;

use fusionnav::grid::{Cell, CellState, OccupancyGrid};
use image::{Rgb, RgbImage};
use std::fmt::Write as _;
use std::path::Path;

/// An RGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Color(pub u8, pub u8, pub u8);

impl Color {
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
    fn rgb(self) -> Rgb<u8> {
        Rgb([self.0, self.1, self.2])
    }
}

/// The colours the paper's figures use, and a few more.
pub mod palette {
    use super::Color;
    /// Free space.
    pub const FREE: Color = Color(255, 255, 255);
    /// Known static obstacles (paper: black cells).
    pub const OBSTACLE: Color = Color(0, 0, 0);
    /// Unknown cells of the map.
    pub const UNKNOWN: Color = Color(190, 200, 215);
    /// Cells expanded by a search (paper: gray cells).
    pub const EXPLORED: Color = Color(200, 200, 200);
    /// Obstacles the robot did not know (paper: gray cells in Figures 11-12).
    pub const UNKNOWN_OBSTACLE: Color = Color(128, 128, 128);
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
    /// A driven trajectory.
    pub const TRAJECTORY: Color = Color(140, 40, 180);
}

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A triangle pointing up (the paper's start).
    Triangle,
    /// A filled circle (the paper's goal).
    Circle,
    /// A small square (key nodes).
    Square,
}

#[derive(Clone, Debug)]
enum Layer {
    Cells {
        cells: Vec<Cell>,
        fill: Color,
    },
    Polyline {
        points: Vec<(f64, f64)>,
        stroke: Color,
        width_px: f64,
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
}

/// A legend entry.
#[derive(Clone, Debug)]
struct LegendEntry {
    label: String,
    color: Color,
}

/// A picture over a grid-sized canvas.
#[derive(Clone, Debug)]
pub struct Figure {
    width: u32,
    height: u32,
    cell_px: u32,
    title: Option<String>,
    layers: Vec<Layer>,
    legend: Vec<LegendEntry>,
}

/// The centre of a cell in grid units.
pub fn cell_center(c: Cell) -> (f64, f64) {
    (c.x as f64 + 0.5, c.y as f64 + 0.5)
}

impl Figure {
    /// An empty canvas of `width` x `height` cells; the pixel size per cell is chosen so the
    /// picture is about 600-1200 pixels across (at least 1, at most 24 pixels per cell).
    pub fn new(width: u32, height: u32) -> Self {
        let longest = width.max(height).max(1);
        let cell_px = (1000 / longest).clamp(1, 24);
        Self {
            width,
            height,
            cell_px,
            title: None,
            layers: Vec::new(),
            legend: Vec::new(),
        }
    }

    /// A canvas with the grid's occupied cells in black and unknown cells in light blue-gray.
    pub fn map(grid: &OccupancyGrid) -> Self {
        let mut fig = Self::new(grid.width(), grid.height());
        let mut occupied = Vec::new();
        let mut unknown = Vec::new();
        for (i, s) in grid.states().iter().enumerate() {
            match s {
                CellState::Occupied => occupied.push(grid.cell_of(i)),
                CellState::Unknown => unknown.push(grid.cell_of(i)),
                CellState::Free => {}
            }
        }
        if !unknown.is_empty() {
            fig.cells(unknown, palette::UNKNOWN, "unknown");
        }
        fig.cells(occupied, palette::OBSTACLE, "obstacle");
        fig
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

    /// Sets the title (SVG only).
    pub fn title(&mut self, title: impl Into<String>) -> &mut Self {
        self.title = Some(title.into());
        self
    }

    fn label(&mut self, label: &str, color: Color) {
        if !label.is_empty() && !self.legend.iter().any(|e| e.label == label) {
            self.legend.push(LegendEntry {
                label: label.to_string(),
                color,
            });
        }
    }

    /// Adds a legend entry (SVG only) without drawing anything, for shapes drawn by an
    /// overlay ([`to_svg_with`](Self::to_svg_with)); an empty or repeated label is ignored.
    pub fn legend_entry(&mut self, label: &str, color: Color) -> &mut Self {
        self.label(label, color);
        self
    }

    /// Fills cells; a non-empty label adds a legend entry.
    pub fn cells(&mut self, cells: Vec<Cell>, fill: Color, label: &str) -> &mut Self {
        self.label(label, fill);
        self.layers.push(Layer::Cells { cells, fill });
        self
    }

    /// Draws a polyline through points in grid units.
    pub fn polyline(
        &mut self,
        points: Vec<(f64, f64)>,
        stroke: Color,
        width_px: f64,
        label: &str,
    ) -> &mut Self {
        self.label(label, stroke);
        self.layers.push(Layer::Polyline {
            points,
            stroke,
            width_px,
        });
        self
    }

    /// Draws a path through cell centres.
    pub fn path(&mut self, cells: &[Cell], stroke: Color, label: &str) -> &mut Self {
        let width = (self.cell_px as f64 * 0.35).max(1.5);
        self.polyline(
            cells.iter().map(|&c| cell_center(c)).collect(),
            stroke,
            width,
            label,
        )
    }

    /// Places a marker at a point in grid units.
    pub fn marker(&mut self, at: (f64, f64), shape: Marker, fill: Color, label: &str) -> &mut Self {
        self.label(label, fill);
        let size_px = match shape {
            Marker::Square => (self.cell_px as f64 * 0.6).max(6.0),
            _ => (self.cell_px as f64 * 1.2).max(10.0),
        };
        self.layers.push(Layer::Marker {
            at,
            shape,
            fill,
            size_px,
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
        self.label(label, stroke);
        self.layers.push(Layer::Disc {
            center,
            radius,
            stroke,
        });
        self
    }

    fn px(&self, p: (f64, f64)) -> (f64, f64) {
        let s = self.cell_px as f64;
        (p.0 * s, (self.height as f64 - p.1) * s)
    }

    /// A point in grid units (y up) as SVG/PNG pixel coordinates of the drawing (y down, origin
    /// at the top-left of the map area).
    ///
    /// ```
    /// let mut fig = fusionnav_viz::Figure::new(4, 3);
    /// fig.set_cell_px(10);
    /// assert_eq!(fig.grid_to_px((0.5, 0.5)), (5.0, 25.0));
    /// ```
    pub fn grid_to_px(&self, p: (f64, f64)) -> (f64, f64) {
        self.px(p)
    }

    /// Where each legend entry goes: x, and the row's offset below the map, wrapping at `w`.
    fn legend_positions(&self, w: f64) -> Vec<(f64, f64)> {
        let (mut lx, mut row) = (4.0, 0.0);
        let mut out = Vec::with_capacity(self.legend.len());
        for e in &self.legend {
            let ew = 24.0 + 7.5 * e.label.chars().count() as f64;
            if lx > 4.0 && lx + ew > w {
                lx = 4.0;
                row += 18.0;
            }
            out.push((lx, row));
            lx += ew;
        }
        out
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        self.to_svg_with("")
    }

    /// [`to_svg`](Self::to_svg) with extra SVG markup drawn over the layers, in the drawing's
    /// pixel coordinates ([`grid_to_px`](Self::grid_to_px)); the animation uses it.
    ///
    /// ```
    /// let fig = fusionnav_viz::Figure::new(4, 3);
    /// assert!(fig.to_svg_with("<circle r=\"3\"/>").contains("<circle r=\"3\"/>"));
    /// ```
    pub fn to_svg_with(&self, overlay: &str) -> String {
        let s = self.cell_px as f64;
        let (w, h) = (self.width as f64 * s, self.height as f64 * s);
        let top = if self.title.is_some() { 28.0 } else { 0.0 };
        let legend_pos = self.legend_positions(w);
        let legend_h = legend_pos.last().map_or(0.0, |p| p.1 + 24.0);
        let mut out = String::new();
        let _ = writeln!(
            out,
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="sans-serif" font-size="13">"##,
            w,
            h + top + legend_h,
            w,
            h + top + legend_h
        );
        if let Some(t) = &self.title {
            let _ = writeln!(
                out,
                r##"<text x="4" y="19" font-size="15">{}</text>"##,
                escape(t)
            );
        }
        let _ = writeln!(out, r##"<g transform="translate(0,{top})">"##);
        let _ = writeln!(
            out,
            r##"<rect width="{w}" height="{h}" fill="{}" stroke="#444444"/>"##,
            palette::FREE.hex()
        );
        for layer in &self.layers {
            match layer {
                Layer::Cells { cells, fill } => {
                    let _ = write!(out, r##"<g fill="{}">"##, fill.hex());
                    for (y, x0, x1) in row_runs(cells) {
                        let (px, py) = self.px((x0 as f64, y as f64 + 1.0));
                        let _ = write!(
                            out,
                            r##"<rect x="{px}" y="{py}" width="{}" height="{s}"/>"##,
                            (x1 - x0 + 1) as f64 * s
                        );
                    }
                    let _ = writeln!(out, "</g>");
                }
                Layer::Polyline {
                    points,
                    stroke,
                    width_px,
                } => {
                    let pts: Vec<String> = points
                        .iter()
                        .map(|&p| {
                            let (x, y) = self.px(p);
                            format!("{x:.2},{y:.2}")
                        })
                        .collect();
                    let _ = writeln!(
                        out,
                        r##"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width_px:.2}" stroke-linejoin="round" stroke-linecap="round"/>"##,
                        pts.join(" "),
                        stroke.hex()
                    );
                }
                Layer::Marker {
                    at,
                    shape,
                    fill,
                    size_px,
                } => {
                    let (x, y) = self.px(*at);
                    let r = size_px / 2.0;
                    let _ = match shape {
                        Marker::Circle => writeln!(
                            out,
                            r##"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="{}" stroke="white"/>"##,
                            fill.hex()
                        ),
                        Marker::Square => writeln!(
                            out,
                            r##"<rect x="{:.2}" y="{:.2}" width="{size_px:.2}" height="{size_px:.2}" fill="{}" stroke="white"/>"##,
                            x - r,
                            y - r,
                            fill.hex()
                        ),
                        Marker::Triangle => writeln!(
                            out,
                            r##"<polygon points="{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="{}" stroke="white"/>"##,
                            x,
                            y - r,
                            x - r,
                            y + r,
                            x + r,
                            y + r,
                            fill.hex()
                        ),
                    };
                }
                Layer::Disc {
                    center,
                    radius,
                    stroke,
                } => {
                    let (x, y) = self.px(*center);
                    let _ = writeln!(
                        out,
                        r##"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="none" stroke="{}" stroke-width="1.5"/>"##,
                        radius * s,
                        stroke.hex()
                    );
                }
            }
        }
        out.push_str(overlay);
        let _ = writeln!(out, "</g>");
        for (e, &(lx, row)) in self.legend.iter().zip(&legend_pos) {
            let ly = top + h + 6.0 + row;
            let _ = writeln!(
                out,
                r##"<rect x="{lx}" y="{ly}" width="12" height="12" fill="{}" stroke="#444444"/><text x="{}" y="{}">{}</text>"##,
                e.color.hex(),
                lx + 16.0,
                ly + 11.0,
                escape(&e.label)
            );
        }
        out.push_str("</svg>\n");
        out
    }

    /// The drawing as an RGB image of `width * cell_px` x `height * cell_px` pixels.
    pub fn to_png(&self) -> RgbImage {
        use imageproc::drawing::{
            draw_filled_circle_mut, draw_hollow_circle_mut, draw_line_segment_mut, draw_polygon_mut,
        };
        use imageproc::point::Point;
        let s = self.cell_px;
        let mut img = RgbImage::from_pixel(self.width * s, self.height * s, palette::FREE.rgb());
        for layer in &self.layers {
            match layer {
                Layer::Cells { cells, fill } => {
                    for &c in cells {
                        if c.x >= self.width || c.y >= self.height {
                            continue;
                        }
                        let px0 = c.x * s;
                        let py0 = (self.height - 1 - c.y) * s;
                        for py in py0..py0 + s {
                            for px in px0..px0 + s {
                                img.put_pixel(px, py, fill.rgb());
                            }
                        }
                    }
                }
                Layer::Polyline {
                    points,
                    stroke,
                    width_px,
                } => {
                    let half = ((width_px / 2.0).round() as i32).max(0);
                    for w in points.windows(2) {
                        let (a, b) = (self.px(w[0]), self.px(w[1]));
                        for ox in -half..=half {
                            for oy in -half..=half {
                                if ox * ox + oy * oy > half * half {
                                    continue;
                                }
                                draw_line_segment_mut(
                                    &mut img,
                                    ((a.0 + ox as f64) as f32, (a.1 + oy as f64) as f32),
                                    ((b.0 + ox as f64) as f32, (b.1 + oy as f64) as f32),
                                    stroke.rgb(),
                                );
                            }
                        }
                    }
                }
                Layer::Marker {
                    at,
                    shape,
                    fill,
                    size_px,
                } => {
                    let (x, y) = self.px(*at);
                    let r = (size_px / 2.0).round() as i32;
                    let (xi, yi) = (x.round() as i32, y.round() as i32);
                    match shape {
                        Marker::Circle => draw_filled_circle_mut(&mut img, (xi, yi), r, fill.rgb()),
                        Marker::Square => {
                            for py in (yi - r).max(0)..(yi + r).min(img.height() as i32) {
                                for px in (xi - r).max(0)..(xi + r).min(img.width() as i32) {
                                    img.put_pixel(px as u32, py as u32, fill.rgb());
                                }
                            }
                        }
                        Marker::Triangle => draw_polygon_mut(
                            &mut img,
                            &[
                                Point::new(xi, yi - r),
                                Point::new(xi - r, yi + r),
                                Point::new(xi + r, yi + r),
                            ],
                            fill.rgb(),
                        ),
                    }
                }
                Layer::Disc {
                    center,
                    radius,
                    stroke,
                } => {
                    let (x, y) = self.px(*center);
                    let r = (radius * s as f64).round() as i32;
                    draw_hollow_circle_mut(
                        &mut img,
                        (x.round() as i32, y.round() as i32),
                        r,
                        stroke.rgb(),
                    );
                }
            }
        }
        img
    }

    /// Writes the figure as SVG or PNG, chosen by the file's extension (`.svg` or `.png`).
    pub fn save(&self, path: &Path) -> Result<(), VizError> {
        save_svg_or_png(path, || self.to_svg(), || self.to_png())
    }
}

/// Writes `svg()` or `png()` to `path`, chosen by its extension (`.svg` or `.png`, any case).
fn save_svg_or_png(
    path: &Path,
    svg: impl FnOnce() -> String,
    png: impl FnOnce() -> RgbImage,
) -> Result<(), VizError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("svg") => std::fs::write(path, svg()).map_err(|e| VizError::Io(path.into(), e)),
        Some("png") => png()
            .save_with_format(path, image::ImageFormat::Png)
            .map_err(|e| VizError::Image(path.into(), e)),
        _ => Err(VizError::Extension(path.into())),
    }
}

/// Anything that can be written as an SVG or PNG file, chosen by the file's extension.
pub trait Picture {
    /// Writes the picture to `path` (`.svg` or `.png`).
    fn save(&self, path: &Path) -> Result<(), VizError>;
}

impl Picture for Figure {
    fn save(&self, path: &Path) -> Result<(), VizError> {
        Figure::save(self, path)
    }
}

impl Picture for chart::BarChart {
    fn save(&self, path: &Path) -> Result<(), VizError> {
        chart::BarChart::save(self, path)
    }
}

impl Picture for chart::LineChart {
    fn save(&self, path: &Path) -> Result<(), VizError> {
        chart::LineChart::save(self, path)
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
    /// A report links to something other than a relative path inside its folder.
    #[error("`{0}`: a report may only link to relative paths inside its folder")]
    Link(String),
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
        fig.set_cell_px(4);
        let img = fig.to_png();
        // Cell (2, 1) is the top-right cell: pixels x 8..12, y 0..4.
        assert_eq!(*img.get_pixel(9, 1), palette::OBSTACLE.rgb());
        assert_eq!(*img.get_pixel(1, 6), palette::FREE.rgb());
    }
}
