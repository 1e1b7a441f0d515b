//! `fusionnav view EPISODE_DIR|SCENARIO`: the episode viewer, served on 127.0.0.1.

use super::simulate::parse_method;
use crate::args::ViewArgs;
use crate::config::RunConfig;
use crate::exit::Exit;
use crate::outputs::Outputs;
use anyhow::{bail, Context, Result};
use fusionnav::nav::read_weights;
use fusionnav::sim::run_episode;
use serde_json::Value;
use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

/// The file of an episode folder that `view` reads (written by `simulate --episode DIR`).
pub const EPISODE_FILE: &str = "episode.json";

/// The viewer's data of an episode folder, checked for the keys the page reads.
fn read_episode_dir(dir: &Path) -> Result<Value> {
    let file = dir.join(EPISODE_FILE);
    let text = std::fs::read_to_string(&file).with_context(|| {
        format!(
            "cannot read {} (write it with `fusionnav simulate SCENARIO --episode {}`)",
            file.display(),
            dir.display()
        )
    })?;
    let data: Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", file.display()))?;
    for key in ["map", "frames", "plans", "movers", "events", "robot"] {
        if data.get(key).is_none() {
            bail!(
                "{}: no `{key}`: not an episode written by `fusionnav simulate --episode`",
                file.display()
            );
        }
    }
    if data["frames"].as_array().is_none_or(|f| f.is_empty()) {
        bail!("{}: `frames` must be a non-empty list", file.display());
    }
    Ok(data)
}

/// The viewer's data for the argument: an episode folder, or a scenario simulated now.
fn load(args: &ViewArgs, cfg: &RunConfig) -> Result<Value> {
    if args.episode.is_dir() {
        return read_episode_dir(&args.episode);
    }
    let method = parse_method(&args.method)?;
    let scenario = cfg.load_scenario(&args.episode, None)?;
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let episode = run_episode(&scenario, method, weights)
        .with_context(|| format!("{}", args.episode.display()))?;
    Ok(fusionnav_viz::viewer::episode_data(&scenario, &episode))
}

/// Asks the desktop to open `url` in its browser.
fn open_browser(url: &str) -> std::io::Result<()> {
    let mut cmd = if cfg!(target_os = "macos") {
        std::process::Command::new("open")
    } else if cfg!(windows) {
        let mut c = std::process::Command::new("cmd");
        c.args(["/C", "start", ""]);
        c
    } else {
        std::process::Command::new("xdg-open")
    };
    cmd.arg(url).spawn().map(|_| ())
}

pub fn run(args: &ViewArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let mut outs = Outputs::new(args.force);
    let html = outs.declare("--html", args.html.as_deref(), &["html", "htm"])?;
    let data = load(args, cfg)?;
    let page = fusionnav_viz::viewer::page(&data);
    if let Some(h) = &html {
        outs.put(Some(h), &page)?;
        outs.commit()?;
        println!("wrote {}", h.path().display());
        return Ok(Exit::Success.into());
    }
    let json = data.to_string();
    let server = tiny_http::Server::http(("127.0.0.1", args.port)).map_err(|e| {
        crate::usage!(
            "--port {}: cannot listen on 127.0.0.1:{}: {e}",
            args.port,
            args.port
        )
    })?;
    let port = server
        .server_addr()
        .to_ip()
        .map(|a| a.port())
        .context("the server has no IP address")?;
    let url = format!("http://127.0.0.1:{port}/");
    println!("serving {url} (Ctrl-C to stop)");
    std::io::stdout().flush()?;
    if args.open {
        if let Err(e) = open_browser(&url) {
            eprintln!("warning: cannot open a browser ({e}); open {url} yourself");
        }
    }
    let header = |v: &str| {
        tiny_http::Header::from_bytes(&b"Content-Type"[..], v.as_bytes())
            .map_err(|_| anyhow::anyhow!("bad header {v}"))
    };
    let html_type = header("text/html; charset=utf-8")?;
    let json_type = header("application/json")?;
    for request in server.incoming_requests() {
        let path = request.url().split('?').next().unwrap_or("").to_string();
        let response = match (request.method(), path.as_str()) {
            (tiny_http::Method::Get, "/" | "/index.html") => {
                tiny_http::Response::from_string(page.clone()).with_header(html_type.clone())
            }
            (tiny_http::Method::Get, "/episode.json") => {
                tiny_http::Response::from_string(json.clone()).with_header(json_type.clone())
            }
            _ => tiny_http::Response::from_string("not found").with_status_code(404),
        };
        if let Err(e) = request.respond(response) {
            eprintln!("warning: {path}: {e}");
        }
    }
    Ok(Exit::Success.into())
}
