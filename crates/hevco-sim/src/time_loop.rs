//! The backward-facing time loop, generic over the [`Controller`] of a run (one monomorphised loop per
//! controller, no dynamic dispatch per step): each step it asks the controller for a [`Split`], runs the
//! engine and motor paths of [`crate::powertrain`] and the cell step of [`crate::battery`], fills the
//! energy books, tracks SoC and C-rate, and at the end grades the constraints of eq. 21–23
//! ([`crate::results`]). The loop allocates nothing per step; a [`Trace`] is filled only when asked
//! for, into vectors reserved before the loop.

use crate::ems::{EmsParams, Mode};
use crate::error::SimError;
use crate::powertrain::Powertrain;
use crate::results::{
    ConstraintCheck, Constraints, EnergyBooks, PowerDemandCheck, SimOptions, SimResult, SimSummary, Trace,
};
use crate::step::{Controller, Split, StepContext};
use crate::table::{fmax, fmin};
use crate::vehicle::{Vehicle, WheelDemand};

pub(crate) const J_PER_KWH: f64 = 3.6e6;

/// The time loop under a controller `policy`; `ems` gives SoC₀ and the SoC window of the constraints.
pub(crate) fn run_loop<P: Controller>(
    vehicle: &Vehicle,
    policy: &mut P,
    ems: &EmsParams,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    // One loop per case, so that the loop without a trace stores nothing to the heap.
    if options.record_trace {
        run_loop_traced::<P, true>(vehicle, policy, ems, demand, options)
    } else {
        run_loop_traced::<P, false>(vehicle, policy, ems, demand, options)
    }
}

/// [`run_loop`] with the trace recorded exactly when `TRACE` (= `options.record_trace`).
fn run_loop_traced<P: Controller, const TRACE: bool>(
    vehicle: &Vehicle,
    policy: &mut P,
    ems: &EmsParams,
    demand: &WheelDemand,
    options: &SimOptions,
) -> Result<SimResult, SimError> {
    let limits = options.limits;
    let pt = Powertrain::new(vehicle, ems.formulation);
    let engine = pt.engine;
    let motor = pt.motor;
    let cell = pt.cell;
    let n_cells = pt.n_cells;
    let inv_n_cells = pt.inv_n_cells;
    let inv_capacity_ah = 1.0 / pt.capacity_ah;

    let n = demand.steps.len();
    let mut trace = TRACE.then(|| {
        let mut t = Trace::with_capacity(n);
        // The cycle's first sample: the first step ends at time_s[0] after dt, and its mean speed is the
        // mean of the speeds at its two ends.
        t.start = demand.steps.first().map(|first| crate::results::TraceStart {
            time_s: demand.time_s[0] - first.dt_s,
            speed_mps: (2.0 * first.speed_mean_mps - first.speed_mps).max(0.0),
            soc: ems.soc_initial,
        });
        t
    });
    let mut st = crate::battery::CellState {
        soc: ems.soc_initial,
        v_cp_v: 0.0,
    };
    let mut books = EnergyBooks::default();
    let (mut soc_lo, mut soc_hi) = (st.soc, st.soc);
    let (mut c_lo, mut c_hi) = (0.0f64, 0.0f64);
    let mut fuel_g = 0.0;
    let mut unmet_steps = 0usize;
    let mut mode_time_s = [0.0f64; 7];
    let mut engine_on = false;
    let mut engine_starts = 0usize;
    let mut gear_pwr = [0.0f64; 16];
    let mut trq_full_nm = [0.0f64; 16];
    let mut rc_decay = crate::battery::ExpCache::default();
    let mut soc_cell = 0usize;

    for (i, step) in demand.steps.iter().enumerate() {
        let dt = step.dt_s;
        let pwr_dem_w = step.pwr_wheel_w;
        let w_wheel = step.spd_wheel_rad_s;
        let w_em = pt.motor_speed(w_wheel);
        let loc_soc = cell.locate_soc_from(st.soc, soc_cell);
        soc_cell = loc_soc.0;
        let loc_em = motor.locate_speed(w_em);
        let em_on = pt.motor_on(w_em);
        let (v_oc, r_int) = cell.ocv_r_located(loc_soc);
        let cell_lim = if P::EAGER_CELL_LIMITS {
            cell.limits_located_with_floor(&st, loc_soc, pt.i_charge_floor_a)
        } else {
            crate::battery::CellLimits {
                pwr_max_w: f64::NAN,
                pwr_min_w: f64::NAN,
            }
        };
        let mut ctx = StepContext {
            pt: &pt,
            step_idx: i,
            step,
            st,
            w_em,
            loc_em,
            em_on,
            cell_lim,
            eager_lim: P::EAGER_CELL_LIMITS,
            cell_e: v_oc - st.v_cp_v,
            cell_r: r_int,
            engine_on,
            avail: pt.availability(w_wheel, &mut gear_pwr, &mut trq_full_nm),
        };
        let Split {
            pwr_ice_w,
            pwr_em_w,
            pwr_fric_w,
            mut pwr_unmet_w,
            mode,
        } = policy.decide(&mut ctx);
        engine_on = ctx.engine_on;
        let gears_filled = ctx.avail.filled;
        if pwr_ice_w > 0.0 {
            if !engine_on {
                engine_starts += 1;
            }
            engine_on = true;
        } else if mode != Mode::PureElectric {
            engine_on = false;
        }

        // Engine path.
        let (mut gear, mut w_ice, mut trq_ice, mut fuel_rate) = (0u8, 0.0, 0.0, 0.0);
        if pwr_ice_w > 0.0 {
            // The gears the controller filled are not looked up again.
            let mut avail = pt.availability(w_wheel, &mut gear_pwr, &mut trq_full_nm);
            avail.filled = gears_filled;
            let point = pt.engine_point(w_wheel, pwr_ice_w, &mut avail);
            w_ice = point.w_ice;
            trq_ice = point.trq_ice;
            fuel_rate = point.fuel_rate;
            gear = (point.gear_idx + 1) as u8;
            let pwr_gb_in_w = point.pwr_gb_in_w;
            let nrg_fuel_j = fuel_rate * dt * engine.map().fuel_lhv_j_per_g();
            let pwr_shaft_w = trq_ice * w_ice;
            fuel_g += fuel_rate * dt;
            books.fuel += nrg_fuel_j;
            books.loss_engine += nrg_fuel_j - pwr_shaft_w * dt;
            books.loss_clutch += (pwr_shaft_w - pwr_gb_in_w) * dt;
            books.loss_gearbox += (pwr_gb_in_w - pwr_ice_w) * dt;
        }

        // Motor path.
        let mut trq_em = 0.0;
        let mut pwr_inv_dc_w = 0.0;
        if pwr_em_w != 0.0 {
            let point = pt.motor_point(w_em, loc_em, pwr_em_w);
            trq_em = point.trq_em;
            pwr_inv_dc_w = point.pwr_inv_dc_w;
            books.loss_reduction += (point.pwr_shaft_w - pwr_em_w) * dt;
            books.loss_motor += (point.pwr_elec_w - point.pwr_shaft_w) * dt;
            books.loss_inverter += (pwr_inv_dc_w - point.pwr_elec_w) * dt;
        }
        let pwr_bus_w = pwr_inv_dc_w + pt.aux_w;
        let pwr_batt_w = pt.pack_power_w(pwr_inv_dc_w);
        books.loss_dcdc += (pwr_batt_w - pwr_bus_w) * dt;
        books.aux += pt.aux_w * dt;
        let cs = cell.step_with(
            &mut st,
            loc_soc,
            v_oc,
            r_int,
            pwr_batt_w * inv_n_cells,
            dt,
            &mut rc_decay,
        );
        let pwr_chem_w = cs.pwr_chem_w * n_cells;
        if pwr_chem_w >= 0.0 {
            books.battery_out += pwr_chem_w * dt;
        } else {
            books.battery_in -= pwr_chem_w * dt;
        }
        books.loss_battery += cs.pwr_loss_w * n_cells * dt;
        // A request beyond the cell's physical maximum is delivered short: book it as unmet traction.
        pwr_unmet_w += cs.pwr_short_w * n_cells;

        if pwr_dem_w > 0.0 {
            books.traction_wheel += pwr_dem_w * dt;
        } else {
            books.braking_wheel += pwr_dem_w * dt;
        }
        books.friction_brake += pwr_fric_w * dt;
        books.unmet += pwr_unmet_w * dt;
        if pwr_unmet_w > limits.unmet_tolerance_w {
            unmet_steps += 1;
        }
        let c_rate = cs.current_a * inv_capacity_ah;
        c_lo = fmin(c_lo, c_rate);
        c_hi = fmax(c_hi, c_rate);
        soc_lo = fmin(soc_lo, st.soc);
        soc_hi = fmax(soc_hi, st.soc);
        mode_time_s[mode as usize] += dt;

        if let Some(tr) = trace.as_mut().filter(|_| TRACE) {
            tr.time_s.push(demand.time_s[i]);
            tr.speed_mps.push(step.speed_mps);
            tr.pwr_demand_w.push(pwr_dem_w);
            tr.pwr_ice_w.push(pwr_ice_w);
            tr.pwr_em_w.push(pwr_em_w);
            tr.pwr_friction_w.push(pwr_fric_w);
            tr.pwr_batt_w.push(pwr_batt_w);
            tr.soc.push(st.soc);
            tr.c_rate.push(c_rate);
            tr.mode.push(mode as u8);
            tr.gear.push(gear);
            tr.spd_ice_rad_s.push(w_ice);
            tr.trq_ice_nm.push(trq_ice);
            tr.trq_em_nm.push(trq_em);
            tr.fuel_rate_g_s.push(fuel_rate);
        }
    }

    let sources = books.fuel + books.battery_out - books.battery_in;
    let sinks = books.traction_wheel - books.unmet
        + books.braking_wheel
        + books.friction_brake
        + books.loss_engine
        + books.loss_clutch
        + books.loss_gearbox
        + books.loss_reduction
        + books.loss_motor
        + books.loss_inverter
        + books.loss_dcdc
        + books.loss_battery
        + books.aux;
    books.balance_residual = sources - sinks;
    let books = scale_books(books, 1.0 / J_PER_KWH);

    let soc_delta = (st.soc - ems.soc_initial).abs();
    let excursion = (ems.soc_min - soc_lo).max(soc_hi - ems.soc_max).max(0.0);
    let constraints = Constraints {
        charge_sustaining: check(soc_delta, limits.charge_sustaining_eps),
        soc_window: ConstraintCheck {
            // Strict inequality of eq. 22: touching SoC_min − ε counts as a violation of 0.
            ok: excursion < limits.soc_window_eps,
            value: excursion,
            violation: (excursion - limits.soc_window_eps).max(0.0),
        },
        c_rate: ConstraintCheck {
            ok: c_lo >= limits.c_rate_min - 1e-9,
            value: c_lo,
            violation: (limits.c_rate_min - c_lo).max(0.0),
        },
        power_demand_met: PowerDemandCheck {
            ok: unmet_steps == 0,
            unmet_steps,
            unmet_kwh: books.unmet,
        },
    };
    let fuel_l = fuel_g / engine.map().fuel_density_g_per_l();
    let distance_km = demand.distance_m / 1000.0;
    // After every pre-existing figure, from the final books (see `results`): ΔE_batt at η_ice, mean.
    let eta_reference = if crate::results::mean_engine_efficiency(&books).is_some() {
        0.0
    } else {
        engine.map().peak_efficiency()
    };
    let fuel_g_corrected = crate::results::charge_corrected_fuel_g(
        fuel_g,
        &books,
        engine.map().fuel_lhv_j_per_g(),
        eta_reference,
    );
    let per_100km = |grams: f64| {
        if distance_km > 0.0 {
            grams / engine.map().fuel_density_g_per_l() / distance_km * 100.0
        } else {
            0.0
        }
    };
    Ok(SimResult {
        summary: SimSummary {
            cycle_name: demand.cycle_name.clone(),
            duration_s: demand.duration_s,
            distance_km,
            n_steps: n,
            fuel_g,
            fuel_l,
            fuel_l_per_100km: if distance_km > 0.0 {
                fuel_l / distance_km * 100.0
            } else {
                0.0
            },
            soc_initial: ems.soc_initial,
            soc_final: st.soc,
            soc_min: soc_lo,
            soc_max: soc_hi,
            c_rate_min: c_lo,
            c_rate_max: c_hi,
            energy_kwh: books,
            constraints,
            mode_time_s,
            engine_starts,
            fuel_g_corrected,
            fuel_l_per_100km_corrected: per_100km(fuel_g_corrected),
        },
        trace,
    })
}

fn check(value: f64, limit: f64) -> ConstraintCheck {
    ConstraintCheck {
        ok: value < limit,
        value,
        violation: (value - limit).max(0.0),
    }
}

fn scale_books(b: EnergyBooks, k: f64) -> EnergyBooks {
    EnergyBooks {
        traction_wheel: b.traction_wheel * k,
        braking_wheel: b.braking_wheel * k,
        fuel: b.fuel * k,
        battery_out: b.battery_out * k,
        battery_in: b.battery_in * k,
        friction_brake: b.friction_brake * k,
        unmet: b.unmet * k,
        loss_engine: b.loss_engine * k,
        loss_clutch: b.loss_clutch * k,
        loss_gearbox: b.loss_gearbox * k,
        loss_reduction: b.loss_reduction * k,
        loss_motor: b.loss_motor * k,
        loss_inverter: b.loss_inverter * k,
        loss_dcdc: b.loss_dcdc * k,
        loss_battery: b.loss_battery * k,
        aux: b.aux * k,
        balance_residual: b.balance_residual * k,
    }
}
