//! Component technologies: the built-in engine, motor and cell models by name (`[maps] engine =
//! "atkinson-di"`, `motor = "pmsm"`, `battery = "hev-power"`), each from the physical models of
//! [`super::model`] with parameters from public data (named in each model's docs), never fitted to one
//! vehicle. Maps are scaled by torque to the designed power like any map.

use std::sync::{Arc, OnceLock};

use crate::battery::CellParams;
use crate::engine::EngineMap;
use crate::error::SimError;
use crate::motor::MotorMap;

use super::model;

/// A built-in engine technology.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EngineTechnology {
    /// The default: a 1990s port-injected SI engine like ADVISOR's `FC_SI41` (peak 34 %).
    PortInjected,
    /// A modern Atkinson-cycle direct-injection engine (Hyundai Kappa 1.6 GDi class, peak 40 %).
    AtkinsonDi,
    /// A turbocharged direct-injection engine (Hyundai Smartstream 1.6 T-GDi class).
    TurboDi,
}

impl EngineTechnology {
    /// Every engine technology.
    pub const ALL: [EngineTechnology; 3] = [Self::PortInjected, Self::AtkinsonDi, Self::TurboDi];

    /// The name used in `[maps] engine` and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::PortInjected => "si-pfi",
            Self::AtkinsonDi => "atkinson-di",
            Self::TurboDi => "turbo-di",
        }
    }

    fn model(self) -> &'static model::WillansEngine {
        match self {
            Self::PortInjected => &model::SI_PFI_41,
            Self::AtkinsonDi => &model::ATKINSON_DI,
            Self::TurboDi => &model::TURBO_DI,
        }
    }

    /// The technology's map (built once and shared).
    pub fn map(self) -> Arc<EngineMap> {
        static MAPS: [OnceLock<Arc<EngineMap>>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
        let idx = Self::ALL.iter().position(|t| *t == self).unwrap_or(0);
        MAPS[idx]
            .get_or_init(|| {
                // The models' constants are fixed and tested, so building from them cannot fail.
                Arc::new(
                    self.model()
                        .build_map()
                        .expect("a built-in engine model builds a valid map"),
                )
            })
            .clone()
    }
}

/// A built-in motor (+ inverter) technology.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MotorTechnology {
    /// The default: an AC induction motor like ADVISOR's `MC_AC75`.
    Induction,
    /// An interior permanent-magnet synchronous motor, as production hybrids use.
    Pmsm,
    /// The same IPM motor wound for a P2 hybrid's gearbox input shaft (base speed 1800 rpm,
    /// `model::P2_BASE_SPEED_RAD_S`).
    PmsmP2,
}

impl MotorTechnology {
    /// Every motor technology.
    pub const ALL: [MotorTechnology; 3] = [Self::Induction, Self::Pmsm, Self::PmsmP2];

    /// The name used in `[maps] motor`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Induction => "induction",
            Self::Pmsm => "pmsm",
            Self::PmsmP2 => "pmsm-p2",
        }
    }

    /// The technology's map (built once and shared).
    pub fn map(self) -> Arc<MotorMap> {
        static MAPS: [OnceLock<Arc<MotorMap>>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
        let (idx, model) = match self {
            Self::Induction => (0, model::INDUCTION_AC75),
            Self::Pmsm => (1, model::PMSM),
            Self::PmsmP2 => (
                2,
                model::PMSM.rewound(
                    "hevco-ipmsm-p2",
                    "P2 IPM synchronous motor",
                    model::P2_BASE_SPEED_RAD_S,
                ),
            ),
        };
        MAPS[idx]
            .get_or_init(|| {
                Arc::new(
                    model
                        .build_map()
                        .expect("a built-in motor model builds a valid map"),
                )
            })
            .clone()
    }
}

/// A built-in battery cell technology.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellTechnology {
    /// The default: the paper's 14 Ah energy cell (Table 2), −3 C charging.
    PaperEnergy,
    /// A lithium-ion power cell of a hybrid's pack (6.5 Ah class, high C-rate).
    HevPower,
}

impl CellTechnology {
    /// Every cell technology.
    pub const ALL: [CellTechnology; 2] = [Self::PaperEnergy, Self::HevPower];

    /// The name used in `[maps] battery`.
    pub fn name(self) -> &'static str {
        match self {
            Self::PaperEnergy => "paper-14ah",
            Self::HevPower => "hev-power",
        }
    }

    /// The cell's parameters.
    pub fn params(self) -> CellParams {
        match self {
            Self::PaperEnergy => CellParams::default(),
            Self::HevPower => hev_power_cell(),
        }
    }
}

/// A hybrid's lithium-ion power cell: 6.5 Ah, 3.7 V nominal (the Ioniq's and Niro's 1.56 kWh packs are
/// 64 such cells in series, 240 V; Hyundai's published specification). The OCV and the shape of the
/// resistances and the RC time constant over SoC are the high-power Kokam NMC pouch cell's (MathWorks
/// Simscape Battery's default 1RC table at 293 K, after Huria et al., IEEE IEVC 2012;
/// `../shared/data/maps/battery_li_nmc27ah_1rc.csv`), the resistances scaled so that R_int is 2.0 mΩ
/// at 50 % SoC (13 mΩ·Ah). That magnitude is our assumption, typical of 5–7 Ah HEV power cells
/// (1.5–3 mΩ); no public table of the Ioniq's cell exists. Limits as HEV power cells are rated: 30 C
/// discharge (195 A; A123's AHR32113 power cell: 200 A at 4.5 Ah), −20 C charging (a 32 kW motor
/// regenerating into a 1.56 kWh pack needs 20 C).
fn hev_power_cell() -> CellParams {
    // Kokam 27 Ah at 293 K: SoC, OCV (V), R0 (Ω), R1 (Ω), τ1 (s).
    const KOKAM_293K: [(f64, f64, f64, f64, f64); 7] = [
        (0.0, 3.50, 0.0085, 0.0029, 36.0),
        (0.1, 3.57, 0.0085, 0.0024, 45.0),
        (0.25, 3.63, 0.0087, 0.0026, 105.0),
        (0.5, 3.71, 0.0082, 0.0016, 29.0),
        (0.75, 3.93, 0.0083, 0.0023, 77.0),
        (0.9, 4.08, 0.0085, 0.0018, 33.0),
        (1.0, 4.19, 0.0085, 0.0017, 39.0),
    ];
    const CAPACITY_AH: f64 = 6.5;
    // R_int at 50 % SoC: 2.0 mΩ.
    let r_scale = 2.0e-3 / KOKAM_293K[3].2;
    CellParams {
        capacity_ah: CAPACITY_AH,
        nominal_voltage_v: 3.7,
        max_discharge_current_a: 30.0 * CAPACITY_AH,
        min_voltage_v: 2.8,
        max_voltage_v: 4.25,
        charge_c_rate_limit: -20.0,
        soc: KOKAM_293K.iter().map(|r| r.0).collect(),
        ocv_v: KOKAM_293K.iter().map(|r| r.1).collect(),
        r_int_ohm: KOKAM_293K.iter().map(|r| r.2 * r_scale).collect(),
        r_p_ohm: KOKAM_293K.iter().map(|r| r.3 * r_scale).collect(),
        // C = τ/R with τ unchanged.
        c_p_f: KOKAM_293K.iter().map(|r| r.4 / (r.3 * r_scale)).collect(),
    }
}

impl std::str::FromStr for EngineTechnology {
    type Err = SimError;

    fn from_str(text: &str) -> Result<Self, SimError> {
        Self::ALL.into_iter().find(|t| t.name() == text).ok_or_else(|| {
            SimError::invalid("engine technology", text, "one of si-pfi, atkinson-di, turbo-di")
        })
    }
}

impl std::str::FromStr for MotorTechnology {
    type Err = SimError;

    fn from_str(text: &str) -> Result<Self, SimError> {
        Self::ALL
            .into_iter()
            .find(|t| t.name() == text)
            .ok_or_else(|| SimError::invalid("motor technology", text, "one of induction, pmsm, pmsm-p2"))
    }
}

impl std::str::FromStr for CellTechnology {
    type Err = SimError;

    fn from_str(text: &str) -> Result<Self, SimError> {
        Self::ALL
            .into_iter()
            .find(|t| t.name() == text)
            .ok_or_else(|| SimError::invalid("battery technology", text, "one of paper-14ah, hev-power"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::battery::Cell;
    use crate::engine::Engine;
    use crate::motor::Motor;

    /// The engine of a technology at the map's own size.
    fn engine(tech: EngineTechnology) -> Engine {
        let map = tech.map();
        let kw = map.rated_power_w() / 1000.0;
        Engine::new(map, kw).unwrap()
    }

    /// Lowest BSFC over a fine grid inside the full-load curve, g/kWh, and its efficiency.
    fn min_bsfc(map: &Engine) -> (f64, f64) {
        let (lo, hi) = (map.map().idle_speed_rad_s(), map.map().max_speed_rad_s());
        let mut best = f64::INFINITY;
        for i in 0..=100 {
            let w = lo + (hi - lo) * f64::from(i) / 100.0;
            let t_max = map.max_torque_nm(w);
            for j in 1..=100 {
                let t = t_max * f64::from(j) / 100.0;
                let bsfc = map.fuel_rate_g_s(w, t) / (w * t) * 3.6e6;
                best = best.min(bsfc);
            }
        }
        (best, 3.6e6 / (best * map.map().fuel_lhv_j_per_g()))
    }

    #[test]
    fn the_engine_technologies_reach_their_documented_peak_efficiencies() {
        // Peaks from the models' sources: FC_SI41 34 % (ADVISOR 247.9 g/kWh), the Kappa 1.6 GDi
        // Atkinson 40 %, a downsized turbo GDI 36–38 %.
        for (tech, lo, hi) in [
            (EngineTechnology::PortInjected, 0.335, 0.345),
            (EngineTechnology::AtkinsonDi, 0.395, 0.405),
            (EngineTechnology::TurboDi, 0.36, 0.38),
        ] {
            let (bsfc, eta) = min_bsfc(&engine(tech));
            assert!(eta > lo && eta < hi, "{}: {bsfc:.1} g/kWh, {eta:.4}", tech.name());
        }
    }

    #[test]
    fn the_atkinson_engine_matches_the_public_part_load_and_idle_figures() {
        let map = engine(EngineTechnology::AtkinsonDi);
        // Rated power 77.2 kW (Kappa 1.6 GDi: 105 hp at 5700 rpm) and 147 N·m at 4000 rpm.
        assert!(
            (map.rated_power_w() - 77_200.0).abs() < 50.0,
            "{}",
            map.rated_power_w()
        );
        let w4000 = 4000.0 * std::f64::consts::PI / 30.0;
        assert!((map.max_torque_nm(w4000) - 147.0).abs() < 1.0);
        // 2 bar BMEP at 1750 rpm: ADVISOR's FC_PRIUS_JPN Atkinson map has 0.26–0.27 at 2.1 bar.
        let w = 1750.0 * std::f64::consts::PI / 30.0;
        let t = 2.0e5 * 1.58e-3 / (4.0 * std::f64::consts::PI);
        let eta = w * t / (map.fuel_rate_g_s(w, t) * map.map().fuel_lhv_j_per_g());
        assert!(eta > 0.25 && eta < 0.29, "{eta}");
        // Zero-load fuel at 1000 rpm: that map 0.104 g/s for 1.5 L; ours at 1.58 L within 15 %.
        let idle = map.fuel_rate_g_s(map.map().idle_speed_rad_s(), 0.0);
        assert!((idle - 0.104 * 1.58 / 1.5).abs() < 0.15 * 0.104, "{idle}");
    }

    #[test]
    fn the_turbo_engine_holds_its_torque_plateau() {
        let map = engine(EngineTechnology::TurboDi);
        let rpm = |n: f64| n * std::f64::consts::PI / 30.0;
        for n in [1600.0, 2500.0, 4400.0] {
            assert!(
                (map.max_torque_nm(rpm(n)) - 265.0).abs() < 3.0,
                "{n} rpm: {}",
                map.max_torque_nm(rpm(n))
            );
        }
        assert!(
            (map.rated_power_w() - 132_000.0).abs() < 500.0,
            "{}",
            map.rated_power_w()
        );
    }

    #[test]
    fn the_pmsm_is_more_efficient_than_the_induction_motor_everywhere_it_matters() {
        let (ind, pm) = (
            Motor::new(MotorTechnology::Induction.map(), 75.0).unwrap(),
            Motor::new(MotorTechnology::Pmsm.map(), 75.0).unwrap(),
        );
        let mut peak = 0.0f64;
        for w in [100.0, 300.0, 600.0, 900.0] {
            for frac in [0.1, 0.3, 0.6, 0.9] {
                let t = frac * pm.max_torque_nm(w);
                assert!(pm.efficiency(w, t) > ind.efficiency(w, t), "{w} rad/s, {t} N·m");
                peak = peak.max(pm.efficiency(w, t));
            }
        }
        assert!(peak > 0.947 && peak < 0.97, "{peak}");
    }

    #[test]
    fn the_p2_motor_is_the_pmsm_with_its_speed_axis_scaled_to_an_1800_rpm_base() {
        let (pm, p2) = (MotorTechnology::Pmsm.map(), MotorTechnology::PmsmP2.map());
        let s = model::P2_BASE_SPEED_RAD_S / model::PMSM.base_speed_rad_s();
        assert!((p2.max_speed_rad_s() - s * pm.max_speed_rad_s()).abs() < 1e-9);
        // Sized to 32 kW (the Ioniq's): the peak torque of a 1800 rpm base, 32 kW / 188.5 rad/s.
        let (a, b) = (Motor::new(pm, 32.0).unwrap(), Motor::new(p2, 32.0).unwrap());
        assert!((b.max_torque_nm(50.0) - 32e3 / model::P2_BASE_SPEED_RAD_S).abs() < 1e-6);
        // The same efficiency at corresponding points (speed × s, torque / s), within the maps'
        // interpolation on their own grids (the grid points correspond too).
        for w in [50.0, 150.0, 300.0, 600.0, 900.0] {
            for frac in [-0.8, -0.3, 0.2, 0.5, 0.9] {
                let t = frac * a.max_torque_nm(w);
                let (ea, eb) = (a.efficiency(w, t), b.efficiency(s * w, t / s));
                assert!((ea - eb).abs() < 1e-9, "{w} rad/s, {t} N·m: {ea} vs {eb}");
            }
        }
        assert_eq!(
            "pmsm-p2".parse::<MotorTechnology>().unwrap(),
            MotorTechnology::PmsmP2
        );
    }

    #[test]
    fn the_power_cell_is_valid_and_takes_twenty_c_where_the_paper_cell_takes_three() {
        let cell = Cell::new(&CellTechnology::HevPower.params()).unwrap();
        let p = cell.params();
        assert_eq!(p.charge_c_rate_limit, -20.0);
        // 64 cells in series × 3.7 V × 6.5 Ah = 1.539 kWh: the Ioniq's 1.56 kWh within 2 %.
        let pack_kwh = 64.0 * p.nominal_voltage_v * p.capacity_ah / 1000.0;
        assert!((pack_kwh - 1.56).abs() / 1.56 < 0.02, "{pack_kwh}");
        // R_int 2.0 mΩ at 50 % SoC, the Kokam shape around it (R0 at 0 % / 50 % = 8.5 / 8.2).
        assert!((p.r_int_ohm[3] - 2.0e-3).abs() < 1e-15);
        assert!((p.r_int_ohm[0] / p.r_int_ohm[3] - 8.5 / 8.2).abs() < 1e-12);
        assert!("hev-power".parse::<CellTechnology>().unwrap() == CellTechnology::HevPower);
        assert!("nimh"
            .parse::<CellTechnology>()
            .unwrap_err()
            .to_string()
            .contains("paper-14ah"));
    }
}
