//! `hevco simulate`: one design over the configuration's cycles (or the ones given), as its study would
//! run it (mass model, controller, limits, performance requirements: `hevco::simulate`), or the
//! replay of a design of a results folder (`--from results/result.json --which before|after`, `--from
//! sweep.csv --row N`: `replay.rs`).
//!
//! Flags that do not apply to the chosen controller are refused: `--tau-s` is the rules' τ,
//! `--ecms-s` ECMS's equivalence factor, `--dp-*` DP's grid.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;

use hevco::config::Config;
use hevco::study::{DesignPoint, Study};
use hevco_sim::control::Strategy;
use hevco_sim::ems::Tau;

use crate::replay::{input_files, maps};
use crate::{in_range, inputs, output, CommonArgs, Outcome};

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    design: crate::design_args::DesignFlags,
    /// Low-pass-filter time constant τ of the rules, s (default: the config's `[ems] tau_s`, 20).
    /// Refused for ECMS and DP, which have no τ.
    #[arg(long, allow_negative_numbers = true)]
    tau_s: Option<f64>,
    /// Energy management (default: the config's `[controller] strategy`, else `rule`): `rule` (the
    /// paper's rules with the low-pass filter, τ = --tau-s), `ecms` (equivalent-consumption
    /// minimisation, its equivalence factor found for charge sustaining unless --ecms-s), `dp` (the
    /// global optimum by dynamic programming: the fuel lower bound of the design).
    /// Example: `hevco simulate --ems dp --dp-soc-points 401`.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(Strategy::ALL.map(Strategy::name)))]
    ems: Option<String>,
    /// DP: SoC grid points over the window of eq. 22 (default: `[controller.dp] n_soc` when the config's
    /// strategy is `dp`, else 201).
    #[arg(long)]
    dp_soc_points: Option<usize>,
    /// DP: engine-power points per step, from 0 to the engine's maximum at that speed (default 51).
    #[arg(long)]
    dp_control_points: Option<usize>,
    /// ECMS equivalence factor s, W of fuel power per W of battery power (default: found by bisection
    /// so that the run is charge-sustaining).
    #[arg(long, allow_negative_numbers = true)]
    ecms_s: Option<f64>,
    /// Replay a design of a results folder (the config.toml beside the file gives the configuration,
    /// cycles, maps and controller): a study's result.json (with --which), or a CSV of design rows
    /// (sweep.csv, history.csv, pareto.csv) with --row. The fuel equals the one recorded.
    #[arg(long, value_name = "RESULT.json|ROWS.csv", conflicts_with_all = [
        "config", "cycle", "formulation", "engine_map", "motor_map", "battery_map", "ice_kw", "batt_kwh",
        "em_kw", "tau_s", "ems", "dp_soc_points", "dp_control_points", "ecms_s"])]
    from: Option<PathBuf>,
    /// With --from: the study's initial design (`before`) or its optimum (`after`, default).
    #[arg(long, value_parser = ["before", "after"], requires = "from", conflicts_with = "row")]
    which: Option<String>,
    /// With --from ROWS.csv: the data row to replay, counting from 1 (the header is not a row).
    #[arg(long, requires = "from")]
    row: Option<usize>,
    /// Write the per-step trace to this CSV file (`-`: standard output; the summary then goes to stderr
    /// unless --json). A symlink is followed, a FIFO or device written directly. With several cycles,
    /// the trace of the first.
    #[arg(long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the table.
    #[arg(long)]
    json: bool,
}

/// Where the value of a setting came from, for messages.
fn source(flag: bool) -> &'static str {
    if flag {
        "--ems"
    } else {
        "the config's [controller] strategy"
    }
}

/// The controller of the run: the config's `[controller]` with the flags applied; a flag that does
/// not belong to the chosen controller is an error.
fn apply_controller_flags(a: &SimulateArgs, config: &mut Config) -> Result<()> {
    let c = &mut config.controller;
    if let Some(e) = &a.ems {
        *c = c.with_strategy(e.parse()?);
    }
    let strategy = c.strategy();
    let (name, from) = (strategy.name(), source(a.ems.is_some()));
    let refuse = |flag: &str, belongs: &str| {
        anyhow::anyhow!(
            "{flag}: applies to {belongs} only, and the controller is `{name}` (from {from}); allowed: drop {flag}, or choose that controller with --ems"
        )
    };
    if a.tau_s.is_some() && strategy != Strategy::Rule {
        return Err(refuse(
            "--tau-s",
            "the rule-based controller (`--ems rule`, the τ of its low-pass filter)",
        ));
    }
    if a.ecms_s.is_some() && strategy != Strategy::Ecms {
        return Err(refuse("--ecms-s", "ECMS (`--ems ecms`, its equivalence factor)"));
    }
    for (flag, given) in [
        ("--dp-soc-points", a.dp_soc_points.is_some()),
        ("--dp-control-points", a.dp_control_points.is_some()),
    ] {
        if given && strategy != Strategy::Dp {
            return Err(refuse(flag, "DP (`--ems dp`, its grid)"));
        }
    }
    hevco::config::args::set_controller_values(
        c,
        a.ecms_s,
        a.dp_soc_points,
        a.dp_control_points,
        ["--ecms-s", "--dp-soc-points", "--dp-control-points"],
    )
    .map_err(anyhow::Error::msg)
}

/// `simulate`'s cycles: the `--cycle` names or files (one result each; a `@WEIGHT` is refused: weights
/// are for studies), else the configuration's `[[cycles]]` (their weights give the weighted fuel, as in
/// the study), else the NEDC.
/// Refuses a weight on a `--cycle` of `simulate` (weights are for studies).
fn refuse_weights(common: &CommonArgs) -> Result<()> {
    for spec in &common.cycle {
        if let Some((name, w)) = spec.rsplit_once('@') {
            if !Path::new(spec).exists() {
                anyhow::bail!(
                    "--cycle {spec}: a weight (`@{w}`) is for studies (optimize, sweep, pareto), which weight a mix of cycles by distance; allowed for simulate: --cycle {name} (each --cycle gives one result)"
                );
            }
        }
    }
    Ok(())
}

fn simulate_cycles(common: &CommonArgs, config: &Config) -> Result<Vec<(hevco_sim::cycle::DriveCycle, f64)>> {
    refuse_weights(common)?;
    inputs::cycles(&common.cycle, config, common.config.as_deref())
}

pub fn run(a: SimulateArgs) -> Result<Outcome> {
    let (study, point, replayed, files) = match &a.from {
        Some(path) => {
            let (study, point, recorded, mut files) = match a.row {
                Some(row) => crate::replay::from_row(path, row)?,
                None => crate::replay::from_result(path, a.which.as_deref().unwrap_or("after"))?,
            };
            files.add("--from", path);
            (study, point, Some(recorded), files)
        }
        None => {
            let mut config = a.common.load_config()?;
            apply_controller_flags(&a, &mut config)?;
            refuse_weights(&a.common)?;
            let files = input_files(&a.common, &config)?;
            let cycles = simulate_cycles(&a.common, &config)?;
            let (engine, motor) = maps(&a.common, &config)?;
            let study = Study::with_cycles(config.clone(), engine, motor, cycles)?;
            let d = a.design.design(&config)?;
            let point = DesignPoint {
                ice_kw: d.ice_kw,
                em_kw: d.em_kw,
                batt_kwh: d.batt_kwh,
                tau: Tau::from_s(in_range(
                    "tau-s",
                    a.tau_s,
                    config.ems.rules.tau.s(),
                    1e-3,
                    1e5,
                    "s",
                )?),
                control: study.initial_control(),
            };
            (study, point, None, files)
        }
    };
    if let Some(path) = &a.trace {
        files.refuse_outputs([("--trace", path.clone())])?;
    }
    let run = hevco::simulate::simulate_design(&study, &point, a.trace.is_some())?;
    let mut trace_on_stdout = false;
    if let (Some(path), Some(trace)) = (&a.trace, run.traces.first()) {
        trace_on_stdout = output::destination(path)? == output::Dest::Stdout;
        output::write_with(path, |w| trace.write_csv(w))?;
    }
    if a.json {
        output::print(&format!("{}\n", serde_json::to_string_pretty(&run.report)?))?;
        return Ok(Outcome::Ok);
    }
    let mut text = run.report.to_text();
    if let Some((which, recorded_fuel)) = &replayed {
        let fuel = run
            .report
            .mix
            .as_ref()
            .map_or(run.report.run.fuel_l_per_100km, |m| m.fuel_l_per_100km);
        text += &format!(
            "\nreplayed {which}: fuel {fuel:.6} L/100 km, recorded {recorded_fuel:.6} ({})\n",
            if fuel == *recorded_fuel {
                "identical".to_string()
            } else {
                format!("differs by {:.3e}", fuel - recorded_fuel)
            }
        );
    }
    if trace_on_stdout {
        // stdout carries the CSV; the summary goes beside it.
        output::eprint(&text);
    } else {
        if let Some(p) = &a.trace {
            text += &format!("\ntrace written to {}\n", p.display());
        }
        output::print(&text)?;
    }
    Ok(Outcome::Ok)
}
