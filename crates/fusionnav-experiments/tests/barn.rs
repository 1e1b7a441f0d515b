//! The BARN worlds as scenarios: every world here reads, has its reference length, and is
//! passable by the Jackal's disc; the splits are disjoint halves; the improved navigator crosses
//! a handful of report-split worlds chosen by a rule before any tuning on BARN.

use fusionnav::nav::{Method, Profile};
use fusionnav::sim::{run_episode, Outcome};
use fusionnav_experiments::barn::{self, Split, JACKAL_RADIUS};
use std::path::Path;

fn dir() -> &'static Path {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fusionnav/tests/data/barn"
    ))
}

#[test]
fn every_world_reads_and_is_passable() {
    let worlds = barn::read_worlds(dir(), Split::All).unwrap();
    assert_eq!(worlds.len(), 150);
    let lengths = barn::read_reference_lengths(&dir().join("reference_paths.csv")).unwrap();
    for w in &worlds {
        assert!(lengths.contains_key(&w.name()), "{}", w.name());
        let s = w.scenario().unwrap();
        assert!(passable(&s), "{} is not passable", w.name());
    }
    let tune = barn::read_worlds(dir(), Split::Tune).unwrap();
    let report = barn::read_worlds(dir(), Split::Report).unwrap();
    assert_eq!((tune.len(), report.len()), (75, 75));
}

#[test]
fn the_scenarios_carry_the_weights_file_tuned_on_the_tune_split() {
    let file = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../experiments/weights/barn-robust.toml"
    ));
    let w = fusionnav::nav::read_weights(file).unwrap();
    assert_eq!(w, barn::TUNED_WEIGHTS);
    let s = barn::read_worlds(dir(), Split::Report).unwrap()[0]
        .scenario()
        .unwrap();
    assert_eq!(s.dwa_weights, Some(w));
}

fn passable(s: &fusionnav::sim::Scenario) -> bool {
    barn::passable(s, JACKAL_RADIUS)
}

/// The worlds of the success test, fixed before any tuning by a rule on the report split alone:
/// of its 75 worlds (indices 2, 6, ..., 298), the middle one of each fifth, i.e. the report
/// split's 8th, 23rd, 38th, 53rd and 68th world (positions `15 k + 7`, k = 0..5).
fn chosen_worlds() -> Vec<barn::World> {
    let report = barn::read_worlds(dir(), Split::Report).unwrap();
    (0..5).map(|k| report[15 * k + 7].clone()).collect()
}

#[test]
fn the_chosen_worlds_are_the_rule_s() {
    let names: Vec<String> = chosen_worlds().iter().map(|w| w.name()).collect();
    assert_eq!(
        names,
        [
            "world_030",
            "world_090",
            "world_150",
            "world_210",
            "world_270"
        ]
    );
}

#[test]
fn the_improved_astar_ga_dwa_crosses_the_chosen_worlds() {
    // The robust profile with the BARN scenario's own settings, as `bench-nav --barn` runs it.
    let mut failed = Vec::new();
    for w in chosen_worlds() {
        let mut s = w.scenario().unwrap();
        s.profile = Profile::Robust;
        let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
        if e.metrics.outcome != Outcome::Reached || e.metrics.collisions != 0 {
            failed.push(format!("{}: {}", w.name(), e.reason));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// A 2 m x 10 m map of 0.05 m cells whose northern half is unknown, a goal 3 m into it, a
/// post missing from the map on the way, limits under which the robot can stop within its
/// sensor range (0.5 m/s, 1 m/s^2); `extra` is added to the scenario file.
fn unknown_north(extra: &str) -> Result<fusionnav::sim::Scenario, fusionnav::sim::ScenarioError> {
    use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    let mut map = OccupancyGrid::new(40, 200, 0.05).unwrap();
    for y in 100..200 {
        for x in 0..40 {
            map.set(Cell::new(x, y), CellState::Unknown);
        }
    }
    let text = format!(
        "name = \"unknown-north\"\nmap = \"m.yaml\"\ncoordinates = \"world\"\n\
         [start]\nx = 1.0\ny = 1.0\nyaw_deg = 90.0\n[goal]\nx = 1.0\ny = 8.0\n\
         [[unknown_obstacles]]\nmin = [0.9, 6.5]\nmax = [1.1, 6.7]\n\
         [robot]\nradius = 0.15\nsensor_range = 2.5\n[dwa]\nmax_speed = 0.5\nmax_accel = 1.0\n[sim]\ntime_limit = 100.0\ngoal_tolerance = 0.3\n{extra}"
    );
    fusionnav::sim::Scenario::from_toml_str_with_map(&text, Path::new("unknown-north.toml"), map)
}

#[test]
fn a_goal_in_unknown_space_is_reached_when_the_scenario_says_unknown_is_free() {
    let e = unknown_north("").unwrap_err();
    assert!(e.to_string().contains("goal"), "{e}");
    let mut s = unknown_north("[costmap]\nallow_unknown = true\n").unwrap();
    s.profile = Profile::Robust;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    assert_eq!(e.metrics.collisions, 0);
}
