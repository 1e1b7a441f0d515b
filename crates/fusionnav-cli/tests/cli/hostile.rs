//! Hostile input and careless use (issue 12): each case gets a clear error naming the limit or
//! the flag, a bounded run, or the right answer, with the exit code of the documented table.

use super::support::{data, folder, run, s, scenario, stderr, stdout, text_map};
use std::path::{Path, PathBuf};
use std::process::Output;

fn expect(o: &Output, code: i32, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// The files in a folder, sorted (temporary files included, so none may be left).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The text of a shipped scenario with its map path made absolute, to be written elsewhere.
fn scenario_text(name: &str) -> String {
    std::fs::read_to_string(scenario(name))
        .unwrap()
        .replace("../maps/", &format!("{}/", s(&scenario("../maps"))))
}

const YAML_TAIL: &str =
    "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n";

/// A 3 x 2 white PGM and a YAML naming it, with `resolution` and an optional BOM.
fn ros_map(dir: &Path, resolution: &str, bom: bool) -> PathBuf {
    std::fs::write(
        dir.join("m.pgm"),
        "P2\n3 2\n255\n255 255 255\n255 255 255\n",
    )
    .unwrap();
    let yaml = dir.join("m.yaml");
    let text = format!(
        "{}image: m.pgm\nresolution: {resolution}\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n",
        if bom { "\u{feff}" } else { "" }
    );
    std::fs::write(&yaml, text).unwrap();
    yaml
}

#[test]
fn yaml_aliases_are_refused_before_they_expand() {
    let d = folder("laughs");
    let mut bomb = String::from(
        "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n",
    );
    for (i, name) in ["b", "c", "d", "e", "f", "g", "h", "i"].iter().enumerate() {
        let prev = ["a", "b", "c", "d", "e", "f", "g", "h"][i];
        let refs = vec![format!("*{prev}"); 9].join(",");
        bomb.push_str(&format!("{name}: &{name} [{refs}]\n"));
    }
    bomb.push_str("image: m.pgm\n");
    bomb.push_str(YAML_TAIL);
    let yaml = d.join("bomb.yaml");
    std::fs::write(&yaml, bomb).unwrap();
    expect(&run(&["info", s(&yaml)]), 1, &["bomb.yaml:1", "aliases"]);
    let deep = d.join("deep.yaml");
    std::fs::write(
        &deep,
        format!("x: {}{}\n", "[".repeat(100), "]".repeat(100)),
    )
    .unwrap();
    expect(&run(&["info", s(&deep)]), 1, &["nested deeper"]);
}

/// A PNG holding only a header that claims `w` x `h` grey pixels.
fn png_header(w: u32, h: u32) -> Vec<u8> {
    fn crc(bytes: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in bytes {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut chunk = b"IHDR".to_vec();
    chunk.extend(w.to_be_bytes());
    chunk.extend(h.to_be_bytes());
    chunk.extend([8, 0, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(13u32.to_be_bytes());
    png.extend(&chunk);
    png.extend(crc(&chunk).to_be_bytes());
    // An empty first IDAT: the header is complete, the pixels are missing.
    png.extend(0u32.to_be_bytes());
    png.extend(b"IDAT");
    png.extend(crc(b"IDAT").to_be_bytes());
    png
}

#[test]
fn a_huge_image_is_refused_from_its_header_and_max_cells_is_a_flag() {
    let d = folder("huge");
    std::fs::write(d.join("big.png"), png_header(20_000, 20_000)).unwrap();
    let yaml = d.join("big.yaml");
    std::fs::write(&yaml, format!("image: big.png\n{YAML_TAIL}")).unwrap();
    expect(
        &run(&["info", s(&yaml)]),
        1,
        &["big.png", "20000 x 20000", "268435456 cells", "--max-cells"],
    );
    // The flag moves the limit: a 384 x 384 map is refused under --max-cells 1000.
    let sandbox = data("ros/tb3_sandbox.yaml");
    expect(
        &run(&["info", s(&sandbox), "--max-cells", "1000"]),
        1,
        &["384 x 384", "--max-cells"],
    );
    let arena = data("movingai/arena.map");
    expect(
        &run(&["info", s(&arena), "--max-cells", "1000"]),
        1,
        &["arena.map", "--max-cells"],
    );
    assert!(run(&["info", s(&sandbox), "--max-cells", "200000"])
        .status
        .success());
}

#[test]
fn an_endless_file_is_read_only_up_to_the_limit() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    expect(
        &run(&[
            "info",
            "/dev/zero",
            "--format",
            "movingai",
            "--max-input-bytes",
            "100000",
        ]),
        1,
        &["/dev/zero", "100000 bytes", "--max-input-bytes"],
    );
}

#[test]
fn a_huge_ga_is_refused_before_any_allocation() {
    let o = run(&[
        "tune",
        "--scenarios",
        s(&scenario("paper-dynamic.toml")),
        "--population",
        "1000000000",
    ]);
    expect(&o, 2, &["1000000000 x 30", "--max-ga-evaluations"]);
}

/// `paper-dynamic.toml` with `extra` lines added under its `[sim]` table or as a `[dwa]` table.
fn variant(dir: &Path, name: &str, sim: &str, dwa: &str) -> PathBuf {
    let text = scenario_text("paper-dynamic.toml");
    let mut out = String::new();
    for line in text.lines() {
        if !(sim.contains("time_limit") && line.starts_with("time_limit")) {
            out.push_str(line);
            out.push('\n');
        }
        if line == "[sim]" {
            out.push_str(sim);
        }
    }
    if !dwa.is_empty() {
        out.push_str("\n[dwa]\n");
        out.push_str(dwa);
    }
    let p = dir.join(name);
    std::fs::write(&p, out).unwrap();
    p
}

#[test]
fn unbounded_episodes_are_refused_with_the_limit_named() {
    let d = folder("episodes");
    let tl = variant(&d, "tl.toml", "time_limit = 1e20\n", "");
    expect(
        &run(&["simulate", s(&tl)]),
        1,
        &["tl.toml", "1e20", "--max-sim-steps"],
    );
    let cp = variant(&d, "cp.toml", "", "control_period = 1e-7\n");
    expect(
        &run(&["simulate", s(&cp)]),
        1,
        &["cp.toml", "--max-sim-steps"],
    );
    let fine = variant(
        &d,
        "fine.toml",
        "",
        "speed_resolution = 1e-9\nyaw_rate_resolution_deg = 1e-9\nmax_speed_samples = 10000\nmax_yaw_rate_samples = 10000\n",
    );
    expect(
        &run(&["simulate", s(&fine)]),
        1,
        &["fine.toml", "--max-rollout-steps"],
    );
    // compare and tune check every scenario the same way, before any episode.
    expect(
        &run(&["compare", "--scenarios", s(&tl)]),
        1,
        &["--max-sim-steps"],
    );
    expect(
        &run(&["tune", "--scenarios", s(&fine)]),
        1,
        &["--max-rollout-steps"],
    );
}

#[test]
fn outputs_are_checked_before_the_work() {
    let d = folder("outputs");
    let sc = scenario("paper-dynamic.toml");
    let o = |args: &[&str]| run(args);
    // A wrong extension, a missing folder, two flags naming one file: refused at once, and
    // nothing is written (the GA of 20 x 30 would take seconds; these take none).
    let (jpg, w, nodir) = (d.join("conv.jpg"), d.join("w.toml"), d.join("nodir/p.svg"));
    for (flag, file, needles) in [
        ("--plot", &jpg, &["--plot", "conv.jpg", ".svg or .png"][..]),
        ("--plot", &nodir, &["--plot", "does not exist"]),
        ("--csv", &w, &["--csv", ".csv"]),
    ] {
        let args = ["tune", "--scenarios", s(&sc), "--out", s(&w), flag, s(file)];
        expect(&o(&args), 2, needles);
    }
    let t = d.join("t.csv");
    expect(
        &o(&["simulate", s(&sc), "--trace", s(&t), "--svg", s(&nodir)]),
        2,
        &["--svg", "does not exist"],
    );
    let x = d.join("x.svg");
    expect(
        &o(&["simulate", s(&sc), "--trace", s(&x), "--svg", s(&x)]),
        2,
        &["--trace"],
    );
    let a = d.join("a.svg");
    let map = data("movingai/arena.map");
    let plan = [
        "plan",
        "--map",
        s(&map),
        "--start",
        "1,13",
        "--goal",
        "4,12",
    ];
    expect(
        &o(&[&plan[..], &["--svg", s(&a), "--png", s(&a)]].concat()),
        2,
        &["--png", ".png"],
    );
    // The same file under two spellings.
    let b = d.join("b.svg");
    let b2 = d.join(".").join("b.svg");
    let mut outs = Vec::new();
    outs.extend(plan);
    outs.extend(["--svg", s(&b)]);
    let o2 = run(&[&outs[..], &["--png", s(&d.join("b.png"))]].concat());
    assert!(o2.status.success(), "{}", stderr(&o2));
    let o3 = run(&[
        "generate",
        "--out",
        s(&d),
        "--prefix",
        "g",
        "--seeds",
        "1,1",
    ]);
    expect(&o3, 2, &["name the same file"]);
    assert!(b2.exists());
    assert_eq!(names(&d), ["b.png", "b.svg"], "nothing else was written");
}

#[test]
fn a_failure_after_the_work_leaves_no_partial_file() {
    let d = folder("partial");
    // The scenario is refused (bad key) after the trace was declared: no trace, no temp file.
    let bad = d.join("bad.toml");
    std::fs::write(&bad, scenario_text("paper-static.toml") + "\nspeeed = 3\n").unwrap();
    let t = d.join("t.csv");
    expect(
        &run(&["simulate", s(&bad), "--trace", s(&t)]),
        1,
        &["speeed"],
    );
    assert_eq!(names(&d), ["bad.toml"]);
}

#[test]
fn scen_jsonl_writes_only_json_lines() {
    let scen = data("movingai/random-32-32-20-random-1.scen");
    for planner in ["astar", "improved"] {
        let o = run(&["scen", s(&scen), "--jsonl", "--planner", planner]);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert_eq!(out.lines().count(), 409, "{planner}");
        for line in out.lines() {
            let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
            assert!(v.is_object());
        }
        assert!(
            stderr(&o).contains("409 queries"),
            "the summary is on stderr"
        );
    }
}

#[test]
fn a_weights_file_must_give_every_weight() {
    let d = folder("weights");
    let w = d.join("w.toml");
    std::fs::write(&w, "[weights]\nheading = 0.3\nclearance = 0.2\n").unwrap();
    let sc = scenario("paper-dynamic.toml");
    expect(
        &run(&["simulate", s(&sc), "--weights", s(&w)]),
        1,
        &["w.toml", "missing weight `path`, `velocity`"],
    );
}

#[test]
fn generated_names_are_escaped_and_prefixes_stay_in_out() {
    let d = folder("gen");
    let o = run(&[
        "generate",
        "--out",
        s(&d),
        "--prefix",
        "a\"b",
        "--seeds",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let toml = d.join("a\"b-002.toml");
    let loaded = run(&["simulate", s(&toml), "--json"]);
    assert!(
        matches!(loaded.status.code(), Some(0) | Some(4)),
        "the written scenario loads: {}",
        stderr(&loaded)
    );
    assert!(stdout(&loaded).contains("a\\\"b-002.toml"));
    let inner = d.join("inner");
    std::fs::create_dir_all(&inner).unwrap();
    for prefix in ["../x", "a/b", ".hidden", ""] {
        let o = run(&[
            "generate",
            "--out",
            s(&inner),
            "--prefix",
            prefix,
            "--seeds",
            "1",
        ]);
        expect(&o, 2, &["--prefix"]);
    }
    assert!(names(&inner).is_empty());
    assert!(!d.join("x-001.toml").exists());
}

#[test]
fn numbers_that_would_overflow_are_refused() {
    let d = folder("overflow");
    let map = data("movingai/arena.map");
    let base = [
        "plan",
        "--map",
        s(&map),
        "--start",
        "1,13",
        "--goal",
        "30,12",
        "--planner",
        "improved",
    ];
    expect(
        &run(&[&base[..], &["--turn-weight", "1e300"]].concat()),
        2,
        &["turn_weight", "at most 1000"],
    );
    let ok = run(&[&base[..], &["--turn-weight", "1000", "--json"]].concat());
    assert!(ok.status.success(), "{}", stderr(&ok));
    let yaml = ros_map(&d, "1e308", false);
    expect(
        &run(&[
            "plan",
            "--map",
            s(&yaml),
            "--start",
            "0,0",
            "--goal",
            "2,1",
            "--json",
        ]),
        1,
        &["m.yaml", "resolution 1e308"],
    );
}

#[test]
fn scen_lines_naming_another_map_are_an_error() {
    let d = folder("multimap");
    let src = data("movingai/arena.map");
    std::fs::copy(&src, d.join("arena.map")).unwrap();
    let scen = d.join("two.scen");
    std::fs::write(
        &scen,
        "version 1\n0\tarena.map\t49\t49\t1\t13\t4\t12\t3.41421356\n0\tother.map\t49\t49\t1\t13\t4\t12\t3.41421356\n",
    )
    .unwrap();
    expect(
        &run(&["scen", s(&scen)]),
        1,
        &["two.scen:3", "other.map", "line 2"],
    );
}

#[test]
fn a_byte_order_mark_is_accepted_in_every_text_format() {
    let d = folder("bom");
    let yaml = ros_map(&d, "1.0", true);
    let o = run(&["plan", "--map", s(&yaml), "--start", "0,0", "--goal", "2,1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let map = d.join("t.map");
    std::fs::write(
        &map,
        "\u{feff}type octile\nheight 2\nwidth 3\nmap\n@..\n...\n",
    )
    .unwrap();
    assert!(run(&["info", s(&map)]).status.success());
    let grid = d.join("t.txt");
    std::fs::write(&grid, "\u{feff}...\n.#.\n").unwrap();
    assert!(run(&["info", s(&grid)]).status.success());
    let scen = d.join("t.scen");
    std::fs::write(
        &scen,
        "\u{feff}version 1\n0\tt.map\t3\t2\t1\t0\t2\t1\t1.41421356\n",
    )
    .unwrap();
    let o = run(&["scen", s(&scen)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sc = d.join("s.toml");
    let text = scenario_text("paper-dynamic.toml");
    std::fs::write(&sc, format!("\u{feff}{text}")).unwrap();
    let w = d.join("w.toml");
    std::fs::write(
        &w,
        "\u{feff}[weights]\nheading = 0.8\nclearance = 0.38\nvelocity = 1.0\npath = 0.0\n",
    )
    .unwrap();
    let o = run(&["simulate", s(&sc), "--weights", s(&w), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn messages_say_what_blocked_in_the_given_units_and_conventions() {
    let d = folder("messages");
    // A start free on the map but within the robot radius of an obstacle.
    let grid = text_map(&d, "g.txt", ".....\n.#...\n.....\n");
    expect(
        &run(&[
            "plan",
            "--map",
            s(&grid),
            "--start",
            "0,1",
            "--goal",
            "4,1",
            "--robot-radius",
            "1.0",
        ]),
        2,
        &["--start 0,1", "free cell", "--robot-radius 1 m"],
    );
    // scen names a blocked start in the file's convention: (0, 0) is the top-left cell.
    let map = d.join("t.map");
    std::fs::write(&map, "type octile\nheight 2\nwidth 3\nmap\n@..\n...\n").unwrap();
    let scen = d.join("t.scen");
    std::fs::write(&scen, "version 1\n0\tt.map\t3\t2\t0\t0\t2\t1\t2.41421356\n").unwrap();
    expect(
        &run(&["scen", s(&scen)]),
        1,
        &["t.scen:2", "start cell (0, 0) is blocked"],
    );
    // An OS error is printed once.
    let o = run(&["info", s(&d.join("nothere.map"))]);
    expect(&o, 1, &["nothere.map"]);
    assert_eq!(
        stderr(&o).matches("No such file").count(),
        1,
        "{}",
        stderr(&o)
    );
}

#[test]
fn exit_codes_follow_the_table_for_every_command() {
    let d = folder("codes");
    let map = data("movingai/arena.map");
    let sc = scenario("paper-dynamic.toml");
    let bad_map = d.join("bad.map");
    std::fs::write(&bad_map, "type octile\nheight 2\n").unwrap();
    let bad_sc = d.join("bad.toml");
    std::fs::write(&bad_sc, "name = 3\n").unwrap();
    let m = s(&map);
    let arena_scen = data("movingai/arena.map.scen");
    let none = d.join("none");
    let cases: Vec<(Vec<&str>, i32)> = vec![
        (vec!["info", s(&bad_map)], 1),
        (vec!["info", m, "--format", "nope"], 2),
        (
            vec![
                "plan",
                "--map",
                s(&bad_map),
                "--start",
                "0,0",
                "--goal",
                "1,1",
            ],
            1,
        ),
        (
            vec!["plan", "--map", m, "--start", "1,13", "--goal", "99,99"],
            2,
        ),
        (vec!["plan", "--map", m, "--start", "x", "--goal", "1,1"], 2),
        (vec!["scen", s(&bad_map)], 1),
        (
            vec![
                "scen",
                s(&arena_scen),
                "--heuristic",
                "octile",
                "--planner",
                "dijkstra",
            ],
            2,
        ),
        (vec!["simulate", s(&bad_sc)], 1),
        (vec!["simulate", s(&sc), "--method", "rrt"], 2),
        (vec!["compare", "--scenarios", s(&bad_sc)], 1),
        (vec!["tune", "--scenarios", s(&sc), "--population", "1"], 2),
        (vec!["tune", "--scenarios", s(&sc), "--threads", "0"], 2),
        (vec!["tune", "--scenarios", s(&bad_sc)], 1),
        (vec!["generate", "--out", s(&d), "--seeds", "x"], 2),
        (vec!["generate", "--out", s(&d), "--density", "7"], 2),
        (vec!["experiment", "global", "--repeats", "1"], 2),
        (
            vec!["experiment", "global", "--repeats", "2", "--maps", s(&none)],
            1,
        ),
        (vec!["demo", "--out", s(&bad_map)], 2),
    ];
    for (args, code) in cases {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).starts_with("error"), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn tune_whose_best_run_fails_says_so_writes_nothing_and_exits_4() {
    let d = folder("tunefail");
    let text = scenario_text("paper-dynamic.toml");
    let mut short = String::new();
    for line in text.lines() {
        short.push_str(line);
        short.push('\n');
        if line == "[sim]" {
            short.push_str("time_limit = 2.0\n");
        }
    }
    let sc = d.join("short.toml");
    std::fs::write(&sc, short).unwrap();
    let w = d.join("w.toml");
    let o = run(&[
        "tune",
        "--scenarios",
        s(&sc),
        "--population",
        "2",
        "--generations",
        "1",
        "--out",
        s(&w),
    ]);
    expect(
        &o,
        4,
        &[
            "do not reach the goal",
            "paper-dynamic",
            "no output written",
        ],
    );
    assert_eq!(names(&d), ["short.toml"]);
    // Under mean-with-penalties J still ranks the weights: written, with a warning.
    let o = run(&[
        "tune",
        "--scenarios",
        s(&sc),
        "--population",
        "2",
        "--generations",
        "1",
        "--aggregate",
        "mean-with-penalties",
        "--out",
        s(&w),
    ]);
    expect(&o, 0, &["do not reach the goal on 1 of 1 scenarios"]);
    assert_eq!(names(&d), ["short.toml", "w.toml"]);
}

/// A bad flag of `simulate`, `compare`, `tune` and `bench-nav` fails (exit 2, naming the flag)
/// before any input is read or any output written: the inputs named do not exist (reading them
/// would report that instead) and the output folder stays empty.
#[test]
fn bad_flags_fail_before_any_work() {
    let d = folder("bad-flags-first");
    let missing = d.join("missing.toml");
    let out = d.join("out");
    let bag = folder("bad-flags-first-bag");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["simulate", s(&missing), "--method", "nope"],
            "--method",
        ),
        // --rosbag refused before the --episode folder is made.
        (
            vec![
                "simulate",
                s(&missing),
                "--rosbag",
                s(&bag),
                "--episode",
                s(&out),
            ],
            "--rosbag",
        ),
        (
            vec!["compare", "--scenarios", s(&missing), "--seeds", "0"],
            "--seeds",
        ),
        (
            vec![
                "tune",
                "--scenarios",
                s(&missing),
                "--threads",
                "0",
                "--out",
                "w.toml",
            ],
            "--threads 0",
        ),
        (
            vec!["tune", "--scenarios", s(&missing), "--population", "1"],
            "population",
        ),
        // Without DIR, `--make --barn` once wrote the generated set into the worlds' folder.
        (
            vec!["bench-nav", "--make", "--barn", s(&out)],
            "--make needs the folder DIR",
        ),
        (
            vec!["bench-nav", s(&out), "--make", "--per-cell", "0"],
            "--per-cell 0",
        ),
        (
            vec!["bench-nav", s(&out), "--make", "--weights", s(&missing)],
            "--weights is for running the set",
        ),
    ];
    for (args, needle) in cases {
        let o = super::support::fusionnav(args[0])
            .args(&args[1..])
            .current_dir(&d)
            .run();
        expect(&o, 2, &[needle]);
        assert!(!stderr(&o).contains("missing.toml"), "{}", stderr(&o));
        assert!(names(&d).is_empty(), "{args:?} left {:?}", names(&d));
        assert!(names(&bag).is_empty(), "{args:?}");
    }
}

#[test]
fn navigation_benchmark_settings_out_of_range_are_refused_with_the_flag_named() {
    let dir = folder("nav-flags");
    let set = dir.to_str().unwrap();
    for (args, needles) in [
        (
            vec!["bench-nav", set, "--walker-turn-back=-1"],
            vec!["--walker-turn-back -1", "must be a number >= 0"],
        ),
        (
            vec!["bench-nav", set, "--walker-turn-back", "NaN"],
            vec!["--walker-turn-back NaN", "must be a number >= 0"],
        ),
        (
            vec!["bench-nav", set, "--hidden-mover-speed=-0.5"],
            vec![
                "--hidden-mover-speed -0.5",
                "must be a finite number >= 0 (m/s)",
            ],
        ),
        (
            vec!["bench-nav", set, "--hidden-mover-speed", "inf"],
            vec![
                "--hidden-mover-speed inf",
                "must be a finite number >= 0 (m/s)",
            ],
        ),
        (
            vec!["bench-nav", set, "--mover-visibility", "x-ray"],
            vec!["unknown mover visibility `x-ray`: expected centre or silhouette"],
        ),
        (
            vec!["bench-nav", set, "--mover-phases", "0,NaN"],
            vec!["--mover-phases: NaN is not a time >= 0"],
        ),
    ] {
        expect(&run(&args), 2, &needles);
    }
}
