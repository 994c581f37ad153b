//! Accuracy of `vehicle::fast_math` against the standard library (the platform's libm).
//!
//! Errors are in units in the last place of the `std` result (ulp = the spacing of doubles at
//! that value). Each function is checked on a dense grid of the argument range the tyre model
//! feeds it and on log-uniformly distributed arguments over the whole domain; the test prints
//! the largest difference of each (`cargo test -p vehicle --test fast_math_accuracy --
//! --nocapture`) and asserts it is at most 2 ulp.
//!
//! Argument ranges of the tyre model (`vehicle::tyre`): the arc tangents take B·x and the
//! curvature-corrected B·x of the Magic Formula, any real number (|B x| reaches hundreds when a
//! wheel locks); the sines and cosines take C·atan(·) with |C| ≤ 1.65 (PCX1), so |x| < 2.6;
//! the exponentials take PKX3·dfz and −PTX3·dfz with dfz ≥ −1, a few units at most.

use vehicle::fast_math::{self, F4};

/// Largest allowed difference [ulp].
const MAX_ULP: f64 = 2.0;

/// Spacing of doubles at `y`.
fn ulp(y: f64) -> f64 {
    let a = y.abs();
    if a < f64::MIN_POSITIVE {
        return f64::from_bits(1);
    }
    f64::from_bits(a.to_bits() + 1) - a
}

/// Deterministic pseudo-random numbers in [0, 1) (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Largest difference [ulp] and its argument of `fast` vs `exact` over `xs`, 8 at a time.
fn worst(xs: &[f64], fast: fn([F4; 2]) -> [F4; 2], exact: fn(f64) -> f64) -> (f64, f64) {
    let mut w = (0.0, 0.0);
    for chunk in xs.chunks_exact(8) {
        let x = [0, 4].map(|k| F4(chunk[k..k + 4].try_into().unwrap()));
        let y = fast(x);
        for (xi, got) in x.iter().flat_map(|b| b.0).zip(y.iter().flat_map(|b| b.0)) {
            let want = exact(xi);
            let d = (got - want).abs() / ulp(want);
            if d > w.0 {
                w = (d, xi);
            }
        }
    }
    w
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// ± 10^u with u uniform in [lo, hi].
fn log_uniform(lo: f64, hi: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|i| {
            let m = 10f64.powf(lo + (hi - lo) * rng.next());
            if i % 2 == 0 { m } else { -m }
        })
        .collect()
}

fn report(name: &str, range: &str, (d, x): (f64, f64)) {
    println!("{name:4} {range:28} largest difference {d:.3} ulp (at x = {x:e})");
    assert!(d <= MAX_ULP, "{name} {range}: {d} ulp at {x:e}");
}

#[test]
fn atan_within_two_ulp() {
    let f = fast_math::atan::<2>;
    report(
        "atan",
        "grid [-200, 200]",
        worst(&grid(-200.0, 200.0, 2_000_000), f, f64::atan),
    );
    report(
        "atan",
        "grid [-3, 3]",
        worst(&grid(-3.0, 3.0, 2_000_000), f, f64::atan),
    );
    report(
        "atan",
        "±10^[-300, 300]",
        worst(&log_uniform(-300.0, 300.0, 1_000_000, 1), f, f64::atan),
    );
}

#[test]
fn sin_cos_within_two_ulp() {
    let (s, c) = (fast_math::sin::<2>, fast_math::cos::<2>);
    let used = grid(-2.7, 2.7, 2_000_000);
    report("sin", "grid [-2.7, 2.7]", worst(&used, s, f64::sin));
    report("cos", "grid [-2.7, 2.7]", worst(&used, c, f64::cos));
    let wide = grid(-1000.0, 1000.0, 2_000_000);
    report("sin", "grid [-1000, 1000]", worst(&wide, s, f64::sin));
    report("cos", "grid [-1000, 1000]", worst(&wide, c, f64::cos));
    let all = log_uniform(-300.0, 300.0, 1_000_000, 2);
    report("sin", "±10^[-300, 300]", worst(&all, s, f64::sin));
    report("cos", "±10^[-300, 300]", worst(&all, c, f64::cos));
}

#[test]
fn exp_within_two_ulp() {
    let f = fast_math::exp::<2>;
    report(
        "exp",
        "grid [-10, 10]",
        worst(&grid(-10.0, 10.0, 2_000_000), f, f64::exp),
    );
    report(
        "exp",
        "grid [-745, 710]",
        worst(&grid(-745.0, 710.0, 2_000_000), f, f64::exp),
    );
}
