//! `fusionnav demo [--out DIR] [--force]`: the paper's experiments on the maps and scenarios built
//! into the binary, in well under a minute: conventional vs improved A* on the four paper maps
//! (Tables 3-6), the ablation of the improved A*'s modules, the three fusion methods on the
//! paper's static and dynamic scenarios (Table 9), a short GA run, and an animation of an
//! episode. Prints the tables (ours beside the paper's) and writes the figures (SVG and PNG), the
//! animation (SVG) and `index.html` into DIR.
//!
//! Each part is computed once into a [`Section`], which is then rendered twice: to the terminal
//! ([`Section::terminal`]) and into the report ([`Section::html`]).
//!
//! DIR is refused when it is not empty and holds no [`MARKER`] file (that is, `demo` did not
//! make it), unless `--force`.

use crate::args::DemoArgs;
use crate::output::Table;
use anyhow::{Context, Result};
use fusionnav::grid::Cell;
use fusionnav::nav::parse_weights;
use fusionnav::nav::Method;
use fusionnav::sim::{run_episode, Episode, Metrics, Outcome, Scenario};
use fusionnav::tune::{minimise, DwaObjective, GaConfig, GaResult};
use fusionnav_experiments::assets::{PAPER_SCENARIOS, TRAIN_WEIGHTS};
use fusionnav_experiments::fusion::{report_of_runs, RunRecord, BASELINES};
use fusionnav_experiments::global::{
    global_report, paper_maps_embedded, GlobalMethod, MapReport, MethodRow, PaperMap,
};
use fusionnav_experiments::paper::{self, PlannerRow, Table9Row};
use fusionnav_viz::animation::{save_episode_animation, AnimationOptions};
use fusionnav_viz::chart::{BarChart, SERIES_COLORS};
use fusionnav_viz::episode::episode_figure;
use fusionnav_viz::report::Report;
use fusionnav_viz::{palette, Figure, VizError};
use indicatif::ProgressBar;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The file that marks a folder as made by `fusionnav demo`.
pub const MARKER: &str = ".fusionnav-demo";

/// Timed runs per planner and map (the paper's tables average more; the other columns are
/// deterministic).
const REPEATS: usize = 5;

/// The columns of the global planning table (terminal and report).
const GLOBAL_COLUMNS: [&str; 7] = [
    "map",
    "planner",
    "length/m",
    "turns",
    "turning/°",
    "expanded",
    "time/ms",
];

/// The columns of the fusion table (Table 9).
const FUSION_COLUMNS: [&str; 7] = [
    "scenario",
    "method",
    "outcome",
    "length/m",
    "nav time/s",
    "min clearance/m",
    "replans",
];

/// GA of the demo: far smaller than the paper's 20 individuals x 30 generations.
const GA_POPULATION: usize = 8;
const GA_GENERATIONS: usize = 6;

/// The scenario whose `astar-ga-dwa` episode is animated.
const ANIMATED: &str = "paper-dynamic";

/// Files written into the output folder, by name relative to it.
struct Out {
    dir: PathBuf,
    files: Vec<String>,
}

impl Out {
    /// Writes `stem.svg` and `stem.png` (the same picture, rasterised) through `save`; returns
    /// the report's figure: the PNG shown with `caption`, the SVG linked.
    fn both(
        &mut self,
        stem: &str,
        caption: String,
        save: impl Fn(&Path) -> Result<(), VizError>,
    ) -> Result<Item> {
        let svg = format!("{stem}.svg");
        let png = format!("{stem}.png");
        for name in [&svg, &png] {
            crate::outputs::write_atomic(&self.dir.join(name), |t| {
                save(t).map_err(anyhow::Error::from)
            })?;
            self.files.push(name.clone());
        }
        Ok(Item::Image {
            src: png,
            caption,
            link: Some(svg),
        })
    }

    /// Writes `name` through `save`.
    fn file(&mut self, name: &str, save: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        crate::outputs::write_atomic(&self.dir.join(name), save)?;
        self.files.push(name.to_string());
        Ok(())
    }
}

/// A table: column titles and rows of cells.
struct Grid {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Grid {
    fn new(header: &[&str]) -> Self {
        Self {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    fn header(&self) -> Vec<&str> {
        self.header.iter().map(String::as_str).collect()
    }
}

/// What the report shows below a section's table.
enum Item {
    /// A figure with its caption, and the file it links to.
    Image {
        src: String,
        caption: String,
        link: Option<String>,
    },
    /// A paragraph that is one link.
    Link { href: String, text: String },
}

/// One part of the demo, computed once and rendered to the terminal and into the report.
struct Section {
    /// The terminal's lines above the table (the number first).
    title: String,
    /// The report's heading.
    heading: String,
    /// The report's text under the heading.
    intro: String,
    /// The table of results.
    table: Option<Grid>,
    /// The terminal's line above the notes.
    notes_lead: &'static str,
    /// Lines under the table (the report's paragraphs after it).
    notes: Vec<String>,
    /// The report's figures and links.
    items: Vec<Item>,
}

impl Section {
    /// A section of a title, a heading and an intro, with no table, notes or figures yet.
    fn new(title: String, heading: &str, intro: String) -> Self {
        Self {
            title,
            heading: heading.to_string(),
            intro,
            table: None,
            notes_lead: "",
            notes: Vec::new(),
            items: Vec::new(),
        }
    }

    /// The terminal text: the title, then the table and its notes and a blank line.
    fn terminal(&self) -> String {
        let mut s = format!("{}\n", self.title);
        if let Some(g) = &self.table {
            let mut t = Table::new(&g.header());
            for r in &g.rows {
                t.row(r.clone());
            }
            s.push_str(&t.to_string());
            if !self.notes.is_empty() {
                s.push_str(self.notes_lead);
                s.push('\n');
                for n in &self.notes {
                    s.push_str(n);
                    s.push('\n');
                }
            }
            s.push('\n');
        }
        s
    }

    /// The report's blocks: heading, intro, table, notes, figures and links.
    fn html(&self, report: &mut Report) -> Result<()> {
        report.heading(self.heading.clone());
        report.paragraph(self.intro.clone());
        if let Some(g) = &self.table {
            report.table(&g.header(), g.rows.clone());
        }
        for n in &self.notes {
            report.paragraph(n.trim().to_string());
        }
        for item in &self.items {
            match item {
                Item::Image {
                    src,
                    caption,
                    link: Some(link),
                } => report.image_with_link(src, caption.clone(), link)?,
                Item::Image {
                    src,
                    caption,
                    link: None,
                } => report.image(src, caption.clone())?,
                Item::Link { href, text } => report.link(href, text.clone())?,
            };
        }
        Ok(())
    }
}

/// A file-name-safe form of a map name (`50x50 extreme` -> `50x50-extreme`).
fn slug(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect()
}

/// Creates `dir` or checks that it may be written into, then marks it.
fn prepare(dir: &Path, force: bool) -> Result<()> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(crate::usage!(
                "--out {}: exists and is not a folder",
                dir.display()
            ));
        }
        let ours = dir.join(MARKER).is_file();
        let empty = std::fs::read_dir(dir)
            .with_context(|| format!("cannot read the folder {}", dir.display()))?
            .next()
            .is_none();
        if !ours && !empty && !force {
            return Err(crate::usage!(
                "{} is not empty and was not made by `fusionnav demo`; pass --force to write into it anyway, or choose another folder with --out",
                dir.display()
            ));
        }
    } else {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the folder {}", dir.display()))?;
    }
    std::fs::write(
        dir.join(MARKER),
        "made by `fusionnav demo`, which may overwrite the files it wrote here\n",
    )
    .with_context(|| format!("cannot write into {}", dir.display()))
}

/// The built-in scenarios on the embedded paper maps.
fn scenarios(maps: &[PaperMap]) -> Result<Vec<Scenario>> {
    let mut out = Vec::new();
    for (file, text) in PAPER_SCENARIOS {
        let path = Path::new("experiments/scenarios").join(file);
        let table: toml::Table = text
            .parse()
            .with_context(|| format!("built-in {}", path.display()))?;
        let map_file = table
            .get("map")
            .and_then(|v| v.as_str())
            .and_then(|m| Path::new(m).file_name())
            .and_then(|f| f.to_str())
            .with_context(|| format!("built-in {}: no `map` key", path.display()))?;
        let map = maps.iter().find(|m| m.file == map_file).with_context(|| {
            format!(
                "built-in {}: its map {map_file} is not among the embedded paper maps",
                path.display()
            )
        })?;
        out.push(Scenario::from_toml_str_with_map(
            text,
            &path,
            map.grid.clone(),
        )?);
    }
    Ok(out)
}

/// `ours (paper)`.
fn vs(ours: String, paper: String) -> String {
    format!("{ours} ({paper})")
}

fn row_of(r: &MapReport, method: GlobalMethod) -> Result<&MethodRow> {
    r.method(method)
        .with_context(|| format!("no `{method}` row"))
}

/// The search figure of one planner: explored cells gray, path, start triangle, goal circle
/// (Figures 7-10 (a)/(b)); returns it with the path's waypoints.
fn search_figure(map: &PaperMap, method: GlobalMethod, title: &str) -> Result<(Figure, Vec<Cell>)> {
    let spec = method.spec();
    let mut planner = spec.build();
    let plan = planner
        .plan(&map.grid, map.start, map.goal)
        .with_context(|| format!("{}: {method}", map.name))?;
    let fig = fusionnav_viz::search_figure(
        &map.grid,
        planner.explored(),
        Some(&plan.waypoints),
        map.start,
        map.goal,
        title,
    );
    Ok((fig, plan.waypoints))
}

/// An episode of the fusion section: (scenario index, method, episode).
type Run = (usize, Method, Episode);

pub fn run(args: &DemoArgs) -> Result<ExitCode> {
    let started = Instant::now();
    prepare(&args.out, args.force)?;
    let maps = paper_maps_embedded()?;
    let scenarios = scenarios(&maps)?;
    let steps = maps.len() + scenarios.len() * Method::ALL.len() + GA_GENERATIONS + 2;
    let pb = super::progress(steps as u64);
    let mut out = Out {
        dir: args.out.clone(),
        files: Vec::new(),
    };
    let mut report = Report::new("fusionnav demo: the paper's experiments, rerun");
    report.paragraph(
        "Everything here was computed by `fusionnav demo` on the maps and scenarios built into the \
         binary (experiments/maps, experiments/scenarios). The paper's own numbers are in parentheses \
         or in their own series. Our maps are rebuilt to the paper's description, so the numbers differ.",
    );
    let mut show = |pb: &ProgressBar, section: &Section| -> Result<()> {
        let text = section.terminal();
        pb.suspend(|| print!("{text}"));
        section.html(&mut report)
    };
    pb.suspend(|| {
        print!(
            "fusionnav demo: the paper's experiments on built-in maps and scenarios -> {}/index.html\n\n",
            args.out.display()
        )
    });

    let (global, reports) = global_section(&pb, &mut out, &maps)?;
    show(&pb, &global)?;
    show(&pb, &ablation_section(&mut out, &reports)?)?;

    let tuned = parse_weights(TRAIN_WEIGHTS.1, Path::new(TRAIN_WEIGHTS.0))?;
    let mut episodes: Vec<Run> = Vec::new();
    for (si, s) in scenarios.iter().enumerate() {
        for m in Method::ALL {
            pb.set_message(format!("{} on {}", m.name(), s.name));
            let w = (m == Method::AStarGaDwa).then_some(tuned);
            let e = run_episode(s, m, w).with_context(|| format!("{}: {}", s.name, m.name()))?;
            episodes.push((si, m, e));
            pb.inc(1);
        }
    }
    show(&pb, &fusion_section(&mut out, &scenarios, &episodes)?)?;

    pb.set_message("GA");
    let ga = ga(&scenarios, &pb)?;
    show(&pb, &ga_section(&mut out, &ga)?)?;

    pb.set_message("animation");
    if let Some(section) = animation_section(&mut out, &scenarios, &episodes)? {
        show(&pb, &section)?;
    }
    pb.inc(1);

    let index = out.dir.join("index.html");
    crate::outputs::write_atomic(&index, |t| report.save(t).map_err(anyhow::Error::from))?;
    pb.inc(1);
    pb.finish_and_clear();
    println!(
        "\nwrote {} files into {} in {:.1} s; open {}",
        out.files.len() + 1,
        out.dir.display(),
        started.elapsed().as_secs_f64(),
        index.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Section 1: Tables 3-6 and Figures 7-10; also returns the maps' reports for the ablation.
fn global_section(
    pb: &ProgressBar,
    out: &mut Out,
    maps: &[PaperMap],
) -> Result<(Section, Vec<MapReport>)> {
    let mut section = Section::new(
        format!("1. Conventional vs improved A* on the four paper maps (Tables 3-6), ours (paper); time: mean of {REPEATS} runs"),
        "1. Conventional vs improved A* (Tables 3-6, Figures 7-10)",
        format!(
            "Conventional A*: Euclidean heuristic, any diagonal (the paper's Figure 7 path touches obstacle corners). \
             Improved A*: pruned neighbourhoods, adaptive heuristic, turn cost, smoothing, no corner cutting. \
             Planning time: mean ± sd of {REPEATS} runs here; the paper's are MATLAB times."
        ),
    );
    let mut grid = Grid::new(&GLOBAL_COLUMNS);
    let mut reports = Vec::new();
    for map in maps {
        pb.set_message(format!("global planning on {}", map.name));
        let r = global_report(map, REPEATS);
        for (label, name, paper) in [
            (
                "conventional A*",
                GlobalMethod::ConventionalPaper,
                &map.paper.conventional,
            ),
            (
                "improved A*",
                GlobalMethod::ImprovedPaper,
                &map.paper.improved,
            ),
        ] {
            let mut row = vec![map.name.clone(), label.to_string()];
            row.extend(global_cells(row_of(&r, name)?, paper));
            grid.rows.push(row);
        }
        let (stem, n) = (slug(&map.name), &map.name);
        let (conv_fig, conv_path) = search_figure(
            map,
            GlobalMethod::ConventionalPaper,
            &format!("{n}: conventional A* search"),
        )?;
        let (imp_fig, imp_path) = search_figure(
            map,
            GlobalMethod::ImprovedPaper,
            &format!("{n}: improved A* search"),
        )?;
        let mut both = Figure::map(&map.grid);
        both.title(format!("{n}: the two paths"));
        both.path(&conv_path, palette::PATH, "conventional A*");
        both.path(&imp_path, palette::PATH_B, "improved A*");
        both.start_goal(map.start, map.goal);
        section.items.push(out.both(
            &format!("search-{stem}-conventional"),
            format!("{n} (a): conventional A*, explored cells gray"),
            |p| conv_fig.save(p),
        )?);
        section.items.push(out.both(
            &format!("search-{stem}-improved"),
            format!("{n} (b): improved A*, explored cells gray"),
            |p| imp_fig.save(p),
        )?);
        section.items.push(out.both(
            &format!("paths-{stem}"),
            format!("{n} (c): both paths"),
            |p| both.save(p),
        )?);
        reports.push(r);
        pb.inc(1);
    }
    section.table = Some(grid);
    Ok((section, reports))
}

/// The table cells of one global-planning row: ours (paper).
fn global_cells(m: &MethodRow, p: &PlannerRow) -> Vec<String> {
    vec![
        vs(format!("{:.2}", m.length), format!("{:.2}", p.length_m)),
        vs(m.turns.to_string(), p.turns.to_string()),
        vs(
            format!("{:.1}", m.turning_angle_deg),
            format!("{:.1}", p.turning_angle_deg),
        ),
        vs(m.expanded.to_string(), p.nodes.to_string()),
        vs(
            format!("{:.3} ± {:.3}", m.planning_ms_mean, m.planning_ms_sd),
            format!("{:.1}", p.time_mean_s * 1e3),
        ),
    ]
}

/// Section 2: the ablation of the improved A*'s modules, from the maps' reports.
fn ablation_section<'a>(out: &mut Out, reports: &'a [MapReport]) -> Result<Section> {
    let mut section = Section::new(
        "2. Ablation of the improved A*'s modules: expanded nodes and turning angle per map (extreme = 50x50 extreme)\n   ('none' = conventional A* with the improved one's heuristic and diagonal rule)".into(),
        "2. Ablation of the improved A*'s modules",
        "Each module alone, all but one, none and all, on each map. 'none' is the conventional A* with the \
         improved one's heuristic and diagonal rule; the chart shows each metric as % of 'none', averaged over the maps."
            .into(),
    );
    let Some(first) = reports.first() else {
        return Ok(section);
    };
    let mut header: Vec<String> = vec!["configuration".into()];
    // Short map names: "nodes 10x10", then "30x30", ...; "turning/° 10x10", then "30x30", ...
    let short = |name: &str| name.replace("50x50 extreme", "extreme");
    for what in ["nodes", "turning/°"] {
        header.extend(reports.iter().enumerate().map(|(i, r)| {
            if i == 0 {
                format!("{what} {}", short(&r.map.name))
            } else {
                short(&r.map.name)
            }
        }));
    }
    let mut grid = Grid {
        header,
        rows: Vec::new(),
    };
    for c in &first.ablation {
        let mut row = vec![c.method.to_string()];
        let same = |r: &'a MapReport| r.ablation.iter().find(|a| a.method == c.method);
        row.extend(
            reports
                .iter()
                .map(|r| same(r).map_or("-".into(), |a| a.expanded.to_string())),
        );
        row.extend(
            reports
                .iter()
                .map(|r| same(r).map_or("-".into(), |a| format!("{:.1}", a.turning_angle_deg))),
        );
        grid.rows.push(row);
    }
    section.table = Some(grid);
    let refs: Vec<&MapReport> = reports.iter().collect();
    let chart = fusionnav_viz::experiment::ablation_chart(&refs);
    section.items.push(out.both(
        "ablation",
        "ablation: expanded nodes, turning angle and length, % of 'none'".into(),
        |p| chart.save(p),
    )?);
    Ok(section)
}

/// Section 3: Table 9 and Figures 11-12, with the reductions of section 4.3 as
/// [`fusionnav_experiments::fusion`] computes them.
fn fusion_section(out: &mut Out, scenarios: &[Scenario], episodes: &[Run]) -> Result<Section> {
    let paper = paper::table9;
    let mut section = Section::new(
        "3. The three fusion methods (Table 9; paper values, for the dynamic scenario, in parentheses)".into(),
        "3. The three fusion methods (Table 9, Figures 11-12)",
        "astar-dwa: conventional A* + classic DWA; m-astar-dwa: clearance-keeping A* + DWA with a path term; \
         astar-ga-dwa: improved A* + key nodes + DWA weights tuned offline by the GA on the training scenarios (experiments/weights/train.toml, built in). \
         The paper's Table 9 is the dynamic scenario; its values are in parentheses."
            .into(),
    );
    let mut grid = Grid::new(&FUSION_COLUMNS);
    for (si, m, e) in episodes {
        let s = &scenarios[*si];
        let k = &e.metrics;
        let dynamic = !s.moving_obstacles.is_empty();
        let with_paper = |ours: String, p: Option<f64>| match (dynamic, p) {
            (true, Some(p)) => vs(ours, format!("{p:.2}")),
            _ => ours,
        };
        grid.rows.push(vec![
            s.name.clone(),
            m.name().to_string(),
            k.outcome.to_string(),
            with_paper(
                format!("{:.2}", k.path_length),
                paper(*m).map(|p| p.path_length),
            ),
            with_paper(
                format!("{:.1}", k.nav_time_s),
                paper(*m).map(|p| p.nav_time_s),
            ),
            format!("{:.3}", k.min_clearance),
            k.replans.to_string(),
        ]);
    }
    section.table = Some(grid);
    section.notes_lead = "   reductions on the dynamic scenario (section 4.3):";
    section.notes = reduction_notes(scenarios, episodes);
    // Table 9 charts.
    let names: Vec<String> = Method::ALL.iter().map(|m| m.name().to_string()).collect();
    for (stem, title, unit, f, pf) in [
        (
            "table9-length",
            "Path length (Table 9)",
            "path length / m",
            (|m: &Metrics| m.path_length) as fn(&Metrics) -> f64,
            (|p: &Table9Row| p.path_length) as fn(&Table9Row) -> f64,
        ),
        (
            "table9-time",
            "Navigation time (Table 9)",
            "navigation time / s",
            |m| m.nav_time_s,
            |p| p.nav_time_s,
        ),
    ] {
        let mut c = BarChart::new(title, unit, names.clone());
        c.value_decimals(if stem == "table9-length" { 2 } else { 1 });
        c.series(
            "paper (dynamic)",
            SERIES_COLORS[4],
            Method::ALL
                .iter()
                .map(|&m| paper(m).as_ref().map(pf))
                .collect(),
        );
        for (si, s) in scenarios.iter().enumerate() {
            let values = Method::ALL
                .iter()
                .map(|&m| {
                    episodes
                        .iter()
                        .find(|(i, mm, _)| *i == si && *mm == m)
                        .filter(|(_, _, e)| e.metrics.outcome == Outcome::Reached)
                        .map(|(_, _, e)| f(&e.metrics))
                })
                .collect();
            c.series(format!("ours: {}", s.name), SERIES_COLORS[si % 4], values);
        }
        section.items.push(out.both(
            stem,
            format!("{title}: the paper's vs ours (reached runs only)"),
            |p| c.save(p),
        )?);
    }
    // Trajectory figures.
    for (si, m, e) in episodes {
        let s = &scenarios[*si];
        let fig = episode_figure(s, e);
        let caption = format!(
            "{}: {} ({}, {:.2} m, {:.1} s)",
            s.name,
            m.name(),
            e.metrics.outcome,
            e.metrics.path_length,
            e.metrics.nav_time_s
        );
        section.items.push(
            out.both(&format!("fusion-{}-{}", s.name, m.name()), caption, |p| {
                fig.save(p)
            })?,
        );
    }
    Ok(section)
}

/// The reductions of `astar-ga-dwa` on each dynamic scenario, as section 4.3 quotes them:
/// [`report_of_runs`] of that scenario's episodes (ours; the paper's from its Table 9).
fn reduction_notes(scenarios: &[Scenario], episodes: &[Run]) -> Vec<String> {
    let mut notes = Vec::new();
    for (si, s) in scenarios.iter().enumerate() {
        if s.moving_obstacles.is_empty() {
            continue;
        }
        let runs: Vec<RunRecord> = episodes
            .iter()
            .filter(|(i, ..)| *i == si)
            .map(|(_, m, e)| RunRecord {
                scenario: s.name.clone(),
                seed: s.seed,
                method: *m,
                weights: e.weights,
                success: e.metrics.succeeded(),
                metrics: e.metrics,
            })
            .collect();
        let report = report_of_runs(vec![s.name.clone()], None, 1, runs);
        for r in BASELINES.iter().filter_map(|&b| report.reduction(b)) {
            let (Some(length), Some(time)) = (r.path_length_pct, r.nav_time_pct) else {
                continue;
            };
            notes.push(format!(
                "   {} vs {}: length -{:.1}% (paper -{:.2}%), time -{:.1}% (paper -{:.2}%)",
                Method::AStarGaDwa.name(),
                r.baseline.name(),
                length,
                r.paper_table_path_length_pct,
                time,
                r.paper_table_nav_time_pct,
            ));
        }
    }
    notes
}

/// A short GA run of the DWA weights of `astar-ga-dwa` on the built-in scenarios.
fn ga(scenarios: &[Scenario], pb: &ProgressBar) -> Result<GaResult> {
    let objective = DwaObjective::new(scenarios.to_vec())?;
    let config = GaConfig {
        population: GA_POPULATION,
        generations: GA_GENERATIONS,
        ..GaConfig::default()
    };
    let result = minimise(&config, |g| objective.evaluate(g), |_| pb.inc(1))?;
    Ok(result)
}

/// Section 4: the GA's convergence.
fn ga_section(out: &mut Out, ga: &GaResult) -> Result<Section> {
    let penalty = GaConfig::default().penalty;
    let hist = &ga.history;
    let failures: usize = hist.iter().map(|g| g.failures).sum();
    let first = hist.first().map_or(f64::NAN, |g| g.best);
    let line = format!(
        "GA of the DWA weights (a short run: {GA_POPULATION} x {GA_GENERATIONS}; the paper's is 20 x 30): best fitness {:.1} -> {:.1} \
         (time/s + length/m, mean over the 2 scenarios); best genes [velocity, heading, clearance] = [{}]; {} failed runs",
        first,
        ga.best_fitness,
        ga.best.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>().join(", "),
        failures
    );
    let mut section = Section::new(
        format!("4. {line}"),
        "4. GA convergence",
        format!("{line} Failed runs cost the penalty {penalty:.0e}; lines above the plot's top are clipped."),
    );
    let c = fusionnav_viz::tuning::convergence_chart(hist, penalty, "fitness: time/s + length/m");
    section.items.push(out.both(
        "ga-convergence",
        "best, mean and worst fitness per generation".into(),
        |p| c.save(p),
    )?);
    Ok(section)
}

/// Section 5: the animated `astar-ga-dwa` episode of [`ANIMATED`] and its viewer page, when
/// that scenario is built in.
fn animation_section(
    out: &mut Out,
    scenarios: &[Scenario],
    episodes: &[Run],
) -> Result<Option<Section>> {
    let method = Method::AStarGaDwa;
    let Some((si, _, e)) = episodes
        .iter()
        .find(|(si, m, _)| scenarios[*si].name == ANIMATED && *m == method)
    else {
        return Ok(None);
    };
    let s = &scenarios[*si];
    let name = format!("animation-{}-{}.svg", s.name, method.name());
    out.file(&name, |t| {
        save_episode_animation(t, s, e, &AnimationOptions::default()).map_err(anyhow::Error::from)
    })?;
    let viewer = format!("viewer-{}-{}.html", s.name, method.name());
    let page = fusionnav_viz::viewer::page(&fusionnav_viz::viewer::episode_data(s, e));
    std::fs::write(out.dir.join(&viewer), page)
        .with_context(|| format!("cannot write {}", out.dir.join(&viewer).display()))?;
    out.files.push(viewer.clone());
    let mut section = Section::new(
        format!("5. Animation of {} on {}: {name}", method.name(), s.name),
        "5. An episode, animated",
        "astar-ga-dwa on the dynamic scenario. Shown: the robot (disc of its radius, heading, dashed DWA \
         collision radius), the DWA's chosen trajectory each cycle (green: the commanded velocities held over \
         the prediction horizon; the other rollouts are not recorded), the current sub-goal (cyan diamond), \
         the current global path (red) and its key nodes (orange squares), the moving obstacle (yellow), \
         unknown obstacles (gray, black once seen), the trajectory so far and the simulated clock. At most \
         300 frames."
            .into(),
    );
    section.items.push(Item::Image {
        src: name,
        caption: "animated SVG (plays in a browser)".into(),
        link: None,
    });
    section.items.push(Item::Link {
        href: viewer,
        text: "the same episode in the viewer: a time slider over the map, the costmap, every plan, the rollout, \
               the moving obstacle and plots of speed, clearance and the critics (no network needed)"
            .into(),
    });
    Ok(Some(section))
}
