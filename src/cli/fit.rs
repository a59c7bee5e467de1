//! `wecstudy fit <SOURCE> [--dof ..] [--order N] [--out FILE]`: fits the radiation kernel with a
//! stable, passive state-space model and reports its quality (see [`crate::radiation`]).
//!
//! ```text
//! wecstudy fit ../shared/data/wamit/sphere_r5_h50/sphere.out --dof heave --out sphere_fit.parquet
//! wecstudy fit builtin --dof surge,heave,pitch --couplings --order 2
//! ```
//!
//! Prints, per DOF pair: the order, the poles, R² of A − A∞, B and K(t), the passivity margin
//! (min Re K̂ over the certified grid) and the high-frequency asymptotes. `--out` writes a
//! long-format Parquet table (columns `pair`, `domain` = `frequency` | `time` | `grid`, `x` in
//! rad/s or s, `quantity` = `B` | `A_minus_Ainf` | `K` | `ReK`, `data` (null where there is
//! none) and `fit`), through a temporary file renamed at the end.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;

use crate::hydro::{Dof, HydroData, LoadOptions};
use crate::radiation::{FitOptions, PairSelection, RadiationFit, fit};

/// Arguments of `wecstudy fit`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// `builtin`, a WAMIT `.out` or `.1` stem, or a Capytaine `.nc`.
    pub source: String,
    /// Modes to model, comma-separated (`surge,heave,pitch` or WAMIT numbers).
    #[arg(long, value_delimiter = ',', default_value = "heave")]
    pub dof: Vec<String>,
    /// Fixed number of states per pair (the thesis used 2); default: chosen automatically.
    #[arg(long)]
    pub order: Option<usize>,
    /// R² that A − A∞, B and K(t) must reach for the automatic order (a simulation's default too).
    #[arg(long, default_value_t = crate::radiation::fit::DEFAULT_R2_TARGET)]
    pub r2: f64,
    /// Largest order the automatic selection tries.
    #[arg(long, default_value_t = 20)]
    pub max_order: usize,
    /// Also fit the couplings (off-diagonal pairs) whose damping exceeds 1 % of the diagonal.
    #[arg(long)]
    pub couplings: bool,
    /// Parquet file for the data and the fit, in the frequency and time domains.
    #[arg(long)]
    pub out: Option<String>,
}

/// Runs `wecstudy fit`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let dofs: Vec<Dof> = args
        .dof
        .iter()
        .map(|s| Dof::parse(s).with_context(|| format!("invalid `--dof`: unknown mode `{s}`")))
        .collect::<anyhow::Result<_>>()?;
    if !(args.r2 > 0.0 && args.r2 < 1.0) {
        anyhow::bail!("invalid `--r2`: must be in (0, 1), got {}", args.r2);
    }
    let hydro = HydroData::load(&args.source, &LoadOptions::default())?.select_dofs(&dofs)?;
    let opts = FitOptions {
        order: args.order,
        r2_target: args.r2,
        max_order: args.max_order,
        pairs: if args.couplings {
            PairSelection::Couplings { threshold: 0.01 }
        } else {
            PairSelection::Diagonal
        },
        ..FitOptions::default()
    };
    let rf = fit(&hydro, &opts)?;
    print!("{}", report(&hydro, &rf));
    if let Some(out) = &args.out {
        crate::output::fit::write_fit(&rf, Path::new(out))?;
        println!("wrote {out}");
    }
    Ok(())
}

/// The text report printed by `wecstudy fit`.
pub fn report(hydro: &HydroData, rf: &RadiationFit) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "radiation fit of {} ({})", hydro.name, hydro.source);
    for p in &rf.pairs {
        let (di, dj) = (rf.dofs[p.i], rf.dofs[p.j]);
        let _ = writeln!(s, "{di}-{dj}: order {}", p.order);
        let _ = writeln!(
            s,
            "  R²: A−A∞ {:.5}  B {:.5}  K(t) {:.5} (t ≤ {:.1} s)",
            p.r2_a,
            p.r2_b,
            p.r2_k,
            p.t.last().copied().unwrap_or(0.0)
        );
        let poles: Vec<String> = p
            .poles
            .iter()
            .filter(|q| q.im >= 0.0)
            .map(|q| {
                if q.im == 0.0 {
                    format!("{:.4}", q.re)
                } else {
                    format!("{:.4} ± {:.4}i", q.re, q.im)
                }
            })
            .collect();
        let _ = writeln!(s, "  poles (rad/s): {}", poles.join(", "));
        let _ = writeln!(
            s,
            "  passivity: {} (margin min Re K̂ = {:.3e} over {} grid points up to {:.1} rad/s{})",
            if !p.passivity_enforced {
                "coupling: |Re K̂ij| ≤ √(Re K̂ii Re K̂jj) on the grid"
            } else if p.passivity_certified {
                "certified"
            } else {
                "NOT certified"
            },
            p.passivity_margin,
            p.grid.len(),
            p.grid.last().copied().unwrap_or(0.0),
            if p.data.spikes.is_empty() && p.data.clipped == 0 {
                String::new()
            } else {
                format!(
                    "; cleaned {} spike(s), {} negative B",
                    p.data.spikes.len(),
                    p.data.clipped
                )
            }
        );
        let _ = writeln!(
            s,
            "  high frequency: K(0⁺) = {:.4e} (data {:.4e}), Re K̂ ≈ {:.4e}/ω², ω(A−A∞) → −{:.4e}/ω",
            p.k0,
            p.k_data.first().copied().unwrap_or(f64::NAN),
            p.hf_coefficient,
            p.k0
        );
    }
    if rf.dofs.len() > 1 {
        let _ = writeln!(
            s,
            "matrix passivity: min eigenvalue of Re K̂(iω) over the grid = {:.3e}",
            rf.matrix_passivity_margin
        );
    }
    s
}
