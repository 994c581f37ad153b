//! Small dense kernels on n × n column-major slices (entry (i, j) at `i + j·n`), allocation-free:
//! products A·B and A·Bᵀ (column updates, no dot products), transposes, congruences T X Tᵀ,
//! Cholesky, triangular inverse, Jordan product.
//!
//! Written for the block sizes of LMI problems (1 ≤ n ≤ ~40): plain loops whose innermost index
//! runs down a column, so the compiler vectorises them, instantiated with compile-time sizes for
//! the block sizes of pathfmu's LMIs ([`by_size`]); deterministic (fixed summation order, the
//! same operations in the same order whether the size is a constant or not, so the result does
//! not depend on which sizes are instantiated).

/// Calls `$f::<N>(args)` with N = n for the block sizes of pathfmu's LMIs — 1 (linear
/// inequalities), 4, 5 and 8 (the paper's design: 8 × 8 vertex LMIs, 4 × 4 and 5 × 5 bounds), 7,
/// 8 and 11 (the actuator-aware design: Q, the step-2 gain bounds, the 11 × 11 reduced
/// bounded-real LMIs) — so that the compiler sees the loop bounds (full unrolling and
/// vectorisation), and N = 0 (size taken from the `n` argument) otherwise. Each kernel starts
/// with `let n = size::<N>(n);`. Every arm is a copy of every kernel in the FMU binary, which
/// has a size budget: sizes that no pathfmu problem has (2, 3, 6) take the generic arm.
/// Measured (`cargo run --release -p control --example synthesis_timing`): the 11 arm takes the
/// actuator-aware solve from 170 to 124 ms (minima of 5 rounds, 2 shared cores, load ≈ 4).
macro_rules! by_size {
    ($n:expr, $f:ident ( $($arg:expr),* $(,)? )) => {
        match $n {
            1 => $f::<1>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            7 => $f::<7>($($arg),*),
            8 => $f::<8>($($arg),*),
            11 => $f::<11>($($arg),*),
            _ => $f::<0>($($arg),*),
        }
    };
}
pub(crate) use by_size;

/// The block size: the constant N if it is set, the run-time n otherwise.
#[inline(always)]
pub(crate) const fn size<const N: usize>(n: usize) -> usize {
    if N == 0 { n } else { N }
}

/// C = A·B.
pub(crate) fn mul(n: usize, a: &[f64], b: &[f64], c: &mut [f64]) {
    by_size!(n, mul_k(n, a, b, c))
}

#[inline(always)]
fn mul_k<const N: usize>(n: usize, a: &[f64], b: &[f64], c: &mut [f64]) {
    let n = size::<N>(n);
    let (a, b, c) = (&a[..n * n], &b[..n * n], &mut c[..n * n]);
    for j in 0..n {
        let cj = &mut c[j * n..(j + 1) * n];
        cj.fill(0.0);
        for k in 0..n {
            let bkj = b[k + j * n];
            let ak = &a[k * n..(k + 1) * n];
            for i in 0..n {
                cj[i] += ak[i] * bkj;
            }
        }
    }
}

/// C = A·Bᵀ.
#[cfg(test)]
pub(crate) fn mul_nt(n: usize, a: &[f64], b: &[f64], c: &mut [f64]) {
    by_size!(n, mul_nt_k(n, a, b, c))
}

#[inline(always)]
fn mul_nt_k<const N: usize>(n: usize, a: &[f64], b: &[f64], c: &mut [f64]) {
    let n = size::<N>(n);
    let (a, b, c) = (&a[..n * n], &b[..n * n], &mut c[..n * n]);
    for j in 0..n {
        let cj = &mut c[j * n..(j + 1) * n];
        cj.fill(0.0);
        for k in 0..n {
            let bjk = b[j + k * n];
            let ak = &a[k * n..(k + 1) * n];
            for i in 0..n {
                cj[i] += ak[i] * bjk;
            }
        }
    }
}

/// out = Aᵀ.
pub(crate) fn transpose(n: usize, a: &[f64], out: &mut [f64]) {
    by_size!(n, transpose_k(n, a, out))
}

#[inline(always)]
fn transpose_k<const N: usize>(n: usize, a: &[f64], out: &mut [f64]) {
    let n = size::<N>(n);
    let (a, out) = (&a[..n * n], &mut out[..n * n]);
    for j in 0..n {
        for i in 0..n {
            out[j + i * n] = a[i + j * n];
        }
    }
}

/// Σ a_i b_i.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Replaces x by its symmetric part (x + xᵀ)/2.
pub(crate) fn symmetrise(n: usize, x: &mut [f64]) {
    by_size!(n, symmetrise_k(n, x))
}

#[inline(always)]
fn symmetrise_k<const N: usize>(n: usize, x: &mut [f64]) {
    let n = size::<N>(n);
    let x = &mut x[..n * n];
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (x[i + j * n] + x[j + i * n]);
            x[i + j * n] = v;
            x[j + i * n] = v;
        }
    }
}

/// out = T·X·Tᵀ (X symmetric; the result is symmetrised). `tmp` is n² scratch.
pub(crate) fn congruence(n: usize, t: &[f64], x: &[f64], out: &mut [f64], tmp: &mut [f64]) {
    by_size!(n, congruence_k(n, t, x, out, tmp))
}

#[inline(always)]
fn congruence_k<const N: usize>(n: usize, t: &[f64], x: &[f64], out: &mut [f64], tmp: &mut [f64]) {
    mul_k::<N>(n, t, x, tmp);
    mul_nt_k::<N>(n, tmp, t, out);
    symmetrise_k::<N>(n, out);
}

/// In-place Cholesky A = L·Lᵀ of a symmetric positive definite A (lower triangle used); on
/// success the lower triangle holds L and the strict upper triangle is zeroed. Returns `false`
/// if a pivot is not positive and finite.
pub(crate) fn cholesky(n: usize, a: &mut [f64]) -> bool {
    by_size!(n, cholesky_k(n, a))
}

#[inline(always)]
fn cholesky_k<const N: usize>(n: usize, a: &mut [f64]) -> bool {
    let n = size::<N>(n);
    let a = &mut a[..n * n];
    for j in 0..n {
        let mut d = a[j + j * n];
        for k in 0..j {
            let l = a[j + k * n];
            d -= l * l;
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j + j * n] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut v = a[i + j * n];
            for k in 0..j {
                v -= a[i + k * n] * a[j + k * n];
            }
            a[i + j * n] = v * inv;
        }
        for i in 0..j {
            a[i + j * n] = 0.0;
        }
    }
    true
}

/// out = L⁻¹ for lower-triangular L (the strict upper triangle of `out` is zeroed).
pub(crate) fn lower_inverse(n: usize, l: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for j in 0..n {
        // Column j of L⁻¹: forward substitution of L y = e_j.
        out[j + j * n] = 1.0 / l[j + j * n];
        for i in j + 1..n {
            let mut v = 0.0;
            for k in j..i {
                v -= l[i + k * n] * out[k + j * n];
            }
            out[i + j * n] = v / l[i + i * n];
        }
    }
}

/// out = (A·B + B·A)/2 for symmetric A, B (the Jordan product of the PSD cone). `tmp` is n².
pub(crate) fn jordan(n: usize, a: &[f64], b: &[f64], out: &mut [f64], tmp: &mut [f64]) {
    by_size!(n, jordan_k(n, a, b, out, tmp))
}

#[inline(always)]
fn jordan_k<const N: usize>(n: usize, a: &[f64], b: &[f64], out: &mut [f64], tmp: &mut [f64]) {
    mul_k::<N>(n, a, b, tmp);
    let n = size::<N>(n);
    let (out, tmp) = (&mut out[..n * n], &tmp[..n * n]);
    for j in 0..n {
        for i in 0..n {
            out[i + j * n] = 0.5 * (tmp[i + j * n] + tmp[j + i * n]);
        }
    }
}

/// Largest |entry|.
pub(crate) fn amax(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn spd(n: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed;
        let a = DMatrix::from_fn(n, n, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        });
        &a * a.transpose() + DMatrix::identity(n, n) * 0.1
    }

    #[test]
    fn products_and_congruences_match_nalgebra() {
        let n = 5;
        let (a, b) = (spd(n, 1), spd(n, 2));
        let t = DMatrix::from_fn(n, n, |i, j| (i as f64 - 2.0 * j as f64).sin());
        let mut c = vec![0.0; n * n];
        let mut tmp = vec![0.0; n * n];
        mul(n, a.as_slice(), t.as_slice(), &mut c);
        assert!((DMatrix::from_column_slice(n, n, &c) - &a * &t).amax() < 1e-14);
        mul_nt(n, a.as_slice(), t.as_slice(), &mut c);
        assert!((DMatrix::from_column_slice(n, n, &c) - &a * t.transpose()).amax() < 1e-14);
        transpose(n, t.as_slice(), &mut c);
        assert_eq!(DMatrix::from_column_slice(n, n, &c), t.transpose());
        congruence(n, t.as_slice(), b.as_slice(), &mut c, &mut tmp);
        let r = &t * &b * t.transpose();
        assert!((DMatrix::from_column_slice(n, n, &c) - r).amax() < 1e-13);
    }

    #[test]
    fn cholesky_and_inverse() {
        let n = 6;
        let a = spd(n, 3);
        let mut l = a.as_slice().to_vec();
        assert!(cholesky(n, &mut l));
        let lm = DMatrix::from_column_slice(n, n, &l);
        assert!((&lm * lm.transpose() - &a).amax() < 1e-13);
        let mut li = vec![0.0; n * n];
        lower_inverse(n, &l, &mut li);
        let lim = DMatrix::from_column_slice(n, n, &li);
        assert!((&lim * &lm - DMatrix::identity(n, n)).amax() < 1e-12);
        let mut bad = (-a).as_slice().to_vec();
        assert!(!cholesky(n, &mut bad));
    }
}
