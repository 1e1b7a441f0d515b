//! The whole navigation step on a large SLAM map: sense, update what the robot knows, the
//! navigator's step (replan check, sub-goal, DWA), the world's advance and the collision check.
//!
//! The map: the Willow Garage office (`tests/data/ros/willow-full-0.05.yaml`, 1165 x 945 cells
//! at 0.05 m, 1.1 M cells), and its 2x upsampled copy (2330 x 1890 at 0.025 m, 4.4 M cells;
//! every cell split 2 x 2). The episode: a 0.2 m robot at up to 0.6 m/s drives 33 m along the
//! main corridor; two boxes the map lacks stand on the corridor (each seen on the way: one
//! replan each), two people walk across or along it. The robust profile, replanning
//! asynchronously (a replan arrives after its modelled search time on the simulated clock).
//!
//! Printed per map and method (`astar-dwa`: the conventional A*; `astar-ga-dwa`: the improved
//! A*; `m-astar-dwa`: the clearance-keeping A*), over one episode: the outcome, per control
//! cycle the navigator's step and the whole simulation step (mean / p99 / max, ms), the map
//! update per scan that changed the map (mean / max), the simulated / real time ratio, and each
//! replan's search time (wall, ms) and expansions. Criterion then measures the whole step
//! (`navigation/<map>/<method>`, time per control cycle, over the cycles of whole episodes).
//!
//! Targets (issue 11; 100 ms control period, a 2-core machine): cycle p99 <= 5 ms, worst <= 20
//! ms; map update <= 1 ms per scan; simulation >= 50x faster than real time.
//!
//! Run: `cargo bench -p fusionnav --bench navigation`.

use criterion::{criterion_main, Criterion};
use fusionnav::grid::{Cell, OccupancyGrid};
use fusionnav::nav::Method;
use fusionnav::sim::{run_episode, summary, Episode, Scenario};
use std::path::Path;
use std::time::Duration;

const SCENARIO: &str = r#"
name = "willow-corridor"
map = "willow-full-0.05.yaml"
coordinates = "world"

[start]
x = 12.0
y = 17.5

[goal]
x = 45.0
y = 17.5

[[unknown_obstacles]]
min = [28.0, 16.5]
max = [28.6, 17.65]

[[unknown_obstacles]]
min = [38.0, 17.4]
max = [38.6, 18.5]

[[moving_obstacles]]
path = [[35.0, 12.0], [35.0, 18.2]]
speed = 0.3
radius = 0.2

[[moving_obstacles]]
path = [[20.0, 16.9], [24.0, 16.9]]
speed = 0.2
radius = 0.15

[robot]
radius = 0.2
sensor_range = 4.0

[dwa]
max_speed = 0.6
collision_radius = 0.28
clearance_cap = 0.5

[navigator]
d_th = 0.4
lookahead = 1.0

[sim]
time_limit = 300.0
goal_tolerance = 0.25
local_resolution = 0.05
"#;

fn willow() -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ros");
    Scenario::from_toml_str(SCENARIO, &dir.join("willow-corridor.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The scenario on the map with every cell split `f x f` (same world frame).
fn upsampled(s: &Scenario, f: u32) -> Scenario {
    let m = &s.map;
    let (w, h) = (m.width() * f, m.height() * f);
    let mut states = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h {
        for x in 0..w {
            states.push(m.state(Cell::new(x / f, y / f)));
        }
    }
    let map = OccupancyGrid::from_states(w, h, m.resolution() / f as f64, states)
        .expect("valid grid")
        .with_origin(m.origin())
        .with_unknown_policy(m.unknown_policy());
    let mut out = s.clone();
    out.unknown_obstacles = s
        .unknown_obstacles
        .iter()
        .flat_map(|c| (0..f * f).map(move |k| Cell::new(c.x * f + k % f, c.y * f + k / f)))
        .collect();
    out.map = map;
    out.sim.local_resolution = s.sim.local_resolution / f as f64;
    out
}

fn report(label: &str, e: &Episode) {
    let t = &e.timing;
    let (cm, cp, cx) = summary(&t.cycle_ms);
    let (sm, sp, sx) = summary(&t.step_ms);
    let (um, _, ux) = summary(&t.update_ms);
    println!(
        "{label}: {} after {:.1} s sim, {} cycles, {} replans; sim/real {:.0}x ({:.2} s wall)",
        e.metrics.outcome,
        e.metrics.nav_time_s,
        e.metrics.cycles,
        e.metrics.replans,
        e.metrics.nav_time_s / t.wall_s.max(1e-9),
        t.wall_s
    );
    println!(
        "  navigator step   mean {cm:.3} ms, p99 {cp:.3} ms, max {cx:.3} ms\n  \
         whole sim step   mean {sm:.3} ms, p99 {sp:.3} ms, max {sx:.3} ms (planner waits {:.1} ms in all)\n  \
         map update/scan  mean {um:.3} ms, max {ux:.3} ms over {} scans",
        t.planner_wait_ms,
        t.update_ms.len()
    );
    for (r, ms) in e.replan_log.iter().zip(&t.replan_ms) {
        println!(
            "  replan ({}) at {:.1} s: {} expansions, search {ms:.1} ms wall, modelled {:.1} ms, arrived {}",
            r.reason,
            r.requested,
            r.expansions,
            r.modelled_s * 1e3,
            r.arrived.map_or("never".into(), |a| format!("{a:.1} s"))
        );
    }
}

fn bench(c: &mut Criterion) {
    let base = willow();
    let maps = [
        ("willow-1.1M", base.clone()),
        ("willow-4.4M", upsampled(&base, 2)),
    ];
    let mut group = c.benchmark_group("navigation");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (map_name, scenario) in &maps {
        for method in [Method::AStarDwa, Method::AStarGaDwa, Method::MAStarDwa] {
            let label = format!("{map_name}/{}", method.name());
            let e = run_episode(scenario, method, None).expect("valid scenario");
            report(&label, &e);
            // Criterion: time per whole navigation step, drawn from the steps of whole episodes
            // (the set-up before the first cycle left out).
            let mut pool: Vec<f64> = e.timing.step_ms.clone();
            group.bench_function(&label, |b| {
                b.iter_custom(|iters| {
                    let mut total = 0.0;
                    for _ in 0..iters {
                        if pool.is_empty() {
                            pool = run_episode(scenario, method, None)
                                .expect("valid scenario")
                                .timing
                                .step_ms;
                        }
                        total += pool.pop().unwrap_or(0.0);
                    }
                    Duration::from_secs_f64(total * 1e-3)
                })
            });
        }
    }
    group.finish();
}

/// `criterion_group!` defines an undocumented `pub fn`; keep it out of the crate's docs lint.
mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(group::benches);
