//! A simulated robot standing in for a real one behind a middleware (the ROS 1 and ROS 2
//! `sim-robot` nodes): the scenario's true world, a unicycle base driven by velocity commands
//! one physics step at a time, and the contacts counted as the simulator counts them.
//!
//! - [`SimRobot::step`] integrates a twist over one step with the model the DWA predicts with
//!   ([`integrate`]) and sweeps the robot's disc against the true world at sub-steps of at
//!   most a quarter of its radius ([`World::sweep`]);
//! - the world's clock (the moving obstacles' time) starts at the first non-zero command, so an
//!   episode over a middleware starts like the simulator's, whenever the goal is sent.
//!
//! ```
//! use fusionnav::grid::OccupancyGrid;
//! use fusionnav::local::{Pose, Twist};
//! use fusionnav::sim::{robot::SimRobot, Scenario};
//! let s = Scenario::new(OccupancyGrid::new(10, 3, 1.0).unwrap(), Pose::new(1.5, 1.5, 0.0), (8.5, 1.5));
//! let mut r = SimRobot::new(&s);
//! r.step(Twist::new(1.0, 0.0), 0.5);
//! assert!((r.pose().x - 2.0).abs() < 1e-12 && r.summary().collisions == 0);
//! ```

use crate::local::{integrate, Pose, Twist};
use crate::sim::{Scenario, World};
use serde::Serialize;

/// Options of the simulated robot.
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Physics and odometry rate, Hz.
    pub rate: f64,
    /// Scan rate, Hz (rounded to a whole number of physics steps).
    pub scan_rate: f64,
    /// Beams per scan over a full turn.
    pub beams: usize,
    /// A command older than this (s) is taken as zero.
    pub cmd_timeout: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            rate: 50.0,
            scan_rate: 10.0,
            beams: 360,
            cmd_timeout: 0.5,
        }
    }
}

/// What happened, printed at shutdown.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimSummary {
    /// The scenario's name.
    pub scenario: String,
    /// Contacts with the true world (each counted when it begins).
    pub collisions: u32,
    /// Smallest gap between the robot's disc and a true obstacle, m.
    pub min_clearance: f64,
    /// Distance driven, m.
    pub path_length: f64,
    /// World time since the first non-zero command, s.
    pub world_time: f64,
    /// Where the robot ended: x, y (m), yaw (rad).
    pub final_pose: [f64; 3],
    /// Distance from the final position to the scenario's goal, m.
    pub distance_to_goal: f64,
    /// Commands received.
    pub commands: u64,
}

/// The robot's physics, without ROS: one step at a time.
#[derive(Clone, Debug)]
pub struct SimRobot {
    world: World,
    radius: f64,
    pose: Pose,
    twist: Twist,
    time: f64,
    started: bool,
    in_contact: bool,
    summary: SimSummary,
    goal: (f64, f64),
}

impl SimRobot {
    /// The robot of a scenario, at its start.
    pub fn new(scenario: &Scenario) -> Self {
        let world = World::new(
            &scenario.map,
            &scenario.unknown_obstacles,
            scenario.moving_obstacles.clone(),
        );
        let pose = scenario.start;
        let radius = scenario.robot.radius;
        let min_clearance = world.clearance(pose.x, pose.y, 0.0) - radius;
        Self {
            world,
            radius,
            pose,
            twist: Twist::ZERO,
            time: 0.0,
            started: false,
            in_contact: false,
            goal: scenario.goal,
            summary: SimSummary {
                scenario: scenario.name.clone(),
                collisions: 0,
                min_clearance,
                path_length: 0.0,
                world_time: 0.0,
                final_pose: [pose.x, pose.y, pose.theta],
                distance_to_goal: pose.distance_to(scenario.goal.0, scenario.goal.1),
                commands: 0,
            },
        }
    }

    /// Drives `twist` for `dt` seconds; returns true when a new contact began.
    pub fn step(&mut self, twist: Twist, dt: f64) -> bool {
        let twist = if twist.is_finite() {
            twist
        } else {
            Twist::ZERO
        };
        if !self.started && (twist.v != 0.0 || twist.omega != 0.0) {
            self.started = true;
        }
        let next = integrate(self.pose, twist, dt);
        let len = (next.x - self.pose.x).hypot(next.y - self.pose.y);
        let t0 = self.time;
        let dt_world = if self.started { dt } else { 0.0 };
        let (gap, contact) = self.world.sweep(
            (self.pose.x, self.pose.y),
            (next.x, next.y),
            self.radius,
            t0,
            dt_world,
        );
        self.summary.min_clearance = self.summary.min_clearance.min(gap);
        self.summary.path_length += len;
        self.pose = next;
        self.twist = twist;
        self.time += dt_world;
        let began = contact && !self.in_contact;
        if began {
            self.summary.collisions += 1;
        }
        self.in_contact = contact;
        self.summary.world_time = self.time;
        self.summary.final_pose = [next.x, next.y, next.theta];
        self.summary.distance_to_goal = next.distance_to(self.goal.0, self.goal.1);
        began
    }

    /// The current pose.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The twist of the last step.
    pub fn twist(&self) -> Twist {
        self.twist
    }

    /// World time, s (0 until the first non-zero command).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The true world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The summary so far.
    pub fn summary(&self) -> &SimSummary {
        &self.summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;

    #[test]
    fn drives_and_counts_contacts_once() {
        let map = OccupancyGrid::new(10, 3, 1.0).unwrap();
        let mut s = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (8.5, 1.5));
        s.robot.radius = 0.3;
        let mut r = SimRobot::new(&s);
        for _ in 0..10 {
            assert!(!r.step(Twist::new(1.0, 0.0), 0.1));
        }
        assert!((r.pose().x - 2.5).abs() < 1e-9);
        assert!((r.summary().path_length - 1.0).abs() < 1e-9);
        assert!((r.time() - 1.0).abs() < 1e-9);
        // Into the wall at x = 10: one contact, however long it lasts.
        let mut began = 0;
        for _ in 0..100 {
            began += r.step(Twist::new(1.0, 0.0), 0.1) as u32;
        }
        assert_eq!((began, r.summary().collisions), (1, 1));
        assert!(r.summary().min_clearance < 0.0);
    }

    #[test]
    fn the_world_clock_waits_for_the_first_command() {
        let map = OccupancyGrid::new(10, 3, 1.0).unwrap();
        let s = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (8.5, 1.5));
        let mut r = SimRobot::new(&s);
        r.step(Twist::ZERO, 0.1);
        assert_eq!(r.time(), 0.0);
        r.step(Twist::new(0.0, 0.1), 0.1);
        assert!((r.time() - 0.1).abs() < 1e-12);
    }
}
