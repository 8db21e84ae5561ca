//! Powertrain cost (paper eq. 18–20, Table 3).
//!
//! `C = Q_ICE·P_ICE + Q_EM·P_EM + 13.26·P_EM^1.1718 + Q_Batt·E_pack + Q_DCDC·P_DCDC`, in euros, with
//! powers in kW and the pack energy in kWh (Table 3: Q_ICE = 80 €/kW, Q_EM = 90 €/kW, Q_Batt = 200 €/kWh,
//! Q_DC-DC = 100 €/kW). The inverter (eq. 20) is sized to the motor's rated power.
//!
//! **DC-DC size** (not defined by the paper, NOTES; `[cost] dcdc_sizing`): by default (`"motor"`) the
//! converter between pack and bus is sized to the power it must pass, the motor's electrical draw at full
//! load: the largest `ω·T_max(ω)/η_EM(ω, T_max(ω))` over the torque curve's breakpoints (the points that
//! rate the motor), over the inverter's efficiency (1 when the map includes it), plus the auxiliary
//! load ([`dcdc_kw`]). The default map draws most at its top speed, 1047 rad/s, where motor and inverter
//! together are 87.55 % efficient: the converter is 1.1422 × the motor's rating (57.1 kW for 50 kW),
//! whatever the battery. `"pack"` (sessions 1–6) sizes it to the pack's rated discharge power
//! `N·V_nom·I_max` (N cells × 3.6 V × 100 A), which ties 720 € of converter to each kWh of battery (a
//! 13.2 kWh pack: 94.3 kW, 9 432 €). The paper's "before" design (84 kW, 9 kWh, 97 kW) costs 31 157 € by
//! the motor (paper: 28 100 €, +10.9 %) and 26 521 € by the pack (−5.6 %); its "after" design (75 kW,
//! 7 kWh, 80 kW) 25 991 € (paper: 23 200 €, +12.0 %) and 21 857 € (−5.8 %); see the tests below. The
//! paper's figures fit a converter that scales with the pack (NOTES), not the power it converts. The
//! pack energy is that of whole cells (`N·50.4 Wh`), so 9 kWh is 179 cells = 9.02 kWh.

use serde::{Deserialize, Serialize};

use crate::error::{check_range, SimError};
use crate::vehicle::Vehicle;

/// What the DC-DC converter is sized to (`[cost] dcdc_sizing`; see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DcdcSizing {
    /// The motor's electrical draw at full load (plus the auxiliary load): the power it must pass.
    #[default]
    Motor,
    /// The pack's rated discharge power `N·V_nom·I_max` (sessions 1–6).
    Pack,
}

/// Prices (Table 3, eq. 20).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CostParams {
    /// Q_ICE, €/kW (80).
    pub ice_eur_per_kw: f64,
    /// Q_EM, €/kW (90).
    pub em_eur_per_kw: f64,
    /// Q_Batt, €/kWh (200).
    pub batt_eur_per_kwh: f64,
    /// Q_DC-DC, €/kW (100).
    pub dcdc_eur_per_kw: f64,
    /// Inverter cost coefficient of eq. 20 (13.26).
    pub inverter_coefficient: f64,
    /// Inverter cost exponent of eq. 20 (1.1718).
    pub inverter_exponent: f64,
    /// What the DC-DC converter is sized to: `"motor"` (default) or `"pack"`.
    pub dcdc_sizing: DcdcSizing,
}

impl Default for CostParams {
    fn default() -> Self {
        Self {
            ice_eur_per_kw: 80.0,
            em_eur_per_kw: 90.0,
            batt_eur_per_kwh: 200.0,
            dcdc_eur_per_kw: 100.0,
            inverter_coefficient: 13.26,
            inverter_exponent: 1.1718,
            dcdc_sizing: DcdcSizing::Motor,
        }
    }
}

impl CostParams {
    /// Checks every price (messages name `cost.<key>`).
    pub fn validate(&self) -> Result<(), SimError> {
        check_range("cost.ice_eur_per_kw", self.ice_eur_per_kw, 0.0, 1e6, "€/kW")?;
        check_range("cost.em_eur_per_kw", self.em_eur_per_kw, 0.0, 1e6, "€/kW")?;
        check_range("cost.batt_eur_per_kwh", self.batt_eur_per_kwh, 0.0, 1e6, "€/kWh")?;
        check_range("cost.dcdc_eur_per_kw", self.dcdc_eur_per_kw, 0.0, 1e6, "€/kW")?;
        check_range(
            "cost.inverter_coefficient",
            self.inverter_coefficient,
            0.0,
            1e6,
            "€",
        )?;
        check_range("cost.inverter_exponent", self.inverter_exponent, 0.0, 3.0, "")?;
        Ok(())
    }
}

/// Cost of each component, €.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CostBreakdown {
    /// Engine.
    pub ice: f64,
    /// Motor.
    pub em: f64,
    /// Inverter (eq. 20).
    pub inverter: f64,
    /// Battery pack.
    pub battery: f64,
    /// DC-DC converter.
    pub dcdc: f64,
    /// Sum (eq. 18).
    pub total: f64,
}

/// The DC-DC converter's size, kW, as `sizing` says (module docs).
///
/// ```
/// use hevco_sim::{cost::*, vehicle::*};
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// assert!((dcdc_kw(&v, DcdcSizing::Pack) - 179.0 * 0.36).abs() < 1e-9);
/// assert!((dcdc_kw(&v, DcdcSizing::Motor) - 110.80).abs() < 0.01);
/// ```
pub fn dcdc_kw(vehicle: &Vehicle, sizing: DcdcSizing) -> f64 {
    match sizing {
        DcdcSizing::Pack => vehicle.pack.rated_power_kw(),
        DcdcSizing::Motor => {
            let motor = &vehicle.motor;
            let curve = motor.map().max_torque_table();
            let draw_w = curve
                .axis()
                .points()
                .iter()
                .map(|&w| motor.elec_power_w(w, motor.max_torque_nm(w)))
                .fold(0.0, f64::max);
            (draw_w / vehicle.inverter_efficiency + vehicle.config.converters.aux_power_w) / 1000.0
        }
    }
}

/// Powertrain cost of a vehicle (eq. 18–20).
///
/// ```
/// use hevco_sim::{cost::*, vehicle::*};
/// let v = Vehicle::new(&VehicleConfig::default(), hevco_sim::maps::default_engine_map(),
///     hevco_sim::maps::default_motor_map(), Design::PAPER_BEFORE).unwrap();
/// assert!((powertrain_cost(&v, &CostParams::default()).total - 31_156.7).abs() < 0.1);
/// ```
pub fn powertrain_cost(vehicle: &Vehicle, prices: &CostParams) -> CostBreakdown {
    let ice = prices.ice_eur_per_kw * vehicle.design.ice_kw;
    let em = prices.em_eur_per_kw * vehicle.design.em_kw;
    let inverter = prices.inverter_coefficient * vehicle.design.em_kw.powf(prices.inverter_exponent);
    let battery = prices.batt_eur_per_kwh * vehicle.pack.energy_kwh();
    let dcdc = prices.dcdc_eur_per_kw * dcdc_kw(vehicle, prices.dcdc_sizing);
    CostBreakdown {
        ice,
        em,
        inverter,
        battery,
        dcdc,
        total: ice + em + inverter + battery + dcdc,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Design, VehicleConfig};

    /// The cost of `design` with the DC-DC sized to the pack (the sessions 1–6 figures).
    fn cost_of(design: Design) -> CostBreakdown {
        cost_sized(design, DcdcSizing::Pack)
    }

    fn cost_sized(design: Design, dcdc_sizing: DcdcSizing) -> CostBreakdown {
        let v = Vehicle::new(
            &VehicleConfig::default(),
            crate::maps::default_engine_map(),
            crate::maps::default_motor_map(),
            design,
        )
        .unwrap();
        powertrain_cost(
            &v,
            &CostParams {
                dcdc_sizing,
                ..CostParams::default()
            },
        )
    }

    #[test]
    fn the_dcdc_sized_to_the_motor_passes_its_full_load_draw_by_hand() {
        // motor.rs's hand map: rated 100 kW at 1000 rad/s, where η(1000, 100) = ½·(0.50 + 0.85) = 0.675.
        let map = std::sync::Arc::new(crate::motor::tests::hand_map());
        let mut config = VehicleConfig::default();
        config.converters.aux_power_w = 500.0;
        let design = Design {
            ice_kw: 60.0,
            em_kw: 40.0,
            batt_kwh: 13.2,
        };
        let v = Vehicle::new(&config, crate::maps::default_engine_map(), map, design).unwrap();
        // 40 kW motor: 40 kW shaft / 0.675 = 59.259 kW at the terminals, / 0.97 inverter = 61.092 kW
        // on the bus, + 0.5 kW auxiliaries = 61.592 kW; at 100 €/kW, 6 159.2 €.
        let want_kw = 40.0 / 0.675 / 0.97 + 0.5;
        assert!(
            (dcdc_kw(&v, DcdcSizing::Motor) - want_kw).abs() < 1e-9,
            "{}",
            dcdc_kw(&v, DcdcSizing::Motor)
        );
        assert!((want_kw - 61.592).abs() < 1e-3);
        let c = powertrain_cost(&v, &CostParams::default());
        assert!((c.dcdc - 100.0 * want_kw).abs() < 1e-6, "{c:?}");
        // The pack of 13.2 kWh (262 cells × 3.6 V × 100 A = 94.3 kW) no longer sets it.
        assert!((dcdc_kw(&v, DcdcSizing::Pack) - 262.0 * 0.36).abs() < 1e-9);
    }

    #[test]
    fn the_issues_13_kwh_pack_with_a_50_kw_motor() {
        // Issue 25 case 7: 13.2 kWh and 50 kW got a 94.3 kW converter (9 432 €) sized to the pack.
        let design = Design {
            ice_kw: 30.0,
            em_kw: 50.0,
            batt_kwh: 13.2,
        };
        assert!((cost_sized(design, DcdcSizing::Pack).dcdc - 9_432.0).abs() < 1e-6);
        // By the motor: 50 kW / 0.87547 (motor + inverter at 1047 rad/s, full load) = 57.11 kW, 5 711 €.
        let motor = cost_sized(design, DcdcSizing::Motor).dcdc;
        assert!((motor - 5_711.24).abs() < 0.01, "{motor}");
    }

    #[test]
    fn paper_designs_cost_beside_the_paper() {
        // (design, paper €, ours by the motor €, ours by the pack €): the motor sizing puts both
        // +10.9 % / +12.0 % above the paper, the pack sizing −5.6 % / −5.8 % below (module docs).
        for (design, paper_eur, motor_eur, pack_eur) in [
            (Design::PAPER_BEFORE, 28_100.0, 31_156.7, 26_520.9),
            (Design::PAPER_AFTER, 23_200.0, 25_991.2, 21_857.2),
        ] {
            let (motor, pack) = (cost_sized(design, DcdcSizing::Motor), cost_of(design));
            assert!((motor.total - motor_eur).abs() < 0.1, "{motor:?}");
            assert!((pack.total - pack_eur).abs() < 0.1, "{pack:?}");
            assert!(((pack.total - paper_eur) / paper_eur).abs() < 0.07, "{pack:?}");
            assert!(
                ((motor.total - paper_eur) / paper_eur - 0.115).abs() < 0.01,
                "{motor:?}"
            );
            for c in [motor, pack] {
                assert!((c.ice + c.em + c.inverter + c.battery + c.dcdc - c.total).abs() < 1e-9);
            }
        }
        assert_eq!(CostParams::default().dcdc_sizing, DcdcSizing::Motor);
    }

    #[test]
    fn inverter_follows_eq_20() {
        let c = cost_of(Design::PAPER_BEFORE);
        assert!((c.inverter - 13.26 * 97f64.powf(1.1718)).abs() < 1e-9);
        assert!((c.dcdc - 100.0 * 179.0 * 0.36).abs() < 1e-9);
    }

    #[test]
    fn cost_follows_eq_18_to_20_and_table_3_by_hand() {
        // Table 3: 80 €/kW engine, 90 €/kW motor, 200 €/kWh battery, 100 €/kW DC-DC; eq. 20:
        // 13.26·P^1.1718 for the inverter of a P kW motor. The pack is whole 14 Ah × 3.6 V cells; the
        // DC-DC is sized to N·3.6 V·100 A.
        for (ice_kw, em_kw, batt_kwh) in [
            (84.0, 97.0, 9.0),
            (75.0, 80.0, 7.0),
            (30.0, 50.0, 3.0),
            (120.0, 120.0, 20.0),
        ] {
            let c = cost_of(Design {
                ice_kw,
                em_kw,
                batt_kwh,
            });
            let n_cells = (batt_kwh * 1000.0 / (14.0 * 3.6)).round();
            let want_ice = 80.0 * ice_kw;
            let want_em = 90.0 * em_kw;
            let want_inv = 13.26 * em_kw.powf(1.1718);
            let want_batt = 200.0 * n_cells * 14.0 * 3.6 / 1000.0;
            let want_dcdc = 100.0 * n_cells * 3.6 * 100.0 / 1000.0;
            let want = want_ice + want_em + want_inv + want_batt + want_dcdc;
            for (name, got, want) in [
                ("engine", c.ice, want_ice),
                ("motor", c.em, want_em),
                ("inverter", c.inverter, want_inv),
                ("battery", c.battery, want_batt),
                ("dcdc", c.dcdc, want_dcdc),
                ("total", c.total, want),
            ] {
                assert!(
                    (got - want).abs() < 1e-9 * want,
                    "{ice_kw}/{em_kw}/{batt_kwh}: {name} {got} € vs {want} €"
                );
            }
        }
    }

    #[test]
    fn each_price_reaches_its_own_component() {
        let v = Vehicle::new(
            &VehicleConfig::default(),
            crate::maps::default_engine_map(),
            crate::maps::default_motor_map(),
            Design::PAPER_BEFORE,
        )
        .unwrap();
        let zero = CostParams {
            ice_eur_per_kw: 0.0,
            em_eur_per_kw: 0.0,
            batt_eur_per_kwh: 0.0,
            dcdc_eur_per_kw: 0.0,
            inverter_coefficient: 0.0,
            inverter_exponent: 1.0,
            dcdc_sizing: DcdcSizing::Pack,
        };
        assert_eq!(powertrain_cost(&v, &zero).total, 0.0);
        let n_cells = 179.0;
        for (prices, want) in [
            (
                CostParams {
                    ice_eur_per_kw: 3.0,
                    ..zero
                },
                3.0 * 84.0,
            ),
            (
                CostParams {
                    em_eur_per_kw: 5.0,
                    ..zero
                },
                5.0 * 97.0,
            ),
            (
                CostParams {
                    batt_eur_per_kwh: 7.0,
                    ..zero
                },
                7.0 * n_cells * 0.0504,
            ),
            (
                CostParams {
                    dcdc_eur_per_kw: 11.0,
                    ..zero
                },
                11.0 * n_cells * 0.36,
            ),
            (
                CostParams {
                    inverter_coefficient: 2.0,
                    inverter_exponent: 2.0,
                    ..zero
                },
                2.0 * 97.0 * 97.0,
            ),
        ] {
            let got = powertrain_cost(&v, &prices).total;
            assert!((got - want).abs() < 1e-9 * want, "{prices:?}: {got} vs {want}");
        }
    }
}
