//! One braking rule for every controller (issue 25 case 4): the rules, the ECMS and the DP judge a
//! design feasible or not by the same eq. 23. Under `paper` braking goes to the pack as the rules'
//! regenerative-braking mode has it and the charging C-rate is measured, so the paper's design
//! 30 / 3 / 50 on the NEDC breaks eq. 23 whatever the controller (ECMS and DP used to clamp charging
//! at −3 C and call it feasible); under `bms` every controller clamps, so none breaks it. The clamp
//! stays available to ECMS and DP as an explicit option (`hard_c_rate_limit = Some(true)`).

mod common;

use hevco_sim::control::StrategyConfig;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::dp::DpParams;
use hevco_sim::ecms::EcmsParams;
use hevco_sim::ems::{EmsParams, Formulation};
use hevco_sim::sim::{run_controller, SimOptions, SimResult};
use hevco_sim::vehicle::{Design, WheelDemand};

const SMALL: Design = Design {
    ice_kw: 30.0,
    batt_kwh: 3.0,
    em_kw: 50.0,
};

/// A pack large enough for the NEDC's braking within −3 C (the rules' optimum is 7.24 kWh; the ECMS,
/// without foresight, needs a little more: −3.004 C at 7.24, −2.985 at 7.3, measured).
const LARGE: Design = Design {
    ice_kw: 30.0,
    batt_kwh: 7.5,
    em_kw: 50.0,
};

fn controllers(hard: Option<bool>) -> [(&'static str, StrategyConfig); 3] {
    [
        ("rule", StrategyConfig::Rule),
        (
            "ecms",
            StrategyConfig::Ecms {
                ecms: EcmsParams {
                    hard_c_rate_limit: hard,
                    ..Default::default()
                },
            },
        ),
        (
            "dp",
            StrategyConfig::Dp {
                dp: DpParams {
                    hard_c_rate_limit: hard,
                    ..Default::default()
                },
            },
        ),
    ]
}

fn run(design: Design, strategy: &StrategyConfig, ems: &EmsParams) -> SimResult {
    let vehicle = common::vehicle(design);
    let demand = WheelDemand::new(&vehicle.config.body, &DriveCycle::nedc());
    run_controller(&vehicle, strategy, ems, &demand, &SimOptions::default())
        .expect("valid run")
        .result
}

#[test]
fn under_paper_every_controller_measures_eq_23() {
    let ems = common::ems_paper(20.0);
    for (name, strategy) in controllers(None) {
        assert!(!strategy.clamps_charging(Formulation::Paper), "{name}");
        let small = run(SMALL, &strategy, &ems).summary;
        assert!(
            !small.constraints.c_rate.ok && small.c_rate_min < -3.5,
            "{name} at 30/3/50 under paper: lowest C-rate {} should break −3",
            small.c_rate_min
        );
        assert!(!small.constraints.all_ok(), "{name}");
        let large = run(LARGE, &strategy, &ems).summary;
        assert!(
            large.constraints.c_rate.ok,
            "{name} at 30/7.5/50 under paper: lowest C-rate {}",
            large.c_rate_min
        );
        if name != "rule" {
            // The rules at an untuned τ miss charge sustaining; the study tunes them.
            assert!(large.constraints.all_ok(), "{name}: {:?}", large.constraints);
        }
    }
}

#[test]
fn under_bms_and_on_request_the_clamp_holds_for_every_controller() {
    let bms = common::ems(20.0);
    for (name, strategy) in controllers(None) {
        assert!(strategy.clamps_charging(Formulation::Bms), "{name}");
        let small = run(SMALL, &strategy, &bms).summary;
        assert!(
            small.constraints.c_rate.ok && small.c_rate_min >= -3.0 - 1e-9,
            "{name} at 30/3/50 under bms: lowest C-rate {}",
            small.c_rate_min
        );
    }
    // The explicit option: ECMS and DP clamp under `paper` too (the behaviour before issue 25).
    let paper = common::ems_paper(20.0);
    for (name, strategy) in controllers(Some(true)).into_iter().skip(1) {
        assert!(strategy.clamps_charging(Formulation::Paper), "{name}");
        let small = run(SMALL, &strategy, &paper).summary;
        assert!(
            small.constraints.c_rate.ok,
            "{name} with hard_c_rate_limit at 30/3/50: lowest C-rate {}",
            small.c_rate_min
        );
    }
}

#[test]
fn the_option_reads_from_toml_and_defaults_to_the_formulation() {
    let ecms: EcmsParams = toml::from_str("hard_c_rate_limit = true").expect("valid");
    assert_eq!(ecms.hard_c_rate_limit, Some(true));
    let dp: DpParams = toml::from_str("n_soc = 101").expect("valid");
    assert_eq!(dp.hard_c_rate_limit, None);
    let paper = EmsParams::default();
    assert!(!paper.planner_clamps(None) && paper.planner_clamps(Some(true)));
    let bms = paper.with_formulation(Formulation::Bms);
    // Under `bms` the plant's battery management clamps whatever the controller asks.
    assert!(bms.planner_clamps(None) && bms.planner_clamps(Some(false)));
}
