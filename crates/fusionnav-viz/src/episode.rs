//! Pictures of simulated navigation episodes, as the paper's Figures 11-12 draw them.

use crate::{palette, Figure, Marker};
use fusionnav::grid::OccupancyGrid;
use fusionnav::sim::{Episode, Scenario};

/// World metres to the figure's grid units.
fn to_grid(map: &OccupancyGrid, p: (f64, f64)) -> (f64, f64) {
    map.world_to_grid(p.0, p.1)
}

/// The scenario's map (known obstacles black), the unknown static obstacles (gray), the moving
/// obstacles' paths and discs at the start (yellow), start triangle and goal circle: the
/// background of Figures 11-12.
pub fn scenario_figure(scenario: &Scenario) -> Figure {
    let map = &scenario.map;
    let mut fig = Figure::map(map);
    fig.title(scenario.name.clone());
    fig.cells(
        scenario.unknown_obstacles.clone(),
        palette::UNKNOWN_OBSTACLE,
        "unknown obstacle",
    );
    for m in &scenario.moving_obstacles {
        let path: Vec<(f64, f64)> = m.path.iter().map(|&p| to_grid(map, p)).collect();
        let width = (fig.cell_px() as f64 * 0.15).max(1.0);
        fig.polyline(path, palette::MOVING, width, "moving obstacle path");
        let c = m.circle_at(0.0);
        fig.disc(
            to_grid(map, (c.x, c.y)),
            c.radius / map.resolution(),
            palette::MOVING,
            "",
        );
    }
    let s = to_grid(map, (scenario.start.x, scenario.start.y));
    fig.marker(s, Marker::Triangle, palette::START, "start");
    fig.marker(
        to_grid(map, scenario.goal),
        Marker::Circle,
        palette::GOAL,
        "goal",
    );
    fig
}

/// [`scenario_figure`] with the episode's first global path (red), its key nodes (squares)
/// and the driven trajectory (purple).
///
/// ```
/// use fusionnav::grid::OccupancyGrid;
/// use fusionnav::local::Pose;
/// use fusionnav::nav::Method;
/// use fusionnav::sim::{run_episode, Scenario};
/// let scenario = Scenario::new(OccupancyGrid::new(12, 6, 1.0).unwrap(), Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
/// let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
/// let svg = fusionnav_viz::episode::episode_figure(&scenario, &episode).to_svg();
/// assert!(svg.contains("trajectory"));
/// ```
pub fn episode_figure(scenario: &Scenario, episode: &Episode) -> Figure {
    let map = &scenario.map;
    let mut fig = scenario_figure(scenario);
    fig.title(format!("{}: {}", scenario.name, episode.method.name()));
    let width = (fig.cell_px() as f64 * 0.2).max(1.5);
    if let Some(first) = episode.plans.first() {
        let pts = first.waypoints.iter().map(|&p| to_grid(map, p)).collect();
        fig.polyline(pts, palette::PATH, width, "global path");
        for &k in &first.key_nodes {
            fig.marker(to_grid(map, k), Marker::Square, palette::PATH_B, "key node");
        }
    }
    let traj = episode
        .trajectory()
        .into_iter()
        .map(|p| to_grid(map, p))
        .collect();
    fig.polyline(traj, palette::TRAJECTORY, width, "trajectory");
    fig
}
