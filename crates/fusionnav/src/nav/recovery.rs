//! Recovery behaviours, run as Nav2's default behaviour tree runs them: a progress checker; when
//! it fails, clear what the robot has marked and replan, then in turn rotate in place, back up
//! (only when `min_speed < 0` allows it) and wait, each bounded in time, at most
//! `number_of_retries` recoveries per episode; after that the navigator gives up, saying why.
//!
//! **Progress checker** (Nav2's `SimpleProgressChecker`): the robot makes progress when it has
//! moved `required_movement_radius` from where the check last started, or come that much closer
//! to the goal than ever before; otherwise, after `movement_time_allowance` seconds, the check
//! fails and the next recovery starts. While a recovery runs, the check is paused.
//!
//! | behaviour | what it commands | ends |
//! |---|---|---|
//! | clear + replan | nothing (one cycle): tracked moving obstacles are forgotten and the global path is planned again from the robot's cell | at once |
//! | spin | `v = 0`, `omega` toward the remaining path (or counter-clockwise), ramped at the yaw acceleration | after `spin_dist_deg` of turning or `spin_time` s |
//! | back up | `v = backup_speed < 0` straight back, while the known map behind stays clear | after `backup_dist` m or `backup_time` s |
//! | wait | `v = omega = 0` | after `wait_duration` s |
//! | wait for mover | nothing: the local planner drives on, predicting the mover, and waits for it on its own | at once |
//!
//! A blind behaviour (spin, back up, wait) near a tracked moving obstacle turns or holds the
//! robot without watching it; there the navigator runs *wait for mover* instead, which only
//! restarts the progress check and counts a try.
//!
//! Every recovery is recorded as a [`NavEvent`] with its time, place and reason.
//!
//! ```
//! use fusionnav::nav::recovery::{Behaviour, ProgressChecker, RecoveryConfig};
//! let c = RecoveryConfig::default();
//! let mut check = ProgressChecker::default();
//! check.reset(0.0, (0.0, 0.0), 10.0);
//! assert!(!check.failed(5.0, (0.1, 0.0), 10.0, &c));
//! assert!(check.failed(10.5, (0.1, 0.0), 10.0, &c)); // 10 s without 0.5 m of movement
//! assert_eq!(Behaviour::Spin.name(), "spin");
//! ```

use serde::{Deserialize, Serialize};

/// Recovery settings, the `[navigator.recovery]` table. Every field is optional in TOML.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecoveryConfig {
    /// Movement (m) that counts as progress (Nav2 `required_movement_radius`). Default 0.5.
    pub required_movement_radius: f64,
    /// Time (s) without progress before a recovery starts (Nav2 `movement_time_allowance`).
    /// Default 10.
    pub movement_time_allowance: f64,
    /// Most recoveries in an episode before the navigator gives up (Nav2's recovery node
    /// `number_of_retries`). Default 12, twice Nav2's 6: a robot waiting at a door into a
    /// patrol's lane gets through more often when it goes on trying (README, session 17).
    pub number_of_retries: usize,
    /// Turn of the spin recovery, deg (Nav2 Spin `spin_dist`, 1.57 rad). Default 90.
    pub spin_dist_deg: f64,
    /// Longest spin, s. Default 10.
    pub spin_time: f64,
    /// Distance of the back-up recovery, m (Nav2 BackUp `backup_dist`). Default 0.3.
    pub backup_dist: f64,
    /// Speed of the back-up recovery, m/s (negative; clamped to `min_speed`; Nav2 BackUp
    /// `backup_speed`). Default -0.1.
    pub backup_speed: f64,
    /// Longest back-up, s. Default 10.
    pub backup_time: f64,
    /// Duration of the wait recovery, s (Nav2 Wait `wait_duration`). Default 5.
    pub wait_duration: f64,
}

impl Default for RecoveryConfig {
    fn default() -> Self {
        Self {
            required_movement_radius: 0.5,
            movement_time_allowance: 10.0,
            number_of_retries: 12,
            spin_dist_deg: 90.0,
            spin_time: 10.0,
            backup_dist: 0.3,
            backup_speed: -0.1,
            backup_time: 10.0,
            wait_duration: 5.0,
        }
    }
}

impl RecoveryConfig {
    /// Checks the fields; the error names the first one at fault.
    pub fn validate(&self) -> Result<(), (&'static str, f64)> {
        for (field, v) in [
            (
                "recovery.required_movement_radius",
                self.required_movement_radius,
            ),
            (
                "recovery.movement_time_allowance",
                self.movement_time_allowance,
            ),
            ("recovery.spin_dist_deg", self.spin_dist_deg),
            ("recovery.spin_time", self.spin_time),
            ("recovery.backup_dist", self.backup_dist),
            ("recovery.backup_time", self.backup_time),
            ("recovery.wait_duration", self.wait_duration),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err((field, v));
            }
        }
        if !(self.backup_speed.is_finite() && self.backup_speed < 0.0) {
            return Err(("recovery.backup_speed", self.backup_speed));
        }
        Ok(())
    }
}

/// A recovery behaviour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Behaviour {
    /// Forget the tracked moving obstacles and plan the global path again.
    ClearAndReplan,
    /// Rotate in place.
    Spin,
    /// Drive straight back.
    BackUp,
    /// Stand still.
    Wait,
    /// Leave the command to the local planner, which predicts the moving obstacle in the way
    /// and waits for it; only the progress check restarts. What runs instead of a blind
    /// behaviour near a mover.
    WaitForMover,
}

impl Behaviour {
    /// The round-robin order after the first clear + replan.
    pub const CYCLE: [Behaviour; 4] = [
        Behaviour::ClearAndReplan,
        Behaviour::Spin,
        Behaviour::BackUp,
        Behaviour::Wait,
    ];

    /// Name as in traces and reports.
    pub fn name(self) -> &'static str {
        match self {
            Behaviour::ClearAndReplan => "clear-and-replan",
            Behaviour::Spin => "spin",
            Behaviour::BackUp => "back-up",
            Behaviour::Wait => "wait",
            Behaviour::WaitForMover => "wait-for-mover",
        }
    }
}

/// Something the navigator did that the trace should show.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NavEvent {
    /// Simulated time, s.
    pub time: f64,
    /// Where the robot was (world metres).
    pub at: (f64, f64),
    /// What happened: a [`Behaviour::name`], or `gave-up`.
    pub kind: String,
    /// Why.
    pub reason: String,
}

/// The progress checker (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProgressChecker {
    since: f64,
    anchor: (f64, f64),
    best_goal: f64,
}

impl ProgressChecker {
    /// Starts a new check at time `t` from `pos`, `goal_dist` m from the goal.
    pub fn reset(&mut self, t: f64, pos: (f64, f64), goal_dist: f64) {
        self.since = t;
        self.anchor = pos;
        self.best_goal = goal_dist;
    }

    /// Whether the check has failed at time `t`; progress restarts it.
    pub fn failed(&mut self, t: f64, pos: (f64, f64), goal_dist: f64, c: &RecoveryConfig) -> bool {
        let r = c.required_movement_radius;
        let moved = (pos.0 - self.anchor.0).hypot(pos.1 - self.anchor.1) >= r;
        if moved || goal_dist <= self.best_goal - r {
            self.reset(t, pos, goal_dist.min(self.best_goal));
            return false;
        }
        t - self.since >= c.movement_time_allowance
    }

    /// Seconds since the last progress.
    pub fn stalled_for(&self, t: f64) -> f64 {
        t - self.since
    }
}

/// A recovery in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Active {
    /// Which one.
    pub behaviour: Behaviour,
    /// When it started, s.
    pub started: f64,
    /// Where it started.
    pub from: (f64, f64),
    /// Heading when it started (rad), for the spin.
    pub heading: f64,
    /// Turned so far (rad), for the spin.
    pub turned: f64,
    /// Direction of the spin (+1 counter-clockwise).
    pub direction: f64,
}

/// The recovery state of an episode: the progress check, the recovery running, what has fired.
#[derive(Clone, Debug, Default)]
pub struct Recovery {
    /// The progress checker.
    pub checker: ProgressChecker,
    /// The recovery running, if any.
    pub active: Option<Active>,
    /// Recoveries started so far.
    pub fired: usize,
    /// Set when the navigator has given up, with the reason.
    pub gave_up: Option<String>,
}

impl Recovery {
    /// The behaviour to run for the `n`-th recovery (0-based), skipping back-up when the robot
    /// cannot reverse.
    pub fn behaviour_for(n: usize, can_reverse: bool) -> Behaviour {
        let cycle: Vec<Behaviour> = Behaviour::CYCLE
            .into_iter()
            .filter(|&b| can_reverse || b != Behaviour::BackUp)
            .collect();
        cycle[n % cycle.len()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn behaviours_rotate_and_skip_back_up_without_reverse() {
        let order: Vec<_> = (0..5).map(|n| Recovery::behaviour_for(n, false)).collect();
        assert_eq!(
            order,
            [
                Behaviour::ClearAndReplan,
                Behaviour::Spin,
                Behaviour::Wait,
                Behaviour::ClearAndReplan,
                Behaviour::Spin
            ]
        );
        assert_eq!(Recovery::behaviour_for(2, true), Behaviour::BackUp);
    }

    #[test]
    fn coming_closer_to_the_goal_is_progress() {
        let c = RecoveryConfig::default();
        let mut p = ProgressChecker::default();
        p.reset(0.0, (0.0, 0.0), 10.0);
        assert!(!p.failed(9.0, (0.0, 0.0), 9.4, &c));
        assert!(!p.failed(18.0, (0.0, 0.0), 9.4, &c));
        assert!(p.failed(19.5, (0.0, 0.0), 9.4, &c));
        assert!(RecoveryConfig::default().validate().is_ok());
        let bad = RecoveryConfig {
            backup_speed: 0.1,
            ..RecoveryConfig::default()
        };
        assert_eq!(bad.validate().unwrap_err().0, "recovery.backup_speed");
    }
}
