//! The hull's shape, for the hydrostatic and Froude–Krylov forces on its instantaneous
//! wetted surface: an axisymmetric generator ([`profile`]).
//!
//! ```
//! use wecstudy::geometry::profile::HullProfile;
//! let hull = HullProfile::builtin();
//! assert!(hull.volume_below(0.0) > 234.0 && hull.volume_below(0.0) < 235.0);
//! ```

pub mod profile;
