//! The Python classes of a study's outer loop: `StudyState` (the serialisable state of
//! [`hevco::study::StudyState`]: outer ACO_R, history, convergence; the CLI's `state.json`) and
//! `Evaluation` (one outer candidate, picklable bit for bit through its serde form), with the dicts they are shown as.

use std::time::Instant;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use hevco::study::{self as core, DesignPoint, Progress};

use crate::value_error;

/// The state of a study's outer loop: the outer ACO_R (archive, RNG, counters), every evaluation so
/// far and the convergence record. Serialise it with `to_json` to checkpoint a run.
#[pyclass(module = "hevco._hevco")]
pub struct StudyState {
    pub(crate) state: core::StudyState,
    /// When the outstanding batch was asked for (its wall time is added to `elapsed_s` on `tell`).
    pub(crate) asked_at: Option<Instant>,
}

impl StudyState {
    /// A state with no batch outstanding.
    pub(crate) fn new(state: core::StudyState) -> Self {
        Self {
            state,
            asked_at: None,
        }
    }

    /// Refuses a state with a batch outstanding (it cannot be saved or run before the batch is told).
    pub(crate) fn check_not_waiting(&self) -> PyResult<()> {
        if self.state.is_waiting() {
            return Err(value_error(
                "study state: a batch is outstanding; allowed: tell() its evaluations first",
            ));
        }
        Ok(())
    }
}

/// One evaluated outer candidate: its sizes, the best τ its inner search found, fuel, cost and
/// objective at that τ, and feasibility.
#[pyclass(module = "hevco._hevco", frozen)]
#[derive(Clone)]
pub struct Evaluation {
    pub(crate) inner: core::Evaluation,
}

pub(crate) fn design_dict<'py>(py: Python<'py>, d: &DesignPoint) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("ice_kw", d.ice_kw)?;
    out.set_item("batt_kwh", d.batt_kwh)?;
    out.set_item("em_kw", d.em_kw)?;
    out.set_item("tau_s", d.tau.s())?;
    Ok(out)
}

pub(crate) fn progress_dict<'py>(py: Python<'py>, p: &Progress) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("evaluations", p.evaluations)?;
    out.set_item("budget", p.budget)?;
    out.set_item("best_objective", p.best_objective)?;
    match &p.best {
        Some(b) => out.set_item("best", design_dict(py, b)?)?,
        None => out.set_item("best", py.None())?,
    }
    Ok(out)
}

pub(crate) fn to_json<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| value_error(format!("cannot serialise the result: {e}")))
}

#[pymethods]
impl StudyState {
    /// The whole state as JSON (the CLI's `state.json` checkpoint format).
    fn to_json(&self) -> PyResult<String> {
        self.check_not_waiting()?;
        to_json(&self.state)
    }

    /// A state from `to_json()` (or a CLI checkpoint `state.json`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let state: core::StudyState = serde_json::from_str(text).map_err(|e| {
            value_error(format!(
                "line {}: not a hevco checkpoint ({e}); allowed: a state.json written by `hevco optimize --checkpoint` or StudyState.to_json()",
                e.line()
            ))
        })?;
        Ok(Self::new(state))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.get_type().getattr("from_json")?;
        let args = PyTuple::new(py, [slf.borrow().to_json()?])?;
        Ok((ctor, args))
    }

    /// Outer evaluations so far.
    #[getter]
    fn evaluations(&self) -> usize {
        self.state.history.len()
    }

    /// Computing time spent so far, s.
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.state.elapsed_s
    }

    /// Whether a batch is waiting for `tell`.
    #[getter]
    fn is_waiting(&self) -> bool {
        self.state.is_waiting()
    }

    /// Every evaluation so far.
    #[getter]
    fn history(&self) -> Vec<Evaluation> {
        self.state
            .history
            .iter()
            .map(|e| Evaluation { inner: e.clone() })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "StudyState(evaluations={}, iterations={}, waiting={})",
            self.state.history.len(),
            self.state.outer.iterations(),
            self.state.is_waiting()
        )
    }
}

#[pymethods]
impl Evaluation {
    /// Index in evaluation order.
    #[getter]
    fn index(&self) -> usize {
        self.inner.index
    }
    /// Sizes and the best τ found: {ice_kw, batt_kwh, em_kw, tau_s}.
    #[getter]
    fn design<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        design_dict(py, &self.inner.design)
    }
    /// Fuel at that τ, L/100 km.
    #[getter]
    fn fuel_l_per_100km(&self) -> f64 {
        self.inner.fuel_l_per_100km
    }
    /// Charge-corrected fuel at that τ, L/100 km.
    #[getter]
    fn fuel_l_per_100km_corrected(&self) -> f64 {
        self.inner.fuel_l_per_100km_corrected
    }
    /// Powertrain cost, €.
    #[getter]
    fn cost_eur(&self) -> f64 {
        self.inner.cost_eur
    }
    /// Outer objective.
    #[getter]
    fn objective(&self) -> f64 {
        self.inner.objective
    }
    /// All constraints satisfied at that τ.
    #[getter]
    fn feasible(&self) -> bool {
        self.inner.feasible
    }
    /// Simulations the inner search spent.
    #[getter]
    fn inner_evaluations(&self) -> usize {
        self.inner.inner_evaluations
    }

    /// True when the sizes were answered from the study's history (no inner search of its own).
    #[getter]
    fn cached(&self) -> bool {
        self.inner.cached
    }

    /// The evaluation as a dict (the keys of `result["history"]` entries).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = &self.inner;
        let out = PyDict::new(py);
        out.set_item("index", e.index)?;
        out.set_item("design", design_dict(py, &e.design)?)?;
        out.set_item("fuel_l_per_100km", e.fuel_l_per_100km)?;
        out.set_item("cost_eur", e.cost_eur)?;
        out.set_item("objective", e.objective)?;
        out.set_item("feasible", e.feasible)?;
        out.set_item("inner_evaluations", e.inner_evaluations)?;
        Ok(out)
    }

    /// Rebuilds an evaluation from the text of `__reduce__`: the evaluation's serde form as TOML (every
    /// field by name, exact, NaN and infinities included).
    #[staticmethod]
    fn from_pickle(text: &str) -> PyResult<Self> {
        let inner: core::Evaluation =
            toml::from_str(text).map_err(|e| value_error(format!("not a pickled Evaluation ({e})")))?;
        Ok(Self { inner })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let text = toml::to_string(&slf.get().inner)
            .map_err(|e| value_error(format!("cannot pickle the evaluation: {e}")))?;
        Ok((slf.get_type().getattr("from_pickle")?, (text,)))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let e = &self.inner;
        let d = &e.design;
        format!(
            "Evaluation(index={}, ice_kw={}, batt_kwh={}, em_kw={}, tau_s={}, objective={}, feasible={})",
            e.index,
            d.ice_kw,
            d.batt_kwh,
            d.em_kw,
            d.tau.s(),
            e.objective,
            if e.feasible { "True" } else { "False" }
        )
    }
}
