//! An animation of a simulated episode as a self-contained animated SVG (SMIL `<animate>`,
//! `<animateTransform>`; no script, no external file), which browsers
//! play in an `<img>` tag, and which loops.
//!
//! **What is shown**, over the background of [`episode_figure`](crate::episode::episode_figure)'s
//! map (known obstacles black, start triangle, goal circle, the moving obstacles' paths):
//! - the robot: a filled disc of the robot's radius (drawn at least 3 px), a heading line one
//!   cell long, and a dashed circle of the DWA's collision radius;
//! - the DWA's chosen trajectory of each frame's cycle (green): the commanded (v, omega) held
//!   for `predict_time` from the robot's pose, in `rollout_dt` Euler steps, exactly the rollout
//!   the DWA scored for that sample. The trace does not record the other rollouts of a cycle, so
//!   they are not drawn;
//! - the current sub-goal (the key node, or the look-ahead point of the baselines): a cyan diamond;
//! - the current global path (red) and its key nodes (orange squares): each plan of the episode
//!   from the cycle it was made at;
//! - the moving obstacles at their true positions (yellow discs);
//! - the unknown static obstacles: gray until the robot first sees them, then black;
//! - the driven trajectory so far (purple), a progress bar along the bottom edge, and a clock
//!   (simulated seconds) in the map's top-right corner.
//!
//! Frames are control cycles, subsampled evenly to at most [`AnimationOptions::max_frames`];
//! the times between them are kept (the animation's clock is the simulated one, scaled to
//! [`AnimationOptions::duration_s`]).
//!
//! ```
//! use fusionnav::grid::OccupancyGrid;
//! use fusionnav::local::Pose;
//! use fusionnav::nav::Method;
//! use fusionnav::sim::{run_episode, Scenario};
//! use fusionnav_viz::animation::{episode_animation_svg, AnimationOptions};
//! let scenario = Scenario::new(OccupancyGrid::new(12, 6, 1.0).unwrap(), Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
//! let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
//! let svg = episode_animation_svg(&scenario, &episode, &AnimationOptions::default());
//! assert!(svg.contains("<animateTransform") && svg.contains("repeatCount=\"indefinite\""));
//! ```

use crate::{palette, Color, Figure, Marker, VizError};
use fusionnav::local::{integrate, DwaConfig, Pose, Twist};
use fusionnav::sim::{Episode, Scenario};
use std::fmt::Write as _;
use std::path::Path;

/// Colour of the DWA's chosen trajectory.
pub const CHOSEN: Color = Color(20, 170, 60);

/// How an episode is animated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationOptions {
    /// At most this many frames (control cycles, subsampled evenly; the last cycle is always
    /// one). Default 300. At least 2 are used.
    pub max_frames: usize,
    /// Playing time of one loop, s; `None`: the simulated time divided by 8, between 4 and 30 s.
    /// Default `None`.
    pub duration_s: Option<f64>,
    /// Pixels per map cell; `None`: [`Figure::new`]'s choice. Default `None`.
    pub cell_px: Option<u32>,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        Self {
            max_frames: 300,
            duration_s: None,
            cell_px: None,
        }
    }
}

/// One animation frame.
#[derive(Clone)]
struct Frame {
    /// Index into the trajectory (trace rows, then the final pose).
    row: usize,
    time: f64,
    pose: Pose,
    chosen: Vec<(f64, f64)>,
    subgoal: (f64, f64),
}

/// The DWA's chosen rollout of a cycle (world metres, from the pose): the commanded twist held for
/// `predict_time` in `rollout_dt` Euler steps, exactly as the DWA rolled it out. Rebuilt from the
/// trace's pose and command, which is all the trace records of the cycle's rollouts.
pub fn chosen_rollout(dwa: &DwaConfig, pose: Pose, twist: Twist) -> Vec<(f64, f64)> {
    let steps = ((dwa.predict_time / dwa.rollout_dt).round() as usize).clamp(1, 200);
    let step_dt = dwa.predict_time / steps as f64;
    let mut p = pose;
    let mut out = Vec::with_capacity(steps + 1);
    out.push((p.x, p.y));
    for _ in 0..steps {
        p = integrate(p, twist, step_dt);
        out.push((p.x, p.y));
    }
    out
}

/// The trace indices shown: evenly spaced, first and last included, at most `max` (>= 2).
pub(crate) fn frame_indices(n: usize, max: usize) -> Vec<usize> {
    let max = max.max(2);
    if n <= max {
        return (0..n).collect();
    }
    let mut out: Vec<usize> = (0..max)
        .map(|k| ((k as f64 * (n - 1) as f64 / (max - 1) as f64).round()) as usize)
        .collect();
    out.dedup();
    out
}

fn join_pts(pts: &[(f64, f64)]) -> String {
    let v: Vec<String> = pts
        .iter()
        .map(|p| format!("{:.1},{:.1}", p.0, p.1))
        .collect();
    v.join(" ")
}

/// The animation as an SVG document (see the [module docs](self) for what it shows).
pub fn episode_animation_svg(
    scenario: &Scenario,
    episode: &Episode,
    options: &AnimationOptions,
) -> String {
    let fig = background(scenario, episode, options);
    let (frames, end_time) = frames(scenario, episode, options);
    let t_end = end_time.max(1e-9);
    let dur = options
        .duration_s
        .filter(|d| d.is_finite() && *d > 0.0)
        .unwrap_or_else(|| (t_end / 8.0).clamp(4.0, 30.0));
    let key_times: Vec<String> = frames
        .iter()
        .map(|f| format!("{:.5}", (f.time / t_end).clamp(0.0, 1.0)))
        .collect();
    // keyTimes must start at 0, end at 1 and not decrease.
    let mut kt = key_times;
    if let Some(first) = kt.first_mut() {
        *first = "0".into();
    }
    if let Some(last) = kt.last_mut() {
        *last = "1".into();
    }
    let key_times = kt.join(";");
    let overlay = Overlay {
        fig: &fig,
        scenario,
        episode,
        frames: &frames,
        s: fig.cell_px() as f64,
        width: (fig.cell_px() as f64 * 0.2).max(1.5),
        t_end,
        dur,
        timing: format!(r#"dur="{dur:.2}s" repeatCount="indefinite" keyTimes="{key_times}""#),
    };
    let mut o = String::new();
    overlay.unknown_obstacles(&mut o);
    overlay.plans(&mut o);
    overlay.trajectory(&mut o);
    overlay.chosen_and_subgoal(&mut o);
    overlay.moving_obstacles(&mut o);
    overlay.robot(&mut o);
    overlay.progress_and_clock(&mut o);
    fig.to_svg_with(&o)
}

/// The static background: [`scenario_figure`](crate::episode::scenario_figure)'s, less the
/// unknown and the moving obstacles, which the overlay animates; with the legend of the animated
/// elements.
fn background(scenario: &Scenario, episode: &Episode, options: &AnimationOptions) -> Figure {
    let map = &scenario.map;
    let mut fig = Figure::map(map);
    if let Some(px) = options.cell_px {
        fig.set_cell_px(px);
    }
    fig.title(format!(
        "{}: {} ({}, {:.1} s simulated)",
        scenario.name,
        episode.method.name(),
        episode.metrics.outcome,
        episode.metrics.nav_time_s
    ));
    let s = fig.cell_px() as f64;
    for m in &scenario.moving_obstacles {
        let path: Vec<(f64, f64)> = m
            .path
            .iter()
            .map(|&p| map.world_to_grid(p.0, p.1))
            .collect();
        fig.polyline(
            path,
            palette::MOVING,
            (s * 0.15).max(1.0),
            "moving obstacle path",
        );
    }
    fig.marker(
        map.world_to_grid(scenario.start.x, scenario.start.y),
        Marker::Triangle,
        palette::START,
        "start",
    );
    fig.marker(
        map.world_to_grid(scenario.goal.0, scenario.goal.1),
        Marker::Circle,
        palette::GOAL,
        "goal",
    );
    // Legend entries for the animated elements (drawn by the overlay).
    if !scenario.unknown_obstacles.is_empty() {
        fig.legend_entry(
            "unknown obstacle (black once seen)",
            palette::UNKNOWN_OBSTACLE,
        );
    }
    if !scenario.moving_obstacles.is_empty() {
        fig.legend_entry("moving obstacle", palette::MOVING);
    }
    if !episode.plans.is_empty() {
        fig.legend_entry("global path", palette::PATH);
        fig.legend_entry("key node", palette::KEY_NODE);
    }
    if !episode.trace.is_empty() {
        fig.legend_entry("robot and trajectory", palette::TRAJECTORY);
        fig.legend_entry("DWA chosen trajectory", CHOSEN);
        fig.legend_entry("sub-goal", palette::SUBGOAL);
    }
    fig
}

/// The frames (at least 2: the trace's rows subsampled, then the final pose) and the episode's
/// end time (s).
fn frames(scenario: &Scenario, episode: &Episode, options: &AnimationOptions) -> (Vec<Frame>, f64) {
    let dwa = &scenario.dwa;
    let mut frames: Vec<Frame> = frame_indices(episode.trace.len(), options.max_frames)
        .into_iter()
        .map(|i| {
            let r = &episode.trace[i];
            // The DWA's own chosen rollout where the episode recorded one; else the command
            // held over the horizon (braking, or a recovery behaviour commanding).
            let chosen = match episode.rollouts.get(i) {
                Some(rollout) if !rollout.is_empty() => rollout.clone(),
                _ => chosen_rollout(dwa, r.pose, r.twist),
            };
            Frame {
                row: i,
                time: r.time,
                pose: r.pose,
                chosen,
                subgoal: r.subgoal,
            }
        })
        .collect();
    let end_time = episode
        .trace
        .last()
        .map_or(0.0, |r| r.time + dwa.control_period);
    frames.push(Frame {
        row: episode.trace.len(),
        time: end_time,
        pose: episode.final_pose,
        chosen: vec![(episode.final_pose.x, episode.final_pose.y)],
        subgoal: frames.last().map_or(scenario.goal, |f| f.subgoal),
    });
    if frames.len() < 2 {
        let last = frames[frames.len() - 1].clone();
        frames.push(last);
    }
    (frames, end_time)
}

/// What every animated layer is drawn with: the figure's pixel mapping, the frames and the
/// loop's timing.
struct Overlay<'a> {
    fig: &'a Figure,
    scenario: &'a Scenario,
    episode: &'a Episode,
    frames: &'a [Frame],
    /// Pixels per cell.
    s: f64,
    /// Stroke width of the paths, px.
    width: f64,
    /// The end of the simulated time, s (> 0).
    t_end: f64,
    /// Playing time of one loop, s.
    dur: f64,
    /// The `dur`, `repeatCount` and `keyTimes` attributes of a per-frame animation.
    timing: String,
}

impl Overlay<'_> {
    /// A world point (m) in pixels.
    fn to_px(&self, p: (f64, f64)) -> (f64, f64) {
        self.fig
            .grid_to_px(self.scenario.map.world_to_grid(p.0, p.1))
    }

    /// The fraction of the loop at simulated time `t`.
    fn at(&self, t: f64) -> f64 {
        (t / self.t_end).clamp(0.0, 1.0)
    }

    /// Unknown obstacles: gray until first seen, then black.
    fn unknown_obstacles(&self, o: &mut String) {
        let (s, dur) = (self.s, self.dur);
        for &c in &self.scenario.unknown_obstacles {
            let (x, y) = self.fig.grid_to_px((c.x as f64, c.y as f64 + 1.0));
            let seen = self
                .episode
                .discoveries
                .iter()
                .find(|d| d.cell == c)
                .map(|d| self.at(d.time));
            let _ = write!(
                o,
                r#"<rect x="{x:.1}" y="{y:.1}" width="{s}" height="{s}" fill="{}">"#,
                palette::UNKNOWN_OBSTACLE.hex()
            );
            if let Some(f) = seen {
                let _ = write!(
                    o,
                    r#"<animate attributeName="fill" values="{};{}" keyTimes="0;{f:.5}" calcMode="discrete" dur="{dur:.2}s" repeatCount="indefinite"/>"#,
                    palette::UNKNOWN_OBSTACLE.hex(),
                    palette::OBSTACLE.hex()
                );
            }
            o.push_str("</rect>\n");
        }
    }

    /// Global plans, each visible from its time until the next one's.
    fn plans(&self, o: &mut String) {
        let (s, dur, width) = (self.s, self.dur, self.width);
        let plans = &self.episode.plans;
        for (i, plan) in plans.iter().enumerate() {
            let pts: Vec<(f64, f64)> = plan.waypoints.iter().map(|&p| self.to_px(p)).collect();
            let from = self.at(plan.time);
            let until = plans.get(i + 1).map(|p| self.at(p.time));
            // The plan's elements are visible from `from` until `until` (nothing to animate when
            // there is a single plan).
            let shown = if plans.len() > 1 {
                let (values, times) = match (i, until) {
                    (0, Some(u)) => ("1;0".to_string(), format!("0;{u:.5}")),
                    (_, Some(u)) => ("0;1;0".to_string(), format!("0;{from:.5};{u:.5}")),
                    (_, None) => ("0;1".to_string(), format!("0;{from:.5}")),
                };
                format!(
                    r#"<animate attributeName="opacity" values="{values}" keyTimes="{times}" calcMode="discrete" dur="{dur:.2}s" repeatCount="indefinite"/>"#
                )
            } else {
                String::new()
            };
            let _ = write!(
                o,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linejoin="round" opacity="{}">"#,
                join_pts(&pts),
                palette::PATH.hex(),
                if i == 0 { 1 } else { 0 }
            );
            o.push_str(&shown);
            o.push_str("</polyline>\n");
            for &k in &plan.key_nodes {
                let (x, y) = self.to_px(k);
                let h = (s * 0.25).max(2.0);
                let _ = write!(
                    o,
                    r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="{}" stroke-width="1" opacity="{}">"#,
                    x - h,
                    y - h,
                    2.0 * h,
                    2.0 * h,
                    palette::KEY_NODE.hex(),
                    if i == 0 { 1 } else { 0 }
                );
                o.push_str(&shown);
                o.push_str("</rect>\n");
            }
        }
    }

    /// The driven trajectory so far: the whole polyline, revealed by its dash offset.
    fn trajectory(&self, o: &mut String) {
        let (width, timing) = (self.width, &self.timing);
        let traj: Vec<(f64, f64)> = self
            .episode
            .trajectory()
            .into_iter()
            .map(|p| self.to_px(p))
            .collect();
        let seg_len =
            |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
        let total: f64 = traj.windows(2).map(|w| seg_len(w[0], w[1])).sum::<f64>() + 1.0;
        // Distance driven (in pixels) at each frame, along the trace.
        let mut cum = vec![0.0; self.episode.trace.len() + 1];
        for i in 1..traj.len() {
            cum[i] = cum[i - 1] + seg_len(traj[i - 1], traj[i]);
        }
        let offsets: Vec<String> = self
            .frames
            .iter()
            .map(|f| format!("{:.1}", total - cum.get(f.row).copied().unwrap_or(total)))
            .collect();
        let _ = writeln!(
            o,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linejoin="round" stroke-dasharray="{total:.1} {total:.1}" stroke-dashoffset="{total:.1}"><animate attributeName="stroke-dashoffset" values="{}" {timing}/></polyline>"#,
            join_pts(&traj),
            palette::TRAJECTORY.hex(),
            offsets.join(";")
        );
    }

    /// The DWA's chosen trajectory per frame, and the sub-goal.
    fn chosen_and_subgoal(&self, o: &mut String) {
        let (s, timing) = (self.s, &self.timing);
        let chosen: Vec<String> = self
            .frames
            .iter()
            .map(|f| {
                let pts: Vec<(f64, f64)> = f.chosen.iter().map(|&p| self.to_px(p)).collect();
                join_pts(&pts)
            })
            .collect();
        let _ = writeln!(
            o,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{:.2}"><animate attributeName="points" values="{}" calcMode="discrete" {timing}/></polyline>"#,
            chosen[0],
            CHOSEN.hex(),
            (s * 0.12).max(1.5),
            chosen.join(";")
        );
        let sub = self.positions(|f| f.subgoal);
        let h = (s * 0.35).clamp(4.0, 7.0);
        let _ = writeln!(
            o,
            r#"<g transform="translate({})"><animateTransform attributeName="transform" type="translate" values="{}" calcMode="discrete" {timing}/><polygon points="0,{:.1} {h:.1},0 0,{h:.1} {:.1},0" fill="{}" stroke="white"/></g>"#,
            sub[0],
            sub.join(";"),
            -h,
            -h,
            palette::SUBGOAL.hex(),
        );
    }

    /// `at(frame)` of every frame in pixels, as `x,y` texts.
    fn positions(&self, at: impl Fn(&Frame) -> (f64, f64)) -> Vec<String> {
        self.frames
            .iter()
            .map(|f| {
                let (x, y) = self.to_px(at(f));
                format!("{x:.1},{y:.1}")
            })
            .collect()
    }

    /// Moving obstacles at their true positions.
    fn moving_obstacles(&self, o: &mut String) {
        let (s, timing) = (self.s, &self.timing);
        let res = self.scenario.map.resolution();
        for m in &self.scenario.moving_obstacles {
            let pos = self.positions(|f| m.position_at(f.time));
            let _ = writeln!(
                o,
                r#"<g transform="translate({})"><animateTransform attributeName="transform" type="translate" values="{}" calcMode="linear" {timing}/><circle r="{:.1}" fill="{}" fill-opacity="0.85" stroke="{}"/></g>"#,
                pos[0],
                pos.join(";"),
                (m.radius / res * s).max(2.0),
                palette::MOVING.hex(),
                palette::OBSTACLE.hex(),
            );
        }
    }

    /// The robot: position, and heading unwrapped so that the rotation never spins round.
    fn robot(&self, o: &mut String) {
        let (s, timing) = (self.s, &self.timing);
        let res = self.scenario.map.resolution();
        let pos = self.positions(|f| (f.pose.x, f.pose.y));
        let mut angles = Vec::with_capacity(self.frames.len());
        let mut prev: Option<f64> = None;
        for f in self.frames {
            // SVG rotates clockwise on a y-down canvas: minus the counter-clockwise yaw.
            let mut a = -f.pose.theta.to_degrees();
            if let Some(p) = prev {
                a += ((p - a) / 360.0).round() * 360.0;
            }
            prev = Some(a);
            angles.push(format!("{a:.1}"));
        }
        let r_robot = (self.scenario.robot.radius / res * s).max(3.0);
        let r_coll = self.scenario.dwa.collision_radius / res * s;
        let _ = writeln!(
            o,
            r#"<g transform="translate({})"><animateTransform attributeName="transform" type="translate" values="{}" calcMode="linear" {timing}/><g transform="rotate({})"><animateTransform attributeName="transform" type="rotate" values="{}" calcMode="linear" {timing}/><circle r="{r_coll:.1}" fill="none" stroke="{c}" stroke-dasharray="3 2" stroke-width="1"/><circle r="{r_robot:.1}" fill="{c}"/><line x1="0" y1="0" x2="{:.1}" y2="0" stroke="{c}" stroke-width="2"/></g></g>"#,
            pos[0],
            pos.join(";"),
            angles[0],
            angles.join(";"),
            s.max(r_robot * 2.0),
            c = palette::TRAJECTORY.hex()
        );
    }

    /// The progress bar along the bottom edge of the map, and the clock: simulated time in
    /// tenths of a second, one text per frame, each shown from its frame until the next.
    fn progress_and_clock(&self, o: &mut String) {
        let dur = self.dur;
        let mb = self.fig.map_bounds();
        let _ = writeln!(
            o,
            r#"<rect x="{:.1}" y="{:.1}" width="0" height="4" fill="{}"><animate attributeName="width" values="0;{:.1}" dur="{dur:.2}s" repeatCount="indefinite"/></rect>"#,
            mb.x0,
            mb.y1 - 4.0,
            palette::TRAJECTORY.hex(),
            mb.x1 - mb.x0
        );
        let clock_w = crate::svg::text_width("t = 000.0 s", 12.0) + 8.0;
        let _ = writeln!(
            o,
            r#"<rect x="{:.1}" y="{:.1}" width="{clock_w:.1}" height="18" fill="white" fill-opacity="0.85"/>"#,
            mb.x1 - clock_w - 2.0,
            mb.y0 + 2.0
        );
        let frames = self.frames;
        let clock_frames = frame_indices(frames.len(), 150);
        for (k, &fi) in clock_frames.iter().enumerate() {
            let from = if k == 0 {
                0.0
            } else {
                self.at(frames[fi].time)
            };
            let until = clock_frames.get(k + 1).map(|&n| self.at(frames[n].time));
            let anim = match (k, until) {
                (0, Some(u)) => format!(r#"values="1;0" keyTimes="0;{u:.5}""#),
                (_, Some(u)) => format!(r#"values="0;1;0" keyTimes="0;{from:.5};{u:.5}""#),
                (0, None) => r#"values="1" keyTimes="0""#.to_string(),
                (_, None) => format!(r#"values="0;1" keyTimes="0;{from:.5}""#),
            };
            let _ = writeln!(
                o,
                r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end" opacity="{}">t = {:.1} s<animate attributeName="opacity" {anim} calcMode="discrete" dur="{dur:.2}s" repeatCount="indefinite"/></text>"#,
                mb.x1 - 6.0,
                mb.y0 + 15.0,
                if k == 0 { 1 } else { 0 },
                frames[fi].time
            );
        }
    }
}

/// Writes [`episode_animation_svg`] to `path` (which must end in `.svg`).
pub fn save_episode_animation(
    path: &Path,
    scenario: &Scenario,
    episode: &Episode,
    options: &AnimationOptions,
) -> Result<(), VizError> {
    let is_svg = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if !is_svg {
        return Err(VizError::Extension(path.into()));
    }
    std::fs::write(path, episode_animation_svg(scenario, episode, options))
        .map_err(|e| VizError::Io(path.into(), e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_even_and_bounded() {
        assert_eq!(frame_indices(5, 300), vec![0, 1, 2, 3, 4]);
        let f = frame_indices(1000, 300);
        assert_eq!(f.len(), 300);
        assert_eq!((f[0], f[299]), (0, 999));
        assert!(f.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(frame_indices(0, 300), Vec::<usize>::new());
    }
}
