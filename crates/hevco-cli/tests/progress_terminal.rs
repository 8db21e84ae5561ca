//! `hevco sweep` shows its progress per design point on stderr when stderr is a terminal, and writes
//! no progress (no escape codes) when it is a pipe (issue 14). The terminal is a pseudo-terminal from
//! util-linux `script` (`/usr/bin/script -qec CMD /dev/null`: CMD runs with the pty as its terminal,
//! everything it writes there is copied to script's stdout); hevco's stdout goes to a file, so what
//! the pty shows is stderr alone.

mod common;

use std::process::Command;

use common::{hevco, SMALL};

const SCRIPT: &str = "/usr/bin/script";

/// A 2 × 2 × 1 sweep on the small study budget (a few seconds), its results folder `sw`.
const SWEEP: [&str; 11] = [
    "sweep",
    "--config",
    "s.toml",
    "--ice-kw",
    "40:80:40",
    "--batt-kwh",
    "4:8:4",
    "--em-kw",
    "60",
    "--out",
    "sw",
];

fn study_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), SMALL).unwrap();
    dir
}

#[test]
fn sweep_progress_is_drawn_on_a_terminal_stderr() {
    assert!(
        std::path::Path::new(SCRIPT).exists(),
        "{SCRIPT} (util-linux) is needed to give the sweep a terminal"
    );
    let dir = study_dir();
    let bin = assert_cmd::cargo::cargo_bin("hevco");
    let cmd = format!("{} {} > stdout.txt", bin.display(), SWEEP.join(" "));
    let out = Command::new(SCRIPT)
        .args(["-qec", &cmd, "/dev/null"])
        .current_dir(dir.path())
        .env("TERM", "xterm")
        .output()
        .unwrap();
    let tty = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "exit {:?}; terminal: {tty}; stderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    // The bar's template: "sweep {bar} {pos}/{len} …", redrawn in place with escape codes, and
    // cleared at the end (the summary line is on stdout, not on the terminal).
    assert!(
        tty.contains("sweep "),
        "no progress line on the terminal: {tty:?}"
    );
    // One step per design point: each position is drawn (indicatif's rate limiter lets a burst of
    // this size through; measured: all four, in ten runs out of ten).
    for k in 1..=4 {
        assert!(
            tty.contains(&format!(" {k}/4 ")),
            "position {k}/4 not drawn: {tty:?}"
        );
    }
    assert!(tty.contains('\u{1b}'), "no terminal escape codes: {tty:?}");
    assert!(
        !tty.contains("best feasible"),
        "stdout leaked to the terminal: {tty:?}"
    );
    let stdout = std::fs::read_to_string(dir.path().join("stdout.txt")).unwrap();
    assert!(stdout.contains("sweep: 4 points"), "{stdout}");
}

#[test]
fn sweep_writes_no_progress_into_a_pipe() {
    let dir = study_dir();
    let out = hevco(dir.path(), &SWEEP);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains('\u{1b}'), "escape codes in a pipe: {err:?}");
    assert!(!err.contains("/4"), "a progress position in a pipe: {err:?}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("sweep: 4 points"));
}
