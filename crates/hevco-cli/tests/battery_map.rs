//! `--battery-map FILE` and `[maps] battery`: the shared battery cell tables loaded as they are, with
//! errors naming the file, line, column and value (issue 14).

mod common;

use std::path::Path;

use common::{hevco, json_of, refused, shared_map as shared};

fn simulate(dir: &Path, extra: &[&str]) -> serde_json::Value {
    json_of(&hevco(dir, &[&["simulate", "--json"][..], extra].concat()))
}

#[test]
fn the_shared_thevenin_and_rint_tables_load_as_they_are() {
    let dir = tempfile::tempdir().unwrap();
    let default = simulate(dir.path(), &[]);
    let f = |v: &serde_json::Value| v["fuel_l_per_100km"].as_f64().unwrap();
    // 14 Ah 1RC table at 293 K: same cells (14 Ah × 3.6 V), other resistances
    let scaled = shared("battery_li_nmc_1rc_scaled14ah_293K.csv");
    let v = simulate(dir.path(), &["--battery-map", scaled.to_str().unwrap()]);
    assert_eq!(v["design"]["n_cells"], default["design"]["n_cells"]);
    assert_ne!(f(&v), f(&default));
    // the 27 Ah table over temperature (the rows nearest 25 °C are taken)
    let kokam = shared("battery_li_nmc27ah_1rc.csv");
    simulate(dir.path(), &["--battery-map", kokam.to_str().unwrap()]);
    // ADVISOR's Rint table: its 25 °C capacity, 7.035 Ah → 9 kWh / (3.6 V · 7.035 Ah) = 355 cells
    let rint = shared("battery_saft_li7_rint.csv");
    let v = simulate(dir.path(), &["--battery-map", rint.to_str().unwrap()]);
    assert_eq!(v["design"]["n_cells"], 355, "{v}");
    // the config key, relative to the config file, gives the same run as the flag
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::copy(&scaled, sub.join("cell.csv")).unwrap();
    std::fs::write(sub.join("c.toml"), "[maps]\nbattery = \"cell.csv\"\n").unwrap();
    let by_key = simulate(dir.path(), &["--config", "sub/c.toml"]);
    let by_flag = simulate(dir.path(), &["--battery-map", scaled.to_str().unwrap()]);
    assert_eq!(by_key["fuel_g"], by_flag["fuel_g"]);
}

#[test]
fn a_non_thevenin_or_broken_table_is_refused_with_file_line_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let rc = shared("battery_saft_li7_rc.csv");
    refused(
        &hevco(dir.path(), &["simulate", "--battery-map", rc.to_str().unwrap()]),
        &["battery_saft_li7_rc.csv", "bulk/surface", "Thevenin"],
    );
    std::fs::write(
        dir.path().join("bad.csv"),
        "soc_frac,ocv_V,r0_ohm,r1_ohm,c1_F\n0,3.5,0.01,0.005,6000\n1,abc,0.01,0.003,9000\n",
    )
    .unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--battery-map", "bad.csv"]),
        &["bad.csv, line 3, column `ocv_V`", "`abc`", "a finite number"],
    );
    std::fs::write(
        dir.path().join("neg.csv"),
        "soc_frac,ocv_V,r0_ohm,r1_ohm,c1_F\n0,3.5,0.01,0.005,6000\n1,4.1,-0.01,0.003,9000\n",
    )
    .unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--battery-map", "neg.csv"]),
        &["neg.csv, line 3", "-0.01", "positive"],
    );
    std::fs::write(dir.path().join("cols.csv"), "soc,voltage\n0,3.5\n1,4.1\n").unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--battery-map", "cols.csv"]),
        &["cols.csv, header", "soc_frac"],
    );
    refused(
        &hevco(dir.path(), &["simulate", "--battery-map", "none.csv"]),
        &["none.csv", "cannot read the battery map"],
    );
}
