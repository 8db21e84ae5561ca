//! Energy-management parameters ([`EmsParams`]), the operating modes ([`Mode`]) and the formulation
//! switch ([`Formulation`]). The rules that use them are in `control/rules.rs` (documented there, each
//! rule beside the code that applies it).
//!
//! **Formulation** ([`Formulation`]): the paper's problem (`paper`, the default) or our battery
//! management variant (`bms`):
//! * `paper`: regenerative charging is limited only by the motor's torque and the cell's voltage limit
//!   V_max; the charging C-rate of eq. 23 is *measured* and penalised as a constraint, never clamped. The
//!   split is eq. 13's low-pass filter and the paper's modes alone; the engine charges the battery when a
//!   hysteresis rule on the SoC asks for it (on below `charge_trigger_soc`, off again at `soc_target`),
//!   adding `charge_c_rate · E_pack` to its command. No continuous SoC feedback.
//! * `bms`: a battery management system clamps charging to the C-rate limit (the friction brakes take
//!   the rest), and a proportional SoC feedback `P_soc = (SoC_target − SoC)·E_pack / T_fb` is added to the
//!   filtered demand. Eq. 23 can then never be violated. Kept bit for bit as hevco computed it before
//!   the switch existed.
//!
//! **SoC window**: the rules aim at `SoC_min = 75 %`, `SoC_max = 85 %` around `SoC₀ = SoC_target = 80 %`
//! (Table 2); eq. 22 then allows `±ε = ±4 %` beyond that window (71–89 %). The window is centred on SoC₀
//! because the paper starts at 80 %: a window with 80 % at its top would leave no room for regeneration at
//! the start of the cycle.

use serde::{Deserialize, Serialize};

use crate::error::{check_positive, check_range, SimError};

/// Energy-management parameters; `tau_s` is the control variable of the co-design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EmsParams {
    /// Low-pass-filter time constant τ, s (eq. 13).
    pub tau_s: f64,
    /// Initial SoC, SoC₀ (Table 2: 0.80).
    pub soc_initial: f64,
    /// SoC the feedback aims at (default SoC₀).
    pub soc_target: f64,
    /// Lower edge of the operating window, SoC_min of eq. 22.
    pub soc_min: f64,
    /// Upper edge of the operating window, SoC_max of eq. 22.
    pub soc_max: f64,
    /// Time constant of the SoC feedback, T_fb, s.
    pub soc_feedback_time_s: f64,
    /// Engine switch-on threshold as a fraction of its rated power.
    pub engine_on_fraction: f64,
    /// Switch-off hysteresis: once on, the engine stays on while the command is at least this
    /// fraction of the switch-on threshold (default 0.5; 1 = no hysteresis).
    pub engine_off_ratio: f64,
    /// Which formulation of the problem the run uses (default: the paper's).
    pub formulation: Formulation,
    /// `paper` only: the engine starts charging the battery when the SoC falls below this level
    /// (default 0.75 = SoC_min); it stops at `soc_target`.
    pub charge_trigger_soc: f64,
    /// `paper` only: the charging power the engine adds while charging, as a C-rate of the pack,
    /// 1/h (default 1: the pack's energy in one hour).
    pub charge_c_rate: f64,
    /// Minimum engine load when the engine runs in traction, as a fraction of its rated power
    /// (load-point shifting: the surplus charges the battery; never above what the engine delivers at
    /// the present speed); 0 = off (the paper's rules).
    pub engine_min_load_fraction: f64,
    /// Largest engine command in traction, as a fraction of its rated power; the motor supplies the
    /// rest as long as it can (beyond, the engine takes over up to its limit); 1 = off.
    pub engine_max_load_fraction: f64,
    /// Below this vehicle speed the engine is not started for the filtered demand (only when the
    /// motor cannot meet the demand or the SoC asks for charge), m/s; 0 = off (the paper's rules).
    pub ev_speed_m_s: f64,
    /// Engine charging power while braking at speed (hybrid charging by the engine and
    /// regeneration), as a fraction of its rated power; 0 = off (the paper's rules: that mode at low
    /// SoC only). See `control/rules.rs`, rule 3.
    pub brake_charge_fraction: f64,
    /// The least mean speed of a braking step for that charging, m/s (default 22).
    pub brake_charge_speed_m_s: f64,
}

/// Which formulation of the co-design problem a run uses (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// The paper's: charging limited by the motor and V_max only, eq. 23 measured and penalised, the
    /// rules and the filter alone with an SoC hysteresis for engine charging.
    #[default]
    Paper,
    /// A battery management system clamps charging at the C-rate limit; proportional SoC feedback.
    Bms,
}

impl Formulation {
    /// Both, in the order of their names.
    pub const ALL: [Formulation; 2] = [Formulation::Paper, Formulation::Bms];

    /// The name used in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Paper => "paper",
            Formulation::Bms => "bms",
        }
    }
}

impl std::str::FromStr for Formulation {
    type Err = SimError;

    fn from_str(text: &str) -> Result<Self, SimError> {
        Formulation::ALL
            .into_iter()
            .find(|f| f.name() == text)
            .ok_or_else(|| SimError::invalid("formulation", text, "one of paper, bms"))
    }
}

/// The switch-off hysteresis of the rules before it was a parameter: off below half the threshold.
pub const DEFAULT_ENGINE_OFF_RATIO: f64 = 0.5;

/// The documented initial τ of the "before" design, s.
pub const DEFAULT_TAU_S: f64 = 20.0;

impl Default for EmsParams {
    fn default() -> Self {
        Self {
            tau_s: DEFAULT_TAU_S,
            soc_initial: 0.8,
            soc_target: 0.8,
            soc_min: 0.75,
            soc_max: 0.85,
            soc_feedback_time_s: 60.0,
            engine_on_fraction: 0.1,
            engine_off_ratio: DEFAULT_ENGINE_OFF_RATIO,
            formulation: Formulation::Paper,
            charge_trigger_soc: 0.75,
            charge_c_rate: 1.0,
            engine_min_load_fraction: 0.0,
            engine_max_load_fraction: 1.0,
            ev_speed_m_s: 0.0,
            brake_charge_fraction: 0.0,
            brake_charge_speed_m_s: 22.0,
        }
    }
}

impl EmsParams {
    /// These parameters with the charging C-rate limit (eq. 23) enforced as a hard limit on the pack,
    /// as the ECMS and the DP take it whatever the formulation: they never charge beyond −3 C (braking
    /// beyond goes to the friction brakes). For a design whose regeneration stays within −3 C (every
    /// design the rules can run feasibly under `paper`) this is the paper's problem with eq. 23 as a
    /// constraint on the control; the SoC₀ and window are kept.
    pub fn with_hard_c_rate_limit(&self) -> Self {
        Self {
            formulation: Formulation::Bms,
            ..*self
        }
    }

    /// Checks every field (messages name `ems.<key>`).
    pub fn validate(&self) -> Result<(), SimError> {
        check_range("ems.tau_s", self.tau_s, 1e-3, 1e5, "s")?;
        check_range("ems.soc_initial", self.soc_initial, 0.01, 0.99, "(fraction)")?;
        check_range("ems.soc_target", self.soc_target, 0.01, 0.99, "(fraction)")?;
        check_range("ems.soc_min", self.soc_min, 0.0, 1.0, "(fraction)")?;
        check_range("ems.soc_max", self.soc_max, 0.0, 1.0, "(fraction)")?;
        if self.soc_min >= self.soc_max {
            return Err(SimError::invalid(
                "ems.soc_min",
                self.soc_min,
                format!("a value below ems.soc_max = {}", self.soc_max),
            ));
        }
        check_positive("ems.soc_feedback_time_s", self.soc_feedback_time_s, "s")?;
        check_range("ems.engine_on_fraction", self.engine_on_fraction, 0.0, 1.0, "")?;
        check_range("ems.engine_off_ratio", self.engine_off_ratio, 0.0, 1.0, "")?;
        check_range(
            "ems.charge_trigger_soc",
            self.charge_trigger_soc,
            0.0,
            1.0,
            "(fraction)",
        )?;
        if self.formulation == Formulation::Paper && self.charge_trigger_soc >= self.soc_target {
            return Err(SimError::invalid(
                "ems.charge_trigger_soc",
                self.charge_trigger_soc,
                format!(
                    "a value below ems.soc_target = {} (charging stops there)",
                    self.soc_target
                ),
            ));
        }
        check_range("ems.charge_c_rate", self.charge_c_rate, 0.0, 10.0, "1/h")?;
        check_range(
            "ems.engine_min_load_fraction",
            self.engine_min_load_fraction,
            0.0,
            1.0,
            "(fraction)",
        )?;
        check_range(
            "ems.engine_max_load_fraction",
            self.engine_max_load_fraction,
            0.0,
            1.0,
            "(fraction)",
        )?;
        check_range("ems.ev_speed_m_s", self.ev_speed_m_s, 0.0, 100.0, "m/s")?;
        check_range(
            "ems.brake_charge_fraction",
            self.brake_charge_fraction,
            0.0,
            1.0,
            "",
        )?;
        check_range(
            "ems.brake_charge_speed_m_s",
            self.brake_charge_speed_m_s,
            0.0,
            100.0,
            "m/s",
        )?;
        Ok(())
    }
}

/// Operating mode of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum Mode {
    /// Vehicle at rest, everything off.
    Standstill = 0,
    /// Motor alone drives.
    PureElectric = 1,
    /// Engine and motor both drive.
    HybridTraction = 2,
    /// Engine alone drives, motor idle.
    EngineTraction = 3,
    /// Engine drives and charges the battery through the motor.
    EngineTractionCharging = 4,
    /// Braking while the engine also charges: engine + regeneration.
    HybridCharging = 5,
    /// Motor regenerates, friction brakes take the rest.
    RegenerativeBraking = 6,
}

impl Mode {
    /// All modes in code order.
    pub const ALL: [Mode; 7] = [
        Mode::Standstill,
        Mode::PureElectric,
        Mode::HybridTraction,
        Mode::EngineTraction,
        Mode::EngineTractionCharging,
        Mode::HybridCharging,
        Mode::RegenerativeBraking,
    ];

    /// The mode of a traction step (`P_dem > 0`) from its wheel-side split: pure electric without
    /// the engine, else hybrid traction, engine traction + charging, or engine traction by the sign of
    /// the motor's share.
    #[inline(always)]
    pub fn of_traction(pwr_ice_w: f64, pwr_em_w: f64) -> Self {
        if pwr_ice_w <= 0.0 {
            Mode::PureElectric
        } else if pwr_em_w > 0.0 {
            Mode::HybridTraction
        } else if pwr_em_w < 0.0 {
            Mode::EngineTractionCharging
        } else {
            Mode::EngineTraction
        }
    }

    /// Snake-case name.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Standstill => "standstill",
            Mode::PureElectric => "pure_electric",
            Mode::HybridTraction => "hybrid_traction",
            Mode::EngineTraction => "engine_traction",
            Mode::EngineTractionCharging => "engine_traction_charging",
            Mode::HybridCharging => "hybrid_charging",
            Mode::RegenerativeBraking => "regenerative_braking",
        }
    }
}
