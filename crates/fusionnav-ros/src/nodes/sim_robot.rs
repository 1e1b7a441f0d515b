//! `fusionnav-ros sim-robot SCENARIO.toml`: a simulated robot standing in for the real one.
//!
//! It starts at the scenario's start pose and, at a fixed physics rate:
//! - integrates the latest `cmd_vel` (`geometry_msgs/Twist`: linear x, angular z) over one
//!   physics step with the unicycle model the DWA predicts with (`fusionnav::local::integrate`);
//!   a command older than `--cmd-timeout` is taken as zero, as robot bases do;
//! - publishes `odom` (`nav_msgs/Odometry`, frame `map`, child `base_link`: the simulated
//!   odometry is perfect, so the odometry frame is the map frame and no tf is needed);
//! - publishes `scan` (`sensor_msgs/LaserScan`, frame `base_link`) at `--scan-rate`, ray-cast in
//!   the scenario's true world: the map, the unknown obstacles and the moving obstacles where
//!   they are at that moment (see [`cast_scan`]);
//! - checks the robot's disc against the true world at sub-steps of at most a quarter of its
//!   radius, as `fusionnav::sim` does: each new contact is logged as an error and counted on
//!   `~collisions` (`std_msgs/UInt32`, latched).
//!
//! The world's clock (the moving obstacles' time) starts at the first non-zero command, so an
//! episode over ROS starts like the simulator's, whenever the goal is sent. At shutdown it
//! prints a JSON summary to stdout (and to `--summary FILE`), and exits with status 2 if it
//! collided.

use super::twist_from_msg;
use crate::convert::{header, pose_to_msg};
use crate::msg::{geometry_msgs, nav_msgs, sensor_msgs, std_msgs};
use crate::scan::{cast_scan, ScanGeometry};
use anyhow::{anyhow, Result};
use fusionnav::local::{integrate, Pose, Twist};
use fusionnav::sim::{Scenario, World};
use serde::Serialize;
use std::sync::{Arc, Mutex};
use std::time::Instant;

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

/// Runs the simulated robot until shutdown; returns the summary.
pub fn run(scenario: &Scenario, opts: &SimOptions) -> Result<SimSummary> {
    if !(opts.rate.is_finite()
        && opts.rate > 0.0
        && opts.scan_rate.is_finite()
        && opts.scan_rate > 0.0)
    {
        return Err(anyhow!("--rate and --scan-rate must be positive"));
    }
    super::init("fusionnav_sim")?;
    let mut robot = SimRobot::new(scenario);
    let geometry = ScanGeometry::full_circle(opts.beams, scenario.robot.sensor_range);
    let latest: Arc<Mutex<Option<(Twist, Instant)>>> = Arc::new(Mutex::new(None));
    let commands = Arc::new(Mutex::new(0u64));
    let _cmd_sub = {
        let latest = Arc::clone(&latest);
        let commands = Arc::clone(&commands);
        rosrust::subscribe("cmd_vel", 10, move |m: geometry_msgs::Twist| {
            if let Ok(mut l) = latest.lock() {
                *l = Some((twist_from_msg(&m), Instant::now()));
            }
            if let Ok(mut c) = commands.lock() {
                *c += 1;
            }
        })
        .map_err(|e| anyhow!("cannot subscribe to cmd_vel: {e}"))?
    };
    let odom_pub = rosrust::publish::<nav_msgs::Odometry>("odom", 50)
        .map_err(|e| anyhow!("cannot advertise odom: {e}"))?;
    let scan_pub = rosrust::publish::<sensor_msgs::LaserScan>("scan", 10)
        .map_err(|e| anyhow!("cannot advertise scan: {e}"))?;
    let mut coll_pub = rosrust::publish::<std_msgs::UInt32>("~collisions", 1)
        .map_err(|e| anyhow!("cannot advertise ~collisions: {e}"))?;
    coll_pub.set_latching(true);
    let _ = coll_pub.send(std_msgs::UInt32 { data: 0 });
    rosrust::ros_info!(
        "simulating `{}`: start ({:.2}, {:.2}, {:.1} deg), robot radius {} m, {} moving obstacle(s), physics {} Hz, scan {} Hz x {} beams",
        scenario.name,
        robot.pose().x,
        robot.pose().y,
        robot.pose().theta.to_degrees(),
        scenario.robot.radius,
        scenario.moving_obstacles.len(),
        opts.rate,
        opts.scan_rate,
        geometry.beams
    );
    let dt = 1.0 / opts.rate;
    let scan_every = ((opts.rate / opts.scan_rate).round() as u64).max(1);
    let rate = rosrust::rate(opts.rate);
    let mut k: u64 = 0;
    let mut timed_out = false;
    while rosrust::is_ok() {
        let cmd = match latest.lock().ok().and_then(|l| *l) {
            Some((t, at)) if at.elapsed().as_secs_f64() <= opts.cmd_timeout => {
                timed_out = false;
                t
            }
            Some((t, _)) => {
                if !timed_out && (t.v != 0.0 || t.omega != 0.0) {
                    rosrust::ros_warn!("cmd_vel is older than {} s: stopping", opts.cmd_timeout);
                }
                timed_out = true;
                Twist::ZERO
            }
            None => Twist::ZERO,
        };
        if robot.step(cmd, dt) {
            let p = robot.pose();
            rosrust::ros_err!(
                "COLLISION #{} at ({:.3}, {:.3}), world time {:.2} s",
                robot.summary().collisions,
                p.x,
                p.y,
                robot.time()
            );
            let _ = coll_pub.send(std_msgs::UInt32 {
                data: robot.summary().collisions,
            });
        }
        let stamp = rosrust::now();
        let p = robot.pose();
        let tw = robot.twist();
        let odom = nav_msgs::Odometry {
            header: header("map", stamp),
            child_frame_id: "base_link".into(),
            pose: geometry_msgs::PoseWithCovariance {
                pose: pose_to_msg(p.x, p.y, p.theta),
                covariance: [0.0; 36],
            },
            twist: geometry_msgs::TwistWithCovariance {
                twist: super::twist_to_msg(tw),
                covariance: [0.0; 36],
            },
        };
        let _ = odom_pub.send(odom);
        if k % scan_every == 0 {
            let ranges = cast_scan(robot.world(), robot.time(), p, &geometry);
            let scan = sensor_msgs::LaserScan {
                header: header("base_link", stamp),
                angle_min: geometry.angle_min as f32,
                angle_max: geometry.angle(geometry.beams - 1) as f32,
                angle_increment: geometry.angle_increment as f32,
                time_increment: 0.0,
                scan_time: (scan_every as f64 * dt) as f32,
                range_min: geometry.range_min as f32,
                range_max: geometry.range_max as f32,
                ranges,
                intensities: Vec::new(),
            };
            let _ = scan_pub.send(scan);
        }
        k += 1;
        rate.sleep();
    }
    let mut summary = robot.summary().clone();
    summary.commands = commands.lock().map(|c| *c).unwrap_or(0);
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fusionnav::grid::OccupancyGrid;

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
