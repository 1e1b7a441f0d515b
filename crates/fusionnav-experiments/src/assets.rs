//! The paper's scenarios and the shipped DWA weights, built into the crate (the files live in
//! its `assets/` folder; `experiments/scenarios` and `experiments/weights` at the repository root
//! point there).

/// The paper's fusion scenarios of section 4.3: (file name, text). Their `map` key names one of
/// the paper maps of [`global::paper_maps`](crate::global::paper_maps_embedded) by file name.
///
/// ```
/// let names: Vec<&str> = fusionnav_experiments::assets::PAPER_SCENARIOS.iter().map(|s| s.0).collect();
/// assert_eq!(names, ["paper-static.toml", "paper-dynamic.toml"]);
/// ```
pub const PAPER_SCENARIOS: [(&str, &str); 2] = [
    (
        "paper-static.toml",
        include_str!("../assets/scenarios/paper-static.toml"),
    ),
    (
        "paper-dynamic.toml",
        include_str!("../assets/scenarios/paper-dynamic.toml"),
    ),
];

/// The DWA weights of `astar-ga-dwa` in the demo: tuned by `fusionnav tune --scenarios
/// experiments/train --seed 1` (the weights that generalise to the held-out set; see the README),
/// as (path from the repository root, text).
pub const TRAIN_WEIGHTS: (&str, &str) = (
    "experiments/weights/train.toml",
    include_str!("../assets/weights/train.toml"),
);
