//! The Dynamic Window Approach (Fox, Burgard, Thrun 1997) as the paper's section 2.2 describes it:
//! the window V_r = V_s ∩ V_d ∩ V_a (eq. 7-10), velocity sampling at the resolutions of Table 8,
//! constant-velocity rollouts over the prediction horizon, and the evaluation
//! `G = alpha * vel + beta * head + gamma * dist` (eq. 11) with every term normalised over the
//! admissible samples.
//!
//! # One control cycle of [`Dwa::compute`]
//! 1. **Window.** V_s = `[min_speed, max_speed] x [-max_yaw_rate, max_yaw_rate]` (eq. 7); V_d =
//!    current twist ± acceleration × `control_period` (eq. 8). Their intersection is sampled: `v`
//!    from the window's low end in steps of `speed_resolution`, `omega` likewise in steps of
//!    `yaw_rate_resolution`; both end points and the current velocity are always samples, so
//!    "brake as hard as allowed" and "keep going" are always candidates. When the resolution
//!    would give more than `max_speed_samples` (`max_yaw_rate_samples`) values, that many evenly
//!    spaced values are taken instead (end points included), plus the current velocity.
//! 2. **Rollout.** Each pair is held constant for `predict_time`, split into
//!    `n = round(predict_time / rollout_dt)` equal steps of [`integrate`](super::integrate)'s explicit Euler step.
//! 3. **Collision (illegal samples).** Clearance is read from the distance field (the distance
//!    from the pose to the centre of the nearest known obstacle cell, by a lookup of the cell
//!    containing the pose) and from the moving obstacles (centre distance minus circle radius;
//!    standing still over the horizon, the paper's model, unless the view asks for prediction: then
//!    each is checked at its constant-velocity position at the time of each rollout pose). A
//!    rollout whose future poses (the current pose excluded) come closer than
//!    `collision_radius` to anything, or leave the map, is illegal: counted per reason, not scored.
//!    *Escape rule:* if the robot is already closer than `collision_radius` to an obstacle (a
//!    moving obstacle ran into its margin), the threshold for that obstacle in this cycle is the
//!    current distance, so rollouts that get no closer stay legal and the robot can back off.
//! 4. **V_a (eq. 9).** `dist(v, omega)` is the free distance known along the rollout: its arc
//!    length `|v| * predict_time` plus the clearance margin left at its end (`clearance_end -
//!    collision_radius`: a disc of that radius around the end is free). The sample is admissible
//!    when the discrete controller can stop within it — the stopping distance
//!    `dt * (v + (v - a dt) + (v - 2 a dt) + ...)` at `a = max_accel`, `dt = control_period`
//!    (the MATLAB DWA code's `CalcBreakingDist`; it tends to eq. 9's `v <= sqrt(2 dist a)` as `dt`
//!    shrinks and, unlike it, also covers the command period before braking starts) is at most
//!    `dist` — and when `|omega| <= sqrt(2 dist max_yaw_accel)` (eq. 9 literally; it mixes metres
//!    and radians as Fox et al. do, and only bites within about 0.14 m of the margin).
//! 5. **Evaluation (eq. 11).** Every critic of the list ([`critics`](super::critics)) is
//!    prepared once, then scores every admissible rollout; [`evaluate`] divides each critic's raw
//!    scores by their sum over the admissible samples, weights and adds them. The highest `G`
//!    wins; ties go to the first sample in (v ascending, omega ascending) order.
//! 6. **No admissible sample:** brake — `v` toward 0 by `max_accel * control_period`, `omega`
//!    toward 0 by `max_yaw_accel * control_period` — and report `braking = true`. With
//!    prediction on, a rollout must also leave a safe way on (braking straight on from its
//!    end, then standing, clear of every mover's prediction; or driving straight on through a
//!    mover's lane and out of it first). When that already fails from the current pose the
//!    robot is *committed* (it stands in a mover's way), and a rollout that passes the check
//!    (one that leads out of the way) still comes first. When no rollout passes it, the check
//!    is off for the cycle: the rollouts are checked again without it, each committed one
//!    followed on straight for the check's hold (one that a mover then reaches, say running
//!    ahead of a faster one along its lane, is no way out), and with no admissible sample the
//!    rollout that meets a mover latest is taken instead of braking (of those that meet it as
//!    late, the slowest, and of those the one that ends nearest the sub-goal and faces it),
//!    unless braking now stops the robot clear of every mover as the rollouts predict them (a
//!    patrol may turn back): then it brakes. (Taking the escape then, as before, drove robots
//!    that could have stopped beside a lane into it as the patrol came.)
//!
//! The parts: [`window`] (V_s, V_d, samples, stopping distance), [`rollout`]
//! (the trajectory generator's rollouts and their checks), [`evaluate`] (eq. 11) and the critics.
//! No allocation per cycle once the buffers have grown (they are kept in the planner).

mod config;
mod cycle;
mod evaluate;
pub mod rollout;
pub mod window;

pub use config::{ConfigError, DwaConfig, DwaWeights};
pub use evaluate::evaluate;

use super::critics::{
    standard_critics, Critic, CriticScores, CycleContext, IllegalCounts, IllegalReason, Trajectory,
    CRITIC_COUNT,
};
use super::kinematics::{normalize_angle, Pose, RobotState, Twist};
use super::view::LocalView;
use rollout::{unit_offsets, BrakeCheck, RolloutCtx};
use serde::{Deserialize, Serialize};
use window::{axis_samples, stopping_distance, window};

/// The result of one control cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DwaOutput {
    /// The command to execute for the next control period.
    pub twist: Twist,
    /// True when no sample was admissible and the planner braked (or, committed to a
    /// predicted mover's way, took the rollout that meets it latest; see step 6).
    pub braking: bool,
    /// Admissible samples (in V_r and collision-free).
    pub admissible: usize,
    /// All samples rolled out.
    pub sampled: usize,
    /// Rejected samples per reason.
    pub illegal: IllegalCounts,
    /// `G` of the chosen sample (0 when braking).
    pub score: f64,
    /// Clearance (m) of the chosen rollout (`f64::INFINITY` with no obstacle known; the
    /// current clearance when braking).
    pub clearance: f64,
    /// Clearance (m) of the current pose; below `collision_radius` the escape rule was active.
    pub start_clearance: f64,
}

/// How one sample fared (see [`Dwa::last_evaluations`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The sampled velocity pair.
    pub twist: Twist,
    /// `None` when admissible, else why not.
    pub illegal: Option<IllegalReason>,
    /// Last pose of the rollout (the pose where it stopped being legal, for illegal ones).
    pub end: Pose,
    /// Minimum clearance (m) over the rollout's poses (up to the first violation).
    pub clearance: f64,
    /// `dist(v, omega)` of eq. 9: free distance (m) known along the rollout.
    pub free_distance: f64,
    /// Raw critic scores (zero unless admissible).
    pub raw: CriticScores,
    /// `G` (0 unless admissible).
    pub score: f64,
}

/// A local planner: maps (robot state, sub-goal, what the robot knows) to a velocity command.
pub trait LocalPlanner {
    /// One control cycle toward `goal` (world metres).
    fn compute(&mut self, state: &RobotState, goal: (f64, f64), view: &LocalView) -> DwaOutput;

    /// The chosen rollout of the last cycle, current pose first (empty after braking).
    fn last_best_rollout(&self) -> &[Pose];
}

/// The limits in SI units, derived once from the config.
#[derive(Clone, Copy, Debug)]
struct Limits {
    v_min: f64,
    v_max: f64,
    w_max: f64,
    accel: f64,
    yaw_accel: f64,
    dt: f64,
    v_res: f64,
    w_res: f64,
    steps: usize,
    step_dt: f64,
    radius: f64,
    mover_radius: f64,
    cap: f64,
    max_v_n: usize,
    max_w_n: usize,
}

impl Limits {
    fn of(c: &DwaConfig) -> Self {
        let steps = ((c.predict_time / c.rollout_dt).round() as usize).max(1);
        Self {
            v_min: c.min_speed,
            v_max: c.max_speed,
            w_max: c.max_yaw_rate_deg.to_radians(),
            accel: c.max_accel,
            yaw_accel: c.max_yaw_accel_deg.to_radians(),
            dt: c.control_period,
            v_res: c.speed_resolution,
            w_res: c.yaw_rate_resolution_deg.to_radians(),
            steps,
            step_dt: c.predict_time / steps as f64,
            radius: c.collision_radius,
            mover_radius: c.mover_radius(),
            cap: c.clearance_cap,
            max_v_n: c.max_speed_samples,
            max_w_n: c.max_yaw_rate_samples,
        }
    }
}

/// The classic DWA, with reusable buffers.
///
/// ```
/// use fusionnav::grid::{DistanceField, OccupancyGrid};
/// use fusionnav::local::{Dwa, DwaConfig, LocalPlanner, LocalView, Pose, RobotState, Twist};
/// let grid = OccupancyGrid::new(20, 20, 0.5).unwrap();
/// let field = DistanceField::new(&grid);
/// let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
/// let state = RobotState::new(Pose::new(5.0, 5.0, 0.0), Twist::ZERO);
/// // Goal straight to the left: the heading term turns the robot counter-clockwise.
/// let out = dwa.compute(&state, (5.0, 9.0), &LocalView::new(&field, &grid));
/// assert!(out.twist.omega > 0.0 && out.sampled == 2 * 21);
/// ```
#[derive(Clone, Debug)]
pub struct Dwa {
    config: DwaConfig,
    limits: Limits,
    v_samples: Vec<f64>,
    w_samples: Vec<f64>,
    unit: Vec<[f64; 4]>,
    circle_thr2: Vec<f64>,
    circle_min2: Vec<f64>,
    circle_near2: Vec<f64>,
    /// Per-circle thresholds of the braking check when nothing is admissible (scratch).
    circle_stand2: Vec<f64>,
    circle_speed: Vec<f64>,
    evals: Vec<Evaluation>,
    best: Vec<Pose>,
    critics: Vec<Box<dyn Critic>>,
    weights: [f64; CRITIC_COUNT],
    speed_limit: Option<f64>,
    speed_floor: Option<f64>,
}

impl Dwa {
    /// A planner with these settings, after [`DwaConfig::validate`].
    pub fn new(config: DwaConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        Ok(Self {
            limits: Limits::of(&config),
            v_samples: Vec::new(),
            w_samples: Vec::new(),
            unit: Vec::new(),
            circle_thr2: Vec::new(),
            circle_min2: Vec::new(),
            circle_near2: Vec::new(),
            circle_stand2: Vec::new(),
            circle_speed: Vec::new(),
            evals: Vec::new(),
            best: Vec::new(),
            critics: standard_critics(),
            weights: config.weights.to_critic_vector(),
            speed_limit: None,
            speed_floor: None,
            config,
        })
    }

    /// The settings.
    pub fn config(&self) -> &DwaConfig {
        &self.config
    }

    /// The current weights.
    pub fn weights(&self) -> DwaWeights {
        self.config.weights
    }

    /// Replaces the weights (e.g. a distance-dependent heading weight, or a GA individual).
    pub fn set_weights(&mut self, weights: DwaWeights) -> Result<(), ConfigError> {
        weights.validate()?;
        self.config.weights = weights;
        self.weights = weights.to_critic_vector();
        Ok(())
    }

    /// Caps the linear speed of V_s for the next cycles (m/s; `None` lifts the cap): a speed
    /// schedule of the navigator (braking toward the goal, slowing before a corner, 0 to rotate in
    /// place). Above the cap the window holds the slowest reachable speed, so the robot brakes as
    /// hard as it may.
    ///
    /// ```
    /// use fusionnav::local::{Dwa, DwaConfig, Twist};
    /// let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    /// dwa.set_speed_limit(Some(0.5));
    /// let ((lo, hi), _) = dwa.window(Twist::new(1.0, 0.0));
    /// assert!((lo - 0.97).abs() < 1e-12 && lo == hi);
    /// ```
    pub fn set_speed_limit(&mut self, limit: Option<f64>) {
        self.speed_limit = limit.filter(|v| v.is_finite());
    }

    /// Raises the slowest linear speed of V_s for the next cycles (m/s, at most the cap of
    /// [`Self::set_speed_limit`]; `None` lifts it): the navigator keeps the robot going while it
    /// crosses a mover's lane. Below it the window holds the fastest reachable speed, so the
    /// robot speeds up as hard as it may; braking when nothing is admissible is not affected.
    ///
    /// ```
    /// use fusionnav::local::{Dwa, DwaConfig, Twist};
    /// let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    /// dwa.set_speed_floor(Some(0.5));
    /// let ((lo, hi), _) = dwa.window(Twist::new(0.4, 0.0));
    /// assert!((lo - 0.43).abs() < 1e-12 && lo == hi);
    /// let ((lo, hi), _) = dwa.window(Twist::new(0.5, 0.0));
    /// assert!((lo - 0.5).abs() < 1e-12 && (hi - 0.53).abs() < 1e-12);
    /// ```
    pub fn set_speed_floor(&mut self, floor: Option<f64>) {
        self.speed_floor = floor.filter(|v| v.is_finite());
    }

    /// The critics, in the order of the weight vector.
    pub fn critics(&self) -> &[Box<dyn Critic>] {
        &self.critics
    }

    /// Every sample of the last cycle, in (v ascending, omega ascending) order.
    pub fn last_evaluations(&self) -> &[Evaluation] {
        &self.evals
    }

    /// Number of rollout steps over the horizon (`round(predict_time / rollout_dt)`).
    pub fn rollout_steps(&self) -> usize {
        self.limits.steps
    }

    /// The dynamic window V_s ∩ V_d (eq. 7-8) for a current twist:
    /// `((v_lo, v_hi), (omega_lo, omega_hi))` in m/s and rad/s. When the current velocity lies
    /// outside V_s so far that the intersection is empty, the reachable velocity nearest V_s is
    /// the window.
    ///
    /// ```
    /// use fusionnav::local::{Dwa, DwaConfig, Twist};
    /// let dwa = Dwa::new(DwaConfig::default()).unwrap();
    /// let ((vlo, vhi), (wlo, whi)) = dwa.window(Twist::new(1.0, 0.0));
    /// assert!((vlo - 0.97).abs() < 1e-12 && (vhi - 1.03).abs() < 1e-12);
    /// assert!((whi.to_degrees() - 10.0).abs() < 1e-9 && (wlo + whi).abs() < 1e-12);
    /// ```
    pub fn window(&self, current: Twist) -> ((f64, f64), (f64, f64)) {
        let l = &self.limits;
        let v_max = self
            .speed_limit
            .map_or(l.v_max, |cap| cap.clamp(l.v_min.max(0.0), l.v_max));
        let v_min = self
            .speed_floor
            .map_or(l.v_min, |floor| floor.clamp(l.v_min, v_max));
        (
            window(current.v, v_min, v_max, l.accel * l.dt),
            window(current.omega, -l.w_max, l.w_max, l.yaw_accel * l.dt),
        )
    }

    /// The braking command from `current`: each component toward zero (clamped into V_s) by at
    /// most one control period of acceleration.
    pub fn brake(&self, current: Twist) -> Twist {
        let l = &self.limits;
        let toward = |x: f64, target: f64, step: f64| {
            if x > target {
                (x - step).max(target)
            } else {
                (x + step).min(target)
            }
        };
        Twist {
            v: toward(current.v, 0.0f64.clamp(l.v_min, l.v_max), l.accel * l.dt),
            omega: toward(current.omega, 0.0, l.yaw_accel * l.dt),
        }
    }
}

impl Evaluation {
    /// Placeholder of a not yet evaluated sample.
    const UNSCORED: Evaluation = Evaluation {
        twist: Twist::ZERO,
        illegal: None,
        end: Pose::new(0.0, 0.0, 0.0),
        clearance: 0.0,
        free_distance: 0.0,
        raw: CriticScores([0.0; CRITIC_COUNT]),
        score: 0.0,
    };
}

impl LocalPlanner for Dwa {
    /// One DWA cycle (see the [module docs](self)). Non-finite state or goal components give a
    /// zero twist with `braking = true` and no samples.
    fn compute(&mut self, state: &RobotState, goal: (f64, f64), view: &LocalView) -> DwaOutput {
        self.evals.clear();
        self.best.clear();
        let mut out = cycle::nothing_chosen();
        if !(state.pose.is_finite()
            && state.twist.is_finite()
            && goal.0.is_finite()
            && goal.1.is_finite())
        {
            return out;
        }
        let l = self.limits;
        // 1. The window and its samples.
        self.sample_window(state.twist);
        // 2. The rollouts' per-cycle context (escape rule thresholds) and the critics' prepare.
        let start = state.pose;
        let (mut ctx, start_clearance) = RolloutCtx::new(
            view,
            start,
            l.radius,
            l.mover_radius,
            l.cap,
            l.step_dt,
            Some((
                BrakeCheck {
                    accel: l.accel,
                    hold: l.step_dt * l.steps as f64,
                    step: (2.0 * l.step_dt).max(0.1),
                    swept: false,
                },
                state.twist.v,
            )),
            &mut self.circle_thr2,
            &mut self.circle_near2,
            &mut self.circle_speed,
        );
        self.circle_min2.clear();
        self.circle_min2.resize(view.dynamic.len(), f64::INFINITY);
        out.start_clearance = start_clearance;
        let horizon = l.step_dt * l.steps as f64;
        let cycle = CycleContext {
            state: *state,
            goal,
            view,
            collision_radius: l.radius,
            clearance_cap: l.cap,
            horizon,
        };
        cycle::prepare_critics(&mut self.critics, &self.weights, &cycle);
        // 3. Roll out, check, score, choose by eq. 11.
        let (chosen, escape) = cycle::Samples {
            limits: l,
            start,
            goal,
            horizon,
            v_samples: &self.v_samples,
            w_samples: &self.w_samples,
            unit: &mut self.unit,
            circle_min2: &mut self.circle_min2,
            evals: &mut self.evals,
            critics: &self.critics,
            weights: &self.weights,
        }
        .choose(&mut ctx, &mut out);
        // 4. The command.
        match chosen {
            // Nothing is admissible. Braking now stops clear of every mover as the rollouts
            // predict them: brake. Otherwise (committed: a mover reaches the robot wherever it
            // stops) braking waits for the hit; the rollout that meets the mover latest gets
            // out of its way, if anything does, or speeding up does, if it meets none.
            None => {
                let stand2 = &mut self.circle_stand2;
                out.twist =
                    match escape.filter(|_| !ctx.brakes_safely(start, state.twist.v, stand2)) {
                        Some((_, _, _, twist)) => {
                            cycle::ramp_escape(&ctx, &l, &self.w_samples, state.twist.v, goal)
                                .unwrap_or(twist)
                        }
                        None => self.brake(state.twist),
                    };
                out.braking = true;
                out.clearance = start_clearance;
            }
            Some((i, best_score)) => {
                let e = self.evals[i];
                out.twist = e.twist;
                out.braking = false;
                out.score = best_score;
                out.clearance = e.clearance;
                // Re-roll the winner into the pose buffer.
                let (unit, best) = (&mut self.unit, &mut self.best);
                cycle::trace_best(&l, start, e.twist, &ctx.lookup, unit, best);
            }
        }
        out
    }

    fn last_best_rollout(&self) -> &[Pose] {
        &self.best
    }
}

#[cfg(test)]
mod tests;
