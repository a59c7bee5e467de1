//! The integration tests, one binary: each module is one part of the tool, held true against
//! closed forms, other codes' outputs and its own invariants (one binary links the
//! dependency tree once, not once per file).

mod common;

mod bem_users;
mod bemio;
mod browser;
mod capytaine;
mod cdp;
mod consistency;
mod control;
mod data_quality;
mod drivetrain;
mod figures;
mod fuzz;
mod geometry;
mod h5_writer;
mod hydro;
mod integrator;
mod layers;
mod multi_body;
mod nemoh_aqwa;
mod nonlinear_hydrostatics;
mod nonlinear_panel;
mod planned_refusals;
mod predictive_latching;
mod pto;
mod radiation;
mod reliability;
mod serve_security;
mod reliability_data;
mod reliability_files;
mod simulation;
mod study;
mod thesis_wec;
mod wamit_numeric;
mod waves;
mod web_app;
mod web_access;
mod web_form;
mod web_study;
mod wetting_time;
