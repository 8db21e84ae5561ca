//! No panic through the public constructors (issue 23): 10 000 random cases each, with numbers that
//! include NaN, ±∞, zero, negative, tiny and huge values, of `DriveCycle::new` (then `WheelDemand::new`
//! and a run on it), `Axis::new`, `Table1::new`, `Table2::new` (then a lookup), `Cell::new`,
//! `Engine::new`, `Motor::new`, `Vehicle::new` (then a short run) and the `[ems]` parameters (a run
//! validates them). Each is either accepted or refused with an error; a panic fails the test.
//! Gear counts run from 0 to 20: a box with none or with more than 16 gears (`MAX_GEARS`) is refused.
//! Each test also states the share of its cases that were accepted (at least 5–20 %: a property that
//! only ever meets refusals would hold trivially); measured 19–47 %.
//!
//! About 6 s in release on the shared machine (`-- --nocapture` prints the shares).
//! `HEVCO_PROPTEST_CASES=N` changes the number of cases.

mod common;

use std::sync::OnceLock;

use hevco_sim::battery::{Cell, CellParams};
use hevco_sim::cycle::DriveCycle;
use hevco_sim::ems::{EmsParams, InitialConditions, RuleParams, SocWindow, Tau};
use hevco_sim::engine::Engine;
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::motor::Motor;
use hevco_sim::sim::{simulate_demand, SimOptions};
use hevco_sim::table::{Axis, Table1, Table2};
use hevco_sim::transmission::TransmissionParams;
use hevco_sim::vehicle::{BodyParams, Design, Vehicle, VehicleConfig, WheelDemand};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use std::sync::atomic::{AtomicUsize, Ordering};

fn cases() -> u32 {
    std::env::var("HEVCO_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000)
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Any number a caller could pass: mostly plausible magnitudes, often a special value.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..100.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(1e-300),
        1 => Just(1e300),
        1 => Just(-1e300),
    ]
}

/// A plausible value in `[lo, hi)` twelve times in thirteen, else any number: a case of many fields
/// is often valid as a whole (the accepted path), often broken in one field.
fn field(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![12 => lo..hi, 1 => number()]
}

fn numbers(max_len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(number(), 0..max_len)
}

/// An increasing axis of 0–6 points, sometimes broken by a random number.
fn axis_points() -> impl Strategy<Value = Vec<f64>> {
    (prop::collection::vec(0.01..10.0f64, 0..6), 0.0..1.0f64, number()).prop_map(|(steps, at, x)| {
        let mut t = 0.0;
        let mut out: Vec<f64> = steps
            .iter()
            .map(|d| {
                t += d;
                t
            })
            .collect();
        if !out.is_empty() && at < 0.3 {
            let k = (at * 10.0) as usize % out.len();
            out[k] = x;
        }
        out
    })
}

fn vehicle() -> &'static Vehicle {
    static V: OnceLock<Vehicle> = OnceLock::new();
    V.get_or_init(|| common::vehicle(Design::PAPER_BEFORE))
}

/// Runs `demand`; true when the run was accepted (its books then close to a finite residual).
fn run_ok_or_err(v: &Vehicle, ems: &EmsParams, demand: &WheelDemand) -> Result<bool, TestCaseError> {
    match simulate_demand(v, ems, demand, &SimOptions::default()) {
        Ok(r) => {
            prop_assert!(r.summary.energy_kwh.balance_residual.is_finite() || demand.steps.is_empty());
            Ok(true)
        }
        Err(_) => Ok(false),
    }
}

/// Runs `body` on `cases()` values of `strategy` (a panic fails the test) and checks that at least
/// `min_accepted_pct` % of them reached the accepted path (else the property would hold trivially).
fn check<S: Strategy>(
    what: &str,
    strategy: S,
    min_accepted_pct: f64,
    body: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) {
    let accepted = AtomicUsize::new(0);
    let mut runner = TestRunner::new(config());
    runner
        .run(&strategy, |case| {
            if body(case)? {
                accepted.fetch_add(1, Ordering::Relaxed);
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let pct = 100.0 * accepted.into_inner() as f64 / f64::from(cases());
    eprintln!("{what}: {pct:.1} % of the cases accepted");
    assert!(
        pct >= min_accepted_pct,
        "{what}: only {pct:.1} % of the cases accepted"
    );
}

fn short_demand(v: &Vehicle) -> WheelDemand {
    common::tiny_demand(
        v,
        &[(0.0, 0.0), (10.0, 20_000.0), (20.0, 60_000.0), (15.0, -40_000.0)],
    )
}

#[test]
fn drive_cycles_are_built_or_refused_and_run() {
    let speeds = prop::collection::vec(field(0.0, 30.0), 0..10);
    let strategy = (numbers(10), speeds, numbers(10), any::<bool>());
    check("cycles", strategy, 20.0, |(t, v, g, monotone)| {
        let t = if monotone {
            (0..v.len()).map(|i| i as f64).collect()
        } else {
            t
        };
        let g = if g.len() == v.len() || monotone {
            vec![0.0; v.len()]
        } else {
            g
        };
        match DriveCycle::new("prop", t, v, g) {
            Ok(cycle) => {
                let demand = WheelDemand::new(&vehicle().config.body, &cycle);
                run_ok_or_err(vehicle(), &EmsParams::default(), &demand)
            }
            Err(_) => Ok(false),
        }
    });
}

#[test]
fn tables_are_built_or_refused_and_looked_up() {
    let strategy = (axis_points(), axis_points(), numbers(40), number(), number());
    check("tables", strategy, 5.0, |(x, y, values, qx, qy)| {
        let _ = Axis::new(x.clone(), "x");
        let v1: Vec<f64> = values.iter().copied().take(x.len()).collect();
        let mut ok = false;
        if let Ok(t) = Table1::new(x.clone(), v1, "t1") {
            let _ = t.eval(qx);
            ok = true;
        }
        if let Ok(t) = Table2::new(x, y, values, "t2") {
            let _ = t.eval(qx, qy);
            ok = true;
        }
        Ok(ok)
    });
}

#[test]
fn cells_engines_and_motors_are_built_or_refused() {
    let strategy = (
        (number(), number(), number(), number(), number()),
        axis_points(),
        numbers(7),
        number(),
    );
    check(
        "cells, engines, motors",
        strategy,
        5.0,
        |((cap, vnom, imax, vmin, vmax), soc, ocv, kw)| {
            let d = CellParams::default();
            let n = soc.len();
            let params = CellParams {
                capacity_ah: cap,
                nominal_voltage_v: vnom,
                max_discharge_current_a: imax,
                min_voltage_v: vmin,
                max_voltage_v: vmax,
                soc,
                ocv_v: if ocv.len() == n {
                    ocv
                } else {
                    d.ocv_v.iter().copied().cycle().take(n).collect()
                },
                ..d.clone()
            };
            let cell = Cell::new(&params).is_ok();
            let engine = Engine::new(default_engine_map(), kw).is_ok();
            let motor = Motor::new(default_motor_map(), kw).is_ok();
            Ok(cell || engine || motor)
        },
    );
}

#[test]
fn vehicles_are_built_or_refused_and_run() {
    let gears = prop::collection::vec(field(0.5, 5.0), 0..=20).prop_map(|mut g| {
        g.sort_by(|a, b| b.total_cmp(a));
        g
    });
    let strategy = (
        (
            field(800.0, 2500.0),
            field(0.2, 0.5),
            field(0.25, 0.4),
            field(-3.0, 3.0),
        ),
        (gears, field(2.0, 5.0), field(0.8, 1.0)),
        (field(20.0, 150.0), field(3.0, 20.0), field(20.0, 150.0)),
    );
    check(
        "vehicles",
        strategy,
        20.0,
        |((mass, cd, radius, slope), (gears, fd, eta), (ice, batt, em))| {
            let d = VehicleConfig::default();
            let config = VehicleConfig {
                body: BodyParams {
                    mass_kg: mass,
                    drag_coefficient: cd,
                    wheel_radius_m: radius,
                    road_slope_deg: slope,
                    ..d.body.clone()
                },
                transmission: TransmissionParams {
                    gear_ratios: gears,
                    final_drive_ratio: fd,
                    gearbox_efficiency: eta,
                    ..d.transmission.clone()
                },
                ..d
            };
            let design = Design {
                ice_kw: ice,
                batt_kwh: batt,
                em_kw: em,
            };
            match Vehicle::new(&config, default_engine_map(), default_motor_map(), design) {
                Ok(v) => run_ok_or_err(&v, &EmsParams::default(), &short_demand(&v)),
                Err(_) => Ok(false),
            }
        },
    );
}

#[test]
fn ems_parameters_are_run_or_refused() {
    let strategy = (
        (
            field(1.0, 1000.0),
            field(0.0, 0.6),
            field(0.3, 1.0),
            field(0.0, 0.3),
            field(0.3, 1.0),
        ),
        (
            field(0.6, 0.79),
            field(0.8, 0.9),
            field(0.0, 2.0),
            field(0.0, 0.5),
        ),
        (field(0.7, 0.85), field(0.7, 0.76), field(0.84, 0.9)),
    );
    check(
        "[ems] parameters",
        strategy,
        20.0,
        |((tau, on, off, floor, cap), (trigger, target, c_rate, brake), (soc0, lo, hi))| {
            let ems = EmsParams {
                rules: RuleParams {
                    tau: Tau::from_s(tau),
                    engine_on_fraction: on,
                    engine_off_ratio: off,
                    engine_min_load_fraction: floor,
                    engine_max_load_fraction: cap,
                    charge_trigger_soc: trigger,
                    soc_target: target,
                    charge_c_rate: c_rate,
                    brake_charge_fraction: brake,
                    ..RuleParams::default()
                },
                initial: InitialConditions { soc: soc0 },
                window: SocWindow {
                    soc_min: lo,
                    soc_max: hi,
                },
                ..EmsParams::default()
            };
            let v = vehicle();
            run_ok_or_err(v, &ems, &short_demand(v))
        },
    );
}
