//! `atan`, `sin`, `cos` and `exp` of several values at once, to within 2 units in the last
//! place (ulp) of the standard library's result.
//!
//! The two-track model evaluates 32 arc tangents, 16 sines and cosines and 8 exponentials per
//! derivative evaluation (four Magic Formula tyres, [`crate::tyre`]). The platform's libm
//! evaluates them one call at a time; the functions here take blocks of four lanes ([`F4`]) and
//! run the same branch-free arithmetic on every lane, so that the compiler keeps two lanes per
//! SSE2 register (the x86_64 baseline, no wider instruction set required) and the processor
//! overlaps the independent lanes.
//!
//! Every function is a range reduction followed by a polynomial:
//!
//! - [`atan`]: |x| is mapped onto t ∈ \[−tan(π/8), tan(π/8)\] with one division,
//!   atan x = k·π/4 + atan t (t = x, (x − 1)/(x + 1) or −1/x), then
//!   atan t = t + t·s·P(s), s = t², with P of degree 10: the Chebyshev interpolant of
//!   (atan(√s)/√s − 1)/s on \[0, tan²(π/8)\], computed in 60-digit arithmetic by
//!   `fit_atan.py` in this directory (approximation error 0.032·2⁻⁵² relative);
//! - [`sin`], [`cos`]: |x| = m·π/2 + ψ with |ψ| ≤ π/2, m even for sin and odd for cos (π/2 in
//!   three parts, exact products for |m| < 2²⁰), so that both are ± sin ψ: one Taylor series of
//!   sin ψ to ψ²¹ (truncation below 1.3e-18) for every element; when every lane has |x| ≤ π (the
//!   tyre's angles), ψ is simply |x|, π − |x| or π/2 − |x| with two-part constants;
//! - [`exp`]: x = n·ln 2 + r with |r| ≤ ln 2/2 (ln 2 in two parts), the Taylor series of eʳ to
//!   r¹³ (truncation 6e-18 relative) and the exact scaling by 2ⁿ.
//!
//! Arguments outside the reduced ranges' validity (|x| > 1e5 for sin/cos, x outside
//! \[−708, 709\] for exp, NaN, ±∞) are passed to the standard library element by element, so
//! the functions are defined and accurate everywhere. Odd functions are exactly odd
//! (atan(−x) = −atan(x), sin(−x) = −sin(x)) and cos is exactly even, as with libm, so mirrored
//! manoeuvres stay exact mirrors.
//!
//! Accuracy: the largest errors against the standard library over the whole domain are
//! measured by `vehicle/tests/fast_math_accuracy.rs` (and quoted in `docs/plant.md`).

mod lanes;

pub use lanes::{F4, M4, U4};

use std::f64::consts::{FRAC_1_PI, FRAC_PI_2, FRAC_PI_4, LOG2_E, PI};

/// 1.5·2⁵²: adding and subtracting it rounds |x| < 2⁵¹ to the nearest integer (ties to even),
/// and the low bits of the sum hold that integer in two's complement.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// tan(π/8) = √2 − 1.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
/// tan(3π/8) = √2 + 1.
const TAN_3PI_8: f64 = 2.414_213_562_373_095;
/// π/4 − `FRAC_PI_4` (the part of π/4 that `FRAC_PI_4` rounds off; twice it is the part of π/2
/// that `FRAC_PI_2` = 2·`FRAC_PI_4` rounds off).
const FRAC_PI_4_LO: f64 = 3.061_616_997_868_383e-17;

/// P(s) of [`atan`], lowest order first (`fit_atan.py`, 11 Chebyshev nodes on
/// \[0, tan²(π/8)\]); the series it approximates is −1/3 + s/5 − s²/7 + …
const ATAN_P: [f64; 11] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_955_2,
    -0.142_857_142_846_665_42,
    0.111_111_110_152_563_61,
    -0.090_909_045_781_239_03,
    0.076_921_831_908_260_87,
    -0.066_645_114_473_819_48,
    0.058_581_489_128_022_1,
    -0.050_854_497_379_402_6,
    0.039_231_658_295_587_19,
    -0.019_176_887_119_062_26,
];

/// π/2 in three parts: `PIO2_1` and `PIO2_2` have 33 significant bits, so m·`PIO2_1` and
/// m·`PIO2_2` are exact for |m| < 2²⁰; `PIO2_3` is the rest rounded to double (the sum is π/2
/// to 1e-37).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// Largest |x| reduced here by [`sin`] and [`cos`] (m < 2¹⁷); larger arguments use `std`.
const TRIG_MAX: f64 = 1e5;
/// π/2 − `FRAC_PI_2` and π − `PI`: with them, π/2 − a and π − a are correctly rounded for
/// a ∈ \[π/4, π\] and \[π/2, π\] (the first subtraction is exact).
const FRAC_PI_2_LO: f64 = 6.123_233_995_736_766e-17;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

/// ln 2 in two parts: `LN2_HI` has 42 significant bits, so n·`LN2_HI` is exact for |n| < 2¹¹.
const LN2_HI: f64 = 0.693_147_180_559_890_3;
const LN2_LO: f64 = 5.497_923_018_708_371e-14;
/// Range of x for which [`exp`] scales by a normal 2ⁿ (n in \[−1021, 1023\]).
const EXP_MIN: f64 = -708.0;
const EXP_MAX: f64 = 709.0;

/// n! as f64 (exact for n ≤ 22: every product stays representable).
const fn factorial(n: u32) -> f64 {
    let mut f = 1.0;
    let mut k = 2;
    while k <= n {
        f *= k as f64;
        k += 1;
    }
    f
}

/// Taylor coefficients (−1)ᵏ/(2k+1)! of (sin ψ − ψ)/ψ³ in powers s = ψ², k = 1..10 (to ψ²¹).
const SIN_C: [f64; 10] = {
    let mut c = [0.0; 10];
    let mut k = 0;
    while k < 10 {
        let sign = if k % 2 == 0 { -1.0 } else { 1.0 };
        c[k] = sign / factorial(2 * k as u32 + 3);
        k += 1;
    }
    c
};

/// Taylor coefficients 1/k! of eʳ, k = 0..13.
const EXP_C: [f64; 14] = {
    let mut c = [0.0; 14];
    let mut k = 0;
    while k < 14 {
        c[k] = 1.0 / factorial(k as u32);
        k += 1;
    }
    c
};

/// `f` of every block.
#[inline(always)]
fn map<const M: usize>(x: &[F4; M], f: impl Fn(F4) -> F4) -> [F4; M] {
    std::array::from_fn(|j| f(x[j]))
}

/// Σ c\[k\] xᵏ of every lane as E(x²) + x·O(x²), the even and odd coefficients each by
/// Horner's scheme. Each step runs over all blocks before the next one starts, so that the
/// processor has 4·M independent operations at hand instead of waiting for one chain.
#[inline(always)]
fn poly<const K: usize, const M: usize>(c: &[f64; K], x: &[F4; M]) -> [F4; M] {
    let x2 = map(x, |v| v * v);
    let last_even = (K - 1) & !1;
    let last_odd = (K - 2) | 1;
    let mut even = [F4::splat(c[last_even]); M];
    let mut odd = [F4::splat(c[last_odd]); M];
    let mut k = last_even;
    while k >= 2 {
        k -= 2;
        for j in 0..M {
            even[j] = even[j] * x2[j] + c[k];
        }
    }
    let mut k = last_odd;
    while k >= 3 {
        k -= 2;
        for j in 0..M {
            odd[j] = odd[j] * x2[j] + c[k];
        }
    }
    std::array::from_fn(|j| even[j] + x[j] * odd[j])
}

/// Arc tangent of every lane, results in \[−π/2, π/2\] (see the module docs).
#[inline(always)]
pub fn atan<const M: usize>(x: [F4; M]) -> [F4; M] {
    let mut y = x;
    for b in &mut y {
        *b = atan_block([*b])[0];
    }
    y
}

#[inline(always)]
fn atan_block<const M: usize>(x: [F4; M]) -> [F4; M] {
    let a = map(&x, F4::abs);
    // |x| > tan(3π/8): t = −1/|x|, + π/2; |x| > tan(π/8): t = (|x| − 1)/(|x| + 1), + π/4;
    // else t = |x|.
    let big = a.map(|a| a.gt(F4::splat(TAN_3PI_8)));
    let mid = a.map(|a| a.gt(F4::splat(TAN_PI_8)));
    let t: [F4; M] = std::array::from_fn(|j| {
        let (a, big, mid) = (a[j], big[j], mid[j]);
        big.select(F4::splat(-1.0), a - mid.and(F4::splat(1.0))) / big.select(a, 1.0 + mid.and(a))
    });
    let s = map(&t, |t| t * t);
    let p = poly(&ATAN_P, &s);
    std::array::from_fn(|j| {
        let quarter = F4::splat(FRAC_PI_4);
        let quarter_lo = F4::splat(FRAC_PI_4_LO);
        let hi = mid[j].and(quarter) + big[j].and(quarter);
        let lo = mid[j].and(quarter_lo) + big[j].and(quarter_lo);
        let t = t[j];
        (hi + (t + (t * s[j] * p[j] + lo))).copysign(x[j])
    })
}

/// sin ψ for |ψ| ≤ π/2 (odd Taylor series, [`SIN_C`]).
#[inline(always)]
fn sin_reduced<const M: usize>(psi: &[F4; M]) -> [F4; M] {
    let s = map(psi, |p| p * p);
    let p = poly(&SIN_C, &s);
    std::array::from_fn(|j| psi[j] + psi[j] * s[j] * p[j])
}

/// sin of the lanes of `x` where `cos` is clear, cos where it is set.
///
/// For |x| ≤ π (every lane), with a = |x|: sin x = ±sin ψ with ψ = a or π − a, cos x = sin ψ
/// with ψ = π/2 − a. Otherwise a + (π/2 where cos) = k·π + ψ with |ψ| ≤ π/2, i.e.
/// ψ = a − m·π/2, m = 2k (sin) or 2k − 1 (cos), and the result is (−1)ᵏ sin ψ. Either way one
/// odd polynomial serves both functions; the sine then takes the sign of x, the cosine does not.
#[inline(always)]
pub fn sin_or_cos<const M: usize>(x: [F4; M], cos: [M4; M]) -> [F4; M] {
    let mut y = x;
    for (b, cos) in y.iter_mut().zip(cos) {
        *b = sin_or_cos_block([*b], [cos])[0];
    }
    y
}

#[inline(always)]
fn sin_or_cos_block<const M: usize>(x: [F4; M], cos: [M4; M]) -> [F4; M] {
    let a = map(&x, F4::abs);
    let pi = F4::splat(PI);
    // NaN fails the comparison and takes the general path (and there `std`).
    let near = a.iter().all(|a| a.le(pi).all());
    let sign_x: [U4; M] = std::array::from_fn(|j| {
        // The sign of x for the sine lanes.
        let not_cos = U4(cos[j].0.map(|m| !m));
        x[j].to_bits().and(U4::splat(1 << 63)).and(not_cos)
    });
    if near {
        let psi: [F4; M] = std::array::from_fn(|j| {
            let a = a[j];
            let from_pi = (pi - a) + PI_LO;
            let from_half_pi = (F4::splat(FRAC_PI_2) - a) + FRAC_PI_2_LO;
            let sin_psi = a.gt(F4::splat(FRAC_PI_2)).select(from_pi, a);
            cos[j].select(from_half_pi, sin_psi)
        });
        let y = sin_reduced(&psi);
        return std::array::from_fn(|j| F4::from_bits(y[j].to_bits() ^ sign_x[j]));
    }
    let half: [F4; M] = std::array::from_fn(|j| cos[j].and(F4::splat(0.5)));
    let shifted: [F4; M] = std::array::from_fn(|j| (a[j] * FRAC_1_PI + half[j]) + ROUND_MAGIC);
    let psi: [F4; M] = std::array::from_fn(|j| {
        let m = 2.0 * (shifted[j] - ROUND_MAGIC) - 2.0 * half[j];
        ((a[j] - m * PIO2_1) - m * PIO2_2) - m * PIO2_3
    });
    let y = sin_reduced(&psi);
    let mut out: [F4; M] = std::array::from_fn(|j| {
        // (−1)ᵏ from the lowest bit of k.
        let flip = shifted[j].to_bits().and(U4::splat(1)).shift_left(63);
        F4::from_bits(y[j].to_bits() ^ flip ^ sign_x[j])
    });
    if !a.iter().all(|a| a.le(F4::splat(TRIG_MAX)).all()) {
        for j in 0..M {
            out[j] = std_outside(x[j], out[j], cos[j], |v| v.abs() <= TRIG_MAX);
        }
    }
    out
}

/// `fast` where `inside` holds, else sin or cos (where `cos` is set) from `std`. Kept out of line and cold: the compiler would otherwise evaluate the
/// `std` calls speculatively for every lane.
#[cold]
#[inline(never)]
fn std_outside(x: F4, fast: F4, cos: M4, inside: impl Fn(f64) -> bool) -> F4 {
    F4(std::array::from_fn(|i| {
        let v = x.0[i];
        if inside(v) {
            fast.0[i]
        } else if cos.0[i] == 0 {
            v.sin()
        } else {
            v.cos()
        }
    }))
}

/// [`std_outside`] for the exponential.
#[cold]
#[inline(never)]
fn std_exp_outside(x: F4, fast: F4, inside: impl Fn(f64) -> bool) -> F4 {
    F4(std::array::from_fn(|i| {
        let v = x.0[i];
        if inside(v) { fast.0[i] } else { v.exp() }
    }))
}

/// Sine of every lane.
#[inline(always)]
pub fn sin<const M: usize>(x: [F4; M]) -> [F4; M] {
    sin_or_cos(x, [M4::default(); M])
}

/// Cosine of every lane.
#[inline(always)]
pub fn cos<const M: usize>(x: [F4; M]) -> [F4; M] {
    sin_or_cos(x, [M4([!0; 4]); M])
}

/// (sin x, cos x) of one value, as [`sin`] and [`cos`] compute them.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let [F4([s, c, ..])] = sin_or_cos([F4::splat(x)], [M4([0, !0, 0, !0])]);
    (s, c)
}

/// Exponential of every lane, with `std` for the arguments the reduction does not cover.
#[inline(always)]
pub fn exp<const M: usize>(x: [F4; M]) -> [F4; M] {
    let mut y = x;
    for b in &mut y {
        *b = exp_block([*b])[0];
    }
    y
}

#[inline(always)]
fn exp_block<const M: usize>(x: [F4; M]) -> [F4; M] {
    // x = n ln 2 + r; the low bits of `shifted` hold n.
    let shifted = map(&x, |x| x * LOG2_E + ROUND_MAGIC);
    let r: [F4; M] = std::array::from_fn(|j| {
        let n = shifted[j] - ROUND_MAGIC;
        (x[j] - n * LN2_HI) - n * LN2_LO
    });
    let p = poly(&EXP_C, &r);
    let mut out: [F4; M] = std::array::from_fn(|j| {
        // 2ⁿ: the biased exponent n + 1023 goes to bits 52..63.
        p[j] * F4::from_bits(
            shifted[j]
                .to_bits()
                .wrapping_add(U4::splat(1023))
                .shift_left(52),
        )
    });
    let covered = |v: f64| (EXP_MIN..=EXP_MAX).contains(&v);
    if !x.iter().all(|b| b.0.iter().all(|&v| covered(v))) {
        for j in 0..M {
            out[j] = std_exp_outside(x[j], out[j], covered);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(f: fn([F4; 1]) -> [F4; 1], x: f64) -> f64 {
        f([F4::splat(x)])[0].0[0]
    }

    #[test]
    fn special_values_follow_std() {
        for x in [0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e-300] {
            assert_eq!(one(atan, x).to_bits(), x.atan().to_bits(), "atan {x}");
        }
        assert!(one(atan, f64::NAN).is_nan());
        assert_eq!(one(sin, -0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(one(cos, 0.0), 1.0);
        for x in [f64::NAN, f64::INFINITY, 1e6, -3e5] {
            assert_eq!(one(sin, x).to_bits(), x.sin().to_bits(), "sin {x}");
            assert_eq!(one(cos, x).to_bits(), x.cos().to_bits(), "cos {x}");
        }
        assert_eq!(one(exp, 0.0), 1.0);
        for x in [f64::NEG_INFINITY, -800.0, 710.0, f64::INFINITY] {
            assert_eq!(one(exp, x).to_bits(), x.exp().to_bits(), "exp {x}");
        }
        assert!(one(exp, f64::NAN).is_nan());
        let (s, c) = sin_cos(0.3);
        assert_eq!((s, c), (one(sin, 0.3), one(cos, 0.3)));
    }

    #[test]
    fn odd_and_even_exactly() {
        for i in 0..2000 {
            let x = (i as f64 * 0.731).powf(1.3) * 1e-2;
            assert_eq!(one(atan, -x), -one(atan, x));
            assert_eq!(one(sin, -x), -one(sin, x));
            assert_eq!(one(cos, -x), one(cos, x));
        }
    }

    #[test]
    fn taylor_coefficients() {
        assert_eq!(SIN_C[0], -1.0 / 6.0);
        assert_eq!(EXP_C[13], 1.0 / 6_227_020_800.0);
    }
}
