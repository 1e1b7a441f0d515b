//! The GA tuner, the DWA-weight objective, the fusion comparison and the scenario generator.

use fusionnav::grid::{Cell, OccupancyGrid};
use fusionnav::local::{DwaWeights, Pose};
use fusionnav::nav::Method;
use fusionnav::sim::{run_episode, Outcome, Scenario};
use fusionnav::tune::ga::{
    mutate, one_point_crossover, roulette_index, selection_probabilities, MutationScope,
};
use fusionnav::tune::{minimise, DwaObjective, GaConfig, GaResult, ObjectiveKind, SetAggregate};
use fusionnav_experiments::fusion::compare;
use fusionnav_experiments::scenario_gen::{generate, write_set, GenConfig, GenError};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

const TARGET: [f64; 3] = [0.3, 0.6, 0.9];

fn sphere(x: &[f64]) -> f64 {
    x.iter().zip(TARGET).map(|(a, b)| (a - b) * (a - b)).sum()
}

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../experiments/scenarios")
}

/// A corridor with an unknown pillar: small and quick.
fn corridor() -> Scenario {
    let map = OccupancyGrid::new(16, 5, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(1.5, 2.5, 0.0), (14.5, 2.5));
    s.unknown_obstacles = vec![Cell::new(8, 2)];
    s
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Every float of the result, as bits.
fn bits(r: &GaResult) -> Vec<u64> {
    let mut v: Vec<u64> = r.best.iter().map(|g| g.to_bits()).collect();
    v.push(r.best_fitness.to_bits());
    for g in &r.history {
        v.extend([g.best, g.mean, g.worst, g.best_so_far].map(f64::to_bits));
        v.extend(g.best_genes.iter().map(|x| x.to_bits()));
    }
    v
}

/// With elitism the paper-sized GA (20 x 30) finds the minimiser of a shifted sphere on
/// [0, 1]^3 to within 0.05 in every coordinate, for each of 10 seeds.
#[test]
fn ga_finds_the_shifted_sphere_minimiser() {
    for seed in 1..=10 {
        let config = GaConfig {
            elitism: true,
            seed,
            ..GaConfig::default()
        };
        let r = minimise(&config, sphere, |_| {}).unwrap();
        for (g, t) in r.best.iter().zip(TARGET) {
            assert!((g - t).abs() < 0.05, "seed {seed}: {:?}", r.best);
        }
        assert_eq!(r.best_fitness, sphere(&r.best));
    }
}

/// Without elitism (the paper's GA) the best ever seen still gets close.
#[test]
fn ga_without_elitism_gets_close() {
    let r = minimise(&GaConfig::default(), sphere, |_| {}).unwrap();
    assert!(r.best_fitness < 0.03, "{r:?}");
    let last = r.history.last().unwrap();
    assert_eq!(last.best_so_far, r.best_fitness);
}

#[test]
fn same_seed_is_bit_identical_with_one_and_two_threads() {
    let config = GaConfig {
        seed: 42,
        ..GaConfig::default()
    };
    let a = in_pool(1, || minimise(&config, sphere, |_| {}).unwrap());
    let b = in_pool(2, || minimise(&config, sphere, |_| {}).unwrap());
    assert_eq!(bits(&a), bits(&b));
    let c = in_pool(2, || {
        minimise(
            &GaConfig {
                seed: 43,
                ..config.clone()
            },
            sphere,
            |_| {},
        )
        .unwrap()
    });
    assert_ne!(bits(&a), bits(&c));

    // And with the navigation objective (a tiny GA on one scenario).
    let objective = DwaObjective::new(vec![corridor()]).unwrap();
    let tiny = GaConfig {
        population: 4,
        generations: 2,
        seed: 3,
        ..GaConfig::default()
    };
    let a = in_pool(1, || {
        minimise(&tiny, |x| objective.evaluate(x), |_| {}).unwrap()
    });
    let b = in_pool(2, || {
        minimise(&tiny, |x| objective.evaluate(x), |_| {}).unwrap()
    });
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.evaluations, 8);
}

#[test]
fn on_generation_sees_every_generation_in_order() {
    let config = GaConfig {
        population: 6,
        generations: 5,
        ..GaConfig::default()
    };
    let mut seen = Vec::new();
    let r = minimise(&config, sphere, |g| {
        seen.push((g.generation, g.evaluations))
    })
    .unwrap();
    assert_eq!(seen, vec![(0, 6), (1, 12), (2, 18), (3, 24), (4, 30)]);
    assert_eq!(r.evaluations, 30);
    for g in &r.history {
        assert!(g.best <= g.mean && g.mean <= g.worst);
        assert_eq!(g.best, sphere(&g.best_genes));
    }
}

/// Weights that never move the robot: no velocity or heading reward, only clearance, so
/// standing still scores best; the episode ends stuck and F is the penalty.
#[test]
fn a_failing_configuration_takes_the_penalty() {
    let s = corridor();
    let objective = DwaObjective::new(vec![s.clone()]).unwrap();
    let genes = [0.0, 0.0, 1.0]; // [velocity, heading, clearance]
    let detail = objective.evaluate_detailed(&genes);
    assert!(detail.failed);
    assert_eq!(detail.value, 1e6);
    assert_eq!(objective.evaluate(&genes), 1e6);
    let outcome = detail.runs[0].outcome.unwrap();
    assert!(
        matches!(outcome, Outcome::Stuck | Outcome::Timeout),
        "{outcome}"
    );
    let e = run_episode(&s, Method::AStarGaDwa, DwaWeights::from_slice(&genes).ok()).unwrap();
    assert_eq!(e.metrics.outcome, outcome);

    // Rejected genes (negative, wrong count) are the penalty too, and so is any failure among
    // several scenarios.
    assert_eq!(objective.evaluate(&[0.3, -0.1, 0.3]), 1e6);
    assert_eq!(objective.evaluate(&[0.3, 0.7]), 1e6);
    let mut blocked = corridor();
    blocked.unknown_obstacles = (0..5).map(|y| Cell::new(8, y)).collect();
    let both = DwaObjective::new(vec![corridor(), blocked]).unwrap();
    assert!(objective.evaluate(&[0.3, 0.7, 0.3]) < 1e6);
    assert_eq!(both.evaluate(&[0.3, 0.7, 0.3]), 1e6);
    let d = both.evaluate_detailed(&[0.3, 0.7, 0.3]);
    assert_eq!((d.runs[0].failed, d.runs[1].failed), (false, true));
    // The graded aggregate: the failed run costs the penalty, the mean is taken anyway.
    let graded = both.with_aggregate(SetAggregate::MeanWithPenalties);
    let ok = objective.evaluate(&[0.3, 0.7, 0.3]);
    assert_eq!(graded.evaluate(&[0.3, 0.7, 0.3]), (ok + 1e6) / 2.0);
    assert_eq!(
        graded.evaluate_detailed(&[0.3, 0.7, 0.3]).value,
        (ok + 1e6) / 2.0
    );
    let custom = DwaObjective::new(vec![corridor()])
        .unwrap()
        .with_penalty(500.0)
        .unwrap();
    assert_eq!(custom.evaluate(&genes), 500.0);
}

#[test]
fn objective_kinds_cost_time_and_length() {
    let s = corridor();
    let genes = [0.3, 0.7, 0.3];
    let e = run_episode(
        &s,
        Method::AStarGaDwa,
        Some(DwaWeights::from_slice(&genes).unwrap()),
    )
    .unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached);
    let (t, l) = (e.metrics.nav_time_s, e.metrics.path_length);
    let o = DwaObjective::new(vec![s.clone(), s]).unwrap();
    assert_eq!(o.evaluate(&genes), t + l); // the mean of two equal runs
    assert_eq!(o.clone().with_kind(ObjectiveKind::Time).evaluate(&genes), t);
    assert_eq!(o.with_kind(ObjectiveKind::Length).evaluate(&genes), l);
    assert_eq!("time".parse::<ObjectiveKind>(), Ok(ObjectiveKind::Time));
    assert!(DwaObjective::new(vec![]).is_err());
}

/// The tiny GA of the brief on the paper's dynamic scenario: 4 individuals, 2 generations.
#[test]
fn tiny_ga_on_the_paper_dynamic_scenario() {
    let s = Scenario::load(&scenarios_dir().join("paper-dynamic.toml")).unwrap();
    let objective = DwaObjective::new(vec![s]).unwrap();
    let config = GaConfig {
        population: 4,
        generations: 2,
        elitism: true,
        ..GaConfig::default()
    };
    let r = minimise(&config, |x| objective.evaluate(x), |_| {}).unwrap();
    assert_eq!(r.history.len(), 2);
    assert_eq!(r.evaluations, 4 + 3);
    assert!(r.history[1].best <= r.history[0].best);
    assert_eq!(objective.evaluate(&r.best), r.best_fitness);
    assert!(r.best.iter().all(|g| (0.0..=1.0).contains(g)));
}

#[test]
fn compare_reports_every_method() {
    let s = corridor();
    let w = DwaWeights::from_slice(&[0.3, 0.7, 0.3]).unwrap();
    let report = compare(std::slice::from_ref(&s), Some(w), 2).unwrap();
    assert_eq!(report.runs.len(), 3); // no sensor noise: one run per method
    assert_eq!(
        report.methods.iter().map(|m| m.method).collect::<Vec<_>>(),
        Method::ALL.to_vec()
    );
    let ga = report.method(Method::AStarGaDwa).unwrap();
    assert_eq!(report.runs[2].weights, w);
    assert_eq!(ga.runs, 1);
    if ga.successes == 1 {
        let e = run_episode(&s, Method::AStarGaDwa, Some(w)).unwrap();
        assert_eq!(ga.path_length.unwrap().mean, e.metrics.path_length);
        assert_eq!(ga.nav_time_s.unwrap().sd, None);
    }
    for r in &report.reductions {
        let base = report.method(r.baseline).unwrap();
        if let (Some(b), Some(o)) = (base.path_length, ga.path_length) {
            let want = 100.0 * (b.mean - o.mean) / b.mean;
            assert!((r.path_length_pct.unwrap() - want).abs() < 1e-9);
        }
    }
    let m = report.reduction(Method::MAStarDwa).unwrap();
    assert_eq!(m.paper_quoted_nav_time_pct, 21.23);
    assert!((m.paper_table_nav_time_pct - 21.235).abs() < 1e-3);
}

#[test]
fn generator_is_deterministic_and_its_files_load() {
    let config = GenConfig::default();
    let dir = std::env::temp_dir().join(format!("fusionnav-gen-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let files = write_set(&dir, "g", &config, &[11, 12], false).unwrap();
    assert_eq!(files, vec![dir.join("g-011.toml"), dir.join("g-012.toml")]);
    for (seed, file) in [11u64, 12].into_iter().zip(&files) {
        let g = generate(&config, seed, "g").unwrap();
        assert_eq!(std::fs::read_to_string(file).unwrap(), g.scenario_toml);
        let loaded = Scenario::load(file).unwrap();
        let s = &g.scenario;
        assert_eq!(loaded.name, format!("g-{seed:03}"));
        assert_eq!(loaded.seed, seed);
        assert_eq!(loaded.map, s.map);
        assert_eq!((loaded.start, loaded.goal), (s.start, s.goal));
        assert_eq!(loaded.unknown_obstacles, s.unknown_obstacles);
        assert_eq!(loaded.moving_obstacles, s.moving_obstacles);
        assert_eq!(loaded.robot, s.robot);
        assert_eq!(loaded.sim, s.sim);
        // Solvable by at least one method, from the file.
        assert!(Method::ALL.iter().any(|&m| {
            let e = run_episode(&loaded, m, None).unwrap();
            e.metrics.outcome == Outcome::Reached && e.metrics.collisions == 0
        }));
    }
    // Different seeds, different scenarios; no overwriting unless asked.
    assert_ne!(
        std::fs::read_to_string(&files[0]).unwrap(),
        std::fs::read_to_string(&files[1]).unwrap()
    );
    let err = write_set(&dir, "g", &config, &[12], false).unwrap_err();
    assert!(matches!(err, GenError::Exists { .. }), "{err}");
    assert!(write_set(&dir, "g", &config, &[12], true).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shipped_sets_load() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    for set in ["train", "heldout"] {
        let mut n = 0;
        for entry in std::fs::read_dir(root.join(set)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                Scenario::load(&path).unwrap();
                n += 1;
            }
        }
        assert!(n >= 8, "{set}: {n} scenarios");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Children of in-bounds parents stay in bounds, and each gene comes from one parent at the
    /// same position.
    #[test]
    fn crossover_respects_bounds(
        pair in prop::collection::vec((-5.0f64..5.0, 0.0f64..3.0), 1..6)
            .prop_flat_map(|b| {
                let genes = |b: &Vec<(f64, f64)>| b.iter().map(|&(lo, w)| lo..=lo + w).collect::<Vec<_>>();
                (Just(b.clone()), genes(&b), genes(&b), 0usize..8)
            })
    ) {
        let (bounds, a, b, cut) = pair;
        let (c, d) = one_point_crossover(&a, &b, cut);
        for k in 0..bounds.len() {
            let (lo, hi) = (bounds[k].0, bounds[k].0 + bounds[k].1);
            prop_assert!(c[k] >= lo && c[k] <= hi && d[k] >= lo && d[k] <= hi);
            prop_assert!((c[k] == a[k] && d[k] == b[k]) || (c[k] == b[k] && d[k] == a[k]));
        }
    }

    /// Mutation leaves every gene in bounds (redrawn or untouched) for either scope.
    #[test]
    fn mutation_respects_bounds(
        bounds in prop::collection::vec((-5.0f64..5.0, 0.0f64..3.0), 1..6),
        p in 0.0f64..=1.0,
        gene_scope in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let lower: Vec<f64> = bounds.iter().map(|b| b.0).collect();
        let upper: Vec<f64> = bounds.iter().map(|b| b.0 + b.1).collect();
        let mut x: Vec<f64> = lower.iter().zip(&upper).map(|(l, u)| 0.5 * (l + u)).collect();
        let before = x.clone();
        let scope = if gene_scope { MutationScope::Gene } else { MutationScope::Individual };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = mutate(&mut x, &lower, &upper, p, scope, &mut rng);
        prop_assert!(n <= x.len());
        if scope == MutationScope::Individual { prop_assert!(n <= 1); }
        let changed = x.iter().zip(&before).filter(|(a, b)| a != b).count();
        prop_assert!(changed <= n);
        for k in 0..x.len() {
            prop_assert!(x[k] >= lower[k] && x[k] <= upper[k]);
        }
    }

    /// A whole run on random bounds only ever reports in-bounds genes.
    #[test]
    fn ga_stays_in_bounds(
        bounds in prop::collection::vec((-5.0f64..5.0, 0.0f64..3.0), 1..5),
        seed in any::<u64>(),
        elitism in any::<bool>(),
    ) {
        let config = GaConfig {
            population: 5,
            generations: 4,
            lower: bounds.iter().map(|b| b.0).collect(),
            upper: bounds.iter().map(|b| b.0 + b.1).collect(),
            elitism,
            seed,
            ..GaConfig::default()
        };
        let inside = |x: &[f64]| x.iter().enumerate().all(|(k, &g)| g >= config.lower[k] && g <= config.upper[k]);
        let r = minimise(&config, |x| { assert!(inside(x)); x.iter().map(|g| g.abs()).sum() }, |_| {}).unwrap();
        prop_assert!(inside(&r.best));
        for g in &r.history { prop_assert!(inside(&g.best_genes)); }
    }

    /// Eq. 27: the probabilities sum to 1 and a smaller fitness never gets less.
    #[test]
    fn selection_probabilities_sum_to_one_and_favour_small(
        f in prop::collection::vec(prop_oneof![0.0f64..1e3, Just(1e6)], 1..30),
    ) {
        let p = selection_probabilities(&f, 1e-9);
        prop_assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        for i in 0..f.len() {
            for j in 0..f.len() {
                if f[i] < f[j] { prop_assert!(p[i] >= p[j]); }
            }
        }
        // The roulette picks an index with a positive probability.
        for u in [0.0, 0.25, 0.5, 0.999_999] {
            let i = roulette_index(&p, u);
            prop_assert!(i < f.len() && p[i] > 0.0);
        }
    }
}

/// The weights tuned for the robust profile on nav-train are shipped as a file (opt-in with
/// `--weights`, see its header), beside those tuned by the paper's protocol; the default of
/// `astar-ga-dwa` stays the hand weights in both profiles, because the tuned ones orbit the sharp
/// key node of `navigation::a_sharp_key_node_approached_at_full_speed_is_passed_without_orbiting`.
#[test]
fn the_tuned_weights_files_are_shipped_and_the_default_stays_the_hand_weights() {
    use fusionnav::nav::{read_weights, Profile, GA_DEFAULT_WEIGHTS};
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../experiments/weights");
    let tuned = read_weights(&dir.join("nav-robust.toml")).unwrap();
    assert_ne!(tuned, GA_DEFAULT_WEIGHTS);
    assert!(read_weights(&dir.join("paper-dynamic.toml")).is_ok());
    let mut scenario = corridor();
    for profile in [Profile::Robust, Profile::Paper] {
        scenario.profile = profile;
        let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
        assert_eq!(episode.weights, GA_DEFAULT_WEIGHTS, "{profile:?}");
        let tuned_run = run_episode(&scenario, Method::AStarGaDwa, Some(tuned)).unwrap();
        assert_eq!(tuned_run.weights, tuned, "{profile:?}");
    }
}
