//! The shared candidates of the ECMS and the DP (`control/candidates.rs`), the ECMS's choice among
//! them (`control/ecms.rs`) and the DP's grid (`control/dp.rs`), through the public API, each against
//! a statement of the module docs worked out here (issue 15: the cargo-mutants survivors of those
//! files, and of `step.rs`).
//!
//! * **The motor's torque limits move power to and from the engine** (`candidates.rs`): when the
//!   motor cannot take its share of a candidate, the engine takes over (traction beyond the motor's
//!   motoring torque) or gives less (a charge beyond its generating torque). Reached only when the
//!   engine is much stronger than the motor: a 60 kW engine with a 20 kW motor, and two control
//!   points, so that the candidate set is {electric, engine alone, full engine} and the clipped
//!   candidates are the only ones that use the motor at its limit.
//! * **Strictly feasible first** (`ecms.rs`): a candidate that charges beyond the pack's limit is
//!   infeasible while another is feasible; the relaxed pass (clamped, excess penalised per pack W)
//!   runs only when none is, and then the least refused power wins.
//! * **The motoring limit leaves the auxiliaries their share** (`step.rs`): the motor never draws the
//!   pack beyond its current limit.
//! * **The DP's grid** (`dp.rs`): 201 points over `[SoC_min − ε + 0.05 %, SoC_max + ε − 0.05 %]`, the
//!   boundary lines inside it; a stop drains the auxiliaries from the pack, which the DP's model
//!   (and so its predicted fuel) includes.

mod common;

use common::{full_load_wheel_power_w, tiny_demand};
use hevco_sim::dp::{dp_optimal, DpParams, SOC_GRID_GUARD};
use hevco_sim::ecms::EcmsParams;
use hevco_sim::ems::EmsParams;
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::sim::{simulate_with, ControllerSpec, SimOptions, SimResult, Trace};
use hevco_sim::vehicle::{Design, Vehicle, VehicleConfig, WheelDemand};

/// The engine much stronger than the motor: 60 kW engine, 9 kWh, 20 kW motor.
fn engine_heavy() -> Vehicle {
    common::vehicle(Design {
        ice_kw: 60.0,
        em_kw: 20.0,
        batt_kwh: 9.0,
    })
}

/// `n` steps of 1 s at `speed_mps` with wheel power `pwr_wheel_w`.
fn cruise(vehicle: &Vehicle, speed_mps: f64, pwr_wheel_w: f64, n: usize) -> WheelDemand {
    tiny_demand(vehicle, &vec![(speed_mps, pwr_wheel_w); n])
}

fn traced() -> SimOptions {
    SimOptions {
        record_trace: true,
        ..Default::default()
    }
}

fn trace(run: &SimResult) -> &Trace {
    run.trace.as_ref().expect("trace recorded")
}

/// One ECMS run with a fixed equivalence factor `s`, constant (no SoC correction), and two control
/// points: the candidates are electric (0), the engine alone (the demand) and the engine's full load.
fn ecms_two_points(vehicle: &Vehicle, s: f64, unmet_penalty: f64, demand: &WheelDemand) -> SimResult {
    let ecms = EcmsParams {
        s: Some(s),
        n_candidates: 2,
        soc_correction: 0.0,
        unmet_penalty,
        ..Default::default()
    };
    simulate_with(
        vehicle,
        &ControllerSpec::Ecms {
            ecms,
            ems: EmsParams::default(),
        },
        demand,
        &traced(),
    )
    .expect("valid run")
}

/// The motor's torque limits at the wheel for wheel speed `w_wheel`, W: generating `T_gen·ω·η_red`
/// (≤ 0) and motoring `T_max·ω/η_red`, with `ω = ω_wheel·G_r` (the β convention at the reduction:
/// the wheel receives `η_red` of the shaft power when motoring; the shaft receives `η_red` of the
/// wheel power when generating, so the wheel gives `shaft / η_red`).
fn motor_wheel_limits_w(vehicle: &Vehicle, w_wheel: f64) -> (f64, f64) {
    let tx = &vehicle.config.transmission;
    let w_em = w_wheel * tx.motor_reduction_ratio;
    let eta = tx.motor_reduction_efficiency;
    let pwr_gen_w = vehicle.motor.max_gen_torque_nm(w_em) * w_em / eta;
    let pwr_mot_w = vehicle.motor.max_torque_nm(w_em) * w_em * eta;
    (pwr_gen_w, pwr_mot_w)
}

/// Relative closeness for powers that go through the same chain of stages twice (a few ulps of
/// rounding in the β conversions).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Every one of the `n` steps: the motor at `pwr_em_w` (its `limit` at the wheel), the engine at the
/// demand less that.
fn assert_motor_at_limit_engine_the_rest(t: &Trace, n: usize, pwr_dem_w: f64, pwr_em_w: f64, limit: &str) {
    for k in 0..n {
        assert!(
            close(t.pwr_em_w[k], pwr_em_w),
            "step {k}: motor {} W, {limit} at the wheel {pwr_em_w} W",
            t.pwr_em_w[k]
        );
        assert!(
            close(t.pwr_ice_w[k], pwr_dem_w - pwr_em_w),
            "step {k}: engine {} W, demand − motor = {} W",
            t.pwr_ice_w[k],
            pwr_dem_w - pwr_em_w
        );
    }
}

#[test]
fn a_cheap_battery_gives_the_motor_its_full_torque_and_the_engine_the_rest() {
    // 40 kW at 20 m/s: twice what the 20 kW motor can give. With the battery almost free (s = 0.5),
    // the electric candidate is the cheapest; the motor cannot carry it alone, so the engine takes
    // what the motor's torque leaves: P_ice = P_dem − P_em,max.
    let vehicle = engine_heavy();
    let (speed, pwr_dem) = (20.0, 40_000.0);
    let w_wheel = speed / vehicle.config.body.wheel_radius_m;
    let (_, pwr_em_max) = motor_wheel_limits_w(&vehicle, w_wheel);
    assert!(
        pwr_em_max > 5_000.0 && pwr_em_max < pwr_dem - 5_000.0,
        "the motor's limit {pwr_em_max} W should bind well inside the demand"
    );
    let demand = cruise(&vehicle, speed, pwr_dem, 5);
    let run = ecms_two_points(&vehicle, 0.5, 100.0, &demand);
    let t = trace(&run);
    assert_motor_at_limit_engine_the_rest(t, demand.steps.len(), pwr_dem, pwr_em_max, "its torque limit");
    assert_eq!(run.summary.constraints.power_demand_met.unmet_steps, 0);
}

#[test]
fn a_dear_battery_charges_at_the_motors_generating_torque_and_no_more() {
    // 10 kW at 25 m/s, the engine's full load about 50 kW above it: the full-engine candidate would
    // charge far beyond the 20 kW motor's generating torque, so the engine gives less: the demand
    // plus what the motor can absorb, P_ice = P_dem − P_em,min. With the battery dear (s = 10) that
    // charging candidate is the cheapest: each step the motor generates at its torque limit.
    let vehicle = engine_heavy();
    let (speed, pwr_dem) = (25.0, 10_000.0);
    let w_wheel = speed / vehicle.config.body.wheel_radius_m;
    let (pwr_em_min, _) = motor_wheel_limits_w(&vehicle, w_wheel);
    let demand = cruise(&vehicle, speed, pwr_dem, 5);
    let run = ecms_two_points(&vehicle, 10.0, 100.0, &demand);
    let t = trace(&run);
    assert_motor_at_limit_engine_the_rest(
        t,
        demand.steps.len(),
        pwr_dem,
        pwr_em_min,
        "its generating torque limit",
    );
    // The engine's full load at this speed is well above what the motor lets it give: the clipping
    // is what decided.
    let pwr_ice_max = full_load_wheel_power_w(&vehicle, w_wheel);
    assert!(
        pwr_ice_max > pwr_dem - pwr_em_min + 10_000.0,
        "full load {pwr_ice_max} W, demand + generating limit {} W",
        pwr_dem - pwr_em_min
    );
    assert!(run.summary.soc_final > run.summary.soc_initial);
}

#[test]
fn a_charge_beyond_the_pack_limit_is_refused_while_another_candidate_is_feasible() {
    // A 97 kW motor (its torque does not bind here) on a 3 kWh pack: the full-engine candidate at
    // 10 kW of demand charges beyond the pack's charging limit (the hard C-rate limit, 3 C of 14 Ah
    // at ~3.7 V: ≈ 9 kW for 60 cells). The electric and engine-alone candidates are feasible, so
    // the full-engine one is out, however cheap its clamped charge would look to a dear battery
    // (s = 30) with a negligible penalty on the refused excess. Of the feasible ones the engine
    // alone is the cheaper (the electric one spends s·P_chem): the engine gives exactly the demand.
    let vehicle = common::vehicle(Design {
        ice_kw: 84.0,
        em_kw: 97.0,
        batt_kwh: 3.0,
    });
    let (speed, pwr_dem) = (25.0, 10_000.0);
    let demand = cruise(&vehicle, speed, pwr_dem, 5);
    // The full-engine candidate is beyond the pack: prescribed, the engine is held below its full
    // load by the pack's charging limit (not by the motor's torque).
    let w_wheel = speed / vehicle.config.body.wheel_radius_m;
    let pwr_full = full_load_wheel_power_w(&vehicle, w_wheel);
    let (pwr_em_min, _) = motor_wheel_limits_w(&vehicle, w_wheel);
    assert!(
        pwr_dem - pwr_em_min > pwr_full,
        "the motor's torque alone would absorb the full load"
    );
    let full = vec![pwr_full; demand.steps.len()];
    let prescribed = simulate_with(
        &vehicle,
        &ControllerSpec::Prescribed {
            pwr_ice_w: &full,
            ems: EmsParams::default(),
        },
        &demand,
        &traced(),
    )
    .expect("valid run");
    let held = trace(&prescribed).pwr_ice_w[0];
    assert!(
        held < pwr_full - 10_000.0,
        "full load {pwr_full} W, held at {held} W by the pack"
    );
    let run = ecms_two_points(&vehicle, 30.0, 1e-6, &demand);
    let t = trace(&run);
    for k in 0..demand.steps.len() {
        assert_eq!(
            t.pwr_ice_w[k], pwr_dem,
            "step {k}: the engine alone should serve (motor {} W)",
            t.pwr_em_w[k]
        );
        assert_eq!(t.pwr_em_w[k], 0.0, "step {k}");
    }
}

#[test]
fn with_no_candidate_inside_the_pack_window_the_least_refused_power_wins() {
    // A pack that cannot even feed the 2 kW of auxiliaries (5 A of discharge current per cell, about
    // 1.1 kW for 60 cells) and a full engine that would overcharge it: no candidate is strictly
    // feasible, so each is clamped to the pack's window and its refused power (pack W) penalised at
    // 100 W of fuel power per W (module docs). The engine alone refuses least (the auxiliaries'
    // shortfall); the electric candidate refuses that plus the motor's 10 kW, the full engine tens
    // of kW of charge. So the engine gives exactly the demand, even with the battery dear (s = 30),
    // which would make the clamped charge of the full engine look cheapest without the penalty.
    let mut config = VehicleConfig::default();
    config.converters.aux_power_w = 2000.0;
    config.battery.max_discharge_current_a = 5.0;
    let vehicle = common::vehicle_with(
        &config,
        Design {
            ice_kw: 84.0,
            em_kw: 97.0,
            batt_kwh: 3.0,
        },
    );
    let pwr_dem = 10_000.0;
    let demand = cruise(&vehicle, 25.0, pwr_dem, 3);
    let run = ecms_two_points(&vehicle, 30.0, 100.0, &demand);
    let t = trace(&run);
    for k in 0..demand.steps.len() {
        assert_eq!(
            t.pwr_ice_w[k], pwr_dem,
            "step {k}: the engine alone should serve (motor {} W)",
            t.pwr_em_w[k]
        );
    }
}

#[test]
fn the_motor_never_draws_the_pack_beyond_its_current_limit_auxiliaries_included() {
    // Electric driving (engine prescribed off) at 60 kW on a 3 kWh pack with 2 kW of auxiliaries:
    // the pack's discharge current limit (100 A per cell) binds, and the motor may only take what
    // the limit leaves after the auxiliaries; the engine takes the rest. So the cell current never
    // exceeds 100 A: C-rate ≤ 100 A / 14 Ah (to the time loop's margin, which is below it).
    let mut config = VehicleConfig::default();
    config.converters.aux_power_w = 2000.0;
    let vehicle = common::vehicle_with(
        &config,
        Design {
            ice_kw: 84.0,
            em_kw: 97.0,
            batt_kwh: 3.0,
        },
    );
    let demand = cruise(&vehicle, 20.0, 60_000.0, 3);
    let zeros = vec![0.0; demand.steps.len()];
    let run = simulate_with(
        &vehicle,
        &ControllerSpec::Prescribed {
            pwr_ice_w: &zeros,
            ems: EmsParams::default(),
        },
        &demand,
        &traced(),
    )
    .expect("valid run");
    let cell = &vehicle.config.battery;
    let c_rate_limit = cell.max_discharge_current_a / cell.capacity_ah;
    let s = &run.summary;
    let t = trace(&run);
    assert!(
        t.pwr_ice_w.iter().all(|&p| p > 10_000.0),
        "the pack's limit should bind at every step, the engine taking the rest: {:?}",
        t.pwr_ice_w
    );
    assert!(
        s.c_rate_max <= c_rate_limit && s.c_rate_max > 0.98 * c_rate_limit,
        "C-rate {} against the limit {c_rate_limit}",
        s.c_rate_max
    );
}

#[test]
fn the_dp_grid_is_the_documented_window_and_holds_the_boundary_lines() {
    // 201 points from SoC_min − ε + 0.05 % to SoC_max + ε − 0.05 % (module docs: 71.05–88.95 %);
    // every boundary line inside it. On the NEDC the small design (30 kW, 3 kWh, 50 kW) can
    // discharge fast enough for the upper line to reach the top of the grid.
    let vehicle = common::vehicle(Design {
        ice_kw: 30.0,
        em_kw: 50.0,
        batt_kwh: 3.0,
    });
    // Under `bms`: 30/3/50 breaks eq. 23 under `paper` whatever the controller (`braking_rule.rs`).
    let ems = common::ems(20.0);
    let eps = SimOptions::default().limits.soc_window_eps;
    let (lo, hi) = (
        ems.window.soc_min - eps + SOC_GRID_GUARD,
        ems.window.soc_max + eps - SOC_GRID_GUARD,
    );
    assert!(
        (lo - 0.7105).abs() < 1e-12 && (hi - 0.8895).abs() < 1e-12,
        "{lo} {hi}"
    );
    let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    let run = dp_optimal(
        &vehicle,
        &DpParams::default(),
        &ems,
        &demand,
        &SimOptions::default(),
    )
    .expect("valid DP");
    let (g_lo, g_hi, n) = run.soc_grid;
    assert_eq!(n, 201);
    assert!(
        close(g_lo, lo) && close(g_hi, hi),
        "grid {g_lo}..{g_hi}, documented {lo}..{hi}"
    );
    for (k, (&l, &u)) in run.soc_lower.iter().zip(&run.soc_upper).enumerate() {
        assert!(
            g_lo <= l && l <= u && u <= g_hi,
            "boundary {k}: [{l}, {u}] outside the grid [{g_lo}, {g_hi}]"
        );
    }
    let top = run.soc_upper.iter().copied().fold(0.0, f64::max);
    assert_eq!(top, g_hi, "the upper line should reach the top of the grid");
    assert!(run.result.summary.constraints.all_ok());
}

#[test]
fn a_stop_drains_the_auxiliaries_and_the_dp_predicts_the_fuel_that_replaces_it() {
    // 1 kW of auxiliaries, 60 s standing, then 8 s of driving. The stop alone drains ≈ 60 kJ from a
    // 3 kWh pack (0.56 % SoC), more than the terminal window (±0.15 %): the driving must recharge
    // it, and the DP's predicted cost at SoC₀ (its own model, the polarisation voltage neglected, so
    // R_p is made negligible here) must contain that fuel. Measured on 5001 SoC points: see the
    // message; the tolerance is the one of `dp_exhaustive.rs` (0.2 %).
    let mut config = VehicleConfig::default();
    config.converters.aux_power_w = 1000.0;
    for r in &mut config.battery.r_p_ohm {
        *r = 1e-9;
    }
    let vehicle = Vehicle::new(
        &config,
        default_engine_map(),
        default_motor_map(),
        Design {
            ice_kw: 30.0,
            em_kw: 50.0,
            batt_kwh: 3.0,
        },
    )
    .expect("valid design");
    let mut profile = vec![(0.0, 0.0); 60];
    profile.extend([
        (8.0, 9_000.0),
        (10.0, 12_500.0),
        (12.0, 6_200.0),
        (13.0, 4_100.0),
        (14.0, 15_300.0),
        (14.0, 8_000.0),
        (14.0, 7_000.0),
        (14.0, 6_000.0),
    ]);
    let demand = tiny_demand(&vehicle, &profile);
    let dp = DpParams {
        n_soc: 5001,
        n_control: 11,
        ..Default::default()
    };
    let run = dp_optimal(&vehicle, &dp, &EmsParams::default(), &demand, &traced()).expect("valid DP");
    let s = &run.result.summary;
    // The stop's drain, from the run itself: the SoC after the 60 s.
    let soc_after_stop = trace(&run.result).soc[59];
    let drained = s.soc_initial - soc_after_stop;
    let fuel = s.fuel_g;
    let err = (run.predicted_fuel_g - fuel).abs() / fuel;
    println!(
        "stop drained {:.4} % SoC; DP fuel {fuel:.4} g, predicted {:.4} g ({:.3} %); SoC_f − SoC₀ {:.4} %",
        100.0 * drained,
        run.predicted_fuel_g,
        100.0 * err,
        100.0 * (s.soc_final - s.soc_initial)
    );
    assert!(
        drained > 0.004,
        "the stop should drain more than the window: {drained}"
    );
    assert!(s.constraints.all_ok());
    assert!(
        err < 2e-3,
        "predicted {} g vs simulated {fuel} g ({:.3} %)",
        run.predicted_fuel_g,
        100.0 * err
    );
}
