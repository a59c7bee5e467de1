//! `wecstudy bench <name>`: runs one of the benchmarks in [`crate::bench`].

/// Arguments of `wecstudy bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which benchmark: `waves`, `core`, `nonlinear` (`nonlinear-once`: each integration once, for an instruction count), `panel`, `pto`, `sweep`, `predictive`.
    pub name: String,
}

/// Runs `wecstudy bench`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    match args.name.as_str() {
        "waves" => crate::bench::waves::run(),
        "core" => crate::bench::core::run(),
        "nonlinear" => crate::bench::nonlinear::run(),
        "nonlinear-once" => crate::bench::nonlinear::run_once(),
        "panel" => crate::bench::panel::run(),
        "pto" => crate::bench::pto::run(),
        "sweep" => crate::bench::sweep::run(),
        "predictive" => crate::bench::predictive::run(),
        other => anyhow::bail!(
            "unknown benchmark `{other}` (available: waves, core, nonlinear, panel, pto, sweep, predictive)"
        ),
    }
}
