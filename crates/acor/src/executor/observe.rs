//! What the [`Executor`](super::Executor) calls besides the solver: [`Observer`]s (per batch and
//! per generation, may stop the run), the JSON-lines log [`JsonLinesLog`] on a caller's writer,
//! and [`Checkpoint`] sinks, among them [`JsonCheckpoint`] (the state as JSON on a writer the
//! caller opens for each save).

use std::io::Write;
use std::ops::ControlFlow;

use serde::Serialize;

use super::AskTell;
use crate::record::IterationRecord;

/// The error an observer or a checkpoint sink reports.
pub type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// Sees a run as the [`Executor`](super::Executor) drives it; returning
/// [`ControlFlow::Break`] from either hook stops the run after the generation (with
/// [`Termination::StoppedByCaller`](crate::Termination::StoppedByCaller)), an error stops it
/// at once.
pub trait Observer<S: AskTell + ?Sized> {
    /// After a batch has been evaluated, before it is told: the points and their values.
    fn on_batch(
        &mut self,
        solver: &S,
        batch: &[Vec<f64>],
        values: &[S::Value],
    ) -> Result<ControlFlow<()>, BoxError> {
        let _ = (solver, batch, values);
        Ok(ControlFlow::Continue(()))
    }

    /// After every generation has been told (the initial archive is generation 0).
    fn on_generation(&mut self, solver: &S, record: &IterationRecord) -> Result<ControlFlow<()>, BoxError> {
        let _ = (solver, record);
        Ok(ControlFlow::Continue(()))
    }
}

/// Writes one JSON object per generation (an [`IterationRecord`]: `iteration`, `evaluations`,
/// `best_cost`, `best_x`, `archive_spread`) as a line to the writer it was given.
///
/// ```
/// use acor::Observer;
/// let opt = acor::Acor::new(&[(0.0, 1.0)], &acor::Params::default(), 1)?;
/// let record = acor::IterationRecord {
///     iteration: 3, evaluations: 56, best_cost: 0.5, best_x: vec![0.25], archive_spread: 0.1,
/// };
/// let mut log = acor::JsonLinesLog::new(Vec::new());
/// log.on_generation(&opt, &record).expect("written");
/// assert_eq!(
///     String::from_utf8(log.into_inner()).expect("UTF-8"),
///     "{\"iteration\":3,\"evaluations\":56,\"best_cost\":0.5,\"best_x\":[0.25],\"archive_spread\":0.1}\n"
/// );
/// # Ok::<(), acor::AcorError>(())
/// ```
pub struct JsonLinesLog<W: Write> {
    writer: W,
}

impl<W: Write> JsonLinesLog<W> {
    /// A log on `writer` (a file, a pipe, a `Vec<u8>`, …; buffer it if it is unbuffered).
    pub fn new(writer: W) -> Self {
        JsonLinesLog { writer }
    }

    /// The writer back, flushed by the caller if needed.
    pub fn into_inner(self) -> W {
        self.writer
    }
}

impl<S: AskTell + ?Sized, W: Write> Observer<S> for JsonLinesLog<W> {
    fn on_generation(&mut self, _solver: &S, record: &IterationRecord) -> Result<ControlFlow<()>, BoxError> {
        serde_json::to_writer(&mut self.writer, record)?;
        self.writer.write_all(b"\n")?;
        Ok(ControlFlow::Continue(()))
    }
}

/// Saves a solver state; `iteration` is the generation it was taken after.
pub trait Checkpoint<S: ?Sized> {
    /// Saves `state`; an error stops the run.
    fn save(&mut self, state: &S, iteration: usize) -> Result<(), BoxError>;
}

impl<S: ?Sized, F> Checkpoint<S> for F
where
    F: FnMut(&S, usize) -> Result<(), BoxError>,
{
    fn save(&mut self, state: &S, iteration: usize) -> Result<(), BoxError> {
        self(state, iteration)
    }
}

/// A [`Checkpoint`] that serialises the state as JSON and hands the bytes to the caller's `write`
/// (e.g. a write to a temporary file renamed over the previous checkpoint, or a copy into memory).
/// Enable serde_json's `float_roundtrip` feature to read the floats back bit for bit.
///
/// ```
/// use acor::Checkpoint;
/// let opt = acor::Acor::new(&[(0.0, 1.0)], &acor::Params::default(), 1)?;
/// let mut saved = Vec::new();
/// let mut sink = acor::JsonCheckpoint::new(|bytes: &[u8]| {
///     saved = bytes.to_vec();
///     Ok(())
/// });
/// sink.save(&opt, 0).expect("written");
/// drop(sink);
/// let back: acor::Acor = serde_json::from_slice(&saved).expect("valid JSON");
/// assert_eq!(back, opt);
/// # Ok::<(), acor::AcorError>(())
/// ```
pub struct JsonCheckpoint<F> {
    write: F,
    buffer: Vec<u8>,
}

impl<F: FnMut(&[u8]) -> std::io::Result<()>> JsonCheckpoint<F> {
    /// A sink that gives every checkpoint, as JSON bytes, to `write`.
    pub fn new(write: F) -> Self {
        JsonCheckpoint {
            write,
            buffer: Vec::new(),
        }
    }
}

impl<S, F> Checkpoint<S> for JsonCheckpoint<F>
where
    S: Serialize + ?Sized,
    F: FnMut(&[u8]) -> std::io::Result<()>,
{
    fn save(&mut self, state: &S, _iteration: usize) -> Result<(), BoxError> {
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, state)?;
        (self.write)(&self.buffer)?;
        Ok(())
    }
}
