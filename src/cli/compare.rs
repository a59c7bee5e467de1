//! `wecstudy compare <A> <B>`: two sweeps' results side by side (typically linear against
//! nonlinear hydrostatics): the AEP of each strategy, the ratio matrices B/A as heat maps, and
//! how many sea states moved by more than 5 % (see [`crate::report::compare`]).
//!
//! ```text
//! wecstudy compare results/north_sea results/north_sea_nonlinear   # writes <B>/compare_<A>/
//! ```

use std::path::PathBuf;

use crate::figures::matrix::plot_matrices;
use crate::report::compare::compare;
use crate::report::results::StudyResults;

/// Arguments of `wecstudy compare`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The reference sweep's output folder (A).
    pub a: PathBuf,
    /// The sweep compared with it (B).
    pub b: PathBuf,
    /// Folder for `comparison.md` and the ratio heat maps (default: `<B>/compare_<A's name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `wecstudy compare`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let a = StudyResults::load(&args.a)?;
    let b = StudyResults::load(&args.b)?;
    let c = compare(&a, &b)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.b.join(format!("compare_{}", a.name)));
    std::fs::create_dir_all(&out)
        .map_err(|e| anyhow::anyhow!("{}: cannot create the folder: {e}", out.display()))?;
    let md = c.markdown();
    crate::atomic::write_atomic(&out.join("comparison.md"), md.as_bytes())?;
    let report = plot_matrices(&c.ratios, "mechanical", 8766.0, &out)?;
    print!("{md}");
    println!(
        "wrote comparison.md and {} heat-map files to {}",
        report.files.len(),
        out.display()
    );
    Ok(())
}
