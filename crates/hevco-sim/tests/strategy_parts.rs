//! The controllers' shared parts by their specification (issue 23, survivors of hevco-sim's shard
//! 22/200, `tests/README.md`): a `[controller]` table is read as written (strategy and its own
//! table), and ECMS never asks the motor for more than its limit when the demand exceeds it.

mod common;

use hevco_sim::control::{Strategy, StrategyConfig};
use hevco_sim::ecms::EcmsParams;
use hevco_sim::ems::EmsParams;
use hevco_sim::sim::{simulate_with, ControllerSpec, SimOptions};
use hevco_sim::vehicle::Design;

#[test]
fn a_controller_table_is_read_as_written() {
    let c: StrategyConfig = toml::from_str("strategy = \"dp\"\n[dp]\nn_soc = 101\n").expect("valid");
    assert_eq!(c.strategy(), Strategy::Dp);
    match c {
        StrategyConfig::Dp { dp } => assert_eq!(dp.n_soc, 101),
        other => panic!("{other:?}"),
    }
    let c: StrategyConfig = toml::from_str("strategy = \"ecms\"\n").expect("valid");
    assert_eq!(c.strategy(), Strategy::Ecms);
    let c: StrategyConfig = toml::from_str("").expect("valid");
    assert_eq!(c.strategy(), Strategy::Rule);
    assert!(toml::from_str::<StrategyConfig>("strategy = \"fuzzy\"\n").is_err());
}

#[test]
fn ecms_keeps_the_motor_within_its_limit_when_the_demand_exceeds_it() {
    // A 50 kW motor and 70–90 kW of traction at 20 m/s: every candidate whose motor share would pass
    // the motor's limit is moved back to it, so the motor never delivers more than 50 kW at the wheel.
    let v = common::vehicle(Design {
        ice_kw: 84.0,
        batt_kwh: 9.0,
        em_kw: 50.0,
    });
    let demand = common::tiny_demand(&v, &[(20.0, 70_000.0), (20.0, 90_000.0), (20.0, 80_000.0)]);
    let options = SimOptions {
        record_trace: true,
        ..Default::default()
    };
    for s in [0.5, 2.0, 5.0] {
        let spec = ControllerSpec::Ecms {
            ecms: EcmsParams {
                s: Some(s),
                ..EcmsParams::default()
            },
            ems: EmsParams::default(),
        };
        let r = simulate_with(&v, &spec, &demand, &options).expect("runs");
        let t = r.trace.expect("traced");
        for i in 0..t.len() {
            assert!(
                t.pwr_em_w[i] <= 50_000.0 + 1e-6,
                "s = {s}, step {i}: motor {} W",
                t.pwr_em_w[i]
            );
            assert!(
                t.pwr_ice_w[i] > 0.0,
                "s = {s}, step {i}: the engine supplies the rest"
            );
        }
    }
}
