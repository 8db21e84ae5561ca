//! ECMS: charge sustaining with the equivalence factor found by bisection, on the NEDC and every
//! shared cycle, for the paper's "before" design and a small one; its fuel is bounded below by the
//! DP's (asserted) and compared with the rules at their best τ (reported).
//!
//! Run with `cargo test --release -p hevco-sim --test ecms -- --nocapture` to see the figures.

mod common;

use hevco_sim::control::{Strategy, StrategyConfig};
use hevco_sim::dp::{dp_optimal, DpParams};
use hevco_sim::ecms::{ecms_charge_sustaining, EcmsParams};
use hevco_sim::ems::EmsParams;
use hevco_sim::sim::{run_controller, simulate_demand, simulate_with, ControllerSpec, SimOptions};
use hevco_sim::vehicle::{Design, WheelDemand};

fn small() -> Design {
    Design {
        ice_kw: 30.0,
        em_kw: 50.0,
        batt_kwh: 3.0,
    }
}

#[test]
fn ecms_is_charge_sustaining_and_above_the_dp_bound_on_every_cycle() {
    let options = SimOptions::default();
    // Under `bms`, as the rules it is compared with (30/3/50 breaks eq. 23 under `paper` whatever
    // the controller: `braking_rule.rs`).
    let ems = common::ems(20.0);
    for (design_name, design) in [
        ("before_84_9_97", Design::PAPER_BEFORE),
        ("small_30_3_50", small()),
    ] {
        let vehicle = common::vehicle(design);
        for cycle in common::standard_cycles() {
            let demand = WheelDemand::new(&vehicle.config.body, &cycle);
            let what = format!("{design_name} {}", cycle.name);
            let run = ecms_charge_sustaining(&vehicle, &EcmsParams::default(), &ems, &demand, &options)
                .expect("valid ECMS");
            let s = &run.result.summary;
            assert!(s.constraints.all_ok(), "{what}: {:?}", s.constraints);
            assert!(
                s.energy_kwh.balance_residual.abs() < 1e-9 * (s.energy_kwh.fuel + s.energy_kwh.battery_out)
            );
            let dp = dp_optimal(&vehicle, &DpParams::default(), &ems, &demand, &options).expect("valid DP");
            let fuel_dp = dp.result.summary.fuel_g;
            let best_rule = (0..40)
                .map(|i| 10f64.powf(3.0 * i as f64 / 39.0))
                .filter_map(|tau_s| {
                    let r =
                        simulate_demand(&vehicle, &common::ems(tau_s), &demand, &options).expect("valid run");
                    r.summary.constraints.all_ok().then_some(r.summary.fuel_g)
                })
                .fold(f64::INFINITY, f64::min);
            println!(
                "{what}: ECMS s = {:.3} ({} runs) {:.2} g (SoC_f {:.4}); DP {fuel_dp:.2} g (+{:.2} %); rules best τ {best_rule:.2} g",
                run.s,
                run.iterations,
                s.fuel_g,
                s.soc_final,
                100.0 * (s.fuel_g / fuel_dp - 1.0)
            );
            // The DP is the optimum up to its grids and the ε₀/2 it may leave in the pack.
            assert!(
                s.fuel_g >= fuel_dp * (1.0 - 0.005),
                "{what}: ECMS {} g < DP {fuel_dp} g",
                s.fuel_g
            );
            // And from above: ECMS is near-optimal on these cycles (measured: at most +1.42 %, the
            // paper's before design on the built-in NEDC; +0.05 … +1.30 % elsewhere).
            assert!(
                s.fuel_g <= fuel_dp * 1.015,
                "{what}: ECMS {} g more than 1.5 % above DP {fuel_dp} g",
                s.fuel_g
            );
        }
    }
}

#[test]
fn a_dearer_battery_ends_with_more_charge() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    let soc_final = |s: f64| {
        let params = EcmsParams {
            s: Some(s),
            ..Default::default()
        };
        let r = simulate_with(
            &vehicle,
            &ControllerSpec::Ecms {
                ecms: params,
                ems: EmsParams::default(),
            },
            &demand,
            &SimOptions::default(),
        )
        .expect("valid ECMS");
        r.summary.soc_final
    };
    let socs: Vec<f64> = [1.0, 2.5, 3.2, 4.0, 8.0].into_iter().map(soc_final).collect();
    assert!(socs.windows(2).all(|w| w[1] >= w[0]), "{socs:?}");
    assert!(socs[0] < 0.8 && socs[4] > 0.8, "{socs:?}");
}

#[test]
fn run_controller_dispatches_every_strategy() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    let ems = EmsParams::default();
    let options = SimOptions::default();
    let config: StrategyConfig =
        toml::from_str("strategy = \"ecms\"\n[ecms]\nn_candidates = 31\n").expect("valid config");
    assert_eq!(config.strategy(), Strategy::Ecms);
    let params = config.ecms().expect("the ECMS settings");
    assert_eq!(params.n_candidates, 31);
    let ecms = run_controller(&vehicle, &config, &ems, &demand, &options).expect("valid run");
    let direct = ecms_charge_sustaining(&vehicle, params, &ems, &demand, &options).expect("valid run");
    assert_eq!(ecms.result, direct.result);
    assert_eq!(ecms.ecms_s, Some(direct.s));
    let rule =
        run_controller(&vehicle, &StrategyConfig::default(), &ems, &demand, &options).expect("valid run");
    assert_eq!(
        rule.result,
        simulate_demand(&vehicle, &ems, &demand, &options).expect("valid run")
    );
    let dp_config = StrategyConfig::Dp {
        dp: DpParams {
            n_soc: 51,
            n_control: 21,
            ..Default::default()
        },
    };
    let dp = run_controller(&vehicle, &dp_config, &ems, &demand, &options).expect("valid run");
    assert!(dp.dp_predicted_fuel_g.is_some() && dp.result.summary.constraints.all_ok());
    assert!(dp.result.summary.fuel_g < rule.result.summary.fuel_g);
    let err = "fuzzy".parse::<Strategy>().expect_err("unknown strategy");
    assert!(err.to_string().contains("rule, ecms, dp"), "{err}");
    let err =
        toml::from_str::<StrategyConfig>("strategy = \"ecms\"\n[ecms]\nsss = 1\n").expect_err("unknown key");
    assert!(err.to_string().contains("sss"), "{err}");
}

#[test]
fn bad_ecms_parameters_are_errors_naming_the_key() {
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let demand = WheelDemand::new(&vehicle.config.body, &hevco_sim::cycle::DriveCycle::nedc());
    for (params, key) in [
        (
            EcmsParams {
                s: Some(-1.0),
                ..Default::default()
            },
            "ecms.s",
        ),
        (
            EcmsParams {
                s_min: 5.0,
                s_max: 2.0,
                ..Default::default()
            },
            "ecms.s_min",
        ),
        (
            EcmsParams {
                n_candidates: 0,
                ..Default::default()
            },
            "ecms.n_candidates",
        ),
    ] {
        let err = ecms_charge_sustaining(
            &vehicle,
            &params,
            &EmsParams::default(),
            &demand,
            &SimOptions::default(),
        )
        .expect_err("invalid parameters");
        assert!(err.to_string().contains(key), "{err}");
    }
}

#[test]
fn a_controller_config_holds_its_own_settings_only() {
    let read = |text: &str| toml::from_str::<StrategyConfig>(text).map_err(|e| e.to_string());
    assert_eq!(read(""), Ok(StrategyConfig::Rule));
    assert_eq!(read("strategy = \"rule\"\n"), Ok(StrategyConfig::Rule));
    assert_eq!(
        read("strategy = \"dp\"\n"),
        Ok(StrategyConfig::defaults(Strategy::Dp))
    );
    // Another controller's table is refused, naming it and what the strategy allows.
    for (text, key, allowed) in [
        (
            "strategy = \"rule\"\n[dp]\nn_soc = 101\n",
            "`dp`",
            "`strategy` alone",
        ),
        ("[ecms]\ns_max = 5\n", "`ecms`", "`strategy` alone"),
        (
            "strategy = \"ecms\"\n[dp]\nn_soc = 101\n",
            "`dp`",
            "`strategy` and `ecms`",
        ),
    ] {
        let err = read(text).expect_err(text);
        assert!(err.contains(key) && err.contains(allowed), "{text}: {err}");
    }
    // ... unless it holds that controller's defaults (results folders' config.toml of earlier versions).
    let defaults = "strategy = \"rule\"\n[dp]\nn_soc = 201\n[ecms]\ns_max = 20.0\n";
    assert_eq!(read(defaults), Ok(StrategyConfig::Rule));
    let err = read("strategy = \"dp\"\n[dp]\nn_sco = 101\n").expect_err("unknown key");
    assert!(err.contains("n_sco") && err.contains("line 3"), "{err}");
    let err = read("strategy = \"dp\"\nmystery = 1\n").expect_err("unknown key");
    assert!(
        err.contains("mystery") && err.contains("`strategy`, `ecms`, `dp`"),
        "{err}"
    );
    // Written and read back: the tag and the chosen controller's table only.
    for strategy in Strategy::ALL {
        let config = StrategyConfig::defaults(strategy);
        let text = toml::to_string(&config).expect("serialisable");
        assert_eq!(
            text.contains("[ecms]") || text.contains("[dp]"),
            strategy.settings_key().is_some(),
            "{text}"
        );
        assert_eq!(read(&text), Ok(config), "{text}");
        let json = serde_json::to_string(&config).expect("serialisable");
        assert_eq!(
            serde_json::from_str::<StrategyConfig>(&json).ok(),
            Some(config),
            "{json}"
        );
    }
    // A front-end's --ems: the settings kept for the same controller, the defaults for another.
    let dp = read("strategy = \"dp\"\n[dp]\nn_soc = 101\n").expect("valid");
    assert_eq!(dp.with_strategy(Strategy::Dp), dp);
    assert_eq!(dp.with_strategy(Strategy::Rule), StrategyConfig::Rule);
}
