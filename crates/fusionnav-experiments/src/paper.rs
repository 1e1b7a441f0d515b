//! Every number the paper publishes, in one place, keyed by types rather than display strings:
//! Tables 3-6 (the global planners on the four maps of section 4.1), Table 7 (the paired t-test
//! of their planning times), Table 9 (the three fusion methods, section 4.3) and the reductions
//! its text quotes.
//!
//! ```
//! use fusionnav_experiments::paper::{self, MapId};
//! let t = paper::tables_3_to_7(MapId::Grid30);
//! assert_eq!((t.conventional.nodes, t.improved.nodes), (278, 104));
//! assert_eq!(MapId::from_name("50x50 extreme"), Some(MapId::Grid50Extreme));
//! assert_eq!(paper::TABLE9[2].path_length, 34.76);
//! ```

use fusionnav::nav::Method;
use serde::{Deserialize, Serialize};

/// The four maps of section 4.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MapId {
    /// `10x10`.
    Grid10,
    /// `30x30`.
    Grid30,
    /// `50x50`.
    Grid50,
    /// `50x50 extreme`.
    Grid50Extreme,
}

impl MapId {
    /// Every map, in the order of the paper's tables.
    pub const ALL: [MapId; 4] = [
        MapId::Grid10,
        MapId::Grid30,
        MapId::Grid50,
        MapId::Grid50Extreme,
    ];

    /// The name the paper's tables print (and `paper-maps.toml` uses).
    pub fn name(self) -> &'static str {
        match self {
            MapId::Grid10 => "10x10",
            MapId::Grid30 => "30x30",
            MapId::Grid50 => "50x50",
            MapId::Grid50Extreme => "50x50 extreme",
        }
    }

    /// The map the paper's tables call `name`, if any.
    pub fn from_name(name: &str) -> Option<MapId> {
        MapId::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// One planner's row of Tables 3-6.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PlannerRow {
    /// Planning time, mean over the paper's repeated runs, seconds.
    pub time_mean_s: f64,
    /// Planning time, standard deviation, seconds.
    pub time_sd_s: f64,
    /// Total turning angle, degrees.
    pub turning_angle_deg: f64,
    /// Number of turns.
    pub turns: usize,
    /// Path length, metres (1 m cells).
    pub length_m: f64,
    /// Expanded nodes.
    pub nodes: usize,
}

/// The paper's numbers for one map: its rows of Tables 3-6 and its p-value of Table 7.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MapTables {
    /// Conventional A* (Tables 3-6).
    pub conventional: PlannerRow,
    /// Improved A* (Tables 3-6).
    pub improved: PlannerRow,
    /// Table 7's p-value of the paired t-test of planning times; where the paper prints
    /// "<0.001" this holds the bound 0.001.
    pub p_value: f64,
}

const fn row(
    time_mean_s: f64,
    time_sd_s: f64,
    turning_angle_deg: f64,
    turns: usize,
    length_m: f64,
    nodes: usize,
) -> PlannerRow {
    PlannerRow {
        time_mean_s,
        time_sd_s,
        turning_angle_deg,
        turns,
        length_m,
        nodes,
    }
}

/// Tables 3-7 for `map`.
pub fn tables_3_to_7(map: MapId) -> MapTables {
    let (conventional, improved, p_value) = match map {
        MapId::Grid10 => (
            row(0.007, 0.011, 180.0, 4, 13.89, 51),
            row(0.012, 0.016, 140.71, 3, 14.09, 34),
            0.0228,
        ),
        MapId::Grid30 => (
            row(0.019, 0.007, 630.0, 14, 38.69, 278),
            row(0.025, 0.006, 365.56, 10, 40.83, 104),
            0.001,
        ),
        MapId::Grid50 => (
            row(0.066, 0.015, 765.0, 17, 77.01, 791),
            row(0.042, 0.015, 630.21, 19, 76.59, 303),
            0.001,
        ),
        MapId::Grid50Extreme => (
            row(0.047, 0.012, 1305.0, 29, 84.18, 886),
            row(0.014, 0.014, 694.72, 19, 82.91, 204),
            0.001,
        ),
    };
    MapTables {
        conventional,
        improved,
        p_value,
    }
}

/// One row of the paper's Table 9.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table9Row {
    /// The method.
    pub method: Method,
    /// Path length, m.
    pub path_length: f64,
    /// Navigation execution time, s.
    pub nav_time_s: f64,
}

/// The paper's Table 9 (dynamic-obstacle scenario, section 4.3).
pub const TABLE9: [Table9Row; 3] = [
    Table9Row {
        method: Method::AStarDwa,
        path_length: 40.46,
        nav_time_s: 260.23,
    },
    Table9Row {
        method: Method::MAStarDwa,
        path_length: 34.88,
        nav_time_s: 178.48,
    },
    Table9Row {
        method: Method::AStarGaDwa,
        path_length: 34.76,
        nav_time_s: 140.58,
    },
];

/// Table 9's row of `method`.
pub fn table9(method: Method) -> Option<Table9Row> {
    TABLE9.iter().find(|r| r.method == method).copied()
}

/// The reductions the paper's text quotes for A*-GA-DWA, `(baseline, length %, time %)`: 14.07 /
/// 45.98 against A*-DWA and 0.32 / 21.23 against M-A*-DWA (section 4.3). Recomputed from
/// Table 9 they are 14.09 / 45.98 and 0.34 / 21.23.
pub const QUOTED_REDUCTIONS: [(Method, f64, f64); 2] = [
    (Method::AStarDwa, 14.07, 45.98),
    (Method::MAStarDwa, 0.32, 21.23),
];
