//! `hevco simulate`: one design over the configuration's cycles (or the ones given), as its study would
//! run it (mass model, controller, limits, performance requirements: `hevco::simulate`), or the
//! replay of a study's design (`--from results/result.json --which before|after`).
//!
//! Flags that do not apply to the chosen controller are refused: `--tau-s` is the rules' τ,
//! `--ecms-s` ECMS's equivalence factor, `--dp-*` DP's grid.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;

use hevco::config::Config;
use hevco::study::{DesignPoint, Study};
use hevco_sim::control::Strategy;
use hevco_sim::ems::Tau;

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
    /// Replay a study's design: its results folder's result.json (the config.toml beside it gives the
    /// configuration, cycles, maps and controller). The fuel equals the study's.
    #[arg(long, value_name = "RESULT.json", conflicts_with_all = [
        "config", "cycle", "formulation", "engine_map", "motor_map", "battery_map", "ice_kw", "batt_kwh",
        "em_kw", "tau_s", "ems", "dp_soc_points", "dp_control_points", "ecms_s"])]
    from: Option<PathBuf>,
    /// With --from: the study's initial design (`before`) or its optimum (`after`, default).
    #[arg(long, value_parser = ["before", "after"], requires = "from")]
    which: Option<String>,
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

/// The files a run of `common` with `config` reads (no output may be one of them).
fn input_files(common: &CommonArgs, config: &Config) -> Result<crate::safety::Inputs> {
    let specs = inputs::cycle_specs(&common.cycle, config, common.config.as_deref())?;
    Ok(crate::input_files(common, config, &specs))
}

type Maps = (
    std::sync::Arc<hevco_sim::engine::EngineMap>,
    std::sync::Arc<hevco_sim::motor::MotorMap>,
);

/// The engine and motor maps: the flags, else the config's `[maps]`, else the defaults.
fn maps(common: &CommonArgs, config: &Config) -> Result<Maps> {
    let (engine, motor) = common.map_paths(config);
    Ok((
        inputs::engine_map(engine.as_deref(), config.maps.engine_efficiency_scale)?,
        inputs::motor_map(motor.as_deref())?,
    ))
}

pub fn run(a: SimulateArgs) -> Result<Outcome> {
    let (study, point, replayed, files) = match &a.from {
        Some(path) => {
            let (study, point, recorded, mut files) = replay(path, a.which.as_deref().unwrap_or("after"))?;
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
            "\nreplayed the study's {which} design: fuel {fuel:.6} L/100 km, the study recorded {recorded_fuel:.6} ({})\n",
            if fuel == *recorded_fuel { "identical".to_string() } else { format!("differs by {:.3e}", fuel - recorded_fuel) }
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

/// The study and design point of `--from RESULT.json --which before|after`, and the fuel the study
/// recorded for it.
type Replay = (Study, DesignPoint, (String, f64), crate::safety::Inputs);

fn replay(path: &Path, which: &str) -> Result<Replay> {
    let text = inputs::read_text(path, "study result")?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}, line {}: not a study result ({e}); allowed: the result.json of a results folder written by `hevco optimize`",
            path.display(),
            e.line()
        )
    })?;
    let not_result = |what: &str| {
        anyhow::anyhow!(
            "{}: {what}; allowed: the result.json of a results folder written by `hevco optimize`",
            path.display()
        )
    };
    let outcome = value
        .get(which)
        .ok_or_else(|| not_result(&format!("no `{which}` design")))?;
    let point: DesignPoint = outcome
        .get("design")
        .and_then(|d| serde_json::from_value(d.clone()).ok())
        .ok_or_else(|| not_result(&format!("`{which}.design` is not a design point")))?;
    let recorded = outcome
        .get("fuel_l_per_100km")
        .and_then(serde_json::Value::as_f64)
        .ok_or_else(|| not_result(&format!("no `{which}.fuel_l_per_100km`")))?;
    let config_path = path.parent().unwrap_or(Path::new("")).join("config.toml");
    let common = CommonArgs {
        config: Some(config_path.clone()),
        cycle: Vec::new(),
        formulation: None,
        engine_map: None,
        motor_map: None,
        battery_map: None,
    };
    let config = common
        .load_config()
        .context("--from: the study's configuration beside its result")?;
    let specs = inputs::cycle_specs(&[], &config, Some(&config_path))?;
    let mut cycles = inputs::cycles_named(&specs, &[])?;
    // The folder's config.toml is the run's --config.
    let files = input_files(&common, &config)?;
    // The study's names of its cycles (the paths as it read them), by position.
    let names: Vec<String> = outcome
        .get("per_cycle")
        .and_then(serde_json::Value::as_array)
        .map(|runs| {
            runs.iter()
                .filter_map(|c| Some(c.get("cycle")?.as_str()?.to_string()))
                .collect()
        })
        .unwrap_or_default();
    let hashes: Vec<String> = value
        .get("cycle_hashes")
        .and_then(|h| serde_json::from_value(h.clone()).ok())
        .unwrap_or_default();
    let ours: Vec<String> = cycles.iter().map(|(c, _)| c.name.clone()).collect();
    let wrong_count = |n: usize| {
        anyhow::anyhow!(
            "{}: the study ran on {n} cycles ({}) but its config.toml gives {} ({}); allowed: a results folder whose config.toml lists the study's [[cycles]]",
            path.display(),
            names.join(" + "),
            ours.len(),
            ours.join(" + ")
        )
    };
    if !hashes.is_empty() {
        // Cycles by content: any spelling of the same file, from any folder; a changed file is named.
        if hashes.len() != cycles.len() {
            return Err(wrong_count(hashes.len()));
        }
        for (((cycle, _), hash), (spec, _)) in cycles.iter().zip(&hashes).zip(&specs) {
            let got = hevco::study::cycle_hash(cycle);
            if &got != hash {
                anyhow::bail!(
                    "{spec}: the cycle file changed since the study of {} ran: got content {got}; allowed: the content the study ran on ({hash})",
                    path.display()
                );
            }
        }
    } else if !names.is_empty() {
        // A results folder written before result.json held the cycles' hashes: by name, a file
        // also by its absolute path.
        let absolute =
            |n: &str| std::path::absolute(n).map_or_else(|_| n.to_string(), |p| p.display().to_string());
        let same = names.len() == ours.len()
            && names
                .iter()
                .zip(&ours)
                .all(|(a, b)| a == b || absolute(a) == absolute(b));
        if !same {
            anyhow::bail!(
                "{}: the study ran on {} but its config.toml gives {}; allowed: a results folder whose config.toml lists the study's [[cycles]] (written by this version of hevco optimize)",
                path.display(),
                names.join(" + "),
                ours.join(" + ")
            );
        }
    }
    if names.len() == cycles.len() {
        for ((cycle, _), name) in cycles.iter_mut().zip(names) {
            cycle.name = name;
        }
    }
    let (engine, motor) = maps(&common, &config)?;
    let study = Study::with_cycles(config, engine, motor, cycles)?;
    Ok((study, point, (which.to_string(), recorded), files))
}
