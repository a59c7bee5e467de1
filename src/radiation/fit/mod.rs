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
//!    handful of states, where fixed poles need many more. Six starting sets are relocated
//!    (two bands × three damping ratios); each is scored by the worst R² of its residues
//!    under K̂(0) = 0 alone, and only the best goes on to the passive QP of step 2.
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

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::kernel::{KernelOptions, PairData, pair_data};
use crate::hydro::{Dof, HydroData};
use crate::{Error, Result};

mod order;
mod poles;
pub mod quality;
mod residues;
mod vector_fit;

use order::{PairProblem, kernel_window, select_order};
pub(crate) use poles::Block;
pub use poles::StateSpace;
use poles::{ITERATION_LIMIT, eval_blocks, impulse_blocks};
pub use quality::{BandWeight, fitted_hydro, spike_frequencies};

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
    /// Highest data frequency fitted, rad/s (`None`: all): the data above it are left out, as
    /// if the BEM run had stopped there (irregular frequencies and unresolved short waves are
    /// at the top of a run; the tail continues from the last kept frequency).
    pub omega_max: Option<f64>,
    /// Extra weight on the band where the fit is used ([`BandWeight`]); `None`: the rows
    /// measure R² only.
    pub band_weight: Option<BandWeight>,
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
            omega_max: None,
            band_weight: None,
        }
    }
}

impl FitOptions {
    /// The options of a simulation's fit, one for every PTO and the same as `wecstudy fit`
    /// gives for a heave-only body: the fixed `order`, or (`None`) the smallest reaching
    /// `r2_target`; for a body of more than one DOF also the couplings whose damping exceeds
    /// 1 % of the diagonal's (e.g. surge–pitch); the rest as [`FitOptions::default`].
    pub fn for_body(order: Option<usize>, r2_target: f64, n_dofs: usize) -> FitOptions {
        FitOptions {
            order,
            r2_target,
            pairs: if n_dofs > 1 {
                PairSelection::Couplings { threshold: 0.01 }
            } else {
                PairSelection::Diagonal
            },
            ..FitOptions::default()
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
    /// Per-frequency factors on those rows (1 but in a weighted band: [`BandWeight`]).
    rb: Vec<f64>,
    ra: Vec<f64>,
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
    let (rb, ra) = match &opts.band_weight {
        Some(bw) => bw.rows(
            i,
            j,
            &d.omega,
            spread(&d.damping),
            spread(&d.added_mass_rel),
        ),
        None => (vec![1.0; d.omega.len()], vec![1.0; d.omega.len()]),
    };
    let sd = Scaled {
        rb,
        ra,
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
    let f = select_order(&PairProblem {
        i,
        j,
        d: &d,
        sd: &sd,
        ws,
        fs,
        passive,
        opts,
        tk: &tk,
    })?;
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

/// Fits every selected pair of `hydro` (see [`FitOptions`] and the module docs).
pub fn fit(hydro: &HydroData, opts: &FitOptions) -> Result<RadiationFit> {
    let cut;
    let hydro = match opts.omega_max {
        Some(w) => {
            cut = cut_off(hydro, w)?;
            &cut
        }
        None => hydro,
    };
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

/// `hydro` without its frequencies above `omega_max` (rad/s): an error naming the field when
/// fewer than 3 remain or the value is not a frequency.
pub fn cut_off(hydro: &HydroData, omega_max: f64) -> Result<HydroData> {
    if !(omega_max.is_finite() && omega_max > 0.0) {
        return Err(Error::invalid(
            "omega_max",
            format!("{omega_max} rad/s must be a finite frequency > 0"),
        ));
    }
    let keep = hydro.omega.partition_point(|&w| w <= omega_max);
    if keep < 3 {
        return Err(Error::invalid(
            "omega_max",
            format!(
                "{omega_max} rad/s keeps {keep} of the frequencies of {} ({:.4} … {:.4} rad/s): a radiation fit needs at least 3",
                hydro.source,
                hydro.omega[0],
                hydro.omega[hydro.omega.len() - 1]
            ),
        ));
    }
    let mut h = hydro.clone();
    h.omega.truncate(keep);
    h.added_mass.truncate(keep);
    h.damping.truncate(keep);
    h.excitation.truncate(keep);
    Ok(h)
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
