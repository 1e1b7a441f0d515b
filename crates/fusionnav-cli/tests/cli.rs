//! End-to-end tests of the `fusionnav` binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "cli/hostile.rs"]
mod hostile;

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fusionnav/tests/data")
        .join(rel)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fusionnav"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(stdout(o).trim()).expect("stdout is one JSON object")
}

/// A path in the test folder with no file at it.
fn fresh(name: &str) -> PathBuf {
    let p = tmp(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fusionnav-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn info_json_has_the_documented_keys() {
    let o = run(&[
        "info",
        data("ros/tb3_sandbox.yaml").to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["width"], 384);
    assert_eq!(v["height"], 384);
    assert_eq!(v["resolution"], 0.05);
    assert_eq!(v["origin"], serde_json::json!([-10.0, -10.0, 0.0]));
    let total = v["free"].as_u64().unwrap()
        + v["occupied"].as_u64().unwrap()
        + v["unknown"].as_u64().unwrap();
    assert_eq!(total, 384 * 384);
}

#[test]
fn plan_json_reports_a_connected_path_in_file_coordinates() {
    let map = data("movingai/arena.map");
    let o = run(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start",
        "1,11",
        "--goal",
        "1,12",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["planner"], "astar");
    assert_eq!(v["found"], true);
    assert_eq!(v["length"], 1.0);
    assert_eq!(v["cells"], serde_json::json!([[1, 11], [1, 12]]));
    assert_eq!(v["waypoints"], serde_json::json!([[1, 11], [1, 12]]));
    for key in ["turns", "turning_angle_deg", "expanded", "planning_ms"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn plan_matches_a_scenario_optimal_length() {
    // arena.map.scen line 4: 1 13 -> 4 12, optimal 3.41421.
    let map = data("movingai/arena.map");
    for planner in ["astar", "dijkstra"] {
        let o = run(&[
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--start",
            "1,13",
            "--goal",
            "4,12",
            "--planner",
            planner,
            "--json",
        ]);
        let v = json(&o);
        assert!(
            (v["length"].as_f64().unwrap() - 3.41421).abs() < 1e-5,
            "{planner}"
        );
    }
}

#[test]
fn no_path_has_its_own_exit_code() {
    // den200d.map.scen, bucket 0: 100 176 -> 107 312 is written with length 0: unreachable.
    let map = data("movingai/den200d.map");
    let o = run(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start",
        "100,176",
        "--goal",
        "107,312",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert_eq!(json(&o)["found"], false);
}

#[test]
fn blocked_or_outside_endpoints_name_the_cell() {
    let map = data("movingai/arena.map");
    for (start, goal, named) in [
        ("0,0", "1,12", "(0, 0)"),
        ("1,11", "49,3", "(49, 3)"),
        ("1;11", "1,12", "--start"),
    ] {
        let o = run(&[
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--start",
            start,
            "--goal",
            goal,
        ]);
        assert_eq!(o.status.code(), Some(2), "{start} -> {goal}");
        assert!(stderr(&o).contains(named), "{}", stderr(&o));
    }
}

#[test]
fn ros_maps_take_world_coordinates() {
    let map = data("ros/tb3_sandbox.yaml");
    let o = run(&["info", map.to_str().unwrap(), "--json"]);
    assert!(o.status.success());
    // Two free points near the map centre (origin -10, -10; 0.05 m cells).
    let o = run(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--world",
        "--start=-0.5,-0.5",
        "--goal=0.5,0.5",
        "--json",
    ]);
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(3),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "plan",
        "--map",
        data("movingai/arena.map").to_str().unwrap(),
        "--world",
        "--start=1,1",
        "--goal=2,2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--world"));
}

#[test]
fn scen_checks_every_query_and_ends_with_the_plain_line() {
    let o = run(&[
        "scen",
        data("movingai/random-32-32-20-random-1.scen")
            .to_str()
            .unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().last(), Some("409 passed, 0 failed"));
    let o = run(&[
        "scen",
        data("movingai/den312d.map.scen").to_str().unwrap(),
        "--jsonl",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let first: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    for key in [
        "index", "start", "goal", "optimal", "length", "expanded", "micros",
    ] {
        assert!(first.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn scen_fails_when_the_planner_is_not_optimal_enough() {
    // With corner cutting allowed, paths get shorter than the benchmark's optimal lengths.
    let o = run(&[
        "scen",
        data("movingai/random-32-32-20-random-1.scen")
            .to_str()
            .unwrap(),
        "--diagonal",
        "any",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let last = stdout(&o).lines().last().unwrap().to_string();
    assert!(
        last.ends_with("failed") && !last.ends_with(" 0 failed"),
        "{last}"
    );
}

#[test]
fn figures_are_written_and_never_overwritten_without_force() {
    let svg = fresh("plan.svg");
    let png = fresh("plan.png");
    let map = data("movingai/arena.map");
    let args = [
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start",
        "1,13",
        "--goal",
        "4,12",
        "--svg",
        svg.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ];
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let o = run(&args);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"));
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(run(&forced).status.success());
}

#[test]
fn malformed_maps_name_the_file_and_line() {
    let bad = tmp("bad.map");
    std::fs::write(&bad, "type octile\nheight 2\nwidth 3\nmap\n...\n..\n").unwrap();
    let o = run(&["info", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("bad.map") && err.contains(":6"), "{err}");
}

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments/scenarios")
        .join(name)
}

#[test]
fn simulate_reports_the_documented_metrics_and_writes_trace_and_figure() {
    let trace = fresh("episode.csv");
    let svg = fresh("episode.svg");
    let s = scenario("paper-dynamic.toml");
    let o = run(&[
        "simulate",
        s.to_str().unwrap(),
        "--json",
        "--trace",
        trace.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    for key in [
        "outcome",
        "path_length",
        "nav_time_s",
        "planning_ms_total",
        "cycle_ms_mean",
        "cycle_ms_max",
        "min_clearance",
        "replans",
        "collisions",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["outcome"], "reached");
    let csv = std::fs::read_to_string(&trace).unwrap();
    assert!(csv.starts_with("time,x,y,yaw,v,omega,subgoal_x,subgoal_y,braking\n"));
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains("trajectory"));
    // The same scenario gives the same trace, byte for byte.
    let again = fresh("episode-again.csv");
    assert!(run(&[
        "simulate",
        s.to_str().unwrap(),
        "--trace",
        again.to_str().unwrap()
    ])
    .status
    .success());
    assert_eq!(
        std::fs::read(&trace).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

#[test]
fn simulate_rejects_unknown_methods_and_bad_scenarios() {
    let s = scenario("paper-static.toml");
    let o = run(&["simulate", s.to_str().unwrap(), "--method", "rrt"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--method"), "{}", stderr(&o));
    let bad = tmp("bad-scenario.toml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&s).unwrap() + "\nspeeed = 3\n",
    )
    .unwrap();
    let o = run(&["simulate", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("speeed"), "{}", stderr(&o));
}

#[test]
fn experiment_global_prints_every_paper_map_with_the_ablation() {
    let scen = data("movingai/random-32-32-20-random-1.scen");
    let o = run(&[
        "experiment",
        "global",
        "--repeats",
        "2",
        "--scen",
        scen.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let maps = v["maps"].as_array().unwrap();
    assert_eq!(maps.len(), 4);
    for m in maps {
        assert_eq!(m["ablation"].as_array().unwrap().len(), 10);
        assert!(m["t_test"]["p_value"].as_f64().is_some());
    }
    assert!(!v["movingai"]["rows"].as_array().unwrap().is_empty());
    let o = run(&["experiment", "global", "--repeats", "2"]);
    assert!(stdout(&o).contains("paper: improved A*"));
}

#[test]
fn scen_with_the_improved_planner_reports_ratios_to_optimal() {
    let o = run(&[
        "scen",
        data("movingai/room-32-32-4-random-1.scen")
            .to_str()
            .unwrap(),
        "--planner",
        "improved",
        "--no-turn-cost",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("length / optimal") && out.contains("expanded / conventional A*"),
        "{out}"
    );
    let o = run(&[
        "plan",
        "--map",
        data("movingai/arena.map").to_str().unwrap(),
        "--start",
        "1,13",
        "--goal",
        "4,12",
        "--no-prune",
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "improved-only flags need --planner improved"
    );
}

#[test]
fn tune_writes_weights_that_simulate_reads_and_never_overwrites() {
    let out = fresh("tuned.toml");
    let csv = fresh("convergence.csv");
    let s = scenario("paper-dynamic.toml");
    let args = [
        "tune",
        "--scenarios",
        s.to_str().unwrap(),
        "--population",
        "4",
        "--generations",
        "2",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ];
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("[weights]") && text.contains("heading"),
        "{text}"
    );
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 3); // header + 2 generations
    let o = run(&args);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        text,
        "the weights file was not touched"
    );
    let o = run(&[
        "simulate",
        s.to_str().unwrap(),
        "--weights",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(4),
        "{}",
        stderr(&o)
    );
    assert!(json(&o).get("outcome").is_some());
}

#[test]
fn compare_prints_table9_rows_for_the_three_methods() {
    let s = scenario("paper-static.toml");
    let o = run(&["compare", "--scenarios", s.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let methods: Vec<&str> = v["methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["astar-dwa", "m-astar-dwa", "astar-ga-dwa"]);
    assert_eq!(v["reductions"].as_array().unwrap().len(), 2);
}

#[test]
fn generate_is_deterministic_and_refuses_to_overwrite() {
    let dir = tmp("generated");
    let _ = std::fs::remove_dir_all(&dir);
    let o = run(&[
        "generate",
        "--out",
        dir.to_str().unwrap(),
        "--prefix",
        "g",
        "--seeds",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read(dir.join("g-005.toml")).unwrap();
    let o = run(&[
        "generate",
        "--out",
        dir.to_str().unwrap(),
        "--prefix",
        "g",
        "--seeds",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&[
        "generate",
        "--out",
        dir.to_str().unwrap(),
        "--prefix",
        "g",
        "--seeds",
        "5",
        "--force",
    ]);
    assert!(o.status.success());
    assert_eq!(std::fs::read(dir.join("g-005.toml")).unwrap(), first);
}

#[test]
fn robot_radius_keeps_the_path_away_from_obstacles() {
    let map = data("ros/tb3_sandbox.yaml");
    let base = [
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--world",
        "--start=-1.5,-0.5",
        "--goal=1.5,0.5",
        "--json",
    ];
    let plain = json(&run(&base));
    let mut wide = base.to_vec();
    wide.extend(["--robot-radius", "0.2"]);
    let o = run(&wide);
    assert!(o.status.success(), "{}", stderr(&o));
    let inflated = json(&o);
    assert!(inflated["length"].as_f64().unwrap() >= plain["length"].as_f64().unwrap());
    let mut bad = base.to_vec();
    bad.extend(["--robot-radius", "-1"]);
    let o = run(&bad);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--robot-radius"));
}

#[test]
fn jps_is_optimal_on_a_scenario_and_reports_unreachable_pairs() {
    let o = run(&[
        "scen",
        data("movingai/den200d.map.scen").to_str().unwrap(),
        "--planner",
        "jps",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.last(), Some(&"1047 passed, 0 failed"));
    assert!(
        out.contains("10 unreachable pairs reported as no path"),
        "{out}"
    );
    // plan: the arena query of the test above, same optimal length.
    let o = run(&[
        "plan",
        "--map",
        data("movingai/arena.map").to_str().unwrap(),
        "--start",
        "1,13",
        "--goal",
        "4,12",
        "--planner",
        "jps",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["planner"], "jps");
    assert!((v["length"].as_f64().unwrap() - 3.41421).abs() < 1e-4);
    let o = run(&[
        "plan",
        "--map",
        data("movingai/arena.map").to_str().unwrap(),
        "--start",
        "1,13",
        "--goal",
        "4,12",
        "--planner",
        "jps",
        "--diagonal",
        "any",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no-corner-cutting"), "{}", stderr(&o));
}

#[test]
fn search_limits_give_a_clear_answer_for_every_planner() {
    for planner in ["astar", "dijkstra", "improved", "jps"] {
        let o = run(&[
            "plan",
            "--map",
            data("movingai/den312d.map").to_str().unwrap(),
            "--start",
            "10,11",
            "--goal",
            "60,78",
            "--planner",
            planner,
            "--max-expansions",
            "2",
        ]);
        assert_eq!(o.status.code(), Some(1), "{planner}");
        assert!(
            stderr(&o).contains("limit of 2 expansions"),
            "{planner}: {}",
            stderr(&o)
        );
    }
    let o = run(&[
        "plan",
        "--map",
        data("movingai/den312d.map").to_str().unwrap(),
        "--start",
        "10,11",
        "--goal",
        "60,78",
        "--time-limit",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--time-limit"), "{}", stderr(&o));
}

#[test]
fn scen_compare_checks_four_planners_side_by_side() {
    let o = run(&[
        "scen",
        data("movingai/room-32-32-4-random-1.scen")
            .to_str()
            .unwrap(),
        "--compare",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for name in [
        "jps (fusionnav)",
        "astar (fusionnav)",
        "pathfinding::astar",
        "grid_pathfinding JPS",
    ] {
        let line = out
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("{out}"));
        let wrong: usize = line.split_whitespace().last().unwrap().parse().unwrap();
        if !name.starts_with("grid_pathfinding") {
            assert_eq!(wrong, 0, "{line}");
        }
    }
}
