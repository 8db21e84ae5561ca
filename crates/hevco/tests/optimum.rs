//! The optimizer proven on the paper's problem, whose optimum is interior in the battery (the C-rate
//! of eq. 23 binds): a fine local grid finds nothing better, the full coarse sweep of Table 5's box
//! loses no point to a missed inner search, the derived penalty keeps infeasible designs dearer than
//! feasible ones on both ends of the box, and the cache answers exactly what a re-evaluation would.
//! The figures are printed with `-- --nocapture`.

mod common;

use common::study;
use hevco::config::Config;
use hevco::study::{DesignPoint, Study, StudyResult};
use hevco::sweep::{sweep, GridRange};
use hevco_sim::ems::Formulation;
use rayon::prelude::*;
use std::ops::ControlFlow;

fn run(s: &Study) -> StudyResult {
    s.run(|_| ControlFlow::Continue(())).unwrap()
}

#[test]
fn default_optimum_is_interior_in_the_battery_with_the_c_rate_binding() {
    let r = run(&study(Config::default()));
    let d = &r.after.design;
    assert!(r.after.all_ok, "{:?}", r.after.constraints);
    assert!(
        d.batt_kwh > 3.0 + 0.1 && d.batt_kwh < 20.0 - 0.1,
        "battery {}",
        d.batt_kwh
    );
    let c_rate = r
        .binding_constraints
        .iter()
        .find(|b| b.id == "c_rate")
        .unwrap_or_else(|| panic!("c_rate not binding: {:?}", r.binding_constraints));
    let change = c_rate
        .breaks_when
        .as_ref()
        .expect("a constraint names the change that breaks it");
    assert_eq!(change.variable, "batt_kwh");
    assert!(change.to < change.from);
    // The margin at the optimum is small and positive: the lowest C-rate sits just above −3.
    assert!(
        c_rate.margin >= 0.0 && c_rate.margin < 0.1,
        "margin {}",
        c_rate.margin
    );
    let m = r.margins_after.iter().find(|m| m.id == "c_rate").unwrap();
    assert!((m.value - r.after.summary.c_rate_min).abs() < 1e-12);
}

#[test]
fn no_point_of_a_fine_local_grid_beats_the_optimum_by_half_a_percent() {
    let s = study(Config::default());
    let r = run(&s);
    let d = r.after.design;
    let b = s.config().bounds;
    let clip = |v: f64, [lo, hi]: [f64; 2]| v.clamp(lo, hi);
    let mut points = Vec::new();
    for i in -4..=4 {
        for j in -2..=2 {
            for k in -2..=2 {
                points.push([
                    clip(d.ice_kw + 2.0 * j as f64, b.ice_kw),
                    clip(d.batt_kwh + 0.25 * i as f64, b.batt_kwh),
                    clip(d.em_kw + 2.0 * k as f64, b.em_kw),
                ]);
            }
        }
    }
    points.sort_by(|a, b| a.partial_cmp(b).unwrap());
    points.dedup();
    let evaluated: Vec<_> = points
        .par_iter()
        .enumerate()
        .map(|(n, x)| s.evaluate(n, x))
        .collect();
    let best = evaluated
        .iter()
        .filter(|e| e.feasible)
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .expect("a feasible grid point");
    eprintln!(
        "fine grid: {} points, best {:.1} € at {:?}; optimizer {:.1} €",
        points.len(),
        best.objective,
        best.design,
        r.after.objective
    );
    assert!(
        best.objective >= 0.995 * r.after.objective,
        "{:?} beats the optimum {:?}",
        best.design,
        d
    );
}

#[test]
fn full_coarse_sweep_loses_no_point_to_a_missed_inner_search() {
    // The τ search and its rescue (the paper's inner loop): every point of the box either has a
    // feasible τ found by the search or none in a dense scan.
    let s = study(Config {
        control: hevco::control::ControlConfig::paper(),
        ..Config::default()
    });
    let grid = sweep(
        &s,
        &GridRange::parse("30:120:10", "ice").unwrap(),
        &GridRange::parse("3:20:1", "batt").unwrap(),
        &GridRange::parse("50:120:10", "em").unwrap(),
    );
    assert_eq!(grid.len(), 10 * 18 * 8);
    // A point is lost when its inner search found no feasible τ but a dense scan of τ does.
    let tau_grid: Vec<f64> = (0..80).map(|i| 10f64.powf(3.0 * i as f64 / 79.0)).collect();
    let infeasible: Vec<_> = grid.iter().filter(|p| !p.feasible).collect();
    let lost: Vec<_> = infeasible
        .par_iter()
        .filter(|p| {
            tau_grid.iter().any(|&tau_s| {
                s.outcome(&DesignPoint {
                    ice_kw: p.ice_kw,
                    batt_kwh: p.batt_kwh,
                    em_kw: p.em_kw,
                    tau: hevco_sim::ems::Tau::from_s(tau_s),
                    control: s.initial_control(),
                })
                .is_ok_and(|o| o.all_ok)
            })
        })
        .map(|p| (p.ice_kw, p.batt_kwh, p.em_kw))
        .collect();
    eprintln!(
        "full sweep: {} points, {} infeasible, {} lost to the inner search {lost:?}",
        grid.len(),
        infeasible.len(),
        lost.len()
    );
    assert!(lost.is_empty(), "lost: {lost:?}");
}

#[test]
fn every_infeasible_design_costs_more_than_any_feasible_one_on_both_ends_of_the_box() {
    let s = study(Config::default());
    let b = s.config().bounds;
    let low = s.evaluate(0, &[b.ice_kw[0], b.batt_kwh[0], b.em_kw[0]]);
    let high = s.evaluate(1, &[b.ice_kw[1], b.batt_kwh[1], b.em_kw[1]]);
    assert!(
        !low.feasible,
        "the cheapest corner breaks eq. 23 under the paper's formulation"
    );
    // A feasible design's objective is its cost, at most the dearest corner's cost.
    assert!(
        low.objective > high.cost_eur,
        "infeasible cheapest {:.1} € ≤ dearest cost {:.1} € (penalty base {:.1} €)",
        low.objective,
        high.cost_eur,
        s.penalty_base_eur()
    );
    // And a feasible design in the box is never dearer than that.
    let optimum = run(&s).after;
    assert!(optimum.all_ok && optimum.objective <= high.cost_eur);
    // The base is the cost range of the box (+1 €): no slack to spare, none missing.
    let range = high.cost_eur - low.cost_eur;
    assert!(
        (s.penalty_base_eur() - (range + 1.0)).abs() < 1e-6,
        "{} vs {range}",
        s.penalty_base_eur()
    );
    // A configured base is used as given.
    let mut config = Config::default();
    config.objective.penalty_base_eur = Some(10_000.0);
    assert_eq!(study(config).penalty_base_eur(), 10_000.0);
}

#[test]
fn cached_designs_give_what_a_re_evaluation_gives() {
    // Under `bms` the optimum sits in the corner of the box and the clamped candidates repeat.
    let mut config = Config::default();
    config.ems.formulation = Formulation::Bms;
    let s = study(config);
    let r = run(&s);
    eprintln!(
        "bms study: {} of {} outer evaluations cached",
        r.evaluations.cached, r.evaluations.outer
    );
    assert!(r.evaluations.cached > 0);
    assert_eq!(
        r.evaluations.cached,
        r.history.iter().filter(|e| e.cached).count()
    );
    for e in r.history.iter().filter(|e| e.cached).take(5) {
        let fresh = s.evaluate(e.index, &[e.design.ice_kw, e.design.batt_kwh, e.design.em_kw]);
        assert_eq!(fresh.design, e.design);
        assert_eq!(fresh.objective, e.objective);
        assert_eq!(fresh.fuel_l_per_100km, e.fuel_l_per_100km);
        assert_eq!(fresh.feasible, e.feasible);
        assert_eq!(e.inner_evaluations, 0);
    }
}
