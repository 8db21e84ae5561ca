//! The candidate engine powers of a step and what each costs, shared by the ECMS and the DP
//! (which choose among them; the rules compute their split directly).

use crate::battery::CellState;
use crate::layout::StepGearing;
use crate::powertrain::{EngineAvailability, Powertrain};

/// One candidate engine power of a step, with what it costs (used by the DP and the ECMS).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Candidate {
    /// Engine wheel power after the motor's torque limits moved power to or from it, W.
    pub(crate) pwr_ice_w: f64,
    /// Fuel rate, g/s.
    pub(crate) fuel_rate_g_s: f64,
    /// Cell terminal power (pack power / N), W; before the pack's own limits.
    pub(crate) pwr_cell_w: f64,
    /// Traction the engine and the motor's torque cannot deliver, W.
    pub(crate) pwr_unmet_w: f64,
}

/// What kind of step a demand step is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StepKind {
    /// The wheels stand: one candidate, everything off.
    Standstill,
    /// Positive wheel demand.
    Traction,
    /// Zero or negative wheel demand (braking or coasting).
    Braking,
}

/// Fills `out` with the candidate engine wheel powers of a step (the motor and the engine's gears of
/// the step's `gearing`, `avail` in the same): `n_control` points evenly from 0 to
/// the engine's maximum at this wheel speed, plus the demand itself when it lies inside (engine alone,
/// motor idle), in increasing order (the last is the engine's maximum). Each candidate is split as
/// [`StepContext::split_for_engine_power`] does, with the motor's torque limits (the pack's limits
/// depend on the state and are applied by the caller).
pub(crate) fn engine_candidates(
    pt: &Powertrain<'_>,
    step: &crate::vehicle::DemandStep,
    gearing: &StepGearing,
    n_control: usize,
    avail: &mut EngineAvailability<'_>,
    out: &mut Vec<Candidate>,
) -> StepKind {
    out.clear();
    let pwr_dem_w = step.pwr_wheel_w;
    let w_wheel = step.spd_wheel_rad_s;
    if w_wheel <= 0.0 {
        out.push(Candidate {
            pwr_cell_w: pt.pack_power_w(0.0) * pt.inv_n_cells,
            ..Default::default()
        });
        return StepKind::Standstill;
    }
    let pwr_ice_max_w = avail.max_power_w();
    let w_em = gearing.w_em;
    let (pwr_em_min_w, pwr_em_max_w) = pt.motor_torque_limits_w(gearing);
    let loc_em = pt.motor.locate_speed(w_em);
    let n = n_control.max(2);
    let kind = if pwr_dem_w > 0.0 {
        StepKind::Traction
    } else {
        StepKind::Braking
    };
    let mut push = |request_w: f64, out: &mut Vec<Candidate>| {
        let (mut pwr_ice_w, pwr_em_w, pwr_unmet_w);
        if kind == StepKind::Traction {
            pwr_ice_w = request_w;
            let mut em = pwr_dem_w - pwr_ice_w;
            if em > pwr_em_max_w {
                em = pwr_em_max_w;
                pwr_ice_w = (pwr_dem_w - em).min(pwr_ice_max_w);
            } else if em < pwr_em_min_w {
                em = pwr_em_min_w;
                pwr_ice_w = pwr_dem_w - em;
            }
            pwr_em_w = em;
            pwr_unmet_w = (pwr_dem_w - pwr_ice_w - pwr_em_w).max(0.0);
        } else {
            let room_w = (pwr_dem_w - pwr_em_min_w).max(0.0);
            pwr_ice_w = request_w.min(room_w).max(0.0);
            pwr_em_w = (pwr_dem_w - pwr_ice_w).max(pwr_em_min_w);
            pwr_unmet_w = 0.0;
        }
        let fuel_rate_g_s = if pwr_ice_w > 0.0 {
            pt.engine_point(w_wheel, pwr_ice_w, avail).fuel_rate
        } else {
            0.0
        };
        let pwr_inv_dc_w = if pwr_em_w != 0.0 {
            pt.motor_point(gearing, loc_em, pwr_em_w).pwr_inv_dc_w
        } else {
            0.0
        };
        out.push(Candidate {
            pwr_ice_w,
            fuel_rate_g_s,
            pwr_cell_w: pt.pack_power_w(pwr_inv_dc_w) * pt.inv_n_cells,
            pwr_unmet_w,
        });
    };
    let mut demand_pending = kind == StepKind::Traction && pwr_dem_w < pwr_ice_max_w;
    for j in 0..n {
        let request_w = pwr_ice_max_w * (j as f64 / (n - 1) as f64);
        if demand_pending && pwr_dem_w <= request_w {
            if pwr_dem_w < request_w {
                push(pwr_dem_w, out);
            }
            demand_pending = false;
        }
        push(request_w, out);
    }
    kind
}

/// The cell seen at one SoC: EMF `E = V_oc − V_cp`, `R_int`, chemical voltage `V_oc`, the pack's
/// terminal-power window with the time loop's margin, W per cell, and the terminal power at the
/// charging C-rate limit of eq. 23.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CellAt {
    pub(crate) emf_v: f64,
    pub(crate) ocv_v: f64,
    pub(crate) r_ohm: f64,
    pub(crate) pwr_min_w: f64,
    pub(crate) pwr_max_w: f64,
    /// Cell terminal power at the C-rate limit's current `I_f = c_min·C_Ah` (< 0) under `paper`
    /// (charging floor −∞), `E·I_f − R_int·I_f²`, W (no margin: the DP's candidate power is the one
    /// its forward run applies): a cell power below it breaks eq. 23.
    /// −∞ under `bms`, whose window (`pwr_min_w`) already ends at the limit.
    pub(crate) pwr_c_rate_w: f64,
}

impl CellAt {
    /// The cell in state `st` (the DP uses `v_cp_v = 0`).
    pub(crate) fn new(pt: &Powertrain<'_>, st: &CellState) -> Self {
        Self::with_limits(
            pt,
            st,
            &pt.cell
                .limits_located_with_floor(st, pt.cell.locate_soc(st.soc), pt.i_charge_floor_a),
        )
    }

    /// [`CellAt::new`] with the limits of `st` already computed.
    pub(crate) fn with_limits(pt: &Powertrain<'_>, st: &CellState, lim: &crate::battery::CellLimits) -> Self {
        let ocv_v = pt.cell.ocv_v(st.soc);
        let emf_v = ocv_v - st.v_cp_v;
        let r_ohm = pt.cell.r_int_ohm(st.soc);
        let i_f = pt.cell.charge_current_floor_a();
        Self {
            emf_v,
            ocv_v,
            r_ohm,
            pwr_min_w: lim.pwr_min_w * pt.margin,
            pwr_max_w: lim.pwr_max_w * pt.margin,
            pwr_c_rate_w: if pt.i_charge_floor_a.is_finite() {
                f64::NEG_INFINITY
            } else {
                emf_v * i_f - r_ohm * i_f * i_f
            },
        }
    }

    /// Cell current for a terminal power, A (the stable root, as in [`crate::battery`]).
    #[inline(always)]
    pub(crate) fn current_a(&self, pwr_w: f64) -> f64 {
        let disc = self.emf_v * self.emf_v - 4.0 * self.r_ohm * pwr_w;
        if disc >= 0.0 {
            2.0 * pwr_w / (self.emf_v + disc.sqrt())
        } else {
            self.emf_v / (2.0 * self.r_ohm)
        }
    }
}

/// What the pack makes of the cell power a candidate asks for (per cell, W).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PackPower {
    /// The cell power within the pack's window.
    pub(crate) pwr_w: f64,
    /// What the window refuses: in traction all of it (unmet traction or refused charging), in
    /// braking only what it refuses of a discharge (regeneration it cannot absorb goes to the
    /// friction brakes at no cost).
    pub(crate) excess_w: f64,
    /// Charging beyond the C-rate limit of eq. 23 (`pwr_c_rate_w − pwr_w` when positive): zero under
    /// `bms`, whose window ends at the limit; under `paper` the regeneration the rules would put into
    /// the pack beyond −3 C.
    pub(crate) c_rate_excess_w: f64,
}

/// The cell power a candidate asks for, within the pack's window, and what breaks a limit (see
/// [`PackPower`]). `strict`: in traction a candidate beyond the window or the C-rate limit is
/// infeasible (another candidate serves), except the last (most engine) one whose excess beyond the
/// discharge limit is unmet traction; in braking the friction brakes take what the window cannot
/// absorb and the charging beyond the C-rate limit is reported. Not strict: every candidate is
/// clamped, the excess penalised (used when no candidate is feasible).
#[inline(always)]
pub(crate) fn pack_power(
    kind: StepKind,
    cand: &Candidate,
    is_last: bool,
    cell: &CellAt,
    strict: bool,
) -> Option<PackPower> {
    let p = cand.pwr_cell_w;
    if kind == StepKind::Traction
        && strict
        && (p < cell.pwr_min_w || p < cell.pwr_c_rate_w || (p > cell.pwr_max_w && !is_last))
    {
        return None;
    }
    let clamped = p.max(cell.pwr_min_w).min(cell.pwr_max_w);
    let excess_w = if kind == StepKind::Traction {
        (p - clamped).abs()
    } else {
        (p - clamped).max(0.0)
    };
    Some(PackPower {
        pwr_w: clamped,
        excess_w,
        c_rate_excess_w: (cell.pwr_c_rate_w - clamped).max(0.0),
    })
}
