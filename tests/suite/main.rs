//! The integration tests, one binary: each module is one part of the tool, held true against
//! closed forms, other codes' outputs and its own invariants (one binary links the
//! dependency tree once, not once per file).

mod common;

mod browser;
mod capytaine;
mod consistency;
mod control;
mod data_quality;
mod figures;
mod fuzz;
mod hydro;
mod integrator;
mod layers;
mod nemoh_aqwa;
mod pto;
mod radiation;
mod reliability;
mod reliability_data;
mod reliability_files;
mod simulation;
mod study;
mod waves;
