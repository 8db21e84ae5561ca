//! `RulePolicy::decide` (`control/rules.rs`) rule by rule, on hand-built demands of a few 1 s steps
//! at constant speed, through the public time loop and its trace. τ = 1 ms makes the filter pass
//! the demand through (`α = 1 − exp(−1000)` rounds to 1), so every expected split is worked out in
//! the test from the rule's documentation: `P_on = engine_on_fraction · P_rated`, the hysteresis
//! `P_off = engine_off_ratio · P_on`, the load limits, the SoC ≥ SoC_max cap, the SoC hysteresis of
//! the charging (`paper`), the braking charge at speed, regeneration and standstill.

mod common;

use hevco_sim::ems::{EmsParams, Formulation, InitialConditions, Mode, RuleParams, Tau};
use hevco_sim::sim::{simulate_demand, SimOptions};
use hevco_sim::vehicle::{Design, Vehicle};

const DESIGN: Design = Design {
    ice_kw: 60.0,
    batt_kwh: 10.0,
    em_kw: 50.0,
};
/// Cruising speed of the traction steps, m/s (an engine gear is available, below the braking
/// charge's 22 m/s).
const CRUISE: f64 = 15.0;

fn vehicle() -> Vehicle {
    common::vehicle(DESIGN)
}

fn rated_w(v: &Vehicle) -> f64 {
    v.engine.rated_power_w()
}

/// The paper formulation with the filter passing the demand through and SoC₀ = `soc0`.
fn ems(rules: RuleParams, soc0: f64) -> EmsParams {
    EmsParams {
        rules: RuleParams {
            tau: Tau::from_s(1e-3),
            ..rules
        },
        initial: InitialConditions { soc: soc0 },
        ..EmsParams::default()
    }
}

struct Step {
    mode: Mode,
    ice_w: f64,
    em_w: f64,
    fric_w: f64,
    /// SoC at the end of the step.
    soc: f64,
}

fn run(v: &Vehicle, ems: &EmsParams, steps: &[(f64, f64)]) -> Vec<Step> {
    let demand = common::tiny_demand(v, steps);
    let options = SimOptions {
        record_trace: true,
        ..Default::default()
    };
    let t = simulate_demand(v, ems, &demand, &options).unwrap().trace.unwrap();
    (0..t.len())
        .map(|i| Step {
            mode: Mode::ALL[t.mode[i] as usize],
            ice_w: t.pwr_ice_w[i],
            em_w: t.pwr_em_w[i],
            fric_w: t.pwr_friction_w[i],
            soc: t.soc[i],
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.abs().max(1.0)
}

#[test]
fn the_engine_starts_at_p_on_and_stops_below_the_off_ratio_of_it() {
    let v = vehicle();
    let rated = rated_w(&v);
    // P_on = 0.1 · P_rated, P_off = 0.5 · P_on: SoC₀ 0.80 ≥ the trigger 0.75, so no charging.
    let rules = RuleParams {
        engine_on_fraction: 0.1,
        engine_off_ratio: 0.5,
        ..RuleParams::default()
    };
    let f = [0.09, 0.10, 0.07, 0.051, 0.049, 0.07, 0.12];
    let steps: Vec<(f64, f64)> = f.iter().map(|&x| (CRUISE, x * rated)).collect();
    let r = run(&v, &ems(rules, 0.8), &steps);
    // 0.09 < P_on: electric; 0.10 = P_on: on (≥); 0.07 and 0.051 ≥ P_off while running: stays on;
    // 0.049 < P_off: off; 0.07 < P_on while off: electric; 0.12: on again.
    let on = [false, true, true, true, false, false, true];
    for (i, (s, &on)) in r.iter().zip(&on).enumerate() {
        let dem = f[i] * rated;
        if on {
            assert_eq!(s.mode, Mode::EngineTraction, "step {i}");
            assert!(
                close(s.ice_w, dem),
                "step {i}: the engine follows the command, {} W",
                s.ice_w
            );
            assert!(s.em_w.abs() < 1e-6, "step {i}");
        } else {
            assert_eq!(s.mode, Mode::PureElectric, "step {i}");
            assert_eq!(s.ice_w, 0.0, "step {i}");
            assert!(close(s.em_w, dem), "step {i}");
        }
    }
    // Switch-off ratio 1: no hysteresis, the 0.07 step after the start turns the engine off.
    let r = run(
        &v,
        &ems(
            RuleParams {
                engine_off_ratio: 1.0,
                ..rules
            },
            0.8,
        ),
        &steps,
    );
    let modes: Vec<Mode> = r.iter().map(|s| s.mode).collect();
    assert_eq!(modes[1], Mode::EngineTraction);
    assert_eq!(modes[2], Mode::PureElectric, "0.07 < P_off = P_on");
}

#[test]
fn the_load_floor_charges_and_is_capped_at_the_demand_at_or_above_soc_max() {
    let v = vehicle();
    let rated = rated_w(&v);
    let rules = RuleParams {
        engine_on_fraction: 0.1,
        engine_min_load_fraction: 0.4,
        ..RuleParams::default()
    };
    let dem = 0.2 * rated;
    // SoC₀ 0.80 < SoC_max 0.85: the engine runs at its floor, the surplus charges the battery.
    let r = run(&v, &ems(rules, 0.8), &[(CRUISE, dem)]);
    assert_eq!(r[0].mode, Mode::EngineTractionCharging);
    assert!(close(r[0].ice_w, 0.4 * rated), "{} W", r[0].ice_w);
    assert!(close(r[0].em_w, dem - 0.4 * rated), "{} W", r[0].em_w);
    assert!(r[0].soc > 0.8, "charged: {}", r[0].soc);
    // SoC₀ 0.86 ≥ SoC_max: the engine delivers no more than the demand, the motor idles.
    let r = run(&v, &ems(rules, 0.86), &[(CRUISE, dem)]);
    assert_eq!(r[0].mode, Mode::EngineTraction);
    assert!(close(r[0].ice_w, dem), "{} W", r[0].ice_w);
    assert!(r[0].em_w.abs() < 1e-6);
    // Exactly at SoC_max the cap applies too (≥).
    let r = run(&v, &ems(rules, 0.85), &[(CRUISE, dem)]);
    assert!(close(r[0].ice_w, dem), "at SoC_max: {} W", r[0].ice_w);
}

#[test]
fn the_load_cap_leaves_the_rest_to_the_motor() {
    let v = vehicle();
    let rated = rated_w(&v);
    let rules = RuleParams {
        engine_on_fraction: 0.1,
        engine_max_load_fraction: 0.3,
        ..RuleParams::default()
    };
    let dem = 0.5 * rated;
    let r = run(&v, &ems(rules, 0.8), &[(CRUISE, dem)]);
    assert_eq!(r[0].mode, Mode::HybridTraction);
    assert!(close(r[0].ice_w, 0.3 * rated), "{} W", r[0].ice_w);
    assert!(close(r[0].em_w, dem - 0.3 * rated), "{} W", r[0].em_w);
}

#[test]
fn below_the_ev_speed_the_command_does_not_start_the_engine() {
    let v = vehicle();
    let rated = rated_w(&v);
    let rules = RuleParams {
        engine_on_fraction: 0.1,
        ev_speed_m_s: 10.0,
        ..RuleParams::default()
    };
    let dem = 0.2 * rated;
    let r = run(&v, &ems(rules, 0.8), &[(9.9, dem), (10.0, dem)]);
    assert_eq!(r[0].mode, Mode::PureElectric, "9.9 m/s < 10 m/s");
    assert_eq!(r[1].mode, Mode::EngineTraction, "10 m/s ≥ 10 m/s");
    // A demand beyond the motor starts it whatever the speed and the threshold.
    let big = RuleParams {
        engine_on_fraction: 0.6,
        ..rules
    };
    let r = run(&v, &ems(big, 0.8), &[(9.9, 55_000.0)]);
    assert!(r[0].ice_w > 0.0, "55 kW > the 50 kW motor: the engine is wanted");
}

#[test]
fn paper_charging_follows_the_soc_hysteresis_from_trigger_to_target() {
    let v = vehicle();
    let rated = rated_w(&v);
    let trigger = 0.745;
    let target = 0.7465;
    let c_rate = 2.0;
    let rules = RuleParams {
        engine_on_fraction: 0.5,
        charge_trigger_soc: trigger,
        soc_target: target,
        charge_c_rate: c_rate,
        ..RuleParams::default()
    };
    // P_chg = charge_c_rate · E_pack (per hour): E_pack = cells · nominal Wh.
    let e_pack_wh = v.pack.n_cells() as f64 * v.pack.cell().nominal_energy_wh();
    let p_chg = c_rate * e_pack_wh;
    let dem = 0.05 * rated; // below P_on: only the charging request starts the engine
    let soc0 = 0.7445;
    let r = run(&v, &ems(rules, soc0), &[(CRUISE, dem); 12]);
    let mut charging = false;
    let mut soc_before = soc0;
    let (mut held, mut cleared) = (0, 0);
    for (i, s) in r.iter().enumerate() {
        let was = charging;
        if soc_before < trigger {
            charging = true;
        } else if soc_before >= target {
            charging = false;
        }
        if charging {
            assert_eq!(
                s.mode,
                Mode::EngineTractionCharging,
                "step {i} (SoC {soc_before})"
            );
            assert!(
                close(s.ice_w, dem + p_chg),
                "step {i}: {} W, expected {} W",
                s.ice_w,
                dem + p_chg
            );
            held += usize::from(soc_before >= trigger);
        } else {
            assert_eq!(s.mode, Mode::PureElectric, "step {i} (SoC {soc_before})");
            cleared += usize::from(was);
        }
        soc_before = s.soc;
    }
    assert!(
        held >= 1,
        "the hysteresis kept charging above the trigger at least once"
    );
    assert_eq!(cleared, 1, "charging stopped once, at the target");
}

#[test]
fn bms_low_soc_is_below_soc_min_and_wants_the_engine() {
    let v = vehicle();
    let rated = rated_w(&v);
    let rules = RuleParams {
        engine_on_fraction: 0.5,
        soc_feedback_time_s: 600.0,
        ..RuleParams::default()
    };
    let bms = |soc0| EmsParams {
        formulation: Formulation::Bms,
        ..ems(rules, soc0)
    };
    let dem = 0.05 * rated;
    let e_pack_j = v.pack.n_cells() as f64 * v.pack.cell().nominal_energy_wh() * 3600.0;
    // Below SoC_min 0.75 the engine runs whatever P_on: P_cmd = P_dem + (SoC_target − SoC)·E_pack / T_fb.
    let r = run(&v, &bms(0.74), &[(CRUISE, dem)]);
    let cmd = dem + (0.8 - 0.74) * e_pack_j / 600.0;
    assert!(
        cmd < 0.5 * rated,
        "below P_on: only the low SoC starts the engine"
    );
    assert_eq!(r[0].mode, Mode::EngineTractionCharging);
    assert!(close(r[0].ice_w, cmd), "{} W, expected {cmd} W", r[0].ice_w);
    // At 0.76 (inside the window) the command stays below P_on: electric.
    let r = run(&v, &bms(0.76), &[(CRUISE, dem)]);
    assert_eq!(r[0].mode, Mode::PureElectric);
}

#[test]
fn braking_charges_from_the_engine_only_at_speed_below_soc_max() {
    let v = vehicle();
    let rated = rated_w(&v);
    let rules = RuleParams {
        brake_charge_fraction: 0.2,
        brake_charge_speed_m_s: 22.0,
        ..RuleParams::default()
    };
    let brake = -5_000.0;
    let r = run(&v, &ems(rules, 0.8), &[(22.0, brake), (21.9, brake)]);
    // 22 m/s ≥ 22: the engine delivers 0.2 · P_rated (P_cmd = 0 when braking) and the motor
    // regenerates it with the braking power.
    assert_eq!(r[0].mode, Mode::HybridCharging);
    assert!(close(r[0].ice_w, 0.2 * rated), "{} W", r[0].ice_w);
    assert!(close(r[0].em_w, brake - 0.2 * rated), "{} W", r[0].em_w);
    assert!(r[0].fric_w.abs() < 1e-6);
    // 21.9 m/s: regenerative braking alone.
    assert_eq!(r[1].mode, Mode::RegenerativeBraking);
    assert_eq!(r[1].ice_w, 0.0);
    assert!(close(r[1].em_w, brake));
    // At SoC_max no braking charge.
    let r = run(&v, &ems(rules, 0.85), &[(25.0, brake)]);
    assert_eq!(r[0].mode, Mode::RegenerativeBraking);
    // Fraction 0 (the paper's rules): never.
    let off = RuleParams {
        brake_charge_fraction: 0.0,
        ..rules
    };
    let r = run(&v, &ems(off, 0.8), &[(25.0, brake)]);
    assert_eq!(r[0].mode, Mode::RegenerativeBraking);
}

#[test]
fn low_soc_braking_keeps_the_engine_charging_and_hard_braking_goes_to_friction() {
    let v = vehicle();
    let e_pack_wh = v.pack.n_cells() as f64 * v.pack.cell().nominal_energy_wh();
    let rules = RuleParams {
        charge_c_rate: 0.5,
        ..RuleParams::default()
    };
    // SoC 0.74 < trigger 0.75: charging; braking with P_cmd = 0 + P_chg > 0 → hybrid charging.
    let r = run(&v, &ems(rules, 0.74), &[(CRUISE, -2_000.0)]);
    assert_eq!(r[0].mode, Mode::HybridCharging);
    assert!(close(r[0].ice_w, 0.5 * e_pack_wh), "{} W", r[0].ice_w);
    // Braking beyond what the motor can absorb: the motor at its generating limit, friction the rest,
    // and the wheel balance holds: P_ice + P_em − P_fric = P_dem.
    let hard = -200_000.0;
    let r = run(&v, &ems(RuleParams::default(), 0.8), &[(CRUISE, hard)]);
    assert_eq!(r[0].mode, Mode::RegenerativeBraking);
    assert!(r[0].em_w > hard && r[0].em_w < 0.0, "{} W", r[0].em_w);
    assert!(r[0].fric_w > 0.0);
    assert!(close(r[0].ice_w + r[0].em_w - r[0].fric_w, hard));
}

#[test]
fn at_standstill_everything_is_off() {
    let v = vehicle();
    let r = run(&v, &ems(RuleParams::default(), 0.74), &[(0.0, 0.0), (0.0, 0.0)]);
    for s in &r {
        assert_eq!(s.mode, Mode::Standstill);
        assert_eq!((s.ice_w, s.em_w), (0.0, 0.0));
    }
}
