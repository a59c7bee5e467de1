//! Benchmarks run by `wecstudy bench <name>` (build with `--release`): each prints its own timings.
//!
//! ```no_run
//! wecstudy::bench::waves::run().unwrap(); // excitation eval cost vs components, synthesis time
//! wecstudy::bench::core::run().unwrap();  // one 1200 s irregular run with latching, ideal PTO
//! wecstudy::bench::nonlinear::run().unwrap(); // the same case with nonlinear hydrostatics
//! wecstudy::bench::panel::run().unwrap(); // the panel evaluation's force against the fast path's
//! wecstudy::bench::pto::run().unwrap();   // 1200 s with the thesis PTO
//! wecstudy::bench::sweep::run().unwrap(); // the north-sea study, 1 and 2 threads
//! wecstudy::bench::predictive::run().unwrap(); // the bound's and predictive latching's cost
//! ```

pub mod core;
pub mod nonlinear;
pub mod panel;
pub mod predictive;
pub mod pto;
pub mod sweep;
pub mod waves;
