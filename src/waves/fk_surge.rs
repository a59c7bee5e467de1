//! The incident wave's Froude–Krylov force on an upright axisymmetric hull that surges as well
//! as heaves: the fast evaluation's surge + heave force, summed per wave component at run time
//! (docs/nonlinear-hydrostatics.md, "Surge on the fast path", [NL-3], [NL-5], [NL-8]).
//!
//! ```
//! use wecstudy::waves::{Ramp, WaveComponents};
//! use wecstudy::waves::fk_surge::PlaneFroudeKrylov;
//! # fn main() -> wecstudy::Result<()> {
//! // One component, a "hull" whose tables are constant in s (two nodes, no slope in s).
//! let c = WaveComponents { omega: vec![0.8], amplitude: vec![1.5], phase: vec![0.3] };
//! let k = 0.8_f64 * 0.8 / 9.81;
//! let nodes = [-6.0, 3.0];
//! // Per component and node: [ρ g G, ρ g dG/ds, ρ g G₁, ρ g dG₁/ds, ρ g H, ρ g dH/ds].
//! let row = [2.0e5, 0.0, 1.0e4, 0.0, 8.0e3, 0.0];
//! let values = vec![vec![row, row]];
//! let fk = PlaneFroudeKrylov::new(&c, &[k], 0.0, &nodes, &values, Ramp { duration: 0.0 })?;
//! let (t, x) = (12.0, 7.9);
//! let psi = 0.8 * t + 0.3 - k * x;
//! let mut hint = 0;
//! let f = fk.eval(t, x, 0.0, &mut hint);
//! assert!((f.eta - 1.5 * psi.cos()).abs() < 1e-12);
//! assert!((f.heave - 1.5 * 2.0e5 * psi.cos()).abs() < 1e-6);
//! // [NL-10] and the slope term [NL-11]: η_x = a k sin ψ times a H cos ψ.
//! let slope = 1.5 * k * psi.sin() * 1.5 * 8.0e3 * psi.cos();
//! assert!((f.surge + 1.5 * 1.0e4 * psi.sin() - slope).abs() < 1e-6);
//! # Ok(()) }
//! ```
//!
//! # Why per component
//! With the body at surge X every component's pressure reaches the hull's axis with its own
//! phase, ψₙ − kₙ X cos β [NL-8]. The heave-only record sums the components once into time
//! signals per node height (one inverse FFT each), which fixes X = 0; here the sum is taken at
//! each right-hand side instead, exactly in X: per component one sin/cos and the Hermite
//! interpolation in s of its six tabulated values ([NL-3]'s G, [NL-5]'s G₁ and [NL-11]'s H
//! with their s-derivatives) between the two nodes around the surface height s = η_X − q₃,
//! η_X the elevation on the displaced axis. The interpolation in s is linear in the node
//! values, so the components are summed per node and the interpolation applied once. The
//! surface slope on the axis, η_x = Σ aₘ kₘ cos β sin ψₘ,X, comes out of the same pass and
//! multiplies the slope table's sum [NL-11]: the pressure stretched to the local surface
//! rather than the axis's. Cost O(components) per right-hand side, no memory beyond the
//! tables: the phases go a block at a time through [`super::sincos`]'s vectorised sin/cos,
//! and each node interval keeps its twelve columns as rows over the components, so that the
//! sums read them straight through (at most 17 ns per component here, docs/
//! nonlinear-hydrostatics.md, "Surge on the fast path, measured").

use super::excitation::FroudeKrylovTransfer;
use super::sincos::{BLOCK, sin_cos_block};
use super::{Ramp, WaveComponents};
use crate::hydro::HydroData;
use crate::hydro::dispersion::wave_number;
use crate::{Error, Result};

/// The force of [`PlaneFroudeKrylov::eval`]: the elevation on the displaced axis and the FK
/// force's two components (ramped).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlaneForce {
    /// η_X = r(t) Σₙ aₙ cos(ψₙ − kₙ X cos β), m.
    pub eta: f64,
    /// F_z = r(t) Σₙ aₙ ρ g G(ωₙ, s) cos(ψₙ − kₙ X cos β) [NL-3], N.
    pub heave: f64,
    /// F_x = −r(t) cos β Σₙ aₙ ρ g G₁(ωₙ, s) sin ψₙ,X [NL-5]
    /// + r(t)² η_x Σₙ aₙ ρ g H(ωₙ, s) cos ψₙ,X [NL-11], ψₙ,X = ψₙ − kₙ X cos β, N.
    pub surge: f64,
}

/// The components and their tables on the node heights (module docs).
#[derive(Debug, Clone)]
pub struct PlaneFroudeKrylov {
    /// Number of wave components.
    n: usize,
    /// The components padded with silent ones (a = 0, ω = θ = k = 0) to whole blocks of
    /// [`BLOCK`]: ωₙ, rad/s.
    omega: Vec<f64>,
    /// θₙ, rad.
    phase: Vec<f64>,
    /// aₙ, m.
    amplitude: Vec<f64>,
    /// kₙ cos β, rad/m.
    k_cos: Vec<f64>,
    cos_beta: f64,
    /// The node heights s_m, m, ascending (repeated where a table jumps or kinks).
    heights: Vec<f64>,
    /// aₙ kₙ cos β, 1: the amplitude of component n's surface slope along x.
    slope: Vec<f64>,
    /// Per node interval m, per column j of [`Sums`], the components' values in a row:
    /// aₙ × [ρ g G, ρ g dG/ds, ρ g G₁, ρ g dG₁/ds, ρ g H, ρ g dH/ds] of node m (j < 6) and
    /// m + 1 (j ≥ 6) at (2 COLUMNS m + j) P + n, P the padded count: an interval's sums read
    /// twelve rows straight through, which the compiler vectorises.
    table: Vec<f64>,
    ramp: Ramp,
}

/// Columns per node of the table.
const COLUMNS: usize = 6;

/// Columns of [`Sums`] multiplied by sin ψ (the surge table's); the rest take cos ψ.
const SINE_COLUMN: [bool; 2 * COLUMNS] = [
    false, false, true, true, false, false, false, false, true, true, false, false,
];

/// Independent partial sums per row: what lets the compiler keep a row's sum in vector
/// registers (the order of the additions is fixed, so the result does not depend on it).
const LANES: usize = 4;

/// The per-node sums of one interval: [ΣcG_m, ΣcG′_m, ΣsG₁_m, ΣsG₁′_m, ΣcH_m, ΣcH′_m, the
/// same at m + 1].
type Sums = [f64; 2 * COLUMNS];

/// Σᵢ w[i] v[i] over a block, added into the lanes `acc`.
#[inline(always)]
fn dot_into(acc: &mut [f64; LANES], w: &[f64; BLOCK], v: &[f64]) {
    for (wc, vc) in w.chunks_exact(LANES).zip(v.chunks_exact(LANES)) {
        for l in 0..LANES {
            acc[l] += wc[l] * vc[l];
        }
    }
}

/// The sum of the lanes.
#[inline(always)]
fn total(acc: &[f64; LANES]) -> f64 {
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

impl PlaneFroudeKrylov {
    /// The force of `components` with wave numbers `k` at heading `beta` (rad), from the
    /// tables `values` (per component, per node of `heights`: [ρ g G, ρ g dG/ds, ρ g G₁,
    /// ρ g dG₁/ds, ρ g H, ρ g dH/ds]); ramped by `ramp`. Errors: lengths that do not match,
    /// fewer than two distinct node heights.
    pub fn new(
        components: &WaveComponents,
        k: &[f64],
        beta: f64,
        heights: &[f64],
        values: &[Vec<[f64; COLUMNS]>],
        ramp: Ramp,
    ) -> Result<PlaneFroudeKrylov> {
        let n = components.len();
        let m = heights.len();
        if k.len() != n
            || values.len() != n
            || values.iter().any(|v| v.len() != m)
            || m < 2
            || heights[0] >= heights[m - 1]
        {
            return Err(Error::invalid(
                "device.hull",
                "the surge + heave Froude–Krylov tables do not match the wave components",
            ));
        }
        let cos_beta = beta.cos();
        let padded = n.div_ceil(BLOCK) * BLOCK;
        let pad = |mut v: Vec<f64>| {
            v.resize(padded, 0.0);
            v
        };
        let mut table = vec![0.0; (m - 1) * 2 * COLUMNS * padded];
        for (c, (a, row)) in components.amplitude.iter().zip(values).enumerate() {
            for interval in 0..m - 1 {
                for j in 0..2 * COLUMNS {
                    let node = interval + j / COLUMNS;
                    table[(2 * COLUMNS * interval + j) * padded + c] = a * row[node][j % COLUMNS];
                }
            }
        }
        Ok(PlaneFroudeKrylov {
            n,
            omega: pad(components.omega.clone()),
            phase: pad(components.phase.clone()),
            amplitude: pad(components.amplitude.clone()),
            k_cos: pad(k.iter().map(|k| k * cos_beta).collect()),
            slope: pad(components
                .amplitude
                .iter()
                .zip(k)
                .map(|(a, k)| a * k * cos_beta)
                .collect()),
            cos_beta,
            heights: heights.to_vec(),
            table,
            ramp,
        })
    }

    /// The node heights, m.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// Number of wave components.
    pub fn n_components(&self) -> usize {
        self.n
    }

    /// sin and cos of the phases ψₙ(t) − kₙ x cos β [NL-8] of block `b`.
    #[inline(always)]
    fn block_trig(&self, b: usize, t: f64, x: f64) -> ([f64; BLOCK], [f64; BLOCK]) {
        let r = b * BLOCK..(b + 1) * BLOCK;
        let mut psi = [0.0; BLOCK];
        for ((p, (w, th)), k) in psi
            .iter_mut()
            .zip(self.omega[r.clone()].iter().zip(&self.phase[r.clone()]))
            .zip(&self.k_cos[r])
        {
            *p = w * t + th - k * x;
        }
        let (mut s, mut c) = ([0.0; BLOCK], [0.0; BLOCK]);
        sin_cos_block(&psi, &mut s, &mut c);
        (s, c)
    }

    /// Number of blocks.
    fn blocks(&self) -> usize {
        self.omega.len() / BLOCK
    }

    /// η_X(t), m: the elevation on the axis displaced to surge `x` (ramped).
    pub fn elevation(&self, t: f64, x: f64) -> f64 {
        let mut e = [0.0; LANES];
        for b in 0..self.blocks() {
            let (_, c) = self.block_trig(b, t, x);
            dot_into(&mut e, &c, &self.amplitude[b * BLOCK..(b + 1) * BLOCK]);
        }
        self.ramp.factor(t) * total(&e)
    }

    /// dη_X/dt along the body's surge velocity `x_dot`, m/s: ∂η/∂t + ∂η/∂X Ẋ (the ramp's
    /// rate included).
    pub fn elevation_rate(&self, t: f64, x: f64, x_dot: f64) -> f64 {
        let (mut e, mut d) = ([0.0; LANES], [0.0; LANES]);
        for b in 0..self.blocks() {
            let r = b * BLOCK..(b + 1) * BLOCK;
            let (s, c) = self.block_trig(b, t, x);
            dot_into(&mut e, &c, &self.amplitude[r.clone()]);
            // a (ω − k cos β Ẋ) per component of the block.
            let mut rate = [0.0; BLOCK];
            for (q, ((a, w), k)) in rate.iter_mut().zip(
                self.amplitude[r.clone()]
                    .iter()
                    .zip(&self.omega[r.clone()])
                    .zip(&self.k_cos[r]),
            ) {
                *q = a * (w - k * x_dot);
            }
            dot_into(&mut d, &s, &rate);
        }
        -self.ramp.factor(t) * total(&d) + self.ramp.rate(t) * total(&e)
    }

    /// η_X, F_z and F_x at time `t` for the body at surge `x` and heave `q3` (module docs),
    /// ramped. `hint` is the node interval of the caller's last call (any value at the start):
    /// the sums are taken for it in the same pass as η, and again only where the surface
    /// height left it (the result does not depend on the hint beyond round-off of the order
    /// of summation, which is the same either way). Allocation-free, O(components).
    pub fn eval(&self, t: f64, x: f64, q3: f64, hint: &mut usize) -> PlaneForce {
        let nodes = self.heights.len();
        let m0 = (*hint).min(nodes - 2);
        let (eta_u, slope_u, mut sums) = self.sums(t, x, m0, true);
        let r = self.ramp.factor(t);
        let eta = r * eta_u;
        let s = eta - q3;
        let Some((m, u, len)) = super::excitation::locate_height(&self.heights, s) else {
            // Below the keel: the hull is out of the water.
            return PlaneForce {
                eta,
                ..PlaneForce::default()
            };
        };
        if m != m0 {
            sums = self.sums(t, x, m, false).2;
            *hint = m;
        }
        let (u2, u3) = (u * u, u * u * u);
        let w = [
            2.0 * u3 - 3.0 * u2 + 1.0,
            (u3 - 2.0 * u2 + u) * len,
            -2.0 * u3 + 3.0 * u2,
            (u3 - u2) * len,
        ];
        let at = |c: usize| {
            w[0] * sums[c]
                + w[1] * sums[c + 1]
                + w[2] * sums[c + COLUMNS]
                + w[3] * sums[c + 1 + COLUMNS]
        };
        let (heave, surge, slope) = (at(0), at(2), at(4));
        PlaneForce {
            eta,
            heave: r * heave,
            // [NL-10] + [NL-11]: the slope and the pressure each carry the ramp.
            surge: -r * self.cos_beta * surge + r * r * slope_u * slope,
        }
    }

    /// Σₙ aₙ cos ψₙ,X and Σₙ aₙ kₙ cos β sin ψₙ,X (when `with_eta`, else 0) and the
    /// per-node sums of interval `m` (unramped): Σₙ cos ψₙ,X × the heave and slope columns
    /// and Σₙ sin ψₙ,X × the surge columns of nodes m and m + 1.
    #[inline(always)]
    fn sums(&self, t: f64, x: f64, m: usize, with_eta: bool) -> (f64, f64, Sums) {
        let p = self.omega.len();
        let rows = &self.table[2 * COLUMNS * m * p..2 * COLUMNS * (m + 1) * p];
        let (mut eta, mut slope) = ([0.0; LANES], [0.0; LANES]);
        let mut acc = [[0.0; LANES]; 2 * COLUMNS];
        for b in 0..self.blocks() {
            let r = b * BLOCK..(b + 1) * BLOCK;
            let (s, c) = self.block_trig(b, t, x);
            if with_eta {
                dot_into(&mut eta, &c, &self.amplitude[r.clone()]);
                dot_into(&mut slope, &s, &self.slope[r.clone()]);
            }
            for (j, a) in acc.iter_mut().enumerate() {
                let w = if SINE_COLUMN[j] { &s } else { &c };
                dot_into(a, w, &rows[j * p + r.start..j * p + r.end]);
            }
        }
        (total(&eta), total(&slope), acc.map(|a| total(&a)))
    }
}

/// The surge + heave tables of `components` from `transfer` (the heave, surge and slope
/// tables per component and node, [`PlaneFroudeKrylov::new`]) at `hydro`'s heading and
/// depth.
pub(super) fn plane_tables(
    components: &WaveComponents,
    transfer: &dyn FroudeKrylovTransfer,
    hydro: &HydroData,
    ramp: Ramp,
) -> Result<PlaneFroudeKrylov> {
    let m = transfer.heights().len();
    let (mut heave, mut surge) = (vec![0.0; 2 * m], vec![0.0; 4 * m]);
    let mut values = Vec::with_capacity(components.len());
    let mut k = Vec::with_capacity(components.len());
    for &w in &components.omega {
        transfer.node_values(w, &mut heave);
        transfer.surge_node_values(w, &mut surge);
        values.push(
            (0..m)
                .map(|j| {
                    let (h, s) = (&heave[2 * j..2 * j + 2], &surge[4 * j..4 * j + 4]);
                    [h[0], h[1], s[0], s[1], s[2], s[3]]
                })
                .collect(),
        );
        k.push(wave_number(w, hydro.g, hydro.depth));
    }
    let beta = hydro.heading_deg.to_radians();
    PlaneFroudeKrylov::new(components, &k, beta, transfer.heights(), &values, ramp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn the_force_is_the_sum_of_each_components_interpolated_tables_at_the_shifted_phase_with_the_slope_term()
     {
        // Three components, three nodes with tables linear in s (Hermite reproduces them).
        let c = WaveComponents {
            omega: vec![0.5, 0.8, 1.3],
            amplitude: vec![0.7, 1.1, 0.2],
            phase: vec![0.1, 2.0, -1.0],
        };
        let k: Vec<f64> = c.omega.iter().map(|w| w * w / 9.81).collect();
        let heights = [-6.0, 0.0, 3.0];
        let line = |a: f64, b: f64, s: f64| [a + b * s, b];
        let values: Vec<Vec<[f64; 6]>> = (0..3)
            .map(|n| {
                let (a, b) = (1e5 * (n + 1) as f64, 3e3 * n as f64);
                heights
                    .iter()
                    .map(|&s| {
                        let (g, g1) = (line(a, b, s), line(0.1 * a, -b, s));
                        let h = line(0.05 * a, 0.5 * b, s);
                        [g[0], g[1], g1[0], g1[1], h[0], h[1]]
                    })
                    .collect()
            })
            .collect();
        let beta = 0.4_f64;
        let ramp = Ramp { duration: 20.0 };
        let fk = PlaneFroudeKrylov::new(&c, &k, beta, &heights, &values, ramp).unwrap();
        for (t, x, q3) in [(5.0, 3.0, 0.2), (40.0, -7.9, -1.0), (63.0, 12.0, 2.5)] {
            let r = ramp.factor(t);
            let psi: Vec<f64> = (0..3)
                .map(|n| c.omega[n] * t + c.phase[n] - k[n] * x * beta.cos())
                .collect();
            let eta: f64 = r * (0..3).map(|n| c.amplitude[n] * psi[n].cos()).sum::<f64>();
            let s = eta - q3;
            // The surface slope along x on the displaced axis, by a central difference.
            let d = 1e-6;
            let eta_x = r
                * (0..3)
                    .map(|n| {
                        let at = |x: f64| {
                            let p = c.omega[n] * t + c.phase[n] - k[n] * x * beta.cos();
                            c.amplitude[n] * p.cos()
                        };
                        (at(x + d) - at(x - d)) / (2.0 * d)
                    })
                    .sum::<f64>();
            let (mut fz, mut fx) = (0.0, 0.0);
            for n in 0..3 {
                let (a, b) = (1e5 * (n + 1) as f64, 3e3 * n as f64);
                fz += r * c.amplitude[n] * (a + b * s) * psi[n].cos();
                fx -= r * beta.cos() * c.amplitude[n] * (0.1 * a - b * s) * psi[n].sin();
                fx += eta_x * r * c.amplitude[n] * (0.05 * a + 0.5 * b * s) * psi[n].cos();
            }
            for start in [0, 1, 7] {
                let mut hint = start;
                let f = fk.eval(t, x, q3, &mut hint);
                assert!((f.eta - eta).abs() < 1e-12, "t {t}");
                assert!(
                    (f.heave - fz).abs() < 1e-9 * 1e5,
                    "t {t}: {} vs {fz}",
                    f.heave
                );
                assert!(
                    (f.surge - fx).abs() < 1e-9 * 1e5,
                    "t {t}: {} vs {fx}",
                    f.surge
                );
                assert!((fk.elevation(t, x) - eta).abs() < 1e-12);
            }
        }
        // Out of the water (the surface below the keel): no force.
        let f = fk.eval(30.0, 0.0, 20.0, &mut 0);
        assert_eq!((f.heave, f.surge), (0.0, 0.0));
    }

    #[test]
    fn the_elevation_rate_is_the_derivative_along_the_surge_motion() {
        let c = WaveComponents {
            omega: vec![0.6, 1.1],
            amplitude: vec![1.0, 0.4],
            phase: vec![0.3, 1.7],
        };
        let k: Vec<f64> = c.omega.iter().map(|w| w * w / 9.81).collect();
        let values = vec![vec![[0.0; 6]; 2]; 2];
        let ramp = Ramp { duration: 20.0 };
        let fk = PlaneFroudeKrylov::new(&c, &k, 0.0, &[-1.0, 1.0], &values, ramp).unwrap();
        let (x0, v) = (2.0, 1.3);
        for t in [7.0, 31.0] {
            let d = 1e-6;
            let fd =
                (fk.elevation(t + d, x0 + v * d) - fk.elevation(t - d, x0 - v * d)) / (2.0 * d);
            let rate = fk.elevation_rate(t, x0, v);
            assert!((fd - rate).abs() < 1e-7, "t {t}: {fd} vs {rate}");
        }
    }
}
