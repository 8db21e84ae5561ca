//! The inputs of a study, read exactly as the `hevco` CLI reads them (same one-line messages), and
//! kept in a portable form (config as JSON, cycle as samples, map files as text) so that a study can
//! be rebuilt bit-identically in another process or on another machine (Ray workers).

use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use hevco::config::Config;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::engine::EngineMap;
use hevco_sim::maps;
use hevco_sim::motor::MotorMap;

/// Where the configuration comes from.
pub enum ConfigSource {
    /// The paper's defaults.
    Default,
    /// A TOML file.
    Path(String),
    /// TOML text; `source` names it in messages.
    Text { text: String, source: String },
    /// A JSON object of the same shape as the TOML file (a Python dict).
    Json(String),
}

/// One drive cycle of a study, as given from Python.
#[derive(Debug, Clone, pyo3::FromPyObject)]
pub enum CycleArg {
    /// Samples: name, time s, speed m/s, grade (fraction), weight.
    Samples(String, Vec<f64>, Vec<f64>, Vec<f64>, f64),
    /// Named columns (a dict or DataFrame; the names and units of a CSV file, `None` for a column that
    /// is not numbers): name, columns, weight.
    Columns(String, Vec<(String, Option<Vec<f64>>)>, f64),
    /// A built-in cycle's name or the path of a CSV file, with a weight (`None`: `SPEC@WEIGHT` or 1).
    Spec(String, Option<f64>),
}

/// A cycle of a portable study: its samples and weight (as given, normalised by the study).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PortableCycle {
    /// Name.
    pub name: String,
    /// Times, s.
    pub time_s: Vec<f64>,
    /// Speeds, m/s.
    pub speed_mps: Vec<f64>,
    /// Grades (fraction).
    pub grade: Vec<f64>,
    /// Weight.
    pub weight: f64,
}

impl PortableCycle {
    /// From a loaded cycle.
    pub fn new(cycle: &DriveCycle, weight: f64) -> Self {
        Self {
            name: cycle.name.clone(),
            time_s: cycle.time_s().to_vec(),
            speed_mps: cycle.speed_mps().to_vec(),
            grade: cycle.grade().to_vec(),
            weight,
        }
    }

    /// The cycle again (bit-identical samples).
    pub fn cycle(&self) -> Result<DriveCycle, String> {
        DriveCycle::new(
            &self.name,
            self.time_s.clone(),
            self.speed_mps.clone(),
            self.grade.clone(),
        )
        .map_err(|e| e.to_string())
    }
}

/// A map file: its text and the name it goes by in messages.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapText {
    /// The file's text.
    pub text: String,
    /// The file's path as given.
    pub source: String,
}

/// Everything a study is built from, in a form that travels (JSON) and rebuilds the same study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Portable {
    /// The effective configuration.
    pub config: Config,
    /// The cycles and their weights (the first is the primary one).
    pub cycles: Vec<PortableCycle>,
    /// Engine map file, `None` = the default map.
    pub engine_map: Option<MapText>,
    /// Motor map file, `None` = the default map.
    pub motor_map: Option<MapText>,
}

/// Reads a whole text file; the error names the path (as the CLI's).
pub fn read_text(path: &Path, what: &str) -> Result<String, String> {
    let bytes =
        std::fs::read(path).map_err(|e| format!("{}: cannot read the {what}: {e}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{}: the {what} is not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// The configuration (validated).
pub fn config(source: &ConfigSource) -> Result<Config, String> {
    match source {
        ConfigSource::Default => Ok(Config::default()),
        ConfigSource::Path(p) => {
            let path = Path::new(p);
            let text = read_text(path, "configuration file")?;
            Config::from_toml_str(&text, &path.display().to_string()).map_err(|e| e.to_string())
        }
        ConfigSource::Text { text, source } => Config::from_toml_str(text, source).map_err(|e| e.to_string()),
        ConfigSource::Json(json) => {
            let source = "configuration dict";
            let value: serde_json::Value =
                serde_json::from_str(json).map_err(|e| format!("{source}: not a JSON object ({e})"))?;
            let table = toml::Value::try_from(value).map_err(|e| {
                format!("{source}: cannot be written as TOML ({e}); allowed: nested dicts of numbers, strings, booleans and lists")
            })?;
            let text = toml::to_string(&table).map_err(|e| {
                format!("{source}: cannot be written as TOML ({e}); allowed: a dict whose keys are the sections of the configuration file")
            })?;
            Config::from_toml_str(&text, source).map_err(|e| e.to_string())
        }
    }
}

/// One cycle: a built-in one by name (`hevco_sim::cycles`, any case) or the path of a CSV file (the
/// CLI's `--cycle` value); the reader's notes (columns ignored) are added to `notes`.
pub fn cycle_spec(spec: &str, notes: &mut Vec<String>) -> Result<DriveCycle, String> {
    if let Some(cycle) = hevco_sim::cycles::builtin(spec) {
        return Ok(cycle);
    }
    let names = hevco_sim::cycles::names();
    if spec.trim().is_empty() {
        return Err(format!(
            "cycle: got an empty value; allowed: a built-in cycle ({names}) or the path of a CSV file"
        ));
    }
    let path = Path::new(spec);
    if !path.exists() {
        return Err(format!("{spec}: no such built-in cycle or cycle file; allowed: a built-in cycle ({names}; see `hevco cycles`) or the path of a CSV file (time_s, speed_mps or speed_kmh, optional grade_pct)"));
    }
    let text = read_text(path, "cycle file")?;
    let read = DriveCycle::read_csv(text.as_bytes(), spec).map_err(|e| e.to_string())?;
    notes.extend(read.notes);
    Ok(read.cycle)
}

fn cycle_arg(arg: CycleArg, notes: &mut Vec<String>) -> Result<(DriveCycle, f64), String> {
    match arg {
        CycleArg::Samples(name, time_s, speed_mps, grade, weight) => {
            let cycle = DriveCycle::new(&name, time_s, speed_mps, grade).map_err(|e| e.to_string())?;
            Ok((cycle, weight))
        }
        CycleArg::Columns(name, columns, weight) => {
            let read = DriveCycle::from_columns(&name, &columns).map_err(|e| e.to_string())?;
            notes.extend(read.notes);
            Ok((read.cycle, weight))
        }
        CycleArg::Spec(spec, Some(weight)) => Ok((cycle_spec(&spec, notes)?, weight)),
        CycleArg::Spec(spec, None) => {
            let (path, weight) =
                hevco::config::args::split_cycle_weight(&spec).map_err(|e| format!("cycle {spec}: {e}"))?;
            let weight = weight.unwrap_or(1.0);
            Ok((cycle_spec(path, notes)?, weight))
        }
    }
}

/// The cycles of a study, as the CLI chooses them: the given ones if any, else the configuration's
/// `[[cycles]]` (paths relative to the configuration file), else the NEDC; a mix's weights sum to 1 or
/// are all omitted (as the CLI's `--cycle`). The readers' notes are added to `notes`.
pub fn cycles(
    args: Vec<CycleArg>,
    config: &Config,
    config_path: Option<&str>,
    notes: &mut Vec<String>,
) -> Result<Vec<(DriveCycle, f64)>, String> {
    if !args.is_empty() {
        let labels: Vec<String> = args
            .iter()
            .map(|arg| match arg {
                CycleArg::Spec(spec, _) => spec
                    .rsplit_once('@')
                    .map_or(spec.as_str(), |(s, _)| s)
                    .to_string(),
                CycleArg::Samples(name, ..) | CycleArg::Columns(name, ..) => name.clone(),
            })
            .collect();
        let cycles = args
            .into_iter()
            .map(|arg| cycle_arg(arg, notes))
            .collect::<Result<Vec<_>, _>>()?;
        let weights: Vec<(&str, f64)> = labels
            .iter()
            .zip(&cycles)
            .map(|(l, (_, w))| (l.as_str(), *w))
            .collect();
        hevco::config::args::check_mix_weights("cycle", &weights).map_err(|e| e.to_string())?;
        return Ok(cycles);
    }
    if config.cycles.is_empty() {
        return Ok(vec![(DriveCycle::nedc(), 1.0)]);
    }
    config
        .cycle_specs(config_path.map(Path::new).and_then(Path::parent))
        .into_iter()
        .map(|(spec, weight)| Ok((cycle_spec(&spec, notes)?, weight)))
        .collect()
}

/// The cycles of `simulate`: the given ones (one result each; a weight is refused: weights are for
/// studies), else the configuration's `[[cycles]]` (their weights give the weighted fuel), else the NEDC.
pub fn simulate_cycles(
    args: Vec<CycleArg>,
    config: &Config,
    config_path: Option<&str>,
    notes: &mut Vec<String>,
) -> Result<Vec<(DriveCycle, f64)>, String> {
    for arg in &args {
        let weighted = match arg {
            CycleArg::Spec(spec, Some(w)) => Some((spec.clone(), w.to_string())),
            CycleArg::Spec(spec, None) => spec
                .rsplit_once('@')
                .filter(|_| !Path::new(spec).exists())
                .map(|(name, w)| (name.to_string(), w.to_string())),
            CycleArg::Samples(..) | CycleArg::Columns(..) => None,
        };
        if let Some((name, w)) = weighted {
            return Err(format!(
                "cycle {name}@{w}: a weight (`@{w}`) is for studies (optimize, sweep, pareto), which weight a mix of cycles by distance; allowed for simulate: cycle {name} (each cycle gives one result)"
            ));
        }
    }
    cycles(args, config, config_path, notes)
}

/// Reads a map file into text (or `None` for the default map).
pub fn map_text(path: Option<&str>, what: &str) -> Result<Option<MapText>, String> {
    path.map(|p| {
        let path = Path::new(p);
        Ok(MapText {
            text: read_text(path, what)?,
            source: path.display().to_string(),
        })
    })
    .transpose()
}

/// The engine map: the default, or parsed from the file's text.
pub fn engine_map(text: Option<&MapText>) -> Result<Arc<EngineMap>, String> {
    match text {
        None => Ok(maps::default_engine_map()),
        Some(t) => maps::engine_map_from_toml(&t.text, &t.source)
            .map(Arc::new)
            .map_err(|e| e.to_string()),
    }
}

/// The motor map: the default, or parsed from the file's text.
pub fn motor_map(text: Option<&MapText>) -> Result<Arc<MotorMap>, String> {
    match text {
        None => Ok(maps::default_motor_map()),
        Some(t) => maps::motor_map_from_toml(&t.text, &t.source)
            .map(Arc::new)
            .map_err(|e| e.to_string()),
    }
}
