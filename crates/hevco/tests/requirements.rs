//! Behavioural tests of the study (issue 15): the performance requirements, the mass model and a
//! cycle mix each move the optimum, to where an independent calculation written here says it must be.
//!
//! * **Top speed on the engine alone.** Torque scaling makes the engine's tractive force proportional
//!   to its size, so the smallest engine that holds `v` on the flat is
//!   `P = P_map · F_res(v) / F_map(v)`, `F_map` the map engine's best-gear force
//!   `T_max(max(ω, ω_idle))·G·G_fd·η_gb/R_w` and `F_res = ½ρC_DAv² + C_r·m·g`. With cost as the
//!   objective the optimum engine sits on that size.
//! * **Gradeability with the mass model.** Holding grade `g` at `v` asks
//!   `P·f = m(P)·g_n·(sin a + C_r cos a) + ½ρC_DAv²` with `f = F_map(v)/P_map` and the mass model
//!   `m(P) = m₀ + k_ICE·(P − P₀) + …`: a linear equation in `P`. The mass model makes the engine that of the lighter vehicle (the optimum's
//!   motor and battery are below the initial design's), by what the equation says.
//! * **0–100 km/h.** `m·C_J·dv/dt = F_ICE(v) + F_EM(v) − F_res(v)` integrated here (RK4, 1 ms) with the
//!   library's force curves: the optimum meets the requirement, and the design 2 % smaller in engine
//!   and motor does not (the requirement binds).
//! * **Cycle mix.** With cost as the objective every cycle's constraints must hold, so the optimum of a
//!   mix costs at least as much as that of each of its cycles alone; a mix of the NEDC with a cycle of
//!   harder braking (WLTC) moves the battery from the NEDC's optimum to the other cycle's, and the
//!   mix's fuel is the distance-weighted mean of its cycles' fuels at the same design and τ.
//!
//! Run with `cargo test --release -p hevco --test requirements -- --nocapture` for the figures.

use std::ops::ControlFlow;

use hevco::config::{Config, PerformanceConfig};
use hevco::study::{DesignPoint, Study, StudyResult};
use hevco_sim::cycle::DriveCycle;
use hevco_sim::maps::{default_engine_map, default_motor_map};
use hevco_sim::performance::{engine_force_n, motor_force_n};
use hevco_sim::vehicle::{BodyParams, Design, Vehicle};

/// How far above the size a requirement needs the study's optimum may sit: the outer ACO_R meets a
/// requirement from the feasible side, within its budget (measured, seed 1: +1.17 % for the top
/// speed, +1.03 % for the gradeability at fixed mass, +1.45 % with the mass model).
const OPTIMIZER_SLACK: f64 = 1.016;

fn study_on(config: Config, cycles: Vec<(DriveCycle, f64)>) -> Study {
    Study::with_cycles(config, default_engine_map(), default_motor_map(), cycles).expect("valid study")
}

fn run(study: &Study) -> StudyResult {
    study.run(|_| ControlFlow::Continue(())).expect("the study runs")
}

/// Only the named requirements (the others 0 = off).
/// The study configuration of these tests: the paper's inner loop (τ alone; the subject here is the
/// requirement, and the τ search is faster), no sequential baseline, no DP reference.
fn base() -> Config {
    Config {
        control: hevco::control::ControlConfig::paper(),
        sequential_baseline: false,
        dp_reference: hevco::config::DpReferenceConfig::off(),
        ..Config::default()
    }
}

fn requirements(accel_s: f64, top_speed_kmh: f64, grade_pct: f64) -> PerformanceConfig {
    PerformanceConfig {
        enabled: true,
        accel_0_100_s_max: accel_s,
        top_speed_ice_kmh_min: top_speed_kmh,
        top_speed_hybrid_kmh_min: 0.0,
        gradeability_pct_min: grade_pct,
        ..PerformanceConfig::default()
    }
}

/// Best-gear tractive force of the *map* engine (unscaled) at `v`, N, and the map's rated power, W.
fn map_engine_force_n(config: &Config, v_mps: f64) -> (f64, f64) {
    let map = default_engine_map();
    let tx = &config.transmission;
    let r_w = config.body.wheel_radius_m;
    let force = tx
        .gear_ratios
        .iter()
        .map(|g| {
            let ratio = g * tx.final_drive_ratio;
            let w = v_mps * ratio / r_w;
            if w > map.max_speed_rad_s() {
                0.0
            } else {
                map.max_torque_table().eval(w.max(map.idle_speed_rad_s())) * ratio * tx.gearbox_efficiency
                    / r_w
            }
        })
        .fold(0.0, f64::max);
    (force, map.rated_power_w())
}

fn drag_n(b: &BodyParams, v_mps: f64) -> f64 {
    0.5 * b.air_density_kg_m3 * b.drag_coefficient * b.frontal_area_m2 * v_mps * v_mps
}

fn sizes(d: &DesignPoint) -> String {
    format!(
        "{:.3} kW / {:.3} kWh / {:.3} kW, τ {:.2} s",
        d.ice_kw,
        d.batt_kwh,
        d.em_kw,
        d.tau.s()
    )
}

fn design(d: &DesignPoint) -> Design {
    Design {
        ice_kw: d.ice_kw,
        em_kw: d.em_kw,
        batt_kwh: d.batt_kwh,
    }
}

fn nedc() -> Vec<(DriveCycle, f64)> {
    vec![(DriveCycle::nedc(), 1.0)]
}

#[test]
fn a_top_speed_requirement_sizes_the_engine_to_the_road_load_at_that_speed() {
    let top_kmh = 175.0;
    let config = Config {
        performance: requirements(0.0, top_kmh, 0.0),
        ..base()
    };
    let b = config.body.clone();
    let v = top_kmh / 3.6;
    let (f_map, p_map_w) = map_engine_force_n(&config, v);
    let f_res = drag_n(&b, v) + b.rolling_resistance_coefficient * b.mass_kg * b.gravity_m_s2;
    let ice_needed_kw = p_map_w * f_res / f_map / 1000.0;
    let r = run(&study_on(config, nedc()));
    let d = r.after.design;
    println!(
        "top speed ≥ {top_kmh} km/h: engine needed {ice_needed_kw:.3} kW (F_res {f_res:.1} N); optimum {} \
         (top speed {:.2} km/h), {:.1} €",
        sizes(&d),
        r.after.performance.top_speed_ice_kmh,
        r.after.cost_eur
    );
    assert!(
        r.after.all_ok && r.after.performance_ok == Some(true),
        "{:?}",
        r.after.constraints
    );
    assert!(
        ice_needed_kw > 30.0 + 5.0,
        "the requirement must move the engine off its bound"
    );
    // Not below the size the road load asks for (up to the top-speed bisection's resolution) …
    assert!(
        d.ice_kw >= ice_needed_kw * (1.0 - 1e-6),
        "engine {} kW below the {ice_needed_kw} kW the road load needs",
        d.ice_kw
    );
    // … and on it, up to the optimizer's resolution (measured: +1.17 %).
    assert!(
        d.ice_kw <= ice_needed_kw * OPTIMIZER_SLACK,
        "engine {} kW, {ice_needed_kw} kW would do",
        d.ice_kw
    );
    assert!(
        r.binding_constraints.iter().any(|b| b.id == "top_speed_ice"),
        "{:?}",
        r.binding_constraints
    );
}

/// The smallest engine that holds `grade_pct` at `v_kmh` on the engine alone, with the vehicle mass
/// `m₀ + k·P` (kg, `k` in kg/kW), kW.
fn engine_for_grade_kw(config: &Config, grade_pct: f64, v_kmh: f64, m0_kg: f64, k_kg_per_kw: f64) -> f64 {
    let b = config.body.clone();
    let v = v_kmh / 3.6;
    let (f_map, p_map_w) = map_engine_force_n(config, v);
    let a = (grade_pct / 100.0).atan();
    let slope = b.gravity_m_s2 * (a.sin() + b.rolling_resistance_coefficient * a.cos());
    // P·f_kw = (m₀ + k·P)·slope + drag, f_kw = force per kW of engine.
    let f_kw = f_map / (p_map_w / 1000.0);
    (m0_kg * slope + drag_n(&b, v)) / (f_kw - k_kg_per_kw * slope)
}

#[test]
fn the_mass_model_moves_the_gradeability_engine_by_what_the_force_balance_says() {
    let grade_pct = 10.0;
    let base = Config {
        performance: requirements(0.0, 0.0, grade_pct),
        ..base()
    };
    let v_kmh = base.performance.gradeability_speed_kmh;
    let fixed = run(&study_on(base.clone(), nedc()));
    let mut with_mass = base.clone();
    with_mass.mass.enabled = true;
    let moving = run(&study_on(with_mass.clone(), nedc()));

    // Without the mass model: Table 1's mass.
    let need_fixed = engine_for_grade_kw(&base, grade_pct, v_kmh, base.body.mass_kg, 0.0);
    // With it: m = m_T1 + k_ICE·(P − P₀) + k_EM·(P_EM − P_EM,0) + k_B·(E − E₀) at the optimum's motor
    // and battery.
    let (m, d0, d) = (&with_mass.mass, &with_mass.design, &moving.after.design);
    let m0 = with_mass.body.mass_kg - m.ice_kg_per_kw * d0.ice_kw
        + m.em_kg_per_kw * (d.em_kw - d0.em_kw)
        + m.batt_kg_per_kwh * (d.batt_kwh - d0.batt_kwh);
    let need_moving = engine_for_grade_kw(&with_mass, grade_pct, v_kmh, m0, m.ice_kg_per_kw);
    let mass_by_hand = m0 + m.ice_kg_per_kw * d.ice_kw;
    println!(
        "gradeability {grade_pct} % at {v_kmh} km/h: fixed mass: need {need_fixed:.3} kW, optimum {}; mass model: \
         need {need_moving:.3} kW, optimum {} ({:.1} kg, by hand {mass_by_hand:.1} kg)",
        sizes(&fixed.after.design),
        sizes(d),
        moving.after.mass_kg
    );
    assert!(
        (moving.after.mass_kg - mass_by_hand).abs() < 1e-9,
        "{} kg",
        moving.after.mass_kg
    );
    assert_eq!(fixed.after.mass_kg, base.body.mass_kg);
    // The mass model changes the answer by more than the optimizer's resolution.
    assert!(
        need_fixed - need_moving > 0.02 * need_fixed,
        "{need_fixed} vs {need_moving} kW"
    );
    for (what, r, need) in [
        ("fixed mass", &fixed, need_fixed),
        ("mass model", &moving, need_moving),
    ] {
        let ice = r.after.design.ice_kw;
        assert!(r.after.all_ok && r.after.performance_ok == Some(true), "{what}");
        assert!(
            ice > 30.0 + 5.0,
            "{what}: the requirement must move the engine off its bound"
        );
        assert!(
            ice >= need * (1.0 - 1e-6) && ice <= need * OPTIMIZER_SLACK,
            "{what}: engine {ice} kW, the force balance needs {need} kW"
        );
    }
}

/// 0–100 km/h by RK4 with a 1 ms step on `m·C_J·dv/dt = F_ICE + F_EM − F_res` (flat road), s.
fn accel_0_100_s(vehicle: &Vehicle, soc: f64) -> f64 {
    let b = &vehicle.config.body;
    let m_eff = b.mass_kg * b.rotational_inertia_coefficient;
    let accel = |v: f64| {
        (engine_force_n(vehicle, v) + motor_force_n(vehicle, v, soc)
            - drag_n(b, v)
            - b.rolling_resistance_coefficient * b.mass_kg * b.gravity_m_s2)
            / m_eff
    };
    let (dt, target) = (1e-3, 100.0 / 3.6);
    let (mut t, mut v) = (0.0, 0.0);
    loop {
        let k1 = accel(v);
        let k2 = accel(v + 0.5 * dt * k1);
        let k3 = accel(v + 0.5 * dt * k2);
        let k4 = accel(v + dt * k3);
        let v_next = v + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if v_next >= target {
            return t + dt * (target - v) / (v_next - v);
        }
        assert!(v_next > v && t < 120.0, "100 km/h not reached");
        (t, v) = (t + dt, v_next);
    }
}

#[test]
fn a_0_100_requirement_grows_the_powertrain_until_it_just_holds() {
    let config = base();
    let s0 = study_on(config.clone(), nedc());
    let unconstrained = run(&s0);
    let soc = config.ems.initial.soc;
    let t_unconstrained = accel_0_100_s(
        &s0.vehicle(design(&unconstrained.after.design)).expect("vehicle"),
        soc,
    );
    // A requirement 2 s faster than the unconstrained optimum manages.
    let t_max = (t_unconstrained - 2.0).round();
    let s = study_on(
        Config {
            performance: requirements(t_max, 0.0, 0.0),
            ..config
        },
        nedc(),
    );
    let r = run(&s);
    let d = r.after.design;
    let t_opt = accel_0_100_s(&s.vehicle(design(&d)).expect("vehicle"), soc);
    let mut smaller = design(&d);
    smaller.ice_kw *= 0.98;
    smaller.em_kw *= 0.98;
    let t_smaller = accel_0_100_s(&s.vehicle(smaller).expect("vehicle"), soc);
    println!(
        "0–100 km/h: unconstrained optimum {} takes {t_unconstrained:.3} s; requirement {t_max} s: optimum {} \
         takes {t_opt:.3} s here, {:?} s in the library; 2 % smaller {t_smaller:.3} s",
        sizes(&unconstrained.after.design),
        sizes(&d),
        r.after.performance.accel_0_100_s
    );
    assert!(r.after.all_ok && r.after.performance_ok == Some(true));
    assert!(d.ice_kw + d.em_kw > unconstrained.after.design.ice_kw + unconstrained.after.design.em_kw + 5.0);
    // The library's 0.01 s Euler step against RK4 at 1 ms: within 0.2 %.
    assert!(t_opt <= t_max * 1.002, "{t_opt} s > {t_max} s");
    assert!(t_smaller > t_max, "{t_smaller} s: the requirement does not bind");
}

#[test]
fn a_cycle_mix_needs_what_its_hardest_cycle_needs_and_averages_fuel_by_distance() {
    let wltc = hevco_sim::cycles::builtin("wltc3b").expect("built-in WLTC");
    let config = base();
    let alone_nedc = run(&study_on(config.clone(), nedc()));
    let alone_wltc = run(&study_on(config.clone(), vec![(wltc.clone(), 1.0)]));
    let mix_study = study_on(config, vec![(DriveCycle::nedc(), 1.0), (wltc.clone(), 1.0)]);
    let mix = run(&mix_study);
    println!(
        "NEDC alone {} {:.1} €; WLTC alone {} {:.1} €; mix 1:1 {} {:.1} €",
        sizes(&alone_nedc.after.design),
        alone_nedc.after.cost_eur,
        sizes(&alone_wltc.after.design),
        alone_wltc.after.cost_eur,
        sizes(&mix.after.design),
        mix.after.cost_eur
    );
    assert!(mix.after.all_ok);
    let hardest = alone_nedc.after.cost_eur.max(alone_wltc.after.cost_eur);
    assert!(
        mix.after.cost_eur >= hardest * (1.0 - 0.005),
        "mix {} € below its hardest cycle's {hardest} €",
        mix.after.cost_eur
    );
    // The mix moved the optimum: it is not the NEDC's (measured 7.85 against 7.25 kWh, 15 482 against
    // 15 361 €; the battery costs 200 €/kWh since the DC-DC is sized to the motor).
    assert!(
        mix.after.design.batt_kwh > alone_nedc.after.design.batt_kwh + 0.3
            && mix.after.cost_eur > alone_nedc.after.cost_eur,
        "mix {} / {} € vs NEDC {} / {} €",
        sizes(&mix.after.design),
        mix.after.cost_eur,
        sizes(&alone_nedc.after.design),
        alone_nedc.after.cost_eur
    );
    // Fuel: the distance-weighted mean (weights are shares of distance) of each cycle's own run.
    let mut fuel = 0.0;
    for (cycle, share) in [(DriveCycle::nedc(), 0.5), (wltc, 0.5)] {
        let one = study_on(mix_study.config().clone(), vec![(cycle, 1.0)]);
        fuel += share * one.outcome(&mix.after.design).expect("outcome").fuel_l_per_100km;
    }
    assert!(
        (mix.after.fuel_l_per_100km - fuel).abs() < 1e-12 * fuel,
        "mix fuel {} vs the weighted mean {fuel}",
        mix.after.fuel_l_per_100km
    );
}
