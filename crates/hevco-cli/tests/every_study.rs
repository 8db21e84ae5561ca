//! Issue 25, "right answers for every study": each numbered case through the real binary.

mod common;

use common::{hevco, SMALL};

fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `hevco optimize` on the small budget (plus `extra` TOML) into `DIR/r`, with `args`: the exit code,
/// `r/result.json` and `r/tables.md`.
fn small_study(
    dir: &std::path::Path,
    extra: &str,
    args: &[&str],
) -> (Option<i32>, serde_json::Value, String) {
    std::fs::write(dir.join("small.toml"), format!("{SMALL}{extra}")).unwrap();
    let mut all = vec!["optimize", "--config", "small.toml", "--quiet", "--out", "r"];
    all.extend_from_slice(args);
    let out = hevco(dir, &all);
    let code = out.status.code();
    assert!(
        code.is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tables = std::fs::read_to_string(dir.join("r/tables.md")).unwrap();
    (code, read_json(&dir.join("r/result.json")), tables)
}

/// Case 1: a mix's margins, Table 4 and binding text are every cycle's, the tightest one named; not
/// the first cycle's.
#[test]
fn a_mix_reports_the_tightest_cycle_of_every_constraint() {
    let dir = tempfile::tempdir().unwrap();
    let mix = [
        "--cycle",
        "nedc@0.5",
        "--cycle",
        "udds@0.3",
        "--cycle",
        "hwfet@0.2",
    ];
    let (code, r, tables) = small_study(dir.path(), "", &mix);
    assert_eq!(code, Some(0));
    for side in ["before", "after"] {
        let per_cycle = r[side]["per_cycle"].as_array().unwrap();
        assert_eq!(per_cycle.len(), 3);
        for m in r[format!("margins_{side}")].as_array().unwrap() {
            let id = m["id"].as_str().unwrap();
            let (cycle, tightest) = per_cycle
                .iter()
                .map(|c| {
                    let own = c["margins"].as_array().unwrap().iter().find(|x| x["id"] == id);
                    (
                        c["cycle"].as_str().unwrap(),
                        own.unwrap()["margin"].as_f64().unwrap(),
                    )
                })
                .fold(("", f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
            assert_eq!(m["margin"].as_f64().unwrap(), tightest, "{side} {id}");
            assert_eq!(m["cycle"].as_str().unwrap(), cycle, "{side} {id}");
        }
    }
    // The before design's lowest C-rate is the NEDC's; the after's charge sustaining is not.
    let after_c = r["margins_after"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["id"] == "c_rate")
        .unwrap();
    let nedc_c = r["after"]["per_cycle"][0]["margins"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["id"] == "c_rate")
        .unwrap()["margin"]
        .as_f64()
        .unwrap();
    assert!(after_c["margin"].as_f64().unwrap() <= nedc_c);
    let cycle = after_c["cycle"].as_str().unwrap();
    assert!(
        tables.contains("lowest C-rate") && tables.contains(&format!("({cycle})")),
        "{tables}"
    );
    assert!(tables.contains("Margins on each cycle of the mix"), "{tables}");
    for b in r["binding_constraints"].as_array().unwrap() {
        if b["kind"] == "constraint" {
            let id = b["id"].as_str().unwrap();
            let m = r["margins_after"]
                .as_array()
                .unwrap()
                .iter()
                .find(|m| m["id"] == id)
                .unwrap();
            assert_eq!(b["margin"], m["margin"], "{b}");
            let on = format!("on {}", m["cycle"].as_str().unwrap());
            assert!(b["sentence"].as_str().unwrap().contains(&on), "{b}");
        }
    }
}

/// Case 6: the headline fuel improvement is on the charge-corrected fuel when a side is not
/// charge-sustaining (the `bms` before design ends 0.88 % high), and says so.
#[test]
fn the_headline_uses_the_corrected_fuel_when_a_side_is_not_charge_sustaining() {
    let dir = tempfile::tempdir().unwrap();
    let (_, r, tables) = small_study(dir.path(), "", &["--formulation", "bms"]);
    assert_eq!(r["before"]["constraints"]["charge_sustaining"], false);
    let imp = &r["improvement_pct"];
    assert_eq!(imp["fuel_basis"], "corrected");
    let fuel = |side: &str, key: &str| r[side][key].as_f64().unwrap();
    let corrected = (fuel("before", "fuel_l_per_100km_corrected")
        - fuel("after", "fuel_l_per_100km_corrected"))
        / fuel("before", "fuel_l_per_100km_corrected")
        * 100.0;
    let raw = (fuel("before", "fuel_l_per_100km") - fuel("after", "fuel_l_per_100km"))
        / fuel("before", "fuel_l_per_100km")
        * 100.0;
    assert!((imp["fuel"].as_f64().unwrap() - corrected).abs() < 1e-9, "{imp}");
    assert!((imp["fuel_raw"].as_f64().unwrap() - raw).abs() < 1e-9, "{imp}");
    assert!(
        tables.contains("| Fuel improvement, charge-corrected (%) (headline) |"),
        "{tables}"
    );
    assert!(tables.contains("| Fuel improvement, raw (%) |"), "{tables}");
    assert!(
        tables.contains("the before design is not charge-sustaining"),
        "{tables}"
    );
    assert!(!tables.contains("| Improvement (%) |"), "{tables}");
    let html = std::fs::read_to_string(dir.path().join("r/report.html")).unwrap();
    assert!(
        html.contains("Fuel consumption (charge-corrected), before → after"),
        "{html}"
    );
}

/// Case 5: a comparison says when a side is infeasible: `tune` against DP where both break
/// constraints, and the binding text of a study whose optimum is infeasible.
#[test]
fn comparisons_say_when_a_side_is_infeasible() {
    let dir = tempfile::tempdir().unwrap();
    let tune = "tune --ice-kw 30 --batt-kwh 7.24 --em-kw 50 --cycle us06";
    let args: Vec<&str> = tune.split(' ').collect();
    let out = hevco(dir.path(), &args);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("all constraints met: false (infeasible: breaks c_rate"),
        "{text}"
    );
    assert!(text.contains("both are infeasible"), "{text}");
    assert!(!text.contains("burn -"), "{text}");
    let json = hevco(dir.path(), &[args.as_slice(), &["--json"]].concat());
    let j: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert!(!j["dp_reference"]["controller_broken"]
        .as_array()
        .unwrap()
        .is_empty());

    let extra = "[bounds]\nbatt_kwh = [3.0, 3.5]\n[constraints]\nc_rate_min = -2.5\n";
    let (code, r, tables) = small_study(dir.path(), extra, &[]);
    assert_eq!(code, Some(1));
    // Table 4's C-rate row takes its limit from the study's.
    assert!(tables.contains("| C_rate(t) ≥ −2.5 |"), "{tables}");
    let c_rate = r["binding_constraints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["id"] == "c_rate")
        .unwrap();
    assert!(c_rate["breaks_when"].is_null(), "{c_rate}");
    assert!(
        c_rate["sentence"]
            .as_str()
            .unwrap()
            .contains("broken at the optimum"),
        "{c_rate}"
    );
    assert!(
        tables.contains("the after design is infeasible: breaks c_rate"),
        "{tables}"
    );
    assert!(tables.contains("the controller's run breaks c_rate"), "{tables}");
    let html = std::fs::read_to_string(dir.path().join("r/report.html")).unwrap();
    assert!(html.contains("compared although"), "{html}");
}

/// `hevco simulate --from FILE --row N`'s verdict on a row: the text says the replayed fuel is the
/// row's, bit for bit.
fn replays_exactly(dir: &std::path::Path, file: &str, row: usize) {
    let out = hevco(dir, &["simulate", "--from", file, "--row", &row.to_string()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        text.contains(&format!("replayed row {row} of ")) && text.contains("(identical)"),
        "{file} row {row}: {text}"
    );
}

/// The data rows of a CSV as header → value maps.
fn rows(path: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

/// Case 3: sweep, history and Pareto rows carry the whole control vector and replay exactly; the
/// Pareto's single-objective end is `optimize`'s optimum for the same seed and budget; `--tau-only`
/// tunes τ alone.
#[test]
fn sweep_pareto_and_optimize_agree_and_every_row_replays() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (_, r, _) = small_study(d, "", &[]);
    std::fs::write(d.join("s.toml"), SMALL).unwrap();
    let sweep = "sweep --config s.toml --quiet --ice-kw 30:40:10 --batt-kwh 7:8:1 --em-kw 50 --out sw";
    let out = hevco(d, &sweep.split(' ').collect::<Vec<_>>());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let sweep_rows = rows(&d.join("sw/sweep.csv"));
    assert_eq!(sweep_rows.len(), 4);
    for name in [
        "engine_min_load_fraction",
        "charge_c_rate",
        "brake_charge_fraction",
    ] {
        assert!(sweep_rows[0].contains_key(name), "{name}");
    }
    for row in 1..=4 {
        replays_exactly(d, "sw/sweep.csv", row);
    }
    for row in [1, 5, 10] {
        replays_exactly(d, "r/history.csv", row);
    }
    let pareto = "pareto --config s.toml --quiet --points 2 --out p";
    let out = hevco(d, &pareto.split(' ').collect::<Vec<_>>());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let p = read_json(&d.join("p/pareto.json"));
    let (end, after) = (&p["cost_optimum"], &r["after"]);
    assert_eq!(end["cost_eur"], after["cost_eur"], "{end} vs {after}");
    assert_eq!(end["fuel_l_per_100km"], after["fuel_l_per_100km"]);
    assert_eq!(end["control"], after["design"]["control"]);
    assert_eq!(end["tau_s"], after["design"]["tau_s"]);
    let front = rows(&d.join("p/pareto.csv"));
    assert!(p["cost_optimum_note"].is_string() || front[0]["single_objective_optimum"] == "true");
    for row in 1..=front.len() {
        replays_exactly(d, "p/pareto.csv", row);
    }
    let tau_only = format!("{sweep}-tau --tau-only");
    let out = hevco(d, &tau_only.split(' ').collect::<Vec<_>>());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for row in rows(&d.join("sw-tau/sweep.csv")) {
        assert_eq!(row["engine_on_fraction"], "0.1", "{row:?}");
        assert_eq!(row["charge_c_rate"], "1", "{row:?}");
    }
    replays_exactly(d, "sw-tau/sweep.csv", 3);
}

/// Case 9 (trace): the wheel-side engine and motor powers are named so, and the shaft-side ones are
/// there: the engine's is its torque × speed.
#[test]
fn the_trace_names_wheel_and_shaft_powers() {
    let dir = tempfile::tempdir().unwrap();
    let out = hevco(dir.path(), &["simulate", "--trace", "t.csv"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let trace = rows(&dir.path().join("t.csv"));
    let num = |r: &std::collections::HashMap<String, String>, k: &str| r[k].parse::<f64>().unwrap();
    let mut engine_on = 0;
    for r in &trace {
        for k in [
            "pwr_ice_wheel_kw",
            "pwr_em_wheel_kw",
            "pwr_ice_shaft_kw",
            "pwr_em_shaft_kw",
        ] {
            assert!(r.contains_key(k), "{k}");
        }
        assert!(!r.contains_key("pwr_ice_kw") && !r.contains_key("pwr_em_kw"));
        if num(r, "pwr_ice_wheel_kw") > 1.0 {
            engine_on += 1;
            let w = num(r, "spd_ice_rpm") * std::f64::consts::PI / 30.0;
            let shaft = num(r, "trq_ice_nm") * w / 1e3;
            assert!(
                (num(r, "pwr_ice_shaft_kw") - shaft).abs() < 1e-3 * shaft.max(1.0),
                "{r:?}"
            );
            // The gearbox loses power between the shaft and the wheel.
            assert!(num(r, "pwr_ice_shaft_kw") > num(r, "pwr_ice_wheel_kw"), "{r:?}");
        }
        if num(r, "pwr_em_wheel_kw") > 1.0 {
            assert!(num(r, "pwr_em_shaft_kw") > num(r, "pwr_em_wheel_kw"), "{r:?}");
        }
    }
    assert!(engine_on > 100, "{engine_on}");
}

/// Case 9 (report): what the study did not require stands beside "all satisfied", and the battery
/// is the built pack everywhere (Table 5, `simulate`), with the energy asked for beside it.
#[test]
fn the_report_says_what_was_not_required_and_shows_the_built_pack() {
    let dir = tempfile::tempdir().unwrap();
    let (_, r, tables) = small_study(dir.path(), "", &[]);
    assert!(tables.contains("Not required by this study"), "{tables}");
    assert!(tables.contains("`[performance] enabled = false`"), "{tables}");
    assert!(tables.contains("`[mass] enabled = false`"), "{tables}");
    let after = &r["after"];
    let (pack, cells) = (
        after["batt_kwh_pack"].as_f64().unwrap(),
        after["n_cells"].as_u64().unwrap(),
    );
    let asked = after["design"]["batt_kwh"].as_f64().unwrap();
    let built = format!("{pack:.2} ({cells} cells; asked {asked:.2})");
    assert!(tables.contains(&format!("| {built} |")), "{built}: {tables}");
    let out = hevco(dir.path(), &["simulate", "--from", "r/result.json"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(&format!(
            "battery {pack:.2} kWh = {cells} cells (asked {asked:.2})"
        )),
        "{text}"
    );
    let html = std::fs::read_to_string(dir.path().join("r/report.html")).unwrap();
    assert!(html.contains("<dt>Not required</dt>"), "{html}");
    // Required: the note leaves the performance out.
    let (_, _, tables) = small_study(dir.path(), "[performance]\nenabled = true\n", &["--force"]);
    assert!(!tables.contains("`[performance] enabled = false`"), "{tables}");
}
