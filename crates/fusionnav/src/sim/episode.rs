//! The episode runner: one robot, one scenario, one method, from the start until the goal, a
//! collision, being stuck, or the time limit.
//!
//! # One control cycle, at simulated time `t = k * control_period`
//! 1. **Sense** ([`sensor`](super::sensor)): unknown obstacle cells within range and in line of
//!    sight join the known map; moving obstacles in range and sight are seen as circles (with
//!    the optional noise).
//! 2. **End?** At the goal (centre within `goal_tolerance`) the episode is
//!    [`Outcome::Reached`] at `t`; at `t >= time_limit` it is [`Outcome::Timeout`]; when the
//!    robot has not come `stuck_distance` closer to the goal than ever before during the last
//!    `stuck_time` seconds it is [`Outcome::Stuck`].
//! 3. **Plan**: the navigator picks a twist (timed with `Instant`: the planning CPU time).
//! 4. **Move**: the robot follows the twist for one period by [`integrate`] (the DWA's own
//!    model, so it drives the predicted trajectory exactly); the moving obstacles move on.
//! 5. **Check** against the truth at sub-steps of at most a quarter of the robot radius along
//!    the step (and at least at its end): a contact (robot disc meets an occupied cell's square
//!    or a moving disc, or the centre leaves the map) is a collision, which ends the episode
//!    unless `stop_on_collision = false`. The minimum clearance is taken over the same points.
//!
//! The initial global plan is made before the first cycle; if it fails the outcome is
//! [`Outcome::NoPath`] and no cycle runs.
//!
//! **Determinism.** Everything in [`Episode`] except the CPU times (`planning_ms_total`,
//! `cycle_ms_mean`, `cycle_ms_max`, and [`Episode::timing`], which is never serialised) is a pure
//! function of the scenario, the method and the weights — asynchronous replans included, whose
//! arrival the simulated clock decides ([`nav::replanner`](crate::nav::replanner)); the trace
//! carries no timing, so [`Episode::trace_csv`] is byte-identical across runs.
//!
//! **What the robot knows** is a [`Knowledge`] with distance fields capped at [`distance_cap`]
//! (the most any reader needs), so a newly seen obstacle updates them locally.

use super::scenario::Scenario;
use super::sensor::{distance_cap, enclosed, is_visible, subdivision_for, Knowledge};
use super::world::World;
use crate::grid::Cell;
use crate::local::{
    integrate, Circle, CriticScores, Dwa, DwaWeights, LocalPlanner, Pose, RobotState, Twist,
};
use crate::nav::recovery::NavEvent;
use crate::nav::{Method, NavCommand, Perception, PlanRecord, Profile, ReplanRecord};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt::Write as _;
use std::time::Instant;

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The robot reached the goal.
    Reached,
    /// The robot touched a true obstacle (or left the map).
    Collision,
    /// No progress toward the goal for `stuck_time` seconds.
    Stuck,
    /// The time limit passed.
    Timeout,
    /// The global planner found no path at the start.
    NoPath,
}

impl Outcome {
    /// The name as in JSON (`reached`, `collision`, `stuck`, `timeout`, `no_path`).
    pub const fn name(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Collision => "collision",
            Outcome::Stuck => "stuck",
            Outcome::Timeout => "timeout",
            Outcome::NoPath => "no_path",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The metrics of an episode, serialised with these names (read back by `fusionnav merge`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// How it ended.
    pub outcome: Outcome,
    /// Distance travelled by the robot's centre, m.
    pub path_length: f64,
    /// Navigation execution time (simulated), s: when the goal was reached, or when the episode
    /// ended otherwise.
    pub nav_time_s: f64,
    /// Planning CPU time, ms: the initial global plan plus every control cycle of the navigator
    /// (sub-goal choice, replans, DWA). Not deterministic.
    pub planning_ms_total: f64,
    /// Mean navigator CPU time per control cycle, ms (0 with no cycle; waits of the simulation
    /// for the planner thread left out, see [`Timing`]). Not deterministic.
    pub cycle_ms_mean: f64,
    /// Largest navigator CPU time of a control cycle, ms. Not deterministic.
    pub cycle_ms_max: f64,
    /// Smallest gap (m) between the robot's disc and a true obstacle over the episode (negative
    /// when they overlapped; `f64::INFINITY` in an empty world, written `null` in JSON).
    #[serde(deserialize_with = "null_as_infinity")]
    pub min_clearance: f64,
    /// Successful global replans.
    pub replans: usize,
    /// Contacts with true obstacles (0 or 1 when the episode stops at the first).
    pub collisions: usize,
    /// Control cycles run.
    pub cycles: usize,
    /// Cycles in which the DWA found no admissible sample and braked.
    pub braking_cycles: usize,
    /// Replans that found no path (the old path was kept).
    pub replan_failures: usize,
    /// Recovery behaviours started (robust profile; 0 in the paper's).
    pub recoveries: usize,
    /// Contacts in which the robot was moving (a commanded speed other than 0): those it caused
    /// or could have avoided; the rest are moving obstacles running into a robot at rest.
    pub moving_collisions: usize,
}

impl Metrics {
    /// Reached the goal without touching anything: what the GA, the comparisons and the
    /// benchmarks count as a success.
    pub fn succeeded(&self) -> bool {
        self.outcome == Outcome::Reached && self.collisions == 0
    }
}

/// A number, or `null` (how JSON writes an infinite clearance) as `f64::INFINITY`.
fn null_as_infinity<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// One control cycle of the trace.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TraceRow {
    /// Simulated time, s.
    pub time: f64,
    /// Pose at that time.
    pub pose: Pose,
    /// The command issued for the next period.
    pub twist: Twist,
    /// The sub-goal driven toward.
    pub subgoal: (f64, f64),
    /// The DWA braked (no admissible sample).
    pub braking: bool,
    /// Each critic's part of the chosen sample's score `G` (weight times the score normalised
    /// over the cycle's admissible samples; they sum to `G`); zero when braking.
    pub critics: CriticScores,
}

/// A seen unknown obstacle cell and when it was first seen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Discovery {
    /// The cell (serialised as `[x, y]`).
    #[serde(serialize_with = "crate::nav::navigator::serialize_cell")]
    pub cell: Cell,
    /// Simulated time, s.
    pub time: f64,
}

/// Everything an episode produced.
#[derive(Clone, Debug, Serialize)]
pub struct Episode {
    /// The method run.
    pub method: Method,
    /// The DWA weights used (before any per-cycle heading schedule).
    pub weights: DwaWeights,
    /// The metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// One row per control cycle.
    pub trace: Vec<TraceRow>,
    /// The pose when the episode ended (after the last cycle's motion).
    pub final_pose: Pose,
    /// Every global plan, the first one first (with its key nodes).
    pub plans: Vec<PlanRecord>,
    /// Unknown obstacle cells as they were first seen.
    pub discoveries: Vec<Discovery>,
    /// Recovery behaviours and the give-up, as the navigator recorded them (with reasons).
    pub events: Vec<NavEvent>,
    /// Why the episode ended, in words (e.g. `stuck: no admissible velocity for 12.0 s at
    /// (3.50, 4.20); the sub-goal is behind an obstacle`).
    pub reason: String,
    /// The DWA's chosen rollout of every cycle (positions, current one first; empty when the
    /// DWA braked or a recovery commanded), so pictures draw what the planner predicted.
    pub rollouts: Vec<Vec<(f64, f64)>>,
    /// Every replan: when it was requested and when it arrived (simulated time), its expanded
    /// nodes and modelled duration (see [`nav::replanner`](crate::nav::replanner)).
    pub replan_log: Vec<ReplanRecord>,
    /// Wall-clock measurements of the run (not deterministic, never serialised).
    #[serde(skip)]
    pub timing: Timing,
}

/// Wall-clock measurements of an episode, kept apart from its deterministic outputs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timing {
    /// Per control cycle, ms: the navigator's step (sub-goal, replan check and request, DWA),
    /// not counting waits for the planner thread.
    pub cycle_ms: Vec<f64>,
    /// Per control cycle, ms: the whole simulation step (sense, knowledge update, navigator
    /// step, world advance and collision check), waits for the planner thread included.
    pub step_ms: Vec<f64>,
    /// Per scan that changed what the robot knows, ms: the knowledge update (both maps and
    /// distance fields).
    pub update_ms: Vec<f64>,
    /// Per replan, ms: the search on the planner thread (or in the cycle when synchronous).
    pub replan_ms: Vec<f64>,
    /// Total time the simulation waited for the planner thread, ms (see
    /// [`nav::replanner`](crate::nav::replanner)).
    pub planner_wait_ms: f64,
    /// Wall time of the whole episode, s (the initial plan included).
    pub wall_s: f64,
}

/// Mean, 99th percentile (nearest rank) and maximum of a sample, in its unit; zeros when empty.
///
/// ```
/// use fusionnav::sim::episode::summary;
/// let s = summary(&[1.0, 2.0, 3.0, 10.0]);
/// assert_eq!(s, (4.0, 10.0, 10.0));
/// assert_eq!(summary(&[]), (0.0, 0.0, 0.0));
/// ```
pub fn summary(xs: &[f64]) -> (f64, f64, f64) {
    if xs.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let rank = ((0.99 * v.len() as f64).ceil() as usize).clamp(1, v.len());
    (mean, v[rank - 1], v[v.len() - 1])
}

impl Episode {
    /// The trace as CSV: a header `time,x,y,yaw,v,omega,subgoal_x,subgoal_y,braking` and one
    /// row per control cycle (time 3 decimals, the rest 6; yaw and omega in radians; braking
    /// 0/1).
    pub fn trace_csv(&self) -> String {
        let mut s = String::from("time,x,y,yaw,v,omega,subgoal_x,subgoal_y,braking\n");
        for r in &self.trace {
            let _ = writeln!(
                s,
                "{:.3},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{}",
                r.time,
                r.pose.x,
                r.pose.y,
                r.pose.theta,
                r.twist.v,
                r.twist.omega,
                r.subgoal.0,
                r.subgoal.1,
                r.braking as u8
            );
        }
        s
    }

    /// The driven trajectory: every traced position and the final one.
    pub fn trajectory(&self) -> Vec<(f64, f64)> {
        self.trace
            .iter()
            .map(|r| (r.pose.x, r.pose.y))
            .chain(std::iter::once((self.final_pose.x, self.final_pose.y)))
            .collect()
    }

    /// Key nodes of the last global plan (world metres).
    pub fn key_nodes(&self) -> &[(f64, f64)] {
        self.plans.last().map_or(&[], |p| &p.key_nodes[..])
    }
}

/// Each critic's weighted, normalised part of the score of the sample the DWA chose in its last
/// cycle (the admissible sample with this twist); zero when it braked.
fn chosen_critics(dwa: &Dwa, twist: Twist, braking: bool) -> CriticScores {
    if braking {
        return CriticScores::default();
    }
    let evals = dwa.last_evaluations();
    let mut sums = CriticScores::default();
    for e in evals.iter().filter(|e| e.illegal.is_none()) {
        sums.add(&e.raw);
    }
    let w = dwa.weights().to_critic_vector();
    evals
        .iter()
        .find(|e| e.illegal.is_none() && e.twist == twist)
        .map(|e| {
            let n = e.raw.normalised_by(&sums);
            CriticScores(std::array::from_fn(|k| w[k] * n.0[k]))
        })
        .unwrap_or_default()
}

/// Why an episode could not run.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scenario's DWA or navigator settings, or the weights, are invalid.
    #[error("invalid settings: {0}")]
    Config(#[from] crate::nav::NavigatorError),
    /// The scenario failed its checks.
    #[error(transparent)]
    Scenario(#[from] super::scenario::ScenarioError),
}

/// Runs one episode of `scenario` with `method`. `weights`, when given, replace the method's
/// weights; otherwise `astar-ga-dwa` takes the scenario's `[dwa.weights]` if it has them, and
/// every method its own (see [`nav::methods`](crate::nav::methods)).
///
/// ```
/// use fusionnav::grid::OccupancyGrid;
/// use fusionnav::local::Pose;
/// use fusionnav::nav::Method;
/// use fusionnav::sim::{run_episode, Outcome, Scenario};
/// let map = OccupancyGrid::new(12, 6, 1.0).unwrap();
/// let scenario = Scenario::new(map, Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
/// let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
/// assert_eq!(episode.metrics.outcome, Outcome::Reached);
/// assert!(episode.metrics.path_length > 8.4);
/// assert!(episode.trace_csv().starts_with("time,x,y,yaw,v,omega,subgoal_x,subgoal_y,braking\n"));
/// ```
pub fn run_episode(
    scenario: &Scenario,
    method: Method,
    weights: Option<DwaWeights>,
) -> Result<Episode, SimError> {
    let world = World::new(
        &scenario.map,
        &scenario.unknown_obstacles,
        scenario.moving_obstacles.clone(),
    );
    scenario.validate_with(&world)?;
    let weights = weights.or(match method {
        Method::AStarGaDwa => scenario.dwa_weights,
        _ => None,
    });
    // The values the run uses: the scenario's, and in the robust profile the derived defaults.
    let resolved = scenario.resolve()?;
    let mut nav = method
        .navigator(
            weights,
            resolved.navigator,
            resolved.dwa.clone(),
            scenario.robot.radius,
        )?
        .with_profile(scenario.profile)
        .with_costmap(resolved.costmap);
    let used_weights = nav.spec().weights;
    let sim = scenario.sim.with(resolved.sim);
    let map_res = scenario.map.resolution();
    let fine_res = map_res / subdivision_for(&scenario.map, sim.local_resolution) as f64;
    let cap = distance_cap(&resolved.dwa, scenario.robot.radius, map_res, fine_res);
    let mut knowledge =
        Knowledge::with_distance_cap(&scenario.map, sim.local_resolution, sim.obstacle_inset, cap);
    if scenario.profile == Profile::Robust {
        // The border as far as a wall of map cells (the same as today unless obstacles are inset).
        knowledge = knowledge.border_as_cells();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(scenario.seed);
    let robot = &scenario.robot;
    let dt = resolved.dwa.control_period;
    let goal = scenario.goal;

    let mut state = RobotState::new(scenario.start, Twist::ZERO);
    let mut metrics = Metrics {
        outcome: Outcome::Timeout,
        path_length: 0.0,
        nav_time_s: 0.0,
        planning_ms_total: 0.0,
        cycle_ms_mean: 0.0,
        cycle_ms_max: 0.0,
        min_clearance: world.clearance(state.pose.x, state.pose.y, 0.0) - robot.radius,
        replans: 0,
        collisions: 0,
        cycles: 0,
        braking_cycles: 0,
        replan_failures: 0,
        recoveries: 0,
        moving_collisions: 0,
    };
    let mut trace = Vec::new();
    let mut discoveries = Vec::new();

    let mut timing = Timing::default();
    let wall0 = Instant::now();
    let t0 = Instant::now();
    let started = nav.start(knowledge.grid(), state.pose, goal);
    metrics.planning_ms_total = t0.elapsed().as_secs_f64() * 1e3;
    if let Err(e) = started {
        metrics.outcome = Outcome::NoPath;
        return Ok(Episode {
            method,
            weights: used_weights,
            metrics,
            trace,
            final_pose: state.pose,
            plans: nav.plans().to_vec(),
            discoveries,
            events: Vec::new(),
            reason: format!("no path: {e}"),
            rollouts: Vec::new(),
            replan_log: Vec::new(),
            timing,
        });
    }
    let reason: String;
    let mut rollouts: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut recoveries_seen = 0;
    let mut replanned_last = false;

    // Each unknown obstacle cell with whether it is enclosed in the true world: most cells
    // inside a large unknown box are, and their rays need not be cast (see `enclosed`).
    let mut pending: Vec<(Cell, bool)> = scenario
        .unknown_obstacles
        .iter()
        .map(|&c| (c, enclosed(world.truth(), c)))
        .collect();
    let mut seen_now: Vec<Cell> = Vec::new();
    let mut circles: Vec<Circle> = Vec::new();
    let mut best_dist = f64::INFINITY;
    let mut best_time = 0.0;
    let mut in_contact = false;
    let mut cycle_ms_sum = 0.0;
    // Saturating: a time limit of 1e20 s must not wrap to 0 steps (Budget::check_scenario
    // refuses such settings before a run).
    let max_steps = ((sim.time_limit / dt).ceil() as u64).saturating_add(1);
    let mut k: u64 = 0;
    loop {
        let t = k as f64 * dt;
        let pos = (state.pose.x, state.pose.y);
        let step0 = Instant::now();

        // 1. Sense.
        seen_now.clear();
        let robot_cell = world.truth().world_to_grid(pos.0, pos.1);
        let (rx, ry) = (robot_cell.0.floor(), robot_cell.1.floor());
        pending.retain(|&(c, enclosed)| {
            let centre = knowledge.grid().cell_center(c);
            let d = (centre.0 - pos.0).hypot(centre.1 - pos.1);
            // An enclosed cell can only be seen from itself or a neighbour.
            let near = (c.x as f64 - rx).abs() <= 1.0 && (c.y as f64 - ry).abs() <= 1.0;
            let seen = d <= robot.sensor_range
                && (!enclosed || near)
                && is_visible(world.truth(), pos, centre, Some(c));
            if seen {
                seen_now.push(c);
            }
            !seen
        });
        let u0 = Instant::now();
        if knowledge.add_obstacles(&seen_now) {
            timing.update_ms.push(u0.elapsed().as_secs_f64() * 1e3);
            discoveries.extend(seen_now.iter().map(|&cell| Discovery { cell, time: t }));
        }
        circles.clear();
        for o in world.moving() {
            let c = o.circle_at(t);
            let d = (c.x - pos.0).hypot(c.y - pos.1) - c.radius;
            if d <= robot.sensor_range && is_visible(world.truth(), pos, (c.x, c.y), None) {
                let mut seen = c;
                if robot.sensor_noise > 0.0 {
                    seen.x += rng.random_range(-robot.sensor_noise..=robot.sensor_noise);
                    seen.y += rng.random_range(-robot.sensor_noise..=robot.sensor_noise);
                }
                circles.push(seen);
            }
        }

        let perception = Perception {
            known: knowledge.grid(),
            fine: knowledge.fine(),
            field: knowledge.field(),
            known_field: knowledge.grid_field(),
            dynamic: &circles,
            generation: knowledge.generation(),
        };

        // 2. End?
        let dist = state.pose.distance_to(goal.0, goal.1);
        if dist <= sim.goal_tolerance {
            metrics.outcome = Outcome::Reached;
            metrics.nav_time_s = t;
            reason = format!("reached the goal at {t:.1} s");
            break;
        }
        if k >= max_steps || t >= sim.time_limit {
            metrics.outcome = Outcome::Timeout;
            metrics.nav_time_s = t;
            reason = format!("timeout: the time limit of {} s passed", sim.time_limit);
            break;
        }
        if let Some(why) = nav.gave_up() {
            metrics.outcome = Outcome::Stuck;
            metrics.nav_time_s = t;
            reason = why.to_string();
            break;
        }
        // A recovery that starts is the robot trying something, and a new global path may lead
        // away from the goal before it comes back: either restarts the stuck clock, from here.
        if nav.recoveries() > recoveries_seen || replanned_last {
            recoveries_seen = nav.recoveries();
            best_time = t;
            best_dist = dist;
        }
        if dist < best_dist - sim.stuck_distance || best_dist == f64::INFINITY {
            best_dist = dist;
            best_time = t;
        } else if t - best_time >= sim.stuck_time {
            metrics.outcome = Outcome::Stuck;
            metrics.nav_time_s = t;
            let subgoal = trace.last().map_or(goal, |r: &TraceRow| r.subgoal);
            reason = format!(
                "stuck: not {} m closer to the goal for {} s; {}",
                sim.stuck_distance,
                sim.stuck_time,
                nav.diagnose(t, state.pose, &perception, subgoal)
            );
            break;
        }

        // 3. Plan.
        let waited0 = nav.replanner().waited();
        let c0 = Instant::now();
        let cmd: NavCommand = nav.step(t, &state, &perception);
        let waited = (nav.replanner().waited() - waited0).as_secs_f64() * 1e3;
        let ms = c0.elapsed().as_secs_f64() * 1e3 - waited;
        timing.cycle_ms.push(ms);
        cycle_ms_sum += ms;
        metrics.cycle_ms_max = metrics.cycle_ms_max.max(ms);
        metrics.cycles += 1;
        metrics.braking_cycles += cmd.braking as usize;
        replanned_last = cmd.replanned;
        trace.push(TraceRow {
            time: t,
            pose: state.pose,
            twist: cmd.twist,
            subgoal: cmd.subgoal,
            braking: cmd.braking,
            critics: chosen_critics(nav.dwa(), cmd.twist, cmd.braking),
        });
        rollouts.push(if cmd.braking || cmd.recovery.is_some() {
            Vec::new()
        } else {
            nav.dwa()
                .last_best_rollout()
                .iter()
                .map(|p| (p.x, p.y))
                .collect()
        });

        // 4. Move.
        let next = integrate(state.pose, cmd.twist, dt);
        let step_len = (next.x - state.pose.x).hypot(next.y - state.pose.y);
        metrics.path_length += step_len;

        // 5. Check, at sub-steps along the (straight) step.
        let (gap, contact) = world.sweep(
            (state.pose.x, state.pose.y),
            (next.x, next.y),
            robot.radius,
            t,
            dt,
        );
        metrics.min_clearance = metrics.min_clearance.min(gap);
        state = RobotState::new(next, cmd.twist);
        k += 1;
        if contact && !in_contact {
            metrics.collisions += 1;
            metrics.moving_collisions += (cmd.twist.v.abs() > 1e-9) as usize;
        }
        in_contact = contact;
        timing.step_ms.push(step0.elapsed().as_secs_f64() * 1e3);
        if contact && sim.stop_on_collision {
            metrics.outcome = Outcome::Collision;
            metrics.nav_time_s = k as f64 * dt;
            reason = format!(
                "collision at {:.1} s at ({:.2}, {:.2}) while {}",
                metrics.nav_time_s,
                next.x,
                next.y,
                if cmd.twist.v.abs() > 1e-9 {
                    format!("moving at {:.2} m/s", cmd.twist.v)
                } else {
                    "standing still".to_string()
                }
            );
            break;
        }
    }
    metrics.planning_ms_total += cycle_ms_sum;
    if metrics.cycles > 0 {
        metrics.cycle_ms_mean = cycle_ms_sum / metrics.cycles as f64;
    }
    metrics.replans = nav.replans();
    metrics.replan_failures = nav.replan_failures();
    metrics.recoveries = nav.recoveries();
    timing.replan_ms = nav.replanner().wall_ms().to_vec();
    timing.planner_wait_ms = nav.replanner().waited().as_secs_f64() * 1e3;
    timing.wall_s = wall0.elapsed().as_secs_f64();
    Ok(Episode {
        method,
        weights: used_weights,
        metrics,
        trace,
        final_pose: state.pose,
        plans: nav.plans().to_vec(),
        discoveries,
        events: nav.events().to_vec(),
        reason,
        rollouts,
        replan_log: nav.replan_records().to_vec(),
        timing,
    })
}
