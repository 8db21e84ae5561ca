//! The powertrain kernel: the fixed parameters of a run gathered once ([`Powertrain`]), the engine's
//! availability per gear at a wheel speed ([`EngineAvailability`]), and the operating points of the
//! engine ([`EnginePoint`], gear rule of [`crate::transmission`]) and of the motor's electrical chain
//! ([`MotorPoint`]) for a wheel-side power, and the named power flows of one step (the engine's
//! [`EngineFlows`], the motor chain's [`MotorFlows`], and [`StepFlows`]: the wheel's, the bus's and the
//! pack's) from which the time loop keeps its energy books ([`crate::results::EnergyBooks`]). Every controller and the time loop see the components only
//! through this module, so that the rules, the ECMS and the DP evaluate exactly the same models.
//!
//! Stage conversions follow the β convention of NOTES: motoring input = output / η, generating
//! output = input · η (`output_power_fast_w`, `input_power_fast_w`, with 1/η precomputed).

use crate::ems::Formulation;
use crate::error::SimError;
use crate::layout::{Layout, Shaft, StepGearing};
use crate::table::{fmax, fmin};
use crate::vehicle::Vehicle;

/// Output power of a stage of efficiency `eta` for an input power (β convention, inverse of
/// [`crate::transmission::input_power_w`]), with `1/η` precomputed (within 1 ulp of the division).
#[inline(always)]
pub(crate) fn output_power_fast_w(pwr_in_w: f64, eta: f64, inv_eta: f64) -> f64 {
    pwr_in_w * if pwr_in_w >= 0.0 { eta } else { inv_eta }
}

/// [`crate::transmission::input_power_w`] with `1/η` precomputed (within 1 ulp of the division).
#[inline(always)]
pub(crate) fn input_power_fast_w(pwr_out_w: f64, eta: f64, inv_eta: f64) -> f64 {
    pwr_out_w * if pwr_out_w >= 0.0 { inv_eta } else { eta }
}

/// The engine's power available at the wheel in each gear it may use at one wheel speed (gears
/// `lo..ratios.len()`, the step's [`StepGearing`]), computed on demand.
pub(crate) struct EngineAvailability<'a> {
    pub(crate) engine: &'a crate::engine::Engine,
    /// Overall ratios up to the last gear the engine may use.
    pub(crate) ratios: &'a [f64],
    /// The first gear the engine may use.
    pub(crate) lo: usize,
    pub(crate) w_wheel: f64,
    pub(crate) idle_rad_s: f64,
    pub(crate) ice_max_rad_s: f64,
    pub(crate) eta_gb: f64,
    /// Filled per gear: wheel power at full load, W (0 above the engine's top speed).
    pub(crate) gear_pwr: &'a mut [f64; 16],
    /// Filled per gear within the speed range: full-load torque at `max(ω_in, ω_idle)`, N·m.
    pub(crate) trq_full_nm: &'a mut [f64; 16],
    /// Bit k set when gear k of the tables above has been filled at this wheel speed.
    pub(crate) filled: u32,
}

impl EngineAvailability<'_> {
    /// Fills gear `k` of the per-gear tables (once) and returns its full-load wheel power, W.
    #[inline(always)]
    pub(crate) fn gear_power_w(&mut self, k: usize) -> f64 {
        if self.filled & (1 << k) == 0 {
            self.filled |= 1 << k;
            let w_in = self.w_wheel * self.ratios[k];
            self.gear_pwr[k] = if w_in > self.ice_max_rad_s {
                0.0
            } else {
                let trq_nm = self.engine.max_torque_nm(fmax(w_in, self.idle_rad_s));
                self.trq_full_nm[k] = trq_nm;
                trq_nm * w_in * self.eta_gb
            };
        }
        self.gear_pwr[k]
    }

    /// Fills the per-gear tables and returns the largest wheel power, W (0 when the wheels stand).
    #[inline(always)]
    pub(crate) fn max_power_w(&mut self) -> f64 {
        let mut pwr_max_w = 0.0f64;
        if self.w_wheel > 0.0 {
            for k in self.lo..self.ratios.len() {
                pwr_max_w = fmax(pwr_max_w, self.gear_power_w(k));
            }
        }
        pwr_max_w
    }

    /// `max_power_w() > 0`, filling gears from the highest only until one offers power.
    #[inline(always)]
    pub(crate) fn has_power(&mut self) -> bool {
        if self.w_wheel > 0.0 {
            for k in (self.lo..self.ratios.len()).rev() {
                if self.gear_power_w(k) > 0.0 {
                    return true;
                }
            }
        }
        false
    }

    /// `fmin(pwr_w, max_power_w())`, exactly, filling gears from the highest only until one offers
    /// at least `pwr_w` (the maximum is then ≥ `pwr_w`, and the minimum is `pwr_w`). Only for a
    /// moving vehicle (`has_power()` true).
    #[inline(always)]
    pub(crate) fn clamp_w(&mut self, pwr_w: f64) -> f64 {
        for k in (self.lo..self.ratios.len()).rev() {
            if self.gear_power_w(k) >= pwr_w {
                return pwr_w;
            }
        }
        fmin(pwr_w, self.max_power_w())
    }

    /// Full-load torque of gear `k` at `max(ω_in, ω_idle)` (gear within the engine's speed range).
    #[inline(always)]
    pub(crate) fn trq_full_nm(&mut self, k: usize) -> f64 {
        self.gear_power_w(k);
        self.trq_full_nm[k]
    }
}

/// The fixed parameters of the powertrain that every step reads, gathered once per run (also used by
/// the dynamic programming and the ECMS, so that they see exactly the models of the time loop).
pub(crate) struct Powertrain<'a> {
    pub(crate) engine: &'a crate::engine::Engine,
    pub(crate) motor: &'a crate::motor::Motor,
    pub(crate) cell: &'a crate::battery::Cell,
    pub(crate) tx: &'a crate::transmission::TransmissionParams,
    pub(crate) n_cells: f64,
    pub(crate) inv_n_cells: f64,
    pub(crate) eta_gb: f64,
    pub(crate) eta_red: f64,
    pub(crate) eta_inv: f64,
    pub(crate) eta_dcdc: f64,
    pub(crate) inv_eta_red: f64,
    pub(crate) inv_eta_inv: f64,
    pub(crate) inv_eta_dcdc: f64,
    pub(crate) aux_w: f64,
    pub(crate) g_r: f64,
    pub(crate) n_gears: usize,
    pub(crate) ratios: [f64; 16],
    /// Where the motor sits (`[powertrain] layout`).
    pub(crate) layout: Layout,
    pub(crate) idle_rad_s: f64,
    pub(crate) ice_max_rad_s: f64,
    pub(crate) em_max_rad_s: f64,
    pub(crate) capacity_ah: f64,
    /// Lowest cell current the pack's charging limit allows, A: the C-rate limit's under `bms`, −∞
    /// under `paper` (the voltage limit alone).
    pub(crate) i_charge_floor_a: f64,
    /// Small margin on the pack limits so that the approximate inversion of the motor chain never
    /// pushes the cell beyond its current or C-rate limit.
    pub(crate) margin: f64,
    pub(crate) eta_lo: f64,
    pub(crate) eta_hi: f64,
    /// Fuel of one engine start, g (`[engine] start_fuel_g`).
    pub(crate) start_fuel_g: f64,
    /// The map's fuel rate at idle speed and zero torque, g/s (idling, fast idle during light-off).
    pub(crate) idle_map_rate_g_s: f64,
    /// Fuel rate booked for an engine kept on without load, g/s: `idle_map_rate_g_s` with `[engine]
    /// idle_fuel`, else 0.
    pub(crate) idle_fuel_rate_g_s: f64,
    /// The warm-up model after a cold start (`[engine] cold_start`), else `None`.
    pub(crate) warmup: Option<crate::vehicle::WarmupParams>,
}

/// Operating point of the engine for a wheel power (gear rule of [`crate::transmission`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct EnginePoint {
    /// Gear index (0 = first).
    pub(crate) gear_idx: usize,
    /// Engine speed, rad/s (`max(ω_in, ω_idle)`).
    pub(crate) w_ice: f64,
    /// Engine torque, N·m.
    pub(crate) trq_ice: f64,
    /// Power into the gearbox, W.
    pub(crate) pwr_gb_in_w: f64,
    /// Fuel rate, g/s.
    pub(crate) fuel_rate: f64,
}

/// Electrical chain of the motor for a wheel power.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MotorPoint {
    /// Motor shaft power, W.
    pub(crate) pwr_shaft_w: f64,
    /// Motor torque, N·m.
    pub(crate) trq_em: f64,
    /// Motor terminal (AC) power, W.
    pub(crate) pwr_elec_w: f64,
    /// Inverter DC power, W.
    pub(crate) pwr_inv_dc_w: f64,
}

impl EnginePoint {
    /// The engine off: no gear, every speed, torque and rate zero.
    pub(crate) const OFF: EnginePoint = EnginePoint {
        gear_idx: 0,
        w_ice: 0.0,
        trq_ice: 0.0,
        pwr_gb_in_w: 0.0,
        fuel_rate: 0.0,
    };

    /// The engine's power flows at this point for an engine wheel power `pwr_ice_w` (> 0) and the fuel's
    /// lower heating value, J/g.
    #[inline(always)]
    pub(crate) fn flows(&self, pwr_ice_w: f64, fuel_lhv_j_per_g: f64) -> EngineFlows {
        EngineFlows {
            fuel_rate_g_s: self.fuel_rate,
            fuel_lhv_j_per_g,
            pwr_shaft_w: self.trq_ice * self.w_ice,
            pwr_gb_in_w: self.pwr_gb_in_w,
            pwr_wheel_w: pwr_ice_w,
        }
    }
}

impl EngineFlows {
    /// The flows of fuel burnt at no load over a step (idling, or a start's fuel spread over the step):
    /// all of it is engine loss.
    #[inline(always)]
    pub(crate) fn unloaded(fuel_rate_g_s: f64, fuel_lhv_j_per_g: f64) -> EngineFlows {
        EngineFlows {
            fuel_rate_g_s,
            fuel_lhv_j_per_g,
            pwr_shaft_w: 0.0,
            pwr_gb_in_w: 0.0,
            pwr_wheel_w: 0.0,
        }
    }
}

impl MotorPoint {
    /// The motor carrying no power: every power and torque zero.
    pub(crate) const OFF: MotorPoint = MotorPoint {
        pwr_shaft_w: 0.0,
        trq_em: 0.0,
        pwr_elec_w: 0.0,
        pwr_inv_dc_w: 0.0,
    };

    /// The motor chain's power flows at this point for a motor wheel power `pwr_em_w` (≠ 0).
    #[inline(always)]
    pub(crate) fn flows(&self, pwr_em_w: f64) -> MotorFlows {
        MotorFlows {
            pwr_wheel_w: pwr_em_w,
            pwr_shaft_w: self.pwr_shaft_w,
            pwr_elec_w: self.pwr_elec_w,
            pwr_inv_dc_w: self.pwr_inv_dc_w,
        }
    }
}

/// The engine's powers over a step in which it runs, W (fuel → shaft → clutch → gearbox → wheel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EngineFlows {
    /// Fuel rate, g/s. The fuel power is `fuel_rate_g_s · fuel_lhv_j_per_g`, kept as its two factors:
    /// the books take the step's fuel energy as `fuel_rate · dt · LHV` (fuel mass, then its energy).
    pub(crate) fuel_rate_g_s: f64,
    /// Lower heating value of the fuel, J/g.
    pub(crate) fuel_lhv_j_per_g: f64,
    /// Engine shaft (brake) power `T·ω`, W.
    pub(crate) pwr_shaft_w: f64,
    /// Power into the gearbox (after the clutch), W.
    pub(crate) pwr_gb_in_w: f64,
    /// Engine power at the wheel, W.
    pub(crate) pwr_wheel_w: f64,
}

/// The motor chain's powers over a step in which the motor carries power, W (wheel ← reduction ←
/// shaft ← motor ← inverter DC; negative when regenerating).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MotorFlows {
    /// Motor power at the wheel, W.
    pub(crate) pwr_wheel_w: f64,
    /// Motor shaft power, W.
    pub(crate) pwr_shaft_w: f64,
    /// Motor terminal (AC) power, W.
    pub(crate) pwr_elec_w: f64,
    /// Inverter DC power, W.
    pub(crate) pwr_inv_dc_w: f64,
}

/// The named power flows of one step besides the engine's and the motor chain's, W: the wheel's, the
/// bus's and what the cell step produced, from which [`crate::results::EnergyBooks::add`] keeps their
/// books (the engine's and the motor's are [`EngineFlows`] and [`MotorFlows`], booked by their paths).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepFlows {
    /// Wheel power demanded by the cycle (negative = braking), W.
    pub(crate) pwr_demand_w: f64,
    /// Friction brake power, W (positive).
    pub(crate) pwr_friction_w: f64,
    /// DC bus power: inverter DC plus auxiliaries, W.
    pub(crate) pwr_bus_w: f64,
    /// Auxiliary load, W.
    pub(crate) pwr_aux_w: f64,
    /// Pack terminal power (the bus through the DC-DC), W.
    pub(crate) pwr_batt_w: f64,
    /// Pack chemical power `n·V_oc·I`, W (negative = charging).
    pub(crate) pwr_chem_w: f64,
    /// Pack internal loss, W.
    pub(crate) pwr_loss_batt_w: f64,
    /// Wheel power not delivered: the controller's unmet power plus what the pack could not give, W.
    pub(crate) pwr_unmet_w: f64,
}

impl<'a> Powertrain<'a> {
    /// The powertrain of `vehicle` under `formulation` (`bms`: charging clamped at the C-rate limit;
    /// `paper`: limited by the voltage limit alone). An error when the gearbox has no gear or more
    /// than [`crate::transmission::MAX_GEARS`] (`Vehicle`'s fields are public, so a vehicle built
    /// valid may be changed after [`Vehicle::new`] checked it).
    pub(crate) fn new(vehicle: &'a Vehicle, formulation: Formulation) -> Result<Self, SimError> {
        let tx = &vehicle.config.transmission;
        tx.check_gear_count()?;
        let conv = &vehicle.config.converters;
        let engine = &vehicle.engine;
        let motor = &vehicle.motor;
        let cell = vehicle.pack.cell();
        let n_cells = vehicle.pack.n_cells() as f64;
        let n_gears = tx.gear_ratios.len();
        let mut ratios = [0.0f64; 16];
        for (k, r) in ratios.iter_mut().enumerate().take(n_gears) {
            *r = tx.overall_ratio(k);
        }
        let (eta_map_lo, eta_map_hi) = motor.efficiency_range();
        let idle_map_rate_g_s = engine.fuel_rate_g_s(engine.map().idle_speed_rad_s(), 0.0);
        let layout = vehicle.config.powertrain.layout;
        // The motor's driveline: its own reduction, or (P2) the gearbox it shares.
        let eta_red = match layout {
            Layout::AfterGearbox => tx.motor_reduction_efficiency,
            Layout::P2 => tx.gearbox_efficiency,
        };
        Ok(Self {
            engine,
            motor,
            cell,
            tx,
            n_cells,
            inv_n_cells: 1.0 / n_cells,
            eta_gb: tx.gearbox_efficiency,
            eta_red,
            eta_inv: vehicle.inverter_efficiency,
            eta_dcdc: conv.dcdc_efficiency,
            inv_eta_red: 1.0 / eta_red,
            inv_eta_inv: 1.0 / vehicle.inverter_efficiency,
            inv_eta_dcdc: 1.0 / conv.dcdc_efficiency,
            aux_w: conv.aux_power_w,
            g_r: tx.motor_reduction_ratio,
            n_gears,
            ratios,
            layout,
            idle_rad_s: engine.map().idle_speed_rad_s(),
            ice_max_rad_s: engine.map().max_speed_rad_s(),
            em_max_rad_s: motor.max_speed_rad_s(),
            capacity_ah: cell.params().capacity_ah,
            i_charge_floor_a: match formulation {
                Formulation::Bms => cell.charge_current_floor_a(),
                Formulation::Paper => f64::NEG_INFINITY,
            },
            margin: 0.995,
            eta_lo: eta_map_lo * (1.0 - 1e-12),
            eta_hi: eta_map_hi * (1.0 + 1e-12),
            start_fuel_g: vehicle.config.engine.start_fuel_g,
            idle_map_rate_g_s,
            idle_fuel_rate_g_s: if vehicle.config.engine.idle_fuel {
                idle_map_rate_g_s
            } else {
                0.0
            },
            warmup: vehicle
                .config
                .engine
                .cold_start
                .then(|| vehicle.config.engine.warmup.clone()),
        })
    }

    /// The step's gearing by the layout: the motor's speed and the gears the engine may use at
    /// wheel speed `w_wheel` and wheel demand `pwr_dem_w` ([`Layout::gearing`]; P2: the shift
    /// schedule on the shaft's combined full-load torque, and the regenerative downshift).
    #[inline(always)]
    pub(crate) fn gearing(&self, w_wheel: f64, pwr_dem_w: f64) -> StepGearing {
        let shaft = Shaft {
            ratios: &self.ratios[..self.n_gears],
            min_shift_rad_s: self.tx.min_shift_speed_rad_s,
            max_rad_s: self.ice_max_rad_s,
            max_torque_fraction: self.tx.max_torque_fraction,
            eta_gb: self.eta_gb,
            eta_motor: self.eta_red,
            inv_eta_motor: self.inv_eta_red,
        };
        self.layout.gearing(
            &shaft,
            self.g_r,
            w_wheel,
            pwr_dem_w,
            |w_in| {
                let trq_em_nm = if self.motor_on(w_in) {
                    self.motor.max_torque_nm(w_in)
                } else {
                    0.0
                };
                self.engine.max_torque_nm(fmax(w_in, self.idle_rad_s)) + trq_em_nm
            },
            |w_in| {
                if self.motor_on(w_in) {
                    -self.motor.max_gen_torque_nm(w_in)
                } else {
                    0.0
                }
            },
        )
    }

    /// True when the motor can turn at `w_em` (and the vehicle moves).
    #[inline(always)]
    pub(crate) fn motor_on(&self, w_em: f64) -> bool {
        w_em > 0.0 && w_em <= self.em_max_rad_s
    }

    /// [`Powertrain::gearing`] of the `after-gearbox` layout (the time loop's, monomorphised).
    #[inline(always)]
    pub(crate) fn gearing_after_gearbox(&self, w_wheel: f64) -> StepGearing {
        StepGearing {
            w_em: w_wheel * self.g_r,
            gen_in: self.eta_red,
            gen_out: self.inv_eta_red,
            gear_lo: 0,
            gear_hi: self.n_gears,
        }
    }

    /// The engine's availability at one wheel speed in the step's gears, filling the given per-gear
    /// tables.
    #[inline(always)]
    pub(crate) fn availability<'s>(
        &'s self,
        w_wheel: f64,
        gearing: &StepGearing,
        gear_pwr: &'s mut [f64; 16],
        trq_full_nm: &'s mut [f64; 16],
    ) -> EngineAvailability<'s> {
        EngineAvailability {
            engine: self.engine,
            ratios: &self.ratios[..gearing.gear_hi],
            lo: gearing.gear_lo,
            w_wheel,
            idle_rad_s: self.idle_rad_s,
            ice_max_rad_s: self.ice_max_rad_s,
            eta_gb: self.eta_gb,
            gear_pwr,
            trq_full_nm,
            filled: 0,
        }
    }

    /// Gear and fuel for an engine wheel power `pwr_ice_w > 0`, with the availability at the same
    /// wheel speed (its per-gear tables are filled as far as the gear search needs them).
    #[inline(always)]
    pub(crate) fn engine_point(
        &self,
        w_wheel: f64,
        pwr_ice_w: f64,
        avail: &mut EngineAvailability<'_>,
    ) -> EnginePoint {
        let tx = self.tx;
        // A division, not a reciprocal: the clutch loss (ω·T − P_in) is an exact zero up to rounding
        // above idle speed, and its rounding residue is part of the golden summaries.
        let pwr_gb_in_w = pwr_ice_w / self.eta_gb;
        // The highest gear that qualifies; only when none does, the one offering the most power.
        let (lo, hi) = (avail.lo, avail.ratios.len());
        let mut chosen = None;
        for k in (lo..hi).rev() {
            let w_in = w_wheel * self.ratios[k];
            if w_in >= tx.min_shift_speed_rad_s
                && w_in <= self.ice_max_rad_s
                && pwr_gb_in_w / w_in
                    <= tx.max_torque_fraction
                        * if w_in >= self.idle_rad_s {
                            // Computed by the availability (at max(w_in, idle) = w_in).
                            avail.trq_full_nm(k)
                        } else {
                            self.engine.max_torque_nm(w_in)
                        }
            {
                chosen = Some(k);
                break;
            }
        }
        let k = chosen.unwrap_or_else(|| {
            avail.max_power_w();
            let gear_pwr = &*avail.gear_pwr;
            let mut best = lo;
            for k in (lo..hi).rev() {
                if gear_pwr[k] > gear_pwr[best] {
                    best = k;
                }
            }
            best
        });
        let w_in = w_wheel * self.ratios[k];
        let w_ice = fmax(w_in, self.idle_rad_s);
        let trq_ice = pwr_gb_in_w / w_in;
        let fuel_rate = self.engine.fuel_rate_g_s(w_ice, trq_ice);
        EnginePoint {
            gear_idx: k,
            w_ice,
            trq_ice,
            pwr_gb_in_w,
            fuel_rate,
        }
    }

    /// Motor chain for a motor wheel power `pwr_em_w != 0` in the step's gearing (motor speed `w_em`,
    /// located on the map: `loc_em`; a generating motor's shaft power `gen_in` × its wheel power).
    #[inline(always)]
    pub(crate) fn motor_point(&self, g: &StepGearing, loc_em: (usize, f64), pwr_em_w: f64) -> MotorPoint {
        let w_em = g.w_em;
        let pwr_shaft_w = input_power_fast_w(pwr_em_w, g.gen_in, self.inv_eta_red);
        let trq_em = pwr_shaft_w / w_em;
        let pwr_elec_w = self.motor.elec_power_located_w(w_em, loc_em, trq_em);
        let pwr_inv_dc_w = input_power_fast_w(pwr_elec_w, self.eta_inv, self.inv_eta_inv);
        MotorPoint {
            pwr_shaft_w,
            trq_em,
            pwr_elec_w,
            pwr_inv_dc_w,
        }
    }

    /// Pack terminal power for an inverter DC power (adds the auxiliaries, through the DC-DC), W.
    #[inline(always)]
    pub(crate) fn pack_power_w(&self, pwr_inv_dc_w: f64) -> f64 {
        input_power_fast_w(pwr_inv_dc_w + self.aux_w, self.eta_dcdc, self.inv_eta_dcdc)
    }

    /// The motor's wheel-power limits from its torque limits alone (no pack limit), W: (min ≤ 0,
    /// max ≥ 0); zero when the motor cannot turn.
    #[inline]
    pub(crate) fn motor_torque_limits_w(&self, g: &StepGearing) -> (f64, f64) {
        let w_em = g.w_em;
        if !self.motor_on(w_em) {
            return (0.0, 0.0);
        }
        let pwr_max_w = output_power_fast_w(
            self.motor.max_torque_nm(w_em) * w_em,
            self.eta_red,
            self.inv_eta_red,
        );
        let pwr_min_w =
            output_power_fast_w(self.motor.max_gen_torque_nm(w_em) * w_em, self.eta_red, g.gen_out);
        (pwr_min_w, pwr_max_w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::{default_engine_map, default_motor_map};
    use crate::vehicle::{Design, VehicleConfig};

    #[test]
    fn no_gear_offers_power_once_every_gear_would_overspeed_the_engine() {
        // Top gear turns the engine at ω_wheel·G_top·G_fd; above ω_max in top gear every lower gear
        // is faster still, so no gear offers power and the engine cannot serve.
        let v = Vehicle::new(
            &VehicleConfig::default(),
            default_engine_map(),
            default_motor_map(),
            Design::PAPER_BEFORE,
        )
        .unwrap();
        let pt = Powertrain::new(&v, Formulation::Paper).unwrap();
        let tx = &v.config.transmission;
        let top = tx.gear_ratios.len() - 1;
        let w_edge = v.engine.map().max_speed_rad_s() / tx.overall_ratio(top);
        let availability = |w_wheel: f64| {
            let (mut gear_pwr, mut trq_full_nm) = ([0.0; 16], [0.0; 16]);
            let gearing = pt.gearing(w_wheel, 0.0);
            let mut a = pt.availability(w_wheel, &gearing, &mut gear_pwr, &mut trq_full_nm);
            (a.has_power(), a.max_power_w())
        };
        let (has, pwr_w) = availability(0.999 * w_edge);
        assert!(has && pwr_w > 0.0, "just below the edge: {has} {pwr_w}");
        assert_eq!(availability(1.001 * w_edge), (false, 0.0));
        assert_eq!(availability(0.0), (false, 0.0));
    }
}
