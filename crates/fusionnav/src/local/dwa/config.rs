//! The DWA's settings and weights, read from TOML and checked field by field.

use super::super::critics::{CriticKind, CRITIC_COUNT};
use crate::config::InvalidField;
use serde::{Deserialize, Serialize};

/// The weights of the scoring terms: one per critic, in the order of the critic list
/// ([`CriticKind::ALL`]), and the GA's genome (section 3.2).
///
/// The defaults are the hand weights of the MATLAB DWA code this paper family uses
/// (`evalParam = [heading 0.05, dist 0.2, velocity 0.1]`), with the path and time-to-collision
/// terms off. The paper's own GA searches `[alpha, beta, gamma]` in `[0, 1]^3`: the first three
/// entries of the critic-aligned vector.
///
/// ```
/// use fusionnav::local::DwaWeights;
/// let w = DwaWeights::from_slice(&[0.1, 0.05, 0.2]).unwrap(); // [alpha, beta, gamma] of eq. 11
/// assert_eq!(w, DwaWeights::default());
/// assert_eq!(w.to_vec(), vec![0.1, 0.05, 0.2]);
/// assert_eq!(w.to_critic_vector(), [0.1, 0.05, 0.2, 0.0, 0.0]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DwaWeights {
    /// beta of eq. 11, weight of [`CriticKind::Heading`]. Default 0.05 (MATLAB DWA code).
    pub heading: f64,
    /// gamma of eq. 11, weight of [`CriticKind::Clearance`] (the `dist` term). Default 0.2
    /// (MATLAB DWA code).
    pub clearance: f64,
    /// alpha of eq. 11, weight of [`CriticKind::Velocity`]. Default 0.1 (MATLAB DWA code).
    pub velocity: f64,
    /// Weight of [`CriticKind::Path`], the global-path guidance term of M-A*-DWA. Default 0
    /// (absent from eq. 11).
    pub path: f64,
    /// Weight of [`CriticKind::TimeToCollision`], the predicted time before a moving obstacle
    /// comes close. Default 0 (absent from eq. 11).
    pub time_to_collision: f64,
}

impl Default for DwaWeights {
    fn default() -> Self {
        Self {
            heading: 0.05,
            clearance: 0.2,
            velocity: 0.1,
            path: 0.0,
            time_to_collision: 0.0,
        }
    }
}

impl DwaWeights {
    /// Number of genes in the paper's genome `[alpha, beta, gamma]`.
    pub const GENOME_LEN: usize = 3;

    /// The classic three weights with the other terms off.
    pub const fn classic(velocity: f64, heading: f64, clearance: f64) -> Self {
        Self {
            heading,
            clearance,
            velocity,
            path: 0.0,
            time_to_collision: 0.0,
        }
    }

    /// `[alpha (velocity), beta (heading), gamma (clearance)]`, the order of eq. 11 and of the
    /// paper's GA decision vector.
    pub fn to_vec(&self) -> Vec<f64> {
        vec![self.velocity, self.heading, self.clearance]
    }

    /// `[alpha, beta, gamma, path]`.
    pub fn to_vec_with_path(&self) -> Vec<f64> {
        vec![self.velocity, self.heading, self.clearance, self.path]
    }

    /// One weight per critic, in the order of [`CriticKind::ALL`].
    pub fn to_critic_vector(&self) -> [f64; CRITIC_COUNT] {
        CriticKind::ALL.map(|c| self.get(c))
    }

    /// Weights from a prefix of the critic-aligned vector: `[alpha, beta, gamma]`, plus `path`,
    /// plus `time_to_collision` (missing ones 0); every weight must be finite and non-negative.
    ///
    /// ```
    /// use fusionnav::local::DwaWeights;
    /// assert!(DwaWeights::from_slice(&[1.0, 2.0]).is_err());
    /// assert_eq!(DwaWeights::from_slice(&[1.0, 2.0, 3.0, 4.0]).unwrap().path, 4.0);
    /// let w = DwaWeights::from_slice(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
    /// assert_eq!(w.to_critic_vector(), [1.0, 2.0, 3.0, 4.0, 5.0]);
    /// ```
    pub fn from_slice(genes: &[f64]) -> Result<Self, ConfigError> {
        if !(Self::GENOME_LEN..=CRITIC_COUNT).contains(&genes.len()) {
            return Err(ConfigError::WeightCount { got: genes.len() });
        }
        let g = |i: usize| genes.get(i).copied().unwrap_or(0.0);
        let w = Self {
            velocity: g(0),
            heading: g(1),
            clearance: g(2),
            path: g(3),
            time_to_collision: g(4),
        };
        w.validate()?;
        Ok(w)
    }

    /// The weight of one critic.
    pub fn get(&self, critic: CriticKind) -> f64 {
        match critic {
            CriticKind::Velocity => self.velocity,
            CriticKind::Heading => self.heading,
            CriticKind::Clearance => self.clearance,
            CriticKind::Path => self.path,
            CriticKind::TimeToCollision => self.time_to_collision,
        }
    }

    /// Checks that every weight is finite and non-negative.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (field, value) in [
            ("weights.heading", self.heading),
            ("weights.clearance", self.clearance),
            ("weights.velocity", self.velocity),
            ("weights.path", self.path),
            ("weights.time_to_collision", self.time_to_collision),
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
    /// Collision radius against moving obstacles' discs, m: a rollout whose centre comes closer
    /// than this to a mover's disc (at its predicted place) collides. Default `None`: the
    /// `collision_radius` (the paper's one radius). The robust profile derives it
    /// ([`robot`](crate::nav::robot)) as the robot's radius plus one local cell when it derives
    /// `collision_radius` too, else as `max(r, collision_radius - obstacle_inset)`: a mover is a
    /// true disc whose distance is exact, not a shrunk cell read from the distance field, so
    /// neither the inset added back for the cells nor the field's cell-centre term is kept from
    /// it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moving_collision_radius: Option<f64>,
    /// Control period Δt of eq. 8 (how long one command is held), s. Default 0.1. The paper
    /// gives none; the MATLAB DWA code this paper family builds on runs `dt = 0.1` s, and 10 Hz is
    /// also the usual rate of DWA controllers on ROS robots. With Table 8 it makes the window
    /// ±0.03 m/s (one Δv) by ±10 deg/s (ten Δω).
    pub control_period: f64,
    /// Time step inside the rollouts, s. Default 0.1 (= the control period, as in the MATLAB code:
    /// 30 steps over the 3 s horizon).
    pub rollout_dt: f64,
    /// Cap on the clearance margin scored by [`CriticKind::Clearance`], m: beyond it an obstacle no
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
            moving_collision_radius: None,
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
    /// The collision radius against moving obstacles: `moving_collision_radius`, or else
    /// `collision_radius`.
    ///
    /// ```
    /// use fusionnav::local::DwaConfig;
    /// let c = DwaConfig::default();
    /// assert_eq!(c.mover_radius(), c.collision_radius);
    /// let m = DwaConfig { moving_collision_radius: Some(0.2), ..c };
    /// assert_eq!(m.mover_radius(), 0.2);
    /// ```
    pub fn mover_radius(&self) -> f64 {
        self.moving_collision_radius
            .unwrap_or(self.collision_radius)
    }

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
        if let Some(r) = self.moving_collision_radius {
            if !(r.is_finite() && r >= 0.0) {
                return Err(ConfigError::invalid(
                    "moving_collision_radius",
                    r,
                    "must be finite and non-negative",
                ));
            }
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
    /// A field has a value outside its allowed range (named as in TOML; `weights.heading` for
    /// nested ones).
    #[error("DWA setting {0}")]
    Invalid(InvalidField),
    /// A weight vector with neither 3 nor 4 entries.
    #[error(
        "DWA weight vector has {got} entries; expected 3 ([alpha, beta, gamma]), 4 (plus path) or 5 (plus time_to_collision)"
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
        ConfigError::Invalid(InvalidField::new(field, value, reason))
    }
}
