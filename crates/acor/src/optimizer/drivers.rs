//! The drivers of [`Acor`]: `run` (one ant at a time), `run_observed` (with an observer that may
//! stop the run), `run_par` (each batch on the rayon pool, bit-identical to `run`), `run_batch`
//! (the caller evaluates whole batches), all on the one loop of the [`Executor`]: ask, evaluate,
//! tell, observe, until a [`Termination`] applies.

use std::convert::Infallible;
use std::ops::ControlFlow;

use rayon::prelude::*;

use super::Acor;
use crate::executor::{Executor, ExecutorError, RecordObserver};
use crate::record::{IterationRecord, Solution, Termination};
use crate::AcorError;

impl Acor {
    /// Runs until a [`Termination`] applies, evaluating one ant at a time with `objective`.
    ///
    /// ```
    /// let params = acor::Params { max_evaluations: 1_000, ..acor::Params::default() };
    /// let mut opt = acor::Acor::new(&[(-2.0, 2.0); 2], &params, 5)?;
    /// let sol = opt.run(|x: &[f64]| x[0].abs() + x[1].abs());
    /// assert_eq!(sol.evaluations, 1_000);
    /// assert_eq!(sol.termination, acor::Termination::MaxEvaluations);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn run<F>(&mut self, mut objective: F) -> Solution
    where
        F: FnMut(&[f64]) -> f64,
    {
        let result = Executor::new().run(self, |_, batch| {
            Ok::<_, Infallible>(batch.iter().map(|x| objective(x)).collect())
        });
        self.infallible_solution(result)
    }

    /// Like [`run`](Acor::run), with `observer` called after every iteration (the initial
    /// archive included); returning [`ControlFlow::Break`] stops the run with
    /// [`Termination::StoppedByCaller`]. The run can be continued later with any driver.
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// let mut opt = acor::Acor::new(&[(-2.0, 2.0); 2], &acor::Params::default(), 5)?;
    /// let mut log = Vec::new();
    /// let sol = opt.run_observed(
    ///     |x: &[f64]| x[0] * x[0] + x[1] * x[1],
    ///     |rec: &acor::IterationRecord| {
    ///         log.push(rec.best_cost);
    ///         if rec.iteration == 10 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    ///     },
    /// );
    /// assert_eq!(sol.termination, acor::Termination::StoppedByCaller);
    /// assert_eq!(log.len(), 11);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn run_observed<F, O>(&mut self, mut objective: F, observer: O) -> Solution
    where
        F: FnMut(&[f64]) -> f64,
        O: FnMut(&IterationRecord) -> ControlFlow<()>,
    {
        let mut observer = RecordObserver(observer);
        let result = Executor::new().observe(&mut observer).run(self, |_, batch| {
            Ok::<_, Infallible>(batch.iter().map(|x| objective(x)).collect())
        });
        self.infallible_solution(result)
    }

    /// Runs until a [`Termination`] applies, evaluating each batch in parallel on the current
    /// rayon pool. The result is bit-identical to [`run`](Acor::run) with the same objective,
    /// whatever the number of threads.
    ///
    /// ```
    /// let params = acor::Params { n_ants: 8, max_evaluations: 1_000, ..acor::Params::default() };
    /// let f = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    /// let par = acor::Acor::new(&[(-1.0, 1.0); 4], &params, 9)?.run_par(f);
    /// let seq = acor::Acor::new(&[(-1.0, 1.0); 4], &params, 9)?.run(f);
    /// assert_eq!(par, seq);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn run_par<F>(&mut self, objective: F) -> Solution
    where
        F: Fn(&[f64]) -> f64 + Sync,
    {
        let result = Executor::new().run(self, |_, batch| {
            Ok::<_, Infallible>(batch.par_iter().map(|x| objective(x)).collect())
        });
        self.infallible_solution(result)
    }

    /// The general driver: `batch_objective` receives each whole batch and returns one cost per
    /// ant, in order (it may evaluate them anywhere, e.g. in its own rayon pool); `observer` is
    /// called after every iteration and may stop the run.
    ///
    /// Fails with [`AcorError::CostCountMismatch`] if `batch_objective` returns the wrong number
    /// of costs (the batch stays outstanding, so the run can be continued).
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// let mut opt = acor::Acor::new(&[(-3.0, 7.0); 5], &acor::Params::default(), 11)?;
    /// let sol = opt.run_batch(
    ///     |ants: &[Vec<f64>]| ants.iter().map(|x| x.iter().map(|v| v * v).sum()).collect(),
    ///     |_: &acor::IterationRecord| ControlFlow::Continue(()),
    /// )?;
    /// assert!(sol.f < 1e-10);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn run_batch<F, O>(&mut self, mut batch_objective: F, observer: O) -> Result<Solution, AcorError>
    where
        F: FnMut(&[Vec<f64>]) -> Vec<f64>,
        O: FnMut(&IterationRecord) -> ControlFlow<()>,
    {
        let mut observer = RecordObserver(observer);
        let result = Executor::new()
            .observe(&mut observer)
            .run(self, |_, batch| Ok::<_, Infallible>(batch_objective(batch)));
        match result {
            Ok(termination) => Ok(self.solution(termination)),
            Err(err) => match err.solver_error() {
                Some(err) => Err(err),
                // Observer and checkpoint errors need a fallible observer or a sink: none here.
                None => Ok(self.solution(Termination::StoppedByCaller)),
            },
        }
    }

    /// The solution of a driver whose evaluator gives one cost per ant and whose observer cannot
    /// fail, so that the executor has no error to report.
    fn infallible_solution(&self, result: Result<Termination, ExecutorError<Infallible>>) -> Solution {
        // An error would need a wrong number of costs or a failing observer: neither exists here.
        self.solution(result.unwrap_or(Termination::StoppedByCaller))
    }

    /// The run's result so far, reported with `termination`.
    ///
    /// ```
    /// let mut opt = acor::Acor::new(&[(0.0, 1.0)], &acor::Params::default(), 3)?;
    /// let termination = acor::Executor::new()
    ///     .run(&mut opt, |_, ants: &[Vec<f64>]| Ok::<_, std::convert::Infallible>(ants.iter().map(|x| x[0]).collect()))
    ///     .expect("nothing fails");
    /// let sol = opt.solution(termination);
    /// assert_eq!(sol.evaluations, 10_000);
    /// assert_eq!(sol.termination, acor::Termination::MaxEvaluations);
    /// # Ok::<(), acor::AcorError>(())
    /// ```
    pub fn solution(&self, termination: Termination) -> Solution {
        let (x, f) = match self.best() {
            Some((x, f)) => (x.to_vec(), f),
            None => (Vec::new(), f64::NAN),
        };
        Solution {
            x,
            f,
            evaluations: self.state.evaluations,
            iterations: self.state.iterations,
            termination,
            seed: self.state.seed,
        }
    }
}
