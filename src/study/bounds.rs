//! Physical bounds on a cell's mean absorbed power (model.md section 9): no control can
//! absorb more than the radiation (Falnes) limit of its wave record, nor more than the
//! stroke-limited (Budal) bound for the heave excursion it used. A run above either is a
//! model or integration error, and the sweep flags it.
//!
//! ```
//! use wecstudy::hydro::HydroData;
//! use wecstudy::waves::WaveComponents;
//! use wecstudy::study::bounds::PowerBounds;
//! # fn main() -> wecstudy::Result<()> {
//! let hydro = HydroData::builtin()?.select_dofs(&[wecstudy::hydro::Dof::Heave])?;
//! let wave = WaveComponents { omega: vec![0.8], amplitude: vec![1.0], phase: vec![0.0] };
//! let b = PowerBounds::of_record(&hydro, &wave, true)?.expect("heave only");
//! assert!(b.radiation_limit_w.unwrap() > 0.0 && b.stroke_limit_w(0.5) > 0.0);
//! # Ok(()) }
//! ```
//!
//! For heave alone with excitation F̂₃(ω) per unit amplitude and radiation damping B₃₃(ω):
//! - Radiation limit [Falnes 2002, eq. 6.26]: P ≤ |F̂₃|² a² / (8 B₃₃) for a wave of amplitude
//!   a, whatever the motion: only the motion's fundamental does work against the
//!   excitation and every harmonic radiates (B ≥ 0). An irregular record sums it over its
//!   components (each absorbed at best as if alone: the bound of the long-time mean).
//! - Stroke bound [Budal & Falnes 1980]: P ≤ mean(F_e q̇) = −mean(Ḟ_e q) ≤ s · mean|Ḟ_e| for a
//!   motion with |q| ≤ s (radiation and drag only take power away). In a regular wave
//!   mean|Ḟ_e| = (2/π)|F̂₃| a ω, so P ≤ (2/π)|F̂₃| a ω s; with the long-wave excitation
//!   |F̂₃| = ρ g A_wp and the swept volume V_s = 2 A_wp s this is ρ g H V_s / T, 4/π times
//!   Budal's (π/4) ρ g H V_s / T, which assumes a sinusoidal stroke: a latched motion is
//!   not sinusoidal and its fundamental reaches (4/π) s. Irregular: mean|Ḟ_e| ≤ its RMS,
//!   P ≤ s · √(Σ ½ (ωⱼ |F̂₃(ωⱼ)| aⱼ)²).
//!
//! Both hold for the record's long-time mean; over a finite window of length T_w they hold
//! up to boundary terms of the order of the stored energy over T_w (below 1 % here).

use crate::Result;
use crate::hydro::{Dof, HydroData};
use crate::waves::WaveComponents;

/// The largest part of the radiation limit that wave components where the data's B₃₃ ≤ 0
/// could add, for them to be left out of it (the limit is then given with a note; above, it is
/// left empty, with the reason). B₃₃ < 0 is not physical (a body cannot radiate negative
/// power): it is the BEM solver's error at high or irregular frequencies, where a sea's
/// spectrum carries little (the shared WAMIT sphere: B₃₃ = −2 % of its peak at 8.2–8.4 rad/s).
/// What such a component could absorb is estimated with the absorption width λ/2π of an
/// axisymmetric heaving body (Haskind: |F̂₃|²a²/(8B₃₃) = J/k, see the tests), in deep water
/// J/k = ρg³a²/(4ω³): short waves carry little power per unit of energy and are absorbed over
/// a short width, so a component's share of the limit is far below its share of the energy.
pub const LEFT_OUT_SHARE: f64 = 1e-3;

/// The two bounds of a record, before the stroke of a run is known.
#[derive(Debug, Clone, PartialEq)]
pub struct PowerBounds {
    /// Falnes' radiation limit, W; `None` when the BEM data's B₃₃ ≤ 0 at components that
    /// could add more than [`LEFT_OUT_SHARE`] of it (`note` says why).
    pub radiation_limit_w: Option<f64>,
    /// mean|Ḟ_e| (regular) or its RMS upper bound (irregular), N/s: the stroke bound per
    /// metre of stroke.
    pub excitation_rate_n_per_s: f64,
    /// What the radiation limit left out, or why it is empty, for the cell's message.
    pub note: Option<String>,
}

impl PowerBounds {
    /// The bounds of a heave-only device (`None` when `hydro` has other DOFs: a coupled
    /// DOF can feed heave, and these bounds do not hold) in the wave record `components`;
    /// `regular` for a single regular wave (exact mean|Ḟ_e|). Components where the data's
    /// B₃₃ ≤ 0 never fail it: see [`LEFT_OUT_SHARE`].
    pub fn of_record(
        hydro: &HydroData,
        components: &WaveComponents,
        regular: bool,
    ) -> Result<Option<PowerBounds>> {
        if hydro.dofs != [Dof::Heave] {
            return Ok(None);
        }
        let (mut limit, mut rate2, mut rate1) = (0.0, 0.0, 0.0);
        // The record's wave energy (Σ a²), the left-out components' share of it, and what they
        // could absorb (J/k, deep water; see LEFT_OUT_SHARE).
        let (mut energy, mut bad_energy, mut bad_limit) = (0.0, 0.0, 0.0);
        // The components with B₃₃ ≤ 0 (or NaN): how many, their ω range, the most negative B₃₃.
        let (mut bad, mut w_lo, mut w_hi, mut b_min) = (0usize, f64::INFINITY, 0.0f64, 0.0f64);
        for (&w, &a) in components.omega.iter().zip(&components.amplitude) {
            let f = hydro.excitation_at(w)?[0].norm();
            let b = hydro.damping_at(w)?[(0, 0)];
            energy += a * a;
            if b.is_nan() || b <= 0.0 {
                bad += 1;
                bad_energy += a * a;
                bad_limit += hydro.rho * hydro.g.powi(3) * a * a / (4.0 * w.powi(3));
                (w_lo, w_hi) = (w_lo.min(w), w_hi.max(w));
                b_min = b_min.min(b);
            } else {
                limit += (f * a).powi(2) / (8.0 * b);
            }
            rate2 += 0.5 * (w * f * a).powi(2);
            rate1 += w * f * a;
        }
        let rate = if regular {
            2.0 / std::f64::consts::PI * rate1
        } else {
            rate2.sqrt()
        };
        let share = if energy > 0.0 {
            bad_energy / energy
        } else {
            0.0
        };
        let (radiation_limit_w, note) = if bad == 0 {
            (Some(limit), None)
        } else {
            let span = if bad == 1 {
                format!("ω = {w_lo:.4} rad/s")
            } else {
                format!("{bad} wave components, ω = {w_lo:.4} … {w_hi:.4} rad/s")
            };
            let added = bad_limit / limit;
            let what = format!(
                "the BEM data's B33 ≤ 0 (down to {b_min:.4e} kg/s) at {span}: {share:.2e} of \
                 the record's wave energy, {added:.2e} of the limit at an absorption width λ/2π"
            );
            if added <= LEFT_OUT_SHARE {
                (
                    Some(limit),
                    Some(format!("radiation limit leaves out {what}")),
                )
            } else {
                (None, Some(format!("no radiation limit: {what}")))
            }
        };
        Ok(Some(PowerBounds {
            radiation_limit_w,
            excitation_rate_n_per_s: rate,
            note,
        }))
    }
    /// The stroke bound for a run whose largest |heave| was `max_stroke_m`, W.
    pub fn stroke_limit_w(&self, max_stroke_m: f64) -> f64 {
        self.excitation_rate_n_per_s * max_stroke_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regular(w: f64, a: f64) -> WaveComponents {
        WaveComponents {
            omega: vec![w],
            amplitude: vec![a],
            phase: vec![0.0],
        }
    }

    #[test]
    fn test_consistency_of_the_radiation_limit_with_j_lambda_over_2pi_for_the_axisymmetric_buoy() {
        // Haskind for an axisymmetric body in deep water: B33 = k|F̂₃|²/(4ρgc_g), so
        // |F̂₃|²a²/(8B33) = J/k = Jλ/2π. The built-in BEM data satisfy it only as far as
        // their own Haskind consistency (a few %), which is the tolerance.
        let hydro = HydroData::builtin()
            .unwrap()
            .select_dofs(&[Dof::Heave])
            .unwrap();
        let (rho, g) = (hydro.rho, hydro.g);
        for t in [4.0, 6.0, 8.0, 10.0, 13.0] {
            let w = std::f64::consts::TAU / t;
            let a = 1.0;
            let b = PowerBounds::of_record(&hydro, &regular(w, a), true)
                .unwrap()
                .unwrap();
            let k = w * w / g;
            let j = 0.5 * rho * g * a * a * (0.5 * g / w);
            let r = b.radiation_limit_w.unwrap() / (j / k);
            eprintln!("T = {t} s: Falnes limit / (J λ/2π) = {r:.4}");
            assert!((r - 1.0).abs() < 0.05, "T = {t}: ratio {r}");
        }
    }

    #[test]
    fn stroke_bound_is_4_over_pi_times_budals_in_the_long_wave_limit() {
        // With |F̂₃| = ρ g A_wp, (2/π)|F̂₃| a ω s = ρ g H V_s / T = (4/π)(π/4) ρ g H V_s / T.
        let hydro = HydroData::builtin()
            .unwrap()
            .select_dofs(&[Dof::Heave])
            .unwrap();
        let w = 0.3; // T ≈ 21 s: λ ≈ 680 m against an 8 m buoy
        let t = std::f64::consts::TAU / w;
        let (h, s) = (2.0, 0.7);
        let b = PowerBounds::of_record(&hydro, &regular(w, h / 2.0), true)
            .unwrap()
            .unwrap();
        let awp = hydro.hydrostatic[(0, 0)] / (hydro.rho * hydro.g);
        let budal = std::f64::consts::FRAC_PI_4 * hydro.rho * hydro.g * h * (2.0 * awp * s) / t;
        let r = b.stroke_limit_w(s) / budal;
        let fk = hydro.excitation_at(w).unwrap()[0].norm() / (hydro.rho * hydro.g * awp);
        eprintln!("|F3|/(rho g A_wp) = {fk:.4} at T = {t:.1} s; bound / Budal = {r:.4}");
        // Exactly 4/π times |F̂₃|/(ρ g A_wp), which tends to 1 in long waves with a
        // correction of first order in k = ω²/g (the pressure's decay over the 6 m draft):
        // halving ω must cut 1 − |F̂₃|/(ρ g A_wp) about fourfold.
        assert!(
            (r / (4.0 / std::f64::consts::PI * fk) - 1.0).abs() < 1e-12,
            "ratio {r}"
        );
        let fk_half = hydro.excitation_at(w / 2.0).unwrap()[0].norm() / (hydro.rho * hydro.g * awp);
        let drop = (1.0 - fk) / (1.0 - fk_half);
        assert!(fk < 1.0 && fk_half < 1.0 && fk_half > fk, "{fk} {fk_half}");
        assert!(
            (drop - 4.0).abs() < 0.5,
            "1 - F/(ρgA) falls {drop}x from ω/2 to ω"
        );
    }
}
