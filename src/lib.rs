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
//! | [`waves`] | sea states, spectra, wave components, the excitation force and elevation in time |
//! | [`radiation`] | the radiation kernel K(t), the passive state-space fit (clarabel), direct convolution |
//! | [`body`] | the buoy: inertia, hydrostatics, drag, validity of the linear model |
//! | [`pto`] | power take-offs: the ideal damper and latch, the thesis's oscillator, gas spring, clutched flywheels and wire |
//! | [`control`] | latching by threshold or duration, linear damping, no control |
//! | [`integrator`] | adaptive Dormand–Prince 4(5) with dense output and located events |
//! | [`simulation`] | the hybrid model assembled: state, right-hand side, events, the response of one run |
//! | [`study`] | study files, sea-state grids, tuning, parallel sweeps, occurrence tables and AEP |
//! | [`output`] | Parquet and text output |
//! | [`figures`] | the thesis's figures and power-matrix plots |
//! | [`report`] | a study's results read back, heat maps as SVG, the self-contained report.html |
//! | [`serve`] | the local web app (`wecstudy serve`) |
//! | [`cli`] | the command line (the only place besides [`output`] that touches files and the terminal) |
//!
//! The model itself is written out equation by equation in `docs/model.md`.
//! Equation numbers in brackets, e.g. [2.48], are the thesis's.

pub mod atomic;
pub mod error;

pub mod hydro;
pub mod waves;
pub mod radiation;
pub mod body;
pub mod pto;
pub mod control;
pub mod integrator;
pub mod simulation;
pub mod study;
pub mod output;
pub mod figures;
pub mod report;
pub mod serve;
pub mod bench;
pub mod cli;

pub use error::{Error, Result};
