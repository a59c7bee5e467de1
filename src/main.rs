//! `wecstudy`: the command-line front end. All work is done by the library;
//! this file only parses arguments, dispatches, and turns errors into a message
//! and a non-zero exit code.

use clap::{Parser, Subcommand};
use wecstudy::cli;

/// Power matrices for a heaving point-absorber with latching phase control,
/// from BEM data (WAMIT, Capytaine, or the built-in CorPower-like buoy).
#[derive(Debug, Parser)]
#[command(name = "wecstudy", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Summarise a hydrodynamic dataset (WAMIT .out or .1/.3/.hst, Capytaine .nc, NEMOH run folder, AQWA .AH1, or `builtin`) and run its checks.
    Hydro(cli::hydro::Args),
    /// Fit the radiation kernel with a passive state-space model and report its quality.
    Fit(cli::fit::Args),
    /// Run one simulation of a study's device in one sea state and write its time series.
    Simulate(cli::simulate::Args),
    /// Run a study: sweep sea states and strategies in parallel, tune, write power matrices.
    Sweep(cli::sweep::Args),
    /// Join the outputs of `sweep --shard K/N` runs into one result.
    Merge(cli::merge::Args),
    /// Reproduce the thesis's figures on the built-in buoy.
    Figures(cli::figures::Args),
    /// Plot power matrices, capture width and AEP contributions of a sweep's results.
    Plot(cli::plot::Args),
    /// Compare two sweeps' results: AEP per strategy, power ratio maps (e.g. linear against nonlinear hydrostatics).
    Compare(cli::compare::Args),
    /// Write one self-contained report.html of a sweep's results.
    Report(cli::report::Args),
    /// Serve the local web app: run cases, browse studies, run a study.
    Serve(cli::serve::Args),
    /// Print benchmark figures (wall time, steps, events) for the hot paths.
    Bench(cli::bench::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let ok = |r: anyhow::Result<()>| r.map(|()| std::process::ExitCode::SUCCESS);
    let result = match &cli.command {
        Command::Hydro(a) => ok(cli::hydro::run(a)),
        Command::Fit(a) => ok(cli::fit::run(a)),
        Command::Simulate(a) => ok(cli::simulate::run(a)),
        Command::Sweep(a) => cli::sweep::run(a),
        Command::Merge(a) => cli::merge::run(a),
        Command::Figures(a) => ok(cli::figures::run(a)),
        Command::Plot(a) => ok(cli::plot::run(a)),
        Command::Compare(a) => ok(cli::compare::run(a)),
        Command::Report(a) => ok(cli::report::run(a)),
        Command::Serve(a) => ok(cli::serve::run(a)),
        Command::Bench(a) => ok(cli::bench::run(a)),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
