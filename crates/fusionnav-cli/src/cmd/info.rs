//! `fusionnav info MAP`.

use crate::args::InfoArgs;
use crate::config::RunConfig;
use anyhow::Result;
use std::process::ExitCode;

pub fn run(args: &InfoArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let map = cfg.load_map(&args.map, &args.map_args)?;
    let g = &map.grid;
    let c = g.counts();
    let o = g.origin();
    if args.json {
        let v = serde_json::json!({
            "file": args.map.display().to_string(),
            "format": map.format.name(),
            "width": g.width(),
            "height": g.height(),
            "resolution": g.resolution(),
            "origin": [o.x, o.y, o.yaw],
            "origin_yaw_applied": true,
            "free": c.free,
            "occupied": c.occupied,
            "unknown": c.unknown,
        });
        println!("{v}");
    } else {
        println!("file        {}", args.map.display());
        println!("format      {}", map.format.name());
        println!("size        {} x {} cells", g.width(), g.height());
        println!("resolution  {} m/cell", g.resolution());
        println!("origin      [{}, {}, {}]", o.x, o.y, o.yaw);
        if o.yaw != 0.0 {
            println!(
                "origin yaw  {} rad ({:.2} deg), applied: world = origin + R(yaw) * cell offset; --world positions are in this rotated frame",
                o.yaw,
                o.yaw.to_degrees()
            );
        } else {
            println!("origin yaw  0 rad (applied; the grid is aligned with the map frame)");
        }
        println!("free        {}", c.free);
        println!("occupied    {}", c.occupied);
        println!("unknown     {}", c.unknown);
    }
    Ok(ExitCode::SUCCESS)
}
