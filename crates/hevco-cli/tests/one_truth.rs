//! One resolution of inputs (issue 14): `simulate` runs what the configuration says (cycles, mass model,
//! controller, performance requirements) and reports mass and performance; `simulate --from` replays a
//! study's design exactly; flags that do not belong to the controller are refused; small input checks.

mod common;

use common::{hevco, json_of, refused, shared_map, SMALL};

#[test]
fn simulate_uses_the_configs_cycles_mass_model_and_performance() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("w.toml"),
        "[[cycles]]\npath = \"wltc3b\"\n[mass]\nenabled = true\n[performance]\nenabled = true\n",
    )
    .unwrap();
    let args = [
        "simulate",
        "--config",
        "w.toml",
        "--ice-kw",
        "30",
        "--batt-kwh",
        "3",
        "--em-kw",
        "50",
    ];
    let v = json_of(&hevco(dir.path(), &[&args[..], &["--json"]].concat()));
    assert_eq!(v["cycle"]["name"], "WLTC class 3b", "{v}");
    // 1350 kg + 3.2·(30 − 84) + 1.21·(50 − 97) + 8·(3 − 9) = 1072.33 kg
    let mass = v["mass_kg"].as_f64().unwrap();
    assert!((mass - 1072.33).abs() < 1e-9, "{mass}");
    assert_eq!(v["performance_required"], true);
    // 30 kW in the lighter car: 0–100 km/h in 12.04 s, above the 12 s required
    assert_eq!(v["performance_ok"], false, "{v}");
    let broken = v["performance_broken"].as_array().unwrap();
    assert_eq!(broken, &[serde_json::json!("accel_0_100")], "{v}");
    let text = String::from_utf8(hevco(dir.path(), &args).stdout).unwrap();
    assert!(text.contains("WLTC class 3b"), "{text}");
    assert!(
        text.contains("1072.3 kg") && text.contains("mass model on"),
        "{text}"
    );
    assert!(
        text.contains("requirements") && text.contains("VIOLATED (accel_0_100)"),
        "{text}"
    );
}

#[test]
fn simulate_gives_one_result_per_cycle_of_a_mix_and_the_studys_weighted_fuel() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("mix.toml"),
        "[[cycles]]\npath = \"nedc\"\nweight = 0.6\n[[cycles]]\npath = \"udds\"\nweight = 0.4\n",
    )
    .unwrap();
    let v = json_of(&hevco(
        dir.path(),
        &["simulate", "--config", "mix.toml", "--json"],
    ));
    let mix = &v["mix"];
    let cycles = mix["cycles"].as_array().unwrap();
    assert_eq!(cycles.len(), 2, "{v}");
    assert_eq!(cycles[0]["cycle"]["name"], "NEDC");
    assert_eq!(cycles[1]["cycle"]["name"], "UDDS");
    let f = |c: &serde_json::Value| c["fuel_l_per_100km"].as_f64().unwrap();
    let weighted = 0.6 * f(&cycles[0]) + 0.4 * f(&cycles[1]);
    assert!((f(mix) - weighted).abs() < 1e-12, "{} vs {weighted}", f(mix));
    assert_ne!(f(&cycles[0]), f(&cycles[1]));
    // the top level is the primary cycle's run, as for one cycle
    assert_eq!(v["fuel_l_per_100km"], cycles[0]["fuel_l_per_100km"]);
    // several --cycle flags: one result each
    let v = json_of(&hevco(
        dir.path(),
        &["simulate", "--cycle", "hwfet", "--cycle", "us06", "--json"],
    ));
    assert_eq!(v["mix"]["cycles"].as_array().unwrap().len(), 2, "{v}");
}

#[test]
fn performance_not_required_is_null_not_true() {
    let dir = tempfile::tempdir().unwrap();
    let v = json_of(&hevco(dir.path(), &["simulate", "--json"]));
    assert_eq!(v["performance_required"], false);
    assert!(v["performance_ok"].is_null(), "{v}");
    let text = String::from_utf8(hevco(dir.path(), &["simulate"]).stdout).unwrap();
    assert!(text.contains("not required"), "{text}");
    std::fs::write(dir.path().join("s.toml"), SMALL).unwrap();
    let out = hevco(
        dir.path(),
        &["optimize", "--config", "s.toml", "--out", "r", "-q", "--json"],
    );
    let r = json_of(&out);
    for which in ["before", "after"] {
        assert!(r[which]["performance_ok"].is_null(), "{which}: {}", r[which]);
        assert_eq!(r[which]["performance_required"], false);
    }
}

/// Runs a small study with `extra` args, then replays its before and after designs.
fn replay_matches(config: &str, extra: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), format!("{SMALL}{config}")).unwrap();
    let r = json_of(&hevco(
        dir.path(),
        &[
            &["optimize", "--config", "s.toml", "--out", "r", "-q", "--json"][..],
            extra,
        ]
        .concat(),
    ));
    for which in ["before", "after"] {
        let v = json_of(&hevco(
            dir.path(),
            &["simulate", "--from", "r/result.json", "--which", which, "--json"],
        ));
        let recorded = r[which]["fuel_l_per_100km"].as_f64().unwrap();
        let replayed = v["mix"]["fuel_l_per_100km"]
            .as_f64()
            .or(v["fuel_l_per_100km"].as_f64())
            .unwrap();
        assert!(
            (replayed - recorded).abs() <= 1e-9,
            "{which}: {replayed} vs {recorded} ({config} {extra:?})"
        );
        assert_eq!(v["design"]["ice_kw"], r[which]["design"]["ice_kw"]);
        assert_eq!(v["mass_kg"], r[which]["mass_kg"]);
        let text = String::from_utf8(
            hevco(
                dir.path(),
                &["simulate", "--from", "r/result.json", "--which", which],
            )
            .stdout,
        )
        .unwrap();
        assert!(text.contains("(identical)"), "{text}");
    }
}

#[test]
fn simulate_from_replays_a_study_exactly() {
    // cycles from the command line (recorded in the results folder's config.toml), mass model on
    replay_matches(
        "[mass]\nenabled = true\n",
        &["--cycle", "udds@0.7", "--cycle", "hwfet@0.3"],
    );
    // an ECMS study, safety margins and the reference maps
    let (engine, motor) = (shared_map("engine_si41.toml"), shared_map("motor_ac75.toml"));
    replay_matches(
        "[controller]\nstrategy = \"ecms\"\n[safety_margins]\nc_rate = 0.1\n",
        &[
            "--engine-map",
            engine.to_str().unwrap(),
            "--motor-map",
            motor.to_str().unwrap(),
        ],
    );
}

#[test]
fn simulate_from_refuses_design_flags_and_bad_files() {
    let dir = tempfile::tempdir().unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--from", "nothing.json"]),
        &["nothing.json", "cannot read"],
    );
    std::fs::write(dir.path().join("bad.json"), "{\"before\": 3}").unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--from", "bad.json"]),
        &["bad.json", "after"],
    );
    let out = hevco(dir.path(), &["simulate", "--from", "bad.json", "--ice-kw", "40"]);
    assert_eq!(out.status.code(), Some(2));
    let out = hevco(dir.path(), &["simulate", "--which", "before"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn flags_of_another_controller_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--ems", "rule", "--ecms-s", "3"]),
        &["--ecms-s", "ECMS", "`rule`"],
    );
    refused(
        &hevco(dir.path(), &["simulate", "--ems", "dp", "--tau-s", "50"]),
        &["--tau-s", "`dp`"],
    );
    refused(
        &hevco(dir.path(), &["simulate", "--dp-soc-points", "101"]),
        &["--dp-soc-points", "DP"],
    );
    std::fs::write(dir.path().join("e.toml"), "[controller]\nstrategy = \"ecms\"\n").unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--config", "e.toml", "--tau-s", "30"]),
        &["--tau-s", "`ecms`", "[controller] strategy"],
    );
    // the config's controller is the default of --ems, and its parameters are named
    let v = json_of(&hevco(dir.path(), &["simulate", "--config", "e.toml", "--json"]));
    assert_eq!(v["controller"]["strategy"], "ecms");
    assert!(v["controller"]["tau_s"].is_null(), "{v}");
    assert_eq!(v["controller"]["ecms_s_given"], false);
    let text =
        String::from_utf8(hevco(dir.path(), &["simulate", "--ems", "dp", "--dp-soc-points", "51"]).stdout)
            .unwrap();
    assert!(text.contains("dynamic programming (51 SoC"), "{text}");
    assert!(!text.contains("τ ="), "DP has no τ: {text}");
}

#[test]
fn simulate_says_weights_are_for_studies() {
    let dir = tempfile::tempdir().unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--cycle", "nedc@0.5"]),
        &["nedc@0.5", "for studies"],
    );
}

#[test]
fn a_pack_below_48_v_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--batt-kwh", "0.01"]),
        &["batt_kwh", "1 cell", "3.6 V", "48 V"],
    );
    // 14 cells of 3.6 V = 50.4 V is accepted
    json_of(&hevco(dir.path(), &["simulate", "--batt-kwh", "0.71", "--json"]));
}

#[test]
fn misplaced_and_misspelt_keys_get_a_hint() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("top.toml"), "ice_kw = 50\n").unwrap();
    let out = hevco(dir.path(), &["simulate", "--config", "top.toml"]);
    refused(&out, &["top.toml", "line 1", "ice_kw", "[design]"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("did you mean `ice_kw`"));
    std::fs::write(dir.path().join("ecms.toml"), "[controller.ecms]\nsmax = 5\n").unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--config", "ecms.toml"]),
        &["line 2", "did you mean `s_max`?"],
    );
}

/// The tables.md and report.html of a small study with `config`.
fn study_outputs(config: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), format!("{SMALL}{config}")).unwrap();
    let out = hevco(
        dir.path(),
        &["optimize", "--config", "s.toml", "--out", "r", "-q"],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let read = |f: &str| std::fs::read_to_string(dir.path().join("r").join(f)).unwrap();
    (read("tables.md"), read("report.html"))
}

#[test]
fn tables_name_the_controller_and_show_the_papers_columns_only_for_its_study() {
    let (tables, _) = study_outputs("");
    assert!(
        tables.contains("Paper's optimum") && tables.contains("Paper before"),
        "{tables}"
    );
    assert!(
        tables.contains("| τ (s) |") && tables.contains("low-pass filter"),
        "{tables}"
    );
    let (tables, html) = study_outputs("[controller]\nstrategy = \"ecms\"\n");
    assert!(
        tables.contains("Controller: ECMS, its equivalence factor s found"),
        "{tables}"
    );
    assert!(
        tables.contains("ECMS equivalence factor s (primary cycle): before "),
        "{tables}"
    );
    assert!(!tables.contains("| τ (s) |"), "{tables}");
    assert!(
        !html.contains("τ = 20.00 s") && html.contains("· ECMS"),
        "report.html names τ for ECMS"
    );
    let (tables, _) = study_outputs("[[cycles]]\npath = \"wltc3b\"\n");
    assert!(
        !tables.contains("Paper's optimum") && !tables.contains("Paper before"),
        "{tables}"
    );
    assert!(tables.contains("columns are left out"), "{tables}");
    let (tables, _) = study_outputs("[objective]\nkind = \"weighted\"\n");
    assert!(!tables.contains("Paper before"), "{tables}");
}

#[test]
fn cycle_csvs_with_common_unit_spellings_are_read() {
    let dir = tempfile::tempdir().unwrap();
    // the same 60 s trapezoid in m/s, km/h and mph, under the header names people use
    let ramp = |scale: f64| -> String {
        (0..=60)
            .map(|t| {
                let v_mps = if t < 20 {
                    t as f64 * 0.7
                } else if t < 40 {
                    14.0
                } else {
                    (60 - t) as f64 * 0.7
                };
                format!("{t},{}\n", v_mps * scale)
            })
            .collect()
    };
    let files = [
        ("a.csv", "time_s,speed_m_s\n".to_string() + &ramp(1.0)),
        ("b.csv", "Time [s],Speed (km/h)\n".to_string() + &ramp(3.6)),
        ("c.csv", "time,speed_mph\n".to_string() + &ramp(3600.0 / 1609.344)),
        ("d.csv", "t_s,vehicle speed [kph]\n".to_string() + &ramp(3.6)),
    ];
    let mut distances = Vec::new();
    for (name, text) in &files {
        std::fs::write(dir.path().join(name), text).unwrap();
        let v = json_of(&hevco(dir.path(), &["simulate", "--cycle", name, "--json"]));
        distances.push(v["cycle"]["distance_km"].as_f64().unwrap());
    }
    for d in &distances {
        assert!((d - distances[0]).abs() < 1e-9, "{distances:?}");
    }
    assert!((distances[0] - 0.56).abs() < 1e-9, "{distances:?}");
    std::fs::write(dir.path().join("e.csv"), "time_s,speed_furlongs\n0,0\n1,1\n").unwrap();
    refused(
        &hevco(dir.path(), &["simulate", "--cycle", "e.csv"]),
        &[
            "e.csv, line 1",
            "no speed column",
            "`speed_furlongs` (column 2)",
            "mph",
        ],
    );
}

/// One window, one edit (issue 22): `[ems] soc_target = 0.6` alone lets `tune` and `optimize` run
/// (the charge trigger and its `[control]` bounds follow the window), and a bound the window refuses
/// is named with the file, the key and the value as the file wrote it.
#[test]
fn the_ems_window_alone_moves_the_control_bounds_with_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("low.toml"), "[ems]\nsoc_target = 0.6\n").unwrap();
    let v = json_of(&hevco(dir.path(), &["tune", "--config", "low.toml", "--json"]));
    let trigger = v["design"]["control"]["charge_trigger_soc"].as_f64().unwrap();
    assert!(trigger < 0.6, "{v}");
    std::fs::write(
        dir.path().join("low_small.toml"),
        format!("{SMALL}[ems]\nsoc_target = 0.6\n"),
    )
    .unwrap();
    let out = hevco(
        dir.path(),
        &["optimize", "--config", "low_small.toml", "--out", "r", "--quiet"],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let written = std::fs::read_to_string(dir.path().join("r/config.toml")).unwrap();
    let bounds = written.split("charge_trigger_soc = [").nth(1).unwrap();
    let hi: f64 = bounds
        .split(']')
        .next()
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(hi < 0.6, "{written}");
    // The folder's config reads back as it is.
    let again = hevco(dir.path(), &["tune", "--config", "r/config.toml"]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    // The user's own bounds are kept as written, and refused as written.
    std::fs::write(
        dir.path().join("own.toml"),
        "[ems]\nsoc_target = 0.6\n[control]\ncharge_trigger_soc = [0.5, 0.65]\n",
    )
    .unwrap();
    refused(
        &hevco(dir.path(), &["tune", "--config", "own.toml"]),
        &["own.toml", "control.charge_trigger_soc", "[0.5, 0.65]"],
    );
}
