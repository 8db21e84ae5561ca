//! The P2 layout (`[powertrain] layout = "p2"`, `hevco_sim::layout`) against its kinematics, worked
//! out here from the trace: the motor turns with the gearbox input in the step's gear
//! (`ω_em = ω_wheel·G_k·G_fd`), its wheel power passes the gearbox's efficiency, the engine runs in
//! the shift schedule's gear or not at all and does not turn in electric driving; every controller
//! (rules under both formulations, ECMS, DP) runs on it with balanced books; the default layout is
//! the paper's; and a vehicle with more gears than the kernel runs is an error, not a panic.

mod common;

use hevco_sim::cycle::DriveCycle;
use hevco_sim::cycles;
use hevco_sim::dp::{dp_optimal, DpParams};
use hevco_sim::ecms::{ecms_charge_sustaining, EcmsParams};
use hevco_sim::ems::{EmsParams, Formulation, Mode};
use hevco_sim::layout::{Layout, PowertrainParams};
use hevco_sim::sim::{simulate_demand, SimOptions, SimResult};
use hevco_sim::transmission::input_power_w;
use hevco_sim::vehicle::{Design, Vehicle, VehicleConfig, WheelDemand};

fn p2_config() -> VehicleConfig {
    VehicleConfig {
        powertrain: PowertrainParams { layout: Layout::P2 },
        ..VehicleConfig::default()
    }
}

fn p2(design: Design) -> Vehicle {
    common::vehicle_with(&p2_config(), design)
}

fn traced() -> SimOptions {
    SimOptions {
        record_trace: true,
        ..Default::default()
    }
}

/// The books balance to rounding (sources − sinks over the run's throughput).
fn assert_books_balance(run: &SimResult, what: &str) {
    let b = &run.summary.energy_kwh;
    let scale = b.fuel + b.battery_out + b.battery_in;
    assert!(
        b.balance_residual.abs() <= 1e-9 * scale && b.sources_minus_sinks().abs() <= 1e-9 * scale,
        "{what}: residual {} kWh of {scale} kWh",
        b.balance_residual
    );
}

/// The shift schedule of the P2 layout written out (layout.rs docs): in traction the highest gear
/// with `ω_min ≤ ω_in ≤ ω_max` and `P/η_gb ≤ f·(T_ice(max(ω_in, ω_idle)) + T_em(ω_in))·ω_in`, else the
/// gear within `ω_max` with the most full-load power; braking or coasting, the gear within `ω_max`
/// in which the motor's generating limit absorbs the most (the highest of equal ones).
fn schedule_gear(v: &Vehicle, w_wheel: f64, pwr_w: f64) -> usize {
    let tx = &v.config.transmission;
    let (idle, w_max) = (
        v.engine.map().idle_speed_rad_s(),
        v.engine.map().max_speed_rad_s(),
    );
    let full = |w: f64| {
        let em = if w > 0.0 && w <= v.motor.max_speed_rad_s() {
            v.motor.max_torque_nm(w)
        } else {
            0.0
        };
        v.engine.max_torque_nm(w.max(idle)) + em
    };
    let w_in = |k: usize| w_wheel * tx.overall_ratio(k);
    let n = tx.gear_ratios.len();
    if pwr_w <= 0.0 {
        let gen = |w: f64| {
            if w > 0.0 && w <= v.motor.max_speed_rad_s() {
                -v.motor.max_gen_torque_nm(w) * w
            } else {
                0.0
            }
        };
        let mut best = (0.0, n - 1);
        for k in (0..n).rev().filter(|&k| w_in(k) <= w_max) {
            if gen(w_in(k)) > best.0 {
                best = (gen(w_in(k)), k);
            }
        }
        return best.1;
    }
    let p_in = pwr_w / tx.gearbox_efficiency;
    if let Some(k) = (0..n).rev().find(|&k| {
        w_in(k) >= tx.min_shift_speed_rad_s
            && w_in(k) <= w_max
            && p_in <= tx.max_torque_fraction * full(w_in(k)) * w_in(k)
    }) {
        return k;
    }
    (0..n)
        .rev()
        .filter(|&k| w_in(k) <= w_max)
        .fold((f64::NEG_INFINITY, n - 1), |best, k| {
            let p = full(w_in(k)) * w_in(k);
            if p > best.0 {
                (p, k)
            } else {
                best
            }
        })
        .1
}

/// Checks every step of a P2 run against the kinematics; returns (steps with the motor, with the
/// engine, electric-only with the motor).
fn check_p2_kinematics(v: &Vehicle, demand: &WheelDemand, run: &SimResult) -> (usize, usize, usize, usize) {
    let tx = &v.config.transmission;
    let tr = run.trace.as_ref().expect("trace");
    let idle = v.engine.map().idle_speed_rad_s();
    let (mut n_em, mut n_ice, mut n_ev, mut n_charge) = (0, 0, 0, 0);
    for (i, step) in demand.steps.iter().enumerate() {
        let w_wheel = step.spd_wheel_rad_s;
        let k = schedule_gear(v, w_wheel, step.pwr_wheel_w);
        let w_in = w_wheel * tx.overall_ratio(k);
        if tr.gear[i] > 0 {
            // The engine runs in the schedule's gear, at the gearbox input speed (idle at least).
            n_ice += 1;
            assert_eq!(usize::from(tr.gear[i]) - 1, k, "step {i}: engine gear");
            assert_eq!(tr.spd_ice_rad_s[i], w_in.max(idle), "step {i}: engine speed");
        } else {
            // Declutched: the engine does not turn.
            assert_eq!(tr.spd_ice_rad_s[i], 0.0, "step {i}: engine off turns");
        }
        if tr.pwr_em_w[i] != 0.0 {
            // The motor's shaft power, at the gearbox input speed (T_em·ω_in), is its wheel power
            // through the gearbox in the direction of the gearbox's net flow: braking ×η, in traction
            // ÷η also when it generates (it takes its power from the engine on the shared shaft, and
            // the engine's wheel power ÷η counts only the loss of what passes the gearbox: together
            // (P_ice + P_em)/η, the net flow's loss).
            n_em += 1;
            let eta = tx.gearbox_efficiency;
            let pwr_shaft_w = if step.pwr_wheel_w > 0.0 {
                tr.pwr_em_w[i] / eta
            } else {
                input_power_w(tr.pwr_em_w[i], eta)
            };
            let want_nm = pwr_shaft_w / w_in;
            assert!(
                (tr.trq_em_nm[i] - want_nm).abs() <= 1e-9 * want_nm.abs(),
                "step {i}: motor torque {} vs {want_nm} (gear {})",
                tr.trq_em_nm[i],
                k + 1
            );
            if tr.pwr_ice_w[i] == 0.0 && tr.mode[i] == Mode::PureElectric as u8 {
                n_ev += 1;
            }
            if step.pwr_wheel_w > 0.0 && tr.pwr_em_w[i] < 0.0 {
                n_charge += 1;
            }
        }
    }
    (n_em, n_ice, n_ev, n_charge)
}

#[test]
fn the_default_layout_is_the_papers_and_is_not_written() {
    assert_eq!(VehicleConfig::default().powertrain.layout, Layout::AfterGearbox);
    let text = toml::to_string(&VehicleConfig::default()).unwrap();
    assert!(!text.contains("powertrain"), "{text}");
    let cfg = VehicleConfig::from_toml_str("[powertrain]\nlayout = \"p2\"\n", "v.toml").unwrap();
    assert_eq!(cfg.powertrain.layout, Layout::P2);
    let err = VehicleConfig::from_toml_str("[powertrain]\nlayout = \"p5\"\n", "v.toml").unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("v.toml") && msg.contains("p5") && msg.contains("p2"),
        "{msg}"
    );
}

#[test]
fn every_controller_runs_on_p2_with_the_motor_on_the_gearbox_input_and_balanced_books() {
    let v = p2(Design::PAPER_BEFORE);
    for cycle in [DriveCycle::nedc(), cycles::find("udds").unwrap().cycle()] {
        let demand = WheelDemand::new(&v.config.body, &cycle);
        let mut fuel = Vec::new();
        for formulation in [Formulation::Paper, Formulation::Bms] {
            let ems = common::ems(40.0).with_formulation(formulation);
            let run = simulate_demand(&v, &ems, &demand, &traced()).unwrap();
            let what = format!("rules {formulation:?} on {}", cycle.name);
            assert_books_balance(&run, &what);
            let (n_em, n_ice, n_ev, n_charge) = check_p2_kinematics(&v, &demand, &run);
            println!(
                "{what}: {} g, motor {n_em} steps, engine {n_ice}, electric {n_ev}, charging in traction {n_charge}",
                run.summary.fuel_g
            );
            assert!(
                n_em > 100 && n_ice > 50 && n_ev > 10,
                "{what}: {n_em} {n_ice} {n_ev}"
            );
            fuel.push(run.summary.fuel_g);
        }
        let ems = common::ems(40.0);
        let ecms = ecms_charge_sustaining(&v, &EcmsParams::default(), &ems, &demand, &traced()).unwrap();
        assert_books_balance(&ecms.result, "ecms");
        assert!(ecms.result.summary.constraints.charge_sustaining.ok);
        let (.., n_charge) = check_p2_kinematics(&v, &demand, &ecms.result);
        // The ECMS shifts the engine's load point: the motor generates in traction on the shared shaft.
        assert!(n_charge > 10, "ECMS charging in traction: {n_charge} steps");
        let coarse = DpParams {
            n_soc: 51,
            n_control: 21,
            ..Default::default()
        };
        let dp = dp_optimal(&v, &coarse, &ems, &demand, &traced()).unwrap();
        assert_books_balance(&dp.result, "dp");
        assert!(
            dp.result.summary.constraints.all_ok(),
            "{:?}",
            dp.result.summary.constraints
        );
        check_p2_kinematics(&v, &demand, &dp.result);
        let (f_ecms, f_dp) = (ecms.result.summary.fuel_g, dp.result.summary.fuel_g);
        println!("{}: ECMS {f_ecms} g (s = {}), DP {f_dp} g", cycle.name, ecms.s);
        // The optimum is no worse than the causal controllers (a coarse grid: within 2 % of ECMS).
        assert!(f_dp <= 1.02 * f_ecms, "DP {f_dp} g vs ECMS {f_ecms} g");
    }
}

#[test]
fn the_layout_changes_the_motor_path_and_nothing_else_when_the_motor_is_idle() {
    // A light cruise that the engine serves alone in the top gear under both layouts (its own gear
    // rule, and P2's shift schedule): the runs agree bit for bit. Driven electrically they differ.
    let after = common::vehicle(Design::PAPER_BEFORE);
    let p2v = p2(Design::PAPER_BEFORE);
    let w = 25.0 / after.config.body.wheel_radius_m;
    let top = after.config.transmission.gear_ratios.len() - 1;
    assert_eq!(schedule_gear(&p2v, w, 8e3), top);
    let demand = common::tiny_demand(&after, &[(25.0, 8e3), (25.0, 8e3)]);
    let ems = EmsParams::default();
    let engine_alone = [8e3, 8e3];
    let run = |v: &Vehicle, p: &[f64]| {
        hevco_sim::sim::simulate_with(
            v,
            &hevco_sim::sim::ControllerSpec::Prescribed { pwr_ice_w: p, ems },
            &demand,
            &traced(),
        )
        .unwrap()
    };
    assert_eq!(
        run(&after, &engine_alone).summary,
        run(&p2v, &engine_alone).summary
    );
    // Electric: the motor at 25 m/s turns at G_r·ω_w = 8·87.1 = 697 rad/s after the gearbox, at
    // G_5·G_fd·ω_w = 3.12·87.1 = 272 rad/s on the gearbox input; the losses differ.
    let (a, b) = (run(&after, &[0.0, 0.0]), run(&p2v, &[0.0, 0.0]));
    assert_ne!(a.summary.energy_kwh.loss_motor, b.summary.energy_kwh.loss_motor);
    let tr = b.trace.unwrap();
    let want_nm = input_power_w(8e3, p2v.config.transmission.gearbox_efficiency)
        / (w * p2v.config.transmission.overall_ratio(top));
    assert!((tr.trq_em_nm[0] - want_nm).abs() < 1e-9 * want_nm);
}

#[test]
fn more_gears_than_the_kernel_runs_is_an_error_not_a_panic() {
    let mut config = VehicleConfig::default();
    config.transmission.gear_ratios = (0..17).map(|k| 5.0 - 0.25 * f64::from(k)).collect();
    let err = Vehicle::new(
        &config,
        hevco_sim::maps::default_engine_map(),
        hevco_sim::maps::default_motor_map(),
        Design::PAPER_BEFORE,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("transmission.gear_ratios") && err.contains("17 gears"),
        "{err}"
    );
    // Built with 5 gears, then given 20 through the public fields: every run refuses it.
    for layout in Layout::ALL {
        let mut v = common::vehicle(Design::PAPER_BEFORE);
        v.config.powertrain.layout = layout;
        v.config.transmission.gear_ratios = (0..20).map(|k| 5.0 - 0.2 * f64::from(k)).collect();
        let demand = WheelDemand::new(&v.config.body, &DriveCycle::nedc());
        let ems = EmsParams::default();
        let msg = simulate_demand(&v, &ems, &demand, &SimOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("transmission.gear_ratios") && msg.contains("20 gears"),
            "{msg}"
        );
        assert!(
            ecms_charge_sustaining(&v, &EcmsParams::default(), &ems, &demand, &SimOptions::default())
                .is_err()
        );
        assert!(dp_optimal(&v, &DpParams::default(), &ems, &demand, &SimOptions::default()).is_err());
        // The quasi-static performance reads the gears without fixed-size tables.
        let perf = hevco_sim::performance::performance(&v, 0.8, 88.5);
        assert!(perf.top_speed_ice_kmh > 0.0);
    }
}
