//! Integration tests: io (Moving AI, ROS map_server, text grids).

use fusionnav::grid::{Cell, CellState, OccupancyGrid};
use fusionnav::io::{self, movingai, FormatError, LoadedMap, MapFormat};
use std::path::{Path, PathBuf};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

/// (map, width, height, scenario, queries, 8-decimal scen) from tests/data/movingai/SOURCE.md
/// (Berlin's scen prints 8 decimals, so it is judged as a new file),
/// except den312d: SOURCE.md says 321 queries, but the file holds 320 query lines and ends with an
/// empty line (`version 1` + 320 queries + blank = 322 newlines), so 320 is the count.
const MOVINGAI: [(&str, u32, u32, &str, usize, bool); 9] = [
    ("arena.map", 49, 49, "arena.map.scen", 160, false),
    ("den312d.map", 65, 81, "den312d.map.scen", 320, false),
    ("den200d.map", 320, 455, "den200d.map.scen", 1047, false),
    ("brc202d.map", 530, 481, "brc202d.map.scen", 2519, false),
    (
        "random-32-32-20.map",
        32,
        32,
        "random-32-32-20-random-1.scen",
        409,
        true,
    ),
    (
        "maze-32-32-2.map",
        32,
        32,
        "maze-32-32-2-random-1.scen",
        333,
        true,
    ),
    (
        "room-32-32-4.map",
        32,
        32,
        "room-32-32-4-random-1.scen",
        341,
        true,
    ),
    (
        "Berlin_0_256.map",
        256,
        256,
        "Berlin_0_256.map.scen",
        930,
        true,
    ),
    ("AR0011SR.map", 512, 512, "AR0011SR.map.scen", 1280, false),
];

#[test]
fn movingai_files_load_with_table_sizes_and_counts() {
    for (map, w, h, scen, n, new) in MOVINGAI {
        let grid = movingai::read_map(&data(&format!("movingai/{map}"))).unwrap();
        assert_eq!((grid.width(), grid.height()), (w, h), "{map}");
        assert_eq!(grid.resolution(), 1.0);
        let s = movingai::read_scen(&data(&format!("movingai/{scen}"))).unwrap();
        assert_eq!(s.queries.len(), n, "{scen}");
        let want = if new {
            movingai::ScenPrecision::Decimals8
        } else {
            movingai::ScenPrecision::Old
        };
        assert_eq!(s.precision, want, "{scen}");
        s.check_map(&grid).unwrap();
        // Every start and goal is a passable cell (unreachable pairs included).
        for q in &s.queries {
            let (a, b) = q.cells(&grid).unwrap();
            assert!(
                !grid.is_blocked(a) && !grid.is_blocked(b),
                "{scen}:{}",
                q.line
            );
        }
        // Through the generic reader too, with the file's convention.
        let loaded = io::read_map(&data(&format!("movingai/{map}")), None).unwrap();
        assert_eq!(loaded.format, MapFormat::MovingAi);
        assert_eq!(loaded.grid, grid);
    }
}

#[test]
fn movingai_special_files() {
    let den = movingai::read_scen(&data("movingai/den200d.map.scen")).unwrap();
    let unreachable: Vec<_> = den.queries.iter().filter(|q| q.unreachable()).collect();
    assert!(!unreachable.is_empty());
    assert!(unreachable.iter().all(|q| q.bucket == 0));
    let ar = movingai::read_scen(&data("movingai/AR0011SR.map.scen")).unwrap();
    assert_eq!(ar.version, "1.0");
    assert_eq!(ar.queries[0].map, "maps/bgmaps/AR0011SR.map");
    assert_eq!(ar.queries[0].start, (210, 395));
    assert_eq!(ar.queries[0].optimal, 244.95);
    let text = std::fs::read_to_string(data("movingai/Berlin_0_256.map")).unwrap();
    assert!(text.contains("\r\n"), "Berlin is a CRLF file");
    let arena = movingai::read_scen(&data("movingai/arena.map.scen")).unwrap();
    assert_eq!(arena.version, "1");
    assert_eq!(
        (
            arena.queries[0].line,
            arena.queries[0].start,
            arena.queries[0].goal
        ),
        (2, (1, 11), (1, 12))
    );
    // Top-left of arena is a tree (`T`): file (0, 0) is internal (0, 48).
    let grid = movingai::read_map(&data("movingai/arena.map")).unwrap();
    assert_eq!(movingai::cell_of(&grid, 0, 0), Some(Cell::new(0, 48)));
    assert!(grid.is_blocked(Cell::new(0, 48)));
    assert!(!grid.is_blocked(movingai::cell_of(&grid, 3, 1).unwrap()));
}

#[test]
fn movingai_round_trip() {
    let grid = movingai::read_map(&data("movingai/maze-32-32-2.map")).unwrap();
    let text = movingai::write_map(&grid);
    assert_eq!(
        movingai::parse_map(&text, Path::new("again.map")).unwrap(),
        grid
    );
}

#[test]
fn movingai_errors_name_file_and_line() {
    let p = Path::new("maps/x.map");
    let cases: [(&str, &str); 5] = [
        ("type octile\nheight 2\n", "maps/x.map:3: file ends early"),
        (
            "type octile\nheight 2\nwdth 4\nmap\n",
            "maps/x.map:3: expected `width N`, found `wdth 4`",
        ),
        (
            "type octile\nheight 2\nwidth 4x\nmap\n",
            "maps/x.map:3: width `4x`",
        ),
        (
            "type octile\nheight 2\nwidth 2\nmap\n..\n.\n",
            "maps/x.map:6: row has 1 cells, expected 2",
        ),
        (
            "type octile\nheight 1\nwidth 2\nmap\n.?\n",
            "maps/x.map:5:2: `?` is not a map cell",
        ),
    ];
    for (text, want) in cases {
        let e = movingai::parse_map(text, p).unwrap_err();
        assert!(e.to_string().starts_with(want), "{e} / {want}");
    }
    let s = Path::new("x.scen");
    let e = movingai::parse_scen("version 1\n0\tm\t4\t4\t0\t0\t1\n", s).unwrap_err();
    assert!(
        matches!(
            e,
            FormatError::FieldCount {
                line: 2,
                expected: 9,
                got: 7,
                ..
            }
        ),
        "{e}"
    );
    let e = movingai::parse_scen("version 1\n0 m 4 4 0 0 1 -1 2\n", s).unwrap_err();
    assert_eq!(
        e.to_string(),
        "x.scen:2: goal y `-1` is not a non-negative integer"
    );
    let e = movingai::parse_scen("", s).unwrap_err();
    assert!(matches!(e, FormatError::Truncated { line: 1, .. }));
    let e = movingai::read_map(Path::new("no/such/file.map")).unwrap_err();
    assert!(e.to_string().starts_with("no/such/file.map: "), "{e}");
}

// ---------------------------------------------------------------------------------------------
// ROS map_server

use fusionnav::grid::Origin;
use fusionnav::io::ros::{self, RosMode};
use fusionnav::io::{ascii, Channels, MapImage};

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("io").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn yaml(image: &str, occ: f64, free: f64, negate: &str, mode: Option<&str>) -> String {
    let mut s = format!(
        "image: {image}\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n\
         occupied_thresh: {occ}\nfree_thresh: {free}\nnegate: {negate}\n"
    );
    if let Some(m) = mode {
        s.push_str(&format!("mode: {m}\n"));
    }
    s
}

fn meta(occ: f64, free: f64, negate: bool, mode: RosMode) -> ros::RosMapMeta {
    let m = ros::parse_yaml(&yaml("x.pgm", occ, free, "0", None), Path::new("x.yaml")).unwrap();
    ros::RosMapMeta { negate, mode, ..m }
}

/// Values of a one-row image, left to right.
fn values(meta: &ros::RosMapMeta, bytes: &[u8]) -> Vec<i8> {
    let img = MapImage::decode(bytes, Path::new("hand.pgm")).unwrap();
    ros::occupancy_from_image(meta, &img).unwrap().data
}

fn p5_16(samples: &[u16]) -> Vec<u8> {
    let mut b = format!("P5\n# 16-bit\n{} 1\n65535\n", samples.len()).into_bytes();
    for s in samples {
        b.extend(s.to_be_bytes());
    }
    b
}

#[test]
fn ros_maps_load_with_size_resolution_origin_counts() {
    // (yaml, width, height, resolution, origin, occupied, free, unknown); the counts are the
    // pixel histograms of the images under each YAML's thresholds (inclusive).
    let cases = [
        (
            "tb3_sandbox.yaml",
            384,
            384,
            0.05,
            [-10.0, -10.0, 0.0],
            870,
            7903,
            138683,
        ),
        // depot's free_thresh 0.25 makes the saver's 205 (p = 0.196) free.
        (
            "depot.yaml",
            604,
            307,
            0.05,
            [0.0, 0.0, 0.0],
            5947,
            179481,
            0,
        ),
        // grey 179 (p = 0.298) lies between the thresholds.
        ("TenByTen.yaml", 10, 10, 1.0, [0.0, 0.0, 0.0], 20, 78, 2),
        ("testmap.yaml", 10, 10, 0.1, [2.0, 3.0, 1.0], 29, 71, 0),
    ];
    for (file, w, h, res, origin, occ, free, unk) in cases {
        let path = data(&format!("ros/{file}"));
        let grid = ros::read_map(&path).unwrap();
        assert_eq!(
            (grid.width(), grid.height(), grid.resolution()),
            (w, h, res),
            "{file}"
        );
        let o = grid.origin();
        assert_eq!([o.x, o.y, o.yaw], origin, "{file}");
        let c = grid.counts();
        assert_eq!((c.occupied, c.free, c.unknown), (occ, free, unk), "{file}");
        let loaded = io::read_map(&path, None).unwrap();
        assert_eq!(loaded.format, MapFormat::Ros);
        assert_eq!(loaded.grid, grid);
    }
}

#[test]
fn ros_rows_are_flipped() {
    // testmap.png, top row first: "#.........", ..., "####..###.", "####..###.", "..........".
    let grid = ros::read_map(&data("ros/testmap.yaml")).unwrap();
    let occ = ros::read_occupancy(&data("ros/testmap.yaml")).unwrap();
    assert_eq!(occ.meta.mode, RosMode::Trinary);
    assert_eq!(
        &occ.data[..10],
        &[0; 10],
        "data starts with the image's bottom row"
    );
    assert_eq!(grid.state(Cell::new(0, 9)), CellState::Occupied);
    assert_eq!(grid.state(Cell::new(0, 0)), CellState::Free);
    assert_eq!(grid.state(Cell::new(1, 2)), CellState::Occupied);
    assert_eq!(grid.state(Cell::new(4, 2)), CellState::Free);
    let text = format!("{grid:?}");
    assert!(text.starts_with("#.........\n#.....##..\n"), "{text}");
    assert!(text.ends_with("####..###.\n..........\n"), "{text}");
}

#[test]
fn pgm_threshold_edges_are_inclusive() {
    let m = meta(0.6, 0.2, false, RosMode::Trinary);
    // 8-bit P5: p = (255 - v) / 255; 102 -> 0.6 exactly, 204 -> 0.2 exactly.
    assert_eq!(
        values(&m, b"P5\n6 1\n255\n\x00\x66\x67\xcb\xcc\xff"),
        [100, 100, -1, -1, 0, 0]
    );
    // 8-bit P2 with a small maxval: p = (5 - v) / 5.
    assert_eq!(
        values(&m, b"P2\n# c\n6 1\n5\n0 2 3 3 4 5\n"),
        [100, 100, -1, -1, 0, 0]
    );
    // 16-bit P5: 26214 -> 0.6, 52428 -> 0.2 (of 65535).
    assert_eq!(
        values(&m, &p5_16(&[0, 26214, 26215, 52427, 52428, 65535])),
        [100, 100, -1, -1, 0, 0]
    );
    // 16-bit P2 with maxval 1000: 400 -> 0.6, 800 -> 0.2.
    assert_eq!(
        values(&m, b"P2 6 1 1000 0 400 401 799 800 1000"),
        [100, 100, -1, -1, 0, 0]
    );
    // The map savers' 205 is unknown under the usual free_thresh 0.196.
    let usual = meta(0.65, 0.196, false, RosMode::Trinary);
    assert_eq!(values(&usual, b"P5 3 1 255\n\xfe\x00\xcd"), [0, 100, -1]);
}

#[test]
fn pgm_negate_scale_raw() {
    // negate: p = v / maxval.
    let neg = meta(0.6, 0.2, true, RosMode::Trinary);
    assert_eq!(values(&neg, b"P2 5 1 5 5 3 2 1 0"), [100, 100, -1, 0, 0]);
    // scale: between the thresholds, round((p - free) / (occ - free) * 100).
    let scale = meta(0.6, 0.2, false, RosMode::Scale);
    assert_eq!(
        values(&scale, b"P2 7 1 10 0 4 5 6 7 8 10"),
        [100, 100, 75, 50, 25, 0, 0]
    );
    // raw: the grey value is the occupancy, 0..=100, else unknown; negate ignored.
    let raw = meta(0.6, 0.2, true, RosMode::Raw);
    assert_eq!(
        values(&raw, b"P5 5 1 255\n\x00\x32\x64\x65\xff"),
        [0, 50, 100, -1, -1]
    );
    assert_eq!(values(&raw, &p5_16(&[257 * 50, 257 * 101])), [50, -1]);
    // Values strictly between 0 and 100 are unknown in the grid, free for Nav2's static layer.
    let img = MapImage::decode(b"P2 3 1 10 0 6 10", Path::new("s.pgm")).unwrap();
    let occ = ros::occupancy_from_image(&scale, &img).unwrap();
    assert_eq!(occ.data, [100, 50, 0]);
    assert_eq!(format!("{:?}", occ.to_grid().unwrap()), "#?.\n");
    assert_eq!(format!("{:?}", occ.to_grid_lethal(100).unwrap()), "#..\n");
}

fn png<P, S>(w: u32, pixels: &[P]) -> Vec<u8>
where
    P: image::Pixel<Subpixel = S> + image::PixelWithColorType,
    S: image::Primitive,
    [S]: image::EncodableLayout,
{
    let mut buf = image::ImageBuffer::<P, Vec<S>>::new(w, pixels.len() as u32 / w);
    for (i, p) in pixels.iter().enumerate() {
        buf.put_pixel(i as u32 % w, i as u32 / w, *p);
    }
    let mut out = std::io::Cursor::new(Vec::new());
    buf.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

#[test]
fn png_grey_rgb_alpha() {
    use image::{Luma, LumaA, Rgb, Rgba};
    let m = meta(0.6, 0.2, false, RosMode::Trinary);
    let scale = meta(0.6, 0.2, false, RosMode::Scale);
    let raw = meta(0.6, 0.2, false, RosMode::Raw);

    let grey = png(4, &[Luma([0u8]), Luma([102]), Luma([103]), Luma([204])]);
    let img = MapImage::decode(&grey, Path::new("g.png")).unwrap();
    assert_eq!(img.channels, Channels::Grey);
    assert_eq!(values(&m, &grey), [100, 100, -1, 0]);

    let grey16 = png(2, &[Luma([26214u16]), Luma([52428])]);
    assert_eq!(values(&m, &grey16), [100, 0]);

    // RGB: the grey is the mean of R, G, B (Nav2). (255, 0, 0) -> 85 -> p = 2/3.
    let rgb = png(
        3,
        &[Rgb([255u8, 0, 0]), Rgb([255, 255, 0]), Rgb([255, 255, 255])],
    );
    assert_eq!(values(&m, &rgb), [100, -1, 0]);

    // Alpha below 255 is unknown in trinary and scale mode, ignored in raw mode.
    let la = png(3, &[LumaA([0u8, 255]), LumaA([0, 254]), LumaA([255, 0])]);
    assert_eq!(
        MapImage::decode(&la, Path::new("a.png")).unwrap().channels,
        Channels::GreyAlpha
    );
    assert_eq!(values(&m, &la), [100, -1, -1]);
    let rgba = png(
        3,
        &[
            Rgba([255u8, 255, 255, 255]),
            Rgba([255, 255, 255, 128]),
            Rgba([50, 50, 50, 0]),
        ],
    );
    assert_eq!(values(&m, &rgba), [0, -1, -1]);
    assert_eq!(values(&scale, &rgba), [0, -1, -1]);
    assert_eq!(values(&raw, &rgba), [-1, -1, 50]);
}

#[test]
fn ros_files_from_disk_and_writer_round_trip() {
    let dir = scratch("ros_disk");
    // A hand-made P2 map beside its YAML, with an extra key and mode scale.
    std::fs::write(dir.join("m.pgm"), b"P2\n3 2\n255\n0 254 205\n254 254 0\n").unwrap();
    let text = format!(
        "map_type: occupancy\n{}",
        yaml("m.pgm", 0.65, 0.196, "false", Some("scale"))
    );
    std::fs::write(dir.join("m.yaml"), text).unwrap();
    let occ = ros::read_occupancy(&dir.join("m.yaml")).unwrap();
    assert_eq!(occ.meta.mode, RosMode::Scale);
    assert_eq!(occ.meta.image, dir.join("m.pgm"));
    assert_eq!((occ.width, occ.height), (3, 2));
    assert_eq!(occ.data, [0, 0, 100, 100, 0, 0]);

    // Writer: round trip, and no overwriting unless asked.
    let mut grid = occ.to_grid().unwrap().with_origin(Origin {
        x: -1.25,
        y: 3.5,
        yaw: 0.3,
    });
    grid.set(Cell::new(1, 1), CellState::Unknown);
    let out = dir.join("out.yaml");
    let image = ros::write_map(&grid, &out, "out.pgm", false).unwrap();
    assert_eq!(image, dir.join("out.pgm"));
    assert_eq!(ros::read_map(&out).unwrap(), grid);
    let e = ros::write_map(&grid, &out, "out.pgm", false).unwrap_err();
    assert!(matches!(e, FormatError::Exists { .. }), "{e}");
    std::fs::remove_file(&out).unwrap();
    let e = ros::write_map(&grid, &out, "out.pgm", false).unwrap_err();
    assert!(
        matches!(&e, FormatError::Exists { path } if path == &image),
        "{e}"
    );
    assert!(!out.exists(), "nothing written when refusing");
    grid.set(Cell::new(0, 0), CellState::Occupied);
    ros::write_map(&grid, &out, "out.pgm", true).unwrap();
    assert_eq!(ros::read_map(&out).unwrap(), grid);

    // The real tb3 map survives a write and read.
    let tb3 = ros::read_map(&data("ros/tb3_sandbox.yaml")).unwrap();
    ros::write_map(&tb3, &dir.join("tb3.yaml"), "tb3.pgm", false).unwrap();
    assert_eq!(ros::read_map(&dir.join("tb3.yaml")).unwrap(), tb3);
}

#[test]
fn ros_errors_name_the_key() {
    let p = Path::new("maps/m.yaml");
    let full = yaml("m.pgm", 0.65, 0.196, "0", None);
    for key in [
        "image",
        "resolution",
        "origin",
        "occupied_thresh",
        "free_thresh",
        "negate",
    ] {
        let text: String = full
            .lines()
            .filter(|l| !l.starts_with(key))
            .map(|l| format!("{l}\n"))
            .collect();
        let e = ros::parse_yaml(&text, p).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("maps/m.yaml: missing required key `{key}`")
        );
    }
    let e = ros::parse_yaml(&format!("{full}mode: ternary\n"), p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "maps/m.yaml:7: `mode` must be one of trinary, scale, raw, found \"ternary\""
    );
    let e = ros::parse_yaml(&full.replace("resolution: 0.1", "resolution: -1"), p).unwrap_err();
    assert!(
        matches!(
            e,
            FormatError::BadValue {
                key: "resolution",
                line: Some(2),
                ..
            }
        ),
        "{e}"
    );
    let e = ros::parse_yaml(&full.replace("[0.0, 0.0, 0.0]", "[0.0, 0.0]"), p).unwrap_err();
    assert!(
        matches!(e, FormatError::BadValue { key: "origin", .. }),
        "{e}"
    );
    let e = ros::parse_yaml(&full.replace("0.65", "high"), p).unwrap_err();
    assert!(
        matches!(
            e,
            FormatError::BadValue {
                key: "occupied_thresh",
                ..
            }
        ),
        "{e}"
    );

    let dir = scratch("ros_errors");
    std::fs::write(dir.join("m.yaml"), &full).unwrap();
    let e = ros::read_map(&dir.join("m.yaml")).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, FormatError::MissingImage { line: Some(1), .. }),
        "{msg}"
    );
    assert!(
        msg.contains("`image`") && msg.contains(&dir.join("m.pgm").display().to_string()),
        "{msg}"
    );
    std::fs::write(dir.join("m.pgm"), b"P5\n4 4\n255\n\x00\x00").unwrap();
    let e = ros::read_map(&dir.join("m.yaml")).unwrap_err();
    assert!(
        matches!(&e, FormatError::Image { path, .. } if path == &dir.join("m.pgm")),
        "{e}"
    );
}

// ---------------------------------------------------------------------------------------------
// Text grids, formats and coordinates

#[test]
fn ascii_file_round_trip() {
    let dir = scratch("ascii");
    let grid = movingai::read_map(&data("movingai/room-32-32-4.map")).unwrap();
    std::fs::write(dir.join("room.txt"), ascii::write(&grid)).unwrap();
    let loaded = io::read_map(&dir.join("room.txt"), None).unwrap();
    assert_eq!(loaded.format, MapFormat::Ascii);
    assert_eq!(loaded.grid, grid);
    let e = ascii::parse("..\n.#.\n", Path::new("g.txt")).unwrap_err();
    assert_eq!(e.to_string(), "g.txt:2: row has 3 cells, expected 2");
}

#[test]
fn formats_by_name_and_extension() {
    for f in MapFormat::ALL {
        assert_eq!(f.name().parse::<MapFormat>(), Ok(f));
    }
    assert!("png".parse::<MapFormat>().is_err());
    for (name, want) in [
        ("a.map", Some(MapFormat::MovingAi)),
        ("a.YAML", Some(MapFormat::Ros)),
        ("a.yml", Some(MapFormat::Ros)),
        ("a.txt", Some(MapFormat::Ascii)),
        ("a.grid", Some(MapFormat::Ascii)),
        ("a.pgm", None),
        ("a", None),
    ] {
        assert_eq!(MapFormat::from_path(Path::new(name)), want, "{name}");
    }
    let e = io::read_map(Path::new("maps/a.pgm"), None).unwrap_err();
    assert!(matches!(e, FormatError::UnknownFormat { .. }));
    assert!(
        e.to_string().starts_with("maps/a.pgm: unknown map format"),
        "{e}"
    );
    // An explicit format wins over the extension.
    let dir = scratch("formats");
    std::fs::write(dir.join("x.dat"), "#.\n..\n").unwrap();
    let m = io::read_map(&dir.join("x.dat"), Some(MapFormat::Ascii)).unwrap();
    assert_eq!(m.grid.state(Cell::new(0, 1)), CellState::Occupied);
}

#[test]
fn loaded_map_coordinates_both_conventions() {
    let grid = OccupancyGrid::new(5, 3, 1.0).unwrap();
    for format in [MapFormat::MovingAi, MapFormat::Ascii] {
        let m = LoadedMap {
            grid: grid.clone(),
            format,
        };
        assert_eq!(m.to_cell(0, 0), Some(Cell::new(0, 2)));
        assert_eq!(m.to_cell(4, 2), Some(Cell::new(4, 0)));
        assert_eq!(m.to_cell(5, 0), None);
        assert_eq!(m.to_cell(0, -1), None);
        assert_eq!(m.from_cell(Cell::new(3, 0)), (3, 2));
    }
    let m = LoadedMap {
        grid: grid.clone(),
        format: MapFormat::Ros,
    };
    assert_eq!(m.to_cell(4, 2), Some(Cell::new(4, 2)));
    assert_eq!(m.to_cell(0, 3), None);
    assert_eq!(m.from_cell(Cell::new(3, 0)), (3, 0));
    for x in 0..5 {
        for y in 0..3 {
            for format in MapFormat::ALL {
                let m = LoadedMap {
                    grid: grid.clone(),
                    format,
                };
                let c = m.to_cell(x, y).unwrap();
                assert_eq!(m.from_cell(c), (x as u32, y as u32));
            }
        }
    }
    // A Moving AI query's start as a LoadedMap cell equals movingai::cell_of.
    let path = data("movingai/arena.map");
    let m = io::read_map(&path, None).unwrap();
    let s = movingai::read_scen(&data("movingai/arena.map.scen")).unwrap();
    let (x, y) = s.queries[0].start;
    assert_eq!(
        m.to_cell(x as i64, y as i64),
        movingai::cell_of(&m.grid, x, y)
    );
}

// ---------------------------------------------------------------------------------------------
// No input panics a parser

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    fn cells() -> impl Strategy<Value = String> {
        proptest::collection::vec(
            prop::sample::select(vec![
                '.', '@', 'T', '#', '?', 'x', '\n', '\r', ' ', '\t', '1',
            ]),
            0..80,
        )
        .prop_map(|v| v.into_iter().collect())
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let p = Path::new("fuzz");
            let text = String::from_utf8_lossy(&bytes);
            let _ = movingai::parse_map(&text, p);
            let _ = movingai::parse_scen(&text, p);
            let _ = ascii::parse(&text, p);
            let _ = ros::parse_yaml(&text, p);
            let _ = MapImage::decode(&bytes, p);
            let mut pgm = b"P5\n3 2\n255\n".to_vec();
            pgm.extend(&bytes);
            let _ = MapImage::decode(&pgm, p);
        }

        #[test]
        fn near_valid_text_never_panics(
            h in 0u32..6, w in 0u32..6, body in cells(), scen in "[0-9 .\tm\n-]{0,80}",
            pnm in "P[2356][0-9 #\n]{0,40}",
        ) {
            let p = Path::new("fuzz");
            let map = format!("type octile\nheight {h}\nwidth {w}\nmap\n{body}");
            if let Ok(g) = movingai::parse_map(&map, p) {
                prop_assert_eq!(movingai::parse_map(&movingai::write_map(&g), p).unwrap(), g);
            }
            if let Ok(g) = ascii::parse(&body, p) {
                prop_assert_eq!(ascii::parse(&ascii::write(&g), p).unwrap(), g);
            }
            let _ = movingai::parse_scen(&format!("version 1\n{scen}"), p);
            let _ = MapImage::decode(pnm.as_bytes(), p);
            let y = format!("image: a\nresolution: {scen}\norigin: [{body}]\n");
            let _ = ros::parse_yaml(&y, p);
        }

        #[test]
        fn pgm_round_trip(states in proptest::collection::vec(0u8..3, 1..60), w in 1u32..8) {
            let h = (states.len() as u32).div_ceil(w);
            let mut grid = OccupancyGrid::new(w, h, 0.05).unwrap();
            for (i, s) in states.iter().enumerate() {
                let c = grid.cell_of(i);
                grid.set(c, [CellState::Free, CellState::Occupied, CellState::Unknown][*s as usize]);
            }
            let meta = ros::parse_yaml(&ros::yaml_text(&grid, "g.pgm"), Path::new("g.yaml")).unwrap();
            let img = MapImage::decode(&ros::pgm_bytes(&grid), Path::new("g.pgm")).unwrap();
            prop_assert_eq!(ros::grid_from_image(&meta, &img).unwrap(), grid);
        }
    }
}
