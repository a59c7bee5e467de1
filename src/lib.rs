//! # wecstudy
//!
//! Power matrices for a light heaving point-absorber buoy with phase control by
//! latching — the CorPower Ocean concept as modelled in Bånkestad's 2013 KTH
//! master's thesis ("Modeling, Simulation and Dynamic control of a Wave Energy
//! Converter") — compared with optimal linear damping.
//!
//! The modules follow the physics, in the order a simulation uses them:
//!
//! | module | what it holds |
//! | --- | --- |
//! | [`hydro`] | the BEM database of a body: A(ω), B(ω), F̂exc(ω), C, readers for WAMIT and Capytaine, the built-in buoy |
//! | [`waves`] | sea states, spectra, wave components, the excitation force and elevation in time, the incident field in space |
//! | [`geometry`] | the hull: its axisymmetric profile (closed-form volumes, the fast Froude–Krylov transfer), panel meshes (revolved, GDF, NEMOH, STL), hydrostatics, the pressure integrated over the instantaneous wetted surface, linear Froude–Krylov |
//! | [`radiation`] | the radiation kernel K(t), the passive state-space fit (clarabel), direct convolution |
//! | [`body`] | the buoy: inertia, hydrostatics, drag, validity of the linear model |
//! | [`pto`] | power take-offs: the ideal damper and latch, the thesis's oscillator, gas spring, clutched flywheels and wire |
//! | [`control`] | latching by threshold or duration, linear damping, no control |
//! | [`integrator`] | adaptive Dormand–Prince 4(5) with dense output and located events |
//! | [`simulation`] | the hybrid model assembled: state, right-hand side, events, the response of one run |
//! | [`study`] | study files, sea-state grids, tuning, parallel sweeps, occurrence tables and AEP |
//! | [`output`] | a study's result files: the `cells.parquet` schema, the matrix files, `summary.md`, the run's metadata |
//! | [`reproduce`] | the thesis's experiments (figs. 2.6, 4.1–4.7) returning the records [`figures`] draws |
//! | [`figures`] | the thesis's figures and power-matrix plots |
//! | [`report`] | a study's results read back, heat maps as SVG, the self-contained report.html |
//! | [`serve`] | the local web app (`wecstudy serve`) |
//! | [`mod@bench`] | timing runs of the hot paths (`wecstudy bench`) |
//! | [`cli`] | the command line: one file per subcommand, parsing arguments, calling the library, printing |
//!
//! Beside them: [`error`] (the crate's `Error`: file:line, field, numerical) and [`atomic`]
//! (a file written whole through a temporary name and a rename), which every layer may use.
//! Imports go one way, down the table (`tests/suite/layers.rs` holds it, docs/architecture.md has
//! the map). Files and the terminal are touched at the edges only: [`cli`] (arguments,
//! printing), [`output`], [`report`], [`serve`], [`figures`] and [`mod@bench`] (result, page,
//! image and timing files), and the readers of [`hydro`] (BEM files) and [`study`] (study
//! files, the journal, shard folders).
//!
//! The model itself is written out equation by equation in `docs/model.md`.
//! Equation numbers in brackets, e.g. [2.48], are the thesis's.

pub mod atomic;
pub mod input_file;
pub mod error;

pub mod hydro;
pub mod waves;
pub mod geometry;
pub mod radiation;
pub mod body;
pub mod pto;
pub mod control;
pub mod integrator;
pub mod simulation;
pub mod study;
pub mod output;
pub mod reproduce;
pub mod figures;
pub mod report;
pub mod serve;
pub mod bench;
pub mod cli;

pub use error::{Error, Result, num};
