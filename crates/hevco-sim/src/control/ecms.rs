//! ECMS: the equivalent-consumption-minimisation strategy, a causal controller that approaches the
//! optimum of [`crate::dp`] with one tuned number.
//!
//! **Rule** (Paganelli, Delprat, Guerra, Rimaux & Santin, *Equivalent consumption minimization
//! strategy for parallel hybrid powertrains*, IEEE 55th Vehicular Technology Conference, VTC Spring 2002):
//! each step, among the candidate engine wheel powers `u` (as in [`crate::dp`]: `n_candidates`
//! points from 0 to the engine's maximum at that speed, plus the demand itself), choose the one that
//! minimises the equivalent fuel power
//! `P_eq(u) = ṁ_f(u)·LHV + s(SoC)·P_chem(u)`, with `P_chem = N·V_oc·I` the **chemical** power of the
//! pack (positive when discharging; the current `I` from the cell's actual state, polarisation
//! included), so that `s` weighs exactly the charge that the SoC counts. The motor takes the rest of
//! the demand within its and the pack's limits (candidates beyond the pack's window are infeasible in
//! traction; in braking the friction brakes take what the pack cannot absorb); traction not delivered
//! costs `unmet_penalty` W per W.
//!
//! **Engine starts**: with `[engine] start_fuel_g` > 0 a candidate that runs an engine that is off
//! also pays the start's fuel power over the step, `m_start·LHV/Δt` (0 by default: starts are free).
//!
//! **SoC correction**: `s(SoC) = s·(1 − k·x³)` with `x = (SoC − SoC_target)/((SoC_max − SoC_min)/2)`
//! (k = [`EcmsParams::soc_correction`], default 0.5): the battery becomes dearer below the target and
//! cheaper above it, which keeps the SoC inside its window on long cycles without changing the
//! charge-sustaining s much.
//!
//! **Equivalence factor**: `SoC_f − SoC₀` grows with s (a dearer battery is charged more), so
//! [`ecms_charge_sustaining`] finds s by bisection in `[s_min, s_max]` = [0.5, 20] until
//! `|SoC_f − SoC₀| ≤ ε₀/3` (≈ 12 runs); s = 3.1–3.3 for the paper's designs, close to
//! `1/(η_engine·η_electric)`.
//!
//! **Measured** (`cargo test --release -p hevco-sim --test ecms -- --nocapture`): ECMS is within
//! 0.05–1.4 % of the DP optimum on the NEDC and the shared cycles for the "before" and a small design
//! (it ends near SoC₀, the DP up to ε₀/2 lower), and 9–31 % below the rules at their best τ. The
//! whole bisection on the NEDC takes ≈ 20 ms (`cargo bench -p hevco-sim --bench dp`).
//!
//! **Eq. 23.** Like the DP, the ECMS follows the formulation by default
//! ([`EcmsParams::hard_c_rate_limit`] `None`, [`crate::ems::EmsParams::for_planner`]): under `paper`
//! braking goes to the pack as the rules' regenerative-braking mode has it and a candidate whose cell
//! power lies beyond the −3 C power pays `unmet_penalty` W per W beyond it, so eq. 23 is a constraint
//! the run is measured against; under `bms` (or with `hard_c_rate_limit = true`) charging is clamped
//! at −3 C and the friction brakes take the rest.

use serde::{Deserialize, Serialize};

use crate::control::candidates::{engine_candidates, pack_power, Candidate, CellAt, PackPower};
use crate::ems::EmsParams;
use crate::error::{check_positive, check_range, SimError};
use crate::results::{SimOptions, SimResult};
use crate::step::{Controller, Split, StepContext};
use crate::time_loop::{run_loop, RunSetting};
use crate::vehicle::{Vehicle, WheelDemand};

/// Parameters of the ECMS.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EcmsParams {
    /// Equivalence factor s (dimensionless: W of fuel power per W of chemical battery power);
    /// `None` (default) = found by bisection for charge sustaining ([`ecms_charge_sustaining`]).
    pub s: Option<f64>,
    /// Engine-power candidates per step, from 0 to the engine's maximum (default 51; the demand
    /// itself is added when it lies inside).
    pub n_candidates: usize,
    /// SoC correction k of `s(SoC) = s·(1 − k·x³)`, `x = (SoC − SoC_target)/((SoC_max − SoC_min)/2)`
    /// (default 0.5; 0 = constant s).
    pub soc_correction: f64,
    /// Lowest s of the bisection bracket (default 0.5).
    pub s_min: f64,
    /// Highest s of the bisection bracket (default 20).
    pub s_max: f64,
    /// Largest number of runs of the bisection (default 40).
    pub max_iterations: usize,
    /// The bisection stops when `|SoC_f − SoC₀|` is below this fraction of ε₀ (default 1/3).
    pub cs_tolerance_fraction: f64,
    /// Penalty on traction not delivered, W of fuel power per W (default 100); also on cell power
    /// beyond the −3 C power when eq. 23 is a constraint (`paper`, not clamped).
    pub unmet_penalty: f64,
    /// Take eq. 23 as a hard limit on the pack (charging clamped at −3 C, friction brakes beyond):
    /// `Some(true)` whatever the formulation; `None` (default) or `Some(false)` as the formulation has
    /// it ([`crate::ems::EmsParams::planner_clamps`]: `bms` clamps, `paper` measures).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hard_c_rate_limit: Option<bool>,
}

impl Default for EcmsParams {
    fn default() -> Self {
        Self {
            s: None,
            n_candidates: 51,
            soc_correction: 0.5,
            s_min: 0.5,
            s_max: 20.0,
            max_iterations: 40,
            cs_tolerance_fraction: 1.0 / 3.0,
            unmet_penalty: 100.0,
            hard_c_rate_limit: None,
        }
    }
}

impl EcmsParams {
    /// Checks every field (messages name `ecms.<key>`).
    pub fn validate(&self) -> Result<(), SimError> {
        if let Some(s) = self.s {
            check_range("ecms.s", s, 1e-3, 1e3, "(W fuel per W battery)")?;
        }
        check_range(
            "ecms.n_candidates",
            self.n_candidates as f64,
            2.0,
            10_000.0,
            "points",
        )?;
        check_range("ecms.soc_correction", self.soc_correction, 0.0, 10.0, "")?;
        check_range("ecms.s_min", self.s_min, 1e-3, 1e3, "")?;
        check_range("ecms.s_max", self.s_max, 1e-3, 1e3, "")?;
        if self.s_min >= self.s_max {
            return Err(SimError::invalid(
                "ecms.s_min",
                self.s_min,
                format!("a value below ecms.s_max = {}", self.s_max),
            ));
        }
        check_range(
            "ecms.max_iterations",
            self.max_iterations as f64,
            2.0,
            1000.0,
            "runs",
        )?;
        check_range(
            "ecms.cs_tolerance_fraction",
            self.cs_tolerance_fraction,
            1e-3,
            1.0,
            "(fraction of ε₀)",
        )?;
        check_positive("ecms.unmet_penalty", self.unmet_penalty, "")?;
        Ok(())
    }
}

/// Outcome of [`ecms_charge_sustaining`].
#[derive(Debug, Clone, PartialEq)]
pub struct EcmsRun {
    /// The equivalence factor used.
    pub s: f64,
    /// The run with it.
    pub result: SimResult,
    /// Runs made by the bisection (including the two ends of the bracket).
    pub iterations: usize,
}

struct EcmsPolicy {
    params: EcmsParams,
    s: f64,
    soc_target: f64,
    inv_half_window: f64,
    lhv_j_per_g: f64,
    candidates: Vec<Candidate>,
}

impl Controller for EcmsPolicy {
    fn decide(&mut self, ctx: &mut StepContext<'_, '_>) -> Split {
        let pt = ctx.pt;
        let kind = engine_candidates(
            pt,
            ctx.step,
            &ctx.gearing,
            self.params.n_candidates,
            &mut ctx.avail,
            &mut self.candidates,
        );
        let cell = CellAt::with_limits(pt, &ctx.st, &ctx.cell_lim);
        let x = (ctx.st.soc - self.soc_target) * self.inv_half_window;
        let s_eff = self.s * (1.0 - self.params.soc_correction * x * x * x);
        let last = self.candidates.len() - 1;
        // A start's fuel (`[engine] start_fuel_g`, 0 by default) as fuel power over the step, charged
        // to every candidate that runs an engine that is off.
        let start_cost_w = if ctx.engine_on {
            0.0
        } else {
            pt.start_fuel_g * self.lhv_j_per_g / ctx.step.dt_s
        };
        let mut best = (f64::INFINITY, usize::MAX);
        for strict in [true, false] {
            for (j, cand) in self.candidates.iter().enumerate() {
                // Clamped (`bms`, or the hard limit) the window ends at the C-rate limit, so
                // `c_rate_excess_w` is zero; under `paper` it is the charging beyond −3 C.
                let Some(PackPower {
                    pwr_w,
                    excess_w,
                    c_rate_excess_w,
                }) = pack_power(kind, cand, j == last, &cell, strict)
                else {
                    continue;
                };
                let pwr_chem_w = cell.ocv_v * cell.current_a(pwr_w) * pt.n_cells;
                let start_w = if cand.pwr_ice_w > 0.0 { start_cost_w } else { 0.0 };
                let cost_w = cand.fuel_rate_g_s * self.lhv_j_per_g
                    + start_w
                    + s_eff * pwr_chem_w
                    + self.params.unmet_penalty
                        * (cand.pwr_unmet_w + (excess_w + c_rate_excess_w) * pt.n_cells);
                if cost_w < best.0 {
                    best = (cost_w, j);
                }
            }
            if best.1 != usize::MAX {
                break;
            }
        }
        let request_w = self.candidates.get(best.1).map_or(0.0, |c| c.pwr_ice_w);
        ctx.split_for_engine_power(request_w)
    }
}

/// One ECMS run with equivalence factor `s`.
pub(crate) fn simulate_ecms(
    vehicle: &Vehicle,
    params: &EcmsParams,
    s: f64,
    ems: &EmsParams,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    params.validate()?;
    ems.validate()?;
    check_range("ecms.s", s, 1e-3, 1e3, "(W fuel per W battery)")?;
    let ems = &ems.for_planner(params.hard_c_rate_limit);
    let mut policy = EcmsPolicy {
        params: *params,
        s,
        soc_target: ems.rules.soc_target,
        inv_half_window: 2.0 / (ems.window.soc_max - ems.window.soc_min),
        lhv_j_per_g: vehicle.engine.map().fuel_lhv_j_per_g(),
        candidates: Vec::with_capacity(params.n_candidates + 1),
    };
    run_loop(vehicle, &mut policy, RunSetting::of(ems), demand, options)
}

/// The ECMS with its equivalence factor found by bisection on `SoC_f − SoC₀` (which grows with s:
/// a dearer battery is charged more) so that the run is charge-sustaining. With `params.s = Some(s)`
/// it is one run with that s.
///
/// ```
/// use hevco_sim::{cycle::DriveCycle, ecms::*, ems::EmsParams, sim::SimOptions, vehicle::*};
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// let demand = WheelDemand::new(&v.config.body, &DriveCycle::nedc());
/// let run = ecms_charge_sustaining(&v, &EcmsParams::default(), &EmsParams::default(), &demand,
///     &SimOptions::default()).unwrap();
/// assert!(run.result.summary.constraints.charge_sustaining.ok);
/// ```
pub fn ecms_charge_sustaining(
    vehicle: &Vehicle,
    params: &EcmsParams,
    ems: &EmsParams,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<EcmsRun, SimError> {
    params.validate()?;
    let run = |s: f64| simulate_ecms(vehicle, params, s, ems, demand, options);
    if let Some(s) = params.s {
        return Ok(EcmsRun {
            s,
            result: run(s)?,
            iterations: 1,
        });
    }
    let tolerance = params.cs_tolerance_fraction * options.limits.charge_sustaining_eps;
    let delta = |r: &SimResult| r.summary.soc_final - r.summary.soc_initial;
    let (mut s_lo, mut s_hi) = (params.s_min, params.s_max);
    let r_lo = run(s_lo)?;
    let mut iterations = 1;
    if delta(&r_lo) >= -tolerance {
        // Even the cheapest battery is charged: the lowest s is the closest to sustaining.
        return Ok(EcmsRun {
            s: s_lo,
            result: r_lo,
            iterations,
        });
    }
    let r_hi = run(s_hi)?;
    iterations += 1;
    if delta(&r_hi) <= tolerance {
        return Ok(EcmsRun {
            s: s_hi,
            result: r_hi,
            iterations,
        });
    }
    let mut best = if delta(&r_lo).abs() <= delta(&r_hi).abs() {
        (s_lo, r_lo)
    } else {
        (s_hi, r_hi)
    };
    while iterations < params.max_iterations {
        let s_mid = 0.5 * (s_lo + s_hi);
        let r_mid = run(s_mid)?;
        iterations += 1;
        let d = delta(&r_mid);
        let done = d.abs() <= tolerance;
        if d.abs() < delta(&best.1).abs() {
            best = (s_mid, r_mid);
        }
        if done {
            break;
        }
        if d < 0.0 {
            s_lo = s_mid;
        } else {
            s_hi = s_mid;
        }
    }
    Ok(EcmsRun {
        s: best.0,
        result: best.1,
        iterations,
    })
}
