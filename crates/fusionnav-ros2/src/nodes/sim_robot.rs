//! `fusionnav-ros2 sim-robot SCENARIO.toml` (node `fusionnav_sim`): a simulated robot standing
//! in for the real one, on [`fusionnav::sim::robot::SimRobot`] (shared with the ROS 1 node).
//!
//! It starts at the scenario's start pose and, at a fixed physics rate, in real time:
//! - integrates the latest `/cmd_vel` (`geometry_msgs/Twist`: linear x, angular z) over one
//!   step; a command older than `--cmd-timeout` is taken as zero, as robot bases do;
//! - publishes `/clock` (`rosgraph_msgs/Clock`): the simulated time, the physics steps so
//!   far times their length (start the other nodes with `use_sim_time:=true`); every stamp is
//!   that time;
//! - publishes `/odom` (`nav_msgs/Odometry`, frame `odom`, child `base_link`; the simulated
//!   odometry is perfect, so `odom` coincides with `map`) and `/tf` (`odom -> base_link`);
//! - publishes `/scan` (`sensor_msgs/LaserScan`, frame `base_link`) at `--scan-rate`, ray-cast
//!   in the scenario's true world: the map, the unknown obstacles and the moving obstacles where
//!   they are at that moment ([`cast_scan`]), and the moving obstacles as
//!   `visualization_msgs/MarkerArray` on `/fusionnav_sim/obstacles`;
//! - counts each new contact of the robot's disc with the true world, logs it and publishes the
//!   count on `/fusionnav_sim/collisions` (`std_msgs/UInt32`, transient local).
//!
//! The world's clock (the moving obstacles' time) starts at the first non-zero command. The
//! JSON summary ([`SimSummary`]) is written to `--summary FILE` every second and printed on
//! stderr when the robot stops at the goal.

use super::{send, sleep_until, take_all, RosNode};
use crate::convert::{obstacles_msg, odom_msg, scan_msg, tf_msg, twist_from_msg};
use crate::msg::builtin_interfaces::Time;
use crate::msg::{
    geometry_msgs, nav_msgs, rosgraph_msgs, sensor_msgs, std_msgs, tf2_msgs, visualization_msgs,
};
use crate::params::RosArgs;
use crate::qos::Topic;
use anyhow::{anyhow, Context, Result};
use fusionnav::local::Twist;
use fusionnav::sim::robot::{SimOptions, SimRobot, SimSummary};
use fusionnav::sim::scan::{cast_scan, ScanGeometry};
use fusionnav::sim::Scenario;
use std::path::Path;
use std::time::{Duration, Instant};

/// Writes the summary to `path` (through a temporary file, so a reader never sees half).
fn write_summary(path: &Path, s: &SimSummary) -> Result<()> {
    let json = serde_json::to_string_pretty(s)?;
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, format!("{json}\n"))
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

/// Runs the simulated robot until it is ended.
pub fn run(
    scenario: &Scenario,
    opts: &SimOptions,
    summary: Option<&Path>,
    args: RosArgs,
) -> Result<()> {
    if !(opts.rate.is_finite()
        && opts.rate > 0.0
        && opts.scan_rate.is_finite()
        && opts.scan_rate > 0.0)
    {
        return Err(anyhow!("--rate and --scan-rate must be positive"));
    }
    let mut params = args.parameters("fusionnav_sim")?;
    // The simulator is the clock: use_sim_time is accepted and changes nothing.
    params.take_use_sim_time()?;
    params.reject_rest()?;
    let mut node = RosNode::new("fusionnav_sim", args)?;
    let cmd_sub = node.subscription::<geometry_msgs::Twist>(Topic::CmdVel)?;
    let clock_pub = node.publisher::<rosgraph_msgs::Clock>(Topic::Clock)?;
    let odom_pub = node.publisher::<nav_msgs::Odometry>(Topic::Odom)?;
    let tf_pub = node.publisher::<tf2_msgs::TFMessage>(Topic::Tf)?;
    let scan_pub = node.publisher::<sensor_msgs::LaserScan>(Topic::ScanOut)?;
    let coll_pub = node.publisher::<std_msgs::UInt32>(Topic::Collisions)?;
    let obst_pub = node.publisher::<visualization_msgs::MarkerArray>(Topic::Obstacles)?;
    let mut robot = SimRobot::new(scenario);
    let geometry = ScanGeometry::full_circle(opts.beams, scenario.robot.sensor_range);
    let mut failed = [false; 7];
    send(
        &coll_pub,
        std_msgs::UInt32 { data: 0 },
        "collisions",
        &mut failed[0],
    );
    eprintln!(
        "[{}] simulating `{}`: start ({:.2}, {:.2}, {:.1} deg), robot radius {} m, {} moving obstacle(s), physics {} Hz, scan {} Hz x {} beams",
        node.name,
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
    let period = Duration::from_secs_f64(dt);
    let scan_every = ((opts.rate / opts.scan_rate).round() as u64).max(1);
    let summary_every = (opts.rate.round() as u64).max(1);
    let mut latest: Option<(Twist, Instant)> = None;
    let mut commands: u64 = 0;
    let mut timed_out = false;
    let mut next = Instant::now() + period;
    let mut k: u64 = 0;
    loop {
        let cmds = take_all(&cmd_sub);
        commands += cmds.len() as u64;
        if let Some(m) = cmds.last() {
            latest = Some((twist_from_msg(m), Instant::now()));
        }
        let cmd = match latest {
            Some((t, at)) if at.elapsed().as_secs_f64() <= opts.cmd_timeout => {
                timed_out = false;
                t
            }
            Some((t, _)) => {
                if !timed_out && (t.v != 0.0 || t.omega != 0.0) {
                    eprintln!(
                        "[{}] warning: /cmd_vel is older than {} s: stopping",
                        node.name, opts.cmd_timeout
                    );
                }
                timed_out = true;
                Twist::ZERO
            }
            None => Twist::ZERO,
        };
        let was_moving = robot.twist() != Twist::ZERO;
        if robot.step(cmd, dt) {
            let p = robot.pose();
            eprintln!(
                "[{}] COLLISION #{} at ({:.3}, {:.3}), world time {:.2} s",
                node.name,
                robot.summary().collisions,
                p.x,
                p.y,
                robot.time()
            );
            send(
                &coll_pub,
                std_msgs::UInt32 {
                    data: robot.summary().collisions,
                },
                "collisions",
                &mut failed[0],
            );
        }
        k += 1;
        let stamp = Time::from_secs_f64(k as f64 * dt);
        send(
            &clock_pub,
            rosgraph_msgs::Clock { clock: stamp },
            "/clock",
            &mut failed[1],
        );
        let p = robot.pose();
        send(
            &odom_pub,
            odom_msg("odom", "base_link", p, robot.twist(), stamp),
            "/odom",
            &mut failed[2],
        );
        send(
            &tf_pub,
            tf_msg("odom", "base_link", p, stamp),
            "/tf",
            &mut failed[3],
        );
        if k.is_multiple_of(scan_every) {
            let ranges = cast_scan(robot.world(), robot.time(), p, &geometry);
            let msg = scan_msg(
                &geometry,
                ranges,
                "base_link",
                scan_every as f64 * dt,
                stamp,
            );
            send(&scan_pub, msg, "/scan", &mut failed[4]);
            send(
                &obst_pub,
                obstacles_msg(robot.world(), robot.time(), "odom", stamp),
                "obstacles",
                &mut failed[5],
            );
        }
        let stopped = was_moving && robot.twist() == Twist::ZERO;
        if k.is_multiple_of(summary_every) || stopped {
            let mut s = robot.summary().clone();
            s.commands = commands;
            if stopped && s.distance_to_goal <= scenario.sim.goal_tolerance {
                eprintln!(
                    "[{}] stopped at the goal: {}",
                    node.name,
                    serde_json::to_string(&s)?
                );
            }
            if let Some(path) = summary {
                write_summary(path, &s)?;
            }
        }
        sleep_until(&mut next, period);
    }
}
