//! The checks of a design's sizes, one place for every front-end: [`Design`]'s ranges and the lowest
//! pack voltage hevco accepts. [`crate::config::Config::validate`] applies them to `[design]` and to the
//! lower bound of `[bounds] batt_kwh` (the smallest pack the study may size, so that a study never
//! searches packs that `simulate` would refuse to replay); the CLI's design flags and Python's design
//! arguments go through [`crate::config::Config::design_given`], whose messages name the keys
//! (`design.ice_kw`, …) that the front-end renames to its flag or argument.

use hevco_sim::battery::{Cell, CellParams, Pack};
use hevco_sim::error::{fmt_num, SimError};
use hevco_sim::vehicle::Design;

/// The keys of a design's sizes, in the order of [`super::Config::design_given`]'s arguments.
pub const DESIGN_KEYS: [&str; 3] = ["design.ice_kw", "design.batt_kwh", "design.em_kw"];

/// The lowest nominal pack voltage accepted, V: 48 V, the lowest traction bus in use (48 V mild
/// hybrids, LV 148 / ISO 21780). Below it the pack model (all cells in series, one current) would drive
/// a motor of tens of kW with kiloamperes: e.g. `--batt-kwh 0.01` is one 3.6 V cell behind a 97 kW motor.
pub const MIN_PACK_VOLTAGE_V: f64 = 48.0;

/// Refuses a pack of `n_cells` cells of `cell_nominal_v` (holding `batt_kwh`, `cell_kwh` each) whose
/// nominal voltage is below [`MIN_PACK_VOLTAGE_V`]; `location` names the key in the message.
pub fn check_pack_cells(
    location: &str,
    batt_kwh: f64,
    n_cells: usize,
    cell_nominal_v: f64,
    cell_kwh: f64,
) -> Result<(), SimError> {
    let volts = n_cells as f64 * cell_nominal_v;
    if volts >= MIN_PACK_VOLTAGE_V {
        return Ok(());
    }
    let n_min = (MIN_PACK_VOLTAGE_V / cell_nominal_v).ceil();
    let kwh_min = n_min * cell_kwh;
    Err(SimError::invalid(
        location,
        format!(
            "{} kWh = {n_cells} cell(s) in series, {volts:.1} V nominal",
            fmt_num(batt_kwh)
        ),
        format!(
            "a pack of at least {MIN_PACK_VOLTAGE_V} V nominal (the lowest traction bus): {n_min} cells of {cell_nominal_v} V, batt_kwh ≥ {kwh_min:.3}"
        ),
    ))
}

/// [`check_pack_cells`] for a battery energy of the cell `cell` (whole cells, rounded as
/// [`Pack::from_energy_kwh`] rounds them).
pub(crate) fn check_pack_energy(location: &str, batt_kwh: f64, cell: &CellParams) -> Result<(), SimError> {
    let cell = Cell::new(cell)?;
    let cell_kwh = cell.nominal_energy_wh() / 1000.0;
    let pack = Pack::from_energy_kwh(cell.clone(), batt_kwh)?;
    check_pack_cells(
        location,
        batt_kwh,
        pack.n_cells(),
        cell.params().nominal_voltage_v,
        cell_kwh,
    )
}

impl super::Config {
    /// A pack of `batt_kwh` of this config's cell at [`MIN_PACK_VOLTAGE_V`] or above; `location`
    /// names the key or flag in the message.
    pub fn check_pack_energy(&self, location: &str, batt_kwh: f64) -> Result<(), SimError> {
        check_pack_energy(location, batt_kwh, &self.battery)
    }

    /// The design of the sizes given (each `None`: the config's `[design]`), checked as
    /// [`super::Config::validate`] checks `[design]`: [`Design`]'s ranges and a pack of at least
    /// [`MIN_PACK_VOLTAGE_V`]. Messages name the keys of [`DESIGN_KEYS`].
    ///
    /// ```
    /// let cfg = hevco::config::Config::default();
    /// assert_eq!(cfg.design_given(Some(30.0), None, None).unwrap().ice_kw, 30.0);
    /// let err = cfg.design_given(None, Some(0.01), None).unwrap_err().to_string();
    /// assert!(err.starts_with("design.batt_kwh: got 0.01 kWh = 1 cell(s) in series"), "{err}");
    /// let err = cfg.design_given(Some(0.5), None, None).unwrap_err().to_string();
    /// assert_eq!(err, "design.ice_kw: got 0.5; allowed: a number from 1 to 2000 kW");
    /// ```
    pub fn design_given(
        &self,
        ice_kw: Option<f64>,
        batt_kwh: Option<f64>,
        em_kw: Option<f64>,
    ) -> Result<Design, SimError> {
        let d = &self.design;
        let design = Design {
            ice_kw: ice_kw.unwrap_or(d.ice_kw),
            batt_kwh: batt_kwh.unwrap_or(d.batt_kwh),
            em_kw: em_kw.unwrap_or(d.em_kw),
        };
        let (p_lo, p_hi) = Design::POWER_KW_RANGE;
        let (e_lo, e_hi) = Design::ENERGY_KWH_RANGE;
        for (key, v, lo, hi, unit) in [
            (DESIGN_KEYS[0], design.ice_kw, p_lo, p_hi, "kW"),
            (DESIGN_KEYS[1], design.batt_kwh, e_lo, e_hi, "kWh"),
            (DESIGN_KEYS[2], design.em_kw, p_lo, p_hi, "kW"),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(SimError::invalid(
                    key,
                    fmt_num(v),
                    format!("a number from {lo} to {hi} {unit}"),
                ));
            }
        }
        self.check_pack_energy(DESIGN_KEYS[1], design.batt_kwh)?;
        Ok(design)
    }
}

#[cfg(test)]
mod tests {
    use crate::config::Config;

    #[test]
    fn validate_checks_the_design_ranges_and_the_48_v_pack_of_a_config_built_in_code() {
        let mut config = Config::default();
        config.design.batt_kwh = 0.5;
        let err = config.validate().unwrap_err().to_string();
        assert!(
            err.starts_with("design.batt_kwh: got 0.5 kWh = 10 cell(s) in series, 36.0 V"),
            "{err}"
        );
        config.design.batt_kwh = 9.0;
        config.design.em_kw = 5000.0;
        let err = config.validate().unwrap_err().to_string();
        assert_eq!(err, "design.em_kw: got 5000; allowed: a number from 1 to 2000 kW");
        config.design.em_kw = 97.0;
        config.bounds.batt_kwh = [0.5, 20.0];
        let err = config.validate().unwrap_err().to_string();
        assert!(
            err.starts_with("bounds.batt_kwh (lower bound): got 0.5 kWh"),
            "{err}"
        );
        config.bounds.batt_kwh = [0.71, 20.0];
        assert!(config.validate().is_ok());
    }
}
