//! A cell with parameters other than Table 2's keeps them: `Cell::params` and what is derived from it
//! (the pack's rated power that sizes the DC-DC converter). Found by cargo-mutants (issue 15):
//! `Cell::params` returning the defaults went unnoticed, every other test using Table 2's cell.

use hevco_sim::battery::{Cell, CellParams, Pack};

#[test]
fn a_non_default_cell_keeps_its_parameters_and_rates_the_pack_by_them() {
    let params = CellParams {
        capacity_ah: 20.0,
        nominal_voltage_v: 3.7,
        max_discharge_current_a: 150.0,
        ..CellParams::default()
    };
    let cell = Cell::new(&params).expect("valid cell");
    assert_eq!(cell.params(), &params);
    // 20 Ah · 3.7 V = 74 Wh a cell: 10 kWh is 135.1 → 135 cells; rated power N·V_nom·I_max.
    assert!((cell.nominal_energy_wh() - 74.0).abs() < 1e-12);
    let pack = Pack::from_energy_kwh(cell, 10.0).expect("valid pack");
    assert_eq!(pack.n_cells(), 135);
    let rated_kw = 135.0 * 3.7 * 150.0 / 1000.0;
    assert!(
        (pack.rated_power_kw() - rated_kw).abs() < 1e-9,
        "{} kW vs {rated_kw} kW by hand",
        pack.rated_power_kw()
    );
}
