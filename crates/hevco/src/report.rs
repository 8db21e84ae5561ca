//! Results as JSON, CSV and Markdown: the `simulate` report, the paper's Tables 4–6 and the
//! convergence log.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use hevco_sim::cost::CostBreakdown;
use hevco_sim::ems::Mode;
use hevco_sim::sim::{Constraints, EnergyBooks, SimSummary};
use hevco_sim::vehicle::Vehicle;

mod codesign;
mod controller;
mod logs;
mod paper;
mod tables;
pub use controller::ControllerInfo;
pub use logs::{convergence_csv, history_csv, inner_convergence_csv};
pub use paper::{is_papers_study, PaperValues};
pub use tables::{study_text, tables_markdown};

/// Cycle facts in a report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleInfo {
    /// Name.
    pub name: String,
    /// Duration, s.
    pub duration_s: f64,
    /// Distance, km.
    pub distance_km: f64,
    /// Steps.
    pub n_steps: usize,
}

/// The design of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignInfo {
    /// Engine, kW.
    pub ice_kw: f64,
    /// Motor, kW.
    pub em_kw: f64,
    /// Battery asked for, kWh.
    pub batt_kwh: f64,
    /// Battery built (whole cells), kWh.
    pub batt_kwh_pack: f64,
    /// Low-pass-filter τ, s.
    pub tau_s: f64,
    /// Cells in the pack.
    pub n_cells: usize,
    /// Engine map name.
    pub engine_map: String,
    /// Motor map name.
    pub motor_map: String,
}

/// The `hevco simulate --json` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Cycle.
    pub cycle: CycleInfo,
    /// Design.
    pub design: DesignInfo,
    /// Fuel, L.
    pub fuel_l: f64,
    /// Fuel, g.
    pub fuel_g: f64,
    /// Fuel, L/100 km.
    pub fuel_l_per_100km: f64,
    /// Charge-corrected fuel (net battery energy at the run's mean engine efficiency), g.
    pub fuel_g_corrected: f64,
    /// Charge-corrected fuel, L/100 km.
    pub fuel_l_per_100km_corrected: f64,
    /// SoC at the start.
    pub soc_initial: f64,
    /// SoC at the end.
    pub soc_final: f64,
    /// Lowest SoC.
    pub soc_min: f64,
    /// Highest SoC.
    pub soc_max: f64,
    /// Lowest C-rate (charging is negative), 1/h.
    pub c_rate_min: f64,
    /// Highest C-rate, 1/h.
    pub c_rate_max: f64,
    /// Energy books, kWh.
    pub energy_kwh: EnergyBooks,
    /// Constraints (eq. 21–23, driving power).
    pub constraints: Constraints,
    /// All constraints satisfied.
    pub all_ok: bool,
    /// Powertrain cost, €.
    pub cost_eur: CostBreakdown,
    /// Time in each operating mode, s.
    pub mode_time_s: BTreeMap<String, f64>,
    /// Engine starts.
    pub engine_starts: usize,
    /// The energy-management controller of the run.
    pub controller: ControllerInfo,
}

impl RunReport {
    /// Assembles the report of one run.
    pub fn new(vehicle: &Vehicle, tau_s: f64, summary: &SimSummary, cost: CostBreakdown) -> Self {
        let s = summary;
        Self {
            cycle: CycleInfo {
                name: s.cycle_name.clone(),
                duration_s: s.duration_s,
                distance_km: s.distance_km,
                n_steps: s.n_steps,
            },
            design: DesignInfo {
                ice_kw: vehicle.design.ice_kw,
                em_kw: vehicle.design.em_kw,
                batt_kwh: vehicle.design.batt_kwh,
                batt_kwh_pack: vehicle.pack.energy_kwh(),
                tau_s,
                n_cells: vehicle.pack.n_cells(),
                engine_map: vehicle.engine.map().name.clone(),
                motor_map: vehicle.motor.map().name.clone(),
            },
            fuel_l: s.fuel_l,
            fuel_g: s.fuel_g,
            fuel_l_per_100km: s.fuel_l_per_100km,
            fuel_g_corrected: s.fuel_g_corrected,
            fuel_l_per_100km_corrected: s.fuel_l_per_100km_corrected,
            soc_initial: s.soc_initial,
            soc_final: s.soc_final,
            soc_min: s.soc_min,
            soc_max: s.soc_max,
            c_rate_min: s.c_rate_min,
            c_rate_max: s.c_rate_max,
            energy_kwh: s.energy_kwh,
            constraints: s.constraints,
            all_ok: s.constraints.all_ok(),
            cost_eur: cost,
            mode_time_s: Mode::ALL
                .iter()
                .map(|m| (m.name().to_string(), s.mode_time_s[*m as usize]))
                .collect(),
            engine_starts: s.engine_starts,
            controller: ControllerInfo::default(),
        }
    }

    /// A readable summary for the terminal.
    pub fn to_text(&self) -> String {
        let mut t = String::new();
        let d = &self.design;
        let c = &self.constraints;
        let e = &self.energy_kwh;
        let ok = |b: bool| if b { "ok" } else { "VIOLATED" };
        let _ = writeln!(
            t,
            "hevco simulate: {} ({:.0} s, {:.3} km, {} steps)",
            self.cycle.name, self.cycle.duration_s, self.cycle.distance_km, self.cycle.n_steps
        );
        let _ = writeln!(
            t,
            "design: engine {:.1} kW ({}), motor {:.1} kW ({}), battery {:.2} kWh = {} cells (asked {:.2})",
            d.ice_kw, d.engine_map, d.em_kw, d.motor_map, d.batt_kwh_pack, d.n_cells, d.batt_kwh
        );
        let _ = writeln!(t, "controller: {}", self.controller.describe());
        let _ = writeln!(t);
        let _ = writeln!(
            t,
            "  fuel                {:>10.3} L/100 km   ({:.4} L, {:.1} g)",
            self.fuel_l_per_100km, self.fuel_l, self.fuel_g
        );
        let (fc, gc, net) = (
            self.fuel_l_per_100km_corrected,
            self.fuel_g_corrected,
            e.battery_out - e.battery_in,
        );
        let _ = writeln!(
            t,
            "  fuel, charge-corr.  {fc:>10.3} L/100 km   ({gc:.1} g; battery drawn − returned {net:+.4} kWh)"
        );
        let _ = writeln!(
            t,
            "  SoC                 {:>10.2} % → {:.2} %   (min {:.2} %, max {:.2} %)",
            self.soc_initial * 100.0,
            self.soc_final * 100.0,
            self.soc_min * 100.0,
            self.soc_max * 100.0
        );
        let _ = writeln!(
            t,
            "  C-rate              {:>10.2} … {:.2} 1/h",
            self.c_rate_min, self.c_rate_max
        );
        let _ = writeln!(t, "  engine starts       {:>10}", self.engine_starts);
        let _ = writeln!(t);
        let _ = writeln!(t, "  constraints");
        let _ = writeln!(
            t,
            "    charge sustaining |SoC_f − SoC_i| = {:.3} %   {}",
            c.charge_sustaining.value * 100.0,
            ok(c.charge_sustaining.ok)
        );
        let _ = writeln!(
            t,
            "    SoC window, excursion beyond [SoC_min, SoC_max] = {:.3} %   {}",
            c.soc_window.value * 100.0,
            ok(c.soc_window.ok)
        );
        let _ = writeln!(
            t,
            "    charging C-rate ≥ limit, lowest {:.3}   {}",
            c.c_rate.value,
            ok(c.c_rate.ok)
        );
        let _ = writeln!(
            t,
            "    driving power met, unmet steps {} ({:.4} kWh)   {}",
            c.power_demand_met.unmet_steps,
            c.power_demand_met.unmet_kwh,
            ok(c.power_demand_met.ok)
        );
        let _ = writeln!(t);
        let _ = writeln!(t, "  energy (kWh)");
        for (name, v) in [
            ("wheel traction", e.traction_wheel),
            ("wheel braking", e.braking_wheel),
            ("fuel", e.fuel),
            ("battery out", e.battery_out),
            ("battery in", e.battery_in),
            ("friction brakes", e.friction_brake),
            ("engine loss", e.loss_engine),
            ("gearbox loss", e.loss_gearbox),
            ("motor loss", e.loss_motor),
            ("balance residual", e.balance_residual),
        ] {
            let _ = writeln!(t, "    {name:<18} {v:>12.5}");
        }
        let _ = writeln!(t);
        let k = &self.cost_eur;
        let _ = writeln!(
            t,
            "  cost: {:.0} € (engine {:.0}, motor {:.0}, inverter {:.0}, battery {:.0}, DC-DC {:.0})",
            k.total, k.ice, k.em, k.inverter, k.battery, k.dcdc
        );
        t
    }
}
