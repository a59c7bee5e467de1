//! The modal form of a fitted kernel and its poles: [`Block`]s (a real pole or a conjugate
//! pair with its residue), [`StateSpace`], the log-spaced starting poles of vector fitting and
//! the stabilised, damping-floored poles it relocates to.
//!
//! ```ignore
//! let start = start_blocks(4, 0.1, 1.0, 0.3);          // two pairs, log-spaced on [0.1, 1]
//! let k = eval_blocks(&start, Complex64::new(0.0, 0.5)); // K̂(0.5i) (zero residues: 0)
//! ```

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A SISO strictly proper state-space model ż = A z + b u, y = cᵀ z, K̂(s) = cᵀ(sI − A)⁻¹ b.
///
/// Fits produced by [`fit`](super::fit) are in real modal form: A block-diagonal with 1×1 blocks (real poles)
/// and 2×2 blocks [[α, β], [−β, α]] (pole pairs α ± iβ).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix.
    pub a: DMatrix<f64>,
    /// Input vector.
    pub b: DVector<f64>,
    /// Output vector.
    pub c: DVector<f64>,
}

impl StateSpace {
    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.b.len()
    }

    /// K̂(s) = cᵀ(sI − A)⁻¹ b at a complex s (a dense solve: for checks, not hot paths).
    pub fn transfer(&self, s: Complex64) -> Complex64 {
        let n = self.n_states();
        let m = DMatrix::from_fn(
            n,
            n,
            |r, c| if r == c { s } else { Complex64::new(0.0, 0.0) } - self.a[(r, c)],
        );
        let rhs = DVector::from_fn(n, |r, _| Complex64::new(self.b[r], 0.0));
        match m.lu().solve(&rhs) {
            Some(x) => (0..n).map(|r| x[r] * self.c[r]).sum(),
            None => Complex64::new(f64::NAN, f64::NAN),
        }
    }
}

/// One modal block of a fitted kernel (physical units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Block {
    /// A real pole p with coefficient c: c/(s − p).
    Real { p: f64, c: f64 },
    /// A pair α ± iβ (β > 0) with residue c1 + i c2 at α + iβ.
    Pair {
        alpha: f64,
        beta: f64,
        c1: f64,
        c2: f64,
    },
}

impl Block {
    pub(super) fn states(&self) -> usize {
        match self {
            Block::Real { .. } => 1,
            Block::Pair { .. } => 2,
        }
    }
    /// The basis functions at s (1 or 2 of them; coefficient-free).
    pub(super) fn basis(&self, s: Complex64) -> [Complex64; 2] {
        match *self {
            Block::Real { p, .. } => [1.0 / (s - p), Complex64::new(0.0, 0.0)],
            Block::Pair { alpha, beta, .. } => {
                let a = Complex64::new(alpha, beta);
                let (u, v) = (1.0 / (s - a), 1.0 / (s - a.conj()));
                let i = Complex64::i();
                [u + v, i * u - i * v]
            }
        }
    }
    pub(super) fn coeffs(&self) -> [f64; 2] {
        match *self {
            Block::Real { c, .. } => [c, 0.0],
            Block::Pair { c1, c2, .. } => [c1, c2],
        }
    }
    pub(super) fn set_coeffs(&mut self, x: &[f64]) {
        match self {
            Block::Real { c, .. } => *c = x[0],
            Block::Pair { c1, c2, .. } => {
                *c1 = x[0];
                *c2 = x[1];
            }
        }
    }
    pub(super) fn eval(&self, s: Complex64) -> Complex64 {
        let ph = self.basis(s);
        let c = self.coeffs();
        ph[0] * c[0] + ph[1] * c[1]
    }
    pub(super) fn impulse(&self, t: f64) -> f64 {
        match *self {
            Block::Real { p, c } => c * (p * t).exp(),
            Block::Pair {
                alpha,
                beta,
                c1,
                c2,
            } => 2.0 * (alpha * t).exp() * (c1 * (beta * t).cos() - c2 * (beta * t).sin()),
        }
    }
    /// cᵀAb per basis function (the s⁻² coefficient of K̂).
    pub(super) fn cab_row(&self) -> [f64; 2] {
        match *self {
            Block::Real { p, .. } => [p, 0.0],
            Block::Pair { alpha, beta, .. } => [2.0 * alpha, -2.0 * beta],
        }
    }
    /// cᵀb per basis function (K(0⁺)).
    pub(super) fn cb_row(&self) -> [f64; 2] {
        match self {
            Block::Real { .. } => [1.0, 0.0],
            Block::Pair { .. } => [2.0, 0.0],
        }
    }
    pub(super) fn poles(&self) -> Vec<Complex64> {
        match *self {
            Block::Real { p, .. } => vec![Complex64::new(p, 0.0)],
            Block::Pair { alpha, beta, .. } => {
                vec![Complex64::new(alpha, beta), Complex64::new(alpha, -beta)]
            }
        }
    }
    pub(super) fn scaled(&self, ws: f64, fs: f64) -> Block {
        match *self {
            Block::Real { p, c } => Block::Real {
                p: p * ws,
                c: c * ws * fs,
            },
            Block::Pair {
                alpha,
                beta,
                c1,
                c2,
            } => Block::Pair {
                alpha: alpha * ws,
                beta: beta * ws,
                c1: c1 * ws * fs,
                c2: c2 * ws * fs,
            },
        }
    }
    /// Numerator and denominator (ascending coefficients in x = ω²) of Re of this block at iω.
    pub(super) fn re_rational(&self) -> (Vec<f64>, Vec<f64>) {
        match *self {
            Block::Real { p, c } => (vec![-c * p], vec![p * p, 1.0]),
            Block::Pair {
                alpha,
                beta,
                c1,
                c2,
            } => {
                let m = alpha * alpha + beta * beta;
                let k0 = -2.0 * c1 * alpha - 2.0 * c2 * beta;
                (
                    vec![k0 * m, 2.0 * c2 * beta - 2.0 * c1 * alpha],
                    vec![m * m, 4.0 * alpha * alpha - 2.0 * m, 1.0],
                )
            }
        }
    }
}

pub(super) fn eval_blocks(blocks: &[Block], s: Complex64) -> Complex64 {
    blocks.iter().map(|b| b.eval(s)).sum()
}

pub(super) fn impulse_blocks(blocks: &[Block], t: f64) -> f64 {
    blocks.iter().map(|b| b.impulse(t)).sum()
}

pub(super) fn to_state_space(blocks: &[Block]) -> StateSpace {
    let n: usize = blocks.iter().map(Block::states).sum();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DVector::zeros(n);
    let mut c = DVector::zeros(n);
    let mut k = 0;
    for blk in blocks {
        match *blk {
            Block::Real { p, c: cc } => {
                a[(k, k)] = p;
                b[k] = 1.0;
                c[k] = cc;
                k += 1;
            }
            Block::Pair {
                alpha,
                beta,
                c1,
                c2,
            } => {
                a[(k, k)] = alpha;
                a[(k, k + 1)] = beta;
                a[(k + 1, k)] = -beta;
                a[(k + 1, k + 1)] = alpha;
                b[k] = 2.0;
                c[k] = c1;
                c[k + 1] = c2;
                k += 2;
            }
        }
    }
    StateSpace { a, b, c }
}

pub(super) fn start_blocks(order: usize, wlo: f64, whi: f64, zeta0: f64) -> Vec<Block> {
    let np = order / 2;
    let mut blocks = Vec::new();
    for k in 0..np {
        let f = if np == 1 {
            0.5
        } else {
            k as f64 / (np - 1) as f64
        };
        let mag = wlo * (whi / wlo).powf(f);
        blocks.push(Block::Pair {
            alpha: -zeta0 * mag,
            beta: mag * (1.0 - zeta0 * zeta0).sqrt(),
            c1: 0.0,
            c2: 0.0,
        });
    }
    if order % 2 == 1 {
        blocks.push(Block::Real {
            p: -(wlo * whi).sqrt(),
            c: 0.0,
        });
    }
    blocks
}

/// Stable poles with a damping floor, from an eigenvalue list.
pub(super) fn blocks_from_poles(eigs: &[Complex64], zeta: f64, wfloor: f64) -> Vec<Block> {
    let mut blocks = Vec::new();
    for &p in eigs {
        let mag = p.norm().max(wfloor);
        if p.im.abs() <= 1e-9 * mag {
            blocks.push(Block::Real {
                p: -p.re.abs().max(wfloor),
                c: 0.0,
            });
        } else if p.im > 0.0 {
            let sigma = p.re.abs().max(zeta * mag);
            let beta = (mag * mag - sigma * sigma).max(0.0).sqrt();
            if beta <= 1e-9 * mag {
                blocks.push(Block::Real { p: -sigma, c: 0.0 });
                blocks.push(Block::Real {
                    p: -sigma * 1.01,
                    c: 0.0,
                });
            } else {
                blocks.push(Block::Pair {
                    alpha: -sigma,
                    beta,
                    c1: 0.0,
                    c2: 0.0,
                });
            }
        }
    }
    blocks
}

/// Iterations allowed to nalgebra's SVD and Schur decompositions (none by default: on
/// non-finite or degenerate input they would never return). Both converge in a few sweeps
/// per singular value or eigenvalue on the ≤ 80-column matrices of a fit.
pub(super) const ITERATION_LIMIT: usize = 10_000;

/// The eigenvalues of `m`, `None` when the decomposition does not converge or they are not finite.
pub(super) fn eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex64>> {
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let e: Vec<Complex64> = m
        .try_schur(f64::EPSILON, ITERATION_LIMIT)?
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    e.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(e)
}
