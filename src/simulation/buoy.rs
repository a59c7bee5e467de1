//! The buoy's dynamics without its PTO: everything in
//! (m I + A∞) q̈ = τexc + τhyst + µrad + τdrag + τpto [2.48, 3.7] except τpto, which
//! the PTO's hybrid system supplies. One [`Buoy`] serves every PTO kind.
//!
//! # State layout
//! A buoy owns the first [`Buoy::dim`] = 2n + n_r components of a system's state
//! (n modelled DOFs in the model's DOF order, n_r radiation states):
//!
//! | range | holds |
//! | --- | --- |
//! | `0 .. n` | q, displacements (m, rad) |
//! | `n .. 2n` | q̇, velocities |
//! | `2n .. 2n + n_r` | z, the radiation states [2.40] |
//!
//! A PTO's system appends its own states after these, then its energy
//! accumulators (see [`super::ideal`]).
//!
//! While heave is *held* (a hard latch) the equations are those of the constraint
//! q̇₃ = 0, q̈₃ = 0: heave's row and column leave the inertia, the other DOFs move
//! under M_ff q̈_f = τ_f, the radiation states keep evolving, and the constraint force
//! λ = M₃f q̈_f − τ₃ holds heave (it does no work since q̇₃ = 0).
//!
//! ```
//! use std::sync::Arc;
//! use nalgebra::DMatrix;
//! use wecstudy::body::Body;
//! use wecstudy::hydro::Dof;
//! use wecstudy::simulation::{Calm, buoy::{Buoy, RadiationForce}};
//! /// No radiation memory (A∞ only), for the example.
//! struct NoMemory;
//! impl RadiationForce for NoMemory {
//!     fn n_states(&self) -> usize { 0 }
//!     fn derivatives(&self, _z: &[f64], _v: &[f64], _dz: &mut [f64]) {}
//!     fn force(&self, _z: &[f64], _v: &[f64], f: &mut [f64]) { f.fill(0.0) }
//! }
//! # fn main() -> wecstudy::Result<()> {
//! let one = |x| DMatrix::from_element(1, 1, x);
//! let body = Body::from_parts(vec![Dof::Heave], one(25e3), one(60e3), one(5e5), vec![0.0], 4.0, 5.0)?;
//! let mut buoy = Buoy::new(body, Arc::new(NoMemory), Arc::new(Calm))?;
//! let (y, mut dy) = ([0.1, 0.0], [0.0; 2]);
//! let rates = buoy.rhs(0.0, &y, &mut dy, &[0.0], false);  // no PTO force
//! assert!((dy[1] + 5e5 * 0.1 / 85e3).abs() < 1e-12);     // q̈ = −C q / (m + A∞)
//! assert_eq!(rates.p_exc, 0.0);
//! # Ok(()) }
//! ```

// Index loops over parallel per-DOF slices read more clearly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use nalgebra::DMatrix;

use crate::body::Body;
use crate::radiation::Convolution;
use crate::{Error, Result};

/// The radiation memory µrad as a linear system with n_r internal states (a fitted
/// state-space model [2.40–2.41]); `&self` methods, allocation-free.
pub trait RadiationForce: Send + Sync {
    /// Number of internal states n_r.
    fn n_states(&self) -> usize;
    /// ż = Ã z + B̃ q̇ into `dz`.
    fn derivatives(&self, z: &[f64], qdot: &[f64], dz: &mut [f64]);
    /// µrad,k = −(C̃ z + D̃ q̇)_k per DOF into `f` (overwrites).
    fn force(&self, z: &[f64], qdot: &[f64], f: &mut [f64]);
}

/// The incident wave at the body: excitation force per DOF and elevation at x = 0.
pub trait Excitation: Send + Sync {
    /// Fills τexc,k(t) (N or N·m) and returns η(t) (m).
    fn eval(&self, t: f64, force: &mut [f64]) -> f64;
    /// η(t) at the body, m.
    fn elevation(&self, t: f64) -> f64;
    /// dη/dt at the body, m/s (consistent with [`Excitation::elevation`]).
    fn elevation_rate(&self, t: f64) -> f64;
}

/// The forces on the buoy at one instant (each slice per DOF, N or N·m).
#[derive(Debug, Clone, Default)]
pub struct ForceParts {
    /// τexc.
    pub excitation: Vec<f64>,
    /// τhyst = −C q.
    pub hydrostatic: Vec<f64>,
    /// µrad.
    pub radiation: Vec<f64>,
    /// τdrag.
    pub drag: Vec<f64>,
    /// Forces from outside the buoy (the PTO), as given to [`Buoy::rhs`].
    pub external: Vec<f64>,
}

/// What [`Buoy::rhs`] found beside the derivatives: the elevation, the powers of the
/// hydrodynamic forces (for energy accumulators) and the constraint force.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BuoyRates {
    /// η(t), m.
    pub eta: f64,
    /// τexc · q̇, W (work done on the buoy by the incident wave).
    pub p_exc: f64,
    /// −µrad · q̇, W (power into radiation: radiated plus stored in the radiation states).
    pub p_rad: f64,
    /// −τdrag · q̇ ≥ 0, W.
    pub p_drag: f64,
    /// The force holding heave while held, N (0 when free).
    pub constraint: f64,
}

/// Direct convolution as the radiation memory: µrad(t) = −∫ K(t − s) q̇(s) ds [2.37] over
/// velocities sampled every `dt` at located grid events (see [`Buoy::convolution_dt`]); between
/// samples µ is extrapolated linearly from the last two (error O(dt² µ̈)).
#[derive(Debug, Clone)]
pub struct ConvolutionMemory {
    conv: Convolution,
    t_k: f64,
    mu_k: Vec<f64>,
    slope: Vec<f64>,
    scratch: Vec<f64>,
}

impl ConvolutionMemory {
    /// A memory from a sampled kernel engine (its `dt` is the sampling interval).
    pub fn new(conv: Convolution, n_dofs: usize) -> ConvolutionMemory {
        let z = vec![0.0; n_dofs];
        ConvolutionMemory {
            conv,
            t_k: 0.0,
            mu_k: z.clone(),
            slope: z.clone(),
            scratch: z,
        }
    }
}

enum Memory {
    StateSpace(Arc<dyn RadiationForce>),
    Convolution(Box<ConvolutionMemory>),
}

/// The buoy: body, radiation and excitation, with work space for an allocation-free
/// right-hand side.
pub struct Buoy {
    body: Body,
    radiation: Memory,
    excitation: Arc<dyn Excitation>,
    n: usize,
    nr: usize,
    /// (M + A∞)⁻¹, row-major n×n.
    inv_free: Vec<f64>,
    /// M_ff⁻¹ over the DOFs other than heave, row-major (n−1)×(n−1).
    inv_held: Vec<f64>,
    /// The DOFs other than heave, in order.
    others: Vec<usize>,
    parts: ForceParts,
    total: Vec<f64>,
}

impl std::fmt::Debug for Buoy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Buoy")
            .field("dofs", &self.body.dofs)
            .field("radiation_states", &self.nr)
            .finish()
    }
}

impl Buoy {
    /// A buoy from its body, radiation model (one input and output per DOF) and excitation.
    pub fn new(
        body: Body,
        radiation: Arc<dyn RadiationForce>,
        excitation: Arc<dyn Excitation>,
    ) -> Result<Buoy> {
        let nr = radiation.n_states();
        Buoy::with_memory(body, Memory::StateSpace(radiation), nr, excitation)
    }

    /// A buoy whose radiation force is the direct convolution `memory` (no radiation states).
    pub fn with_convolution(
        body: Body,
        memory: ConvolutionMemory,
        excitation: Arc<dyn Excitation>,
    ) -> Result<Buoy> {
        Buoy::with_memory(body, Memory::Convolution(Box::new(memory)), 0, excitation)
    }

    fn with_memory(
        body: Body,
        radiation: Memory,
        nr: usize,
        excitation: Arc<dyn Excitation>,
    ) -> Result<Buoy> {
        let n = body.n_dofs();
        let inv = body
            .inertia
            .clone()
            .try_inverse()
            .ok_or_else(|| Error::numerical("M + A∞ is singular"))?;
        let inv_free: Vec<f64> = (0..n * n).map(|k| inv[(k / n, k % n)]).collect();
        let others: Vec<usize> = (0..n).filter(|&k| k != body.heave).collect();
        let m = others.len();
        let held = DMatrix::from_fn(m, m, |i, j| body.inertia[(others[i], others[j])]);
        let held_inv = if m == 0 {
            held
        } else {
            held.try_inverse().ok_or_else(|| {
                Error::numerical("the inertia of the DOFs other than heave is singular")
            })?
        };
        let inv_held: Vec<f64> = (0..m * m).map(|k| held_inv[(k / m, k % m)]).collect();
        let z = vec![0.0; n];
        let parts = ForceParts {
            excitation: z.clone(),
            hydrostatic: z.clone(),
            radiation: z.clone(),
            drag: z.clone(),
            external: z.clone(),
        };
        Ok(Buoy {
            body,
            radiation,
            excitation,
            n,
            nr,
            inv_free,
            inv_held,
            others,
            parts,
            total: z,
        })
    }

    /// The body.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The excitation.
    pub fn excitation(&self) -> &Arc<dyn Excitation> {
        &self.excitation
    }

    /// Number of DOFs n.
    pub fn n_dofs(&self) -> usize {
        self.n
    }

    /// Number of radiation states n_r.
    pub fn n_radiation_states(&self) -> usize {
        self.nr
    }

    /// Components of the state the buoy owns: 2n + n_r.
    pub fn dim(&self) -> usize {
        2 * self.n + self.nr
    }

    /// Position of heave among the DOFs.
    pub fn heave(&self) -> usize {
        self.body.heave
    }

    /// The forces of the last [`Buoy::rhs`] or [`Buoy::forces`] call.
    pub fn parts(&self) -> &ForceParts {
        &self.parts
    }

    /// Evaluates every force at (t, y) into [`Buoy::parts`] (`ext` the PTO's, per DOF);
    /// returns η(t). `y` is the buoy's part of the state (length [`Buoy::dim`]).
    pub fn forces(&mut self, t: f64, y: &[f64], ext: &[f64]) -> f64 {
        let n = self.n;
        let (q, rest) = y.split_at(n);
        let (v, z) = rest.split_at(n);
        let eta = self.excitation.eval(t, &mut self.parts.excitation);
        self.body.hydrostatic_force(q, &mut self.parts.hydrostatic);
        match &self.radiation {
            Memory::StateSpace(r) => r.force(&z[..self.nr], v, &mut self.parts.radiation),
            Memory::Convolution(c) => {
                let dt = t - c.t_k;
                for k in 0..n {
                    self.parts.radiation[k] = c.mu_k[k] + c.slope[k] * dt;
                }
            }
        }
        self.body.drag_force(v, &mut self.parts.drag);
        self.parts.external.copy_from_slice(&ext[..n]);
        eta
    }

    /// The buoy's derivatives at (t, y) into `dy` (both length [`Buoy::dim`]), with the
    /// external (PTO) forces `ext` per DOF and heave `held` or free. Allocation-free.
    pub fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64], ext: &[f64], held: bool) -> BuoyRates {
        let n = self.n;
        let eta = self.forces(t, y, ext);
        let v = &y[n..2 * n];
        let mut r = BuoyRates {
            eta,
            ..BuoyRates::default()
        };
        for k in 0..n {
            let p = &self.parts;
            self.total[k] =
                p.excitation[k] + p.hydrostatic[k] + p.radiation[k] + p.drag[k] + p.external[k];
            r.p_exc += p.excitation[k] * v[k];
            r.p_rad -= p.radiation[k] * v[k];
            r.p_drag -= p.drag[k] * v[k];
        }
        dy[..n].copy_from_slice(v);
        let acc = &mut dy[n..2 * n];
        if held {
            let h = self.body.heave;
            let m = self.others.len();
            acc[h] = 0.0;
            let mut lambda = -self.total[h];
            for (i, &oi) in self.others.iter().enumerate() {
                let mut s = 0.0;
                for (j, &oj) in self.others.iter().enumerate() {
                    s += self.inv_held[i * m + j] * self.total[oj];
                }
                acc[oi] = s;
            }
            for &oi in &self.others {
                lambda += self.body.inertia[(h, oi)] * acc[oi];
            }
            r.constraint = lambda;
        } else {
            for i in 0..n {
                let mut s = 0.0;
                for j in 0..n {
                    s += self.inv_free[i * n + j] * self.total[j];
                }
                acc[i] = s;
            }
        }
        if let Memory::StateSpace(rad) = &self.radiation {
            let (vv, dz) = (&y[n..2 * n], &mut dy[2 * n..2 * n + self.nr]);
            rad.derivatives(&y[2 * n..2 * n + self.nr], vv, dz);
        }
        r
    }

    /// The sampling interval of a convolution memory (`None` for a state-space model): the
    /// system must call [`Buoy::sample_velocity`] at t = 0 and at every multiple of it.
    pub fn convolution_dt(&self) -> Option<f64> {
        match &self.radiation {
            Memory::Convolution(c) => Some(c.conv.dt()),
            Memory::StateSpace(_) => None,
        }
    }

    /// Stores the velocity `v` at sample time `t` in a convolution memory and updates the
    /// force and its slope (no effect for a state-space model). Allocation-free.
    pub fn sample_velocity(&mut self, t: f64, v: &[f64]) {
        if let Memory::Convolution(c) = &mut self.radiation {
            let dt = c.conv.dt();
            let first = t <= 0.0;
            if first {
                c.conv.reset();
            }
            c.conv.push(v);
            let ConvolutionMemory {
                conv,
                scratch,
                mu_k,
                slope,
                t_k,
            } = &mut **c;
            conv.force(scratch);
            for k in 0..mu_k.len() {
                slope[k] = if first {
                    0.0
                } else {
                    (scratch[k] - mu_k[k]) / dt
                };
                mu_k[k] = scratch[k];
            }
            *t_k = t;
        }
    }

    /// Kinetic (½ q̇ᵀ(M + A∞)q̇) plus hydrostatic (½ qᵀCq) energy of the buoy part `y`, J.
    pub fn mechanical_energy(&self, y: &[f64]) -> f64 {
        let n = self.n;
        self.body.kinetic_energy(&y[n..2 * n]) + self.body.potential_energy(&y[..n])
    }
}
