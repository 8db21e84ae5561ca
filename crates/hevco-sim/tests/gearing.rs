//! Gearing as certification data gives it (`hevco_sim::transmission`): a final drive per gear (a
//! dual-clutch gearbox's two) drives the engine at `v·G_k·G_fd,k/R_w` in the time loop and both
//! layouts, and a given N/V is checked against gears × final drive × tyre radius, with an error that
//! names the key and the values.

mod common;

use hevco_sim::ems::EmsParams;
use hevco_sim::layout::Layout;
use hevco_sim::sim::{simulate_with, ControllerSpec, SimOptions};
use hevco_sim::transmission::{TransmissionParams, N_V_TOLERANCE};
use hevco_sim::vehicle::{Design, VehicleConfig};

/// A seven-speed dual-clutch box: gears 1, 2, 4, 5 on one output shaft (final drive 4.867), 3, 6, 7
/// on the other (3.650) — the layout of Hyundai's 7DCT (ratios here made up, decreasing overall).
fn dct() -> TransmissionParams {
    TransmissionParams {
        gear_ratios: vec![3.643, 2.174, 1.826, 1.024, 0.809, 0.854, 0.717],
        final_drive_ratios: Some(vec![4.867, 4.867, 3.650, 4.867, 4.867, 3.650, 3.650]),
        ..TransmissionParams::default()
    }
}

#[test]
fn each_gear_uses_its_own_final_drive() {
    let tx = dct();
    tx.validate().unwrap();
    assert_eq!(tx.overall_ratio(0), 3.643 * 4.867);
    assert_eq!(tx.overall_ratio(2), 1.826 * 3.650);
    assert_eq!(tx.overall_ratio(6), 0.717 * 3.650);
    // Without per-gear final drives, the one final drive.
    assert_eq!(TransmissionParams::default().overall_ratio(1), 1.94 * 3.9);
    // The engine alone at 5 … 30 m/s, light load: the trace's engine speed is v·G_k·G_fd,k/R_w in the
    // gear it reports (held at idle below it), in both layouts.
    for layout in Layout::ALL {
        let mut config = VehicleConfig {
            transmission: dct(),
            ..VehicleConfig::default()
        };
        config.powertrain.layout = layout;
        let v = common::vehicle_with(&config, Design::PAPER_BEFORE);
        let speeds: Vec<(f64, f64)> = (1..=30).map(|k| (f64::from(k), 3e3)).collect();
        let demand = common::tiny_demand(&v, &speeds);
        let engine: Vec<f64> = demand.steps.iter().map(|s| s.pwr_wheel_w).collect();
        let options = SimOptions {
            record_trace: true,
            ..Default::default()
        };
        let spec = ControllerSpec::Prescribed {
            pwr_ice_w: &engine,
            ems: EmsParams::default(),
        };
        let trace = simulate_with(&v, &spec, &demand, &options)
            .unwrap()
            .trace
            .unwrap();
        let idle = v.engine.map().idle_speed_rad_s();
        let mut gears = std::collections::BTreeSet::new();
        for (i, step) in demand.steps.iter().enumerate() {
            let k = usize::from(trace.gear[i]) - 1;
            let (g, fd) = (
                config.transmission.gear_ratios[k],
                config.transmission.final_drive_ratios.as_ref().unwrap()[k],
            );
            let want = (step.spd_wheel_rad_s * (g * fd)).max(idle);
            assert_eq!(
                trace.spd_ice_rad_s[i],
                want,
                "{layout:?}, step {i}, gear {}",
                k + 1
            );
            gears.insert(k);
        }
        assert!(
            gears.contains(&2) && gears.contains(&3) && gears.contains(&6),
            "{layout:?}: {gears:?}"
        );
    }
}

#[test]
fn per_gear_final_drives_are_checked() {
    let short = TransmissionParams {
        final_drive_ratios: Some(vec![4.0; 3]),
        ..dct()
    };
    let msg = short.validate().unwrap_err().to_string();
    assert!(
        msg.contains("transmission.final_drive_ratios")
            && msg.contains("3 ratios")
            && msg.contains("7 gears"),
        "{msg}"
    );
    // Third gear on the shorter final drive of the *first* shaft would not be below second overall.
    let mut rising = dct();
    rising.final_drive_ratios.as_mut().unwrap()[2] = 6.0;
    let msg = rising.validate().unwrap_err().to_string();
    assert!(
        msg.contains("final_drive_ratios[2]") && msg.contains("decreasing overall"),
        "{msg}"
    );
    let mut negative = dct();
    negative.final_drive_ratios.as_mut().unwrap()[4] = -1.0;
    assert!(negative
        .validate()
        .unwrap_err()
        .to_string()
        .contains("final_drive_ratios[4]"));
}

#[test]
fn n_v_is_checked_against_the_gearing() {
    // The paper's gearing: top 0.80 × 3.9 = 3.12 at R_w = 0.287 m: 3.12/0.287 rad/s per m/s
    // = 103.81 rpm per m/s = 46.41 rpm/mph = 28.84 rpm/(km/h).
    let per_mps = 3.12 / 0.287 * 30.0 / std::f64::consts::PI;
    let per_mph = per_mps * 0.44704;
    let per_kmh = per_mps / 3.6;
    let tx = TransmissionParams::default();
    assert!((tx.n_v_of_gearing_rpm_per_mph(0.287) - per_mph).abs() < 1e-9);
    let with = |mph: Option<f64>, kmh: Option<f64>| {
        let mut config = VehicleConfig::default();
        config.transmission.n_v_rpm_per_mph = mph;
        config.transmission.n_v_rpm_per_kmh = kmh;
        config.validate()
    };
    with(Some(per_mph), None).unwrap();
    with(None, Some(per_kmh)).unwrap();
    with(
        Some(per_mph * (1.0 + 0.9 * N_V_TOLERANCE)),
        Some(per_kmh * (1.0 - 0.9 * N_V_TOLERANCE)),
    )
    .unwrap();
    let msg = with(Some(per_mph * (1.0 + 1.1 * N_V_TOLERANCE)), None)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("transmission.n_v_rpm_per_mph")
            && msg.contains(&format!("{per_mph:.2}"))
            && msg.contains("3.1200")
            && msg.contains("0.287"),
        "{msg}"
    );
    let msg = with(None, Some(40.0)).unwrap_err().to_string();
    assert!(
        msg.contains("transmission.n_v_rpm_per_kmh") && msg.contains(&format!("{per_kmh:.2}")),
        "{msg}"
    );
    // From a vehicle file, the error names the file too.
    let text = "[transmission]\nn_v_rpm_per_mph = 30.0\n";
    let msg = VehicleConfig::from_toml_str(text, "car.toml")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("car.toml") && msg.contains("n_v_rpm_per_mph"),
        "{msg}"
    );
}
