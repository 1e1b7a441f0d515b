//! Records one episode of a scenario as a rosbag2 directory, as `fusionnav simulate --rosbag`
//! does, without the CLI: `cargo run --release -p fusionnav-ros2 --example record_bag --
//! SCENARIO.toml DIR`. Prints the episode's metrics as JSON (with `final_pose` and `plans`).

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let [_, scenario, dir] = args.as_slice() else {
        anyhow::bail!("usage: record_bag SCENARIO.toml DIR");
    };
    let s = fusionnav::sim::Scenario::load(std::path::Path::new(scenario))?;
    let e = fusionnav::sim::run_episode(&s, fusionnav::nav::Method::AStarGaDwa, None)?;
    fusionnav_ros2::record::record_episode(&s, &e, std::path::Path::new(dir))?;
    let mut v = serde_json::to_value(e.metrics)?;
    v["final_pose"] = serde_json::json!([e.final_pose.x, e.final_pose.y, e.final_pose.theta]);
    v["plans"] = serde_json::json!(e.plans.len());
    println!("{v}");
    Ok(())
}
