//! The occupancy grid: the one map model every planner reads.

use super::{Cell, CellState, DiagonalRule, Direction};
use serde::{Deserialize, Serialize};

/// Pose of the grid's lower-left corner in the world frame, as in a ROS map YAML `origin`:
/// `x`, `y` in metres, `yaw` in radians counter-clockwise.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Origin {
    /// World x of the lower-left corner of cell (0, 0), metres.
    pub x: f64,
    /// World y of the lower-left corner of cell (0, 0), metres.
    pub y: f64,
    /// Rotation of the grid about that corner, radians counter-clockwise.
    pub yaw: f64,
}

/// How planners treat [`CellState::Unknown`] cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UnknownPolicy {
    /// Unknown cells are obstacles (the safe default, and Nav2's `allow_unknown: false`).
    #[default]
    Blocked,
    /// Unknown cells may be traversed.
    Free,
}

/// Why a grid could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// Width or height is zero, or the cell count overflows.
    #[error("grid size {width} x {height} is not allowed (both must be at least 1 and the product below 2^31)")]
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Resolution is not a positive finite number, or so large that lengths over the map are
    /// not finite.
    #[error("resolution {0:?} m/cell is not a positive finite number small enough that lengths over the map are finite")]
    BadResolution(f64),
    /// The number of cells given does not match width x height.
    #[error("expected {expected} cells for the grid, got {got}")]
    CellCount {
        /// width x height.
        expected: usize,
        /// Cells given.
        got: usize,
    },
}

/// An occupancy grid of `width` x `height` square cells of `resolution` metres.
///
/// **The one internal convention:** cell (x, y) is column x from the left and row y from the
/// *bottom* (y up, as ROS's `nav_msgs/OccupancyGrid` and the world frame); cells are stored
/// row-major from (0, 0), index `y * width + x`. Readers of formats with y down (Moving AI, text
/// grids) flip rows on the way in and out. The world position of a cell centre is
/// `origin + R(yaw) * ((x + 0.5) * resolution, (y + 0.5) * resolution)`.
///
/// `Debug` draws the grid as text, top row first: `.` free, `#` occupied, `?` unknown.
///
/// ```
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(4, 2, 0.5).unwrap();
/// grid.set(Cell::new(1, 0), CellState::Occupied);
/// grid.set(Cell::new(3, 1), CellState::Unknown);
/// assert_eq!(format!("{grid:?}"), "...?\n.#..\n");
/// assert!(grid.is_blocked(Cell::new(3, 1))); // unknown is blocked by default
/// assert_eq!(grid.cell_center(Cell::new(1, 0)), (0.75, 0.25));
/// ```
pub struct OccupancyGrid {
    width: u32,
    height: u32,
    resolution: f64,
    origin: Origin,
    unknown: UnknownPolicy,
    states: Vec<CellState>,
    /// See [`revision`](Self::revision).
    revision: u64,
    /// Per block of [`STAMP_BLOCK`] cells (in index order): the revision of the last change of a
    /// cell in it (the grid's first revision when none changed). Revisions are never handed out
    /// twice and a clone copies them, so two grids whose stamps of a block agree hold the same
    /// cells there: [`refresh_copy`](Self::refresh_copy) looks only at blocks whose stamp moved.
    stamps: Vec<u64>,
}

/// `clone_from` into a grid of the same size copies only the blocks of `STAMP_BLOCK` (256) cells
/// whose change stamps differ (equal stamps hold equal cells) and allocates nothing, so a
/// snapshot kept beside a changing grid (the navigator's replan input) is brought up to date at
/// a cost that follows the changed region, not the map.
impl Clone for OccupancyGrid {
    fn clone(&self) -> Self {
        Self {
            width: self.width,
            height: self.height,
            resolution: self.resolution,
            origin: self.origin,
            unknown: self.unknown,
            states: self.states.clone(),
            revision: self.revision,
            stamps: self.stamps.clone(),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        if self.states.len() == source.states.len() && self.stamps.len() == source.stamps.len() {
            let blocks = self
                .states
                .chunks_mut(STAMP_BLOCK)
                .zip(source.states.chunks(STAMP_BLOCK));
            for (b, (dst, src)) in blocks.enumerate() {
                if self.stamps[b] != source.stamps[b] {
                    dst.copy_from_slice(src);
                }
            }
            self.stamps.copy_from_slice(&source.stamps);
        } else {
            self.states.clone_from(&source.states);
            self.stamps.clone_from(&source.stamps);
        }
        self.width = source.width;
        self.height = source.height;
        self.resolution = source.resolution;
        self.origin = source.origin;
        self.unknown = source.unknown;
        self.revision = source.revision;
    }
}

/// Cells per change stamp (see `OccupancyGrid::stamps`).
const STAMP_BLOCK: usize = 256;

/// Equal when size, resolution, origin, policy and every cell agree (revisions are ignored).
impl PartialEq for OccupancyGrid {
    fn eq(&self, other: &Self) -> bool {
        self.width == other.width
            && self.height == other.height
            && self.resolution == other.resolution
            && self.origin == other.origin
            && self.unknown == other.unknown
            && self.states == other.states
    }
}

/// A number never handed out before in this process.
fn fresh_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl OccupancyGrid {
    /// An all-free grid.
    pub fn new(width: u32, height: u32, resolution: f64) -> Result<Self, GridError> {
        let n = checked_len(width, height)?;
        Self::from_states(width, height, resolution, vec![CellState::Free; n])
    }

    /// A grid from its cell states, row-major from the bottom-left cell.
    pub fn from_states(
        width: u32,
        height: u32,
        resolution: f64,
        states: Vec<CellState>,
    ) -> Result<Self, GridError> {
        let n = checked_len(width, height)?;
        // Every path length over the map (at most 2 x cells x resolution) must be finite.
        if !(resolution > 0.0 && (n.max(1) as f64 * resolution * 2.0).is_finite()) {
            return Err(GridError::BadResolution(resolution));
        }
        if states.len() != n {
            return Err(GridError::CellCount {
                expected: n,
                got: states.len(),
            });
        }
        let revision = fresh_revision();
        Ok(Self {
            width,
            height,
            resolution,
            origin: Origin::default(),
            unknown: UnknownPolicy::default(),
            stamps: vec![revision; n.div_ceil(STAMP_BLOCK)],
            states,
            revision,
        })
    }

    /// The same grid with another origin.
    pub fn with_origin(mut self, origin: Origin) -> Self {
        self.origin = origin;
        self
    }

    /// The same grid with another policy for unknown cells.
    pub fn with_unknown_policy(mut self, policy: UnknownPolicy) -> Self {
        self.set_unknown_policy(policy);
        self
    }

    /// Sets the policy for unknown cells.
    pub fn set_unknown_policy(&mut self, policy: UnknownPolicy) {
        if self.unknown != policy {
            self.unknown = policy;
            self.revision = fresh_revision();
        }
    }

    /// A number that identifies what blocks motion on this grid: equal revisions mean equal
    /// cells and unknown policy (a clone keeps the revision; every change through
    /// [`set`](Self::set) or [`set_unknown_policy`](Self::set_unknown_policy) takes a number no
    /// grid of this process had before). Planners key what they derive from a grid (bit rows,
    /// obstacle counts, components) on it, so a query on an unchanged grid does no work over the
    /// whole grid to find out that it is unchanged.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    /// let mut grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
    /// let copy = grid.clone();
    /// assert_eq!(copy.revision(), grid.revision());
    /// grid.set(Cell::new(1, 1), CellState::Occupied);
    /// assert_ne!(copy.revision(), grid.revision());
    /// assert_ne!(OccupancyGrid::new(3, 3, 1.0).unwrap().revision(), copy.revision());
    /// ```
    #[inline]
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Columns.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Rows.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.states.len()
    }
    /// Never true: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
    /// Pose of the lower-left corner.
    pub fn origin(&self) -> Origin {
        self.origin
    }
    /// Policy for unknown cells.
    pub fn unknown_policy(&self) -> UnknownPolicy {
        self.unknown
    }
    /// All cell states, row-major from the bottom-left cell.
    pub fn states(&self) -> &[CellState] {
        &self.states
    }

    /// Whether (x, y) lies in the grid (signed, so neighbours of edge cells can be asked).
    #[inline]
    pub fn contains(&self, x: i64, y: i64) -> bool {
        x >= 0 && y >= 0 && x < self.width as i64 && y < self.height as i64
    }

    /// The cell at signed (x, y), if inside.
    #[inline]
    pub fn cell(&self, x: i64, y: i64) -> Option<Cell> {
        self.contains(x, y).then(|| Cell::new(x as u32, y as u32))
    }

    /// Index of a cell in [`states`](Self::states). The cell must be inside the grid: a cell
    /// outside panics, in release builds too, rather than alias a cell of the next row (use
    /// [`try_index`](Self::try_index) for cells that may be outside).
    ///
    /// ```should_panic
    /// use fusionnav::grid::{Cell, OccupancyGrid};
    /// let g = OccupancyGrid::new(4, 3, 1.0).unwrap();
    /// g.index(Cell::new(4, 0)); // x past the width: not cell (0, 1)
    /// ```
    #[inline]
    pub fn index(&self, cell: Cell) -> usize {
        assert!(
            cell.x < self.width && cell.y < self.height,
            "cell ({}, {}) is outside the {} x {} grid",
            cell.x,
            cell.y,
            self.width,
            self.height
        );
        cell.y as usize * self.width as usize + cell.x as usize
    }

    /// Index of a cell in [`states`](Self::states), `None` outside the grid.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, OccupancyGrid};
    /// let g = OccupancyGrid::new(4, 3, 1.0).unwrap();
    /// assert_eq!(g.try_index(Cell::new(1, 1)), Some(5));
    /// assert_eq!(g.try_index(Cell::new(4, 0)), None);
    /// ```
    #[inline]
    pub fn try_index(&self, cell: Cell) -> Option<usize> {
        (cell.x < self.width && cell.y < self.height)
            .then(|| cell.y as usize * self.width as usize + cell.x as usize)
    }

    /// Brings `copy` (this grid's states as last seen; `len()` of them) up to date and puts
    /// the cells that changed into `changed`, in index order. `seen` holds the change stamps of
    /// the grid `copy` was last brought up to date with (empty or of another length at first:
    /// then every block is compared); only the blocks whose stamp differs are compared, so the
    /// cost follows the changed region, not the map (a few microseconds on 4.4 M cells when a
    /// scan changed a few blocks). Without a stamp to go by, blocks are compared without
    /// branches (a byte difference folded over the block). What keeps a structure derived from
    /// a grid up to date with its changes (the navigator's costmap, the improved A*'s move
    /// masks) uses it.
    pub(crate) fn refresh_copy(
        &self,
        copy: &mut [CellState],
        seen: &mut Vec<u64>,
        changed: &mut Vec<Cell>,
    ) {
        changed.clear();
        let known = seen.len() == self.stamps.len() && copy.len() == self.states.len();
        let blocks = copy
            .chunks_mut(STAMP_BLOCK)
            .zip(self.states.chunks(STAMP_BLOCK));
        for (b, (old, new)) in blocks.enumerate() {
            if known && seen[b] == self.stamps[b] {
                continue;
            }
            let differs = old
                .iter()
                .zip(new)
                .fold(0u8, |acc, (&a, &n)| acc | (a as u8 ^ n as u8));
            if differs == 0 {
                continue;
            }
            for (j, (o, &n)) in old.iter_mut().zip(new).enumerate() {
                if *o != n {
                    *o = n;
                    changed.push(self.cell_of(b * STAMP_BLOCK + j));
                }
            }
        }
        seen.clear();
        seen.extend_from_slice(&self.stamps);
    }

    /// The cell with a given index.
    #[inline]
    pub fn cell_of(&self, index: usize) -> Cell {
        let w = self.width as usize;
        Cell::new((index % w) as u32, (index / w) as u32)
    }

    /// State of a cell inside the grid.
    #[inline]
    pub fn state(&self, cell: Cell) -> CellState {
        self.states[self.index(cell)]
    }

    /// Sets the state of a cell inside the grid.
    #[inline]
    pub fn set(&mut self, cell: Cell, state: CellState) {
        let i = self.index(cell);
        if self.states[i] != state {
            self.states[i] = state;
            self.revision = fresh_revision();
            self.stamps[i / STAMP_BLOCK] = self.revision;
        }
    }

    /// Whether a state blocks motion under this grid's unknown policy.
    #[inline]
    pub fn blocks(&self, state: CellState) -> bool {
        match state {
            CellState::Free => false,
            CellState::Occupied => true,
            CellState::Unknown => self.unknown == UnknownPolicy::Blocked,
        }
    }

    /// Whether the cell with this index blocks motion.
    #[inline]
    pub fn is_blocked_index(&self, index: usize) -> bool {
        self.blocks(self.states[index])
    }

    /// Whether a cell inside the grid blocks motion.
    #[inline]
    pub fn is_blocked(&self, cell: Cell) -> bool {
        self.is_blocked_index(self.index(cell))
    }

    /// Whether signed (x, y) is inside and passable.
    #[inline]
    pub fn is_passable(&self, x: i64, y: i64) -> bool {
        self.contains(x, y) && !self.is_blocked_index(y as usize * self.width as usize + x as usize)
    }

    /// One bool per cell, true where motion is blocked.
    pub fn blocked_mask(&self) -> Vec<bool> {
        self.states.iter().map(|&s| self.blocks(s)).collect()
    }

    /// The neighbour of `cell` in direction `dir` if it is inside, passable, and the step obeys
    /// `rule` for diagonals.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, DiagonalRule, Direction, OccupancyGrid};
    /// let mut grid = OccupancyGrid::new(2, 2, 1.0).unwrap();
    /// grid.set(Cell::new(1, 0), CellState::Occupied);
    /// let from = Cell::new(0, 0);
    /// assert_eq!(grid.step(from, Direction::NE, DiagonalRule::NoCornerCutting), None);
    /// assert_eq!(grid.step(from, Direction::NE, DiagonalRule::OneFree), Some(Cell::new(1, 1)));
    /// ```
    #[inline]
    pub fn step(&self, cell: Cell, dir: Direction, rule: DiagonalRule) -> Option<Cell> {
        let (dx, dy) = dir.delta();
        let (x, y) = (cell.x as i64 + dx as i64, cell.y as i64 + dy as i64);
        if !self.is_passable(x, y) {
            return None;
        }
        if dir.is_diagonal() {
            let a = self.is_passable(x, cell.y as i64);
            let b = self.is_passable(cell.x as i64, y);
            if !rule.allows(a, b) {
                return None;
            }
        }
        Some(Cell::new(x as u32, y as u32))
    }

    /// Counts of free, occupied and unknown cells (by state, whatever the policy).
    pub fn counts(&self) -> CellCounts {
        let mut c = CellCounts::default();
        for s in &self.states {
            match s {
                CellState::Free => c.free += 1,
                CellState::Occupied => c.occupied += 1,
                CellState::Unknown => c.unknown += 1,
            }
        }
        c
    }

    /// World coordinates (metres) of a cell's centre.
    pub fn cell_center(&self, cell: Cell) -> (f64, f64) {
        self.grid_to_world(cell.x as f64 + 0.5, cell.y as f64 + 0.5)
    }

    /// World coordinates of a point given in (fractional) cell units from the lower-left corner.
    pub fn grid_to_world(&self, gx: f64, gy: f64) -> (f64, f64) {
        let (s, c) = self.origin.yaw.sin_cos();
        let (lx, ly) = (gx * self.resolution, gy * self.resolution);
        (
            self.origin.x + c * lx - s * ly,
            self.origin.y + s * lx + c * ly,
        )
    }

    /// A world point in fractional cell units from the lower-left corner.
    pub fn world_to_grid(&self, wx: f64, wy: f64) -> (f64, f64) {
        let (s, c) = self.origin.yaw.sin_cos();
        let (dx, dy) = (wx - self.origin.x, wy - self.origin.y);
        (
            (c * dx + s * dy) / self.resolution,
            (-s * dx + c * dy) / self.resolution,
        )
    }

    /// The cell containing a world point, if inside the grid.
    pub fn world_to_cell(&self, wx: f64, wy: f64) -> Option<Cell> {
        let (gx, gy) = self.world_to_grid(wx, wy);
        if !(gx.is_finite() && gy.is_finite()) {
            return None;
        }
        self.cell(gx.floor() as i64, gy.floor() as i64)
    }

    /// Fraction of cells that block motion.
    pub fn obstacle_ratio(&self) -> f64 {
        self.states.iter().filter(|&&s| self.blocks(s)).count() as f64 / self.len() as f64
    }
}

impl std::fmt::Debug for OccupancyGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let w = self.width as usize;
        for row in self.states.chunks(w).rev() {
            let line: String = row.iter().map(|s| s.symbol()).collect();
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}

/// Numbers of cells by state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
pub struct CellCounts {
    /// Free cells.
    pub free: usize,
    /// Occupied cells.
    pub occupied: usize,
    /// Unknown cells.
    pub unknown: usize,
}

fn checked_len(width: u32, height: u32) -> Result<usize, GridError> {
    let n = width as u64 * height as u64;
    if width == 0 || height == 0 || n >= 1 << 31 {
        return Err(GridError::BadSize { width, height });
    }
    Ok(n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn clone_from_equals_a_clone_and_keeps_the_stamps() {
        // A snapshot brought up to date by `clone_from` after changes to the source and to
        // the snapshot itself (the navigator marks cells on it) is the source's clone.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let states = [CellState::Free, CellState::Occupied, CellState::Unknown];
        let mut grid = OccupancyGrid::new(61, 53, 0.5).unwrap();
        let mut snapshot = grid.clone();
        for round in 0..30 {
            for _ in 0..rng.random_range(0..30) {
                let c = Cell::new(rng.random_range(0..61), rng.random_range(0..53));
                grid.set(c, states[rng.random_range(0..3)]);
            }
            for _ in 0..rng.random_range(0..4) {
                let c = Cell::new(rng.random_range(0..61), rng.random_range(0..53));
                snapshot.set(c, states[rng.random_range(0..3)]);
            }
            snapshot.clone_from(&grid);
            assert_eq!(snapshot, grid, "round {round}");
            assert_eq!(snapshot.revision(), grid.revision());
            assert_eq!(snapshot.stamps, grid.stamps);
        }
        // Of another size: a plain copy.
        let mut small = OccupancyGrid::new(3, 2, 1.0).unwrap();
        small.clone_from(&grid);
        assert_eq!(small, grid);
    }

    #[test]
    fn refresh_copy_finds_every_change_in_index_order() {
        // One copy refreshed against a grid that changes and, every other round, against a
        // clone of it changed apart (as the navigator's grid with impassable cells marked).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let states = [CellState::Free, CellState::Occupied, CellState::Unknown];
        let mut grid = OccupancyGrid::new(97, 31, 1.0).unwrap();
        let mut copy = grid.states().to_vec();
        let (mut stamps, mut changed) = (Vec::new(), Vec::new());
        for round in 0..40 {
            for _ in 0..rng.random_range(0..40) {
                let c = Cell::new(rng.random_range(0..97), rng.random_range(0..31));
                grid.set(c, states[rng.random_range(0..3)]);
            }
            let mut other = grid.clone();
            for _ in 0..rng.random_range(0..5) {
                let c = Cell::new(rng.random_range(0..97), rng.random_range(0..31));
                other.set(c, states[rng.random_range(0..3)]);
            }
            let target = if round % 2 == 1 { &other } else { &grid };
            let expected: Vec<Cell> = (0..copy.len())
                .filter(|&i| copy[i] != target.states()[i])
                .map(|i| target.cell_of(i))
                .collect();
            target.refresh_copy(&mut copy, &mut stamps, &mut changed);
            assert_eq!(changed, expected, "round {round}");
            assert_eq!(copy, target.states());
            // Again at once: nothing to do.
            target.refresh_copy(&mut copy, &mut stamps, &mut changed);
            assert!(changed.is_empty());
        }
    }
}
