//! A thermostat controller, written against hevco-sim's public API only (`hevco_sim::step`): the
//! engine charges the pack while a SoC hysteresis asks for it, and is otherwise off.
//!
//! **The rule**, each step (wheel-side powers, `P_dem` the step's demand):
//! 1. The hysteresis: `charging` is set when the SoC at the start of the step is below `soc_on`,
//!    cleared when it is at or above `soc_off` (`soc_on < soc_off`), kept in between; it starts
//!    cleared.
//! 2. While `charging`, the engine is asked for `max(P_dem, 0) + pwr_charge_w`: it drives and charges
//!    the pack with `pwr_charge_w` through the motor (engine traction + charging), or charges beside
//!    the braking power when braking (hybrid charging); else it is asked for nothing and the motor
//!    drives alone (pure electric) or regenerates.
//! 3. The request goes through `StepContext::split_for_engine_power`, which keeps engine and motor
//!    within their limits: when the motor and the pack cannot deliver their share, the engine takes
//!    over (also while not charging); when the pack cannot take the charge, the engine gives less.
//!
//! Used by `main.rs` beside it, and by `crates/hevco-sim/tests/custom_controller.rs`, which checks
//! the rule.

use hevco_sim::step::{Controller, Split, StepContext};

/// A SoC thermostat: charge from the engine below `soc_on` until `soc_off`, electric otherwise.
#[derive(Debug, Clone)]
pub struct Thermostat {
    /// Below this SoC (at the start of a step) the engine starts charging.
    pub soc_on: f64,
    /// At or above this SoC the engine stops charging.
    pub soc_off: f64,
    /// The charging power the engine adds to the traction demand while charging, W (wheel side).
    pub pwr_charge_w: f64,
    /// The hysteresis state: charging asked for.
    charging: bool,
    /// The steps in which the hysteresis asked for charge (a record of its decisions).
    pub charging_steps: usize,
}

impl Thermostat {
    /// A thermostat with the hysteresis cleared; `soc_on < soc_off` and a positive power.
    pub fn new(soc_on: f64, soc_off: f64, pwr_charge_w: f64) -> Self {
        assert!(
            0.0 < soc_on && soc_on < soc_off && soc_off < 1.0,
            "thermostat: soc_on {soc_on} < soc_off {soc_off} within (0, 1)"
        );
        assert!(
            pwr_charge_w > 0.0 && pwr_charge_w.is_finite(),
            "thermostat: pwr_charge_w {pwr_charge_w} W > 0"
        );
        Self {
            soc_on,
            soc_off,
            pwr_charge_w,
            charging: false,
            charging_steps: 0,
        }
    }

    /// The hysteresis after a step that starts at `soc` (rule 1).
    pub fn update(&mut self, soc: f64) -> bool {
        if soc < self.soc_on {
            self.charging = true;
        } else if soc >= self.soc_off {
            self.charging = false;
        }
        self.charging
    }
}

impl Controller for Thermostat {
    // The rule reads the limits only through `split_for_engine_power`, which asks for one side.
    const EAGER_CELL_LIMITS: bool = false;

    fn decide(&mut self, ctx: &mut StepContext<'_, '_>) -> Split {
        let request_w = if self.update(ctx.soc()) {
            self.charging_steps += 1;
            ctx.pwr_demand_w().max(0.0) + self.pwr_charge_w
        } else {
            0.0
        };
        ctx.split_for_engine_power(request_w)
    }
}
