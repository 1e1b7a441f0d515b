//! Moving obstacles tracked from what the sensor sees: detections (discs) associated over time
//! into tracks, each with a velocity estimate, so the DWA can predict where they will be.
//!
//! The tracker never sees an obstacle's true path: only the discs seen in each cycle. Per cycle:
//! 1. **Associate.** Each track predicts its centre at the current time (constant velocity); the
//!    detection nearest to it within the gate (`gate_speed * dt + gate_margin`, and not already
//!    taken) is its new measurement. Pairs are taken greedily, nearest first, ties by index.
//! 2. **Update.** The measured velocity `(z - last) / (t - t_last)` is blended into the estimate
//!    with weight `alpha` (an alpha filter); the position is the measurement.
//! 3. **Birth and death.** Unmatched detections start tracks at zero velocity; tracks unseen for
//!    `max_age` seconds are dropped.
//!
//! ```
//! use fusionnav::local::Circle;
//! use fusionnav::nav::tracker::{Tracker, TrackerConfig};
//! let mut tracker = Tracker::new(TrackerConfig::default());
//! for k in 0..20 {
//!     let t = k as f64 * 0.1;
//!     tracker.update(t, &[Circle::new(5.0 + 0.8 * t, 3.0, 0.4)]);
//! }
//! let c = tracker.circles()[0];
//! assert!((c.vx - 0.8).abs() < 0.02 && c.vy.abs() < 1e-9);
//! ```

use crate::local::Circle;
use serde::{Deserialize, Serialize};

/// Tracker settings. Every field is optional in TOML.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackerConfig {
    /// Fastest obstacle speed the association allows, m/s. Default 2.0.
    pub gate_speed: f64,
    /// Extra association distance, m (sensor noise, a disc seen partly). Default 0.3.
    pub gate_margin: f64,
    /// Weight of a new velocity measurement in the estimate (0 < alpha <= 1). Default 0.5.
    pub alpha: f64,
    /// A track unseen this long (s) is dropped. Default 1.0.
    pub max_age: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        Self {
            gate_speed: 2.0,
            gate_margin: 0.3,
            alpha: 0.5,
            max_age: 1.0,
        }
    }
}

/// One tracked obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Track {
    circle: Circle,
    last_seen: f64,
    seen_in_cycle: bool,
    updates: u32,
}

/// The tracker (see the [module docs](self)).
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    config: TrackerConfig,
    tracks: Vec<Track>,
    out: Vec<Circle>,
    pairs: Vec<(f64, usize, usize)>,
    taken: Vec<bool>,
}

impl Tracker {
    /// An empty tracker.
    pub fn new(config: TrackerConfig) -> Self {
        Self {
            config,
            ..Self::default()
        }
    }

    /// Feeds the detections of time `t` (s); afterwards [`circles`](Self::circles) holds the
    /// tracks seen now, with their velocities.
    pub fn update(&mut self, t: f64, detections: &[Circle]) {
        let c = self.config;
        self.pairs.clear();
        for (ti, tr) in self.tracks.iter().enumerate() {
            let dt = (t - tr.last_seen).max(0.0);
            let (px, py) = tr.circle.at(dt);
            let gate = c.gate_speed * dt + c.gate_margin + tr.circle.radius;
            for (di, d) in detections.iter().enumerate() {
                let dist = (d.x - px).hypot(d.y - py);
                if dist <= gate {
                    self.pairs.push((dist, ti, di));
                }
            }
        }
        self.pairs
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        self.taken.clear();
        self.taken.resize(detections.len(), false);
        for tr in &mut self.tracks {
            tr.seen_in_cycle = false;
        }
        for &(_, ti, di) in &self.pairs {
            if self.taken[di] || self.tracks[ti].seen_in_cycle {
                continue;
            }
            self.taken[di] = true;
            let tr = &mut self.tracks[ti];
            let d = detections[di];
            let dt = t - tr.last_seen;
            if dt > 0.0 {
                let (mvx, mvy) = ((d.x - tr.circle.x) / dt, (d.y - tr.circle.y) / dt);
                let a = if tr.updates == 0 { 1.0 } else { c.alpha };
                tr.circle.vx += a * (mvx - tr.circle.vx);
                tr.circle.vy += a * (mvy - tr.circle.vy);
                tr.updates += 1;
            }
            tr.circle.x = d.x;
            tr.circle.y = d.y;
            tr.circle.radius = d.radius;
            tr.last_seen = t;
            tr.seen_in_cycle = true;
        }
        for (di, d) in detections.iter().enumerate() {
            if !self.taken[di] {
                self.tracks.push(Track {
                    circle: Circle::new(d.x, d.y, d.radius),
                    last_seen: t,
                    seen_in_cycle: true,
                    updates: 0,
                });
            }
        }
        self.tracks.retain(|tr| t - tr.last_seen <= c.max_age);
        self.out.clear();
        self.out.extend(
            self.tracks
                .iter()
                .filter(|tr| tr.seen_in_cycle)
                .map(|tr| tr.circle),
        );
    }

    /// The obstacles seen in the last update, with their estimated velocities.
    pub fn circles(&self) -> &[Circle] {
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_crossing_obstacles_keep_their_own_velocities() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        for k in 0..30 {
            let t = k as f64 * 0.1;
            let a = Circle::new(2.0 + t, 5.0, 0.3);
            let b = Circle::new(5.0, 2.0 + 0.5 * t, 0.3);
            tracker.update(t, &[b, a]);
        }
        let cs = tracker.circles();
        assert_eq!(cs.len(), 2);
        let fast = cs.iter().find(|c| c.vx > 0.5).unwrap();
        let slow = cs.iter().find(|c| c.vy > 0.3).unwrap();
        assert!((fast.vx - 1.0).abs() < 1e-6 && fast.vy.abs() < 1e-6);
        assert!((slow.vy - 0.5).abs() < 1e-6 && slow.vx.abs() < 1e-6);
    }

    #[test]
    fn a_standing_obstacle_has_no_velocity_and_lost_tracks_die() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        tracker.update(0.0, &[Circle::new(1.0, 1.0, 0.5)]);
        tracker.update(0.1, &[Circle::new(1.0, 1.0, 0.5)]);
        assert_eq!(tracker.circles()[0].vx, 0.0);
        tracker.update(0.2, &[]);
        assert!(tracker.circles().is_empty());
        tracker.update(2.0, &[Circle::new(9.0, 9.0, 0.5)]);
        assert_eq!(tracker.circles().len(), 1);
        assert_eq!(tracker.tracks.len(), 1);
    }
}
