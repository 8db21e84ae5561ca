//! # acor — continuous ant colony optimization (ACO_R)
//!
//! ACO_R minimises `f(x)` over a box `a ≤ x ≤ b` with a *solution archive* of k solutions that
//! plays the role of the pheromone, after K. Socha and M. Dorigo, "Ant colony optimization for
//! continuous domains", *European Journal of Operational Research* 185 (2008) 1155–1173,
//! doi:[10.1016/j.ejor.2006.06.046](https://doi.org/10.1016/j.ejor.2006.06.046); it is the
//! optimizer of section 4 (eq. 14–16) of the hevco co-design paper. This crate knows nothing
//! about vehicles.
//!
//! ## The algorithm
//!
//! 1. **Pheromone representation.** The archive is initialised with k solutions drawn uniformly
//!    within the bounds, evaluated and sorted from best to worst.
//! 2. **Solution construction.** Solution S_j of rank j gets the weight and probability
//!
//!    ```text
//!    w_j = exp(−(rank(j) − 1)² / (2 q² k²)) / (q k √(2π))        (eq. 14)
//!    p_j = w_j / Σ_{a=1..k} w_a                                  (eq. 15)
//!    ```
//!
//!    Each of the m ants of an iteration picks **one** guide S_guide with probability p_j and
//!    samples **every** variable i from a Gaussian with mean S_guide^i and
//!
//!    ```text
//!    σ_guide^i = ξ Σ_{r=1..k} |S_r^i − S_guide^i| / (k − 1)      (eq. 16)
//!    ```
//!
//!    (the guide's own term is zero, so σ is ξ times its mean distance to the k − 1 others).
//! 3. **Pheromone update.** The evaluated ants join the archive and the worst solutions are
//!    dropped so that k remain.
//!
//! Unlike mealpy 3.0.3's `OriginalACOR`, which picks a guide per variable with a roulette wheel
//! that never selects the best rank, the guide here is drawn once per ant and the best-ranked
//! solution is always the most likely guide (tested).
//!
//! ## Defaults
//!
//! [`Params::default`] holds the values of Socha & Dorigo: k = 50, m = 2, q = 10⁻⁴, ξ = 0.85.
//! With q = 10⁻⁴ the best solution guides (almost) every ant — fast on unimodal functions.
//! Socha & Dorigo use q = 0.1 for multimodal functions, which spreads the search over more
//! archive members.
//!
//! ## Conventions
//!
//! * **Costs.** A NaN or infinite cost (either sign) ranks worse than every finite cost and never
//!   breaks the sort ([`compare_costs`]); ties keep the older solution first.
//! * **Bounds.** Samples outside the box are clamped to the bound ([`BoundsHandling::Clamp`],
//!   the default, chosen by measurement: far fewer evaluations where the optimum lies on the
//!   boundary, a few per cent more where it lies inside; see the crate README).
//!   [`BoundsHandling::Resample`] (a truncated Gaussian, reflected after `max_tries` failed
//!   draws) and [`BoundsHandling::Reflect`] are available. Every point handed out lies within
//!   the bounds.
//! * **Budget.** Evaluations count the initial archive: with k = 50 the first 50 evaluations
//!   build the archive. The last batch is shortened so that `max_evaluations` is never exceeded.
//! * **Randomness.** A [`AcorRng`] (ChaCha8) seeded from a `u64`, used only while asking for a
//!   batch and always in the same order, so a seed fixes the run whatever evaluates the batches
//!   and whatever the number of threads.
//!
//! ## Interfaces
//!
//! * [`minimize`] / [`try_minimize`]: one call, sequential evaluation.
//! * [`minimize_par`] / [`try_minimize_par`]: batches evaluated on the rayon pool, bit-identical
//!   to the sequential run.
//! * [`minimize_batch`]: the caller evaluates whole batches (its own pool, another process, a
//!   cluster) and observes every iteration through an [`IterationRecord`] callback that can
//!   stop the run.
//! * [`Acor`]: the ask/tell core, serde-serializable for exact checkpoint and resume.
//! * With the `argmin` feature, `argmin_adapter::AcorSolver` runs ACO_R as an argmin 0.11
//!   `Solver`.
//!
//! ```
//! let bounds = vec![(-5.0, 5.0); 10];
//! let params = acor::Params { max_evaluations: 10_000, ..acor::Params::default() };
//! let sol: acor::Solution =
//!     acor::minimize(|x: &[f64]| x.iter().map(|v| v * v).sum(), &bounds, &params, 42);
//! assert!(sol.f < 1e-8);
//! assert_eq!(sol.x.len(), 10);
//! assert!(sol.evaluations <= 10_000);
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod archive;
mod error;
mod executor;
mod float_serde;
mod optimizer;
mod params;
mod record;
pub mod test_functions;
mod weights;

#[cfg(feature = "argmin")]
pub mod argmin_adapter;

use std::ops::ControlFlow;

pub use archive::{compare_costs, Archive};
pub use error::AcorError;
pub use executor::{
    AskTell, BoxError, Checkpoint, Executor, ExecutorError, JsonCheckpoint, JsonLinesLog, Observer,
};
pub use optimizer::{Acor, AcorRng};
pub use params::{validate_bounds, BoundsHandling, Params};
pub use record::{IterationRecord, Solution, Termination};
pub use weights::{rank_weights, selection_probabilities};

/// Minimises `objective` over `bounds` with ACO_R, evaluating one ant at a time.
///
/// # Panics
///
/// Panics with the message `acor::minimize: <error>` if `bounds` or `params` are invalid (see
/// [`AcorError`]); use [`try_minimize`] to get the error instead.
///
/// ```
/// let bounds = [(-3.0, 7.0); 4];
/// let params = acor::Params { target_cost: Some(1e-4), ..acor::Params::default() };
/// let sol = acor::minimize(acor::test_functions::sphere, &bounds, &params, 1);
/// assert_eq!(sol.termination, acor::Termination::TargetReached);
/// assert!(sol.f <= 1e-4);
/// ```
pub fn minimize<F>(objective: F, bounds: &[(f64, f64)], params: &Params, seed: u64) -> Solution
where
    F: FnMut(&[f64]) -> f64,
{
    match try_minimize(objective, bounds, params, seed) {
        Ok(solution) => solution,
        Err(err) => panic!("acor::minimize: {err}"),
    }
}

/// Like [`minimize`], returning an error for invalid `bounds` or `params` instead of panicking.
///
/// ```
/// let err = acor::try_minimize(|x: &[f64]| x[0], &[(1.0, 0.0)], &acor::Params::default(), 1);
/// assert!(matches!(err, Err(acor::AcorError::InvalidBound { index: 0, .. })));
/// ```
pub fn try_minimize<F>(
    objective: F,
    bounds: &[(f64, f64)],
    params: &Params,
    seed: u64,
) -> Result<Solution, AcorError>
where
    F: FnMut(&[f64]) -> f64,
{
    Ok(Acor::new(bounds, params, seed)?.run(objective))
}

/// Minimises `objective` with each batch of ants evaluated in parallel on the current rayon
/// pool (use `pool.install(|| …)` to choose one). Bit-identical to [`minimize`] for the same
/// seed, whatever the number of threads. Parallelism pays off for expensive objectives and
/// batches of several ants (raise [`Params::n_ants`]).
///
/// # Panics
///
/// Panics with the message `acor::minimize_par: <error>` if `bounds` or `params` are invalid;
/// use [`try_minimize_par`] to get the error instead.
///
/// ```
/// let params = acor::Params { max_evaluations: 2_000, ..acor::Params::default() };
/// let f = acor::test_functions::sphere;
/// let par = acor::minimize_par(f, &[(-1.0, 1.0); 3], &params, 4);
/// let seq = acor::minimize(f, &[(-1.0, 1.0); 3], &params, 4);
/// assert_eq!(par, seq);
/// ```
pub fn minimize_par<F>(objective: F, bounds: &[(f64, f64)], params: &Params, seed: u64) -> Solution
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    match try_minimize_par(objective, bounds, params, seed) {
        Ok(solution) => solution,
        Err(err) => panic!("acor::minimize_par: {err}"),
    }
}

/// Like [`minimize_par`], returning an error for invalid input instead of panicking.
///
/// ```
/// let params = acor::Params { n_ants: 0, ..acor::Params::default() };
/// let res = acor::try_minimize_par(|x: &[f64]| x[0], &[(0.0, 1.0)], &params, 1);
/// assert_eq!(res, Err(acor::AcorError::NoAnts));
/// ```
pub fn try_minimize_par<F>(
    objective: F,
    bounds: &[(f64, f64)],
    params: &Params,
    seed: u64,
) -> Result<Solution, AcorError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    Ok(Acor::new(bounds, params, seed)?.run_par(objective))
}

/// The general driver: `batch_objective` evaluates a whole batch of ants (in its own rayon
/// pool, another process, …) and returns one cost per ant in order; `observer` receives an
/// [`IterationRecord`] after every iteration (the initial archive is iteration 0) and returns
/// [`ControlFlow::Break`] to stop the run ([`Termination::StoppedByCaller`]).
///
/// Errors for invalid input, and with [`AcorError::CostCountMismatch`] if `batch_objective`
/// returns the wrong number of costs.
///
/// ```
/// use std::ops::ControlFlow;
/// use rayon::prelude::*;
///
/// let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().expect("pool");
/// let params = acor::Params { n_ants: 4, max_evaluations: 3_000, ..acor::Params::default() };
/// let mut best_so_far = Vec::new();
/// let sol = acor::minimize_batch(
///     |ants: &[Vec<f64>]| {
///         pool.install(|| ants.par_iter().map(|x| acor::test_functions::rosenbrock(x)).collect())
///     },
///     &[(-5.0, 10.0); 2],
///     &params,
///     3,
///     |rec: &acor::IterationRecord| {
///         best_so_far.push(rec.best_cost);
///         ControlFlow::Continue(())
///     },
/// )?;
/// assert!(sol.f < 1e-3);
/// assert!(best_so_far.windows(2).all(|w| w[1] <= w[0]));
/// # Ok::<(), acor::AcorError>(())
/// ```
pub fn minimize_batch<F, O>(
    batch_objective: F,
    bounds: &[(f64, f64)],
    params: &Params,
    seed: u64,
    observer: O,
) -> Result<Solution, AcorError>
where
    F: FnMut(&[Vec<f64>]) -> Vec<f64>,
    O: FnMut(&IterationRecord) -> ControlFlow<()>,
{
    Acor::new(bounds, params, seed)?.run_batch(batch_objective, observer)
}
