//! The fuzzing harness (issue 12): every reader gets random bytes and mutations of real files
//! (flipped, inserted, deleted bytes and truncations). Each must return, never panic; stay
//! within a small [`Budget`] (so memory is bounded by the limits, not by what a header claims);
//! and fail with an error that names the file.

use fusionnav::grid::OccupancyGrid;
use fusionnav::io::{ascii, movingai, ros, MapImage};
use fusionnav::limits::Budget;
use fusionnav::nav::parse_weights;
use fusionnav::sim::Scenario;
use proptest::prelude::*;
use std::path::Path;

/// Cells a fuzzed map may have.
const CELLS: u64 = 4096;

fn budget() -> Budget {
    Budget {
        max_cells: CELLS,
        ..Budget::default()
    }
}

/// The file name every fuzzed input is read as: each error must name it.
const NAME: &str = "fuzzed-input";

fn seeds() -> Vec<Vec<u8>> {
    let data = |rel: &str| {
        std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data")
                .join(rel),
        )
        .unwrap()
    };
    let scenario = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../experiments/scenarios/paper-dynamic.toml"),
    )
    .unwrap();
    vec![
        b"type octile\nheight 3\nwidth 4\nmap\n..@.\n.T..\n....\n".to_vec(),
        b"version 1\n0\tarena.map\t49\t49\t1\t13\t4\t12\t3.41421356\n".to_vec(),
        data("ros/TenByTen.yaml"),
        data("ros/TenByTen.pgm"),
        data("ros/testmap.png"),
        b"P2\n3 2\n255\n0 128 255\n255 0 7\n".to_vec(),
        b"...\n.#?\n@..\n".to_vec(),
        scenario,
        b"[weights]\nheading = 0.8\nclearance = 0.38\nvelocity = 1.0\npath = 0.0\n".to_vec(),
    ]
}

/// One edit of a byte string.
#[derive(Clone, Debug)]
enum Edit {
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    Truncate(usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let edit = prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i, b)),
        (
            any::<usize>(),
            prop::sample::select(b"0123456789 \n-.e[]:&*#@P".to_vec())
        )
            .prop_map(|(i, b)| Edit::Insert(i, b)),
        any::<usize>().prop_map(Edit::Delete),
        any::<usize>().prop_map(Edit::Truncate),
    ];
    proptest::collection::vec(edit, 1..6)
}

fn mutate(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = bytes.len().max(1);
        match *e {
            Edit::Set(i, b) if !bytes.is_empty() => bytes[i % n] = b,
            Edit::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            Edit::Delete(i) if !bytes.is_empty() => {
                bytes.remove(i % n);
            }
            Edit::Truncate(i) => bytes.truncate(i % n),
            _ => {}
        }
    }
    bytes
}

/// The grid (if any) is within the budget; the error (if any) names the file.
fn check_grid<E: std::fmt::Display>(r: Result<OccupancyGrid, E>) -> Result<(), TestCaseError> {
    match r {
        Ok(g) => prop_assert!(g.len() as u64 <= CELLS, "{} cells", g.len()),
        Err(e) => check_error(e)?,
    }
    Ok(())
}

fn check_error<E: std::fmt::Display>(e: E) -> Result<(), TestCaseError> {
    let msg = e.to_string();
    prop_assert!(
        msg.contains(NAME),
        "the error does not name the file: {msg}"
    );
    prop_assert!(msg.len() < 2000, "an error of {} bytes", msg.len());
    Ok(())
}

/// Every reader on one input.
fn read_all(bytes: &[u8]) -> Result<(), TestCaseError> {
    let p = Path::new(NAME);
    let b = budget();
    let text = String::from_utf8_lossy(bytes);
    check_grid(movingai::parse_map_within(&text, p, &b))?;
    check_grid(ascii::parse_within(&text, p, &b))?;
    if let Err(e) = movingai::parse_scen(&text, p) {
        check_error(e)?;
    }
    if let Err(e) = ros::parse_yaml(&text, p) {
        check_error(e)?;
    }
    match MapImage::decode_within(bytes, p, &b) {
        Ok(img) => prop_assert!(img.width as u64 * img.height as u64 <= CELLS),
        Err(e) => check_error(e)?,
    }
    let map = OccupancyGrid::new(30, 30, 1.0).unwrap();
    if let Err(e) = Scenario::from_toml_str_with_map(&text, p, map) {
        check_error(e)?;
    }
    if let Err(e) = parse_weights(&text, p) {
        check_error(e)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn mutated_real_files_give_clear_errors(seed in 0usize..9, edits in edits()) {
        let bytes = mutate(seeds()[seed].clone(), &edits);
        read_all(&bytes)?;
    }

    #[test]
    fn random_bytes_give_clear_errors(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        read_all(&bytes)?;
    }
}

#[test]
fn every_seed_is_read_by_its_reader() {
    // The seeds are valid, so the mutations start from inputs that reach deep into each reader.
    let p = Path::new(NAME);
    let s = seeds();
    let text = |i: usize| String::from_utf8_lossy(&s[i]).into_owned();
    assert!(movingai::parse_map(&text(0), p).is_ok());
    assert!(movingai::parse_scen(&text(1), p).is_ok());
    assert!(ros::parse_yaml(&text(2), p).is_ok());
    for i in [3, 4, 5] {
        assert!(MapImage::decode(&s[i], p).is_ok(), "seed {i}");
    }
    assert!(ascii::parse(&text(6), p).is_ok());
    let map = OccupancyGrid::new(30, 30, 1.0).unwrap();
    Scenario::from_toml_str_with_map(&text(7), p, map).unwrap();
    assert!(parse_weights(&text(8), p).is_ok());
}

#[test]
fn headers_claiming_huge_maps_are_refused_before_allocating() {
    let p = Path::new(NAME);
    let b = Budget::default();
    let text = "type octile\nheight 4000000000\nwidth 4000000000\nmap\n";
    let err = movingai::parse_map_within(text, p, &b)
        .unwrap_err()
        .to_string();
    assert!(err.contains("--max-cells"), "{err}");
    let err = MapImage::decode_within(b"P5\n100000 100000\n255\n", p, &b)
        .unwrap_err()
        .to_string();
    assert!(err.contains("--max-cells"), "{err}");
}

#[test]
fn reading_stops_at_the_byte_limit() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let small = Budget {
        max_input_bytes: 1000,
        ..Budget::default()
    };
    let err = small
        .read_file(Path::new("/dev/zero"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("--max-input-bytes"), "{err}");
}
