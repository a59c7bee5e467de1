//! `wecstudy bench waves`: the cost of one excitation evaluation for 50, 500 and 5000
//! wave components (flat: the grid is precomputed) and the one-off synthesis of a 1200 s record.
//!
//! ```no_run
//! wecstudy::bench::waves::run().unwrap();
//! ```

use std::hint::black_box;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::hydro::{Dof, HydroData};
use crate::waves::{Discretisation, Ramp, SeaState, SpectrumShape, WaveExcitation};

/// A synthetic heave-surge-pitch body with smooth F̂exc over 0.05–6 rad/s (no file needed).
fn synthetic_hydro() -> HydroData {
    let omega: Vec<f64> = (0..120)
        .map(|i| 0.05 + i as f64 * (6.0 - 0.05) / 119.0)
        .collect();
    let n = 3;
    let excitation = omega
        .iter()
        .map(|&w| {
            DVector::from_fn(n, |k, _| {
                Complex64::from_polar(1.0e5 * (k + 1) as f64 / (1.0 + w * w), -0.3 * w)
            })
        })
        .collect();
    HydroData {
        name: "bench".into(),
        source: "bench:synthetic".into(),
        rho: 1025.0,
        g: 9.81,
        depth: None,
        dofs: vec![Dof::Surge, Dof::Heave, Dof::Pitch],
        added_mass: vec![DMatrix::zeros(n, n); omega.len()],
        damping: vec![DMatrix::zeros(n, n); omega.len()],
        omega,
        excitation,
        heading_deg: 0.0,
        added_mass_zero: None,
        added_mass_inf: DMatrix::zeros(n, n),
        added_mass_inf_estimated: true,
        hydrostatic: DMatrix::zeros(n, n),
        displaced_volume: None,
        froude_krylov: None,
        mass_matrix: None,
        checks: Vec::new(),
    }
}

/// Runs the benchmark and prints its timings.
pub fn run() -> anyhow::Result<()> {
    let hydro = synthetic_hydro();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), 2.0, 7.0);
    let t_end = 1200.0;
    println!("wave excitation (3 DOFs, JONSWAP Hs 2 m Te 7 s, band 0.05–6 rad/s, t_end {t_end} s)");
    println!(
        "(components requested / kept with energy > 0; below 2π/Δω ≥ t_end they are spaced at random)"
    );
    println!(
        "{:>17} {:>15} {:>14} {:>12}",
        "components", "synthesis (ms)", "eval (ns)", "grid Δt (s)"
    );
    for n in [50usize, 500, 5000] {
        let mut disc = Discretisation::new(t_end, 7);
        disc.n_components = Some(n);
        let d = sea.components(hydro.omega_range(), &disc)?;
        let t0 = Instant::now();
        let exc = WaveExcitation::new(&d.components, &hydro, t_end, Ramp { duration: 20.0 })?;
        let synth = t0.elapsed().as_secs_f64();
        let mut f = [0.0; 3];
        let evals = 2_000_000usize;
        let t0 = Instant::now();
        let mut acc = 0.0;
        for i in 0..evals {
            // A quasi-random walk over the record, as an integrator's stages would go.
            let t = (i as f64 * 0.000_613_7) % t_end;
            acc += exc.eval(black_box(t), &mut f) + f[1];
        }
        black_box(acc);
        let per = t0.elapsed().as_secs_f64() / evals as f64 * 1e9;
        println!(
            "{:>17} {:>15.2} {:>14.1} {:>12.5}",
            format!("{n} / {}", d.components.len()),
            synth * 1e3,
            per,
            exc.dt()
        );
    }
    let d = sea.components(hydro.omega_range(), &Discretisation::new(t_end, 7))?;
    // The first build of a length also plans its FFT (once per process); then best of 10.
    let mut times = Vec::new();
    let mut exc = None;
    for _ in 0..11 {
        let t0 = Instant::now();
        exc = Some(WaveExcitation::new(
            &d.components,
            &hydro,
            t_end,
            Ramp { duration: 20.0 },
        )?);
        times.push(t0.elapsed().as_secs_f64());
    }
    let exc = exc.ok_or_else(|| anyhow::anyhow!("no record built"))?;
    let first = times[0];
    let mut rest = times[1..].to_vec();
    rest.sort_by(f64::total_cmp);
    println!(
        "default discretisation (2π/Δω ≥ {t_end} s): {} components, {} grid points, synthesis best {:.2} ms, median {:.2} ms, first (with FFT planning) {:.2} ms (target < 5 ms); error bound {:.1e} rel.",
        d.components.len(),
        exc.n_points(),
        rest[0] * 1e3,
        rest[rest.len() / 2] * 1e3,
        first * 1e3,
        exc.relative_error_bound()
    );
    Ok(())
}
