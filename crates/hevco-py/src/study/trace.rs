//! A run's trace as Python dicts: the CLI's trace CSV columns (units in the names, the mode by name)
//! and the raw SI arrays of [`Trace`].

use pyo3::prelude::*;
use pyo3::types::PyDict;

use hevco_sim::ems::Mode;
use hevco_sim::sim::Trace;

/// Trace columns: the CLI's CSV columns (units in the names, mode by name) and the raw SI arrays.
pub(crate) fn trace_dicts<'py>(
    py: Python<'py>,
    t: &Trace,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    // One row per cycle sample, as the CLI's CSV.
    let t = &t.with_first_sample();
    let csv = PyDict::new(py);
    let kw = |v: &[f64]| v.iter().map(|w| w / 1e3).collect::<Vec<f64>>();
    csv.set_item("time_s", t.time_s.clone())?;
    csv.set_item("speed_mps", t.speed_mps.clone())?;
    csv.set_item("pwr_demand_kw", kw(&t.pwr_demand_w))?;
    csv.set_item("pwr_ice_kw", kw(&t.pwr_ice_w))?;
    csv.set_item("pwr_em_kw", kw(&t.pwr_em_w))?;
    csv.set_item("pwr_friction_kw", kw(&t.pwr_friction_w))?;
    csv.set_item("pwr_batt_kw", kw(&t.pwr_batt_w))?;
    csv.set_item("soc_pct", t.soc.iter().map(|s| s * 100.0).collect::<Vec<f64>>())?;
    csv.set_item("c_rate", t.c_rate.clone())?;
    let modes: Vec<&str> = t
        .mode
        .iter()
        .map(|m| Mode::ALL.get(*m as usize).map_or("?", |m| m.name()))
        .collect();
    csv.set_item("mode", modes)?;
    csv.set_item("gear", t.gear.iter().map(|g| u32::from(*g)).collect::<Vec<u32>>())?;
    csv.set_item(
        "spd_ice_rpm",
        t.spd_ice_rad_s
            .iter()
            .map(|w| w * 30.0 / std::f64::consts::PI)
            .collect::<Vec<f64>>(),
    )?;
    csv.set_item("trq_ice_nm", t.trq_ice_nm.clone())?;
    csv.set_item("trq_em_nm", t.trq_em_nm.clone())?;
    csv.set_item("fuel_rate_g_s", t.fuel_rate_g_s.clone())?;

    let si = PyDict::new(py);
    si.set_item("time_s", t.time_s.clone())?;
    si.set_item("speed_mps", t.speed_mps.clone())?;
    si.set_item("pwr_demand_w", t.pwr_demand_w.clone())?;
    si.set_item("pwr_ice_w", t.pwr_ice_w.clone())?;
    si.set_item("pwr_em_w", t.pwr_em_w.clone())?;
    si.set_item("pwr_friction_w", t.pwr_friction_w.clone())?;
    si.set_item("pwr_batt_w", t.pwr_batt_w.clone())?;
    si.set_item("soc", t.soc.clone())?;
    si.set_item("c_rate", t.c_rate.clone())?;
    si.set_item("mode", t.mode.iter().map(|m| u32::from(*m)).collect::<Vec<u32>>())?;
    si.set_item("gear", t.gear.iter().map(|g| u32::from(*g)).collect::<Vec<u32>>())?;
    si.set_item("spd_ice_rad_s", t.spd_ice_rad_s.clone())?;
    si.set_item("trq_ice_nm", t.trq_ice_nm.clone())?;
    si.set_item("trq_em_nm", t.trq_em_nm.clone())?;
    si.set_item("fuel_rate_g_s", t.fuel_rate_g_s.clone())?;
    Ok((csv, si))
}
