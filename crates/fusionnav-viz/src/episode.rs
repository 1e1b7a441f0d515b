//! Pictures of simulated navigation episodes, as the paper's Figures 11-12 draw them, told
//! completely: every global plan (older ones fainter), the driven trajectory coloured by speed,
//! and the events (replans, collision, stuck, time-out) marked where they happened with their
//! time.

use crate::{palette, Color, Figure, Marker};
use fusionnav::grid::OccupancyGrid;
use fusionnav::sim::{Episode, Outcome, Scenario};
use serde::Serialize;

/// World metres to the figure's grid units.
fn to_grid(map: &OccupancyGrid, p: (f64, f64)) -> (f64, f64) {
    map.world_to_grid(p.0, p.1)
}

/// What happened at an [`Event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// A global replan (a newly seen obstacle blocked the path).
    Replan,
    /// The robot touched a true obstacle.
    Collision,
    /// The episode ended without progress toward the goal.
    Stuck,
    /// The time limit passed.
    Timeout,
    /// The goal was reached.
    Reached,
}

impl EventKind {
    /// The word drawn beside the event.
    pub const fn name(self) -> &'static str {
        match self {
            EventKind::Replan => "replan",
            EventKind::Collision => "collision",
            EventKind::Stuck => "stuck",
            EventKind::Timeout => "time-out",
            EventKind::Reached => "reached",
        }
    }
}

/// Something that happened in an episode, where and when.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Event {
    /// What.
    pub kind: EventKind,
    /// Simulated time, s.
    pub time: f64,
    /// The robot's position then, world metres.
    pub at: (f64, f64),
}

/// The robot's position at simulated time `t` (the last traced pose at or before it).
fn position_at(episode: &Episode, t: f64) -> (f64, f64) {
    let i = episode.trace.partition_point(|r| r.time <= t + 1e-9);
    match i.checked_sub(1).and_then(|i| episode.trace.get(i)) {
        Some(r) => (r.pose.x, r.pose.y),
        None => (episode.final_pose.x, episode.final_pose.y),
    }
}

/// The events of an episode in time order: every replan after the first plan, then how it
/// ended (at the final pose).
///
/// ```
/// use fusionnav::grid::OccupancyGrid;
/// use fusionnav::local::Pose;
/// use fusionnav::nav::Method;
/// use fusionnav::sim::{run_episode, Scenario};
/// use fusionnav_viz::episode::{episode_events, EventKind};
/// let scenario = Scenario::new(OccupancyGrid::new(12, 6, 1.0).unwrap(), Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
/// let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
/// let events = episode_events(&episode);
/// assert_eq!(events.last().unwrap().kind, EventKind::Reached);
/// ```
pub fn episode_events(episode: &Episode) -> Vec<Event> {
    let mut out: Vec<Event> = episode
        .plans
        .iter()
        .skip(1)
        .map(|p| Event {
            kind: EventKind::Replan,
            time: p.time,
            at: position_at(episode, p.time),
        })
        .collect();
    let kind = match episode.metrics.outcome {
        Outcome::Reached => Some(EventKind::Reached),
        Outcome::Collision => Some(EventKind::Collision),
        Outcome::Stuck => Some(EventKind::Stuck),
        Outcome::Timeout => Some(EventKind::Timeout),
        Outcome::NoPath => None,
    };
    if let Some(kind) = kind {
        out.push(Event {
            kind,
            time: episode.metrics.nav_time_s,
            at: (episode.final_pose.x, episode.final_pose.y),
        });
    }
    out
}

/// The colour of speed `v` on the trajectory's ramp from 0 (navy) through teal to `v_max` (lime).
///
/// ```
/// use fusionnav_viz::{episode::speed_color, palette};
/// assert_eq!(speed_color(0.0, 2.0), palette::SLOW);
/// assert_eq!(speed_color(1.0, 2.0), palette::MEDIUM);
/// assert_eq!(speed_color(-2.0, 2.0), palette::FAST);
/// ```
pub fn speed_color(v: f64, v_max: f64) -> Color {
    let t = if v_max > 0.0 {
        (v.abs() / v_max).min(1.0)
    } else {
        0.0
    };
    if t <= 0.5 {
        palette::SLOW.mix(palette::MEDIUM, 2.0 * t)
    } else {
        palette::MEDIUM.mix(palette::FAST, 2.0 * t - 1.0)
    }
}

/// The scenario's map (known obstacles black), the unknown static obstacles (gray), the moving
/// obstacles' paths and discs at the start (yellow), start triangle and goal circle: the
/// background of Figures 11-12.
pub fn scenario_figure(scenario: &Scenario) -> Figure {
    let map = &scenario.map;
    let mut fig = Figure::map(map);
    fig.title(scenario.name.clone());
    fig.cells(
        scenario.unknown_obstacles.clone(),
        palette::UNKNOWN_OBSTACLE,
        "unknown obstacle",
    );
    let width = fig.line_px(0.15);
    for m in &scenario.moving_obstacles {
        let path: Vec<(f64, f64)> = m.path.iter().map(|&p| to_grid(map, p)).collect();
        fig.polyline(path, palette::MOVING, width, "moving obstacle and its path");
        let c = m.circle_at(0.0);
        fig.disc(
            to_grid(map, (c.x, c.y)),
            c.radius / map.resolution(),
            palette::MOVING,
            "",
        );
    }
    let s = to_grid(map, (scenario.start.x, scenario.start.y));
    fig.marker(s, Marker::Triangle, palette::START, "start");
    fig.marker(
        to_grid(map, scenario.goal),
        Marker::Circle,
        palette::GOAL,
        "goal",
    );
    fig
}

/// [`scenario_figure`] with every global plan of the episode (red; the older, the fainter), the
/// last plan's key nodes (orange squares), the driven trajectory coloured by speed, and the
/// events with their times.
///
/// ```
/// use fusionnav::grid::OccupancyGrid;
/// use fusionnav::local::Pose;
/// use fusionnav::nav::Method;
/// use fusionnav::sim::{run_episode, Scenario};
/// let scenario = Scenario::new(OccupancyGrid::new(12, 6, 1.0).unwrap(), Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
/// let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
/// let svg = fusionnav_viz::episode::episode_figure(&scenario, &episode).to_svg();
/// assert!(svg.contains("trajectory") && svg.contains("reached"));
/// ```
pub fn episode_figure(scenario: &Scenario, episode: &Episode) -> Figure {
    let map = &scenario.map;
    let mut fig = scenario_figure(scenario);
    fig.title(format!(
        "{}: {} ({} at {:.1} s)",
        scenario.name,
        episode.method.name(),
        episode.metrics.outcome,
        episode.metrics.nav_time_s
    ));
    let width = fig.line_px(0.2);
    let n = episode.plans.len();
    for (i, plan) in episode.plans.iter().enumerate() {
        let pts = plan.waypoints.iter().map(|&p| to_grid(map, p)).collect();
        // The newest plan is opaque; older ones fade to 0.25.
        let age = (n - 1 - i) as f64;
        let opacity = if n > 1 {
            1.0 - 0.75 * age / (n - 1) as f64
        } else {
            1.0
        };
        let label = if n > 1 {
            format!("global path ({} replans; older fainter)", n - 1)
        } else {
            "global path".to_string()
        };
        fig.polyline_faded(pts, palette::PATH, width, opacity, &label);
    }
    // The last key node is the goal, drawn as the goal.
    let nodes = episode.key_nodes();
    for &k in &nodes[..nodes.len().saturating_sub(1)] {
        fig.marker(
            to_grid(map, k),
            Marker::Square,
            palette::KEY_NODE,
            "key node",
        );
    }
    // The trajectory by speed: runs of trace segments in the same colour step (of 12).
    let v_max = scenario.dwa.max_speed;
    let traj = episode.trajectory();
    let step_of = |v: f64| ((v.abs() / v_max.max(1e-9)).clamp(0.0, 1.0) * 11.0).round() as usize;
    let mut i = 0;
    while i < episode.trace.len() {
        let step = step_of(episode.trace[i].twist.v);
        let mut pts = vec![to_grid(map, traj[i])];
        let mut j = i;
        while j < episode.trace.len() && step_of(episode.trace[j].twist.v) == step {
            pts.push(to_grid(map, traj[j + 1]));
            j += 1;
        }
        let c = speed_color(step as f64 / 11.0 * v_max, v_max);
        fig.polyline(pts, c, width * 1.3, "");
        i = j;
    }
    if !episode.trace.is_empty() {
        fig.legend_ramp(&format!("trajectory by speed, 0 to {v_max:.2} m/s"), |t| {
            speed_color(t * v_max, v_max)
        });
    }
    for e in episode_events(episode) {
        let (shape, color) = match e.kind {
            EventKind::Replan => (Marker::Diamond, palette::EVENT),
            EventKind::Collision | EventKind::Stuck | EventKind::Timeout => {
                (Marker::Cross, palette::ALERT)
            }
            EventKind::Reached => continue,
        };
        let at = to_grid(map, e.at);
        fig.marker(at, shape, color, e.kind.name());
        fig.note(at, format!("{} {:.1} s", e.kind.name(), e.time));
    }
    if episode.metrics.outcome == Outcome::Reached {
        let at = to_grid(map, (episode.final_pose.x, episode.final_pose.y));
        fig.note(at, format!("reached {:.1} s", episode.metrics.nav_time_s));
    }
    fig
}
