//! `fusionnav-ros`: fusionnav's navigation, a map server and a simulated robot as ROS 1 nodes.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use fusionnav_ros::nodes::{map_server, navigate, sim_robot};
use std::path::PathBuf;

/// fusionnav on ROS 1. ROS arguments (`name:=new`, `_param:=value`, `__name:=node`) may follow
/// any subcommand; the master is ROS_MASTER_URI.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The navigation node: map, odom, scan and move_base_simple/goal in; plan, ~key_nodes and
    /// cmd_vel out. Parameters are private (`_dwa/max_speed:=1.0`).
    Navigate {
        /// A TOML file of the same parameters (the server's private parameters override it).
        #[arg(long, value_name = "FILE.toml")]
        config: Option<PathBuf>,
    },
    /// Publishes a map (ROS YAML, Moving AI .map or text grid) latched on map and map_metadata.
    MapServer {
        /// The map file.
        map: PathBuf,
        /// The frame of the map.
        #[arg(long, default_value = "map")]
        frame_id: String,
    },
    /// A simulated robot in a scenario's true world: cmd_vel in; odom, scan and ~collisions out.
    SimRobot {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Physics and odometry rate, Hz.
        #[arg(long, default_value_t = 50.0)]
        rate: f64,
        /// Laser scan rate, Hz.
        #[arg(long, default_value_t = 10.0)]
        scan_rate: f64,
        /// Beams per scan (a full turn).
        #[arg(long, default_value_t = 360)]
        beams: usize,
        /// A cmd_vel older than this (s) is taken as zero.
        #[arg(long, default_value_t = 0.5)]
        cmd_timeout: f64,
        /// Also write the JSON summary printed at shutdown to this file.
        #[arg(long, value_name = "FILE.json")]
        summary: Option<PathBuf>,
    },
}

fn main() {
    match run() {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::exit(1);
        }
    }
}

fn run() -> Result<i32> {
    // ROS remappings and parameters (anything with `:=`) are for rosrust, which reads them from
    // the process arguments itself.
    let args = std::env::args().filter(|a| !a.contains(":="));
    let cli = Cli::parse_from(args);
    match cli.command {
        Command::Navigate { config } => {
            let value = match config {
                Some(path) => {
                    let text = std::fs::read_to_string(&path)
                        .with_context(|| format!("cannot read {}", path.display()))?;
                    toml::from_str(&text).with_context(|| format!("{}", path.display()))?
                }
                None => toml::Value::Table(Default::default()),
            };
            navigate::run(value)?;
            Ok(0)
        }
        Command::MapServer { map, frame_id } => {
            map_server::run(&map, &frame_id)?;
            Ok(0)
        }
        Command::SimRobot {
            scenario,
            rate,
            scan_rate,
            beams,
            cmd_timeout,
            summary,
        } => {
            let s = fusionnav::sim::Scenario::load(&scenario)?;
            let opts = sim_robot::SimOptions {
                rate,
                scan_rate,
                beams,
                cmd_timeout,
            };
            let result = sim_robot::run(&s, &opts)?;
            let json = serde_json::to_string_pretty(&result)?;
            println!("{json}");
            if let Some(path) = summary {
                std::fs::write(&path, format!("{json}\n"))
                    .with_context(|| format!("cannot write {}", path.display()))?;
            }
            Ok(if result.collisions > 0 { 2 } else { 0 })
        }
    }
}
