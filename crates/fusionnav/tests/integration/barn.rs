//! The BARN worlds as scenarios: every world here reads, has its reference length, and is
//! passable by the Jackal's disc; the splits are disjoint halves.

use fusionnav::experiment::barn::{self, Split, JACKAL_RADIUS};
use std::path::Path;

fn dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/barn"))
}

#[test]
fn every_world_reads_and_is_passable() {
    let worlds = barn::read_worlds(dir(), Split::All).unwrap();
    assert_eq!(worlds.len(), 150);
    let lengths = barn::read_reference_lengths(&dir().join("reference_paths.csv")).unwrap();
    for w in &worlds {
        assert!(lengths.contains_key(&w.name()), "{}", w.name());
        let s = w.scenario().unwrap();
        assert!(passable(&s), "{} is not passable", w.name());
    }
    let tune = barn::read_worlds(dir(), Split::Tune).unwrap();
    let report = barn::read_worlds(dir(), Split::Report).unwrap();
    assert_eq!((tune.len(), report.len()), (75, 75));
}

fn passable(s: &fusionnav::sim::Scenario) -> bool {
    barn::passable(s, JACKAL_RADIUS)
}
