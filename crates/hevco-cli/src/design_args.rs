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
    /// The design of the flags, checked by the library ([`Config::design_given`]: [`Design`]'s ranges,
    /// the 48 V pack), its messages naming the flags.
    pub(crate) fn design(&self, config: &Config) -> Result<Design> {
        config
            .design_given(self.ice_kw, self.batt_kwh, self.em_kw)
            .map_err(|e| {
                let flags = ["--ice-kw", "--batt-kwh", "--em-kw"];
                anyhow::anyhow!(hevco::config::args::renamed(
                    e,
                    &hevco::config::DESIGN_KEYS,
                    &flags
                ))
            })
    }
}
