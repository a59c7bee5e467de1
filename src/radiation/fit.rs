//! The passive state-space fit of the radiation kernel: poles by vector fitting, residues by a
//! clarabel QP with the structural constraints of a radiation kernel, passivity certified.
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! use wecstudy::radiation::{FitOptions, fit};
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?;
//! let rf = fit(&hydro, &FitOptions::default())?;      // order chosen for R² ≥ 0.9999
//! for p in &rf.pairs {
//!     println!("({},{}) order {} R²(B) {:.4} margin {:.2e}", p.i, p.j, p.order, p.r2_b, p.passivity_margin);
//! }
//! # Ok(()) }
//! ```
//!
//! # Method
//! K̂(s) = Σ rₖ/(s − pₖ) (strictly proper: relative degree 1; K(t) = Σ rₖ e^{pₖt} [2.40–2.41]).
//! 1. **Poles** by vector fitting (Sanathanan–Koerner iterations, Gustavsen & Semlyen 1999)
//!    of the data K̂(iω) = B(ω) + iω(A(ω) − A∞) [2.39], starting from log-spaced complex pairs.
//!    After each iteration unstable poles are reflected into the left half-plane and every pole
//!    is given a damping ratio of at least `min_damping_ratio` (no near-undamped spurious modes).
//!    Vector fitting was chosen over fixed log-spaced poles because it reaches R² ≥ 0.99 with a
//!    handful of states, where fixed poles need many more.
//! 2. **Residues** (for those poles) by a weighted least squares solved as a QP with clarabel.
//!    The residual rows are B̂ − B normalised by B's spread and (Im K̂/ω − (A − A∞)) normalised
//!    by the spread of A − A∞, i.e. what the R² of A and B measure. Constraints (all linear in
//!    the residues): K̂(0) = 0; Re K̂(iω) ≥ 0 on a log grid from ω_min/`grid_extension` to
//!    ω_max·`grid_extension` plus the data frequencies; and the high-frequency asymptote
//!    Re K̂(iω) ≈ −cᵀAb/ω² ≥ 0.
//! 3. **Certification**: Re K̂(iω) = N(ω²)/D(ω²) with D > 0; the positive real roots of N are
//!    found (companion matrix); where Re K̂ goes negative around one, that frequency is added to
//!    the grid and the QP solved again, until none remain (at most 8 rounds).
//!    `passivity_certified` says whether that succeeded.
//!
//! Off-diagonal pairs (couplings): passivity is a property of the matrix, not of its elements.
//! Diagonal pairs are fitted passive first. A coupling (i, j) is then fitted with
//! |Re K̂_ij(iω)| ≤ √(Re K̂_ii Re K̂_jj) on the grid and the same bound on its ω⁻² coefficient
//! (linear constraints, since the diagonal fits are fixed): each 2×2 block is then positive
//! semidefinite on the grid. With two or more couplings sharing a mode the 2×2 conditions do not
//! imply the whole matrix is, so [`RadiationFit::matrix_passivity_margin`] reports the smallest
//! eigenvalue of the stacked symmetric Re K̂(iω) over the grid (not certified between grid points).
//! A coupling listed without its diagonal pairs, or with `passivity` off, is fitted unbounded.
//!
//! Order selection: the smallest order (number of states, from `min_order`) whose R² on B,
//! A − A∞ and K(t) all reach `r2_target`; when the R² levels off below it, the search stops
//! after [`PATIENCE`] orders without a significant gain ([`SIGNIFICANT_GAIN`]) or at
//! `max_order`, and keeps the last order that brought one; or the fixed `order` (the thesis
//! used 2).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::kernel::{KernelOptions, PairData, kernel_from_damping, pair_data};
use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

/// A SISO strictly proper state-space model ż = A z + b u, y = cᵀ z, K̂(s) = cᵀ(sI − A)⁻¹ b.
///
/// Fits produced by [`fit`] are in real modal form: A block-diagonal with 1×1 blocks (real poles)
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
    fn states(&self) -> usize {
        match self {
            Block::Real { .. } => 1,
            Block::Pair { .. } => 2,
        }
    }
    /// The basis functions at s (1 or 2 of them; coefficient-free).
    fn basis(&self, s: Complex64) -> [Complex64; 2] {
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
    fn coeffs(&self) -> [f64; 2] {
        match *self {
            Block::Real { c, .. } => [c, 0.0],
            Block::Pair { c1, c2, .. } => [c1, c2],
        }
    }
    fn set_coeffs(&mut self, x: &[f64]) {
        match self {
            Block::Real { c, .. } => *c = x[0],
            Block::Pair { c1, c2, .. } => {
                *c1 = x[0];
                *c2 = x[1];
            }
        }
    }
    fn eval(&self, s: Complex64) -> Complex64 {
        let ph = self.basis(s);
        let c = self.coeffs();
        ph[0] * c[0] + ph[1] * c[1]
    }
    fn impulse(&self, t: f64) -> f64 {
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
    fn cab_row(&self) -> [f64; 2] {
        match *self {
            Block::Real { p, .. } => [p, 0.0],
            Block::Pair { alpha, beta, .. } => [2.0 * alpha, -2.0 * beta],
        }
    }
    /// cᵀb per basis function (K(0⁺)).
    fn cb_row(&self) -> [f64; 2] {
        match self {
            Block::Real { .. } => [1.0, 0.0],
            Block::Pair { .. } => [2.0, 0.0],
        }
    }
    fn poles(&self) -> Vec<Complex64> {
        match *self {
            Block::Real { p, .. } => vec![Complex64::new(p, 0.0)],
            Block::Pair { alpha, beta, .. } => {
                vec![Complex64::new(alpha, beta), Complex64::new(alpha, -beta)]
            }
        }
    }
    fn scaled(&self, ws: f64, fs: f64) -> Block {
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
    fn re_rational(&self) -> (Vec<f64>, Vec<f64>) {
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

fn eval_blocks(blocks: &[Block], s: Complex64) -> Complex64 {
    blocks.iter().map(|b| b.eval(s)).sum()
}

fn impulse_blocks(blocks: &[Block], t: f64) -> f64 {
    blocks.iter().map(|b| b.impulse(t)).sum()
}

fn to_state_space(blocks: &[Block]) -> StateSpace {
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

/// Which DOF pairs are fitted.
#[derive(Debug, Clone, PartialEq)]
pub enum PairSelection {
    /// Only the diagonal (i, i).
    Diagonal,
    /// The diagonal and every coupling (i < j) whose peak |B_ij| exceeds `threshold` ×
    /// √(peak B_ii · peak B_jj) (e.g. surge–pitch).
    Couplings {
        /// Relative size below which a coupling is neglected (0.01 is a sensible value).
        threshold: f64,
    },
    /// Exactly these pairs (positions in `hydro.dofs`, i ≤ j).
    Listed(Vec<(usize, usize)>),
}

/// The R² that B, A − A∞ and K(t) must reach for the automatic order, for `wecstudy fit` and
/// for a simulation alike (`device.radiation.r2_target`).
///
/// Why so strict: on the built-in buoy R² = 0.99 stops at 4 states, whose fitted B and A
/// move the regular-wave damper power by up to 1.7 % from the BEM frequency-domain value;
/// 0.9999 gives 7 states and 0.04 % (measured at T = 3–14 s, B_opt and 0.3 B_opt).
pub const DEFAULT_R2_TARGET: f64 = 0.9999;

/// The automatic selection stops after this many orders in a row that bring no significant
/// gain (see [`SIGNIFICANT_GAIN`]): data whose R² levels off below the target (the WAMIT
/// hemisphere's A − A∞ stays at 0.9988 from 5 to 20 states) are not fitted at every order.
/// Why 3: the WAMIT cylinder's R² stalls at 0.986 for 3 to 5 states and jumps to 0.9999 at 6.
pub const PATIENCE: usize = 3;

/// A higher order counts as better when it removes at least this fraction of the remaining
/// misfit 1 − R² (of the worst of A, B, K) of the best order so far.
pub const SIGNIFICANT_GAIN: f64 = 0.25;

/// Options of [`fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// Fixed number of states per pair (the thesis: 2); `None` chooses it automatically.
    pub order: Option<usize>,
    /// Smallest order tried by the automatic selection.
    pub min_order: usize,
    /// Largest order tried by the automatic selection.
    pub max_order: usize,
    /// R² that B, A − A∞ and K(t) must all reach (automatic selection).
    pub r2_target: f64,
    /// Which pairs to fit.
    pub pairs: PairSelection,
    /// Enforce Re K̂(iω) ≥ 0 on diagonal pairs (off only to demonstrate what the constraint does).
    pub passivity: bool,
    /// Smallest damping ratio −Re p/|p| of any pole.
    pub min_damping_ratio: f64,
    /// Vector-fitting iterations.
    pub vf_iterations: usize,
    /// Points of the log-spaced passivity grid.
    pub grid_points: usize,
    /// The grid spans ω_min/grid_extension … ω_max·grid_extension.
    pub grid_extension: f64,
    /// Data cleaning and tail of the impulse response.
    pub kernel: KernelOptions,
    /// Length of the window on which R² of K(t) is measured, s; `None`: where |K| has fallen
    /// below 1 % of its peak, times 1.5 (at most 200 s).
    pub t_max: Option<f64>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            order: None,
            min_order: 2,
            max_order: 20,
            r2_target: DEFAULT_R2_TARGET,
            pairs: PairSelection::Diagonal,
            passivity: true,
            min_damping_ratio: 0.05,
            vf_iterations: 30,
            grid_points: 2000,
            grid_extension: 100.0,
            kernel: KernelOptions::default(),
            t_max: None,
        }
    }
}

/// The fit of one DOF pair (i, j).
#[derive(Debug, Clone, PartialEq)]
pub struct PairFit {
    /// Row (force) position in `hydro.dofs`.
    pub i: usize,
    /// Column (velocity) position in `hydro.dofs`.
    pub j: usize,
    /// Number of states.
    pub order: usize,
    /// Poles, rad/s (conjugate pairs both listed).
    pub poles: Vec<Complex64>,
    /// Residues at those poles: K̂(s) = Σ rₖ/(s − pₖ).
    pub residues: Vec<Complex64>,
    /// The model in real modal form.
    pub ss: StateSpace,
    /// R² of A(ω) − A∞ on the data frequencies.
    pub r2_a: f64,
    /// R² of B(ω) on the data frequencies.
    pub r2_b: f64,
    /// R² of K(t) on [`PairFit::t`].
    pub r2_k: f64,
    /// min Re K̂(iω) over the certified grid (≥ 0, up to solver tolerance, for a passive fit).
    pub passivity_margin: f64,
    /// Whether passivity was enforced on this pair.
    pub passivity_enforced: bool,
    /// True when no positive root of Re K̂'s numerator leaves Re K̂ negative (passive for all ω).
    pub passivity_certified: bool,
    /// K̂(0⁺) = cᵀb: the fit's K(t = 0), and −lim ω·Im K̂(iω), the high-frequency asymptote
    /// of ω(A − A∞).
    pub k0: f64,
    /// −cᵀAb: Re K̂(iω) ≈ hf_coefficient/ω² for large ω.
    pub hf_coefficient: f64,
    /// The passivity grid (rad/s) after certification.
    pub grid: Vec<f64>,
    /// Times on which R² of K(t) was measured, s.
    pub t: Vec<f64>,
    /// K(t) of the (cleaned) data on [`PairFit::t`].
    pub k_data: Vec<f64>,
    /// The cleaned data that was fitted.
    pub data: PairData,
    pub(crate) blocks: Vec<Block>,
}

impl PairFit {
    /// The fitted K̂(iω) = B̂(ω) + iω(Â(ω) − A∞).
    pub fn transfer(&self, omega: f64) -> Complex64 {
        eval_blocks(&self.blocks, Complex64::new(0.0, omega))
    }
    /// The fitted impulse response K̂(t) = cᵀ e^{At} b.
    pub fn impulse(&self, t: f64) -> f64 {
        impulse_blocks(&self.blocks, t)
    }
    /// The fitted B̂(ω) = Re K̂(iω).
    pub fn damping(&self, omega: f64) -> f64 {
        self.transfer(omega).re
    }
    /// The fitted Â(ω) − A∞ = Im K̂(iω)/ω.
    pub fn added_mass_rel(&self, omega: f64) -> f64 {
        self.transfer(omega).im / omega
    }
}

/// All pair fits of a dataset.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationFit {
    /// The modes, as in the `HydroData` fitted.
    pub dofs: Vec<Dof>,
    /// One fit per pair (diagonal first, then couplings with i < j).
    pub pairs: Vec<PairFit>,
    /// Smallest eigenvalue of the symmetric matrix Re K̂(iω) (couplings included) over the grid
    /// of the first pair; equals the diagonal margin when only diagonal pairs are fitted.
    pub matrix_passivity_margin: f64,
}

/// R² = 1 − Σ(ŷ − y)²/Σ(y − ȳ)².
pub fn r_squared(data: &[f64], model: &[f64]) -> f64 {
    let n = data.len().max(1) as f64;
    let mean = data.iter().sum::<f64>() / n;
    let tot: f64 = data.iter().map(|y| (y - mean).powi(2)).sum();
    let res: f64 = data.iter().zip(model).map(|(y, m)| (y - m).powi(2)).sum();
    if tot <= 0.0 {
        return if res <= 0.0 { 1.0 } else { f64::NEG_INFINITY };
    }
    1.0 - res / tot
}

fn spread(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    v.iter()
        .map(|y| (y - mean).powi(2))
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE)
}

/// Scaled data of one pair, as the fitting iterations see it.
struct Scaled {
    /// ω/ωs.
    w: Vec<f64>,
    /// B/fs.
    b: Vec<f64>,
    /// ωs(A − A∞)/fs: so that Im K̂' = w·a.
    a: Vec<f64>,
    /// Row weights of the B and A residuals.
    wb: f64,
    wa: f64,
    /// For a coupling (i ≠ j): the bounds from the diagonal fits.
    coupling: Option<CouplingBound>,
}

/// The diagonal fits K̂_ii, K̂_jj that bound a coupling K̂_ij (physical units).
struct CouplingBound {
    dii: Vec<Block>,
    djj: Vec<Block>,
    /// Frequency and value scales of the coupling's data.
    ws: f64,
    fs: f64,
    /// √(hf_ii hf_jj) in scaled units.
    hf: f64,
}

impl CouplingBound {
    /// √(Re K̂_ii Re K̂_jj) at scaled frequency w, scaled.
    fn bound(&self, w: f64) -> f64 {
        let s = Complex64::new(0.0, w * self.ws);
        let a = eval_blocks(&self.dii, s).re.max(0.0);
        let b = eval_blocks(&self.djj, s).re.max(0.0);
        (a * b).sqrt() / self.fs
    }
}

fn start_blocks(order: usize, wlo: f64, whi: f64, zeta0: f64) -> Vec<Block> {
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
fn blocks_from_poles(eigs: &[Complex64], zeta: f64, wfloor: f64) -> Vec<Block> {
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

/// Real design matrix: rows [Re rows weighted wb; Im rows weighted wa/ω], one column per basis function.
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
                m[(r, col)] = sd.wb * p.re;
                m[(nw + r, col)] = sd.wa * p.im / w;
                col += 1;
            }
        }
    }
    m
}

/// Vector fitting: relocates the poles of `blocks` to fit the scaled data.
fn vector_fit(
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
            let (wr, wi) = (sd.wb, sd.wa / w);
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
        let Some(Ok(sol)) = m
            .try_svd(true, true, f64::EPSILON, ITERATION_LIMIT)
            .map(|svd| svd.solve(&rhs, 1e-13))
        else {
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

/// Residues for fixed poles by the clarabel QP (module docs). `grid` is in scaled frequency.
fn solve_residues(blocks: &mut [Block], sd: &Scaled, passive: bool, grid: &[f64]) -> Result<()> {
    let m = design(blocks, sd);
    let n = m.ncols();
    let nw = sd.w.len();
    let mut d = DVector::zeros(2 * nw);
    for r in 0..nw {
        d[r] = sd.wb * sd.b[r];
        d[nw + r] = sd.wa * sd.a[r];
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

/// Iterations allowed to nalgebra's SVD and Schur decompositions (none by default: on
/// non-finite or degenerate input they would never return). Both converge in a few sweeps
/// per singular value or eigenvalue on the ≤ 80-column matrices of a fit.
const ITERATION_LIMIT: usize = 10_000;

/// The eigenvalues of `m`, `None` when the decomposition does not converge or they are not finite.
fn eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex64>> {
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

fn min_re(blocks: &[Block], grid: &[f64]) -> f64 {
    grid.iter()
        .map(|&w| eval_blocks(blocks, Complex64::new(0.0, w)).re)
        .fold(f64::INFINITY, f64::min)
}

/// Residues with passivity enforced and certified; returns (certified, final grid).
fn passive_residues(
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

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// Time window for R² of K(t).
fn kernel_window(d: &PairData, opts: &FitOptions) -> (Vec<f64>, Vec<f64>) {
    let wmax = d.omega[d.omega.len() - 1];
    let dt = (std::f64::consts::PI / (4.0 * wmax)).min(0.05);
    let t_max = match opts.t_max {
        Some(t) => t,
        None => {
            let n = (200.0 / dt).ceil() as usize;
            let t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
            let k = kernel_from_damping(&d.omega, &d.damping, &t, opts.kernel.tail);
            let peak = k.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let last = k.iter().rposition(|v| v.abs() > 0.01 * peak).unwrap_or(n);
            (1.5 * t[last]).clamp(10.0 * dt, 200.0)
        }
    };
    let n = (t_max / dt).ceil() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
    let k = kernel_from_damping(&d.omega, &d.damping, &t, opts.kernel.tail);
    (t, k)
}

/// Fits one pair at a given order.
#[allow(clippy::too_many_arguments)]
fn fit_order(
    i: usize,
    j: usize,
    d: &PairData,
    sd: &Scaled,
    ws: f64,
    fs: f64,
    order: usize,
    passive: bool,
    opts: &FitOptions,
    tk: &(Vec<f64>, Vec<f64>),
) -> Result<PairFit> {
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
    let mut best: Option<PairFit> = None;
    let mut last_err = None;
    for (lo, hi) in [(wlo, whi), (lo_b, hi_b.max(lo_b * 1.5))] {
        for zeta0 in [0.1, 0.3, 0.6] {
            let start = start_blocks(order, lo, hi, zeta0);
            match fit_candidate(i, j, d, sd, ws, fs, start, passive, opts, tk) {
                Ok(f) => {
                    let score = |p: &PairFit| p.r2_a.min(p.r2_b).min(p.r2_k);
                    if best.as_ref().is_none_or(|b| score(&f) > score(b)) {
                        best = Some(f);
                    }
                }
                Err(e) => last_err = Some(e),
            }
        }
    }
    best.ok_or_else(|| last_err.unwrap_or_else(|| Error::numerical("no candidate fit")))
}

/// Fits one pair from one set of starting poles.
#[allow(clippy::too_many_arguments)]
fn fit_candidate(
    i: usize,
    j: usize,
    d: &PairData,
    sd: &Scaled,
    ws: f64,
    fs: f64,
    blocks: Vec<Block>,
    passive: bool,
    opts: &FitOptions,
    tk: &(Vec<f64>, Vec<f64>),
) -> Result<PairFit> {
    let (wlo, whi) = (sd.w[0], sd.w[sd.w.len() - 1]);
    let mut blocks = vector_fit(
        blocks,
        sd,
        opts.vf_iterations,
        opts.min_damping_ratio,
        wlo * 1e-3,
    );
    let mut grid = log_grid(
        wlo / opts.grid_extension,
        whi * opts.grid_extension,
        opts.grid_points,
    );
    grid.extend_from_slice(&sd.w);
    let (certified, grid) = passive_residues(&mut blocks, sd, passive, &grid)?;
    let blocks: Vec<Block> = blocks.iter().map(|b| b.scaled(ws, fs)).collect();
    let grid: Vec<f64> = grid.iter().map(|w| w * ws).collect();
    let bh: Vec<f64> = d
        .omega
        .iter()
        .map(|&w| eval_blocks(&blocks, Complex64::new(0.0, w)).re)
        .collect();
    let ah: Vec<f64> = d
        .omega
        .iter()
        .map(|&w| eval_blocks(&blocks, Complex64::new(0.0, w)).im / w)
        .collect();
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

/// The lowest R² (of A − A∞, B and K(t)) a fit may have: below it [`fit`] returns an error
/// instead of a model. Why 0.8: the thesis's 2-state heave fits, the poorest anyone asks for,
/// reach 0.89 (WAMIT cylinder), 0.97 (WAMIT hemisphere) and 0.97 (built-in buoy) in their
/// worst R²; a fit of data that are not a radiation kernel stays near 0 (R² −0.002 on a
/// hemisphere whose B₃₃ had its sign flipped).
pub const MIN_R2: f64 = 0.8;

/// Fits pair (i, j) of `hydro`: at `opts.order`, or the smallest order meeting `opts.r2_target`.
/// An error when the fit stays below [`MIN_R2`].
pub fn fit_pair(hydro: &HydroData, i: usize, j: usize, opts: &FitOptions) -> Result<PairFit> {
    fit_pair_bounded(hydro, i, j, opts, None)
}

/// [`fit_pair`], for a coupling bounded by the diagonal fits `diag` = (K̂_ii, K̂_jj).
fn fit_pair_bounded(
    hydro: &HydroData,
    i: usize,
    j: usize,
    opts: &FitOptions,
    diag: Option<(&PairFit, &PairFit)>,
) -> Result<PairFit> {
    if let Some(o) = opts.order
        && o == 0
    {
        return Err(Error::invalid(
            "order",
            "the number of states must be at least 1",
        ));
    }
    if opts.min_order == 0 || opts.max_order < opts.min_order {
        return Err(Error::invalid(
            "max_order",
            format!(
                "need 1 ≤ min_order ≤ max_order (got {} and {})",
                opts.min_order, opts.max_order
            ),
        ));
    }
    if !(opts.min_damping_ratio >= 0.0 && opts.min_damping_ratio < 1.0) {
        return Err(Error::invalid("min_damping_ratio", "must be in [0, 1)"));
    }
    if opts.grid_extension.is_nan() || opts.grid_extension < 1.0 {
        return Err(Error::invalid("grid_extension", "must be ≥ 1"));
    }
    let d = pair_data(hydro, i, j, &opts.kernel)?;
    let ws = d.omega[d.omega.len() - 1];
    let fs = d
        .damping
        .iter()
        .chain(&d.added_mass_rel)
        .fold(0.0f64, |a, v| a.max(v.abs()));
    if fs == 0.0 {
        return Err(Error::file(
            &hydro.source,
            format!("element ({i}, {j}) has no radiation (A − A∞ and B are zero)"),
        ));
    }
    let sd = Scaled {
        w: d.omega.iter().map(|w| w / ws).collect(),
        b: d.damping.iter().map(|b| b / fs).collect(),
        a: d.added_mass_rel.iter().map(|a| a * ws / fs).collect(),
        wb: 1.0 / spread(&d.damping.iter().map(|b| b / fs).collect::<Vec<_>>()),
        wa: 1.0
            / spread(
                &d.added_mass_rel
                    .iter()
                    .map(|a| a * ws / fs)
                    .collect::<Vec<_>>(),
            ),
        coupling: diag
            .filter(|_| opts.passivity && i != j)
            .map(|(pi, pj)| CouplingBound {
                dii: pi.blocks.clone(),
                djj: pj.blocks.clone(),
                ws,
                fs,
                hf: (pi.hf_coefficient.max(0.0) * pj.hf_coefficient.max(0.0)).sqrt()
                    / (fs * ws * ws),
            }),
    };
    let passive = opts.passivity && i == j;
    let tk = kernel_window(&d, opts);
    let f = select_order(i, j, &d, &sd, ws, fs, passive, opts, &tk)?;
    let worst = f.r2_a.min(f.r2_b).min(f.r2_k);
    if worst.is_nan() || worst < MIN_R2 {
        let dof = |k: usize| hydro.dofs.get(k).map_or("?", |d| d.name());
        return Err(Error::file(
            &hydro.source,
            format!(
                "the radiation fit of ({}, {}) reaches R² {:.4} (A − A∞), {:.4} (B), {:.4} (K(t)) with {} states, below the floor {MIN_R2}: the state-space model would not represent these data (check them with `wecstudy hydro`, or allow more states)",
                dof(i),
                dof(j),
                f.r2_a,
                f.r2_b,
                f.r2_k,
                f.order
            ),
        ));
    }
    Ok(f)
}

/// The fit at `opts.order`, or the smallest order reaching `opts.r2_target` (else the last
/// order that brought a significant gain; module docs).
#[allow(clippy::too_many_arguments)]
fn select_order(
    i: usize,
    j: usize,
    d: &PairData,
    sd: &Scaled,
    ws: f64,
    fs: f64,
    passive: bool,
    opts: &FitOptions,
    tk: &(Vec<f64>, Vec<f64>),
) -> Result<PairFit> {
    if let Some(o) = opts.order {
        return fit_order(i, j, d, sd, ws, fs, o, passive, opts, tk);
    }
    let mut best: Option<PairFit> = None;
    let mut stale = 0;
    for o in opts.min_order..=opts.max_order {
        let Ok(f) = fit_order(i, j, d, sd, ws, fs, o, passive, opts, tk) else {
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

/// Fits every selected pair of `hydro` (see [`FitOptions`] and the module docs).
pub fn fit(hydro: &HydroData, opts: &FitOptions) -> Result<RadiationFit> {
    let n = hydro.n_dofs();
    let mut list: Vec<(usize, usize)> = (0..n).map(|k| (k, k)).collect();
    match &opts.pairs {
        PairSelection::Diagonal => {}
        PairSelection::Couplings { threshold } => {
            let peak = |i: usize, j: usize| {
                hydro
                    .damping
                    .iter()
                    .map(|m| m[(i, j)].abs())
                    .fold(0.0f64, f64::max)
            };
            for i in 0..n {
                for j in i + 1..n {
                    if peak(i, j) > threshold * (peak(i, i) * peak(j, j)).sqrt() {
                        list.push((i, j));
                    }
                }
            }
        }
        PairSelection::Listed(l) => {
            list = l.clone();
            for &(i, j) in l {
                if i >= n || j >= n || i > j {
                    return Err(Error::invalid(
                        "pairs",
                        format!("pair ({i}, {j}) must have i ≤ j < {n}"),
                    ));
                }
            }
        }
    }
    // Diagonal pairs first, so that couplings can be bounded by them.
    let mut pairs: Vec<PairFit> = Vec::with_capacity(list.len());
    for &(i, j) in list.iter().filter(|(i, j)| i == j) {
        pairs.push(fit_pair(hydro, i, j, opts)?);
    }
    for &(i, j) in list.iter().filter(|(i, j)| i != j) {
        let find = |k: usize| pairs.iter().find(|p| p.i == k && p.j == k);
        let diag = find(i).zip(find(j));
        let f = fit_pair_bounded(hydro, i, j, opts, diag)?;
        pairs.push(f);
    }
    let matrix_passivity_margin = matrix_margin(n, &pairs);
    Ok(RadiationFit {
        dofs: hydro.dofs.clone(),
        pairs,
        matrix_passivity_margin,
    })
}

/// Smallest eigenvalue of the symmetric Re K̂(iω) over the union of the pairs' grids (NaN when
/// an eigen-decomposition does not converge).
fn matrix_margin(n: usize, pairs: &[PairFit]) -> f64 {
    let mut grid: Vec<f64> = pairs.iter().flat_map(|p| p.grid.iter().copied()).collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let mut worst = f64::INFINITY;
    for &w in &grid {
        let mut m = DMatrix::<f64>::zeros(n, n);
        for p in pairs {
            let v = p.damping(w);
            m[(p.i, p.j)] = v;
            m[(p.j, p.i)] = v;
        }
        // NaN (not computed) when the decomposition does not converge.
        let Some(e) = nalgebra::SymmetricEigen::try_new(m, f64::EPSILON, ITERATION_LIMIT) else {
            return f64::NAN;
        };
        worst = worst.min(e.eigenvalues.min());
    }
    worst
}
