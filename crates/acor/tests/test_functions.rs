//! Standard test functions of Socha & Dorigo (2008) with their success criterion
//! |f − f*| < 10⁻⁴ |f*| + 10⁻⁴, default parameters (k = 50, m = 2, q = 10⁻⁴, ξ = 0.85),
//! a budget of 10 000 evaluations and 20 seeds. The run stops at success (`target_cost`), so
//! `evaluations` is the number of evaluations to success.

use acor::test_functions::{
    branin, ellipsoid, goldstein_price, rosenbrock, sphere, sphere_at_corner, trials, Trials, BRANIN_MIN,
};

fn run_case(f: fn(&[f64]) -> f64, bounds: &[(f64, f64)], f_opt: f64) -> Trials {
    let params = acor::Params {
        max_evaluations: 10_000,
        ..acor::Params::default()
    };
    trials(f, bounds, f_opt, &params, 0..20)
}

/// The default bounds handling (clamp) was chosen for optima on the boundary; resampling needs
/// 775 and 873 median evaluations on these two (crate README), clamping 56 and 361.
#[test]
fn default_bounds_handling_reaches_boundary_optima_quickly() {
    let corner = run_case(rosenbrock, &[(-5.0, 1.0); 2], 0.0);
    assert_eq!(corner.successes, 20);
    assert!(
        corner.median_evaluations <= 100.0,
        "median {}",
        corner.median_evaluations
    );
    let corner_10d = run_case(sphere_at_corner, &[(-3.0, 7.0); 10], 0.0);
    assert_eq!(corner_10d.successes, 20);
    assert!(
        corner_10d.median_evaluations <= 500.0,
        "median {}",
        corner_10d.median_evaluations
    );
}

#[test]
fn sphere_10d() {
    let out = run_case(sphere, &[(-3.0, 7.0); 10], 0.0);
    assert!(out.successes >= 19, "{} / 20 successes", out.successes);
    assert!(
        out.median_evaluations <= 950.0,
        "median {} evaluations",
        out.median_evaluations
    );
}

#[test]
fn ellipsoid_10d() {
    let out = run_case(ellipsoid, &[(-3.0, 7.0); 10], 0.0);
    assert!(out.successes >= 19, "{} / 20 successes", out.successes);
    assert!(
        out.median_evaluations <= 1400.0,
        "median {} evaluations",
        out.median_evaluations
    );
}

#[test]
fn rosenbrock_2d() {
    let out = run_case(rosenbrock, &[(-5.0, 10.0); 2], 0.0);
    assert!(out.successes >= 19, "{} / 20 successes", out.successes);
}

#[test]
fn branin_2d() {
    let out = run_case(branin, &[(-5.0, 10.0), (0.0, 15.0)], BRANIN_MIN);
    assert!(out.successes >= 19, "{} / 20 successes", out.successes);
}

#[test]
fn goldstein_price_2d() {
    let out = run_case(goldstein_price, &[(-2.0, 2.0); 2], 3.0);
    assert!(out.successes >= 19, "{} / 20 successes", out.successes);
}
