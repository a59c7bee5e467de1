//! Linear water waves over a flat bed: the wave number of a frequency and the group
//! velocity [2.21], for the depth a dataset was computed in (the waves module re-exports them).
//!
//! ```
//! use wecstudy::hydro::dispersion::{group_velocity, wave_number};
//! let k = wave_number(1.0, 9.81, None);                  // deep water: ω²/g
//! assert!((k - 1.0 / 9.81).abs() < 1e-15);
//! let cg = group_velocity(1.0, 9.81, Some(50.0));        // m/s, finite depth
//! assert!(cg > 0.0 && cg < 9.81 / (2.0 * 1.0) * 1.01);
//! ```

/// The wave number k (rad/m) of ω (rad/s): ω² = g k tanh(k d) [2.21], deep water k = ω²/g.
/// Newton's method from the deep-water value; converges to machine precision.
pub fn wave_number(omega: f64, g: f64, depth: Option<f64>) -> f64 {
    let k0 = omega * omega / g;
    let Some(d) = depth else { return k0 };
    if k0 * d > 20.0 {
        return k0; // tanh(kd) = 1 to 1e-17
    }
    // Start from the shallow/deep blend of Eckart (1952), then Newton.
    let mut k = k0 / (k0 * d).tanh().sqrt().max(1e-300);
    for _ in 0..50 {
        let th = (k * d).tanh();
        let f = g * k * th - omega * omega;
        let df = g * th + g * k * d * (1.0 - th * th);
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// Group velocity c_g = (ω/k) · ½ (1 + 2kd / sinh 2kd), m/s (deep water: g/(2ω)).
pub fn group_velocity(omega: f64, g: f64, depth: Option<f64>) -> f64 {
    let k = wave_number(omega, g, depth);
    let n = match depth {
        Some(d) if k * d < 20.0 => 0.5 * (1.0 + 2.0 * k * d / (2.0 * k * d).sinh()),
        _ => 0.5,
    };
    n * omega / k
}
