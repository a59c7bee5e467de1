//! One pair at one order (the best of several starting-pole sets), and the automatic order:
//! the smallest reaching `r2_target`, else the last that brought a significant gain.
//!
//! ```ignore
//! let f = select_order(i, j, &data, &scaled, ws, fs, passive, &opts, &kernel_window(&data, &opts))?;
//! ```

use num_complex::Complex64;

use super::poles::{Block, eval_blocks, impulse_blocks, start_blocks, to_state_space};
use super::residues::{log_grid, min_re, passive_residues, solve_residues};
use super::vector_fit::vector_fit;
use super::{FitOptions, PATIENCE, PairFit, SIGNIFICANT_GAIN, Scaled, r_squared};
use crate::radiation::kernel::{PairData, kernel_from_damping};
use crate::{Error, Result};

/// One pair as the order search sees it: positions (i, j) in `hydro.dofs`, the cleaned data,
/// the scaled data with its frequency and value scales, whether passivity is enforced, the
/// options, and K(t) of the data on its window ([`kernel_window`]).
#[derive(Clone, Copy)]
pub(super) struct PairProblem<'a> {
    pub i: usize,
    pub j: usize,
    pub d: &'a PairData,
    pub sd: &'a Scaled,
    pub ws: f64,
    pub fs: f64,
    pub passive: bool,
    pub opts: &'a FitOptions,
    pub tk: &'a (Vec<f64>, Vec<f64>),
}

/// Time window for R² of K(t): K from the data on t = k·dt up to `opts.t_max`, or up to where
/// |K| has fallen below 1 % of its peak, times 1.5 (within [10 dt, 200 s]). Computed once on
/// the longest window and cut, since the samples of the shorter one are the same.
pub(super) fn kernel_window(d: &PairData, opts: &FitOptions) -> (Vec<f64>, Vec<f64>) {
    let wmax = d.omega[d.omega.len() - 1];
    let dt = (std::f64::consts::PI / (4.0 * wmax)).min(0.05);
    let grid = |t_max: f64| -> Vec<f64> {
        let n = (t_max / dt).ceil() as usize;
        (0..=n).map(|k| k as f64 * dt).collect()
    };
    let kernel = |t: &[f64]| kernel_from_damping(&d.omega, &d.damping, t, opts.kernel.tail);
    match opts.t_max {
        Some(t_max) => {
            let t = grid(t_max);
            let k = kernel(&t);
            (t, k)
        }
        None => {
            let mut t = grid(200.0);
            let mut k = kernel(&t);
            let peak = k.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let last = k
                .iter()
                .rposition(|v| v.abs() > 0.01 * peak)
                .unwrap_or(t.len() - 1);
            let t_max = (1.5 * t[last]).clamp(10.0 * dt, 200.0);
            let n = ((t_max / dt).ceil() as usize + 1).min(t.len());
            t.truncate(n);
            k.truncate(n);
            (t, k)
        }
    }
}

/// Fits one pair at a given order: vector fitting from each of six starting-pole sets (two
/// bands × three damping ratios), each scored by the worst R² of its residues fitted without
/// the passivity grid (only K̂(0) = 0), and the passive QP and its certificate on the best
/// set only: the grid QP costs ~10× a vector fit, and the passivity constraints move the R²
/// of a good set of poles far less than the choice of poles does.
fn fit_order(pp: &PairProblem, order: usize) -> Result<PairFit> {
    let PairProblem {
        d,
        sd,
        ws,
        fs,
        opts,
        tk,
        ..
    } = *pp;
    let (wlo, whi) = (sd.w[0], sd.w[sd.w.len() - 1]);
    // The band where B is above 5 % of its peak, for a second family of starting poles.
    let bpk = sd.b.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let lo_b =
        sd.b.iter()
            .position(|v| v.abs() > 0.05 * bpk)
            .map_or(wlo, |k| sd.w[k]);
    let hi_b =
        sd.b.iter()
            .rposition(|v| v.abs() > 0.05 * bpk)
            .map_or(whi, |k| sd.w[k]);
    let mut best: Option<(f64, Vec<Block>)> = None;
    let mut last_err = None;
    for (lo, hi) in [(wlo, whi), (lo_b, hi_b.max(lo_b * 1.5))] {
        for zeta0 in [0.1, 0.3, 0.6] {
            let start = start_blocks(order, lo, hi, zeta0);
            let poles = vector_fit(
                start,
                sd,
                opts.vf_iterations,
                opts.min_damping_ratio,
                wlo * 1e-3,
            );
            let mut trial = poles.clone();
            match solve_residues(&mut trial, sd, false, &[]) {
                Ok(_) => {
                    let phys: Vec<Block> = trial.iter().map(|b| b.scaled(ws, fs)).collect();
                    let score = worst_r2(&phys, d, tk);
                    // NaN scores (a degenerate set) never win.
                    if best.as_ref().is_none_or(|(b, _)| score > *b) {
                        best = Some((score, poles));
                    }
                }
                Err(e) => last_err = Some(e),
            }
        }
    }
    match best {
        Some((_, poles)) => fit_candidate(pp, poles),
        None => Err(last_err.unwrap_or_else(|| Error::numerical("no candidate fit"))),
    }
}

/// The worst of the R² of B, A − A∞ (on the data frequencies) and K(t) (on `tk`) of a fit in
/// physical units.
fn worst_r2(blocks: &[Block], d: &PairData, tk: &(Vec<f64>, Vec<f64>)) -> f64 {
    let (bh, ah) = fitted_b_a(blocks, &d.omega);
    let kh: Vec<f64> = tk.0.iter().map(|&t| impulse_blocks(blocks, t)).collect();
    r_squared(&d.damping, &bh)
        .min(r_squared(&d.added_mass_rel, &ah))
        .min(r_squared(&tk.1, &kh))
}

/// B̂(ω) = Re K̂(iω) and Â(ω) − A∞ = Im K̂(iω)/ω at the frequencies `omega`.
fn fitted_b_a(blocks: &[Block], omega: &[f64]) -> (Vec<f64>, Vec<f64>) {
    omega
        .iter()
        .map(|&w| {
            let k = eval_blocks(blocks, Complex64::new(0.0, w));
            (k.re, k.im / w)
        })
        .unzip()
}

/// The passive residues of one pair's relocated poles `blocks`, certified, and the fit's
/// figures.
fn fit_candidate(pp: &PairProblem, mut blocks: Vec<Block>) -> Result<PairFit> {
    let PairProblem {
        i,
        j,
        d,
        sd,
        ws,
        fs,
        passive,
        opts,
        tk,
    } = *pp;
    let (wlo, whi) = (sd.w[0], sd.w[sd.w.len() - 1]);
    let mut grid = log_grid(
        wlo / opts.grid_extension,
        whi * opts.grid_extension,
        opts.grid_points,
    );
    grid.extend_from_slice(&sd.w);
    let (certified, grid) = passive_residues(&mut blocks, sd, passive, &grid)?;
    let blocks: Vec<Block> = blocks.iter().map(|b| b.scaled(ws, fs)).collect();
    let grid: Vec<f64> = grid.iter().map(|w| w * ws).collect();
    let (bh, ah) = fitted_b_a(&blocks, &d.omega);
    let kh: Vec<f64> = tk.0.iter().map(|&t| impulse_blocks(&blocks, t)).collect();
    let mut poles = Vec::new();
    let mut residues = Vec::new();
    for b in &blocks {
        poles.extend(b.poles());
        match *b {
            Block::Real { c, .. } => residues.push(Complex64::new(c, 0.0)),
            Block::Pair { c1, c2, .. } => {
                residues.push(Complex64::new(c1, c2));
                residues.push(Complex64::new(c1, -c2));
            }
        }
    }
    let (mut k0, mut cab) = (0.0, 0.0);
    for b in &blocks {
        let (cb, ca, c) = (b.cb_row(), b.cab_row(), b.coeffs());
        k0 += cb[0] * c[0] + cb[1] * c[1];
        cab += ca[0] * c[0] + ca[1] * c[1];
    }
    Ok(PairFit {
        i,
        j,
        order: blocks.iter().map(Block::states).sum(),
        poles,
        residues,
        ss: to_state_space(&blocks),
        r2_a: r_squared(&d.added_mass_rel, &ah),
        r2_b: r_squared(&d.damping, &bh),
        r2_k: r_squared(&tk.1, &kh),
        passivity_margin: min_re(&blocks, &grid),
        passivity_enforced: passive,
        passivity_certified: certified,
        k0,
        hf_coefficient: -cab,
        grid,
        t: tk.0.clone(),
        k_data: tk.1.clone(),
        data: d.clone(),
        blocks,
    })
}

/// The fit at `opts.order`, or the smallest order reaching `opts.r2_target` (else the last
/// order that brought a significant gain; module docs).
pub(super) fn select_order(pp: &PairProblem) -> Result<PairFit> {
    let PairProblem { i, j, opts, .. } = *pp;
    if let Some(o) = opts.order {
        return fit_order(pp, o);
    }
    let mut best: Option<PairFit> = None;
    let mut stale = 0;
    for o in opts.min_order..=opts.max_order {
        let Ok(f) = fit_order(pp, o) else {
            continue;
        };
        let worst = f.r2_a.min(f.r2_b).min(f.r2_k);
        if worst >= opts.r2_target {
            return Ok(f);
        }
        let gain = best.as_ref().map_or(f64::INFINITY, |b| {
            let misfit = 1.0 - b.r2_a.min(b.r2_b).min(b.r2_k);
            (misfit - (1.0 - worst)) / misfit
        });
        if gain >= SIGNIFICANT_GAIN {
            best = Some(f);
            stale = 0;
        } else {
            stale += 1;
            if stale >= PATIENCE {
                break;
            }
        }
    }
    best.ok_or_else(|| {
        Error::numerical(format!(
            "no fit of pair ({i}, {j}) succeeded for orders {}…{}",
            opts.min_order, opts.max_order
        ))
    })
}
