//! The figures and the HTML report: each is rendered from a tiny real study (or synthetic data for the
//! edge cases), parsed as XML, and checked for its `<svg>` root, its series and its labels.
//!
//! Set `HEVCO_PLOTS_DIR` to also write the figures and the report there for a look.

use std::ops::ControlFlow;
use std::sync::OnceLock;

use hevco::config::Config;
use hevco::html::report_html;
use hevco::plots::{contour_svg, convergence_svg, figure10_svg, figure11_svg, Metric};
use hevco::study::{Study, StudyResult};
use hevco::sweep::SweepPoint;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::sim::Trace;

struct Fixture {
    study: Study,
    result: StudyResult,
    before: Trace,
    after: Trace,
}

fn fixture() -> &'static Fixture {
    static FIXTURE: OnceLock<Fixture> = OnceLock::new();
    FIXTURE.get_or_init(|| {
        let mut config = Config::default();
        config.outer.max_evaluations = 24;
        config.outer.archive_size = 8;
        config.inner.max_evaluations = 12;
        config.inner.archive_size = 4;
        let study = Study::new(
            config,
            default_engine_map(),
            default_motor_map(),
            DriveCycle::nedc(),
        )
        .expect("tiny study config is valid");
        let result = study.run(|_| ControlFlow::Continue(())).expect("tiny study runs");
        let trace = |p| {
            study
                .simulate(p, true)
                .expect("simulates")
                .1
                .trace
                .expect("trace recorded")
        };
        let before = trace(&result.before.design);
        let after = trace(&result.after.design);
        Fixture {
            study,
            result,
            before,
            after,
        }
    })
}

/// Writes `name` to `$HEVCO_PLOTS_DIR` when set.
fn keep(name: &str, text: &str) {
    if let Some(dir) = std::env::var_os("HEVCO_PLOTS_DIR") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).expect("plots dir");
        std::fs::write(dir.join(name), text).expect("write plot");
    }
}

/// What a figure holds: counts of drawn elements and every text.
struct Parsed {
    polylines: usize,
    rects: usize,
    circles: usize,
    texts: Vec<String>,
}

impl Parsed {
    fn has_text(&self, needle: &str) -> bool {
        self.texts.iter().any(|t| t.contains(needle))
    }

    fn assert_texts(&self, needles: &[&str]) {
        for n in needles {
            assert!(self.has_text(n), "no text containing {n:?} in {:?}", self.texts);
        }
    }
}

fn parse(svg: &str) -> Parsed {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not valid XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "root element");
    assert_eq!(root.tag_name().namespace(), Some("http://www.w3.org/2000/svg"));
    assert!(root.attribute("viewBox").is_some(), "viewBox for scaling");
    let count = |name: &str| doc.descendants().filter(|n| n.tag_name().name() == name).count();
    for node in doc.descendants().filter(|n| n.is_element()) {
        for attr in node.attributes() {
            assert!(
                !attr.value().contains("NaN") && !attr.value().contains("inf"),
                "non-finite coordinate in <{} {}={:?}>",
                node.tag_name().name(),
                attr.name(),
                attr.value()
            );
        }
    }
    Parsed {
        polylines: count("polyline"),
        rects: count("rect"),
        circles: count("circle"),
        texts: doc
            .descendants()
            .filter(|n| n.tag_name().name() == "text")
            .map(|n| n.text().unwrap_or_default().to_string())
            .collect(),
    }
}

#[test]
fn figure10_has_power_soc_and_c_rate_before_and_after() {
    let f = fixture();
    let cfg = f.study.config();
    let svg = figure10_svg(&f.before, &f.after, &cfg.ems, &cfg.constraints).expect("draws");
    keep("figure10.svg", &svg);
    let p = parse(&svg);
    // 2 columns × (3 power series + SoC + C-rate + the SoC window's 2 lines + the zero lines).
    assert!(p.polylines >= 2 * 5, "{} polylines", p.polylines);
    p.assert_texts(&[
        "Figure 10",
        "Before",
        "After",
        "power (kW)",
        "demand",
        "ICE",
        "battery",
        "SoC (%)",
        "SoC window",
        "ε",
        "C-rate (1/h)",
        "C_min = -3",
        "time (s)",
    ]);
    // The whole trace is drawn: a polyline with one point per step.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let longest = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .map(|n| n.attribute("points").unwrap_or("").split_whitespace().count())
        .max()
        .unwrap_or(0);
    assert!(
        longest >= f.after.len() / 2,
        "longest polyline {longest} points of {}",
        f.after.len()
    );
}

#[test]
fn figure10_survives_empty_and_nan_traces() {
    let f = fixture();
    let cfg = f.study.config();
    let empty = Trace::default();
    let p = parse(&figure10_svg(&empty, &empty, &cfg.ems, &cfg.constraints).expect("draws"));
    p.assert_texts(&["no data", "SoC (%)"]);

    let mut nan = f.after.clone();
    for k in (0..nan.len()).step_by(7) {
        nan.soc[k] = f64::NAN;
        nan.pwr_ice_w[k] = f64::INFINITY;
        nan.c_rate[k] = f64::NAN;
    }
    nan.time_s[3] = f64::NAN;
    let p = parse(&figure10_svg(&nan, &empty, &cfg.ems, &cfg.constraints).expect("draws"));
    assert!(p.polylines > 10, "broken lines are drawn in pieces");
}

#[test]
fn figure11_compares_fuel_and_stacked_cost() {
    let f = fixture();
    let svg = figure11_svg(&f.result).expect("draws");
    keep("figure11.svg", &svg);
    let p = parse(&svg);
    // 2 fuel bars + 5 components × 2 bars (+ legend swatches and the backgrounds).
    assert!(p.rects >= 12, "{} rects", p.rects);
    p.assert_texts(&[
        "Figure 11",
        "fuel (L/100 km)",
        "powertrain cost (€)",
        "before",
        "after",
        "engine (ICE)",
        "battery",
        "L/100 km",
        " €",
    ]);
    let improvement = |pct: f64| {
        if pct >= 0.0 {
            format!("improvement {pct:.1} %")
        } else {
            format!("worse by {:.1} %", -pct)
        }
    };
    p.assert_texts(&[
        &improvement(f.result.improvement_pct.fuel),
        &improvement(f.result.improvement_pct.cost),
        &format!("{:.2} L/100 km", f.result.after.fuel_l_per_100km),
    ]);
}

#[test]
fn convergence_shows_outer_and_inner_searches() {
    let f = fixture();
    assert!(!f.result.inner_convergence.is_empty());
    let svg = convergence_svg(&f.result).expect("draws");
    keep("convergence.svg", &svg);
    let p = parse(&svg);
    // Step lines: outer best, τ of the best, inner best (+ legend swatches).
    assert!(p.polylines >= 3, "{} polylines", p.polylines);
    // Every design and every τ tried is a dot (+ legend dots).
    let n_points = f.result.history.len() + f.result.inner_convergence.len();
    assert!(p.circles >= n_points, "{} circles < {n_points}", p.circles);
    p.assert_texts(&[
        "best objective so far",
        "outer evaluations",
        "objective (€",
        "τ tried",
        "τ (s",
        "inner evaluations",
        "fuel + penalties",
        // The inner panels say what was tuned (the default control vector, not τ alone).
        "8 parameters tuned, τ shown",
        "objective of each control",
    ]);
}

#[test]
fn convergence_of_an_empty_result_is_a_valid_figure() {
    let mut result = fixture().result.clone();
    result.history.clear();
    result.convergence.clear();
    result.inner_convergence.clear();
    let p = parse(&convergence_svg(&result).expect("draws"));
    p.assert_texts(&["no data"]);
}

fn grid() -> Vec<SweepPoint> {
    let mut points = Vec::new();
    for ice in [30.0, 40.0, 50.0, 60.0] {
        for batt in [3.0, 4.0, 5.0] {
            for em in [50.0, 60.0] {
                points.push(SweepPoint {
                    ice_kw: ice,
                    batt_kwh: batt,
                    em_kw: em,
                    tau_s: 10.0,
                    control: hevco::control::RuleControl::default(),
                    fuel_l_per_100km: 4.0 + ice / 100.0 - batt / 50.0,
                    fuel_l_per_100km_corrected: 4.0 + ice / 100.0 - batt / 50.0,
                    cost_eur: 100.0 * ice + 400.0 * batt + 30.0 * em,
                    objective: 100.0 * ice + 400.0 * batt + 30.0 * em,
                    // The smallest engine cannot follow the cycle.
                    feasible: ice > 30.0,
                    broken: if ice > 30.0 {
                        String::new()
                    } else {
                        "power_demand".into()
                    },
                    margin_charge_sustaining_pct: 0.1,
                    margin_soc_window_pct: 1.0,
                    margin_c_rate_per_h: 0.5,
                    margin_power_demand_kwh: if ice > 30.0 { 0.0 } else { -0.1 },
                });
            }
        }
    }
    points[10].fuel_l_per_100km = f64::NAN;
    points
}

#[test]
fn contour_maps_cost_and_fuel_with_infeasible_cells() {
    let points = grid();
    for (metric, name, needles) in [
        (
            Metric::Cost,
            "contour_cost.svg",
            ["Powertrain cost (€)", "cost (€)"],
        ),
        (
            Metric::Fuel,
            "contour_fuel.svg",
            ["Fuel consumption (L/100 km)", "fuel (L/100 km)"],
        ),
    ] {
        let svg = contour_svg(&points, metric).expect("draws");
        keep(name, &svg);
        let p = parse(&svg);
        // 12 cells + the colour bar's 64 bands.
        assert!(p.rects >= 12 + 64, "{} rects", p.rects);
        p.assert_texts(&needles);
        p.assert_texts(&[
            "engine power (kW)",
            "battery energy (kWh)",
            "no feasible design",
            "9 with a feasible design",
            "value @ motor kW",
            "ringed in red: the best feasible cell",
        ]);
        // 3 infeasible cells crossed with 2 strokes each.
        assert!(p.polylines >= 6, "{} polylines", p.polylines);
    }
    let svg = contour_svg(&points, Metric::Cost).unwrap();
    let p = parse(&svg);
    p.assert_texts(&["the best feasible cell, 6.7k at 40 kW, 3 kWh, motor 50 kW"]);
    // The key of the ring sits outside the map: below the x axis's description, not over a cell.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let y_of = |needle: &str| -> f64 {
        doc.descendants()
            .find(|n| n.tag_name().name() == "text" && n.text().is_some_and(|t| t.contains(needle)))
            .and_then(|n| n.attribute("y"))
            .and_then(|y| y.parse().ok())
            .unwrap_or_else(|| panic!("no text {needle}"))
    };
    assert!(y_of("ringed in red") > y_of("engine power (kW)"));
}

#[test]
fn contour_with_one_value_per_axis_or_no_points_is_valid() {
    let one: Vec<SweepPoint> = grid()
        .into_iter()
        .filter(|p| p.ice_kw == 50.0 && p.batt_kwh == 4.0)
        .collect();
    assert_eq!(one.len(), 2);
    let p = parse(&contour_svg(&one, Metric::Fuel).expect("draws"));
    p.assert_texts(&["1 × 1 cells", "ringed in red: the best feasible cell"]);
    let column: Vec<SweepPoint> = grid().into_iter().filter(|p| p.ice_kw == 50.0).collect();
    parse(&contour_svg(&column, Metric::Cost).expect("draws"));
    let p = parse(&contour_svg(&[], Metric::Cost).expect("draws"));
    p.assert_texts(&["no data"]);
    let infeasible: Vec<SweepPoint> = grid().into_iter().filter(|p| !p.feasible).collect();
    let p = parse(&contour_svg(&infeasible, Metric::Cost).expect("draws"));
    p.assert_texts(&["0 with a feasible design"]);
}

#[test]
fn report_holds_headline_tables_and_every_figure() {
    let f = fixture();
    let cfg = f.study.config();
    let figure10 = figure10_svg(&f.before, &f.after, &cfg.ems, &cfg.constraints).unwrap();
    let figure11 = figure11_svg(&f.result).unwrap();
    let convergence = convergence_svg(&f.result).unwrap();
    let tables = "## Table 6 <fuel & cost>\n\n| Objective | Before | After |\n|---|--:|--:|\n\
                  | Fuel (L/100 km) | 5.1 | 4.8 |\n| Cost (€) | 28100 | 23200 |\n";
    let svgs = [
        ("Figure 10: power, SoC & C-rate", figure10.as_str()),
        ("Figure 11", figure11.as_str()),
        ("Convergence", convergence.as_str()),
    ];
    let html = report_html(&f.result, tables, &svgs);
    keep("report.html", &html);
    for (_, svg) in &svgs {
        assert!(html.contains(svg.trim()), "every SVG is inlined");
    }
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<table>") && html.contains("<td style=\"text-align:right\">23200</td>"));
    assert!(html.contains("<h2>Table 6 &lt;fuel &amp; cost&gt;</h2>"));
    assert!(html.contains("<figcaption>Figure 10: power, SoC &amp; C-rate</figcaption>"));
    assert!(html.contains(&format!(
        "{:.2} → {:.2} L/100 km",
        f.result.before.fuel_l_per_100km, f.result.after.fuel_l_per_100km
    )));
    assert!(html.contains(&format!(
        "{:.0} → {:.0} €",
        f.result.before.cost_eur, f.result.after.cost_eur
    )));
    assert!(html.contains(&format!("<dd>{}</dd>", f.result.seed)));
    assert!(html.contains(&format!("{} designs", f.result.evaluations.outer)));
    assert!(html.contains("Binding at the optimum") && html.contains("Termination"));
    assert!(html.contains(&f.result.termination.replace('&', "&amp;")));
    // Self-contained: no scripts, no external references.
    assert!(!html.contains("<script"));
    assert!(!html.contains("<link"));
    assert!(!html.contains("src=\"http"));
}
