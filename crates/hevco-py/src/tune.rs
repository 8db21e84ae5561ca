//! `tune_design`: the controller of one design tuned as `hevco tune` does ([`hevco::study::Study::tune`]),
//! returned as the same JSON text.

use pyo3::prelude::*;

use hevco_sim::vehicle::Design;

use crate::study::Study;
use crate::value_error;

fn size(name: &str, v: Option<f64>, default: f64, (lo, hi): (f64, f64), unit: &str) -> PyResult<f64> {
    let v = v.unwrap_or(default);
    if !(v.is_finite() && v >= lo && v <= hi) {
        return Err(value_error(format!(
            "{name}: got {}; allowed: a number from {lo} to {hi} {unit}",
            hevco_sim::error::fmt_num(v)
        )));
    }
    Ok(v)
}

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
    let d = &core.config().design;
    let design = Design {
        ice_kw: size("ice_kw", ice_kw, d.ice_kw, Design::POWER_KW_RANGE, "kW")?,
        em_kw: size("em_kw", em_kw, d.em_kw, Design::POWER_KW_RANGE, "kW")?,
        batt_kwh: size("batt_kwh", batt_kwh, d.batt_kwh, Design::ENERGY_KWH_RANGE, "kWh")?,
    };
    let result = py
        .allow_threads(|| core.tune(design))
        .map_err(|e| value_error(e.to_string()))?;
    serde_json::to_string(&result).map_err(|e| value_error(format!("cannot serialise the result: {e}")))
}
