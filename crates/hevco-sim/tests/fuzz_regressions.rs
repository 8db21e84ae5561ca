//! Inputs found by the fuzz targets (`fuzz/`) and the structured proptests, kept as regression tests.

use std::sync::Arc;

use hevco_sim::cycle::DriveCycle;
use hevco_sim::maps::{engine_map_from_toml, motor_map_from_toml};
use hevco_sim::motor::Motor;

fn cycle_err(text: &str) -> String {
    DriveCycle::from_csv_reader(text.as_bytes(), "fuzz.csv")
        .expect_err("the input is invalid")
        .to_string()
}

fn assert_one_short_line(msg: &str) {
    assert!(
        !msg.contains('\n') && !msg.contains('\r'),
        "not one line: {msg:?}"
    );
    assert!(msg.chars().count() < 400, "too long: {msg}");
}

/// `cycle_csv` crash-5e0b218e (minimised): a quoted cell may hold a line break, and the message echoed
/// it, so the "one line" error became several (the fuzzer's cell held a whole cycle: 8 KB of message).
#[test]
fn quoted_cell_with_line_break_gives_one_line() {
    let err = cycle_err("time_s,speed_mps\n0,0\n1,\"1\n2\"\n");
    assert_one_short_line(&err);
    assert_eq!(
        err,
        "fuzz.csv, line 3, column speed_mps: got `1\\n2`; allowed: a number"
    );
}

/// The same through the header: a quoted column name with a line break.
#[test]
fn quoted_header_with_line_break_gives_one_line() {
    let err = cycle_err("time_s,\"speed\nmps\"\n0,0\n1,1\n");
    assert_one_short_line(&err);
    assert!(
        err.starts_with("fuzz.csv, line 1: got no speed column (ignored: `speed\\nmps` (column 2))"),
        "{err}"
    );
}

/// A long cell is cut to 40 characters in the message.
#[test]
fn long_cell_is_cut_in_the_message() {
    let long = "x".repeat(5000);
    let err = cycle_err(&format!("time_s,speed_mps\n0,0\n1,{long}\n"));
    assert_one_short_line(&err);
    assert!(err.contains(&format!("`{}…`", "x".repeat(40))), "{err}");
}

/// Structured proptest (`parsers_proptest.rs`), shrunk: a tiny axis value printed as 300 digits.
#[test]
fn tiny_axis_values_print_in_exponent_form() {
    let text = "format = \"hevco-engine-map-v1\"\nname = \"random\"\nidle_speed_rad_s = 120.7\n\
                speed_rad_s = [2e-299, 2e-299]\ntorque_nm = [0.0, 1.0]\nmax_torque_nm = [1.0, 1.0]\n\
                fuel_rate_g_per_s = [[0.0, 0.0], [0.0, 0.0]]\n";
    let err = engine_map_from_toml(text, "fuzz.toml").unwrap_err().to_string();
    assert_one_short_line(&err);
    assert_eq!(
        err,
        "fuzz.toml, key `speed_rad_s[1]`: got 2e-299; allowed: strictly increasing breakpoints \
         (greater than speed_rad_s[0] = 2e-299)"
    );
}

/// Structured proptest, shrunk: an efficiency of 1e-300 was accepted (it is in (0, 1]); bilinear
/// interpolation `z0 + f·(z1 − z0)` at f = 1 rounds it to exactly 0 (0.01 + (1e-300 − 0.01) = 0), and the
/// motor's electrical power P/η became 0/0 = NaN at standstill (and 7.5e303 W at 1 rad/s).
#[test]
fn tiny_motor_efficiency_is_refused() {
    let text = "format = \"hevco-motor-map-v1\"\nname = \"random\"\nincludes_inverter = false\n\
                speed_rad_s = [5.5626846462680035e-307, 2.5e301]\n\
                torque_nm = [-200.0, 46.07982339796919, 94.88601539936631]\n\
                max_torque_nm = [2.2250738585072014e-307, 384.2175665384151]\n\
                max_gen_torque_nm = [-13.78949163500051, -250.0604115882028]\n\
                efficiency = [[0.01, 0.01, 1e-300], [0.01, 0.01, 0.01]]\n";
    let err = motor_map_from_toml(text, "fuzz.toml").unwrap_err().to_string();
    assert_one_short_line(&err);
    assert!(err.starts_with("fuzz.toml, key `"), "{err}");
    // With a sane speed axis the efficiency itself is what is refused.
    let text = text
        .replace("[5.5626846462680035e-307, 2.5e301]", "[0.0, 1000.0]")
        .replace("2.2250738585072014e-307", "200.0");
    let err = motor_map_from_toml(&text, "fuzz.toml").unwrap_err().to_string();
    assert_eq!(
        err,
        "fuzz.toml, key `efficiency[0][2]`: got 1e-300; allowed: an efficiency of at least 0.01"
    );
    // At the floor the electrical power stays finite everywhere, standstill included.
    let ok = text.replace("1e-300", "0.01");
    let motor = Motor::new(Arc::new(motor_map_from_toml(&ok, "fuzz.toml").unwrap()), 50.0).unwrap();
    for w in [0.0, 1.0, 500.0, 1000.0] {
        for t in [-300.0, 0.0, 30.0, 300.0] {
            assert!(motor.elec_power_w(w, t).is_finite(), "{w} rad/s, {t} N·m");
        }
    }
}

/// A limit curve of (almost) no power: the sizing scale 50 kW / rated power overflowed, and every
/// scaled torque and fuel rate with it (rated power 1e-300·1e-300 = 0 W gives a scale of inf and NaN).
#[test]
fn map_of_no_power_is_refused() {
    let text = "format = \"hevco-engine-map-v1\"\nname = \"none\"\nidle_speed_rad_s = 1e-201\n\
                speed_rad_s = [1e-200, 1e-160]\ntorque_nm = [0.0, 1.0]\nmax_torque_nm = [1e-200, 1e-200]\n\
                fuel_rate_g_per_s = [[0.1, 0.2], [0.3, 0.4]]\n";
    let err = engine_map_from_toml(text, "fuzz.toml").unwrap_err().to_string();
    assert_eq!(
        err,
        "fuzz.toml, key `max_torque_nm`: got a rated power (largest ω·T) of 0 W; allowed: a limit curve \
         reaching at least 1 W"
    );
}

/// Fuel rates near f64::MAX are finite, yet scaled to a bigger engine they overflow to inf.
#[test]
fn absurd_fuel_rates_and_axes_are_refused() {
    let base = "format = \"hevco-engine-map-v1\"\nname = \"big\"\nidle_speed_rad_s = 100.0\n\
                speed_rad_s = [100.0, 600.0]\ntorque_nm = [0.0, 100.0]\nmax_torque_nm = [80.0, 70.0]\n\
                fuel_rate_g_per_s = [[0.2, 1.5], [1.0, 6.0]]\n";
    assert!(engine_map_from_toml(base, "fuzz.toml").is_ok());
    let err = engine_map_from_toml(&base.replace("6.0]]", "1.7e308]]"), "fuzz.toml")
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "fuzz.toml, key `fuel_rate_g_per_s[1][1]`: got 1.7e308; allowed: fuel rates ≤ 1e5 g/s"
    );
    let err = engine_map_from_toml(&base.replace("[100.0, 600.0]", "[100.0, 6e300]"), "fuzz.toml")
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "fuzz.toml, key `speed_rad_s[1]`: got 6e300; allowed: values within ±1e6 (rad/s, rpm or N·m)"
    );
}

/// `map_toml` crash-225e01ac (minimised): a `format` string holding an escaped line break was echoed
/// by TOML's display, as a multi-line string, so the error spanned three lines.
#[test]
fn format_with_line_break_gives_one_line() {
    let text = "format = \"hevco-\\ngine-map-v1\"\nname = \"demo\"\n";
    for err in [
        engine_map_from_toml(text, "fuzz.toml").unwrap_err().to_string(),
        motor_map_from_toml(text, "fuzz.toml").unwrap_err().to_string(),
    ] {
        assert_one_short_line(&err);
        assert!(
            err.starts_with("fuzz.toml, key `format`: got \"hevco-\\ngine-map-v1\"; allowed: \""),
            "{err}"
        );
    }
    // A format that is not a string is shown as TOML writes it.
    let err = engine_map_from_toml("format = [1, 2]\n", "fuzz.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("fuzz.toml, key `format`: got [1, 2]; allowed:"),
        "{err}"
    );
}

/// Maps built in code get the same floors as map files: no efficiency below 0.01 (interpolation towards
/// a denormal rounds to 0 and divides by it), no full-load curve of under 1 W.
#[test]
fn maps_built_in_code_refuse_denormal_efficiencies_and_zero_power() {
    use hevco_sim::engine::EngineMap;
    use hevco_sim::motor::MotorMap;
    use hevco_sim::table::{Table1, Table2};
    let eff = Table2::new(
        vec![0.0, 1000.0],
        vec![-200.0, 200.0],
        vec![0.9, 1e-300, 0.9, 0.9],
        "eff",
    )
    .unwrap();
    let tmax = Table1::new(vec![0.0, 1000.0], vec![200.0, 75.0], "tmax").unwrap();
    let tmin = Table1::new(vec![0.0, 1000.0], vec![-200.0, -75.0], "tmin").unwrap();
    let err = MotorMap::new("m", eff, tmax, tmin, false)
        .unwrap_err()
        .to_string();
    assert!(err.contains("[0.01, 1]") && err.contains("1e-300"), "{err}");
    let fuel = Table2::new(vec![100.0, 600.0], vec![0.0, 1e-6], vec![0.1; 4], "fuel").unwrap();
    let wot = Table1::new(vec![100.0, 600.0], vec![1e-9, 1e-9], "wot").unwrap();
    let err = EngineMap::new("e", fuel, wot, 100.0, 749.0, 42_600.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("at least 1 W"), "{err}");
}
