//! # hevco-py: the Python module `hevco._hevco`
//!
//! PyO3 bindings of the hevco crates, wrapped by the pure-Python package `hevco`
//! (`python/hevco/__init__.py`, which users import) and `hevco.ray` (distributed studies):
//!
//! - [`study`] — `Study` (inputs read as the CLI reads them; `run`, the outer loop on the acor
//!   executor, with batches evaluated here or by a Python callable; ask/tell), `StudyState` (JSON
//!   checkpoints), `Evaluation` (one outer candidate, picklable), `simulate` and sweeps;
//! - [`acor`] — `Acor` (ask/tell ACO_R for any Python objective) and `acor_minimize` (a test function
//!   run entirely in Rust);
//! - [`tune`] — `tune_design`: the inner loop alone for one design (`hevco tune --json`);
//! - [`validate`] — `validate_vehicles`: predicted against measured cars (`hevco validate --json`);
//! - [`inputs`] — config, cycle and map loading with the CLI's one-line messages.
//!
//! Every computation runs with the GIL released (`Python::allow_threads`). Errors are `ValueError`s
//! whose message is the CLI's `error: …` line without its prefix.
#![warn(missing_docs)]

mod acor;
mod inputs;
mod pool;
mod simulate;
mod study;
mod tune;
mod validate;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A Python `ValueError` with a one-line message.
pub(crate) fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// The compiled core of the `hevco` package.
#[pymodule]
fn _hevco(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The trace CSV columns come from the Rust side, so Python and the CLI cannot drift apart.
    m.add("TRACE_COLUMNS", hevco_sim::sim::Trace::csv_header())?;
    m.add_class::<study::Study>()?;
    m.add_class::<study::StudyState>()?;
    m.add_class::<study::Evaluation>()?;
    m.add_class::<acor::PyAcor>()?;
    m.add_function(wrap_pyfunction!(acor::acor_minimize, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune_design, m)?)?;
    m.add_function(wrap_pyfunction!(validate::validate_vehicles, m)?)?;
    Ok(())
}
