//! Residues for fixed poles: the weighted least squares as a clarabel QP with the structural
//! constraints of a radiation kernel (K̂(0) = 0, Re K̂(iω) ≥ 0 on a grid, the ω⁻² asymptote;
//! for a coupling the 2×2 bound by its diagonal fits), and the passivity certificate from the
//! positive roots of Re K̂'s numerator (module docs of `fit`).
//!
//! ```ignore
//! let (certified, grid) = passive_residues(&mut blocks, &scaled, true, &grid)?;
//! ```

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::Scaled;
use super::poles::{Block, eigenvalues, eval_blocks};
use crate::{Error, Result};

/// Real design matrix: rows [Re rows weighted wb·rb; Im rows weighted wa·ra/ω], one column per basis function.
fn design(blocks: &[Block], sd: &Scaled) -> DMatrix<f64> {
    let ncol: usize = blocks.iter().map(Block::states).sum();
    let nw = sd.w.len();
    let mut m = DMatrix::zeros(2 * nw, ncol);
    for (r, &w) in sd.w.iter().enumerate() {
        let s = Complex64::new(0.0, w);
        let mut col = 0;
        for b in blocks {
            let ph = b.basis(s);
            for p in ph.iter().take(b.states()) {
                m[(r, col)] = sd.wb * sd.rb[r] * p.re;
                m[(nw + r, col)] = sd.wa * sd.ra[r] * p.im / w;
                col += 1;
            }
        }
    }
    m
}

fn dense_csc(m: &DMatrix<f64>, upper_only: bool) -> CscMatrix<f64> {
    let (nr, nc) = m.shape();
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..nc {
        let rmax = if upper_only { (c + 1).min(nr) } else { nr };
        for r in 0..rmax {
            let v = m[(r, c)];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(nr, nc, colptr, rowval, nzval)
}

/// Residues for fixed poles by the clarabel QP (module docs). `grid` is in scaled frequency;
/// with `passive` off and an empty grid only K̂(0) = 0 (and a coupling's ω⁻² bound) constrain them.
pub(super) fn solve_residues(
    blocks: &mut [Block],
    sd: &Scaled,
    passive: bool,
    grid: &[f64],
) -> Result<()> {
    let m = design(blocks, sd);
    let n = m.ncols();
    let nw = sd.w.len();
    let mut d = DVector::zeros(2 * nw);
    for r in 0..nw {
        d[r] = sd.wb * sd.rb[r] * sd.b[r];
        d[nw + r] = sd.wa * sd.ra[r] * sd.a[r];
    }
    // Column scaling x = D y for conditioning.
    let norms: Vec<f64> = (0..n)
        .map(|c| m.column(c).norm().max(f64::MIN_POSITIVE))
        .collect();
    let mut ms = m.clone();
    for (c, nrm) in norms.iter().enumerate() {
        ms.column_mut(c).scale_mut(1.0 / nrm);
    }
    let mut p = ms.transpose() * &ms;
    for k in 0..n {
        p[(k, k)] += 1e-12;
    }
    let q: Vec<f64> = (-(ms.transpose() * &d)).iter().copied().collect();
    // Constraint rows in y.
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let basis_row = |s: Complex64, re: bool| -> Vec<f64> {
        let mut row = Vec::with_capacity(n);
        for b in blocks.iter() {
            let ph = b.basis(s);
            for p in ph.iter().take(b.states()) {
                row.push(if re { p.re } else { p.im });
            }
        }
        row.iter().zip(&norms).map(|(v, nrm)| v / nrm).collect()
    };
    // K̂(0) = 0.
    let zero_row = basis_row(Complex64::new(0.0, 0.0), true);
    let n_eq = 1;
    rows.push(zero_row);
    let mut n_ineq = 0;
    if passive {
        for &w in grid {
            let r: Vec<f64> = basis_row(Complex64::new(0.0, w), true)
                .iter()
                .map(|v| -v)
                .collect();
            let mx = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if mx > 0.0 {
                rows.push(r.iter().map(|v| v / mx).collect());
                n_ineq += 1;
            }
        }
        // −cᵀAb ≥ 0  ⇔  cᵀAb ≤ 0.
        let mut r = Vec::with_capacity(n);
        for b in blocks.iter() {
            let cab = b.cab_row();
            r.extend_from_slice(&cab[..b.states()]);
        }
        let r: Vec<f64> = r.iter().zip(&norms).map(|(v, nrm)| v / nrm).collect();
        let mx = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        rows.push(r.iter().map(|v| v / mx.max(f64::MIN_POSITIVE)).collect());
        n_ineq += 1;
    }
    let mut bvec = vec![0.0; rows.len()];
    if let Some(cb) = &sd.coupling {
        // |Re K̂_ij| ≤ √(Re K̂_ii Re K̂_jj) on the grid, and the same for the ω⁻² coefficients:
        // the 2×2 block [[K_ii, K_ij], [K_ij, K_jj]] then has Re K̂ ⪰ 0 there.
        let mut push = |r: Vec<f64>, bound: f64| {
            let mx = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if mx > 0.0 {
                rows.push(r.iter().map(|v| -v / mx).collect());
                bvec.push(bound / mx);
                rows.push(r.iter().map(|v| v / mx).collect());
                bvec.push(bound / mx);
                n_ineq += 2;
            }
        };
        for &w in grid {
            push(basis_row(Complex64::new(0.0, w), true), cb.bound(w));
        }
        let mut r = Vec::with_capacity(n);
        for b in blocks.iter() {
            r.extend_from_slice(&b.cab_row()[..b.states()]);
        }
        push(
            r.iter().zip(&norms).map(|(v, nrm)| v / nrm).collect(),
            cb.hf,
        );
    }
    let a = DMatrix::from_fn(rows.len(), n, |r, c| rows[r][c]);
    let mut cones = vec![ZeroConeT(n_eq)];
    if n_ineq > 0 {
        cones.push(NonnegativeConeT(n_ineq));
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(400)
        .build()
        .map_err(|e| Error::numerical(format!("clarabel settings: {e:?}")))?;
    let mut solver = DefaultSolver::new(
        &dense_csc(&p, true),
        &q,
        &dense_csc(&a, false),
        &bvec,
        &cones,
        settings,
    )
    .map_err(|e| Error::numerical(format!("clarabel setup: {e:?}")))?;
    solver.solve();
    let st = solver.solution.status;
    if !matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(Error::numerical(format!("residue QP not solved: {st:?}")));
    }
    let x: Vec<f64> = solver
        .solution
        .x
        .iter()
        .zip(&norms)
        .map(|(y, nrm)| y / nrm)
        .collect();
    let mut k = 0;
    for b in blocks.iter_mut() {
        let ns = b.states();
        b.set_coeffs(&x[k..k + ns]);
        k += ns;
    }
    Ok(())
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Positive real roots x = ω² of the numerator of Re K̂(iω); `None` when they cannot be found.
fn re_numerator_roots(blocks: &[Block]) -> Option<Vec<f64>> {
    let parts: Vec<(Vec<f64>, Vec<f64>)> = blocks.iter().map(Block::re_rational).collect();
    let mut num = vec![0.0];
    for (k, (nk, _)) in parts.iter().enumerate() {
        let mut term = nk.clone();
        for (l, (_, dl)) in parts.iter().enumerate() {
            if l != k {
                term = poly_mul(&term, dl);
            }
        }
        if term.len() > num.len() {
            num.resize(term.len(), 0.0);
        }
        for (i, v) in term.iter().enumerate() {
            num[i] += v;
        }
    }
    let scale = num.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if !scale.is_finite() {
        return None;
    }
    if scale == 0.0 {
        return Some(Vec::new());
    }
    while num.len() > 1 && num[num.len() - 1].abs() <= 1e-13 * scale {
        num.pop();
    }
    let deg = num.len() - 1;
    if deg == 0 {
        return Some(Vec::new());
    }
    let lead = num[deg];
    let comp = DMatrix::from_fn(deg, deg, |r, c| {
        if r == 0 {
            -num[deg - 1 - c] / lead
        } else if c + 1 == r {
            1.0
        } else {
            0.0
        }
    });
    Some(
        eigenvalues(comp)?
            .iter()
            .filter(|z| z.re > 0.0 && z.im.abs() <= 1e-6 * z.norm())
            .map(|z| z.re)
            .collect(),
    )
}

pub(super) fn min_re(blocks: &[Block], grid: &[f64]) -> f64 {
    grid.iter()
        .map(|&w| eval_blocks(blocks, Complex64::new(0.0, w)).re)
        .fold(f64::INFINITY, f64::min)
}

/// Residues with passivity enforced and certified; returns (certified, final grid).
pub(super) fn passive_residues(
    blocks: &mut [Block],
    sd: &Scaled,
    passive: bool,
    base_grid: &[f64],
) -> Result<(bool, Vec<f64>)> {
    let mut grid = base_grid.to_vec();
    solve_residues(blocks, sd, passive, &grid)?;
    let bmax = sd.b.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let tol = 1e-7 * bmax;
    for _ in 0..8 {
        let mut bad = Vec::new();
        let Some(roots) = re_numerator_roots(blocks) else {
            break; // not certified
        };
        for x in roots {
            let w = x.sqrt();
            let probe = [
                w,
                w * (1.0 - 1e-3),
                w * (1.0 + 1e-3),
                w * (1.0 - 1e-2),
                w * (1.0 + 1e-2),
            ];
            if min_re(blocks, &probe) < -tol {
                bad.extend_from_slice(&probe);
            }
        }
        if bad.is_empty() && min_re(blocks, &grid) >= -tol {
            grid.sort_by(f64::total_cmp);
            return Ok((true, grid));
        }
        if !passive {
            grid.extend(bad);
            grid.sort_by(f64::total_cmp);
            return Ok((false, grid));
        }
        grid.extend(bad);
        solve_residues(blocks, sd, passive, &grid)?;
    }
    grid.sort_by(f64::total_cmp);
    Ok((false, grid))
}

pub(super) fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}
