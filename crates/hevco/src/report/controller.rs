//! The controller of a run as the reports name it: the strategy (`rule`, `ecms`, `dp`), the formulation
//! and the controller's own parameters (τ for the rules, the equivalence factor for ECMS, the grid of DP).

use serde::{Deserialize, Serialize};

/// Which controller ran, and what it found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerInfo {
    /// `rule`, `ecms` or `dp`.
    pub strategy: String,
    /// The formulation: `paper` or `bms` (see `hevco_sim::ems::Formulation`).
    pub formulation: String,
    /// The braking rule the controller ran under that formulation, in words
    /// (`hevco_sim::control::StrategyConfig::braking_rule`; empty in reports written before it).
    #[serde(default)]
    pub braking: String,
    /// The low-pass-filter τ of the rules, s (`None` for ECMS and DP, which have none).
    #[serde(default)]
    pub tau_s: Option<f64>,
    /// ECMS equivalence factor used.
    pub ecms_s: Option<f64>,
    /// ECMS: true when the equivalence factor was given, false when found by bisection for charge
    /// sustaining (`None` for the other controllers).
    #[serde(default)]
    pub ecms_s_given: Option<bool>,
    /// DP: SoC grid points (`None` for the other controllers).
    #[serde(default)]
    pub dp_soc_points: Option<usize>,
    /// DP: engine-power points per step.
    #[serde(default)]
    pub dp_control_points: Option<usize>,
    /// DP's predicted optimal fuel (its own model), g.
    pub dp_predicted_fuel_g: Option<f64>,
}

impl ControllerInfo {
    /// One line naming the controller and its parameters.
    pub fn describe(&self) -> String {
        let params = match self.strategy.as_str() {
            "rule" => format!(
                "rules + low-pass filter, τ = {}",
                self.tau_s.map_or("—".to_string(), |t| format!("{t:.2} s"))
            ),
            "ecms" => format!(
                "ECMS, equivalence factor s = {}{}",
                self.ecms_s.map_or("—".to_string(), |s| format!("{s:.4}")),
                match self.ecms_s_given {
                    Some(true) => " (given)",
                    Some(false) => " (found by bisection for charge sustaining)",
                    None => "",
                }
            ),
            "dp" => format!(
                "dynamic programming ({} SoC × {} engine-power points){}",
                self.dp_soc_points.map_or("?".to_string(), |n| n.to_string()),
                self.dp_control_points.map_or("?".to_string(), |n| n.to_string()),
                self.dp_predicted_fuel_g
                    .map_or(String::new(), |g| format!(", predicted {g:.2} g"))
            ),
            other => other.to_string(),
        };
        if self.braking.is_empty() {
            format!("{params}; formulation {}", self.formulation)
        } else {
            format!(
                "{params}; formulation {}, braking: {}",
                self.formulation, self.braking
            )
        }
    }
}

impl Default for ControllerInfo {
    fn default() -> Self {
        Self {
            strategy: "rule".into(),
            formulation: "paper".into(),
            braking: String::new(),
            tau_s: None,
            ecms_s: None,
            ecms_s_given: None,
            dp_soc_points: None,
            dp_control_points: None,
            dp_predicted_fuel_g: None,
        }
    }
}
