//! The paper profile stays the paper: every trace of the paper's two scenarios, with each method
//! (and `astar-ga-dwa` also with the weights tuned by the paper's protocol), byte-identical to the
//! traces pinned in `tests/data/paper-traces/` before the navigator was reshaped (Nav2 DWB-style
//! critics, key-node following, prediction, recovery), and the deterministic metrics equal.
//!
//! The pinned files were written by this test with `FUSIONNAV_BLESS=1` on the code of commit
//! f597a9b (before any of those changes); re-blessing is only right for a deliberate change of the
//! paper profile's behaviour.

use fusionnav::nav::{read_weights, Method};
use fusionnav::sim::{run_episode, Episode, Scenario};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn pinned_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper-traces")
}

/// The deterministic metrics, every float in full (`{:?}` round-trips exactly).
fn metrics_text(e: &Episode) -> String {
    let m = &e.metrics;
    format!(
        "outcome {}\npath_length {:?}\nnav_time_s {:?}\nmin_clearance {:?}\nreplans {}\n\
         collisions {}\ncycles {}\nbraking_cycles {}\nreplan_failures {}\nfinal_pose {:?} {:?} {:?}\n",
        m.outcome,
        m.path_length,
        m.nav_time_s,
        m.min_clearance,
        m.replans,
        m.collisions,
        m.cycles,
        m.braking_cycles,
        m.replan_failures,
        e.final_pose.x,
        e.final_pose.y,
        e.final_pose.theta,
    )
}

/// Compares `got` with the pinned file `name`, or writes it under `FUSIONNAV_BLESS=1`.
fn check(name: &str, got: &str) {
    let path = pinned_dir().join(name);
    if std::env::var_os("FUSIONNAV_BLESS").is_some() {
        std::fs::write(&path, got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with FUSIONNAV_BLESS=1)", path.display()));
    if want != got {
        let line = want
            .lines()
            .zip(got.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(want.lines().count().min(got.lines().count()));
        panic!(
            "{name} differs from the pinned paper-profile output at line {}:\n  pinned {:?}\n  now    {:?}",
            line + 1,
            want.lines().nth(line),
            got.lines().nth(line)
        );
    }
}

#[test]
fn paper_profile_traces_are_byte_identical_to_the_pinned_ones() {
    let tuned = read_weights(&repo().join("experiments/weights/paper-dynamic.toml")).unwrap();
    for name in ["paper-static", "paper-dynamic"] {
        let path = repo().join(format!("experiments/scenarios/{name}.toml"));
        let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let mut runs: Vec<(String, Episode)> = Method::ALL
            .into_iter()
            .map(|m| {
                (
                    m.name().to_string(),
                    run_episode(&scenario, m, None).unwrap(),
                )
            })
            .collect();
        let e = run_episode(&scenario, Method::AStarGaDwa, Some(tuned)).unwrap();
        runs.push(("astar-ga-dwa-tuned".into(), e));
        for (label, e) in &runs {
            check(&format!("{name}.{label}.csv"), &e.trace_csv());
            check(&format!("{name}.{label}.metrics"), &metrics_text(e));
        }
    }
}
