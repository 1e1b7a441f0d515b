//! `fusionnav-ros2`: fusionnav's navigation, a map server and a simulated robot as ROS 2 nodes
//! over DDS (ros2-client / RustDDS; no ROS installation needed).

use anyhow::Result;
use clap::{Parser, Subcommand};
use fusionnav::sim::robot::SimOptions;
use fusionnav_ros2::nodes::{map_server, navigate, sim_robot};
use fusionnav_ros2::params::RosArgs;
use std::path::PathBuf;

/// fusionnav on ROS 2. ROS arguments follow `--ros-args` (`-p name:=value`,
/// `--params-file FILE`, `-r from:=to`, `-r __node:=name`); the domain is ROS_DOMAIN_ID, and
/// ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST keeps discovery on the loopback.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The navigation node `fusionnav`: /map, /odom, /scan and /goal_pose in; /plan,
    /// /fusionnav/key_nodes, /global_costmap/costmap, /cmd_vel and /tf out. Parameters:
    /// `--ros-args -p dwa.max_speed:=1.0 --params-file nav.yaml`.
    Navigate {
        /// Record what the node takes and publishes as a rosbag2 bag (metadata.yaml and one
        /// MCAP file) in this new directory, stamped with the node's clock; finished when the
        /// node ends (SIGINT, SIGTERM). An existing directory is an error.
        #[arg(long, value_name = "DIR")]
        record: Option<PathBuf>,
    },
    /// The map server `map_server`: publishes a map (ROS YAML, Moving AI .map or text grid)
    /// once on /map, transient local. Parameters: frame_id, use_sim_time.
    MapServer {
        /// The map file.
        map: PathBuf,
    },
    /// A simulated robot `fusionnav_sim` in a scenario's true world: /cmd_vel in; /clock,
    /// /odom, /tf, /scan, /fusionnav_sim/obstacles and /fusionnav_sim/collisions out.
    SimRobot {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Physics, odometry and clock rate, Hz.
        #[arg(long, default_value_t = 50.0)]
        rate: f64,
        /// Laser scan rate, Hz.
        #[arg(long, default_value_t = 10.0)]
        scan_rate: f64,
        /// Beams per scan (a full turn).
        #[arg(long, default_value_t = 360)]
        beams: usize,
        /// A /cmd_vel older than this (s) is taken as zero.
        #[arg(long, default_value_t = 0.5)]
        cmd_timeout: f64,
        /// Write the JSON summary (collisions, clearance, final pose, ...) to this file, every
        /// second.
        #[arg(long, value_name = "FILE.json")]
        summary: Option<PathBuf>,
    },
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let (args, ros) = RosArgs::split(std::env::args())?;
    let cli = Cli::parse_from(args);
    match cli.command {
        Command::Navigate { record } => navigate::run(ros, record.as_deref()),
        Command::MapServer { map } => map_server::run(&map, ros),
        Command::SimRobot {
            scenario,
            rate,
            scan_rate,
            beams,
            cmd_timeout,
            summary,
        } => {
            let s = fusionnav::sim::Scenario::load(&scenario)?;
            let opts = SimOptions {
                rate,
                scan_rate,
                beams,
                cmd_timeout,
            };
            sim_robot::run(&s, &opts, summary.as_deref(), ros)
        }
    }
}
