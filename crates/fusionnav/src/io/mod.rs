//! Map and scenario formats: Moving AI (`.map`, `.scen`), ROS map_server (YAML + PGM/PNG) and a
//! plain text grid.
//!
//! Every reader returns an [`OccupancyGrid`] in the one internal convention (row 0 at the
//! bottom, y up). Each format keeps its own coordinate convention at the boundary; a
//! [`LoadedMap`] remembers which one its file used and converts cells both ways:
//!
//! | format | file convention | internal cell of file (x, y) |
//! |---|---|---|
//! | [`MapFormat::MovingAi`] | (0, 0) top-left, y down | (x, height - 1 - y) |
//! | [`MapFormat::Ascii`] | (0, 0) top-left, y down | (x, height - 1 - y) |
//! | [`MapFormat::Ros`] | (0, 0) lower-left, y up | (x, y) |
//!
//! Malformed input is a [`FormatError`] naming the file, the line where there is one, and what
//! is wrong; no reader panics on any input.
//!
//! ```
//! use fusionnav::grid::Cell;
//! use fusionnav::io::{movingai, LoadedMap, MapFormat};
//! use std::path::Path;
//!
//! let text = "type octile\nheight 2\nwidth 3\nmap\n..@\n...\n";
//! let grid = movingai::parse_map(text, Path::new("tiny.map")).unwrap();
//! let map = LoadedMap { grid, format: MapFormat::MovingAi };
//! // File cell (2, 0) is the top-right corner: internal row 1.
//! assert_eq!(map.to_cell(2, 0), Some(Cell::new(2, 1)));
//! assert_eq!(map.from_cell(Cell::new(2, 1)), (2, 0));
//! assert!(map.grid.is_blocked(Cell::new(2, 1)));
//! ```

pub mod ascii;
pub mod movingai;
mod raster;
pub mod ros;

pub use raster::{Channels, MapImage};

use crate::grid::{Cell, CellState, GridError, OccupancyGrid};
use crate::limits::{Budget, LimitError, ReadError};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// Why a map, scenario or image file could not be read or written.
///
/// The `Display` form starts with the file and, where there is one, the 1-based line:
/// `maps/x.map:3: expected `width N`, found `wdth 4``.
#[derive(Debug, thiserror::Error)]
pub enum FormatError {
    /// The file could not be read or written.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The file is not UTF-8 text.
    #[error("{}:{line}: not UTF-8 text", .path.display())]
    NotText {
        /// The file.
        path: PathBuf,
        /// First line holding an invalid byte.
        line: usize,
    },
    /// A line does not have the expected form.
    #[error("{}:{line}: expected {expected}, found `{found}`", .path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// What was expected, e.g. "`width N`".
        expected: String,
        /// The line (or field) as found.
        found: String,
    },
    /// The file ends before something it must hold.
    #[error("{}:{line}: file ends early: expected {expected}", .path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// The line where the missing content should be.
        line: usize,
        /// What was expected there.
        expected: String,
    },
    /// A number field does not hold a valid number.
    #[error("{}:{line}: {field} `{text}` is not {expected}", .path.display())]
    BadNumber {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// Name of the field, e.g. "width" or "start x".
        field: String,
        /// The text found.
        text: String,
        /// What kind of number was expected, e.g. "a non-negative integer".
        expected: &'static str,
    },
    /// A map row is not as wide as the map.
    #[error("{}:{line}: row has {got} cells, expected {expected}", .path.display())]
    RowWidth {
        /// The file.
        path: PathBuf,
        /// The line of the row.
        line: usize,
        /// The map's width.
        expected: usize,
        /// Cells found on the row.
        got: usize,
    },
    /// A map row holds a character that is not a cell.
    #[error("{}:{line}:{column}: `{found}` is not a map cell (expected {expected})", .path.display())]
    BadCell {
        /// The file.
        path: PathBuf,
        /// The line of the row.
        line: usize,
        /// 1-based column (character) on the line.
        column: usize,
        /// The character found.
        found: char,
        /// The characters allowed.
        expected: &'static str,
    },
    /// A record line has the wrong number of fields.
    #[error("{}:{line}: expected {expected} fields separated by tabs or spaces, found {got}", .path.display())]
    FieldCount {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// Fields required.
        expected: usize,
        /// Fields found.
        got: usize,
    },
    /// A start or goal lies outside the map size given on its line.
    #[error("{}:{line}: {what} ({x}, {y}) is outside the {width} x {height} map", .path.display())]
    OutOfBounds {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// "start" or "goal".
        what: &'static str,
        /// Column in the file's convention.
        x: u32,
        /// Row in the file's convention.
        y: u32,
        /// Map width given on the line.
        width: u32,
        /// Map height given on the line.
        height: u32,
    },
    /// A scenario line names a map size that is not the size of the map it is checked against.
    #[error("{}:{line}: scenario is for a {expected_width} x {expected_height} map, but the map is {width} x {height}", .path.display())]
    MapMismatch {
        /// The scenario file.
        path: PathBuf,
        /// The first mismatching line.
        line: usize,
        /// Width on the line.
        expected_width: u32,
        /// Height on the line.
        expected_height: u32,
        /// The map's width.
        width: u32,
        /// The map's height.
        height: u32,
    },
    /// The YAML is not valid YAML, or not a mapping of keys.
    #[error("{}{}: {message}", .path.display(), line_suffix(*.line))]
    Yaml {
        /// The YAML file.
        path: PathBuf,
        /// The line, when known.
        line: Option<usize>,
        /// What the YAML parser said.
        message: String,
    },
    /// A required key is missing.
    #[error("{}: missing required key `{key}`", .path.display())]
    MissingKey {
        /// The file.
        path: PathBuf,
        /// The key.
        key: &'static str,
    },
    /// A key holds a value of the wrong type or out of range.
    #[error("{}{}: `{key}` must be {expected}, found {found}", .path.display(), line_suffix(*.line))]
    BadValue {
        /// The file.
        path: PathBuf,
        /// The line of the key, when known.
        line: Option<usize>,
        /// The key.
        key: &'static str,
        /// What is allowed.
        expected: String,
        /// What was found.
        found: String,
    },
    /// The image named by a map YAML's `image` key cannot be read.
    #[error("{}{}: `image` file {} cannot be read: {source}", .path.display(), line_suffix(*.line), .image.display())]
    MissingImage {
        /// The YAML file.
        path: PathBuf,
        /// The line of the `image` key, when known.
        line: Option<usize>,
        /// The image path, resolved against the YAML's folder.
        image: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// An image file is malformed or of an unsupported kind.
    #[error("{}: bad image: {message}", .path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The map's size or resolution is not allowed for a grid.
    #[error("{}: {source}", .path.display())]
    Grid {
        /// The file.
        path: PathBuf,
        /// Why the grid could not be built.
        #[source]
        source: GridError,
    },
    /// No format was given and the file's extension does not name one.
    #[error("{}: unknown map format (use a .map, .yaml/.yml, .txt/.grid file, or name the format: movingai, ros, ascii)", .path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The file asks for more than a [`Budget`] limit allows.
    #[error("{}: {source}", .path.display())]
    Limit {
        /// The file.
        path: PathBuf,
        /// The limit and the flag that raises it.
        source: LimitError,
    },
    /// A writer was asked not to overwrite a file that exists.
    #[error("{}: file exists (allow overwriting to replace it)", .path.display())]
    Exists {
        /// The file.
        path: PathBuf,
    },
}

fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

/// A map file format.
///
/// ```
/// use fusionnav::io::MapFormat;
/// use std::path::Path;
/// assert_eq!("ros".parse::<MapFormat>(), Ok(MapFormat::Ros));
/// assert_eq!(MapFormat::from_path(Path::new("maps/arena.map")), Some(MapFormat::MovingAi));
/// assert_eq!(MapFormat::Ascii.name(), "ascii");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapFormat {
    /// Moving AI benchmark map (`.map`), y down from the top-left.
    MovingAi,
    /// ROS map_server YAML + image (`.yaml`, `.yml`), y up from the lower-left.
    Ros,
    /// Text grid of [`ascii`] (`.txt`, `.grid`), y down from the top-left.
    Ascii,
}

impl MapFormat {
    /// All formats.
    pub const ALL: [MapFormat; 3] = [MapFormat::MovingAi, MapFormat::Ros, MapFormat::Ascii];

    /// The name [`FromStr`] accepts: `movingai`, `ros` or `ascii`.
    pub const fn name(self) -> &'static str {
        match self {
            MapFormat::MovingAi => "movingai",
            MapFormat::Ros => "ros",
            MapFormat::Ascii => "ascii",
        }
    }

    /// The format named by a file's extension (case-insensitive): `.map` Moving AI,
    /// `.yaml`/`.yml` ROS, `.txt`/`.grid` text grid.
    pub fn from_path(path: &Path) -> Option<MapFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "map" => Some(MapFormat::MovingAi),
            "yaml" | "yml" => Some(MapFormat::Ros),
            "txt" | "grid" => Some(MapFormat::Ascii),
            _ => None,
        }
    }

    /// Whether the file convention has y down from the top-left (Moving AI, text grid).
    pub const fn y_down(self) -> bool {
        !matches!(self, MapFormat::Ros)
    }
}

impl fmt::Display for MapFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A format name that [`MapFormat::from_str`] does not know.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown map format `{0}` (expected movingai, ros or ascii)")]
pub struct UnknownFormatName(pub String);

impl FromStr for MapFormat {
    type Err = UnknownFormatName;

    /// `movingai`, `ros` or `ascii` (case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        MapFormat::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownFormatName(s.to_string()))
    }
}

/// A loaded map with the coordinate convention of its file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMap {
    /// The grid, in the internal convention (row 0 at the bottom).
    pub grid: OccupancyGrid,
    /// The format it came from, which fixes the file's coordinate convention.
    pub format: MapFormat,
}

impl LoadedMap {
    /// The internal cell of a cell given in the file's convention, `None` outside the grid.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, OccupancyGrid};
    /// use fusionnav::io::{LoadedMap, MapFormat};
    /// let grid = OccupancyGrid::new(4, 3, 1.0).unwrap();
    /// let ros = LoadedMap { grid: grid.clone(), format: MapFormat::Ros };
    /// assert_eq!(ros.to_cell(1, 0), Some(Cell::new(1, 0)));
    /// let mai = LoadedMap { grid, format: MapFormat::MovingAi };
    /// assert_eq!(mai.to_cell(1, 0), Some(Cell::new(1, 2)));
    /// assert_eq!(mai.to_cell(4, 0), None);
    /// ```
    pub fn to_cell(&self, x: i64, y: i64) -> Option<Cell> {
        let c = self.grid.cell(x, y)?;
        Some(if self.format.y_down() {
            Cell::new(c.x, self.grid.height() - 1 - c.y)
        } else {
            c
        })
    }

    /// The file-convention coordinates of an internal cell (which must be inside the grid).
    pub fn from_cell(&self, c: Cell) -> (u32, u32) {
        if self.format.y_down() {
            (
                c.x,
                self.grid.height().saturating_sub(1).saturating_sub(c.y),
            )
        } else {
            (c.x, c.y)
        }
    }
}

/// Reads a map file. With `format` `None` the format comes from the extension
/// ([`MapFormat::from_path`]); an unknown one is a [`FormatError::UnknownFormat`] naming the file.
pub fn read_map(path: &Path, format: Option<MapFormat>) -> Result<LoadedMap, FormatError> {
    read_map_within(path, format, &Budget::default())
}

/// [`read_map`] within a [`Budget`]: a file larger than `max_input_bytes` or a map of more than
/// `max_cells` cells is a [`FormatError::Limit`], found before the grid is allocated.
///
/// ```
/// use fusionnav::io::{read_map_within, FormatError};
/// use fusionnav::limits::Budget;
/// use std::path::Path;
/// let small = Budget { max_cells: 100, ..Budget::default() };
/// let err = read_map_within(Path::new("/dev/null"), Some(fusionnav::io::MapFormat::Ascii), &small);
/// assert!(err.is_err());
/// ```
pub fn read_map_within(
    path: &Path,
    format: Option<MapFormat>,
    budget: &Budget,
) -> Result<LoadedMap, FormatError> {
    let format = match format.or_else(|| MapFormat::from_path(path)) {
        Some(f) => f,
        None => {
            return Err(FormatError::UnknownFormat {
                path: path.to_path_buf(),
            })
        }
    };
    let grid = match format {
        MapFormat::MovingAi => {
            movingai::parse_map_within(&read_text_within(path, budget)?, path, budget)?
        }
        MapFormat::Ros => ros::read_map_within(path, budget)?,
        MapFormat::Ascii => ascii::parse_within(&read_text_within(path, budget)?, path, budget)?,
    };
    Ok(LoadedMap { grid, format })
}

/// Reads a whole file as UTF-8 text within the default [`Budget`]; see `read_text_within`.
pub fn read_text(path: &Path) -> Result<String, FormatError> {
    read_text_within(path, &Budget::default())
}

/// Reads at most `budget.max_input_bytes` of a file, naming the file on failure.
pub(crate) fn read_bytes_within(path: &Path, budget: &Budget) -> Result<Vec<u8>, FormatError> {
    budget.read_file(path).map_err(|e| match e {
        ReadError::Io(source) => FormatError::Io {
            path: path.to_path_buf(),
            source,
        },
        ReadError::Limit(source) => FormatError::Limit {
            path: path.to_path_buf(),
            source,
        },
    })
}

/// Reads a whole file as UTF-8 text (a leading byte-order mark is dropped), naming the file
/// (and the line of a bad byte) on failure.
pub(crate) fn read_text_within(path: &Path, budget: &Budget) -> Result<String, FormatError> {
    let bytes = read_bytes_within(path, budget)?;
    let bytes = match bytes.strip_prefix(b"\xef\xbb\xbf") {
        Some(rest) => rest.to_vec(),
        None => bytes,
    };
    String::from_utf8(bytes).map_err(|e| {
        let good = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..good].iter().filter(|&&b| b == b'\n').count();
        FormatError::NotText {
            path: path.to_path_buf(),
            line,
        }
    })
}

/// The lines of a text with 1-based numbers, `\r` stripped from line ends. A final line without
/// a newline counts; the empty piece after a final newline does not.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut it = text.split('\n').peekable();
    let mut n = 0;
    std::iter::from_fn(move || {
        let line = it.next()?;
        if line.is_empty() && it.peek().is_none() {
            return None;
        }
        n += 1;
        Some((n, line.strip_suffix('\r').unwrap_or(line)))
    })
}

/// Shortens a found text for an error message.
pub(crate) fn excerpt(s: &str) -> String {
    const MAX: usize = 60;
    let s = s.trim_end();
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(MAX).collect();
        t.push('…');
        t
    }
}

/// Refuses a `width` x `height` map over the budget, naming the file.
pub(crate) fn check_cells(
    budget: &Budget,
    width: u64,
    height: u64,
    path: &Path,
) -> Result<(), FormatError> {
    budget
        .check_cells(width, height)
        .map_err(|source| FormatError::Limit {
            path: path.to_path_buf(),
            source,
        })
}

/// Builds a grid or names the file in the error.
pub(crate) fn grid_error(path: &Path) -> impl FnOnce(GridError) -> FormatError + '_ {
    move |source| FormatError::Grid {
        path: path.to_path_buf(),
        source,
    }
}

/// The cells of text row `line` (line number `n`), each char mapped by `state_of`; a char it
/// maps to `None` is an error naming its column and the `expected` chars.
pub(crate) fn parse_row(
    line: &str,
    n: usize,
    path: &Path,
    expected: &'static str,
    state_of: impl Fn(char) -> Option<CellState>,
) -> Result<Vec<CellState>, FormatError> {
    line.chars()
        .enumerate()
        .map(|(i, ch)| {
            state_of(ch).ok_or_else(|| FormatError::BadCell {
                path: path.to_path_buf(),
                line: n,
                column: i + 1,
                found: ch,
                expected,
            })
        })
        .collect()
}

/// The 1 m grid of `width` x `height` cells from rows listed top row first.
pub(crate) fn grid_from_rows(
    width: u32,
    height: u32,
    rows: Vec<Vec<CellState>>,
    path: &Path,
) -> Result<OccupancyGrid, FormatError> {
    let states: Vec<CellState> = rows.into_iter().rev().flatten().collect();
    OccupancyGrid::from_states(width, height, 1.0, states).map_err(grid_error(path))
}
