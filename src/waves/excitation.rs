//! The excitation force τexc(t) [3.5] and the elevation η(t), precomputed once on a
//! uniform grid and evaluated by cubic Hermite interpolation in O(1).
//!
//! ```
//! use wecstudy::waves::{Ramp, WaveComponents, WaveExcitation};
//! # fn demo(hydro: &wecstudy::hydro::HydroData) -> wecstudy::Result<()> {
//! let c = WaveComponents { omega: vec![0.8], amplitude: vec![1.0], phase: vec![0.0] };
//! let exc = WaveExcitation::new(&c, hydro, 600.0, Ramp { duration: 20.0 })?;
//! let mut f = vec![0.0; exc.n_dofs()];
//! let eta = exc.eval(123.4, &mut f); // no allocation, no search
//! # let _ = eta; Ok(()) }
//! ```
//!
//! Convention: hydro's F̂ is for e^{+iωt}, so
//! τₖ(t) = r(t) Re Σₙ F̂ₖ(ωₙ) aₙ e^{i(ωₙ t + θₙ)} [3.5] and η(t) = r(t) Σₙ aₙ cos(ωₙ t + θₙ) [2.22],
//! r the [`Ramp`].
//!
//! Error bound: the grid stores the value and the derivative of each unramped signal;
//! cubic Hermite interpolation then errs by at most h⁴/384 · max|f⁗| ≤
//! (ω_max h)⁴/384 · Σₙ|cₙ| (cₙ = aₙ or |F̂ₖ(ωₙ)| aₙ). The grid itself is synthesised by
//! one inverse FFT per signal ([`super::synthesis`], O(M log M) for M ≈ 1.5 grid points,
//! whatever the number of components), exact to ≤ 10⁻⁹ Σₙ|cₙ|. The step is chosen as
//! h ≈ (384 · 10⁻⁶)^{1/4}/ω_max ≈ 0.140/ω_max so that the two together stay ≤ 10⁻⁶ · Σₙ|cₙ|
//! (in practice far less: most energy sits near ωp ≪ ω_max and the bound scales with ωₙ⁴)
//! (see [`WaveExcitation::relative_error_bound`]). Deterministic: the same for any thread
//! count.

use num_complex::Complex64;

use super::synthesis::{FFT_TOL, synthesise, synthesise_pairs};
use super::{Ramp, WaveComponents};
use crate::hydro::HydroData;
use crate::{Error, Result};

/// The relative error kept: (ω_max h)⁴/384 of the interpolation plus the synthesis's.
const REL_TOL: f64 = 1e-6;
/// What the synthesis error can add, in units of [`FFT_TOL`]: 1 + ω_max Δt/4 ≤ 1.05.
const HERMITE_MARGIN: f64 = 1.05;
/// Refuses grids larger than this many points (memory: 2(1+n_dofs) f64 each).
const MAX_POINTS: usize = 50_000_000;

/// The precomputation grid of a record of `t_end` seconds whose fastest component is `w_max`:
/// (Δt, points); an error when it would exceed the memory limit. A study checks its duration
/// against the data's highest frequency with it at load, before any cell.
pub fn grid(t_end: f64, w_max: f64) -> Result<(f64, usize)> {
    let dt = (384.0 * (REL_TOL - HERMITE_MARGIN * FFT_TOL)).powf(0.25) / w_max;
    let n_points = (t_end / dt).ceil() as usize + 3;
    if n_points > MAX_POINTS {
        return Err(Error::invalid(
            "t_end",
            format!(
                "{t_end} s at Δt = {dt:.2e} s (ω_max = {w_max:.2} rad/s) needs {n_points} grid points; too many (limit {MAX_POINTS})"
            ),
        ));
    }
    Ok((dt, n_points))
}

/// η(t) and τexc(t) per DOF of a [`HydroData`], ready for the integrator.
#[derive(Debug, Clone)]
pub struct WaveExcitation {
    n_dofs: usize,
    dt: f64,
    inv_dt: f64,
    n_points: usize,
    /// The last grid index as a float, n_points − 1 (where `locate` clamps).
    x_max: f64,
    t_end: f64,
    ramp: Ramp,
    /// Per grid point j: [η, η', τ₀, τ₀', …] (unramped), stride 2(1 + n_dofs).
    data: Vec<f64>,
    rel_bound: f64,
    /// The nonlinear Froude–Krylov heave signals, when built with a hull (see
    /// [`WaveExcitation::with_froude_krylov`]).
    froude_krylov: Option<FkSignals>,
    /// The same components' field in space, for the panel evaluation of nonlinear hydrostatics.
    incident: Option<std::sync::Arc<super::field::IncidentWave>>,
    /// Where τexc leaves out the linear Froude–Krylov heave force (a record for nonlinear
    /// hydrostatics): that force on the mean wetted surface, per grid point [F, F']
    /// (unramped), and the heave DOF ([`WaveExcitation::linear_heave_excitation`]).
    linear_fk: Option<(usize, Vec<f64>)>,
    /// With surge and a surge table: the Froude–Krylov force summed per component at run
    /// time, in place of the node signals (see [`WaveExcitation::plane_froude_krylov`]).
    plane: Option<super::fk_surge::PlaneFroudeKrylov>,
}

/// A hull's Froude–Krylov heave transfer per frequency and surface height (implemented by
/// `geometry::froude_krylov::HullTransfer`): what [`WaveExcitation::with_froude_krylov`] turns
/// into time signals. Heights s are of the free surface on the hull, in the body frame.
pub trait FroudeKrylovTransfer {
    /// The node heights s_m, m, ascending (a height repeated where the force jumps or kinks:
    /// the first of a pair is the limit from below).
    fn heights(&self) -> &[f64];
    /// The force per metre of amplitude at every node and its derivative in s,
    /// [F(s₀), F′(s₀), F(s₁), …] (N/m, N/m²), into `out` (length 2 × nodes).
    fn node_values(&self, omega: f64, out: &mut [f64]);
    /// The linear FK heave force per metre of amplitude on the mean wetted surface, N/m
    /// (real: in phase with the elevation on the axis).
    fn linear_heave(&self, omega: f64) -> f64;
    /// Whether the surge force is tabulated too ([`FroudeKrylovTransfer::surge_node_values`]):
    /// a record of a device with surge is then built for the surge + heave evaluation
    /// ([`super::fk_surge`]).
    fn has_surge(&self) -> bool {
        false
    }
    /// The surge force and the slope term per metre of amplitude, waves along x, at every
    /// node with their s-derivatives, [ρ g G₁, ρ g G₁′, ρ g H, ρ g H′ at s₀, …] (docs/
    /// nonlinear-hydrostatics.md [NL-5], [NL-7], [NL-11]), into `out` (4 × nodes); left as it is.
    fn surge_node_values(&self, _omega: f64, _out: &mut [f64]) {}
    /// ρ g G₁(ω, 0), N/m: the linear FK surge force on the mean wetted surface is i cos β
    /// times it per metre of amplitude [NL-6] (0 without a surge table).
    fn linear_surge(&self, _omega: f64) -> f64 {
        0.0
    }
}

/// Per node height s_m of a [`FroudeKrylovTransfer`], the time signals ρ g Σₙ aₙ G(ωₙ, s_m) cos ψₙ(t)
/// and the same with dG/ds (unramped), on the excitation's grid.
#[derive(Debug, Clone)]
struct FkSignals {
    /// The node heights, m, and their bucket table.
    heights: HeightIndex,
    /// Node-major: per node m, per grid point j, [G, G', Gs, Gs'] (' = d/dt) at
    /// 4 (m n_points + j), so that a run, whose surface height moves slowly, reads each node's
    /// signals in time order. Stored in f32, which halves the memory a run streams through:
    /// each value is rounded by ≤ 2⁻²⁴ of itself, so the force errs by ≤ 6·10⁻⁸ of ρ g Σₙ aₙ
    /// max|G(ωₙ, ·)| more, a sixteenth of the record's 10⁻⁶ interpolation bound and far below
    /// the (k L)⁴/384 of the interpolation in s (geometry::froude_krylov).
    data: Vec<f32>,
    n_points: usize,
    /// The DOF whose excitation is the diffraction part only.
    heave: usize,
}

impl WaveExcitation {
    /// Precomputes η and τexc on [0, t_end] (plus two steps) for every DOF of `hydro`.
    /// Errors: no components, t_end not > 0, a component outside the BEM frequency range.
    pub fn new(
        components: &WaveComponents,
        hydro: &HydroData,
        t_end: f64,
        ramp: Ramp,
    ) -> Result<WaveExcitation> {
        WaveExcitation::build(components, hydro, t_end, ramp, None)
    }

    /// As [`WaveExcitation::new`] for a hull whose heave hydrostatics and Froude–Krylov force
    /// are computed on its instantaneous wetted surface: heave's τexc is then the diffraction
    /// force alone, F̂exc − ρ g G(ω, 0) (the BEM excitation less the linear FK force on the
    /// mean wetted surface, from the same geometry), and the nonlinear FK force of the record
    /// is available through [`WaveExcitation::froude_krylov`].
    pub fn with_froude_krylov(
        components: &WaveComponents,
        hydro: &HydroData,
        transfer: &dyn FroudeKrylovTransfer,
        t_end: f64,
        ramp: Ramp,
    ) -> Result<WaveExcitation> {
        WaveExcitation::build(components, hydro, t_end, ramp, Some(transfer))
    }

    fn build(
        components: &WaveComponents,
        hydro: &HydroData,
        t_end: f64,
        ramp: Ramp,
        transfer: Option<&dyn FroudeKrylovTransfer>,
    ) -> Result<WaveExcitation> {
        components.validate()?;
        ramp.validate()?;
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(Error::invalid(
                "t_end",
                format!("must be a finite time > 0 s, got {t_end}"),
            ));
        }
        let nd = hydro.n_dofs();
        if nd == 0 {
            return Err(Error::file(&hydro.source, "no degrees of freedom"));
        }
        let heave = match transfer {
            Some(_) => Some(hydro.require_dof(crate::hydro::Dof::Heave)?),
            None => None,
        };
        // Surge with a surge table: the surge + heave evaluation (fk_surge), whose τexc in
        // surge is the diffraction force too, F̂exc,1 − i cos β ρ g G₁(ω, 0) [NL-6].
        let surge = match transfer {
            Some(t) if t.has_surge() => hydro.dof_index(crate::hydro::Dof::Surge),
            _ => None,
        };
        let cos_beta = hydro.heading_deg.to_radians().cos();
        let n_c = components.len();
        let stride = 2 * (1 + nd);
        // cₙ per signal: η then each DOF, [3.5].
        let mut coef = Vec::with_capacity(n_c * (1 + nd));
        let mut fk_coef = Vec::with_capacity(if transfer.is_some() { n_c } else { 0 });
        for n in 0..n_c {
            let (w, a, th) = (
                components.omega[n],
                components.amplitude[n],
                components.phase[n],
            );
            let fexc = hydro.excitation_at(w).map_err(|e| {
                Error::invalid(
                    "omega",
                    format!("wave component {} (ω = {w:.4} rad/s): {e}", n + 1),
                )
            })?;
            let c = Complex64::from_polar(a, th);
            coef.push(c);
            for k in 0..nd {
                let fk_linear = match (transfer, heave) {
                    (Some(t), Some(h)) if h == k => t.linear_heave(w),
                    _ => 0.0,
                };
                let fk_linear = match (transfer, surge) {
                    (Some(t), Some(x)) if x == k => {
                        Complex64::new(0.0, cos_beta * t.linear_surge(w))
                    }
                    _ => Complex64::from(fk_linear),
                };
                coef.push((fexc[k] - fk_linear) * c);
                if heave == Some(k) {
                    fk_coef.push(fk_linear.re * c);
                }
            }
        }
        let w_max = components.omega.iter().cloned().fold(0.0, f64::max);
        let (dt, n_points) = grid(t_end, w_max)?;
        let mut data = vec![0.0; n_points * stride];
        let eps = synthesise(&components.omega, &coef, 1 + nd, dt, n_points, &mut data);
        // Grid values err by ≤ ε Σ|cₙ| and derivatives by ≤ ε ω_max Σ|cₙ|; the Hermite weights
        // carry them with |h00| + |h01| = 1 and (|h10| + |h11|)/Δt ≤ 1/4.
        let rel_bound = (w_max * dt).powi(4) / 384.0 + eps * (1.0 + 0.25 * w_max * dt);
        let (froude_krylov, plane) = match (transfer, heave, surge) {
            (Some(t), Some(_), Some(_)) => (
                None,
                Some(super::fk_surge::plane_tables(components, t, hydro, ramp)?),
            ),
            (Some(t), Some(h), None) => (Some(fk_signals(components, t, h, dt, n_points)?), None),
            _ => (None, None),
        };
        let linear_fk = heave.map(|h| (h, heave_signal(&components.omega, &fk_coef, dt, n_points)));
        Ok(WaveExcitation {
            n_dofs: nd,
            dt,
            inv_dt: 1.0 / dt,
            n_points,
            x_max: (n_points - 1) as f64,
            t_end,
            ramp,
            data,
            rel_bound,
            froude_krylov,
            incident: None,
            linear_fk,
            plane,
        })
    }

    /// The record built on diffraction data `used` (the panel evaluation's, whose excitation
    /// is the diffraction force alone) with the linear Froude–Krylov heave force that τexc
    /// leaves out, F̂exc − F̂exc,used on heave from the full data `reference`, attached for
    /// [`WaveExcitation::linear_heave_excitation`]. Errors: as [`WaveExcitation::new`], or no
    /// heave in `reference`.
    pub fn with_linear_reference(
        mut self,
        components: &WaveComponents,
        reference: &HydroData,
        used: &HydroData,
    ) -> Result<WaveExcitation> {
        let h = reference.require_dof(crate::hydro::Dof::Heave)?;
        let hu = used.require_dof(crate::hydro::Dof::Heave)?;
        let mut coef = Vec::with_capacity(components.len());
        for n in 0..components.len() {
            let w = components.omega[n];
            let (full, diff) = (reference.excitation_at(w)?, used.excitation_at(w)?);
            let c = Complex64::from_polar(components.amplitude[n], components.phase[n]);
            coef.push((full[h] - diff[hu]) * c);
        }
        self.linear_fk = Some((
            hu,
            heave_signal(&components.omega, &coef, self.dt, self.n_points),
        ));
        Ok(self)
    }

    /// The heave excitation force the device's linear model sees, N (ramped): τexc's heave
    /// signal, plus, in a record for nonlinear hydrostatics (whose heave τexc is diffraction
    /// alone), the linear Froude–Krylov force on the mean wetted surface it leaves out — the
    /// BEM data's whole F̂exc,3 [3.5]. What the planner of predictive latching and of the
    /// bound, which predicts with the linear model, forecasts. `heave`: the DOF to read where
    /// the record has no such split.
    pub fn linear_heave_excitation(&self, t: f64, heave: usize) -> f64 {
        let (i, h) = self.locate(t);
        let r = self.ramp.factor(t);
        let (a, b) = self.rows(i);
        let (k, extra) = match &self.linear_fk {
            Some((k, d)) => {
                let (c, e) = (&d[2 * i..2 * i + 2], &d[2 * i + 2..2 * i + 4]);
                (*k, h[0] * c[0] + h[1] * c[1] + h[2] * e[0] + h[3] * e[1])
            }
            None => (heave, 0.0),
        };
        let (a, b) = (&a[2 + 2 * k..4 + 2 * k], &b[2 + 2 * k..4 + 2 * k]);
        r * (h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1] + extra)
    }

    /// The record with `wave`, the incident field of the same components, attached (the
    /// panel evaluation's pressure, [`WaveExcitation::incident_wave`]).
    pub fn with_incident_wave(mut self, wave: super::field::IncidentWave) -> WaveExcitation {
        self.incident = Some(std::sync::Arc::new(wave));
        self
    }

    /// The incident field attached by [`WaveExcitation::with_incident_wave`].
    pub fn incident_wave(&self) -> Option<&super::field::IncidentWave> {
        self.incident.as_deref()
    }

    /// Whether the record carries the nonlinear Froude–Krylov force of a hull (heave's node
    /// signals or the surge + heave per-component tables).
    pub fn has_froude_krylov(&self) -> bool {
        self.froude_krylov.is_some() || self.plane.is_some()
    }

    /// The surge + heave Froude–Krylov force of a record built with a surge table for a
    /// device with surge ([`super::fk_surge`]); the record's surge and heave τexc are then the
    /// diffraction forces alone.
    pub fn plane_froude_krylov(&self) -> Option<&super::fk_surge::PlaneFroudeKrylov> {
        self.plane.as_ref()
    }

    /// The incident wave's pressure force on the hull's wetted surface up to the local free
    /// surface at body height `s` = η − q₃ (ramped), N: ρ g Σₙ aₙ G(ωₙ, s) cos ψₙ(t), by cubic
    /// Hermite interpolation in t and in s between the transfer's node heights (held beyond
    /// the last node, 0 below the keel or without a hull). Allocation-free, O(1).
    #[inline]
    pub fn froude_krylov(&self, t: f64, s: f64) -> f64 {
        let (i, h) = self.locate(t);
        self.ramp.factor(t) * self.fk_unramped(i, &h, s, &mut 0)
    }

    /// [`WaveExcitation::eval`] and [`WaveExcitation::froude_krylov`] at s = η − `q3` in one
    /// pass (one grid search and one ramp factor for both): fills `force`, returns (η, F_FK).
    /// What a nonlinear right-hand side calls, the same to the bit as the two calls.
    /// `hint` is the caller's node interval of its last call (any value at the start): the
    /// surface height moves slowly along the hull, so that interval is almost always the one
    /// again, and a predicted branch on it lets the processor fetch the node signals before
    /// the surface height is known (the result does not depend on the hint).
    #[inline(always)]
    pub fn eval_with_froude_krylov(
        &self,
        t: f64,
        q3: f64,
        force: &mut [f64],
        hint: &mut usize,
    ) -> (f64, f64) {
        let (i, h) = self.locate(t);
        let r = self.ramp.factor(t);
        let (a, b) = self.rows(i);
        self.fill_force(r, &h, a, b, force);
        let eta = r * (h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1]);
        (eta, r * self.fk_unramped(i, &h, eta - q3, hint))
    }

    /// The unramped FK force at grid interval `i` with Hermite weights `h`, surface height
    /// `s`, starting from node interval `hint` (updated).
    #[inline(always)]
    fn fk_unramped(&self, i: usize, h: &[f64; 4], s: f64, hint: &mut usize) -> f64 {
        let Some(fk) = &self.froude_krylov else {
            return 0.0;
        };
        let Some((m, u, len)) = fk.heights.locate_from(s, hint) else {
            return 0.0;
        };
        let at = |node: usize| {
            let o = 4 * (node * fk.n_points + i);
            let r: [f32; 8] = fk.data[o..o + 8].try_into().unwrap_or([0.0; 8]);
            let r = r.map(f64::from);
            (
                h[0] * r[0] + h[1] * r[1] + h[2] * r[4] + h[3] * r[5],
                h[0] * r[2] + h[1] * r[3] + h[2] * r[6] + h[3] * r[7],
            )
        };
        let ((g0, d0), (g1, d1)) = (at(m), at(m + 1));
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * g0
            + (u3 - 2.0 * u2 + u) * len * d0
            + (-2.0 * u3 + 3.0 * u2) * g1
            + (u3 - u2) * len * d1
    }

    /// The DOF whose excitation holds diffraction only (heave), when built with a hull.
    pub fn froude_krylov_dof(&self) -> Option<usize> {
        self.froude_krylov.as_ref().map(|f| f.heave)
    }

    /// Number of DOFs (that of the `hydro` it was built with).
    pub fn n_dofs(&self) -> usize {
        self.n_dofs
    }
    /// Number of grid points (t = 0, Δt, …, ≥ t_end + 2Δt).
    pub fn n_points(&self) -> usize {
        self.n_points
    }
    /// The grid step Δt, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The end of the simulated time it was built for, s.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// The ramp applied.
    pub fn ramp(&self) -> Ramp {
        self.ramp
    }
    /// (ω_max Δt)⁴/384: the interpolation error bound relative to Σₙ|cₙ| (≤ 10⁻⁶).
    pub fn relative_error_bound(&self) -> f64 {
        self.rel_bound
    }

    /// Grid position x = t/Δt clamped to [0, n_points − 1], its interval i (≤ n_points − 2)
    /// and the fraction s = x − i. The integer conversions go through i64: x is in range, and
    /// a signed conversion is one instruction where an unsigned one is several.
    #[inline(always)]
    fn position(&self, t: f64) -> (f64, usize, f64) {
        let x = (t.max(0.0) * self.inv_dt).min(self.x_max);
        let i = ((x as i64) as usize).min(self.n_points - 2);
        (x, i, x - i as i64 as f64)
    }

    /// Grid index and Hermite basis weights (h00, h10·Δt, h01, h11·Δt) at `t`.
    /// t < 0 is taken as 0 and t beyond the grid (t_end + 2Δt) as its last point:
    /// the value there is held, not extrapolated.
    #[inline(always)]
    fn locate(&self, t: f64) -> (usize, [f64; 4]) {
        let (_, i, s) = self.position(t);
        (i, self.weights(s))
    }

    /// The Hermite basis (h00, h10·Δt, h01, h11·Δt) at fraction `s` of an interval.
    #[inline(always)]
    fn weights(&self, s: f64) -> [f64; 4] {
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = (s3 - 2.0 * s2 + s) * self.dt;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = (s3 - s2) * self.dt;
        [h00, h10, h01, h11]
    }

    /// The rows of grid points i and i + 1.
    #[inline(always)]
    fn rows(&self, i: usize) -> (&[f64], &[f64]) {
        let stride = 2 * (1 + self.n_dofs);
        let ab = &self.data[i * stride..(i + 2) * stride];
        ab.split_at(stride)
    }

    /// Fills `force[k]` with τexc,k(t) (N or N·m, k-th DOF of `hydro`) and returns η(t) (m).
    /// Allocation-free and O(n_dofs), independent of the number of components.
    /// `force` should hold [`WaveExcitation::n_dofs`] values: a shorter slice gets only its
    /// first entries, extra entries are left untouched.
    #[inline(always)]
    pub fn eval(&self, t: f64, force: &mut [f64]) -> f64 {
        let (i, h) = self.locate(t);
        let r = self.ramp.factor(t);
        let (a, b) = self.rows(i);
        self.fill_force(r, &h, a, b, force);
        r * (h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1])
    }

    #[inline(always)]
    fn fill_force(&self, r: f64, h: &[f64; 4], a: &[f64], b: &[f64], force: &mut [f64]) {
        let (a, b) = (&a[2..], &b[2..]);
        for ((f, a), b) in force
            .iter_mut()
            .take(self.n_dofs)
            .zip(a.chunks_exact(2))
            .zip(b.chunks_exact(2))
        {
            *f = r * (h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1]);
        }
    }

    /// dη/dt, m/s: the exact derivative of the interpolant [`WaveExcitation::elevation`]
    /// evaluates (ramp included), so the two are consistent to round-off — what event
    /// location needs to find where η turns.
    #[inline(always)]
    pub fn elevation_rate(&self, t: f64) -> f64 {
        let (x, i, s) = self.position(t);
        let s2 = s * s;
        // d/dt of the Hermite basis (h00, h10·Δt, h01, h11·Δt).
        let d00 = (6.0 * s2 - 6.0 * s) * self.inv_dt;
        let d10 = 3.0 * s2 - 4.0 * s + 1.0;
        let d01 = (-6.0 * s2 + 6.0 * s) * self.inv_dt;
        let d11 = 3.0 * s2 - 2.0 * s;
        let (a, b) = self.rows(i);
        let h = self.weights(s);
        let unramped = h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1];
        let slope = d00 * a[0] + d10 * a[1] + d01 * b[0] + d11 * b[1];
        let slope = if t < 0.0 || x >= self.x_max {
            0.0
        } else {
            slope
        };
        self.ramp.factor(t) * slope + self.ramp.rate(t) * unramped
    }

    /// η(t), m (ramped), as [`WaveExcitation::eval`] returns it.
    #[inline(always)]
    pub fn elevation(&self, t: f64) -> f64 {
        let (i, h) = self.locate(t);
        let (a, b) = self.rows(i);
        self.ramp.factor(t) * (h[0] * a[0] + h[1] * a[1] + h[2] * b[0] + h[3] * b[1])
    }
}

/// Position of height `s` among ascending node `heights`: the interval [m, m + 1] with
/// `heights[m] ≤ s < heights[m + 1]` and the two distinct, or `None` below the first node;
/// at or above the last, the last interval with u clamped to 1. Returns (m, u, length).
#[inline]
pub fn locate_height(heights: &[f64], s: f64) -> Option<(usize, f64, f64)> {
    let n = heights.len();
    if s.is_nan() || s < heights[0] {
        return None;
    }
    let m = heights.partition_point(|&h| h <= s);
    // heights[m − 1] ≤ s < heights[m] (m = n: at or above the last node).
    let m = if m >= n { n - 2 } else { m - 1 };
    let len = heights[m + 1] - heights[m];
    let u = ((s - heights[m]) / len).min(1.0);
    Some((m, u, len))
}

/// Ascending node heights with a table of buckets of equal width over them, so that a run's
/// right-hand side places the surface height among the nodes in O(1) and without a
/// data-dependent branch: the same interval as [`locate_height`]'s bisection.
#[derive(Debug, Clone)]
struct HeightIndex {
    /// The node heights with −∞ before and +∞ after (so that a step never leaves the table).
    padded: Vec<f64>,
    /// The lowest node height and the inverse bucket width, 1/m.
    s0: f64,
    inv_width: f64,
    /// Per bucket b: how many nodes lie below its lower edge s0 + b/inv_width less a quarter
    /// of its width (the margin covers the rounding of the edge and of b).
    first: Vec<u32>,
    /// Whether every bucket with its margin holds at most one distinct height (then two
    /// steps, the second for a repeated height, always reach the count).
    two_steps: bool,
}

/// The most buckets a [`HeightIndex`] holds (a profile table with very close breakpoints
/// takes a few more steps per lookup instead).
const MAX_BUCKETS: usize = 4096;

impl HeightIndex {
    /// Buckets half the smallest distinct gap between `heights` wide (at most
    /// [`MAX_BUCKETS`]). `heights` ascending, at least two distinct, none repeated more than
    /// twice.
    fn new(heights: &[f64]) -> HeightIndex {
        let n = heights.len();
        let (s0, span) = (heights[0], heights[n - 1] - heights[0]);
        let gap = heights
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        let buckets = if span > 0.0 && gap.is_finite() {
            ((2.0 * span / gap).ceil() as usize).clamp(1, MAX_BUCKETS)
        } else {
            1
        };
        let width = span.max(f64::MIN_POSITIVE) / buckets as f64;
        let first = (0..=buckets)
            .map(|b| {
                let edge = s0 + b as f64 * width - 0.25 * width;
                heights.partition_point(|&h| h < edge) as u32
            })
            .collect();
        let triple = heights.windows(3).any(|w| w[0] == w[2]);
        let mut padded = Vec::with_capacity(n + 2);
        padded.push(f64::NEG_INFINITY);
        padded.extend_from_slice(heights);
        padded.push(f64::INFINITY);
        HeightIndex {
            padded,
            s0,
            inv_width: 1.0 / width,
            first,
            two_steps: 1.25 * width < gap && !triple,
        }
    }

    /// [`HeightIndex::locate`] of `s`, tried first in interval `hint` (set to the interval
    /// found): the same result to the bit whatever the hint. The check is a branch the
    /// processor predicts (a run's surface height stays in one interval for many calls), so
    /// the node signals' loads need not wait for `s`; a miss costs the bucket search.
    #[inline(always)]
    fn locate_from(&self, s: f64, hint: &mut usize) -> Option<(usize, f64, f64)> {
        let p = &self.padded;
        let m = *hint;
        // Node k is p[k + 1]; interval m is [node m, node m + 1), of positive length when
        // s lies in it. The last interval also holds s at or above the last node, which the
        // search below clamps: not taken here.
        if m + 3 < p.len() {
            let (lo, hi) = (p[m + 1], p[m + 2]);
            if lo <= s && s < hi {
                let len = hi - lo;
                return Some((m, ((s - lo) / len).min(1.0), len));
            }
        }
        let r = self.locate(s);
        if let Some((m, _, _)) = r {
            *hint = m;
        }
        r
    }

    /// [`locate_height`] of `s`, to the bit. From the bucket's count c (≤ the number of nodes
    /// at or below s), each step adds 1 while the next node is at or below s.
    #[inline(always)]
    fn locate(&self, s: f64) -> Option<(usize, f64, f64)> {
        let p = &self.padded;
        let n = p.len() - 2;
        if s.is_nan() || s < p[1] {
            return None;
        }
        // +∞ is placed as the largest finite height (the sentinel after the last node stays
        // above it); u below still takes s itself.
        let sc = s.min(f64::MAX);
        let b = (((sc - self.s0) * self.inv_width) as i64 as usize).min(self.first.len() - 1);
        // c counts the nodes at or below s; node k is p[k + 1].
        let mut c = self.first[b] as usize;
        c += usize::from(p[c + 1] <= sc);
        c += usize::from(p[c + 1] <= sc);
        if !self.two_steps {
            while p[c + 1] <= sc {
                c += 1;
            }
        }
        // Node c − 1 ≤ s < node c (c = n: at or above the last node).
        let m = if c >= n { n - 2 } else { c - 1 };
        let (lo, hi) = (p[m + 1], p[m + 2]);
        let len = hi - lo;
        let u = ((s - lo) / len).min(1.0);
        Some((m, u, len))
    }
}

/// One signal Σₙ cₙ e^{iωₙ t} and its derivative on the grid, [F, F'] per point [3.5].
fn heave_signal(omega: &[f64], coef: &[Complex64], dt: f64, n_points: usize) -> Vec<f64> {
    let mut data = vec![0.0; 2 * n_points];
    synthesise(omega, coef, 1, dt, n_points, &mut data);
    data
}

/// The FK node signals of `components` on the grid (Δt `dt`, `n_points`).
fn fk_signals(
    components: &WaveComponents,
    transfer: &dyn FroudeKrylovTransfer,
    heave: usize,
    dt: f64,
    n_points: usize,
) -> Result<FkSignals> {
    let heights = transfer.heights().to_vec();
    let n_sig = 2 * heights.len();
    if n_points.saturating_mul(2 * n_sig) > 4 * MAX_POINTS {
        return Err(Error::invalid(
            "t_end",
            format!("{n_points} grid points × {n_sig} Froude–Krylov signals: too many"),
        ));
    }
    let mut row = vec![0.0; n_sig];
    let mut coef = Vec::with_capacity(components.len() * n_sig);
    for n in 0..components.len() {
        transfer.node_values(components.omega[n], &mut row);
        let c = Complex64::from_polar(components.amplitude[n], components.phase[n]);
        coef.extend(row.iter().map(|g| c * *g));
    }
    // Node m's two signals (G and dG/ds) are a pair: the synthesis writes them node-major.
    let mut data = vec![0.0f32; n_points * 2 * n_sig];
    // Rounding to the nearest f32 (FkSignals::data).
    synthesise_pairs(
        &components.omega,
        &coef,
        n_sig,
        dt,
        n_points,
        &mut data,
        |x| x as f32,
    );
    Ok(FkSignals {
        heights: HeightIndex::new(&heights),
        data,
        n_points,
        heave,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bucket_table_places_every_height_in_the_bisection_s_interval() {
        // The built-in hull's nodes (a corner and the top repeated) and an uneven table.
        let builtin = vec![
            -6.0,
            -14.0 / 3.0,
            -10.0 / 3.0,
            -2.0,
            -2.0,
            -1.0,
            0.0,
            1.5,
            3.0,
            3.0,
            4.5,
            6.5,
            10.0,
            16.0,
            28.0,
        ];
        let uneven = vec![-3.0, -2.999, -1.0, 0.0, 0.0, 0.3, 7.0];
        for h in [builtin, uneven] {
            let index = HeightIndex::new(&h);
            let (lo, hi) = (h[0] - 2.0, h[h.len() - 1] + 2.0);
            let mut probes: Vec<f64> = (0..=20_000)
                .map(|i| lo + (hi - lo) * i as f64 / 20_000.0)
                .collect();
            // The nodes themselves and their neighbours in f64.
            for &z in &h {
                probes.extend([z, z.next_down(), z.next_up()]);
            }
            probes.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
            let bits =
                |r: Option<(usize, f64, f64)>| r.map(|x| (x.0, x.1.to_bits(), x.2.to_bits()));
            for s in probes {
                let (a, b) = (index.locate(s), locate_height(&h, s));
                assert_eq!(bits(a), bits(b), "s {s}");
                // From any hint (every interval, the repeated heights' empty ones, and past
                // the end), the same interval and weights; the hint ends on it.
                for start in 0..h.len() + 2 {
                    let mut hint = start;
                    let c = index.locate_from(s, &mut hint);
                    assert_eq!(bits(c), bits(b), "s {s}, hint {start}");
                    if let Some((m, _, _)) = b {
                        assert_eq!(hint, m, "s {s}, hint {start}");
                    }
                }
            }
        }
    }
}
