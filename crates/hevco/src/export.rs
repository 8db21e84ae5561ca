//! The results folders of `optimize`, `sweep`, `pareto` and `validate`: which files each holds (the
//! layout: [`STUDY_FILES`], [`SWEEP_FILES`], [`PARETO_FILES`], [`validation_files`]) and what is in them, one [`Artefact`] per file,
//! built from the exporters (`report` for Markdown and CSV, `html` for the page, `plots` for the
//! SVGs, `sweep` and `pareto` for their CSVs, serde for JSON and TOML). The library writes no file:
//! a front-end writes the artefacts where it wants (the CLI into a staging folder that never replaces
//! a file hevco did not write, `crates/hevco-cli/src/results.rs`).

use std::borrow::Cow;

use hevco_sim::error::SimError;
use hevco_sim::sim::Trace;

use crate::config::Config;
use crate::pareto::{pareto_csv, ParetoResult};
use crate::plots::{contour_svg, convergence_svg, figure10_svg, figure11_svg, pareto_svg, Metric};
use crate::report;
use crate::study::{DesignPoint, Study, StudyResult};
use crate::sweep::{sweep_csv, SweepPoint};
use crate::validate::Validation;

/// One file of a results folder: its name in the folder and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Artefact {
    /// File name (no folder): fixed by the layout, or made from the input (a validation's
    /// per-vehicle traces, [`validation_trace_files`]).
    pub name: Cow<'static, str>,
    /// Contents.
    pub bytes: Vec<u8>,
}

impl Artefact {
    fn text(name: impl Into<Cow<'static, str>>, text: String) -> Self {
        Self {
            name: name.into(),
            bytes: text.into_bytes(),
        }
    }
}

/// Why an artefact could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A run the artefact needs failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// Drawing, formatting or serialising failed (`what`: the artefact).
    #[error("{what}: {message}")]
    Format {
        /// The artefact and step, e.g. "drawing Figure 10".
        what: &'static str,
        /// The cause.
        message: String,
    },
}

fn failed(what: &'static str, e: impl std::fmt::Display) -> ExportError {
    ExportError::Format {
        what,
        message: e.to_string(),
    }
}

/// The files of a study's folder (`hevco optimize`), in the order [`study_folder`] makes them.
pub const STUDY_FILES: &[&str] = &[
    "config.toml",
    "result.json",
    "tables.md",
    "convergence.csv",
    "inner_convergence.csv",
    "history.csv",
    "trace_before.csv",
    "trace_after.csv",
    "figure10_power_soc_crate.svg",
    "figure11_fuel_cost.svg",
    "convergence.svg",
    "report.html",
];

/// The files of a sweep's folder (`hevco sweep`).
pub const SWEEP_FILES: &[&str] = &["config.toml", "sweep.csv", "sweep_cost.svg", "sweep_fuel.svg"];

/// The files of a Pareto run's folder (`hevco pareto`).
pub const PARETO_FILES: &[&str] = &["config.toml", "pareto.csv", "pareto.json", "pareto.svg"];

/// tables.md: the paper's tables, and for ECMS the equivalence factor of the before and after designs
/// (one more run of each: the study keeps no controller output).
fn study_tables(study: &Study, result: &StudyResult, config: &Config) -> Result<String, ExportError> {
    let mut tables = report::tables_markdown(result, &config.bounds);
    if result.controller.ecms().is_some() {
        let s_of = |p: &DesignPoint| -> Result<String, ExportError> {
            let run = crate::simulate::simulate_design(study, p, false)?;
            Ok(run
                .report
                .run
                .controller
                .ecms_s
                .map_or("—".into(), |s| format!("{s:.4}")))
        };
        let line = format!(
            "ECMS equivalence factor s (primary cycle): before {}, after {}.\n\n",
            s_of(&result.before.design)?,
            s_of(&result.after.design)?
        );
        if let Some(at) = tables.find("## Table 4") {
            tables.insert_str(at, &line);
        }
    }
    Ok(tables)
}

/// result.json: the study result without the bulky history (which goes to history.csv).
fn result_json(result: &StudyResult) -> Result<serde_json::Value, ExportError> {
    let mut v = serde_json::to_value(result).map_err(|e| failed("serialising result.json", e))?;
    if let Some(obj) = v.as_object_mut() {
        obj.remove("history");
    }
    Ok(v)
}

/// Every file of a study's folder ([`STUDY_FILES`]): `config` is the configuration as recorded
/// (what `--resume` and `simulate --from` read back), `study` the study that produced `result` (it
/// re-runs the before and after designs for their traces).
pub fn study_folder(
    study: &Study,
    config: &Config,
    result: &StudyResult,
) -> Result<Vec<Artefact>, ExportError> {
    let json = serde_json::to_string_pretty(&result_json(result)?)
        .map_err(|e| failed("serialising result.json", e))?;
    let tables = study_tables(study, result, config)?;
    let trace_of = |p: &DesignPoint| -> Result<Trace, ExportError> {
        let (_, r) = study.simulate(p, true)?;
        r.trace.ok_or_else(|| ExportError::Format {
            what: "a trace",
            message: "the trace was not recorded".into(),
        })
    };
    let before = trace_of(&result.before.design)?;
    let after = trace_of(&result.after.design)?;
    let csv_of = |trace: &Trace| -> Result<Vec<u8>, ExportError> {
        let mut buf = Vec::new();
        trace
            .write_csv(&mut buf)
            .map_err(|e| failed("formatting a trace", e))?;
        Ok(buf)
    };
    let fig10 = figure10_svg(&before, &after, &config.ems, &config.constraints)
        .map_err(|e| failed("drawing Figure 10", e))?;
    let fig11 = figure11_svg(result).map_err(|e| failed("drawing Figure 11", e))?;
    let conv = convergence_svg(result).map_err(|e| failed("drawing the convergence plot", e))?;
    let page = crate::html::report_html(
        result,
        &tables,
        &[
            (
                "Figure 10: power split, SoC and C-rate over the cycle, before and after",
                &fig10,
            ),
            (
                "Figure 11: fuel consumption and powertrain cost, before and after",
                &fig11,
            ),
            (
                "Convergence of the outer search and the inner (control) search of the optimum",
                &conv,
            ),
        ],
    );
    Ok(vec![
        Artefact::text("config.toml", config.to_toml_string()),
        Artefact::text("result.json", json),
        Artefact::text("tables.md", tables),
        Artefact::text("convergence.csv", report::convergence_csv(result)),
        Artefact::text("inner_convergence.csv", report::inner_convergence_csv(result)),
        Artefact::text("history.csv", report::history_csv(result)),
        Artefact {
            name: "trace_before.csv".into(),
            bytes: csv_of(&before)?,
        },
        Artefact {
            name: "trace_after.csv".into(),
            bytes: csv_of(&after)?,
        },
        Artefact::text("figure10_power_soc_crate.svg", fig10),
        Artefact::text("figure11_fuel_cost.svg", fig11),
        Artefact::text("convergence.svg", conv),
        Artefact::text("report.html", page),
    ])
}

/// Every file of a sweep's folder ([`SWEEP_FILES`]).
pub fn sweep_folder(config: &Config, points: &[SweepPoint]) -> Result<Vec<Artefact>, ExportError> {
    let cost = contour_svg(points, Metric::Cost).map_err(|e| failed("drawing the cost map", e))?;
    let fuel = contour_svg(points, Metric::Fuel).map_err(|e| failed("drawing the fuel map", e))?;
    Ok(vec![
        Artefact::text("config.toml", config.to_toml_string()),
        Artefact::text("sweep.csv", sweep_csv(points)),
        Artefact::text("sweep_cost.svg", cost),
        Artefact::text("sweep_fuel.svg", fuel),
    ])
}

/// Every file of a Pareto run's folder ([`PARETO_FILES`]).
pub fn pareto_folder(config: &Config, result: &ParetoResult) -> Result<Vec<Artefact>, ExportError> {
    let json = serde_json::to_string_pretty(result).map_err(|e| failed("serialising pareto.json", e))?;
    let svg = pareto_svg(result).map_err(|e| failed("drawing the Pareto front", e))?;
    Ok(vec![
        Artefact::text("config.toml", config.to_toml_string()),
        Artefact::text("pareto.csv", pareto_csv(result)),
        Artefact::text("pareto.json", json),
        Artefact::text("pareto.svg", svg),
    ])
}

/// The fixed files of a validation's folder (`hevco validate`); the per-vehicle traces follow
/// ([`validation_files`]).
pub const VALIDATION_FILES: &[&str] = &[
    "technology.toml",
    "validation.json",
    "validation.csv",
    "validation.md",
    "predicted_vs_measured.svg",
    "report.html",
];

/// The tests whose runs a validation's folder holds, as their trace files name them.
const VALIDATION_TESTS: [&str; 2] = ["ftp75", "hwfet"];

/// The trace files of each vehicle (FTP-75, HWFET), from the test vehicle ids in the file's order:
/// `trace_<id>_ftp75.csv`, the id cut to letters, digits, `-` and `_`; a repeated id gets `-2`, `-3`….
///
/// ```
/// let names = hevco::export::validation_trace_files(&["AE-U0G6GD048F", "a/b", "a/b"]);
/// assert_eq!(names[0], ["trace_AE-U0G6GD048F_ftp75.csv", "trace_AE-U0G6GD048F_hwfet.csv"]);
/// assert_eq!(names[1][0], "trace_a_b_ftp75.csv");
/// assert_eq!(names[2][1], "trace_a_b-2_hwfet.csv");
/// ```
pub fn validation_trace_files(ids: &[&str]) -> Vec<[String; 2]> {
    let mut seen = std::collections::BTreeMap::<String, usize>::new();
    ids.iter()
        .map(|id| {
            let mut stem: String = id
                .chars()
                .take(60)
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            if stem.is_empty() {
                stem = "vehicle".into();
            }
            let n = seen.entry(stem.clone()).or_insert(0);
            *n += 1;
            if *n > 1 {
                stem = format!("{stem}-{n}");
            }
            VALIDATION_TESTS.map(|test| format!("trace_{stem}_{test}.csv"))
        })
        .collect()
}

/// Every file of a validation's folder: [`VALIDATION_FILES`], then each vehicle's traces
/// ([`validation_trace_files`]).
pub fn validation_files(ids: &[&str]) -> Vec<String> {
    let fixed = VALIDATION_FILES.iter().map(|f| f.to_string());
    fixed
        .chain(validation_trace_files(ids).into_iter().flatten())
        .collect()
}

/// Every file of a validation's folder ([`validation_files`], in that order): the technology as used,
/// the JSON, CSV and Markdown of the result, the predicted-vs-measured figure, the page with each
/// vehicle's FTP-75 run, and each vehicle's traces.
pub fn validation_folder(v: &Validation) -> Result<Vec<Artefact>, ExportError> {
    let json = crate::validate::validation_json(v).map_err(|e| failed("serialising validation.json", e))?;
    let tech = toml::to_string(&v.technology).map_err(|e| failed("serialising technology.toml", e))?;
    let table = crate::validate::validation_markdown(v);
    let scatter = crate::plots::validation_svg(v).map_err(|e| failed("drawing the validation plot", e))?;
    let ids: Vec<&str> = v.vehicles.iter().map(|p| p.test_vehicle_id.as_str()).collect();
    let names = validation_trace_files(&ids);
    let mut traces = Vec::new();
    let mut figures = Vec::new();
    for (p, names) in v.vehicles.iter().zip(names) {
        for ((test, t), name) in crate::validate::tests_of(p).into_iter().zip(names) {
            let Some(trace) = &t.trace else {
                continue;
            };
            let mut bytes = Vec::new();
            trace
                .write_csv(&mut bytes)
                .map_err(|e| failed("formatting a trace", e))?;
            traces.push(Artefact {
                name: name.into(),
                bytes,
            });
            if test == "FTP-75" {
                let title = format!("{} ({}): FTP-75, ECMS", p.model, p.test_vehicle_id);
                let svg = crate::plots::validation_trace_svg(&title, trace)
                    .map_err(|e| failed("drawing a vehicle's run", e))?;
                let caption = format!(
                    "{} ({}), FTP-75 with the ECMS: {:.1} mpg predicted{}; {} engine starts.",
                    p.model,
                    p.test_vehicle_id,
                    t.predicted_mpg,
                    t.measured_mpg
                        .map_or(String::new(), |m| format!(", {m:.1} measured")),
                    t.engine_starts
                );
                figures.push((caption, svg));
            }
        }
    }
    let page = crate::html::validation_html(v, &table, &scatter, &figures);
    let mut files = vec![
        Artefact::text("technology.toml", tech),
        Artefact::text("validation.json", json),
        Artefact::text("validation.csv", crate::validate::validation_csv(v)),
        Artefact::text("validation.md", table),
        Artefact::text("predicted_vs_measured.svg", scatter),
        Artefact::text("report.html", page),
    ];
    files.extend(traces);
    Ok(files)
}
