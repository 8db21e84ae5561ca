//! The outer loop from Python, on the acor executor that `hevco optimize` runs
//! ([`hevco::study::Study::execute_with`]): `Study.run` evaluates each batch here on rayon threads
//! or hands it to a Python callable (`hevco.ray`'s tasks), calls the progress callback after every
//! outer iteration (Ctrl-C raises `KeyboardInterrupt` there), and saves a checkpoint through a
//! Python callable after every iteration; `ask` / `tell` give the same loop one batch at a time.
//!
//! Wall time is measured here (the library reads no clock) and added to the state's `elapsed_s`.

use std::ops::ControlFlow;
use std::time::Instant;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use acor::{AskTell, BoxError, Executor, IterationRecord, Observer};
use hevco::study::{self as core, StudyError};

use super::state::{progress_dict, to_json, Evaluation, StudyState};
use crate::pool::thread_pool;
use crate::value_error;

/// The Python callables of a run.
pub(crate) struct Callbacks {
    /// `progress(dict)` after every outer iteration.
    pub(crate) progress: Option<Py<PyAny>>,
    /// `evaluate(first_index, xs) -> [Evaluation]` for each batch; `None`: here, on rayon threads.
    pub(crate) evaluate: Option<Py<PyAny>>,
    /// `checkpoint(state_json)` after every outer iteration.
    pub(crate) checkpoint: Option<Py<PyAny>>,
}

/// Where the batches of a run are evaluated.
enum Evaluator {
    /// Here, on a rayon pool (the repeated sizes answered from the history).
    Here(rayon::ThreadPool),
    /// By a Python callable `evaluate(first_index, xs) -> [Evaluation]` (e.g. on Ray workers).
    Python(Py<PyAny>),
}

/// A study error as the Python exception to raise: a callback's own exception as it was, anything
/// else a `ValueError` with the one-line message.
fn py_error(error: StudyError) -> PyErr {
    match error {
        StudyError::Caller { context, error } => match error.downcast::<PyErr>() {
            Ok(err) => *err,
            Err(other) => value_error(format!("{context}{other}")),
        },
        other => value_error(other.to_string()),
    }
}

/// The progress callback and the check for Ctrl-C, after every generation. An exception (the
/// callback's, or `KeyboardInterrupt`) stops the run once the generation is checkpointed; it is
/// raised when the executor has returned.
struct PyProgress {
    callback: Option<Py<PyAny>>,
    error: Option<PyErr>,
}

impl Observer<core::StudyState> for PyProgress {
    fn on_generation(
        &mut self,
        state: &core::StudyState,
        _record: &IterationRecord,
    ) -> Result<ControlFlow<()>, BoxError> {
        let outcome = Python::with_gil(|py| -> PyResult<()> {
            if let Some(callback) = &self.callback {
                callback.call1(py, (progress_dict(py, &state.progress())?,))?;
            }
            py.check_signals()
        });
        Ok(match outcome {
            Ok(()) => ControlFlow::Continue(()),
            Err(err) => {
                self.error = Some(err);
                ControlFlow::Break(())
            }
        })
    }
}

/// Runs `state` to the end of its budget on the executor (see the module docs) and returns the
/// study result as JSON text.
pub(crate) fn run(
    py: Python<'_>,
    study: &core::Study,
    state: &mut StudyState,
    threads: Option<usize>,
    callbacks: Callbacks,
) -> PyResult<String> {
    state.check_not_waiting()?;
    // Batches evaluated here use the pool; those handed to Python run where it sends them.
    let evaluator = match callbacks.evaluate {
        None => Evaluator::Here(thread_pool(threads)?),
        Some(evaluate) => Evaluator::Python(evaluate),
    };
    let state = &mut state.state;
    let (elapsed_before, started) = (state.elapsed_s, Instant::now());
    let elapsed = move || elapsed_before + started.elapsed().as_secs_f64();
    let mut progress = PyProgress {
        callback: callbacks.progress,
        error: None,
    };
    let mut checkpoint = callbacks.checkpoint.map(|callback| {
        move |state: &core::StudyState, _iteration: usize| -> Result<(), BoxError> {
            let mut saved = state.clone();
            saved.elapsed_s = elapsed();
            let text = serde_json::to_string(&saved)?;
            Python::with_gil(|py| callback.call1(py, (text,)))?;
            Ok(())
        }
    });
    let outcome = py.allow_threads(|| {
        let mut executor = Executor::new().observe(&mut progress);
        if let Some(sink) = checkpoint.as_mut() {
            executor = executor.checkpoint_every(1, sink);
        }
        match &evaluator {
            Evaluator::Here(pool) => study.execute_with(state, &mut executor, |state, batch| {
                pool.install(|| study.evaluate_batch(&state.history, state.next_index(), batch))
            }),
            Evaluator::Python(evaluate) => study.execute_with(state, &mut executor, |state, batch| {
                Python::with_gil(|py| -> PyResult<Vec<core::Evaluation>> {
                    let evaluations = evaluate.call1(py, (state.next_index(), batch.to_vec()))?;
                    let evaluations: Vec<Evaluation> = evaluations.extract(py)?;
                    Ok(evaluations.into_iter().map(|e| e.inner).collect())
                })
            }),
        }
    });
    state.elapsed_s = elapsed();
    outcome.map_err(py_error)?;
    if let Some(err) = progress.error.take() {
        return Err(err);
    }
    let finishing = Instant::now();
    py.allow_threads(|| {
        let finish = || study.finish(state, false);
        let mut result = match &evaluator {
            Evaluator::Here(pool) => pool.install(finish),
            Evaluator::Python(_) => finish(),
        }
        .map_err(py_error)?;
        result.elapsed_s += finishing.elapsed().as_secs_f64();
        to_json(&result)
    })
}

/// The next batch of `state`: (index of its first candidate, the candidates); empty once the
/// study is done. Asking again before `tell` returns the same batch.
pub(crate) fn ask(state: &mut StudyState) -> (usize, Vec<Vec<f64>>) {
    let first = state.state.next_index();
    if state.state.is_done() {
        return (first, Vec::new());
    }
    if !state.state.is_waiting() {
        state.asked_at = Some(Instant::now());
    }
    state.state.ask_batch();
    (first, AskTell::batch(&state.state).to_vec())
}

/// Tells the evaluations of the outstanding batch (in any order; each must be the candidate `ask`
/// handed out under its index) and returns the progress.
pub(crate) fn tell<'py>(
    py: Python<'py>,
    state: &mut StudyState,
    evaluations: Vec<Evaluation>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &mut state.state;
    let ordered = s
        .batch_order(evaluations.into_iter().map(|e| e.inner).collect())
        .map_err(py_error)?;
    s.tell_batch(ordered)
        .map_err(|e| value_error(format!("outer optimizer: {e}")))?;
    if let Some(t) = state.asked_at.take() {
        s.elapsed_s += t.elapsed().as_secs_f64();
    }
    progress_dict(py, &s.progress())
}
