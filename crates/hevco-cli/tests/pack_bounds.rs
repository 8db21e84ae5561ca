//! A study may not size a pack below the 48 V that `hevco simulate` requires of a design (issue 14):
//! the lower bound of `[bounds] batt_kwh`, `[design] batt_kwh` and the lowest value of `sweep
//! --batt-kwh` are refused when read, naming the key, the value and what is allowed. Table 2's cell
//! holds 3.6 V × 14 Ah = 50.4 Wh; packs are whole cells in series (rounded), so 0.5 kWh is
//! 0.5 / 0.0504 = 9.92 → 10 cells = 36.0 V, and 48 V needs ⌈48 / 3.6⌉ = 14 cells = 0.7056 kWh.
//! The paper's Table 5 bounds (3 to 20 kWh: 60 cells, 216 V at the lower bound) are accepted.

mod common;

use common::{hevco, json_of, refused, SMALL};

/// The message parts every refusal of a 0.5 kWh pack carries.
const HALF_KWH: [&str; 5] = [
    "0.5 kWh",
    "10 cell(s)",
    "36.0 V",
    "48 V nominal",
    "14 cells of 3.6 V, batt_kwh ≥ 0.706",
];

fn dir_with(config: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), config).unwrap();
    dir
}

#[test]
fn a_lower_battery_bound_below_48_v_is_refused_by_every_command_that_reads_the_study() {
    let dir = dir_with(&format!("{SMALL}[bounds]\nbatt_kwh = [0.5, 20.0]\n"));
    for args in [
        &["optimize", "--config", "s.toml", "--out", "o"][..],
        &["simulate", "--config", "s.toml"][..],
        &["tune", "--config", "s.toml"][..],
    ] {
        let out = hevco(dir.path(), args);
        let mut needles = vec!["s.toml", "bounds.batt_kwh (lower bound)"];
        needles.extend(HALF_KWH);
        refused(&out, &needles);
    }
    assert!(!dir.path().join("o").exists(), "a refused study wrote its folder");
}

#[test]
fn a_design_battery_below_48_v_is_refused() {
    let dir = dir_with("[design]\nbatt_kwh = 0.5\n");
    let mut needles = vec!["s.toml", "design.batt_kwh"];
    needles.extend(HALF_KWH);
    refused(&hevco(dir.path(), &["simulate", "--config", "s.toml"]), &needles);
}

#[test]
fn a_sweep_grid_reaching_below_48_v_is_refused() {
    let dir = dir_with(SMALL);
    let out = hevco(
        dir.path(),
        &[
            "sweep",
            "--config",
            "s.toml",
            "--batt-kwh",
            "0.5:3:0.5",
            "--ice-kw",
            "40",
            "--em-kw",
            "60",
            "--out",
            "sw",
        ],
    );
    let mut needles = vec!["--batt-kwh (lowest grid value)"];
    needles.extend(HALF_KWH);
    refused(&out, &needles);
    assert!(!dir.path().join("sw").exists());
}

#[test]
fn bounds_at_or_above_48_v_are_accepted_including_table_5() {
    // 0.71 kWh rounds to 14 cells = 50.4 V; the default bounds are Table 5's.
    for config in ["", "[bounds]\nbatt_kwh = [0.71, 20.0]\n"] {
        let dir = dir_with(config);
        let json = json_of(&hevco(dir.path(), &["simulate", "--config", "s.toml", "--json"]));
        assert!(json["fuel_l_per_100km"].as_f64().unwrap() > 0.0, "{json}");
    }
}
