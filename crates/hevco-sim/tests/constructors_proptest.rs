//! No panic through the public constructors (issue 23): 10 000 random cases each, with numbers that
//! include NaN, ±∞, zero, negative, tiny and huge values, of `DriveCycle::new` (then `WheelDemand::new`
//! and a run on it), `Axis::new`, `Table1::new`, `Table2::new` (then a lookup), `Cell::new`,
//! `Engine::new`, `Motor::new`, `Vehicle::new` (then a short run) and the `[ems]` parameters (a run
//! validates them). Each is either accepted or refused with an error; a panic fails the test.
//! Gear counts stay within 16: more gears is another change's (`Vehicle` with more than 16 gears).
//!
//! About 3 s in release. `HEVCO_PROPTEST_CASES=N` changes the number of cases.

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

fn run_ok_or_err(v: &Vehicle, ems: &EmsParams, demand: &WheelDemand) -> Result<(), TestCaseError> {
    if let Ok(r) = simulate_demand(v, ems, demand, &SimOptions::default()) {
        prop_assert!(r.summary.energy_kwh.balance_residual.is_finite() || demand.steps.is_empty());
    }
    Ok(())
}

fn short_demand(v: &Vehicle) -> WheelDemand {
    common::tiny_demand(
        v,
        &[(0.0, 0.0), (10.0, 20_000.0), (20.0, 60_000.0), (15.0, -40_000.0)],
    )
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn drive_cycles_are_built_or_refused_and_run(
        t in numbers(10), v in numbers(10), g in numbers(10), monotone in any::<bool>()
    ) {
        let t = if monotone { (0..v.len()).map(|i| i as f64).collect() } else { t };
        let g = if g.len() == v.len() || monotone { vec![0.0; v.len()] } else { g };
        if let Ok(cycle) = DriveCycle::new("prop", t, v, g) {
            let demand = WheelDemand::new(&vehicle().config.body, &cycle);
            run_ok_or_err(vehicle(), &EmsParams::default(), &demand)?;
        }
    }

    #[test]
    fn tables_are_built_or_refused_and_looked_up(
        x in axis_points(), y in axis_points(), values in numbers(40), qx in number(), qy in number()
    ) {
        let _ = Axis::new(x.clone(), "x");
        let v1: Vec<f64> = values.iter().copied().take(x.len()).collect();
        if let Ok(t) = Table1::new(x.clone(), v1, "t1") {
            let _ = t.eval(qx);
        }
        if let Ok(t) = Table2::new(x, y, values, "t2") {
            let _ = t.eval(qx, qy);
        }
    }

    #[test]
    fn cells_engines_and_motors_are_built_or_refused(
        cap in number(), vnom in number(), imax in number(), vmin in number(), vmax in number(),
        soc in axis_points(), ocv in numbers(7), kw in number()
    ) {
        let d = CellParams::default();
        let n = soc.len();
        let params = CellParams {
            capacity_ah: cap,
            nominal_voltage_v: vnom,
            max_discharge_current_a: imax,
            min_voltage_v: vmin,
            max_voltage_v: vmax,
            soc,
            ocv_v: if ocv.len() == n { ocv } else { d.ocv_v.iter().copied().cycle().take(n).collect() },
            ..d.clone()
        };
        let _ = Cell::new(&params);
        let _ = Engine::new(default_engine_map(), kw);
        let _ = Motor::new(default_motor_map(), kw);
    }

    #[test]
    fn vehicles_are_built_or_refused_and_run(
        mass in number(), cd in number(), radius in number(), slope in number(),
        gears in prop::collection::vec(number(), 0..=16), fd in number(), eta in number(),
        ice in number(), batt in number(), em in number()
    ) {
        let d = VehicleConfig::default();
        let config = VehicleConfig {
            body: BodyParams { mass_kg: mass, drag_coefficient: cd, wheel_radius_m: radius, road_slope_deg: slope, ..d.body.clone() },
            transmission: TransmissionParams { gear_ratios: gears, final_drive_ratio: fd, gearbox_efficiency: eta, ..d.transmission.clone() },
            ..d
        };
        let design = Design { ice_kw: ice, batt_kwh: batt, em_kw: em };
        if let Ok(v) = Vehicle::new(&config, default_engine_map(), default_motor_map(), design) {
            run_ok_or_err(&v, &EmsParams::default(), &short_demand(&v))?;
        }
    }

    #[test]
    fn ems_parameters_are_run_or_refused(
        tau in number(), on in number(), off in number(), floor in number(), cap in number(),
        trigger in number(), target in number(), c_rate in number(), soc0 in number(),
        lo in number(), hi in number(), brake in number()
    ) {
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
            window: SocWindow { soc_min: lo, soc_max: hi },
            ..EmsParams::default()
        };
        let v = vehicle();
        run_ok_or_err(v, &ems, &short_demand(v))?;
    }
}
