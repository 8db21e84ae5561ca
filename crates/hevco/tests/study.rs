//! The co-design study end to end (issue 4's "what it must show"), on the default configuration.

mod common;

use common::study;
use hevco::config::Config;
use hevco::study::StudyResult;
use hevco::sweep::{best_feasible, sweep, GridRange};
use std::ops::ControlFlow;

fn run(config: Config) -> StudyResult {
    study(config).run(|_| ControlFlow::Continue(())).unwrap()
}

#[test]
fn default_study_finds_a_feasible_optimum_51_percent_cheaper() {
    let r = run(Config::default());
    assert!(r.after.all_ok, "{:?}", r.after.constraints);
    assert!(
        !r.before.all_ok,
        "the paper's before design breaks a constraint in the paper and here"
    );
    // README (headline table): 31 157 → 15 361 €, −50.7 % (the DC-DC converter sized to the motor).
    let saving_pct = 100.0 * (1.0 - r.after.cost_eur / r.before.cost_eur);
    assert!(
        (saving_pct - 50.7).abs() < 0.05,
        "{} vs {} €: −{saving_pct:.2} %, the README says −50.7 %",
        r.after.cost_eur,
        r.before.cost_eur
    );
    assert!(r.feasible_found && !r.interrupted);
    assert_eq!(r.evaluations.outer, Config::default().outer.max_evaluations);
    // The convergence curve never gets worse.
    assert!(r
        .convergence
        .windows(2)
        .all(|w| w[1].best_objective <= w[0].best_objective));
    assert!(!r.inner_convergence.is_empty());
    assert!(!r.binding_constraints.is_empty());
}

#[test]
fn ten_seeds_agree_on_the_optimum_cost_within_half_a_percent() {
    let costs: Vec<f64> = (1..=10)
        .map(|seed| {
            let r = run(Config {
                seed,
                dp_reference: hevco::config::DpReferenceConfig::off(),
                sequential_baseline: false,
                ..Config::default()
            });
            assert!(r.after.all_ok, "seed {seed}");
            r.after.objective
        })
        .collect();
    let lo = costs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = costs.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "optimum cost over seeds 1–10: {lo:.1} … {hi:.1} € ({:.3} %)",
        (hi - lo) / lo * 100.0
    );
    // Measured: 0.17 % (15 361.1 … 15 387.7 €) with the default q = 0.1 (0.31 %, 14 833.9 … 14 880.0 €,
    // with the DC-DC sized to the pack, sessions 1–6).
    assert!((hi - lo) / lo < 0.005, "{costs:?}");
}

#[test]
fn sweep_finds_nothing_better_than_the_optimizer_by_more_than_one_percent() {
    let config = Config::default();
    let s = study(config.clone());
    let r = s.run(|_| ControlFlow::Continue(())).unwrap();
    let grid = sweep(
        &s,
        &GridRange::parse("30:120:30", "ice").unwrap(),
        &GridRange::parse("3:19:4", "batt").unwrap(),
        &GridRange::parse("50:110:20", "em").unwrap(),
    );
    assert_eq!(grid.len(), 4 * 5 * 4);
    let best = best_feasible(&grid).expect("a feasible grid point");
    eprintln!(
        "grid best {:.1} €, optimizer {:.1} €",
        best.objective, r.after.objective
    );
    assert!(
        best.objective >= 0.99 * r.after.objective,
        "{best:?} vs {:?}",
        r.after.design
    );
}

#[test]
fn same_seed_same_result_whatever_the_thread_count() {
    let mut config = Config::default();
    config.outer.max_evaluations = 60;
    let in_pool = |n| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
        let mut r = pool.install(|| run(config.clone()));
        r.elapsed_s = 0.0;
        r
    };
    assert_eq!(in_pool(1), in_pool(2));
}

#[test]
fn weighted_objective_adds_lifetime_fuel_cost() {
    let mut config = Config::default();
    config.objective.kind = hevco::config::ObjectiveKind::Weighted;
    config.outer.max_evaluations = 60;
    let r = run(config.clone());
    let o = &config.objective;
    let fuel_eur = r.after.fuel_l_per_100km / 100.0 * o.lifetime_km * o.fuel_price_eur_per_l;
    assert!((r.after.objective - (r.after.cost_eur + fuel_eur)).abs() < 1e-6 * r.after.objective);
}

#[test]
fn impossible_study_finishes_without_a_feasible_design() {
    let mut config = Config::default();
    config.body.mass_kg = 60_000.0;
    config.outer.max_evaluations = 24;
    config.inner.max_evaluations = 12;
    let r = run(config);
    assert!(!r.feasible_found);
    assert!(!r.after.all_ok);
    assert!(r.history.iter().all(|e| e.objective.is_finite()));
}

#[test]
fn an_outer_evaluation_scores_its_point_as_the_outcome_does_with_or_without_performance() {
    // The outer loop skips the performance figures when they are not required: its numbers must be
    // the outcome's all the same, and with requirements on they must enter as before.
    for required in [false, true] {
        let mut config = Config::default();
        config.performance.enabled = required;
        let s = study(config);
        for x in [[30.0, 7.3, 50.0], [84.0, 9.0, 97.0], [60.0, 3.0, 20.0]] {
            let e = s.evaluate(0, &x);
            let o = s.outcome(&e.design).unwrap();
            assert_eq!(e.fuel_l_per_100km, o.fuel_l_per_100km, "{x:?}");
            assert_eq!(e.fuel_l_per_100km_corrected, o.fuel_l_per_100km_corrected);
            assert_eq!(e.cost_eur, o.cost_eur);
            assert_eq!(e.objective, o.objective, "{x:?} required {required}");
            assert_eq!(e.feasible, o.all_ok, "{x:?} required {required}");
        }
    }
}
