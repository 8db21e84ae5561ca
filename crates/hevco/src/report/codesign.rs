//! The controller co-design in the tables: the control vector before and after, and the sequential
//! baseline (sizes with the initial control fixed, then the control tuned) beside the nested
//! co-design (issue 13; [`crate::study::Sequential`]).

use std::fmt::Write as _;

use crate::control::ControlParam;
use crate::study::{Outcome, StudyResult};

fn value(o: &Outcome, p: ControlParam) -> f64 {
    let ems = o
        .design
        .control
        .applied(&hevco_sim::ems::EmsParams::default().with_tau(o.design.tau));
    p.get(&ems)
}

/// Markdown: the control vector of the before and after designs, then sequential vs nested.
pub(super) fn codesign_markdown(result: &StudyResult) -> String {
    let mut t = String::new();
    let (b, a) = (&result.before, &result.after);
    let _ = writeln!(t, "## Control vector (rule-based strategy)\n");
    let _ = writeln!(t, "| Parameter | Before | After (tuned) |");
    let _ = writeln!(t, "|---|---|---|");
    for p in ControlParam::ALL {
        let _ = writeln!(t, "| {} | {:.4} | {:.4} |", p.name(), value(b, p), value(a, p));
    }
    let _ = writeln!(t);
    let Some(s) = &result.sequential else {
        return t;
    };
    let _ = writeln!(t, "## Sequential vs nested design\n");
    let _ = writeln!(
        t,
        "Sequential: the sizes optimised with the initial control fixed, then the control tuned for those sizes. Nested: sizes and control together (the co-design).\n"
    );
    let _ = writeln!(
        t,
        "| | Sequential, control fixed | Sequential, then tuned | Nested (co-design) |"
    );
    let _ = writeln!(t, "|---|---|---|---|");
    let (f, q) = (&s.fixed_control, &s.after);
    let size = |o: &Outcome| {
        format!(
            "{:.1} kW / {} / {:.1} kW",
            o.design.ice_kw,
            o.battery_words(),
            o.design.em_kw
        )
    };
    let _ = writeln!(
        t,
        "| Engine / battery / motor | {} | {} | {} |",
        size(f),
        size(q),
        size(a)
    );
    let _ = writeln!(
        t,
        "| Powertrain cost (€) | {:.0} | {:.0} | {:.0} |",
        f.cost_eur, q.cost_eur, a.cost_eur
    );
    let _ = writeln!(
        t,
        "| Fuel consumption (L/100 km) | {:.3} | {:.3} | {:.3} |",
        f.fuel_l_per_100km, q.fuel_l_per_100km, a.fuel_l_per_100km
    );
    let _ = writeln!(
        t,
        "| Fuel, charge-corrected (L/100 km) | {:.3} | {:.3} | {:.3} |",
        f.fuel_l_per_100km_corrected, q.fuel_l_per_100km_corrected, a.fuel_l_per_100km_corrected
    );
    let yes = |ok: bool| if ok { "yes" } else { "**no**" };
    let _ = writeln!(
        t,
        "| All constraints met | {} | {} | {} |",
        yes(f.all_ok),
        yes(q.all_ok),
        yes(a.all_ok)
    );
    let gap = |d: Option<&crate::study::DpReference>| {
        d.map_or("—".to_owned(), |d| {
            format!(
                "{:.1} % ({:.1} % charge-corrected){}",
                d.gap_pct,
                d.gap_pct_corrected,
                super::tables::dp_caveat(d)
            )
        })
    };
    let _ = writeln!(
        t,
        "| Fuel above DP on the same design | — | {} | {} |\n",
        gap(s.dp_reference.as_ref()),
        gap(result.dp_reference.as_ref())
    );
    if !s.feasible_found {
        let _ = writeln!(
            t,
            "With the initial control fixed no design of the box met every constraint: the sequential sizes are the least-violating ones.\n"
        );
    }
    t
}
