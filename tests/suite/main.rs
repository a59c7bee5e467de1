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
mod aqwa_cog;
mod aqwa_lis;
mod data_quality;
mod fit_cells;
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
mod nonlinear_panel_dofs;
mod nonlinear_panel_thesis;
mod planned_refusals;
mod prediction_figures;
mod predictive_latching;
mod pto;
mod radiation;
mod reliability;
mod serve_security;
mod reliability_data;
mod reliability_files;
mod simulation;
mod study;
mod study_file_errors;
mod study_simulated;
mod thesis_planned;
mod thesis_wec;
mod thesis_wire;
mod wamit_numeric;
mod wave_flux;
mod waves;
mod web_app;
mod web_access;
mod web_figures;
mod web_form;
mod web_lists;
mod web_page;
mod web_study;
mod wetting_time;
