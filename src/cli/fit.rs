//! `wecstudy fit <SOURCE> [--dof ..] [--order N] [--out FILE]`: fits the radiation kernel with a
//! stable, passive state-space model and reports its quality (see [`crate::radiation`]).
//!
//! ```text
//! wecstudy fit ../shared/data/wamit/sphere_r5_h50/sphere.out --dof heave --out sphere_fit.parquet
//! wecstudy fit builtin --dof surge,heave,pitch --couplings --order 2
//! wecstudy fit ../shared/data/nemoh/v2.3/coer_comp --band 2,5 --omega-max 8 --rho 1025
//! ```
//!
//! Prints, per DOF pair: the order, the poles, R² of A − A∞, B and K(t), the passivity margin
//! (min Re K̂ over the certified grid) and the high-frequency asymptotes; then the power check
//! of [`crate::simulation::fit_check`]: the optimal damper's frequency-domain power with the
//! fit against the data over the band (`--band`, default 0.5–2 ω_N for the body of `--mass`),
//! with the order raised or the band weighted until it is within `--tolerance`. `--out` writes a
//! long-format Parquet table (columns `pair`, `domain` = `frequency` | `time` | `grid`, `x` in
//! rad/s or s, `quantity` = `B` | `A_minus_Ainf` | `K` | `ReK`, `data` (null where there is
//! none) and `fit`), through a temporary file renamed at the end.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;

use nalgebra::DMatrix;

use crate::body::Body;
use crate::hydro::{Dof, HydroData, LoadOptions};
use crate::radiation::{FitOptions, PairSelection, RadiationFit};
use crate::simulation::fit_check::fit_checked;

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
    /// Highest data frequency fitted, rad/s (a cut-off below irregular frequencies).
    #[arg(long)]
    pub omega_max: Option<f64>,
    /// Structural mass for the power check, kg (default: the data's mass matrix, else ρV).
    #[arg(long)]
    pub mass: Option<f64>,
    /// Band of the power check, rad/s, `LOW,HIGH` (default 0.5–2 ω_N within the data).
    #[arg(long, value_delimiter = ',')]
    pub band: Option<Vec<f64>>,
    /// Tolerance on the optimal damper's power error over the band (fraction).
    #[arg(long, default_value_t = crate::simulation::fit_check::DEFAULT_POWER_TOLERANCE)]
    pub tolerance: f64,
    /// How to read the data: ρ, g, ULEN, heading and depth as for `wecstudy hydro`.
    #[command(flatten)]
    pub load: LoadArgs,
}

/// The options of reading a dataset: what the files may lack, the heading, the body.
#[derive(Debug, Clone, clap::Args)]
pub struct LoadArgs {
    /// Water density, kg/m³ (default: the source's, else 1025).
    #[arg(long)]
    pub rho: Option<f64>,
    /// Gravity, m/s² (default: the source's, else 9.81).
    #[arg(long)]
    pub g: Option<f64>,
    /// WAMIT length scale ULEN, m (default: the file's, else 1).
    #[arg(long)]
    pub ulen: Option<f64>,
    /// Wave heading of the excitation, degrees.
    #[arg(long, default_value_t = 0.0)]
    pub heading: f64,
    /// Water depth, m, where the files do not give it.
    #[arg(long)]
    pub depth: Option<f64>,
    /// One body of a multi-body file, by name or 1-based number (the others held fixed).
    #[arg(long)]
    pub body: Option<String>,
}

impl LoadArgs {
    /// As [`LoadOptions`].
    pub fn options(&self) -> LoadOptions {
        LoadOptions {
            rho: self.rho,
            g: self.g,
            ulen: self.ulen,
            heading_deg: self.heading,
            depth: self.depth,
        }
    }
}

/// Runs `wecstudy fit`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let hydro = HydroData::load_body(
        &args.source,
        &args.load.options(),
        args.load.body.as_deref(),
    )?;
    let (rf, text) = fit_report(&hydro, args)?;
    print!("{text}");
    write_out(&rf, args)
}

/// The fit of `args` (its modes, order, band, …; not its source) on the loaded `hydro`, and
/// the text `wecstudy fit` prints: the fit's report and its power check. The one fit of the
/// command line and the Python binding's `Hydro.fit`.
pub fn fit_report(hydro: &HydroData, args: &Args) -> anyhow::Result<(RadiationFit, String)> {
    let dofs: Vec<Dof> = args
        .dof
        .iter()
        .map(|s| Dof::parse(s).with_context(|| format!("invalid `--dof`: unknown mode `{s}`")))
        .collect::<anyhow::Result<_>>()?;
    if !(args.r2 > 0.0 && args.r2 < 1.0) {
        anyhow::bail!("invalid `--r2`: must be in (0, 1), got {}", args.r2);
    }
    if !dofs.contains(&Dof::Heave) {
        anyhow::bail!("invalid `--dof`: the power check needs heave among the modes");
    }
    let hydro = hydro.select_dofs(&dofs)?;
    let opts = FitOptions {
        omega_max: args.omega_max,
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
    let band = match args.band.as_deref() {
        None => None,
        Some([lo, hi]) => Some((*lo, *hi)),
        Some(v) => anyhow::bail!("invalid `--band`: LOW,HIGH in rad/s, got {v:?}"),
    };
    let Some(body) = check_body(&hydro, args.mass)? else {
        // Without a mass there is no body to check the power of: the fit alone.
        let rf = crate::radiation::fit(&hydro, &opts)?;
        let text = format!(
            "{}power check: skipped, the data give no mass (give --mass)\n",
            report(&hydro, &rf)
        );
        return Ok((rf, text));
    };
    let band = band.unwrap_or_else(|| default_band(&body, &hydro));
    let (rf, check) = fit_checked(&body, &hydro, &opts, band, 0.0, args.tolerance)?;
    let text = format!(
        "{}power check ({} kg, optimal damper): {}{}\n",
        report(&hydro, &rf),
        body.mass[(body.heave, body.heave)],
        check.describe(),
        if check.passed() {
            String::new()
        } else {
            format!(
                "\nwarning: above the {:.2} % tolerance at every order tried: a run in this band absorbs that much more or less than the data say",
                100.0 * check.tolerance
            )
        }
    );
    Ok((rf, text))
}

/// `--out`, when given.
fn write_out(rf: &RadiationFit, args: &Args) -> anyhow::Result<()> {
    if let Some(out) = &args.out {
        crate::output::fit::write_fit(rf, Path::new(out))?;
        println!("wrote {out}");
    }
    Ok(())
}

/// The body the power check puts on `hydro`: mass `mass`, else the data's mass matrix (heave),
/// else the displaced mass ρV (`None` without any); pitch inertia from the mass matrix when
/// pitch is fitted.
pub fn check_body(hydro: &HydroData, mass: Option<f64>) -> anyhow::Result<Option<Body>> {
    let k = hydro.require_dof(Dof::Heave)?;
    let Some(m) = mass
        .or_else(|| hydro.mass_matrix.as_ref().map(|m| m[(k, k)]))
        .or_else(|| hydro.displaced_volume.map(|v| hydro.rho * v))
    else {
        return Ok(None);
    };
    if !(m.is_finite() && m > 0.0) {
        anyhow::bail!("invalid `--mass`: {m} must be a finite mass > 0 kg");
    }
    let n = hydro.n_dofs();
    let mut mass_m = DMatrix::zeros(n, n);
    for (i, d) in hydro.dofs.iter().enumerate() {
        mass_m[(i, i)] = match (d.is_rotation(), &hydro.mass_matrix) {
            (false, _) => m,
            (true, Some(mm)) => mm[(i, i)],
            (true, None) => anyhow::bail!(
                "the power check with {d} needs the body's inertia, which {} does not give: fit heave alone",
                hydro.source
            ),
        };
    }
    Ok(Some(Body::from_parts(
        hydro.dofs.clone(),
        mass_m,
        hydro.added_mass_inf.clone(),
        hydro.hydrostatic.clone(),
        vec![0.0; n],
        1.0,
        1.0,
    )?))
}

/// 0.5–2 ω_N of `body` within the data (the whole data band without a resonance there), as a
/// `Model` without a sea takes it.
pub fn default_band(body: &Body, hydro: &HydroData) -> (f64, f64) {
    let h = body.heave;
    let wn = (body.stiffness[(h, h)] / body.inertia[(h, h)]).sqrt();
    let (lo, hi) = hydro.omega_range();
    if wn.is_finite() && 2.0 * wn >= lo && 0.5 * wn <= hi {
        ((0.5 * wn).max(lo), (2.0 * wn).min(hi))
    } else {
        (lo, hi)
    }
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
