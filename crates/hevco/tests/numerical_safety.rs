//! Extreme designs at every corner of the bounds, and far outside them, give finite, penalised results
//! with recorded violations — never NaN or infinity in the optimizer's archive.

mod common;

use common::study;
use hevco::config::Config;
use hevco::study::DesignPoint;
use hevco_sim::ems::Formulation;

#[test]
fn every_corner_of_the_bounds_is_finite() {
    for formulation in Formulation::ALL {
        every_corner_is_finite_under(formulation);
    }
}

fn every_corner_is_finite_under(formulation: Formulation) {
    let mut config = Config::default();
    config.ems.formulation = formulation;
    config.inner.max_evaluations = 12;
    config.inner.archive_size = 4;
    let s = study(config.clone());
    let b = config.bounds;
    let mut index = 0;
    for ice in b.ice_kw {
        for batt in b.batt_kwh {
            for em in b.em_kw {
                let e = s.evaluate(index, &[ice, batt, em]);
                index += 1;
                assert!(
                    e.objective.is_finite() && e.fuel_l_per_100km.is_finite() && e.cost_eur.is_finite(),
                    "{e:?}"
                );
                for tau_s in b.tau_s {
                    let o = s
                        .outcome(&DesignPoint {
                            ice_kw: ice,
                            batt_kwh: batt,
                            em_kw: em,
                            tau: hevco_sim::ems::Tau::from_s(tau_s),
                            control: Default::default(),
                        })
                        .unwrap();
                    assert!(o.objective.is_finite(), "{o:?}");
                    let sm = &o.summary;
                    for v in [
                        sm.fuel_l_per_100km,
                        sm.soc_final,
                        sm.soc_min,
                        sm.soc_max,
                        sm.c_rate_min,
                        sm.energy_kwh.balance_residual,
                    ] {
                        assert!(v.is_finite(), "{sm:?}");
                    }
                    // The C-rate flag says what the number says; only a battery management system
                    // (`bms`) clamps charging so that it can never fail.
                    let c_ok = sm.c_rate_min >= config.constraints.c_rate_min - 1e-9;
                    assert_eq!(o.constraints.c_rate, c_ok, "{formulation:?} {sm:?}");
                    if formulation == Formulation::Bms {
                        assert!(c_ok, "bms clamps charging at the C-rate limit: {sm:?}");
                    }
                }
            }
        }
    }
}

#[test]
fn designs_far_outside_the_bounds_are_penalised_not_errors() {
    let mut config = Config::default();
    config.bounds.ice_kw = [0.5, 2000.0];
    // The battery's lower bound stays at the 48 V pack `Config::validate` requires (14 cells); the probes
    // below evaluate smaller packs directly (`evaluate` takes any point).
    config.bounds.batt_kwh = [0.71, 500.0];
    config.bounds.em_kw = [0.5, 2000.0];
    config.inner.max_evaluations = 12;
    config.inner.archive_size = 4;
    let s = study(config);
    // A 1 kW engine, 1 kW motor and a one-cell pack cannot drive the NEDC: infeasible, finite, and the
    // pack's SoC stays within [0, 1] to one step.
    // Below the model's own range (0.5 kW): the design cannot be built; it gets the finite
    // "unbuildable" objective.
    let e = s.evaluate(0, &[0.5, 0.01, 0.5]);
    assert_eq!(e.objective, hevco::study::UNBUILDABLE_OBJECTIVE);
    assert!(!e.feasible);
    for x in [[1.0, 0.05, 1.0], [2000.0, 500.0, 2000.0], [1.0, 500.0, 2000.0]] {
        let e = s.evaluate(0, &x);
        assert!(e.objective.is_finite(), "{x:?} → {e:?}");
        let o = s.outcome(&e.design).unwrap();
        assert!(
            o.summary.soc_min > -0.01 && o.summary.soc_max < 1.01,
            "{:?}",
            o.summary
        );
        if x[2] < 2.0 {
            assert!(!o.all_ok && !o.constraints.power_demand_met, "{x:?}");
            assert!(o.objective > 10_000.0, "penalised: {}", o.objective);
        }
    }
}
