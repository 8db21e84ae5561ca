//! `hevco`: size the engine, motor and battery of a parallel HEV and tune its energy management
//! together (co-design), after *Application of Ant Colony Optimization for Co-Design of Hybrid Electric
//! Vehicles*.
//!
//! Exit status: 0 success, 1 the study ran but found no feasible design, 2 usage or input error,
//! 130 interrupted (Ctrl-C) after writing the best design so far, 141 standard output closed early
//! (`| head`): hevco stops quietly, as a program killed by SIGPIPE would.

mod cycles;
mod design_args;
use design_args::in_range;
mod figures;
mod grid;

use grid::{run_pareto, run_sweep, ParetoArgs, SweepArgs};
mod inputs;
mod output;
mod results;
mod simulate;
mod tune;

use simulate::SimulateArgs;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

use hevco::config::Config;
use hevco::report;
use hevco::study::{DesignPoint, Study, StudyResult, StudyState};

/// Co-design of parallel hybrid electric vehicles: simulate, optimize, sweep.
#[derive(Debug, Parser)]
#[command(name = "hevco", version, about, long_about = None, after_help = "\
Examples:
  hevco simulate                              the paper's \"before\" design over the NEDC
  hevco simulate --ice-kw 75 --batt-kwh 7 --em-kw 80 --tau-s 40 --trace trace.csv
  hevco optimize                              the paper's co-design study, results in results/
  hevco optimize --seed 3 --out run3 --json
  hevco sweep --ice-kw 30:120:10 --batt-kwh 3:20:1 --em-kw 50:120:10 --out sweep
  hevco simulate --trace - | head             the trace on stdout (also a FIFO, /dev/null, a symlink)
  hevco simulate --ems dp                     the fuel lower bound of a design (dynamic programming)
  hevco pareto --points 8                     the cost–fuel trade-off
  hevco cycles                                the built-in cycles (--cycle udds, --cycle wltc3b, ...)
  hevco optimize --checkpoint ck; hevco optimize --resume ck

Each command has its own results folder (results/, results-sweep/, results-pareto/); hevco marks the
folders it writes with a .hevco-results file and never deletes or replaces a file it did not write.

Exit status: 0 success, 1 no feasible design found, 2 usage or input error, 130 interrupted,
141 standard output closed early (`| head`).")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate one design over a drive cycle and print its summary.
    #[command(after_help = "\
Examples:
  hevco simulate
  hevco simulate --cycle udds --json          a built-in cycle (hevco cycles lists them) or a CSV file
  hevco simulate --engine-map ../shared/data/maps/engine_si41.toml --motor-map ../shared/data/maps/motor_ac75.toml")]
    Simulate(SimulateArgs),
    /// Run the nested co-design (sizes outside, energy-management control inside) and write a results folder.
    #[command(after_help = "\
Examples:
  hevco optimize
  hevco optimize --seed 7 -j 2 --out results-seed7
  hevco optimize --config study.toml --outer-evaluations 400 --inner-evaluations 60 --json")]
    Optimize(OptimizeArgs),
    /// Evaluate a full grid of sizes, each with its own τ search, and write a CSV and contour plots.
    #[command(after_help = "\
Examples:
  hevco sweep --ice-kw 30:120:10 --batt-kwh 3:20:1 --em-kw 50:120:10     results in results-sweep/
  hevco sweep --ice-kw 30:60:5 --batt-kwh 3:6:0.5 --em-kw 50 --out sweep-small")]
    Sweep(SweepArgs),
    /// Trace the cost–fuel Pareto front (ε-constraint runs of the co-design) and mark the paper's optimum.
    #[command(after_help = "\
Examples:
  hevco pareto                                results in results-pareto/
  hevco pareto --points 8 --out front --config study.toml")]
    Pareto(ParetoArgs),
    /// Tune the controller of one design (the inner loop alone): the control vector, its fuel and
    /// constraints, and how far it is from dynamic programming on the same design.
    #[command(after_help = "\
Examples:
  hevco tune --ice-kw 60 --batt-kwh 15 --em-kw 70
  hevco tune --ice-kw 60 --batt-kwh 15 --em-kw 70 --cycle udds --json")]
    Tune(tune::TuneArgs),
    /// List the built-in drive cycles (`--cycle NAME`): duration, distance, maximum speed, source.
    Cycles,
}

#[derive(Debug, Args)]
struct CommonArgs {
    /// Configuration file (TOML): vehicle, EMS, prices, bounds, optimizer settings.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Drive cycle: a built-in one (nedc, udds, hwfet, us06, ftp75, wltc3b; any case; `hevco cycles`)
    /// or a CSV file. `optimize`, `sweep` and `pareto` take several (`--cycle nedc@0.6 --cycle udds@0.4`:
    /// `@` gives the share of distance) and also read `[[cycles]]` from the config; the command line wins.
    #[arg(long, value_name = "NAME|FILE[@WEIGHT]")]
    cycle: Vec<String>,
    /// Formulation of the problem (overrides the config's `[ems] formulation`): `paper` (default:
    /// regeneration limited by the motor and the cell's V_max only, the charging C-rate of eq. 23
    /// measured and penalised, engine charging by an SoC hysteresis) or `bms` (a battery management
    /// system clamps charging at −3 C; proportional SoC feedback).
    #[arg(long, value_parser = ["paper", "bms"])]
    formulation: Option<String>,
    /// Engine fuel map (hevco TOML, or ADVISOR-derived reference TOML).
    #[arg(long, value_name = "FILE")]
    engine_map: Option<PathBuf>,
    /// Motor efficiency map (hevco TOML, or ADVISOR-derived reference TOML).
    #[arg(long, value_name = "FILE")]
    motor_map: Option<PathBuf>,
    /// Battery cell tables (CSV: a first-order Thevenin table, or ADVISOR's Rint table, as the shared
    /// reference files are); they replace the `[battery]` tables.
    #[arg(long, value_name = "FILE.csv")]
    battery_map: Option<PathBuf>,
}

impl CommonArgs {
    /// The configuration file (or the defaults) with `--formulation` applied.
    fn load_config(&self) -> Result<Config> {
        let mut config = inputs::config(self.config.as_deref())?;
        if let Some(f) = &self.formulation {
            config.ems.formulation = f.parse()?;
        }
        let cfg = self.config.as_deref();
        if let Some(path) = inputs::map_path(self.battery_map.as_deref(), config.maps.battery.as_deref(), cfg)
        {
            let text = inputs::read_text(&path, "battery map")?;
            config.battery =
                hevco_sim::maps::battery_from_csv(&text, &path.display().to_string(), &config.battery)?;
            config.maps.battery = Some(path.display().to_string());
            if self.battery_map.is_some() {
                config
                    .validate()
                    .map_err(|e| anyhow::anyhow!("{e} (from --battery-map)"))?;
            }
        }
        Ok(config)
    }

    /// The engine and motor map files: the flags, else the config's `[maps]`, else none (defaults).
    fn map_paths(&self, config: &Config) -> (Option<PathBuf>, Option<PathBuf>) {
        let cfg = self.config.as_deref();
        (
            inputs::map_path(self.engine_map.as_deref(), config.maps.engine.as_deref(), cfg),
            inputs::map_path(self.motor_map.as_deref(), config.maps.motor.as_deref(), cfg),
        )
    }
}

#[derive(Debug, Args)]
struct RunArgs {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(short = 'j', long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
    /// Results folder (default: results for optimize, results-sweep for sweep, results-pareto for
    /// pareto). A folder hevco did not write (no .hevco-results in it) must be empty, or --force.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write into an existing folder hevco did not write (or another command's results): hevco adds
    /// its files one by one and still never deletes or replaces a file it did not write.
    #[arg(long)]
    force: bool,
}

impl RunArgs {
    /// Starts the results folder of `spec`: --out, or the command's own default.
    fn staging(&self, spec: &'static results::Spec) -> Result<results::Staging> {
        let default = match spec.command {
            "optimize" => "results".to_string(),
            other => format!("results-{other}"),
        };
        let out = self.out.clone().unwrap_or_else(|| PathBuf::from(default));
        results::Staging::new(&out, spec, self.force)
    }
}

/// The files of `hevco optimize`'s results folder.
const OPTIMIZE: results::Spec = results::Spec {
    command: "optimize",
    files: &[
        "config.toml",
        "result.json",
        "tables.md",
        "convergence.csv",
        "inner_convergence.csv",
        "history.csv",
        "trace_before.csv",
        "trace_after.csv",
        "figure10_power_soc_crate.svg",
        "figure11_fuel_cost.svg",
        "convergence.svg",
        "report.html",
    ],
};

#[derive(Debug, Args)]
struct OptimizeArgs {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    run: RunArgs,
    /// RNG seed (default: the config's, 1).
    #[arg(long)]
    seed: Option<u64>,
    /// Outer (sizing) evaluation budget.
    #[arg(long)]
    outer_evaluations: Option<usize>,
    /// Inner (control) evaluation budget per design.
    #[arg(long)]
    inner_evaluations: Option<usize>,
    /// Print result.json on stdout.
    #[arg(long)]
    json: bool,
    /// Save the whole study state into DIR/state.json after every outer iteration (atomically).
    #[arg(long, value_name = "DIR")]
    checkpoint: Option<PathBuf>,
    /// Continue the study saved in DIR by --checkpoint (and keep checkpointing there). The configuration
    /// comes from the checkpoint; pass the same --cycle and maps as the first run.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["config", "formulation", "seed", "outer_evaluations", "inner_evaluations"])]
    resume: Option<PathBuf>,
}

/// Exit status of a run that completed.
enum Outcome {
    Ok,
    NoFeasible,
    Interrupted,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Optimize(a) => run_optimize(a),
        Command::Sweep(a) => run_sweep(a),
        Command::Pareto(a) => run_pareto(a),
        Command::Tune(a) => tune::run_tune(a),
        Command::Cycles => cycles::run().map(|()| Outcome::Ok),
    };
    match result {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::NoFeasible) => ExitCode::from(1),
        Ok(Outcome::Interrupted) => ExitCode::from(130),
        // A closed stdout (`| head`) is the reader's choice, not an error: no message.
        Err(e) if e.chain().any(|c| c.is::<output::BrokenPipe>()) => {
            ExitCode::from(output::BROKEN_PIPE_STATUS)
        }
        Err(e) => {
            // One line: the chain of contexts, outermost first.
            let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            output::eprint(&format!("error: {}\n", msg.join(": ")));
            ExitCode::from(2)
        }
    }
}

/// Applies the command-line overrides of the seed and budgets, then validates the configuration.
fn apply_overrides(
    config: &mut Config,
    seed: Option<u64>,
    outer_evaluations: Option<usize>,
    inner_evaluations: Option<usize>,
) -> Result<()> {
    if let Some(seed) = seed {
        config.seed = seed;
    }
    if let Some(n) = outer_evaluations {
        config.outer.max_evaluations = n;
    }
    if let Some(n) = inner_evaluations {
        // τ alone: `[inner] max_evaluations`; a vector: candidates per searched parameter.
        config.inner.max_evaluations = n;
        let searched = config.control.tune.len().saturating_sub(1).max(1);
        config.control.evaluations_per_parameter = n.div_ceil(searched).max(1);
    }
    config
        .validate()
        .map_err(|e| anyhow::anyhow!("{e} (from the command-line flags)"))
}

/// Reads the cycles and maps named on the command line (or the config's `[[cycles]]` and `[maps]`)
/// and sets up the study with `config`; also returns `config` as it goes into the results folder
/// (the cycles and maps used, as absolute paths: [`inputs::config_for_results`]).
fn build_study(common: &CommonArgs, config: &Config) -> Result<(Study, Config)> {
    let specs = inputs::cycle_specs(&common.cycle, config, common.config.as_deref())?;
    let cycles = specs
        .iter()
        .map(|(spec, weight)| Ok((inputs::cycle(spec)?, *weight)))
        .collect::<Result<Vec<_>>>()?;
    let (engine_path, motor_path) = common.map_paths(config);
    let engine = inputs::engine_map(engine_path.as_deref())?;
    let motor = inputs::motor_map(motor_path.as_deref())?;
    let recorded = inputs::config_for_results(config, &specs, engine_path.as_deref(), motor_path.as_deref());
    Ok((
        Study::with_cycles(config.clone(), engine, motor, cycles)?,
        recorded,
    ))
}

fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            anyhow::bail!("-j/--threads: got 0; allowed: at least 1 thread");
        }
        b = b.num_threads(n);
    }
    b.build().context("cannot start the worker threads")
}

fn progress_bar(quiet: bool, len: usize, what: &str) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{what} {{bar:40}} {{pos}}/{{len}} {{msg}} [{{elapsed}}<{{eta}}]"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    // If a handler is already installed (tests calling twice), keep going without one.
    let _ = ctrlc::set_handler(move || f.store(true, Ordering::SeqCst));
    flag
}

const STATE_FILE: &str = "state.json";

fn read_checkpoint(dir: &Path) -> Result<StudyState> {
    let path = dir.join(STATE_FILE);
    let text = inputs::read_text(&path, "checkpoint")?;
    serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}, line {}: not a hevco checkpoint ({e}); allowed: a state.json written by `hevco optimize --checkpoint`",
            path.display(),
            e.line()
        )
    })
}

fn run_optimize(a: OptimizeArgs) -> Result<Outcome> {
    let resumed = match &a.resume {
        Some(dir) => Some(read_checkpoint(dir)?),
        None => None,
    };
    let mut config = match &resumed {
        Some(state) => state.config.clone(),
        None => a.common.load_config()?,
    };
    apply_overrides(&mut config, a.seed, a.outer_evaluations, a.inner_evaluations)?;
    let (study, recorded) = build_study(&a.common, &config)?;
    let staging = a.run.staging(&OPTIMIZE)?;
    let checkpoint_dir = a.checkpoint.clone().or_else(|| a.resume.clone());
    if let Some(dir) = &checkpoint_dir {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("{}: cannot create the checkpoint folder", dir.display()))?;
        }
        // A fresh run replaces a state.json only if it is a hevco checkpoint.
        let state_file = dir.join(STATE_FILE);
        if a.resume.is_none() && std::fs::metadata(&state_file).is_ok_and(|m| m.is_file()) {
            read_checkpoint(dir).context("--checkpoint: hevco replaces only a state.json it wrote")?;
        }
    }
    let mut state = match resumed {
        Some(state) => {
            study.check_state(&state)?;
            state
        }
        None => study.start()?,
    };
    let pool = thread_pool(a.run.threads)?;
    let stop = interrupt_flag();
    let bar = progress_bar(a.run.quiet, config.outer.max_evaluations, "co-design");
    bar.set_position(state.history.len() as u64);
    let mut interrupted = false;
    pool.install(|| -> Result<()> {
        while !study.is_done(&state) {
            let p = study.step(&mut state)?;
            if let Some(dir) = &checkpoint_dir {
                output::write_file(&dir.join(STATE_FILE), &serde_json::to_vec(&state)?)?;
            }
            bar.set_position(p.evaluations as u64);
            if let Some(b) = p.best {
                bar.set_message(format!(
                    "best {:.0} ({:.1} kW, {:.2} kWh, {:.1} kW)",
                    p.best_objective, b.ice_kw, b.batt_kwh, b.em_kw
                ));
            }
            if stop.load(Ordering::SeqCst) && !study.is_done(&state) {
                interrupted = true;
                break;
            }
        }
        Ok(())
    })?;
    let result = pool.install(|| study.finish(&state, interrupted))?;
    bar.finish_and_clear();
    write_study(&staging, &study, &recorded, &result)?;
    let dir = staging.commit()?;
    let tables = study_tables(&study, &result, &config.bounds)?;
    if a.json {
        output::print(&format!(
            "{}\n",
            serde_json::to_string_pretty(&result_json(&result)?)?
        ))?;
    } else {
        output::print(&format!("{tables}\nresults written to {}/\n", dir.display()))?;
    }
    if result.interrupted {
        output::eprint("interrupted: the results folder holds the best design found so far\n");
        return Ok(Outcome::Interrupted);
    }
    if !result.feasible_found {
        output::eprint(
            "no feasible design found: every design evaluated breaks at least one constraint (see tables.md)\n",
        );
        return Ok(Outcome::NoFeasible);
    }
    Ok(Outcome::Ok)
}

/// tables.md: the paper's tables, and for ECMS the equivalence factor of the before and after designs
/// (one more run of each: the study keeps no controller output).
fn study_tables(study: &Study, result: &StudyResult, bounds: &hevco::config::Bounds) -> Result<String> {
    let mut tables = report::tables_markdown(result, bounds);
    if result.controller.strategy == hevco_sim::control::Strategy::Ecms {
        let s_of = |p: &DesignPoint| -> Result<String> {
            let run = hevco::simulate::simulate_design(study, p, false)?;
            Ok(run
                .report
                .run
                .controller
                .ecms_s
                .map_or("—".into(), |s| format!("{s:.4}")))
        };
        let line = format!(
            "ECMS equivalence factor s (primary cycle): before {}, after {}.\n\n",
            s_of(&result.before.design)?,
            s_of(&result.after.design)?
        );
        if let Some(at) = tables.find("## Table 4") {
            tables.insert_str(at, &line);
        }
    }
    Ok(tables)
}

/// result.json: the study result without the bulky history (which goes to history.csv).
fn result_json(result: &StudyResult) -> Result<serde_json::Value> {
    let mut v = serde_json::to_value(result)?;
    if let Some(obj) = v.as_object_mut() {
        obj.remove("history");
    }
    Ok(v)
}

fn write_study(
    staging: &results::Staging,
    study: &Study,
    config: &Config,
    result: &StudyResult,
) -> Result<()> {
    staging.write("config.toml", config.to_toml_string().as_bytes())?;
    staging.write(
        "result.json",
        serde_json::to_string_pretty(&result_json(result)?)?.as_bytes(),
    )?;
    let tables = study_tables(study, result, &config.bounds)?;
    staging.write("tables.md", tables.as_bytes())?;
    staging.write("convergence.csv", report::convergence_csv(result).as_bytes())?;
    staging.write(
        "inner_convergence.csv",
        report::inner_convergence_csv(result).as_bytes(),
    )?;
    staging.write("history.csv", report::history_csv(result).as_bytes())?;
    let trace_of = |p: &DesignPoint| -> Result<hevco_sim::sim::Trace> {
        let (_, r) = study.simulate(p, true)?;
        r.trace.context("the trace was not recorded")
    };
    let before = trace_of(&result.before.design)?;
    let after = trace_of(&result.after.design)?;
    for (name, trace) in [("trace_before.csv", &before), ("trace_after.csv", &after)] {
        let mut buf = Vec::new();
        trace.write_csv(&mut buf).context("formatting a trace")?;
        staging.write(name, &buf)?;
    }
    figures::write_study_figures(staging, config, result, &before, &after, &tables)
}
