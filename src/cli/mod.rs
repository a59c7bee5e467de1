//! The command line: one file per subcommand, each with its clap `Args` and a `run`.
//!
//! This is the edge of the program: reading files, printing, exit codes. The
//! physics lives in the library modules these call.

pub mod bench;
pub mod compare;
pub mod figures;
pub mod fit;
pub mod hydro;
pub mod merge;
pub mod outcome;
pub mod plot;
pub mod report;
pub mod serve;
pub mod simulate;
pub mod sweep;
