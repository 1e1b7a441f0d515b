//! Output files: every file a command writes is declared and checked before any work, written
//! to a temporary file in its own folder, and renamed into place only when the whole set is
//! ready, so a failure (or Ctrl-C) never leaves a partial file or a half-written set.
//!
//! One call per output, before the work:
//!
//! ```ignore
//! let mut outs = Outputs::new(args.force);
//! let csv = outs.declare("--csv", args.csv.as_deref(), &["csv"])?;   // Option<Output>
//! // ... the work ...
//! outs.put(csv.as_ref(), bytes)?;       // staged in `.name.fusionnav-tmp-PID.csv`
//! outs.commit()?;                       // every staged file renamed into place
//! ```
//!
//! [`Outputs::declare`] refuses, naming the flag: an extension the flag does not write, a
//! folder that does not exist or cannot be written (a temporary file is created there as the
//! check), two flags naming the same file (compared as canonical paths), and an existing file
//! without `--force`. Temporary files not committed are removed when the set is dropped.

use anyhow::{anyhow, Context, Result};
use std::path::{Path, PathBuf};

/// One declared output file: a handle for [`Outputs::put`].
#[derive(Clone, Debug)]
pub struct Output {
    index: usize,
    path: PathBuf,
}

impl Output {
    /// The file as the user named it.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

struct Planned {
    flag: String,
    target: PathBuf,
    canonical: PathBuf,
    temp: PathBuf,
    staged: bool,
}

/// The output files of one command run.
pub struct Outputs {
    force: bool,
    files: Vec<Planned>,
    committed: bool,
}

impl Outputs {
    /// An empty set; `force` allows overwriting existing files.
    pub fn new(force: bool) -> Self {
        Self {
            force,
            files: Vec::new(),
            committed: false,
        }
    }

    /// Declares the file `path` given with `flag` (nothing when `None`), which must end in one
    /// of `extensions` (case-insensitive; empty: any). Checks it now; see the module docs.
    pub fn declare(
        &mut self,
        flag: &str,
        path: Option<&Path>,
        extensions: &[&str],
    ) -> Result<Option<Output>> {
        let Some(path) = path else {
            return Ok(None);
        };
        let usage = |msg: String| anyhow!(crate::exit::Usage(msg));
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if !extensions.is_empty() && !ext.as_deref().is_some_and(|e| extensions.contains(&e)) {
            return Err(usage(format!(
                "{flag} {}: expected a .{} file",
                path.display(),
                extensions.join(" or .")
            )));
        }
        let name = path
            .file_name()
            .ok_or_else(|| usage(format!("{flag} {}: not a file name", path.display())))?;
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !parent.is_dir() {
            return Err(usage(format!(
                "{flag} {}: the folder {} does not exist",
                path.display(),
                parent.display()
            )));
        }
        if path.is_dir() {
            return Err(usage(format!("{flag} {}: is a folder", path.display())));
        }
        let canonical = match path.canonicalize() {
            Ok(c) => c,
            Err(_) => parent
                .canonicalize()
                .with_context(|| format!("{flag}: cannot resolve the folder {}", parent.display()))?
                .join(name),
        };
        if let Some(other) = self.files.iter().find(|f| f.canonical == canonical) {
            return Err(usage(format!(
                "{flag} {} and {} {} name the same file",
                path.display(),
                other.flag,
                other.target.display()
            )));
        }
        if path.exists() && !self.force {
            return Err(usage(format!(
                "{flag} {}: exists; pass --force to overwrite it",
                path.display()
            )));
        }
        let temp = temp_path(path);
        std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .open(&temp)
            .with_context(|| {
                format!(
                    "{flag} {}: cannot write into the folder {}",
                    path.display(),
                    parent.display()
                )
            })?;
        self.files.push(Planned {
            flag: flag.to_string(),
            target: path.to_path_buf(),
            canonical,
            temp,
            staged: false,
        });
        Ok(Some(Output {
            index: self.files.len() - 1,
            path: path.to_path_buf(),
        }))
    }

    /// Stages the bytes of a declared output (nothing when `None`).
    pub fn put(&mut self, output: Option<&Output>, bytes: impl AsRef<[u8]>) -> Result<()> {
        self.put_with(output, |temp| {
            std::fs::write(temp, bytes.as_ref()).map_err(anyhow::Error::from)
        })
    }

    /// Stages a declared output through a writer that takes a path (e.g. a picture's `save`);
    /// the temporary path has the output's extension.
    pub fn put_with(
        &mut self,
        output: Option<&Output>,
        write: impl FnOnce(&Path) -> Result<()>,
    ) -> Result<()> {
        let Some(o) = output else { return Ok(()) };
        let f = &mut self.files[o.index];
        write(&f.temp).with_context(|| format!("cannot write {}", f.target.display()))?;
        f.staged = true;
        Ok(())
    }

    /// Renames every staged file into place.
    pub fn commit(mut self) -> Result<()> {
        self.committed = true;
        for f in &self.files {
            if f.staged {
                std::fs::rename(&f.temp, &f.target)
                    .with_context(|| format!("cannot write {}", f.target.display()))?;
            }
        }
        Ok(())
    }
}

/// The temporary file beside `path` that stands for it until it is renamed into place:
/// `.NAME.fusionnav-tmp-PID.EXT` (the extension kept, so writers that go by it still work).
fn temp_path(path: &Path) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(path.file_name().unwrap_or_default());
    name.push(format!(".fusionnav-tmp-{}", std::process::id()));
    if let Some(e) = path.extension() {
        name.push(".");
        name.push(e);
    }
    path.with_file_name(name)
}

/// Writes one file through a temporary file in its folder renamed into place (for commands
/// whose file names are known only during the work, such as `demo`).
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let temp = temp_path(path);
    let result =
        write(&temp).and_then(|()| std::fs::rename(&temp, path).map_err(anyhow::Error::from));
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for f in &self.files {
            if !self.committed || !f.staged {
                let _ = std::fs::remove_file(&f.temp);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("fusionnav-outputs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn checks_before_and_writes_atomically() {
        let d = dir("checks");
        let a = d.join("a.csv");
        let mut outs = Outputs::new(false);
        let out = outs.declare("--csv", Some(&a), &["csv"]).unwrap();
        let same = d.join(".").join("a.csv");
        let err = outs.declare("--trace", Some(&same), &["csv"]).unwrap_err();
        assert!(err.to_string().contains("name the same file"), "{err}");
        assert!(outs
            .declare("--plot", Some(&d.join("p.jpg")), &["svg", "png"])
            .is_err());
        assert!(outs
            .declare("--svg", Some(&d.join("nodir/x.svg")), &["svg"])
            .is_err());
        outs.put(out.as_ref(), "x,y\n").unwrap();
        assert!(!a.exists(), "nothing is in place before commit");
        outs.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "x,y\n");
        // Exists without force; a dropped set leaves no temporary files.
        assert!(Outputs::new(false)
            .declare("--csv", Some(&a), &["csv"])
            .is_err());
        let mut outs = Outputs::new(true);
        let o = outs.declare("--csv", Some(&a), &["csv"]).unwrap();
        outs.put(o.as_ref(), "new").unwrap();
        drop(outs);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "x,y\n");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.csv")]);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
