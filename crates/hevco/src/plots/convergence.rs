//! The convergence of the nested search (not a figure of the paper; it shows how the result of
//! Figures 10–11 was found): the outer search's best objective over the designs evaluated, and the
//! inner τ search of the optimum (τ tried and the objective of each).

use plotters::prelude::*;

use crate::study::{StudyResult, UNBUILDABLE_OBJECTIVE};

use super::axes::{finite_range, padded, union, YAxis};
use super::panel::{
    build_panel, dot_swatch, draw_step_line, legend, no_data_suffix, render_figure, Axis, Grid, Margins,
    PanelStyle, C_BATT, C_ICE,
};
use super::PlotError;

/// The look of the outer panel (wide y labels for €); the inner panels have narrower ones.
const OUTER_PANEL: PanelStyle = PanelStyle {
    caption_size: 18,
    margins: Margins::all(12),
    x_label_area: 40,
    y_label_area: 75,
    tick_size: 13,
    desc_size: 15,
    grid: Grid::Both,
};
const INNER_PANEL: PanelStyle = PanelStyle {
    y_label_area: 60,
    ..OUTER_PANEL
};

/// Convergence of the nested search: (left) the best outer objective against outer evaluations as a
/// step line over every evaluated design (feasible green, infeasible grey; the y axis turns
/// logarithmic when penalties make it span more than a factor 5); (middle) the inner τ search of the
/// optimum: τ tried against inner evaluation (log y) with the τ of the best so far; (right) the inner
/// objective of each τ tried and its best so far.
pub fn convergence_svg(result: &StudyResult) -> Result<String, PlotError> {
    let title = format!(
        "Convergence of the nested search (seed {}, {} outer / {} inner evaluations)",
        result.seed, result.evaluations.outer, result.evaluations.inner
    );
    render_figure((1500, 560), Some((&title, 22)), |page| {
        let panels = page.split_evenly((1, 3));
        outer_panel(&panels[0], result)?;
        inner_panels(&panels[1], &panels[2], result)
    })
}

/// Every design evaluated (feasible green, infeasible grey) and the best objective so far.
fn outer_panel(area: &super::panel::Area<'_>, result: &StudyResult) -> Result<(), PlotError> {
    // Best so far per evaluation, from the history (or the per-iteration records).
    let mut outer_best: Vec<(f64, f64)> = Vec::new();
    let mut best = f64::INFINITY;
    for e in &result.history {
        if e.objective.is_finite() {
            best = best.min(e.objective);
        }
        if best.is_finite() {
            outer_best.push(((e.index + 1) as f64, best));
        }
    }
    if outer_best.is_empty() {
        outer_best = result
            .convergence
            .iter()
            .filter(|c| c.best_objective.is_finite())
            .map(|c| (c.evaluations as f64, c.best_objective))
            .collect();
    }
    let evaluated: Vec<(f64, f64, bool)> = result
        .history
        .iter()
        .filter(|e| e.objective.is_finite() && e.objective < UNBUILDABLE_OBJECTIVE)
        .map(|e| ((e.index + 1) as f64, e.objective, e.feasible))
        .collect();
    let outer_y = YAxis::new(
        union(
            finite_range(
                outer_best
                    .iter()
                    .map(|p| p.1)
                    .filter(|v| *v < UNBUILDABLE_OBJECTIVE),
            ),
            finite_range(evaluated.iter().map(|p| p.1)),
        ),
        5.0,
    )
    .with_tick_near(outer_best.last().map_or(f64::NAN, |p| p.1));
    let outer_x = padded(
        finite_range(
            outer_best
                .iter()
                .map(|p| p.0)
                .chain(evaluated.iter().map(|p| p.0)),
        )
        .map(|(_, b)| (0.0, b)),
        0.02,
        (0.0, 1.0),
    );

    let y_desc = if outer_y.log {
        "objective (€, log scale)"
    } else {
        "objective (€)"
    };
    let mut chart = build_panel(
        area,
        &OUTER_PANEL,
        Some(format!(
            "Outer: best objective{}",
            no_data_suffix(outer_best.is_empty())
        )),
        Axis::linear(&outer_x, 6.0, "outer evaluations"),
        Axis::new(outer_y.coord_with_headroom(), y_desc, |v: &f64| outer_y.label(*v)),
    )?;
    for (feasible, colour, label) in [
        (false, RGBColor(160, 160, 160), "design evaluated (infeasible)"),
        (true, RGBColor(120, 200, 120), "design evaluated (feasible)"),
    ] {
        chart
            .draw_series(evaluated.iter().filter(|p| p.2 == feasible).filter_map(|p| {
                let y = outer_y.map(p.1);
                y.is_finite().then(|| Circle::new((p.0, y), 3, colour.filled()))
            }))?
            .label(label)
            .legend(dot_swatch(4, colour));
    }
    draw_step_line(
        &mut chart,
        &outer_best,
        |y| shown(&outer_y, y),
        BLACK.stroke_width(2),
        "best objective so far",
    )?;
    legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85)
}

/// `y` in plot space when it is finite and inside the axis range.
fn shown(axis: &YAxis, y: f64) -> Option<f64> {
    let y = axis.map(y);
    (y.is_finite() && axis.range.contains(&y)).then_some(y)
}

/// " (8 parameters tuned, τ shown)" when the inner search tuned more than τ, else nothing.
fn tuned_words(result: &StudyResult) -> String {
    match result.control_tuned.len() {
        0 | 1 => String::new(),
        n => format!(" ({n} parameters tuned, τ shown)"),
    }
}

/// The inner search of the optimum: τ tried with the τ of the best so far (middle), and the
/// objective of each τ tried with the best so far (right).
fn inner_panels(
    tau_area: &super::panel::Area<'_>,
    obj_area: &super::panel::Area<'_>,
    result: &StudyResult,
) -> Result<(), PlotError> {
    let inner = &result.inner_convergence;
    let inner_x = padded(
        finite_range(inner.iter().map(|p| (p.evaluation + 1) as f64)).map(|(_, b)| (0.0, b)),
        0.02,
        (0.0, 1.0),
    );
    let final_tau = inner
        .iter()
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .map_or(f64::NAN, |p| p.tau.s());
    let tau_y = YAxis::new(finite_range(inner.iter().map(|p| p.tau.s())), 1.0).with_tick_near(final_tau);
    let inner_obj: Vec<f64> = inner
        .iter()
        .map(|p| p.objective)
        .filter(|v| *v < UNBUILDABLE_OBJECTIVE)
        .collect();
    let obj_y = YAxis::new(finite_range(inner_obj.iter().copied()), 5.0)
        .with_tick_near(inner.last().map_or(f64::NAN, |p| p.best_objective));
    // τ of the best so far.
    let mut best_tau = Vec::new();
    let mut best_inner = f64::INFINITY;
    let mut tau_at_best = f64::NAN;
    for p in inner {
        if p.objective < best_inner {
            best_inner = p.objective;
            tau_at_best = p.tau.s();
        }
        best_tau.push(((p.evaluation + 1) as f64, tau_at_best));
    }
    let style = BLACK.stroke_width(2);

    // τ tried.
    let y_desc = if tau_y.log { "τ (s, log scale)" } else { "τ (s)" };
    let mut chart = build_panel(
        tau_area,
        &INNER_PANEL,
        Some(format!(
            "Inner search of the optimum{}: τ{}",
            tuned_words(result),
            no_data_suffix(inner.is_empty())
        )),
        Axis::linear(&inner_x, 6.0, "inner evaluations"),
        Axis::new(tau_y.coord_with_headroom(), y_desc, |v: &f64| tau_y.label(*v)),
    )?;
    chart
        .draw_series(inner.iter().filter_map(|p| {
            let y = tau_y.map(p.tau.s());
            y.is_finite()
                .then(|| Circle::new(((p.evaluation + 1) as f64, y), 3, C_BATT.filled()))
        }))?
        .label("τ tried")
        .legend(dot_swatch(4, C_BATT));
    draw_step_line(
        &mut chart,
        &best_tau,
        |y| Some(tau_y.map(y)).filter(|y| y.is_finite()),
        style,
        "τ of the best so far",
    )?;
    legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85)?;

    // Objective of each τ tried.
    let y_desc = if obj_y.log {
        "fuel + penalties (L/100 km, log)"
    } else {
        "fuel + penalties (L/100 km)"
    };
    let mut chart = build_panel(
        obj_area,
        &INNER_PANEL,
        Some(format!(
            "Inner search of the optimum: objective of each {}{}",
            if result.control_tuned.len() > 1 {
                "control"
            } else {
                "τ"
            },
            no_data_suffix(inner.is_empty())
        )),
        Axis::linear(&inner_x, 6.0, "inner evaluations"),
        Axis::new(obj_y.coord_with_headroom(), y_desc, |v: &f64| obj_y.label(*v)),
    )?;
    chart
        .draw_series(inner.iter().filter_map(|p| {
            shown(&obj_y, p.objective).map(|y| Circle::new(((p.evaluation + 1) as f64, y), 3, C_ICE.filled()))
        }))?
        .label(if result.control_tuned.len() > 1 {
            "objective of the control tried"
        } else {
            "objective of τ tried"
        })
        .legend(dot_swatch(4, C_ICE));
    let best_obj: Vec<(f64, f64)> = inner
        .iter()
        .map(|p| ((p.evaluation + 1) as f64, p.best_objective))
        .collect();
    draw_step_line(&mut chart, &best_obj, |y| shown(&obj_y, y), style, "best so far")?;
    legend(&mut chart, SeriesLabelPosition::UpperRight, 0.85)
}
