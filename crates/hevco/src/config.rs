//! The study configuration: one TOML file for `hevco simulate` and `hevco optimize`.
//!
//! Every section and key is optional; the defaults are the paper's values (Tables 1–3 and 5, eq. 21–23)
//! and the documented choices of the simulation crate. Unknown keys are rejected by name, with a
//! suggestion when a known key is close (`mas_kg` → `mass_kg`).
//!
//! ```toml
//! seed = 1                       # RNG seed of the study
//! [design]                       # the "before" design (Table 5 initial values) and `simulate`'s default
//! ice_kw = 84.0
//! batt_kwh = 9.0
//! em_kw = 97.0
//! [ems]                          # energy management; tau_s is the initial τ
//! tau_s = 20.0
//! formulation = "paper"          # "paper" (eq. 23 measured) or "bms" (charging clamped, SoC feedback)
//! [safety_margins]               # tighten eq. 21–23 in the study (reports measure against the paper's)
//! charge_sustaining_pct = 0.0    # SoC points off ε₀
//! soc_window_pct = 0.0           # SoC points off ε
//! c_rate = 0.0                   # 1/h above −3
//! [bounds]                       # Table 5, and the τ search range
//! ice_kw = [30.0, 120.0]
//! batt_kwh = [3.0, 20.0]
//! em_kw = [50.0, 120.0]
//! tau_s = [1.0, 1000.0]
//! [objective]
//! kind = "cost"                  # "cost" (eq. 18) or "weighted" (cost + lifetime fuel cost)
//! fuel = "raw"                   # or "corrected": fuel + net battery energy at the mean η_ice
//! [outer]                        # ACO_R over the sizes
//! max_evaluations = 240
//! [inner]                        # ACO_R over the control vector for each size
//! max_evaluations = 40           # for τ alone; [control] adds per tuned parameter
//! [control]                      # the control vector (see hevco::control)
//! tune = ["tau_s", "engine_on_fraction", "engine_min_load_fraction",
//!         "engine_max_load_fraction", "charge_trigger_soc", "charge_c_rate"]
//! engine_on_fraction = [0.0, 0.6]
//! [controller]                   # the energy management of the study (see hevco_sim::control)
//! strategy = "rule"              # "rule", "ecms" (+ [controller.ecms]) or "dp" (+ [controller.dp])
//! [dp_reference]                 # the DP fuel lower bound of the optimum (config/dp_reference.rs)
//! enabled = true
//! # [body] [transmission] [converters] [battery] [engine] [powertrain] [cost] [constraints]: see hevco-sim
//! ```

use serde::{Deserialize, Serialize};

use hevco_sim::battery::CellParams;
use hevco_sim::cost::CostParams;
use hevco_sim::ems::EmsParams;
use hevco_sim::error::SimError;
use hevco_sim::layout::PowertrainParams;
use hevco_sim::sim::ConstraintLimits;
use hevco_sim::transmission::TransmissionParams;
use hevco_sim::vehicle::{BodyParams, ConverterParams, Design, EngineOpsParams, VehicleConfig};

pub use crate::objective::{FuelBasis, ObjectiveKind};
pub use dp_reference::DpReferenceConfig;
pub use maps::MapsConfig;
pub use overrides::Overrides;

pub mod args;
mod dp_reference;
mod hints;
mod maps;
mod overrides;
mod pack;
use crate::optimizer_config::{inner_section, outer_section};
pub use crate::optimizer_config::{BoundsMode, OptimizerConfig};
use hints::with_hint;
pub use pack::{check_pack_cells, DESIGN_KEYS, MIN_PACK_VOLTAGE_V};

/// Default seed of a study.
pub const DEFAULT_SEED: u64 = 1;

/// The whole configuration file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// RNG seed of the study.
    pub seed: u64,
    /// Body and road load (Table 1).
    pub body: BodyParams,
    /// Gearbox and reductions.
    pub transmission: TransmissionParams,
    /// Converters and auxiliaries.
    pub converters: ConverterParams,
    /// Battery cell (Table 2).
    pub battery: CellParams,
    /// Start and idle fuel (`[engine]`; default the paper's: none).
    #[serde(skip_serializing_if = "EngineOpsParams::is_papers")]
    pub engine: EngineOpsParams,
    /// The layout (`[powertrain] layout`; default the paper's, `after-gearbox`).
    #[serde(skip_serializing_if = "PowertrainParams::is_default")]
    pub powertrain: PowertrainParams,
    /// Energy management (its `tau_s` is the initial τ).
    pub ems: EmsParams,
    /// Prices (Table 3).
    pub cost: CostParams,
    /// Constraint tolerances (eq. 21–23).
    pub constraints: ConstraintLimits,
    /// The initial ("before") design.
    pub design: DesignConfig,
    /// Search bounds (Table 5).
    pub bounds: Bounds,
    /// Objective of the outer loop.
    pub objective: ObjectiveConfig,
    /// Outer optimizer (sizes).
    #[serde(deserialize_with = "outer_section")]
    pub outer: OptimizerConfig,
    /// Inner optimizer (control).
    #[serde(deserialize_with = "inner_section")]
    pub inner: OptimizerConfig,
    /// The control vector of the inner loop: which rule parameters are tuned, within which bounds
    /// (those not given follow the `[ems]` window: [`crate::control::ControlConfig::follow`]).
    #[serde(default = "crate::control::ControlConfig::unresolved")]
    pub control: crate::control::ControlConfig,
    /// Component mass model (off by default, as in the paper).
    pub mass: MassConfig,
    /// Performance requirements (off by default, as in the paper).
    pub performance: PerformanceConfig,
    /// A weighted mix of drive cycles; empty = the cycle given on the command line.
    pub cycles: Vec<CycleEntry>,
    /// The energy-management controller of the study: `strategy = "rule"` (the paper's rules with the
    /// low-pass filter, τ searched by the inner loop), `"ecms"` (equivalence factor found per run for
    /// charge sustaining; no inner search; settings in `[controller.ecms]`) or `"dp"` (the global
    /// optimum of each design; slow; settings in `[controller.dp]`); another controller's table is
    /// refused.
    pub controller: hevco_sim::control::StrategyConfig,
    /// How far the controller of the optimum is from the DP fuel optimum (one DP run on the primary
    /// cycle, ≈ 0.15 s): `[dp_reference]` with `enabled` and the DP's settings, or the bool
    /// `dp_reference = true/false` of earlier files ([`DpReferenceConfig`]).
    pub dp_reference: DpReferenceConfig,
    /// Also run the sequential baseline (sizes with the initial control fixed, then the control
    /// tuned) and report it beside the co-design's optimum (≈ 250 runs + one tuning).
    pub sequential_baseline: bool,
    /// Safety margins that tighten the constraints of eq. 21–23 in the study's objectives (0 = the
    /// paper's limits); margins in the reports are measured against the paper's limits.
    pub safety_margins: SafetyMargins,
    /// Component map files (`[maps] engine`, `motor`; the `--engine-map` / `--motor-map` flags win).
    pub maps: MapsConfig,
}

/// Safety margins on the constraints of eq. 21–23 (all ≥ 0; defaults 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetyMargins {
    /// Charge sustaining: `|ΔSoC| < ε₀ − margin`, SoC percentage points.
    pub charge_sustaining_pct: f64,
    /// SoC window: excursion `< ε − margin`, SoC percentage points.
    pub soc_window_pct: f64,
    /// C-rate: `C(t) ≥ C_min + margin`, 1/h.
    pub c_rate: f64,
}

impl SafetyMargins {
    /// The limits `limits` tightened by these margins.
    pub fn apply(&self, limits: &ConstraintLimits) -> ConstraintLimits {
        ConstraintLimits {
            charge_sustaining_eps: limits.charge_sustaining_eps - self.charge_sustaining_pct / 100.0,
            soc_window_eps: limits.soc_window_eps - self.soc_window_pct / 100.0,
            c_rate_min: limits.c_rate_min + self.c_rate,
            ..*limits
        }
    }
}

/// One cycle of a mix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleEntry {
    /// A built-in cycle (`nedc`, `udds`, …; any case) or a CSV file (relative to the configuration file).
    pub path: String,
    /// Share of the distance driven on this cycle: the weights of a mix sum to 1, or are all
    /// omitted (1 each: equal shares).
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// Component mass model, relative to the `[design]` section's initial design so that the initial
/// design keeps the body mass of Table 1 (1350 kg):
/// `m = m_Table1 + k_ICE·(P_ICE − P_ICE,0) + k_EM·(P_EM − P_EM,0) + k_Batt·(E − E_0)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MassConfig {
    /// Let the mass follow the sizes.
    pub enabled: bool,
    /// Engine with fuel system and accessories, kg/kW (ADVISOR `fc_*_kg_per_kW`: 1.8 + 0.8 + 0.6).
    pub ice_kg_per_kw: f64,
    /// Motor with inverter, kg/kW (ADVISOR MC_AC75: 91 kg / 75 kW).
    pub em_kg_per_kw: f64,
    /// Battery pack, kg/kWh (≈ 125 Wh/kg at pack level).
    pub batt_kg_per_kwh: f64,
}

impl Default for MassConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            ice_kg_per_kw: 3.2,
            em_kg_per_kw: 1.21,
            batt_kg_per_kwh: 8.0,
        }
    }
}

/// Performance requirements, each a constraint of the outer loop when enabled (0 disables one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PerformanceConfig {
    /// Use the requirements as constraints (the figures are always reported).
    pub enabled: bool,
    /// Largest 0–100 km/h time, s (12).
    pub accel_0_100_s_max: f64,
    /// Lowest top speed on the engine alone, km/h (150).
    pub top_speed_ice_kmh_min: f64,
    /// Lowest top speed with engine and motor, km/h (0 = no requirement).
    pub top_speed_hybrid_kmh_min: f64,
    /// Lowest gradeability on the engine alone at `gradeability_speed_kmh`, % (6).
    pub gradeability_pct_min: f64,
    /// Speed of the gradeability requirement, km/h (88.5 = 55 mph, ADVISOR's convention).
    pub gradeability_speed_kmh: f64,
}

impl Default for PerformanceConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            accel_0_100_s_max: 12.0,
            top_speed_ice_kmh_min: 150.0,
            top_speed_hybrid_kmh_min: 0.0,
            gradeability_pct_min: 6.0,
            gradeability_speed_kmh: 88.5,
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Self {
            seed: DEFAULT_SEED,
            body: BodyParams::default(),
            transmission: TransmissionParams::default(),
            converters: ConverterParams::default(),
            battery: CellParams::default(),
            engine: EngineOpsParams::default(),
            powertrain: PowertrainParams::default(),
            ems: EmsParams::default(),
            cost: CostParams::default(),
            constraints: ConstraintLimits::default(),
            design: DesignConfig::default(),
            bounds: Bounds::default(),
            objective: ObjectiveConfig::default(),
            outer: OptimizerConfig::outer_default(),
            inner: OptimizerConfig::inner_default(),
            control: crate::control::ControlConfig::default(),
            mass: MassConfig::default(),
            performance: PerformanceConfig::default(),
            cycles: Vec::new(),
            controller: hevco_sim::control::StrategyConfig::default(),
            dp_reference: DpReferenceConfig::default(),
            sequential_baseline: true,
            safety_margins: SafetyMargins::default(),
            maps: MapsConfig::default(),
        }
    }
}

/// The design section (Table 5 initial values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DesignConfig {
    /// Engine power, kW (84).
    pub ice_kw: f64,
    /// Battery energy, kWh (9).
    pub batt_kwh: f64,
    /// Motor power, kW (97).
    pub em_kw: f64,
}

impl Default for DesignConfig {
    fn default() -> Self {
        let d = Design::PAPER_BEFORE;
        Self {
            ice_kw: d.ice_kw,
            batt_kwh: d.batt_kwh,
            em_kw: d.em_kw,
        }
    }
}

impl From<DesignConfig> for Design {
    fn from(d: DesignConfig) -> Self {
        Design {
            ice_kw: d.ice_kw,
            em_kw: d.em_kw,
            batt_kwh: d.batt_kwh,
        }
    }
}

/// Search bounds `[lower, upper]` (Table 5 and the τ range).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bounds {
    /// Engine power, kW (30–120).
    pub ice_kw: [f64; 2],
    /// Battery energy, kWh (3–20).
    pub batt_kwh: [f64; 2],
    /// Motor power, kW (50–120).
    pub em_kw: [f64; 2],
    /// Low-pass-filter τ, s (1–1000; searched on a log scale).
    pub tau_s: [f64; 2],
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            ice_kw: [30.0, 120.0],
            batt_kwh: [3.0, 20.0],
            em_kw: [50.0, 120.0],
            tau_s: [1.0, 1000.0],
        }
    }
}

/// The objective section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectiveConfig {
    /// `"cost"` (paper, default) or `"weighted"`.
    pub kind: ObjectiveKind,
    /// Fuel figure of the inner objective and of the `weighted`/`fuel` kinds: `"raw"` (default) or
    /// `"corrected"` (for the net battery energy, [`crate::objective`]).
    pub fuel: FuelBasis,
    /// Fuel price for the weighted objective, €/L (1.80).
    pub fuel_price_eur_per_l: f64,
    /// Lifetime distance for the weighted objective, km (150 000).
    pub lifetime_km: f64,
    /// Penalty added once per broken constraint in the outer objective, €. Left out (the default):
    /// derived from the bounds so that every infeasible design is dearer than every feasible one
    /// ([`crate::study::Study::penalty_base_eur`]).
    pub penalty_base_eur: Option<f64>,
    /// Graded penalty per unit of normalised violation in the outer objective, € (20 000).
    pub penalty_slope_eur: f64,
    /// Penalty added once per broken constraint in the inner objective, L/100 km (10).
    pub inner_penalty_base_l_per_100km: f64,
    /// Graded inner penalty per unit of normalised violation, L/100 km (20).
    pub inner_penalty_slope_l_per_100km: f64,
    /// ε-constraint on fuel: designs above this consumption are penalised like a broken constraint
    /// (used by `hevco pareto`; none by default).
    pub fuel_cap_l_per_100km: Option<f64>,
}

impl Default for ObjectiveConfig {
    fn default() -> Self {
        Self {
            kind: ObjectiveKind::Cost,
            fuel: FuelBasis::Raw,
            fuel_price_eur_per_l: 1.8,
            lifetime_km: 150_000.0,
            penalty_base_eur: None,
            penalty_slope_eur: 20_000.0,
            inner_penalty_base_l_per_100km: 10.0,
            inner_penalty_slope_l_per_100km: 20.0,
            fuel_cap_l_per_100km: None,
        }
    }
}

impl Config {
    /// Parses a configuration file; `source` names it in messages.
    ///
    /// ```
    /// let cfg = hevco::config::Config::from_toml_str("seed = 7\n[bounds]\nice_kw = [40, 100]\n", "s.toml").unwrap();
    /// assert_eq!(cfg.seed, 7);
    /// assert_eq!(cfg.bounds.ice_kw, [40.0, 100.0]);
    /// ```
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, SimError> {
        let mut cfg: Self =
            toml::from_str(text).map_err(|e| with_hint(hevco_sim::error::toml_error(text, source, &e)))?;
        // Bounds the file does not give follow its `[ems]` window.
        cfg.control.follow(&cfg.ems);
        cfg.validate().map_err(|e| e.within(source))?;
        Ok(cfg)
    }

    /// The `[[cycles]]` entries as (cycle spec, weight): built-in names and absolute paths as they are,
    /// relative ones resolved against `config_dir` (the config file's folder). Empty when no mix is set.
    pub fn cycle_specs(&self, config_dir: Option<&std::path::Path>) -> Vec<(String, f64)> {
        let base = config_dir.unwrap_or_else(|| std::path::Path::new(""));
        self.cycles
            .iter()
            .map(|c| {
                let spec = if hevco_sim::cycles::is_builtin(&c.path)
                    || std::path::Path::new(&c.path).is_absolute()
                {
                    c.path.clone()
                } else {
                    base.join(&c.path).display().to_string()
                };
                (spec, c.weight)
            })
            .collect()
    }

    /// The vehicle part.
    pub fn vehicle(&self) -> VehicleConfig {
        VehicleConfig {
            body: self.body.clone(),
            transmission: self.transmission.clone(),
            converters: self.converters.clone(),
            battery: self.battery.clone(),
            engine: self.engine.clone(),
            powertrain: self.powertrain,
        }
    }

    /// Checks every section (messages name `section.key`).
    pub fn validate(&self) -> Result<(), SimError> {
        self.vehicle().validate()?;
        self.ems.validate()?;
        self.cost.validate()?;
        let c = &self.constraints;
        for (key, v) in [
            ("constraints.charge_sustaining_eps", c.charge_sustaining_eps),
            ("constraints.soc_window_eps", c.soc_window_eps),
            ("constraints.unmet_tolerance_w", c.unmet_tolerance_w),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SimError::invalid(key, v, "a finite number ≥ 0"));
            }
        }
        if !(c.c_rate_min.is_finite() && c.c_rate_min < 0.0) {
            return Err(SimError::invalid(
                "constraints.c_rate_min",
                c.c_rate_min,
                "a negative C-rate (charging is negative), e.g. -3",
            ));
        }
        self.design_given(None, None, None)?;
        let b = &self.bounds;
        for (key, [lo, hi]) in [
            ("bounds.ice_kw", b.ice_kw),
            ("bounds.batt_kwh", b.batt_kwh),
            ("bounds.em_kw", b.em_kw),
            ("bounds.tau_s", b.tau_s),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
                return Err(SimError::invalid(
                    key,
                    format!("[{lo}, {hi}]"),
                    "[lower, upper] with 0 < lower < upper",
                ));
            }
        }
        let m = &self.safety_margins;
        for (key, v, limit) in [
            (
                "safety_margins.charge_sustaining_pct",
                m.charge_sustaining_pct,
                self.constraints.charge_sustaining_eps * 100.0,
            ),
            (
                "safety_margins.soc_window_pct",
                m.soc_window_pct,
                self.constraints.soc_window_eps * 100.0,
            ),
            (
                "safety_margins.c_rate",
                m.c_rate,
                self.constraints.c_rate_min.abs(),
            ),
        ] {
            if !(v.is_finite() && v >= 0.0 && (v == 0.0 || v < limit)) {
                return Err(SimError::invalid(
                    key,
                    v,
                    format!("a margin ≥ 0 and below the limit it tightens ({limit})"),
                ));
            }
        }
        let o = &self.objective;
        for (key, v) in [
            ("objective.fuel_price_eur_per_l", o.fuel_price_eur_per_l),
            ("objective.lifetime_km", o.lifetime_km),
            ("objective.penalty_base_eur", o.penalty_base_eur.unwrap_or(0.0)),
            ("objective.penalty_slope_eur", o.penalty_slope_eur),
            (
                "objective.inner_penalty_base_l_per_100km",
                o.inner_penalty_base_l_per_100km,
            ),
            (
                "objective.inner_penalty_slope_l_per_100km",
                o.inner_penalty_slope_l_per_100km,
            ),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SimError::invalid(key, v, "a finite number ≥ 0"));
            }
        }
        if let Some(cap) = o.fuel_cap_l_per_100km {
            if !(cap.is_finite() && cap > 0.0) {
                return Err(SimError::invalid(
                    "objective.fuel_cap_l_per_100km",
                    cap,
                    "a fuel cap > 0 L/100 km",
                ));
            }
        }
        self.outer.validate("outer")?;
        self.inner.validate("inner")?;
        self.control.validate(&self.ems)?;
        let controller = self.controller.validate();
        controller.map_err(|e| dp_reference::relocated(e, "", "controller."))?;
        self.dp_reference.validate()?;
        let m = &self.mass;
        for (key, v) in [
            ("mass.ice_kg_per_kw", m.ice_kg_per_kw),
            ("mass.em_kg_per_kw", m.em_kg_per_kw),
            ("mass.batt_kg_per_kwh", m.batt_kg_per_kwh),
        ] {
            if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
                return Err(SimError::invalid(key, v, "a number from 0 to 100"));
            }
        }
        let p = &self.performance;
        for (key, v, hi) in [
            ("performance.accel_0_100_s_max", p.accel_0_100_s_max, 1000.0),
            (
                "performance.top_speed_ice_kmh_min",
                p.top_speed_ice_kmh_min,
                400.0,
            ),
            (
                "performance.top_speed_hybrid_kmh_min",
                p.top_speed_hybrid_kmh_min,
                400.0,
            ),
            ("performance.gradeability_pct_min", p.gradeability_pct_min, 100.0),
            (
                "performance.gradeability_speed_kmh",
                p.gradeability_speed_kmh,
                400.0,
            ),
        ] {
            if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                return Err(SimError::invalid(key, v, format!("a number from 0 to {hi}")));
            }
        }
        for (i, c) in self.cycles.iter().enumerate() {
            if c.path.trim().is_empty() {
                return Err(SimError::invalid(
                    format!("cycles[{i}].path"),
                    "an empty path",
                    "a built-in cycle (`hevco cycles`) or a CSV file",
                ));
            }
            if !(c.weight.is_finite() && c.weight > 0.0) {
                return Err(SimError::invalid(
                    format!("cycles[{i}].weight"),
                    c.weight,
                    "a weight > 0",
                ));
            }
        }
        let weights: Vec<(&str, f64)> = self.cycles.iter().map(|c| (c.path.as_str(), c.weight)).collect();
        args::check_mix_weights("cycles.weight", &weights)?;
        // The smallest pack the study may size (`[design]`'s is checked above).
        self.check_pack_energy("bounds.batt_kwh (lower bound)", self.bounds.batt_kwh[0])
    }

    /// The effective configuration as TOML (written into every results folder).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self)
            .unwrap_or_else(|e| format!("# could not serialise the configuration: {e}\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_through_toml() {
        let cfg = Config::default();
        let text = cfg.to_toml_string();
        assert_eq!(Config::from_toml_str(&text, "x.toml").unwrap(), cfg);
    }

    #[test]
    fn unknown_key_gets_a_hint_and_a_line() {
        let err = Config::from_toml_str("[body]\nmas_kg = 1300\n", "v.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("v.toml, line 2"), "{err}");
        assert!(err.contains("did you mean `mass_kg`"), "{err}");
    }

    #[test]
    fn reversed_bounds_and_zero_budget_are_rejected() {
        let err = Config::from_toml_str("[bounds]\nice_kw = [120, 30]\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("bounds.ice_kw") && err.contains("[120, 30]"),
            "{err}"
        );
        let err = Config::from_toml_str("[outer]\nmax_evaluations = 0\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("outer.max_evaluations"), "{err}");
        let err = Config::from_toml_str("[cost]\nice_eur_per_kw = -1\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("cost.ice_eur_per_kw"), "{err}");
        let err = Config::from_toml_str("[body]\nmass_kg = \"heavy\"\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 2"), "{err}");
    }
}
