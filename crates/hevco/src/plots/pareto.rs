//! The cost–fuel Pareto front (not a figure of the paper, which optimises cost alone; it places the
//! paper's optimum at the low-cost end of the trade-off): every feasible candidate, the front, the
//! minimum-cost and minimum-fuel designs.

use plotters::prelude::*;

use crate::pareto::ParetoResult;

use super::axes::{finite_range, fmt_tick, keyed, linear_ticks, padded};
use super::panel::{
    build_panel, dot_swatch, legend, line_swatch, no_data_suffix, render_figure, Axis, C_BATT, C_GREY, C_ICE,
    C_SOC, SINGLE_PANEL,
};
use super::PlotError;

/// The cost–fuel trade-off: every feasible candidate (grey), the Pareto front (line and points), the
/// paper's single-objective (minimum-cost) optimum marked in red, the minimum-fuel design in green.
pub fn pareto_svg(result: &ParetoResult) -> Result<String, PlotError> {
    render_figure((900, 600), None, |page| {
        let all = || result.candidates.iter().chain(&result.front);
        let x_range = padded(finite_range(all().map(|p| p.cost_eur)), 0.05, (0.0, 1.0));
        let (y_range, hidden) = fuel_range(result);
        let (x_ticks, x_step) = linear_ticks(&x_range, 6.0);
        let (y_ticks, y_step) = linear_ticks(&y_range, 6.0);
        let mut chart = build_panel(
            page,
            &SINGLE_PANEL,
            Some(format!(
                "Pareto front: powertrain cost vs fuel ({} designs, {} on the front{}){}",
                result.candidates.len(),
                result.front.len(),
                if hidden > 0 {
                    format!("; {hidden} dearer in fuel above the axis")
                } else {
                    String::new()
                },
                no_data_suffix(result.front.is_empty())
            )),
            Axis::new(
                keyed(x_range, x_ticks),
                "powertrain cost (€)",
                move |v: &f64| fmt_tick(*v, x_step),
            ),
            Axis::new(
                keyed(y_range.clone(), y_ticks),
                "fuel consumption (L/100 km)",
                move |v: &f64| fmt_tick(*v, y_step),
            ),
        )?;
        chart
            .draw_series(
                result
                    .candidates
                    .iter()
                    .filter(|p| p.cost_eur.is_finite() && y_range.contains(&p.fuel_l_per_100km))
                    .map(|p| Circle::new((p.cost_eur, p.fuel_l_per_100km), 2, C_GREY.filled())),
            )?
            .label("feasible design evaluated")
            .legend(dot_swatch(3, C_GREY));
        let front: Vec<(f64, f64)> = result
            .front
            .iter()
            .map(|p| (p.cost_eur, p.fuel_l_per_100km))
            .collect();
        chart
            .draw_series(LineSeries::new(front.clone(), C_BATT.stroke_width(2)))?
            .label("Pareto front (non-dominated)")
            .legend(line_swatch(C_BATT.stroke_width(2)));
        chart.draw_series(front.iter().map(|p| Circle::new(*p, 4, C_BATT.filled())))?;
        let c = &result.cost_optimum;
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (c.cost_eur, c.fuel_l_per_100km),
                9,
                C_ICE.filled(),
            )))?
            .label(format!(
                "single-objective optimum (min cost): {:.0} €, {:.2} L/100 km",
                c.cost_eur, c.fuel_l_per_100km
            ))
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, C_ICE.filled()));
        let f = &result.fuel_optimum;
        chart
            .draw_series(std::iter::once(Circle::new(
                (f.cost_eur, f.fuel_l_per_100km),
                7,
                C_SOC.filled(),
            )))?
            .label(format!(
                "minimum fuel: {:.0} €, {:.2} L/100 km",
                f.cost_eur, f.fuel_l_per_100km
            ))
            .legend(dot_swatch(5, C_SOC));
        legend(&mut chart, SeriesLabelPosition::UpperRight, 0.9)
    })
}

/// The fuel axis fitted to the front: from just below its lowest fuel to its highest plus as much
/// again (at least 5 % of it, and room for the legend), so the front is not squashed by far-off
/// candidates; and how many candidates lie above it (not drawn, counted in the title).
fn fuel_range(result: &ParetoResult) -> (std::ops::Range<f64>, usize) {
    let front = finite_range(result.front.iter().map(|p| p.fuel_l_per_100km));
    let Some((lo, hi)) = front else {
        let all = result.candidates.iter().map(|p| p.fuel_l_per_100km);
        return (padded(finite_range(all), 0.05, (0.0, 1.0)), 0);
    };
    let span = (hi - lo).max(0.05 * hi);
    let range = (lo - 0.15 * span)..(hi + 1.6 * span);
    let hidden = result
        .candidates
        .iter()
        .filter(|p| p.fuel_l_per_100km.is_finite() && p.fuel_l_per_100km > range.end)
        .count();
    (range, hidden)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pareto::ParetoPoint;

    fn at(cost_eur: f64, fuel_l_per_100km: f64) -> ParetoPoint {
        ParetoPoint {
            ice_kw: 30.0,
            batt_kwh: 7.0,
            em_kw: 50.0,
            tau_s: 1.0,
            control: crate::control::RuleControl::default(),
            fuel_l_per_100km,
            cost_eur,
        }
    }

    #[test]
    fn the_fuel_axis_fits_the_front_not_the_farthest_candidate() {
        let front = vec![at(14_834.0, 2.84), at(20_000.0, 2.72), at(25_941.0, 2.65)];
        let result = ParetoResult {
            seed: 1,
            cost_optimum: front[0],
            cost_optimum_note: None,
            fuel_optimum: front[2],
            candidates: vec![at(15_000.0, 2.9), at(30_000.0, 7.0), at(16_000.0, 3.05)],
            front,
            epsilon_fuel_l_per_100km: 1e-3,
            runs: Vec::new(),
            simulations: 0,
            elapsed_s: 0.0,
            interrupted: false,
        };
        let (range, hidden) = fuel_range(&result);
        assert!(range.start < 2.65 && range.start > 2.6, "{range:?}");
        assert!(range.end > 2.9 && range.end < 3.2, "{range:?}");
        assert_eq!(hidden, 1);
        let svg = pareto_svg(&result).unwrap();
        assert!(svg.contains("1 dearer in fuel above the axis"));
    }
}
