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
//!    they are taken as standing still over the horizon: the view carries no velocities). A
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
//! 5. **Evaluation (eq. 11).** Raw critic scores ([`critics`]) of every admissible sample are
//!    divided by their sum over the admissible samples, then weighted and added. The highest `G`
//!    wins; ties go to the first sample in (v ascending, omega ascending) order.
//! 6. **No admissible sample:** brake — `v` toward 0 by `max_accel * control_period`, `omega`
//!    toward 0 by `max_yaw_accel * control_period` — and report `braking = true`.
//!
//! No allocation per cycle once the buffers have grown (they are kept in the planner).

use super::critics::{self, Critic, CriticScores, IllegalCounts, IllegalReason};
use super::kinematics::{normalize_angle, Pose, RobotState, Twist};
use crate::grid::{DistanceField, OccupancyGrid};
use serde::{Deserialize, Serialize};

/// The weights of the scoring terms: the GA's genome (section 3.2).
///
/// The defaults are the hand weights of the MATLAB DWA code this paper family uses
/// (`evalParam = [heading 0.05, dist 0.2, velocity 0.1]`), with the path term off. The paper's
/// own GA searches `[alpha, beta, gamma]` in `[0, 1]^3`.
///
/// ```
/// use fusionnav::local::DwaWeights;
/// let w = DwaWeights::from_slice(&[0.1, 0.05, 0.2]).unwrap(); // [alpha, beta, gamma] of eq. 11
/// assert_eq!(w, DwaWeights::default());
/// assert_eq!(w.to_vec(), vec![0.1, 0.05, 0.2]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DwaWeights {
    /// beta of eq. 11, weight of [`Critic::Heading`]. Default 0.05 (MATLAB DWA code).
    pub heading: f64,
    /// gamma of eq. 11, weight of [`Critic::Clearance`] (the `dist` term). Default 0.2 (MATLAB
    /// DWA code).
    pub clearance: f64,
    /// alpha of eq. 11, weight of [`Critic::Velocity`]. Default 0.1 (MATLAB DWA code).
    pub velocity: f64,
    /// Weight of [`Critic::Path`], the global-path guidance term of M-A*-DWA. Default 0 (absent
    /// from eq. 11).
    pub path: f64,
}

impl Default for DwaWeights {
    fn default() -> Self {
        Self {
            heading: 0.05,
            clearance: 0.2,
            velocity: 0.1,
            path: 0.0,
        }
    }
}

impl DwaWeights {
    /// Number of genes in the paper's genome `[alpha, beta, gamma]`.
    pub const GENOME_LEN: usize = 3;

    /// `[alpha (velocity), beta (heading), gamma (clearance)]`, the order of eq. 11 and of the GA's
    /// decision vector (the path weight is not part of it; see [`DwaWeights::to_vec_with_path`]).
    pub fn to_vec(&self) -> Vec<f64> {
        vec![self.velocity, self.heading, self.clearance]
    }

    /// `[alpha, beta, gamma, path]`.
    pub fn to_vec_with_path(&self) -> Vec<f64> {
        vec![self.velocity, self.heading, self.clearance, self.path]
    }

    /// Weights from `[alpha, beta, gamma]` (path weight 0) or `[alpha, beta, gamma, path]`;
    /// every weight must be finite and non-negative.
    ///
    /// ```
    /// use fusionnav::local::DwaWeights;
    /// assert!(DwaWeights::from_slice(&[1.0, 2.0]).is_err());
    /// assert_eq!(DwaWeights::from_slice(&[1.0, 2.0, 3.0, 4.0]).unwrap().path, 4.0);
    /// ```
    pub fn from_slice(genes: &[f64]) -> Result<Self, ConfigError> {
        let w = match *genes {
            [velocity, heading, clearance] => Self {
                heading,
                clearance,
                velocity,
                path: 0.0,
            },
            [velocity, heading, clearance, path] => Self {
                heading,
                clearance,
                velocity,
                path,
            },
            _ => return Err(ConfigError::WeightCount { got: genes.len() }),
        };
        w.validate()?;
        Ok(w)
    }

    /// The weight of one critic.
    pub fn get(&self, critic: Critic) -> f64 {
        match critic {
            Critic::Velocity => self.velocity,
            Critic::Heading => self.heading,
            Critic::Clearance => self.clearance,
            Critic::Path => self.path,
        }
    }

    /// Checks that every weight is finite and non-negative.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (field, value) in [
            ("weights.heading", self.heading),
            ("weights.clearance", self.clearance),
            ("weights.velocity", self.velocity),
            ("weights.path", self.path),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ConfigError::invalid(
                    field,
                    value,
                    "must be finite and non-negative",
                ));
            }
        }
        Ok(())
    }
}

/// DWA settings. `Default` is the paper's Table 8 where it gives a value; every other default
/// says where it comes from. SI units, except fields named `*_deg` (degrees).
///
/// In TOML, every field is optional (missing fields take their default) and unknown keys are
/// rejected with their name:
///
/// ```
/// use fusionnav::local::DwaConfig;
/// let c = DwaConfig::from_toml_str("max_speed = 1.0\n[weights]\nheading = 0.3\n").unwrap();
/// assert_eq!((c.max_speed, c.weights.heading, c.predict_time), (1.0, 0.3, 3.0));
/// let err = DwaConfig::from_toml_str("max_sped = 1.0").unwrap_err();
/// assert!(err.to_string().contains("max_sped"));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DwaConfig {
    /// Upper bound of V_s on linear velocity, m/s. Default 3.0 (Table 8, V_max).
    pub max_speed: f64,
    /// Lower bound of V_s on linear velocity, m/s (negative allows reversing). Default 0.0 (the
    /// paper's robot does not reverse; the MATLAB DWA code's minimum).
    pub min_speed: f64,
    /// Bound of V_s on |angular velocity|, deg/s. Default 40 (Table 8, omega_max).
    pub max_yaw_rate_deg: f64,
    /// Linear acceleration (and deceleration) limit of V_d and V_a, m/s^2. Default 0.3 (Table 8,
    /// a_max).
    pub max_accel: f64,
    /// Angular acceleration limit of V_d and V_a, deg/s^2. Default 100 (Table 8).
    pub max_yaw_accel_deg: f64,
    /// Linear velocity sampling step, m/s. Default 0.03 (Table 8, Δv).
    pub speed_resolution: f64,
    /// Angular velocity sampling step, deg/s. Default 1 (Table 8, Δω).
    pub yaw_rate_resolution_deg: f64,
    /// Prediction horizon of the rollouts, s. Default 3.0 (Table 8, T_p).
    pub predict_time: f64,
    /// Obstacle collision radius, m: a rollout closer than this to an obstacle (distance-field
    /// value, i.e. to the centre of an obstacle cell) collides. Default 0.65 (Table 8, R_obs).
    pub collision_radius: f64,
    /// Control period Δt of eq. 8 (how long one command is held), s. Default 0.1. The paper
    /// gives none; the MATLAB DWA code this paper family builds on runs `dt = 0.1` s, and 10 Hz is
    /// also the usual rate of DWA controllers on ROS robots. With Table 8 it makes the window
    /// ±0.03 m/s (one Δv) by ±10 deg/s (ten Δω).
    pub control_period: f64,
    /// Time step inside the rollouts, s. Default 0.1 (= the control period, as in the MATLAB code:
    /// 30 steps over the 3 s horizon).
    pub rollout_dt: f64,
    /// Cap on the clearance margin scored by [`Critic::Clearance`], m: beyond it an obstacle no
    /// longer matters. Default 1.3 (= 2 × collision radius, as the MATLAB code caps `dist` at
    /// `2R`).
    pub clearance_cap: f64,
    /// Most linear-velocity samples from the resolution per cycle (at least 2); beyond it the
    /// window is sampled evenly with this many values. Default 101 (0..3 m/s at 0.03 m/s).
    pub max_speed_samples: usize,
    /// Most angular-velocity samples from the resolution per cycle (at least 2). Default 101.
    pub max_yaw_rate_samples: usize,
    /// Weights of the scoring terms (eq. 11), the GA's genome.
    pub weights: DwaWeights,
}

impl Default for DwaConfig {
    fn default() -> Self {
        Self {
            max_speed: 3.0,
            min_speed: 0.0,
            max_yaw_rate_deg: 40.0,
            max_accel: 0.3,
            max_yaw_accel_deg: 100.0,
            speed_resolution: 0.03,
            yaw_rate_resolution_deg: 1.0,
            predict_time: 3.0,
            collision_radius: 0.65,
            control_period: 0.1,
            rollout_dt: 0.1,
            clearance_cap: 1.3,
            max_speed_samples: 101,
            max_yaw_rate_samples: 101,
            weights: DwaWeights::default(),
        }
    }
}

/// Longest rollout, in steps, a configuration may ask for.
const MAX_ROLLOUT_STEPS: f64 = 100_000.0;
/// Most samples per axis a configuration may ask for.
const MAX_AXIS_SAMPLES: usize = 10_000;

impl DwaConfig {
    /// Parses a TOML table of DWA settings and validates it.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let config: DwaConfig =
            toml::from_str(text).map_err(|e| ConfigError::Parse(e.to_string()))?;
        config.validate()?;
        Ok(config)
    }

    /// The settings as a TOML table.
    ///
    /// ```
    /// use fusionnav::local::DwaConfig;
    /// let c = DwaConfig::default();
    /// assert_eq!(DwaConfig::from_toml_str(&c.to_toml_string().unwrap()).unwrap(), c);
    /// ```
    pub fn to_toml_string(&self) -> Result<String, ConfigError> {
        toml::to_string(self).map_err(|e| ConfigError::Parse(e.to_string()))
    }

    /// Checks every field; the error names the first field at fault.
    ///
    /// ```
    /// use fusionnav::local::DwaConfig;
    /// let c = DwaConfig { speed_resolution: 0.0, ..DwaConfig::default() };
    /// assert!(c.validate().unwrap_err().to_string().contains("speed_resolution"));
    /// ```
    pub fn validate(&self) -> Result<(), ConfigError> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ConfigError::invalid(
                    field,
                    v,
                    "must be a positive finite number",
                ))
            }
        };
        positive("max_speed", self.max_speed)?;
        if !(self.min_speed.is_finite()
            && self.min_speed >= -self.max_speed
            && self.min_speed <= self.max_speed)
        {
            return Err(ConfigError::invalid(
                "min_speed",
                self.min_speed,
                "must lie in [-max_speed, max_speed]",
            ));
        }
        positive("max_yaw_rate_deg", self.max_yaw_rate_deg)?;
        positive("max_accel", self.max_accel)?;
        positive("max_yaw_accel_deg", self.max_yaw_accel_deg)?;
        positive("speed_resolution", self.speed_resolution)?;
        positive("yaw_rate_resolution_deg", self.yaw_rate_resolution_deg)?;
        positive("predict_time", self.predict_time)?;
        if !(self.collision_radius.is_finite() && self.collision_radius >= 0.0) {
            return Err(ConfigError::invalid(
                "collision_radius",
                self.collision_radius,
                "must be finite and non-negative",
            ));
        }
        positive("control_period", self.control_period)?;
        positive("rollout_dt", self.rollout_dt)?;
        if self.rollout_dt > self.predict_time {
            return Err(ConfigError::invalid(
                "rollout_dt",
                self.rollout_dt,
                "must not exceed predict_time",
            ));
        }
        if self.predict_time / self.rollout_dt > MAX_ROLLOUT_STEPS {
            return Err(ConfigError::invalid(
                "rollout_dt",
                self.rollout_dt,
                "gives more than 100000 rollout steps over predict_time",
            ));
        }
        positive("clearance_cap", self.clearance_cap)?;
        for (field, n) in [
            ("max_speed_samples", self.max_speed_samples),
            ("max_yaw_rate_samples", self.max_yaw_rate_samples),
        ] {
            if !(2..=MAX_AXIS_SAMPLES).contains(&n) {
                return Err(ConfigError::invalid(
                    field,
                    n as f64,
                    "must be between 2 and 10000",
                ));
            }
        }
        self.weights.validate()
    }
}

/// Why a DWA configuration or weight vector was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A field has a value outside its allowed range.
    #[error("DWA setting `{field}` = {value}: {reason}")]
    Invalid {
        /// The field's name (as in TOML; `weights.heading` for nested ones).
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// A weight vector with neither 3 nor 4 entries.
    #[error(
        "DWA weight vector has {got} entries; expected 3 ([alpha, beta, gamma]) or 4 (plus path)"
    )]
    WeightCount {
        /// Entries given.
        got: usize,
    },
    /// The TOML text could not be read (the message names the line and the key).
    #[error("DWA settings: {0}")]
    Parse(String),
}

impl ConfigError {
    fn invalid(field: &'static str, value: f64, reason: &'static str) -> Self {
        ConfigError::Invalid {
            field,
            value,
            reason,
        }
    }
}

/// A moving obstacle as the robot sees it: a disc in the world frame.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre x, metres.
    pub x: f64,
    /// Centre y, metres.
    pub y: f64,
    /// Radius, metres.
    pub radius: f64,
}

impl Circle {
    /// The disc of `radius` metres centred at (`x`, `y`).
    pub const fn new(x: f64, y: f64, radius: f64) -> Self {
        Self { x, y, radius }
    }
}

/// What the robot knows when it plans locally.
///
/// `field` must be the [`DistanceField`] of `grid` (same size and resolution); `grid` gives the
/// world <-> cell transform. Poses outside `grid` count as leaving the map.
#[derive(Clone, Copy, Debug)]
pub struct LocalView<'a> {
    /// Distance field of the obstacles the robot knows (the given map plus what it has sensed).
    pub field: &'a DistanceField,
    /// The known map, for the world <-> grid transform.
    pub grid: &'a OccupancyGrid,
    /// Obstacles seen moving, world frame.
    pub dynamic: &'a [Circle],
    /// The remaining global path in world metres (may be empty); used by [`Critic::Path`].
    pub path: &'a [(f64, f64)],
}

impl<'a> LocalView<'a> {
    /// A view with no moving obstacles and no global path.
    pub fn new(field: &'a DistanceField, grid: &'a OccupancyGrid) -> Self {
        Self {
            field,
            grid,
            dynamic: &[],
            path: &[],
        }
    }

    /// The same view with these moving obstacles.
    pub fn with_dynamic(mut self, dynamic: &'a [Circle]) -> Self {
        self.dynamic = dynamic;
        self
    }

    /// The same view with this remaining global path.
    pub fn with_path(mut self, path: &'a [(f64, f64)]) -> Self {
        self.path = path;
        self
    }
}

/// The result of one control cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DwaOutput {
    /// The command to execute for the next control period.
    pub twist: Twist,
    /// True when no sample was admissible and the planner braked.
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
    evals: Vec<Evaluation>,
    best: Vec<Pose>,
}

impl Dwa {
    /// A planner with these settings, after [`DwaConfig::validate`].
    pub fn new(config: DwaConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        Ok(Self {
            limits: Limits::of(&config),
            config,
            v_samples: Vec::new(),
            w_samples: Vec::new(),
            unit: Vec::new(),
            circle_thr2: Vec::new(),
            circle_min2: Vec::new(),
            evals: Vec::new(),
            best: Vec::new(),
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
        Ok(())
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
        (
            window(current.v, l.v_min, l.v_max, l.accel * l.dt),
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

/// Stopping distance (m) of the discrete controller from speed `v` braking at `accel` every
/// period `dt`: `dt * sum_k max(|v| - k accel dt, 0)`.
#[inline]
fn stopping_distance(v: f64, accel: f64, dt: f64) -> f64 {
    let v = v.abs();
    let dv = accel * dt;
    let n = (v / dv).ceil();
    if n <= 0.0 {
        return 0.0;
    }
    dt * (n * v - dv * n * (n - 1.0) / 2.0)
}

/// `[lo, hi]` = `[lim_lo, lim_hi] ∩ [cur - d, cur + d]`, or the reachable point nearest the limits.
fn window(cur: f64, lim_lo: f64, lim_hi: f64, d: f64) -> (f64, f64) {
    let lo = lim_lo.max(cur - d);
    let hi = lim_hi.min(cur + d);
    if lo <= hi {
        (lo, hi)
    } else if cur + d < lim_lo {
        (cur + d, cur + d)
    } else {
        (cur - d, cur - d)
    }
}

/// Samples of `[lo, hi]` at `res` (or `max_n` evenly), end points and `cur` included, ascending.
fn axis_samples(lo: f64, hi: f64, cur: f64, res: f64, max_n: usize, out: &mut Vec<f64>) {
    out.clear();
    let span = hi - lo;
    let eps = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    if span.is_nan() {
        return;
    }
    if span <= eps {
        out.push(lo);
    } else {
        let mut steps = (span / res + 1e-9).floor();
        let mut step = res;
        if steps + 1.0 > max_n as f64 {
            steps = (max_n - 1) as f64;
            step = span / steps;
        }
        let n = steps as usize;
        for i in 0..=n {
            out.push(lo + i as f64 * step);
        }
        match out.last_mut() {
            Some(last) if hi - *last <= eps => *last = hi,
            _ => out.push(hi),
        }
    }
    if cur >= lo && cur <= hi {
        let pos = out.partition_point(|&s| s < cur - eps);
        let present = out.get(pos).is_some_and(|&s| (s - cur).abs() <= eps);
        if !present {
            out.insert(pos, cur);
        }
    }
}

/// Cheap squared-distance lookups in the distance field at world points.
struct FieldLookup<'a> {
    field: &'a DistanceField,
    ox: f64,
    oy: f64,
    cos: f64,
    sin: f64,
    inv_res: f64,
    res2: f64,
    width: usize,
    wf: f64,
    hf: f64,
}

impl<'a> FieldLookup<'a> {
    fn new(field: &'a DistanceField, grid: &OccupancyGrid) -> Self {
        let o = grid.origin();
        let (sin, cos) = o.yaw.sin_cos();
        let res = grid.resolution();
        Self {
            field,
            ox: o.x,
            oy: o.y,
            cos,
            sin,
            inv_res: 1.0 / res,
            res2: res * res,
            width: field.width() as usize,
            wf: field.width().min(grid.width()) as f64,
            hf: field.height().min(grid.height()) as f64,
        }
    }

    /// A world displacement in grid cell units (rotated into the grid frame).
    #[inline]
    fn rotate(&self, dx: f64, dy: f64) -> (f64, f64) {
        (
            (self.cos * dx + self.sin * dy) * self.inv_res,
            (-self.sin * dx + self.cos * dy) * self.inv_res,
        )
    }

    /// A world point in fractional cell units.
    #[inline]
    fn to_grid(&self, x: f64, y: f64) -> (f64, f64) {
        self.rotate(x - self.ox, y - self.oy)
    }

    /// Squared distance in cells^2 at a point in fractional cell units; `None` off the map.
    #[inline]
    fn squared_cells(&self, gx: f64, gy: f64) -> Option<f64> {
        if !(gx >= 0.0 && gy >= 0.0 && gx < self.wf && gy < self.hf) {
            return None;
        }
        let index = gy as usize * self.width + gx as usize;
        Some(self.field.squared_cells_at_index(index))
    }

    /// Squared distance (m^2) to the nearest known obstacle cell centre; `None` off the map.
    #[inline]
    fn squared(&self, x: f64, y: f64) -> Option<f64> {
        let (gx, gy) = self.to_grid(x, y);
        self.squared_cells(gx, gy).map(|d2| d2 * self.res2)
    }
}

/// What a rollout found.
struct Rollout {
    illegal: Option<IllegalReason>,
    end: Pose,
    clearance: f64,
    /// Margin to the (possibly escape-lowered) thresholds at the end pose.
    end_margin: f64,
}

/// Per-cycle constants of the rollouts.
struct RolloutCtx<'a> {
    lookup: FieldLookup<'a>,
    circles: &'a [Circle],
    circle_thr2: &'a [f64],
    /// Static threshold, squared, in cells^2.
    static_thr2_cells: f64,
    start: Pose,
    /// The start in fractional cell units.
    g0: (f64, f64),
    h: f64,
}

/// Unit-speed offsets of a constant-`omega` rollout from `theta0`: entry `k - 1` is
/// `h * sum_{i<k} (cos, sin)(theta0 + i omega h)` in world metres, then the same in grid cells,
/// so the pose after `k` steps at speed `v` is the start plus `v` times it (the same positions as
/// `k` calls of `integrate`). Shared by every `v` of the same `omega`, which removes the
/// step-to-step dependency chain and the world-to-grid transform from the rollouts.
fn unit_offsets(
    theta0: f64,
    omega: f64,
    h: f64,
    steps: usize,
    lookup: &FieldLookup,
    out: &mut Vec<[f64; 4]>,
) {
    out.clear();
    let (mut s, mut c) = theta0.sin_cos();
    let (sw, cw) = (omega * h).sin_cos();
    let (mut ux, mut uy) = (0.0, 0.0);
    for _ in 0..steps {
        ux += h * c;
        uy += h * s;
        let (gx, gy) = lookup.rotate(ux, uy);
        out.push([ux, uy, gx, gy]);
        let nc = c * cw - s * sw;
        s = s * cw + c * sw;
        c = nc;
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
        raw: CriticScores {
            velocity: 0.0,
            heading: 0.0,
            clearance: 0.0,
            path: 0.0,
        },
        score: 0.0,
    };
}

impl RolloutCtx<'_> {
    /// Rolls (v, omega) out along `unit` (see [`unit_offsets`]), stopping at the first
    /// violation; `circle_min2` is scratch.
    fn run(&self, v: f64, omega: f64, unit: &[[f64; 4]], circle_min2: &mut [f64]) -> Rollout {
        let (mut x, mut y) = (self.start.x, self.start.y);
        let mut min_static2 = f64::INFINITY;
        let mut last_static2 = f64::INFINITY;
        circle_min2.fill(f64::INFINITY);
        let mut illegal = None;
        let mut k_done = 0;
        for (k, &[ux, uy, gux, guy]) in unit.iter().enumerate() {
            x = self.start.x + v * ux;
            y = self.start.y + v * uy;
            k_done = k + 1;
            let gx = self.g0.0 + v * gux;
            let gy = self.g0.1 + v * guy;
            let Some(d2) = self.lookup.squared_cells(gx, gy) else {
                illegal = Some(IllegalReason::OffMap);
                break;
            };
            if d2 < self.static_thr2_cells {
                illegal = Some(IllegalReason::Obstacle);
                last_static2 = d2;
                min_static2 = d2;
                break;
            }
            if d2 < min_static2 {
                min_static2 = d2;
            }
            last_static2 = d2;
            let mut hit = false;
            for ((o, &thr2), m) in self
                .circles
                .iter()
                .zip(self.circle_thr2)
                .zip(circle_min2.iter_mut())
            {
                let (dx, dy) = (x - o.x, y - o.y);
                let c2 = dx * dx + dy * dy;
                if c2 < *m {
                    *m = c2;
                }
                if c2 < thr2 {
                    hit = true;
                }
            }
            if hit {
                illegal = Some(IllegalReason::DynamicObstacle);
                break;
            }
        }
        let end = Pose::new(
            x,
            y,
            normalize_angle(self.start.theta + omega * self.h * k_done as f64),
        );
        let res2 = self.lookup.res2;
        let mut clearance = (min_static2 * res2).sqrt();
        let mut end_margin = (last_static2 * res2).sqrt() - (self.static_thr2_cells * res2).sqrt();
        for ((o, &thr2), &m) in self
            .circles
            .iter()
            .zip(self.circle_thr2)
            .zip(circle_min2.iter())
        {
            clearance = clearance.min(m.sqrt() - circle_radius(o));
            if illegal.is_none() {
                let (dx, dy) = (x - o.x, y - o.y);
                end_margin = end_margin.min((dx * dx + dy * dy).sqrt() - thr2.sqrt());
            }
        }
        Rollout {
            illegal,
            end,
            clearance,
            end_margin: end_margin.max(0.0),
        }
    }
}

/// A circle's radius, sanitised (non-finite or negative radii count as 0).
#[inline]
fn circle_radius(c: &Circle) -> f64 {
    if c.radius.is_finite() {
        c.radius.max(0.0)
    } else {
        0.0
    }
}

impl LocalPlanner for Dwa {
    /// One DWA cycle (see the [module docs](self)). Non-finite state or goal components give a
    /// zero twist with `braking = true` and no samples.
    fn compute(&mut self, state: &RobotState, goal: (f64, f64), view: &LocalView) -> DwaOutput {
        self.evals.clear();
        self.best.clear();
        let mut out = DwaOutput {
            twist: Twist::ZERO,
            braking: true,
            admissible: 0,
            sampled: 0,
            illegal: IllegalCounts::default(),
            score: 0.0,
            clearance: 0.0,
            start_clearance: 0.0,
        };
        if !(state.pose.is_finite()
            && state.twist.is_finite()
            && goal.0.is_finite()
            && goal.1.is_finite())
        {
            return out;
        }
        let l = self.limits;
        let weights = self.config.weights;
        let ((vlo, vhi), (wlo, whi)) = self.window(state.twist);
        axis_samples(
            vlo,
            vhi,
            state.twist.v,
            l.v_res,
            l.max_v_n,
            &mut self.v_samples,
        );
        axis_samples(
            wlo,
            whi,
            state.twist.omega,
            l.w_res,
            l.max_w_n,
            &mut self.w_samples,
        );
        // Current clearances and this cycle's thresholds (escape rule).
        let lookup = FieldLookup::new(view.field, view.grid);
        let start = state.pose;
        let r = l.radius;
        let start_static2 = lookup.squared(start.x, start.y);
        let static_thr2 = (r * r).min(start_static2.unwrap_or(f64::INFINITY));
        let mut start_clearance = start_static2.unwrap_or(0.0).sqrt();
        self.circle_thr2.clear();
        for o in view.dynamic {
            let rad = circle_radius(o);
            let (dx, dy) = (start.x - o.x, start.y - o.y);
            let d2 = dx * dx + dy * dy;
            let reach = r + rad;
            let thr2 = if d2.is_nan() {
                f64::NEG_INFINITY
            } else {
                (reach * reach).min(d2)
            };
            self.circle_thr2.push(thr2);
            if d2.is_finite() {
                start_clearance = start_clearance.min(d2.sqrt() - rad);
            }
        }
        self.circle_min2.clear();
        self.circle_min2.resize(view.dynamic.len(), f64::INFINITY);
        out.start_clearance = start_clearance;

        let ctx = RolloutCtx {
            circles: view.dynamic,
            circle_thr2: &self.circle_thr2,
            static_thr2_cells: static_thr2 / lookup.res2,
            g0: lookup.to_grid(start.x, start.y),
            lookup,
            start,
            h: l.step_dt,
        };
        let horizon = l.step_dt * l.steps as f64;
        let path_on = weights.path != 0.0 && !view.path.is_empty();
        let mut sums = CriticScores::default();
        let nw = self.w_samples.len();
        self.evals
            .resize(self.v_samples.len() * nw, Evaluation::UNSCORED);
        for (iw, &omega) in self.w_samples.iter().enumerate() {
            unit_offsets(
                start.theta,
                omega,
                l.step_dt,
                l.steps,
                &ctx.lookup,
                &mut self.unit,
            );
            for (iv, &v) in self.v_samples.iter().enumerate() {
                let stop = stopping_distance(v, l.accel, l.dt);
                let ro = ctx.run(v, omega, &self.unit, &mut self.circle_min2);
                let free_distance = if ro.illegal.is_none() {
                    v.abs() * horizon + ro.end_margin
                } else {
                    0.0
                };
                let mut illegal = ro.illegal;
                if illegal.is_none()
                    && !(stop <= free_distance
                        && omega.abs() <= (2.0 * free_distance * l.yaw_accel).sqrt())
                {
                    illegal = Some(IllegalReason::CannotStop);
                }
                let raw = if illegal.is_none() {
                    let raw = CriticScores {
                        velocity: critics::velocity_score(v),
                        heading: critics::heading_score(ro.end, goal),
                        clearance: critics::clearance_score(ro.clearance, r, l.cap),
                        path: if path_on {
                            critics::path_score(ro.end.x, ro.end.y, view.path)
                        } else {
                            0.0
                        },
                    };
                    sums.add(&raw);
                    raw
                } else {
                    CriticScores::default()
                };
                match illegal {
                    Some(reason) => out.illegal.count(reason),
                    None => out.admissible += 1,
                }
                self.evals[iv * nw + iw] = Evaluation {
                    twist: Twist::new(v, omega),
                    illegal,
                    end: ro.end,
                    clearance: ro.clearance,
                    free_distance,
                    raw,
                    score: 0.0,
                };
            }
        }
        out.sampled = self.evals.len();

        // Normalise over the admissible samples, weight, pick the best (first on ties).
        let mut best: Option<usize> = None;
        let mut best_score = f64::NEG_INFINITY;
        for (i, e) in self.evals.iter_mut().enumerate() {
            if e.illegal.is_some() {
                continue;
            }
            let n = e.raw.normalised_by(&sums);
            let g = Critic::ALL
                .iter()
                .map(|&c| weights.get(c) * n.get(c))
                .sum::<f64>();
            e.score = g;
            if best.is_none() || g > best_score {
                best = Some(i);
                best_score = g;
            }
        }

        match best {
            None => {
                out.twist = self.brake(state.twist);
                out.braking = true;
                out.clearance = start_clearance;
            }
            Some(i) => {
                let e = self.evals[i];
                out.twist = e.twist;
                out.braking = false;
                out.score = best_score;
                out.clearance = e.clearance;
                // Re-roll the winner into the pose buffer.
                let (v, omega) = (e.twist.v, e.twist.omega);
                unit_offsets(
                    start.theta,
                    omega,
                    l.step_dt,
                    l.steps,
                    &ctx.lookup,
                    &mut self.unit,
                );
                self.best.push(start);
                for (k, &[ux, uy, _, _]) in self.unit.iter().enumerate() {
                    self.best.push(Pose::new(
                        start.x + v * ux,
                        start.y + v * uy,
                        normalize_angle(start.theta + omega * l.step_dt * (k + 1) as f64),
                    ));
                }
            }
        }
        out
    }

    fn last_best_rollout(&self) -> &[Pose] {
        &self.best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, CellState};
    use crate::local::integrate;
    use proptest::prelude::*;

    const EPS: f64 = 1e-9;

    /// A `w` x `h` grid at `res` with a full-height wall in column `wall_x` (if any).
    fn wall_grid(w: u32, h: u32, res: f64, wall_x: Option<u32>) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(w, h, res).unwrap();
        if let Some(x) = wall_x {
            for y in 0..h {
                g.set(Cell::new(x, y), CellState::Occupied);
            }
        }
        g
    }

    /// A 30 x 30 1 m map with a few blocks, like the paper's.
    fn cluttered() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(30, 30, 1.0).unwrap();
        for &(x0, y0, x1, y1) in &[
            (5, 5, 8, 9),
            (12, 18, 14, 27),
            (20, 3, 26, 5),
            (18, 12, 21, 14),
        ] {
            for x in x0..=x1 {
                for y in y0..=y1 {
                    g.set(Cell::new(x, y), CellState::Occupied);
                }
            }
        }
        g
    }

    fn clearance_at(field: &DistanceField, grid: &OccupancyGrid, x: f64, y: f64) -> f64 {
        FieldLookup::new(field, grid)
            .squared(x, y)
            .map_or(0.0, f64::sqrt)
    }

    #[test]
    fn table_8_window_has_3_by_21_samples() {
        let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let state = RobotState::new(Pose::new(15.0, 15.0, 0.0), Twist::new(1.0, 0.0));
        let out = dwa.compute(&state, (25.0, 15.0), &LocalView::new(&field, &grid));
        assert_eq!(out.sampled, 3 * 21);
        assert_eq!(out.admissible, 63);
        assert_eq!(dwa.rollout_steps(), 30);
        let vs: Vec<f64> = dwa.v_samples.clone();
        assert!(
            (vs[0] - 0.97).abs() < EPS && (vs[1] - 1.0).abs() < EPS && (vs[2] - 1.03).abs() < EPS
        );
        // Open space, goal straight ahead: keep the heading and speed up.
        assert!((out.twist.v - 1.03).abs() < EPS && out.twist.omega.abs() < EPS);
    }

    #[test]
    fn axis_samples_include_ends_and_current_and_respect_the_cap() {
        let mut out = Vec::new();
        axis_samples(0.0, 1.0, 0.55, 0.3, 100, &mut out);
        assert_eq!(out.len(), 6);
        for (a, b) in out.iter().zip([0.0, 0.3, 0.55, 0.6, 0.9, 1.0]) {
            assert!((a - b).abs() < EPS, "{out:?}");
        }
        axis_samples(-1.0, 1.0, 0.0, 1e-6, 20, &mut out);
        assert_eq!(out.len(), 21); // 20 evenly + the current velocity
        assert_eq!((out[0], out[20]), (-1.0, 1.0));
        assert!(out.windows(2).all(|w| w[0] < w[1]));
        axis_samples(0.5, 0.5, 0.5, 0.1, 10, &mut out);
        assert_eq!(out, vec![0.5]);
    }

    #[test]
    fn window_beyond_the_limits_is_the_nearest_reachable_velocity() {
        assert_eq!(window(5.0, 0.0, 3.0, 0.5), (4.5, 4.5));
        assert_eq!(window(-2.0, 0.0, 3.0, 0.5), (-1.5, -1.5));
        assert_eq!(window(2.9, 0.0, 3.0, 0.5), (2.4, 3.0));
    }

    #[test]
    fn stopping_distance_is_the_discrete_sum() {
        // 0.3 m/s^2 * 0.1 s = 0.03 m/s per cycle: from 0.09: 0.1 * (0.09 + 0.06 + 0.03).
        assert!((stopping_distance(0.09, 0.3, 0.1) - 0.018).abs() < 1e-12);
        assert_eq!(stopping_distance(0.0, 0.3, 0.1), 0.0);
        let v: f64 = 1.0;
        let continuous = v * v / (2.0 * 0.3);
        let d = stopping_distance(v, 0.3, 0.1);
        assert!(d >= continuous && d <= continuous + v * 0.1);
    }

    #[test]
    fn best_rollout_follows_integrate() {
        let grid = OccupancyGrid::new(40, 40, 0.5).unwrap();
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let state = RobotState::new(Pose::new(10.0, 10.0, 0.3), Twist::new(0.6, 0.1));
        let out = dwa.compute(&state, (2.0, 18.0), &LocalView::new(&field, &grid));
        let rollout = dwa.last_best_rollout();
        assert_eq!(rollout.len(), 31);
        let mut p = state.pose;
        for q in &rollout[1..] {
            p = integrate(p, out.twist, 0.1);
            assert!((p.x - q.x).abs() < 1e-9 && (p.y - q.y).abs() < 1e-9);
            assert!((p.theta - q.theta).abs() < 1e-9);
        }
    }

    #[test]
    fn nothing_admissible_in_front_of_a_wall_means_braking() {
        // 10 m x 4 m at 0.1 m, wall at x = 6.0..6.1 m; robot 1.05 m from the wall's cell centres.
        let grid = wall_grid(100, 40, 0.1, Some(60));
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let state = RobotState::new(Pose::new(5.0, 2.0, 0.0), Twist::new(1.5, 0.0));
        let out = dwa.compute(&state, (9.0, 2.0), &LocalView::new(&field, &grid));
        assert!(out.braking);
        assert_eq!(out.admissible, 0);
        assert_eq!(out.illegal.total(), out.sampled);
        assert!(out.illegal.obstacle > 0);
        assert!((out.twist.v - 1.47).abs() < EPS && out.twist.omega == 0.0);
        assert!(dwa.last_best_rollout().is_empty());
    }

    #[test]
    fn repeated_cycles_stop_short_of_the_wall() {
        // Open 10 m x 4 m room, wall at x = 6.0..6.1 m, goal behind it: the robot may wander in
        // front of the wall (the classic DWA local minimum) but never comes within R of it.
        let grid = wall_grid(100, 40, 0.1, Some(60));
        let field = DistanceField::new(&grid);
        let config = DwaConfig::default();
        let r = config.collision_radius;
        let mut dwa = Dwa::new(config).unwrap();
        let view = LocalView::new(&field, &grid);
        let mut state = RobotState::new(Pose::new(1.5, 2.0, 0.0), Twist::new(1.0, 0.0));
        for _ in 0..600 {
            let out = dwa.compute(&state, (9.0, 2.0), &view);
            let pose = integrate(state.pose, out.twist, 0.1);
            state = RobotState::new(pose, out.twist);
            let clear = clearance_at(&field, &grid, pose.x, pose.y);
            assert!(clear >= r, "came within {clear} m of the wall at {pose:?}");
            assert!(pose.x < 6.05 - r);
        }
    }

    #[test]
    fn dead_end_corridor_brings_the_robot_to_rest() {
        // A 1.6 m corridor (walls in rows 0 and 16 at 0.1 m) closed at x = 6 m; goal behind it.
        let mut grid = wall_grid(100, 17, 0.1, Some(60));
        for x in 0..100 {
            grid.set(Cell::new(x, 0), CellState::Occupied);
            grid.set(Cell::new(x, 16), CellState::Occupied);
        }
        let field = DistanceField::new(&grid);
        // Heading-dominated weights: the robot keeps facing the goal instead of turning back.
        let weights = DwaWeights::from_slice(&[0.1, 1.0, 0.1]).unwrap();
        let mut dwa = Dwa::new(DwaConfig {
            weights,
            ..DwaConfig::default()
        })
        .unwrap();
        let view = LocalView::new(&field, &grid);
        let mut state = RobotState::new(Pose::new(1.5, 0.85, 0.0), Twist::new(1.0, 0.0));
        let mut braked = false;
        for _ in 0..600 {
            let out = dwa.compute(&state, (9.0, 0.85), &view);
            braked |= out.braking;
            assert_eq!(out.braking, out.admissible == 0);
            let pose = integrate(state.pose, out.twist, 0.1);
            state = RobotState::new(pose, out.twist);
            assert!(
                clearance_at(&field, &grid, pose.x, pose.y) >= 0.65,
                "{pose:?}"
            );
        }
        assert!(state.pose.x < 6.05 - 0.65);
        assert!(
            state.twist.v.abs() < 0.031,
            "still moving at {}",
            state.twist.v
        );
        let _ = braked;
    }

    #[test]
    fn braking_from_speed_in_a_dead_end_keeps_the_margin() {
        // Fast toward the wall from far enough to stop at 0.3 m/s^2: V_a must slow it in time.
        let grid = wall_grid(200, 40, 0.1, Some(150));
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let view = LocalView::new(&field, &grid);
        let mut state = RobotState::new(Pose::new(1.0, 2.0, 0.0), Twist::new(1.8, 0.0));
        for _ in 0..800 {
            let out = dwa.compute(&state, (19.0, 2.0), &view);
            let pose = integrate(state.pose, out.twist, 0.1);
            state = RobotState::new(pose, out.twist);
            assert!(
                clearance_at(&field, &grid, pose.x, pose.y) >= 0.65,
                "{pose:?}"
            );
        }
    }

    #[test]
    fn heading_term_prefers_the_goal_direction() {
        let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let weights = DwaWeights {
            heading: 1.0,
            clearance: 0.0,
            velocity: 0.0,
            path: 0.0,
        };
        let mut dwa = Dwa::new(DwaConfig {
            weights,
            ..DwaConfig::default()
        })
        .unwrap();
        let view = LocalView::new(&field, &grid);
        let state = RobotState::new(Pose::new(15.0, 15.0, 0.0), Twist::new(0.5, 0.0));
        let left = dwa.compute(&state, (15.0, 25.0), &view);
        assert!((left.twist.omega.to_degrees() - 10.0).abs() < 1e-6);
        let right = dwa.compute(&state, (15.0, 5.0), &view);
        assert!((right.twist.omega.to_degrees() + 10.0).abs() < 1e-6);
        let ahead = dwa.compute(&state, (28.0, 15.0), &view);
        assert!(ahead.twist.omega.abs() < EPS);
    }

    #[test]
    fn path_term_pulls_toward_the_global_path() {
        let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let weights = DwaWeights {
            heading: 0.0,
            clearance: 0.0,
            velocity: 0.0,
            path: 1.0,
        };
        let mut dwa = Dwa::new(DwaConfig {
            weights,
            ..DwaConfig::default()
        })
        .unwrap();
        let path = [(10.0, 18.0), (25.0, 18.0)];
        let view = LocalView::new(&field, &grid).with_path(&path);
        let state = RobotState::new(Pose::new(10.0, 15.0, 0.0), Twist::new(1.0, 0.0));
        let out = dwa.compute(&state, (25.0, 15.0), &view);
        assert!(out.twist.omega > 0.0);
    }

    #[test]
    fn moving_obstacles_make_rollouts_illegal() {
        let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let circles = [Circle::new(13.0, 10.6, 0.5)];
        let view = LocalView::new(&field, &grid).with_dynamic(&circles);
        let state = RobotState::new(Pose::new(10.0, 10.0, 0.0), Twist::new(1.0, 0.0));
        let out = dwa.compute(&state, (20.0, 10.0), &view);
        assert!(out.illegal.dynamic_obstacle > 0);
        assert!(!out.braking);
        assert!(out.clearance >= 0.65);
        for e in dwa.last_evaluations() {
            if e.illegal.is_none() {
                assert!(e.clearance >= 0.65 - EPS);
            }
        }
    }

    #[test]
    fn leaving_the_map_is_illegal() {
        let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let state = RobotState::new(Pose::new(28.5, 15.0, 0.0), Twist::new(1.0, 0.0));
        let out = dwa.compute(&state, (40.0, 15.0), &LocalView::new(&field, &grid));
        assert!(out.illegal.off_map > 0);
    }

    #[test]
    fn escape_rule_lets_the_robot_back_off() {
        let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        // A moving obstacle has come within 0.3 m of the robot's margin, from behind.
        let circles = [Circle::new(9.5, 10.0, 0.3)];
        let view = LocalView::new(&field, &grid).with_dynamic(&circles);
        let state = RobotState::new(Pose::new(10.0, 10.0, 0.0), Twist::new(0.5, 0.0));
        let out = dwa.compute(&state, (20.0, 10.0), &view);
        assert!(out.start_clearance < 0.65);
        assert!(!out.braking && out.twist.v > 0.0);
    }

    #[test]
    fn non_finite_input_brakes_to_zero_without_samples() {
        let grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
        let field = DistanceField::new(&grid);
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let state = RobotState::new(Pose::new(f64::NAN, 1.0, 0.0), Twist::ZERO);
        let out = dwa.compute(&state, (1.0, 1.0), &LocalView::new(&field, &grid));
        assert!(out.braking && out.sampled == 0 && out.twist == Twist::ZERO);
    }

    #[test]
    fn deterministic() {
        let grid = cluttered();
        let field = DistanceField::new(&grid);
        let circles = [Circle::new(17.0, 20.0, 0.5)];
        let run = || {
            let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
            let view = LocalView::new(&field, &grid).with_dynamic(&circles);
            let mut state = RobotState::new(Pose::new(2.0, 28.0, -0.5), Twist::ZERO);
            let mut bits = Vec::new();
            for _ in 0..300 {
                let out = dwa.compute(&state, (27.0, 2.0), &view);
                let pose = integrate(state.pose, out.twist, 0.1);
                state = RobotState::new(pose, out.twist);
                bits.extend([pose.x, pose.y, pose.theta, out.score].map(f64::to_bits));
                bits.push(out.admissible as u64);
            }
            bits
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn validation_names_the_field() {
        let d = DwaConfig::default;
        let cases: Vec<(DwaConfig, &str)> = vec![
            (
                DwaConfig {
                    max_speed: 0.0,
                    ..d()
                },
                "max_speed",
            ),
            (
                DwaConfig {
                    min_speed: 5.0,
                    ..d()
                },
                "min_speed",
            ),
            (
                DwaConfig {
                    max_yaw_rate_deg: -1.0,
                    ..d()
                },
                "max_yaw_rate_deg",
            ),
            (
                DwaConfig {
                    max_accel: f64::NAN,
                    ..d()
                },
                "max_accel",
            ),
            (
                DwaConfig {
                    max_yaw_accel_deg: 0.0,
                    ..d()
                },
                "max_yaw_accel_deg",
            ),
            (
                DwaConfig {
                    speed_resolution: 0.0,
                    ..d()
                },
                "speed_resolution",
            ),
            (
                DwaConfig {
                    yaw_rate_resolution_deg: -0.1,
                    ..d()
                },
                "yaw_rate_resolution_deg",
            ),
            (
                DwaConfig {
                    predict_time: 0.0,
                    ..d()
                },
                "predict_time",
            ),
            (
                DwaConfig {
                    collision_radius: -0.1,
                    ..d()
                },
                "collision_radius",
            ),
            (
                DwaConfig {
                    control_period: f64::INFINITY,
                    ..d()
                },
                "control_period",
            ),
            (
                DwaConfig {
                    rollout_dt: 4.0,
                    ..d()
                },
                "rollout_dt",
            ),
            (
                DwaConfig {
                    rollout_dt: 1e-6,
                    ..d()
                },
                "rollout_dt",
            ),
            (
                DwaConfig {
                    clearance_cap: 0.0,
                    ..d()
                },
                "clearance_cap",
            ),
            (
                DwaConfig {
                    max_speed_samples: 1,
                    ..d()
                },
                "max_speed_samples",
            ),
            (
                DwaConfig {
                    max_yaw_rate_samples: 0,
                    ..d()
                },
                "max_yaw_rate_samples",
            ),
            (
                DwaConfig {
                    weights: DwaWeights {
                        heading: -1.0,
                        ..DwaWeights::default()
                    },
                    ..d()
                },
                "weights.heading",
            ),
        ];
        for (config, field) in cases {
            let err = Dwa::new(config).unwrap_err();
            match &err {
                ConfigError::Invalid { field: f, .. } => assert_eq!(*f, field),
                other => panic!("unexpected {other:?}"),
            }
            assert!(err.to_string().contains(field), "{err}");
        }
        assert!(DwaWeights::from_slice(&[0.1, f64::NAN, 0.2]).is_err());
        assert_eq!(
            DwaWeights::from_slice(&[0.1]).unwrap_err(),
            ConfigError::WeightCount { got: 1 }
        );
        let mut dwa = Dwa::new(d()).unwrap();
        assert!(dwa
            .set_weights(DwaWeights {
                path: -1.0,
                ..DwaWeights::default()
            })
            .is_err());
    }

    #[test]
    fn toml_round_trip_and_unknown_keys() {
        let config = DwaConfig {
            max_speed: 1.2,
            min_speed: -0.2,
            control_period: 0.05,
            max_speed_samples: 20,
            weights: DwaWeights::from_slice(&[0.3, 0.2, 0.5, 0.1]).unwrap(),
            ..DwaConfig::default()
        };
        let text = config.to_toml_string().unwrap();
        assert!(text.contains("[weights]"));
        assert_eq!(DwaConfig::from_toml_str(&text).unwrap(), config);
        assert_eq!(DwaConfig::from_toml_str("").unwrap(), DwaConfig::default());
        let err = DwaConfig::from_toml_str("[weights]\nheadin = 1.0\n").unwrap_err();
        assert!(err.to_string().contains("headin"), "{err}");
        let err = DwaConfig::from_toml_str("predict_time = -3.0\n").unwrap_err();
        assert!(err.to_string().contains("predict_time"), "{err}");
        let err = DwaConfig::from_toml_str("predict_time = \"long\"\n").unwrap_err();
        assert!(err.to_string().contains("predict_time"), "{err}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn commands_respect_velocity_and_acceleration_limits(
            x in 0.5f64..29.5, y in 0.5f64..29.5, theta in -3.2f64..3.2,
            v in 0.0f64..3.0, w_deg in -40.0f64..40.0,
            gx in 0.0f64..30.0, gy in 0.0f64..30.0,
            cx in 0.0f64..30.0, cy in 0.0f64..30.0,
        ) {
            let grid = cluttered();
            let field = DistanceField::new(&grid);
            let config = DwaConfig::default();
            let mut dwa = Dwa::new(config.clone()).unwrap();
            let circles = [Circle::new(cx, cy, 0.4)];
            let view = LocalView::new(&field, &grid).with_dynamic(&circles);
            let w = w_deg.to_radians();
            let mut state = RobotState::new(Pose::new(x, y, theta), Twist::new(v, w));
            let dv = config.max_accel * config.control_period + EPS;
            let dw = config.max_yaw_accel_deg.to_radians() * config.control_period + EPS;
            let w_max = config.max_yaw_rate_deg.to_radians() + EPS;
            for _ in 0..5 {
                let out = dwa.compute(&state, (gx, gy), &view);
                let t = out.twist;
                prop_assert!(t.v >= config.min_speed - EPS && t.v <= config.max_speed + EPS);
                prop_assert!(t.omega.abs() <= w_max);
                prop_assert!((t.v - state.twist.v).abs() <= dv, "{:?} -> {:?}", state.twist, t);
                prop_assert!((t.omega - state.twist.omega).abs() <= dw);
                prop_assert_eq!(out.admissible + out.illegal.total(), out.sampled);
                prop_assert_eq!(out.braking, out.admissible == 0);
                state = RobotState::new(integrate(state.pose, t, 0.1), t);
            }
        }
    }
}
