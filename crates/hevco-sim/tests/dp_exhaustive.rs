//! The dynamic programming checked against an exhaustive search, and bounded from below on the
//! standard cycles (issue 15).
//!
//! * **Exhaustive search on tiny problems.** A handful of 1 s steps (traction, braking, standstill) and
//!   a few control points: every sequence of the DP's candidate engine powers is simulated through
//!   `ControllerSpec::Prescribed` (the forward model, continuous SoC, no grid), and the cheapest one
//!   that ends inside the DP's terminal window and meets every constraint is the reference. The DP
//!   must choose that very sequence, so its fuel equals the minimum bit for bit. The candidate set is
//!   restated here from the DP's documentation (`n_control` engine powers evenly from 0 to the
//!   engine's full-load wheel power at the step's wheel speed, plus the demand when it lies inside);
//!   the full-load wheel power is computed here from the gear ratios and the full-load curve.
//! * **Lower bound on the standard cycles.** Whatever the controller, the traction energy at the
//!   wheels comes from the engine (at most its peak efficiency, through the gearbox) or from the
//!   battery, which can give back what braking put in (at most through the motor path twice) plus
//!   the charge the charge-sustaining window lets it lose:
//!   `m_f ≥ (E_trac − η_c²·E_brake − η_c·ε₀·Q·V_oc,max) / (η_gb·η_max·LHV)`, with
//!   `η_c = η_red·η_EM,max` (inverter, DC-DC and battery losses left out, so the bound stays a bound).
//!
//! Run with `cargo test --release -p hevco-sim --test dp_exhaustive -- --nocapture` for the figures.

mod common;

use common::{full_load_wheel_power_w, tiny_demand};
use hevco_sim::dp::{dp_optimal, DpParams, DpRun};
use hevco_sim::ems::EmsParams;
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::sim::{simulate_with, ControllerSpec, SimOptions, SimResult};
use hevco_sim::vehicle::{DemandStep, Design, Vehicle, VehicleConfig, WheelDemand};

/// The small design of the other DP tests (30 kW engine, 3 kWh, 50 kW motor): a pack small enough
/// that a few seconds of electric driving leave the terminal window.
fn small() -> Design {
    Design {
        ice_kw: 30.0,
        em_kw: 50.0,
        batt_kwh: 3.0,
    }
}

/// The vehicle of `design` on the default maps; `tiny_rp`: the polarisation resistance set to
/// 1e-9 Ω, so that the DP's state model (SoC alone, `V_cp = 0`) is the forward model.
fn vehicle(design: Design, tiny_rp: bool) -> Vehicle {
    let mut config = VehicleConfig::default();
    if tiny_rp {
        for r in &mut config.battery.r_p_ohm {
            *r = 1e-9;
        }
    }
    Vehicle::new(&config, default_engine_map(), default_motor_map(), design).expect("valid design")
}

/// The DP's candidate engine-power requests of one step (see the module docs).
fn candidates(vehicle: &Vehicle, step: &DemandStep, n_control: usize) -> Vec<f64> {
    if step.spd_wheel_rad_s <= 0.0 {
        return vec![0.0];
    }
    let pwr_max_w = full_load_wheel_power_w(vehicle, step.spd_wheel_rad_s);
    let mut out: Vec<f64> = (0..n_control)
        .map(|j| pwr_max_w * (j as f64 / (n_control - 1) as f64))
        .collect();
    if step.pwr_wheel_w > 0.0 && step.pwr_wheel_w < pwr_max_w && !out.contains(&step.pwr_wheel_w) {
        out.push(step.pwr_wheel_w);
    }
    out
}

/// Every sequence of candidates, simulated: the cheapest one ending within `half_window` of SoC₀ with
/// every constraint met, and the number of sequences tried and kept.
fn exhaustive(
    vehicle: &Vehicle,
    demand: &WheelDemand,
    n_control: usize,
    ems: &EmsParams,
    half_window: f64,
) -> (SimResult, Vec<f64>, usize, usize) {
    let sets: Vec<Vec<f64>> = demand
        .steps
        .iter()
        .map(|s| candidates(vehicle, s, n_control))
        .collect();
    let n_total: usize = sets.iter().map(Vec::len).product();
    let options = SimOptions {
        record_trace: true,
        ..Default::default()
    };
    let mut best: Option<(SimResult, Vec<f64>)> = None;
    let mut n_feasible = 0;
    let mut sequence = vec![0.0; sets.len()];
    for mut index in 0..n_total {
        for (k, set) in sets.iter().enumerate() {
            sequence[k] = set[index % set.len()];
            index /= set.len();
        }
        let run = simulate_with(
            vehicle,
            &ControllerSpec::Prescribed {
                pwr_ice_w: &sequence,
                ems: *ems,
            },
            demand,
            &options,
        )
        .expect("valid run");
        let s = &run.summary;
        if s.constraints.all_ok() && (s.soc_final - s.soc_initial).abs() <= half_window {
            n_feasible += 1;
            if best.as_ref().is_none_or(|(b, _)| s.fuel_g < b.summary.fuel_g) {
                best = Some((run, sequence.clone()));
            }
        }
    }
    let (run, sequence) = best.expect("some sequence ends in the terminal window");
    (run, sequence, n_total, n_feasible)
}

/// Largest relative error of the DP's predicted fuel on the fine grids (measured: 0.178 %, "with braking
/// and a stop", 4 control points, 5001 SoC points; 0.000 % elsewhere).
const PREDICTED_TOLERANCE: f64 = 2e-3;

fn dp(vehicle: &Vehicle, demand: &WheelDemand, n_soc: usize, n_control: usize, ems: &EmsParams) -> DpRun {
    let params = DpParams {
        n_soc,
        n_control,
        ..Default::default()
    };
    let options = SimOptions {
        record_trace: true,
        ..Default::default()
    };
    dp_optimal(vehicle, &params, ems, demand, &options).expect("valid DP")
}

/// Tiny problems: (name, (speed m/s, wheel power W) per 1 s step). Distinct powers per step, so no
/// two sequences tie.
fn tiny_problems() -> Vec<(&'static str, Vec<(f64, f64)>)> {
    vec![
        (
            "accelerate-cruise",
            vec![
                (8.0, 9_000.0),
                (10.0, 12_500.0),
                (12.0, 6_200.0),
                (13.0, 4_100.0),
                (14.0, 15_300.0),
            ],
        ),
        (
            "with braking and a stop",
            vec![
                (12.0, 11_000.0),
                (14.0, 16_000.0),
                (13.0, -9_000.0),
                (0.0, 0.0),
                (6.0, 7_500.0),
                (9.0, 13_000.0),
            ],
        ),
    ]
}

#[test]
fn dp_chooses_the_cheapest_of_every_control_sequence_on_tiny_problems() {
    let ems = EmsParams::default();
    let half_window =
        DpParams::default().terminal_fraction * SimOptions::default().limits.charge_sustaining_eps;
    for tiny_rp in [true, false] {
        let vehicle = vehicle(small(), tiny_rp);
        for (name, steps) in tiny_problems() {
            let demand = tiny_demand(&vehicle, &steps);
            for n_control in [3, 4] {
                let (best, sequence, n_total, n_feasible) =
                    exhaustive(&vehicle, &demand, n_control, &ems, half_window);
                let what = format!("{name}, R_p tiny {tiny_rp}, {n_control} control points");
                let fuel_min = best.summary.fuel_g;
                // Something to choose: the electric-only sequence leaves the window, and several
                // sequences end in it.
                assert!(fuel_min > 0.0 && n_feasible > 1, "{what}: {n_feasible} feasible");
                for n_soc in [201, 1001, 5001, 20001] {
                    let run = dp(&vehicle, &demand, n_soc, n_control, &ems);
                    let fuel_dp = run.result.summary.fuel_g;
                    let trace = |r: &SimResult| r.trace.as_ref().expect("trace").pwr_ice_w.clone();
                    let same_path = trace(&run.result) == trace(&best);
                    let err_predicted = (run.predicted_fuel_g - fuel_min).abs() / fuel_min;
                    println!(
                        "{what}, {n_soc} SoC points: {n_total} sequences, {n_feasible} feasible; minimum \
                         {fuel_min:.6} g (SoC_f {:.6}) at {sequence:?}; DP {fuel_dp:.6} g (+{:.2} %, same \
                         path: {same_path}), predicted {:.6} g ({:.3} % off)",
                        best.summary.soc_final,
                        100.0 * (fuel_dp / fuel_min - 1.0),
                        run.predicted_fuel_g,
                        100.0 * err_predicted
                    );
                    // Never below the minimum over every sequence, on any grid: the DP's run is one of
                    // them, and feasible.
                    assert!(
                        run.result.summary.constraints.all_ok(),
                        "{what}, {n_soc} SoC points"
                    );
                    assert!(
                        fuel_dp >= fuel_min,
                        "{what}, {n_soc} SoC points: DP {fuel_dp} g below the minimum {fuel_min} g"
                    );
                    if n_soc < 5000 {
                        // Coarse grids: the cost-to-go jumps where the cheapest control changes, and
                        // its linear interpolation between grid points can make the DP miss the
                        // optimum of so short a problem (measured: up to +35.6 % at 201 points and
                        // +3.44 % at 1001; the standard cycles are checked in `dp.rs`).
                        continue;
                    }
                    assert!(
                        same_path,
                        "{what}, {n_soc} SoC points: DP's engine powers {:?} differ from the exhaustive \
                         optimum's {:?}",
                        trace(&run.result),
                        trace(&best)
                    );
                    assert_eq!(
                        fuel_dp, fuel_min,
                        "{what}, {n_soc} SoC points: DP fuel vs the minimum over {n_total} sequences"
                    );
                    // The backward pass's own estimate (SoC interpolated on its grid) is close.
                    assert!(
                        err_predicted < PREDICTED_TOLERANCE,
                        "{what}, {n_soc} SoC points: predicted {} g vs {fuel_min} g ({:.3} %)",
                        run.predicted_fuel_g,
                        100.0 * err_predicted
                    );
                }
            }
        }
    }
}

/// Peak brake efficiency of the map over all its breakpoints (`T > 0`, `ṁ > 0`, without the full-load
/// restriction, so it is an upper bound on the efficiency anywhere inside the bilinear table: within a
/// cell, `ω·T / ṁ(ω, T)` is monotone along each axis, so its maximum is at a corner).
fn engine_peak_efficiency_bound(vehicle: &Vehicle) -> f64 {
    let map = vehicle.engine.map();
    let table = map.fuel_table();
    let mut best = 0.0f64;
    for (ix, &w) in table.x_axis().points().iter().enumerate() {
        for (iy, &t) in table.y_axis().points().iter().enumerate() {
            let fuel_g_s = table.at(ix, iy);
            if t > 0.0 && fuel_g_s > 0.0 {
                best = best.max(w * t / (fuel_g_s * map.fuel_lhv_j_per_g()));
            }
        }
    }
    best
}

#[test]
fn dp_fuel_is_above_an_energy_lower_bound_on_every_cycle() {
    // Under `bms`: 30/3/50 breaks eq. 23 under `paper` whatever the controller (`braking_rule.rs`).
    let ems = common::ems(20.0);
    let options = SimOptions::default();
    for (design_name, design) in [
        ("before_84_9_97", Design::PAPER_BEFORE),
        ("small_30_3_50", small()),
    ] {
        let vehicle = common::vehicle(design);
        let cfg = &vehicle.config;
        let eta_max = engine_peak_efficiency_bound(&vehicle);
        let eta_em_max = vehicle
            .motor
            .map()
            .efficiency_table()
            .values()
            .iter()
            .copied()
            .fold(0.0, f64::max);
        let eta_c = cfg.transmission.motor_reduction_efficiency * eta_em_max;
        let n_cells = vehicle.pack.n_cells() as f64;
        let ocv_max = cfg.battery.ocv_v.iter().copied().fold(0.0, f64::max);
        let usable_j =
            options.limits.charge_sustaining_eps * cfg.battery.capacity_ah * 3600.0 * n_cells * ocv_max;
        for cycle in common::standard_cycles() {
            let demand = WheelDemand::new(&cfg.body, &cycle);
            let (mut trac_j, mut brake_j) = (0.0, 0.0);
            for s in &demand.steps {
                if s.pwr_wheel_w > 0.0 {
                    trac_j += s.pwr_wheel_w * s.dt_s;
                } else {
                    brake_j -= s.pwr_wheel_w * s.dt_s;
                }
            }
            let bound_g = (trac_j - eta_c * eta_c * brake_j - eta_c * usable_j).max(0.0)
                / (cfg.transmission.gearbox_efficiency * eta_max * vehicle.engine.map().fuel_lhv_j_per_g());
            let run = dp_optimal(&vehicle, &DpParams::default(), &ems, &demand, &options).expect("valid DP");
            let fuel_g = run.result.summary.fuel_g;
            let what = format!("{design_name} {}", cycle.name);
            println!(
                "{what}: DP {fuel_g:.2} g ≥ bound {bound_g:.2} g (ratio {:.3}; η_max {eta_max:.4}, η_c {eta_c:.4}, \
                 traction {:.3} kWh, braking {:.3} kWh)",
                fuel_g / bound_g,
                trac_j / 3.6e6,
                brake_j / 3.6e6
            );
            assert!(run.result.summary.constraints.all_ok(), "{what}");
            assert!(bound_g > 0.0, "{what}: a bound of zero checks nothing");
            assert!(
                fuel_g >= bound_g,
                "{what}: DP {fuel_g} g below the energy bound {bound_g} g"
            );
        }
    }
}
