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

use std::any::Any;
use std::sync::Arc;

use nalgebra::DMatrix;

use crate::body::Body;
use crate::radiation::{Convolution, RadiationModel};
use crate::waves::WaveExcitation;
use crate::{Error, Result};

/// The radiation memory µrad as a linear system with n_r internal states (a fitted
/// state-space model [2.40–2.41]); `&self` methods, allocation-free.
///
/// A [`RadiationModel`] given to [`Buoy::new`] is called directly, not through this trait
/// (so that its loops inline into the right-hand side); any other implementation through it.
pub trait RadiationForce: Any + Send + Sync {
    /// Number of internal states n_r.
    fn n_states(&self) -> usize;
    /// ż = Ã z + B̃ q̇ into `dz`.
    fn derivatives(&self, z: &[f64], qdot: &[f64], dz: &mut [f64]);
    /// µrad,k = −(C̃ z + D̃ q̇)_k per DOF into `f` (overwrites).
    fn force(&self, z: &[f64], qdot: &[f64], f: &mut [f64]);
}

/// The incident wave at the body: excitation force per DOF and elevation at x = 0.
///
/// A [`WaveExcitation`] given to a [`Buoy`] is called directly, not through this trait (as
/// a [`RadiationModel`] is); any other implementation through it.
pub trait Excitation: Any + Send + Sync {
    /// Fills τexc,k(t) (N or N·m) and returns η(t) (m).
    fn eval(&self, t: f64, force: &mut [f64]) -> f64;
    /// η(t) at the body, m.
    fn elevation(&self, t: f64) -> f64;
    /// dη/dt at the body, m/s (consistent with [`Excitation::elevation`]).
    fn elevation_rate(&self, t: f64) -> f64;
    /// The heave excitation force the device's linear model sees, N: τexc on `heave`, and,
    /// where τexc is the diffraction force alone (nonlinear hydrostatics), with the linear
    /// Froude–Krylov force it leaves out ([`crate::waves::WaveExcitation::linear_heave_excitation`]).
    /// What a planner predicting with the linear model forecasts.
    fn linear_heave_excitation(&self, t: f64, heave: usize) -> f64 {
        let mut f = vec![0.0; heave + 1];
        self.eval(t, &mut f);
        f[heave]
    }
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
    /// η(t) at the body's mean position (x = 0), m: what the controller and the series read.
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
    /// The crate's modal state-space model, called directly.
    Modal(Arc<RadiationModel>),
    /// Any other state-space model, through its trait.
    StateSpace(Arc<dyn RadiationForce>),
    Convolution(Box<ConvolutionMemory>),
}

/// The buoy: body, radiation and excitation, with work space for an allocation-free
/// right-hand side.
pub struct Buoy {
    body: Body,
    radiation: Memory,
    excitation: Arc<dyn Excitation>,
    /// The same excitation when it is the crate's grid, to call it directly.
    grid: Option<Arc<WaveExcitation>>,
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
    /// The hull's wetting levels with nonlinear hydrostatics (empty otherwise), m.
    wetting: Vec<f64>,
    /// (t, η(t)) of the last right-hand side on the grid: the wetting switches at the end of
    /// a step are taken at the time of its last stage, and reuse it.
    last_eta: (f64, f64),
    /// The node interval of the last Froude–Krylov lookup (`WaveExcitation::eval_with_froude_krylov`).
    fk_hint: usize,
    /// Surge's position among the DOFs where the fast evaluation runs surge + heave (the
    /// record's per-component force, [`fast_surge`]), and the surge of the last right-hand
    /// side (with `last_eta`, η on the displaced axis).
    plane_surge: Option<usize>,
    last_x: f64,
    /// The body's panel evaluation, with its own scratch (the right-hand side's).
    panel: Option<crate::body::panel_hydrostatics::PanelHydrostatics>,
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
        let any: Arc<dyn Any + Send + Sync> = radiation.clone();
        let memory = match any.downcast::<RadiationModel>() {
            Ok(model) => Memory::Modal(model),
            Err(_) => Memory::StateSpace(radiation),
        };
        Buoy::with_memory(body, memory, nr, excitation)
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
        let any: Arc<dyn Any + Send + Sync> = excitation.clone();
        let calm = any.clone().downcast::<super::Calm>().is_ok();
        let grid = any.downcast::<WaveExcitation>().ok();
        let with_fk = grid.as_ref().is_some_and(|g| g.has_froude_krylov());
        let with_field = grid.as_ref().is_some_and(|g| g.incident_wave().is_some());
        if body.panel.is_some() != with_field && !calm {
            return Err(Error::invalid(
                "device.hull.evaluation",
                "the panel evaluation and a record with the incident field attached go together \
                 (Model::excitation builds it)",
            ));
        }
        match (&body.nonlinear, with_fk) {
            (Some(_), false) if !calm => {
                return Err(Error::invalid(
                    "device.hydrostatics",
                    "nonlinear hydrostatics need the record built with the hull's Froude–Krylov \
                     transfer (Model::excitation)",
                ));
            }
            (None, true) => {
                return Err(Error::invalid(
                    "device.hydrostatics",
                    "a record built for nonlinear hydrostatics holds heave's diffraction force \
                     only: it needs a body with nonlinear hydrostatics",
                ));
            }
            _ => {}
        }
        let z = vec![0.0; n];
        let parts = ForceParts {
            excitation: z.clone(),
            hydrostatic: z.clone(),
            radiation: z.clone(),
            drag: z.clone(),
            external: z.clone(),
        };
        let wetting = body
            .nonlinear
            .as_ref()
            .map(|nl| nl.wetting_levels())
            .unwrap_or_default();
        let panel = body.panel.clone();
        let plane_surge = fast_surge::surge_position(&body, grid.as_deref(), calm)?;
        Ok(Buoy {
            plane_surge,
            last_x: f64::NAN,
            panel,
            body,
            radiation,
            excitation,
            grid,
            n,
            nr,
            inv_free,
            inv_held,
            others,
            parts,
            total: z,
            wetting,
            last_eta: (f64::NAN, 0.0),
            fk_hint: 0,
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

    /// η(t) at the body, m: [`Excitation::elevation`] of [`Buoy::excitation`].
    #[inline]
    pub fn elevation(&self, t: f64) -> f64 {
        match &self.grid {
            Some(w) => w.elevation(t),
            None => self.excitation.elevation(t),
        }
    }

    /// dη/dt at the body, m/s: [`Excitation::elevation_rate`] of [`Buoy::excitation`].
    #[inline]
    pub fn elevation_rate(&self, t: f64) -> f64 {
        match &self.grid {
            Some(w) => w.elevation_rate(t),
            None => self.excitation.elevation_rate(t),
        }
    }

    /// Number of wetting switches: one per [`NonlinearHydrostatics::wetting_levels`] with
    /// nonlinear hydrostatics, else none.
    ///
    /// [`NonlinearHydrostatics::wetting_levels`]: crate::body::hydrostatics::NonlinearHydrostatics::wetting_levels
    pub fn n_wetting_switches(&self) -> usize {
        self.wetting.len()
    }

    /// The wetting switches at (t, y) into `g` ([`Buoy::n_wetting_switches`] of them):
    /// gᵢ = s − zᵢ, the waterline s = η − q₃ in the body frame against wetting level zᵢ.
    /// An event in either direction: the PTO systems only restart the step there.
    pub fn wetting_switches(&self, t: f64, y: &[f64], g: &mut [f64]) {
        if self.wetting.is_empty() {
            return;
        }
        let eta = match self.plane_surge {
            Some(x) => self.displaced_elevation(t, y[x]),
            None if t == self.last_eta.0 => self.last_eta.1,
            None => self.elevation(t),
        };
        let s = eta - y[self.body.heave];
        for (g, z) in g.iter_mut().zip(&self.wetting) {
            *g = s - z;
        }
    }

    /// Wetting switch `i` alone (as [`Buoy::wetting_switches`]).
    pub fn wetting_switch(&self, i: usize, t: f64, y: &[f64]) -> f64 {
        let eta = match self.plane_surge {
            Some(x) => self.displaced_elevation(t, y[x]),
            None => self.elevation(t),
        };
        eta - y[self.body.heave] - self.wetting[i]
    }

    /// The rates dgᵢ/dt = η̇ − q̇₃ of [`Buoy::wetting_switches`] at (t, `y`), from the state's
    /// derivative `dy` (with surge, η̇ along the body's surge motion).
    pub fn wetting_switch_rates(&self, t: f64, y: &[f64], dy: &[f64], dg: &mut [f64]) {
        if self.wetting.is_empty() {
            return;
        }
        let eta_rate = match self.plane_surge {
            Some(x) => self.displaced_elevation_rate(t, y[x], dy[x]),
            None => self.elevation_rate(t),
        };
        let rate = eta_rate - dy[self.body.heave];
        dg[..self.wetting.len()].fill(rate);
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

    /// The forces of the last [`Buoy::rhs`], [`Buoy::rhs_heave`] or [`Buoy::loads_heave`] call.
    pub fn parts(&self) -> &ForceParts {
        &self.parts
    }

    /// The buoy's derivatives at (t, y) into `dy` (both length [`Buoy::dim`]), with the
    /// external (PTO) forces `ext` per DOF and heave `held` or free. Allocation-free.
    pub fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64], ext: &[f64], held: bool) -> BuoyRates {
        self.dynamics(t, y, dy, |k| ext[k], held)
    }

    /// [`Buoy::rhs`] with one external force, `f` on heave (a PTO's): the same arithmetic,
    /// without a per-DOF slice to fill at every call.
    #[inline]
    pub fn rhs_heave(
        &mut self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        f: f64,
        held: bool,
    ) -> BuoyRates {
        let h = self.body.heave;
        self.dynamics(t, y, dy, |k| if k == h { f } else { 0.0 }, held)
    }

    /// The number of DOFs, as the constant `N` where one is given (1 for a heave-only buoy:
    /// every per-DOF loop then unrolls), else at run time (`N` = 0).
    #[inline(always)]
    fn dofs<const N: usize>(&self) -> usize {
        if N == 0 { self.n } else { N }
    }

    /// The equations of motion behind [`Buoy::rhs`] and [`Buoy::rhs_heave`], with the DOF
    /// count a constant for a heave-only buoy.
    #[inline]
    fn dynamics(
        &mut self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        ext: impl Fn(usize) -> f64,
        held: bool,
    ) -> BuoyRates {
        if self.n == 1 {
            self.dynamics_n::<1>(t, y, dy, ext, held)
        } else {
            self.dynamics_n::<0>(t, y, dy, ext, held)
        }
    }

    /// Every force at (t, y) into [`Buoy::parts`] and their sum into [`Buoy::total`], with
    /// the external force `f` on heave alone, and the radiation states' derivatives into `dz`
    /// when given (length n_r, in the same pass); returns η(t) and the hydrodynamic forces'
    /// powers (`constraint` 0). For a PTO whose mechanics are coupled to the buoy's (the
    /// thesis's wire), which solves the accelerations itself from these forces and
    /// [`Buoy::inertia_inverse`]; [`Buoy::rhs`] is this plus the buoy's own accelerations.
    #[inline]
    pub fn loads_heave(&mut self, t: f64, y: &[f64], f: f64, dz: Option<&mut [f64]>) -> BuoyRates {
        let h = self.body.heave;
        let ext = |k| if k == h { f } else { 0.0 };
        if self.n == 1 {
            self.loads_n::<1>(t, y, ext, dz)
        } else {
            self.loads_n::<0>(t, y, ext, dz)
        }
    }

    /// The sum of the forces of the last [`Buoy::rhs`] or [`Buoy::loads_heave`] call, per
    /// DOF (excitation + hydrostatic + radiation + drag + external), N or N·m.
    pub fn total(&self) -> &[f64] {
        &self.total
    }

    /// (M + A∞)⁻¹, row-major n×n.
    pub fn inertia_inverse(&self) -> &[f64] {
        &self.inv_free
    }

    /// Every force into [`Buoy::parts`] (`ext(k)` the external force on DOF k) and their sum
    /// into [`Buoy::total`], with `dz` the radiation states' derivatives in the same pass;
    /// returns η(t) and the powers of the hydrodynamic forces.
    #[inline(always)]
    fn loads_n<const N: usize>(
        &mut self,
        t: f64,
        y: &[f64],
        ext: impl Fn(usize) -> f64,
        dz: Option<&mut [f64]>,
    ) -> BuoyRates {
        let (n, nr) = (self.dofs::<N>(), self.nr);
        let (q, rest) = y.split_at(n);
        let (v, z) = rest.split_at(n);
        let z = &z[..nr];
        let p = &mut self.parts;
        let (eta, fk) = match (&self.grid, &self.body.nonlinear) {
            (Some(w), Some(_)) => {
                let r = w.eval_with_froude_krylov(
                    t,
                    q[self.body.heave],
                    &mut p.excitation[..n],
                    &mut self.fk_hint,
                );
                self.last_eta = (t, r.0);
                r
            }
            (Some(w), None) => (w.eval(t, &mut p.excitation[..n]), 0.0),
            (None, _) => (self.excitation.eval(t, &mut p.excitation), 0.0),
        };
        if let Some(nl) = &self.body.nonlinear {
            // The still-water force, and the waves' part of the pressure force on the wetted
            // surface with the excitation (body::hydrostatics).
            let h = self.body.heave;
            let q3 = q[h];
            let plane = match (self.plane_surge, &self.grid) {
                (Some(x), Some(w)) if N != 1 => w.plane_froude_krylov().map(|f| (x, f)),
                _ => None,
            };
            if let Some((x, f)) = plane {
                // Surge + heave: the FK force and η on the displaced axis summed per
                // component [NL-3, NL-5, NL-8]; the record's τexc is the diffraction force in
                // both DOFs; the still water has no surge part [NL-4] (fast_surge).
                // The returned η stays the record's at X = 0 (what the controller and the
                // recorder read, as on the panel path); the forces use η on the hull.
                let r = f.eval(t, q[x], q3, &mut self.fk_hint);
                self.last_eta = (t, r.eta);
                self.last_x = q[x];
                let (still, surface) = nl.forces(q3, r.eta);
                p.hydrostatic[h] = still;
                p.hydrostatic[x] = 0.0;
                p.excitation[h] += surface + r.heave;
                p.excitation[x] += r.surge;
            } else {
                let (still, surface) = nl.forces(q3, eta);
                p.hydrostatic[h] = still;
                p.excitation[h] += surface + fk;
            }
        } else if let Some(ph) = &mut self.panel {
            // The same split by the panel evaluation (body::panel_hydrostatics); in calm
            // water (free decay) the still water's pressure.
            let h = self.body.heave;
            let field = self.grid.as_ref().and_then(|g| g.incident_wave());
            if n == 1 {
                let (still, wave) = match field {
                    Some(f) => ph.heave_forces(t, q[h], f),
                    None => {
                        let water = ph.still_water();
                        ph.heave_forces(t, q[h], &water)
                    }
                };
                p.hydrostatic[h] = still;
                p.excitation[h] += wave;
            } else {
                // Surge, heave and pitch at the body's pose: force and moment about the
                // displaced reference point (body::panel_hydrostatics::PlaneLoads).
                let pose = self.body.pose(q);
                let l = match field {
                    Some(f) => ph.plane_loads(t, &pose, f),
                    None => {
                        let water = ph.still_water();
                        ph.plane_loads(t, &pose, &water)
                    }
                };
                for (k, d) in self.body.dofs.iter().enumerate() {
                    if let Some(c) = crate::body::plane_component(*d) {
                        p.hydrostatic[k] = l.still[c];
                        p.excitation[k] += l.wave[c];
                    }
                }
            }
        } else {
            self.body.hydrostatic_force(q, &mut p.hydrostatic[..n]);
        }
        match &self.radiation {
            Memory::Modal(m) => match dz {
                Some(dz) => m.eval(z, v, &mut dz[..nr], &mut p.radiation),
                None => m.force(z, v, &mut p.radiation),
            },
            Memory::StateSpace(r) => {
                r.force(z, v, &mut p.radiation);
                if let Some(dz) = dz {
                    r.derivatives(z, v, &mut dz[..nr]);
                }
            }
            Memory::Convolution(c) => {
                let dt = t - c.t_k;
                for k in 0..n {
                    p.radiation[k] = c.mu_k[k] + c.slope[k] * dt;
                }
            }
        }
        self.body.drag_force(v, &mut p.drag[..n]);
        for (k, e) in p.external[..n].iter_mut().enumerate() {
            *e = ext(k);
        }
        let mut r = BuoyRates {
            eta,
            ..BuoyRates::default()
        };
        let p = &self.parts;
        let (exc, hst, rad) = (&p.excitation[..n], &p.hydrostatic[..n], &p.radiation[..n]);
        let (drag, external) = (&p.drag[..n], &p.external[..n]);
        let total = &mut self.total[..n];
        for k in 0..n {
            total[k] = exc[k] + hst[k] + rad[k] + drag[k] + external[k];
            r.p_exc += exc[k] * v[k];
            r.p_rad -= rad[k] * v[k];
            r.p_drag -= drag[k] * v[k];
        }
        r
    }

    #[inline(always)]
    fn dynamics_n<const N: usize>(
        &mut self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        ext: impl Fn(usize) -> f64,
        held: bool,
    ) -> BuoyRates {
        let n = self.dofs::<N>();
        let (own, dz) = dy.split_at_mut(2 * n);
        let mut r = self.loads_n::<N>(t, y, ext, Some(dz));
        let v = &y[n..2 * n];
        let total = &self.total[..n];
        let (dq, acc) = own.split_at_mut(n);
        dq.copy_from_slice(v);
        if held {
            let h = self.body.heave;
            let m = self.others.len();
            acc[h] = 0.0;
            let mut lambda = -total[h];
            for (i, &oi) in self.others.iter().enumerate() {
                let mut s = 0.0;
                for (j, &oj) in self.others.iter().enumerate() {
                    s += self.inv_held[i * m + j] * total[oj];
                }
                acc[oi] = s;
            }
            for &oi in &self.others {
                lambda += self.body.inertia[(h, oi)] * acc[oi];
            }
            r.constraint = lambda;
        } else {
            let inv = &self.inv_free[..n * n];
            for i in 0..n {
                let mut s = 0.0;
                for j in 0..n {
                    s += inv[i * n + j] * total[j];
                }
                acc[i] = s;
            }
        }
        r
    }

    /// The sampling interval of a convolution memory (`None` for a state-space model): the
    /// system must call [`Buoy::sample_velocity`] at t = 0 and at every multiple of it.
    pub fn convolution_dt(&self) -> Option<f64> {
        match &self.radiation {
            Memory::Convolution(c) => Some(c.conv.dt()),
            Memory::Modal(_) | Memory::StateSpace(_) => None,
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

mod fast_surge;
#[cfg(test)]
mod tests;
