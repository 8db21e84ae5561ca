//! Transmission: a multi-speed gearbox with final drive for the engine, a fixed reduction `G_r` for the
//! motor (paper eq. 4–5, with the power-conserving reading of NOTES).
//!
//! For a reduction of ratio `G` and efficiency `η`: speed `ω_in = G·ω_out` (eq. 5) and, with the β
//! convention, torque `T_in = T_out / (G·η)` when driving (power flows to the wheels) and
//! `T_in = T_out·η / G` when the wheels drive the machine. Power is then conserved up to the loss:
//! `T_in·ω_in = T_out·ω_out / η` (driving) or `·η` (braking).
//!
//! **Gear selection** (engine): the highest gear in which the engine turns at least
//! `min_shift_speed_rad_s` and at most its maximum speed, and where the requested engine torque is at most
//! `max_torque_fraction` of its full-load torque; if no gear qualifies, the gear that offers the most
//! power at the wheel. This is an economy shift schedule (low speed, high load) that avoids lugging and
//! over-speed, typical of backward-facing tools.
//!
//! **Final drives per gear**: a dual-clutch gearbox has two output shafts, each with its own final
//! drive; `final_drive_ratios` (one per gear) then replaces `final_drive_ratio`, and the overall ratio
//! of gear `k` is `G_k·G_fd,k`. **N/V** (engine rpm per vehicle speed in top gear, as certification
//! lists give it): `n_v_rpm_per_mph` or `n_v_rpm_per_kmh`, when given, must agree within
//! [`N_V_TOLERANCE`] with what the top gear's overall ratio and the tyre radius give,
//! `N/V = G_top·G_fd,top / R_w · 30/π` rpm per m/s.

use serde::{Deserialize, Serialize};

use crate::error::{check_efficiency, check_positive, check_range, SimError};
use crate::road_load::MPS_PER_MPH;

/// Parameters of the driveline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TransmissionParams {
    /// Gearbox ratios, first gear first (engine speed / gearbox output speed).
    pub gear_ratios: Vec<f64>,
    /// Final-drive ratio of the engine path.
    pub final_drive_ratio: f64,
    /// Final drive per gear, first gear first (a dual-clutch gearbox's two); replaces
    /// `final_drive_ratio` when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_drive_ratios: Option<Vec<f64>>,
    /// N/V, engine rpm per mph in top gear (the EPA's figure), checked against the gearing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_v_rpm_per_mph: Option<f64>,
    /// N/V, engine rpm per km/h in top gear, checked against the gearing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_v_rpm_per_kmh: Option<f64>,
    /// Efficiency of gearbox + final drive.
    pub gearbox_efficiency: f64,
    /// Fixed reduction of the motor path, `G_r` (motor speed / wheel speed).
    pub motor_reduction_ratio: f64,
    /// Efficiency of the motor reduction.
    pub motor_reduction_efficiency: f64,
    /// Lowest engine speed at which a gear is chosen, rad/s (default 1200 rpm).
    pub min_shift_speed_rad_s: f64,
    /// Largest fraction of full-load torque accepted before shifting down.
    pub max_torque_fraction: f64,
}

impl Default for TransmissionParams {
    fn default() -> Self {
        Self {
            gear_ratios: vec![3.45, 1.94, 1.29, 0.97, 0.80],
            final_drive_ratio: 3.9,
            final_drive_ratios: None,
            n_v_rpm_per_mph: None,
            n_v_rpm_per_kmh: None,
            gearbox_efficiency: 0.95,
            motor_reduction_ratio: 8.0,
            motor_reduction_efficiency: 0.97,
            min_shift_speed_rad_s: 1200.0 * std::f64::consts::PI / 30.0,
            max_torque_fraction: 0.9,
        }
    }
}

/// The most gears a gearbox may have (the kernel's per-gear tables are this long).
pub const MAX_GEARS: usize = 16;

/// How far a given N/V may lie from the gearing's, relative (2 %: a loaded tyre's rolling radius is
/// known to about 1 %, and the EPA's list rounds N/V to 0.1 rpm/mph).
pub const N_V_TOLERANCE: f64 = 0.02;

impl TransmissionParams {
    /// The number of gears is 1 to [`MAX_GEARS`] (allocates only for the error).
    pub fn check_gear_count(&self) -> Result<(), SimError> {
        let n = self.gear_ratios.len();
        if n == 0 || n > MAX_GEARS {
            return Err(SimError::invalid(
                "transmission.gear_ratios",
                format!("{n} gears"),
                format!("1 to {MAX_GEARS} gears"),
            ));
        }
        Ok(())
    }

    /// Checks every field (messages name `transmission.<key>`).
    pub fn validate(&self) -> Result<(), SimError> {
        self.check_gear_count()?;
        check_positive("transmission.final_drive_ratio", self.final_drive_ratio, "")?;
        if let Some(fds) = &self.final_drive_ratios {
            if fds.len() != self.gear_ratios.len() {
                return Err(SimError::invalid(
                    "transmission.final_drive_ratios",
                    format!("{} ratios", fds.len()),
                    format!("one per gear ({} gears)", self.gear_ratios.len()),
                ));
            }
            for (i, fd) in fds.iter().enumerate() {
                check_positive(&format!("transmission.final_drive_ratios[{i}]"), *fd, "")?;
            }
        }
        for (i, g) in self.gear_ratios.iter().enumerate() {
            check_positive(&format!("transmission.gear_ratios[{i}]"), *g, "")?;
            let (overall, before) = (
                self.overall_ratio(i),
                i.checked_sub(1).map(|j| self.overall_ratio(j)),
            );
            if let Some(before) = before.filter(|b| overall >= *b) {
                return Err(match self.final_drive_ratios {
                    None => SimError::invalid(
                        format!("transmission.gear_ratios[{i}]"),
                        format!("{g} after {}", self.gear_ratios[i - 1]),
                        "decreasing ratios (first gear first)",
                    ),
                    Some(_) => SimError::invalid(
                        format!("transmission.gear_ratios[{i}] × final_drive_ratios[{i}]"),
                        format!("overall {overall} after {before}"),
                        "decreasing overall ratios (first gear first)",
                    ),
                });
            }
        }
        check_efficiency("transmission.gearbox_efficiency", self.gearbox_efficiency)?;
        check_positive(
            "transmission.motor_reduction_ratio",
            self.motor_reduction_ratio,
            "",
        )?;
        check_efficiency(
            "transmission.motor_reduction_efficiency",
            self.motor_reduction_efficiency,
        )?;
        check_positive(
            "transmission.min_shift_speed_rad_s",
            self.min_shift_speed_rad_s,
            "rad/s",
        )?;
        check_range(
            "transmission.max_torque_fraction",
            self.max_torque_fraction,
            0.05,
            1.0,
            "",
        )?;
        Ok(())
    }

    /// Overall engine-to-wheel ratio in gear `idx` (0 = first): the gear's ratio times its final
    /// drive.
    pub fn overall_ratio(&self, idx: usize) -> f64 {
        self.gear_ratios[idx] * self.final_drive(idx)
    }

    /// The final drive of gear `idx`: its entry of `final_drive_ratios`, else `final_drive_ratio`.
    pub fn final_drive(&self, idx: usize) -> f64 {
        match &self.final_drive_ratios {
            Some(fds) => fds.get(idx).copied().unwrap_or(self.final_drive_ratio),
            None => self.final_drive_ratio,
        }
    }

    /// N/V in top gear that the gearing gives with a tyre of radius `wheel_radius_m`, rpm per mph.
    pub fn n_v_of_gearing_rpm_per_mph(&self, wheel_radius_m: f64) -> f64 {
        let top = self.overall_ratio(self.gear_ratios.len() - 1);
        top / wheel_radius_m * 30.0 / std::f64::consts::PI * MPS_PER_MPH
    }

    /// Checks a given N/V (`n_v_rpm_per_mph`, `n_v_rpm_per_kmh`) against the gearing and the tyre
    /// radius, within [`N_V_TOLERANCE`]; the error names the key, both values and the gearing.
    pub fn check_n_v(&self, wheel_radius_m: f64) -> Result<(), SimError> {
        let per_mph = self.n_v_of_gearing_rpm_per_mph(wheel_radius_m);
        let given = [
            (
                "transmission.n_v_rpm_per_mph",
                self.n_v_rpm_per_mph,
                per_mph,
                "rpm/mph",
            ),
            (
                "transmission.n_v_rpm_per_kmh",
                self.n_v_rpm_per_kmh,
                per_mph * 1000.0 / 1609.344,
                "rpm/(km/h)",
            ),
        ];
        for (key, value, implied, unit) in given {
            let Some(value) = value else { continue };
            if !(value.is_finite() && value > 0.0 && (value - implied).abs() <= N_V_TOLERANCE * implied) {
                let top = self.gear_ratios.len() - 1;
                return Err(SimError::invalid(
                    key,
                    format!("{value} {unit}"),
                    format!(
                        "within {} % of {implied:.2} {unit}, what the top gear's overall ratio {:.4} \
                         ({} × final drive {}) and body.wheel_radius_m = {wheel_radius_m} m give",
                        N_V_TOLERANCE * 100.0,
                        self.overall_ratio(top),
                        self.gear_ratios[top],
                        self.final_drive(top)
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Input-side power of a reduction of efficiency `eta` for an output power `pwr_out_w` (β convention).
#[inline]
pub fn input_power_w(pwr_out_w: f64, eta: f64) -> f64 {
    if pwr_out_w >= 0.0 {
        pwr_out_w / eta
    } else {
        pwr_out_w * eta
    }
}

/// Input torque of a reduction of ratio `ratio` for an output torque (β convention, NOTES on eq. 4).
#[inline]
pub fn input_torque_nm(trq_out_nm: f64, ratio: f64, eta: f64) -> f64 {
    if trq_out_nm >= 0.0 {
        trq_out_nm / (ratio * eta)
    } else {
        trq_out_nm * eta / ratio
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_conserves_power_up_to_its_loss() {
        for (trq_out, spd_out) in [(500.0, 30.0), (-400.0, 20.0)] {
            let (g, eta) = (8.0, 0.97);
            let trq_in = input_torque_nm(trq_out, g, eta);
            let pwr_in = trq_in * spd_out * g;
            assert!((pwr_in - input_power_w(trq_out * spd_out, eta)).abs() < 1e-9);
            // A round trip loses: driving then braking the same output power.
            assert!(input_power_w(trq_out * spd_out, eta).abs() != (trq_out * spd_out).abs());
        }
        let out = 1000.0;
        let there = input_power_w(out, 0.95);
        let back = input_power_w(-out, 0.95);
        assert!(there > out && -back < out);
    }

    #[test]
    fn validation_names_the_key() {
        let p = TransmissionParams {
            gear_ratios: vec![3.0, 3.5],
            ..Default::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("transmission.gear_ratios[1]"));
        let p = TransmissionParams {
            gearbox_efficiency: 1.2,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("(0, 1]"));
    }

    // ---- The gear rule, through the public time loop (the gear search runs in `sim.rs`). ----

    use crate::cycle::DriveCycle;
    use crate::engine::EngineMap;
    use crate::sim::{simulate_with, ControllerSpec, SimOptions, Trace};
    use crate::table::{Table1, Table2};
    use crate::vehicle::{DemandStep, Design, Vehicle, VehicleConfig, WheelDemand};

    fn paper_vehicle() -> Vehicle {
        Vehicle::new(
            &VehicleConfig::default(),
            crate::maps::default_engine_map(),
            crate::maps::default_motor_map(),
            Design::PAPER_BEFORE,
        )
        .unwrap()
    }

    /// Runs the demand with the engine prescribed to give the whole wheel demand; returns the trace.
    fn engine_alone(vehicle: &Vehicle, demand: &WheelDemand) -> Trace {
        let pwr_ice_w: Vec<f64> = demand.steps.iter().map(|s| s.pwr_wheel_w).collect();
        let controller = ControllerSpec::Prescribed {
            pwr_ice_w: &pwr_ice_w,
            ems: crate::ems::EmsParams::default(),
        };
        let options = SimOptions {
            record_trace: true,
            ..SimOptions::default()
        };
        simulate_with(vehicle, &controller, demand, &options)
            .unwrap()
            .trace
            .unwrap()
    }

    /// One step at wheel speed `w_wheel` demanding `pwr_w` from the engine.
    fn one_step(vehicle: &Vehicle, w_wheel: f64, pwr_w: f64) -> Trace {
        let v = w_wheel * vehicle.config.body.wheel_radius_m;
        let demand = WheelDemand {
            cycle_name: "one step".into(),
            distance_m: v,
            duration_s: 1.0,
            steps: vec![DemandStep {
                dt_s: 1.0,
                speed_mps: v,
                speed_mean_mps: v,
                spd_wheel_rad_s: w_wheel,
                pwr_wheel_w: pwr_w,
            }],
            time_s: vec![1.0],
        };
        engine_alone(vehicle, &demand)
    }

    /// The shift rule of the module docs, written out: the highest gear with
    /// `ω_min ≤ ω_in ≤ ω_max` and `P_in/ω_in ≤ f·T_max(ω_in)`, else the gear with the most wheel power.
    fn rule_gear(vehicle: &Vehicle, w_wheel: f64, pwr_ice_w: f64) -> usize {
        let tx = &vehicle.config.transmission;
        let engine = &vehicle.engine;
        let (idle, w_max) = (engine.map().idle_speed_rad_s(), engine.map().max_speed_rad_s());
        // ω_in = ω_w·(G_k·G_fd), the overall ratio formed first (as the edge cases below need the same
        // rounding as the time loop).
        let w_in = |k: usize| w_wheel * (tx.gear_ratios[k] * tx.final_drive_ratio);
        let pwr_in_w = pwr_ice_w / tx.gearbox_efficiency;
        let n = tx.gear_ratios.len();
        if let Some(k) = (0..n).rev().find(|&k| {
            w_in(k) >= tx.min_shift_speed_rad_s
                && w_in(k) <= w_max
                && pwr_in_w / w_in(k) <= tx.max_torque_fraction * engine.max_torque_nm(w_in(k))
        }) {
            return k;
        }
        let wheel_power = |k: usize| {
            if w_in(k) > w_max {
                0.0
            } else {
                engine.max_torque_nm(w_in(k).max(idle)) * w_in(k) * tx.gearbox_efficiency
            }
        };
        (0..n).fold(0, |best, k| {
            if wheel_power(k) > wheel_power(best) {
                k
            } else {
                best
            }
        })
    }

    /// The float next to `x` for which `f` returns exactly `target` (searching a few ulps around x).
    fn exactly(x: f64, target: f64, f: impl Fn(f64) -> f64) -> f64 {
        let mut candidate = x;
        for _ in 0..64 {
            if f(candidate) == target {
                return candidate;
            }
            candidate = if f(candidate) < target {
                candidate.next_up()
            } else {
                candidate.next_down()
            };
        }
        panic!("no float near {x} maps to {target}");
    }

    /// Checks the trace's engine point against the kinematics: ω_ice = max(v·G·G_fd/R_w, ω_idle) in the
    /// gear the trace reports, T_ice = P/(η_gb·ω_in) (driving: input = output/η).
    fn check_engine_point(vehicle: &Vehicle, trace: &Trace, i: usize, w_wheel: f64, pwr_w: f64) {
        let tx = &vehicle.config.transmission;
        assert!(trace.gear[i] >= 1, "step {i}: engine off");
        let k = usize::from(trace.gear[i] - 1);
        let w_in = w_wheel * (tx.gear_ratios[k] * tx.final_drive_ratio);
        let idle = vehicle.engine.map().idle_speed_rad_s();
        let w_ice = w_in.max(idle);
        assert!(
            (trace.spd_ice_rad_s[i] - w_ice).abs() <= 1e-12 * w_ice,
            "step {i}: ω_ice"
        );
        let trq = pwr_w / (tx.gearbox_efficiency * w_in);
        assert!(
            (trace.trq_ice_nm[i] - trq).abs() <= 1e-9 * trq,
            "step {i}: T_ice {} vs {trq}",
            trace.trq_ice_nm[i]
        );
        let fuel = vehicle.engine.fuel_rate_g_s(w_ice, trq);
        assert!(
            (trace.fuel_rate_g_s[i] - fuel).abs() <= 1e-12 * fuel,
            "step {i}: fuel rate"
        );
        assert!(
            (trace.pwr_ice_w[i] - pwr_w).abs() <= 1e-9 * pwr_w,
            "step {i}: P_ice"
        );
    }

    #[test]
    fn engine_speed_is_v_times_gear_and_final_drive_over_wheel_radius() {
        // Constant-speed stretches from 1 to 36 m/s, each held for two samples (v̄ = v).
        let vehicle = paper_vehicle();
        let speeds: Vec<f64> = (1..=36).map(f64::from).collect();
        let mut v = vec![speeds[0]];
        for s in &speeds {
            v.extend([*s, *s]);
        }
        let t: Vec<f64> = (0..v.len()).map(|i| i as f64).collect();
        let cycle = DriveCycle::new("steps", t, v.clone(), vec![0.0; v.len()]).unwrap();
        let demand = WheelDemand::new(&vehicle.config.body, &cycle);
        let trace = engine_alone(&vehicle, &demand);
        let r_w = vehicle.config.body.wheel_radius_m;
        let mut gears_seen = std::collections::BTreeSet::new();
        for (i, step) in demand.steps.iter().enumerate() {
            if v[i] != v[i + 1] {
                continue; // an acceleration step between two stretches
            }
            let w_wheel = v[i] / r_w;
            assert_eq!(step.spd_wheel_rad_s, w_wheel);
            let want = rule_gear(&vehicle, w_wheel, step.pwr_wheel_w);
            assert_eq!(usize::from(trace.gear[i]), want + 1, "v = {} m/s", v[i]);
            check_engine_point(&vehicle, &trace, i, w_wheel, step.pwr_wheel_w);
            gears_seen.insert(trace.gear[i]);
        }
        // Light cruising load: every gear of the economy schedule is used somewhere on the way up.
        assert_eq!(gears_seen.into_iter().collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
    }

    #[test]
    fn shift_speed_threshold_below_at_above() {
        // For each gear, the shift speed is set to exactly the engine speed of that gear at a wheel
        // speed ω_w: at ω_w the gear qualifies, one ulp above too, one ulp below it does not.
        let pwr_w = 2_000.0; // light: the torque test passes in every gear
        let default = TransmissionParams::default();
        for k in 0..default.gear_ratios.len() {
            let ratio = default.gear_ratios[k] * default.final_drive_ratio;
            let w_wheel = 1.1 * default.min_shift_speed_rad_s / ratio;
            let mut config = VehicleConfig::default();
            config.transmission.min_shift_speed_rad_s = w_wheel * ratio;
            let vehicle = Vehicle::new(
                &config,
                crate::maps::default_engine_map(),
                crate::maps::default_motor_map(),
                Design::PAPER_BEFORE,
            )
            .unwrap();
            let w_min = config.transmission.min_shift_speed_rad_s;
            // The nearest wheel speeds whose engine speed rounds below and above the threshold.
            let mut below = w_wheel.next_down();
            while below * ratio >= w_min {
                below = below.next_down();
            }
            let mut above = w_wheel.next_up();
            while above * ratio <= w_min {
                above = above.next_up();
            }
            assert!(w_wheel - below < 1e-12 && above - w_wheel < 1e-12);
            for (w, want) in [(w_wheel, k), (above, k), (below, k.saturating_sub(1))] {
                let trace = one_step(&vehicle, w, pwr_w);
                assert_eq!(rule_gear(&vehicle, w, pwr_w), want);
                assert_eq!(
                    usize::from(trace.gear[0]),
                    want + 1,
                    "gear {} at ω_in − ω_min = {:e}",
                    k + 1,
                    w * ratio - w_min
                );
                check_engine_point(&vehicle, &trace, 0, w, pwr_w);
            }
        }
    }

    #[test]
    fn torque_threshold_below_at_above() {
        let vehicle = paper_vehicle();
        let tx = &vehicle.config.transmission;
        let top = tx.gear_ratios.len() - 1;
        let ratio = tx.gear_ratios[top] * tx.final_drive_ratio;
        let w_in = 250.0;
        let w_wheel = w_in / ratio;
        let w_in = w_wheel * ratio;
        let trq_limit = tx.max_torque_fraction * vehicle.engine.max_torque_nm(w_in);
        let eta = tx.gearbox_efficiency;
        let at = exactly(trq_limit * w_in * eta, trq_limit, |p| p / eta / w_in);
        for (pwr_w, want_top) in [
            (at, true),
            (at.next_down(), true),
            (at.next_up(), false),
            (at * 0.999, true),
            (at * 1.001, false),
        ] {
            let trace = one_step(&vehicle, w_wheel, pwr_w);
            let got = usize::from(trace.gear[0]) - 1;
            assert_eq!(
                got == top,
                want_top,
                "P = {pwr_w} W, limit {} W: gear {}",
                at,
                got + 1
            );
            assert_eq!(got, rule_gear(&vehicle, w_wheel, pwr_w));
            if !want_top {
                assert_eq!(got, top - 1, "one gear down");
            }
            check_engine_point(&vehicle, &trace, 0, w_wheel, pwr_w);
        }
    }

    #[test]
    fn over_speed_threshold_at_and_above() {
        // Gear 4 at exactly the engine's top speed qualifies; a hair above it does not, and with the top
        // gear too loaded and every lower gear over-speeding, the rule falls back to the most powerful gear.
        let vehicle = paper_vehicle();
        let tx = &vehicle.config.transmission;
        let engine = &vehicle.engine;
        let w_max = engine.map().max_speed_rad_s();
        let (k, top) = (tx.gear_ratios.len() - 2, tx.gear_ratios.len() - 1);
        let ratio = tx.gear_ratios[k] * tx.final_drive_ratio;
        let ratio_top = tx.gear_ratios[top] * tx.final_drive_ratio;
        let at = exactly(w_max / ratio, w_max, |w| w * ratio);
        let w_top = at * ratio_top;
        let eta = tx.gearbox_efficiency;
        // Loaded beyond f·T_max in the top gear, within f·T_max in gear 4 at top speed.
        let pwr_w = 0.95 * engine.max_torque_nm(w_top) * w_top * eta;
        assert!(pwr_w / eta / w_top > tx.max_torque_fraction * engine.max_torque_nm(w_top));
        assert!(pwr_w / eta / w_max <= tx.max_torque_fraction * engine.max_torque_nm(w_max));
        let trace = one_step(&vehicle, at, pwr_w);
        assert_eq!(usize::from(trace.gear[0]), k + 1);
        check_engine_point(&vehicle, &trace, 0, at, pwr_w);
        let above = at.next_up();
        assert!(above * ratio > w_max);
        let trace = one_step(&vehicle, above, pwr_w);
        assert_eq!(
            usize::from(trace.gear[0]),
            top + 1,
            "fallback: the only gear within speed"
        );
        check_engine_point(&vehicle, &trace, 0, above, pwr_w);
    }

    #[test]
    fn below_idle_the_clutch_slips_in_first_gear() {
        // ω_in < ω_idle in every gear: no gear qualifies; first gear offers the most power; the engine
        // turns at idle speed and delivers its torque P_in/ω_in.
        let vehicle = paper_vehicle();
        let tx = &vehicle.config.transmission;
        let idle = vehicle.engine.map().idle_speed_rad_s();
        let w_wheel = 0.5 * idle / (tx.gear_ratios[0] * tx.final_drive_ratio);
        let trace = one_step(&vehicle, w_wheel, 1_500.0);
        assert_eq!(trace.gear[0], 1);
        assert_eq!(trace.spd_ice_rad_s[0], idle);
        check_engine_point(&vehicle, &trace, 0, w_wheel, 1_500.0);
    }

    #[test]
    fn over_speed_threshold_decides_when_the_fallback_would_differ() {
        // An engine whose full-load power peaks below its top speed (100, 150, 60 N·m at 100, 300,
        // 600 rad/s: 10, 45, 36 kW) and a shift speed that rules out the top gear: at exactly the top
        // speed gear 4 qualifies; were it ruled out, the fallback would take the top gear (more power).
        let fuel = Table2::new(
            vec![100.0, 600.0],
            vec![0.0, 150.0],
            vec![0.2, 3.0, 1.0, 9.0],
            "fuel",
        )
        .unwrap();
        let wot = Table1::new(vec![100.0, 300.0, 600.0], vec![100.0, 150.0, 60.0], "wot").unwrap();
        let map = EngineMap::new("peaky", fuel, wot, 100.0, 749.0, 42_600.0).unwrap();
        let w_max = 600.0;
        let mut config = VehicleConfig::default();
        config.transmission.min_shift_speed_rad_s = 0.9 * w_max;
        let vehicle = Vehicle::new(
            &config,
            std::sync::Arc::new(map),
            crate::maps::default_motor_map(),
            Design {
                ice_kw: 45.0,
                ..Design::PAPER_BEFORE
            },
        )
        .unwrap();
        let tx = &vehicle.config.transmission;
        let (k, top) = (tx.gear_ratios.len() - 2, tx.gear_ratios.len() - 1);
        let ratio = tx.gear_ratios[k] * tx.final_drive_ratio;
        let at = exactly(w_max / ratio, w_max, |w| w * ratio);
        let pwr_w = 10_000.0;
        assert!(at * tx.gear_ratios[top] * tx.final_drive_ratio < tx.min_shift_speed_rad_s);
        let trace = one_step(&vehicle, at, pwr_w);
        assert_eq!(
            usize::from(trace.gear[0]),
            k + 1,
            "gear 4 at exactly the top speed"
        );
        assert_eq!(rule_gear(&vehicle, at, pwr_w), k);
        check_engine_point(&vehicle, &trace, 0, at, pwr_w);
        let above = at.next_up();
        assert!(above * ratio > w_max);
        let trace = one_step(&vehicle, above, pwr_w);
        assert_eq!(
            usize::from(trace.gear[0]),
            top + 1,
            "over-speeding gear 4: the fallback takes the top gear"
        );
        assert_eq!(rule_gear(&vehicle, above, pwr_w), top);
    }
}
