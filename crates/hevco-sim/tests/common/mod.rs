//! Helpers shared by the integration tests: the standard cycles, the designs of the paper and a
//! vehicle builder on the default maps.
#![allow(dead_code)]

use hevco_sim::cycle::DriveCycle;
use hevco_sim::ems::{EmsParams, Formulation, RuleParams, Tau};
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::vehicle::{DemandStep, Design, Vehicle, VehicleConfig, WheelDemand};

/// Directory of the shared standard cycles (`/work/shared/data/cycles/` from the workspace).
pub const CYCLE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/cycles/");
/// Directory of the shared reference maps.
pub const MAP_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/maps/");

/// The shared CSV cycles, sorted by file name, read with `std::fs` and parsed by the library.
pub fn shared_cycles() -> Vec<DriveCycle> {
    let mut paths: Vec<_> = std::fs::read_dir(CYCLE_DIR)
        .unwrap_or_else(|e| panic!("reading {CYCLE_DIR}: {e}"))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|ext| ext == "csv"))
        .collect();
    paths.sort();
    assert!(
        paths.len() >= 4,
        "expected the 4 shared cycles in {CYCLE_DIR}, found {paths:?}"
    );
    paths
        .iter()
        .map(|path| {
            let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let name = path
                .file_stem()
                .expect("file name")
                .to_string_lossy()
                .into_owned();
            DriveCycle::from_csv_reader(std::io::BufReader::new(file), &name)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        })
        .collect()
}

/// The embedded NEDC followed by every shared cycle.
pub fn standard_cycles() -> Vec<DriveCycle> {
    let mut cycles = vec![DriveCycle::nedc()];
    cycles.extend(shared_cycles());
    cycles
}

/// Named designs: the paper's before and after, a small and a big one (ice kW / batt kWh / em kW).
pub fn designs() -> Vec<(&'static str, Design)> {
    let d = |ice_kw, batt_kwh, em_kw| Design {
        ice_kw,
        em_kw,
        batt_kwh,
    };
    vec![
        ("before_84_9_97", Design::PAPER_BEFORE),
        ("after_75_7_80", Design::PAPER_AFTER),
        ("small_30_3_50", d(30.0, 3.0, 50.0)),
        ("big_120_20_120", d(120.0, 20.0, 120.0)),
    ]
}

/// A vehicle of the default configuration and maps.
pub fn vehicle(design: Design) -> Vehicle {
    vehicle_with(&VehicleConfig::default(), design)
}

/// A vehicle of `config` on the default maps.
pub fn vehicle_with(config: &VehicleConfig, design: Design) -> Vehicle {
    Vehicle::new(config, default_engine_map(), default_motor_map(), design).expect("valid design")
}

/// Default EMS with the given τ under the `bms` formulation (the behaviour the golden tables were
/// recorded with).
pub fn ems(tau_s: f64) -> EmsParams {
    EmsParams::default()
        .with_tau(Tau::from_s(tau_s))
        .with_formulation(Formulation::Bms)
}

/// Default EMS with the given τ under the paper's formulation (the default).
#[allow(dead_code)]
pub fn ems_paper(tau_s: f64) -> EmsParams {
    EmsParams::default().with_tau(Tau::from_s(tau_s))
}

/// A wheel demand of 1 s steps at the given speeds (m/s) and wheel powers (W).
pub fn tiny_demand(vehicle: &Vehicle, steps: &[(f64, f64)]) -> WheelDemand {
    let r_w = vehicle.config.body.wheel_radius_m;
    let steps: Vec<DemandStep> = steps
        .iter()
        .map(|&(speed_mps, pwr_wheel_w)| DemandStep {
            dt_s: 1.0,
            speed_mps,
            speed_mean_mps: speed_mps,
            spd_wheel_rad_s: speed_mps / r_w,
            pwr_wheel_w,
        })
        .collect();
    let n = steps.len();
    WheelDemand {
        cycle_name: "tiny".into(),
        distance_m: steps.iter().map(|s| s.speed_mps * s.dt_s).sum(),
        duration_s: n as f64,
        steps,
        time_s: (1..=n).map(|i| i as f64).collect(),
    }
}

/// The engine's full-load wheel power at wheel speed `w_wheel`, W: the best gear whose engine speed
/// `ω_w·G·G_fd` is within the engine's range (held at idle by the slipping clutch below it),
/// `T_max(max(ω, ω_idle))·ω·η_gb`.
pub fn full_load_wheel_power_w(vehicle: &Vehicle, w_wheel: f64) -> f64 {
    let tx = &vehicle.config.transmission;
    let engine = &vehicle.engine;
    (0..tx.gear_ratios.len())
        .map(|k| {
            let w_in = w_wheel * tx.overall_ratio(k);
            if w_in > engine.map().max_speed_rad_s() {
                0.0
            } else {
                engine.max_torque_nm(w_in.max(engine.map().idle_speed_rad_s())) * w_in * tx.gearbox_efficiency
            }
        })
        .fold(0.0, f64::max)
}

/// A tuned control vector of the rules (the README optimum's shape: load floor and cap, switch-off
/// ratio, braking charge at speed, the charging hysteresis moved).
pub fn tuned_vector() -> RuleParams {
    RuleParams {
        tau: Tau::from_s(1.0),
        engine_on_fraction: 0.2,
        engine_min_load_fraction: 0.365,
        engine_max_load_fraction: 0.7,
        charge_trigger_soc: 0.6,
        charge_c_rate: 0.25,
        engine_off_ratio: 0.7,
        brake_charge_fraction: 0.2,
        ..RuleParams::default()
    }
}
