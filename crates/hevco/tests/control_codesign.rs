//! Issue 13: the control vector against dynamic programming, τ alone as the paper's inner loop, and
//! the sequential baseline. Figures measured with `hevco tune --ice-kw 60 --batt-kwh 15 --em-kw 70
//! --cycle C --json` (gap to DP, %): NEDC 1.28, UDDS 2.41, HWFET 2.17, WLTC class 3a 3.99 with the
//! vector (session 4, before the switch-off ratio and the braking charge: 1.14, 3.49, 2.42, 4.16);
//! 19.63, 18.75, 24.93, 20.46 with τ alone.

use std::ops::ControlFlow;

use hevco::config::Config;
use hevco::control::ControlConfig;
use hevco::study::Study;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::vehicle::Design;

const CYCLE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/cycles/");

fn shared(name: &str) -> DriveCycle {
    let path = format!("{CYCLE_DIR}{name}.csv");
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    DriveCycle::from_csv_reader(std::io::BufReader::new(file), name).unwrap()
}

fn study(config: Config, cycle: DriveCycle) -> Study {
    Study::new(config, default_engine_map(), default_motor_map(), cycle).unwrap()
}

const TUNE_DESIGN: Design = Design {
    ice_kw: 60.0,
    batt_kwh: 15.0,
    em_kw: 70.0,
};

fn tune_gap(config: Config, cycle: DriveCycle) -> (bool, f64) {
    let r = study(config, cycle).tune(TUNE_DESIGN).unwrap();
    let dp = r.dp_reference.expect("dp reference on by default");
    assert!(dp.dp_all_ok);
    (r.all_ok, dp.gap_pct)
}

#[test]
fn tuned_rules_are_within_five_percent_of_dp_on_four_cycles() {
    for (name, cycle, tau_alone_min) in [
        ("NEDC", DriveCycle::nedc(), 19.0),
        ("UDDS", shared("udds"), 18.0),
        ("HWFET", shared("hwfet"), 24.0),
        ("WLTC 3a", shared("wltc_class3a"), 20.0),
    ] {
        let (ok, gap) = tune_gap(Config::default(), cycle.clone());
        eprintln!("{name}: vector gap {gap:.2} %");
        assert!(ok, "{name}: constraints broken");
        assert!(gap <= 5.0, "{name}: gap {gap:.2} % (measured ≤ 3.99 %)");
        let paper = Config {
            control: ControlConfig::paper(),
            ..Config::default()
        };
        let (ok, gap_tau) = tune_gap(paper, cycle);
        assert!(ok, "{name}: τ alone breaks a constraint");
        assert!(gap_tau >= tau_alone_min, "{name}: τ alone gap {gap_tau:.2} %");
    }
}

#[test]
fn tau_alone_is_the_papers_inner_loop_bit_for_bit() {
    // The default study of session 2 (τ alone, before the control vector existed; the DC-DC sized to
    // the pack, as until session 7).
    let mut config = Config {
        control: ControlConfig::paper(),
        sequential_baseline: false,
        ..Config::default()
    };
    config.cost.dcdc_sizing = hevco_sim::cost::DcdcSizing::Pack;
    let r = study(config, DriveCycle::nedc())
        .run(|_| ControlFlow::Continue(()))
        .unwrap();
    assert_eq!(r.after.cost_eur, 14833.884328661352);
    assert_eq!(r.after.fuel_l_per_100km, 3.1934484416546205);
    assert_eq!(r.evaluations.simulations, 10997);
    assert!(r.sequential.is_none());
}

#[test]
fn default_study_keeps_the_cost_optimum_and_cuts_its_fuel_and_beats_the_sequential_design() {
    let r = study(Config::default(), DriveCycle::nedc())
        .run(|_| ControlFlow::Continue(()))
        .unwrap();
    assert!(r.after.all_ok);
    // The C-rate edge of the battery (7.27 kWh, 144 cells, as 7.24 kWh under the pack-sized DC-DC of
    // sessions 1–6, 14 833.88 €), with less fuel than τ alone (2.830 against 3.193 L/100 km). Sized to
    // the motor, the converter costs 5 711 € of the 15 361 €.
    assert_eq!(r.after.cost_eur, 15361.12469769903);
    assert!(
        r.after.fuel_l_per_100km < 0.9 * 3.1934484416546205,
        "{}",
        r.after.fuel_l_per_100km
    );
    // At that edge the rules meet −3 C at the last braking by charging while braking from high
    // speed (`brake_charge_fraction`), as DP does. The reference is the DP under the study's own
    // formulation (`paper`: regeneration into the pack, eq. 23 measured; issue 25): measured gap
    // 2.83 % (4.43 % against the DP with eq. 23 a hard limit, before issue 25).
    let dp = r.dp_reference.unwrap();
    let gap = dp.gap_pct;
    assert!(gap <= 5.0, "gap {gap:.2} % (measured 2.83 %)");
    // The rules end lower in the charge band than the DP: at equal stored energy (charge-corrected
    // fuel) the gap is 3.59 % (4.98 % against the hard-limit DP).
    assert!(!dp.dp_hard_c_rate_limit && dp.dp_all_ok);
    assert!(
        dp.gap_pct_corrected > gap && dp.gap_pct_corrected <= 5.6,
        "charge-corrected gap {:.2} % (measured 3.59 %)",
        dp.gap_pct_corrected
    );
    let c_rate = r.margins_after.iter().find(|m| m.id == "c_rate").unwrap();
    assert!(c_rate.margin >= 0.0 && c_rate.margin < 1e-3, "{c_rate:?}");
    let seq = r.sequential.expect("the sequential baseline runs by default");
    // With the paper's rules fixed at τ = 20 s no design of the box sustains charge: stage 1 ends on
    // the least-violating design, and tuning its control afterwards cannot repair its battery.
    assert!(!seq.feasible_found);
    assert!(
        !seq.after.all_ok,
        "the sequential design breaks eq. 23 whatever its control"
    );
    // So the comparison is of the objective with its penalties: the derived penalty base (the
    // box's cost range + 1 €) puts the infeasible sequential design above the feasible nested one
    // by at least that base; and it is dearer and burns more even before its penalties (README:
    // 15 929 € against 14 834 €, 2.999 against 2.839 L/100 km).
    let s = study(Config::default(), DriveCycle::nedc());
    assert!(
        seq.after.objective >= r.after.objective + s.penalty_base_eur(),
        "sequential {} €, nested {} €, base {} €",
        seq.after.objective,
        r.after.objective,
        s.penalty_base_eur()
    );
    assert!(
        seq.after.cost_eur > r.after.cost_eur,
        "{} € ≤ {} €",
        seq.after.cost_eur,
        r.after.cost_eur
    );
    assert!(seq.after.fuel_l_per_100km > r.after.fuel_l_per_100km);
    assert_eq!(
        r.after.objective, r.after.cost_eur,
        "the nested optimum pays no penalty"
    );
}

#[test]
fn one_step_off_the_c_rate_edge_the_tuned_rules_are_within_five_percent_of_dp() {
    let r = study(Config::default(), DriveCycle::nedc())
        .tune(Design {
            ice_kw: 30.0,
            batt_kwh: 7.35,
            em_kw: 50.0,
        })
        .unwrap();
    assert!(r.all_ok);
    let gap = r.dp_reference.unwrap().gap_pct;
    assert!(gap <= 5.0, "gap {gap:.2} % (measured 2.83 %)");
}

#[test]
fn a_wider_tau_bound_reaches_below_one_second_and_saves_fuel_at_the_optimum() {
    // The default study's tuned τ sits on the 1 s bound of `[bounds] tau_s`; `[control] tau_s`
    // widens it for the vector search alone. Measured at 30 / 7.268 / 50 (the optimum of session 4,
    // the same 144 cells as today's 7.243): 2.8200 L/100 km with τ = 1.03 s, 2.8078 with τ = 0.40 s
    // (session 4, before the braking charge: 2.9755 and 2.9138).
    let edge = Design {
        ice_kw: 30.0,
        batt_kwh: 7.268111989491755,
        em_kw: 50.0,
    };
    let narrow = study(Config::default(), DriveCycle::nedc()).tune(edge).unwrap();
    let mut config = Config::default();
    config.control.tau_s = Some([0.1, 1000.0]);
    let wide = study(config, DriveCycle::nedc()).tune(edge).unwrap();
    assert!(narrow.all_ok && wide.all_ok);
    let tau = |r: &hevco::study::TuneResult| r.control["tau_s"];
    assert!(
        tau(&narrow) >= 1.0 && tau(&wide) < 1.0,
        "{} {}",
        tau(&narrow),
        tau(&wide)
    );
    assert!(
        wide.fuel_l_per_100km < 0.998 * narrow.fuel_l_per_100km,
        "{} vs {} (measured −0.44 %)",
        wide.fuel_l_per_100km,
        narrow.fuel_l_per_100km
    );
}

#[test]
fn tune_rejects_a_vector_without_tau_and_bounds_outside_ems() {
    let mut config = Config::default();
    config.control.tune = vec![hevco::control::ControlParam::EngineOnFraction];
    let e = config.validate().unwrap_err().to_string();
    assert!(e.contains("control.tune") && e.contains("tau_s"), "{e}");
    let mut config = Config::default();
    config.control.charge_trigger_soc = Some([0.6, 0.85]);
    let e = config.validate().unwrap_err().to_string();
    assert!(e.contains("control.charge_trigger_soc"), "{e}");
    let mut config = Config::default();
    config.control.tau_s = Some([0.0, 1000.0]);
    let e = config.validate().unwrap_err().to_string();
    assert!(e.contains("control.tau_s"), "{e}");
}
