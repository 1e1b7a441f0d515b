//! What every CLI test uses: the binary behind an argument builder, the test data, fresh
//! folders, and maps written from rows of text (checked with `fusionnav::io::ascii::parse`, so
//! a test's map is what the library reads).

use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A `fusionnav` command line, built argument by argument, run once with [`Fusionnav::run`].
///
/// `fusionnav("plan").flag("--map", &map).flag("--start", "0,0").arg("--json").run()`
#[derive(Clone, Debug, Default)]
pub struct Fusionnav {
    args: Vec<OsString>,
    cwd: Option<PathBuf>,
}

/// The command line `fusionnav SUBCOMMAND`.
pub fn fusionnav(subcommand: &str) -> Fusionnav {
    Fusionnav::default().arg(subcommand)
}

impl Fusionnav {
    /// One more argument.
    pub fn arg(mut self, a: impl AsRef<OsStr>) -> Self {
        self.args.push(a.as_ref().to_os_string());
        self
    }

    /// More arguments.
    pub fn args<A: AsRef<OsStr>>(mut self, args: impl IntoIterator<Item = A>) -> Self {
        self.args
            .extend(args.into_iter().map(|a| a.as_ref().to_os_string()));
        self
    }

    /// A flag and its value.
    pub fn flag(self, name: &str, value: impl AsRef<OsStr>) -> Self {
        self.arg(name).arg(value)
    }

    /// Runs in this folder (the test process's own otherwise).
    pub fn current_dir(mut self, dir: &Path) -> Self {
        self.cwd = Some(dir.to_path_buf());
        self
    }

    /// Runs the binary to its end.
    pub fn run(&self) -> Output {
        let mut c = Command::new(env!("CARGO_BIN_EXE_fusionnav"));
        c.args(&self.args);
        if let Some(d) = &self.cwd {
            c.current_dir(d);
        }
        c.output().expect("the binary runs")
    }
}

/// Runs `fusionnav ARGS...`.
pub fn run(args: &[&str]) -> Output {
    Fusionnav::default().args(args).run()
}

/// A file of the library's test data.
pub fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fusionnav/tests/data")
        .join(rel)
}

/// A shipped scenario file (`experiments/scenarios/NAME`).
pub fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments/scenarios")
        .join(name)
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as one JSON object.
pub fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(stdout(o).trim()).expect("stdout is one JSON object")
}

/// A path in this test process's folder.
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fusionnav-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A path in the test folder with no file at it.
pub fn fresh(name: &str) -> PathBuf {
    let p = tmp(name);
    let _ = std::fs::remove_file(&p);
    p
}

/// A fresh, empty folder for one test.
pub fn folder(name: &str) -> PathBuf {
    let d = tmp(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A path as the `&str` an argument list takes.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Writes a text-grid map (`.` free, `#` occupied, top row first) to `dir/name` after checking
/// that the library reads it as a `width x height` grid; returns its path.
pub fn text_map(dir: &Path, name: &str, rows: &str) -> PathBuf {
    let path = dir.join(name);
    let grid = fusionnav::io::ascii::parse(rows, &path).expect("a valid text grid");
    let first = rows
        .trim_start_matches('\u{feff}')
        .lines()
        .next()
        .unwrap_or("");
    assert_eq!(grid.width() as usize, first.chars().count());
    std::fs::write(&path, rows).unwrap();
    path
}
