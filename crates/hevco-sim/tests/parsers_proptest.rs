//! The fuzz targets' properties (`fuzz/`), as a short proptest inside `cargo test`:
//!
//! * the cycle CSV parser and the map loaders never panic on arbitrary bytes or text, and every error
//!   they return is one line that starts with the source name;
//! * a structured CSV with random numbers (NaN, ±inf, negative, huge, tiny, non-increasing times, text)
//!   is either accepted, and then the paper's vehicle simulates it to finite numbers, or refused with
//!   such a one-line error;
//! * a structured map with random numbers is either accepted, and then sized to 50 kW gives finite fuel
//!   rates and electrical powers, or refused likewise.

use std::sync::{Arc, OnceLock};

use hevco_sim::cycle::DriveCycle;
use hevco_sim::ems::EmsParams;
use hevco_sim::engine::Engine;
use hevco_sim::maps::{self, engine_map_from_toml, motor_map_from_toml};
use hevco_sim::motor::Motor;
use hevco_sim::sim::{simulate, SimOptions};
use hevco_sim::vehicle::{Design, Vehicle, VehicleConfig};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

const SOURCE: &str = "fuzz.csv";

fn vehicle() -> &'static Vehicle {
    static VEHICLE: OnceLock<Vehicle> = OnceLock::new();
    VEHICLE.get_or_init(|| {
        Vehicle::new(
            &VehicleConfig::default(),
            maps::default_engine_map(),
            maps::default_motor_map(),
            Design::PAPER_BEFORE,
        )
        .expect("the paper's vehicle builds")
    })
}

fn assert_one_line_error(msg: &str, source: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        msg.starts_with(source),
        "error does not start with {source}: {msg}"
    );
    prop_assert!(
        !msg.contains('\n') && !msg.contains('\r'),
        "error is not one line: {msg:?}"
    );
    prop_assert!(
        msg.chars().count() < 600,
        "error is too long ({} chars): {msg}",
        msg.len()
    );
    Ok(())
}

/// Parses `text`; on success simulates the paper's vehicle over it and checks the summary is finite.
fn check_cycle(bytes: &[u8]) -> Result<(), TestCaseError> {
    match DriveCycle::from_csv_reader(bytes, SOURCE) {
        Ok(cycle) => {
            prop_assert!(cycle.len() >= 2);
            let result = simulate(vehicle(), &EmsParams::default(), &cycle, &SimOptions::default())
                .expect("default EMS parameters are valid");
            let s = &result.summary;
            prop_assert!(s.fuel_g.is_finite(), "fuel_g = {}", s.fuel_g);
            prop_assert!(s.fuel_l_per_100km.is_finite(), "fuel = {}", s.fuel_l_per_100km);
            prop_assert!(s.soc_final.is_finite(), "soc_final = {}", s.soc_final);
            prop_assert!(
                s.energy_kwh.balance_residual.is_finite(),
                "balance_residual = {}",
                s.energy_kwh.balance_residual
            );
        }
        Err(err) => assert_one_line_error(&err.to_string(), SOURCE)?,
    }
    Ok(())
}

/// A number as it may appear in a file: ordinary values mostly, and every kind of bad one.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.0f64..40.0,
        2 => -50.0f64..50.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(1e-300),
        1 => Just(0.0),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN_POSITIVE),
        1 => any::<f64>(),
    ]
}

const TIME_COLUMNS: [&str; 3] = ["time_s", "time_seconds", "cycSecs"];
const SPEED_COLUMNS: [&str; 4] = ["speed_mps", "speed_kmh", "speed_meters_per_second", "cycMps"];
const GRADE_COLUMNS: [&str; 3] = ["grade_pct", "grade", "cycGrade"];

/// A header of known columns in random order, with optional grade, BOM and CRLF.
#[derive(Debug, Clone)]
struct CsvShape {
    columns: Vec<&'static str>,
    bom: bool,
    crlf: bool,
}

fn csv_shape() -> impl Strategy<Value = CsvShape> {
    (
        0..TIME_COLUMNS.len(),
        0..SPEED_COLUMNS.len(),
        prop::option::of(0..GRADE_COLUMNS.len()),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(t, v, g, swap, bom, crlf)| {
            let mut columns = vec![TIME_COLUMNS[t], SPEED_COLUMNS[v]];
            if let Some(g) = g {
                columns.push(GRADE_COLUMNS[g]);
            }
            if swap {
                columns.reverse();
            }
            CsvShape { columns, bom, crlf }
        })
}

/// A bad value for a slot: every kind of number a file may hold that the parser must refuse or survive.
fn bad_cell() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => number().prop_map(|x| x.to_string()),
        1 => Just(String::new()),
        1 => "[a-z ]{1,6}",
        1 => Just("\"1\n2\"".to_string()),
        1 => Just("1e309".to_string()),
        1 => Just("-0".to_string()),
    ]
}

/// Rows of a valid cycle (increasing times, speeds 0–40 m/s, small grades) in the columns' order, then
/// 0–3 cells replaced by bad ones (half of the cases stay valid).
fn structured_csv() -> impl Strategy<Value = String> {
    (csv_shape(), 2usize..40, -1e4f64..1e4)
        .prop_flat_map(|(shape, n, t0)| {
            let ncols = shape.columns.len();
            (
                Just((shape, t0)),
                prop::collection::vec((0.05f64..10.0, 0.0f64..40.0, -0.05f64..0.05), n),
                prop::collection::vec((0..n, 0..ncols, bad_cell()), 0..4),
                any::<bool>(),
            )
        })
        .prop_map(|((shape, t0), rows, bad, keep_valid)| {
            let eol = if shape.crlf { "\r\n" } else { "\n" };
            let mut t = t0;
            let mut cells: Vec<Vec<String>> = rows
                .iter()
                .map(|&(dt, v, g)| {
                    t += dt;
                    shape
                        .columns
                        .iter()
                        .map(|c| match *c {
                            c if TIME_COLUMNS.contains(&c) => t.to_string(),
                            "speed_kmh" => (v * 3.6).to_string(),
                            c if SPEED_COLUMNS.contains(&c) => v.to_string(),
                            "grade_pct" => (g * 100.0).to_string(),
                            _ => g.to_string(),
                        })
                        .collect()
                })
                .collect();
            if !keep_valid {
                for (row, col, text) in bad {
                    cells[row][col] = text;
                }
            }
            let mut text = String::new();
            if shape.bom {
                text.push('\u{feff}');
            }
            text.push_str(&shape.columns.join(","));
            text.push_str(eol);
            for row in cells {
                text.push_str(&row.join(","));
                text.push_str(eol);
            }
            text
        })
}

/// Increasing breakpoints from `start` with the given positive steps.
fn axis(start: f64, steps: &[f64]) -> Vec<f64> {
    let mut x = start;
    let mut out = vec![start];
    for dx in steps {
        x += dx;
        out.push(x);
    }
    out
}

/// Sets the value at `idx` (modulo the length).
fn set(values: &mut [f64], idx: usize, x: f64) {
    let n = values.len();
    values[idx % n] = x;
}

/// Slots of a map that may be corrupted: (which list, index).
fn corruptions(n: usize) -> impl Strategy<Value = Vec<(usize, usize, f64)>> {
    prop::collection::vec((0..n, 0usize..16, number()), 0..3)
}

/// An own-format engine map: a valid one (increasing axes, positive torques, fuel ≥ 0, idle within the
/// speeds), then half of the time 1–2 numbers replaced by bad ones.
fn engine_text() -> impl Strategy<Value = String> {
    (2usize..5, 2usize..5)
        .prop_flat_map(|(ns, nt)| {
            (
                (50.0f64..150.0, prop::collection::vec(20.0f64..200.0, ns - 1)),
                (-20.0f64..10.0, prop::collection::vec(5.0f64..60.0, nt - 1)),
                prop::collection::vec(20.0f64..300.0, ns),
                prop::collection::vec(prop::collection::vec(0.0f64..8.0, nt), ns),
                0.0f64..1.0,
                corruptions(5),
                any::<bool>(),
            )
        })
        .prop_map(|((s0, ds), (t0, dt), wot, fuel, idle_frac, bad, keep_valid)| {
            let mut speeds = axis(s0, &ds);
            let mut torques = axis(t0, &dt);
            let mut wot = wot;
            let mut fuel = fuel;
            let mut idle = speeds[0] + idle_frac * (speeds[speeds.len() - 1] - speeds[0]) * 0.5;
            if !keep_valid {
                for (list, idx, x) in bad {
                    match list {
                        0 => set(&mut speeds, idx, x),
                        1 => set(&mut torques, idx, x),
                        2 => set(&mut wot, idx, x),
                        3 => {
                            let row = idx % fuel.len();
                            let col = idx % fuel[row].len();
                            fuel[row][col] = x;
                        }
                        _ => idle = x,
                    }
                }
            }
            format!(
                "format = \"hevco-engine-map-v1\"\nname = \"random\"\nidle_speed_rad_s = {}\n\
             speed_rad_s = {}\ntorque_nm = {}\nmax_torque_nm = {}\nfuel_rate_g_per_s = [{}]\n",
                toml_num(idle),
                toml_list(&speeds),
                toml_list(&torques),
                toml_list(&wot),
                fuel.iter().map(|r| toml_list(r)).collect::<Vec<_>>().join(", "),
            )
        })
}

/// An own-format motor map: a valid one, then half of the time 1–2 numbers replaced by bad ones
/// (tiny efficiencies among them).
fn motor_text() -> impl Strategy<Value = String> {
    (2usize..5, 2usize..5)
        .prop_flat_map(|(ns, nt)| {
            (
                (0.0f64..10.0, prop::collection::vec(50.0f64..400.0, ns - 1)),
                (-300.0f64..-50.0, prop::collection::vec(20.0f64..200.0, nt - 1)),
                prop::collection::vec(20.0f64..300.0, ns),
                prop::collection::vec(-300.0f64..-20.0, ns),
                prop::collection::vec(prop::collection::vec(0.3f64..0.97, nt), ns),
                any::<bool>(),
                corruptions(5),
                prop_oneof![Just(1e-300), Just(1e-3), Just(0.0099), Just(f64::MIN_POSITIVE)],
                any::<bool>(),
            )
        })
        .prop_map(
            |((s0, ds), (t0, dt), tmax, tmin, effs, inv, bad, tiny, keep_valid)| {
                let mut speeds = axis(s0, &ds);
                let mut torques = axis(t0, &dt);
                let (mut tmax, mut tmin, mut effs) = (tmax, tmin, effs);
                if !keep_valid {
                    for (list, idx, x) in bad {
                        match list {
                            0 => set(&mut speeds, idx, x),
                            1 => set(&mut torques, idx, x),
                            2 => set(&mut tmax, idx, x),
                            3 => set(&mut tmin, idx, x),
                            _ => {
                                let row = idx % effs.len();
                                let col = idx % effs[row].len();
                                effs[row][col] = if idx % 2 == 0 { tiny } else { x };
                            }
                        }
                    }
                }
                format!(
                    "format = \"hevco-motor-map-v1\"\nname = \"random\"\nincludes_inverter = {inv}\n\
             speed_rad_s = {}\ntorque_nm = {}\nmax_torque_nm = {}\nmax_gen_torque_nm = {}\n\
             efficiency = [{}]\n",
                    toml_list(&speeds),
                    toml_list(&torques),
                    toml_list(&tmax),
                    toml_list(&tmin),
                    effs.iter().map(|r| toml_list(r)).collect::<Vec<_>>().join(", "),
                )
            },
        )
}

/// A float as TOML writes it (`nan`, `inf`, `-inf`, and always a decimal point or exponent).
fn toml_num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

fn toml_list(xs: &[f64]) -> String {
    format!(
        "[{}]",
        xs.iter().map(|x| toml_num(*x)).collect::<Vec<_>>().join(", ")
    )
}

const SPEEDS: [f64; 5] = [0.0, 60.0, 250.0, 600.0, 5000.0];
const TORQUES: [f64; 5] = [-300.0, -10.0, 0.0, 30.0, 400.0];

fn check_maps(text: &str) -> Result<(), TestCaseError> {
    match engine_map_from_toml(text, "fuzz.toml") {
        Ok(map) => {
            if let Ok(engine) = Engine::new(Arc::new(map), 50.0) {
                for w in SPEEDS {
                    let t_max = engine.max_torque_nm(w);
                    prop_assert!(t_max.is_finite(), "max torque at {w} rad/s = {t_max}");
                    for t in TORQUES.into_iter().chain([t_max]) {
                        let fuel = engine.fuel_rate_g_s(w, t);
                        prop_assert!(
                            fuel.is_finite(),
                            "fuel rate at {w} rad/s, {t} N·m = {fuel}\n{text}"
                        );
                    }
                }
            }
        }
        Err(err) => assert_one_line_error(&err.to_string(), "fuzz.toml")?,
    }
    match motor_map_from_toml(text, "fuzz.toml") {
        Ok(map) => {
            if let Ok(motor) = Motor::new(Arc::new(map), 50.0) {
                for w in SPEEDS {
                    let (t_max, t_min) = (motor.max_torque_nm(w), motor.max_gen_torque_nm(w));
                    prop_assert!(t_max.is_finite() && t_min.is_finite());
                    for t in TORQUES.into_iter().chain([t_max, t_min]) {
                        let p = motor.elec_power_w(w, t);
                        prop_assert!(
                            p.is_finite(),
                            "electrical power at {w} rad/s, {t} N·m = {p}\n{text}"
                        );
                    }
                }
            }
        }
        Err(err) => assert_one_line_error(&err.to_string(), "fuzz.toml")?,
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn cycle_parser_never_panics_on_bytes(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        check_cycle(&bytes)?;
    }

    #[test]
    fn cycle_parser_never_panics_on_header_like_text(
        text in "(\u{feff})?(time_s|speed_mps|speed_kmh|grade|grade_pct|x|\"a\nb\")(,(time_s|speed_mps|grade_pct|\"q\"))*\r?\n([-0-9.eEinfNa\",]{0,12}\r?\n){0,6}"
    ) {
        check_cycle(text.as_bytes())?;
    }

    #[test]
    fn structured_cycles_simulate_finite_or_fail_cleanly(text in structured_csv()) {
        check_cycle(text.as_bytes())?;
    }

    #[test]
    fn map_loaders_never_panic_on_text(text in "\\PC{0,200}") {
        check_maps(&text)?;
    }

    #[test]
    fn map_loaders_never_panic_on_toml_like_text(
        text in "(format = (\"hevco-(engine|motor)-map-v1\"|\"hevco-[a-z\\\\]{0,6}\"|'''[a-z\n]{0,6}'''|\\[1\\])\n)?([a-zA-Z_]{1,12} = (\\[[-0-9., einfa\\[\\]]{0,20}\\]|[-0-9.e]{1,6}|\"[a-z]{0,5}\"|true)\n){0,8}"
    ) {
        check_maps(&text)?;
    }

    #[test]
    fn structured_engine_maps_evaluate_finite_or_fail_cleanly(text in engine_text()) {
        check_maps(&text)?;
    }

    #[test]
    fn structured_motor_maps_evaluate_finite_or_fail_cleanly(text in motor_text()) {
        check_maps(&text)?;
    }
}

/// The structured generators are worth their name only if many of their cases get past the parser, to
/// the simulation and the map evaluations.
#[test]
fn structured_generators_reach_the_accepted_path() {
    let mut runner = TestRunner::deterministic();
    let mut sample = |strategy: &dyn Fn(&mut TestRunner) -> String, accept: &dyn Fn(&str) -> bool| {
        (0..200).filter(|_| accept(&strategy(&mut runner))).count()
    };
    let csv_ok = sample(
        &|r| structured_csv().new_tree(r).expect("a case").current(),
        &|t| DriveCycle::from_csv_reader(t.as_bytes(), SOURCE).is_ok(),
    );
    let engine_ok = sample(&|r| engine_text().new_tree(r).expect("a case").current(), &|t| {
        engine_map_from_toml(t, "fuzz.toml").is_ok()
    });
    let motor_ok = sample(&|r| motor_text().new_tree(r).expect("a case").current(), &|t| {
        motor_map_from_toml(t, "fuzz.toml").is_ok()
    });
    for (what, ok) in [
        ("cycles", csv_ok),
        ("engine maps", engine_ok),
        ("motor maps", motor_ok),
    ] {
        assert!((60..200).contains(&ok), "{ok} of 200 structured {what} accepted");
    }
}
