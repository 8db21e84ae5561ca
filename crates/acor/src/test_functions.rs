//! Standard test functions of Socha & Dorigo (2008), with their optima and the initialisation
//! ranges used there, for tests, benchmarks and examples.
//!
//! | function | D | range | f* |
//! |---|---|---|---|
//! | sphere | any | [−3, 7]^D | 0 |
//! | ellipsoid | any | [−3, 7]^D | 0 |
//! | Rosenbrock | any | [−5, 10]^D | 0 |
//! | Branin | 2 | [−5, 10] × [0, 15] | 0.397 887 357 729 738 |
//! | Goldstein–Price | 2 | [−2, 2]² | 3 |
//!
//! and functions whose optimum lies on the boundary of the box, for the choice of the bounds
//! handling:
//!
//! | function | D | range | optimum | f* |
//! |---|---|---|---|---|
//! | sphere at a corner | any | [−3, 7]^D | (7, …, 7), a corner | 0 |
//! | sphere beyond the box | any | [−3, 7]^D | (7, …, 7), minimiser outside | 9 D |
//! | linear | any | [−3, 7]^D | (−3, …, −3), a corner | −3 D |
//! | optimum on a face | any | [−3, 7]^D | (−3, 0, …, 0) | −3 |
//! | Rosenbrock | any | [−5, 1]^D | (1, …, 1), a corner | 0 |
//!
//! The success criterion of Socha & Dorigo is |f − f*| < ε₁ |f*| + ε₂ with ε₁ = ε₂ = 10⁻⁴
//! ([`success_threshold`]); [`trials`] runs a function over several seeds with it.

use std::f64::consts::PI;

/// f*(Branin) = 5 / (4π): the value at its three global minima.
pub const BRANIN_MIN: f64 = 5.0 / (4.0 * PI);

/// f(x) = Σ x_i².
pub fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// f(x) = Σ_i (100^((i−1)/(D−1)) x_i)², as in Socha & Dorigo (condition number 10⁴).
pub fn ellipsoid(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return sphere(x);
    }
    x.iter()
        .enumerate()
        .map(|(i, v)| {
            let scaled = 100f64.powf(i as f64 / (n - 1) as f64) * v;
            scaled * scaled
        })
        .sum()
}

/// f(x) = Σ_{i<D} 100 (x_{i+1} − x_i²)² + (x_i − 1)².
pub fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2))
        .sum()
}

/// Branin RCOS function of two variables (uses `x[0]`, `x[1]`).
///
/// # Panics
///
/// Panics if `x` has fewer than two elements.
pub fn branin(x: &[f64]) -> f64 {
    let (x1, x2) = (x[0], x[1]);
    let b = 5.1 / (4.0 * PI * PI);
    let c = 5.0 / PI;
    let t = 1.0 / (8.0 * PI);
    (x2 - b * x1 * x1 + c * x1 - 6.0).powi(2) + 10.0 * (1.0 - t) * x1.cos() + 10.0
}

/// Goldstein–Price function of two variables (uses `x[0]`, `x[1]`); f* = 3 at (0, −1).
///
/// # Panics
///
/// Panics if `x` has fewer than two elements.
pub fn goldstein_price(x: &[f64]) -> f64 {
    let (x1, x2) = (x[0], x[1]);
    let a = 1.0
        + (x1 + x2 + 1.0).powi(2)
            * (19.0 - 14.0 * x1 + 3.0 * x1 * x1 - 14.0 * x2 + 6.0 * x1 * x2 + 3.0 * x2 * x2);
    let b = 30.0
        + (2.0 * x1 - 3.0 * x2).powi(2)
            * (18.0 - 32.0 * x1 + 12.0 * x1 * x1 + 48.0 * x2 - 36.0 * x1 * x2 + 27.0 * x2 * x2);
    a * b
}

/// The cost below which a run counts as a success: f* + 10⁻⁴ |f*| + 10⁻⁴.
///
/// ```
/// assert_eq!(acor::test_functions::success_threshold(0.0), 1e-4);
/// ```
pub fn success_threshold(f_opt: f64) -> f64 {
    f_opt + 1e-4 * f_opt.abs() + 1e-4
}

/// f(x) = Σ (x_i − 7)²: on [−3, 7]^D its minimiser (7, …, 7) is the upper corner of the box; f* = 0.
pub fn sphere_at_corner(x: &[f64]) -> f64 {
    x.iter().map(|v| (v - 7.0) * (v - 7.0)).sum()
}

/// f(x) = Σ (x_i − 10)²: on [−3, 7]^D the unconstrained minimiser lies outside the box and the
/// optimum within it is the corner (7, …, 7); f* = 9 D.
pub fn sphere_beyond(x: &[f64]) -> f64 {
    x.iter().map(|v| (v - 10.0) * (v - 10.0)).sum()
}

/// f(x) = Σ x_i: on [−3, 7]^D the optimum is the lower corner (−3, …, −3); f* = −3 D.
pub fn linear(x: &[f64]) -> f64 {
    x.iter().sum()
}

/// f(x) = x_1 + Σ_{i≥2} x_i²: on [−3, 7]^D the optimum (−3, 0, …, 0) lies on a face of the box
/// (one variable on its bound, the others inside); f* = −3.
pub fn on_face(x: &[f64]) -> f64 {
    x.first().copied().unwrap_or(0.0) + x.iter().skip(1).map(|v| v * v).sum::<f64>()
}

/// What a test function gives over several seeds (see [`trials`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Trials {
    /// Runs that met the success criterion.
    pub successes: usize,
    /// Runs made (one per seed).
    pub runs: usize,
    /// Median evaluations of the successful runs (the initial archive included); NaN if none.
    pub median_evaluations: f64,
    /// Largest f − f* at the end of a run.
    pub worst_gap: f64,
}

/// Runs `f` over `bounds` once per seed of `seeds` with `params`, stopping at success
/// (`target_cost` = [`success_threshold`]`(f_opt)`), and summarises the runs.
///
/// ```
/// use acor::test_functions::{sphere, trials};
/// let params = acor::Params { max_evaluations: 5_000, ..acor::Params::default() };
/// let t = trials(sphere, &[(-3.0, 7.0); 2], 0.0, &params, 0..3);
/// assert_eq!((t.successes, t.runs), (3, 3));
/// assert!(t.median_evaluations < 5_000.0);
/// ```
pub fn trials(
    f: fn(&[f64]) -> f64,
    bounds: &[(f64, f64)],
    f_opt: f64,
    params: &crate::Params,
    seeds: std::ops::Range<u64>,
) -> Trials {
    let params = crate::Params {
        target_cost: Some(success_threshold(f_opt)),
        ..params.clone()
    };
    let mut evaluations = Vec::new();
    let mut worst_gap = f64::NEG_INFINITY;
    let mut runs = 0;
    for seed in seeds {
        let sol = crate::minimize(f, bounds, &params, seed);
        runs += 1;
        worst_gap = worst_gap.max(sol.f - f_opt);
        if (sol.f - f_opt).abs() < 1e-4 * f_opt.abs() + 1e-4 {
            evaluations.push(sol.evaluations);
        }
    }
    evaluations.sort_unstable();
    let n = evaluations.len();
    let median_evaluations = match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => evaluations[n / 2] as f64,
        _ => (evaluations[n / 2 - 1] + evaluations[n / 2]) as f64 / 2.0,
    };
    Trials {
        successes: n,
        runs,
        median_evaluations,
        worst_gap,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn optima() {
        assert_eq!(sphere(&[0.0; 10]), 0.0);
        assert_eq!(ellipsoid(&[0.0; 10]), 0.0);
        assert_eq!(rosenbrock(&[1.0; 5]), 0.0);
        for x in [[-PI, 12.275], [PI, 2.275], [9.42478, 2.475]] {
            assert_relative_eq!(branin(&x), BRANIN_MIN, max_relative = 1e-5);
        }
        assert_relative_eq!(goldstein_price(&[0.0, -1.0]), 3.0, max_relative = 1e-12);
    }

    #[test]
    fn ellipsoid_scales_the_last_axis_by_100() {
        let mut x = [0.0; 10];
        x[9] = 1.0;
        assert_relative_eq!(ellipsoid(&x), 1e4, max_relative = 1e-12);
        x[9] = 0.0;
        x[0] = 1.0;
        assert_eq!(ellipsoid(&x), 1.0);
    }
}
