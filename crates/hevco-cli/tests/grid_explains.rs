//! `sweep.csv` says why a point is infeasible (the `broken` column, the constraint margins) and the
//! Pareto front is filtered for ε-dominance with the ε stated (issue 14).

mod common;

use common::{hevco, SMALL};

#[test]
fn sweep_csv_names_the_broken_constraints_and_their_margins() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        format!("{SMALL}[performance]\nenabled = true\n"),
    )
    .unwrap();
    let out = hevco(
        dir.path(),
        &[
            "sweep",
            "--config",
            "s.toml",
            "--ice-kw",
            "30:90:60",
            "--batt-kwh",
            "3:9:6",
            "--em-kw",
            "50",
            "--out",
            "sw",
            "-q",
        ],
    );
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.path().join("sw/sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name} in {header:?}"))
    };
    let (feasible, broken) = (col("feasible"), col("broken"));
    let (cs, c_rate) = (col("margin_charge_sustaining_pct"), col("margin_c_rate_per_h"));
    col("margin_soc_window_pct");
    col("margin_power_demand_kwh");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    let mut n_infeasible = 0;
    for r in &rows {
        assert_eq!(r.len(), header.len(), "{r:?}");
        if r[feasible] == "true" {
            assert_eq!(r[broken], "", "{r:?}");
        } else {
            n_infeasible += 1;
            assert!(
                !r[broken].is_empty(),
                "an infeasible point names what it breaks: {r:?}"
            );
        }
        // a negative margin is a broken constraint, by name (no safety margins here)
        let m = |k: usize| r[k].parse::<f64>().unwrap();
        assert_eq!(
            m(cs) < 0.0,
            r[broken].split(';').any(|b| b == "charge_sustaining"),
            "{r:?}"
        );
        assert_eq!(
            m(c_rate) < 0.0,
            r[broken].split(';').any(|b| b == "c_rate"),
            "{r:?}"
        );
    }
    // the 30 kW engine alone cannot hold 6 % at 88.5 km/h
    assert!(n_infeasible >= 2);
    assert!(
        rows.iter()
            .filter(|r| r[0] == "30")
            .all(|r| r[broken].contains("gradeability")),
        "{csv}"
    );
}

#[test]
fn pareto_front_is_filtered_for_epsilon_dominance_with_the_epsilon_stated() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), SMALL).unwrap();
    let out = hevco(
        dir.path(),
        &[
            "pareto", "--config", "s.toml", "--points", "3", "--out", "p", "-q",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ε = 0.001 L/100 km"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("p/pareto.json")).unwrap()).unwrap();
    let eps = json["epsilon_fuel_l_per_100km"].as_f64().unwrap();
    assert_eq!(eps, 1e-3);
    let front = json["front"].as_array().unwrap();
    assert!(!front.is_empty());
    let fuel = |p: &serde_json::Value| p["fuel_l_per_100km"].as_f64().unwrap();
    for w in front.windows(2) {
        assert!(
            fuel(&w[1]) < fuel(&w[0]) - eps,
            "a near-tie at a higher cost: {} then {}",
            w[0],
            w[1]
        );
    }
}

/// A Pareto front without a feasible design is exit 1 with its one line (the CLI knows it by
/// `StudyError::NoFeasibleDesign`, not by the message), and no results folder.
#[test]
fn an_empty_pareto_front_exits_1_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        format!("{SMALL}[body]\nmass_kg = 40000\n"),
    )
    .unwrap();
    let out = hevco(
        dir.path(),
        &[
            "pareto", "--config", "s.toml", "--points", "2", "--out", "front", "-q",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no feasible design found: the Pareto front is empty"),
        "{stderr}"
    );
    assert!(!dir.path().join("front").exists());
}
