//! The inputs of `Study(...)`, read in the CLI's order (config, overrides, maps, cycles) into the
//! [`Portable`] form a study is built from: the map files the arguments name, else those of the
//! config's `[maps]` (relative to the config file), and `battery_map` as `--battery-map`.

use std::path::Path;

use hevco::config::Overrides;

use crate::inputs::{self, ConfigSource, CycleArg, Portable, PortableCycle};
use crate::value_error;
use pyo3::PyResult;

/// The arguments of `Study(...)` (the CLI's flags).
pub(crate) struct StudyArgs {
    pub(crate) config_path: Option<String>,
    pub(crate) config_text: Option<String>,
    pub(crate) config_source: Option<String>,
    pub(crate) config_json: Option<String>,
    pub(crate) cycles: Vec<CycleArg>,
    pub(crate) engine_map: Option<String>,
    pub(crate) motor_map: Option<String>,
    pub(crate) battery_map: Option<String>,
    pub(crate) seed: Option<u64>,
    pub(crate) outer_evaluations: Option<usize>,
    pub(crate) inner_evaluations: Option<usize>,
    pub(crate) outer_n_ants: Option<usize>,
    /// `simulate` reads the maps before its cycles (and refuses weights), as `hevco simulate`.
    pub(crate) for_simulate: bool,
}

/// Reads and checks every input of `args` (see the module docs), with the notes to show the user
/// (cycle columns ignored).
pub(crate) fn portable(args: StudyArgs) -> PyResult<(Portable, Vec<String>)> {
    let config_path = args.config_path;
    let source = match (&config_path, args.config_text, args.config_json) {
        (Some(p), None, None) => ConfigSource::Path(p.clone()),
        (None, Some(text), None) => ConfigSource::Text {
            text,
            source: args
                .config_source
                .unwrap_or_else(|| "configuration string".to_string()),
        },
        (None, None, Some(json)) => ConfigSource::Json(json),
        (None, None, None) => ConfigSource::Default,
        _ => return Err(value_error("config: give one of a path, TOML text or a dict")),
    };
    let mut config = inputs::config(&source).map_err(value_error)?;
    let overrides = Overrides {
        seed: args.seed,
        outer_evaluations: args.outer_evaluations,
        inner_evaluations: args.inner_evaluations,
        outer_n_ants: args.outer_n_ants,
    };
    overrides.apply(&mut config);
    if !overrides.is_empty() {
        config
            .validate()
            .map_err(|e| value_error(format!("{e} (from the keyword arguments)")))?;
    }
    // The map files: the arguments, else the config's `[maps]` (relative to the config file).
    let from_config = |key: &Option<String>| {
        key.as_ref().map(|k| {
            let dir = config_path.as_deref().map(Path::new).and_then(Path::parent);
            hevco::config::MapsConfig::resolve(k, dir).display().to_string()
        })
    };
    let engine_map = args.engine_map.or_else(|| from_config(&config.maps.engine));
    let motor_map = args.motor_map.or_else(|| from_config(&config.maps.motor));
    let battery_given = args.battery_map.is_some();
    if let Some(path) = args.battery_map.or_else(|| from_config(&config.maps.battery)) {
        let text = inputs::read_text(Path::new(&path), "battery map").map_err(value_error)?;
        config.battery = hevco_sim::maps::battery_from_csv(&text, &path, &config.battery)
            .map_err(|e| value_error(e.to_string()))?;
        config.maps.battery = Some(path);
        if battery_given {
            config
                .validate()
                .map_err(|e| value_error(format!("{e} (from battery_map)")))?;
        }
    }
    let maps = || -> PyResult<_> {
        let engine_text = inputs::map_text(engine_map.as_deref(), "engine map").map_err(value_error)?;
        inputs::engine_map(engine_text.as_ref()).map_err(value_error)?;
        let motor_text = inputs::map_text(motor_map.as_deref(), "motor map").map_err(value_error)?;
        inputs::motor_map(motor_text.as_ref()).map_err(value_error)?;
        Ok((engine_text, motor_text))
    };
    // The CLI's order: `simulate` reads the maps, then its cycles; studies the cycles first.
    let mut notes = Vec::new();
    let (cycles, (engine_text, motor_text)) = if args.for_simulate {
        let maps = maps()?;
        let cycles = inputs::simulate_cycles(args.cycles, &config, config_path.as_deref(), &mut notes)
            .map_err(value_error)?;
        (cycles, maps)
    } else {
        let cycles =
            inputs::cycles(args.cycles, &config, config_path.as_deref(), &mut notes).map_err(value_error)?;
        (cycles, maps()?)
    };
    let portable = Portable {
        config,
        cycles: cycles.iter().map(|(c, w)| PortableCycle::new(c, *w)).collect(),
        engine_map: engine_text,
        motor_map: motor_text,
    };
    Ok((portable, notes))
}
