//! A controller written outside the crate, through the public API only: the thermostat of
//! `examples/thermostat/controller.rs` (compiled here as it is, so the test checks the example's
//! code) run by `hevco_sim::sim::simulate_controller`. Its rule (engine charging below `soc_on` until
//! `soc_off`, electric otherwise) is checked on hand-worked steps and on every step of the NEDC; its
//! books balance on every built-in cycle and both layouts; SoC stays where the rule keeps it.

mod common;
#[path = "../examples/thermostat/controller.rs"]
mod thermostat;

use hevco_sim::cycle::DriveCycle;
use hevco_sim::ems::{EmsParams, Mode};
use hevco_sim::layout::{Layout, PowertrainParams};
use hevco_sim::sim::{simulate_controller, SimOptions, SimResult, Trace};
use hevco_sim::vehicle::{Design, Vehicle, VehicleConfig, WheelDemand};
use thermostat::Thermostat;

const SOC_ON: f64 = 0.78;
const SOC_OFF: f64 = 0.80;
const PWR_CHARGE_W: f64 = 10e3;

fn traced() -> SimOptions {
    SimOptions {
        record_trace: true,
        ..Default::default()
    }
}

/// The thermostat's run of `vehicle` over the NEDC from SoC₀ `soc0`, and the controller after it.
fn run_nedc(vehicle: &Vehicle, soc0: f64) -> (WheelDemand, SimResult, Thermostat) {
    let demand = WheelDemand::new(&vehicle.config.body, &DriveCycle::nedc());
    let ems = EmsParams::default().with_soc_initial(soc0);
    let mut thermostat = Thermostat::new(SOC_ON, SOC_OFF, PWR_CHARGE_W);
    let run = simulate_controller(vehicle, &ems, &mut thermostat, &demand, &traced()).unwrap();
    (demand, run, thermostat)
}

/// The SoC at the start of each step, from the trace (SoC₀, then each step's end).
fn soc_at_starts(trace: &Trace) -> Vec<f64> {
    let soc0 = trace.start.expect("a start row").soc;
    std::iter::once(soc0)
        .chain(trace.soc.iter().copied())
        .take(trace.soc.len())
        .collect()
}

fn mode(trace: &Trace, k: usize) -> u8 {
    trace.mode[k]
}

#[test]
fn hand_checked_steps_follow_the_rule() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    // From SoC₀ = 0.76 < soc_on the hysteresis asks for charge from the first step. Step 13 of the
    // NEDC (3.1 m/s at its end, 4.25 kW demanded): the engine is asked for P_dem + 10 kW, which it
    // and the motor's generating limit at 2.6 m/s allow, so it delivers exactly that and the motor
    // takes the 10 kW back: engine traction + charging.
    let (demand, run, _) = run_nedc(&vehicle, 0.76);
    let trace = run.trace.as_ref().unwrap();
    let k = 13;
    let pwr_dem_w = demand.steps[k].pwr_wheel_w;
    assert!(pwr_dem_w > 4e3 && pwr_dem_w < 4.5e3, "{pwr_dem_w}");
    assert_eq!(trace.pwr_ice_w[k], pwr_dem_w + PWR_CHARGE_W);
    assert_eq!(trace.pwr_em_w[k], pwr_dem_w - trace.pwr_ice_w[k]);
    assert!((trace.pwr_em_w[k] + PWR_CHARGE_W).abs() < 1e-9);
    assert_eq!(mode(trace, k), Mode::EngineTractionCharging as u8);
    // Step 23, the first braking (−3.4 kW): the engine is asked for max(P_dem, 0) + 10 kW = 10 kW and
    // the motor regenerates both, no friction: hybrid charging.
    let k = 23;
    let pwr_dem_w = demand.steps[k].pwr_wheel_w;
    assert!(pwr_dem_w < -3e3, "{pwr_dem_w}");
    assert_eq!(trace.pwr_ice_w[k], PWR_CHARGE_W);
    assert!((trace.pwr_em_w[k] - (pwr_dem_w - PWR_CHARGE_W)).abs() < 1e-9);
    assert!(
        trace.pwr_friction_w[k].abs() < 1e-9,
        "{}",
        trace.pwr_friction_w[k]
    );
    assert_eq!(mode(trace, k), Mode::HybridCharging as u8);
    // From SoC₀ = 0.80 = soc_off the hysteresis is clear: the same step 13 is pure electric.
    let (_, run, _) = run_nedc(&vehicle, 0.80);
    let trace = run.trace.as_ref().unwrap();
    assert_eq!(trace.pwr_ice_w[13], 0.0);
    assert_eq!(trace.pwr_em_w[13], demand.steps[13].pwr_wheel_w);
    assert_eq!(mode(trace, 13), Mode::PureElectric as u8);
}

#[test]
fn every_nedc_step_follows_the_rule_and_soc_stays_in_its_band() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let (demand, run, thermostat) = run_nedc(&vehicle, 0.80);
    let trace = run.trace.as_ref().unwrap();
    // The hysteresis re-derived from the traced SoC at each step's start.
    let mut charging = false;
    let (mut charging_steps, mut phases) = (0, 0);
    for (k, soc) in soc_at_starts(trace).into_iter().enumerate() {
        let step = &demand.steps[k];
        let was = charging;
        if soc < SOC_ON {
            charging = true;
        } else if soc >= SOC_OFF {
            charging = false;
        }
        phases += usize::from(charging && !was);
        charging_steps += usize::from(charging);
        let (ice, em, m) = (trace.pwr_ice_w[k], trace.pwr_em_w[k], mode(trace, k));
        if step.spd_wheel_rad_s <= 0.0 {
            assert_eq!(m, Mode::Standstill as u8, "step {k}");
        } else if !charging {
            // Not charging: the 97 kW motor covers every NEDC demand alone, so the engine stays off.
            assert_eq!(ice, 0.0, "step {k}: not charging");
            let want = if step.pwr_wheel_w > 0.0 {
                Mode::PureElectric
            } else {
                Mode::RegenerativeBraking
            };
            assert_eq!(m, want as u8, "step {k}: {step:?} ice {ice} em {em} mode {m}");
        } else if step.pwr_wheel_w > 0.0 {
            // Charging in traction: the engine drives and charges by at most the charging power.
            assert!(
                ice > step.pwr_wheel_w && ice <= step.pwr_wheel_w + PWR_CHARGE_W,
                "step {k}: {ice}"
            );
            assert!(em < 0.0, "step {k}: {em}");
            assert_eq!(m, Mode::EngineTractionCharging as u8, "step {k}");
        } else {
            // Charging while braking: the engine gives at most the charging power.
            assert!(ice <= PWR_CHARGE_W, "step {k}: {ice}");
            // (≥ 0 to rounding: friction is P_ice + P_em − P_dem.)
            assert!(
                trace.pwr_friction_w[k] > -1e-9,
                "step {k}: {}",
                trace.pwr_friction_w[k]
            );
        }
    }
    // The controller's own record of its decisions agrees with the rule re-derived from the trace.
    assert_eq!(thermostat.charging_steps, charging_steps);
    // The band is exercised, not passed trivially: the SoC fell below soc_on and the engine brought
    // it back more than once (measured: 3 phases, 266 of 1180 steps, 4 engine starts).
    assert!(phases >= 2, "{phases} charging phases");
    let s = &run.summary;
    // Where the rule keeps the SoC: once below soc_on the engine charges from the next moving step,
    // so the SoC falls below soc_on by no more than a stop's auxiliaries and a step's drive
    // (measured: 0.7796). Above, the engine stops at soc_off; only regeneration goes further.
    assert!(s.soc_min < SOC_ON && s.soc_min > SOC_ON - 1e-3, "{}", s.soc_min);
    assert!(s.constraints.soc_window.ok, "{:?}", s.constraints.soc_window);
    assert!(s.engine_starts >= phases, "{} starts", s.engine_starts);
}

#[test]
fn books_balance_on_every_builtin_cycle_and_layout() {
    for layout in Layout::ALL {
        let config = VehicleConfig {
            powertrain: PowertrainParams { layout },
            ..VehicleConfig::default()
        };
        let vehicle = common::vehicle_with(&config, Design::PAPER_BEFORE);
        for builtin in hevco_sim::cycles::BUILTIN {
            let demand = WheelDemand::new(&vehicle.config.body, &builtin.cycle());
            let ems = EmsParams::default();
            let mut thermostat = Thermostat::new(SOC_ON, SOC_OFF, PWR_CHARGE_W);
            let run = simulate_controller(&vehicle, &ems, &mut thermostat, &demand, &traced()).unwrap();
            let books = &run.summary.energy_kwh;
            let scale = books.fuel + books.battery_out + books.battery_in;
            assert!(
                books.balance_residual.abs() < 1e-9 * scale,
                "{layout:?} {}: {books:?}",
                builtin.name
            );
            assert!(
                run.summary.fuel_g > 0.0,
                "{layout:?} {}: the engine charged",
                builtin.name
            );
            // Without the trace the run is the same to the bit (the loop is one per case).
            let mut again = Thermostat::new(SOC_ON, SOC_OFF, PWR_CHARGE_W);
            let plain =
                simulate_controller(&vehicle, &ems, &mut again, &demand, &SimOptions::default()).unwrap();
            assert_eq!(plain.summary, run.summary, "{layout:?} {}", builtin.name);
        }
    }
}

#[test]
fn bad_settings_are_an_error_not_a_panic() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let demand = WheelDemand::new(&vehicle.config.body, &DriveCycle::nedc());
    let ems = EmsParams::default().with_soc_initial(1.5);
    let mut thermostat = Thermostat::new(SOC_ON, SOC_OFF, PWR_CHARGE_W);
    let err = simulate_controller(&vehicle, &ems, &mut thermostat, &demand, &SimOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("1.5"), "{err}");
    assert_eq!(thermostat.charging_steps, 0, "nothing ran");
}
