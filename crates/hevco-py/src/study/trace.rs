//! A run's trace as Python dicts: the CLI's trace CSV columns (units in the names, the mode by name)
//! and the raw SI arrays of [`Trace`], both from the one declaration of the columns
//! ([`TRACE_COLUMNS`]).

use pyo3::prelude::*;
use pyo3::types::PyDict;

use hevco_sim::results::{SiColumn, TraceCell};
use hevco_sim::sim::{Trace, TRACE_COLUMNS};

/// Trace columns: the CLI's CSV columns (units in the names, mode by name) and the raw SI arrays.
pub(crate) fn trace_dicts<'py>(
    py: Python<'py>,
    t: &Trace,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    // One row per cycle sample, as the CLI's CSV.
    let t = &t.with_first_sample();
    let csv = PyDict::new(py);
    let si = PyDict::new(py);
    for c in &TRACE_COLUMNS {
        let cells: Vec<TraceCell> = (0..t.len()).map(|i| (c.cell)(t, i)).collect();
        match cells.first() {
            Some(TraceCell::Text(_)) => {
                let v: Vec<&str> = cells
                    .iter()
                    .map(|x| if let TraceCell::Text(s) = x { *s } else { "?" })
                    .collect();
                csv.set_item(c.name, v)?;
            }
            Some(TraceCell::Int(_)) => {
                let v: Vec<u32> = cells
                    .iter()
                    .map(|x| if let TraceCell::Int(n) = x { *n } else { 0 })
                    .collect();
                csv.set_item(c.name, v)?;
            }
            _ => {
                let v: Vec<f64> = cells
                    .iter()
                    .map(|x| if let TraceCell::Num(v) = x { *v } else { f64::NAN })
                    .collect();
                csv.set_item(c.name, v)?;
            }
        }
        match (c.si)(t) {
            SiColumn::F64(v) => si.set_item(c.si_name, v.to_vec())?,
            SiColumn::U8(v) => {
                si.set_item(c.si_name, v.iter().map(|x| u32::from(*x)).collect::<Vec<u32>>())?
            }
        }
    }
    Ok((csv, si))
}
