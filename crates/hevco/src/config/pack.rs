//! The lowest pack voltage hevco accepts, and its check on a battery energy: `hevco simulate` checks
//! the design it runs ([`crate::simulate::check_pack_voltage`]); a study file is checked when it is
//! read ([`crate::config::Config::from_toml_str`]: `[design] batt_kwh` and the lower bound of
//! `[bounds] batt_kwh`, the smallest pack the study may size), so that a study never searches
//! packs that `simulate` would refuse to replay.

use hevco_sim::battery::{Cell, CellParams, Pack};
use hevco_sim::error::{fmt_num, SimError};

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
    /// The pack of `[design] batt_kwh` and of the lower bound of `[bounds] batt_kwh` (the smallest
    /// the study may size) at [`MIN_PACK_VOLTAGE_V`] or above (checked when a
    /// file is read, not by [`super::Config::validate`], so that a study built in code may still probe
    /// designs beyond any buildable one).
    pub fn check_pack_voltages(&self) -> Result<(), SimError> {
        self.check_pack_energy("design.batt_kwh", self.design.batt_kwh)?;
        self.check_pack_energy("bounds.batt_kwh (lower bound)", self.bounds.batt_kwh[0])
    }

    /// A pack of `batt_kwh` of this config's cell at [`MIN_PACK_VOLTAGE_V`] or above; `location`
    /// names the key or flag in the message.
    pub fn check_pack_energy(&self, location: &str, batt_kwh: f64) -> Result<(), SimError> {
        check_pack_energy(location, batt_kwh, &self.battery)
    }
}
