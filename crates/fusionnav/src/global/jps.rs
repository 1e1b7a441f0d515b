//! Jump Point Search: an exact shortest-path search on the 8-connected grid under the
//! no-corner-cutting rule (the Moving AI rule), that expands only *jump points*.
//!
//! # The rules
//! A node reached by a straight step keeps going straight; one reached by a diagonal step keeps
//! its diagonal and its two straight components. Every other neighbour is reached at least as
//! cheaply by a path that does not pass the node (diagonal steps first, then straight ones: the
//! canonical order of Harabor and Grastien's later papers), so it is pruned, unless it is
//! *forced*. Without corner cutting only straight moves have forced neighbours: moving east into
//! `x`, the cell north of `x` is forced when it is free and the cell north of the previous cell
//! is blocked (no diagonal from the previous cell reaches it), and then so is the diagonal north
//! east of `x`. A diagonal move needs both its side cells free, so a diagonal arrival has none.
//!
//! A *jump* repeats the move until it meets the goal, a blocked cell (nothing found) or a cell
//! with a forced neighbour: that cell is a jump point, the only successor pushed. A diagonal jump
//! stops, besides, at every cell from which a straight jump along one of its components finds a
//! jump point. The A* over jump points, with the octile heuristic in the conventional A*'s exact
//! fixed-point units ([`UNIT`]), finds the octile-optimal length; the cell path is the jump points
//! joined by their straight and diagonal runs, so consecutive cells are 8-adjacent.
//!
//! # Block-based straight jumps
//! Straight jumps are scans over **bit lines**: one bit per passable cell, 64 cells per word, by
//! rows (for east and west) and by columns (for north and south, a transposed copy). One word of
//! the line and of the two lines beside it gives, for 64 cells at once, the cells that stop the
//! jump: `!line | (side & !side_shifted)` (blocked, or a free side cell whose predecessor's side
//! cell is blocked); the first set bit is the stop. Diagonal jumps step cell by cell and run two
//! such scans at each step. The bit lines and the connected [`Components`] (which answer
//! unreachable pairs at once) are built once per grid and kept while the grid's
//! [`revision`](OccupancyGrid::revision) is unchanged: a query does no work over the whole grid.
//!
//! ```
//! use fusionnav::global::{AStar, GlobalPlanner, JumpPointSearch};
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! let mut grid = OccupancyGrid::new(200, 100, 1.0).unwrap();
//! for y in 0..90 {
//!     grid.set(Cell::new(100, y), CellState::Occupied); // a wall with a gap at the top
//! }
//! let (s, t) = (Cell::new(5, 5), Cell::new(195, 5));
//! let mut jps = JumpPointSearch::default();
//! let plan = jps.plan(&grid, s, t).unwrap();
//! let mut astar = AStar::default();
//! let reference = astar.plan(&grid, s, t).unwrap();
//! assert!((jps.last_cost().unwrap() - astar.last_cost().unwrap()).abs() < 1e-9);
//! assert_eq!((plan.cells.first(), plan.cells.last()), (Some(&s), Some(&t)));
//! assert!(plan.stats.expanded * 20 < reference.stats.expanded);
//! ```

use super::astar::{Heuristic, DIAG_UNITS, UNIT};
use super::limits::{search_outcome, Budget};
use super::search::{RadixQueue, SearchWorkspace, NO_PARENT};
use super::{
    cells_of_indices, check_endpoints, exact_plan, GlobalPlanner, Plan, PlanError, SearchLimits,
    SearchStats,
};
use crate::grid::{Cell, Components, DiagonalRule, OccupancyGrid};
use std::time::Instant;

/// Passable cells as bits along lines (the rows, or the columns), 64 cells per word, lowest
/// position in the lowest bit; bits past a line's end are 0, as if blocked.
#[derive(Clone, Debug, Default)]
struct BitLines {
    lines: usize,
    len: usize,
    words: usize,
    bits: Vec<u64>,
}

impl BitLines {
    /// The rows (`transpose` false: line `y`, position `x`) or the columns (true: line `x`,
    /// position `y`) of a `width` x `height` row-major mask of blocked cells. Either way the mask
    /// is read in order: the columns' words are filled 64 rows at a time.
    fn new(blocked: &[bool], width: usize, height: usize, transpose: bool) -> Self {
        let (lines, len) = if transpose {
            (width, height)
        } else {
            (height, width)
        };
        let words = len.div_ceil(64);
        let mut bits = vec![0u64; lines * words];
        for (i, _) in blocked.iter().enumerate().filter(|(_, &b)| !b) {
            let (x, y) = (i % width, i / width);
            let (line, pos) = if transpose { (x, y) } else { (y, x) };
            bits[line * words + pos / 64] |= 1 << (pos % 64);
        }
        Self {
            lines,
            len,
            words,
            bits,
        }
    }

    /// Word `w` of line `line`, 0 (all blocked) for a line outside.
    #[inline]
    fn word(&self, line: i64, w: usize) -> u64 {
        if line < 0 || line as usize >= self.lines {
            0
        } else {
            self.bits[line as usize * self.words + w]
        }
    }

    /// Whether the cell at signed (`line`, `pos`) is inside and passable.
    #[inline]
    fn free(&self, line: i64, pos: i64) -> bool {
        pos >= 0
            && (pos as usize) < self.len
            && self.word(line, pos as usize / 64) >> (pos % 64) & 1 == 1
    }

    /// Scanning from `pos` towards larger positions: the first position that stops a straight
    /// jump (a blocked cell, or a free cell with a forced neighbour) and whether it is free;
    /// `None` when the line ends first.
    fn stop_up(&self, line: usize, pos: usize) -> Option<(usize, bool)> {
        let l = line as i64;
        let first = pos + 1;
        let mut w = first / 64;
        let mut mask = !0u64 << (first % 64);
        while w < self.words {
            let r = self.word(l, w);
            let (a, b) = (self.word(l + 1, w), self.word(l - 1, w));
            let (ac, bc) = if w > 0 {
                (self.word(l + 1, w - 1) >> 63, self.word(l - 1, w - 1) >> 63)
            } else {
                (0, 0)
            };
            // Bit i of `a_prev`: the side cell of position i - 1.
            let a_prev = a << 1 | ac;
            let b_prev = b << 1 | bc;
            let stop = (!r | (a & !a_prev) | (b & !b_prev)) & mask;
            if stop != 0 {
                let p = w * 64 + stop.trailing_zeros() as usize;
                return (p < self.len).then(|| (p, r >> (p % 64) & 1 == 1));
            }
            w += 1;
            mask = !0;
        }
        None
    }

    /// As [`stop_up`](Self::stop_up), towards smaller positions.
    fn stop_down(&self, line: usize, pos: usize) -> Option<(usize, bool)> {
        if pos == 0 {
            return None;
        }
        let l = line as i64;
        let last = pos - 1;
        let mut w = last / 64;
        let mut mask = if last % 64 == 63 {
            !0u64
        } else {
            (1u64 << (last % 64 + 1)) - 1
        };
        loop {
            let r = self.word(l, w);
            let (a, b) = (self.word(l + 1, w), self.word(l - 1, w));
            let (ac, bc) = if w + 1 < self.words {
                (self.word(l + 1, w + 1) & 1, self.word(l - 1, w + 1) & 1)
            } else {
                (0, 0)
            };
            // Bit i of `a_next`: the side cell of position i + 1.
            let a_next = a >> 1 | ac << 63;
            let b_next = b >> 1 | bc << 63;
            let stop = (!r | (a & !a_next) | (b & !b_next)) & mask;
            if stop != 0 {
                let p = w * 64 + 63 - stop.leading_zeros() as usize;
                return Some((p, r >> (p % 64) & 1 == 1));
            }
            if w == 0 {
                return None;
            }
            w -= 1;
            mask = !0;
        }
    }

    /// A straight jump along `line` from `pos` (towards larger positions when `up`): the jump
    /// point found, or the goal position `goal` (when the goal lies on this line) if the jump
    /// passes it.
    #[inline]
    fn jump(&self, line: usize, pos: usize, up: bool, goal: Option<usize>) -> Option<usize> {
        if up {
            let stop = self.stop_up(line, pos);
            let end = stop.map_or(self.len, |s| s.0);
            match goal {
                Some(g) if g > pos && g < end => Some(g),
                _ => stop.and_then(|(p, free)| free.then_some(p)),
            }
        } else {
            let stop = self.stop_down(line, pos);
            let end = stop.map_or(-1, |s| s.0 as i64);
            match goal {
                Some(g) if g < pos && g as i64 > end => Some(g),
                _ => stop.and_then(|(p, free)| free.then_some(p)),
            }
        }
    }
}

/// What JPS derives from one grid: its bit lines both ways and its components.
#[derive(Clone, Debug)]
struct JumpMap {
    revision: u64,
    width: u32,
    height: u32,
    /// Line `y`, position `x`.
    rows: BitLines,
    /// Line `x`, position `y`.
    cols: BitLines,
    components: Components,
}

impl JumpMap {
    fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let blocked = grid.blocked_mask();
        Self {
            revision: grid.revision(),
            width: grid.width(),
            height: grid.height(),
            rows: BitLines::new(&blocked, w, h, false),
            cols: BitLines::new(&blocked, w, h, true),
            components: Components::new(grid, DiagonalRule::NoCornerCutting),
        }
    }

    #[inline]
    fn free(&self, x: i64, y: i64) -> bool {
        self.rows.free(y, x)
    }

    /// The jump from (`x`, `y`) in direction (`dx`, `dy`): the jump point (or the goal) and the
    /// number of steps to it.
    #[inline]
    fn jump(&self, x: u32, y: u32, dx: i32, dy: i32, goal: (u32, u32)) -> Option<(u32, u32, u32)> {
        let (gx, gy) = goal;
        if dy == 0 {
            let on = (gy == y).then_some(gx as usize);
            let nx = self.rows.jump(y as usize, x as usize, dx > 0, on)? as u32;
            return Some((nx, y, nx.abs_diff(x)));
        }
        if dx == 0 {
            let on = (gx == x).then_some(gy as usize);
            let ny = self.cols.jump(x as usize, y as usize, dy > 0, on)? as u32;
            return Some((x, ny, ny.abs_diff(y)));
        }
        let (mut cx, mut cy) = (x as i64, y as i64);
        let (dx, dy) = (dx as i64, dy as i64);
        let mut steps = 0;
        loop {
            let (nx, ny) = (cx + dx, cy + dy);
            if !(self.free(nx, cy) && self.free(cx, ny) && self.free(nx, ny)) {
                return None;
            }
            (cx, cy) = (nx, ny);
            steps += 1;
            let (ux, uy) = (cx as u32, cy as u32);
            if (ux, uy) == goal {
                return Some((ux, uy, steps));
            }
            let on_row = (gy == uy).then_some(gx as usize);
            let on_col = (gx == ux).then_some(gy as usize);
            if self
                .rows
                .jump(uy as usize, ux as usize, dx > 0, on_row)
                .is_some()
                || self
                    .cols
                    .jump(ux as usize, uy as usize, dy > 0, on_col)
                    .is_some()
            {
                return Some((ux, uy, steps));
            }
        }
    }

    /// The directions to jump in from (`x`, `y`), entered by the step (`dx`, `dy`) (signs;
    /// `(0, 0)` at the start), into `out`; returns how many.
    #[inline]
    fn successors(&self, x: u32, y: u32, dx: i32, dy: i32, out: &mut [(i32, i32); 8]) -> usize {
        let (xi, yi) = (x as i64, y as i64);
        let mut n = 0;
        let mut add = |d: (i32, i32)| {
            out[n] = d;
            n += 1;
        };
        match (dx, dy) {
            (0, 0) => {
                for d in [
                    (1, 0),
                    (-1, 0),
                    (0, 1),
                    (0, -1),
                    (1, 1),
                    (-1, 1),
                    (-1, -1),
                    (1, -1),
                ] {
                    add(d);
                }
            }
            (dx, 0) => {
                add((dx, 0));
                for s in [1, -1] {
                    if self.free(xi, yi + s) && !self.free(xi - dx as i64, yi + s) {
                        add((0, s as i32));
                        add((dx, s as i32));
                    }
                }
            }
            (0, dy) => {
                add((0, dy));
                for s in [1, -1] {
                    if self.free(xi + s, yi) && !self.free(xi + s, yi - dy as i64) {
                        add((s as i32, 0));
                        add((s as i32, dy));
                    }
                }
            }
            (dx, dy) => {
                add((dx, 0));
                add((0, dy));
                add((dx, dy));
            }
        }
        n
    }
}

/// Jump Point Search (see the [module docs](self)), a [`GlobalPlanner`] named `jps`: exact
/// octile-optimal paths under [`DiagonalRule::NoCornerCutting`], the only rule it supports.
/// Keeps the bit lines of the last grid, a reused [`SearchWorkspace`] and, until the next call,
/// the jump points it expanded and the path's cost.
#[derive(Clone, Debug, Default)]
pub struct JumpPointSearch {
    limits: SearchLimits,
    map: Option<JumpMap>,
    workspace: SearchWorkspace,
    radix: RadixQueue,
    /// Jump points expanded by the last call, in order (cell indices).
    explored: Vec<u32>,
    width: u32,
    cost: Option<f64>,
    /// Scratch: the jump points of the path.
    path: Vec<u32>,
}

impl JumpPointSearch {
    /// A planner bounded by `limits`.
    pub fn new(limits: SearchLimits) -> Self {
        Self {
            limits,
            ..Self::default()
        }
    }

    /// Cost in cells (1 per straight step, `sqrt(2)` per diagonal) of the path returned by the
    /// last successful [`plan`](GlobalPlanner::plan) call; `None` after an error.
    pub fn last_cost(&self) -> Option<f64> {
        self.cost
    }

    /// The map derived from `grid`, rebuilt only when the grid's revision changed.
    fn map_for(&mut self, grid: &OccupancyGrid) -> JumpMap {
        match self.map.take() {
            Some(m) if m.revision == grid.revision() => m,
            _ => JumpMap::new(grid),
        }
    }

    /// The search over jump points; `Ok(true)` when the goal was reached.
    fn search(
        &mut self,
        map: &JumpMap,
        start: Cell,
        goal: Cell,
        budget: Budget,
        stats: &mut SearchStats,
    ) -> Result<bool, super::LimitHit> {
        let w = map.width;
        let idx = |x: u32, y: u32| y * w + x;
        let (gx, gy) = (goal.x, goal.y);
        let h = |x: u32, y: u32| Heuristic::Octile.estimate_units(x.abs_diff(gx), y.abs_diff(gy));
        let ws = &mut self.workspace;
        let radix = &mut self.radix;
        ws.begin_query(map.width as usize * map.height as usize);
        radix.clear();
        let s = idx(start.x, start.y);
        let goal_index = idx(gx, gy);
        ws.set(s, 0.0, NO_PARENT);
        radix.push(h(start.x, start.y) as u64, s);
        let mut dirs = [(0, 0); 8];
        while let Some((_, i)) = radix.pop() {
            if ws.is_closed(i) {
                continue;
            }
            ws.close(i);
            self.explored.push(i);
            stats.expanded += 1;
            if i == goal_index {
                return Ok(true);
            }
            if let Some(hit) = budget.hit(stats.expanded) {
                return Err(hit);
            }
            let (x, y) = (i % w, i / w);
            let g = ws.g(i);
            let (dx, dy) = match ws.parent(i) {
                Some(p) => (
                    (x as i64 - (p % w) as i64).signum() as i32,
                    (y as i64 - (p / w) as i64).signum() as i32,
                ),
                None => (0, 0),
            };
            let n = map.successors(x, y, dx, dy, &mut dirs);
            for &(ddx, ddy) in &dirs[..n] {
                let Some((jx, jy, steps)) = map.jump(x, y, ddx, ddy, (gx, gy)) else {
                    continue;
                };
                let step = if ddx != 0 && ddy != 0 {
                    DIAG_UNITS
                } else {
                    UNIT
                };
                let gj = g + steps as f64 * step;
                let j = idx(jx, jy);
                if ws.improve(j, gj, i) {
                    stats.pushed += 1;
                    radix.push((gj + h(jx, jy)) as u64, j);
                }
            }
        }
        Ok(false)
    }
}

impl GlobalPlanner for JumpPointSearch {
    fn name(&self) -> &'static str {
        "jps"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        self.explored.clear();
        self.cost = None;
        self.width = grid.width();
        check_endpoints(grid, start, goal)?;
        let map = self.map_for(grid);
        let mut stats = SearchStats::default();
        let reachable = map
            .components
            .connected(grid.index(start), grid.index(goal));
        let outcome = if reachable {
            self.search(&map, start, goal, Budget::new(self.limits, t0), &mut stats)
        } else {
            Ok(false)
        };
        self.map = Some(map);
        search_outcome(outcome, stats, t0)?;
        self.workspace
            .path_to(grid.index(goal) as u32, &mut self.path);
        let mut cells = vec![start];
        for pair in self.path.windows(2) {
            let (a, b) = (
                grid.cell_of(pair[0] as usize),
                grid.cell_of(pair[1] as usize),
            );
            let (sx, sy) = (
                (b.x as i64 - a.x as i64).signum(),
                (b.y as i64 - a.y as i64).signum(),
            );
            let steps = a.x.abs_diff(b.x).max(a.y.abs_diff(b.y)) as i64;
            cells
                .extend((1..=steps).map(|k| {
                    Cell::new((a.x as i64 + k * sx) as u32, (a.y as i64 + k * sy) as u32)
                }));
        }
        let (plan, cost) = exact_plan(cells, stats, t0);
        self.cost = Some(cost);
        Ok(plan)
    }

    fn explored(&self) -> Vec<Cell> {
        cells_of_indices(&self.explored, self.width)
    }

    fn set_limits(&mut self, limits: SearchLimits) {
        self.limits = limits;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::global::AStar;
    use crate::grid::CellState;
    use rand::{Rng, SeedableRng};

    fn random_grid(rng: &mut rand_chacha::ChaCha8Rng, w: u32, h: u32, p: f64) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
        for y in 0..h {
            for x in 0..w {
                if rng.random_bool(p) {
                    g.set(Cell::new(x, y), CellState::Occupied);
                }
            }
        }
        g
    }

    #[test]
    fn bit_scans_match_cell_by_cell_rules() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for &(w, h) in &[(64, 3), (130, 5), (7, 4), (128, 3)] {
            let g = random_grid(&mut rng, w, h, 0.3);
            let map = JumpMap::new(&g);
            for y in 0..h as i64 {
                for x in 0..w as i64 {
                    // Reference: walk cell by cell.
                    for up in [true, false] {
                        let d = if up { 1 } else { -1 };
                        let mut p = x + d;
                        let expected = loop {
                            if !(0..w as i64).contains(&p) {
                                break None;
                            }
                            if !map.free(p, y) {
                                break Some((p as usize, false));
                            }
                            let forced = [1, -1]
                                .iter()
                                .any(|&s| map.free(p, y + s) && !map.free(p - d, y + s));
                            if forced {
                                break Some((p as usize, true));
                            }
                            p += d;
                        };
                        let got = if up {
                            map.rows.stop_up(y as usize, x as usize)
                        } else {
                            map.rows.stop_down(y as usize, x as usize)
                        };
                        assert_eq!(got, expected, "{w}x{h} ({x}, {y}) up {up}");
                    }
                }
            }
        }
    }

    #[test]
    fn equals_astar_on_random_grids() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut jps = JumpPointSearch::default();
        let mut astar = AStar::default();
        for round in 0..300 {
            let (w, h) = (rng.random_range(1..80), rng.random_range(1..40));
            let g = random_grid(&mut rng, w, h, [0.0, 0.1, 0.25, 0.4][round % 4]);
            for _ in 0..5 {
                let s = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
                let t = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
                let a = astar.plan(&g, s, t);
                let j = jps.plan(&g, s, t);
                match (&a, &j) {
                    (Ok(_), Ok(p)) => {
                        let (la, lj) = (astar.last_cost().unwrap(), jps.last_cost().unwrap());
                        assert!((la - lj).abs() < 1e-9, "{g:?}{s} -> {t}: {la} vs {lj}");
                        for c in p.cells.windows(2) {
                            let (dx, dy) =
                                (c[1].x as i64 - c[0].x as i64, c[1].y as i64 - c[0].y as i64);
                            let dir =
                                crate::grid::Direction::from_delta(dx as i32, dy as i32).unwrap();
                            assert_eq!(
                                g.step(c[0], dir, DiagonalRule::NoCornerCutting),
                                Some(c[1])
                            );
                        }
                    }
                    (Err(PlanError::NoPath(_)), Err(PlanError::NoPath(_))) => {}
                    (a, b) if a.as_ref().err() == b.as_ref().err() => {}
                    _ => panic!("{g:?}{s} -> {t}: {a:?} vs {j:?}"),
                }
            }
        }
    }
}
