//! Global replanning off the control path.
//!
//! A replan is a job: the navigator hands the planner, a snapshot of the known map, the start
//! and the goal cells to [`Replanner::request`], which runs the search on a planner thread, and
//! keeps following its last plan meanwhile. [`Replanner::poll`], called at the start of every
//! control cycle, says when the new plan *arrives*, by one of two clocks ([`ReplanClock`]):
//!
//! - **Simulated** (the simulator): the search is modelled as taking
//!   `expansions * planner_seconds_per_expansion` seconds, rounded up to whole control periods and
//!   at least one: a replan requested at `t` with `n` expanded nodes arrives at
//!   `t + max(1, ceil(n * s / period)) * period`. Arrival depends only on the search itself, never
//!   on wall time, so episodes stay deterministic (byte-identical across runs, machines and
//!   thread counts). When the simulated clock reaches a cycle at which the plan *may* have arrived
//!   (one period after the request) before the thread has finished, the cycle waits for the
//!   thread: that is the simulation running faster than the modelled planner, not control work,
//!   and the wait is counted apart ([`Replanner::waited`]).
//! - **Wall** (a real robot): the plan arrives at the first cycle after the thread has finished;
//!   the control loop never waits.
//!
//! The model counts the search only. What a replan does besides on a large map is kept
//! proportional to the changed region where it can be: the snapshot is the last replan's, refilled
//! in place ([`take_buffers`](Replanner::take_buffers); only changed 256-cell blocks of the map are
//! copied, the costmap's buffer is reused), and the improved A*'s obstacle table takes the changed
//! cells' change by one add per entry right of and above them. One pass over the map per search
//! remains (the costmap smoothing's blocked grid, about 1-2 ms on 4.4 M cells), unmodelled.
//!
//! Every replan is recorded ([`ReplanRecord`]: when requested, when it arrived, expansions,
//! modelled duration: all deterministic under the simulated clock); the wall-clock duration of
//! each search is kept apart ([`Replanner::wall_ms`]), never in the deterministic records.
//!
//! ```
//! use fusionnav::global::AStar;
//! use fusionnav::grid::{Cell, OccupancyGrid};
//! use fusionnav::nav::{PlanInput, ReplanClock, Replanner};
//! let grid = OccupancyGrid::new(30, 10, 1.0).unwrap();
//! let mut r = Replanner::new(ReplanClock::Simulated, 1e-3, 0.1);
//! let planner = Box::new(AStar::default());
//! let input = PlanInput { grid, costmap: None, from: Cell::new(0, 0), goal: Cell::new(29, 0) };
//! r.request(0.0, "blocked", planner, input).unwrap();
//! assert!(r.is_pending());
//! // 29 expansions of 1 ms: 0.029 s, one period: it arrives at 0.1 s.
//! assert!(r.poll(0.0).arrived.is_none());
//! let polled = r.poll(0.1);
//! assert!(polled.planner.is_some()); // the planner is back
//! let arrived = polled.arrived.unwrap();
//! assert_eq!(arrived.result.unwrap().cells.len(), 30);
//! let rec = &r.records()[0];
//! assert_eq!((rec.requested, rec.arrived, rec.expansions), (0.0, Some(0.1), 30));
//! ```

use crate::global::{BoxedPlanner, GlobalPlanner, Plan, PlanError};
use crate::grid::{Cell, Costmap, OccupancyGrid};
use serde::{Deserialize, Serialize};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Which clock decides when an asynchronous replan arrives (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanClock {
    /// Modelled from the expanded nodes, on the simulated clock (deterministic).
    #[default]
    Simulated,
    /// When the planner thread finishes (real time; the control loop never waits).
    Wall,
}

/// One replan of an episode (deterministic under [`ReplanClock::Simulated`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplanRecord {
    /// Why: `blocked` (a newly seen obstacle on the path), `recovery` (clear and replan),
    /// `too-narrow` (path cells narrower than the collision radius) or `patrol-lane` (the path
    /// runs along a patrol's lane).
    pub reason: &'static str,
    /// Simulated time of the request, s.
    pub requested: f64,
    /// Simulated time at which the result reached the navigator, s (`None`: still pending when
    /// the episode ended). Synchronous replans arrive when requested.
    pub arrived: Option<f64>,
    /// Nodes the search expanded.
    pub expansions: usize,
    /// Modelled search time, s: `expansions * planner_seconds_per_expansion`.
    pub modelled_s: f64,
    /// Whether it found a path.
    pub found: bool,
    /// Whether it ran on the planner thread (false: inside the control cycle).
    pub asynchronous: bool,
    /// The nearest safe cell the search started from, when the robot's cell was not safe
    /// ([`Plan::start_substitute`]). Written `{"x": .., "y": ..}`, as the replan log has always
    /// written it (other records write a cell `[x, y]`).
    #[serde(serialize_with = "cell_as_xy_object")]
    pub start_substitute: Option<Cell>,
}

/// An optional cell as `{"x": .., "y": ..}` (or `null`): the replan log's own form.
fn cell_as_xy_object<S: serde::Serializer>(cell: &Option<Cell>, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Xy {
        x: u32,
        y: u32,
    }
    cell.map(|c| Xy { x: c.x, y: c.y }).serialize(s)
}

/// What a search returns from the planner thread.
struct Output {
    planner: BoxedPlanner,
    result: Result<Plan, PlanError>,
    wall: Duration,
    buffers: Buffers,
}

/// The snapshot a replan searched, handed back for the next request to refill in place
/// ([`Replanner::take_buffers`]).
pub type Buffers = (OccupancyGrid, Option<Costmap>);

/// The job in flight.
struct Job {
    requested: f64,
    handle: JoinHandle<Output>,
}

/// A joined job whose result arrives later on the simulated clock.
struct Ready {
    arrival: f64,
    result: Result<Plan, PlanError>,
}

/// A plan that has arrived.
#[derive(Debug)]
pub struct Arrival {
    /// The search's result.
    pub result: Result<Plan, PlanError>,
    /// When it was requested (simulated time, s).
    pub requested: f64,
}

/// What [`Replanner::poll`] found.
#[derive(Debug, Default)]
pub struct Polled {
    /// The planner, back from the planner thread (once per job).
    pub planner: Option<BoxedPlanner>,
    /// The new plan, when it arrives in this cycle.
    pub arrived: Option<Arrival>,
}

/// What a replan searches: the map (impassable cells marked), its costmap when the navigator
/// plans on one, and the endpoints.
#[derive(Clone, Debug)]
pub struct PlanInput {
    /// The map.
    pub grid: OccupancyGrid,
    /// Its costmap, searched when given (see the navigator's `with_costmap`).
    pub costmap: Option<Costmap>,
    /// The start cell.
    pub from: Cell,
    /// The goal cell.
    pub goal: Cell,
}

/// Runs replans on a planner thread and decides when they arrive (see the [module docs](self)).
pub struct Replanner {
    clock: ReplanClock,
    seconds_per_expansion: f64,
    period: f64,
    job: Option<Job>,
    ready: Option<Ready>,
    records: Vec<ReplanRecord>,
    wall_ms: Vec<f64>,
    waited: Duration,
    buffers: Option<Buffers>,
}

impl std::fmt::Debug for Replanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replanner")
            .field("clock", &self.clock)
            .field("seconds_per_expansion", &self.seconds_per_expansion)
            .field("period", &self.period)
            .field("pending", &self.is_pending())
            .field("records", &self.records)
            .finish()
    }
}

impl Replanner {
    /// A replanner on `clock`, modelling `seconds_per_expansion` per expanded node, for a
    /// control loop of `period` seconds (non-finite or negative values count as 0; a
    /// non-positive period as 0.1 s).
    pub fn new(clock: ReplanClock, seconds_per_expansion: f64, period: f64) -> Self {
        let spe = if seconds_per_expansion.is_finite() {
            seconds_per_expansion.max(0.0)
        } else {
            0.0
        };
        Self {
            clock,
            seconds_per_expansion: spe,
            period: if period.is_finite() && period > 0.0 {
                period
            } else {
                0.1
            },
            job: None,
            ready: None,
            records: Vec::new(),
            wall_ms: Vec::new(),
            waited: Duration::ZERO,
            buffers: None,
        }
    }

    /// The clock.
    pub fn clock(&self) -> ReplanClock {
        self.clock
    }

    /// Whether a replan is in flight (requested, not yet arrived).
    pub fn is_pending(&self) -> bool {
        self.job.is_some() || self.ready.is_some()
    }

    /// Every replan so far, in request order.
    pub fn records(&self) -> &[ReplanRecord] {
        &self.records
    }

    /// Wall-clock time of each search, ms, in request order (not deterministic).
    pub fn wall_ms(&self) -> &[f64] {
        &self.wall_ms
    }

    /// Total time [`poll`](Self::poll) waited for the planner thread (simulated clock only; not
    /// deterministic).
    pub fn waited(&self) -> Duration {
        self.waited
    }

    /// The map and costmap of the last finished replan, to be brought up to date in place
    /// (`clone_from`: only the changed blocks of the map are copied, the costmap's buffer is
    /// reused) for the next [`request`](Self::request) instead of allocating a map-sized
    /// snapshot per replan.
    pub fn take_buffers(&mut self) -> Option<Buffers> {
        self.buffers.take()
    }

    /// Hands the replanner buffers for the first [`request`](Self::request) (made before the
    /// control loop starts, so that no control cycle allocates a map-sized snapshot).
    pub fn give_buffers(&mut self, buffers: Buffers) {
        self.buffers = Some(buffers);
    }

    /// Modelled duration of a search of `expansions` nodes, s.
    pub fn modelled(&self, expansions: usize) -> f64 {
        expansions as f64 * self.seconds_per_expansion
    }

    /// Records a replan run inside the control cycle (synchronous), arriving when requested.
    pub fn record_synchronous(
        &mut self,
        time: f64,
        reason: &'static str,
        result: &Result<Plan, PlanError>,
        wall: Duration,
    ) {
        let expansions = result.as_ref().map_or(0, |p| p.stats.expanded);
        self.records.push(ReplanRecord {
            reason,
            requested: time,
            arrived: Some(time),
            expansions,
            modelled_s: self.modelled(expansions),
            found: result.is_ok(),
            asynchronous: false,
            start_substitute: result.as_ref().ok().and_then(|p| p.start_substitute),
        });
        self.wall_ms.push(wall.as_secs_f64() * 1e3);
    }

    /// Starts a search for a path from `from` to `goal` on `grid` on the planner thread, at
    /// simulated time `time`. The planner travels with the job and comes back through
    /// [`poll`](Self::poll). A request while one is pending is refused: `Err(planner)`, the
    /// planner handed back.
    #[allow(clippy::result_large_err)]
    pub fn request(
        &mut self,
        time: f64,
        reason: &'static str,
        mut planner: BoxedPlanner,
        input: PlanInput,
    ) -> Result<(), BoxedPlanner> {
        let PlanInput {
            grid,
            costmap,
            from,
            goal,
        } = input;
        if self.is_pending() {
            return Err(planner);
        }
        let handle = std::thread::spawn(move || {
            let t0 = Instant::now();
            let result = plan_with_costmap(planner.as_mut(), &grid, costmap.as_ref(), from, goal);
            Output {
                planner,
                result,
                wall: t0.elapsed(),
                buffers: (grid, costmap),
            }
        });
        self.records.push(ReplanRecord {
            reason,
            requested: time,
            arrived: None,
            expansions: 0,
            modelled_s: 0.0,
            found: false,
            asynchronous: true,
            start_substitute: None,
        });
        self.job = Some(Job {
            requested: time,
            handle,
        });
        Ok(())
    }

    /// At the start of the control cycle at simulated time `time`: the planner when its job has
    /// been joined, and the plan when it arrives now. Under the simulated clock this may wait for
    /// the planner thread (see the [module docs](self)); under the wall clock it never waits.
    pub fn poll(&mut self, time: f64) -> Polled {
        let mut out = Polled::default();
        if let Some(job) = self.job.take() {
            let due = match self.clock {
                ReplanClock::Simulated => time + 1e-9 >= job.requested + self.period,
                ReplanClock::Wall => job.handle.is_finished(),
            };
            if !due {
                self.job = Some(job);
                return out;
            }
            let t0 = Instant::now();
            let joined = job.handle.join();
            if self.clock == ReplanClock::Simulated {
                self.waited += t0.elapsed();
            }
            let Output {
                planner,
                result,
                wall,
                buffers,
            } = match joined {
                Ok(o) => o,
                // The search panicked: a bug, surfaced as on the calling thread.
                Err(e) => std::panic::resume_unwind(e),
            };
            out.planner = Some(planner);
            self.buffers = Some(buffers);
            self.wall_ms.push(wall.as_secs_f64() * 1e3);
            let expansions = result.as_ref().map_or(0, |p| p.stats.expanded);
            let modelled = self.modelled(expansions);
            let arrival = match self.clock {
                ReplanClock::Simulated => {
                    let periods = ((modelled / self.period) - 1e-9).ceil().max(1.0);
                    job.requested + periods * self.period
                }
                ReplanClock::Wall => time,
            };
            if let Some(rec) = self.records.last_mut() {
                rec.expansions = expansions;
                rec.modelled_s = modelled;
                rec.found = result.is_ok();
                rec.start_substitute = result.as_ref().ok().and_then(|p| p.start_substitute);
            }
            self.ready = Some(Ready { arrival, result });
        }
        if let Some(ready) = self.ready.take() {
            if time + 1e-9 >= ready.arrival {
                let requested = self.records.last().map_or(time, |r| r.requested);
                if let Some(rec) = self.records.last_mut() {
                    rec.arrived = Some(time);
                }
                out.arrived = Some(Arrival {
                    result: ready.result,
                    requested,
                });
            } else {
                self.ready = Some(ready);
            }
        }
        out
    }
}

/// How far the nearest safe cell may lie from a start that is not safe, in inscribed radii
/// (at least two cells): a robot whose centre has come within its radius of an obstacle, or onto
/// one, is at most about this far from a cell it may plan from.
pub const SAFE_START_SEARCH_RADII: f64 = 2.0;

/// The search radius of the nearest-safe-cell start on `costmap`, m:
/// `max(SAFE_START_SEARCH_RADII * inscribed_radius, 2 * resolution)`.
pub fn safe_start_search_radius(costmap: &Costmap) -> f64 {
    (SAFE_START_SEARCH_RADII * costmap.params().inscribed_radius).max(2.0 * costmap.resolution())
}

/// Plans on `costmap` when one is given, else on `grid` itself. On the costmap:
/// 1. from `from` (an inscribed start may leave through the inscribed cells within the
///    inscribed radius of it, the costmap search's own rule);
/// 2. when that fails and `from` is not [safe](Costmap::is_safe) (lethal or inscribed): from the
///    nearest safe cell within [`safe_start_search_radius`], the way out to it prefixed to the
///    path and named by [`Plan::start_substitute`] ([`Costmap::way_to_safe_cell`]; Nav2's
///    NavFn and Smac planners instead clear the start cell and plan from it);
/// 3. when that fails too (or the planner cannot search a costmap): on `grid` with
///    `fallback_used` set; if that fails and no safe cell was within the radius, the error is
///    [`PlanError::NoSafeStart`].
///
/// A search limit is an answer, not a reason to try further. Used inside the cycle and on the
/// planner thread.
pub(crate) fn plan_with_costmap(
    planner: &mut dyn GlobalPlanner,
    grid: &OccupancyGrid,
    costmap: Option<&Costmap>,
    from: Cell,
    goal: Cell,
) -> Result<Plan, PlanError> {
    let Some(costmap) = costmap else {
        return planner.plan(grid, from, goal);
    };
    match planner.plan_on_costmap(grid, costmap, from, goal) {
        Err(e @ PlanError::LimitReached(..)) => return Err(e),
        Err(_) => {}
        ok => return ok,
    }
    let radius = safe_start_search_radius(costmap);
    let mut no_safe_cell = false;
    if !costmap.is_safe(costmap.cost(from)) {
        match costmap.way_to_safe_cell(from, radius) {
            Some(way) => {
                let safe = way[way.len() - 1];
                match planner.plan_on_costmap(grid, costmap, safe, goal) {
                    Err(e @ PlanError::LimitReached(..)) => return Err(e),
                    Err(_) => {}
                    Ok(plan) => return Ok(plan.after_way_out(&way)),
                }
            }
            None => no_safe_cell = true,
        }
    }
    match planner.plan(grid, from, goal) {
        Ok(mut plan) => {
            plan.stats.fallback_used = true;
            Ok(plan)
        }
        Err(e @ PlanError::LimitReached(..)) => Err(e),
        Err(_) if no_safe_cell => Err(PlanError::NoSafeStart {
            start: from,
            radius_m: radius,
        }),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::global::AStar;

    #[test]
    fn arrival_is_rounded_up_to_periods_from_the_expansions() {
        let grid = OccupancyGrid::new(100, 1, 1.0).unwrap();
        // 100 expansions at 3 ms: 0.3 s, three periods of 0.1 s.
        let mut r = Replanner::new(ReplanClock::Simulated, 3e-3, 0.1);
        let p = Box::new(AStar::default());
        r.request(
            1.0,
            "blocked",
            p,
            PlanInput {
                grid: grid.clone(),
                costmap: None,
                from: Cell::new(0, 0),
                goal: Cell::new(99, 0),
            },
        )
        .unwrap();
        let p2 = Box::new(AStar::default());
        assert!(r
            .request(
                1.0,
                "blocked",
                p2,
                PlanInput {
                    grid,
                    costmap: None,
                    from: Cell::new(0, 0),
                    goal: Cell::new(9, 0),
                }
            )
            .is_err());
        let mut arrived = None;
        let mut planner_back = 0;
        for k in 10..20 {
            let t = k as f64 * 0.1;
            let polled = r.poll(t);
            planner_back += polled.planner.is_some() as usize;
            if polled.arrived.is_some() {
                arrived = Some(t);
                break;
            }
        }
        assert_eq!(planner_back, 1);
        let rec = &r.records()[0];
        assert_eq!(rec.expansions, 100);
        assert!((rec.modelled_s - 0.3).abs() < 1e-12);
        assert_eq!(arrived, rec.arrived);
        assert!((arrived.unwrap() - 1.3).abs() < 1e-9, "{arrived:?}");
        assert!(!r.is_pending());
    }
}
