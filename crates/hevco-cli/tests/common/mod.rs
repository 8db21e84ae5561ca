//! Helpers shared by the issue-14 tests (`one_truth.rs`, `grid_explains.rs`, `battery_map.rs`): run the
//! real binary in a folder, read its JSON, check a one-line refusal.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use assert_cmd::Command;

/// A small study budget (seconds per run).
pub const SMALL: &str = "[outer]\narchive_size = 6\nn_ants = 2\nmax_evaluations = 10\n[inner]\narchive_size = 4\nn_ants = 2\nmax_evaluations = 8\n";

/// `hevco ARGS` run in `dir`.
pub fn hevco(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::cargo_bin("hevco")
        .unwrap()
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// The JSON on stdout of a successful run.
pub fn json_of(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Exit 2 with one line on stderr that contains every one of `needles`.
pub fn refused(out: &std::process::Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

/// A file of the shared reference maps (`../shared/data/maps`).
pub fn shared_map(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/maps")
        .join(name)
}
