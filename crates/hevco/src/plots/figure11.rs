//! Figure 11 of the paper (fuel consumption and powertrain cost, before and after the co-design):
//! two bar panels, fuel (L/100 km) and the cost (€) stacked by component, each with its improvement in
//! the caption and the values on the bars.

use plotters::prelude::*;

use crate::study::StudyResult;

use super::axes::{finite_range, fmt_tick, keyed, linear_ticks, Keyed};
use super::panel::{
    build_panel, label_above, legend, render_figure, Axis, Grid, Margins, PanelStyle, C_GREY, C_SOC,
};
use super::PlotError;

/// The look of both panels (the cost panel has a wider y label area for its longer numbers).
const FUEL_PANEL: PanelStyle = PanelStyle {
    caption_size: 19,
    margins: Margins::all(15),
    x_label_area: 40,
    y_label_area: 60,
    tick_size: 14,
    desc_size: 15,
    grid: Grid::Horizontal,
};
const COST_PANEL: PanelStyle = PanelStyle {
    y_label_area: 75,
    ..FUEL_PANEL
};

/// Colours of the cost components, bottom to top.
const C_STACK: [RGBColor; 5] = [
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(188, 189, 34),
    RGBColor(31, 119, 180),
    RGBColor(23, 190, 207),
];

/// Improvement as a label: "−5.0 % (better)" reads badly, so: "improvement 5.0 %" or
/// "worse by 3.2 %".
fn improvement_label(pct: f64) -> String {
    if !pct.is_finite() {
        "change n/a".to_string()
    } else if pct >= 0.0 {
        format!("improvement {pct:.1} %")
    } else {
        format!("worse by {:.1} %", -pct)
    }
}

/// The x axis of both panels: two categories, before and after.
fn categories() -> Axis<'static> {
    Axis {
        coord: keyed(0.0..2.0, vec![0.5, 1.5]),
        desc: None,
        label: Box::new(|v: &f64| {
            if *v < 1.0 {
                "before (initial)".to_string()
            } else {
                "after (optimum)".to_string()
            }
        }),
    }
}

/// A y axis from 0 to 18 % above the highest finite value, and that value (1 when there is none).
fn value_axis(values: [f64; 2], desc: &str) -> (Axis<'_>, f64) {
    let v_max = finite_range(values).map_or(1.0, |(_, hi)| hi.max(1e-9));
    let range = 0.0..v_max * 1.18;
    let (ticks, step) = linear_ticks(&range, 6.0);
    let coord: Keyed = keyed(range, ticks);
    (Axis::new(coord, desc, move |v: &f64| fmt_tick(*v, step)), v_max)
}

/// The left and right edges of bar `i`.
fn bar(i: usize) -> (f64, f64) {
    (i as f64 + 0.2, i as f64 + 0.8)
}

/// Figure 11 of the paper: fuel consumption (L/100 km) before vs after, and the powertrain cost (€)
/// before vs after stacked by component (engine, motor, inverter, battery, DC-DC), each with its
/// improvement % in the caption and the values on the bars.
pub fn figure11_svg(result: &StudyResult) -> Result<String, PlotError> {
    let title = "Figure 11 — fuel consumption and powertrain cost, before and after";
    render_figure((1200, 600), Some((title, 24)), |page| {
        let (left, right) = page.split_horizontally(560);
        fuel_panel(&left, result)?;
        cost_panel(&right, result)
    })
}

/// Fuel consumption before (grey) and after (green).
fn fuel_panel(area: &super::panel::Area<'_>, result: &StudyResult) -> Result<(), PlotError> {
    let basis = result.improvement_pct.fuel_basis;
    let fuel = [result.before.fuel_on(basis), result.after.fuel_on(basis)];
    let (title, axis) = match basis {
        crate::objective::FuelBasis::Raw => ("Fuel consumption", "fuel (L/100 km)"),
        crate::objective::FuelBasis::Corrected => {
            ("Fuel, charge-corrected", "charge-corrected fuel (L/100 km)")
        }
    };
    let (y, f_max) = value_axis(fuel, axis);
    let mut chart = build_panel(
        area,
        &FUEL_PANEL,
        Some(format!(
            "{title} — {}",
            improvement_label(result.improvement_pct.fuel)
        )),
        categories(),
        y,
    )?;
    for (i, v) in fuel.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        let (x0, x1) = bar(i);
        let colour = if i == 0 { C_GREY } else { C_SOC };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x0, 0.0), (x1, *v)],
            colour.filled(),
        )))?;
        chart.draw_series(std::iter::once(label_above(
            format!("{v:.2} L/100 km"),
            ((x0 + x1) / 2.0, *v + f_max * 0.02),
        )))?;
    }
    Ok(())
}

/// Powertrain cost before and after, stacked by component, with its legend.
fn cost_panel(area: &super::panel::Area<'_>, result: &StudyResult) -> Result<(), PlotError> {
    let outcomes = [&result.before, &result.after];
    let cost = [result.before.cost_eur, result.after.cost_eur];
    let (y, c_max) = value_axis(cost, "powertrain cost (€)");
    let mut chart = build_panel(
        area,
        &COST_PANEL,
        Some(format!(
            "Powertrain cost — {}",
            improvement_label(result.improvement_pct.cost)
        )),
        categories(),
        y,
    )?;
    let names = ["engine (ICE)", "motor (EM)", "inverter", "battery", "DC-DC"];
    for (k, name) in names.iter().enumerate() {
        let colour = C_STACK[k];
        let rects: Vec<_> = outcomes
            .iter()
            .enumerate()
            .filter_map(|(i, o)| {
                let b = &o.cost_breakdown_eur;
                let parts = [b.ice, b.em, b.inverter, b.battery, b.dcdc];
                let base: f64 = parts[..k].iter().filter(|v| v.is_finite()).sum();
                let v = parts[k];
                let (x0, x1) = bar(i);
                v.is_finite()
                    .then(|| Rectangle::new([(x0, base), (x1, base + v)], colour.filled()))
            })
            .collect();
        chart
            .draw_series(rects)?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], colour.filled()));
    }
    for (i, v) in cost.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        let (x0, x1) = bar(i);
        chart.draw_series(std::iter::once(label_above(
            format!("{} €", fmt_tick(*v, 1.0)),
            ((x0 + x1) / 2.0, *v + c_max * 0.02),
        )))?;
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85)
}
