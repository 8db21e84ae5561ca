//! Dynamic programming: the fuel lower bound.
//!
//! * On the NEDC (embedded) and every shared cycle, for the paper's "before" design and a small one,
//!   the DP run is feasible (charge-sustaining, in the SoC window, C-rate, demand met), its books
//!   balance, and its fuel is at most that of the rules with their best charge-sustaining τ (a scan
//!   of 40 log-spaced τ in [1, 1000] s).
//! * The fuel converges as the SoC grid is refined (51 → 101 → 201 → 401 points).
//! * A coarse grid (31 SoC × 11 control points) still gives feasible runs, never above the rules'
//!   fuel, and within the fuel that one cell of its SoC grid is worth (at the engine's peak
//!   efficiency) of the 201 × 51 solution.
//! * The chosen engine powers replay bit for bit through `ControllerSpec::Prescribed`, and the result
//!   does not depend on the number of threads.
//!
//! Run with `cargo test --release -p hevco-sim --test dp -- --nocapture` to see the figures.

mod common;

use hevco_sim::dp::{dp_optimal, DpParams, DpRun};
use hevco_sim::ems::EmsParams;
use hevco_sim::sim::{simulate_demand, simulate_with, ControllerSpec, SimOptions, SimResult};
use hevco_sim::vehicle::{Design, Vehicle, WheelDemand};

fn small() -> Design {
    Design {
        ice_kw: 30.0,
        em_kw: 50.0,
        batt_kwh: 3.0,
    }
}

/// The rules with the best charge-sustaining (all constraints met) τ of 40 log-spaced values in
/// [1, 1000] s: (τ, result).
fn best_tau_rule(vehicle: &Vehicle, demand: &WheelDemand) -> (f64, SimResult) {
    let mut best: Option<(f64, SimResult)> = None;
    for i in 0..40 {
        let tau_s = 10f64.powf(3.0 * i as f64 / 39.0);
        let r =
            simulate_demand(vehicle, &common::ems(tau_s), demand, &SimOptions::default()).expect("valid run");
        if r.summary.constraints.all_ok()
            && best
                .as_ref()
                .is_none_or(|(_, b)| r.summary.fuel_g < b.summary.fuel_g)
        {
            best = Some((tau_s, r));
        }
    }
    best.expect("some τ is charge-sustaining")
}

fn dp(vehicle: &Vehicle, demand: &WheelDemand, n_soc: usize, n_control: usize) -> DpRun {
    let params = DpParams {
        n_soc,
        n_control,
        ..Default::default()
    };
    // Under `bms`, as the rules it is compared with (30/3/50 breaks eq. 23 under `paper` whatever
    // the controller: `braking_rule.rs`).
    dp_optimal(
        vehicle,
        &params,
        &common::ems(20.0),
        demand,
        &SimOptions::default(),
    )
    .expect("valid DP")
}

fn assert_feasible(run: &SimResult, what: &str) {
    let s = &run.summary;
    assert!(s.constraints.all_ok(), "{what}: {:?}", s.constraints);
    let scale = s.energy_kwh.fuel + s.energy_kwh.battery_out;
    assert!(
        s.energy_kwh.balance_residual.abs() < 1e-9 * scale,
        "{what}: books off by {} kWh",
        s.energy_kwh.balance_residual
    );
}

#[test]
fn dp_fuel_is_at_most_the_best_tau_rule_fuel_on_every_cycle() {
    for (design_name, design) in [
        ("before_84_9_97", Design::PAPER_BEFORE),
        ("small_30_3_50", small()),
    ] {
        let vehicle = common::vehicle(design);
        for cycle in common::standard_cycles() {
            let demand = WheelDemand::new(&vehicle.config.body, &cycle);
            let (tau_s, rule) = best_tau_rule(&vehicle, &demand);
            let run = dp(&vehicle, &demand, 201, 51);
            let what = format!("{design_name} {}", cycle.name);
            assert_feasible(&run.result, &what);
            let (fuel_dp, fuel_rule) = (run.result.summary.fuel_g, rule.summary.fuel_g);
            println!(
                "{what}: DP {fuel_dp:.2} g (predicted {:.2} g, SoC_f {:.4}), rules best τ = {tau_s:.1} s {fuel_rule:.2} g \
                 (SoC_f {:.4}): DP {:.1} % lower",
                run.predicted_fuel_g,
                run.result.summary.soc_final,
                rule.summary.soc_final,
                100.0 * (1.0 - fuel_dp / fuel_rule)
            );
            assert!(
                fuel_dp <= fuel_rule,
                "{what}: DP {fuel_dp} g > rules {fuel_rule} g"
            );
        }
    }
}

#[test]
fn dp_fuel_converges_as_the_soc_grid_is_refined() {
    for (design_name, design) in [
        ("before_84_9_97", Design::PAPER_BEFORE),
        ("small_30_3_50", small()),
    ] {
        let vehicle = common::vehicle(design);
        let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
        let runs: Vec<(usize, DpRun)> = [51, 101, 201, 401]
            .into_iter()
            .map(|n| (n, dp(&vehicle, &demand, n, 51)))
            .collect();
        for (n, run) in &runs {
            assert_feasible(&run.result, &format!("{design_name} {n} SoC points"));
            println!(
                "{design_name} NEDC, {n} SoC × 51: fuel {:.3} g, predicted {:.3} g, SoC_f {:.5}",
                run.result.summary.fuel_g, run.predicted_fuel_g, run.result.summary.soc_final
            );
        }
        let fuel: Vec<f64> = runs.iter().map(|(_, r)| r.result.summary.fuel_g).collect();
        let predicted: Vec<f64> = runs.iter().map(|(_, r)| r.predicted_fuel_g).collect();
        let diffs: Vec<f64> = fuel.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        println!(
            "{design_name}: |Δ fuel| 51→101 {:.3}, 101→201 {:.3}, 201→401 {:.3} g",
            diffs[0], diffs[1], diffs[2]
        );
        // The optimum of the DP's own model falls monotonically towards its limit (linear
        // interpolation of a convex cost-to-go overestimates it, less on a finer grid).
        assert!(
            predicted.windows(2).all(|w| w[1] < w[0]),
            "{design_name}: predicted {predicted:?}"
        );
        // The simulated fuel settles: the last refinement changes it less than the first, and by
        // less than 0.5 %.
        assert!(diffs[2] < diffs[0], "{design_name}: {diffs:?}");
        assert!(diffs[2] < 0.005 * fuel[3], "{design_name}: {diffs:?}");
    }
}

#[test]
fn coarse_grids_give_feasible_runs_close_to_the_fine_one() {
    for design in [Design::PAPER_BEFORE, small()] {
        let vehicle = common::vehicle(design);
        for cycle in common::standard_cycles() {
            let demand = WheelDemand::new(&vehicle.config.body, &cycle);
            let coarse = dp(&vehicle, &demand, 31, 11);
            let what = format!("{design:?} {} 31 × 11", cycle.name);
            assert_feasible(&coarse.result, &what);
            let (_, rule) = best_tau_rule(&vehicle, &demand);
            let fine = dp(&vehicle, &demand, 201, 51);
            // The tolerance the grid justifies: the fuel that one cell of the 31-point SoC grid
            // (17.9 % / 30 of the pack) is worth at the engine's peak efficiency.
            let map = vehicle.engine.map();
            let e_pack_j = vehicle.pack.n_cells() as f64 * vehicle.pack.cell().nominal_energy_wh() * 3600.0;
            let cell = (0.8895 - 0.7105) / 30.0;
            let tol_g = cell * e_pack_j / (map.peak_efficiency() * map.fuel_lhv_j_per_g());
            let (c, r, f) = (
                coarse.result.summary.fuel_g,
                rule.summary.fuel_g,
                fine.result.summary.fuel_g,
            );
            println!(
                "{what}: coarse {c:.2} g, fine {f:.2} g, rules {r:.2} g, one grid cell {tol_g:.2} g: \
                 coarse − rules {:+.2} g, coarse − fine {:+.2} g",
                c - r,
                c - f
            );
            // A lower bound on any grid: at most the rules' fuel, its own prediction too (no margin).
            assert!(c <= r, "{what}: DP {c} g > rules {r} g");
            assert!(
                coarse.predicted_fuel_g <= r,
                "{what}: predicted {} g > rules {r} g",
                coarse.predicted_fuel_g
            );
            // And within one grid cell's worth of fuel of the 201 × 51 solution (measured: +1.3 … +8.8
            // g, at most 0.66 of a cell).
            assert!(
                (c - f).abs() <= tol_g,
                "{what}: coarse {c} g, fine {f} g, one cell {tol_g} g"
            );
        }
    }
}

#[test]
fn dp_controls_replay_bit_for_bit_and_do_not_depend_on_the_thread_count() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    let options = SimOptions {
        record_trace: true,
        ..Default::default()
    };
    let params = DpParams::default();
    let ems = EmsParams::default();
    let run = dp_optimal(&vehicle, &params, &ems, &demand, &options).expect("valid DP");
    let replay = simulate_with(
        &vehicle,
        &ControllerSpec::Prescribed {
            pwr_ice_w: &run.pwr_ice_w,
            ems,
        },
        &demand,
        &options,
    )
    .expect("valid replay");
    assert_eq!(replay, run.result);
    let trace = run.result.trace.as_ref().expect("trace recorded");
    assert_eq!(trace.len(), demand.steps.len());
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    let sequential =
        one_thread.install(|| dp_optimal(&vehicle, &params, &ems, &demand, &options).expect("valid DP"));
    assert_eq!(sequential, run);
    // Through the general entry point too.
    let via = simulate_with(
        &vehicle,
        &ControllerSpec::Dp { dp: params, ems },
        &demand,
        &options,
    )
    .expect("valid DP");
    assert_eq!(via, run.result);
}

#[test]
fn bad_dp_parameters_are_errors_naming_the_key() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    let cases = [
        (
            DpParams {
                n_soc: 2,
                ..Default::default()
            },
            "dp.n_soc",
        ),
        (
            DpParams {
                n_control: 1,
                ..Default::default()
            },
            "dp.n_control",
        ),
        (
            DpParams {
                soc_grid_min: Some(0.85),
                ..Default::default()
            },
            "dp SoC grid",
        ),
        (
            DpParams {
                terminal_fraction: 0.0,
                ..Default::default()
            },
            "dp.terminal_fraction",
        ),
    ];
    for (params, key) in cases {
        let err = dp_optimal(
            &vehicle,
            &params,
            &EmsParams::default(),
            &demand,
            &SimOptions::default(),
        )
        .expect_err("invalid parameters");
        assert!(err.to_string().contains(key), "{err}");
    }
    let short = vec![0.0; 3];
    let err = simulate_with(
        &vehicle,
        &ControllerSpec::Prescribed {
            pwr_ice_w: &short,
            ems: EmsParams::default(),
        },
        &demand,
        &SimOptions::default(),
    )
    .expect_err("wrong length");
    assert!(err.to_string().contains("pwr_ice_w"), "{err}");
}
