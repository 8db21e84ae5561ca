//! `Study.simulate`'s controller arguments, checked as `hevco simulate` checks its flags: the config's
//! `[controller]` with `ems`, `ecms_s`, `dp_*` applied; an argument of another controller (`tau_s` for
//! ECMS or DP, `ecms_s` for the rules, …) is refused with one line.

use pyo3::prelude::*;

use hevco::config::Config;
use hevco_sim::control::Strategy;
use hevco_sim::vehicle::Design;

use crate::value_error;

/// Applies the controller arguments to `config.controller` (see the module docs).
pub fn apply_controller_args(
    config: &mut Config,
    tau_given: bool,
    ems: Option<&str>,
    ecms_s: Option<f64>,
    dp_soc_points: Option<usize>,
    dp_control_points: Option<usize>,
) -> PyResult<()> {
    let c = &mut config.controller;
    if let Some(e) = ems {
        let strategy = e
            .parse()
            .map_err(|_| value_error(format!("ems: got `{e}`; allowed: rule, ecms or dp")))?;
        *c = c.with_strategy(strategy);
    }
    let strategy = c.strategy();
    let (name, from) = (
        strategy.name(),
        if ems.is_some() {
            "ems"
        } else {
            "the config's [controller] strategy"
        },
    );
    let refuse = |arg: &str, belongs: &str| {
        value_error(format!(
            "{arg}: applies to {belongs} only, and the controller is `{name}` (from {from}); allowed: drop {arg}, or choose that controller with ems"
        ))
    };
    if tau_given && strategy != Strategy::Rule {
        return Err(refuse(
            "tau_s",
            "the rule-based controller (`ems=\"rule\"`, the τ of its low-pass filter)",
        ));
    }
    if ecms_s.is_some() && strategy != Strategy::Ecms {
        return Err(refuse("ecms_s", "ECMS (`ems=\"ecms\"`, its equivalence factor)"));
    }
    for (arg, given) in [
        ("dp_soc_points", dp_soc_points.is_some()),
        ("dp_control_points", dp_control_points.is_some()),
    ] {
        if given && strategy != Strategy::Dp {
            return Err(refuse(arg, "DP (`ems=\"dp\"`, its grid)"));
        }
    }
    hevco::config::args::set_controller_values(
        c,
        ecms_s,
        dp_soc_points,
        dp_control_points,
        ["ecms_s", "dp_soc_points", "dp_control_points"],
    )
    .map_err(value_error)
}

/// A design value (or the config's default) checked against `[lo, hi]`, as the CLI's flags.
pub(crate) fn in_range(
    name: &str,
    v: Option<f64>,
    default: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> PyResult<f64> {
    let v = v.unwrap_or(default);
    match hevco::config::args::range_error(v, lo, hi, unit) {
        Some(e) => Err(value_error(format!("{name}: {e}"))),
        None => Ok(v),
    }
}

/// The sizes `ice_kw`, `batt_kwh`, `em_kw` (or the config's design) checked by the library
/// ([`Config::design_given`]: [`Design`]'s ranges, the 48 V pack), as the CLI checks its flags; the
/// messages name the arguments.
pub(crate) fn design(
    ice_kw: Option<f64>,
    batt_kwh: Option<f64>,
    em_kw: Option<f64>,
    config: &Config,
) -> PyResult<Design> {
    config.design_given(ice_kw, batt_kwh, em_kw).map_err(|e| {
        let names = ["ice_kw", "batt_kwh", "em_kw"];
        value_error(hevco::config::args::renamed(e, &hevco::config::DESIGN_KEYS, &names).to_string())
    })
}
