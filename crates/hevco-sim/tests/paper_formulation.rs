//! The `paper` formulation (the default) by its behaviour, whatever the bits (those are pinned by
//! `exact_results.rs`): on every built-in cycle and named design, the energy books balance, the modes'
//! times fill the cycle and standstill is exactly the time the wheels stand; eq. 23's C-rate is
//! *measured* (the trace's lowest C-rate, beyond −3 C when the braking asks for it), not clamped as
//! under `bms`; and the C-rate flag and its violation agree on every run.

mod common;

use hevco_sim::cycles::BUILTIN;
use hevco_sim::ems::{EmsParams, Formulation, Mode};
use hevco_sim::sim::{simulate_demand, SimOptions, SimSummary};
use hevco_sim::time_loop::C_RATE_SLACK;
use hevco_sim::vehicle::{Design, WheelDemand};

/// Every built-in cycle × named design × (the paper's rules at τ 20 s, a tuned vector, the paper's
/// rules under `bms`): the demand, the summary and the lowest C-rate of the trace.
fn runs() -> Vec<(String, WheelDemand, EmsParams, SimSummary, f64)> {
    let options = SimOptions {
        record_trace: true,
        ..Default::default()
    };
    let mut out = Vec::new();
    for builtin in &BUILTIN {
        let cycle = builtin.cycle();
        for (design_name, design) in common::designs() {
            let v = common::vehicle(design);
            let demand = WheelDemand::new(&v.config.body, &cycle);
            for (ems_name, ems) in [
                ("paper_tau20", common::ems_paper(20.0)),
                ("paper_vector", EmsParams::from(common::tuned_vector())),
                ("bms_tau20", common::ems(20.0)),
            ] {
                let r = simulate_demand(&v, &ems, &demand, &options).expect("valid run");
                let trace = r.trace.expect("traced");
                let c_lo = trace.c_rate.iter().copied().fold(0.0, f64::min);
                let name = format!("{}/{design_name}/{ems_name}", builtin.name);
                out.push((name, demand.clone(), ems, r.summary, c_lo));
            }
        }
    }
    out
}

#[test]
fn books_balance_and_the_modes_fill_the_cycle() {
    for (name, demand, ems, s, _) in runs() {
        if ems.formulation != Formulation::Paper {
            continue;
        }
        let b = &s.energy_kwh;
        let scale = b.fuel + b.battery_out + b.traction_wheel;
        assert!(
            b.sources_minus_sinks().abs() <= 1e-9 * scale,
            "{name}: residual {} kWh of {scale}",
            b.sources_minus_sinks()
        );
        let kwh = |f: &dyn Fn(f64) -> bool| {
            demand
                .steps
                .iter()
                .filter(|st| f(st.pwr_wheel_w))
                .map(|st| st.pwr_wheel_w * st.dt_s)
                .sum::<f64>()
                / 3.6e6
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(b.traction_wheel, kwh(&|p| p > 0.0)), "{name}: traction");
        assert!(close(b.braking_wheel, kwh(&|p| p <= 0.0)), "{name}: braking");
        let total: f64 = s.mode_time_s.iter().sum();
        assert!(
            close(total, demand.duration_s),
            "{name}: modes {total} s of {} s",
            demand.duration_s
        );
        let standing: f64 = demand
            .steps
            .iter()
            .filter(|st| st.spd_wheel_rad_s <= 0.0)
            .map(|st| st.dt_s)
            .sum();
        assert!(
            close(s.mode_time_s[Mode::Standstill as usize], standing),
            "{name}: standstill"
        );
        // Fuel is burnt exactly when a mode with the engine ran.
        let engine_s: f64 = [
            Mode::HybridTraction,
            Mode::EngineTraction,
            Mode::EngineTractionCharging,
            Mode::HybridCharging,
        ]
        .iter()
        .map(|m| s.mode_time_s[*m as usize])
        .sum();
        assert_eq!(
            s.fuel_g > 0.0,
            engine_s > 0.0,
            "{name}: fuel {} g, engine {engine_s} s",
            s.fuel_g
        );
    }
}

#[test]
fn eq_23_is_measured_under_paper_and_clamped_under_bms() {
    let mut beyond = Vec::new();
    for (name, _, ems, s, c_lo) in runs() {
        let c = &s.constraints.c_rate;
        // The summary's lowest C-rate is the trace's, and flag and violation agree.
        assert_eq!(s.c_rate_min, c_lo, "{name}");
        assert_eq!(c.value, c_lo, "{name}");
        assert_eq!(c.ok, c_lo >= -3.0 - C_RATE_SLACK, "{name}: {c_lo}");
        assert_eq!(
            c.ok,
            c.violation == 0.0,
            "{name}: ok {} with violation {}",
            c.ok,
            c.violation
        );
        if !c.ok {
            assert_eq!(c.violation, -3.0 - c_lo, "{name}: counted from the limit");
        }
        match ems.formulation {
            Formulation::Bms => assert!(c_lo >= -3.0 - C_RATE_SLACK, "{name}: clamped, {c_lo}"),
            Formulation::Paper => {
                if c_lo < -3.0 {
                    beyond.push((name, c_lo));
                }
            }
        }
    }
    // The README's case: the paper's before design at τ = 20 s charges at −3.92 C on the NEDC.
    let before = beyond
        .iter()
        .find(|(n, _)| n == "nedc/before_84_9_97/paper_tau20")
        .unwrap_or_else(|| panic!("the before design stays within −3 C: {beyond:?}"));
    assert!((before.1 + 3.92).abs() < 0.005, "{before:?}");
    // The 3 kWh pack cannot take the NEDC's braking at −3 C whatever the rules.
    assert!(
        beyond.iter().any(|(n, _)| n.starts_with("nedc/small_30_3_50/")),
        "{beyond:?}"
    );
}

#[test]
fn a_demand_whose_times_and_steps_differ_in_length_is_refused() {
    let v = common::vehicle(Design::PAPER_BEFORE);
    let mut demand = WheelDemand::new(&v.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    demand.time_s.pop();
    for record_trace in [false, true] {
        let options = SimOptions {
            record_trace,
            ..Default::default()
        };
        let err = simulate_demand(&v, &EmsParams::default(), &demand, &options).expect_err("refused");
        let text = err.to_string();
        assert!(
            text.contains("time_s") && text.contains("1179 times for 1180 steps"),
            "{text}"
        );
    }
    // An empty demand with one time is refused too; an empty one with none runs.
    let mut empty = demand.clone();
    empty.steps.clear();
    empty.time_s = vec![1.0];
    assert!(simulate_demand(&v, &EmsParams::default(), &empty, &SimOptions::default()).is_err());
    empty.time_s.clear();
    assert!(simulate_demand(&v, &EmsParams::default(), &empty, &SimOptions::default()).is_ok());
}
