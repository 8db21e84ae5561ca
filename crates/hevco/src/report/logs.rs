//! The CSV logs of a study: the outer convergence, the optimum's inner τ search, and every outer
//! evaluation (`history.csv`, raw and charge-corrected fuel side by side).

use std::fmt::Write as _;

use crate::control::RuleControl;
use crate::study::StudyResult;

/// The outer convergence log as CSV.
pub fn convergence_csv(result: &StudyResult) -> String {
    let mut out = String::from("iteration,evaluations,best_objective,archive_spread\n");
    for p in &result.convergence {
        let _ = writeln!(
            out,
            "{},{},{:.4},{:.6}",
            p.iteration, p.evaluations, p.best_objective, p.archive_spread
        );
    }
    out
}

/// The inner search of the optimum as CSV (τ and the rest of each control tried).
pub fn inner_convergence_csv(result: &StudyResult) -> String {
    let mut out = format!(
        "evaluation,tau_s{},fuel_l_per_100km,objective,best_objective\n",
        RuleControl::csv_header()
    );
    for p in &result.inner_convergence {
        let _ = writeln!(
            out,
            "{},{:.5}{},{:.5},{:.5},{:.5}",
            p.evaluation,
            p.tau.s(),
            p.control.csv_cells(),
            p.fuel_l_per_100km,
            p.objective,
            p.best_objective
        );
    }
    out
}

/// Every outer evaluation as CSV: sizes, τ, the rest of the control vector and fuel in full precision
/// (each reads back to the same bits: `hevco simulate --from history.csv --row N` replays a row).
pub fn history_csv(result: &StudyResult) -> String {
    let mut out = format!(
        "index,ice_kw,batt_kwh,em_kw,tau_s{},fuel_l_per_100km,fuel_l_per_100km_corrected,cost_eur,objective,\
         feasible,inner_evaluations\n",
        RuleControl::csv_header()
    );
    for e in &result.history {
        let d = &e.design;
        let _ = writeln!(
            out,
            "{},{},{},{},{}{},{},{},{:.2},{:.2},{},{}",
            e.index,
            d.ice_kw,
            d.batt_kwh,
            d.em_kw,
            d.tau.s(),
            d.control.csv_cells(),
            e.fuel_l_per_100km,
            e.fuel_l_per_100km_corrected,
            e.cost_eur,
            e.objective,
            e.feasible,
            e.inner_evaluations
        );
    }
    out
}
