//! One executor for every ask/tell solver: the loop ask → evaluate → tell → observe → checkpoint,
//! written once, so that a command-line tool, Python bindings or a cluster driver never write
//! their own.
//!
//! * [`AskTell`] is what a solver offers: a batch to evaluate, a `tell` of the values, a
//!   [`Termination`] when it is done, an [`IterationRecord`] per generation and the state a
//!   checkpoint saves. [`Acor`] implements it (its state is itself); a solver that keeps more
//!   (e.g. a study with the history of its evaluations) wraps an `Acor` and implements it too.
//! * [`Executor`] drives a solver over an evaluator closure that gets the solver and the whole
//!   batch (so it can evaluate in its own pool, in another process, or answer from a cache kept in
//!   the solver) and returns one value per point.
//! * [`Observer`]s see every batch and every generation and may stop the run; an interruption
//!   flag (`AtomicBool`, e.g. set by a Ctrl-C handler) stops it before the next generation.
//! * A [`Checkpoint`] sink saves the solver state every N generations and when the run stops,
//!   through whatever the caller gives ([`JsonCheckpoint`] serialises to a writer the caller
//!   opens); the library itself never touches a file.
//!
//! The [`Acor`] drivers (`run`, `run_observed`, `run_par`, `run_batch`) are this executor.

use std::convert::Infallible;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::record::{IterationRecord, Termination};
use crate::{Acor, AcorError};

mod observe;

pub use observe::{BoxError, Checkpoint, JsonCheckpoint, JsonLinesLog, Observer};

/// A solver driven by ask/tell, as the [`Executor`] sees it.
pub trait AskTell {
    /// What the evaluator returns for one point (a cost `f64` for [`Acor`]).
    type Value;
    /// What a checkpoint saves (for [`Acor`], the optimizer itself).
    type State: ?Sized;

    /// Makes the next batch outstanding; asking again before telling keeps the same batch.
    fn ask_batch(&mut self);
    /// The outstanding batch (empty before [`ask_batch`](AskTell::ask_batch)).
    fn batch(&self) -> &[Vec<f64>];
    /// Tells the values of the outstanding batch, one per point, in order.
    fn tell_batch(&mut self, values: Vec<Self::Value>) -> Result<(), AcorError>;
    /// The reason to stop, once one applies.
    fn termination(&self) -> Option<Termination>;
    /// The record of the current generation (`None` before the first one is told).
    fn record(&self) -> Option<IterationRecord>;
    /// The state a checkpoint saves; restoring it must continue the run exactly.
    fn state(&self) -> &Self::State;
}

impl AskTell for Acor {
    type Value = f64;
    type State = Acor;

    fn ask_batch(&mut self) {
        self.ask_borrowed();
    }

    fn batch(&self) -> &[Vec<f64>] {
        self.pending()
    }

    fn tell_batch(&mut self, values: Vec<f64>) -> Result<(), AcorError> {
        self.tell(&values)
    }

    fn termination(&self) -> Option<Termination> {
        Acor::termination(self)
    }

    fn record(&self) -> Option<IterationRecord> {
        Acor::record(self)
    }

    fn state(&self) -> &Acor {
        self
    }
}

/// Why an [`Executor`] run failed (the solver keeps its state: the run can be continued).
#[derive(Debug, thiserror::Error)]
pub enum ExecutorError<E> {
    /// The evaluator failed; the batch stays outstanding.
    #[error("evaluating a batch: {0}")]
    Evaluation(E),
    /// The solver refused the values (e.g. not one value per point).
    #[error(transparent)]
    Solver(AcorError),
    /// An observer failed (e.g. its log could not be written).
    #[error("observer: {0}")]
    Observer(BoxError),
    /// The checkpoint of `iteration` could not be saved.
    #[error("checkpoint after iteration {iteration}: {source}")]
    Checkpoint {
        /// The generation whose state was being saved.
        iteration: usize,
        /// What the sink reported.
        source: BoxError,
    },
}

impl ExecutorError<Infallible> {
    /// The solver's error, if it is one (an evaluator that cannot fail gives no other but those
    /// of observers and checkpoints).
    pub(crate) fn solver_error(self) -> Option<AcorError> {
        match self {
            ExecutorError::Solver(err) => Some(err),
            ExecutorError::Evaluation(never) => match never {},
            ExecutorError::Observer(_) | ExecutorError::Checkpoint { .. } => None,
        }
    }
}

/// The checkpoint sink and how often it saves.
struct Checkpointing<'a, S: ?Sized> {
    every: usize,
    sink: &'a mut dyn Checkpoint<S>,
    saved: Option<usize>,
}

/// Runs an [`AskTell`] solver to its end with observers, an interruption flag and checkpoints.
///
/// ```
/// use std::sync::atomic::AtomicBool;
/// let bounds = [(-5.0, 5.0); 3];
/// let params = acor::Params { max_evaluations: 2_000, ..acor::Params::default() };
/// let mut opt = acor::Acor::new(&bounds, &params, 42)?;
/// let mut log = acor::JsonLinesLog::new(Vec::new());
/// let mut saved = Vec::new();
/// let mut checkpoint = acor::JsonCheckpoint::new(|bytes: &[u8]| {
///     saved = bytes.to_vec();
///     Ok(())
/// });
/// let stop = AtomicBool::new(false);
/// let termination = acor::Executor::new()
///     .observe(&mut log)
///     .checkpoint_every(100, &mut checkpoint)
///     .stop_when(&stop)
///     .run(&mut opt, |_, ants: &[Vec<f64>]| {
///         Ok::<_, std::convert::Infallible>(ants.iter().map(|x| x.iter().map(|v| v * v).sum()).collect())
///     })
///     .expect("nothing fails");
/// assert_eq!(termination, acor::Termination::MaxEvaluations);
/// drop(checkpoint);
/// let text = String::from_utf8(log.into_inner()).expect("UTF-8");
/// assert_eq!(text.lines().count(), opt.iterations() + 1); // one line per generation
/// let resumed: acor::Acor = serde_json::from_slice(&saved).expect("the last checkpoint");
/// assert_eq!(resumed, opt);
/// # Ok::<(), acor::AcorError>(())
/// ```
pub struct Executor<'a, S: AskTell + ?Sized> {
    observers: Vec<&'a mut dyn Observer<S>>,
    checkpoint: Option<Checkpointing<'a, S::State>>,
    stop: Option<&'a AtomicBool>,
}

impl<S: AskTell + ?Sized> Default for Executor<'_, S> {
    fn default() -> Self {
        Executor {
            observers: Vec::new(),
            checkpoint: None,
            stop: None,
        }
    }
}

impl<'a, S: AskTell + ?Sized> Executor<'a, S> {
    /// An executor without observers, checkpoints or interruption flag.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an observer; observers are called in the order they were added.
    pub fn observe(mut self, observer: &'a mut dyn Observer<S>) -> Self {
        self.observers.push(observer);
        self
    }

    /// Saves the solver state to `sink` after every `every`-th generation (the initial one
    /// included; `every` = 0 is taken as 1) and once more when the run stops, unless that
    /// generation was just saved.
    pub fn checkpoint_every(mut self, every: usize, sink: &'a mut dyn Checkpoint<S::State>) -> Self {
        self.checkpoint = Some(Checkpointing {
            every: every.max(1),
            sink,
            saved: None,
        });
        self
    }

    /// Stops the run with [`Termination::StoppedByCaller`] before the next generation once `flag`
    /// is set (a reason to stop that already applies is reported instead).
    pub fn stop_when(mut self, flag: &'a AtomicBool) -> Self {
        self.stop = Some(flag);
        self
    }

    /// Runs `solver` until it terminates, an observer stops it or the flag is set.
    ///
    /// `evaluate` gets the solver and the batch and returns one value per point, in order. On an
    /// error the run stops and the solver keeps its state (an evaluation error leaves the batch
    /// outstanding), so it can be checkpointed or continued.
    pub fn run<E, Err>(&mut self, solver: &mut S, mut evaluate: E) -> Result<Termination, ExecutorError<Err>>
    where
        E: FnMut(&S, &[Vec<f64>]) -> Result<Vec<S::Value>, Err>,
    {
        let termination = loop {
            if let Some(reason) = solver.termination() {
                break reason;
            }
            if self.stop.is_some_and(|flag| flag.load(Ordering::SeqCst)) {
                break Termination::StoppedByCaller;
            }
            solver.ask_batch();
            let values = evaluate(solver, solver.batch()).map_err(ExecutorError::Evaluation)?;
            let mut stop = false;
            for observer in self.observers.iter_mut() {
                let flow = observer
                    .on_batch(solver, solver.batch(), &values)
                    .map_err(ExecutorError::Observer)?;
                stop |= flow.is_break();
            }
            solver.tell_batch(values).map_err(ExecutorError::Solver)?;
            if self.observers.is_empty() && self.checkpoint.is_none() {
                continue;
            }
            let Some(record) = solver.record() else {
                continue;
            };
            for observer in self.observers.iter_mut() {
                let flow = observer
                    .on_generation(solver, &record)
                    .map_err(ExecutorError::Observer)?;
                stop |= flow.is_break();
            }
            if let Some(checkpointing) = self.checkpoint.as_mut() {
                if record.iteration % checkpointing.every == 0 {
                    checkpointing.save(solver, record.iteration)?;
                }
            }
            if stop {
                break Termination::StoppedByCaller;
            }
        };
        if let Some(checkpointing) = self.checkpoint.as_mut() {
            if let Some(record) = solver.record() {
                if checkpointing.saved != Some(record.iteration) {
                    checkpointing.save(solver, record.iteration)?;
                }
            }
        }
        Ok(termination)
    }
}

impl<S: ?Sized> Checkpointing<'_, S> {
    fn save<T, Err>(&mut self, solver: &T, iteration: usize) -> Result<(), ExecutorError<Err>>
    where
        T: AskTell<State = S> + ?Sized,
    {
        self.sink
            .save(solver.state(), iteration)
            .map_err(|source| ExecutorError::Checkpoint { iteration, source })?;
        self.saved = Some(iteration);
        Ok(())
    }
}

/// An observer from a closure over the generation records (what the `run_observed` and
/// `run_batch` drivers take).
pub(crate) struct RecordObserver<O>(pub(crate) O);

impl<S, O> Observer<S> for RecordObserver<O>
where
    S: AskTell + ?Sized,
    O: FnMut(&IterationRecord) -> ControlFlow<()>,
{
    fn on_generation(&mut self, _solver: &S, record: &IterationRecord) -> Result<ControlFlow<()>, BoxError> {
        Ok((self.0)(record))
    }
}
