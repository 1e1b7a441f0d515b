//! Cells, cell states and the eight grid directions.

/// A cell of an [`OccupancyGrid`](super::OccupancyGrid): column `x`, row `y`, with row 0 at the
/// bottom (y grows upwards, as in ROS and in world coordinates).
///
/// Serialised as an `[x, y]` pair, as traces and plans write it:
/// ```
/// use fusionnav::grid::Cell;
/// #[derive(serde::Serialize, serde::Deserialize)]
/// struct Row { cell: Cell }
/// let text = toml::to_string(&Row { cell: Cell::new(3, 4) }).unwrap();
/// assert_eq!(text.trim(), "cell = [3, 4]");
/// assert_eq!(toml::from_str::<Row>(&text).unwrap().cell, Cell::new(3, 4));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Cell {
    /// Column, 0 at the left edge.
    pub x: u32,
    /// Row, 0 at the bottom edge.
    pub y: u32,
}

impl Cell {
    /// The cell at column `x`, row `y`.
    pub const fn new(x: u32, y: u32) -> Self {
        Self { x, y }
    }
}

impl serde::Serialize for Cell {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.x, self.y].serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for Cell {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let [x, y] = <[u32; 2]>::deserialize(d)?;
        Ok(Self::new(x, y))
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// What is known of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum CellState {
    /// Known to be free.
    #[default]
    Free = 0,
    /// Known to be occupied.
    Occupied = 1,
    /// Not known (ROS value -1; never observed by the mapper).
    Unknown = 2,
}

impl CellState {
    /// The character the text pictures and the text-grid format use: `.` free, `#` occupied,
    /// `?` unknown.
    pub const fn symbol(self) -> char {
        match self {
            CellState::Free => '.',
            CellState::Occupied => '#',
            CellState::Unknown => '?',
        }
    }
}

/// The eight grid directions, numbered n1..n8 as the paper's Figure 1 and Table 1 use them:
/// E, NE, N, NW, W, SW, S, SE, i.e. 0, 45, ..., 315 degrees counter-clockwise from +x with y up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    /// n1, 0 degrees.
    E = 0,
    /// n2, 45 degrees.
    NE = 1,
    /// n3, 90 degrees.
    N = 2,
    /// n4, 135 degrees.
    NW = 3,
    /// n5, 180 degrees.
    W = 4,
    /// n6, 225 degrees.
    SW = 5,
    /// n7, 270 degrees.
    S = 6,
    /// n8, 315 degrees.
    SE = 7,
}

impl Direction {
    /// All eight, in the order n1..n8.
    pub const ALL: [Direction; 8] = [
        Direction::E,
        Direction::NE,
        Direction::N,
        Direction::NW,
        Direction::W,
        Direction::SW,
        Direction::S,
        Direction::SE,
    ];

    /// The direction with index `i` (0 = n1 = E), modulo 8.
    pub const fn from_index(i: usize) -> Self {
        Self::ALL[i % 8]
    }

    /// Index 0..8 (0 = n1 = E).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Step in x and y (y up).
    pub const fn delta(self) -> (i32, i32) {
        match self {
            Direction::E => (1, 0),
            Direction::NE => (1, 1),
            Direction::N => (0, 1),
            Direction::NW => (-1, 1),
            Direction::W => (-1, 0),
            Direction::SW => (-1, -1),
            Direction::S => (0, -1),
            Direction::SE => (1, -1),
        }
    }

    /// The direction of a unit step `(dx, dy)` with each component in -1..=1, not both 0.
    pub const fn from_delta(dx: i32, dy: i32) -> Option<Self> {
        Some(match (dx, dy) {
            (1, 0) => Direction::E,
            (1, 1) => Direction::NE,
            (0, 1) => Direction::N,
            (-1, 1) => Direction::NW,
            (-1, 0) => Direction::W,
            (-1, -1) => Direction::SW,
            (0, -1) => Direction::S,
            (1, -1) => Direction::SE,
            _ => return None,
        })
    }

    /// True for NE, NW, SW, SE.
    pub const fn is_diagonal(self) -> bool {
        self.index() % 2 == 1
    }

    /// Cost of one step in cells: 1 straight, sqrt(2) diagonal.
    pub const fn cost(self) -> f64 {
        if self.is_diagonal() {
            std::f64::consts::SQRT_2
        } else {
            1.0
        }
    }

    /// Angle in degrees counter-clockwise from +x (0, 45, ..., 315).
    pub const fn angle_deg(self) -> f64 {
        45.0 * self.index() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct Record {
        one: Cell,
        many: Vec<Cell>,
    }

    #[test]
    fn cells_serialise_as_pairs_and_read_back() {
        let r = Record {
            one: Cell::new(0, u32::MAX),
            many: vec![Cell::new(1, 2), Cell::new(3, 4)],
        };
        let text = toml::to_string(&r).unwrap();
        assert_eq!(text, "one = [0, 4294967295]\nmany = [[1, 2], [3, 4]]\n");
        assert_eq!(toml::from_str::<Record>(&text).unwrap(), r);
        assert!(toml::from_str::<Record>("one = [1]\nmany = []").is_err());
        assert!(toml::from_str::<Record>("one = [1, -2]\nmany = []").is_err());
    }
}
