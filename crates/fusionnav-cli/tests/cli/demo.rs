//! `fusionnav demo`: what it writes, and the folders it refuses.

use super::support::{folder, fusionnav};
use std::path::{Component, Path};

/// Every `src="..."` and `href="..."` value of an HTML document.
fn references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(key) {
            let after = &rest[i + key.len()..];
            let j = after.find('"').expect("a closed attribute");
            out.push(after[..j].to_string());
            rest = &after[j..];
        }
    }
    out
}

#[test]
fn demo_writes_a_report_whose_links_are_files_it_wrote() {
    // Run from an unrelated folder: everything the demo needs is built into the binary.
    let cwd = folder("demo-run");
    let out = cwd.join("out");
    let r = fusionnav("demo")
        .flag("--out", &out)
        .current_dir(&cwd)
        .run();
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(
        r.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&r.stderr)
    );
    for table in ["Tables 3-6", "Ablation", "Table 9", "GA", "Animation"] {
        assert!(stdout.contains(table), "no {table} in:\n{stdout}");
    }
    // The progress bar is hidden when stderr is not a terminal.
    assert!(
        r.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let refs = references(&html);
    assert!(refs.len() > 30, "{refs:?}");
    let canon = out.canonicalize().unwrap();
    for f in &refs {
        let p = Path::new(f);
        assert!(
            p.components().all(|c| matches!(c, Component::Normal(_))),
            "{f} is not a plain relative path"
        );
        let file = out.join(p);
        assert!(file.is_file(), "{f} is referenced but was not written");
        assert!(
            file.canonicalize().unwrap().starts_with(&canon),
            "{f} lies outside"
        );
    }
    // Figures of every kind are there, SVG and PNG, and the animation.
    for f in [
        "search-30x30-conventional.svg",
        "search-30x30-improved.png",
        "paths-50x50-extreme.svg",
        "ablation.png",
        "table9-length.svg",
        "table9-time.png",
        "ga-convergence.svg",
        "fusion-paper-dynamic-astar-ga-dwa.png",
        "fusion-paper-static-astar-dwa.svg",
        "animation-paper-dynamic-astar-ga-dwa.svg",
    ] {
        assert!(refs.iter().any(|r| r == f), "{f} is not in the report");
    }
    let png = image_size(&out.join("search-10x10-conventional.png"));
    assert!(png.0 >= 240 && png.1 >= 240, "{png:?}");
    check_report_pictures(&out, &html, &refs);
    // The folder is the demo's now: a second run may overwrite it without --force.
    assert!(out.join(".fusionnav-demo").is_file());
    let again = fusionnav("demo")
        .flag("--out", &out)
        .current_dir(&cwd)
        .run();
    assert!(again.status.success());
    let _ = std::fs::remove_dir_all(&cwd);
}

/// The report shows PNGs and links each to its SVG; every PNG has text in its title row (it is
/// its SVG rasterised with the embedded font), and no two text boxes of any picture, as resvg
/// lays them out, overlap.
fn check_report_pictures(out: &Path, html: &str, refs: &[String]) {
    let pngs: Vec<&String> = refs.iter().filter(|r| r.ends_with(".png")).collect();
    assert!(pngs.len() >= 20, "{pngs:?}");
    for png in pngs {
        assert!(
            html.contains(&format!("<img src=\"{png}\"")),
            "{png} is linked, not shown"
        );
        let svg_name = png.replace(".png", ".svg");
        assert!(refs.contains(&svg_name), "{png} has no SVG link");
        let img = image::open(out.join(png)).unwrap().to_rgb8();
        let svg = std::fs::read_to_string(out.join(&svg_name)).unwrap();
        let again = fusionnav_viz::svg::rasterise(&svg).unwrap();
        assert_eq!(again.dimensions(), img.dimensions(), "{png}");
        let dark = (0..26.min(img.height()))
            .flat_map(|y| (0..img.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c < 100))
            .count();
        assert!(
            dark > 40,
            "{png}: no text in the title row ({dark} dark pixels)"
        );
        let boxes = fusionnav_viz::svg::rendered_text_boxes(&svg).unwrap();
        assert!(boxes.len() >= 5, "{png}: {} labels", boxes.len());
        let b: Vec<_> = boxes.iter().map(|(_, b)| *b).collect();
        let over: Vec<_> = fusionnav_viz::svg::overlapping(&b, 0.5)
            .into_iter()
            .map(|(i, j)| (&boxes[i].0, &boxes[j].0))
            .collect();
        assert!(over.is_empty(), "{png}: overlapping labels {over:?}");
    }
}

/// Width and height from a PNG's IHDR chunk.
fn image_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn demo_refuses_a_foreign_non_empty_folder() {
    let cwd = folder("demo-refuse");
    let foreign = cwd.join("mine");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "keep me").unwrap();
    let r = fusionnav("demo")
        .flag("--out", "mine")
        .current_dir(&cwd)
        .run();
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("mine") && err.contains("--force"), "{err}");
    assert_eq!(
        std::fs::read_dir(&foreign).unwrap().count(),
        1,
        "it wrote into the folder"
    );
    // A file in the way is refused too.
    std::fs::write(cwd.join("afile"), "x").unwrap();
    let r = fusionnav("demo")
        .flag("--out", "afile")
        .current_dir(&cwd)
        .run();
    assert_eq!(r.status.code(), Some(2));
    // An existing empty folder is fine; --force writes into a foreign one, keeping its files.
    std::fs::create_dir_all(cwd.join("empty")).unwrap();
    assert!(fusionnav("demo")
        .flag("--out", "empty")
        .current_dir(&cwd)
        .run()
        .status
        .success());
    let r = fusionnav("demo")
        .flag("--out", "mine")
        .arg("--force")
        .current_dir(&cwd)
        .run();
    assert!(r.status.success());
    assert!(foreign.join("index.html").is_file());
    assert_eq!(
        std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "keep me"
    );
    let _ = std::fs::remove_dir_all(&cwd);
}
