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
//!    `stuck_time` seconds it is [`Outcome::Stuck`]: closer through the free space of the true
//!    world ([`GoalDistance`]; a route that leads away from the goal round a maze's walls is
//!    progress), in a straight line where that does not reach the goal.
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

use super::goal_distance::GoalDistance;
use super::scenario::{Scenario, SimConfig};
use super::sensor::{enclosed, is_visible, MoverVisibility};
use super::world::World;
use crate::grid::{Cell, OccupancyGrid};
use crate::local::{
    integrate, Circle, CriticScores, Dwa, DwaWeights, LocalPlanner, Pose, RobotState, Twist,
};
use crate::nav::knowledge::{distance_cap, subdivision_for, Knowledge};
use crate::nav::recovery::NavEvent;
use crate::nav::{Method, NavCommand, Navigator, Perception, PlanRecord, Profile, ReplanRecord};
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
/// The loop runs the cycle's steps in the order of the [module docs](self): sense, judge (the
/// ends before a command), decide, and advance (motion and the collision check); the
/// [`Episode`] is then built once, however it ended.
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
    let mut resolved = scenario.resolve()?;
    resolved.navigator.tracker.external |= scenario.sim.exact_movers;
    let mut nav = method
        .navigator(
            weights,
            resolved.navigator,
            resolved.dwa.clone(),
            scenario.robot.radius,
        )?
        .with_profile(scenario.profile)
        .with_costmap(resolved.costmap);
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
    let mut sensor = Sensor::new(&world, scenario);
    let mut run = Run::new(scenario, sim, resolved.dwa.control_period, &world);

    let wall0 = Instant::now();
    let t0 = Instant::now();
    let started = nav.start(knowledge.grid(), run.state.pose, run.goal);
    run.metrics.planning_ms_total = t0.elapsed().as_secs_f64() * 1e3;
    let ending = match started {
        Err(e) => Ending::at(Outcome::NoPath, 0.0, format!("no path: {e}")),
        Ok(()) => loop {
            let t = run.k as f64 * run.dt;
            let step0 = Instant::now();
            sensor.sense(&world, &mut knowledge, run.state.pose, t, &mut run);
            let perception = knowledge.perception(&sensor.circles);
            if let Some(end) = run.judge(&nav, t, &perception) {
                break end;
            }
            let cmd = run.decide(&mut nav, t, &perception);
            let end = run.advance(&world, &cmd, t);
            run.timing.step_ms.push(step0.elapsed().as_secs_f64() * 1e3);
            if let Some(end) = end {
                break end;
            }
        },
    };
    Ok(run.record(method, &nav, ending, wall0))
}

/// How and when an episode ended, and why in words ([`Episode::reason`]).
struct Ending {
    outcome: Outcome,
    time: f64,
    reason: String,
}

impl Ending {
    fn at(outcome: Outcome, time: f64, reason: String) -> Self {
        Self {
            outcome,
            time,
            reason,
        }
    }
}

/// The simulated sensor (step 1 of the [module docs](self)): the unknown obstacle cells not
/// seen yet, and the moving obstacles seen in the current cycle.
struct Sensor {
    /// Each unknown obstacle cell not seen yet, with whether it is enclosed in the true world:
    /// most cells inside a large unknown box are, and their rays need not be cast (see
    /// [`enclosed`]).
    pending: Vec<(Cell, bool)>,
    /// The cells seen for the first time in this cycle.
    seen_now: Vec<Cell>,
    /// The moving obstacles seen in this cycle (with the noise).
    circles: Vec<Circle>,
    /// Range, m.
    range: f64,
    /// Half-width of the uniform noise on a seen moving obstacle's centre, m (0: none).
    noise: f64,
    /// The noise's generator, seeded by the scenario.
    rng: ChaCha8Rng,
    /// Report the true velocities and turning points (`[sim] exact_movers`).
    exact: bool,
    /// The line-of-sight test for moving obstacles (`[sim] mover_visibility`).
    visibility: MoverVisibility,
}

impl Sensor {
    fn new(world: &World, scenario: &Scenario) -> Self {
        Self {
            pending: scenario
                .unknown_obstacles
                .iter()
                .map(|&c| (c, enclosed(world.truth(), c)))
                .collect(),
            seen_now: Vec::new(),
            circles: Vec::new(),
            range: scenario.robot.sensor_range,
            exact: scenario.sim.exact_movers,
            visibility: scenario.sim.mover_visibility(scenario.profile),
            noise: scenario.robot.sensor_noise,
            rng: ChaCha8Rng::seed_from_u64(scenario.seed),
        }
    }

    /// Sense from `pose` at `t`: the newly seen unknown obstacle cells join `knowledge` (timed,
    /// and recorded as discoveries in `run`), and [`circles`](Self::circles) holds the moving
    /// obstacles seen.
    fn sense(
        &mut self,
        world: &World,
        knowledge: &mut Knowledge,
        pose: Pose,
        t: f64,
        run: &mut Run,
    ) {
        let pos = (pose.x, pose.y);
        self.see_cells(world.truth(), pos);
        let u0 = Instant::now();
        if knowledge.add_obstacles(&self.seen_now) {
            run.timing.update_ms.push(u0.elapsed().as_secs_f64() * 1e3);
            let seen = self
                .seen_now
                .iter()
                .map(|&cell| Discovery { cell, time: t });
            run.discoveries.extend(seen);
        }
        self.see_moving(world, pos, t);
    }

    /// The pending cells seen from `pos` move to [`seen_now`](Self::seen_now): within range
    /// of their centre, in line of sight on the true map, and (when enclosed) from the cell
    /// itself or a neighbour.
    fn see_cells(&mut self, truth: &OccupancyGrid, pos: (f64, f64)) {
        self.seen_now.clear();
        let robot_cell = truth.world_to_grid(pos.0, pos.1);
        let (rx, ry) = (robot_cell.0.floor(), robot_cell.1.floor());
        let (range, seen_now) = (self.range, &mut self.seen_now);
        self.pending.retain(|&(c, enclosed)| {
            let centre = truth.cell_center(c);
            let d = (centre.0 - pos.0).hypot(centre.1 - pos.1);
            // An enclosed cell can only be seen from itself or a neighbour.
            let near = (c.x as f64 - rx).abs() <= 1.0 && (c.y as f64 - ry).abs() <= 1.0;
            let seen = d <= range && (!enclosed || near) && is_visible(truth, pos, centre, Some(c));
            if seen {
                seen_now.push(c);
            }
            !seen
        });
    }

    /// The moving obstacles at `t` whose disc comes within range of `pos` and is in line of
    /// sight (`visibility`), each centre shifted by uniform noise in `[-noise, noise]` per axis.
    fn see_moving(&mut self, world: &World, pos: (f64, f64), t: f64) {
        self.circles.clear();
        for o in world.moving() {
            let c = if self.exact {
                o.exact_circle_at(t)
            } else {
                o.circle_at(t)
            };
            let d = (c.x - pos.0).hypot(c.y - pos.1) - c.radius;
            if d <= self.range
                && self
                    .visibility
                    .sees(world.truth(), pos, (c.x, c.y), c.radius)
            {
                let mut seen = c;
                if self.noise > 0.0 {
                    seen.x += self.rng.random_range(-self.noise..=self.noise);
                    seen.y += self.rng.random_range(-self.noise..=self.noise);
                }
                self.circles.push(seen);
            }
        }
    }
}

/// A running episode: the robot, the clocks and everything recorded so far.
struct Run {
    sim: SimConfig,
    radius: f64,
    goal: (f64, f64),
    /// Control period, s.
    dt: f64,
    /// The cycle count after which the episode times out.
    max_steps: u64,
    /// Control cycles run (the simulated time is `k * dt`).
    k: u64,
    state: RobotState,
    metrics: Metrics,
    trace: Vec<TraceRow>,
    rollouts: Vec<Vec<(f64, f64)>>,
    discoveries: Vec<Discovery>,
    timing: Timing,
    cycle_ms_sum: f64,
    /// The stuck rule's measure of distance to the goal.
    goal_distance: GoalDistance,
    /// The stuck rule's clock: the least distance to the goal and when it was reached.
    best_dist: f64,
    best_time: f64,
    /// Recoveries started when the stuck clock last looked.
    recoveries_seen: usize,
    /// The last command came with a new global path.
    replanned_last: bool,
    /// The robot touched an obstacle at the end of the last step.
    in_contact: bool,
}

impl Run {
    fn new(scenario: &Scenario, sim: SimConfig, dt: f64, world: &World) -> Self {
        let state = RobotState::new(scenario.start, Twist::ZERO);
        let radius = scenario.robot.radius;
        Self {
            sim,
            radius,
            goal: scenario.goal,
            dt,
            // Saturating: a time limit of 1e20 s must not wrap to 0 steps (Scenario::check_budget
            // refuses such settings before a run).
            max_steps: ((sim.time_limit / dt).ceil() as u64).saturating_add(1),
            k: 0,
            state,
            metrics: Metrics {
                outcome: Outcome::Timeout,
                path_length: 0.0,
                nav_time_s: 0.0,
                planning_ms_total: 0.0,
                cycle_ms_mean: 0.0,
                cycle_ms_max: 0.0,
                min_clearance: world.clearance(state.pose.x, state.pose.y, 0.0) - radius,
                replans: 0,
                collisions: 0,
                cycles: 0,
                braking_cycles: 0,
                replan_failures: 0,
                recoveries: 0,
                moving_collisions: 0,
            },
            trace: Vec::new(),
            rollouts: Vec::new(),
            discoveries: Vec::new(),
            timing: Timing::default(),
            cycle_ms_sum: 0.0,
            goal_distance: GoalDistance::new(world.truth(), scenario.goal),
            best_dist: f64::INFINITY,
            best_time: 0.0,
            recoveries_seen: 0,
            replanned_last: false,
            in_contact: false,
        }
    }

    /// Step 2 of the [module docs](self): the end at `t` before a command, if any (the goal,
    /// the time limit, the navigator giving up, no progress for `stuck_time`).
    fn judge(&mut self, nav: &Navigator, t: f64, perception: &Perception) -> Option<Ending> {
        let sim = &self.sim;
        let dist = self.state.pose.distance_to(self.goal.0, self.goal.1);
        if dist <= sim.goal_tolerance {
            return Some(Ending::at(
                Outcome::Reached,
                t,
                format!("reached the goal at {t:.1} s"),
            ));
        }
        if self.k >= self.max_steps || t >= sim.time_limit {
            let why = format!("timeout: the time limit of {} s passed", sim.time_limit);
            return Some(Ending::at(Outcome::Timeout, t, why));
        }
        if let Some(why) = nav.gave_up() {
            return Some(Ending::at(Outcome::Stuck, t, why.to_string()));
        }
        let pose = self.state.pose;
        let dist = self.goal_distance.at(pose.x, pose.y).unwrap_or(dist);
        // A recovery that starts is the robot trying something, and a new global path may lead
        // away from the goal before it comes back: either restarts the stuck clock, from here.
        if nav.recoveries() > self.recoveries_seen || self.replanned_last {
            self.recoveries_seen = nav.recoveries();
            self.best_time = t;
            self.best_dist = dist;
        }
        if dist < self.best_dist - sim.stuck_distance || self.best_dist == f64::INFINITY {
            self.best_dist = dist;
            self.best_time = t;
            None
        } else if t - self.best_time >= sim.stuck_time {
            let subgoal = self.trace.last().map_or(self.goal, |r| r.subgoal);
            let why = format!(
                "stuck: not {} m closer to the goal for {} s; {}",
                sim.stuck_distance,
                sim.stuck_time,
                nav.diagnose(t, self.state.pose, perception, subgoal)
            );
            Some(Ending::at(Outcome::Stuck, t, why))
        } else {
            None
        }
    }

    /// Step 3: the navigator's command at `t` (its CPU time measured without the waits for the
    /// planner thread), traced with the chosen sample's critics and rollout.
    fn decide(&mut self, nav: &mut Navigator, t: f64, perception: &Perception) -> NavCommand {
        let waited0 = nav.replanner().waited();
        let c0 = Instant::now();
        let cmd = nav.step(t, &self.state, perception);
        let waited = (nav.replanner().waited() - waited0).as_secs_f64() * 1e3;
        let ms = c0.elapsed().as_secs_f64() * 1e3 - waited;
        self.timing.cycle_ms.push(ms);
        self.cycle_ms_sum += ms;
        let m = &mut self.metrics;
        m.cycle_ms_max = m.cycle_ms_max.max(ms);
        m.cycles += 1;
        m.braking_cycles += cmd.braking as usize;
        self.replanned_last = cmd.replanned;
        self.trace.push(TraceRow {
            time: t,
            pose: self.state.pose,
            twist: cmd.twist,
            subgoal: cmd.subgoal,
            braking: cmd.braking,
            critics: chosen_critics(nav.dwa(), cmd.twist, cmd.braking),
        });
        self.rollouts
            .push(if cmd.braking || cmd.recovery.is_some() {
                Vec::new()
            } else {
                let best = nav.dwa().last_best_rollout();
                best.iter().map(|p| (p.x, p.y)).collect()
            });
        cmd
    }

    /// Steps 4 and 5: the robot follows `cmd` for one period from `t`, checked against the
    /// truth along the step; the collision that ends the episode, if any.
    fn advance(&mut self, world: &World, cmd: &NavCommand, t: f64) -> Option<Ending> {
        let (pose, dt) = (self.state.pose, self.dt);
        let next = integrate(pose, cmd.twist, dt);
        self.metrics.path_length += (next.x - pose.x).hypot(next.y - pose.y);
        // At sub-steps along the (straight) step.
        let (gap, contact) = world.sweep((pose.x, pose.y), (next.x, next.y), self.radius, t, dt);
        self.metrics.min_clearance = self.metrics.min_clearance.min(gap);
        self.state = RobotState::new(next, cmd.twist);
        self.k += 1;
        let moving = cmd.twist.v.abs() > 1e-9;
        if contact && !self.in_contact {
            self.metrics.collisions += 1;
            self.metrics.moving_collisions += moving as usize;
        }
        self.in_contact = contact;
        if !(contact && self.sim.stop_on_collision) {
            return None;
        }
        let at = self.k as f64 * dt;
        let doing = if moving {
            format!("moving at {:.2} m/s", cmd.twist.v)
        } else {
            "standing still".to_string()
        };
        let why = format!(
            "collision at {at:.1} s at ({:.2}, {:.2}) while {doing}",
            next.x, next.y
        );
        Some(Ending::at(Outcome::Collision, at, why))
    }

    /// The episode's record: the metrics completed from the navigator's counters, and
    /// everything traced.
    fn record(mut self, method: Method, nav: &Navigator, end: Ending, wall0: Instant) -> Episode {
        let m = &mut self.metrics;
        m.outcome = end.outcome;
        m.nav_time_s = end.time;
        m.planning_ms_total += self.cycle_ms_sum;
        if m.cycles > 0 {
            m.cycle_ms_mean = self.cycle_ms_sum / m.cycles as f64;
        }
        m.replans = nav.replans();
        m.replan_failures = nav.replan_failures();
        m.recoveries = nav.recoveries();
        let timing = &mut self.timing;
        timing.replan_ms = nav.replanner().wall_ms().to_vec();
        timing.planner_wait_ms = nav.replanner().waited().as_secs_f64() * 1e3;
        timing.wall_s = wall0.elapsed().as_secs_f64();
        Episode {
            method,
            weights: nav.spec().weights,
            metrics: self.metrics,
            trace: self.trace,
            final_pose: self.state.pose,
            plans: nav.plans().to_vec(),
            discoveries: self.discoveries,
            events: nav.events().to_vec(),
            reason: end.reason,
            rollouts: self.rollouts,
            replan_log: nav.replan_records().to_vec(),
            timing: self.timing,
        }
    }
}
