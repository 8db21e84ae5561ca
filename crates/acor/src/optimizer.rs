//! The ask/tell core of ACO_R (the drivers built on it are in `drivers.rs`, the Gaussian sampling in
//! `sampling.rs`).
//!
//! One iteration:
//!
//! 1. **ask** — for each of the m ants, choose *one* guide solution S_l of the archive with the
//!    probabilities p_j of eq. 15, then sample *every* variable i from the Gaussian
//!    N(S_l^i, σ_l^i) with σ_l^i = ξ Σ_r |S_r^i − S_l^i| / (k − 1) (eq. 16; the guide's own term is
//!    zero). The very first ask returns the k solutions of the initial archive, drawn uniformly
//!    within the bounds.
//! 2. the caller evaluates the batch — anywhere, in any order, in parallel or not;
//! 3. **tell** — the ants join the archive, the worst are dropped so that k remain.
//!
//! The random number generator ([`AcorRng`], ChaCha8) is only used in `ask`, always in the same
//! order (per ant: one uniform draw for the guide, then one or more standard normal draws per
//! variable), so the results depend on the seed alone, never on how or where the batch was
//! evaluated. The whole state, RNG included, is serde-serializable: a run serialized after any
//! `ask` or `tell` and restored continues exactly as if it had never been interrupted.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::archive::{compare_costs, Archive};
use crate::params::{validate_bounds, Params};
use crate::record::{IterationRecord, Termination};
use crate::weights::{choose_guide, cumulative_probabilities};
use crate::AcorError;

mod drivers;
mod initial;
mod sampling;

use sampling::{guide_sigma, sample_within};

/// The random number generator of a run: ChaCha with 8 rounds, seeded from a `u64` with
/// [`SeedableRng::seed_from_u64`].
pub type AcorRng = ChaCha8Rng;

/// Everything that defines where a run is; this is what is serialized.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct AcorState {
    params: Params,
    bounds: Vec<(f64, f64)>,
    seed: Option<u64>,
    rng: AcorRng,
    archive: Archive,
    /// Ants handed out by the last `ask` and not yet told.
    pending: Vec<Vec<f64>>,
    /// Whether `pending` is outstanding (it may be empty once the budget is spent).
    asked: bool,
    evaluations: usize,
    iterations: usize,
    iterations_since_improvement: usize,
}

/// An ACO_R optimizer driven by ask/tell, or by one of its `run*` drivers.
///
/// ```
/// let bounds = vec![(-5.0, 5.0); 3];
/// let params = acor::Params { max_evaluations: 2_000, ..acor::Params::default() };
/// let mut opt = acor::Acor::new(&bounds, &params, 42)?;
/// while opt.termination().is_none() {
///     let ants = opt.ask();
///     let costs: Vec<f64> = ants.iter().map(|x| x.iter().map(|v| v * v).sum()).collect();
///     opt.tell(&costs)?;
/// }
/// let (best_x, best_cost) = opt.best().expect("the archive is initialised");
/// assert!(best_cost < 1e-6);
/// assert_eq!(best_x.len(), 3);
/// # Ok::<(), acor::AcorError>(())
/// ```
///
/// A state can be checkpointed with any serde format and resumed exactly:
///
/// ```
/// # let bounds = vec![(-5.0, 5.0); 2];
/// # let params = acor::Params::default();
/// let mut opt = acor::Acor::new(&bounds, &params, 7)?;
/// let ants = opt.ask();
/// opt.tell(&vec![1.0; ants.len()])?;
/// let checkpoint = serde_json::to_string(&opt).expect("serializable");
/// let restored: acor::Acor = serde_json::from_str(&checkpoint).expect("valid checkpoint");
/// assert_eq!(restored, opt);
/// # Ok::<(), acor::AcorError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Acor {
    state: AcorState,
    /// Cumulative selection probabilities (eq. 15), derived from k and q.
    cum_probs: Vec<f64>,
    /// σ of the guide `sigma_guide`, one per variable (eq. 16), valid for the archive as it is:
    /// ants of a batch, and batches told no better than the archive's worst, share the guide's σ.
    sigma: Vec<f64>,
    /// The archive rank whose σ `sigma` holds (`None` once the archive or ξ has changed).
    sigma_guide: Option<usize>,
    /// Recycled ant buffers, so that a steady-state iteration allocates nothing.
    spare: Vec<Vec<f64>>,
}

impl PartialEq for Acor {
    /// Two optimizers are equal when their serializable states are equal.
    fn eq(&self, other: &Self) -> bool {
        self.state == other.state
    }
}

impl Serialize for Acor {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.state.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Acor {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let state = AcorState::deserialize(deserializer)?;
        Acor::from_state(state).map_err(serde::de::Error::custom)
    }
}

impl Acor {
    /// A new optimizer over `bounds` (one `(lo, hi)` per variable), seeded with `seed`.
    ///
    /// ```
    /// let opt = acor::Acor::new(&[(-1.0, 1.0), (0.0, 10.0)], &acor::Params::default(), 1)?;
    /// assert_eq!(opt.evaluations(), 0);
    /// assert!(acor::Acor::new(&[], &acor::Params::default(), 1).is_err());
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn new(bounds: &[(f64, f64)], params: &Params, seed: u64) -> Result<Self, AcorError> {
        Self::build(bounds, params, Some(seed), AcorRng::seed_from_u64(seed))
    }

    /// A new optimizer drawing from a caller-supplied generator (e.g. one stream of a
    /// [`AcorRng`] with [`AcorRng::set_stream`] for independent parallel runs).
    ///
    /// ```
    /// use rand::SeedableRng;
    /// let mut rng = acor::AcorRng::seed_from_u64(3);
    /// rng.set_stream(2);
    /// let opt = acor::Acor::with_rng(&[(0.0, 1.0)], &acor::Params::default(), rng)?;
    /// assert_eq!(opt.seed(), None);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn with_rng(bounds: &[(f64, f64)], params: &Params, rng: AcorRng) -> Result<Self, AcorError> {
        Self::build(bounds, params, None, rng)
    }

    fn build(
        bounds: &[(f64, f64)],
        params: &Params,
        seed: Option<u64>,
        rng: AcorRng,
    ) -> Result<Self, AcorError> {
        params.validate()?;
        validate_bounds(bounds)?;
        let state = AcorState {
            params: params.clone(),
            bounds: bounds.to_vec(),
            seed,
            rng,
            archive: Archive::new(bounds.len(), params.archive_size),
            pending: Vec::new(),
            asked: false,
            evaluations: 0,
            iterations: 0,
            iterations_since_improvement: 0,
        };
        Self::from_state(state)
    }

    fn from_state(state: AcorState) -> Result<Self, AcorError> {
        state.params.validate()?;
        validate_bounds(&state.bounds)?;
        let dim = state.bounds.len();
        let k = state.params.archive_size;
        state.archive.check(dim, k).map_err(AcorError::InvalidState)?;
        let initialised = !state.archive.is_empty();
        if initialised && state.archive.len() != k {
            return Err(AcorError::InvalidState(format!(
                "archive holds {} solutions, expected archive_size {k}",
                state.archive.len()
            )));
        }
        if !state.asked && !state.pending.is_empty() {
            return Err(AcorError::InvalidState(
                "pending ants without an outstanding ask".to_owned(),
            ));
        }
        if let Some(ant) = state.pending.iter().find(|ant| ant.len() != dim) {
            return Err(AcorError::InvalidState(format!(
                "a pending ant has {} variables, expected {dim}",
                ant.len()
            )));
        }
        if state.evaluations < state.archive.len() {
            return Err(AcorError::InvalidState(format!(
                "{} evaluations cannot have filled an archive of {}",
                state.evaluations,
                state.archive.len()
            )));
        }
        Ok(Acor {
            cum_probs: cumulative_probabilities(k, state.params.q),
            sigma: vec![0.0; dim],
            sigma_guide: None,
            spare: Vec::new(),
            state,
        })
    }

    /// Replaces the parameters, e.g. to extend the budget of a resumed run. The archive size k
    /// cannot change.
    ///
    /// ```
    /// let mut opt = acor::Acor::new(&[(0.0, 1.0)], &acor::Params::default(), 1)?;
    /// let more = acor::Params { max_evaluations: 50_000, ..acor::Params::default() };
    /// opt.set_params(&more)?;
    /// assert_eq!(opt.params().max_evaluations, 50_000);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn set_params(&mut self, params: &Params) -> Result<(), AcorError> {
        params.validate()?;
        if params.archive_size != self.state.params.archive_size {
            return Err(AcorError::InvalidState(format!(
                "archive_size (k) cannot change during a run: {} -> {}",
                self.state.params.archive_size, params.archive_size
            )));
        }
        self.cum_probs = cumulative_probabilities(params.archive_size, params.q);
        self.state.params = params.clone();
        self.sigma_guide = None;
        Ok(())
    }

    /// The parameters of the run.
    pub fn params(&self) -> &Params {
        &self.state.params
    }

    /// The bounds of the run.
    pub fn bounds(&self) -> &[(f64, f64)] {
        &self.state.bounds
    }

    /// The seed the run started from (`None` when built with [`Acor::with_rng`]).
    pub fn seed(&self) -> Option<u64> {
        self.state.seed
    }

    /// Objective evaluations told so far, the initial archive included.
    pub fn evaluations(&self) -> usize {
        self.state.evaluations
    }

    /// Iterations completed after the initial archive.
    pub fn iterations(&self) -> usize {
        self.state.iterations
    }

    /// The solution archive, best first (empty until the initial batch has been told).
    pub fn archive(&self) -> &Archive {
        &self.state.archive
    }

    /// Best decision vector and its cost, once the initial archive has been told.
    pub fn best(&self) -> Option<(&[f64], f64)> {
        Some((self.state.archive.solution(0)?, self.state.archive.cost(0)?))
    }

    /// σ of eq. 16 for the archive member at `rank_idx` (0 is the best) as the guide:
    /// σ^i = ξ Σ_r |S_r^i − S_guide^i| / (k − 1).
    pub fn sigma(&self, rank_idx: usize) -> Option<Vec<f64>> {
        if rank_idx >= self.state.archive.len() {
            return None;
        }
        let mut sigma = vec![0.0; self.state.bounds.len()];
        guide_sigma(&self.state.archive, rank_idx, self.state.params.xi, &mut sigma);
        Some(sigma)
    }

    /// The outstanding batch (empty when none is).
    pub(crate) fn pending(&self) -> &[Vec<f64>] {
        &self.state.pending
    }

    /// Whether a batch from [`ask`](Acor::ask) is waiting for [`tell`](Acor::tell).
    pub fn is_waiting_for_costs(&self) -> bool {
        self.state.asked
    }

    /// The reason to stop, if one applies now; `None` while the run should go on.
    ///
    /// Checked in this order: target reached, evaluation budget, iteration limit, stagnation.
    /// Always `None` before the initial archive has been told.
    pub fn termination(&self) -> Option<Termination> {
        let state = &self.state;
        let params = &state.params;
        let (_, best_cost) = self.best()?;
        if params
            .target_cost
            .is_some_and(|target| best_cost.is_finite() && best_cost <= target)
        {
            return Some(Termination::TargetReached);
        }
        if state.evaluations >= params.max_evaluations {
            return Some(Termination::MaxEvaluations);
        }
        if params
            .max_iterations
            .is_some_and(|limit| state.iterations >= limit)
        {
            return Some(Termination::MaxIterations);
        }
        if params
            .stagnation_limit
            .is_some_and(|limit| state.iterations_since_improvement >= limit)
        {
            return Some(Termination::Stagnation);
        }
        None
    }

    /// The per-iteration record of the current state (`None` before the initial archive).
    pub fn record(&self) -> Option<IterationRecord> {
        let (best_x, best_cost) = self.best()?;
        Some(IterationRecord {
            iteration: self.state.iterations,
            evaluations: self.state.evaluations,
            best_cost,
            best_x: best_x.to_vec(),
            archive_spread: self.state.archive.spread(&self.state.bounds),
        })
    }

    /// The next batch of ants to evaluate, as owned vectors.
    ///
    /// The first batch is the initial archive (k points uniform in the bounds); later batches
    /// hold m ants, fewer when the evaluation budget has less room left (none once it is spent).
    /// Asking again before telling returns the same batch. See [`ask_borrowed`](Acor::ask_borrowed)
    /// for a copy-free version.
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        self.ask_borrowed().to_vec()
    }

    /// Like [`ask`](Acor::ask) without copying the batch.
    pub fn ask_borrowed(&mut self) -> &[Vec<f64>] {
        if !self.state.asked {
            self.generate_batch();
            self.state.asked = true;
        }
        &self.state.pending
    }

    /// Tells the costs of the outstanding batch, in the order of the batch.
    ///
    /// NaN and infinite costs are accepted: they rank worse than every finite cost.
    pub fn tell(&mut self, costs: &[f64]) -> Result<(), AcorError> {
        if !self.state.asked {
            return Err(AcorError::TellWithoutAsk);
        }
        if costs.len() != self.state.pending.len() {
            return Err(AcorError::CostCountMismatch {
                expected: self.state.pending.len(),
                got: costs.len(),
            });
        }
        self.apply_costs(costs);
        Ok(())
    }

    /// Fills `pending` with the next batch (initial archive or m ants).
    fn generate_batch(&mut self) {
        let state = &mut self.state;
        let dim = state.bounds.len();
        let initialising = state.archive.is_empty();
        let n = if initialising {
            state.params.archive_size
        } else {
            state
                .params
                .n_ants
                .min(state.params.max_evaluations.saturating_sub(state.evaluations))
        };
        while state.pending.len() < n {
            state.pending.push(self.spare.pop().unwrap_or_default());
        }
        for ant in state.pending.iter_mut() {
            ant.clear();
            ant.reserve(dim);
            if initialising {
                for &(lo, hi) in &state.bounds {
                    let u: f64 = state.rng.random();
                    ant.push((lo + u * (hi - lo)).clamp(lo, hi));
                }
            } else {
                let u: f64 = state.rng.random();
                let guide = choose_guide(&self.cum_probs, u);
                if self.sigma_guide != Some(guide) {
                    guide_sigma(&state.archive, guide, state.params.xi, &mut self.sigma);
                    self.sigma_guide = Some(guide);
                }
                let mean = state.archive.row(guide);
                for ((&mu, &sd), &(lo, hi)) in mean.iter().zip(&self.sigma).zip(&state.bounds) {
                    ant.push(sample_within(
                        mu,
                        sd,
                        lo,
                        hi,
                        state.params.bounds_handling,
                        &mut state.rng,
                    ));
                }
            }
        }
    }

    /// Applies the costs of the outstanding batch (`costs.len() == pending.len()`).
    fn apply_costs(&mut self, costs: &[f64]) {
        debug_assert_eq!(costs.len(), self.state.pending.len());
        let state = &mut self.state;
        let n = costs.len().min(state.pending.len());
        if state.archive.is_empty() {
            state.archive.fill_sorted(&state.pending[..n], &costs[..n]);
            self.sigma_guide = None;
        } else if n > 0 {
            let before = state.archive.cost(0).unwrap_or(f64::NAN);
            for (ant, &cost) in state.pending.iter().zip(costs) {
                if state.archive.insert(ant, cost).is_some() {
                    self.sigma_guide = None;
                }
            }
            let after = state.archive.cost(0).unwrap_or(f64::NAN);
            state.iterations += 1;
            if compare_costs(after, before).is_lt() {
                state.iterations_since_improvement = 0;
            } else {
                state.iterations_since_improvement += 1;
            }
        }
        state.evaluations += n;
        self.spare.append(&mut state.pending);
        state.asked = false;
    }
}

#[cfg(test)]
mod tests {
    use super::sampling::reflect;
    use super::*;
    use crate::params::BoundsHandling;
    use approx::assert_relative_eq;

    fn told(bounds: &[(f64, f64)], params: &Params, seed: u64) -> Acor {
        let mut opt = Acor::new(bounds, params, seed).unwrap();
        let ants = opt.ask();
        let costs: Vec<f64> = ants.iter().map(|x| x.iter().sum()).collect();
        opt.tell(&costs).unwrap();
        opt
    }

    #[test]
    fn sigma_follows_eq_16() {
        let params = Params {
            archive_size: 5,
            xi: 0.85,
            ..Params::default()
        };
        let opt = told(&[(-5.0, 5.0), (0.0, 100.0)], &params, 3);
        let archive = opt.archive();
        for guide in 0..5 {
            let sigma = opt.sigma(guide).unwrap();
            for (i, &s) in sigma.iter().enumerate() {
                let g = archive.solution(guide).unwrap()[i];
                let total: f64 = archive.iter().map(|(x, _)| (x[i] - g).abs()).sum();
                assert_relative_eq!(s, 0.85 * total / 4.0, max_relative = 1e-14);
            }
        }
        assert!(opt.sigma(5).is_none());
    }

    #[test]
    fn sigma_hand_computed() {
        let mut archive = Archive::new(1, 3);
        archive.fill_sorted(&[vec![0.0], vec![1.0], vec![3.0]], &[0.0, 1.0, 2.0]);
        let mut sigma = [0.0];
        guide_sigma(&archive, 0, 1.0, &mut sigma);
        assert_relative_eq!(sigma[0], (0.0 + 1.0 + 3.0) / 2.0);
        guide_sigma(&archive, 1, 0.5, &mut sigma);
        assert_relative_eq!(sigma[0], 0.5 * (1.0 + 0.0 + 2.0) / 2.0);
    }

    #[test]
    fn reflect_folds_into_the_box() {
        assert_eq!(reflect(0.5, 0.0, 1.0, 0.0), 0.5);
        assert_relative_eq!(reflect(1.25, 0.0, 1.0, 0.0), 0.75);
        assert_relative_eq!(reflect(-0.25, 0.0, 1.0, 0.0), 0.25);
        assert_relative_eq!(reflect(2.25, 0.0, 1.0, 0.0), 0.25);
        assert_relative_eq!(reflect(-1.25, 0.0, 1.0, 0.0), 0.75);
        assert_eq!(reflect(f64::INFINITY, 0.0, 1.0, 0.3), 0.3);
        for x in [-1e300, -7.3, 1e17, 5.5] {
            let y = reflect(x, -2.0, 3.0, 0.0);
            assert!((-2.0..=3.0).contains(&y), "{x} -> {y}");
        }
    }

    #[test]
    fn every_bounds_handling_stays_within_bounds() {
        for handling in [
            BoundsHandling::Resample { max_tries: 1 },
            BoundsHandling::Resample { max_tries: 16 },
            BoundsHandling::Reflect,
            BoundsHandling::Clamp,
        ] {
            let mut rng = AcorRng::seed_from_u64(1);
            for _ in 0..2_000 {
                let x = sample_within(0.9, 5.0, 0.0, 1.0, handling, &mut rng);
                assert!((0.0..=1.0).contains(&x), "{handling:?}: {x}");
            }
        }
    }

    #[test]
    fn protocol_errors() {
        let mut opt = Acor::new(&[(0.0, 1.0)], &Params::default(), 1).unwrap();
        assert_eq!(opt.tell(&[1.0]), Err(AcorError::TellWithoutAsk));
        let first = opt.ask();
        assert_eq!(first.len(), 50);
        assert_eq!(opt.ask(), first, "asking twice returns the same batch");
        assert_eq!(
            opt.tell(&[1.0]),
            Err(AcorError::CostCountMismatch { expected: 50, got: 1 })
        );
        assert!(opt.is_waiting_for_costs());
        opt.tell(&vec![0.0; 50]).unwrap();
        assert_eq!(opt.ask().len(), 2);
    }

    #[test]
    fn budget_truncates_the_last_batch() {
        let params = Params {
            archive_size: 4,
            n_ants: 3,
            max_evaluations: 9,
            ..Params::default()
        };
        let mut opt = Acor::new(&[(0.0, 1.0)], &params, 2).unwrap();
        let sizes: Vec<usize> = (0..4)
            .map(|_| {
                let n = opt.ask().len();
                opt.tell(&vec![1.0; n]).unwrap();
                n
            })
            .collect();
        assert_eq!(sizes, vec![4, 3, 2, 0]);
        assert_eq!(opt.evaluations(), 9);
        assert_eq!(opt.iterations(), 2);
        assert_eq!(opt.termination(), Some(Termination::MaxEvaluations));
    }

    #[test]
    fn set_params_cannot_change_k() {
        let mut opt = Acor::new(&[(0.0, 1.0)], &Params::default(), 1).unwrap();
        let bad = Params {
            archive_size: 10,
            ..Params::default()
        };
        assert!(opt.set_params(&bad).is_err());
    }
}
