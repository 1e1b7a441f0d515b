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
use fusionnav::local::Twist;
pub use fusionnav::sim::robot::{SimOptions, SimRobot, SimSummary};
use fusionnav::sim::Scenario;
use std::sync::{Arc, Mutex};
use std::time::Instant;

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
