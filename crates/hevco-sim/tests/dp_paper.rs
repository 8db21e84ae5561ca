//! The DP under the paper's formulation (its default since issue 25; `hard_c_rate_limit = Some(true)`
//! the clamp on request): regeneration goes to
//! the pack as the rules have it (no friction blending to stay within −3 C) and eq. 23 is a
//! constraint on the DP's states, with a second pass over (SoC, `V_cp`) where the C-rate comes near
//! the limit.
//!
//! * Where the limit never binds (60 kW / 15 kWh / 70 kW, the design of issue 13's `hevco tune`
//!   acceptance, on the NEDC and the shared cycles) it is the same problem as the hard-limit DP: the
//!   fuel is the same within 0.1 %.
//! * At the default study's optimum (30 kW / 7.27 kWh / 50 kW, on the C-rate edge) the hard-limit DP
//!   sends braking beyond −3 C to the friction brakes, which the rules may not do; the paper's DP
//!   meets eq. 23 with the cell's true voltage, burns more than the hard-limit DP, and its fuel falls
//!   as the `V_cp` grid is refined.
//! * Under `bms` the switch changes nothing (bit for bit).
//!
//! `cargo test --release -p hevco-sim --test dp_paper -- --nocapture` prints the figures.

mod common;

use hevco_sim::dp::{dp_optimal, DpParams, DpRun};
use hevco_sim::ems::EmsParams;
use hevco_sim::sim::SimOptions;
use hevco_sim::vehicle::{Design, WheelDemand};

fn run(design: Design, cycle: &hevco_sim::cycle::DriveCycle, ems: &EmsParams, params: DpParams) -> DpRun {
    let vehicle = common::vehicle(design);
    let demand = WheelDemand::new(&vehicle.config.body, cycle);
    dp_optimal(&vehicle, &params, ems, &demand, &SimOptions::default()).expect("valid DP")
}

/// The DP with eq. 23 a hard limit whatever the formulation (the explicit option).
fn hard() -> DpParams {
    DpParams {
        hard_c_rate_limit: Some(true),
        ..Default::default()
    }
}

fn paper(n_vcp: usize) -> DpParams {
    DpParams {
        hard_c_rate_limit: Some(false),
        n_vcp,
        ..Default::default()
    }
}

const EDGE: Design = Design {
    ice_kw: 30.0,
    batt_kwh: 7.27,
    em_kw: 50.0,
};

#[test]
fn where_the_c_rate_never_binds_the_paper_dp_is_the_hard_limit_dp() {
    let design = Design {
        ice_kw: 60.0,
        batt_kwh: 15.0,
        em_kw: 70.0,
    };
    let ems = EmsParams::default();
    for cycle in common::standard_cycles() {
        let hard = run(design, &cycle, &ems, hard());
        let soft = run(design, &cycle, &ems, paper(33));
        let (h, s) = (&hard.result.summary, &soft.result.summary);
        println!(
            "60/15/70 {}: hard {:.4} L/100 km (C-rate {:.3}), paper {:.4} (C-rate {:.3}, {} pass)",
            cycle.name, h.fuel_l_per_100km, h.c_rate_min, s.fuel_l_per_100km, s.c_rate_min, soft.passes
        );
        assert!(s.constraints.all_ok(), "{}: {:?}", cycle.name, s.constraints);
        assert_eq!(soft.passes, 1, "{}", cycle.name);
        // The optimal paths never come near −3 C, but off the path a braking candidate that adds
        // engine charging can pass it at some grid states: the hard-limit DP clamps it (friction
        // brakes), the paper's penalises it, so the interpolated cost-to-go differs a little.
        // Measured: equal on the embedded NEDC, UDDS, HWFET and WLTC 3a; −0.093 % on the shared NEDC.
        assert!(
            (s.fuel_g - h.fuel_g).abs() <= 0.001 * h.fuel_g,
            "{}: paper {} g vs hard {} g",
            cycle.name,
            s.fuel_g,
            h.fuel_g
        );
    }
}

#[test]
fn at_the_c_rate_edge_the_paper_dp_meets_eq_23_and_converges_in_v_cp() {
    let nedc = hevco_sim::cycle::DriveCycle::nedc();
    let ems = EmsParams::default();
    let hard = run(EDGE, &nedc, &ems, hard());
    let first = run(EDGE, &nedc, &ems, paper(0));
    let fuel = |r: &DpRun| r.result.summary.fuel_l_per_100km;
    println!(
        "30/7.27/50 NEDC: hard-limit DP {:.4} L/100 km (C-rate {:.4}, friction {:.4} kWh); SoC-only pass {:.4} (C-rate {:.4})",
        fuel(&hard),
        hard.result.summary.c_rate_min,
        hard.result.summary.energy_kwh.friction_brake,
        fuel(&first),
        first.result.summary.c_rate_min
    );
    // With the SoC alone as the state the DP cannot plan the polarisation voltage, which decides the
    // last braking's C-rate by a few millivolts: the first pass breaks eq. 23.
    assert!(!first.result.summary.constraints.c_rate.ok);
    let mut fuels = Vec::new();
    for n_vcp in [9, 17, 33, 65] {
        let r = run(EDGE, &nedc, &ems, paper(n_vcp));
        println!(
            "  V_cp grid {n_vcp:>3}: {:.4} L/100 km, C-rate {:.4}, SoC_f {:.5}, {} passes",
            fuel(&r),
            r.result.summary.c_rate_min,
            r.result.summary.soc_final,
            r.passes
        );
        assert_eq!(r.passes, 2);
        assert!(
            r.result.summary.constraints.all_ok(),
            "{n_vcp}: {:?}",
            r.result.summary.constraints
        );
        // The hard-limit DP solves a relaxation (friction brakes allowed): it is a lower bound.
        assert!(fuel(&r) > fuel(&hard), "{n_vcp}: {} vs {}", fuel(&r), fuel(&hard));
        fuels.push(fuel(&r));
    }
    // Measured 2.8310 > 2.7932 > 2.7522 > 2.7396 L/100 km (129 points: 2.7338).
    assert!(fuels.windows(2).all(|w| w[1] < w[0]), "{fuels:?}");
    let (f33, f65) = (fuels[2], fuels[3]);
    assert!(
        f33 - f65 < 0.005 * f65,
        "33 points {f33} vs 65 points {f65}: measured 0.46 %"
    );
}

#[test]
fn under_bms_the_switch_changes_nothing() {
    let nedc = hevco_sim::cycle::DriveCycle::nedc();
    let ems = common::ems(20.0);
    for design in [EDGE, Design::PAPER_BEFORE] {
        let hard = run(design, &nedc, &ems, hard());
        let soft = run(design, &nedc, &ems, paper(33));
        assert_eq!(hard.pwr_ice_w, soft.pwr_ice_w, "{design:?}");
        assert_eq!(
            hard.result.summary.fuel_g.to_bits(),
            soft.result.summary.fuel_g.to_bits()
        );
    }
}

/// The NEDC sampled every 0.5 s (speeds interpolated linearly between its 1 s samples).
fn nedc_half_second() -> hevco_sim::cycle::DriveCycle {
    let c = hevco_sim::cycle::DriveCycle::nedc();
    let (time_s, speed) = (c.time_s(), c.speed_mps());
    let (mut t, mut v) = (Vec::new(), Vec::new());
    for i in 0..time_s.len() {
        if i > 0 {
            t.push(0.5 * (time_s[i - 1] + time_s[i]));
            v.push(0.5 * (speed[i - 1] + speed[i]));
        }
        t.push(time_s[i]);
        v.push(speed[i]);
    }
    let grade = vec![0.0; t.len()];
    hevco_sim::cycle::DriveCycle::new("nedc_0.5s", t, v, grade).expect("valid cycle")
}

#[test]
fn on_half_second_steps_the_dp_predicts_the_fuel_its_run_burns() {
    // The stage cost is fuel rate × Δt: on 1 s steps × and ÷ agree, on 0.5 s steps a ÷ would count
    // each step's fuel four times over. Measured: predicted 1.6 % above the forward run's fuel.
    let cycle = nedc_half_second();
    let r = run(
        Design::PAPER_BEFORE,
        &cycle,
        &EmsParams::default(),
        DpParams::default(),
    );
    let (fuel, predicted) = (r.result.summary.fuel_g, r.predicted_fuel_g);
    println!("0.5 s NEDC, 84/9/97: DP fuel {fuel:.2} g, predicted {predicted:.2} g");
    assert!(
        r.result.summary.constraints.all_ok(),
        "{:?}",
        r.result.summary.constraints
    );
    assert!(
        (predicted - fuel).abs() < 0.03 * fuel,
        "predicted {predicted} g vs {fuel} g"
    );
}

#[test]
fn a_soc_grid_that_ends_at_the_initial_soc_is_refused() {
    let nedc = hevco_sim::cycle::DriveCycle::nedc();
    let vehicle = common::vehicle(EDGE);
    let demand = WheelDemand::new(&vehicle.config.body, &nedc);
    let ems = EmsParams::default();
    for (lo, hi) in [(None, Some(ems.initial.soc)), (Some(ems.initial.soc), None)] {
        let params = DpParams {
            soc_grid_min: lo,
            soc_grid_max: hi,
            ..Default::default()
        };
        let e = dp_optimal(&vehicle, &params, &ems, &demand, &SimOptions::default()).unwrap_err();
        assert!(e.to_string().contains("dp SoC grid"), "{e}");
    }
}
