//! sin and cos of a block of phases at once, branch-free so that the compiler vectorises it:
//! what the per-component sums of the surge + heave record ([`super::fk_surge`]) spend most of
//! their time on, one sin/cos per wave component per right-hand side.
//!
//! ```
//! use wecstudy::waves::sincos::{BLOCK, sin_cos_block};
//! let mut x = [0.0; BLOCK];
//! for (i, v) in x.iter_mut().enumerate() {
//!     *v = 0.37 * i as f64 - 3.0;
//! }
//! let (mut s, mut c) = ([0.0; BLOCK], [0.0; BLOCK]);
//! sin_cos_block(&x, &mut s, &mut c);
//! for i in 0..BLOCK {
//!     assert!((s[i] - x[i].sin()).abs() < 1e-15 && (c[i] - x[i].cos()).abs() < 1e-15);
//! }
//! ```
//!
//! # Method
//! fdlibm's: the phase is reduced to r = x − n π/2, |r| ≤ π/4, with n the nearest integer to
//! 2x/π and π/2 split in three 33-bit parts (Cody–Waite), so that each n × part is exact for
//! |n| < 2²⁰ (|x| < 1.6·10⁶ rad, beyond a 10⁵ s record's fastest component; past it the
//! reduction errs by about |x| 2⁻⁵³, 10⁻⁹ rad at 10⁷ rad); sin r and cos r are fdlibm's
//! minimax polynomials on [−π/4, π/4] (|error| < 2⁻⁵⁸); the quadrant n mod 4 swaps them and
//! sets their signs by bit operations. Absolute error ≤ 4·10⁻¹⁶ where |x| ≤ 10⁴ (tested
//! against the library's sin/cos), where libm's `sincos` takes a branch per argument and does
//! not vectorise (measured stand-alone on 1312 phases, under load: glibc's 17.4–17.8 ns per
//! call, the block 5.5–5.8 ns per phase with the phases' sum).

/// Phases per block: enough for the vector units, small enough for the stack.
pub const BLOCK: usize = 32;

/// 2/π.
const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5 · 2⁵²: adding it rounds a float of magnitude < 2⁵¹ to the nearest integer, which
/// then sits in the low bits of the sum's mantissa.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// π/2 in three parts of 33 significant bits each (fdlibm's pio2_1, pio2_2, pio2_3), by their
/// bits: each has 20 trailing zero bits, so its product with an integer below 2²⁰ is exact.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// fdlibm's __kernel_sin coefficients S1…S6, by their bits.
const S: [f64; 6] = [
    f64::from_bits(0xBFC5_5555_5555_5549),
    f64::from_bits(0x3F81_1111_1110_F8A6),
    f64::from_bits(0xBF2A_01A0_19C1_61D5),
    f64::from_bits(0x3EC7_1DE3_57B1_FE7D),
    f64::from_bits(0xBE5A_E5E6_8A2B_9CEB),
    f64::from_bits(0x3DE5_D93A_5ACF_D57C),
];
/// fdlibm's __kernel_cos coefficients C1…C6, by their bits.
const C: [f64; 6] = [
    f64::from_bits(0x3FA5_5555_5555_554C),
    f64::from_bits(0xBF56_C16C_16C1_5177),
    f64::from_bits(0x3EFA_01A0_19CB_1590),
    f64::from_bits(0xBE92_7E4F_809C_52AD),
    f64::from_bits(0x3E21_EE9E_BDB4_B1C4),
    f64::from_bits(0xBDA8_FAE9_BE88_38D4),
];

/// sin xᵢ and cos xᵢ of every phase of `x` into `s` and `c` (exact reduction for
/// |xᵢ| < 1.6·10⁶ rad: module docs).
#[inline]
pub fn sin_cos_block(x: &[f64; BLOCK], s: &mut [f64; BLOCK], c: &mut [f64; BLOCK]) {
    for i in 0..BLOCK {
        let (si, ci) = sin_cos(x[i]);
        s[i] = si;
        c[i] = ci;
    }
}

/// One phase's (sin x, cos x), branch-free (module docs).
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUND;
    let quadrant = shifted.to_bits();
    let n = shifted - ROUND;
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let sin_r = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos_r = 1.0 - 0.5 * z
        + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    // n mod 4 (two's complement in the mantissa's low bits): odd quadrants swap sin and cos,
    // quadrants 2 and 3 negate sin, 1 and 2 negate cos.
    let swap = (quadrant & 1).wrapping_neg();
    let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
    let a = (cb & swap) | (sb & !swap);
    let b = (sb & swap) | (cb & !swap);
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(a ^ sin_sign), f64::from_bits(b ^ cos_sign))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_block_gives_the_librarys_sin_and_cos_to_a_few_units_in_the_last_place() {
        // Phases as a 1200 s record's reach them (ω up to 7 rad/s, t up to 1200 s, plus the
        // random phase and k X), quadrant boundaries and their neighbours, and ±0.
        let mut xs = vec![0.0, -0.0, 1e-300, -1e-8, 8400.0, -8400.0];
        for q in -40..40 {
            let b = q as f64 * std::f64::consts::FRAC_PI_2;
            xs.extend([b, b.next_up(), b.next_down(), b + 1e-9, b - 1e-9]);
            let p = q as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([p, p.next_up(), p.next_down()]);
        }
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..200_000 {
            // xorshift: uniform in (−10⁴, 10⁴).
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            xs.push(((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e4);
        }
        let mut worst: f64 = 0.0;
        for chunk in xs.chunks(BLOCK) {
            let mut x = [0.0; BLOCK];
            x[..chunk.len()].copy_from_slice(chunk);
            let (mut s, mut c) = ([0.0; BLOCK], [0.0; BLOCK]);
            sin_cos_block(&x, &mut s, &mut c);
            for i in 0..chunk.len() {
                let (se, ce) = x[i].sin_cos();
                worst = worst.max((s[i] - se).abs()).max((c[i] - ce).abs());
                // The reduced argument keeps small phases' relative accuracy too.
                if x[i].abs() < 1e-3 {
                    assert!(
                        (s[i] - se).abs() <= 2.0 * f64::EPSILON * se.abs(),
                        "x {}",
                        x[i]
                    );
                }
            }
        }
        assert!(worst <= 4e-16, "largest error {worst:e}");
    }
}
