//! Moving obstacles tracked from what the sensor sees: detections (discs) associated over time
//! into tracks, each with a velocity estimate, so the DWA can predict where they will be.
//!
//! The tracker never sees an obstacle's true path: only the discs seen in each cycle. Per cycle:
//! 1. **Associate.** Each track predicts its centre at the current time (constant velocity); the
//!    detection nearest to it within the gate (`gate_speed * dt + gate_margin`, and not already
//!    taken) is its new measurement. Pairs are taken greedily, nearest first, ties by index.
//! 2. **Update.** The measured velocity `(z - last) / (t - t_last)` is blended into the estimate
//!    with weight `alpha` (an alpha filter); the position is the measurement.
//! 3. **Birth and death.** Unmatched detections start tracks at zero velocity; a track unseen
//!    (hidden behind a wall, say) walks on at its velocity for up to `max_age` seconds, then it
//!    is dropped.
//! 4. **Patrols.** Each track keeps the box of the centres it was seen at. Once its heading
//!    (while faster than `turn_speed`) has turned back (by more than 120 degrees), it is a
//!    patrol: its circle carries [`Circle::turn_back`], the distance ahead to the far side of
//!    that box, so the DWA expects it to turn back there as it did before (see
//!    [`Circle::squared_distance_at`]) instead of walking on at constant velocity. A lost
//!    patrol's box is remembered for `patrol_memory` seconds and passed to a new track born
//!    inside it (the obstacle came back into sight). With [`TrackerConfig::coast`], lost
//!    walkers are remembered too, and a lost patrol is still predicted out of sight.
//! 5. **Turns.** In a turn the filtered velocity passes through zero. A track that may turn
//!    back and walked less than `max_age` seconds ago keeps its walking speed along its last
//!    heading meanwhile, so a patrol coming back from the end of its lane is never taken for
//!    a standing obstacle.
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

use super::crossing::{Mover, Patrol};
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
    /// Speed (m/s) above which a track's heading counts for telling a patrol's turn back.
    /// Default 0.1.
    pub turn_speed: f64,
    /// How long (s) a lost patrol's box is kept for a new track born inside it. Default 30.
    pub patrol_memory: f64,
    /// The detections come with their velocities and turn-back distances already (an external
    /// tracker, or the simulator's ground truth with `[sim] exact_movers`): they are passed on
    /// as they are, without association, filtering or patrol boxes. Default false.
    pub external: bool,
    /// Lost moving tracks coast: a walker that comes back into sight on its line keeps its
    /// heading, box and walking speed (so one that comes back the other way is a patrol), and a
    /// patrol lost from sight is still predicted walking its box for one walk there and back
    /// ([`Patrol::circle_at`]). Default false: on the development sets astar-ga-dwa reached
    /// fewer goals with it (220 -> 217 of 248, and 226 -> 218 once movers were kept their own
    /// collision radius; README, "coasting tracks").
    pub coast: bool,
    /// How far ahead (m) a walker never seen turning back may still turn back: its circle
    /// carries this as [`Circle::turn_back`], so the DWA's rollouts keep clear of everywhere on
    /// its line it may be by then, walked on or come back ([`Circle::squared_distance_at`]).
    /// Default `0`: it may turn back at any moment, the right model when the robot passes
    /// behind it (the default since session 16, with the silhouette sensor; README, "walkers
    /// that may turn back"). `inf`: it walks on at constant velocity.
    pub walker_turn_back: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        Self {
            gate_speed: 2.0,
            gate_margin: 0.3,
            alpha: 0.5,
            max_age: 1.0,
            turn_speed: 0.1,
            patrol_memory: 30.0,
            external: false,
            coast: false,
            walker_turn_back: 0.0,
        }
    }
}

impl TrackerConfig {
    /// Checks the fields; the error names the first one at fault (dotted as in a scenario's
    /// `[navigator]` table), its value and what it must be.
    ///
    /// ```
    /// use fusionnav::nav::tracker::TrackerConfig;
    /// assert!(TrackerConfig::default().validate().is_ok());
    /// let c = TrackerConfig { alpha: 1.5, ..TrackerConfig::default() };
    /// assert_eq!(c.validate().unwrap_err().0, "tracker.alpha");
    /// ```
    pub fn validate(&self) -> Result<(), (&'static str, f64, &'static str)> {
        for (field, v) in [
            ("tracker.gate_speed", self.gate_speed),
            ("tracker.max_age", self.max_age),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err((field, v, "must be a positive finite number"));
            }
        }
        for (field, v) in [
            ("tracker.gate_margin", self.gate_margin),
            ("tracker.patrol_memory", self.patrol_memory),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err((field, v, "must be a finite number >= 0"));
            }
        }
        // Infinite: a walker walks on at constant velocity.
        if self.walker_turn_back.is_nan() || self.walker_turn_back < 0.0 {
            return Err((
                "tracker.walker_turn_back",
                self.walker_turn_back,
                "must be a number >= 0 (m; inf: walkers walk on)",
            ));
        }
        // Infinite: no heading ever counts, so no patrol is told (patrol detection off).
        if self.turn_speed.is_nan() || self.turn_speed < 0.0 {
            return Err((
                "tracker.turn_speed",
                self.turn_speed,
                "must be a number >= 0 (m/s; inf turns patrol detection off)",
            ));
        }
        if !(self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(("tracker.alpha", self.alpha, "must be in (0, 1]"));
        }
        Ok(())
    }
}

/// One tracked obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Track {
    circle: Circle,
    last_seen: f64,
    seen_in_cycle: bool,
    updates: u32,
    /// Box of the centres seen: (min x, min y), (max x, max y).
    lo: (f64, f64),
    hi: (f64, f64),
    /// Unit heading of the last update faster than `turn_speed`.
    heading: Option<(f64, f64)>,
    /// The heading has turned back at least once: a patrol.
    patrol: bool,
    /// Its walking speed: the speed estimate outside its turns (m/s).
    cruise: f64,
    /// Time (s) of its last update faster than `turn_speed`.
    walked_at: f64,
}

impl Track {
    fn born(d: &Circle, t: f64) -> Self {
        Self {
            circle: Circle::new(d.x, d.y, d.radius),
            last_seen: t,
            seen_in_cycle: true,
            updates: 0,
            lo: (d.x, d.y),
            hi: (d.x, d.y),
            heading: None,
            patrol: false,
            cruise: 0.0,
            walked_at: f64::NEG_INFINITY,
        }
    }

    /// The patrol this track is, walking along the diagonal of its box that its heading runs
    /// along; `None` unless it is a patrol.
    fn as_patrol(&self) -> Option<Patrol> {
        let h = self.heading.filter(|_| self.patrol && self.cruise > 0.0)?;
        let (a, b) = if h.0 * h.1 >= 0.0 {
            (self.lo, self.hi)
        } else {
            ((self.lo.0, self.hi.1), (self.hi.0, self.lo.1))
        };
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        let c = self.circle;
        let at = if len > 1e-9 {
            (((c.x - a.0) * dx + (c.y - a.1) * dy) / len).clamp(0.0, len)
        } else {
            0.0
        };
        Some(Patrol {
            a,
            b,
            at,
            toward_b: h.0 * dx + h.1 * dy >= 0.0,
            speed: self.cruise,
            radius: c.radius,
        })
    }

    /// The circle as the DWA gets it at time `t`: with the distance to the far side of the box
    /// along its velocity (the support of the box in that direction), when it is a patrol; with
    /// `walker_turn_back`, when it walks and has not been seen turning.
    ///
    /// A track that may turn back (a patrol, or a walker with a finite `walker_turn_back`) and
    /// walked within the last `max_age` seconds keeps its walking speed along its last heading
    /// while its estimate is slower: in a turn the filtered velocity passes through zero, and a
    /// patrol at the end of its lane would otherwise look like a standing obstacle for the
    /// cycles in which it comes back (the swept prediction of [`Circle::squared_distance_at`]
    /// then covers both ways).
    fn output(&self, t: f64, c: &TrackerConfig) -> Circle {
        let mut circle = self.circle;
        let may_turn = self.patrol || c.walker_turn_back.is_finite();
        let mut speed = circle.vx.hypot(circle.vy);
        if let Some(h) = self
            .heading
            .filter(|_| may_turn && speed < self.cruise && t - self.walked_at <= c.max_age)
        {
            (circle.vx, circle.vy) = (h.0 * self.cruise, h.1 * self.cruise);
            speed = self.cruise;
        }
        if speed <= c.turn_speed {
            return circle;
        }
        if !self.patrol {
            return if c.walker_turn_back.is_finite() {
                circle.with_turn_back(c.walker_turn_back)
            } else {
                circle
            };
        }
        let (ux, uy) = (circle.vx / speed, circle.vy / speed);
        let ahead = [self.lo.0, self.hi.0]
            .into_iter()
            .flat_map(|x| [self.lo.1, self.hi.1].map(|y| (x - circle.x) * ux + (y - circle.y) * uy))
            .fold(0.0, f64::max);
        circle.with_turn_back(ahead)
    }

    /// [`output`](Self::output) at time `t`: a track not seen in this cycle (for at most
    /// `max_age`) walks on from where it was last seen at its estimated velocity, and its
    /// turn-back distance shrinks by what it has walked since.
    fn output_at(&self, t: f64, config: &TrackerConfig) -> Circle {
        let c = self.output(t, config);
        if self.seen_in_cycle {
            return c;
        }
        let since = (t - self.last_seen).max(0.0);
        let (x, y) = c.at(since);
        let walked = c.vx.hypot(c.vy) * since;
        Circle {
            x,
            y,
            turn_back: c.turn_back.map(|d| (d - walked).max(0.0)),
            ..c
        }
    }
}

/// A lost moving track, kept for `patrol_memory` seconds for a new track born where it may have
/// walked to since: the same obstacle back in sight, which keeps its box, heading and walking
/// speed (so a patrol stays one, and a walker that comes back the other way becomes one).
#[derive(Clone, Copy, Debug, PartialEq)]
struct LostTrack {
    lo: (f64, f64),
    hi: (f64, f64),
    /// Where it was last seen, and when.
    at: (f64, f64),
    lost_at: f64,
    heading: Option<(f64, f64)>,
    patrol: bool,
    cruise: f64,
    until: f64,
    /// A patrol's walk as it was when lost: predicted on, out of sight, for one walk there and
    /// back (a coasting track).
    walk: Option<Patrol>,
}

impl LostTrack {
    /// Whether detection `d` at time `t` may be this obstacle: inside a patrol's box, or on a
    /// walker's line within the distance it can have walked either way since (both with
    /// `margin`).
    fn may_be(&self, d: &Circle, t: f64, margin: f64) -> bool {
        if self.patrol {
            return d.x >= self.lo.0 - margin
                && d.x <= self.hi.0 + margin
                && d.y >= self.lo.1 - margin
                && d.y <= self.hi.1 + margin;
        }
        let Some((hx, hy)) = self.heading else {
            return false;
        };
        let (qx, qy) = (d.x - self.at.0, d.y - self.at.1);
        let along = qx * hx + qy * hy;
        let across = qx * hy - qy * hx;
        across.abs() <= margin && along.abs() <= self.cruise * (t - self.lost_at) + margin
    }
}

/// The tracker (see the [module docs](self)).
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    config: TrackerConfig,
    tracks: Vec<Track>,
    out: Vec<Circle>,
    pairs: Vec<(f64, usize, usize)>,
    taken: Vec<bool>,
    memories: Vec<LostTrack>,
    /// [`movers`](Self::movers), built at each update.
    moving: Vec<Mover>,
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
    /// tracks, with their velocities: those seen now where they were seen, those unseen for at
    /// most `max_age` where they have walked to since.
    pub fn update(&mut self, t: f64, detections: &[Circle]) {
        let c = self.config;
        if c.external {
            self.out.clear();
            self.out.extend_from_slice(detections);
            self.moving = self.build_movers();
            return;
        }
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
                let speed = tr.circle.vx.hypot(tr.circle.vy);
                if speed > c.turn_speed {
                    let u = (tr.circle.vx / speed, tr.circle.vy / speed);
                    if let Some(h) = tr.heading {
                        // Turned back: more than 120 degrees from the last heading.
                        tr.patrol |= u.0 * h.0 + u.1 * h.1 < -0.5;
                    }
                    tr.heading = Some(u);
                    tr.walked_at = t;
                    if speed > 0.8 * tr.cruise {
                        tr.cruise = speed;
                    }
                }
            }
            tr.circle.x = d.x;
            tr.circle.y = d.y;
            tr.circle.radius = d.radius;
            tr.last_seen = t;
            tr.seen_in_cycle = true;
            tr.lo = (tr.lo.0.min(d.x), tr.lo.1.min(d.y));
            tr.hi = (tr.hi.0.max(d.x), tr.hi.1.max(d.y));
        }
        self.memories.retain(|m| t <= m.until);
        for (di, d) in detections.iter().enumerate() {
            if !self.taken[di] {
                let mut tr = Track::born(d, t);
                let margin = c.gate_margin + d.radius;
                if let Some(i) = self.memories.iter().position(|m| m.may_be(d, t, margin)) {
                    let m = self.memories.remove(i);
                    tr.lo = (m.lo.0.min(d.x), m.lo.1.min(d.y));
                    tr.hi = (m.hi.0.max(d.x), m.hi.1.max(d.y));
                    tr.patrol = m.patrol;
                    if c.coast {
                        tr.heading = m.heading;
                        tr.cruise = m.cruise;
                    }
                }
                self.tracks.push(tr);
            }
        }
        for tr in &self.tracks {
            let remembered = tr.patrol || (c.coast && tr.heading.is_some());
            if remembered && t - tr.last_seen > c.max_age {
                self.memories.push(LostTrack {
                    lo: tr.lo,
                    hi: tr.hi,
                    at: (tr.circle.x, tr.circle.y),
                    lost_at: tr.last_seen,
                    heading: tr.heading,
                    patrol: tr.patrol,
                    cruise: tr.cruise,
                    until: tr.last_seen + c.patrol_memory,
                    walk: tr.as_patrol(),
                });
            }
        }
        self.tracks.retain(|tr| t - tr.last_seen <= c.max_age);
        self.out.clear();
        self.out
            .extend(self.tracks.iter().map(|tr| tr.output_at(t, &c)));
        self.out.extend(self.memories.iter().filter_map(|m| {
            let walk = m.walk.filter(|_| c.coast)?;
            let since = t - m.lost_at;
            (since <= 2.0 * walk.length() / walk.speed).then(|| walk.circle_at(since))
        }));
        self.moving = self.build_movers();
    }

    /// The tracked obstacles at the last update, with their estimated velocities (a track not
    /// seen in it predicted on from where it was last seen, for at most `max_age`).
    pub fn circles(&self) -> &[Circle] {
        &self.out
    }

    /// The moving tracks seen in the last update as the crossing gate predicts them: patrols
    /// (seen turning back) and walkers faster than `turn_speed`. With `external` detections, a
    /// walker whose circle says where it turns back ([`Circle::turn_back`], as the simulator's
    /// perfect tracker gives it) is a patrol that turns there and then walks back without
    /// turning again (the far end of its walk is not known).
    pub fn movers(&self) -> &[Mover] {
        &self.moving
    }

    /// [`movers`](Self::movers) from the tracks and detections of the last update.
    fn build_movers(&self) -> Vec<Mover> {
        let turn_speed = self.config.turn_speed;
        let walking = |c: &Circle| {
            (c.vx.hypot(c.vy) > turn_speed).then_some(Mover::Walking {
                at: (c.x, c.y),
                velocity: (c.vx, c.vy),
                radius: c.radius,
            })
        };
        if self.config.external {
            return self
                .out
                .iter()
                .filter_map(|c| walking(c).map(|w| exact_turn(c).unwrap_or(w)))
                .collect();
        }
        self.tracks
            .iter()
            .filter(|tr| tr.seen_in_cycle && tr.updates >= 2)
            .filter_map(|tr| {
                tr.as_patrol().map(Mover::Patrol).or_else(|| {
                    if tr.patrol {
                        None
                    } else {
                        walking(&tr.circle)
                    }
                })
            })
            .collect()
    }
}

/// A detection that says where it turns back as a patrol walking to there and back (see
/// [`Tracker::movers`]).
fn exact_turn(c: &Circle) -> Option<Mover> {
    let d = c.turn_back?;
    let speed = c.vx.hypot(c.vy);
    if !(speed > 0.0 && d.is_finite() && d >= 0.0) {
        return None;
    }
    let (ux, uy) = (c.vx / speed, c.vy / speed);
    // Far enough back that it does not turn again within any plan's horizon.
    let back = 1e3;
    Some(Mover::Patrol(Patrol {
        a: (c.x - ux * back, c.y - uy * back),
        b: (c.x + ux * d, c.y + uy * d),
        at: back,
        toward_b: true,
        speed,
        radius: c.radius,
    }))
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
    fn the_crossing_gate_gets_walkers_then_patrols_along_their_box() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        // Back and forth along the diagonal from (2, 6) to (6, 2) at 1.41 m/s, first south-east.
        let at = |t: f64| {
            let s = t % 8.0;
            let u = if s < 4.0 { s } else { 8.0 - s } / 4.0;
            Circle::new(2.0 + 4.0 * u, 6.0 - 4.0 * u, 0.3)
        };
        for k in 0..=20 {
            let t = k as f64 * 0.1;
            tracker.update(t, &[at(t)]);
        }
        let [Mover::Walking { velocity, .. }] = tracker.movers()[..] else {
            panic!("{:?}", tracker.movers());
        };
        assert!(velocity.0 > 0.5 && velocity.1 < -0.5, "{velocity:?}");
        for k in 21..=60 {
            let t = k as f64 * 0.1;
            tracker.update(t, &[at(t)]);
        }
        // At t = 6 it is back at (4, 4), walking north-west along the other diagonal of its box.
        let [Mover::Patrol(p)] = tracker.movers()[..] else {
            panic!("{:?}", tracker.movers());
        };
        assert_eq!((p.a, p.b), ((2.0, 6.0), (6.0, 2.0)));
        assert!(!p.toward_b && (p.speed - 2f64.sqrt()).abs() < 0.05, "{p:?}");
        let (x, y) = p.position_at(2.0);
        assert!((x - 2.0).abs() < 0.1 && (y - 6.0).abs() < 0.1, "{x}, {y}");
    }

    #[test]
    fn an_external_tracker_s_obstacles_are_passed_on_as_they_are_and_turn_where_they_say() {
        let config = TrackerConfig {
            external: true,
            ..TrackerConfig::default()
        };
        let mut tracker = Tracker::new(config);
        let walker = Circle::new(2.0, 3.0, 0.4).with_velocity(0.0, -0.6);
        let patrol = walker.with_turn_back(1.5);
        let standing = Circle::new(5.0, 5.0, 0.3);
        for k in 0..5 {
            tracker.update(k as f64 * 0.1, &[walker, patrol, standing]);
            assert_eq!(tracker.circles(), &[walker, patrol, standing]);
        }
        tracker.update(0.6, &[]);
        assert!(tracker.circles().is_empty());
        tracker.update(0.7, &[walker, standing]);
        let walking = Mover::Walking {
            at: (2.0, 3.0),
            velocity: (0.0, -0.6),
            radius: 0.4,
        };
        assert_eq!(tracker.movers(), [walking]);
        // One that says where it turns back (the perfect tracker's) walks there and back.
        tracker.update(0.8, &[patrol]);
        let [Mover::Patrol(p)] = tracker.movers()[..] else {
            panic!("{:?}", tracker.movers());
        };
        let (x, y) = p.position_at(2.5); // at its turn, 1.5 m south, after 2.5 s
        assert!((x - 2.0).abs() < 1e-9 && (y - 1.5).abs() < 1e-9, "{x}, {y}");
        let (_, y) = p.position_at(5.0); // and 1.5 m north again
        assert!(
            (y - 3.0).abs() < 1e-9 && (p.speed - 0.6).abs() < 1e-12,
            "{y}"
        );
    }

    #[test]
    fn a_walker_not_seen_turning_may_come_back_unless_walker_turn_back_is_inf() {
        let config = TrackerConfig::default();
        let mut tracker = Tracker::new(config);
        let mut plain = Tracker::new(TrackerConfig {
            walker_turn_back: f64::INFINITY,
            ..config
        });
        for k in 0..20 {
            let t = k as f64 * 0.1;
            let seen = [
                Circle::new(5.0 + 0.8 * t, 3.0, 0.4),
                Circle::new(1.0, 8.0, 0.3),
            ];
            tracker.update(t, &seen);
            plain.update(t, &seen);
        }
        let (walker, standing) = (tracker.circles()[0], tracker.circles()[1]);
        assert_eq!(walker.turn_back, Some(0.0));
        assert_eq!(
            Circle {
                turn_back: None,
                ..walker
            },
            plain.circles()[0]
        );
        // 2 s on it may be anywhere within 1.6 m of where it is, on its line; standing still
        // is standing still.
        let behind = (walker.x - 1.5, walker.y);
        assert_eq!(walker.squared_distance_at(behind.0, behind.1, 2.0), 0.0);
        assert!(plain.circles()[0].squared_distance_at(behind.0, behind.1, 2.0) > 9.0);
        assert_eq!(standing.turn_back, None);
        assert!(plain.config.validate().is_ok());
        let bad = TrackerConfig {
            walker_turn_back: -1.0,
            ..config
        };
        assert_eq!(bad.validate().unwrap_err().0, "tracker.walker_turn_back");
    }

    #[test]
    fn a_patrol_seen_turning_back_is_expected_to_turn_back_at_the_end_it_was_seen_at() {
        // Walkers walk on (so that only a patrol carries a turn-back distance).
        let mut tracker = Tracker::new(walkers_walk_on());
        // Back and forth along y = 3 between x = 2 and x = 6 at 1 m/s.
        let at = |t: f64| {
            let s = t % 8.0;
            2.0 + if s < 4.0 { s } else { 8.0 - s }
        };
        for k in 0..=30 {
            let t = k as f64 * 0.1;
            tracker.update(t, &[Circle::new(at(t), 3.0, 0.3)]);
        }
        // Not yet seen turning back: constant velocity.
        assert_eq!(tracker.circles()[0].turn_back, None);
        for k in 31..=70 {
            let t = k as f64 * 0.1;
            tracker.update(t, &[Circle::new(at(t), 3.0, 0.3)]);
        }
        // At x = 3 heading west after turning at x = 6: expected to turn back 1 m ahead, at x = 2.
        let c = tracker.circles()[0];
        assert!(c.vx < -0.9, "{c:?}");
        let d = c.turn_back.expect("a patrol");
        assert!((d - 1.0).abs() < 1e-9, "{d}");
        // Lost from sight for 2 s and seen again inside its box: still a patrol.
        tracker.update(9.0, &[]);
        tracker.update(9.1, &[Circle::new(at(9.1), 3.0, 0.3)]);
        tracker.update(9.2, &[Circle::new(at(9.2), 3.0, 0.3)]);
        assert!(tracker.circles()[0].turn_back.is_some());
    }

    #[test]
    fn a_patrol_slowed_in_its_turn_is_still_predicted_coming_back_at_its_walking_speed() {
        // The patrol of the test above, seen throughout, just after a turn: at x = 2 at t = 8
        // (a patrol by then, walkers walking on) and at x = 6 at t = 4 (its first turn, a
        // walker that may turn back). Its filtered velocity passes through zero in the turn;
        // without the walking speed the robot saw a standing obstacle as it came back.
        for (walker_turn_back, until) in [(f64::INFINITY, 8.1), (0.0, 4.1)] {
            let mut tracker = Tracker::new(TrackerConfig {
                walker_turn_back,
                ..TrackerConfig::default()
            });
            patrol_seen_while(&mut tracker, until, |_| true);
            let c = tracker.circles()[0];
            assert!((c.vx.hypot(c.vy) - 1.0).abs() < 0.05, "{c:?}");
            // 1 s on it is expected anywhere from where it walks on to where it came back to
            // (within the 0.2 m it has come back already at t = 8.1).
            let d = c.turn_back.expect("may turn back");
            assert!(d < 0.2, "{d}");
            let back = if until > 8.0 { c.x + 1.0 } else { c.x - 1.0 };
            assert!(
                c.squared_distance_at(back, 3.0, 1.0) < 0.25f64.powi(2),
                "{c:?}"
            );
        }
        // A walker that stops stands once it has been slow for longer than `max_age`.
        let mut tracker = Tracker::new(TrackerConfig::default());
        for k in 0..=40 {
            let t = k as f64 * 0.1;
            let x = 2.0 + t.min(2.0);
            tracker.update(t, &[Circle::new(x, 3.0, 0.3)]);
        }
        let c = tracker.circles()[0];
        assert!(!c.is_moving() || c.vx.hypot(c.vy) < 0.1, "{c:?}");
        assert_eq!(c.turn_back, None);
    }

    /// The default tracker, but a walker not seen turning walks on at constant velocity.
    fn walkers_walk_on() -> TrackerConfig {
        TrackerConfig {
            walker_turn_back: f64::INFINITY,
            ..TrackerConfig::default()
        }
    }

    /// Back and forth along y = 3 between x = 2 and x = 6 at 1 m/s, seen while `seen(t)`.
    fn patrol_seen_while(tracker: &mut Tracker, until: f64, seen: impl Fn(f64) -> bool) {
        let at = |t: f64| {
            let s = t % 8.0;
            2.0 + if s < 4.0 { s } else { 8.0 - s }
        };
        for k in 0..=(until * 10.0).round() as usize {
            let t = k as f64 * 0.1;
            let d = [Circle::new(at(t), 3.0, 0.3)];
            tracker.update(t, if seen(t) { &d[..] } else { &[] });
        }
    }

    #[test]
    fn a_walker_back_in_sight_the_other_way_is_a_patrol_when_tracks_coast() {
        // Seen walking east from x = 2 to 4, out of sight while it turns at x = 6, seen again
        // walking west at x = 4.5.
        let hidden = |t: f64| t > 2.0 && t < 5.5;
        for coast in [false, true] {
            let mut tracker = Tracker::new(TrackerConfig {
                coast,
                ..walkers_walk_on()
            });
            patrol_seen_while(&mut tracker, 6.0, |t| !hidden(t));
            let c = tracker.circles()[0];
            assert!(c.vx < -0.9, "{c:?}");
            // Without coasting it is a new walker; with it, the same obstacle turned back.
            assert_eq!(c.turn_back.is_some(), coast, "coast = {coast}: {c:?}");
        }
    }

    #[test]
    fn a_lost_patrol_coasts_along_its_box_for_one_walk_there_and_back() {
        // Seen from t = 0 to 7 (turned at x = 6, now at x = 3 heading west), then out of sight.
        let mut tracker = Tracker::new(TrackerConfig {
            coast: true,
            ..TrackerConfig::default()
        });
        patrol_seen_while(&mut tracker, 9.0, |t| t <= 7.0);
        // Lost at 7.0 and forgotten as a track after `max_age`: predicted at x = 2 + 1 (it
        // turned back at x = 2 at 8.0 s), walking east.
        let c = tracker.circles()[0];
        assert!((c.x - 3.0).abs() < 0.05 && c.vx > 0.9, "{c:?}");
        // The box seen is x = 2..6 (4 m at 1 m/s): coasting ends 8 s after it was lost.
        tracker.update(14.9, &[]);
        assert_eq!(tracker.circles().len(), 1);
        tracker.update(15.1, &[]);
        assert!(tracker.circles().is_empty());
        // Without coasting, a lost patrol is not predicted.
        let mut plain = Tracker::new(TrackerConfig::default());
        patrol_seen_while(&mut plain, 9.0, |t| t <= 7.0);
        assert!(plain.circles().is_empty());
    }

    #[test]
    fn a_walker_hidden_from_sight_is_predicted_on_for_max_age() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        for k in 0..10 {
            let t = k as f64 * 0.1;
            tracker.update(t, &[Circle::new(2.0 + 0.5 * t, 3.0, 0.4)]);
        }
        // Behind a wall from 1.0 s on: 0.6 s later it has walked 0.3 m further.
        tracker.update(1.5, &[]);
        let c = tracker.circles()[0];
        assert!(
            (c.x - 2.75).abs() < 1e-9 && (c.vx - 0.5).abs() < 1e-9,
            "{c:?}"
        );
        tracker.update(2.0, &[]);
        assert!(tracker.circles().is_empty());
    }

    #[test]
    fn a_standing_obstacle_has_no_velocity_and_lost_tracks_die() {
        let mut tracker = Tracker::new(TrackerConfig::default());
        tracker.update(0.0, &[Circle::new(1.0, 1.0, 0.5)]);
        tracker.update(0.1, &[Circle::new(1.0, 1.0, 0.5)]);
        assert_eq!(tracker.circles()[0].vx, 0.0);
        // Unseen for up to max_age (1 s), it is still there; then it is dropped.
        tracker.update(0.2, &[]);
        assert_eq!(tracker.circles(), &[Circle::new(1.0, 1.0, 0.5)]);
        tracker.update(1.2, &[]);
        assert!(tracker.circles().is_empty());
        tracker.update(2.0, &[Circle::new(9.0, 9.0, 0.5)]);
        assert_eq!(tracker.circles().len(), 1);
        assert_eq!(tracker.tracks.len(), 1);
    }
}
