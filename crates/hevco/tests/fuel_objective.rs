//! `[objective] fuel = "raw" | "corrected"`: which fuel figure the inner objective J₁ and the `fuel`
//! outer objective use. The default is raw (results unchanged); "corrected" swaps in the
//! charge-corrected figure and nothing else (the penalties are the same).

mod common;

use common::study;
use hevco::config::{Config, FuelBasis, ObjectiveKind};
use hevco::study::DesignPoint;

fn before(config: &Config) -> DesignPoint {
    DesignPoint {
        ice_kw: config.design.ice_kw,
        batt_kwh: config.design.batt_kwh,
        em_kw: config.design.em_kw,
        tau: config.ems.rules.tau,
        control: hevco::control::RuleControl::of(&config.ems),
    }
}

#[test]
fn the_key_parses_and_defaults_to_raw() {
    assert_eq!(Config::default().objective.fuel, FuelBasis::Raw);
    let config = Config::from_toml_str("[objective]\nfuel = \"corrected\"\n", "test.toml").expect("valid");
    assert_eq!(config.objective.fuel, FuelBasis::Corrected);
    let err = Config::from_toml_str("[objective]\nfuel = \"net\"\n", "test.toml").expect_err("refused");
    assert!(err.to_string().contains("fuel"), "{err}");
}

#[test]
fn the_corrected_objective_changes_the_inner_objective_by_the_correction() {
    let raw = study(Config::default());
    let point = before(raw.config());
    let (_, mix) = raw.simulate_mix(&point).expect("runs");
    let s = &mix.summaries[0];
    // The default before design ends above its initial SoC: corrected < raw.
    assert!(s.soc_final > s.soc_initial, "{} → {}", s.soc_initial, s.soc_final);
    assert!(mix.fuel_l_per_100km_corrected < mix.fuel_l_per_100km - 0.01);
    assert_eq!(mix.fuel_l_per_100km_corrected, s.fuel_l_per_100km_corrected);

    let mut config = Config::default();
    config.objective.fuel = FuelBasis::Corrected;
    let corrected = study(config);
    let j_raw = raw.inner_objective(&mix);
    let j_corrected = corrected.inner_objective(&mix);
    let shift = mix.fuel_l_per_100km_corrected - mix.fuel_l_per_100km;
    assert!(
        (j_corrected - j_raw - shift).abs() < 1e-12,
        "J₁ raw {j_raw}, corrected {j_corrected}, correction {shift}"
    );
    // The outcome reports both figures whatever the basis.
    let outcome = corrected.outcome(&point).expect("runs");
    assert_eq!(outcome.fuel_l_per_100km, mix.fuel_l_per_100km);
    assert_eq!(outcome.fuel_l_per_100km_corrected, mix.fuel_l_per_100km_corrected);
    assert_eq!(
        outcome.per_cycle[0].fuel_l_per_100km_corrected,
        mix.fuel_l_per_100km_corrected
    );
}

#[test]
fn the_fuel_objective_kind_uses_the_chosen_basis() {
    let mut config = Config::default();
    config.objective.kind = ObjectiveKind::Fuel;
    let raw = study(config.clone());
    config.objective.fuel = FuelBasis::Corrected;
    let corrected = study(config);
    let point = before(raw.config());
    let (o_raw, o_corrected) = (
        raw.outcome(&point).expect("runs"),
        corrected.outcome(&point).expect("runs"),
    );
    let shift = o_raw.fuel_l_per_100km_corrected - o_raw.fuel_l_per_100km;
    assert!(shift < -0.01);
    assert!(
        (o_corrected.objective - o_raw.objective - shift).abs() < 1e-9,
        "J raw {}, corrected {}, correction {shift}",
        o_raw.objective,
        o_corrected.objective
    );
}
