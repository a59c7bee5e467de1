//! `wecstudy hydro <SOURCE>`: a summary of a hydrodynamic dataset and its checks.
//!
//! ```text
//! wecstudy hydro ../shared/data/wamit/sphere_r5_h50/sphere.out --rho 1000
//! wecstudy hydro sphere_hydrodynamics.nc --mass 130000
//! wecstudy hydro builtin
//! ```

use std::fmt::Write as _;

use crate::hydro::{Dof, Format, HydroData, checks};

/// Arguments of `wecstudy hydro`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// `builtin`, a WAMIT `.out`, a WAMIT `.1`/`.3`/`.hst` file or stem, a Capytaine `.nc`,
    /// a NEMOH run folder (or its `Nemoh.cal`), an AQWA `.AH1`, or a BEMIO `.h5`.
    pub source: String,
    /// What the files may lack, the heading, the body (as for `wecstudy fit`).
    #[command(flatten)]
    pub load: super::fit::LoadArgs,
    /// Structural mass for the heave natural period, kg (default: the displaced mass ρV).
    #[arg(long)]
    pub mass: Option<f64>,
}

/// Runs `wecstudy hydro`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let opts = args.load.options();
    if let Some(m) = args.mass
        && !(m.is_finite() && m > 0.0)
    {
        anyhow::bail!("invalid `--mass`: {m} must be a finite mass > 0 kg");
    }
    let h = HydroData::load_body(&args.source, &opts, args.load.body.as_deref())?;
    print!("{}", summary(&h, args.mass, rho_defaulted(&h))?);
    Ok(())
}

/// Whether ρ was not given and is not in the source of `h` (the checks say so), for
/// [`summary`].
pub fn rho_defaulted(h: &HydroData) -> bool {
    h.checks.iter().any(|c| {
        c.name == checks::RHO_ASSUMED
            || (c.name == crate::hydro::capytaine::RHO_NOT_IN_SOURCE && !c.passed)
    })
}

/// The text `wecstudy hydro` prints. `rho_defaulted` says ρ was not given and is
/// not in the source (a WAMIT numeric file, or a `.out` without `Water density:`), so the
/// summary says it was assumed.
pub fn summary(h: &HydroData, mass: Option<f64>, rho_defaulted: bool) -> anyhow::Result<String> {
    let mut s = String::new();
    let (lo, hi) = h.omega_range();
    // WAMIT's numeric files carry no depth; the other sources state it.
    let numeric_wamit =
        h.depth.is_none() && Format::detect(&h.source).ok() == Some(Format::WamitNumeric);
    let dofs: Vec<String> = h
        .dofs
        .iter()
        .map(|d| format!("{d} ({})", d.wamit()))
        .collect();
    writeln!(s, "Hydrodynamic data: {} ({})", h.name, h.source)?;
    match h.checks.iter().find(|c| c.name == "one body of several") {
        Some(c) => writeln!(s, "  bodies          {}", c.detail)?,
        None => writeln!(s, "  bodies          1")?,
    }
    writeln!(s, "  modes           {}", dofs.join(", "))?;
    writeln!(
        s,
        "  frequencies     {} from {lo:.4} to {hi:.4} rad/s (periods {:.2}–{:.2} s)",
        h.omega.len(),
        std::f64::consts::TAU / hi,
        std::f64::consts::TAU / lo
    )?;
    writeln!(
        s,
        "  water density   {} kg/m³{}",
        h.rho,
        if rho_defaulted {
            " (not in the source: default; set --rho)"
        } else {
            ""
        }
    )?;
    writeln!(s, "  gravity         {} m/s²", h.g)?;
    match h.depth {
        Some(d) => writeln!(s, "  water depth     {d} m")?,
        None if numeric_wamit => writeln!(
            s,
            "  water depth     not in WAMIT numeric files: taken as infinite (set --depth)"
        )?,
        None => writeln!(s, "  water depth     infinite (deep water)")?,
    }
    writeln!(s, "  wave heading    {}°", h.heading_deg)?;
    let volume = h
        .displaced_volume
        .or_else(|| h.mass_matrix.as_ref().map(|m| m[(0, 0)] / h.rho));
    match (h.displaced_volume, volume) {
        (Some(v), _) => writeln!(
            s,
            "  displaced vol.  {v:.3} m³ (displaced mass ρV = {:.0} kg)",
            h.rho * v
        )?,
        (None, Some(v)) => writeln!(
            s,
            "  displaced vol.  {v:.3} m³ (from the inertia matrix / ρ)"
        )?,
        (None, None) => writeln!(s, "  displaced vol.  not in the source")?,
    }
    if let Some(k) = h.dof_index(Dof::Heave) {
        let c33 = h.hydrostatic[(k, k)];
        writeln!(
            s,
            "  C33             {c33:.5e} N/m (waterplane area C33/ρg = {:.3} m²)",
            c33 / (h.rho * h.g)
        )?;
        let ainf = h.added_mass_inf[(k, k)];
        writeln!(
            s,
            "  A33(∞)          {ainf:.5e} kg{}",
            if h.added_mass_inf_estimated {
                " (estimated: not in the source)"
            } else {
                ""
            }
        )?;
        if let Some(a0) = &h.added_mass_zero {
            writeln!(s, "  A33(0)          {:.5e} kg", a0[(k, k)])?;
        }
        let (m, what) = match (mass, volume) {
            (Some(m), _) => (Some(m), format!("mass {m:.0} kg from --mass")),
            (None, Some(v)) => (
                Some(h.rho * v),
                format!("mass = displaced mass ρV = {:.0} kg; set --mass", h.rho * v),
            ),
            (None, None) => (None, String::new()),
        };
        match m {
            // A flap or a body held by its mooring has C33 ≈ 0: no natural period, still data.
            Some(m) => match h.heave_natural_period(m) {
                Ok(tn) => writeln!(
                    s,
                    "  heave T_N       {tn:.3} s  (eq. 2.59, T_N = 2π √((m + A33(∞)) / C33), {what})"
                )?,
                Err(_) => writeln!(
                    s,
                    "  heave T_N       n/a (C33 = {c33:.4e} N/m: no hydrostatic restoring in heave)"
                )?,
            },
            None => writeln!(s, "  heave T_N       needs a mass: give --mass")?,
        }
    }
    writeln!(
        s,
        "Per mode (diagonal terms; A in kg or kg·m², C in N/m or N·m/rad, |X| per m of wave amplitude):"
    )?;
    writeln!(
        s,
        "  {:<6} {:>12} {:>12} {:>12} {:>12} {:>9} {:>12}",
        "mode", "A(0)", "A(∞)", "C", "max B", "at ω", "max |X|"
    )?;
    for (k, d) in h.dofs.iter().enumerate() {
        let a0 = h
            .added_mass_zero
            .as_ref()
            .map_or("—".to_string(), |m| format!("{:.4e}", m[(k, k)]));
        let (bmax, wmax) = h
            .damping
            .iter()
            .zip(&h.omega)
            .map(|(b, &w)| (b[(k, k)], w))
            .fold(
                (f64::NEG_INFINITY, 0.0),
                |acc, x| if x.0 > acc.0 { x } else { acc },
            );
        let xmax = h.excitation.iter().map(|x| x[k].norm()).fold(0.0, f64::max);
        writeln!(
            s,
            "  {:<6} {:>12} {:>12.4e} {:>12.4e} {:>12.4e} {:>9.3} {:>12.4e}",
            d.name(),
            a0,
            h.added_mass_inf[(k, k)],
            h.hydrostatic[(k, k)],
            bmax,
            wmax,
            xmax
        )?;
    }
    let failed = h.checks.iter().filter(|c| !c.passed).count();
    writeln!(
        s,
        "Checks: {} passed, {} not passed",
        h.checks.len() - failed,
        failed
    )?;
    for c in &h.checks {
        let tag = match (c.passed, c.fatal) {
            (true, _) => "ok  ",
            (false, true) => "FAIL",
            (false, false) => "warn",
        };
        writeln!(s, "  [{tag}] {}: {}", c.name, c.detail)?;
    }
    Ok(s)
}
