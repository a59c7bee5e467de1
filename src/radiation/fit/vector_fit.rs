//! Vector fitting (Sanathanan–Koerner iterations, Gustavsen & Semlyen 1999): relocates the
//! poles of a set of [`Block`]s to fit the scaled data K̂(iω) = B + iω(A − A∞) [2.39].
//!
//! ```ignore
//! let poles = vector_fit(start_blocks(6, wlo, whi, 0.3), &scaled, 30, 0.05, wlo * 1e-3);
//! ```

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::Scaled;
use super::poles::{Block, ITERATION_LIMIT, blocks_from_poles, eigenvalues, to_state_space};

/// Vector fitting: relocates the poles of `blocks` to fit the scaled data.
pub(super) fn vector_fit(
    mut blocks: Vec<Block>,
    sd: &Scaled,
    iterations: usize,
    zeta: f64,
    wfloor: f64,
) -> Vec<Block> {
    let nw = sd.w.len();
    for _ in 0..iterations {
        let n: usize = blocks.iter().map(Block::states).sum();
        // Unknowns: c (n) then c̃ (n). Rows: Re and Im of Σcφ − f Σc̃φ = f, weighted.
        let mut m = DMatrix::zeros(2 * nw, 2 * n);
        let mut rhs = DVector::zeros(2 * nw);
        for (r, &w) in sd.w.iter().enumerate() {
            let s = Complex64::new(0.0, w);
            let f = Complex64::new(sd.b[r], w * sd.a[r]);
            let (wr, wi) = (sd.wb * sd.rb[r], sd.wa * sd.ra[r] / w);
            let mut col = 0;
            for b in &blocks {
                let ph = b.basis(s);
                for p in ph.iter().take(b.states()) {
                    let fp = -f * p;
                    m[(r, col)] = wr * p.re;
                    m[(nw + r, col)] = wi * p.im;
                    m[(r, n + col)] = wr * fp.re;
                    m[(nw + r, n + col)] = wi * fp.im;
                    col += 1;
                }
            }
            rhs[r] = wr * f.re;
            rhs[nw + r] = wi * f.im;
        }
        // Column scaling for conditioning.
        let norms: Vec<f64> = (0..2 * n)
            .map(|c| m.column(c).norm().max(f64::MIN_POSITIVE))
            .collect();
        for (c, nrm) in norms.iter().enumerate() {
            m.column_mut(c).scale_mut(1.0 / nrm);
        }
        if m.iter().chain(rhs.iter()).any(|v| !v.is_finite()) {
            break;
        }
        let Some(sol) = least_squares(m, rhs) else {
            break;
        };
        let ct: Vec<f64> = (0..n).map(|k| sol[n + k] / norms[n + k]).collect();
        // Zeros of σ(s): eigenvalues of A − b c̃ᵀ.
        let ss = to_state_space(&blocks);
        let h = &ss.a - &ss.b * DVector::from_vec(ct).transpose();
        let Some(eigs) = eigenvalues(h) else {
            break;
        };
        let nb = blocks_from_poles(&eigs, zeta, wfloor);
        if nb.iter().map(Block::states).sum::<usize>() != n {
            break;
        }
        // Converged: no pole moved by more than 1e-9 of its modulus.
        let old: Vec<Complex64> = blocks.iter().flat_map(Block::poles).collect();
        let new: Vec<Complex64> = nb.iter().flat_map(Block::poles).collect();
        let settled = old.len() == new.len()
            && old
                .iter()
                .zip(&new)
                .all(|(a, b)| (a - b).norm() <= 1e-9 * b.norm());
        blocks = nb;
        if settled {
            break;
        }
    }
    blocks
}

/// The minimum-norm least-squares solution of m x ≈ rhs with singular values below 1e-13
/// dropped (m tall, columns of unit norm): a Householder QR first, then the SVD of the small
/// square R, whose singular values are m's, so only R's few columns go through the SVD's
/// iterations (≈ 4× faster than the SVD of m for the ~800 × 2n systems of a fit).
fn least_squares(m: DMatrix<f64>, mut rhs: DVector<f64>) -> Option<DVector<f64>> {
    let k = m.ncols().min(m.nrows());
    let qr = m.qr();
    qr.q_tr_mul(&mut rhs);
    let qtb = rhs.rows(0, k).into_owned();
    qr.r()
        .try_svd(true, true, f64::EPSILON, ITERATION_LIMIT)?
        .solve(&qtb, 1e-13)
        .ok()
}
