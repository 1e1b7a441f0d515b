//! What the robot knows of the static world.
//!
//! [`Knowledge`] is the robot's map: the given map plus the obstacles seen, at the map's
//! resolution (for the global planner), and the same at a finer *local resolution* with its
//! distance field (for the DWA). The fine copy is needed because the DWA reads clearance from the
//! cell containing a pose: on the paper's 1 m cells every pose in a cell next to an obstacle
//! would read 1 m, and the 0.65 m collision radius of Table 8 would never bind. The fine copy is
//! also fenced with one fine cell of obstacle all round, so the DWA sees the map's border as the
//! wall it is in the [`World`](crate::sim::World) (without it, the distance field ignores the
//! border and the stopping test of eq. 9 lets a fast robot run off the map).
//!
//! Both distance fields (of the fine map for the DWA, of the known map for the navigator's
//! blocked-path check) are [`DynamicDistanceField`]s: a change updates them locally when they are
//! capped ([`Knowledge::with_distance_cap`], what the episode runner uses, with the cap of
//! [`distance_cap`]); uncapped ([`Knowledge::new`]) every change recomputes them whole.

use crate::grid::{
    Cell, CellState, DistanceField, DynamicDistanceField, OccupancyGrid, UpdateStats,
};
use crate::local::{Circle, DwaConfig};
use crate::nav::Perception;

/// What the robot knows of the static world: the given map plus the obstacles it has seen, at
/// the map's resolution and at a finer local resolution with its distance field.
///
/// ```
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// use fusionnav::nav::Knowledge;
/// let map = OccupancyGrid::new(4, 3, 1.0).unwrap();
/// let mut k = Knowledge::new(&map, 0.25, 0.0);
/// // 4 x 4 fine cells per map cell, plus the one-cell fence all round.
/// assert_eq!((k.subdivision(), k.fine().width(), k.fine().height()), (4, 18, 14));
/// assert_eq!(k.generation(), 0);
/// assert!(k.add_obstacles(&[Cell::new(1, 1)]));
/// assert!(k.grid().is_blocked(Cell::new(1, 1)) && k.fine().is_blocked(Cell::new(7, 7)));
/// assert_eq!(k.generation(), 1);
/// assert!(!k.add_obstacles(&[Cell::new(1, 1)])); // nothing new
/// ```
#[derive(Clone, Debug)]
pub struct Knowledge {
    grid: OccupancyGrid,
    fine: OccupancyGrid,
    field: DynamicDistanceField,
    grid_field: DynamicDistanceField,
    k: u32,
    /// Fine-cell offsets (0..k) marked inside an occupied map cell, per axis.
    marked: Vec<u32>,
    /// Fine cells between the map and the outer edge of the fine map (the fence is the
    /// outermost ring): 1, or with [`border_as_cells`](Knowledge::border_as_cells) as far out as
    /// the marked fine cells of a map cell beyond the border.
    pad: u32,
    cap: f64,
    generation: u64,
    last_update: UpdateStats,
}

/// The smallest distance cap (m) of the robot's distance fields with which the navigator and
/// the DWA decide exactly as with uncapped fields: the largest distance any of them reads, plus
/// two local cells of slack. The DWA reads up to `collision_radius + clearance_cap` (the
/// clearance critic), `collision_radius + stop(max_speed)` (eq. 9's stopping test: the free
/// distance beyond the rollout, `stop` the discrete stopping distance, bounded by `v^2 / 2a + v
/// dt`) and `collision_radius + w_max^2 / (2 yaw_accel)` (eq. 9's yaw-rate test); the robust
/// profile's sub-goal push reads up to `collision_radius + max(min(map resolution, 4
/// collision_radius), local resolution)` plus a local cell (its gradient); the blocked-path check
/// reads up to `robot_radius` on the known map, plus a map cell.
///
/// ```
/// use fusionnav::local::DwaConfig;
/// use fusionnav::nav::knowledge::distance_cap;
/// let c = DwaConfig::default(); // Table 8: radius 0.65, 3 m/s, 0.3 m/s^2
/// // The stopping test from 3 m/s looks 3^2 / 0.6 + 0.3 = 15.3 m beyond the radius.
/// let cap = distance_cap(&c, 0.4, 1.0, 0.1);
/// assert!((cap - (0.65 + 15.3 + 0.2)).abs() < 1e-9, "{cap}");
/// let slow = DwaConfig { max_speed: 0.6, collision_radius: 0.28, clearance_cap: 0.5, ..c };
/// assert!(distance_cap(&slow, 0.2, 0.05, 0.05) < 1.5);
/// ```
pub fn distance_cap(
    dwa: &DwaConfig,
    robot_radius: f64,
    map_resolution: f64,
    local_resolution: f64,
) -> f64 {
    let r = dwa.collision_radius;
    let v = dwa.max_speed.abs().max(dwa.min_speed.abs());
    let stop = v * v / (2.0 * dwa.max_accel) + v * dwa.control_period;
    let w = dwa.max_yaw_rate_deg.to_radians();
    let yaw = w * w / (2.0 * dwa.max_yaw_accel_deg.to_radians());
    let push = r + map_resolution.min(4.0 * r).max(local_resolution) + local_resolution;
    let check = robot_radius + map_resolution;
    let need = [r + dwa.clearance_cap, r + stop, r + yaw, push, check]
        .into_iter()
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    need + 2.0 * local_resolution.max(0.0)
}

/// Largest number of cells the fine copy may have; beyond it the subdivision is reduced.
const MAX_FINE_CELLS: u64 = 16_000_000;

impl Knowledge {
    /// The knowledge of a robot given `map`, with a local map of about `local_resolution` metres
    /// per cell: each map cell is split into `k x k` cells, `k = max(1, round(map resolution /
    /// local_resolution))` (reduced if the fine map would exceed 16 million cells). A
    /// non-positive or non-finite `local_resolution` means `k = 1`.
    ///
    /// `inset` (m) shrinks every occupied (or blocked unknown) map cell on each side before it is
    /// drawn on the fine map: a fine cell of it is an obstacle when its centre lies at least
    /// `inset` inside the cell's square. 0 draws full squares; half the map resolution or more
    /// leaves only the fine cell(s) at the centre — the paper's model, in which obstacles are
    /// the centres of their cells and the DWA's collision radius is measured to them.
    pub fn new(map: &OccupancyGrid, local_resolution: f64, inset: f64) -> Self {
        Self::with_distance_cap(map, local_resolution, inset, f64::INFINITY)
    }

    /// [`new`](Self::new) with both distance fields capped at `cap` metres (see
    /// [`DynamicDistanceField`]): distances beyond it read as `cap`, and a change updates the
    /// fields within `cap` of it only. [`distance_cap`] gives a cap with which the navigator
    /// decides exactly as uncapped.
    pub fn with_distance_cap(
        map: &OccupancyGrid,
        local_resolution: f64,
        inset: f64,
        cap: f64,
    ) -> Self {
        let k = subdivision_for(map, local_resolution);
        let marked = marked_offsets(k, inset / map.resolution());
        let fine = subdivide(map, k, &marked, 1);
        let field = DynamicDistanceField::new(&fine, cap);
        let grid_field = DynamicDistanceField::new(map, cap);
        Self {
            grid: map.clone(),
            fine,
            field,
            grid_field,
            k,
            marked,
            pad: 1,
            cap,
            generation: 0,
            last_update: UpdateStats::default(),
        }
    }

    /// The same knowledge (made before any obstacle was added) with the map's border drawn on the
    /// fine map as the obstacle cells beyond it would be: the fence moves out to where the
    /// marked fine cells of a map cell just outside the border lie. With `obstacle_inset` 0
    /// nothing changes (the fence is right outside the map); with the paper's model (obstacles
    /// shrunk to their centres, the collision radius grown by the inset) the border keeps the
    /// same distance as a wall of map cells, instead of standing `inset` closer: a one-cell
    /// corridor along the border is then as wide for the DWA as one between two walls.
    ///
    /// ```
    /// use fusionnav::grid::OccupancyGrid;
    /// use fusionnav::nav::Knowledge;
    /// let map = OccupancyGrid::new(4, 3, 1.0).unwrap();
    /// let k = Knowledge::new(&map, 0.1, 0.5).border_as_cells();
    /// // Marked: the two middle fine cells of 10; the fence 5 fine cells outside the map.
    /// assert_eq!((k.fine().width(), k.fine().height()), (50, 40));
    /// let (gx, gy) = k.fine().world_to_grid(0.55, 1.55);
    /// assert!((k.field().at_grid_point(gx, gy).unwrap() - 1.0).abs() < 1e-9);
    /// let plain = Knowledge::new(&map, 0.1, 0.0).border_as_cells();
    /// assert_eq!((plain.fine().width(), plain.fine().height()), (42, 32));
    /// ```
    pub fn border_as_cells(mut self) -> Self {
        let last = self.marked.iter().copied().max().unwrap_or(self.k - 1);
        let pad = self.k - last;
        if pad == self.pad {
            return self;
        }
        self.pad = pad;
        self.fine = subdivide(&self.grid, self.k, &self.marked, pad);
        self.field = DynamicDistanceField::new(&self.fine, self.cap);
        self
    }

    /// The known map at the given map's resolution (for global planning).
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The known map at the local resolution, fenced by one fine cell of obstacle (for the DWA).
    /// Map cell (x, y) is fine cells `(k x + p ..= k x + k + p - 1, ...)`, `p` 1 (the fence
    /// right outside the map) unless [`border_as_cells`](Self::border_as_cells); the world frame
    /// is the map's.
    pub fn fine(&self) -> &OccupancyGrid {
        &self.fine
    }

    /// Distance field of [`fine`](Self::fine) (capped when made so).
    pub fn field(&self) -> &DistanceField {
        self.field.field()
    }

    /// Distance field of [`grid`](Self::grid) (capped when made so).
    pub fn grid_field(&self) -> &DistanceField {
        self.grid_field.field()
    }

    /// The distance cap, m (`f64::INFINITY` when uncapped).
    pub fn distance_cap(&self) -> f64 {
        self.field.cap()
    }

    /// What the last change did to the fine distance field.
    pub fn last_update(&self) -> UpdateStats {
        self.last_update
    }

    /// Fine cells per map cell along each axis.
    pub fn subdivision(&self) -> u32 {
        self.k
    }

    /// Counts the changes of the known map: 0 at the start, +1 whenever obstacles are added.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// What the navigator reads of it in one cycle, with the moving obstacles in sight.
    ///
    /// ```
    /// use fusionnav::grid::OccupancyGrid;
    /// use fusionnav::nav::Knowledge;
    /// let k = Knowledge::new(&OccupancyGrid::new(4, 3, 1.0).unwrap(), 0.5, 0.0);
    /// let p = k.perception(&[]);
    /// assert_eq!((p.known.width(), p.fine.width(), p.generation), (4, 10, 0));
    /// ```
    pub fn perception<'a>(&'a self, dynamic: &'a [Circle]) -> Perception<'a> {
        Perception {
            known: &self.grid,
            fine: &self.fine,
            field: self.field.field(),
            known_field: self.grid_field.field(),
            dynamic,
            seen_at: None,
            generation: self.generation,
        }
    }

    /// Marks map cells occupied (cells outside the map are ignored); returns whether anything
    /// changed, and then updates the distance fields and bumps the generation.
    pub fn add_obstacles(&mut self, cells: &[Cell]) -> bool {
        let mut changed = false;
        for &c in cells {
            if c.x >= self.grid.width()
                || c.y >= self.grid.height()
                || self.grid.state(c) == CellState::Occupied
            {
                continue;
            }
            self.put(c, CellState::Occupied);
            changed = true;
        }
        self.finish(changed)
    }

    /// Sets map cells to the given states (what a scan saw: occupied, or free space cleared;
    /// cells outside the map are ignored); returns whether anything changed, and then updates
    /// the distance fields locally and bumps the generation.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    /// use fusionnav::nav::Knowledge;
    /// let mut map = OccupancyGrid::new(40, 40, 0.1).unwrap();
    /// map.set(Cell::new(20, 20), CellState::Occupied);
    /// let mut k = Knowledge::with_distance_cap(&map, 0.1, 0.0, 1.0);
    /// assert!(k.set_cells(&[(Cell::new(20, 20), CellState::Free), (Cell::new(5, 5), CellState::Occupied)]));
    /// assert_eq!(k.grid_field().at(Cell::new(20, 22)), 1.0); // the cap: nothing within 1 m
    /// assert!((k.grid_field().at(Cell::new(5, 8)) - 0.3).abs() < 1e-12);
    /// assert_eq!(k.generation(), 1);
    /// ```
    pub fn set_cells(&mut self, cells: &[(Cell, CellState)]) -> bool {
        let mut changed = false;
        for &(c, state) in cells {
            if c.x >= self.grid.width() || c.y >= self.grid.height() || self.grid.state(c) == state
            {
                continue;
            }
            self.put(c, state);
            changed = true;
        }
        self.finish(changed)
    }

    /// Sets one map cell (inside the map) on both maps and queues the field changes.
    fn put(&mut self, c: Cell, state: CellState) {
        self.grid.set(c, state);
        self.grid_field.set(c, self.grid.blocks(state));
        let blocks = self.grid.blocks(state);
        for j in 0..self.k {
            for i in 0..self.k {
                let on = self.marked.contains(&i) && self.marked.contains(&j);
                let fine_state = if blocks && !on {
                    CellState::Free
                } else {
                    state
                };
                let f = Cell::new(c.x * self.k + self.pad + i, c.y * self.k + self.pad + j);
                self.fine.set(f, fine_state);
                self.field.set(f, self.fine.blocks(fine_state));
            }
        }
    }

    fn finish(&mut self, changed: bool) -> bool {
        if changed {
            self.last_update = self.field.update();
            self.grid_field.update();
            self.generation += 1;
        }
        changed
    }
}

/// Fine cells per map cell along each axis of the [`Knowledge`] of `map` at `local_resolution`
/// (see [`Knowledge::new`]).
///
/// ```
/// use fusionnav::grid::OccupancyGrid;
/// use fusionnav::nav::knowledge::subdivision_for;
/// let map = OccupancyGrid::new(20, 20, 1.0).unwrap();
/// assert_eq!((subdivision_for(&map, 0.1), subdivision_for(&map, 5.0)), (10, 1));
/// ```
pub fn subdivision_for(map: &OccupancyGrid, local_resolution: f64) -> u32 {
    let mut k = if local_resolution.is_finite() && local_resolution > 0.0 {
        (map.resolution() / local_resolution)
            .round()
            .clamp(1.0, 1000.0) as u32
    } else {
        1
    };
    while k > 1 && map.len() as u64 * (k as u64 * k as u64) > MAX_FINE_CELLS {
        k -= 1;
    }
    k
}

/// The fine offsets `0..k` along one axis whose centres lie at least `inset` (map cells) inside
/// the cell; the middle one(s) when none does.
fn marked_offsets(k: u32, inset: f64) -> Vec<u32> {
    let inset = if inset.is_finite() {
        inset.max(0.0)
    } else {
        0.0
    };
    let inside: Vec<u32> = (0..k)
        .filter(|&i| {
            let c = (i as f64 + 0.5) / k as f64;
            c >= inset - 1e-9 && c <= 1.0 - inset + 1e-9
        })
        .collect();
    if !inside.is_empty() {
        inside
    } else if k % 2 == 1 {
        vec![k / 2]
    } else {
        vec![k / 2 - 1, k / 2]
    }
}

/// `map` with every cell split into `k x k` cells, fenced by one occupied fine cell all round
/// `pad` fine cells out (the cells between are free), in the same world frame. Free cells stay free; a blocking cell (occupied, or unknown when
/// unknown cells block) is drawn on its `marked` offsets only, in its own state.
fn subdivide(map: &OccupancyGrid, k: u32, marked: &[u32], pad: u32) -> OccupancyGrid {
    let (w, h) = (map.width() * k + 2 * pad, map.height() * k + 2 * pad);
    let mut on = vec![false; k as usize];
    for &i in marked {
        on[i as usize] = true;
    }
    let (mw, mh) = (map.width() * k, map.height() * k);
    let mut states = Vec::with_capacity(w as usize * h as usize);
    for fy in 0..h {
        for fx in 0..w {
            let fence = fx == 0 || fy == 0 || fx == w - 1 || fy == h - 1;
            let inside = fx >= pad && fy >= pad && fx - pad < mw && fy - pad < mh;
            states.push(if fence {
                CellState::Occupied
            } else if !inside {
                CellState::Free
            } else {
                let (i, j) = ((fx - pad) % k, (fy - pad) % k);
                let state = map.state(Cell::new((fx - pad) / k, (fy - pad) / k));
                if map.blocks(state) && !(on[i as usize] && on[j as usize]) {
                    CellState::Free
                } else {
                    state
                }
            });
        }
    }
    let step = pad as f64 / k as f64;
    let (ox, oy) = map.grid_to_world(-step, -step);
    let mut origin = map.origin();
    origin.x = ox;
    origin.y = oy;
    OccupancyGrid::from_states(w, h, map.resolution() / k as f64, states)
        .expect("a subdivision of a valid grid is valid")
        .with_origin(origin)
        .with_unknown_policy(map.unknown_policy())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fine_field_measures_to_square_faces() {
        let mut map = OccupancyGrid::new(5, 5, 1.0).unwrap();
        map.set(Cell::new(2, 2), CellState::Occupied);
        let k = Knowledge::new(&map, 0.1, 0.0);
        assert_eq!(k.subdivision(), 10);
        // Fine cell (16, 26) centre (1.55, 2.55) is 0.45 m from the square's face (x = 2):
        // the fine field reads the distance to the nearest fine obstacle centre, 0.5 m.
        let c = k.fine().world_to_cell(1.55, 2.55).unwrap();
        assert_eq!(c, Cell::new(16, 26));
        let d = k.field().at(c);
        assert!((d - 0.5).abs() < 1e-9, "{d}");
        // The fence: fine cell (1, 26) centre (0.05, 2.55) is next to it.
        assert!((k.field().at(Cell::new(1, 26)) - 0.1).abs() < 1e-9);
    }

    #[test]
    fn inset_shrinks_obstacles_to_their_centres() {
        let mut map = OccupancyGrid::new(9, 9, 1.0).unwrap();
        map.set(Cell::new(4, 4), CellState::Occupied);
        assert_eq!(marked_offsets(10, 0.0), (0..10).collect::<Vec<_>>());
        assert_eq!(marked_offsets(10, 0.25), vec![2, 3, 4, 5, 6, 7]);
        assert_eq!(marked_offsets(10, 0.5), vec![4, 5]);
        assert_eq!(marked_offsets(9, 0.5), vec![4]);
        let mut k = Knowledge::new(&map, 0.1, 0.5);
        // The 2 x 2 fine cells around the centre (4.5, 4.5) of cell (4, 4), and no other.
        let blocked = |k: &Knowledge| {
            (0..k.fine().len())
                .filter(|&i| k.fine().is_blocked_index(i))
                .map(|i| k.fine().cell_of(i))
                .filter(|c| c.x > 0 && c.y > 0 && c.x < 91 && c.y < 91)
                .collect::<Vec<_>>()
        };
        assert_eq!(
            blocked(&k),
            vec![
                Cell::new(45, 45),
                Cell::new(46, 45),
                Cell::new(45, 46),
                Cell::new(46, 46)
            ]
        );
        // From fine centre (3.05, 4.55), 1.45 m left of the centre: the nearest marked fine
        // centre is (4.45, 4.55), 1.4 m away.
        let c = k.fine().world_to_cell(3.05, 4.55).unwrap();
        assert!((k.field().at(c) - 1.4).abs() < 1e-9, "{}", k.field().at(c));
        k.add_obstacles(&[Cell::new(0, 0)]);
        assert_eq!(blocked(&k).len(), 8);
    }
}
