//! One step as a controller sees it: [`StepContext`] (the demand, the pack state, and the exact
//! limits of the engine, motor and pack, each computed only when asked for), the [`Split`] a
//! controller returns, and the [`Controller`] trait that the time loop ([`crate::time_loop`]) is
//! generic over. [`StepContext::split_for_engine_power`] is the shared split for a requested engine
//! power (ECMS, DP, prescribed powers, and any controller written outside this crate).
//!
//! ## The public surface (a controller of your own)
//!
//! A crate outside hevco-sim adds a controller by implementing [`Controller`] and running it with
//! [`crate::sim::simulate_controller`], which drives it through the same monomorphised time loop as
//! the built-in controllers (energy books, constraints, trace). What is public, and why no more:
//!
//! - [`StepContext`]'s *methods*: the step ([`StepContext::step_index`], [`StepContext::dt_s`],
//!   [`StepContext::pwr_demand_w`], the speeds), the pack's SoC at the start of the step, whether the
//!   engine ran at the end of the last one, and the exact wheel-side limits of the engine
//!   ([`StepContext::pwr_ice_max_w`]) and of the motor with the pack behind it
//!   ([`StepContext::pwr_em_max_w`], [`StepContext::pwr_em_min_w`]). Its *fields* stay `pub(crate)`:
//!   they are the loop's caches (axis cells, the cell's EMF and resistance, per-gear tables filled on
//!   demand) whose layout the loop's instruction count was tuned on, and which change with it.
//! - [`Split`] is opaque: a controller gets one only from [`StepContext::split_for_engine_power`],
//!   which keeps the engine and the motor within their limits and the step's power balance
//!   (`P_ice + P_em − P_friction + P_unmet = P_demand`, to rounding), so that a controller written elsewhere cannot
//!   make the energy books of the run disagree or drive a component past its map. Its getters read it.
//! - [`Controller`]: `decide`, and the speed hint [`Controller::EAGER_CELL_LIMITS`] (no effect on the
//!   results, see there).
//!
//! The faster comparisons the built-in rules use (`em_max_w` and friends: ±∞ when a limit provably
//! cannot bind) stay `pub(crate)`: their contract is tied to the rules' comparisons.

use crate::ems::Mode;
use crate::powertrain::{output_power_fast_w, EngineAvailability, Powertrain};
use crate::table::{fmax, fmin};

/// `a.min(b)`, exactly, written as a branch on the usual case `a < b` so that the result does not
/// wait for `b` when the branch is predicted (the motor's limit is rarely reached in pure-electric
/// driving, and computing it is a long chain through the pack state).
#[inline(always)]
pub(crate) fn min_predicted(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        min_slow(a, b)
    }
}

/// `a.max(b)`, exactly, as a branch on the usual case `a > b` (see [`min_predicted`]).
#[inline(always)]
pub(crate) fn max_predicted(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        max_slow(a, b)
    }
}

// Out of line so that the compiler keeps a real branch instead of a data-dependent select.
#[inline(never)]
pub(crate) fn min_slow(a: f64, b: f64) -> f64 {
    a.min(b)
}

#[inline(never)]
pub(crate) fn max_slow(a: f64, b: f64) -> f64 {
    a.max(b)
}

/// Power split of one step, wheel side, W: what [`Controller::decide`] returns.
///
/// Opaque outside the crate: a controller gets one from [`StepContext::split_for_engine_power`] (see
/// the module's notes), and reads it with the getters below. Within a split
/// `pwr_ice_w + pwr_em_w − pwr_friction_w + pwr_unmet_w` is the step's demand (to rounding).
#[derive(Debug, Clone, Copy)]
pub struct Split {
    pub(crate) pwr_ice_w: f64,
    pub(crate) pwr_em_w: f64,
    pub(crate) pwr_fric_w: f64,
    pub(crate) pwr_unmet_w: f64,
    pub(crate) mode: Mode,
}

impl Split {
    /// The engine's power at the wheel, W (≥ 0).
    #[inline]
    pub fn pwr_ice_w(&self) -> f64 {
        self.pwr_ice_w
    }

    /// The motor's power at the wheel, W (positive motoring, negative generating).
    #[inline]
    pub fn pwr_em_w(&self) -> f64 {
        self.pwr_em_w
    }

    /// The friction brakes' power, W (≥ 0 to rounding: what they dissipate).
    #[inline]
    pub fn pwr_friction_w(&self) -> f64 {
        self.pwr_fric_w
    }

    /// The traction demand that engine and motor together could not deliver, W (≥ 0).
    #[inline]
    pub fn pwr_unmet_w(&self) -> f64 {
        self.pwr_unmet_w
    }

    /// The step's operating mode.
    #[inline]
    pub fn mode(&self) -> Mode {
        self.mode
    }
}

/// What a controller sees at one step: the demand, the pack state, and the exact limits of the
/// engine, motor and pack (each computed only when asked for).
///
/// Outside the crate it is read through its methods (the fields are the loop's caches, see the
/// module's notes).
pub struct StepContext<'s, 'a> {
    pub(crate) pt: &'s Powertrain<'a>,
    /// Step index.
    pub(crate) step_idx: usize,
    pub(crate) step: &'s crate::vehicle::DemandStep,
    /// Pack (cell) state at the start of the step.
    pub(crate) st: crate::battery::CellState,
    pub(crate) w_em: f64,
    /// The step's gearing by the layout (motor speed `w_em`, a generating motor's conversion).
    pub(crate) gearing: crate::layout::StepGearing,
    pub(crate) loc_em: (usize, f64),
    pub(crate) em_on: bool,
    /// The pack's limits, filled before the step when the policy asks for them
    /// ([`Controller::EAGER_CELL_LIMITS`]); otherwise NaN, and [`StepContext::cell_pwr_max_w`] /
    /// [`StepContext::cell_pwr_min_w`] compute each side when a rule needs it.
    pub(crate) cell_lim: crate::battery::CellLimits,
    pub(crate) eager_lim: bool,
    /// `V_oc − V_cp` and `R_int` of the cell at the start of the step.
    pub(crate) cell_e: f64,
    pub(crate) cell_r: f64,
    /// Engine on at the end of the previous step; a controller may switch it off (starts are counted
    /// by the loop from it).
    pub(crate) engine_on: bool,
    pub(crate) avail: EngineAvailability<'s>,
}

impl StepContext<'_, '_> {
    /// The index of the step in the demand (0 for the first).
    #[inline(always)]
    pub fn step_index(&self) -> usize {
        self.step_idx
    }

    /// The step's length, s.
    #[inline(always)]
    pub fn dt_s(&self) -> f64 {
        self.step.dt_s
    }

    /// The power the wheels demand over the step, W (negative = braking).
    #[inline(always)]
    pub fn pwr_demand_w(&self) -> f64 {
        self.step.pwr_wheel_w
    }

    /// The vehicle's speed at the end of the step, m/s.
    #[inline(always)]
    pub fn speed_mps(&self) -> f64 {
        self.step.speed_mps
    }

    /// The vehicle's mean speed over the step, m/s.
    #[inline(always)]
    pub fn speed_mean_mps(&self) -> f64 {
        self.step.speed_mean_mps
    }

    /// The wheels' speed at the step's mean speed, rad/s (≤ 0: the vehicle stands).
    #[inline(always)]
    pub fn spd_wheel_rad_s(&self) -> f64 {
        self.step.spd_wheel_rad_s
    }

    /// The motor's shaft speed over the step, rad/s (by the powertrain's layout).
    #[inline(always)]
    pub fn spd_em_rad_s(&self) -> f64 {
        self.w_em
    }

    /// The pack's state of charge at the start of the step (fraction 0–1).
    #[inline(always)]
    pub fn soc(&self) -> f64 {
        self.st.soc
    }

    /// Whether the engine ran at the end of the previous step (false before the first): the loop
    /// counts a start when a split gives engine power after a step without.
    #[inline(always)]
    pub fn engine_on(&self) -> bool {
        self.engine_on
    }

    /// The engine's largest power at the wheel at this step's speed, over the gears it may use, W
    /// (0 when the vehicle stands).
    #[inline]
    pub fn pwr_ice_max_w(&mut self) -> f64 {
        self.avail.max_power_w()
    }

    /// The motor's largest motoring power at the wheel, W (≥ 0): the least of its torque limit and
    /// what the pack can deliver now through the DC-DC converter and the inverter (auxiliaries
    /// served first), at the map's efficiency.
    #[inline]
    pub fn pwr_em_max_w(&self) -> f64 {
        self.em_max_with(None)
    }

    /// The motor's largest generating power at the wheel, W (≤ 0): the least in magnitude of its
    /// generating torque limit and what the pack can take now (its voltage limit, and under the
    /// `bms` formulation its charging C-rate limit).
    #[inline]
    pub fn pwr_em_min_w(&self) -> f64 {
        self.em_min_with(None)
    }

    /// The cell's largest discharge power in the present state, W.
    #[inline(always)]
    pub(crate) fn cell_pwr_max_w(&self) -> f64 {
        if self.eager_lim {
            self.cell_lim.pwr_max_w
        } else {
            let r = self.cell_r;
            self.pt.cell.pwr_max_from(self.st.soc, self.cell_e, r, 1.0 / r)
        }
    }

    /// The cell's largest charge power in the present state (≤ 0), W.
    #[inline(always)]
    pub(crate) fn cell_pwr_min_w(&self) -> f64 {
        if self.eager_lim {
            self.cell_lim.pwr_min_w
        } else {
            let r = self.cell_r;
            self.pt
                .cell
                .pwr_min_with_floor(self.st.soc, self.cell_e, r, 1.0 / r, self.pt.i_charge_floor_a)
        }
    }

    /// Motoring limit at the wheel (pack → bus → inverter → motor shaft → wheel). `eta_shaft` = None
    /// iterates on the map's efficiency (the exact limit); Some(η) uses η throughout (a bound).
    #[inline(always)]
    pub(crate) fn em_max_with(&self, eta_shaft: Option<f64>) -> f64 {
        let pt = self.pt;
        if !self.em_on {
            return 0.0;
        }
        let w_em = self.w_em;
        let trq_max = pt.motor.max_torque_nm(w_em);
        let pwr_bus_w = output_power_fast_w(
            self.cell_pwr_max_w() * pt.margin * pt.n_cells,
            pt.eta_dcdc,
            pt.inv_eta_dcdc,
        ) - pt.aux_w;
        let pwr_elec_w = fmax(output_power_fast_w(pwr_bus_w, pt.eta_inv, pt.inv_eta_inv), 0.0);
        let pwr_shaft_w = match eta_shaft {
            Some(eta) => fmin(trq_max * w_em, pwr_elec_w * eta),
            None => {
                let mut pwr_shaft_w = fmin(trq_max * w_em, pwr_elec_w * 0.9);
                for _ in 0..2 {
                    let eta = pt.motor.efficiency_located(self.loc_em, pwr_shaft_w / w_em);
                    pwr_shaft_w = fmin(trq_max * w_em, pwr_elec_w * eta);
                }
                pwr_shaft_w
            }
        };
        output_power_fast_w(pwr_shaft_w, pt.eta_red, self.gearing.gen_out)
    }

    /// Generating limit at the wheel (wheel → shaft → motor → inverter → bus → pack), see
    /// [`StepContext::em_max_with`].
    #[inline(always)]
    pub(crate) fn em_min_with(&self, eta_shaft: Option<f64>) -> f64 {
        let pt = self.pt;
        if !self.em_on {
            return 0.0;
        }
        let w_em = self.w_em;
        let trq_min = pt.motor.max_gen_torque_nm(w_em);
        let pwr_bus_w = output_power_fast_w(
            self.cell_pwr_min_w() * pt.margin * pt.n_cells,
            pt.eta_dcdc,
            pt.inv_eta_dcdc,
        ) - pt.aux_w;
        let pwr_elec_w = fmin(output_power_fast_w(pwr_bus_w, pt.eta_inv, pt.inv_eta_inv), 0.0);
        let pwr_shaft_w = match eta_shaft {
            Some(eta) => fmax(trq_min * w_em, pwr_elec_w / eta),
            None => {
                let mut pwr_shaft_w = fmax(trq_min * w_em, pwr_elec_w / 0.9);
                for _ in 0..2 {
                    let eta = pt.motor.efficiency_located(self.loc_em, pwr_shaft_w / w_em);
                    pwr_shaft_w = fmax(trq_min * w_em, pwr_elec_w / eta);
                }
                pwr_shaft_w
            }
        };
        output_power_fast_w(pwr_shaft_w, pt.eta_red, self.gearing.gen_out)
    }

    // Bounds without the efficiency lookups: every interpolated η lies in [η_lo, η_hi] (the grid's
    // range, widened by a relative 1e-12 for the rounding of the interpolation). Each expression
    // above is monotone in η (and rounding is monotone), so `em_max_with(Some(η_lo))` ≤ the exact
    // motoring limit and `em_min_with(Some(η_hi))` ≥ the exact generating limit. When the demand
    // lies strictly inside these bounds the limit cannot bind, and every rule that compares with it
    // gives the same outcome with ±∞ in its place: the exact limit is then not computed.

    /// The motoring limit as seen by a comparison with `pwr_w` (+∞ when it provably does not bind).
    #[inline(always)]
    pub(crate) fn em_max_w(&self, pwr_w: f64) -> f64 {
        if pwr_w < self.em_max_with(Some(self.pt.eta_lo)) {
            f64::INFINITY
        } else {
            self.em_max_with(None)
        }
    }

    /// The generating limit as seen by a comparison with `pwr_w` (−∞ when it provably does not bind).
    #[inline(always)]
    pub(crate) fn em_min_w(&self, pwr_w: f64) -> f64 {
        if pwr_w > self.em_min_with(Some(self.pt.eta_hi)) {
            f64::NEG_INFINITY
        } else {
            self.em_min_with(None)
        }
    }

    /// The split for a requested engine wheel power `pwr_ice_req_w` (used by every controller except
    /// the rules): the engine gives `clamp(request, 0, P_ice,max)`, the motor the rest within its and
    /// the pack's limits; when the motor cannot take its share the engine takes over (traction) or
    /// gives less (charging); in braking the engine may only charge what the motor can absorb with
    /// the braking power, and the friction brakes take the rest. Unmet traction is recorded.
    ///
    /// This is how a controller outside the crate makes its [`Split`]: `0.0` drives electrically
    /// (regenerates when braking); a request above zero while braking charges the pack from the
    /// engine by what the motor can absorb beside the braking power. A split without engine power
    /// leaves the engine off.
    #[inline]
    pub fn split_for_engine_power(&mut self, pwr_ice_req_w: f64) -> Split {
        let pwr_dem_w = self.step.pwr_wheel_w;
        let (mut pwr_ice_w, mut pwr_em_w, mut pwr_fric_w, mut pwr_unmet_w) = (0.0, 0.0, 0.0, 0.0);
        let mode;
        if self.step.spd_wheel_rad_s <= 0.0 {
            mode = Mode::Standstill;
        } else if pwr_dem_w > 0.0 {
            let pwr_ice_max_w = self.avail.max_power_w();
            pwr_ice_w = pwr_ice_req_w.clamp(0.0, pwr_ice_max_w);
            pwr_em_w = pwr_dem_w - pwr_ice_w;
            let pwr_em_max_w = self.em_max_w(pwr_em_w);
            if pwr_em_w > pwr_em_max_w {
                pwr_em_w = pwr_em_max_w;
                pwr_ice_w = (pwr_dem_w - pwr_em_w).min(pwr_ice_max_w);
            } else {
                let pwr_em_min_w = self.em_min_w(pwr_em_w);
                if pwr_em_w < pwr_em_min_w {
                    pwr_em_w = pwr_em_min_w;
                    pwr_ice_w = pwr_dem_w - pwr_em_w;
                }
            }
            pwr_unmet_w = (pwr_dem_w - pwr_ice_w - pwr_em_w).max(0.0);
            mode = Mode::of_traction(pwr_ice_w, pwr_em_w);
        } else {
            let pwr_em_min_w;
            if pwr_ice_req_w > 0.0 {
                pwr_em_min_w = self.em_min_with(None);
                let pwr_ice_max_w = self.avail.max_power_w();
                let room_w = (pwr_dem_w - pwr_em_min_w).max(0.0);
                pwr_ice_w = pwr_ice_req_w.min(pwr_ice_max_w).min(room_w).max(0.0);
            } else {
                pwr_em_min_w = self.em_min_w(pwr_dem_w);
            }
            pwr_em_w = (pwr_dem_w - pwr_ice_w).max(pwr_em_min_w);
            pwr_fric_w = pwr_ice_w + pwr_em_w - pwr_dem_w;
            mode = if pwr_ice_w > 0.0 {
                Mode::HybridCharging
            } else {
                Mode::RegenerativeBraking
            };
        }
        if pwr_ice_w <= 0.0 {
            self.engine_on = false;
        }
        Split {
            pwr_ice_w,
            pwr_em_w,
            pwr_fric_w,
            pwr_unmet_w,
            mode,
        }
    }
}

/// A controller's per-step decision, called by the time loop ([`crate::time_loop`] is generic over
/// it, so each controller gets its own monomorphised loop without dynamic dispatch). The built-in
/// controllers implement it in [`crate::control`]; a crate of its own runs one with
/// [`crate::sim::simulate_controller`] (an example: `crates/hevco-sim/examples/thermostat/`).
///
/// `decide` is called once per step, in order, from the first; the controller keeps whatever state
/// it needs in `self` (a filter, a hysteresis), and should not allocate (the loop allocates nothing
/// per step).
pub trait Controller {
    /// A speed hint, with no effect on the results (the same bits either way): true computes the
    /// pack's power limits before every step, worth it when `decide` needs them at nearly every step;
    /// false computes each side only when [`StepContext::pwr_em_max_w`],
    /// [`StepContext::pwr_em_min_w`] or [`StepContext::split_for_engine_power`] asks for it.
    const EAGER_CELL_LIMITS: bool = true;

    /// The split of step [`StepContext::step_index`].
    fn decide(&mut self, ctx: &mut StepContext<'_, '_>) -> Split;
}
