//! The co-design study from Python: `Study` (built from the same inputs as the CLI), its
//! serialisable `StudyState`, one outer candidate's `Evaluation`, and the one-run `simulate`.
//!
//! The outer loop is exposed as ask/tell so that a driver elsewhere (Python, Ray) can hand each
//! outer candidate — a whole inner τ search, [`hevco::study::Study::evaluate`] — to another process:
//! `start` → (`ask` → `evaluate` each candidate anywhere → `tell`)* → `finish`. Candidate `i` is
//! evaluated with an inner seed derived from the study seed and `i` alone, so the result is that of
//! `hevco optimize` with the same seed, bit for bit, wherever the candidates ran.

use std::time::Instant;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;

use hevco::study::{self as core, DesignPoint, Progress};
use hevco::sweep::{self, GridRange};
use hevco_sim::ems::Mode;
use hevco_sim::sim::Trace;

use crate::inputs::{self, ConfigSource, CycleArg, Portable, PortableCycle};
use crate::pool::thread_pool;
use crate::simulate::in_range;
use crate::value_error;

/// A configured co-design study (config, cycle and maps loaded and validated).
#[pyclass(module = "hevco._hevco", frozen)]
pub struct Study {
    pub(crate) study: core::Study,
    portable: Portable,
}

/// The state of a study's outer loop: the outer ACO_R (archive, RNG, counters), every evaluation so
/// far and the convergence record. Serialise it with `to_json` to checkpoint a run.
#[pyclass(module = "hevco._hevco")]
pub struct StudyState {
    state: core::StudyState,
    /// When the outstanding batch was asked for (its wall time is added to `elapsed_s` on `tell`).
    asked_at: Option<Instant>,
    /// Index of the first candidate of the outstanding batch, and its size.
    pending: Option<(usize, usize)>,
}

/// One evaluated outer candidate: its sizes, the best τ its inner search found, fuel, cost and
/// objective at that τ, and feasibility.
#[pyclass(module = "hevco._hevco", frozen)]
#[derive(Clone)]
pub struct Evaluation {
    pub(crate) inner: core::Evaluation,
}

fn design_dict<'py>(py: Python<'py>, d: &DesignPoint) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("ice_kw", d.ice_kw)?;
    out.set_item("batt_kwh", d.batt_kwh)?;
    out.set_item("em_kw", d.em_kw)?;
    out.set_item("tau_s", d.tau_s)?;
    Ok(out)
}

fn progress_dict<'py>(py: Python<'py>, p: &Progress) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("evaluations", p.evaluations)?;
    out.set_item("budget", p.budget)?;
    out.set_item("best_objective", p.best_objective)?;
    match &p.best {
        Some(b) => out.set_item("best", design_dict(py, b)?)?,
        None => out.set_item("best", py.None())?,
    }
    Ok(out)
}

fn to_json<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| value_error(format!("cannot serialise the result: {e}")))
}

/// Trace columns: the CLI's CSV columns (units in the names, mode by name) and the raw SI arrays.
fn trace_dicts<'py>(py: Python<'py>, t: &Trace) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    // One row per cycle sample, as the CLI's CSV.
    let t = &t.with_first_sample();
    let csv = PyDict::new(py);
    let kw = |v: &[f64]| v.iter().map(|w| w / 1e3).collect::<Vec<f64>>();
    csv.set_item("time_s", t.time_s.clone())?;
    csv.set_item("speed_mps", t.speed_mps.clone())?;
    csv.set_item("pwr_demand_kw", kw(&t.pwr_demand_w))?;
    csv.set_item("pwr_ice_kw", kw(&t.pwr_ice_w))?;
    csv.set_item("pwr_em_kw", kw(&t.pwr_em_w))?;
    csv.set_item("pwr_friction_kw", kw(&t.pwr_friction_w))?;
    csv.set_item("pwr_batt_kw", kw(&t.pwr_batt_w))?;
    csv.set_item("soc_pct", t.soc.iter().map(|s| s * 100.0).collect::<Vec<f64>>())?;
    csv.set_item("c_rate", t.c_rate.clone())?;
    let modes: Vec<&str> = t
        .mode
        .iter()
        .map(|m| Mode::ALL.get(*m as usize).map_or("?", |m| m.name()))
        .collect();
    csv.set_item("mode", modes)?;
    csv.set_item("gear", t.gear.iter().map(|g| u32::from(*g)).collect::<Vec<u32>>())?;
    csv.set_item(
        "spd_ice_rpm",
        t.spd_ice_rad_s
            .iter()
            .map(|w| w * 30.0 / std::f64::consts::PI)
            .collect::<Vec<f64>>(),
    )?;
    csv.set_item("trq_ice_nm", t.trq_ice_nm.clone())?;
    csv.set_item("trq_em_nm", t.trq_em_nm.clone())?;
    csv.set_item("fuel_rate_g_s", t.fuel_rate_g_s.clone())?;

    let si = PyDict::new(py);
    si.set_item("time_s", t.time_s.clone())?;
    si.set_item("speed_mps", t.speed_mps.clone())?;
    si.set_item("pwr_demand_w", t.pwr_demand_w.clone())?;
    si.set_item("pwr_ice_w", t.pwr_ice_w.clone())?;
    si.set_item("pwr_em_w", t.pwr_em_w.clone())?;
    si.set_item("pwr_friction_w", t.pwr_friction_w.clone())?;
    si.set_item("pwr_batt_w", t.pwr_batt_w.clone())?;
    si.set_item("soc", t.soc.clone())?;
    si.set_item("c_rate", t.c_rate.clone())?;
    si.set_item("mode", t.mode.iter().map(|m| u32::from(*m)).collect::<Vec<u32>>())?;
    si.set_item("gear", t.gear.iter().map(|g| u32::from(*g)).collect::<Vec<u32>>())?;
    si.set_item("spd_ice_rad_s", t.spd_ice_rad_s.clone())?;
    si.set_item("trq_ice_nm", t.trq_ice_nm.clone())?;
    si.set_item("trq_em_nm", t.trq_em_nm.clone())?;
    si.set_item("fuel_rate_g_s", t.fuel_rate_g_s.clone())?;
    Ok((csv, si))
}

impl Study {
    fn from_portable_value(portable: Portable) -> PyResult<Self> {
        let cycles = portable
            .cycles
            .iter()
            .map(|c| Ok((c.cycle()?, c.weight)))
            .collect::<Result<Vec<_>, String>>()
            .map_err(value_error)?;
        let engine = inputs::engine_map(portable.engine_map.as_ref()).map_err(value_error)?;
        let motor = inputs::motor_map(portable.motor_map.as_ref()).map_err(value_error)?;
        let study = core::Study::with_cycles(portable.config.clone(), engine, motor, cycles)
            .map_err(|e| value_error(e.to_string()))?;
        Ok(Self { study, portable })
    }

    fn check_pending(state: &StudyState) -> PyResult<()> {
        if state.pending.is_some() {
            return Err(value_error(
                "study state: a batch is outstanding; allowed: tell() its evaluations first",
            ));
        }
        Ok(())
    }
}

#[pymethods]
impl Study {
    /// Loads the inputs in the CLI's order (config, cycle, engine map, motor map), applies the
    /// overrides (as the CLI's flags) and validates.
    #[new]
    #[pyo3(signature = (*, config_path=None, config_text=None, config_source=None, config_json=None,
        cycles=Vec::new(), engine_map=None, motor_map=None, seed=None, outer_evaluations=None,
        inner_evaluations=None, outer_n_ants=None, for_simulate=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        config_path: Option<String>,
        config_text: Option<String>,
        config_source: Option<String>,
        config_json: Option<String>,
        cycles: Vec<CycleArg>,
        engine_map: Option<String>,
        motor_map: Option<String>,
        seed: Option<u64>,
        outer_evaluations: Option<usize>,
        inner_evaluations: Option<usize>,
        outer_n_ants: Option<usize>,
        for_simulate: bool,
    ) -> PyResult<Self> {
        py.allow_threads(|| {
            let source = match (&config_path, config_text, config_json) {
                (Some(p), None, None) => ConfigSource::Path(p.clone()),
                (None, Some(text), None) => ConfigSource::Text {
                    text,
                    source: config_source.unwrap_or_else(|| "configuration string".to_string()),
                },
                (None, None, Some(json)) => ConfigSource::Json(json),
                (None, None, None) => ConfigSource::Default,
                _ => return Err(value_error("config: give one of a path, TOML text or a dict")),
            };
            let mut config = inputs::config(&source).map_err(value_error)?;
            let overridden = seed.is_some()
                || outer_evaluations.is_some()
                || inner_evaluations.is_some()
                || outer_n_ants.is_some();
            if let Some(seed) = seed {
                config.seed = seed;
            }
            if let Some(n) = outer_evaluations {
                config.outer.max_evaluations = n;
            }
            if let Some(n) = inner_evaluations {
                config.inner.max_evaluations = n;
            }
            if let Some(n) = outer_n_ants {
                config.outer.n_ants = n;
            }
            if overridden {
                config
                    .validate()
                    .map_err(|e| value_error(format!("{e} (from the keyword arguments)")))?;
            }
            // The map files: the arguments, else the config's `[maps]` (relative to the config file).
            let from_config = |key: &Option<String>| {
                key.as_ref().map(|k| {
                    let dir = config_path
                        .as_deref()
                        .map(std::path::Path::new)
                        .and_then(std::path::Path::parent);
                    hevco::config::MapsConfig::resolve(k, dir).display().to_string()
                })
            };
            let engine_map = engine_map.or_else(|| from_config(&config.maps.engine));
            let motor_map = motor_map.or_else(|| from_config(&config.maps.motor));
            if let Some(path) = from_config(&config.maps.battery) {
                let text =
                    inputs::read_text(std::path::Path::new(&path), "battery map").map_err(value_error)?;
                config.battery = hevco_sim::maps::battery_from_csv(&text, &path, &config.battery)
                    .map_err(|e| value_error(e.to_string()))?;
            }
            // The CLI's order: `simulate` reads the maps, then its cycles; studies the cycles first.
            let (cycles, engine_text, motor_text) = if for_simulate {
                let engine_text =
                    inputs::map_text(engine_map.as_deref(), "engine map").map_err(value_error)?;
                inputs::engine_map(engine_text.as_ref()).map_err(value_error)?;
                let motor_text = inputs::map_text(motor_map.as_deref(), "motor map").map_err(value_error)?;
                inputs::motor_map(motor_text.as_ref()).map_err(value_error)?;
                let cycles =
                    inputs::simulate_cycles(cycles, &config, config_path.as_deref()).map_err(value_error)?;
                (cycles, engine_text, motor_text)
            } else {
                let cycles = inputs::cycles(cycles, &config, config_path.as_deref()).map_err(value_error)?;
                let engine_text =
                    inputs::map_text(engine_map.as_deref(), "engine map").map_err(value_error)?;
                inputs::engine_map(engine_text.as_ref()).map_err(value_error)?;
                let motor_text = inputs::map_text(motor_map.as_deref(), "motor map").map_err(value_error)?;
                inputs::motor_map(motor_text.as_ref()).map_err(value_error)?;
                (cycles, engine_text, motor_text)
            };
            let portable = Portable {
                config,
                cycles: cycles.iter().map(|(c, w)| PortableCycle::new(c, *w)).collect(),
                engine_map: engine_text,
                motor_map: motor_text,
            };
            Self::from_portable_value(portable)
        })
    }

    /// Rebuilds a study from `portable()` (in another process or on another machine).
    #[staticmethod]
    fn from_portable(py: Python<'_>, text: &str) -> PyResult<Self> {
        let portable: Portable = serde_json::from_str(text)
            .map_err(|e| value_error(format!("not a portable hevco study: {e}")))?;
        py.allow_threads(|| Self::from_portable_value(portable))
    }

    /// The study's inputs (config, cycle samples, map files' text) as JSON.
    fn portable(&self) -> PyResult<String> {
        to_json(&self.portable)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.get_type().getattr("from_portable")?;
        let args = PyTuple::new(py, [slf.get().portable()?])?;
        Ok((ctor, args))
    }

    /// The effective configuration as TOML.
    fn config_toml(&self) -> String {
        self.study.config().to_toml_string()
    }

    /// The effective configuration as JSON.
    fn config_json(&self) -> PyResult<String> {
        to_json(self.study.config())
    }

    /// Cycle and maps this study runs on, as text.
    fn inputs(&self) -> String {
        self.study.inputs_fingerprint()
    }

    /// The study seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.study.config().seed
    }

    /// Outer ants per iteration (the batch size of `ask`).
    #[getter]
    fn outer_n_ants(&self) -> usize {
        self.study.config().outer.n_ants
    }

    /// Outer evaluation budget.
    #[getter]
    fn outer_budget(&self) -> usize {
        self.study.config().outer.max_evaluations
    }

    /// Simulates one design with τ; returns (the `hevco simulate --json` object as JSON text, the trace
    /// columns in CSV units or None, the trace in SI units or None).
    #[pyo3(signature = (ice_kw=None, batt_kwh=None, em_kw=None, tau_s=None, trace=false, ems=None,
        ecms_s=None, dp_soc_points=None, dp_control_points=None))]
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        ice_kw: Option<f64>,
        batt_kwh: Option<f64>,
        em_kw: Option<f64>,
        tau_s: Option<f64>,
        trace: bool,
        ems: Option<&str>,
        ecms_s: Option<f64>,
        dp_soc_points: Option<usize>,
        dp_control_points: Option<usize>,
    ) -> PyResult<(String, Option<Bound<'py, PyDict>>, Option<Bound<'py, PyDict>>)> {
        let mut config = self.study.config().clone();
        let d = crate::simulate::design(ice_kw, batt_kwh, em_kw, &config)?;
        let point = DesignPoint {
            ice_kw: d.ice_kw,
            em_kw: d.em_kw,
            batt_kwh: d.batt_kwh,
            tau_s: in_range("tau_s", tau_s, config.ems.tau_s, 1e-3, 1e5, "s")?,
            control: self.study.initial_control(),
        };
        let before = config.controller;
        crate::simulate::apply_controller_args(
            &mut config,
            tau_s.is_some(),
            ems,
            ecms_s,
            dp_soc_points,
            dp_control_points,
        )?;
        let changed = config.controller != before;
        let (report, recorded) = py.allow_threads(|| -> PyResult<_> {
            let reconfigured;
            let study = if changed {
                reconfigured = self
                    .study
                    .reconfigured(config)
                    .map_err(|e| value_error(e.to_string()))?;
                &reconfigured
            } else {
                &self.study
            };
            let run = hevco::simulate::simulate_design(study, &point, trace)
                .map_err(|e| value_error(e.to_string()))?;
            Ok((to_json(&run.report)?, run.traces.into_iter().next()))
        })?;
        match recorded {
            Some(t) => {
                let (csv, si) = trace_dicts(py, &t)?;
                Ok((report, Some(csv), Some(si)))
            }
            None => Ok((report, None, None)),
        }
    }

    /// A new study state: the outer optimizer seeded from the study seed, nothing evaluated.
    fn start(&self) -> PyResult<StudyState> {
        let state = self.study.start().map_err(|e| value_error(e.to_string()))?;
        Ok(StudyState {
            state,
            asked_at: None,
            pending: None,
        })
    }

    /// Checks that `state` belongs to this study (same configuration, cycle and maps).
    fn check_state(&self, state: &StudyState) -> PyResult<()> {
        self.study
            .check_state(&state.state)
            .map_err(|e| value_error(e.to_string()))
    }

    /// True when the outer search has finished.
    fn is_done(&self, state: &StudyState) -> bool {
        self.study.is_done(&state.state)
    }

    /// The next batch of outer candidates: (index of the first, list of [ice_kw, batt_kwh, em_kw]).
    /// Empty when the study is done. Asking again before `tell` returns the same batch.
    fn ask(&self, state: &mut StudyState) -> (usize, Vec<Vec<f64>>) {
        let first = state.state.history.len();
        if self.study.is_done(&state.state) {
            return (first, Vec::new());
        }
        let ants = state.state.outer.ask();
        if state.pending.is_none() {
            state.asked_at = Some(Instant::now());
        }
        state.pending = Some((first, ants.len()));
        (first, ants)
    }

    /// Evaluates outer candidate number `index` at sizes `x` = [ice_kw, batt_kwh, em_kw]: its
    /// whole inner τ search, seeded from the study seed and the sizes. Deterministic.
    fn evaluate(&self, py: Python<'_>, index: usize, x: [f64; 3]) -> Evaluation {
        let inner = py.allow_threads(|| self.study.evaluate(index, &x));
        Evaluation { inner }
    }

    /// Evaluates candidates `first_index`, `first_index + 1`, … at `xs`, on `threads` threads
    /// (default: all cores; 1 = sequential, e.g. in a Ray task that holds one CPU). Same numbers
    /// whatever the thread count.
    #[pyo3(signature = (first_index, xs, threads=None))]
    fn evaluate_batch(
        &self,
        py: Python<'_>,
        first_index: usize,
        xs: Vec<[f64; 3]>,
        threads: Option<usize>,
    ) -> PyResult<Vec<Evaluation>> {
        let evaluated = py.allow_threads(|| -> PyResult<Vec<core::Evaluation>> {
            let pool = thread_pool(threads)?;
            Ok(pool.install(|| {
                xs.par_iter()
                    .enumerate()
                    .map(|(j, x)| self.study.evaluate(first_index + j, x))
                    .collect()
            }))
        })?;
        Ok(evaluated.into_iter().map(|inner| Evaluation { inner }).collect())
    }

    /// Tells the evaluations of the outstanding batch (in any order; each must be the candidate
    /// `ask` handed out under its index) and returns the progress.
    fn tell<'py>(
        &self,
        py: Python<'py>,
        state: &mut StudyState,
        evaluations: Vec<Evaluation>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let Some((first, n)) = state.pending else {
            return Err(value_error(
                "tell: no batch outstanding; allowed: call ask() first",
            ));
        };
        if evaluations.len() != n {
            return Err(value_error(format!(
                "tell: got {} evaluations; allowed: one per candidate of the batch ({n})",
                evaluations.len()
            )));
        }
        let mut ordered: Vec<Option<core::Evaluation>> = vec![None; n];
        let ants = state.state.outer.ask();
        for e in evaluations {
            let e = e.inner;
            let slot = e.index.checked_sub(first).filter(|j| *j < n);
            let Some(j) = slot else {
                return Err(value_error(format!(
                    "tell: evaluation index {}; allowed: {first}..{} (the outstanding batch)",
                    e.index,
                    first + n
                )));
            };
            let x = &ants[j];
            if [e.design.ice_kw, e.design.batt_kwh, e.design.em_kw] != [x[0], x[1], x[2]] {
                return Err(value_error(format!(
                    "tell: evaluation {} is of sizes [{}, {}, {}]; allowed: the candidate asked for, [{}, {}, {}]",
                    e.index, e.design.ice_kw, e.design.batt_kwh, e.design.em_kw, x[0], x[1], x[2]
                )));
            }
            if ordered[j].is_some() {
                return Err(value_error(format!(
                    "tell: evaluation index {} given twice",
                    e.index
                )));
            }
            ordered[j] = Some(e);
        }
        let mut evaluated: Vec<core::Evaluation> = ordered.into_iter().flatten().collect();
        let costs: Vec<f64> = evaluated.iter().map(|e| e.objective).collect();
        let s = &mut state.state;
        core::mark_cached(&s.history, &mut evaluated);
        s.outer
            .tell(&costs)
            .map_err(|e| value_error(format!("outer optimizer: {e}")))?;
        s.history.extend(evaluated);
        if let Some(rec) = s.outer.record() {
            s.convergence.push(core::ConvergencePoint {
                iteration: rec.iteration,
                evaluations: rec.evaluations,
                best_objective: rec.best_cost,
                archive_spread: rec.archive_spread,
            });
        }
        if let Some(t) = state.asked_at.take() {
            s.elapsed_s += t.elapsed().as_secs_f64();
        }
        state.pending = None;
        let best = core::best_evaluation(&s.history);
        let progress = Progress {
            evaluations: s.history.len(),
            budget: self.study.config().outer.max_evaluations,
            best_objective: best.map_or(f64::INFINITY, |b| b.objective),
            best: best.map(|b| b.design),
        };
        progress_dict(py, &progress)
    }

    /// The study result of a (finished or interrupted) state, as JSON text: `result.json` of
    /// `hevco optimize` with the `history` of every evaluation.
    #[pyo3(signature = (state, interrupted=false))]
    fn finish(&self, py: Python<'_>, state: &StudyState, interrupted: bool) -> PyResult<String> {
        Self::check_pending(state)?;
        py.allow_threads(|| {
            let result = self
                .study
                .finish(&state.state, interrupted)
                .map_err(|e| value_error(e.to_string()))?;
            to_json(&result)
        })
    }

    /// Runs the whole study here (rayon, `threads` threads) from `state` (or a fresh start) and
    /// returns the result as JSON text. `progress(dict)` is called after every outer iteration;
    /// Ctrl-C raises KeyboardInterrupt between iterations.
    #[pyo3(signature = (state=None, threads=None, progress=None))]
    fn run(
        &self,
        py: Python<'_>,
        state: Option<PyRefMut<'_, StudyState>>,
        threads: Option<usize>,
        progress: Option<Bound<'_, PyAny>>,
    ) -> PyResult<String> {
        let pool = thread_pool(threads)?;
        let mut fresh = None;
        let mut given;
        let state: &mut StudyState = match state {
            Some(s) => {
                given = s;
                self.check_state(&given)?;
                Self::check_pending(&given)?;
                &mut given
            }
            None => fresh.insert(self.start()?),
        };
        while !self.study.is_done(&state.state) {
            let p = py
                .allow_threads(|| pool.install(|| self.study.step(&mut state.state)))
                .map_err(|e| value_error(e.to_string()))?;
            if let Some(cb) = &progress {
                cb.call1((progress_dict(py, &p)?,))?;
            }
            py.check_signals()?;
        }
        py.allow_threads(|| {
            let result = pool
                .install(|| self.study.finish(&state.state, false))
                .map_err(|e| value_error(e.to_string()))?;
            to_json(&result)
        })
    }

    /// The sweep point of sizes `x` from their evaluation (`hevco.sweep`'s dict, as JSON text): the
    /// broken constraints and the margins come from one more run of the design at its τ.
    fn sweep_point(&self, py: Python<'_>, x: [f64; 3], evaluation: &Evaluation) -> PyResult<String> {
        py.allow_threads(|| to_json(&sweep::point(&self.study, &x, &evaluation.inner)))
    }

    /// The grid of a sweep, in the order of `hevco sweep` (engine, then battery, then motor):
    /// ranges are `start:stop:step` or one value.
    fn grid(&self, ice_kw: &str, batt_kwh: &str, em_kw: &str) -> PyResult<Vec<[f64; 3]>> {
        let parse =
            |text: &str, what: &str| GridRange::parse(text, what).map_err(|e| value_error(e.to_string()));
        let ice = parse(ice_kw, "ice_kw")?;
        let batt = parse(batt_kwh, "batt_kwh")?;
        let em = parse(em_kw, "em_kw")?;
        let n = ice.values().len() * batt.values().len() * em.values().len();
        if n > 200_000 {
            return Err(value_error(format!(
                "sweep: {n} grid points; allowed: at most 200 000 (use coarser steps)"
            )));
        }
        let mut grid = Vec::with_capacity(n);
        for i in ice.values() {
            for b in batt.values() {
                for e in em.values() {
                    grid.push([i, b, e]);
                }
            }
        }
        Ok(grid)
    }

    /// Sweeps the grid here (rayon) and returns its points as JSON text (`hevco sweep`'s CSV rows).
    #[pyo3(signature = (ice_kw, batt_kwh, em_kw, threads=None))]
    fn sweep(
        &self,
        py: Python<'_>,
        ice_kw: &str,
        batt_kwh: &str,
        em_kw: &str,
        threads: Option<usize>,
    ) -> PyResult<String> {
        self.grid(ice_kw, batt_kwh, em_kw)?;
        let parse =
            |text: &str, what: &str| GridRange::parse(text, what).map_err(|e| value_error(e.to_string()));
        let (ice, batt, em) = (
            parse(ice_kw, "ice_kw")?,
            parse(batt_kwh, "batt_kwh")?,
            parse(em_kw, "em_kw")?,
        );
        let pool = thread_pool(threads)?;
        py.allow_threads(|| {
            let points = pool.install(|| sweep::sweep(&self.study, &ice, &batt, &em));
            to_json(&points)
        })
    }
}

#[pymethods]
impl StudyState {
    /// The whole state as JSON (the CLI's `state.json` checkpoint format).
    fn to_json(&self) -> PyResult<String> {
        if self.pending.is_some() {
            return Err(value_error(
                "study state: a batch is outstanding; allowed: tell() its evaluations first",
            ));
        }
        to_json(&self.state)
    }

    /// A state from `to_json()` (or a CLI checkpoint `state.json`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let state: core::StudyState = serde_json::from_str(text).map_err(|e| {
            value_error(format!(
                "line {}: not a hevco checkpoint ({e}); allowed: a state.json written by `hevco optimize --checkpoint` or StudyState.to_json()",
                e.line()
            ))
        })?;
        Ok(Self {
            state,
            asked_at: None,
            pending: None,
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.get_type().getattr("from_json")?;
        let args = PyTuple::new(py, [slf.borrow().to_json()?])?;
        Ok((ctor, args))
    }

    /// Outer evaluations so far.
    #[getter]
    fn evaluations(&self) -> usize {
        self.state.history.len()
    }

    /// Computing time spent so far, s.
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.state.elapsed_s
    }

    /// Whether a batch is waiting for `tell`.
    #[getter]
    fn is_waiting(&self) -> bool {
        self.pending.is_some()
    }

    /// Every evaluation so far.
    #[getter]
    fn history(&self) -> Vec<Evaluation> {
        self.state
            .history
            .iter()
            .map(|e| Evaluation { inner: e.clone() })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "StudyState(evaluations={}, iterations={}, waiting={})",
            self.state.history.len(),
            self.state.outer.iterations(),
            self.pending.is_some()
        )
    }
}

#[pymethods]
impl Evaluation {
    /// Index in evaluation order.
    #[getter]
    fn index(&self) -> usize {
        self.inner.index
    }
    /// Sizes and the best τ found: {ice_kw, batt_kwh, em_kw, tau_s}.
    #[getter]
    fn design<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        design_dict(py, &self.inner.design)
    }
    /// Fuel at that τ, L/100 km.
    #[getter]
    fn fuel_l_per_100km(&self) -> f64 {
        self.inner.fuel_l_per_100km
    }
    /// Charge-corrected fuel at that τ, L/100 km.
    #[getter]
    fn fuel_l_per_100km_corrected(&self) -> f64 {
        self.inner.fuel_l_per_100km_corrected
    }
    /// Powertrain cost, €.
    #[getter]
    fn cost_eur(&self) -> f64 {
        self.inner.cost_eur
    }
    /// Outer objective.
    #[getter]
    fn objective(&self) -> f64 {
        self.inner.objective
    }
    /// All constraints satisfied at that τ.
    #[getter]
    fn feasible(&self) -> bool {
        self.inner.feasible
    }
    /// Simulations the inner search spent.
    #[getter]
    fn inner_evaluations(&self) -> usize {
        self.inner.inner_evaluations
    }

    /// The evaluation as a dict (the keys of `result["history"]` entries).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = &self.inner;
        let out = PyDict::new(py);
        out.set_item("index", e.index)?;
        out.set_item("design", design_dict(py, &e.design)?)?;
        out.set_item("fuel_l_per_100km", e.fuel_l_per_100km)?;
        out.set_item("cost_eur", e.cost_eur)?;
        out.set_item("objective", e.objective)?;
        out.set_item("feasible", e.feasible)?;
        out.set_item("inner_evaluations", e.inner_evaluations)?;
        Ok(out)
    }

    /// Rebuilds an evaluation from the fields of `__reduce__` (exact, NaN included; design: sizes, τ
    /// and the six rule parameters of `RuleControl`; fuel [raw, corrected]).
    #[staticmethod]
    fn from_fields(
        index: usize,
        design: [f64; 10],
        fuel_l_per_100km: [f64; 2],
        cost_eur: f64,
        objective: f64,
        feasible: bool,
        inner_evaluations: usize,
    ) -> Self {
        Self {
            inner: core::Evaluation {
                index,
                design: DesignPoint {
                    ice_kw: design[0],
                    batt_kwh: design[1],
                    em_kw: design[2],
                    tau_s: design[3],
                    control: hevco::control::RuleControl {
                        engine_on_fraction: design[4],
                        engine_min_load_fraction: design[5],
                        engine_max_load_fraction: design[6],
                        charge_trigger_soc: design[7],
                        charge_c_rate: design[8],
                        ev_speed_m_s: design[9],
                    },
                },
                fuel_l_per_100km: fuel_l_per_100km[0],
                fuel_l_per_100km_corrected: fuel_l_per_100km[1],
                cost_eur,
                objective,
                feasible,
                inner_evaluations,
                cached: false,
            },
        }
    }

    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        (usize, [f64; 10], [f64; 2], f64, f64, bool, usize),
    )> {
        let e = &slf.get().inner;
        let (d, c) = (&e.design, &e.design.control);
        Ok((
            slf.get_type().getattr("from_fields")?,
            (
                e.index,
                [
                    d.ice_kw,
                    d.batt_kwh,
                    d.em_kw,
                    d.tau_s,
                    c.engine_on_fraction,
                    c.engine_min_load_fraction,
                    c.engine_max_load_fraction,
                    c.charge_trigger_soc,
                    c.charge_c_rate,
                    c.ev_speed_m_s,
                ],
                [e.fuel_l_per_100km, e.fuel_l_per_100km_corrected],
                e.cost_eur,
                e.objective,
                e.feasible,
                e.inner_evaluations,
            ),
        ))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let e = &self.inner;
        let d = &e.design;
        format!(
            "Evaluation(index={}, ice_kw={}, batt_kwh={}, em_kw={}, tau_s={}, objective={}, feasible={})",
            e.index,
            d.ice_kw,
            d.batt_kwh,
            d.em_kw,
            d.tau_s,
            e.objective,
            if e.feasible { "True" } else { "False" }
        )
    }
}
