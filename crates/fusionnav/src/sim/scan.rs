//! Laser scans: ray casting in a simulated world, and what a navigator learns from a scan.
//!
//! **Casting** ([`cast_scan`]): every beam is traced cell by cell through the true static grid
//! of a [`World`] (a blocked cell or the map's border ends it, as the border is a wall in the
//! world) and intersected with the moving discs at the given time; the nearer hit is the range.
//! A beam that hits nothing within `range_max` reports `+inf` (REP 117).
//!
//! **Marking and clearing** ([`ScanMarks`]), as a costmap's obstacle layer does, on the cells of
//! the map: first, every cell a beam passes through before its end is cleared of earlier marks;
//! then every return that lands in a cell the map says is free marks that cell and is an
//! *unexplained point* (the map lacks what reflected it: an unknown static obstacle or a moving
//! one). Returns on the map's own obstacles (within [`POSE_TOLERANCE`] of them) or off the map
//! are explained and change nothing; the map's cells themselves are never changed (the given map
//! is trusted, as in `fusionnav::sim`). A cell marked for [`STATIC_SCANS`] scans or more (no beam
//! has passed through it since) holds something that stands still (a box the map lacks): its
//! returns, and those in the cells next to it (a pose a little off puts them there), are no
//! longer unexplained points, so a node does not hand a static obstacle to its local planner as
//! moving ones (which the navigator waits for, as for people, forever); the mark keeps it in the
//! known map. A
//! mover's returns land in cells it has just entered, marked a scan or two ago, and stay points.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! use fusionnav::local::Pose;
//! use fusionnav::sim::World;
//! use fusionnav::sim::scan::{cast_scan, ScanGeometry, ScanMarks};
//!
//! let map = OccupancyGrid::new(10, 5, 1.0).unwrap();
//! // The truth has a pillar the map lacks.
//! let world = World::new(&map, &[Cell::new(6, 2)], Vec::new());
//! let geometry = ScanGeometry::full_circle(4, 8.0);
//! let pose = Pose::new(2.5, 2.5, 0.0);
//! let ranges = cast_scan(&world, 0.0, pose, &geometry);
//! assert_eq!(ranges[0], 3.5); // east: the pillar's face at x = 6
//! assert_eq!(ranges[2], 2.5); // west: the map's border
//!
//! let mut marks = ScanMarks::new(map);
//! let mut points = Vec::new();
//! assert!(marks.update(pose, &geometry, &ranges, 8.0, &mut points));
//! assert_eq!(points, vec![(6.0, 2.5)]); // only the pillar is unexplained
//! assert_eq!(marks.known().state(Cell::new(6, 2)), CellState::Occupied);
//! ```

use crate::geom::{GridRay, Point};
use crate::grid::{Cell, CellState, OccupancyGrid};
use crate::local::Pose;
use crate::sim::World;

/// The angles and limits of a planar laser scan, as in `sensor_msgs/LaserScan`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScanGeometry {
    /// Angle of the first beam relative to the robot's heading, rad.
    pub angle_min: f64,
    /// Angle between beams, rad.
    pub angle_increment: f64,
    /// Number of beams.
    pub beams: usize,
    /// Returns closer than this are invalid, m.
    pub range_min: f64,
    /// Returns at or beyond this are no returns, m.
    pub range_max: f64,
}

impl ScanGeometry {
    /// `beams` beams evenly over a full turn, beam 0 straight ahead, counter-clockwise; valid
    /// ranges `0..range_max`.
    pub fn full_circle(beams: usize, range_max: f64) -> Self {
        let beams = beams.max(1);
        Self {
            angle_min: 0.0,
            angle_increment: std::f64::consts::TAU / beams as f64,
            beams,
            range_min: 0.0,
            range_max,
        }
    }

    /// Angle of beam `i` relative to the heading, rad.
    pub fn angle(&self, i: usize) -> f64 {
        self.angle_min + i as f64 * self.angle_increment
    }
}

/// Walks the cells of `grid` along a ray from world point `from` in world direction `angle`,
/// calling `visit(x, y, enter, exit)` with each cell (possibly off the grid) and the distances
/// (m) at which the ray enters and leaves it, until `visit` returns false or `max_dist` is
/// passed. The crate's [`GridRay`] with a unit direction (its parameter in cells), always
/// stepping across an edge.
fn trace<F: FnMut(i64, i64, f64, f64) -> bool>(
    grid: &OccupancyGrid,
    from: Point,
    angle: f64,
    max_dist: f64,
    mut visit: F,
) {
    let (gx, gy) = grid.world_to_grid(from.0, from.1);
    if !(gx.is_finite() && gy.is_finite() && angle.is_finite()) {
        return;
    }
    let res = grid.resolution();
    let local = angle - grid.origin().yaw;
    let (dy, dx) = local.sin_cos();
    let mut ray = GridRay::new((gx, gy), (dx, dy));
    let max_t = max_dist / res;
    let mut t = 0.0;
    // A ray can cross at most this many cells before max_dist (bounds the loop).
    let limit = 2 * (max_t.min(1e7) as u64 + 2) + 2;
    for _ in 0..limit {
        let exit = ray.exit();
        let (cx, cy) = ray.cell();
        if !visit(cx, cy, t * res, exit * res) || exit >= max_t {
            return;
        }
        t = exit;
        ray.step();
    }
}

/// Distance (m) from `from` along world direction `angle` to the first blocked cell of `grid`
/// or the grid's border, if within `max_dist`. A start inside a blocked cell or off the grid
/// gives 0.
pub fn cast_static(grid: &OccupancyGrid, from: Point, angle: f64, max_dist: f64) -> Option<f64> {
    let mut hit = None;
    trace(grid, from, angle, max_dist, |x, y, enter, _| {
        if !grid.contains(x, y) || grid.is_blocked(Cell::new(x as u32, y as u32)) {
            hit = Some(enter);
            return false;
        }
        true
    });
    hit.filter(|&d| d <= max_dist)
}

/// Distance along a ray from `from` in direction (`c`, `s`) (a unit vector) to a disc, if it
/// is hit in front (0 when `from` is inside it).
fn cast_disc(from: Point, c: f64, s: f64, centre: Point, radius: f64) -> Option<f64> {
    let (fx, fy) = (from.0 - centre.0, from.1 - centre.1);
    let b = fx * c + fy * s;
    let q = fx * fx + fy * fy - radius * radius;
    if q <= 0.0 {
        return Some(0.0);
    }
    let disc = b * b - q;
    if disc < 0.0 || b > 0.0 {
        return None;
    }
    Some(-b - disc.sqrt())
}

/// The ranges (m, as `f32` for the message) a laser at `pose` sees in `world` at time `t`:
/// `+inf` where nothing is within `range_max`.
pub fn cast_scan(world: &World, t: f64, pose: Pose, geometry: &ScanGeometry) -> Vec<f32> {
    let circles: Vec<_> = world.moving().iter().map(|o| o.circle_at(t)).collect();
    (0..geometry.beams)
        .map(|i| {
            let angle = pose.theta + geometry.angle(i);
            let (s, c) = angle.sin_cos();
            let mut best = cast_static(world.truth(), (pose.x, pose.y), angle, geometry.range_max);
            for o in &circles {
                if let Some(d) = cast_disc((pose.x, pose.y), c, s, (o.x, o.y), o.radius) {
                    best = Some(best.map_or(d, |b| b.min(d)));
                }
            }
            match best {
                Some(d) if d < geometry.range_max => d as f32,
                _ => f32::INFINITY,
            }
        })
        .collect()
}

/// Marks seen obstacles the map lacks, and clears them when beams pass through (see the
/// [module docs](self)).
#[derive(Clone, Debug)]
pub struct ScanMarks {
    map: OccupancyGrid,
    /// Per cell: the scan (1-based count of updates) in which it was marked, 0 when unmarked.
    marked_at: Vec<u32>,
    /// Updates so far.
    scans: u32,
    marked: usize,
    /// The cells whose mark the last update changed, in order, with the new mark.
    changes: Vec<(Cell, bool)>,
}

/// Scans for which a cell must have stayed marked for its returns to be taken as static (see
/// the [module docs](self)): 1 s at a 10 Hz scan rate, in which a mover at walking speed crosses
/// many cells of a SLAM map.
pub const STATIC_SCANS: u32 = 10;

/// How far short of a return (in map cells) clearing stops.
const SURFACE_EPS: f64 = 1e-4;

/// How far past a return (in map cells) the cell it marks is taken: the obstacle's side of its
/// surface, not the free cell before it that a return on a cell border rounds into (whose mark
/// the next scan's beams clear, so it would never age: see [`STATIC_SCANS`]).
const BEHIND_SURFACE: f64 = 0.01;

/// A return closer than this (in map cells) to a cell that is not free, or to the map's
/// border, is explained by the map: a beam grazing a wall lands on its face up to the
/// rounding of the message's `f32` ranges and angles, which along the face can be far more
/// than across it.
const EXPLAIN_TOL: f64 = 0.05;

/// A return closer than this (m) to a cell that is not free is explained by the map too: a
/// scan placed a little off (localisation noise, odometry a moment old) puts a wall's returns
/// beside it. Below a map cell on SLAM maps; a small fraction of one on coarse maps.
pub const POSE_TOLERANCE: f64 = 0.05;

impl ScanMarks {
    /// No marks on `map`.
    pub fn new(map: OccupancyGrid) -> Self {
        let n = map.len();
        Self {
            map,
            marked_at: vec![0; n],
            scans: 0,
            marked: 0,
            changes: Vec::new(),
        }
    }

    /// The cells whose mark the last [`update`](Self::update) changed, in order, with the new
    /// mark (a cell may appear twice: cleared, then marked again).
    pub fn last_changes(&self) -> &[(Cell, bool)] {
        &self.changes
    }

    /// The map given.
    pub fn map(&self) -> &OccupancyGrid {
        &self.map
    }

    /// Number of marked cells.
    pub fn marked(&self) -> usize {
        self.marked
    }

    /// The map with the marked cells occupied.
    pub fn known(&self) -> OccupancyGrid {
        let mut g = self.map.clone();
        for (i, _) in self.marked_at.iter().enumerate().filter(|(_, &m)| m != 0) {
            g.set(self.map.cell_of(i), CellState::Occupied);
        }
        g
    }

    /// Whether a return at world point `p` is explained by the map (see [`EXPLAIN_TOL`]).
    fn explained(&self, p: Point) -> bool {
        let (gx, gy) = self.map.world_to_grid(p.0, p.1);
        if !(gx.is_finite() && gy.is_finite()) {
            return true;
        }
        let tol = EXPLAIN_TOL.max(POSE_TOLERANCE / self.map.resolution());
        let (x0, x1) = ((gx - tol).floor() as i64, (gx + tol).floor() as i64);
        let (y0, y1) = ((gy - tol).floor() as i64, (gy + tol).floor() as i64);
        (y0..=y1).any(|y| {
            (x0..=x1).any(|x| {
                !self
                    .map
                    .cell(x, y)
                    .is_some_and(|c| self.map.state(c) == CellState::Free)
            })
        })
    }

    /// Whether `cell` or one of its 8 neighbours has been marked for [`STATIC_SCANS`] scans or
    /// more: a return there is a static obstacle's, also when a pose a little off (odometry
    /// taken a moment before the scan, localisation noise) puts it in the free cell before the
    /// obstacle's face, whose mark the next scan clears and which would never age itself.
    fn near_static(&self, cell: Cell) -> bool {
        let (x, y) = (cell.x as i64, cell.y as i64);
        (-1..=1).any(|dy| {
            (-1..=1).any(|dx| {
                self.map.cell(x + dx, y + dy).is_some_and(|c| {
                    let at = self.marked_at[self.map.index(c)];
                    at != 0 && self.scans - at >= STATIC_SCANS
                })
            })
        })
    }

    /// Takes one scan taken at `pose`: clears, then marks (returns within `max_range` only).
    /// The unexplained return points (world metres) are appended to `points`, except those in or
    /// next to a cell marked for [`STATIC_SCANS`] scans or more (static). Returns whether
    /// any mark changed. Non-finite or out-of-limits ranges never mark; `+inf` (no return)
    /// clears up to `range_max`.
    pub fn update(
        &mut self,
        pose: Pose,
        geometry: &ScanGeometry,
        ranges: &[f32],
        max_range: f64,
        points: &mut Vec<Point>,
    ) -> bool {
        let reach = geometry.range_max.min(max_range);
        let eps = SURFACE_EPS * self.map.resolution();
        let from = (pose.x, pose.y);
        let mut changed = false;
        self.changes.clear();
        self.scans = self.scans.saturating_add(1);
        // 1. Clear along every beam.
        for (i, &r) in ranges.iter().enumerate().take(geometry.beams) {
            let r = r as f64;
            let clear_to = if r.is_nan() || r < geometry.range_min {
                continue;
            } else if r.is_infinite() || r >= geometry.range_max {
                reach
            } else {
                r.min(reach)
            };
            let angle = pose.theta + geometry.angle(i);
            let (map, marks, marked, changes) = (
                &self.map,
                &mut self.marked_at,
                &mut self.marked,
                &mut self.changes,
            );
            trace(map, from, angle, clear_to, |x, y, _, exit| {
                if !map.contains(x, y) {
                    return false;
                }
                let c = Cell::new(x as u32, y as u32);
                if map.state(c) != CellState::Free {
                    return false;
                }
                if exit < clear_to - eps {
                    let k = map.index(c);
                    if marks[k] != 0 {
                        marks[k] = 0;
                        *marked -= 1;
                        changes.push((c, false));
                        changed = true;
                    }
                }
                exit < clear_to - eps
            });
        }
        // 2. Mark the returns the map does not explain; points of young marks only.
        for (i, &r) in ranges.iter().enumerate().take(geometry.beams) {
            let r = r as f64;
            if !(r.is_finite()
                && r >= geometry.range_min
                && r < geometry.range_max
                && r <= max_range)
            {
                continue;
            }
            let angle = pose.theta + geometry.angle(i);
            let (s, c) = angle.sin_cos();
            let hit = (from.0 + r * c, from.1 + r * s);
            if self.explained(hit) {
                continue;
            }
            let behind = r + BEHIND_SURFACE * self.map.resolution();
            let Some(cell) = self
                .map
                .world_to_cell(from.0 + behind * c, from.1 + behind * s)
            else {
                continue;
            };
            let k = self.map.index(cell);
            if self.marked_at[k] == 0 {
                self.marked_at[k] = self.scans;
                self.marked += 1;
                self.changes.push((cell, true));
                changed = true;
            }
            if !self.near_static(cell) {
                points.push(hit);
            }
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Origin;
    use crate::sim::{MovingObstacle, PathEnd};

    #[test]
    fn casts_match_geometry_on_a_rotated_offset_map() {
        let map = OccupancyGrid::new(20, 10, 0.5)
            .unwrap()
            .with_origin(Origin {
                x: 3.0,
                y: -2.0,
                yaw: 0.7,
            });
        let world = World::new(&map, &[], Vec::new());
        // From the centre, along the map's own x axis: 5 m to the far border.
        let (cx, cy) = map.grid_to_world(10.0, 5.0);
        let d = cast_static(world.truth(), (cx, cy), 0.7, 100.0).unwrap();
        assert!((d - 5.0).abs() < 1e-9, "{d}");
        let d = cast_static(
            world.truth(),
            (cx, cy),
            0.7 + std::f64::consts::FRAC_PI_2,
            100.0,
        )
        .unwrap();
        assert!((d - 2.5).abs() < 1e-9, "{d}");
        assert_eq!(cast_static(world.truth(), (cx, cy), 0.7, 4.0), None);
    }

    #[test]
    fn moving_discs_are_seen_where_they_are_at_that_time() {
        let map = OccupancyGrid::new(20, 5, 1.0).unwrap();
        let o = MovingObstacle::new(vec![(10.0, 2.5), (16.0, 2.5)], 1.0, 0.5, PathEnd::Stop);
        let world = World::new(&map, &[], vec![o]);
        let g = ScanGeometry::full_circle(8, 30.0);
        let pose = Pose::new(2.0, 2.5, 0.0);
        assert_eq!(cast_scan(&world, 0.0, pose, &g)[0], 7.5);
        assert_eq!(cast_scan(&world, 2.0, pose, &g)[0], 9.5);
        assert_eq!(cast_scan(&world, 100.0, pose, &g)[0], 13.5);
        // Behind: the border; diagonals hit the border of a 5-high map.
        assert_eq!(cast_scan(&world, 0.0, pose, &g)[4], 2.0);
        let short = ScanGeometry::full_circle(8, 5.0);
        assert_eq!(cast_scan(&world, 0.0, pose, &short)[0], f32::INFINITY);
    }

    #[test]
    fn marks_follow_a_moving_obstacle_and_clear_behind_it() {
        let map = OccupancyGrid::new(20, 5, 1.0).unwrap();
        let o = MovingObstacle::new(vec![(8.5, 2.5), (14.5, 2.5)], 1.0, 0.3, PathEnd::Stop);
        let world = World::new(&map, &[], vec![o]);
        let g = ScanGeometry::full_circle(720, 30.0);
        let pose = Pose::new(2.5, 2.5, 0.0);
        let mut marks = ScanMarks::new(map.clone());
        let mut points = Vec::new();
        assert!(marks.update(
            pose,
            &g,
            &cast_scan(&world, 0.0, pose, &g),
            30.0,
            &mut points
        ));
        assert!(marks.known().is_blocked(Cell::new(8, 2)));
        assert!(!points.is_empty());
        assert!(points
            .iter()
            .all(|p| (p.0 - 8.5).hypot(p.1 - 2.5) < 0.3 + 1e-6));
        points.clear();
        assert!(marks.update(
            pose,
            &g,
            &cast_scan(&world, 4.0, pose, &g),
            30.0,
            &mut points
        ));
        let known = marks.known();
        assert!(
            !known.is_blocked(Cell::new(8, 2)),
            "cleared once the beams pass"
        );
        assert!(known.is_blocked(Cell::new(12, 2)));
        // Out of the obstacle's way, nothing stays marked but where it is.
        assert!(marks.marked() <= 2, "{}", marks.marked());
        // A scan from which the obstacle is beyond max_range marks nothing new.
        let mut far = ScanMarks::new(map);
        points.clear();
        assert!(!far.update(
            pose,
            &g,
            &cast_scan(&world, 4.0, pose, &g),
            5.0,
            &mut points
        ));
        assert!(points.is_empty());
    }

    #[test]
    fn returns_of_a_static_obstacle_stop_being_points_and_a_movers_do_not() {
        // A box the map lacks at x = 8, and a person walking along y = 7.5 at 0.3 m/s, on
        // 0.1 m cells, scanned at 10 Hz.
        let map = OccupancyGrid::new(120, 100, 0.1).unwrap();
        let boxed: Vec<Cell> = (20..30).map(|y| Cell::new(80, y)).collect();
        let person = MovingObstacle::new(vec![(1.0, 7.5), (11.0, 7.5)], 0.3, 0.2, PathEnd::Stop);
        let world = World::new(&map, &boxed, vec![person]);
        let g = ScanGeometry::full_circle(360, 10.0);
        let pose = Pose::new(5.0, 5.0, 0.0);
        let mut marks = ScanMarks::new(map);
        let mut points = Vec::new();
        for k in 0..3 * STATIC_SCANS {
            let t = k as f64 * 0.1;
            points.clear();
            marks.update(pose, &g, &cast_scan(&world, t, pose, &g), 10.0, &mut points);
            let on_box = points.iter().filter(|p| p.1 < 3.05).count();
            let on_person = points.iter().filter(|p| p.1 > 6.5).count();
            if k < STATIC_SCANS {
                assert!(on_box > 0, "scan {k}: the box is unexplained at first");
            } else {
                assert_eq!(on_box, 0, "scan {k}: the box is static by now");
            }
            assert!(on_person > 0, "scan {k}: the person stays a point");
            assert!(
                marks.known().is_blocked(Cell::new(80, 25)),
                "the box stays marked"
            );
        }
    }

    #[test]
    fn a_box_scanned_from_poses_a_little_off_stops_being_points() {
        // The box's face on a cell border (x = 8.0 m, 0.05 m cells); every other scan is placed
        // at a pose 1.2 cm and 0.5 degrees off, as odometry taken a physics step before the scan
        // would place it: the returns round into the free cell before the face on those scans.
        // The map's border beyond the sensor's reach (it is not what this test is about).
        let map = OccupancyGrid::new(400, 300, 0.05).unwrap();
        let boxed: Vec<Cell> = (160..166)
            .flat_map(|x| (140..160).map(move |y| Cell::new(x, y)))
            .collect();
        let world = World::new(&map, &boxed, Vec::new());
        let g = ScanGeometry::full_circle(360, 6.0);
        let truth = Pose::new(6.5, 7.5, 0.0);
        let off = Pose::new(6.5 - 0.012, 7.5 + 0.004, 0.5f64.to_radians());
        let mut marks = ScanMarks::new(map);
        let mut points = Vec::new();
        for k in 0..4 * STATIC_SCANS {
            let ranges = cast_scan(&world, 0.0, truth, &g);
            points.clear();
            let placed = if k % 2 == 0 { truth } else { off };
            marks.update(placed, &g, &ranges, 6.0, &mut points);
            if k >= 2 * STATIC_SCANS {
                assert!(
                    points.is_empty(),
                    "scan {k}: {:?}",
                    &points[..3.min(points.len())]
                );
            }
        }
        assert!(marks.known().is_blocked(Cell::new(160, 150)));
    }

    #[test]
    fn walls_of_the_map_are_explained_even_at_grazing_angles() {
        let mut map = OccupancyGrid::new(12, 12, 1.0).unwrap();
        for y in 0..10 {
            map.set(Cell::new(7, y), CellState::Occupied);
        }
        for c in [(2, 9), (3, 9), (4, 10), (9, 3), (10, 4), (1, 1)] {
            map.set(Cell::new(c.0, c.1), CellState::Occupied);
        }
        let world = World::new(&map, &[], Vec::new());
        let g = ScanGeometry::full_circle(360, 20.0);
        let mut marks = ScanMarks::new(map.clone());
        let mut points = Vec::new();
        for i in 0..40 {
            for j in 0..40 {
                let (x, y) = (0.15 + i as f64 * 0.29, 0.15 + j as f64 * 0.29);
                if world.clearance(x, y, 0.0) < 0.05 {
                    continue;
                }
                let pose = Pose::new(x, y, (i * 7 + j) as f64 * 0.1);
                let ranges = cast_scan(&world, 0.0, pose, &g);
                marks.update(pose, &g, &ranges, 20.0, &mut points);
                assert!(
                    points.is_empty(),
                    "from {pose:?}: {:?}",
                    &points[..points.len().min(3)]
                );
            }
        }
        assert_eq!(marks.marked(), 0);
    }
}
