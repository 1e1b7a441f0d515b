//! End-to-end tests of the `fusionnav` binary: one test binary, the commands' tests here and
//! in `cli/`, the shared helpers and the argument builder in `cli/support.rs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "cli/demo.rs"]
mod demo;
#[path = "cli/hostile.rs"]
mod hostile;
#[path = "cli/support.rs"]
mod support;

use support::*;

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
fn simulate_print_config_names_every_value_and_its_source_then_exits() {
    // A TurtleBot3 given only its size and limits, on a 0.05 m ROS map: derived distances.
    let s = data("robot/tb3_sandbox-tb3-1-0.toml");
    let svg = fresh("print-config.svg");
    let o = run(&[
        "simulate",
        s.to_str().unwrap(),
        "--print-config",
        "--method",
        "m-astar-dwa",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let line = |key: &str| {
        out.lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .unwrap_or_else(|| panic!("no {key} in\n{out}"))
            .to_string()
    };
    assert!(line("robot.max_vel_x").ends_with(" file"), "{out}");
    assert!(
        line("navigator.d_th").contains("0.21")
            && line("navigator.d_th").ends_with("derived: max(2 r, res)")
    );
    assert!(line("dwa.collision_radius").contains("derived: r + obstacle_inset"));
    assert!(line("costmap.inflation_radius").contains("derived: r_i + min(max(2 r, 3 res)"));
    assert!(line("dwa.predict_time").contains("derived: max(lookahead / v"));
    assert!(line("sim.goal_tolerance").contains("0.105"));
    assert!(
        !svg.exists(),
        "--print-config simulates nothing and writes nothing"
    );
    // The paper scenario: the paper's values, nothing derived.
    let s = scenario("paper-static.toml");
    let o = run(&["simulate", s.to_str().unwrap(), "--print-config", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let rows = v["settings"].as_array().unwrap();
    let d_th = rows.iter().find(|r| r["key"] == "navigator.d_th").unwrap();
    assert_eq!(
        (d_th["value"].as_str(), d_th["source"].as_str()),
        (Some("1"), Some("default"))
    );
    assert!(rows
        .iter()
        .filter(|r| r["key"]
            .as_str()
            .is_some_and(|k| k.starts_with("dwa.") || k.starts_with("navigator.")))
        .all(|r| !r["source"].as_str().unwrap().starts_with("derived")));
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
fn tune_at_mover_phases_names_each_run_as_bench_nav_does() {
    let out = fresh("tuned-phases.toml");
    let s = scenario("paper-dynamic.toml");
    let o = run(&[
        "tune",
        "--scenarios",
        s.to_str().unwrap(),
        "--population",
        "2",
        "--generations",
        "1",
        "--mover-phases",
        "0,2.5",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("# scenarios: "))
        .unwrap_or_else(|| panic!("{text}"));
    assert_eq!(
        line,
        "# scenarios: paper-dynamic (mover phase 0 s), paper-dynamic (mover phase 2.5 s)"
    );
}

#[test]
fn tune_with_every_critic_a_gene_tunes_path_and_time_to_collision_too() {
    let out = fresh("tuned-all.toml");
    let csv = fresh("convergence-all.csv");
    let s = scenario("paper-dynamic.toml");
    let tune = |genes: &str, out: &Path, csv: &Path| {
        run(&[
            "tune",
            "--scenarios",
            s.to_str().unwrap(),
            "--population",
            "4",
            "--generations",
            "2",
            "--genes",
            genes,
            "--out",
            out.to_str().unwrap(),
            "--csv",
            csv.to_str().unwrap(),
            "--force",
        ])
    };
    let o = tune("all", &out, &csv);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.ends_with("velocity,heading,clearance,path,time_to_collision"),
        "{header}"
    );
    let weights: toml::Value = toml::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let w = &weights["weights"];
    // Random genes in [0, 1]: with every critic a gene, path and time_to_collision are drawn too.
    assert!(w["path"].as_float().unwrap() > 0.0, "{w}");
    assert!(w["time_to_collision"].as_float().unwrap() > 0.0, "{w}");
    // The paper's genome leaves them at astar-ga-dwa's defaults.
    let o = tune("paper", &out, &csv);
    assert!(o.status.success(), "{}", stderr(&o));
    let weights: toml::Value = toml::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(weights["weights"]["path"].as_float(), Some(0.0));
    assert_eq!(
        weights["weights"]["time_to_collision"].as_float(),
        Some(0.0)
    );
    let header = std::fs::read_to_string(&csv).unwrap();
    assert!(header
        .lines()
        .next()
        .unwrap()
        .ends_with("heading,clearance"));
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
    let dir = folder("generated");
    let gen = fusionnav("generate")
        .flag("--out", &dir)
        .flag("--prefix", "g")
        .flag("--seeds", "5");
    let o = gen.run();
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read(dir.join("g-005.toml")).unwrap();
    assert_eq!(gen.run().status.code(), Some(2));
    assert!(gen.clone().arg("--force").run().status.success());
    assert_eq!(std::fs::read(dir.join("g-005.toml")).unwrap(), first);
    // The file is the schema's: it loads, and names its map and coordinates.
    let text = String::from_utf8(first).unwrap();
    assert!(text.contains("map = \"g-005.txt\"") && text.contains("coordinates = \"paper\""));
    let o = fusionnav("simulate")
        .arg(dir.join("g-005.toml"))
        .arg("--print-config")
        .run();
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `plan` on the TurtleBot3 sandbox from (-1.5, -0.5) m to (1.5, 0.5) m, with more flags.
fn sandbox_world_plan(extra: &[&str]) -> Output {
    let map = data("ros/tb3_sandbox.yaml");
    let mut args = vec![
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--world",
        "--start=-1.5,-0.5",
        "--goal=1.5,0.5",
    ];
    args.extend(extra);
    run(&args)
}

#[test]
fn robot_radius_keeps_the_path_away_from_obstacles() {
    let plain = json(&sandbox_world_plan(&["--json"]));
    let o = sandbox_world_plan(&["--json", "--robot-radius", "0.2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let inflated = json(&o);
    assert!(inflated["length"].as_f64().unwrap() >= plain["length"].as_f64().unwrap());
    let o = sandbox_world_plan(&["--json", "--robot-radius", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--robot-radius"));
}

#[test]
fn plan_on_a_costmap_keeps_clear_of_walls() {
    for planner in ["astar", "improved"] {
        let plain = json(&sandbox_world_plan(&["--json", "--planner", planner]));
        let o = sandbox_world_plan(&[
            "--json",
            "--planner",
            planner,
            "--costmap",
            "--robot-radius",
            "0.2",
            "--inflation-radius",
            "0.6",
            "--cost-scaling-factor",
            "4",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v = json(&o);
        assert_eq!(v["found"], true);
        assert_eq!(v["costmap"]["inscribed_radius"], 0.2);
        assert_eq!(v["costmap"]["inflation_radius"], 0.6);
        assert_eq!(v["costmap"]["cost_scaling_factor"], 4.0);
        // Every path cell more than the robot radius from an obstacle.
        assert!(v["clearance_min"].as_f64().unwrap() > 0.2, "{v}");
        if planner == "astar" {
            // The shortest path is no longer than the costmap's.
            assert!(plain["length"].as_f64().unwrap() <= v["length"].as_f64().unwrap() + 1e-9);
        }
    }
    // The text output names the costmap; JPS refuses it; flags need --costmap.
    let o = sandbox_world_plan(&["--costmap", "--robot-radius", "0.2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("costmap            inscribed 0.2 m"),
        "{}",
        stdout(&o)
    );
    let o = sandbox_world_plan(&["--costmap", "--planner", "jps"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("cannot search a costmap"),
        "{}",
        stderr(&o)
    );
    let o = sandbox_world_plan(&["--inflation-radius", "0.6"]);
    assert_eq!(o.status.code(), Some(2));
    let o = sandbox_world_plan(&[
        "--costmap",
        "--robot-radius",
        "0.5",
        "--inflation-radius",
        "0.3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("inflation_radius"), "{}", stderr(&o));
}

#[test]
fn world_positions_come_back_in_metres_with_the_cells_beside_them() {
    let map = data("ros/tb3_sandbox.yaml");
    let v = json(&sandbox_world_plan(&["--json"]));
    assert_eq!(v["frame"], "map (metres)");
    // Cell centres: origin -10 m, 0.05 m cells, ROS cells from the lower-left.
    assert_eq!(v["start"], serde_json::json!([-1.475, -0.475]));
    assert_eq!(v["start_cell"], serde_json::json!([170, 190]));
    let wp = v["waypoints"].as_array().unwrap();
    let cells = v["waypoint_cells"].as_array().unwrap();
    assert_eq!(wp.len(), cells.len());
    for (w, c) in wp.iter().zip(cells) {
        for k in 0..2 {
            let m = w[k].as_f64().unwrap();
            let cell = c[k].as_f64().unwrap();
            assert!(
                (m - (-10.0 + (cell + 0.5) * 0.05)).abs() < 1e-9,
                "{w} vs {c}"
            );
        }
    }
    assert_eq!(
        v["path"].as_array().unwrap().len(),
        v["cells"].as_array().unwrap().len()
    );
    let text = stdout(&sandbox_world_plan(&[]));
    assert!(
        text.contains("waypoints (m)      (-1.475,-0.475) "),
        "{text}"
    );
    assert!(text.trim_end().ends_with("(1.525,0.525)"), "{text}");
    // Without --world, cells in the file's convention.
    let cells_only = json(&run(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start=170,190",
        "--goal=230,210",
        "--json",
    ]));
    assert_eq!(cells_only["start"], serde_json::json!([170, 190]));
    assert!(cells_only.get("waypoint_cells").is_none());
}

#[test]
fn info_says_the_origin_yaw_is_applied() {
    let map = data("ros/testmap.yaml");
    let o = run(&["info", map.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("origin yaw  1 rad (57.30 deg), applied"),
        "{text}"
    );
    let v = json(&run(&["info", map.to_str().unwrap(), "--json"]));
    assert_eq!(v["origin_yaw_applied"], true);
    let flat = stdout(&run(&[
        "info",
        data("ros/tb3_sandbox.yaml").to_str().unwrap(),
    ]));
    assert!(flat.contains("origin yaw  0 rad (applied"), "{flat}");
}

/// One HTTP/1.0 GET on 127.0.0.1:port: (status line, body).
fn http_get(port: u16, path: &str) -> (String, String) {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(std::time::Duration::from_secs(30)))
        .unwrap();
    write!(s, "GET {path} HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n").unwrap();
    let mut reply = String::new();
    s.read_to_string(&mut reply).unwrap();
    let status = reply.lines().next().unwrap_or("").to_string();
    let body = reply
        .split_once("\r\n\r\n")
        .map_or(String::new(), |(_, b)| b.to_string());
    (status, body)
}

#[test]
fn view_serves_the_episode_page_on_loopback_and_writes_it_on_request() {
    let dir = tmp("view-episode");
    let _ = std::fs::remove_dir_all(&dir);
    let scen = scenario("paper-static-blocked.toml");
    let o = run(&[
        "simulate",
        scen.to_str().unwrap(),
        "--episode",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("episode.json").is_file() && dir.join("viewer.html").is_file());
    // --html: the page of a scenario, simulated now; self-contained.
    let page = fresh("view.html");
    let o = run(&[
        "view",
        scen.to_str().unwrap(),
        "--html",
        page.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("id=\"episode-data\"") && html.contains("fusionnavViewer"));
    assert!(!html.contains("http://") && !html.contains("https://") && !html.contains("src=\""));
    let o = run(&[
        "view",
        scen.to_str().unwrap(),
        "--html",
        page.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "overwrote without --force");
    // Serving the recorded folder: the port is printed, / is the page, the rest is 404.
    let mut child = Command::new(env!("CARGO_BIN_EXE_fusionnav"))
        .args(["view", dir.to_str().unwrap(), "--port", "0"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stdout.take().unwrap()),
        &mut line,
    )
    .unwrap();
    let port: u16 = line
        .trim()
        .strip_prefix("serving http://127.0.0.1:")
        .and_then(|r| r.split('/').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no port in {line:?}"));
    let (status, body) = http_get(port, "/");
    let (json_status, data) = http_get(port, "/episode.json");
    let (missing, _) = http_get(port, "/nothing");
    let _ = child.kill();
    let _ = child.wait();
    assert!(status.contains("200"), "{status}");
    assert!(body.contains("<input type=\"range\" id=\"slider\""));
    assert!(json_status.contains("200"), "{json_status}");
    let v: serde_json::Value = serde_json::from_str(&data).unwrap();
    assert_eq!(v["plans"].as_array().unwrap().len(), 3);
    assert!(missing.contains("404"), "{missing}");
    // A folder without an episode names the file it needs.
    let empty = tmp("view-empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = run(&["view", empty.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("episode.json"), "{}", stderr(&o));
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

/// Runs `args` with `--shard K/3` for K = 1, 2, 3 into files, merges them (out of order) with
/// `--json`, and returns the merged stdout and that of one run with `--json`.
fn three_shards_and_one_run(name: &str, args: &[&str]) -> (Vec<u8>, Vec<u8>, Vec<PathBuf>) {
    let mut files = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let mut a = args.to_vec();
        a.extend(["--no-timings", "--shard", &shard]);
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        let f = tmp(&format!("{name}-{k}.json"));
        std::fs::write(&f, &o.stdout).unwrap();
        files.push(f);
    }
    let order = [&files[2], &files[0], &files[1]];
    let mut m = vec!["merge", "--json"];
    m.extend(order.iter().map(|f| f.to_str().unwrap()));
    let merged = run(&m);
    assert!(merged.status.success(), "{}", stderr(&merged));
    let mut a = args.to_vec();
    a.extend(["--no-timings", "--json"]);
    let one = run(&a);
    assert!(one.status.success(), "{}", stderr(&one));
    (merged.stdout, one.stdout, files)
}

#[test]
fn scen_shards_merge_to_the_single_runs_json_byte_for_byte() {
    let scen = data("movingai/room-32-32-4-random-1.scen");
    let args = ["scen", scen.to_str().unwrap(), "--planner", "improved"];
    let (merged, one, files) = three_shards_and_one_run("scen", &args);
    assert!(!one.is_empty());
    assert!(merged == one, "merged shards differ from one run");
    let v: serde_json::Value = serde_json::from_slice(&one).unwrap();
    assert_eq!(v["queries"].as_array().unwrap().len(), 341);
    // Missing or repeated shards are refused, naming what is wrong.
    let o = run(&[
        "merge",
        files[0].to_str().unwrap(),
        files[1].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("shards 1 to 3"), "{}", stderr(&o));
    let o = run(&["scen", scen.to_str().unwrap(), "--shard", "4/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("K/N"), "{}", stderr(&o));
}

#[test]
fn compare_shards_merge_to_the_single_runs_json_byte_for_byte() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/heldout");
    let s: Vec<String> = ["heldout-101.toml", "heldout-102.toml", "heldout-103.toml"]
        .iter()
        .map(|f| dir.join(f).to_str().unwrap().to_string())
        .collect();
    // The paper profile: this test is about sharding, and these scenarios' Table 9 figures in the
    // README are the paper navigator's (the robust one is measured by `bench-nav`).
    let args = [
        "compare",
        "--scenarios",
        &s[0],
        &s[1],
        &s[2],
        "--profile",
        "paper",
    ];
    let (merged, one, files) = three_shards_and_one_run("compare", &args);
    assert!(merged == one, "merged shards differ from one run");
    let v: serde_json::Value = serde_json::from_slice(&one).unwrap();
    assert_eq!(v["runs"].as_array().unwrap().len(), 9);
    assert_eq!(v["paired"].as_array().unwrap().len(), 2);
    // Not the paper's scenarios: per-scenario paired ratios, no pooled mean ± sd.
    let o = run(&[
        "merge",
        files[0].to_str().unwrap(),
        files[1].to_str().unwrap(),
        files[2].to_str().unwrap(),
    ]);
    let out = stdout(&o);
    assert!(
        out.contains("paired per scenario") && !out.contains("path length/m"),
        "{out}"
    );
    // A scen shard and compare shards do not merge.
    let scen = tmp("scen-for-mixing.json");
    let o = run(&[
        "scen",
        data("movingai/room-32-32-4-random-1.scen")
            .to_str()
            .unwrap(),
        "--shard",
        "1/3",
    ]);
    std::fs::write(&scen, &o.stdout).unwrap();
    let o = run(&[
        "merge",
        scen.to_str().unwrap(),
        files[1].to_str().unwrap(),
        files[2].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("shard"), "{}", stderr(&o));
}

#[test]
fn adaptive_heuristic_sign_from_flags_and_config() {
    let map = data("movingai/den312d.map");
    let plan = |extra: &[&str]| {
        let mut a = vec![
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--start",
            "10,11",
            "--goal",
            "60,78",
            "--planner",
            "improved",
            "--json",
        ];
        a.extend(extra);
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        json(&o)["expanded"].as_u64().unwrap()
    };
    let neg = plan(&["--adaptive-heuristic", "exp-neg", "--no-detour-guard"]);
    let pos = plan(&["--adaptive-heuristic", "exp-pos", "--no-detour-guard"]);
    assert!(pos < neg, "exp-pos {pos} vs exp-neg {neg}");
    let cfg = tmp("exp-neg.toml");
    std::fs::write(
        &cfg,
        "adaptive_heuristic = \"exp-neg\"\ndetour_guard = false\n",
    )
    .unwrap();
    assert_eq!(plan(&["--config", cfg.to_str().unwrap()]), neg);
    let o = run(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start",
        "10,11",
        "--goal",
        "60,78",
        "--planner",
        "improved",
        "--adaptive-heuristic",
        "exp-pos",
        "--no-adaptive-heuristic",
    ]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::write(&cfg, "adaptive_heuristic = \"negative\"\n").unwrap();
    let o = run(&[
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--start",
        "10,11",
        "--goal",
        "60,78",
        "--planner",
        "improved",
        "--config",
        cfg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("adaptive_heuristic"), "{}", stderr(&o));
}

#[test]
fn bench_nav_counts_every_episode_once_per_method() {
    // Two 1 m training scenarios (never the held-out set), robust profile only.
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-train");
    let dir = tmp("bench-nav-set");
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["train-open-1m-001", "train-caves-1m-001"] {
        for ext in ["toml", "txt"] {
            let file = format!("{name}.{ext}");
            std::fs::copy(src.join(&file), dir.join(&file)).unwrap();
        }
    }
    let o = run(&[
        "bench-nav",
        dir.to_str().unwrap(),
        "--profiles",
        "robust",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let names: Vec<&str> = v["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    assert_eq!(v["reference"], "m-astar-dwa/robust");
    let rows = v["rows"].as_array().unwrap();
    let methods: Vec<&str> = rows.iter().map(|r| r["method"].as_str().unwrap()).collect();
    assert_eq!(methods, ["astar-dwa", "m-astar-dwa", "astar-ga-dwa"]);
    for r in rows {
        assert_eq!(r["profile"], "robust");
        let count = |k: &str| r[k]["count"].as_u64().unwrap();
        let total = r["reached"]["total"].as_u64().unwrap();
        assert_eq!(total, 2);
        assert_eq!(
            count("reached") + count("collision") + count("stuck") + count("timeout"),
            total,
            "{r}"
        );
        let (low, high) = (
            r["reached"]["low"].as_f64().unwrap(),
            r["reached"]["high"].as_f64().unwrap(),
        );
        assert!(0.0 <= low && low <= high && high <= 1.0, "{r}");
    }
    // The reference row's time ratio is 1 over the scenarios it reached.
    let reference = &rows[1];
    if reference["paired"].as_u64().unwrap() > 0 {
        assert_eq!(reference["median_time_ratio"].as_f64(), Some(1.0));
    }
    let failures = v["failures"].as_array().unwrap().len() as u64;
    let failed: u64 = rows
        .iter()
        .map(|r| 2 - r["reached"]["count"].as_u64().unwrap())
        .sum();
    assert_eq!(failures, failed);
    // The same set at two mover phases: every episode counted once per phase, and each phase
    // the same run as `simulate --mover-phase`.
    let o = run(&[
        "bench-nav",
        dir.to_str().unwrap(),
        "--profiles",
        "robust",
        "--mover-phases",
        "0,7",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let phased = json(&o);
    assert_eq!(phased["phases"], serde_json::json!([0.0, 7.0]));
    let phased_failures: Vec<&str> = phased["failures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for (r, r0) in phased["rows"].as_array().unwrap().iter().zip(rows) {
        let per: Vec<u64> = r["reached_per_phase"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_u64().unwrap())
            .collect();
        assert_eq!(r["reached"]["total"], 4, "{r}");
        assert_eq!(
            per.iter().sum::<u64>(),
            r["reached"]["count"].as_u64().unwrap()
        );
        assert_eq!(per[0], r0["reached"]["count"].as_u64().unwrap(), "{r}");
        let (some, every) = (
            r["reached_at_some_phase"].as_u64().unwrap(),
            r["reached_at_every_phase"].as_u64().unwrap(),
        );
        assert!(every <= per[0].min(per[1]) && some >= per[0].max(per[1]) && some <= 2);
    }
    for name in &names {
        let file = dir.join(format!("{name}.toml"));
        let o = run(&[
            "simulate",
            file.to_str().unwrap(),
            "--profile",
            "robust",
            "--mover-phase",
            "7",
            "--json",
        ]);
        // (The exit status says how the episode ended.)
        let v = json(&o);
        let prefix = format!("astar-ga-dwa/robust {name} (mover phase 7 s): ");
        let failure = phased_failures.iter().find(|f| f.starts_with(&prefix));
        if v["outcome"] == "reached" && v["collisions"] == 0 {
            assert_eq!(failure, None);
        } else {
            let reason = v["reason"].as_str().unwrap();
            assert_eq!(failure, Some(&format!("{prefix}{reason}").as_str()));
        }
    }
    // A folder without scenarios is an error, not an empty table.
    let empty = tmp("bench-nav-empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = run(&["bench-nav", empty.to_str().unwrap(), "--profiles", "robust"]);
    assert!(!o.status.success());
}
