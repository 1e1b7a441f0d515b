//! ROS map_server maps: a YAML file and the image it names (PGM or PNG), with the exact pixel
//! semantics of the ROS 2 Nav2 map server.
//!
//! The YAML keys: `image` (path relative to the YAML's folder), `resolution` (m/pixel), `origin`
//! `[x, y, yaw]` (pose of the lower-left pixel), `occupied_thresh`, `free_thresh`, `negate`
//! (0/1 or a bool) and the optional `mode` (`trinary` (default), `scale`, `raw`). Unknown keys
//! (such as `map_type`) are ignored; a missing or malformed required key is an error naming it.
//!
//! Pixels become ROS occupancy values (`-1` unknown, `0..=100`), see [`occupancy_value`]:
//! with brightness `b` in 0..=1 (mean of the colour samples over the image's maxval) and
//! `p = 1 - b` (`p = b` when negated),
//! - **trinary**: `p >= occupied_thresh` -> 100, `p <= free_thresh` -> 0, else -1;
//! - **scale**: the same, and in between `round((p - free) / (occ - free) * 100)`;
//! - **raw**: `round(b * 255)` is the value when in 0..=100, else -1 (no negate, alpha ignored).
//!
//! The comparisons are **inclusive**, as Nav2's; ROS 1's map_server used strict `>` and `<`, so
//! a pixel exactly on a threshold was unknown there and is occupied or free here. As in Nav2, in
//! trinary and scale mode a pixel whose alpha is below the maximum is unknown.
//!
//! Image row 0 is the top of the map: it becomes grid row `height - 1` (the ROS message, and
//! [`RosOccupancy::data`], start with the bottom row).
//!
//! ```
//! use fusionnav::grid::CellState;
//! use fusionnav::io::{ros, MapImage};
//! use std::path::Path;
//!
//! let meta = ros::parse_yaml(
//!     "image: m.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\n\
//!      occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n",
//!     Path::new("maps/m.yaml"),
//! )
//! .unwrap();
//! assert_eq!(meta.image, Path::new("maps/m.pgm"));
//! // A 3 x 1 image written as map savers do: free, occupied, unknown.
//! let img = MapImage::decode(b"P5\n3 1\n255\n\xfe\x00\xcd", &meta.image).unwrap();
//! let occ = ros::occupancy_from_image(&meta, &img).unwrap();
//! assert_eq!(occ.data, vec![0, 100, -1]);
//! let grid = occ.to_grid().unwrap();
//! assert_eq!(format!("{grid:?}"), ".#?\n");
//! assert_eq!(grid.origin().x, -1.0);
//! ```

use super::{grid_error, read_bytes_within, read_text_within, FormatError, MapImage};
use crate::grid::{CellState, GridError, OccupancyGrid, Origin};
use crate::limits::{Budget, MAX_YAML_DEPTH};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use yaml_rust2::{Yaml, YamlLoader};

/// How pixels become occupancy values (the YAML's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RosMode {
    /// Occupied (100), free (0) or unknown (-1) by the two thresholds. The default.
    #[default]
    Trinary,
    /// Like trinary, but values between the thresholds scale linearly to 0..=100.
    Scale,
    /// The grey value is the occupancy (0..=100, anything else unknown).
    Raw,
}

impl RosMode {
    /// The YAML spelling: `trinary`, `scale` or `raw`.
    pub const fn name(self) -> &'static str {
        match self {
            RosMode::Trinary => "trinary",
            RosMode::Scale => "scale",
            RosMode::Raw => "raw",
        }
    }
}

/// The contents of a map YAML.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMapMeta {
    /// The image file, resolved against the YAML's folder (absolute paths kept).
    pub image: PathBuf,
    /// Metres per pixel, > 0.
    pub resolution: f64,
    /// Pose `[x, y, yaw]` of the lower-left pixel's corner: metres, metres, radians CCW.
    pub origin: [f64; 3],
    /// Occupancy probability at or above which a pixel is occupied, in 0..=1.
    pub occupied_thresh: f64,
    /// Occupancy probability at or below which a pixel is free, in 0..=occupied_thresh.
    pub free_thresh: f64,
    /// Whether white means occupied (p = brightness instead of 1 - brightness).
    pub negate: bool,
    /// How pixels become values.
    pub mode: RosMode,
}

impl RosMapMeta {
    /// The grid origin of this map.
    pub fn grid_origin(&self) -> Origin {
        Origin {
            x: self.origin[0],
            y: self.origin[1],
            yaw: self.origin[2],
        }
    }
}

/// A map as the ROS map server publishes it: occupancy values row-major from the origin cell
/// (the **bottom** row first), `-1` unknown, `0..=100` the occupancy in percent.
#[derive(Clone, Debug, PartialEq)]
pub struct RosOccupancy {
    /// The YAML it came from.
    pub meta: RosMapMeta,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width * height` values, index `y * width + x` with row 0 at the bottom.
    pub data: Vec<i8>,
}

impl RosOccupancy {
    /// The grid: 100 occupied, 0 free, -1 unknown; values 1..=99 (scale and raw mode only) are
    /// [`CellState::Unknown`], neither known free nor known occupied (so blocked under the
    /// default [`UnknownPolicy`](crate::grid::UnknownPolicy)). Use
    /// [`to_grid_lethal`](Self::to_grid_lethal) for Nav2's static-layer reading instead.
    pub fn to_grid(&self) -> Result<OccupancyGrid, GridError> {
        self.grid_by(|v| match v {
            0 => CellState::Free,
            100 => CellState::Occupied,
            _ => CellState::Unknown,
        })
    }

    /// The grid as Nav2's static costmap layer reads a map with `trinary_costmap: true`:
    /// -1 unknown, values `>= lethal` occupied (Nav2's `lethal_cost_threshold`, default 100),
    /// every other value free.
    pub fn to_grid_lethal(&self, lethal: i8) -> Result<OccupancyGrid, GridError> {
        self.grid_by(|v| {
            if v == -1 {
                CellState::Unknown
            } else if v >= lethal {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
    }

    fn grid_by(&self, f: impl Fn(i8) -> CellState) -> Result<OccupancyGrid, GridError> {
        let states = self.data.iter().map(|&v| f(v)).collect();
        Ok(
            OccupancyGrid::from_states(self.width, self.height, self.meta.resolution, states)?
                .with_origin(self.meta.grid_origin()),
        )
    }
}

/// Parses a map YAML; `path` names it in errors and its folder resolves the `image` path.
pub fn parse_yaml(text: &str, path: &Path) -> Result<RosMapMeta, FormatError> {
    check_yaml_shape(text, path)?;
    let docs = YamlLoader::load_from_str(text).map_err(|e| FormatError::Yaml {
        path: path.to_path_buf(),
        line: Some(e.marker().line()),
        message: e.info().to_string(),
    })?;
    let Some(Yaml::Hash(hash)) = docs.into_iter().next() else {
        return Err(FormatError::Yaml {
            path: path.to_path_buf(),
            line: None,
            message: "expected a mapping of keys (image, resolution, origin, ...)".into(),
        });
    };
    let get = |key: &'static str| hash.get(&Yaml::String(key.to_string()));
    let req = |key: &'static str| {
        get(key).ok_or(FormatError::MissingKey {
            path: path.to_path_buf(),
            key,
        })
    };
    let bad = |key: &'static str, expected: &str, found: &Yaml| FormatError::BadValue {
        path: path.to_path_buf(),
        line: key_line(text, key),
        key,
        expected: expected.to_string(),
        found: describe(found),
    };
    let number = |key: &'static str, expected: &str, ok: &dyn Fn(f64) -> bool| {
        let v = req(key)?;
        match as_f64(v) {
            Some(x) if ok(x) => Ok(x),
            _ => Err(bad(key, expected, v)),
        }
    };

    let image = match req("image")? {
        Yaml::String(s) if !s.is_empty() => s.clone(),
        v => return Err(bad("image", "a file path", v)),
    };
    let resolution = number("resolution", "a positive number (metres per pixel)", &|x| {
        x.is_finite() && x > 0.0
    })?;
    let origin = match req("origin")? {
        Yaml::Array(a) if a.len() == 3 => {
            let xs: Vec<f64> = a
                .iter()
                .filter_map(as_f64)
                .filter(|x| x.is_finite())
                .collect();
            match xs.as_slice() {
                &[x, y, yaw] => [x, y, yaw],
                _ => {
                    return Err(bad(
                        "origin",
                        "a list of 3 numbers [x, y, yaw]",
                        req("origin")?,
                    ))
                }
            }
        }
        v => return Err(bad("origin", "a list of 3 numbers [x, y, yaw]", v)),
    };
    let unit = |x: f64| (0.0..=1.0).contains(&x);
    let occupied_thresh = number("occupied_thresh", "a number in 0..=1", &unit)?;
    let free_thresh = number(
        "free_thresh",
        &format!("a number in 0..=occupied_thresh ({occupied_thresh})"),
        &|x| unit(x) && x <= occupied_thresh,
    )?;
    let negate = match req("negate")? {
        Yaml::Integer(0) => false,
        Yaml::Integer(1) => true,
        Yaml::Boolean(b) => *b,
        v => return Err(bad("negate", "0, 1, true or false", v)),
    };
    let mode = match get("mode") {
        None => RosMode::Trinary,
        Some(Yaml::String(s)) if s == "trinary" => RosMode::Trinary,
        Some(Yaml::String(s)) if s == "scale" => RosMode::Scale,
        Some(Yaml::String(s)) if s == "raw" => RosMode::Raw,
        Some(v) => return Err(bad("mode", "one of trinary, scale, raw", v)),
    };
    let image = PathBuf::from(image);
    let image = if image.is_absolute() {
        image
    } else {
        path.parent().unwrap_or(Path::new("")).join(image)
    };
    Ok(RosMapMeta {
        image,
        resolution,
        origin,
        occupied_thresh,
        free_thresh,
        negate,
        mode,
    })
}

/// Refuses anchors, aliases and nesting deeper than [`MAX_YAML_DEPTH`] before the YAML is
/// loaded: alias expansion is exponential (the "billion laughs" file), and a map YAML needs none.
fn check_yaml_shape(text: &str, path: &Path) -> Result<(), FormatError> {
    use yaml_rust2::parser::{Event, Parser};
    let refuse = |line: usize, message: &str| FormatError::Yaml {
        path: path.to_path_buf(),
        line: Some(line),
        message: message.to_string(),
    };
    let mut parser = Parser::new_from_str(text);
    let mut depth = 0usize;
    loop {
        let (event, mark) = parser.next_token().map_err(|e| FormatError::Yaml {
            path: path.to_path_buf(),
            line: Some(e.marker().line()),
            message: e.info().to_string(),
        })?;
        match event {
            Event::StreamEnd => return Ok(()),
            Event::Alias(_)
            | Event::Scalar(_, _, 1.., _)
            | Event::SequenceStart(1.., _)
            | Event::MappingStart(1.., _) => {
                return Err(refuse(
                    mark.line(),
                    "anchors and aliases (`&name`, `*name`) are not allowed in a map YAML",
                ))
            }
            Event::SequenceStart(..) | Event::MappingStart(..) => {
                depth += 1;
                if depth > MAX_YAML_DEPTH {
                    return Err(refuse(
                        mark.line(),
                        &format!("nested deeper than {MAX_YAML_DEPTH} levels"),
                    ));
                }
            }
            Event::SequenceEnd | Event::MappingEnd => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
}

/// Reads a map YAML (not its image).
pub fn read_yaml(path: &Path) -> Result<RosMapMeta, FormatError> {
    parse_yaml(&read_text_within(path, &Budget::default())?, path)
}

/// The ROS occupancy value of one pixel (index from the top-left), as the Nav2 map server
/// computes it; see the [module docs](self).
///
/// ```
/// use fusionnav::io::{ros, MapImage};
/// use std::path::Path;
/// let mut meta = ros::parse_yaml(
///     "image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.6\nfree_thresh: 0.2\nnegate: 0\n",
///     Path::new("a.yaml"),
/// ).unwrap();
/// // maxval 5: darkness 3/5 = 0.6 is occupied (inclusive), 1/5 = 0.2 is free.
/// let img = MapImage::decode(b"P2 4 1 5  2 4 3 5", Path::new("a.pgm")).unwrap();
/// let v: Vec<i8> = (0..4).map(|i| ros::occupancy_value(&meta, &img, i)).collect();
/// assert_eq!(v, [100, 0, -1, 0]);
/// meta.mode = ros::RosMode::Scale;
/// assert_eq!(ros::occupancy_value(&meta, &img, 2), 50); // 0.4 is half way
/// ```
pub fn occupancy_value(meta: &RosMapMeta, img: &MapImage, pixel: usize) -> i8 {
    if meta.mode == RosMode::Raw {
        let v = (img.brightness(pixel) * 255.0).round();
        return if (0.0..=100.0).contains(&v) {
            v as i8
        } else {
            -1
        };
    }
    if !img.opaque(pixel) {
        return -1;
    }
    let p = if meta.negate {
        img.brightness(pixel)
    } else {
        img.darkness(pixel)
    };
    if p >= meta.occupied_thresh {
        100
    } else if p <= meta.free_thresh {
        0
    } else if meta.mode == RosMode::Scale {
        let v = ((p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh) * 100.0)
            .round_ties_even();
        v.clamp(0.0, 100.0) as i8
    } else {
        -1
    }
}

/// The occupancy values of an image under a YAML's settings, bottom row first. Errors name
/// `meta.image` when the image is inconsistent or too large for a grid.
pub fn occupancy_from_image(
    meta: &RosMapMeta,
    img: &MapImage,
) -> Result<RosOccupancy, FormatError> {
    if !img.is_consistent() {
        return Err(FormatError::Image {
            path: meta.image.clone(),
            message: format!(
                "{} samples do not fill a {} x {} {:?} image",
                img.samples.len(),
                img.width,
                img.height,
                img.channels
            ),
        });
    }
    if img.width as u64 * img.height as u64 >= 1 << 31 {
        return Err(FormatError::Grid {
            path: meta.image.clone(),
            source: GridError::BadSize {
                width: img.width,
                height: img.height,
            },
        });
    }
    let (w, h) = (img.width as usize, img.height as usize);
    let mut data = Vec::with_capacity(w * h);
    for row in (0..h).rev() {
        data.extend((row * w..(row + 1) * w).map(|i| occupancy_value(meta, img, i)));
    }
    Ok(RosOccupancy {
        meta: meta.clone(),
        width: img.width,
        height: img.height,
        data,
    })
}

/// The grid of an image under a YAML's settings ([`occupancy_from_image`], then
/// [`RosOccupancy::to_grid`]), with the YAML's resolution and origin.
pub fn grid_from_image(meta: &RosMapMeta, img: &MapImage) -> Result<OccupancyGrid, FormatError> {
    occupancy_from_image(meta, img)?
        .to_grid()
        .map_err(grid_error(&meta.image))
}

/// Reads a map YAML and its image into ROS occupancy values. A missing image is a
/// [`FormatError::MissingImage`] naming the YAML, its `image` key and the resolved path.
pub fn read_occupancy(yaml_path: &Path) -> Result<RosOccupancy, FormatError> {
    read_occupancy_within(yaml_path, &Budget::default())
}

/// [`read_occupancy`] within a [`Budget`]: files over `max_input_bytes` and images of more than
/// `max_cells` pixels are refused (the image's size is read from its header, before decoding).
pub fn read_occupancy_within(
    yaml_path: &Path,
    budget: &Budget,
) -> Result<RosOccupancy, FormatError> {
    let text = read_text_within(yaml_path, budget)?;
    let meta = parse_yaml(&text, yaml_path)?;
    let bytes = read_bytes_within(&meta.image, budget).map_err(|e| match e {
        FormatError::Io { source, .. } => FormatError::MissingImage {
            path: yaml_path.to_path_buf(),
            line: key_line(&text, "image"),
            image: meta.image.clone(),
            source,
        },
        other => other,
    })?;
    let img = MapImage::decode_within(&bytes, &meta.image, budget)?;
    occupancy_from_image(&meta, &img)
}

/// [`read_map`] within a [`Budget`] (see [`read_occupancy_within`]).
pub fn read_map_within(yaml_path: &Path, budget: &Budget) -> Result<OccupancyGrid, FormatError> {
    read_occupancy_within(yaml_path, budget)?
        .to_grid()
        .map_err(grid_error(yaml_path))
}

/// Reads a map YAML and its image into a grid ([`RosOccupancy::to_grid`]) with the YAML's
/// resolution and origin.
pub fn read_map(yaml_path: &Path) -> Result<OccupancyGrid, FormatError> {
    read_map_within(yaml_path, &Budget::default())
}

/// The PGM (P5, 8-bit) a map saver writes for a grid: 254 free, 0 occupied, 205 unknown, top
/// row first.
pub fn pgm_bytes(grid: &OccupancyGrid) -> Vec<u8> {
    let w = grid.width() as usize;
    let mut out = format!(
        "P5\n# fusionnav map, {} m/pix\n{} {}\n255\n",
        grid.resolution(),
        grid.width(),
        grid.height()
    )
    .into_bytes();
    for row in grid.states().chunks(w).rev() {
        out.extend(row.iter().map(|s| match s {
            CellState::Free => 254u8,
            CellState::Occupied => 0,
            CellState::Unknown => 205,
        }));
    }
    out
}

/// The YAML a map saver writes for a grid whose image is `image_file_name` (beside the YAML):
/// trinary mode, `occupied_thresh` 0.65, `free_thresh` 0.196, `negate` 0, the grid's resolution
/// and origin (printed so that they read back exactly).
pub fn yaml_text(grid: &OccupancyGrid, image_file_name: &str) -> String {
    let o = grid.origin();
    let quoted: String = image_file_name
        .chars()
        .flat_map(|c| match c {
            '"' | '\\' => vec!['\\', c],
            _ => vec![c],
        })
        .collect();
    format!(
        "image: \"{quoted}\"\nmode: trinary\nresolution: {:?}\norigin: [{:?}, {:?}, {:?}]\n\
         negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        grid.resolution(),
        o.x,
        o.y,
        o.yaw
    )
}

/// Writes a grid as a map YAML at `yaml_path` and a PGM named `image_file_name` in the same
/// folder ([`yaml_text`], [`pgm_bytes`]). Refuses with [`FormatError::Exists`] if either file
/// exists, unless `overwrite`; returns the image path.
///
/// Reading the files back gives the same grid, resolution and origin.
pub fn write_map(
    grid: &OccupancyGrid,
    yaml_path: &Path,
    image_file_name: &str,
    overwrite: bool,
) -> Result<PathBuf, FormatError> {
    let image = yaml_path
        .parent()
        .unwrap_or(Path::new(""))
        .join(image_file_name);
    if !overwrite {
        for p in [yaml_path, image.as_path()] {
            if p.exists() {
                return Err(FormatError::Exists {
                    path: p.to_path_buf(),
                });
            }
        }
    }
    write_file(&image, &pgm_bytes(grid), overwrite)?;
    write_file(
        yaml_path,
        yaml_text(grid, image_file_name).as_bytes(),
        overwrite,
    )?;
    Ok(image)
}

fn write_file(path: &Path, bytes: &[u8], overwrite: bool) -> Result<(), FormatError> {
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true);
    if overwrite {
        opts.create(true).truncate(true);
    } else {
        opts.create_new(true);
    }
    let io = |source: std::io::Error| {
        if source.kind() == std::io::ErrorKind::AlreadyExists {
            FormatError::Exists {
                path: path.to_path_buf(),
            }
        } else {
            FormatError::Io {
                path: path.to_path_buf(),
                source,
            }
        }
    };
    let mut f = opts.open(path).map_err(io)?;
    f.write_all(bytes).map_err(io)
}

fn as_f64(v: &Yaml) -> Option<f64> {
    match v {
        Yaml::Real(s) => s.parse().ok(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn describe(v: &Yaml) -> String {
    match v {
        Yaml::Real(s) => s.clone(),
        Yaml::Integer(i) => i.to_string(),
        Yaml::String(s) => format!("{:?}", super::excerpt(s)),
        Yaml::Boolean(b) => b.to_string(),
        Yaml::Array(a) => format!("a list of {}", a.len()),
        Yaml::Hash(_) => "a mapping".into(),
        Yaml::Null => "nothing".into(),
        Yaml::Alias(_) | Yaml::BadValue => "an unsupported value".into(),
    }
}

/// The 1-based line where a top-level `key:` is written, if it can be found.
fn key_line(text: &str, key: &str) -> Option<usize> {
    super::numbered_lines(text).find_map(|(n, line)| {
        let rest = line
            .strip_prefix(key)
            .or_else(|| line.strip_prefix(&format!("\"{key}\"")))
            .or_else(|| line.strip_prefix(&format!("'{key}'")))?;
        rest.trim_start().starts_with(':').then_some(n)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "image: m.pgm\nresolution: 0.5\norigin: [1, 2, 0.5]\n\
                        occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n";

    #[test]
    fn yaml_keys() {
        let p = Path::new("d/m.yaml");
        let m = parse_yaml(YAML, p).unwrap();
        assert_eq!(m.origin, [1.0, 2.0, 0.5]);
        assert_eq!(m.image, Path::new("d/m.pgm"));
        assert_eq!(m.mode, RosMode::Trinary);
        let e = parse_yaml(&YAML.replace("negate: 0", "negate: 2"), p).unwrap_err();
        assert_eq!(
            e.to_string(),
            "d/m.yaml:6: `negate` must be 0, 1, true or false, found 2"
        );
        let e = parse_yaml(&YAML.replace("[1, 2, 0.5]", "[1, x, 0.5]"), p).unwrap_err();
        assert!(matches!(
            e,
            FormatError::BadValue {
                key: "origin",
                line: Some(3),
                ..
            }
        ));
        let e = parse_yaml(&YAML.replace("0.196", "0.7"), p).unwrap_err();
        assert!(matches!(
            e,
            FormatError::BadValue {
                key: "free_thresh",
                line: Some(5),
                ..
            }
        ));
        let e = parse_yaml("image: [unclosed\n", p).unwrap_err();
        assert!(matches!(e, FormatError::Yaml { line: Some(_), .. }), "{e}");
        let e = parse_yaml("just text", p).unwrap_err();
        assert!(matches!(e, FormatError::Yaml { line: None, .. }), "{e}");
    }

    #[test]
    fn writer_output_reads_back() {
        let mut g = OccupancyGrid::new(3, 2, 0.05).unwrap().with_origin(Origin {
            x: -10.0,
            y: 0.1,
            yaw: 0.0,
        });
        g.set(crate::grid::Cell::new(0, 0), CellState::Occupied);
        g.set(crate::grid::Cell::new(2, 1), CellState::Unknown);
        let meta = parse_yaml(&yaml_text(&g, "a b.pgm"), Path::new("x.yaml")).unwrap();
        assert_eq!(meta.image, Path::new("a b.pgm"));
        let img = MapImage::decode(&pgm_bytes(&g), &meta.image).unwrap();
        assert_eq!(
            occupancy_from_image(&meta, &img)
                .unwrap()
                .to_grid()
                .unwrap(),
            g
        );
    }
}
