//! Figures, charts, the animation and the report, written to files and read back.

use fusionnav::global::{
    AStar, AStarConfig, GlobalPlanner, Heuristic, ImprovedAStar, ImprovedConfig,
};
use fusionnav::grid::{Cell, CellState, DiagonalRule, OccupancyGrid};
use fusionnav::local::Pose;
use fusionnav::nav::Method;
use fusionnav::sim::{run_episode, MovingObstacle, PathEnd, Scenario};
use fusionnav_viz::animation::{episode_animation_svg, save_episode_animation, AnimationOptions};
use fusionnav_viz::chart::{BarChart, LineChart};
use fusionnav_viz::episode::episode_figure;
use fusionnav_viz::report::Report;
use fusionnav_viz::{palette, Figure};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "fusionnav-viz-figures-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `width` and `height` attributes of the document's `<svg>` element.
fn svg_size(svg: &str) -> (f64, f64) {
    let start = svg.find("<svg").expect("an <svg> element");
    let tag = &svg[start..start + svg[start..].find('>').expect("a closed <svg> tag")];
    let attr = |name: &str| -> f64 {
        let key = format!(" {name}=\"");
        let i = tag
            .find(&key)
            .unwrap_or_else(|| panic!("no {name} in {tag}"))
            + key.len();
        let j = i + tag[i..].find('"').unwrap();
        tag[i..j].parse().unwrap()
    };
    (attr("width"), attr("height"))
}

/// A 24 x 14 map with two walls and a gap in each.
fn walled_map() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(24, 14, 1.0).unwrap();
    for y in 0..14 {
        if y != 11 {
            g.set(Cell::new(7, y), CellState::Occupied);
        }
        if y != 2 {
            g.set(Cell::new(16, y), CellState::Occupied);
        }
    }
    for x in 9..14 {
        g.set(Cell::new(x, 6), CellState::Occupied);
    }
    g
}

#[test]
fn figure_files_decode_at_the_expected_size() {
    let dir = tmp("sizes");
    let grid = walled_map();
    let mut fig = Figure::map(&grid);
    fig.set_cell_px(9);
    fig.start_goal(Cell::new(1, 1), Cell::new(22, 12));
    let png = dir.join("map.png");
    let svg = dir.join("map.svg");
    fig.save(&png).unwrap();
    fig.save(&svg).unwrap();
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), fig.size());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(svg_size(&text), (fig.size().0 as f64, fig.size().1 as f64));
    // The map area is 24 x 14 cells of 9 px; a title adds a row above it.
    let b = fig.map_bounds();
    assert_eq!((b.x1 - b.x0, b.y1 - b.y0), (24.0 * 9.0, 14.0 * 9.0));
    let (_, h) = fig.size();
    fig.title("a title");
    assert_eq!(fig.size().1, h + 26);
    assert!(fig.save(&dir.join("map.jpg")).is_err());
}

/// Pixels with every channel below 100: text and black shapes.
fn dark_pixels(img: &image::RgbImage, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
    let mut n = 0;
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            if img.get_pixel(x, y).0.iter().all(|&c| c < 100) {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn png_and_svg_of_a_figure_show_the_same_picture_text_included() {
    let dir = tmp("agree");
    let grid = walled_map();
    let mut a = AStar::new(AStarConfig {
        heuristic: Heuristic::Octile,
        diagonal: DiagonalRule::NoCornerCutting,
    });
    let (start, goal) = (Cell::new(1, 1), Cell::new(22, 12));
    let plan = a.plan(&grid, start, goal).unwrap();
    let fig = fusionnav_viz::search_figure(
        &grid,
        a.explored(),
        Some(&plan.waypoints),
        start,
        goal,
        "A* on two walls",
    );
    let (png_file, svg_file) = (dir.join("f.png"), dir.join("f.svg"));
    fig.save(&png_file).unwrap();
    fig.save(&svg_file).unwrap();
    let png = image::open(&png_file).unwrap().to_rgb8();
    // The SVG file, read back and rasterised on its own, is the PNG (resvg is deterministic).
    let svg_text = std::fs::read_to_string(&svg_file).unwrap();
    let again = fusionnav_viz::svg::rasterise(&svg_text).unwrap();
    assert_eq!(again.dimensions(), png.dimensions());
    let differing = png
        .pixels()
        .zip(again.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(differing, 0);
    // A few pixels where the SVG says what is there.
    let s = fig.cell_px() as f64;
    let at = |p: (f64, f64)| {
        let (x, y) = fig.grid_to_px(p);
        png.get_pixel(x as u32, y as u32).0
    };
    assert_eq!(at((7.5, 5.5)), [0, 0, 0], "an obstacle cell is black");
    assert_eq!(
        at((20.5, 6.5)),
        [255, 255, 255],
        "a free cell far from the path is white"
    );
    let c = plan.cells[plan.cells.len() / 2];
    assert_eq!(
        at((c.x as f64 + 0.5, c.y as f64 + 0.5)),
        [palette::PATH.0, palette::PATH.1, palette::PATH.2]
    );
    assert!(s >= 9.0);
    // Text: the title's glyphs in the title row (and only there, left of its measured end),
    // legend and axis labels below the map.
    let title_w = fusionnav_viz::svg::text_width("A* on two walls", 15.0) as u32;
    assert!(
        dark_pixels(&png, 0, 0, title_w + 6, 26) > 60,
        "no title text in the PNG"
    );
    assert_eq!(dark_pixels(&png, title_w + 10, 0, png.width(), 26), 0);
    let mb = fig.map_bounds();
    assert!(
        dark_pixels(&png, 0, mb.y1 as u32 + 2, png.width(), png.height()) > 200,
        "no labels below the map"
    );
    // The text boxes resvg lays out do not overlap.
    let boxes: Vec<_> = fusionnav_viz::svg::rendered_text_boxes(&svg_text)
        .unwrap()
        .into_iter()
        .map(|(_, b)| b)
        .collect();
    assert!(boxes.len() > 8);
    assert!(fusionnav_viz::svg::overlapping(&boxes, 0.5).is_empty());
}

/// Every path cell's centre has the path's colour and no obstacle cell has it anywhere.
fn check_path_png(grid: &OccupancyGrid, cells: &[Cell], waypoints: &[Cell], name: &str) {
    let dir = tmp(name);
    let s = 10;
    let mut fig = Figure::map(grid);
    fig.set_axes(false);
    fig.set_cell_px(s);
    fig.path(waypoints, palette::PATH, "path");
    let file = dir.join("path.png");
    fig.save(&file).unwrap();
    let img = image::open(&file).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), fig.size());
    let px = |c: Cell, dx: u32, dy: u32| {
        img.get_pixel(c.x * s + dx, (grid.height() - 1 - c.y) * s + dy)
            .0
    };
    let red = [palette::PATH.0, palette::PATH.1, palette::PATH.2];
    for &c in cells {
        assert_eq!(px(c, s / 2, s / 2), red, "path cell {c:?} is not drawn");
    }
    let mut obstacles = 0;
    for (i, st) in grid.states().iter().enumerate() {
        if *st != CellState::Occupied {
            continue;
        }
        obstacles += 1;
        let c = grid.cell_of(i);
        for dy in 0..s {
            for dx in 0..s {
                assert_ne!(
                    px(c, dx, dy),
                    red,
                    "the path is drawn over obstacle cell {c:?}"
                );
            }
        }
    }
    assert!(obstacles > 20);
}

#[test]
fn png_of_a_planned_path_covers_its_cells_and_no_obstacle() {
    let grid = walled_map();
    let (start, goal) = (Cell::new(1, 1), Cell::new(22, 12));
    let mut a = AStar::new(AStarConfig {
        heuristic: Heuristic::Octile,
        diagonal: DiagonalRule::NoCornerCutting,
    });
    let plan = a.plan(&grid, start, goal).unwrap();
    assert!(plan.cells.len() > 20);
    // Through every cell, and as the waypoint polyline (straight runs between the turns).
    check_path_png(&grid, &plan.cells, &plan.cells, "astar-cells");
    check_path_png(&grid, &plan.cells, &plan.waypoints, "astar-waypoints");
    let mut imp = ImprovedAStar::new(ImprovedConfig {
        smoothing: fusionnav::global::Smoothing::None,
        ..ImprovedConfig::default()
    });
    let plan = imp.plan(&grid, start, goal).unwrap();
    check_path_png(&grid, &plan.cells, &plan.waypoints, "improved-waypoints");
}

#[test]
fn charts_render_to_files_of_their_size() {
    let dir = tmp("charts");
    let mut bars = BarChart::new(
        "Table 9",
        "path length / m",
        vec![
            "astar-dwa".into(),
            "m-astar-dwa".into(),
            "astar-ga-dwa".into(),
        ],
    );
    bars.series(
        "paper",
        palette::PATH_B,
        vec![Some(40.46), Some(34.88), Some(34.76)],
    );
    bars.series("ours", palette::PATH, vec![Some(36.2), None, Some(35.2)]);
    let mut lines = LineChart::new("GA", "generation", "fitness");
    lines.series(
        "best",
        palette::GOAL,
        vec![(0.0, 70.0), (1.0, 65.0), (2.0, 64.0)],
    );
    lines.series(
        "worst",
        palette::PATH,
        vec![(0.0, 1e6), (1.0, 80.0), (2.0, 75.0)],
    );
    lines.y_range(60.0, 85.0);
    for (name, size, svg) in [
        ("bars", bars.size(), bars.to_svg()),
        ("lines", lines.size(), lines.to_svg()),
    ] {
        let png = dir.join(format!("{name}.png"));
        let svg_file = dir.join(format!("{name}.svg"));
        match name {
            "bars" => {
                bars.save(&png).unwrap();
                bars.save(&svg_file).unwrap();
            }
            _ => {
                lines.save(&png).unwrap();
                lines.save(&svg_file).unwrap();
            }
        }
        let img = image::open(&png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), size, "{name}");
        assert_eq!(std::fs::read_to_string(&svg_file).unwrap(), svg);
        assert_eq!(svg_size(&svg), (size.0 as f64, size.1 as f64), "{name}");
        // Some of the series' colour is in the PNG (no text, but the same shapes).
        let red = [palette::PATH.0, palette::PATH.1, palette::PATH.2];
        assert!(img.pixels().filter(|p| p.0 == red).count() > 50, "{name}");
    }
    let text = bars.value_decimals(2).to_svg();
    assert!(text.contains("40.46") && text.contains("n/a") && text.contains("astar-ga-dwa"));
    assert!(lines.to_svg().contains("clip-path"));
}

fn dynamic_scenario() -> Scenario {
    let map = OccupancyGrid::new(16, 8, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(1.5, 4.0, 0.0), (14.5, 4.0));
    s.name = "corridor".into();
    s.unknown_obstacles = vec![Cell::new(8, 4)];
    s.moving_obstacles = vec![MovingObstacle::new(
        vec![(11.5, 1.0), (11.5, 7.0)],
        0.3,
        0.4,
        PathEnd::Reverse,
    )];
    s
}

#[test]
fn animation_is_a_valid_animated_svg() {
    let dir = tmp("animation");
    let scenario = dynamic_scenario();
    let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
    assert!(episode.trace.len() > 20);
    let file = dir.join("episode.svg");
    save_episode_animation(&file, &scenario, &episode, &AnimationOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&file).unwrap();
    let fig = episode_figure(&scenario, &episode);
    let (w, h) = svg_size(&svg);
    assert!(w >= (16 * fig.cell_px()) as f64);
    assert!(h > (8 * fig.cell_px()) as f64);
    assert!(svg.contains(">t = 0.0 s<"), "no clock");
    for element in [
        "<animateTransform attributeName=\"transform\" type=\"translate\"",
        "type=\"rotate\"",
        "<animate attributeName=\"points\"",
        "<animate attributeName=\"stroke-dashoffset\"",
        "<animate attributeName=\"fill\"", // the unknown obstacle turns black when seen
        "repeatCount=\"indefinite\"",
    ] {
        assert!(svg.contains(element), "no {element}");
    }
    assert!(!svg.contains("<script"));
    assert!(svg.trim_end().ends_with("</svg>"));
    // Frames: one value per frame in the robot's translation; subsampled to the maximum.
    let few = episode_animation_svg(
        &scenario,
        &episode,
        &AnimationOptions {
            max_frames: 10,
            ..AnimationOptions::default()
        },
    );
    let i = few.find("type=\"translate\" values=\"").unwrap();
    let values = &few[i..];
    let values = &values[values.find("values=\"").unwrap() + 8..];
    let values = &values[..values.find('"').unwrap()];
    let n = values.split(';').count();
    assert!((2..=11).contains(&n), "{n} frames");
    assert!(few.len() < svg.len());
    assert!(save_episode_animation(
        &dir.join("e.gif"),
        &scenario,
        &episode,
        &AnimationOptions::default()
    )
    .is_err());
}

#[test]
fn report_links_only_to_files_it_was_given() {
    let dir = tmp("report");
    let mut r = Report::new("t");
    r.heading("h")
        .paragraph("p <b>")
        .table(&["a", "b"], vec![vec!["1".into(), "2".into()]]);
    r.image_with_link("a.svg", "a", "a.png").unwrap();
    r.image("sub/b.svg", "b").unwrap();
    for bad in [
        "/abs.png",
        "../up.png",
        "http://x.org/a.png",
        "file:///etc/passwd",
    ] {
        assert!(r.image(bad, "bad").is_err(), "{bad}");
    }
    assert_eq!(r.links(), vec!["a.svg", "a.png", "sub/b.svg"]);
    let file = dir.join("index.html");
    r.save(&file).unwrap();
    let html = std::fs::read_to_string(&file).unwrap();
    assert!(html.contains("p &lt;b&gt;"));
    for l in r.links() {
        assert!(html.contains(&format!("\"{l}\"")));
    }
    assert!(!html.contains("http"));
}

#[test]
fn paired_ratio_chart_has_one_group_per_scenario_and_a_series_per_ratio() {
    use fusionnav_experiments::fusion::compare;
    let mut a = Scenario::new(
        OccupancyGrid::new(14, 6, 1.0).unwrap(),
        Pose::new(1.5, 3.0, 0.0),
        (12.5, 3.0),
    );
    a.name = "open-a".into();
    let mut b = a.clone();
    b.name = "open-b".into();
    b.goal = (10.5, 2.0);
    let report = compare(&[a, b], None, 1).unwrap();
    let svg = fusionnav_viz::experiment::paired_ratio_chart(&report).to_svg();
    for text in [
        "open-a",
        "open-b",
        "length vs astar-dwa",
        "time vs m-astar-dwa",
    ] {
        assert!(svg.contains(text), "{text} missing");
    }
}

#[test]
fn the_viewer_data_carries_the_recoveries_with_their_reasons() {
    // Development scenario dev3-maze-1m-7000 at mover phase 6 s (experiments/nav-dev3): the
    // robot waits near a patrol and the progress checker fires (a clear-and-replan). (Until
    // session 22 this was maze-1m-7005, where the crossing gate now times the robot's wait at
    // a lane's edge from when it gets there, and no recovery is needed.) With session 24's cap
    // for movers hidden behind corners (off here) the robot meets the patrol at another moment
    // of its walk and needs no recovery there either.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-dev3");
    let mut s = Scenario::load(&dir.join("dev3-maze-1m-7000.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .with_mover_phase(6.0);
    s.navigator.hidden_mover_speed = 0.0;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    let data = fusionnav_viz::viewer::episode_data(&s, &e);
    let recoveries = data["recoveries"].as_array().expect("a recoveries array");
    assert_eq!(recoveries.len(), e.events.len());
    assert!(!recoveries.is_empty());
    for (r, ev) in recoveries.iter().zip(&e.events) {
        assert_eq!(r["kind"], ev.kind.as_str());
        assert_eq!(r["reason"], ev.reason.as_str());
        assert!(r["time"].as_f64().is_some() && r["at"].as_array().is_some_and(|a| a.len() == 2));
    }
}
