//! Every penalty and objective formula of `study/objective.rs` with hand-worked numbers: the
//! normalised violations of eq. 21–23 and of the driving power, the inner objective J₁, the search
//! objective's charge band, the outer objective of each kind (cost, weighted, fuel, with the fuel's
//! 1e-3 scaling of the penalties and the 1e-6 €-tie-breaker), the ×10 fuel-cap penalty, the
//! performance requirements and the derived penalty base. Each figure is a real run's summary with
//! its constraint checks then set by hand, so the expected values are exact arithmetic.

mod common;

use common::study;
use hevco::config::{Config, FuelBasis, ObjectiveKind};
use hevco::study::{DesignPoint, MixRun, Study, PENALTY_FUEL_RANGE_L_PER_100KM, UNBUILDABLE_OBJECTIVE};
use hevco_sim::cost::powertrain_cost;
use hevco_sim::performance::Performance;
use hevco_sim::vehicle::Design;

/// The configuration of these tests: round penalty parameters, a configured penalty base.
fn config() -> Config {
    let mut c = Config::default();
    c.constraints.charge_sustaining_eps = 0.004;
    c.constraints.soc_window_eps = 0.05;
    c.constraints.c_rate_min = -2.5;
    let o = &mut c.objective;
    o.inner_penalty_base_l_per_100km = 10.0;
    o.inner_penalty_slope_l_per_100km = 20.0;
    o.penalty_base_eur = Some(1000.0);
    o.penalty_slope_eur = 20_000.0;
    o.fuel_price_eur_per_l = 2.0;
    o.lifetime_km = 100_000.0;
    c
}

/// A real run of the before design with every constraint met, fuel 4 (raw) and 3.5 (corrected)
/// L/100 km, 2 kWh of traction at the wheel, SoC 0.80 → 0.80.
fn feasible_mix(s: &Study) -> MixRun {
    let c = s.config();
    let point = DesignPoint {
        ice_kw: c.design.ice_kw,
        batt_kwh: c.design.batt_kwh,
        em_kw: c.design.em_kw,
        tau: c.ems.rules.tau,
        control: hevco::control::RuleControl::of(&c.ems),
    };
    let (_, mut mix) = s.simulate_mix(&point).expect("runs");
    let run = &mut mix.summaries[0];
    let k = &mut run.constraints;
    for check in [&mut k.charge_sustaining, &mut k.soc_window, &mut k.c_rate] {
        check.ok = true;
        check.violation = 0.0;
    }
    k.power_demand_met.ok = true;
    k.power_demand_met.unmet_kwh = 0.0;
    k.power_demand_met.unmet_steps = 0;
    run.energy_kwh.traction_wheel = 2.0;
    run.soc_initial = 0.8;
    run.soc_final = 0.8;
    mix.fuel_l_per_100km = 4.0;
    mix.fuel_l_per_100km_corrected = 3.5;
    mix
}

fn eq(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} ≠ {b}");
}

#[test]
fn the_inner_objective_adds_base_plus_slope_times_each_normalised_violation() {
    let s = study(config());
    let ok = feasible_mix(&s);
    eq(s.inner_objective(&ok), 4.0);
    // Eq. 21: 0.002 beyond ε₀ = 0.004 → 0.5 → 10 + 20·0.5 = 20.
    let mut m = ok.clone();
    let c = &mut m.summaries[0].constraints.charge_sustaining;
    (c.ok, c.violation) = (false, 0.002);
    eq(s.inner_objective(&m), 4.0 + 20.0);
    // Eq. 22: 0.01 beyond ε = 0.05 → 0.2 → 14.
    let mut m = ok.clone();
    let c = &mut m.summaries[0].constraints.soc_window;
    (c.ok, c.violation) = (false, 0.01);
    eq(s.inner_objective(&m), 4.0 + 14.0);
    // Eq. 23: 0.5 below −2.5 → 0.5 / |−2.5| = 0.2 → 14.
    let mut m = ok.clone();
    let c = &mut m.summaries[0].constraints.c_rate;
    (c.ok, c.violation) = (false, 0.5);
    eq(s.inner_objective(&m), 4.0 + 14.0);
    // Driving power: 0.05 kWh unmet of 2 kWh traction → 100·0.05/2 = 2.5 % → 10 + 50 = 60.
    let mut m = ok.clone();
    let p = &mut m.summaries[0].constraints.power_demand_met;
    (p.ok, p.unmet_kwh, p.unmet_steps) = (false, 0.05, 3);
    eq(s.inner_objective(&m), 4.0 + 60.0);
    // A broken check with no graded amount still pays the base; without traction the unmet share is 0.
    let mut m = ok.clone();
    m.summaries[0].constraints.soc_window.ok = false;
    m.summaries[0].constraints.power_demand_met.ok = false;
    m.summaries[0].energy_kwh.traction_wheel = 0.0;
    m.summaries[0].constraints.power_demand_met.unmet_kwh = 0.05;
    eq(s.inner_objective(&m), 4.0 + 10.0 + 10.0);
    // All four at once: the penalties add.
    let mut m = ok.clone();
    let k = &mut m.summaries[0].constraints;
    (k.charge_sustaining.ok, k.charge_sustaining.violation) = (false, 0.002);
    (k.soc_window.ok, k.soc_window.violation) = (false, 0.01);
    (k.c_rate.ok, k.c_rate.violation) = (false, 0.5);
    (k.power_demand_met.ok, k.power_demand_met.unmet_kwh) = (false, 0.05);
    eq(s.inner_objective(&m), 4.0 + 20.0 + 14.0 + 14.0 + 60.0);
    // Two cycles: each cycle's penalties count.
    let mut two = m.clone();
    two.summaries.push(m.summaries[0].clone());
    eq(s.inner_objective(&two), 4.0 + 2.0 * (20.0 + 14.0 + 14.0 + 60.0));
    // The corrected basis swaps the fuel figure only.
    let mut cfg = config();
    cfg.objective.fuel = FuelBasis::Corrected;
    eq(study(cfg).inner_objective(&m), 3.5 + 20.0 + 14.0 + 14.0 + 60.0);
    // Non-finite fuel gives the finite ceiling.
    let mut bad = ok.clone();
    bad.fuel_l_per_100km = f64::NAN;
    assert_eq!(s.inner_objective(&bad), UNBUILDABLE_OBJECTIVE);
}

#[test]
fn the_search_objective_ignores_charge_sustaining_within_ten_eps() {
    let s = study(config());
    let ok = feasible_mix(&s);
    // Corrected fuel, and |ΔSoC| = 0.036 ≤ 10·ε₀ = 0.04 is not penalised even with eq. 21 broken.
    let mut m = ok.clone();
    m.summaries[0].soc_final = 0.8 - 0.036;
    let c = &mut m.summaries[0].constraints.charge_sustaining;
    (c.ok, c.violation) = (false, 0.032);
    eq(s.search_objective(&m), 3.5);
    // |ΔSoC| = 0.048: (0.048 − 0.04)/0.004 = 2 → 10 + 20·2 = 50, in either direction.
    for d in [0.048, -0.048] {
        let mut m = ok.clone();
        m.summaries[0].soc_final = 0.8 + d;
        eq(s.search_objective(&m), 3.5 + 50.0);
    }
    // The other constraints as in J₁: eq. 23 0.5 below −2.5 → 14.
    let mut m = ok.clone();
    let c = &mut m.summaries[0].constraints.c_rate;
    (c.ok, c.violation) = (false, 0.5);
    eq(s.search_objective(&m), 3.5 + 14.0);
}

#[test]
fn the_outer_objective_of_each_kind_with_its_penalties_and_the_fuel_cap() {
    let cost = 15_000.0;
    let s = study(config());
    assert_eq!(
        s.penalty_base_eur(),
        1000.0,
        "the configured base is used as it is"
    );
    let ok = feasible_mix(&s);
    let mut broken = ok.clone();
    let c = &mut broken.summaries[0].constraints.c_rate;
    (c.ok, c.violation) = (false, 0.5); // 0.2 → 1000 + 20 000·0.2 = 5000 €
    eq(s.outer_objective(cost, &ok, None), cost);
    eq(s.outer_objective(cost, &broken, None), cost + 5000.0);

    // Weighted: + fuel/100 · lifetime · price = 4/100 · 100 000 · 2 = 8000 €.
    let mut cfg = config();
    cfg.objective.kind = ObjectiveKind::Weighted;
    let w = study(cfg.clone());
    eq(w.outer_objective(cost, &ok, None), cost + 8000.0);
    eq(w.outer_objective(cost, &broken, None), cost + 8000.0 + 5000.0);
    cfg.objective.fuel = FuelBasis::Corrected;
    eq(study(cfg).outer_objective(cost, &ok, None), cost + 7000.0);

    // Fuel: L/100 km + 1e-6 · cost + 1e-3 · penalty (10 000 € ↔ 10 L/100 km).
    let mut cfg = config();
    cfg.objective.kind = ObjectiveKind::Fuel;
    let f = study(cfg.clone());
    eq(f.outer_objective(cost, &ok, None), 4.0 + 0.015);
    eq(f.outer_objective(cost, &broken, None), 4.0 + 0.015 + 5.0);
    cfg.objective.fuel = FuelBasis::Corrected;
    eq(study(cfg).outer_objective(cost, &ok, None), 3.5 + 0.015);

    // Fuel cap 3.2 L/100 km: 4.0 is (4 − 3.2)/3.2 = 0.25 over, ×10 = 2.5 → 1000 + 50 000 €. At the
    // cap itself, nothing. The cap reads the raw fuel even on the corrected basis.
    let mut cfg = config();
    cfg.objective.fuel_cap_l_per_100km = Some(3.2);
    eq(
        study(cfg.clone()).outer_objective(cost, &ok, None),
        cost + 51_000.0,
    );
    cfg.objective.fuel = FuelBasis::Corrected;
    eq(
        study(cfg.clone()).outer_objective(cost, &ok, None),
        cost + 51_000.0,
    );
    cfg.objective.fuel_cap_l_per_100km = Some(4.0);
    eq(study(cfg).outer_objective(cost, &ok, None), cost);
}

fn perf(accel: Option<f64>, top_ice: f64, top_hybrid: f64, grade: f64) -> Performance {
    Performance {
        accel_0_100_s: accel,
        top_speed_ice_kmh: top_ice,
        top_speed_hybrid_kmh: top_hybrid,
        gradeability_pct: grade,
        gradeability_speed_kmh: 88.5,
    }
}

#[test]
fn performance_requirements_are_normalised_shortfalls_and_enter_the_outer_objective() {
    let mut cfg = config();
    let p = &mut cfg.performance;
    p.enabled = true;
    (
        p.accel_0_100_s_max,
        p.top_speed_ice_kmh_min,
        p.top_speed_hybrid_kmh_min,
        p.gradeability_pct_min,
    ) = (12.0, 150.0, 160.0, 6.0);
    let s = study(cfg.clone());
    assert!(
        s.performance_violations(&perf(Some(12.0), 150.0, 160.0, 6.0))
            .is_empty(),
        "at the limits: met"
    );
    let v = s.performance_violations(&perf(Some(15.0), 120.0, 144.0, 4.5));
    let want = [
        ("accel_0_100", 0.25),
        ("top_speed_ice", 0.2),
        ("top_speed_hybrid", 0.1),
        ("gradeability", 0.25),
    ];
    assert_eq!(v.len(), 4, "{v:?}");
    for ((name, x), (wname, wx)) in v.iter().zip(want) {
        assert_eq!(*name, wname);
        eq(*x, wx);
    }
    // Never reaching 100 km/h counts as 1.
    let v = s.performance_violations(&perf(None, 150.0, 160.0, 6.0));
    assert_eq!(v, vec![("accel_0_100", 1.0)]);
    // In the outer objective: each shortfall 1000 + 20 000·v €.
    let ok = feasible_mix(&s);
    let bad = perf(Some(15.0), 120.0, 144.0, 4.5);
    eq(
        s.outer_objective(10_000.0, &ok, Some(&bad)),
        10_000.0 + 4.0 * 1000.0 + 20_000.0 * 0.8,
    );
    // A requirement of 0 is off; requirements disabled: nothing, whatever the figures.
    cfg.performance.top_speed_ice_kmh_min = 0.0;
    let v = study(cfg.clone()).performance_violations(&bad);
    assert!(v.iter().all(|(n, _)| *n != "top_speed_ice"), "{v:?}");
    cfg.performance.enabled = false;
    assert!(study(cfg).performance_violations(&bad).is_empty());
}

#[test]
fn the_derived_penalty_base_is_the_cost_range_of_the_box_plus_one_euro() {
    let mut cfg = Config::default();
    cfg.objective.penalty_base_eur = None;
    let s = study(cfg.clone());
    let b = &cfg.bounds;
    let corner = |i: usize| {
        let v = s
            .vehicle(Design {
                ice_kw: b.ice_kw[i],
                batt_kwh: b.batt_kwh[i],
                em_kw: b.em_kw[i],
            })
            .unwrap();
        powertrain_cost(&v, &cfg.cost).total
    };
    let range = corner(1) - corner(0);
    assert!(range > 0.0);
    eq(s.penalty_base_eur(), range + 1.0);
    // Weighted adds the lifetime fuel cost of 20 L/100 km.
    cfg.objective.kind = ObjectiveKind::Weighted;
    let o = &cfg.objective;
    let fuel_range = PENALTY_FUEL_RANGE_L_PER_100KM / 100.0 * o.lifetime_km * o.fuel_price_eur_per_l;
    eq(study(cfg.clone()).penalty_base_eur(), range + fuel_range + 1.0);
    // Fuel: the cost range alone.
    cfg.objective.kind = ObjectiveKind::Fuel;
    eq(study(cfg).penalty_base_eur(), range + 1.0);
}
