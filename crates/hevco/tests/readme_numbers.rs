//! The README's headline numbers, recomputed: each block of `README.md` between
//! `<!-- measured:NAME … -->` and `<!-- /measured:NAME -->` is written by a function of this file
//! from fresh runs of the code (the default study under both formulations, seed 1, as
//! `hevco optimize` and `hevco optimize --formulation bms` run it), and this test fails when the
//! README's text differs, printing the lines that differ.
//!
//! When the code's numbers change on purpose, rewrite the blocks with
//!
//! ```sh
//! HEVCO_UPDATE_README=1 cargo test --release -p hevco --test readme_numbers
//! ```
//!
//! and commit the README (review the diff: it is the change of the headline results). The text around
//! the numbers lives in [`headline_table`]; the README outside the blocks is never touched. Wall-clock
//! times are not measured here (they depend on the machine), only deterministic figures.

use std::fmt::Write as _;
use std::ops::ControlFlow;

use hevco::binding::BindingKind;
use hevco::config::Config;
use hevco::study::{Study, StudyResult};
use hevco_sim::cycle::DriveCycle;
use hevco_sim::ems::Formulation;
use hevco_sim::maps::{default_engine_map, default_motor_map};

const README: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md");

/// The default study (`hevco optimize`) under `formulation`.
fn default_study(formulation: Formulation) -> StudyResult {
    let mut config = Config::default();
    config.ems.formulation = formulation;
    Study::new(
        config,
        default_engine_map(),
        default_motor_map(),
        DriveCycle::nedc(),
    )
    .expect("valid default study")
    .run(|_| ControlFlow::Continue(()))
    .expect("the default study runs")
}

/// `x` with a space between thousands and `−` (U+2212) for negative values, `decimals` places.
fn num(x: f64, decimals: usize) -> String {
    let text = format!("{:.*}", decimals, x.abs());
    let (int, frac) = text.split_once('.').map_or((text.as_str(), ""), |(i, f)| (i, f));
    let mut grouped = String::new();
    for (i, c) in int.chars().enumerate() {
        if i > 0 && (int.len() - i) % 3 == 0 {
            grouped.push(' ');
        }
        grouped.push(c);
    }
    let sign = if x < 0.0 && text.chars().any(|c| c.is_ascii_digit() && c != '0') {
        "−"
    } else {
        ""
    };
    if frac.is_empty() {
        format!("{sign}{grouped}")
    } else {
        format!("{sign}{grouped}.{frac}")
    }
}

/// Three significant figures (τ).
fn sig3(x: f64) -> String {
    let decimals = (2 - x.abs().log10().floor() as i64).max(0) as usize;
    num(x, decimals)
}

/// `value (−x %)` for an improvement of `improvement_pct` (positive = better, shown as a fall).
fn changed(value: String, improvement_pct: f64) -> String {
    format!("{value} ({} %)", num(-improvement_pct, 1))
}

/// A Markdown table row: `| a | b |`, an empty cell as `| |`.
fn table_row(cells: &[String]) -> String {
    let inner: Vec<String> = cells
        .iter()
        .map(|c| {
            if c.is_empty() {
                " ".to_string()
            } else {
                format!(" {c} ")
            }
        })
        .collect();
    format!("|{}|", inner.join("|"))
}

fn mark(ok: bool) -> &'static str {
    if ok {
        "✓"
    } else {
        "✗"
    }
}

/// The bindings at the optimum: bounds plain, constraints bold with the size that breaks them.
fn bindings(r: &StudyResult) -> String {
    let lower = ["ice_kw_lower", "batt_kwh_lower", "em_kw_lower"];
    if r.binding_constraints.len() == 3
        && r.binding_constraints
            .iter()
            .all(|b| lower.contains(&b.id.as_str()))
    {
        return "all three lower bounds".into();
    }
    r.binding_constraints
        .iter()
        .map(|b| match (&b.kind, &b.breaks_when) {
            (BindingKind::Bound, _) | (_, None) => format!("`{}`", b.id),
            (_, Some(change)) => {
                let unit = if change.variable == "batt_kwh" {
                    "kWh"
                } else {
                    "kW"
                };
                format!("**`{}`** (breaks at {} {unit})", b.id, num(change.to, 2))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn dp_gap(r: &StudyResult) -> String {
    let dp = r
        .dp_reference
        .as_ref()
        .expect("the default study computes the DP reference");
    format!(
        "{} vs {} L/100 km (+{} %)",
        num(dp.fuel_l_per_100km_controller, 3),
        num(dp.fuel_l_per_100km_dp, 3),
        num(dp.gap_pct, 1)
    )
}

/// The headline table (README, "Results with the default (own) maps, seed 1").
fn headline_table(paper: &StudyResult, bms: &StudyResult) -> String {
    let (b, bb) = (&paper.before, &bms.before);
    let (a, ab) = (&paper.after, &bms.after);
    let sizes = |d: &hevco::study::DesignPoint| {
        format!(
            "{} kW / {} kWh / {} kW",
            num(d.ice_kw, 1),
            num(d.batt_kwh, 2),
            num(d.em_kw, 1)
        )
    };
    let dsoc = |o: &hevco::study::Outcome| num(100.0 * o.summary.constraints.charge_sustaining.value, 2);
    let mut t = String::new();
    let mut row = |cells: [String; 6]| {
        let _ = writeln!(t, "{}", table_row(&cells));
    };
    let s = |x: &str| x.to_string();
    row([
        s(""),
        s("before (paper's initial design)"),
        s("after, `paper` (default)"),
        s("after, `bms`"),
        s("paper before"),
        s("paper after"),
    ]);
    t.push_str("|---|---|---|---|---|---|\n");
    let mut row = |cells: [String; 6]| {
        let _ = writeln!(t, "{}", table_row(&cells));
    };
    row([
        s("engine / battery / motor"),
        format!(
            "{} kW / {} kWh / {} kW",
            b.design.ice_kw, b.design.batt_kwh, b.design.em_kw
        ),
        format!("**{}**", sizes(&a.design)),
        sizes(&ab.design),
        s("84 / 9 / 97"),
        s("75 / 7 / 80"),
    ]);
    // The pack as built (whole cells), what the runs and the cost use.
    let pack = |o: &hevco::study::Outcome| format!("{} kWh ({} cells)", num(o.batt_kwh_pack, 2), o.n_cells);
    row([s("battery as built"), pack(b), pack(a), pack(ab), s("—"), s("—")]);
    let control = |d: &hevco::study::DesignPoint| {
        let c = &d.control;
        format!(
            "τ {} s, engine on ≥ {}, load {}–{} of rated, charging below SoC {} at {} C",
            sig3(d.tau.s()),
            num(c.engine_on_fraction, 3),
            num(c.engine_min_load_fraction, 3),
            num(c.engine_max_load_fraction, 3),
            num(c.charge_trigger_soc, 2),
            num(c.charge_c_rate, 2)
        )
    };
    row([
        s("control (tuned vector, see [Controller co-design](#controller-co-design))"),
        format!(
            "τ {} s, the paper's rules (our documented initial values)",
            b.design.tau.s()
        ),
        control(&a.design),
        control(&ab.design),
        s("—"),
        s("—"),
    ]);
    // Fuel and cost: before, after (improvement), paper's figures.
    let fuel_before = format!(
        "{} (`paper`), {} (`bms`)",
        num(b.fuel_l_per_100km, 2),
        num(bb.fuel_l_per_100km, 2)
    );
    for (label, before, after, paper_figures) in [
        (
            "fuel (L/100 km)",
            fuel_before,
            [
                (a.fuel_l_per_100km, 2, paper.improvement_pct.fuel_raw),
                (ab.fuel_l_per_100km, 2, bms.improvement_pct.fuel_raw),
            ],
            ["5.1", "4.8 (−5 %)"],
        ),
        (
            "fuel, charge-corrected (L/100 km)",
            format!(
                "{} (`paper`), {} (`bms`)",
                num(b.fuel_l_per_100km_corrected, 2),
                num(bb.fuel_l_per_100km_corrected, 2)
            ),
            [
                (
                    a.fuel_l_per_100km_corrected,
                    2,
                    paper.improvement_pct.fuel_corrected,
                ),
                (
                    ab.fuel_l_per_100km_corrected,
                    2,
                    bms.improvement_pct.fuel_corrected,
                ),
            ],
            ["—", "—"],
        ),
        (
            "powertrain cost (€)",
            num(b.cost_eur, 0),
            [
                (a.cost_eur, 0, paper.improvement_pct.cost),
                (ab.cost_eur, 0, bms.improvement_pct.cost),
            ],
            ["28 100", "23 200 (−17 %)"],
        ),
    ] {
        let [(x, dx, ix), (y, dy, iy)] = after;
        row([
            s(label),
            before,
            changed(num(x, dx), ix),
            changed(num(y, dy), iy),
            s(paper_figures[0]),
            s(paper_figures[1]),
        ]);
    }
    // Which fuel figure the study's headline compares (charge-corrected when a side is not
    // charge-sustaining).
    let basis = |r: &StudyResult| r.fuel_basis_words();
    row([
        s("headline fuel improvement on"),
        s(""),
        basis(paper),
        basis(bms),
        s("raw"),
        s("raw"),
    ]);
    row([
        s("charge sustaining \\|ΔSoC\\| < 0.3 %"),
        format!(
            "`paper` {} ({} %), `bms` {} ({} %)",
            mark(b.constraints.charge_sustaining),
            dsoc(b),
            mark(bb.constraints.charge_sustaining),
            dsoc(bb)
        ),
        format!("{} ({} %)", mark(a.constraints.charge_sustaining), dsoc(a)),
        format!("{} ({} %)", mark(ab.constraints.charge_sustaining), dsoc(ab)),
        s("✗"),
        s("✓"),
    ]);
    let window = |o: &hevco::study::Outcome| s(mark(o.constraints.soc_window));
    row([
        s("SoC window ± 4 %"),
        if b.constraints.soc_window == bb.constraints.soc_window {
            window(b)
        } else {
            format!("`paper` {}, `bms` {}", window(b), window(bb))
        },
        window(a),
        window(ab),
        s("✗"),
        s("✓"),
    ]);
    row([
        s("C-rate ≥ −3"),
        format!(
            "`paper` {} ({}), `bms` {} (clamped)",
            mark(b.constraints.c_rate),
            num(b.summary.c_rate_min, 2),
            mark(bb.constraints.c_rate)
        ),
        format!(
            "{} ({})",
            mark(a.constraints.c_rate),
            num(a.summary.c_rate_min, 2)
        ),
        format!(
            "{} ({}, clamped)",
            mark(ab.constraints.c_rate),
            num(ab.summary.c_rate_min, 2)
        ),
        s("✓"),
        s("✓"),
    ]);
    let demand = |o: &hevco::study::Outcome| s(mark(o.constraints.power_demand_met));
    row([
        s("driving power met"),
        demand(b),
        demand(a),
        demand(ab),
        s("✓"),
        s("✓"),
    ]);
    row([
        s("binding at the optimum"),
        s(""),
        bindings(paper),
        bindings(bms),
        s(""),
        s(""),
    ]);
    row([
        s("rules vs DP on the optimum"),
        s(""),
        dp_gap(paper),
        dp_gap(bms),
        s(""),
        s(""),
    ]);
    let cached = |r: &StudyResult| {
        if r.evaluations.cached == 0 {
            String::new()
        } else {
            format!(
                " ({} of {} designs from the cache)",
                r.evaluations.cached, r.evaluations.outer
            )
        }
    };
    row([
        s("simulations"),
        s(""),
        format!(
            "{}{}",
            num(paper.evaluations.simulations as f64, 0),
            cached(paper)
        ),
        format!("{}{}", num(bms.evaluations.simulations as f64, 0), cached(bms)),
        s(""),
        s(""),
    ]);
    t
}

/// Every measured block of the README: (name, the text the code gives now).
fn blocks() -> Vec<(&'static str, String)> {
    let paper = default_study(Formulation::Paper);
    let bms = default_study(Formulation::Bms);
    vec![("headline", headline_table(&paper, &bms))]
}

/// The text between the markers of block `name` in `readme`: (start, end) byte offsets of the body.
fn block_span(readme: &str, name: &str) -> (usize, usize) {
    let open = format!("<!-- measured:{name} ");
    let close = format!("<!-- /measured:{name} -->");
    let start = readme
        .find(&open)
        .unwrap_or_else(|| panic!("README.md has no `{open}…-->` marker"));
    let body = start
        + readme[start..]
            .find("-->\n")
            .unwrap_or_else(|| panic!("README.md: the `{open}` marker is not closed by `-->` and a newline"))
        + 4;
    let end = readme[body..]
        .find(&close)
        .map(|i| body + i)
        .unwrap_or_else(|| panic!("README.md has no `{close}` after `{open}`"));
    (body, end)
}

#[test]
fn readme_headline_numbers_are_what_the_code_produces() {
    let mut readme = std::fs::read_to_string(README).unwrap_or_else(|e| panic!("reading {README}: {e}"));
    let update = std::env::var_os("HEVCO_UPDATE_README").is_some();
    let mut stale = Vec::new();
    for (name, fresh) in blocks() {
        let (start, end) = block_span(&readme, name);
        if readme[start..end] == fresh {
            continue;
        }
        let mut diff = format!("README block `{name}` differs from the code's numbers:\n");
        let old: Vec<&str> = readme[start..end].lines().collect();
        let new: Vec<&str> = fresh.lines().collect();
        for i in 0..old.len().max(new.len()) {
            let (o, n) = (old.get(i).copied(), new.get(i).copied());
            if o != n {
                let _ = writeln!(
                    diff,
                    "  README: {}\n  code:   {}",
                    o.unwrap_or("(none)"),
                    n.unwrap_or("(none)")
                );
            }
        }
        stale.push(diff);
        readme.replace_range(start..end, &fresh);
    }
    if stale.is_empty() {
        return;
    }
    if update {
        std::fs::write(README, &readme).unwrap_or_else(|e| panic!("writing {README}: {e}"));
        eprintln!(
            "rewrote {} block(s) of {README}:\n{}",
            stale.len(),
            stale.join("\n")
        );
    } else {
        panic!(
            "{}\nIf the change is intended: HEVCO_UPDATE_README=1 cargo test --release -p hevco --test \
             readme_numbers, then review and commit README.md.",
            stale.join("\n")
        );
    }
}

#[test]
fn number_formatting_follows_the_readme() {
    assert_eq!(num(14_833.9, 0), "14 834");
    assert_eq!(num(10_997.0, 0), "10 997");
    assert_eq!(num(987.0, 0), "987");
    assert_eq!(num(-3.004, 2), "−3.00");
    assert_eq!(num(-0.001, 2), "0.00");
    assert_eq!(num(1_234_567.891, 1), "1 234 567.9");
    assert_eq!(sig3(5.1666), "5.17");
    assert_eq!(sig3(57.71), "57.7");
    assert_eq!(sig3(242.4), "242");
    assert_eq!(table_row(&["".into(), "a".into(), "".into()]), "| | a | |");
}
