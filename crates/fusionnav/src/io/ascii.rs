//! A plain text grid (`.txt`, `.grid`): one line per row, top row first.
//!
//! - `.` free, `#` or `@` occupied, `?` unknown;
//! - lines whose first character is `;` are comments and skipped wherever they are;
//! - `\r` and trailing spaces or tabs are ignored, and so are blank lines before the first row
//!   and after the last; a blank line between rows is an error;
//! - every row must be as wide as the first, else the error names the line.
//!
//! File cells are (x, y) from the top-left, y down, like Moving AI: the first row of the file is
//! the grid's top row (internal row `height - 1`). The grid has resolution 1.0 m per cell and
//! origin 0; set others with [`OccupancyGrid::with_origin`] or build the grid yourself.
//! [`write()`] prints `.`, `#`, `?` and reads back to the same cells.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState};
//! use fusionnav::io::ascii;
//! use std::path::Path;
//!
//! let text = "; a 4 x 3 room\n....\n.#?.\n@...\n";
//! let grid = ascii::parse(text, Path::new("room.txt")).unwrap();
//! assert_eq!((grid.width(), grid.height()), (4, 3));
//! assert_eq!(grid.state(Cell::new(0, 0)), CellState::Occupied); // `@`, bottom-left
//! assert_eq!(grid.state(Cell::new(2, 1)), CellState::Unknown);
//! assert_eq!(ascii::write(&grid), "....\n.#?.\n#...\n");
//! ```

use super::{check_cells, grid_from_rows, numbered_lines, parse_row, read_text, FormatError};
use crate::grid::{CellState, OccupancyGrid};
use crate::limits::Budget;
use std::path::Path;

const CELL_CHARS: &str = "`.` (free), `#` or `@` (occupied), `?` (unknown)";

/// Parses a text grid; `path` names the file in errors.
pub fn parse(text: &str, path: &Path) -> Result<OccupancyGrid, FormatError> {
    parse_within(text, path, &Budget::default())
}

/// [`parse`], refusing a grid of more than `budget.max_cells` cells.
pub fn parse_within(
    text: &str,
    path: &Path,
    budget: &Budget,
) -> Result<OccupancyGrid, FormatError> {
    let mut rows: Vec<Vec<CellState>> = Vec::new();
    let mut blank_after: Option<usize> = None;
    for (n, line) in numbered_lines(text) {
        if line.starts_with(';') {
            continue;
        }
        let line = line.trim_end_matches([' ', '\t']);
        if line.is_empty() {
            if !rows.is_empty() && blank_after.is_none() {
                blank_after = Some(n);
            }
            continue;
        }
        if let Some(b) = blank_after {
            return Err(FormatError::RowWidth {
                path: path.to_path_buf(),
                line: b,
                expected: rows[0].len(),
                got: 0,
            });
        }
        let row = parse_row(line, n, path, CELL_CHARS, |ch| match ch {
            '.' => Some(CellState::Free),
            '#' | '@' => Some(CellState::Occupied),
            '?' => Some(CellState::Unknown),
            _ => None,
        })?;
        if let Some(first) = rows.first() {
            if row.len() != first.len() {
                return Err(FormatError::RowWidth {
                    path: path.to_path_buf(),
                    line: n,
                    expected: first.len(),
                    got: row.len(),
                });
            }
        }
        check_cells(budget, row.len() as u64, rows.len() as u64 + 1, path)?;
        rows.push(row);
    }
    let Some(width) = rows.first().map(Vec::len) else {
        return Err(FormatError::Truncated {
            path: path.to_path_buf(),
            line: numbered_lines(text).count() + 1,
            expected: "at least one row of cells".into(),
        });
    };
    let height = rows.len();
    let (w, h) = (
        u32::try_from(width).unwrap_or(u32::MAX),
        u32::try_from(height).unwrap_or(u32::MAX),
    );
    grid_from_rows(w, h, rows, path)
}

/// Reads a text grid file.
pub fn read(path: &Path) -> Result<OccupancyGrid, FormatError> {
    parse(&read_text(path)?, path)
}

/// The text of a grid, top row first: `.` free, `#` occupied, `?` unknown, each row ended by
/// `\n` (the grid's `Debug` form). Resolution and origin are not kept.
pub fn write(grid: &OccupancyGrid) -> String {
    format!("{grid:?}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_lines() {
        let p = Path::new("g.txt");
        let e = parse("...\n..\n", p).unwrap_err();
        assert_eq!(e.to_string(), "g.txt:2: row has 2 cells, expected 3");
        let e = parse("...\n.x.\n", p).unwrap_err();
        assert!(matches!(
            e,
            FormatError::BadCell {
                line: 2,
                column: 2,
                found: 'x',
                ..
            }
        ));
        let e = parse("...\n\n...\n", p).unwrap_err();
        assert!(matches!(
            e,
            FormatError::RowWidth {
                line: 2,
                got: 0,
                ..
            }
        ));
        assert!(matches!(
            parse("; only\n\n", p),
            Err(FormatError::Truncated { .. })
        ));
    }

    #[test]
    fn round_trip_with_crlf_and_blank_tail() {
        let p = Path::new("g.txt");
        let g = parse("\r\n#.?\r\n; c\r\n..@  \r\n\r\n\r\n", p).unwrap();
        assert_eq!(write(&g), "#.?\n..#\n");
        assert_eq!(parse(&write(&g), p).unwrap(), g);
    }
}
