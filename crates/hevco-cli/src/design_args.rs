//! Numbers from the command line checked against what the library allows: the sizes of a design
//! ([`DesignFlags`], ranges from [`Design`]) and any flag with a range ([`in_range`]).

use anyhow::Result;
use clap::Args;

use hevco::config::Config;
use hevco_sim::vehicle::Design;

/// A flag's value (or the default) checked against `[lo, hi]`.
pub(crate) fn in_range(
    name: &str,
    v: Option<f64>,
    default: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<f64> {
    let v = v.unwrap_or(default);
    match hevco::config::args::range_error(v, lo, hi, unit) {
        Some(e) => anyhow::bail!("--{name}: {e}"),
        None => Ok(v),
    }
}

/// `--ice-kw`, `--batt-kwh`, `--em-kw` (each defaulting to the config's `[design]`).
#[derive(Debug, Args)]
pub(crate) struct DesignFlags {
    /// Engine power, kW (default: the config's design, 84).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) ice_kw: Option<f64>,
    /// Battery energy, kWh (default 9).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) batt_kwh: Option<f64>,
    /// Motor power, kW (default 97).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) em_kw: Option<f64>,
}

impl DesignFlags {
    /// The design of the flags, checked against [`Design`]'s ranges.
    pub(crate) fn design(&self, config: &Config) -> Result<Design> {
        let d = &config.design;
        let (p_lo, p_hi) = Design::POWER_KW_RANGE;
        let (e_lo, e_hi) = Design::ENERGY_KWH_RANGE;
        Ok(Design {
            ice_kw: in_range("ice-kw", self.ice_kw, d.ice_kw, p_lo, p_hi, "kW")?,
            em_kw: in_range("em-kw", self.em_kw, d.em_kw, p_lo, p_hi, "kW")?,
            batt_kwh: in_range("batt-kwh", self.batt_kwh, d.batt_kwh, e_lo, e_hi, "kWh")?,
        })
    }
}
