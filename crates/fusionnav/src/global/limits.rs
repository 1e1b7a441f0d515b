//! Bounds on one search's work, honoured by every planner: Nav2's `max_iterations` and
//! `max_planning_time` (the Smac planners' names), called `--max-expansions` and `--time-limit`
//! on the command line.

use super::{Plan, PlanError, SearchStats};
use std::time::{Duration, Instant};

/// Bounds on one `plan` call; `None` is unbounded (the default).
///
/// ```
/// use fusionnav::global::{AStar, GlobalPlanner, LimitHit, PlanError, SearchLimits};
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// let grid = OccupancyGrid::new(50, 50, 1.0).unwrap();
/// let mut astar = AStar::default();
/// astar.set_limits(SearchLimits { max_expansions: Some(10), ..SearchLimits::default() });
/// match astar.plan(&grid, Cell::new(0, 0), Cell::new(49, 49)) {
///     Err(PlanError::LimitReached(LimitHit::Expansions(10), stats)) => assert_eq!(stats.expanded, 10),
///     other => panic!("{other:?}"),
/// }
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SearchLimits {
    /// Most nodes expanded in one call (fallback searches included).
    pub max_expansions: Option<usize>,
    /// Longest wall-clock time of one call's search, checked every 1024 expansions.
    pub time_limit: Option<Duration>,
}

/// Which bound stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitHit {
    /// `max_expansions` nodes were expanded.
    Expansions(usize),
    /// `time_limit` passed.
    Time(Duration),
}

impl std::fmt::Display for LimitHit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LimitHit::Expansions(n) => write!(f, "limit of {n} expansions"),
            LimitHit::Time(t) => write!(f, "time limit of {:.3} s", t.as_secs_f64()),
        }
    }
}

/// The limits of one call, started at a given instant; planners ask it after each expansion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Budget {
    max_expansions: usize,
    deadline: Option<(Instant, Duration)>,
}

impl Budget {
    /// The clock is read once per this many expansions.
    pub(crate) const CLOCK_EVERY: usize = 1024;

    /// The budget of a call that started at `t0`.
    pub(crate) fn new(limits: SearchLimits, t0: Instant) -> Self {
        Self {
            max_expansions: limits.max_expansions.unwrap_or(usize::MAX),
            deadline: limits.time_limit.map(|d| (t0 + d, d)),
        }
    }

    /// The bound hit once `expanded` nodes have been expanded, if any.
    #[inline]
    pub(crate) fn hit(&self, expanded: usize) -> Option<LimitHit> {
        if expanded >= self.max_expansions {
            return Some(LimitHit::Expansions(self.max_expansions));
        }
        match self.deadline {
            Some((at, d)) if expanded % Self::CLOCK_EVERY == 0 && Instant::now() >= at => {
                Some(LimitHit::Time(d))
            }
            _ => None,
        }
    }
}

/// What a search's outcome means for `plan`: `Ok` when the goal was reached (`Ok(true)`), else
/// the error, [`PlanError::NoPath`] when the search was exhausted (`Ok(false)`) or
/// [`PlanError::LimitReached`], with the planning time since `t0` set.
pub(crate) fn search_outcome(
    outcome: Result<bool, LimitHit>,
    mut stats: SearchStats,
    t0: Instant,
) -> Result<(), PlanError> {
    if outcome == Ok(true) {
        return Ok(());
    }
    stats.planning_time = t0.elapsed();
    Err(match outcome {
        Err(hit) => PlanError::LimitReached(hit, stats),
        _ => PlanError::NoPath(stats),
    })
}

/// `result` with the planning time since `t0` set: on the plan, and on the statistics of a
/// [`PlanError::NoPath`] or [`PlanError::LimitReached`].
pub(crate) fn timed(result: Result<Plan, PlanError>, t0: Instant) -> Result<Plan, PlanError> {
    result
        .map(|mut plan| {
            plan.stats.planning_time = t0.elapsed();
            plan
        })
        .map_err(|e| match e {
            PlanError::NoPath(mut stats) => {
                stats.planning_time = t0.elapsed();
                PlanError::NoPath(stats)
            }
            PlanError::LimitReached(hit, mut stats) => {
                stats.planning_time = t0.elapsed();
                PlanError::LimitReached(hit, stats)
            }
            other => other,
        })
}
