//! The time loop's own bookkeeping (`time_loop.rs`), against closed forms worked out here (issue 15:
//! cargo-mutants survivors of that file):
//!
//! * the trace starts at the cycle's first sample (time, speed, SoC₀), one row before the first step;
//! * a pack asked for more than a cell's physical maximum `E²/(4·R_int)` delivers that maximum, and
//!   the rest is booked as unmet power, so that the energy books still balance.

mod common;

use hevco_sim::cycle::DriveCycle;
use hevco_sim::ems::EmsParams;
use hevco_sim::sim::{simulate, simulate_with, ControllerSpec, SimOptions};
use hevco_sim::vehicle::{Design, VehicleConfig};

fn traced() -> SimOptions {
    SimOptions {
        record_trace: true,
        ..Default::default()
    }
}

#[test]
fn the_trace_starts_at_the_cycles_first_sample() {
    // Samples 5, 6, 7, 7 m/s at t = 0…3 s: the first step runs from t = 0 to 1 s, so the trace's
    // start row is t = 0 s, v = 5 m/s (not the step's 6 m/s nor its mean 5.5 m/s), SoC₀.
    let csv = "time_s,speed_mps\n0,5\n1,6\n2,7\n3,7\n";
    let cycle = DriveCycle::from_csv_reader(csv.as_bytes(), "ramp").unwrap();
    let vehicle = common::vehicle(Design::PAPER_BEFORE);
    let ems = EmsParams::default();
    let run = simulate(&vehicle, &ems, &cycle, &traced()).unwrap();
    let trace = run.trace.expect("trace");
    let start = trace.start.expect("a start row");
    assert_eq!(start.time_s, 0.0);
    assert_eq!(start.speed_mps, 5.0);
    assert_eq!(start.soc, ems.soc_initial);
    assert_eq!(trace.time_s, [1.0, 2.0, 3.0]);
}

#[test]
fn a_pack_asked_beyond_its_physical_maximum_books_the_shortfall_as_unmet() {
    // 100 kW of auxiliaries on a 1 kWh pack (1000 / 50.4 = 19.8 → 20 cells), one second standing.
    // The pack is asked aux / η_dcdc; a cell gives at most E²/(4·R_int) (E = OCV(SoC₀), V_cp = 0 at
    // the start), so the shortfall is aux / η_dcdc − 20·E²/(4·R_int), booked as unmet.
    let mut config = VehicleConfig::default();
    config.converters.aux_power_w = 100_000.0;
    let vehicle = common::vehicle_with(
        &config,
        Design {
            ice_kw: 84.0,
            em_kw: 97.0,
            batt_kwh: 1.0,
        },
    );
    assert_eq!(vehicle.pack.n_cells(), 20);
    let demand = common::tiny_demand(&vehicle, &[(0.0, 0.0)]);
    let ems = EmsParams::default();
    let run = simulate_with(
        &vehicle,
        &ControllerSpec::Prescribed {
            pwr_ice_w: &[0.0],
            ems,
        },
        &demand,
        &traced(),
    )
    .unwrap();
    let cell = vehicle.pack.cell();
    let (e, r) = (cell.ocv_v(ems.soc_initial), cell.r_int_ohm(ems.soc_initial));
    let asked_w = config.converters.aux_power_w / config.converters.dcdc_efficiency;
    let delivered_w = 20.0 * e * e / (4.0 * r);
    let want_kwh = (asked_w - delivered_w) / 3.6e6;
    let s = &run.summary;
    println!(
        "asked {asked_w:.1} W, physical maximum {delivered_w:.1} W; unmet {} kWh (want {want_kwh})",
        s.constraints.power_demand_met.unmet_kwh
    );
    assert!(want_kwh > 0.0);
    assert!(
        (s.constraints.power_demand_met.unmet_kwh - want_kwh).abs() <= 1e-9 * want_kwh,
        "unmet {} kWh, want {want_kwh}",
        s.constraints.power_demand_met.unmet_kwh
    );
    assert!(!s.constraints.power_demand_met.ok);
    assert!(s.energy_kwh.balance_residual.abs() < 1e-9, "{:?}", s.energy_kwh);
}
