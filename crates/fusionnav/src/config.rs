//! The errors every settings table and settings file shares: one shape for "field X has bad
//! value Y" ([`InvalidField`]), one for a file that cannot be used ([`FileError`]).
//!
//! Each settings type (the DWA's [`DwaConfig`](crate::local::DwaConfig), the navigator's
//! [`NavigatorConfig`](crate::nav::NavigatorConfig), the improved A*'s
//! [`ImprovedConfig`](crate::global::ImprovedConfig), the costmap's
//! [`CostmapConfig`](crate::grid::CostmapConfig), the robot's
//! [`RobotConfig`](crate::nav::robot::RobotConfig)) reports a bad value as an [`InvalidField`]
//! named as in its own table; a file that holds the table puts the table's name in front with
//! [`InvalidField::within`] and its own path around it with [`FileError::Invalid`].
//!
//! ```
//! use fusionnav::config::{FileError, InvalidField};
//! use std::path::Path;
//! let e = InvalidField::new("max_speed", -1.0, "must be a positive finite number (m/s)");
//! assert_eq!(e.to_string(), "`max_speed` = -1: must be a positive finite number (m/s)");
//! let in_file = FileError::invalid(Path::new("room.toml"), e.within("dwa"));
//! assert_eq!(in_file.to_string(), "room.toml: `dwa.max_speed` = -1: must be a positive finite number (m/s)");
//! let toml = FileError::parse::<toml::Table>("a = ", Path::new("room.toml")).unwrap_err();
//! assert!(toml.to_string().starts_with("room.toml: TOML parse error at line 1"), "{toml}");
//! ```

use serde::de::DeserializeOwned;
use std::borrow::Cow;
use std::fmt::Display;
use std::path::{Path, PathBuf};

/// A setting with a value it may not take: the field as in its file, the value and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{field}` = {value}: {reason}")]
pub struct InvalidField {
    /// The field, dotted as in the file (`max_speed`, `dwa.weights.heading`,
    /// `moving_obstacles[0].speed`).
    pub field: Cow<'static, str>,
    /// The value given, as printed.
    pub value: String,
    /// What is wrong, or what is allowed.
    pub reason: Cow<'static, str>,
}

impl InvalidField {
    /// `field` = `value`: `reason`.
    pub fn new(
        field: impl Into<Cow<'static, str>>,
        value: impl Display,
        reason: impl Into<Cow<'static, str>>,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// The same field inside `table` (`max_speed` within `dwa` is `dwa.max_speed`).
    pub fn within(mut self, table: &str) -> Self {
        self.field = format!("{table}.{}", self.field).into();
        self
    }
}

/// Why a settings file could not be used. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file could not be read.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key, or a value of the wrong type (the message
    /// gives the line, the column and the key).
    #[error("{}: {message}", .path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A value is out of range or inconsistent with the rest.
    #[error("{}: {invalid}", .path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The field, its value and why.
        invalid: InvalidField,
    },
}

impl FileError {
    /// Reads `path` as text.
    pub fn read(path: &Path) -> Result<String, Self> {
        std::fs::read_to_string(path).map_err(|source| Self::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// The parser's error on the text of `path`.
    pub fn toml(path: &Path, e: &impl Display) -> Self {
        Self::Toml {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        }
    }

    /// Parses the text of `path` (a leading byte-order mark skipped) as `T`.
    pub fn parse<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        toml::from_str(text).map_err(|e| Self::toml(path, &e))
    }

    /// A bad field of the file at `path`.
    pub fn invalid(path: &Path, invalid: InvalidField) -> Self {
        Self::Invalid {
            path: path.to_path_buf(),
            invalid,
        }
    }

    /// The bad field, when that is what is wrong.
    pub fn field(&self) -> Option<&InvalidField> {
        match self {
            Self::Invalid { invalid, .. } => Some(invalid),
            _ => None,
        }
    }
}
