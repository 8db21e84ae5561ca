//! Electric motor/generator: a speed × signed-torque efficiency map with motoring and generating torque
//! limits, scaled by torque to the sized power (paper eq. 4–6).
//!
//! **β convention** (eq. 6, NOTES): motoring (`T·ω > 0`) draws `P_elec = T·ω / η`; generating
//! (`T·ω < 0`) returns `P_elec = T·ω · η` (less than goes in). Losses are always ≥ 0.
//!
//! **Torque scaling**: a motor of rated power `P` from a map of rated power `P_map` has `s = P/P_map`;
//! its torque limits are `s·T_max,map(ω)` and its efficiency is `η_map(ω, T/s)`.
//!
//! If the map already includes the inverter (ADVISOR's `MC_*` maps are motor + inverter),
//! `includes_inverter` is true and the vehicle does not apply its own inverter efficiency again.

use std::sync::Arc;

use crate::error::{check_efficiency, check_positive, SimError};
use crate::table::{Table1, Table2};

/// Lowest efficiency a motor map may hold.
pub const MIN_EFFICIENCY: f64 = 0.01;

/// An efficiency map with its torque limits, as measured (unscaled).
#[derive(Debug, Clone, PartialEq)]
pub struct MotorMap {
    /// Name shown in outputs.
    pub name: String,
    efficiency: Table2,
    max_torque_nm: Table1,
    max_gen_torque_nm: Table1,
    includes_inverter: bool,
    rated_power_w: f64,
    /// Smallest and largest efficiency of the grid: bounds of any interpolated efficiency, which let
    /// the time loop skip a limit lookup when the limit provably does not bind.
    efficiency_range: (f64, f64),
}

impl MotorMap {
    /// Builds a map. `efficiency` is indexed by speed (rad/s) × signed torque (N·m), every entry in (0, 1];
    /// `max_torque_nm` (> 0) and `max_gen_torque_nm` (< 0) are the limits over speed.
    ///
    /// ```
    /// use hevco_sim::motor::MotorMap;
    /// use hevco_sim::table::{Table1, Table2};
    /// let eff = Table2::new(vec![0.0, 1000.0], vec![-200.0, 200.0], vec![0.9; 4], "eff").unwrap();
    /// let tmax = Table1::new(vec![0.0, 1000.0], vec![200.0, 75.0], "tmax").unwrap();
    /// let tmin = Table1::new(vec![0.0, 1000.0], vec![-200.0, -75.0], "tmin").unwrap();
    /// let map = MotorMap::new("demo", eff, tmax, tmin, false).unwrap();
    /// assert!((map.rated_power_w() - 75_000.0).abs() < 1.0);
    /// ```
    pub fn new(
        name: &str,
        efficiency: Table2,
        max_torque_nm: Table1,
        max_gen_torque_nm: Table1,
        includes_inverter: bool,
    ) -> Result<Self, SimError> {
        let ny = efficiency.y_axis().len();
        for (idx, eta) in efficiency.values().iter().enumerate() {
            let location = format!("{name}: efficiency grid[row {}][column {}]", idx / ny, idx % ny);
            check_efficiency(&location, *eta)?;
            // Interpolating towards a denormal efficiency can round to 0 and divide by it.
            if *eta < MIN_EFFICIENCY {
                return Err(SimError::invalid(
                    location,
                    crate::error::fmt_num(*eta),
                    "an efficiency in [0.01, 1]",
                ));
            }
        }
        if let Some(idx) = max_torque_nm.values().iter().position(|v| *v <= 0.0) {
            return Err(SimError::invalid(
                format!("{name}: max_torque_Nm[{idx}]"),
                max_torque_nm.values()[idx],
                "motoring torque limits > 0 N·m",
            ));
        }
        if let Some(idx) = max_gen_torque_nm.values().iter().position(|v| *v >= 0.0) {
            return Err(SimError::invalid(
                format!("{name}: max_gen_torque_Nm[{idx}]"),
                max_gen_torque_nm.values()[idx],
                "generating torque limits < 0 N·m",
            ));
        }
        // Rated power: the largest ω·T_max at the limit curve's breakpoints (the nameplate).
        let rated_power_w = max_torque_nm
            .axis()
            .points()
            .iter()
            .zip(max_torque_nm.values())
            .map(|(w, t)| w * t)
            .fold(0.0, f64::max);
        check_positive(&format!("{name}: rated power (max ω·T_max)"), rated_power_w, "W")?;
        Ok(Self {
            name: name.to_string(),
            max_torque_nm,
            max_gen_torque_nm,
            includes_inverter,
            rated_power_w,
            efficiency_range: (efficiency.min_value(), efficiency.max_value()),
            efficiency,
        })
    }

    /// Efficiency table (speed rad/s × signed torque N·m), unscaled.
    pub fn efficiency_table(&self) -> &Table2 {
        &self.efficiency
    }

    /// Motoring torque limit table, unscaled.
    pub fn max_torque_table(&self) -> &Table1 {
        &self.max_torque_nm
    }

    /// Generating torque limit table (negative values), unscaled.
    pub fn max_gen_torque_table(&self) -> &Table1 {
        &self.max_gen_torque_nm
    }

    /// Rated (maximum motoring) power of the map, W.
    pub fn rated_power_w(&self) -> f64 {
        self.rated_power_w
    }

    /// Highest speed of the map, rad/s.
    pub fn max_speed_rad_s(&self) -> f64 {
        self.max_torque_nm.axis().max()
    }

    /// True when the efficiencies already include the inverter.
    pub fn includes_inverter(&self) -> bool {
        self.includes_inverter
    }
}

/// A motor sized to a rated power from a map (torque scaling).
#[derive(Debug, Clone)]
pub struct Motor {
    map: Arc<MotorMap>,
    scale: f64,
    inv_scale: f64,
}

impl Motor {
    /// Sizes `map` to `rated_power_kw`.
    ///
    /// ```
    /// # use hevco_sim::motor::Motor;
    /// let motor = Motor::new(hevco_sim::maps::default_motor_map(), 97.0).unwrap();
    /// assert!((motor.rated_power_w() - 97_000.0).abs() < 1e-6);
    /// ```
    pub fn new(map: Arc<MotorMap>, rated_power_kw: f64) -> Result<Self, SimError> {
        check_positive("motor rated power", rated_power_kw, "kW")?;
        let scale = rated_power_kw * 1000.0 / map.rated_power_w();
        Ok(Self {
            map,
            scale,
            inv_scale: 1.0 / scale,
        })
    }

    /// The unscaled map.
    pub fn map(&self) -> &MotorMap {
        &self.map
    }

    /// Rated power after scaling, W.
    pub fn rated_power_w(&self) -> f64 {
        self.scale * self.map.rated_power_w
    }

    /// Highest speed, rad/s.
    pub fn max_speed_rad_s(&self) -> f64 {
        self.map.max_speed_rad_s()
    }

    /// Motoring torque limit at `spd_rad_s`, N·m (zero above the map's highest speed).
    #[inline(always)]
    pub fn max_torque_nm(&self, spd_rad_s: f64) -> f64 {
        if spd_rad_s > self.map.max_speed_rad_s() {
            0.0
        } else {
            self.scale * self.map.max_torque_nm.eval(spd_rad_s)
        }
    }

    /// Generating torque limit at `spd_rad_s`, N·m (negative; zero above the map's highest speed).
    #[inline(always)]
    pub fn max_gen_torque_nm(&self, spd_rad_s: f64) -> f64 {
        if spd_rad_s > self.map.max_speed_rad_s() {
            0.0
        } else {
            self.scale * self.map.max_gen_torque_nm.eval(spd_rad_s)
        }
    }

    /// Efficiency at speed and signed torque.
    #[inline]
    pub fn efficiency(&self, spd_rad_s: f64, trq_nm: f64) -> f64 {
        self.map.efficiency.eval(spd_rad_s, trq_nm * self.inv_scale)
    }

    /// Smallest and largest efficiency of the map's grid: every value of [`Motor::efficiency`] lies
    /// within them up to one rounding (bilinear interpolation is a convex combination of grid values).
    #[inline]
    pub(crate) fn efficiency_range(&self) -> (f64, f64) {
        self.map.efficiency_range
    }

    /// Locates `spd_rad_s` on the speed axis of the efficiency map (for [`Motor::efficiency_located`]).
    #[inline]
    pub(crate) fn locate_speed(&self, spd_rad_s: f64) -> (usize, f64) {
        self.map.efficiency.x_axis().locate(spd_rad_s)
    }

    /// [`Motor::efficiency`] with the speed already located by [`Motor::locate_speed`].
    #[inline(always)]
    pub(crate) fn efficiency_located(&self, spd_loc: (usize, f64), trq_nm: f64) -> f64 {
        self.map
            .efficiency
            .eval_x_located(spd_loc, trq_nm * self.inv_scale)
    }

    /// [`Motor::elec_power_w`] with the speed already located by [`Motor::locate_speed`].
    #[inline]
    pub(crate) fn elec_power_located_w(&self, spd_rad_s: f64, spd_loc: (usize, f64), trq_nm: f64) -> f64 {
        let pwr_mech_w = spd_rad_s * trq_nm;
        let eta = self.efficiency_located(spd_loc, trq_nm);
        if pwr_mech_w >= 0.0 {
            pwr_mech_w / eta
        } else {
            pwr_mech_w * eta
        }
    }

    /// Electrical power at the motor terminals for a shaft torque and speed (β convention): positive
    /// draws, negative returns. W.
    #[inline]
    pub fn elec_power_w(&self, spd_rad_s: f64, trq_nm: f64) -> f64 {
        let pwr_mech_w = spd_rad_s * trq_nm;
        let eta = self.efficiency(spd_rad_s, trq_nm);
        if pwr_mech_w >= 0.0 {
            pwr_mech_w / eta
        } else {
            pwr_mech_w * eta
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A hand-made map: efficiency over 2 speeds × 3 signed torques, limits over 2 speeds.
    /// Rated power by hand: max(0·200, 1000·100) = 100 kW.
    pub(crate) fn hand_map() -> MotorMap {
        let eff = Table2::new(
            vec![0.0, 1000.0],
            vec![-200.0, 0.0, 200.0],
            vec![0.80, 0.60, 0.90, 0.70, 0.50, 0.85],
            "eff",
        )
        .unwrap();
        let tmax = Table1::new(vec![0.0, 1000.0], vec![200.0, 100.0], "tmax").unwrap();
        let tmin = Table1::new(vec![0.0, 1000.0], vec![-150.0, -80.0], "tmin").unwrap();
        MotorMap::new("hand", eff, tmax, tmin, false).unwrap()
    }

    /// The map's efficiency by hand in the cell 0–1000 rad/s × 0–200 N·m.
    fn hand_eta(spd: f64, trq: f64) -> f64 {
        let (fx, fy) = (spd / 1000.0, trq / 200.0);
        (1.0 - fx) * (1.0 - fy) * 0.60 + (1.0 - fx) * fy * 0.90 + fx * (1.0 - fy) * 0.50 + fx * fy * 0.85
    }

    #[test]
    fn torque_scaling_scales_limits_and_reads_efficiency_at_the_map_torque() {
        let motor = Motor::new(Arc::new(hand_map()), 40.0).unwrap();
        let s = 40_000.0 / 100_000.0;
        assert!((motor.rated_power_w() - 40_000.0).abs() < 1e-9);
        for (spd, t_max, t_min) in [
            (0.0, 200.0, -150.0),
            (500.0, 150.0, -115.0),
            (1000.0, 100.0, -80.0),
        ] {
            assert!((motor.max_torque_nm(spd) - s * t_max).abs() < 1e-9, "{spd}");
            assert!((motor.max_gen_torque_nm(spd) - s * t_min).abs() < 1e-9, "{spd}");
        }
        // At the top speed the limits hold; beyond it the motor gives nothing.
        assert!(motor.max_torque_nm(1000.0) > 0.0 && motor.max_gen_torque_nm(1000.0) < 0.0);
        assert_eq!(motor.max_torque_nm(1000.0 + 1e-9), 0.0);
        assert_eq!(motor.max_gen_torque_nm(1000.0 + 1e-9), 0.0);
        // η(ω, T) = η_map(ω, T/s): the scaled motor at s·T has the map's efficiency at T.
        for (spd, trq_map) in [(250.0, 50.0), (700.0, 180.0), (100.0, 10.0)] {
            let got = motor.efficiency(spd, s * trq_map);
            assert!(
                (got - hand_eta(spd, trq_map)).abs() < 1e-12,
                "η({spd}, {trq_map}) = {got}"
            );
            let located = motor.efficiency_located(motor.locate_speed(spd), s * trq_map);
            assert!((located - got).abs() < 1e-15);
        }
    }

    #[test]
    fn beta_convention_motoring_divides_generating_multiplies() {
        let motor = Motor::new(Arc::new(hand_map()), 100.0).unwrap();
        // Motoring: electrical input = mechanical output / η (eq. 6, β = −1).
        let (spd, trq) = (400.0, 120.0);
        let eta = hand_eta(spd, trq);
        let p_mech = spd * trq;
        let p_elec = motor.elec_power_w(spd, trq);
        assert!(
            (p_elec - p_mech / eta).abs() < 1e-9,
            "{p_elec} vs {}",
            p_mech / eta
        );
        assert!(p_elec > p_mech);
        // Generating: electrical output = mechanical input · η (β = +1). Cell 0–1000 × −200–0 by hand.
        let (spd, trq) = (400.0, -120.0);
        let (fx, fy) = (0.4, (trq + 200.0) / 200.0);
        let eta_gen =
            (1.0 - fx) * (1.0 - fy) * 0.80 + (1.0 - fx) * fy * 0.60 + fx * (1.0 - fy) * 0.70 + fx * fy * 0.50;
        let p_gen = motor.elec_power_w(spd, trq);
        assert!((p_gen - spd * trq * eta_gen).abs() < 1e-9, "{p_gen}");
        assert!(p_gen < 0.0 && p_gen.abs() < (spd * trq).abs());
        // The located variant gives the same numbers.
        for trq in [120.0, -120.0] {
            let a = motor.elec_power_w(spd, trq);
            let b = motor.elec_power_located_w(spd, motor.locate_speed(spd), trq);
            assert!((a - b).abs() < 1e-9);
        }
    }

    #[test]
    fn a_round_trip_through_the_motor_loses_energy() {
        // Store mechanical energy by generating, give it back by motoring at the same speed: what
        // comes out is less than what went in, for every operating point.
        let motor = Motor::new(Arc::new(hand_map()), 100.0).unwrap();
        for spd in [50.0, 400.0, 900.0] {
            for trq in [10.0, 60.0, 150.0] {
                let e_stored = -motor.elec_power_w(spd, -trq); // J per second of generating
                let p_mech_in = spd * trq;
                assert!(e_stored > 0.0 && e_stored < p_mech_in);
                // Motoring draws more than it delivers: the mechanical power bought with e_stored.
                let p_elec_per_mech = motor.elec_power_w(spd, trq) / (spd * trq);
                let p_mech_out = e_stored / p_elec_per_mech;
                assert!(
                    p_mech_out < p_mech_in,
                    "({spd}, {trq}): {p_mech_out} ≥ {p_mech_in}"
                );
            }
        }
    }

    #[test]
    fn efficiency_range_bounds_the_grid() {
        let map = hand_map();
        assert_eq!(map.efficiency_range, (0.50, 0.90));
        assert_eq!(map.rated_power_w(), 100_000.0);
        assert!(!map.includes_inverter());
    }

    #[test]
    fn bad_maps_are_rejected() {
        let eff = |v: f64| Table2::new(vec![0.0, 1000.0], vec![-200.0, 200.0], vec![v; 4], "e").unwrap();
        let tmax = || Table1::new(vec![0.0, 1000.0], vec![200.0, 100.0], "t").unwrap();
        let tmin = || Table1::new(vec![0.0, 1000.0], vec![-200.0, -100.0], "t").unwrap();
        assert!(MotorMap::new("m", eff(0.9), tmax(), tmin(), false).is_ok());
        assert!(MotorMap::new("m", eff(1.01), tmax(), tmin(), false).is_err());
        assert!(MotorMap::new("m", eff(0.005), tmax(), tmin(), false).is_err());
        // Generating limits must be negative, motoring limits positive.
        assert!(MotorMap::new("m", eff(0.9), tmax(), tmax(), false).is_err());
        assert!(MotorMap::new("m", eff(0.9), tmin(), tmin(), false).is_err());
    }
}
