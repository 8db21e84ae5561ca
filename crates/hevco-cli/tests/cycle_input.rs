//! Cycle input through the binary (issue 25 case 8): implausible values refused with the likely unit,
//! extra columns read with a note, `,` `;` and tab delimiters, and a mix's weights summing to 1 or
//! all omitted; the shared data's cycles and every built-in one still load.

mod common;

use std::path::Path;

use common::{hevco, json_of, refused};

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

/// The fuel and distance `simulate --json` reports for the cycle file `name`.
fn fuel_and_distance(dir: &Path, name: &str) -> (f64, f64) {
    let v = json_of(&hevco(dir, &["simulate", "--cycle", name, "--json"]));
    let num = |p: &str| v.pointer(p).and_then(serde_json::Value::as_f64).unwrap();
    (num("/fuel_l_per_100km"), num("/cycle/distance_km"))
}

/// A 60 s urban piece in km/h: 0 → 50 km/h in 10 s, 40 s at 50 km/h, 50 → 0 in 10 s.
fn urban_kmh() -> Vec<(f64, f64)> {
    (0..=60)
        .map(|t| {
            let t = f64::from(t);
            (t, 5.0 * t.min(10.0).min(60.0 - t))
        })
        .collect()
}

fn csv(header: &str, rows: &[(f64, f64)], extra: &str, delimiter: &str) -> String {
    let mut text = format!("{}\n", header.replace(',', delimiter));
    for (t, v) in rows {
        let mut cells = vec![t.to_string(), v.to_string()];
        if !extra.is_empty() {
            cells.push(extra.to_string());
        }
        text.push_str(&cells.join(delimiter));
        text.push('\n');
    }
    text
}

#[test]
fn kmh_under_a_mps_header_is_refused_with_the_likely_unit() {
    let dir = tempfile::tempdir().unwrap();
    let rows: Vec<(f64, f64)> = (0..=130).map(|t| (f64::from(t), f64::from(t.min(120)))).collect();
    write(dir.path(), "fast.csv", &csv("time_s,speed_mps", &rows, "", ","));
    refused(
        &hevco(dir.path(), &["simulate", "--cycle", "fast.csv"]),
        &[
            "fast.csv, line 72, column speed_mps",
            "70 m/s",
            "250 km/h",
            "speed_kmh",
        ],
    );
    refused(
        &hevco(dir.path(), &["optimize", "--cycle", "fast.csv", "--out", "o"]),
        &["fast.csv, line 72", "speed_kmh"],
    );
}

#[test]
fn milliseconds_under_a_seconds_header_and_long_steps_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ms: Vec<(f64, f64)> = urban_kmh().iter().map(|(t, v)| (t * 1000.0, v / 3.6)).collect();
    write(dir.path(), "ms.csv", &csv("time_s,speed_mps", &ms, "", ","));
    refused(
        &hevco(dir.path(), &["simulate", "--cycle", "ms.csv"]),
        &[
            "ms.csv, line 3, column time_s",
            "1000 after 0",
            "at most 10 s",
            "milliseconds",
            "time_ms",
        ],
    );
    // Named as milliseconds, the same file is the same cycle as in seconds.
    write(
        dir.path(),
        "ms_named.csv",
        &csv("time_ms,speed_mps", &ms, "", ","),
    );
    let s: Vec<(f64, f64)> = urban_kmh().iter().map(|(t, v)| (*t, v / 3.6)).collect();
    write(dir.path(), "s.csv", &csv("time_s,speed_mps", &s, "", ","));
    assert_eq!(
        fuel_and_distance(dir.path(), "ms_named.csv"),
        fuel_and_distance(dir.path(), "s.csv")
    );
    write(dir.path(), "gap.csv", "time_s,speed_mps\n0,0\n1,1\n31,1\n");
    refused(
        &hevco(dir.path(), &["simulate", "--cycle", "gap.csv"]),
        &[
            "gap.csv, line 4, column time_s",
            "31 after 1",
            "at most 10 s",
            "resample",
        ],
    );
}

#[test]
fn extra_columns_are_ignored_with_a_note_and_any_delimiter_reads_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let rows = urban_kmh();
    write(dir.path(), "plain.csv", &csv("time_s,speed_kmh", &rows, "", ","));
    let want = fuel_and_distance(dir.path(), "plain.csv");
    for (name, header, extra, delimiter) in [
        ("road.csv", "time_s,speed_kmh,road_type", "urban", ","),
        ("gear.csv", "time_s,speed_kmh,gear", "2", ";"),
        ("tab.csv", "time_s,speed_kmh,cycRoadType", "0", "\t"),
        ("semi.csv", "time_s,speed_kmh", "", ";"),
    ] {
        write(dir.path(), name, &csv(header, &rows, extra, delimiter));
        assert_eq!(fuel_and_distance(dir.path(), name), want, "{name}");
        let out = hevco(dir.path(), &["simulate", "--cycle", name]);
        assert!(out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        let column = header.rsplit(',').next().unwrap();
        if extra.is_empty() {
            assert!(!err.contains("note"), "{name}: {err}");
        } else {
            assert!(
                err.contains(&format!("{name}: note: ignored column(s) `{column}` (column 3)")),
                "{name}: {err}"
            );
        }
    }
    // A mistyped speed column is not silently lost: the error names it.
    write(dir.path(), "typo.csv", "time_s,sped_kmh\n0,0\n1,1\n");
    refused(
        &hevco(dir.path(), &["simulate", "--cycle", "typo.csv"]),
        &[
            "typo.csv, line 1",
            "no speed column",
            "ignored: `sped_kmh` (column 2)",
        ],
    );
}

#[test]
fn mix_weights_sum_to_one_or_are_all_omitted() {
    let dir = tempfile::tempdir().unwrap();
    let out = |args: &[&str]| hevco(dir.path(), &[&["optimize", "--out", "o"][..], args].concat());
    refused(
        &out(&["--cycle", "nedc@0.5", "--cycle", "udds@0.3"]),
        &["--cycle", "0.5 (nedc) + 0.3 (udds) = 0.8", "sum to 1"],
    );
    refused(
        &out(&["--cycle", "nedc@0.5", "--cycle", "udds"]),
        &[
            "--cycle",
            "0.5 (nedc) + 1 (udds) = 1.5",
            "omitted weight counts as 1",
        ],
    );
    write(
        dir.path(),
        "mix.toml",
        "[[cycles]]\npath = \"nedc\"\nweight = 0.5\n[[cycles]]\npath = \"udds\"\nweight = 0.3\n",
    );
    refused(
        &out(&["--config", "mix.toml"]),
        &["mix.toml", "cycles.weight", "0.5 (nedc) + 0.3 (udds) = 0.8"],
    );
    assert!(!dir.path().join("o").exists(), "nothing written on refusal");
}

#[test]
fn shared_and_builtin_cycles_still_load() {
    let dir = tempfile::tempdir().unwrap();
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/cycles");
    let mut n = 0;
    for entry in std::fs::read_dir(&shared).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "csv") {
            let out = hevco(
                dir.path(),
                &["simulate", "--cycle", path.to_str().unwrap(), "--json"],
            );
            assert!(
                out.status.success(),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(
                !String::from_utf8_lossy(&out.stderr).contains("note"),
                "{}",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 4, "{n} shared cycles");
    for name in ["nedc", "udds", "hwfet", "us06", "ftp75", "wltc3b"] {
        let out = hevco(dir.path(), &["simulate", "--cycle", name, "--json"]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
