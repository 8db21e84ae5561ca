//! `tune_design`: the controller of one design tuned as `hevco tune` does ([`hevco::study::Study::tune`]),
//! returned as the same JSON text.

use pyo3::prelude::*;

use crate::study::Study;
use crate::value_error;

/// Tunes the controller of the design (`ice_kw`, `batt_kwh`, `em_kw`; missing: the config's design)
/// on the study's cycles; returns the `hevco tune --json` object as JSON text.
#[pyfunction]
#[pyo3(signature = (study, ice_kw=None, batt_kwh=None, em_kw=None))]
pub(crate) fn tune_design(
    py: Python<'_>,
    study: PyRef<'_, Study>,
    ice_kw: Option<f64>,
    batt_kwh: Option<f64>,
    em_kw: Option<f64>,
) -> PyResult<String> {
    let core = &study.study;
    let design = crate::simulate::design(ice_kw, batt_kwh, em_kw, core.config())?;
    let result = py
        .allow_threads(|| core.tune(design))
        .map_err(|e| value_error(e.to_string()))?;
    serde_json::to_string(&result).map_err(|e| value_error(format!("cannot serialise the result: {e}")))
}
