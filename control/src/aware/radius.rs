//! The spectral radius of a real square matrix from its eigenvalues alone, for the sampled-loop
//! grid of the verification ([`super::certificate`]), where it is computed some thousands of
//! times per synthesis.
//!
//! Householder reduction to upper Hessenberg form, then Francis double-shift QR steps on the
//! active (unreduced) window, deflating 1×1 and 2×2 blocks from its bottom (Golub & Van Loan,
//! Matrix Computations, 4th ed., §7.4.2 (Hessenberg reduction), §7.5.5 (the Francis step),
//! §7.5.6 (deflation)). Unlike a real Schur decomposition (what [`crate::eigen`] computes with
//! nalgebra), neither the orthogonal factor nor the parts of the matrix outside the active window
//! are updated: only the eigenvalues are needed, at about a third of the work, and without
//! allocating per QR step.
//!
//! The iteration is capped as in [`crate::eigen`] ([`crate::eigen::MAX_SWEEPS`] steps per row);
//! [`spectral_radius`] returns `None` when the cap is hit or the input is not finite, and the
//! caller then asks [`crate::eigen::spectral_radius`] (which tries the transpose and returns +∞
//! when that fails too), so a matrix is never judged on an unconverged iteration.

use nalgebra::DMatrix;

use crate::eigen::MAX_SWEEPS;

/// max |λ| of the square matrix `a`, or `None` (not square, not finite, or the QR iteration did
/// not converge within the cap).
pub fn spectral_radius(a: &DMatrix<f64>) -> Option<f64> {
    let n = a.nrows();
    if n != a.ncols() || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some(0.0);
    }
    // Row-major copy: h[i * n + j] = a(i, j).
    let mut h = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            h[i * n + j] = a[(i, j)];
        }
    }
    hessenberg(n, &mut h);
    hessenberg_radius(n, &mut h)
}

/// In-place reduction of the row-major n × n `h` to upper Hessenberg form by Householder
/// similarity transformations (entries below the subdiagonal set to zero). Both applications
/// run along rows (the storage order).
fn hessenberg(n: usize, h: &mut [f64]) {
    let mut v = vec![0.0; n];
    let mut s = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        let norm = (k + 1..n).map(|i| h[i * n + k].powi(2)).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let x0 = h[(k + 1) * n + k];
        let alpha = if x0 > 0.0 { -norm } else { norm };
        let m = n - k - 1;
        let v = &mut v[..m];
        v[0] = x0 - alpha;
        for i in k + 2..n {
            v[i - k - 1] = h[i * n + k];
        }
        let beta = 2.0 / v.iter().map(|x| x * x).sum::<f64>();
        // Left, rows k+1.., columns k+1..: s = β vᵀ H, H −= v s (column k becomes (α, 0, …)).
        let s = &mut s[..m];
        s.fill(0.0);
        for (t, &vt) in v.iter().enumerate() {
            let row = &h[(k + 1 + t) * n + k + 1..(k + 2 + t) * n];
            for (sj, hj) in s.iter_mut().zip(row) {
                *sj += vt * hj;
            }
        }
        for (t, &vt) in v.iter().enumerate() {
            let row = &mut h[(k + 1 + t) * n + k + 1..(k + 2 + t) * n];
            let f = beta * vt;
            for (hj, sj) in row.iter_mut().zip(s.iter()) {
                *hj -= f * sj;
            }
        }
        h[(k + 1) * n + k] = alpha;
        for i in k + 2..n {
            h[i * n + k] = 0.0;
        }
        // Right: all rows, columns k+1...
        for i in 0..n {
            let row = &mut h[i * n + k + 1..(i + 1) * n];
            let d = beta * row.iter().zip(v.iter()).map(|(a, b)| a * b).sum::<f64>();
            for (x, vj) in row.iter_mut().zip(v.iter()) {
                *x -= d * vj;
            }
        }
    }
}

/// max |λ| of a real 2 × 2 block [a, b; c, d].
fn block_radius(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let mid = 0.5 * (a + d);
    let p = 0.5 * (a - d);
    let disc = p * p + b * c;
    if disc >= 0.0 {
        // Real pair mid ± √disc.
        mid.abs() + disc.sqrt()
    } else {
        // Complex pair: |λ|² = mid² − disc = ad − bc.
        (mid * mid - disc).sqrt()
    }
}

/// Applies the reflector I − β v vᵀ (v of length 2 or 3) from the left to rows r0.. in the
/// columns c_lo..=c_hi.
fn reflect_rows(
    n: usize,
    h: &mut [f64],
    r0: usize,
    v: &[f64],
    beta: f64,
    c_lo: usize,
    c_hi: usize,
) {
    let w = c_hi + 1 - c_lo;
    let (top, rest) = h[r0 * n..].split_at_mut(n);
    let (mid, rest) = rest.split_at_mut(n);
    let a = &mut top[c_lo..c_lo + w];
    let b = &mut mid[c_lo..c_lo + w];
    if v.len() == 3 {
        let c = &mut rest[c_lo..c_lo + w];
        let (v0, v1, v2) = (beta * v[0], beta * v[1], beta * v[2]);
        for ((x, y), z) in a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut()) {
            let s = v[0] * *x + v[1] * *y + v[2] * *z;
            *x -= s * v0;
            *y -= s * v1;
            *z -= s * v2;
        }
    } else {
        let (v0, v1) = (beta * v[0], beta * v[1]);
        for (x, y) in a.iter_mut().zip(b.iter_mut()) {
            let s = v[0] * *x + v[1] * *y;
            *x -= s * v0;
            *y -= s * v1;
        }
    }
}

/// Applies the reflector I − β v vᵀ from the right to columns c0.. of the rows r_lo..=r_hi.
fn reflect_cols(
    n: usize,
    h: &mut [f64],
    c0: usize,
    v: &[f64],
    beta: f64,
    r_lo: usize,
    r_hi: usize,
) {
    let bv: [f64; 3] = std::array::from_fn(|t| if t < v.len() { beta * v[t] } else { 0.0 });
    for i in r_lo..=r_hi {
        let row = &mut h[i * n + c0..i * n + c0 + v.len()];
        let s: f64 = row.iter().zip(v).map(|(a, b)| a * b).sum();
        for (x, b) in row.iter_mut().zip(bv) {
            *x -= s * b;
        }
    }
}

/// The reflector (v, β) with (I − β v vᵀ) x = (α, 0, …); β = 0 when x is already so.
fn house(x: &[f64], v: &mut [f64]) -> (f64, f64) {
    let tail: f64 = x[1..].iter().map(|t| t * t).sum();
    let norm = (x[0] * x[0] + tail).sqrt();
    if tail == 0.0 || norm == 0.0 {
        v[..x.len()].fill(0.0);
        return (0.0, x[0]);
    }
    let alpha = if x[0] > 0.0 { -norm } else { norm };
    v[0] = x[0] - alpha;
    v[1..x.len()].copy_from_slice(&x[1..]);
    let beta = 2.0 / (v[0] * v[0] + tail);
    (beta, alpha)
}

/// max |λ| of the upper Hessenberg row-major `h` (overwritten), `None` past the step cap.
fn hessenberg_radius(n: usize, h: &mut [f64]) -> Option<f64> {
    let norm = h.iter().map(|x| x.abs()).fold(0.0f64, f64::max);
    let cap = MAX_SWEEPS * n;
    let mut steps = 0usize;
    // Steps left before an exceptional shift (every 10 steps without a deflation).
    let mut until_exceptional = 10usize;
    let mut rho = 0.0f64;
    let mut hi = n - 1;
    let mut v = [0.0f64; 3];
    loop {
        // The active window [lo, hi]: h[lo][lo−1] negligible (or lo = 0).
        let mut lo = hi;
        while lo > 0 {
            let sub = h[lo * n + lo - 1].abs();
            let mut s = h[(lo - 1) * n + lo - 1].abs() + h[lo * n + lo].abs();
            if s == 0.0 {
                s = norm;
            }
            if sub <= f64::EPSILON * s || sub < f64::MIN_POSITIVE {
                h[lo * n + lo - 1] = 0.0;
                break;
            }
            lo -= 1;
        }
        if lo == hi {
            rho = rho.max(h[hi * n + hi].abs());
            until_exceptional = 10;
            if hi == 0 {
                return Some(rho);
            }
            hi -= 1;
            continue;
        }
        if lo + 1 == hi {
            let (a, b) = (h[lo * n + lo], h[lo * n + hi]);
            let (c, d) = (h[hi * n + lo], h[hi * n + hi]);
            rho = rho.max(block_radius(a, b, c, d));
            until_exceptional = 10;
            if lo == 0 {
                return Some(rho);
            }
            hi = lo - 1;
            continue;
        }
        steps += 1;
        until_exceptional -= 1;
        if steps > cap {
            return None;
        }
        let m = hi;
        let at = |h: &[f64], i: usize, j: usize| h[i * n + j];
        // Double shift: trace and determinant of the trailing 2 × 2, or an exceptional pair
        // every 10 steps without deflation (breaks the cycles the standard shift can enter).
        let (tr, det) = if until_exceptional == 0 {
            until_exceptional = 10;
            let w = at(h, m, m - 1).abs() + at(h, m - 1, m - 2).abs();
            let x = at(h, m, m) + 0.75 * w;
            (2.0 * x, x * x + 0.4375 * w * w)
        } else {
            let (a, b) = (at(h, m - 1, m - 1), at(h, m - 1, m));
            let (c, d) = (at(h, m, m - 1), at(h, m, m));
            (a + d, a * d - b * c)
        };
        // First column of (H − s₁I)(H − s₂I) = H² − tr·H + det·I on the window.
        let l = lo;
        let (h00, h01, h10, h11, h21) = (
            at(h, l, l),
            at(h, l, l + 1),
            at(h, l + 1, l),
            at(h, l + 1, l + 1),
            at(h, l + 2, l + 1),
        );
        let mut x = [
            h00 * h00 + h01 * h10 - tr * h00 + det,
            h10 * (h00 + h11 - tr),
            h10 * h21,
        ];
        // Chase the bulge down the window with 3-element reflectors, then a 2-element one.
        for k in l..=m - 2 {
            let (beta, alpha) = house(&x, &mut v);
            if beta != 0.0 {
                let c_first = if k > l { k - 1 } else { l };
                reflect_rows(n, h, k, &v, beta, c_first, m);
                if k > l {
                    h[k * n + k - 1] = alpha;
                    h[(k + 1) * n + k - 1] = 0.0;
                    h[(k + 2) * n + k - 1] = 0.0;
                }
                reflect_cols(n, h, k, &v, beta, l, (k + 3).min(m));
            }
            x[0] = at(h, k + 1, k);
            x[1] = at(h, k + 2, k);
            if k + 3 <= m {
                x[2] = at(h, k + 3, k);
            }
        }
        let (beta, alpha) = house(&x[..2], &mut v);
        if beta != 0.0 {
            reflect_rows(n, h, m - 1, &v[..2], beta, m - 2, m);
            h[(m - 1) * n + m - 2] = alpha;
            h[m * n + m - 2] = 0.0;
            reflect_cols(n, h, m - 1, &v[..2], beta, l, m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: &DMatrix<f64>) {
        let reference = crate::eigen::spectral_radius(a);
        let fast = spectral_radius(a).expect("converges");
        let scale = a.amax().max(1.0);
        assert!(
            (fast - reference).abs() <= 1e-12 * scale,
            "n = {}: {fast} vs {reference}",
            a.nrows()
        );
    }

    #[test]
    fn matches_the_real_schur_form_on_random_and_structured_matrices() {
        let mut s: u64 = 11;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [1, 2, 3, 4, 5, 7, 9, 13, 16, 20] {
            for _ in 0..20 {
                check(&DMatrix::from_fn(n, n, |_, _| u()));
            }
        }
        // A rotation (complex pair), a Jordan-like triangular matrix, a companion-like shift
        // register, a diagonal one and a permutation (all |λ| = 1, a cycle for plain
        // shifts).
        check(&DMatrix::from_row_slice(2, 2, &[0.0, -0.5, 0.5, 0.0]));
        check(&DMatrix::from_row_slice(
            3,
            3,
            &[-1.0, 4.0, 2.0, 0.0, -2.0, 7.0, 0.0, 0.0, 0.25],
        ));
        let mut shift = DMatrix::zeros(8, 8);
        for i in 1..8 {
            shift[(i, i - 1)] = 1.0;
        }
        shift[(0, 7)] = 0.3;
        shift[(0, 0)] = 0.9;
        check(&shift);
        // (nalgebra's Schur iteration does not converge on a zero matrix: +∞ there.)
        assert_eq!(spectral_radius(&DMatrix::zeros(4, 4)), Some(0.0));
        check(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            0.3, -1.2, 0.7, 0.0,
        ])));
        let mut perm = DMatrix::zeros(6, 6);
        for i in 0..6 {
            perm[((i + 1) % 6, i)] = 1.0;
        }
        // (nor on this permutation: +∞ there; its eigenvalues are the sixth roots of unity.)
        let r = spectral_radius(&perm).expect("converges");
        assert!((r - 1.0).abs() < 1e-12, "{r}");
    }

    #[test]
    fn matches_the_real_schur_form_on_sampled_closed_loops() {
        use crate::aware::sampled::{FrozenPlant, closed_loop};
        use crate::model::actuator::SteeringActuator;
        let told = SteeringActuator {
            tau: 0.1,
            delay: 0.05,
        };
        let k = [-3.1, -7.5, -80.7, -0.32, -3.4, -13.2, -36.5];
        for vx in [8.0, 19.0, 30.0] {
            for (tau, delay) in [(0.1, 0.05), (0.08, 0.025), (0.125, 0.075), (0.2, 0.0)] {
                for cf in [112000.0, 208000.0] {
                    let p = FrozenPlant {
                        vx,
                        m: 1700.0,
                        iz: 2000.0,
                        cf,
                        cr: 103500.0,
                        lf: 1.06,
                        lr: 1.85,
                        actuator: SteeringActuator { tau, delay },
                    };
                    let a = closed_loop(&p, &k, &told, 0.01);
                    let reference = crate::eigen::spectral_radius(&a);
                    assert!(reference.is_finite());
                    let fast = spectral_radius(&a).expect("converges");
                    assert!((fast - reference).abs() < 1e-12, "{fast} vs {reference}");
                }
            }
        }
    }

    #[test]
    fn refuses_what_it_cannot_judge() {
        assert_eq!(spectral_radius(&DMatrix::zeros(2, 3)), None);
        let a = DMatrix::from_row_slice(2, 2, &[f64::NAN, 0.0, 0.0, 1.0]);
        assert_eq!(spectral_radius(&a), None);
    }
}
