//! Powertrain layouts (`[powertrain] layout`): where the motor meets the driveline, which decides its
//! speed and the losses between it and the wheels, and the gears the engine may use at each step.
//!
//! * `after-gearbox` ([`Layout::AfterGearbox`], the default, the paper's): the motor drives the wheels
//!   through its own fixed reduction `G_r` (`transmission.motor_reduction_ratio`, efficiency
//!   `motor_reduction_efficiency`), after the gearbox (a P3/P4 machine in the P0–P4 naming); its speed is
//!   `ω_em = G_r·ω_wheel` whatever the gear, and the engine chooses its gear by its own power (the gear
//!   rule of [`crate::transmission`]).
//! * `p2` ([`Layout::P2`]): the motor sits between the engine's disconnect clutch and the gearbox, on
//!   the gearbox input shaft (the Hyundai/Kia TMED hybrids, VW/Audi, BMW, Mercedes P2 hybrids). It
//!   shares the gearbox's ratios and its losses: `ω_em = G_k·G_fd,k·ω_wheel` in the step's gear `k`,
//!   and its wheel power passes the gearbox's efficiency (`transmission.gearbox_efficiency`, β
//!   convention; `motor_reduction_*` are not used). The disconnect clutch opens in electric-only
//!   driving: the engine is declutched and does not turn (no drag, no fuel unless the controller keeps
//!   it on, when it idles declutched). One shaft carries both machines, so the gear is that of the
//!   shift schedule ([`shift_schedule_gear`]) on the whole traction demand and the combined full-load
//!   torque of the shaft, whichever machine serves; the engine runs in that gear or not at all. When
//!   braking or coasting the gearbox shifts down for regeneration ([`regen_gear`]): the gear in which
//!   the motor's generating limit absorbs the most power (production P2 gearboxes do; held in the top
//!   gear, a motor sized for the engine's speeds sits below its base speed and recovers less).
//!   Losses on the shared shaft: the machines' wheel powers are converted to the shaft in the
//!   direction of the gearbox's net flow ([`StepGearing::gen_in`]), so a motor that charges from the
//!   engine in traction costs no gearbox loss of its own. One case stays approximate: an engine that
//!   charges while the car brakes (hybrid charging in braking, rare) is booked through the gearbox
//!   both ways (÷η to the wheel side, the motor's ·η back), (1/η − η) of that power too much.
//!
//! Adding a layout: a variant here, its arm in [`Layout::gearing`] (the motor speed, the motor's
//! driveline efficiency, the engine's gears) and its tests (`tests/layout.rs`); the controllers, the
//! DP and the books see the layout only through [`StepGearing`].

use serde::{Deserialize, Serialize};

/// Where the motor sits in the driveline (`[powertrain] layout`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Layout {
    /// The motor after the gearbox on its own fixed reduction (the paper's layout, the default).
    #[default]
    #[serde(rename = "after-gearbox")]
    AfterGearbox,
    /// The motor on the gearbox input shaft behind the engine's disconnect clutch.
    #[serde(rename = "p2")]
    P2,
}

impl Layout {
    /// Every layout.
    pub const ALL: [Layout; 2] = [Layout::AfterGearbox, Layout::P2];

    /// The name in `[powertrain] layout`.
    pub fn name(self) -> &'static str {
        match self {
            Layout::AfterGearbox => "after-gearbox",
            Layout::P2 => "p2",
        }
    }
}

/// The `[powertrain]` section of a vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PowertrainParams {
    /// Where the motor sits (default `after-gearbox`, the paper's).
    pub layout: Layout,
}

impl PowertrainParams {
    /// True for the paper's layout (the section is then not written).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The driveline of one step as the layout sets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepGearing {
    /// Motor speed, rad/s.
    pub(crate) w_em: f64,
    /// A generating motor's shaft power per W of its wheel power (`shaft = wheel · gen_in`), and its
    /// inverse `gen_out` (`wheel = shaft · gen_out`): after the gearbox `η_red` (its own reduction,
    /// wheel to motor); on a P2 shaft the direction of the gearbox's *net* flow decides: braking `η_gb`,
    /// but in traction `1/η_gb`, since the power the motor takes from the engine on the shared shaft
    /// never passes the gearbox (the engine's wheel power, shaft/η_gb, counts the loss of what it
    /// does not send through), so that both machines' losses add up to the net flow's.
    pub(crate) gen_in: f64,
    pub(crate) gen_out: f64,
    /// First gear index the engine may use (0 = first gear).
    pub(crate) gear_lo: usize,
    /// One past the last gear index the engine may use.
    pub(crate) gear_hi: usize,
}

/// What the shift schedule of a shaft with both machines needs (gathered once per run).
pub(crate) struct Shaft<'a> {
    /// Overall ratio per gear (gearbox × final drive), first gear first.
    pub(crate) ratios: &'a [f64],
    /// Lowest input speed at which a gear is chosen, rad/s.
    pub(crate) min_shift_rad_s: f64,
    /// Highest input speed (the engine's top speed), rad/s.
    pub(crate) max_rad_s: f64,
    /// Largest fraction of the full-load torque before shifting down.
    pub(crate) max_torque_fraction: f64,
    /// Gearbox efficiency.
    pub(crate) eta_gb: f64,
    /// The motor's driveline efficiency (its reduction's; P2: the gearbox's) and its inverse.
    pub(crate) eta_motor: f64,
    pub(crate) inv_eta_motor: f64,
}

impl Layout {
    /// The step's gearing at wheel speed `w_wheel` and wheel demand `pwr_dem_w`: `g_r` the motor's
    /// own reduction (after-gearbox); for P2 `full_load_nm(ω)` the shaft's combined full-load torque
    /// (traction) and `gen_limit_nm(ω)` the motor's generating torque limit, ≥ 0 (braking).
    #[inline(always)]
    pub(crate) fn gearing(
        self,
        shaft: &Shaft<'_>,
        g_r: f64,
        w_wheel: f64,
        pwr_dem_w: f64,
        full_load_nm: impl Fn(f64) -> f64,
        gen_limit_nm: impl Fn(f64) -> f64,
    ) -> StepGearing {
        match self {
            Layout::AfterGearbox => StepGearing {
                w_em: w_wheel * g_r,
                gen_in: shaft.eta_motor,
                gen_out: shaft.inv_eta_motor,
                gear_lo: 0,
                gear_hi: shaft.ratios.len(),
            },
            Layout::P2 => {
                let traction = pwr_dem_w > 0.0;
                let k = if traction {
                    shift_schedule_gear(shaft, w_wheel, pwr_dem_w, full_load_nm)
                } else {
                    regen_gear(shaft, w_wheel, gen_limit_nm)
                };
                let (gen_in, gen_out) = if traction {
                    (shaft.inv_eta_motor, shaft.eta_motor)
                } else {
                    (shaft.eta_motor, shaft.inv_eta_motor)
                };
                StepGearing {
                    w_em: w_wheel * shaft.ratios[k],
                    gen_in,
                    gen_out,
                    gear_lo: k,
                    gear_hi: k + 1,
                }
            }
        }
    }
}

/// The gear of a P2 shaft when braking or coasting: the one whose input speed `ω_in ≤ ω_max` lets the
/// motor's generating limit absorb the most, `T_gen(ω_in)·ω_in`; of equal ones the highest (above
/// the motor's base speed every gear absorbs its rated power: the motor turns slowest). Standing:
/// the top gear (the motor at rest in any).
pub(crate) fn regen_gear(shaft: &Shaft<'_>, w_wheel: f64, gen_limit_nm: impl Fn(f64) -> f64) -> usize {
    most_power_gear(shaft, w_wheel, gen_limit_nm)
}

/// The gear within `ω_max` in which `torque_nm(ω_in)·ω_in` is largest; of equal ones the highest
/// (the top gear when every gear over-speeds or none gives power).
fn most_power_gear(shaft: &Shaft<'_>, w_wheel: f64, torque_nm: impl Fn(f64) -> f64) -> usize {
    let n = shaft.ratios.len();
    let mut best = (f64::NEG_INFINITY, n - 1);
    for k in (0..n).rev() {
        let w_in = w_wheel * shaft.ratios[k];
        if w_in <= shaft.max_rad_s {
            let pwr_w = torque_nm(w_in) * w_in;
            if pwr_w > best.0 {
                best = (pwr_w, k);
            }
        }
    }
    best.1
}

/// The shift schedule of a shaft that carries both machines (P2) in traction: the gear rule of
/// [`crate::transmission`] applied to the whole traction demand `P_dem/η_gb` at the gearbox
/// input and the combined full-load torque `full_load_nm(ω_in)` (engine at `max(ω_in, ω_idle)` plus
/// motor): the highest gear with `ω_min ≤ ω_in ≤ ω_max` and `P_in/ω_in ≤ f·T_full(ω_in)`; if none
/// qualifies, the gear within `ω_max` whose full-load power `T_full·ω_in` is largest.
pub(crate) fn shift_schedule_gear(
    shaft: &Shaft<'_>,
    w_wheel: f64,
    pwr_dem_w: f64,
    full_load_nm: impl Fn(f64) -> f64,
) -> usize {
    let n = shaft.ratios.len();
    let pwr_in_w = pwr_dem_w / shaft.eta_gb;
    for k in (0..n).rev() {
        let w_in = w_wheel * shaft.ratios[k];
        if w_in >= shaft.min_shift_rad_s
            && w_in <= shaft.max_rad_s
            && pwr_in_w <= shaft.max_torque_fraction * full_load_nm(w_in) * w_in
        {
            return k;
        }
    }
    most_power_gear(shaft, w_wheel, full_load_nm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shaft(ratios: &[f64]) -> Shaft<'_> {
        Shaft {
            ratios,
            min_shift_rad_s: 120.0,
            max_rad_s: 600.0,
            max_torque_fraction: 0.9,
            eta_gb: 0.95,
            eta_motor: 0.95,
            inv_eta_motor: 1.0 / 0.95,
        }
    }

    fn not_asked(_: f64) -> f64 {
        panic!("not asked")
    }

    /// A P2 step's gearing in gear `k`: in traction a generating motor takes its power from the
    /// engine before the gearbox (`gen_in = 1/η`), braking from the wheels through it (`η`).
    fn gearing(w_em: f64, k: usize, traction: bool) -> StepGearing {
        let (gen_in, gen_out) = if traction {
            (1.0 / 0.95, 0.95)
        } else {
            (0.95, 1.0 / 0.95)
        };
        StepGearing {
            w_em,
            gen_in,
            gen_out,
            gear_lo: k,
            gear_hi: k + 1,
        }
    }

    #[test]
    fn names_round_trip_through_toml() {
        for layout in Layout::ALL {
            let text = format!("layout = \"{}\"\n", layout.name());
            let p: PowertrainParams = toml::from_str(&text).unwrap();
            assert_eq!(p.layout, layout);
            assert_eq!(toml::to_string(&p).unwrap(), text);
        }
        assert_eq!(PowertrainParams::default().layout, Layout::AfterGearbox);
        assert!(toml::from_str::<PowertrainParams>("layout = \"p3\"\n").is_err());
    }

    #[test]
    fn after_gearbox_turns_the_motor_with_the_wheels_and_leaves_every_gear_to_the_engine() {
        let ratios = [14.0, 8.0, 5.0, 3.5];
        let g = Layout::AfterGearbox.gearing(&shaft(&ratios), 8.0, 30.0, 5e3, not_asked, not_asked);
        let want = StepGearing {
            w_em: 240.0,
            gen_in: 0.95,
            gen_out: 1.0 / 0.95,
            gear_lo: 0,
            gear_hi: 4,
        };
        assert_eq!(g, want);
    }

    #[test]
    fn p2_schedule_by_hand() {
        // Constant 100 N·m shaft: at ω_wheel = 40 rad/s the gears turn the input at 560, 320, 200,
        // 140 rad/s; full-load power 0.9·100·ω_in = 50.4, 28.8, 18, 12.6 kW at the input.
        let ratios = [14.0, 8.0, 5.0, 3.5];
        let s = shaft(&ratios);
        let flat = |_: f64| 100.0;
        let at = |w_wheel: f64, pwr_w: f64| Layout::P2.gearing(&s, 0.0, w_wheel, pwr_w, flat, not_asked);
        let gear = |pwr_w: f64| at(40.0, pwr_w);
        // Light load: the top gear, the motor at the top gear's input speed.
        assert_eq!(gear(1e3), gearing(140.0, 3, true));
        // 12.6 kW at the input is the top gear's edge (wheel 12.6·0.95 kW); just above: third.
        assert_eq!(gear(12_600.0 * 0.95 * (1.0 - 1e-9)).gear_lo, 3);
        assert_eq!(gear(12_600.0 * 0.95 * (1.0 + 1e-9)).gear_lo, 2);
        assert_eq!(gear(20e3 * 0.95).gear_lo, 1);
        // Beyond every gear's full load: the gear with the most power (first, 560 rad/s).
        assert_eq!(gear(60e3).gear_lo, 0);
        // Over-speed: at 50 rad/s first gear turns 700 > 600 rad/s and is never chosen.
        assert_eq!(at(50.0, 60e3).gear_lo, 1);
        // Below the shift speed in every gear (ω_wheel = 5: 70 … 17.5 rad/s): first gear.
        assert_eq!(at(5.0, 1e3), gearing(70.0, 0, true));
    }

    #[test]
    fn p2_braking_shifts_down_to_the_gear_that_regenerates_most() {
        // A motor with 100 N·m up to its base speed of 250 rad/s, then 25 kW: at ω_wheel = 40 rad/s
        // the gears turn it at 500, 320, 200, 140 rad/s and absorb 25, 25, 20, 14 kW: of the two
        // best the higher, second gear.
        let ratios = [12.5, 8.0, 5.0, 3.5];
        let s = shaft(&ratios);
        let gen = |w: f64| if w <= 250.0 { 100.0 } else { 25e3 / w };
        let brake = |w_wheel: f64, pwr_w: f64| Layout::P2.gearing(&s, 0.0, w_wheel, pwr_w, not_asked, gen);
        assert_eq!(brake(40.0, -1e4), gearing(320.0, 1, false));
        // Coasting (zero demand) shifts the same way.
        assert_eq!(brake(40.0, 0.0).gear_lo, 1);
        // At ω_wheel = 10 rad/s (125 … 35 rad/s) every gear is below base speed: the fastest, first.
        assert_eq!(brake(10.0, -1e3).gear_lo, 0);
        // First gear over the shaft's top speed (ω_wheel = 50: 625 rad/s) is not used; second and
        // third (400, 250 rad/s) absorb 25 kW each: third.
        assert_eq!(brake(50.0, -1e3).gear_lo, 2);
        // Standing: the top gear, the motor at rest.
        assert_eq!(brake(0.0, 0.0), gearing(0.0, 3, false));
    }
}
