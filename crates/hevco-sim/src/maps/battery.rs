//! Battery cell tables from CSV files (`--battery-map`, `[maps] battery`): the shared reference tables
//! (`../shared/data/maps/PROVENANCE.md`) read as they are, into the cell's Thevenin tables over SoC
//! ([`CellParams`]: `ocv_v`, `r_int_ohm`, `r_p_ohm`, `c_p_f`).
//!
//! The layout is told by the header:
//! - **first-order Thevenin (1RC)** at one temperature: `soc_frac, ocv_V, r0_ohm, r1_ohm, c1_F`
//!   (optional `tau1_s`), e.g. `battery_li_nmc_1rc_scaled14ah_293K.csv`: `R_int = r0`, `R_p = r1`,
//!   `C_p = c1`;
//! - **1RC over temperature**: the same with `temp_K` and `c1_F_derived` (or `tau1_s` alone, then
//!   `C_p = τ₁/R₁`), e.g. `battery_li_nmc27ah_1rc.csv`: the rows at the temperature nearest 25 °C
//!   (293 K there);
//! - **ADVISOR Rint** (`ESS_LI7_temp.m`): `soc_frac, temp_C, voc_V_per_cell, r_dis_ohm_per_cell,
//!   r_chg_ohm_per_cell, max_capacity_Ah_C3, coulombic_eff`, e.g. `battery_saft_li7_rint.csv`: the rows
//!   at the temperature nearest 25 °C; `R_int` = the mean of the discharge and charge resistances (the
//!   cell model has one), the capacity from `max_capacity_Ah_C3`; a Rint model has no polarisation
//!   branch, so `R_p` = 1 µΩ and `C_p` = 1 F (τ = 1 µs: below 0.1 mV at 100 A, gone within a step).
//!
//! ADVISOR's bulk/surface RC model (`battery_saft_li7_rc.csv`: `re_ohm, rc_ohm, rt_ohm, cb_F, cc_F`) is
//! not a Thevenin circuit and is refused with that reason. The other cell parameters (nominal voltage,
//! current and voltage limits, the charging C-rate) stay those of the configuration's `[battery]`.
//! Every error names the file, the line, the column, the value and what is allowed.

use crate::battery::{Cell, CellParams};
use crate::error::{fmt_num, SimError};

/// The temperature whose rows are taken from a table over temperature, °C.
pub const BATTERY_TABLE_TEMPERATURE_C: f64 = 25.0;

/// The polarisation branch given to a Rint table (which has none): R_p, Ω, and C_p, F.
pub const RINT_POLARISATION: (f64, f64) = (1e-6, 1.0);

/// One parsed table: its header and numeric rows with their line numbers.
struct Csv {
    header: Vec<String>,
    rows: Vec<(usize, Vec<f64>)>,
}

impl Csv {
    fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    fn get(&self, row: &(usize, Vec<f64>), k: usize) -> f64 {
        row.1[k]
    }
}

fn parse(text: &str, source: &str) -> Result<Csv, SimError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, head)) = lines.next() else {
        return Err(SimError::invalid(
            source,
            "an empty file",
            "a CSV battery table with a header (see `hevco_sim::maps::battery`)",
        ));
    };
    let header: Vec<String> = head.split(',').map(|h| h.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (idx, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(SimError::invalid(
                format!("{source}, line {}", idx + 1),
                format!("{} fields", cells.len()),
                format!("{} fields, as the header", header.len()),
            ));
        }
        let mut values = Vec::with_capacity(cells.len());
        for (cell, name) in cells.iter().zip(&header) {
            let v: f64 = cell.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| {
                SimError::invalid(
                    format!("{source}, line {}, column `{name}`", idx + 1),
                    format!("`{cell}`"),
                    "a finite number",
                )
            })?;
            values.push(v);
        }
        rows.push((idx + 1, values));
    }
    Ok(Csv { header, rows })
}

/// The cell of `base` with the tables (and, for a Rint table, the capacity) of the CSV battery table
/// `text`; `source` names the file in errors.
///
/// ```
/// let csv = "soc_frac,ocv_V,r0_ohm,r1_ohm,c1_F\n0,3.5,0.016,0.0056,6400\n1,4.19,0.016,0.0033,11900\n";
/// let cell = hevco_sim::maps::battery_from_csv(csv, "b.csv", &Default::default()).unwrap();
/// assert_eq!(cell.ocv_v, vec![3.5, 4.19]);
/// ```
pub fn battery_from_csv(text: &str, source: &str, base: &CellParams) -> Result<CellParams, SimError> {
    let csv = parse(text, source)?;
    let need = |name: &str, layout: &str| {
        csv.col(name).ok_or_else(|| {
            SimError::invalid(
                format!("{source}, header"),
                format!("no column `{name}`"),
                format!("the columns of {layout}"),
            )
        })
    };
    if csv.col("cb_F").is_some() || csv.col("rc_ohm").is_some() {
        return Err(SimError::invalid(
            format!("{source}, header"),
            "ADVISOR's bulk/surface capacitor model (re_ohm, rc_ohm, rt_ohm, cb_F, cc_F)",
            "a first-order Thevenin table (soc_frac, ocv_V, r0_ohm, r1_ohm, c1_F) or ADVISOR's Rint table (voc_V_per_cell, r_dis_ohm_per_cell, r_chg_ohm_per_cell): hevco's cell is a Thevenin circuit",
        ));
    }
    let mut out = base.clone();
    let soc = need("soc_frac", "a battery table (soc_frac first)")?;
    let temp = csv
        .col("temp_K")
        .map(|k| (k, 273.15))
        .or(csv.col("temp_C").map(|k| (k, 0.0)));
    // The rows at the temperature nearest 25 °C.
    let rows: Vec<&(usize, Vec<f64>)> = match temp {
        None => csv.rows.iter().collect(),
        Some((k, offset)) => {
            let target = BATTERY_TABLE_TEMPERATURE_C + offset;
            let nearest = csv
                .rows
                .iter()
                .map(|r| csv.get(r, k))
                .min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs()));
            csv.rows
                .iter()
                .filter(|r| Some(csv.get(r, k)) == nearest)
                .collect()
        }
    };
    if rows.len() < 2 {
        return Err(SimError::invalid(
            source,
            format!("{} data row(s) at one temperature", rows.len()),
            "at least 2 SoC breakpoints",
        ));
    }
    let column = |k: usize| rows.iter().map(|r| csv.get(r, k)).collect::<Vec<f64>>();
    out.soc = column(soc);
    if let Some(voc) = csv.col("voc_V_per_cell") {
        let layout = "ADVISOR's Rint table (voc_V_per_cell, r_dis_ohm_per_cell, r_chg_ohm_per_cell, max_capacity_Ah_C3)";
        let (r_dis, r_chg) = (
            need("r_dis_ohm_per_cell", layout)?,
            need("r_chg_ohm_per_cell", layout)?,
        );
        out.ocv_v = column(voc);
        out.r_int_ohm = rows
            .iter()
            .map(|r| 0.5 * (csv.get(r, r_dis) + csv.get(r, r_chg)))
            .collect();
        out.r_p_ohm = vec![RINT_POLARISATION.0; rows.len()];
        out.c_p_f = vec![RINT_POLARISATION.1; rows.len()];
        if let Some(cap) = csv.col("max_capacity_Ah_C3") {
            out.capacity_ah = csv.get(rows[0], cap);
        }
    } else {
        let layout = "a first-order Thevenin table (soc_frac, ocv_V, r0_ohm, r1_ohm, c1_F or tau1_s)";
        let (ocv, r0, r1) = (
            need("ocv_V", layout)?,
            need("r0_ohm", layout)?,
            need("r1_ohm", layout)?,
        );
        out.ocv_v = column(ocv);
        out.r_int_ohm = column(r0);
        out.r_p_ohm = column(r1);
        out.c_p_f = match (csv.col("c1_F").or(csv.col("c1_F_derived")), csv.col("tau1_s")) {
            (Some(c1), _) => column(c1),
            (None, Some(tau)) => rows.iter().map(|r| csv.get(r, tau) / csv.get(r, r1)).collect(),
            (None, None) => return Err(need("c1_F", layout).unwrap_err()),
        };
    }
    // Values with their file line: SoC increasing in [0, 1], the rest positive.
    for (i, r) in rows.iter().enumerate() {
        let at = |name: &str| format!("{source}, line {}, column `{name}`", r.0);
        let s = out.soc[i];
        if !(0.0..=1.0).contains(&s) || (i > 0 && s <= out.soc[i - 1]) {
            return Err(SimError::invalid(
                at("soc_frac"),
                fmt_num(s),
                "a fraction 0–1, increasing down the rows",
            ));
        }
        for (name, v) in [
            ("ocv", out.ocv_v[i]),
            ("resistance", out.r_int_ohm[i]),
            ("polarisation resistance", out.r_p_ohm[i]),
            ("polarisation capacitance", out.c_p_f[i]),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SimError::invalid(at(name), fmt_num(v), "a positive number"));
            }
        }
    }
    Cell::new(&out).map_err(|e| e.within(source))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_with_the_headers_number_of_fields_are_read_others_refused_by_line() {
        // Line numbers count every line of the file from 1 (the header is line 1).
        let csv = parse("soc,ocv\n0,3.5\n\n1,4.1\n", "t.csv").unwrap();
        assert_eq!(csv.header, ["soc", "ocv"]);
        assert_eq!(csv.rows, vec![(2, vec![0.0, 3.5]), (4, vec![1.0, 4.1])]);
        let err = parse("soc,ocv\n0,3.5\n1\n", "t.csv")
            .err()
            .expect("a short row")
            .to_string();
        assert!(
            err.contains("t.csv, line 3") && err.contains("1 fields") && err.contains("2 fields"),
            "{err}"
        );
    }
}
