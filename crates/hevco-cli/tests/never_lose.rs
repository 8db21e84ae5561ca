//! hevco never deletes or replaces a file it did not write (issue 10): results folders are hevco's
//! only when they carry its marker, special output paths (symlinks, FIFOs, `-`, `/dev/stdout`) are
//! written through rather than replaced, and a closed stdout or stderr ends the run quietly.

use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use tempfile::TempDir;

const SMALL_STUDY: &str = "[outer]\narchive_size = 8\n[inner]\narchive_size = 4\n";
const TRACE_HEADER: &str = "time_s,speed_mps,";
/// NEDC: a header and 1181 samples (t = 0 … 1180 s).
const TRACE_LINES: usize = 1182;

fn hevco(dir: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_hevco"));
    cmd.current_dir(dir).env_remove("RUST_BACKTRACE");
    cmd
}

fn run(dir: &Path, args: &[&str]) -> Output {
    hevco(dir).args(args).output().expect("hevco runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn assert_ok(out: &Output, what: &str) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{what}\nstdout:\n{}\nstderr:\n{}",
        text(&out.stdout),
        text(&out.stderr)
    );
}

/// Exit 2 with one line on stderr holding every `want`.
fn assert_refused(out: &Output, want: &[&str]) {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    for w in want {
        assert!(err.contains(w), "no `{w}` in: {err}");
    }
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn study_dir() -> TempDir {
    let dir = TempDir::new().expect("temp dir");
    std::fs::write(dir.path().join("s.toml"), SMALL_STUDY).expect("write");
    dir
}

/// A small study and a one-point sweep, with `extra` flags.
const OPTIMIZE: &str = "optimize --quiet --config s.toml --outer-evaluations 24 --inner-evaluations 12";
// `--formulation bms` keeps the 3 kWh point feasible (exit 0): the folders are under test here.
const SWEEP: &str = "sweep --quiet --config s.toml --formulation bms --ice-kw 30 --batt-kwh 3 --em-kw 50 \
--inner-evaluations 12";

fn optimize<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    OPTIMIZE.split(' ').chain(extra.iter().copied()).collect()
}

fn sweep<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    SWEEP.split(' ').chain(extra.iter().copied()).collect()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

// ---------------------------------------------------------------------------------------------
// Results folders
// ---------------------------------------------------------------------------------------------

#[test]
fn a_folder_with_a_users_file_is_never_replaced() {
    let dir = study_dir();
    let proj = dir.path().join("myproj");
    std::fs::create_dir(&proj).expect("mkdir");
    std::fs::write(proj.join("notes.txt"), "my notes").expect("write");

    let out = run(dir.path(), &optimize(&["--out", "myproj"]));
    assert_refused(&out, &["myproj", "not written by hevco", "--out", "--force"]);
    assert_eq!(names(&proj), ["notes.txt"]);
    assert_eq!(names(dir.path()), ["myproj", "s.toml"], "nothing left beside it");

    // --force adds hevco's files and keeps the user's.
    assert_ok(
        &run(dir.path(), &optimize(&["--out", "myproj", "--force"])),
        "--force",
    );
    assert_eq!(read(&proj.join("notes.txt")), "my notes");
    assert!(proj.join("result.json").is_file());
    let marker = read(&proj.join(".hevco-results"));
    assert!(
        marker.contains("command = \"optimize\"") && marker.contains("result.json"),
        "{marker}"
    );
    assert!(!marker.contains("notes.txt"), "{marker}");

    // Now the folder is hevco's: a second run needs no --force and still keeps the notes.
    std::fs::write(proj.join("result.json"), "stale").expect("write");
    assert_ok(&run(dir.path(), &optimize(&["--out", "myproj"])), "rerun");
    assert_eq!(read(&proj.join("notes.txt")), "my notes");
    assert_ne!(
        read(&proj.join("result.json")),
        "stale",
        "hevco's own file is replaced"
    );
    assert_eq!(names(dir.path()), ["myproj", "s.toml"], "nothing left beside it");
}

#[test]
fn force_never_replaces_a_file_hevco_did_not_write() {
    let dir = study_dir();
    let other = dir.path().join("other");
    std::fs::create_dir(&other).expect("mkdir");
    std::fs::write(other.join("sweep.csv"), "mine").expect("write");
    let out = run(dir.path(), &sweep(&["--out", "other", "--force"]));
    assert_refused(&out, &["other/sweep.csv", "not written by hevco", "--out"]);
    assert_eq!(read(&other.join("sweep.csv")), "mine");
    assert_eq!(names(&other), ["sweep.csv"]);
}

#[test]
fn a_rerun_replaces_the_folder_and_keeps_what_the_user_added() {
    let dir = study_dir();
    assert_ok(&run(dir.path(), &sweep(&["--out", "sw"])), "first");
    let sw = dir.path().join("sw");
    std::fs::write(sw.join("notes.txt"), "my notes").expect("write");
    std::fs::write(sw.join("sweep.csv"), "stale").expect("write");
    assert_ok(&run(dir.path(), &sweep(&["--out", "sw"])), "second");
    assert_eq!(read(&sw.join("notes.txt")), "my notes");
    assert!(read(&sw.join("sweep.csv")).starts_with("ice_kw,"));
    // Without foreign files the folder is swapped whole; nothing is left beside it either way.
    std::fs::remove_file(sw.join("notes.txt")).expect("rm");
    assert_ok(&run(dir.path(), &sweep(&["--out", "sw"])), "third");
    assert_eq!(
        names(&sw),
        [
            ".hevco-results",
            "config.toml",
            "sweep.csv",
            "sweep_cost.svg",
            "sweep_fuel.svg"
        ]
    );
    assert_eq!(names(dir.path()), ["s.toml", "sw"]);
}

#[test]
fn optimize_then_sweep_keeps_both_results() {
    let dir = study_dir();
    assert_ok(&run(dir.path(), &optimize(&[])), "optimize");
    assert_ok(&run(dir.path(), &sweep(&[])), "sweep");
    assert_ok(
        &run(
            dir.path(),
            &[
                "pareto",
                "--quiet",
                "--config",
                "s.toml",
                "--points",
                "2",
                "--outer-evaluations",
                "24",
                "--inner-evaluations",
                "12",
            ],
        ),
        "pareto",
    );
    assert!(
        dir.path().join("results/result.json").is_file(),
        "optimize's results lost"
    );
    assert!(dir.path().join("results-sweep/sweep.csv").is_file());
    assert!(dir.path().join("results-pareto/pareto.csv").is_file());
    // Pointing one command at another's folder is refused, and leaves it whole.
    let out = run(dir.path(), &sweep(&["--out", "results"]));
    assert_refused(&out, &["results", "hevco optimize", "--out", "--force"]);
    assert!(dir.path().join("results/result.json").is_file());
    // With --force the sweep's files join the optimize results.
    assert_ok(
        &run(dir.path(), &sweep(&["--out", "results", "--force"])),
        "--force",
    );
    assert!(dir.path().join("results/result.json").is_file());
    assert!(dir.path().join("results/sweep.csv").is_file());
}

#[test]
fn a_symlinked_results_folder_is_followed() {
    let dir = study_dir();
    std::fs::create_dir(dir.path().join("real")).expect("mkdir");
    std::os::unix::fs::symlink("real", dir.path().join("link")).expect("symlink");
    for _ in 0..2 {
        assert_ok(&run(dir.path(), &sweep(&["--out", "link"])), "sweep into a link");
    }
    let link = std::fs::symlink_metadata(dir.path().join("link")).expect("link");
    assert!(link.file_type().is_symlink(), "the link was replaced");
    assert!(dir.path().join("real/sweep.csv").is_file());
}

// ---------------------------------------------------------------------------------------------
// Special output paths
// ---------------------------------------------------------------------------------------------

#[test]
fn a_symlinked_trace_is_followed() {
    let dir = TempDir::new().expect("temp dir");
    std::fs::write(dir.path().join("real.csv"), "old").expect("write");
    std::os::unix::fs::symlink("real.csv", dir.path().join("link.csv")).expect("symlink");
    std::os::unix::fs::symlink("new.csv", dir.path().join("dangling.csv")).expect("symlink");
    for path in ["link.csv", "dangling.csv"] {
        assert_ok(&run(dir.path(), &["simulate", "--trace", path]), path);
        let meta = std::fs::symlink_metadata(dir.path().join(path)).expect("link");
        assert!(
            meta.file_type().is_symlink(),
            "{path} was replaced by a regular file"
        );
    }
    for target in ["real.csv", "new.csv"] {
        let trace = read(&dir.path().join(target));
        assert!(trace.starts_with(TRACE_HEADER), "{target}");
        assert_eq!(trace.lines().count(), TRACE_LINES, "{target}");
    }
    assert_eq!(
        names(dir.path()),
        ["dangling.csv", "link.csv", "new.csv", "real.csv"]
    );
}

#[test]
fn a_fifo_trace_is_streamed_to_its_reader() {
    let dir = TempDir::new().expect("temp dir");
    let fifo = dir.path().join("trace.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success());
    let mut reader = Command::new("cat")
        .arg(&fifo)
        .stdout(Stdio::piped())
        .spawn()
        .expect("cat runs");
    let mut pipe = reader.stdout.take().expect("cat's stdout");
    let collected = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = pipe.read_to_string(&mut s);
        s
    });
    let out = run(dir.path(), &["simulate", "--trace", "trace.fifo"]);
    assert_ok(&out, "simulate --trace FIFO");
    // The reader gets the whole trace (and is not left waiting on a FIFO nobody writes).
    let started = Instant::now();
    while reader.try_wait().expect("wait").is_none() {
        if started.elapsed() > Duration::from_secs(20) {
            let _ = reader.kill();
            panic!("the FIFO's reader got no end of file: the trace was not written into the FIFO");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let trace = collected.join().expect("reader thread");
    assert!(trace.starts_with(TRACE_HEADER));
    assert_eq!(trace.lines().count(), TRACE_LINES);
    let kind = std::fs::symlink_metadata(&fifo).expect("fifo").file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced");
}

#[test]
fn trace_dash_is_stdout() {
    let dir = TempDir::new().expect("temp dir");
    let out = run(dir.path(), &["simulate", "--trace", "-"]);
    assert_ok(&out, "--trace -");
    let csv = text(&out.stdout);
    assert!(csv.starts_with(TRACE_HEADER), "{csv}");
    assert_eq!(csv.lines().count(), TRACE_LINES, "stdout holds the CSV only");
    assert!(text(&out.stderr).contains("fuel"), "the summary goes to stderr");
    assert!(
        names(dir.path()).is_empty(),
        "a file was written: {:?}",
        names(dir.path())
    );
}

#[test]
fn trace_to_dev_stdout_with_json_writes_both_on_stdout() {
    let dev = std::fs::symlink_metadata("/dev/stdout").expect("/dev/stdout");
    let dir = TempDir::new().expect("temp dir");
    let out = run(dir.path(), &["simulate", "--trace", "/dev/stdout", "--json"]);
    assert_ok(&out, "--trace /dev/stdout --json");
    let all = text(&out.stdout);
    assert!(all.starts_with(TRACE_HEADER), "{all}");
    let json_start = all.find("\n{").expect("the JSON after the trace") + 1;
    assert_eq!(all[..json_start].lines().count(), TRACE_LINES);
    serde_json::from_str::<serde_json::Value>(&all[json_start..]).expect("JSON");
    let after = std::fs::symlink_metadata("/dev/stdout").expect("/dev/stdout");
    assert_eq!(
        dev.file_type().is_symlink(),
        after.file_type().is_symlink(),
        "/dev/stdout replaced"
    );
}

#[test]
fn a_block_device_or_folder_is_refused() {
    let dir = TempDir::new().expect("temp dir");
    let block = ["/dev/loop0", "/dev/vda", "/dev/sda"]
        .into_iter()
        .find(|p| std::fs::metadata(p).is_ok_and(|m| m.file_type().is_block_device()));
    if let Some(block) = block {
        let out = run(dir.path(), &["simulate", "--trace", block]);
        assert_refused(&out, &[block, "block device", "allowed"]);
    }
    assert_refused(&run(dir.path(), &["simulate", "--trace", "."]), &[".", "folder"]);
    assert_refused(
        &run(dir.path(), &["optimize", "--out", "-"]),
        &["--out -", "folder"],
    );
}

#[test]
fn a_checkpoint_is_written_through_a_symlink_and_never_over_a_foreign_state_json() {
    let dir = study_dir();
    std::fs::create_dir(dir.path().join("ck")).expect("mkdir");
    std::fs::write(dir.path().join("ck/state.json"), "{\"mine\": true}").expect("write");
    let out = run(dir.path(), &optimize(&["--checkpoint", "ck", "--out", "res"]));
    assert_refused(&out, &["ck/state.json", "not a hevco checkpoint"]);
    assert_eq!(read(&dir.path().join("ck/state.json")), "{\"mine\": true}");
    assert!(!dir.path().join("res").exists());

    std::fs::create_dir(dir.path().join("ck2")).expect("mkdir");
    std::os::unix::fs::symlink("../saved.json", dir.path().join("ck2/state.json")).expect("symlink");
    assert_ok(
        &run(dir.path(), &optimize(&["--checkpoint", "ck2", "--out", "res"])),
        "checkpoint",
    );
    let meta = std::fs::symlink_metadata(dir.path().join("ck2/state.json")).expect("link");
    assert!(meta.file_type().is_symlink(), "the checkpoint link was replaced");
    assert!(read(&dir.path().join("saved.json")).contains("history"));
}

// ---------------------------------------------------------------------------------------------
// Closed stdout and stderr
// ---------------------------------------------------------------------------------------------

/// Runs hevco with stdout (or stderr) a pipe whose reader is already gone.
fn with_closed(stream: &str, dir: &Path, args: &[&str]) -> Output {
    // The write end of a pipe whose only reader, `true`, has already exited.
    let mut reader = Command::new("true")
        .stdin(Stdio::piped())
        .spawn()
        .expect("true runs");
    let writer = reader.stdin.take().expect("a pipe");
    reader.wait().expect("true exits");
    let mut cmd = hevco(dir);
    cmd.args(args);
    if stream == "stdout" {
        cmd.stdout(writer).stderr(Stdio::piped());
    } else {
        cmd.stderr(writer).stdout(Stdio::piped());
    }
    cmd.output().expect("hevco runs")
}

#[test]
fn a_closed_stdout_ends_quietly_with_141() {
    let dir = study_dir();
    for args in [
        vec!["simulate"],
        vec!["simulate", "--json"],
        vec!["simulate", "--trace", "-"],
        vec!["simulate", "--ems", "dp", "--dp-soc-points", "51"],
        optimize(&["--json", "--out", "res"]),
        sweep(&["--out", "sw"]),
    ] {
        let out = with_closed("stdout", dir.path(), &args);
        assert_eq!(
            out.status.code(),
            Some(141),
            "hevco {args:?}: {}",
            text(&out.stderr)
        );
        assert_eq!(text(&out.stderr), "", "hevco {args:?}: no message");
    }
    // The results were written before the printing failed.
    assert!(dir.path().join("res/result.json").is_file());
    assert!(dir.path().join("sw/sweep.csv").is_file());
}

#[test]
fn a_closed_stderr_does_not_panic() {
    let dir = TempDir::new().expect("temp dir");
    let out = with_closed("stderr", dir.path(), &["simulate", "--tau-s", "0"]);
    assert_eq!(out.status.code(), Some(2), "bad input keeps its status");
    let out = with_closed("stderr", dir.path(), &["simulate", "--trace", "-"]);
    assert_eq!(out.status.code(), Some(0), "the summary on stderr is best effort");
    assert_eq!(text(&out.stdout).lines().count(), TRACE_LINES);
}

#[test]
fn piping_into_head_repeatedly_is_quiet() {
    let dir = TempDir::new().expect("temp dir");
    let bin = env!("CARGO_BIN_EXE_hevco");
    for _ in 0..5 {
        let out = Command::new("bash")
            .current_dir(dir.path())
            .env_remove("RUST_BACKTRACE")
            .arg("-c")
            .arg(format!(
                "'{bin}' simulate --trace - | head -1; echo \"status ${{PIPESTATUS[0]}}\""
            ))
            .output()
            .expect("bash runs");
        let stdout = text(&out.stdout);
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), 2, "{stdout}");
        assert!(lines[0].starts_with(TRACE_HEADER), "{stdout}");
        assert_eq!(lines[1], "status 141", "stderr: {}", text(&out.stderr));
        assert_eq!(text(&out.stderr), "", "no message, no panic");
    }
}
