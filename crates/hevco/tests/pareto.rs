//! The cost–fuel Pareto front: no reported point is dominated, the paper's optimum sits at its
//! low-cost end.

use std::ops::ControlFlow;

use hevco::config::Config;
use hevco::pareto::{dominates, pareto, pareto_csv};
use hevco::study::Study;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::maps::{default_engine_map, default_motor_map};

#[test]
fn front_is_non_dominated_and_spans_cost_to_fuel_optimum() {
    let mut config = Config::default();
    config.outer.max_evaluations = 80;
    let study = Study::new(
        config,
        default_engine_map(),
        default_motor_map(),
        DriveCycle::nedc(),
    )
    .unwrap();
    let r = pareto(&study, 4, |_, _| ControlFlow::Continue(())).unwrap();
    assert_eq!(r.runs.len(), 4);
    assert!(r.front.len() >= 2, "{:?}", r.front);
    for a in &r.front {
        assert!(!r.front.iter().any(|b| dominates(b, a)), "{a:?} is dominated");
        assert!(
            !r.candidates.iter().any(|b| dominates(b, a)),
            "{a:?} is dominated by a candidate"
        );
    }
    // Sorted by cost, fuel falling.
    assert!(r
        .front
        .windows(2)
        .all(|w| w[0].cost_eur <= w[1].cost_eur && w[0].fuel_l_per_100km > w[1].fuel_l_per_100km));
    let min_cost = r
        .candidates
        .iter()
        .map(|p| p.cost_eur)
        .fold(f64::INFINITY, f64::min);
    // The single-objective end is the minimum-cost run's optimum; when another run found a cheaper
    // design the result says why they differ.
    assert!(
        r.cost_optimum.cost_eur == min_cost || r.cost_optimum_note.is_some(),
        "{r:?}"
    );
    assert_eq!(r.cost_optimum, r.runs[0].optimum);
    assert!(r.fuel_optimum.fuel_l_per_100km < r.cost_optimum.fuel_l_per_100km);
    let csv = pareto_csv(&r);
    assert_eq!(csv.lines().count(), r.front.len() + 1);
    let marked = usize::from(r.front.contains(&r.cost_optimum));
    assert_eq!(csv.lines().filter(|l| l.ends_with(",true")).count(), marked);
    let svg = hevco::plots::pareto_svg(&r).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("single-objective optimum"));
}
