//! Running a vehicle over a cycle: [`simulate`] (the rules over a [`DriveCycle`]),
//! [`simulate_demand`] (the rules over a precomputed [`WheelDemand`]), [`simulate_with`] (any
//! [`ControllerSpec`]), [`run_controller`] (a [`StrategyConfig`]) and [`simulate_controller`] (a
//! [`Controller`] of the caller's own, e.g. from another crate). The time loop itself is
//! [`crate::time_loop`]; the result types are [`crate::results`], re-exported here.
//!
//! An optimizer that evaluates many designs on the same body and cycle computes the [`WheelDemand`]
//! once and calls [`simulate_demand`] directly.

use crate::control::prescribed::PrescribedPolicy;
use crate::control::{run_rules, ControllerRun, StrategyConfig};
use crate::cycle::DriveCycle;
use crate::ems::EmsParams;
use crate::error::SimError;
use crate::step::Controller;
use crate::time_loop::{run_loop, RunSetting};
use crate::vehicle::{Vehicle, WheelDemand};

pub use crate::results::{
    ConstraintCheck, ConstraintLimits, Constraints, EnergyBooks, PowerDemandCheck, SimOptions, SimResult,
    SimSummary, Trace, TraceColumn, TRACE_COLUMNS,
};

/// Simulates `vehicle` with `ems` over `cycle`.
///
/// ```
/// use hevco_sim::{cycle::DriveCycle, ems::EmsParams, sim::{simulate, SimOptions}, vehicle::*};
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// let r = simulate(&v, &EmsParams::default(), &DriveCycle::nedc(), &SimOptions::default()).unwrap();
/// assert!(r.summary.fuel_l_per_100km > 0.0);
/// assert!(r.summary.energy_kwh.balance_residual.abs() < 1e-6);
/// ```
pub fn simulate(
    vehicle: &Vehicle,
    ems: &EmsParams,
    cycle: &DriveCycle,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    let demand = WheelDemand::new(&vehicle.config.body, cycle);
    simulate_demand(vehicle, ems, &demand, options)
}

/// The controller of a run (see [`simulate_with`]).
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerSpec<'a> {
    /// The paper's rule-based strategy with the low-pass filter of eq. 13 ([`crate::ems`]).
    RuleBased(EmsParams),
    /// Equivalent-consumption minimisation ([`crate::ecms`]); with `ecms.s = None` the equivalence
    /// factor is found by bisection for charge sustaining ([`crate::ecms::ecms_charge_sustaining`]).
    Ecms {
        /// ECMS parameters.
        ecms: crate::ecms::EcmsParams,
        /// SoC₀ and the SoC window (the filter fields are not used).
        ems: EmsParams,
    },
    /// The globally optimal split by dynamic programming ([`crate::dp`]).
    Dp {
        /// Grid and penalties.
        dp: crate::dp::DpParams,
        /// SoC₀ and the SoC window (the filter fields are not used).
        ems: EmsParams,
    },
    /// A prescribed engine wheel power per step, W (one per demand step), applied within the limits
    /// as in [`crate::ecms`]: the motor takes the rest, the friction brakes what it cannot absorb.
    Prescribed {
        /// Engine wheel power request of each step, W.
        pwr_ice_w: &'a [f64],
        /// SoC₀ and the SoC window (the filter fields are not used).
        ems: EmsParams,
    },
}

/// Simulates `vehicle` under any [`ControllerSpec`] over a precomputed wheel demand.
///
/// ```
/// use hevco_sim::{cycle::DriveCycle, ems::EmsParams, sim::*, vehicle::*};
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// let demand = WheelDemand::new(&v.config.body, &DriveCycle::nedc());
/// let ems = EmsParams::default();
/// let rule = simulate_with(&v, &ControllerSpec::RuleBased(ems), &demand, &SimOptions::default()).unwrap();
/// assert_eq!(rule, simulate_demand(&v, &ems, &demand, &SimOptions::default()).unwrap());
/// // Engine off throughout: the motor drives alone.
/// let zeros = vec![0.0; demand.steps.len()];
/// let electric = simulate_with(&v, &ControllerSpec::Prescribed { pwr_ice_w: &zeros, ems }, &demand,
///     &SimOptions::default()).unwrap();
/// assert_eq!(electric.summary.fuel_g, 0.0);
/// ```
pub fn simulate_with(
    vehicle: &Vehicle,
    controller: &ControllerSpec<'_>,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    match controller {
        ControllerSpec::RuleBased(ems) => run_rules(vehicle, ems, demand, options),
        ControllerSpec::Ecms { ecms, ems } => {
            let ecms = StrategyConfig::Ecms { ecms: *ecms };
            ecms.run(vehicle, ems, demand, options).map(|run| run.result)
        }
        ControllerSpec::Dp { dp, ems } => {
            let dp = StrategyConfig::Dp { dp: *dp };
            dp.run(vehicle, ems, demand, options).map(|run| run.result)
        }
        ControllerSpec::Prescribed { pwr_ice_w, ems } => {
            ems.validate()?;
            if pwr_ice_w.len() != demand.steps.len() {
                return Err(SimError::invalid(
                    "prescribed pwr_ice_w",
                    format!("{} values", pwr_ice_w.len()),
                    format!(
                        "one per step of {}: {} values",
                        demand.cycle_name,
                        demand.steps.len()
                    ),
                ));
            }
            if let Some(idx) = pwr_ice_w.iter().position(|p| !p.is_finite()) {
                return Err(SimError::invalid(
                    format!("prescribed pwr_ice_w[{idx}]"),
                    pwr_ice_w[idx],
                    "a finite power, W",
                ));
            }
            let mut policy = PrescribedPolicy { pwr_ice_w };
            run_loop(vehicle, &mut policy, RunSetting::of(ems), demand, options)
        }
    }
}

/// Simulates `vehicle` with `ems` over a precomputed wheel demand (see [`simulate`]); the rule-based
/// case of [`simulate_with`].
pub fn simulate_demand(
    vehicle: &Vehicle,
    ems: &EmsParams,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    simulate_with(vehicle, &ControllerSpec::RuleBased(*ems), demand, options)
}

/// Runs `vehicle` over `demand` with the controller of `strategy` ([`StrategyConfig::run`]); `ems`
/// gives τ (rules only), SoC₀ and the SoC window (every controller).
///
/// ```
/// use hevco_sim::{control::StrategyConfig, cycle::DriveCycle, ems::*, sim::{run_controller, SimOptions}, vehicle::*};
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// let demand = WheelDemand::new(&v.config.body, &DriveCycle::nedc());
/// let config = StrategyConfig::defaults("ecms".parse().unwrap());
/// let run = run_controller(&v, &config, &EmsParams::default(), &demand, &SimOptions::default()).unwrap();
/// assert!(run.ecms_s.is_some());
/// ```
pub fn run_controller(
    vehicle: &Vehicle,
    strategy: &StrategyConfig,
    ems: &EmsParams,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<ControllerRun, SimError> {
    strategy.run(vehicle, ems, demand, options)
}

/// Runs `vehicle` over `demand` under the caller's own `controller` (any [`Controller`], also one
/// written outside this crate), through the time loop of the built-in controllers: monomorphised for
/// `C`, allocation-free per step, with the same energy books, constraints of eq. 21–23 and trace.
/// `ems` gives SoC₀, the SoC window the run is judged against and the plant's
/// [`crate::ems::Formulation`] (the pack's charging clamp under `bms`); its rule tuning is not used,
/// the controller holds its own. The controller's state carries over from any earlier run: build a
/// fresh one per run.
///
/// ```
/// use hevco_sim::{cycle::DriveCycle, ems::EmsParams, sim::*, step::*, vehicle::*};
/// /// Electric whenever the motor and pack can drive alone, else the engine makes up the rest.
/// struct ElectricFirst;
/// impl Controller for ElectricFirst {
///     fn decide(&mut self, ctx: &mut StepContext<'_, '_>) -> Split {
///         let shortfall_w = ctx.pwr_demand_w() - ctx.pwr_em_max_w();
///         ctx.split_for_engine_power(shortfall_w.max(0.0))
///     }
/// }
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// let demand = WheelDemand::new(&v.config.body, &DriveCycle::nedc());
/// let r = simulate_controller(&v, &EmsParams::default(), &mut ElectricFirst, &demand,
///     &SimOptions::default()).unwrap();
/// assert!(r.summary.energy_kwh.balance_residual.abs() < 1e-6);
/// assert!(r.summary.soc_final < r.summary.soc_initial);
/// ```
pub fn simulate_controller<C: Controller>(
    vehicle: &Vehicle,
    ems: &EmsParams,
    controller: &mut C,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    ems.validate()?;
    run_loop(vehicle, controller, RunSetting::of(ems), demand, options)
}
