//! The wire between the buoy and the oscillator: exact geometry under surge (and pitch),
//! taut/slack, the tension of the coupled system [2.57–2.58, 3.7–3.8], and the plastic
//! impact that retightens a slack wire.
//!
//! ```
//! use wecstudy::pto::thesis::wire::WireGeometry;
//! // Heave and surge, anchor 50 m down, wire attached 4 m below the buoy's reference point.
//! let w = WireGeometry::new(50.0, 4.0, Some(0), 1, None).unwrap();
//! let k = w.kinematics(&[3.0, 0.5], &[0.0, 1.0]);
//! assert!((k.length - (3.0f64.powi(2) + 46.5f64.powi(2)).sqrt()).abs() < 1e-12);
//! assert!((k.rate - 46.5 / k.length).abs() < 1e-12);  // heave velocity projected on the wire
//! ```
//!
//! The anchor (the top of the PTO's cylinder on the sea bed) is at depth `depth` directly below
//! the buoy's rest position; the wire leaves the buoy at a point `attach_depth` below the body's
//! reference point. With q the buoy's displacement (surge x, heave z, pitch θ about +y) that point
//! is p = (x − h sin θ, z − h cos θ) and the free span is d = |p − anchor|, its direction
//! n = (p − anchor)/d — no small-angle approximation. The wire's generalised direction
//! w = Jᵀn (J = ∂p/∂q) gives the oscillator's velocity when taut, ẋ_osc = wᵀq̇ = ḋ, and its
//! acceleration ẍ_osc = wᵀq̈ + κ with κ = (|Jq̇|² − (nᵀJq̇)²)/d + nᵀ(∂²p/∂θ²)θ̇².
//!
//! Taut: x_osc = d − d₀ (d₀ the span at rest). Slack when d < d₀ + x_osc; the slack gap
//! s = d₀ + x_osc − d ≥ 0 is the retightening switching function.
//!
//! Retightening is resolved as a *plastic, momentum-conserving impact* of the buoy (mass matrix
//! M = m_b I + A∞) and the oscillator along the wire (an inextensible wire cannot store energy,
//! and the infinite-frequency added mass is the fluid's instantaneous inertia, so the impulse
//! sees M). A stiff elastic wire would need its stiffness and damping, which the thesis does not
//! give, and would make the equations stiff; the plastic impact needs neither and its loss
//! ½ v_rel²/(wᵀM⁻¹w + 1/m_osc) is booked as an energy term.

use crate::{Error, Result};

/// The wire's geometry and which model DOFs it acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WireGeometry {
    /// Vertical distance from the anchor to the attachment point at rest, m (depth − attach depth).
    pub span: f64,
    /// Depth h of the attachment point below the body's reference point, m.
    pub attach_depth: f64,
    /// Position of surge in the model DOFs, if modelled.
    pub surge: Option<usize>,
    /// Position of heave in the model DOFs.
    pub heave: usize,
    /// Position of pitch in the model DOFs, if modelled.
    pub pitch: Option<usize>,
}

/// The wire's state for a buoy position and velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WireKinematics {
    /// Free span d, m.
    pub length: f64,
    /// Generalised direction w = Jᵀn over the model DOFs (entries past the DOF count are 0).
    pub w: [f64; 3],
    /// Rate of change of the span, ḋ = wᵀq̇, m/s.
    pub rate: f64,
    /// Velocity-dependent part κ of the span's acceleration, m/s².
    pub kappa: f64,
    /// Unit vector from the anchor to the attachment point (x down-wave, z up).
    pub direction: [f64; 2],
}

impl WireKinematics {
    /// The angle of the wire from the vertical, rad (positive leaning down-wave).
    pub fn angle(&self) -> f64 {
        self.direction[0].atan2(self.direction[1])
    }
}

impl WireGeometry {
    /// Checks and builds the geometry: `depth` the water depth (anchor depth) and `attach_depth`
    /// the attachment point's depth below the reference point, both m.
    pub fn new(
        depth: f64,
        attach_depth: f64,
        surge: Option<usize>,
        heave: usize,
        pitch: Option<usize>,
    ) -> Result<WireGeometry> {
        if !(depth.is_finite() && depth > 0.0) {
            return Err(Error::invalid(
                "device.pto.depth_m",
                "must be finite and > 0",
            ));
        }
        if !(attach_depth.is_finite() && attach_depth >= 0.0 && attach_depth < depth) {
            return Err(Error::invalid(
                "device.pto.attach_depth_m",
                format!("must be in [0, depth = {depth} m)"),
            ));
        }
        for (name, i) in [("surge", surge), ("pitch", pitch), ("heave", Some(heave))] {
            if i.is_some_and(|i| i >= 3) {
                return Err(Error::invalid(
                    "dofs",
                    format!("{name} at position {} (at most 3 DOFs)", i.unwrap_or(0)),
                ));
            }
        }
        Ok(WireGeometry {
            span: depth - attach_depth,
            attach_depth,
            surge,
            heave,
            pitch,
        })
    }

    /// The span at rest, d₀, m.
    pub fn rest_length(&self) -> f64 {
        self.span
    }

    /// Attachment point relative to the anchor, its Jacobian columns (surge, heave, pitch) and
    /// ∂²p/∂θ².
    fn point(&self, q: &[f64]) -> ([f64; 2], [[f64; 2]; 3], [f64; 2]) {
        let x = self.surge.map_or(0.0, |i| q[i]);
        let z = q[self.heave];
        let h = self.attach_depth;
        // without pitch θ = 0: sin 0 = 0 and cos 0 = 1 exactly, without the call
        let (s, c) = self.pitch.map_or((0.0, 1.0), |i| q[i].sin_cos());
        let p = [x - h * s, self.span + z - h * c + h];
        (p, [[1.0, 0.0], [0.0, 1.0], [-h * c, h * s]], [h * s, h * c])
    }

    /// The span, direction, rate and κ at buoy displacement `q` and velocity `qdot`
    /// (model-DOF order). Allocation-free.
    pub fn kinematics(&self, q: &[f64], qdot: &[f64]) -> WireKinematics {
        let (p, jac, d2p) = self.point(q);
        let d = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let n = [p[0] / d, p[1] / d];
        let mut w = [0.0; 3];
        let mut v = [0.0; 2]; // attachment point velocity J q̇
        let slots = [(self.surge, 0usize), (Some(self.heave), 1), (self.pitch, 2)];
        for (idx, col) in slots {
            if let Some(i) = idx {
                w[i] = n[0] * jac[col][0] + n[1] * jac[col][1];
                v[0] += jac[col][0] * qdot[i];
                v[1] += jac[col][1] * qdot[i];
            }
        }
        let rate = n[0] * v[0] + n[1] * v[1];
        let thdot = self.pitch.map_or(0.0, |i| qdot[i]);
        let kappa = (v[0] * v[0] + v[1] * v[1] - rate * rate) / d
            + (n[0] * d2p[0] + n[1] * d2p[1]) * thdot * thdot;
        WireKinematics {
            length: d,
            w,
            rate,
            kappa,
            direction: n,
        }
    }

    /// Slack gap s = d₀ + x_osc − d, m: ≥ 0 while slack, zero when the wire is just taut.
    pub fn slack_gap(&self, x_osc: f64, length: f64) -> f64 {
        self.span + x_osc - length
    }
}

/// wᵀ M⁻¹ v for `minv` the n×n inverse mass matrix, row-major.
pub fn quad(minv: &[f64], n: usize, w: &[f64; 3], v: &[f64]) -> f64 {
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += w[i] * minv[i * n + j] * v[j];
        }
    }
    s
}

/// Wire tension of the coupled, taut system with a free oscillator [2.57–2.58, 3.7–3.8], N:
/// from M q̈ = F_b − T w and m_eff ẍ = F_o + T with ẍ = wᵀq̈ + κ,
/// T = (m_eff (wᵀM⁻¹F_b + κ) − F_o) / (1 + m_eff wᵀM⁻¹w).
///
/// `a_b` = wᵀM⁻¹F_b (the span's acceleration from the buoy's own forces), `beta` = wᵀM⁻¹w,
/// `f_o` the forces on the oscillator other than the wire, `m_eff` its mass plus the engaged
/// flywheels' reflected inertia (zero allowed: then T = −F_o).
pub fn taut_tension(a_b: f64, beta: f64, kappa: f64, m_eff: f64, f_o: f64) -> f64 {
    (m_eff * (a_b + kappa) - f_o) / (1.0 + m_eff * beta)
}

/// Wire tension while the oscillator is latched (held fixed) and the wire taut, N: the
/// span stays constant, wᵀq̈ + κ = 0, so T = (wᵀM⁻¹F_b + κ)/(wᵀM⁻¹w).
pub fn latched_tension(a_b: f64, beta: f64, kappa: f64) -> f64 {
    (a_b + kappa) / beta
}

/// A plastic impact along the wire: the impulse (N·s) and the kinetic energy lost (J) when the
/// span's rate `rate` exceeds the oscillator's velocity `x_dot` as the wire retightens. `beta` =
/// wᵀM⁻¹w, `inv_m_osc` the oscillator side's inverse mass (0 when latched). The buoy's velocity
/// changes by −M⁻¹w·I, the oscillator's by +I·inv_m_osc.
pub fn plastic_impact(rate: f64, x_dot: f64, beta: f64, inv_m_osc: f64) -> (f64, f64) {
    let v_rel = rate - x_dot;
    let k = beta + inv_m_osc;
    (v_rel / k, 0.5 * v_rel * v_rel / k)
}
