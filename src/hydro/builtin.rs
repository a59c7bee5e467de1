//! The built-in hydrodynamic data: the default CorPower-like buoy, a
//! hemisphere-bottomed cylinder of radius 4 m floating 2 m up its cylinder (draft 6 m) in
//! deep water, modes surge, heave and pitch about its centre of gravity, computed with
//! Capytaine and embedded as WAMIT-format numeric files (`src/hydro/builtin/corpower.1`,
//! `.3`, `.hst`; ULEN = 1, non-dimensional), with the rigid-body mass matrix of the hull's
//! mass model (`tools/bem/README.md`).
//!
//! ```no_run
//! use wecstudy::hydro::HydroData;
//! # fn main() -> wecstudy::Result<()> {
//! let h = HydroData::load("builtin", &Default::default())?; // same as HydroData::builtin()
//! assert_eq!(h.rho, 1025.0);
//! # Ok(()) }
//! ```
//!
//! The data files are computed by `tools/bem/corpower_bem.py` (Capytaine); this
//! module only embeds and reads them.

use super::{HydroData, LoadOptions, wamit};
use crate::{Error, Result};

/// The name of the default built-in dataset.
pub const DEFAULT: &str = "corpower";

/// Water density of the built-in data, kg/m³.
pub const RHO: f64 = 1025.0;
/// Gravity of the built-in data, m/s².
pub const G: f64 = 9.81;
/// Radius of the built-in buoy's hemisphere and cylinder, m.
pub const RADIUS: f64 = 4.0;

/// Height of the built-in buoy's cylinder below the still waterline, m: the waterline sits
/// this far above the hemisphere's equator (docs/device.md: the pretension then holds a
/// latched buoy).
pub const SUBMERGED_CYLINDER: f64 = 2.0;

/// Draft of the built-in buoy, m: [`RADIUS`] + [`SUBMERGED_CYLINDER`].
pub const DRAFT: f64 = RADIUS + SUBMERGED_CYLINDER;

/// Depth below the still waterline of the data's reference point (the rotation centre, the
/// centre of gravity of the mass model), m.
pub const REFERENCE_DEPTH: f64 = 0.5 + SUBMERGED_CYLINDER;

/// Structural mass of the mass model, kg (the thesis's 25 t).
pub const MASS: f64 = 25_000.0;

/// Pitch moment of inertia about the centre of gravity from the hull's mass model, kg·m²
/// (`mass_model()` of `tools/bem/corpower_bem.py`: 15 t of shell, 10 t of machinery low in
/// the hemisphere; radius of gyration 3.78 m).
pub const PITCH_INERTIA: f64 = 3.57e5;

/// Displaced volume of the built-in buoy: the hemisphere and the submerged cylinder,
/// (2/3)π r³ + π r² h, m³.
pub fn displaced_volume() -> f64 {
    let pi = std::f64::consts::PI;
    2.0 / 3.0 * pi * RADIUS.powi(3) + pi * RADIUS * RADIUS * SUBMERGED_CYLINDER
}

/// Names of the built-in datasets.
pub fn names() -> &'static [&'static str] {
    &[DEFAULT]
}

/// The embedded files of the default buoy (WAMIT numeric format, ULEN = 1).
const CORPOWER_1: &str = include_str!("builtin/corpower.1");
const CORPOWER_3: &str = include_str!("builtin/corpower.3");
const CORPOWER_HST: &str = include_str!("builtin/corpower.hst");

/// Loads the built-in dataset `name` (`corpower`): the embedded numeric files
/// read by [`wamit::parse_numeric`] with ρ = [`RHO`], g = [`G`], ULEN = 1,
/// deep water, the displaced volume ([`displaced_volume`]) and the mass model's rigid-body
/// mass matrix ([`MASS`], [`PITCH_INERTIA`]).
pub fn load(name: &str) -> Result<HydroData> {
    if name != DEFAULT {
        return Err(Error::invalid(
            "builtin",
            format!("no built-in dataset `{name}` (available: {:?})", names()),
        ));
    }
    let opts = LoadOptions {
        rho: Some(RHO),
        g: Some(G),
        ulen: Some(1.0),
        heading_deg: 0.0,
        depth: Some(f64::INFINITY),
    };
    let mut h = wamit::parse_numeric(
        &format!("builtin:{name}"),
        CORPOWER_1,
        CORPOWER_3,
        CORPOWER_HST,
        &opts,
    )?;
    h.name = name.to_string();
    h.source = format!("builtin:{name}");
    h.displaced_volume = Some(displaced_volume());
    let n = h.dofs.len();
    let mut m = nalgebra::DMatrix::zeros(n, n);
    for (k, d) in h.dofs.iter().enumerate() {
        m[(k, k)] = if *d == super::Dof::Pitch {
            PITCH_INERTIA
        } else {
            MASS
        };
    }
    h.mass_matrix = Some(m);
    Ok(h)
}
