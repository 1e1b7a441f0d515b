//! The Moving AI Lab benchmark formats: maps (`.map`) and scenarios (`.scen`).
//!
//! A map is a header `type octile`, `height H`, `width W`, `map` (in this order; fields may be
//! separated by tabs or any spaces), then H rows of W characters. `.` `G` `S` are passable,
//! `@` `O` `T` `W` blocked (as the benchmarks' optimal lengths assume); any other character is
//! an error naming its line and column. `\r` is stripped, anything after the H rows is ignored
//! and the last line may lack its newline. The map has resolution 1.0 and origin 0.
//!
//! File cells are (x, y) = (column, row) from the top-left, y down; [`cell_of`] converts to the
//! internal convention (row 0 at the bottom).
//!
//! A scenario is a line `version 1` (or `version 1.0`), then one query per line of 9 fields
//! separated by tabs or spaces: bucket, map, map width, map height, start x, start y, goal x,
//! goal y, optimal length (8-connected, straight 1, diagonal sqrt 2, no corner cutting).
//! Blank lines are skipped.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState};
//! use fusionnav::io::movingai;
//! use std::path::Path;
//!
//! let grid = movingai::parse_map(
//!     "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n",
//!     Path::new("tiny.map"),
//! )
//! .unwrap();
//! assert_eq!(format!("{grid:?}"), ".#.\n...\n");
//! assert_eq!(movingai::cell_of(&grid, 1, 0), Some(Cell::new(1, 1)));
//!
//! let scen = movingai::parse_scen(
//!     "version 1\n0\ttiny.map\t3\t2\t0\t0\t2\t0\t2.41421356\n",
//!     Path::new("tiny.map.scen"),
//! )
//! .unwrap();
//! assert_eq!(scen.queries[0].goal, (2, 0));
//! assert!(scen.matches(1.0 + std::f64::consts::SQRT_2, scen.queries[0].optimal));
//! scen.check_map(&grid).unwrap();
//! assert_eq!(movingai::write_map(&grid), "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n");
//! ```

use super::{
    check_cells, excerpt, grid_from_rows, numbered_lines, parse_row, read_text, FormatError,
};
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::limits::Budget;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const CELL_CHARS: &str = "one of `.` `G` `S` (free) or `@` `O` `T` `W` (blocked)";

/// Parses the text of a `.map` file; `path` names the file in errors.
pub fn parse_map(text: &str, path: &Path) -> Result<OccupancyGrid, FormatError> {
    parse_map_within(text, path, &Budget::default())
}

/// [`parse_map`], refusing a header of more than `budget.max_cells` cells.
pub fn parse_map_within(
    text: &str,
    path: &Path,
    budget: &Budget,
) -> Result<OccupancyGrid, FormatError> {
    let mut lines = numbered_lines(text);
    let mut header = |expected: &str| -> Result<(usize, Vec<&str>), FormatError> {
        match lines.next() {
            Some((n, line)) => Ok((n, line.split_whitespace().collect())),
            None => Err(FormatError::Truncated {
                path: path.to_path_buf(),
                line: 1 + count_lines(text),
                expected: expected.to_string(),
            }),
        }
    };
    let syntax = |n: usize, expected: &str, found: &[&str]| FormatError::Syntax {
        path: path.to_path_buf(),
        line: n,
        expected: expected.to_string(),
        found: excerpt(&found.join(" ")),
    };

    let (n, f) = header("`type octile`")?;
    if f != ["type", "octile"] {
        return Err(syntax(n, "`type octile`", &f));
    }
    let mut dims = [0u32; 2];
    for (key, dim) in ["height", "width"].into_iter().zip(dims.iter_mut()) {
        let expected = format!("`{key} N`");
        let (n, f) = header(&expected)?;
        if f.len() != 2 || f[0] != key {
            return Err(syntax(n, &expected, &f));
        }
        *dim = parse_u32(f[1], key, n, path)?;
    }
    let [height, width] = dims;
    check_cells(budget, width as u64, height as u64, path)?;
    let (n, f) = header("`map`")?;
    if f != ["map"] {
        return Err(syntax(n, "`map`", &f));
    }

    // Collect the rows (top first) before allocating, so a header claiming a huge map cannot
    // allocate more than the text holds.
    let mut rows: Vec<Vec<CellState>> = Vec::new();
    let mut last = n;
    while rows.len() < height as usize {
        let Some((n, line)) = lines.next() else {
            return Err(FormatError::Truncated {
                path: path.to_path_buf(),
                line: last + 1,
                expected: format!(
                    "{} more map rows ({} of {height} found)",
                    height as usize - rows.len(),
                    rows.len()
                ),
            });
        };
        last = n;
        let got = line.chars().count();
        if got != width as usize {
            return Err(FormatError::RowWidth {
                path: path.to_path_buf(),
                line: n,
                expected: width as usize,
                got,
            });
        }
        rows.push(parse_row(line, n, path, CELL_CHARS, |ch| match ch {
            '.' | 'G' | 'S' => Some(CellState::Free),
            '@' | 'O' | 'T' | 'W' => Some(CellState::Occupied),
            _ => None,
        })?);
    }
    grid_from_rows(width, height, rows, path)
}

/// Reads a `.map` file.
pub fn read_map(path: &Path) -> Result<OccupancyGrid, FormatError> {
    parse_map(&read_text(path)?, path)
}

/// The text of a `.map` file for a grid: `.` for passable cells, `@` for blocked ones.
///
/// Moving AI maps have no unknown state, so unknown cells are written as the grid's
/// [`UnknownPolicy`](crate::grid::UnknownPolicy) treats them: `@` when blocked (the default),
/// `.` when free. Resolution and origin are not kept.
pub fn write_map(grid: &OccupancyGrid) -> String {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let mut out = String::with_capacity(40 + (w + 1) * h);
    let _ = write!(out, "type octile\nheight {h}\nwidth {w}\nmap\n");
    for row in grid.states().chunks(w).rev() {
        out.extend(row.iter().map(|&s| if grid.blocks(s) { '@' } else { '.' }));
        out.push('\n');
    }
    out
}

/// The internal cell of file cell (x, y) (column, row from the top), `None` outside the grid.
///
/// ```
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// let grid = OccupancyGrid::new(5, 4, 1.0).unwrap();
/// assert_eq!(fusionnav::io::movingai::cell_of(&grid, 0, 0), Some(Cell::new(0, 3)));
/// assert_eq!(fusionnav::io::movingai::cell_of(&grid, 0, 4), None);
/// ```
pub fn cell_of(grid: &OccupancyGrid, x: u32, y: u32) -> Option<Cell> {
    (x < grid.width() && y < grid.height()).then(|| Cell::new(x, grid.height() - 1 - y))
}

/// The file cell (x, y) (column, row from the top) of an internal cell inside the grid.
pub fn file_xy(grid: &OccupancyGrid, cell: Cell) -> (u32, u32) {
    (
        cell.x,
        grid.height().saturating_sub(1).saturating_sub(cell.y),
    )
}

/// One query of a scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenQuery {
    /// 1-based line of the query in its file.
    pub line: usize,
    /// Bucket (difficulty class; roughly optimal length / 4).
    pub bucket: u32,
    /// The map named on the line, as written (often with a folder, e.g. `maps/dao/arena.map`).
    pub map: String,
    /// Map width given on the line.
    pub map_width: u32,
    /// Map height given on the line.
    pub map_height: u32,
    /// Start (x column, y row from the top), in the file's convention.
    pub start: (u32, u32),
    /// Goal (x column, y row from the top), in the file's convention.
    pub goal: (u32, u32),
    /// Optimal length in cells; 0 with start != goal marks a pair with no path.
    pub optimal: f64,
}

impl ScenQuery {
    /// Whether the file says there is no path: optimal length 0 with start != goal (found in
    /// bucket 0 of some old dao files).
    pub fn unreachable(&self) -> bool {
        self.optimal == 0.0 && self.start != self.goal
    }

    /// Start and goal as internal cells of `grid`, `None` if either is outside.
    pub fn cells(&self, grid: &OccupancyGrid) -> Option<(Cell, Cell)> {
        Some((
            cell_of(grid, self.start.0, self.start.1)?,
            cell_of(grid, self.goal.0, self.goal.1)?,
        ))
    }
}

/// How a scenario file prints its optimal lengths, which decides the comparison tolerance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenPrecision {
    /// Old files: about 6 significant digits (bg512: 2 decimals). Tolerance
    /// `|got - optimal| <= 0.005 + 1e-5 * optimal`.
    Old,
    /// New files: 8 decimals. Tolerance `|got - optimal| <= 1e-6 * max(1, optimal)`.
    Decimals8,
}

impl ScenPrecision {
    /// Whether a computed length `got` matches a printed `optimal` length.
    pub fn matches(self, got: f64, optimal: f64) -> bool {
        let d = (got - optimal).abs();
        match self {
            ScenPrecision::Old => d <= 0.005 + 1e-5 * optimal.abs(),
            ScenPrecision::Decimals8 => d <= 1e-6 * optimal.abs().max(1.0),
        }
    }
}

/// A parsed scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file.
    pub path: PathBuf,
    /// The version as written: `1` or `1.0`.
    pub version: String,
    /// How lengths are printed: [`ScenPrecision::Decimals8`] when every optimal length has at
    /// least 8 decimals, else [`ScenPrecision::Old`].
    pub precision: ScenPrecision,
    /// The queries, in file order (header excluded).
    pub queries: Vec<ScenQuery>,
}

impl Scenario {
    /// Whether a computed length `got` matches a printed `optimal` length of this file, with the
    /// tolerance of its [`precision`](Self::precision).
    pub fn matches(&self, got: f64, optimal: f64) -> bool {
        self.precision.matches(got, optimal)
    }

    /// Checks that every query is for a map of `grid`'s size, naming the first line that is not.
    pub fn check_map(&self, grid: &OccupancyGrid) -> Result<(), FormatError> {
        match self
            .queries
            .iter()
            .find(|q| q.map_width != grid.width() || q.map_height != grid.height())
        {
            None => Ok(()),
            Some(q) => Err(FormatError::MapMismatch {
                path: self.path.clone(),
                line: q.line,
                expected_width: q.map_width,
                expected_height: q.map_height,
                width: grid.width(),
                height: grid.height(),
            }),
        }
    }
}

/// Parses the text of a `.scen` file; `path` names the file in errors.
pub fn parse_scen(text: &str, path: &Path) -> Result<Scenario, FormatError> {
    let mut lines = numbered_lines(text);
    let Some((n, first)) = lines.next() else {
        return Err(FormatError::Truncated {
            path: path.to_path_buf(),
            line: 1,
            expected: "`version 1`".into(),
        });
    };
    let f: Vec<&str> = first.split_whitespace().collect();
    let version = match f.as_slice() {
        ["version", v @ ("1" | "1.0")] => v.to_string(),
        _ => {
            return Err(FormatError::Syntax {
                path: path.to_path_buf(),
                line: n,
                expected: "`version 1` or `version 1.0`".into(),
                found: excerpt(first),
            })
        }
    };
    let mut queries = Vec::new();
    let mut decimals8 = true;
    for (n, line) in lines {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.is_empty() {
            continue;
        }
        if f.len() != 9 {
            return Err(FormatError::FieldCount {
                path: path.to_path_buf(),
                line: n,
                expected: 9,
                got: f.len(),
            });
        }
        let u = |i: usize, name: &str| parse_u32(f[i], name, n, path);
        let q = ScenQuery {
            line: n,
            bucket: u(0, "bucket")?,
            map: f[1].to_string(),
            map_width: u(2, "map width")?,
            map_height: u(3, "map height")?,
            start: (u(4, "start x")?, u(5, "start y")?),
            goal: (u(6, "goal x")?, u(7, "goal y")?),
            optimal: parse_length(f[8], n, path)?,
        };
        for (what, (x, y)) in [("start", q.start), ("goal", q.goal)] {
            if x >= q.map_width || y >= q.map_height {
                return Err(FormatError::OutOfBounds {
                    path: path.to_path_buf(),
                    line: n,
                    what,
                    x,
                    y,
                    width: q.map_width,
                    height: q.map_height,
                });
            }
        }
        decimals8 &= f[8]
            .split_once('.')
            .is_some_and(|(_, d)| d.len() >= 8 && d.bytes().all(|b| b.is_ascii_digit()));
        queries.push(q);
    }
    let precision = if decimals8 && !queries.is_empty() {
        ScenPrecision::Decimals8
    } else {
        ScenPrecision::Old
    };
    Ok(Scenario {
        path: path.to_path_buf(),
        version,
        precision,
        queries,
    })
}

/// Reads a `.scen` file.
pub fn read_scen(path: &Path) -> Result<Scenario, FormatError> {
    parse_scen(&read_text(path)?, path)
}

fn parse_u32(text: &str, field: &str, line: usize, path: &Path) -> Result<u32, FormatError> {
    text.parse().map_err(|_| FormatError::BadNumber {
        path: path.to_path_buf(),
        line,
        field: field.to_string(),
        text: excerpt(text),
        expected: "a non-negative integer",
    })
}

fn parse_length(text: &str, line: usize, path: &Path) -> Result<f64, FormatError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(FormatError::BadNumber {
            path: path.to_path_buf(),
            line,
            field: "optimal length".into(),
            text: excerpt(text),
            expected: "a non-negative finite number",
        }),
    }
}

fn count_lines(text: &str) -> usize {
    numbered_lines(text).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("maps/x.map")
    }

    #[test]
    fn header_errors_name_line() {
        let e = parse_map("type octile\nheight 2\nwdth 4\nmap\n", p()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "maps/x.map:3: expected `width N`, found `wdth 4`"
        );
        let e = parse_map("type octile\nheight 2\n", p()).unwrap_err();
        assert!(matches!(e, FormatError::Truncated { line: 3, .. }), "{e}");
        let e = parse_map("type octile\nheight two\nwidth 4\nmap\n", p()).unwrap_err();
        assert!(matches!(e, FormatError::BadNumber { line: 2, .. }), "{e}");
    }

    #[test]
    fn rows_and_cells() {
        let e = parse_map("type octile\nheight 2\nwidth 2\nmap\n..\n...\n", p()).unwrap_err();
        assert!(matches!(
            e,
            FormatError::RowWidth {
                line: 6,
                expected: 2,
                got: 3,
                ..
            }
        ));
        let e = parse_map("type octile\nheight 1\nwidth 3\nmap\n.x.", p()).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("maps/x.map:5:2: `x` is not a map cell (expected {CELL_CHARS})")
        );
        let e = parse_map("type octile\nheight 3\nwidth 1\nmap\n.\n", p()).unwrap_err();
        assert!(matches!(e, FormatError::Truncated { line: 6, .. }), "{e}");
        let g = parse_map(
            "type\toctile\r\nheight  2\r\nwidth 2\r\nmap\r\nGT\r\nSW\r\nextra",
            p(),
        )
        .unwrap();
        assert_eq!(format!("{g:?}"), ".#\n.#\n");
    }

    #[test]
    fn unknown_written_by_policy() {
        use crate::grid::UnknownPolicy;
        let mut g = OccupancyGrid::new(2, 1, 1.0).unwrap();
        g.set(Cell::new(0, 0), CellState::Unknown);
        assert!(write_map(&g).ends_with("map\n@.\n"));
        let g = g.with_unknown_policy(UnknownPolicy::Free);
        assert!(write_map(&g).ends_with("map\n..\n"));
    }

    #[test]
    fn scen_precision_and_errors() {
        let s = parse_scen("version 1.0\n1 m 4 4 0 0 3 3 4.24\n\n", p()).unwrap();
        assert_eq!(s.precision, ScenPrecision::Old);
        assert_eq!(s.version, "1.0");
        assert!(s.matches(4.2426, 4.24));
        let s = parse_scen("version 1\n1\tm\t4\t4\t0\t0\t3\t3\t4.24264069", p()).unwrap();
        assert_eq!(s.precision, ScenPrecision::Decimals8);
        assert!(s.matches(3.0 * std::f64::consts::SQRT_2, 4.24264069));
        assert!(!s.matches(4.2427, 4.24264069));
        let e = parse_scen("version 1\n1 m 4 4 0 0 3 3\n", p()).unwrap_err();
        assert!(
            matches!(
                e,
                FormatError::FieldCount {
                    line: 2,
                    got: 8,
                    ..
                }
            ),
            "{e}"
        );
        let e = parse_scen("version 1\n1 m 4 4 0 0 3 3 x\n", p()).unwrap_err();
        assert!(matches!(e, FormatError::BadNumber { line: 2, .. }), "{e}");
        let e = parse_scen("version 1\n1 m 4 4 0 4 3 3 1\n", p()).unwrap_err();
        assert!(
            matches!(e, FormatError::OutOfBounds { what: "start", .. }),
            "{e}"
        );
        let e = parse_scen("version 2\n", p()).unwrap_err();
        assert!(matches!(e, FormatError::Syntax { line: 1, .. }), "{e}");
        let g = OccupancyGrid::new(4, 5, 1.0).unwrap();
        let s = parse_scen("version 1\n1 m 4 5 0 0 3 3 4\n1 m 4 4 0 0 3 3 4\n", p()).unwrap();
        let e = s.check_map(&g).unwrap_err();
        assert!(matches!(e, FormatError::MapMismatch { line: 3, .. }), "{e}");
    }
}
