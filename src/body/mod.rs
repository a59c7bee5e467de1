//! The buoy as a rigid body (model.md section 3, thesis sections 2.3 and 3.2):
//! inertia m I + A∞, hydrostatics −C q [2.45], quadratic drag [2.46], and the test of
//! whether the hull is still where the linear model holds (neither fully submerged
//! nor out of the water).
//!
//! ```
//! use wecstudy::body::Body;
//! use wecstudy::hydro::Dof;
//! use nalgebra::DMatrix;
//! // A heave-only body: m = 25 t, A∞ = 70 t, C33 = 0.5 MN/m, ½ρC_D S = 5 kg/m.
//! let body = Body::from_parts(vec![Dof::Heave], DMatrix::from_element(1, 1, 25e3),
//!     DMatrix::from_element(1, 1, 70e3), DMatrix::from_element(1, 1, 5e5), vec![5.0], 4.0, 5.0).unwrap();
//! let mut f = [0.0];
//! body.hydrostatic_force(&[0.1], &mut f);
//! assert_eq!(f[0], -5e4);
//! body.drag_force(&[-2.0], &mut f);
//! assert_eq!(f[0], 20.0);
//! ```

pub mod hydrostatics;
pub mod panel_hydrostatics;

use nalgebra::DMatrix;

use self::hydrostatics::NonlinearHydrostatics;
use self::panel_hydrostatics::PanelHydrostatics;
use crate::hydro::Dof;
use crate::{Error, Result};

/// Where the hull is relative to the local free surface (model.md section 3, last item).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wetting {
    /// The waterline is on the hull: the linear model's domain.
    InWater,
    /// The top of the hull is under the free surface (q₃ − η < −freeboard).
    Submerged,
    /// The bottom of the hull is above the free surface (q₃ − η > draft).
    Emerged,
}

impl Wetting {
    /// The hull's state at relative heave `rel` = q₃ − η, for a hull of `draft_m` below
    /// and `freeboard_m` above its still waterline: the one rule [`Body::wetting`] and the
    /// run's wetting clock (`simulation::wetting_clock`) both apply.
    pub fn at(rel: f64, draft_m: f64, freeboard_m: f64) -> Wetting {
        if rel < -freeboard_m {
            Wetting::Submerged
        } else if rel > draft_m {
            Wetting::Emerged
        } else {
            Wetting::InWater
        }
    }
}

/// The buoy's rigid-body data in the model's DOF order (see `docs/architecture.md`).
#[derive(Debug, Clone)]
pub struct Body {
    /// The modelled DOFs; index k of every slice below is `dofs[k]`.
    pub dofs: Vec<Dof>,
    /// Position of heave in `dofs`.
    pub heave: usize,
    /// Rigid-body mass matrix M (kg, kg·m²), diagonal: m in translation, I_yy in pitch
    /// (the body origin taken at the centre of gravity).
    pub mass: DMatrix<f64>,
    /// Infinite-frequency added mass A∞.
    pub added_mass_inf: DMatrix<f64>,
    /// M + A∞, the inertia of [2.48].
    pub inertia: DMatrix<f64>,
    /// Hydrostatic stiffness C [2.45].
    pub stiffness: DMatrix<f64>,
    /// ½ ρ C_D,k S_k per DOF, kg/m (0 where no drag) [2.46].
    pub drag: Vec<f64>,
    /// Depth of the hull's bottom below the waterline at rest, m.
    pub draft_m: f64,
    /// Height of the hull's top above the waterline at rest, m.
    pub freeboard_m: f64,
    /// Heave's hydrostatics on the instantaneous wetted surface instead of −C q
    /// (`device.hydrostatics = "nonlinear"`, the fast evaluation; heave or surge + heave).
    pub nonlinear: Option<NonlinearHydrostatics>,
    /// The same by the panel evaluation of a mesh (`device.hull.evaluation = "panel"`), in
    /// every DOF modelled.
    pub panel: Option<PanelHydrostatics>,
}

impl Body {
    /// A body from its matrices (all n×n, n = `dofs.len()`); heave must be among `dofs`
    /// and M + A∞ must be positive definite.
    pub fn from_parts(
        dofs: Vec<Dof>,
        mass: DMatrix<f64>,
        added_mass_inf: DMatrix<f64>,
        stiffness: DMatrix<f64>,
        drag: Vec<f64>,
        draft_m: f64,
        freeboard_m: f64,
    ) -> Result<Body> {
        let n = dofs.len();
        let heave = dofs
            .iter()
            .position(|&d| d == Dof::Heave)
            .ok_or_else(|| Error::invalid("device.dofs", "heave must be modelled"))?;
        for (name, m) in [("mass", &mass), ("A∞", &added_mass_inf), ("C", &stiffness)] {
            if m.shape() != (n, n) {
                return Err(Error::invalid(
                    "device.dofs",
                    format!("{name} is {:?}, expected {n}×{n}", m.shape()),
                ));
            }
            if m.iter().any(|x| !x.is_finite()) {
                return Err(Error::invalid(
                    "device.hydro",
                    format!("{name} has non-finite entries"),
                ));
            }
        }
        if drag.len() != n || drag.iter().any(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(Error::invalid(
                "device.drag",
                "one finite, non-negative coefficient per DOF",
            ));
        }
        let inertia = &mass + &added_mass_inf;
        if inertia.clone().cholesky().is_none() {
            return Err(Error::invalid(
                "device.mass_kg",
                "M + A∞ is not positive definite",
            ));
        }
        if !(draft_m > 0.0 && freeboard_m > 0.0) {
            return Err(Error::invalid(
                "device.draft_m",
                "draft and freeboard must be > 0",
            ));
        }
        Ok(Body {
            dofs,
            heave,
            mass,
            added_mass_inf,
            inertia,
            stiffness,
            drag,
            draft_m,
            freeboard_m,
            nonlinear: None,
            panel: None,
        })
    }

    /// The same body with its hydrostatics on its instantaneous wetted surface
    /// ([`hydrostatics`]); the fast axisymmetric evaluation models heave, or surge + heave
    /// (docs/nonlinear-hydrostatics.md [NL-4]: the upright hull's still water has no surge
    /// part), and the hull's draft and freeboard become the profile's.
    pub fn with_nonlinear_hydrostatics(mut self, nl: NonlinearHydrostatics) -> Result<Body> {
        if self
            .dofs
            .iter()
            .any(|d| !matches!(d, Dof::Surge | Dof::Heave))
        {
            return Err(Error::invalid(
                "device.hydrostatics",
                format!(
                    "the fast evaluation of nonlinear hydrostatics models heave and surge + heave; the device models {:?}: \
                     set device.hull.evaluation = \"panel\" (surge, heave and pitch), or dofs = [\"surge\", \"heave\"]",
                    self.dofs.iter().map(|d| d.name()).collect::<Vec<_>>()
                ),
            ));
        }
        self.draft_m = -nl.profile().z_bottom();
        self.freeboard_m = nl.profile().z_top();
        self.nonlinear = Some(nl);
        Ok(self)
    }

    /// The same body with its hydrostatics on its instantaneous wetted surface by the panel
    /// evaluation ([`panel_hydrostatics`]) in every DOF it models (surge, heave, pitch: the
    /// plane of motion); the hull's draft and freeboard become the mesh's.
    pub fn with_panel_hydrostatics(mut self, ph: PanelHydrostatics) -> Result<Body> {
        if let Some(d) = self
            .dofs
            .iter()
            .find(|d| !matches!(d, Dof::Surge | Dof::Heave | Dof::Pitch))
        {
            return Err(Error::invalid(
                "device.dofs",
                format!(
                    "`{}` is out of the plane of motion the panel evaluation models (surge, heave, pitch)",
                    d.name()
                ),
            ));
        }
        let (lo, hi) = ph.extent();
        if !(lo < 0.0 && hi > 0.0) {
            return Err(Error::invalid(
                "device.hull.mesh",
                format!("the mesh spans z = {lo} … {hi} m: it must cross the waterline z = 0"),
            ));
        }
        self.draft_m = -lo;
        self.freeboard_m = hi;
        self.panel = Some(ph);
        Ok(self)
    }

    /// Number of modelled DOFs.
    pub fn n_dofs(&self) -> usize {
        self.dofs.len()
    }

    /// τhyst = −C q [2.45] into `f` (overwrites); with nonlinear hydrostatics the still-water
    /// force ρ g [V(−q₃) − V₀] ([`NonlinearHydrostatics::still_water_force`],
    /// [`PanelHydrostatics::still_water_force`]).
    #[inline]
    pub fn hydrostatic_force(&self, q: &[f64], f: &mut [f64]) {
        if let Some(nl) = &self.nonlinear {
            // No still-water surge force on the upright hull [NL-4].
            f[..self.dofs.len()].fill(0.0);
            f[self.heave] = nl.still_water_force(q[self.heave]);
            return;
        }
        if let Some(ph) = &self.panel {
            if self.dofs.len() == 1 {
                f[self.heave] = ph.still_water_force(q[self.heave]);
            } else {
                // Off the right-hand side's path (which keeps its own scratch): a copy.
                let mut ph = ph.clone();
                let water = ph.still_water();
                let l = ph.plane_loads(0.0, &self.pose(q), &water);
                for (k, d) in self.dofs.iter().enumerate() {
                    f[k] = plane_component(*d).map_or(0.0, |c| l.still[c]);
                }
            }
            return;
        }
        let n = self.dofs.len();
        for (i, fi) in f.iter_mut().enumerate().take(n) {
            let mut s = 0.0;
            for (j, qj) in q.iter().enumerate().take(n) {
                s += self.stiffness[(i, j)] * qj;
            }
            *fi = -s;
        }
    }

    /// τdrag,k = −½ ρ C_D,k S_k |q̇ₖ| q̇ₖ [2.46] into `f` (overwrites); always dissipative.
    pub fn drag_force(&self, qdot: &[f64], f: &mut [f64]) {
        for ((fi, &v), &d) in f.iter_mut().zip(qdot).zip(&self.drag) {
            *fi = -d * v.abs() * v;
        }
    }

    /// Kinetic energy ½ q̇ᵀ (M + A∞) q̇, J.
    pub fn kinetic_energy(&self, qdot: &[f64]) -> f64 {
        quadratic_form(&self.inertia, qdot)
    }

    /// (M + A∞)⁻¹, the inverse of the inertia of [2.48].
    pub fn inertia_inverse(&self) -> Result<DMatrix<f64>> {
        self.inertia
            .clone()
            .try_inverse()
            .ok_or_else(|| Error::numerical("the mass matrix M + A∞ is singular"))
    }

    /// Hydrostatic potential energy ½ qᵀ C q, J (with nonlinear hydrostatics the still-water
    /// potential [`NonlinearHydrostatics::potential`] or [`PanelHydrostatics::potential`]).
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        match (&self.nonlinear, &self.panel) {
            (Some(nl), _) => nl.potential(q[self.heave]),
            (None, Some(ph)) if self.dofs.len() == 1 => ph.potential(q[self.heave]),
            (None, Some(ph)) => ph.pose_potential(&self.pose(q)),
            (None, None) => quadratic_form(&self.stiffness, q),
        }
    }

    /// The rigid-body pose of the displacements `q` (surge, heave and pitch where modelled,
    /// 0 where not), for the panel evaluation.
    pub fn pose(&self, q: &[f64]) -> crate::geometry::panel::Pose {
        let mut p = crate::geometry::panel::Pose::default();
        for (d, x) in self.dofs.iter().zip(q) {
            match d {
                Dof::Surge => p.surge = *x,
                Dof::Heave => p.heave = *x,
                Dof::Pitch => p.pitch = *x,
                _ => {}
            }
        }
        p
    }

    /// Whether the hull is in the linear model's domain, from the heave `q3` and the
    /// elevation `eta` at the body (a vertical-wall hull: relative motion only).
    pub fn wetting(&self, q3: f64, eta: f64) -> Wetting {
        Wetting::at(q3 - eta, self.draft_m, self.freeboard_m)
    }
}

/// Where `dof` sits in a [`panel_hydrostatics::PlaneLoads`] triple (F_x, F_z, M_y).
pub fn plane_component(dof: Dof) -> Option<usize> {
    match dof {
        Dof::Surge => Some(0),
        Dof::Heave => Some(1),
        Dof::Pitch => Some(2),
        _ => None,
    }
}

/// ½ xᵀ M x.
fn quadratic_form(m: &DMatrix<f64>, x: &[f64]) -> f64 {
    let n = m.nrows();
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += x[i] * m[(i, j)] * x[j];
        }
    }
    0.5 * s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_dof() -> Body {
        let m = DMatrix::from_row_slice(2, 2, &[25e3, 0.0, 0.0, 25e3]);
        let a = DMatrix::from_row_slice(2, 2, &[40e3, 0.0, 0.0, 70e3]);
        let c = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 5e5]);
        Body::from_parts(
            vec![Dof::Surge, Dof::Heave],
            m,
            a,
            c,
            vec![2.0, 5.0],
            4.0,
            5.0,
        )
        .unwrap()
    }

    #[test]
    fn drag_always_opposes_velocity_and_grows_quadratically() {
        let b = two_dof();
        let mut f = [0.0; 2];
        b.drag_force(&[1.0, -3.0], &mut f);
        assert_eq!(f, [-2.0, 45.0]);
        assert!(f[0] * 1.0 < 0.0 && f[1] * -3.0 < 0.0);
    }

    #[test]
    fn energies_are_the_quadratic_forms_of_inertia_and_stiffness() {
        let b = two_dof();
        assert!((b.kinetic_energy(&[1.0, 2.0]) - 0.5 * (65e3 + 4.0 * 95e3)).abs() < 1e-9);
        assert!((b.potential_energy(&[3.0, 0.2]) - 0.5 * 5e5 * 0.04).abs() < 1e-9);
        assert_eq!(b.heave, 1);
    }

    #[test]
    fn wetting_reports_submergence_and_emergence_against_the_local_surface() {
        let b = two_dof();
        assert_eq!(b.wetting(0.0, 0.0), Wetting::InWater);
        assert_eq!(b.wetting(-1.0, 4.5), Wetting::Submerged);
        assert_eq!(b.wetting(3.0, -1.5), Wetting::Emerged);
    }

    #[test]
    fn a_body_without_heave_or_with_bad_inertia_is_refused() {
        let one = DMatrix::from_element(1, 1, 1.0);
        assert!(
            Body::from_parts(
                vec![Dof::Surge],
                one.clone(),
                one.clone(),
                one.clone(),
                vec![0.0],
                4.0,
                5.0
            )
            .is_err()
        );
        let neg = DMatrix::from_element(1, 1, -2.0);
        assert!(
            Body::from_parts(vec![Dof::Heave], one.clone(), neg, one, vec![0.0], 4.0, 5.0).is_err()
        );
    }
}
