//! # hevco: co-design of a parallel hybrid electric vehicle
//!
//! The study of *Application of Ant Colony Optimization for Co-Design of Hybrid Electric Vehicles*
//! (sections 5–6): [`config`] reads the study file, [`study`] runs the nested ACO_R loops (sizes outside,
//! energy-management control inside), [`sweep`] evaluates a grid of sizes, and [`report`] and [`plots`] turn
//! the results into JSON, CSV, Markdown tables, SVG figures and an HTML page; [`export`] lays out each
//! command's results folder (which files, and their bytes) for a front-end to write.
//!
//! This crate knows nothing about terminals or argument parsing; the `hevco` binary does.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod binding;
pub mod calibrate;
pub mod config;
pub mod control;
pub mod export;
pub mod html;
pub mod objective;
pub mod optimizer_config;
pub mod pareto;
pub mod plots;
pub mod procedure;
pub mod report;
pub mod simulate;
pub mod study;
pub mod sweep;
pub mod validate;
