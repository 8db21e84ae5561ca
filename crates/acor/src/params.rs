//! Algorithm parameters of ACO_R and how samples are kept within the bounds.
//!
//! The defaults are those of Socha & Dorigo (2008), doi:10.1016/j.ejor.2006.06.046:
//! archive size k = 50, ants per iteration m = 2, selection pressure q = 10⁻⁴, pheromone
//! evaporation / width factor ξ = 0.85. For multimodal functions they use q = 0.1, which spreads
//! the guide selection over more of the archive.

use serde::{Deserialize, Serialize};

use crate::AcorError;

/// How a Gaussian sample that falls outside `[lo, hi]` is brought back into the box.
///
/// The default is [`BoundsHandling::Clamp`], chosen by measurement (the crate README, `cargo run
/// -p acor --release --example benchmarks -- bounds`): over 20 seeds its median evaluations to
/// success are 1.1–22× fewer than resampling's where the optimum lies on the boundary of the box
/// (a corner, a face, or beyond it), and between 6 % fewer and 9 % more where it lies inside. [`BoundsHandling::Resample`] redraws
/// the variable from the same Gaussian until it lands inside, which samples the Gaussian kernel
/// truncated to the box; after `max_tries` failed draws the last draw is reflected, and a final
/// clamp guards against rounding, so a sample is always within the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundsHandling {
    /// Redraw the variable (truncated Gaussian); reflect after `max_tries` failed draws.
    Resample {
        /// Number of draws before falling back to reflection (≥ 1).
        max_tries: u32,
    },
    /// Reflect at the violated bound (folded repeatedly for far excursions).
    Reflect,
    /// Clamp to the violated bound (puts probability mass exactly on the bound, so an optimum
    /// on the bound is reached exactly); the default.
    Clamp,
}

impl Default for BoundsHandling {
    /// [`BoundsHandling::Clamp`] (see the measurement above).
    fn default() -> Self {
        BoundsHandling::Clamp
    }
}

/// Parameters of an ACO_R run.
///
/// Construct with struct-update syntax from [`Params::default`], which holds the values of
/// Socha & Dorigo (2008):
///
/// ```
/// let params = acor::Params { max_evaluations: 10_000, ..acor::Params::default() };
/// assert_eq!(params.archive_size, 50);
/// assert_eq!(params.n_ants, 2);
/// assert!(params.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// Archive size k: the number of solutions kept (default 50, must be ≥ 2).
    pub archive_size: usize,
    /// Ants per iteration m: new solutions sampled from the archive each iteration (default 2).
    pub n_ants: usize,
    /// Selection pressure q of eq. 14 (default 10⁻⁴: almost always the best solution guides;
    /// Socha & Dorigo use 0.1 for multimodal functions). Must be finite and > 0.
    pub q: f64,
    /// Width factor ξ of eq. 16 (default 0.85; larger is slower convergence). Must be finite, > 0.
    pub xi: f64,
    /// Evaluation budget, the initial archive included (default 10 000, must be ≥ k).
    pub max_evaluations: usize,
    /// Stop once the best cost is ≤ this value (default `None`).
    pub target_cost: Option<f64>,
    /// Stop after this many iterations after the initial archive (default `None`).
    pub max_iterations: Option<usize>,
    /// Stop after this many consecutive iterations without a strict improvement of the best cost
    /// (default `None`; must be ≥ 1 when given).
    pub stagnation_limit: Option<usize>,
    /// How samples are kept within the bounds (default [`BoundsHandling::Clamp`]).
    pub bounds_handling: BoundsHandling,
}

impl Default for Params {
    /// k = 50, m = 2, q = 10⁻⁴, ξ = 0.85 (Socha & Dorigo, 2008), 10 000 evaluations, no target,
    /// no iteration or stagnation limit, clamping at the bounds.
    fn default() -> Self {
        Params {
            archive_size: 50,
            n_ants: 2,
            q: 1e-4,
            xi: 0.85,
            max_evaluations: 10_000,
            target_cost: None,
            max_iterations: None,
            stagnation_limit: None,
            bounds_handling: BoundsHandling::default(),
        }
    }
}

impl Params {
    /// Checks every parameter, returning the first problem found.
    ///
    /// ```
    /// let bad = acor::Params { q: 0.0, ..acor::Params::default() };
    /// assert!(matches!(bad.validate(), Err(acor::AcorError::InvalidQ { .. })));
    /// ```
    pub fn validate(&self) -> Result<(), AcorError> {
        if self.archive_size < 2 {
            return Err(AcorError::ArchiveTooSmall {
                archive_size: self.archive_size,
            });
        }
        if self.n_ants == 0 {
            return Err(AcorError::NoAnts);
        }
        if !(self.q.is_finite() && self.q > 0.0) {
            return Err(AcorError::InvalidQ { q: self.q });
        }
        if !(self.xi.is_finite() && self.xi > 0.0) {
            return Err(AcorError::InvalidXi { xi: self.xi });
        }
        if self.max_evaluations < self.archive_size {
            return Err(AcorError::BudgetTooSmall {
                max_evaluations: self.max_evaluations,
                archive_size: self.archive_size,
            });
        }
        if self.target_cost.is_some_and(f64::is_nan) {
            return Err(AcorError::InvalidTarget);
        }
        if self.stagnation_limit == Some(0) {
            return Err(AcorError::InvalidStagnationLimit);
        }
        if self.bounds_handling == (BoundsHandling::Resample { max_tries: 0 }) {
            return Err(AcorError::InvalidResampleTries);
        }
        Ok(())
    }
}

/// Checks that `bounds` is non-empty and every pair is a finite interval with `lo < hi`.
///
/// ```
/// assert!(acor::validate_bounds(&[(-1.0, 1.0)]).is_ok());
/// assert!(acor::validate_bounds(&[(1.0, 1.0)]).is_err());
/// ```
pub fn validate_bounds(bounds: &[(f64, f64)]) -> Result<(), AcorError> {
    if bounds.is_empty() {
        return Err(AcorError::EmptyBounds);
    }
    for (index, &(lo, hi)) in bounds.iter().enumerate() {
        let ok = lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite();
        if !ok {
            return Err(AcorError::InvalidBound { index, lo, hi });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_socha_dorigo() {
        let p = Params::default();
        assert_eq!(p.archive_size, 50);
        assert_eq!(p.n_ants, 2);
        assert_eq!(p.q, 1e-4);
        assert_eq!(p.xi, 0.85);
        assert!(p.validate().is_ok());
    }

    #[test]
    fn default_bounds_handling_is_clamp_as_measured() {
        // Chosen from `cargo run -p acor --release --example benchmarks -- bounds` (crate README);
        // `tests/test_functions.rs` checks the evaluations it buys on boundary optima.
        assert_eq!(Params::default().bounds_handling, BoundsHandling::Clamp);
        assert_eq!(BoundsHandling::default(), BoundsHandling::Clamp);
    }

    #[test]
    fn invalid_params_are_rejected() {
        let d = Params::default();
        let cases = [
            Params {
                archive_size: 1,
                ..d.clone()
            },
            Params {
                n_ants: 0,
                ..d.clone()
            },
            Params { q: 0.0, ..d.clone() },
            Params { q: -1.0, ..d.clone() },
            Params {
                q: f64::NAN,
                ..d.clone()
            },
            Params { xi: 0.0, ..d.clone() },
            Params {
                xi: f64::INFINITY,
                ..d.clone()
            },
            Params {
                max_evaluations: 0,
                ..d.clone()
            },
            Params {
                max_evaluations: 49,
                ..d.clone()
            },
            Params {
                target_cost: Some(f64::NAN),
                ..d.clone()
            },
            Params {
                stagnation_limit: Some(0),
                ..d.clone()
            },
            Params {
                bounds_handling: BoundsHandling::Resample { max_tries: 0 },
                ..d.clone()
            },
        ];
        for params in cases {
            assert!(params.validate().is_err(), "{params:?} should be rejected");
        }
    }

    #[test]
    fn invalid_bounds_are_rejected() {
        assert_eq!(validate_bounds(&[]), Err(AcorError::EmptyBounds));
        for b in [
            (1.0, 1.0),
            (2.0, 1.0),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
            (-f64::MAX, f64::MAX),
        ] {
            assert!(validate_bounds(&[(0.0, 1.0), b]).is_err(), "{b:?}");
        }
        let err = validate_bounds(&[(0.0, 1.0), (3.0, 2.0)]).unwrap_err();
        assert!(err.to_string().contains("bounds[1] = (3, 2)"), "{err}");
    }
}
