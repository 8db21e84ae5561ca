//! Reading the user's files: configuration, drive cycle and maps, with errors that name the file.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};

use hevco::config::Config;
use hevco_sim::cycle::DriveCycle;
use hevco_sim::cycles;
use hevco_sim::engine::EngineMap;
use hevco_sim::maps;
use hevco_sim::motor::MotorMap;

/// Reads a whole text file; the error names the path.
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("{}: cannot read the {what}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| {
        anyhow::anyhow!(
            "{}: the {what} is not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// The configuration: defaults, or the file.
pub fn config(path: Option<&Path>) -> Result<Config> {
    match path {
        None => Ok(Config::default()),
        Some(p) => {
            let text = read_text(p, "configuration file")?;
            Ok(Config::from_toml_str(&text, &p.display().to_string())?)
        }
    }
}

/// A built-in cycle by name (`hevco cycles`; case, `-` and `_` ignored) or a CSV file. A name that is
/// built in wins over a file of the same name.
pub fn cycle(spec: &str) -> Result<DriveCycle> {
    if let Some(cycle) = cycles::builtin(spec) {
        return Ok(cycle);
    }
    let names = cycles::names();
    if spec.trim().is_empty() {
        anyhow::bail!(
            "--cycle: got an empty value; allowed: a built-in cycle ({names}) or the path of a CSV file"
        );
    }
    let path = Path::new(spec);
    if !path.exists() {
        anyhow::bail!("{spec}: no such built-in cycle or cycle file; allowed: a built-in cycle ({names}; see `hevco cycles`) or the path of a CSV file (time_s, speed_mps or speed_kmh, optional grade_pct)");
    }
    let text = read_text(path, "cycle file")?;
    let read = DriveCycle::read_csv(text.as_bytes(), spec)?;
    for note in &read.notes {
        crate::output::eprint(&format!("{note}\n"));
    }
    Ok(read.cycle)
}

/// The cycles of a study as (spec, weight): `--cycle` specs (`SPEC[@WEIGHT]`) if any, else the
/// configuration's `[[cycles]]` (paths relative to the configuration file), else the NEDC.
pub fn cycle_specs(
    specs: &[String],
    config: &Config,
    config_path: Option<&Path>,
) -> Result<Vec<(String, f64)>> {
    if !specs.is_empty() {
        let weighted = specs
            .iter()
            .map(|spec| {
                let (path, weight) = hevco::config::args::split_cycle_weight(spec)
                    .map_err(|e| anyhow::anyhow!("--cycle {spec}: {e}"))?;
                if !cycles::is_builtin(path) && !Path::new(path).exists() {
                    cycle(path)?; // the unknown name's message comes before the weights'
                }
                Ok((path.to_string(), weight.unwrap_or(1.0)))
            })
            .collect::<Result<Vec<_>>>()?;
        let weights: Vec<(&str, f64)> = weighted.iter().map(|(p, w)| (p.as_str(), *w)).collect();
        hevco::config::args::check_mix_weights("--cycle", &weights)?;
        return Ok(weighted);
    }
    if config.cycles.is_empty() {
        return Ok(vec![("nedc".to_string(), 1.0)]);
    }
    Ok(config.cycle_specs(config_path.and_then(Path::parent)))
}

/// Cycles with their weights, as a study takes them.
pub type Cycles = Vec<(DriveCycle, f64)>;

/// The cycles of a study (see [`cycle_specs`]), read.
pub fn cycles(
    specs: &[String],
    config: &Config,
    config_path: Option<&Path>,
) -> Result<Vec<(DriveCycle, f64)>> {
    cycle_specs(specs, config, config_path)?
        .into_iter()
        .map(|(spec, weight)| Ok((cycle(&spec)?, weight)))
        .collect()
}

/// The map file of a study: the flag's, else the configuration's `[maps]` key (relative to the
/// configuration file), else none (the default map).
pub fn map_path(flag: Option<&Path>, key: Option<&str>, config_path: Option<&Path>) -> Option<PathBuf> {
    flag.map(Path::to_path_buf).or_else(|| {
        key.map(|k| {
            if is_technology_name(Path::new(k)) {
                PathBuf::from(k)
            } else {
                hevco::config::MapsConfig::resolve(k, config_path.and_then(Path::parent))
            }
        })
    })
}

/// Makes the cycle files of `config`'s `[[cycles]]` absolute paths (relative ones resolved against the
/// folder of the configuration file `config_path`), as [`anchor_map_paths`] does for maps, so that a
/// checkpoint's configuration names the same files from any folder.
pub fn anchor_cycle_paths(config: &mut Config, config_path: Option<&Path>) {
    let specs = config.cycle_specs(config_path.and_then(Path::parent));
    config.cycles = anchored(&specs);
}

/// The cycles of a study, `specs` (as [`cycle_specs`] gives them: the `--cycle` flags, else the
/// configuration's), as entries with the files by absolute paths: what a checkpoint keeps beside
/// the configuration (`StudyState::cycles`), with the names the results give them, each spec as
/// given (`sub/cycles/hw.csv` for a `[[cycles]] path = "cycles/hw.csv"` of `--config
/// sub/study.toml`; a built-in name as written). With both `--resume` reads the same cycles under
/// the same names from any folder without `--cycle` ([`cycles_named`]).
pub fn anchored(specs: &[(String, f64)]) -> Vec<hevco::config::CycleEntry> {
    specs
        .iter()
        .map(|(spec, weight)| hevco::config::CycleEntry {
            path: if cycles::is_builtin(spec) {
                spec.clone()
            } else {
                std::path::absolute(spec)
                    .unwrap_or_else(|_| PathBuf::from(spec))
                    .display()
                    .to_string()
            },
            weight: *weight,
        })
        .collect()
}

/// The cycles of a checkpoint: those it keeps beside its configuration, else (checkpoints written
/// before) its configuration's `[[cycles]]`, else the NEDC; relative paths, of older checkpoints,
/// from the current folder as then.
pub fn checkpoint_cycle_specs(state: &hevco::study::StudyState) -> Vec<(String, f64)> {
    if !state.cycles.is_empty() {
        return state.cycles.iter().map(|c| (c.path.clone(), c.weight)).collect();
    }
    if state.config.cycles.is_empty() {
        return vec![("nedc".to_string(), 1.0)];
    }
    state.config.cycle_specs(None)
}

/// The cycles of `specs` (as [`cycle_specs`] gives them), a file read from its spec but named by
/// `names` (one per spec: the specs a fresh run read, [`anchored`]); built-in cycles keep their own
/// name, and without one name per spec every cycle is named by its spec.
pub fn cycles_named(specs: &[(String, f64)], names: &[String]) -> Result<Vec<(DriveCycle, f64)>> {
    let named = names.len() == specs.len();
    specs
        .iter()
        .enumerate()
        .map(|(i, (spec, weight))| {
            let mut cycle = cycle(spec)?;
            if named && !cycles::is_builtin(spec) {
                cycle.name.clone_from(&names[i]);
            }
            Ok((cycle, *weight))
        })
        .collect()
}

/// Makes the map files of `config`'s `[maps]` absolute paths, relative ones resolved against the
/// folder of the configuration file `config_path`, so that the configuration finds the same maps
/// wherever it is used next (a checkpoint's, resumed from another folder); see
/// [`anchor_cycle_paths`] for `[[cycles]]` files.
pub fn anchor_map_paths(config: &mut Config, config_path: Option<&Path>) {
    let dir = config_path.and_then(Path::parent);
    let maps = &mut config.maps;
    for key in [&mut maps.engine, &mut maps.motor, &mut maps.battery] {
        if let Some(path) = key
            .as_mut()
            .filter(|p| !is_technology_name(Path::new(p.as_str())))
        {
            let resolved = hevco::config::MapsConfig::resolve(path, dir);
            *path = std::path::absolute(&resolved)
                .unwrap_or(resolved)
                .display()
                .to_string();
        }
    }
}

/// `config` as it goes into a results folder: its cycles and maps those the study used, files as
/// absolute paths, so that `--config results/config.toml` (and `simulate --from`) runs the same study.
pub fn config_for_results(
    config: &Config,
    cycle_specs: &[(String, f64)],
    engine_map: Option<&Path>,
    motor_map: Option<&Path>,
) -> Config {
    let absolute = |p: &Path| {
        if is_technology_name(p) {
            return p.display().to_string();
        }
        std::path::absolute(p)
            .unwrap_or_else(|_| p.to_path_buf())
            .display()
            .to_string()
    };
    let mut out = config.clone();
    out.cycles = cycle_specs
        .iter()
        .map(|(spec, weight)| hevco::config::CycleEntry {
            path: if cycles::is_builtin(spec) {
                spec.clone()
            } else {
                absolute(Path::new(spec))
            },
            weight: *weight,
        })
        .collect();
    out.maps.engine = engine_map.map(absolute);
    out.maps.motor = motor_map.map(absolute);
    out.maps.battery = config.maps.battery.as_deref().map(|p| absolute(Path::new(p)));
    out
}

/// True when `path` is the name of a built-in technology (`atkinson-di`, `pmsm`, `hev-power`, …) and no
/// file of that name exists: `[maps]` and the map flags take either.
pub fn is_technology_name(path: &Path) -> bool {
    let Some(name) = path.to_str() else {
        return false;
    };
    let known = name.parse::<maps::EngineTechnology>().is_ok()
        || name.parse::<maps::MotorTechnology>().is_ok()
        || name.parse::<maps::CellTechnology>().is_ok();
    known && !path.exists()
}

/// The engine map: the default, a built-in technology by name, or a file; with `[maps]
/// engine_efficiency_scale` applied.
pub fn engine_map(path: Option<&Path>, scale: Option<f64>) -> Result<Arc<EngineMap>> {
    let map = match path {
        None => maps::default_engine_map(),
        Some(p) if is_technology_name(p) => p
            .to_str()
            .unwrap_or_default()
            .parse::<maps::EngineTechnology>()?
            .map(),
        Some(p) => {
            let text = read_text(p, "engine map")?;
            Arc::new(maps::engine_map_from_toml(&text, &p.display().to_string())?)
        }
    };
    match scale {
        Some(k) if k != 1.0 => {
            Ok(Arc::new(map.with_efficiency_scale(k).map_err(|e| {
                anyhow::anyhow!("[maps] engine_efficiency_scale: {e}")
            })?))
        }
        _ => Ok(map),
    }
}

/// The motor map: the default, a built-in technology by name, or a file.
pub fn motor_map(path: Option<&Path>) -> Result<Arc<MotorMap>> {
    match path {
        None => Ok(maps::default_motor_map()),
        Some(p) if is_technology_name(p) => Ok(p
            .to_str()
            .unwrap_or_default()
            .parse::<maps::MotorTechnology>()?
            .map()),
        Some(p) => {
            let text = read_text(p, "motor map")?;
            Ok(Arc::new(maps::motor_map_from_toml(
                &text,
                &p.display().to_string(),
            )?))
        }
    }
}
