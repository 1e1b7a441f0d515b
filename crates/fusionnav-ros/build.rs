//! Points rosrust's message generation at the vendored ROS message definitions.
//!
//! `rosrust::rosmsg_include!` (a proc macro, run inside rustc) reads `ROSRUST_MSG_PATH`, a
//! colon-separated list of folders searched recursively for `<package>/msg/<Name>.msg`. A
//! `cargo:rustc-env` line sets it for this crate's rustc, so no ROS installation, sourced setup
//! script or `.cargo/config.toml` is needed, wherever cargo is run from. A value already in the
//! environment wins (e.g. `ROSRUST_MSG_PATH=/usr/share/std_msgs:/usr/share/nav_msgs:...` to build
//! against the installed Debian definitions instead).
use std::path::Path;

fn main() {
    println!("cargo:rerun-if-env-changed=ROSRUST_MSG_PATH");
    println!("cargo:rerun-if-changed=msg");
    let path = std::env::var("ROSRUST_MSG_PATH").unwrap_or_else(|_| {
        let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
        Path::new(&dir).join("msg").display().to_string()
    });
    println!("cargo:rustc-env=ROSRUST_MSG_PATH={path}");
}
