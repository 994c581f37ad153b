//! Symmetric eigen-decomposition A = V·diag(w)·Vᵀ of a small dense matrix, allocation-free:
//! Householder reduction to tridiagonal form, then implicit symmetric QR steps with the
//! Wilkinson shift (Golub & Van Loan, Matrix Computations, §8.3), eigenvalues ascending.
//!
//! Used for the Nesterov–Todd scaling (with vectors) and for the step length to the cone
//! boundary (the smallest eigenvalue only).

use crate::dense::{by_size, size};

/// Scratch of one decomposition of size ≤ `cap`.
#[derive(Debug, Clone)]
pub(crate) struct EigWork {
    a: Vec<f64>,
    e: Vec<f64>,
    beta: Vec<f64>,
}

impl EigWork {
    /// Scratch for matrices up to `cap` × `cap`.
    pub fn new(cap: usize) -> Self {
        Self {
            a: vec![0.0; cap * cap],
            e: vec![0.0; cap],
            beta: vec![0.0; cap],
        }
    }

    /// Eigenvalues of the symmetric n × n `x` (column-major) into `w[..n]`, ascending, and, if
    /// `v` is given, the orthonormal eigenvectors into its columns. Returns `false` if the QR
    /// iteration did not converge (never observed; a safeguard) or the input is not finite.
    pub fn decompose(&mut self, n: usize, x: &[f64], w: &mut [f64], v: Option<&mut [f64]>) -> bool {
        if n == 0 {
            return true;
        }
        by_size!(n, decompose_k(self, n, x, w, v))
    }

    /// Smallest eigenvalue of the symmetric n × n `x`; NaN if the iteration fails.
    pub fn min_eigenvalue(&mut self, n: usize, x: &[f64], w: &mut [f64]) -> f64 {
        if self.decompose(n, x, w, None) {
            w[0]
        } else {
            f64::NAN
        }
    }
}

#[inline(always)]
fn decompose_k<const N: usize>(
    work: &mut EigWork,
    n: usize,
    x: &[f64],
    w: &mut [f64],
    v: Option<&mut [f64]>,
) -> bool {
    let n = size::<N>(n);
    if x[..n * n].iter().any(|t| !t.is_finite()) {
        return false;
    }
    let a = &mut work.a[..n * n];
    a.copy_from_slice(&x[..n * n]);
    let (d, e, beta) = (&mut w[..n], &mut work.e[..n], &mut work.beta[..n]);
    tridiagonalise::<N>(n, a, d, e, beta);
    match v {
        Some(z) => {
            let z = &mut z[..n * n];
            accumulate::<N>(n, a, beta, z);
            if !tridiagonal_qr::<N>(n, d, e, Some(z)) {
                return false;
            }
            sort(n, d, Some(z));
        }
        None => {
            if !tridiagonal_qr::<N>(n, d, e, None) {
                return false;
            }
            sort(n, d, None);
        }
    }
    true
}

/// Householder reduction: on return d, e hold the diagonal and sub-diagonal of T = Hᵀ A H, and
/// column k of `a` below row k + 1 holds the Householder vector v_k (β_k in `beta`).
#[inline(always)]
fn tridiagonalise<const N: usize>(
    n: usize,
    a: &mut [f64],
    d: &mut [f64],
    e: &mut [f64],
    beta: &mut [f64],
) {
    let n = size::<N>(n);
    beta.fill(0.0);
    for k in 0..n.saturating_sub(2) {
        let col = k * n;
        let x0 = a[k + 1 + col];
        let sigma: f64 = (k + 2..n).map(|i| a[i + col] * a[i + col]).sum();
        if sigma == 0.0 {
            e[k] = x0;
            continue;
        }
        let norm = (x0 * x0 + sigma).sqrt();
        let alpha = if x0 > 0.0 { -norm } else { norm };
        let v0 = x0 - alpha;
        a[k + 1 + col] = v0;
        let b = 2.0 / (v0 * v0 + sigma);
        beta[k] = b;
        e[k] = alpha;
        // Trailing block B (rows/cols k+1..n): p = βBv, w = p − (β pᵀv / 2) v, B −= v wᵀ + w vᵀ.
        // p is kept in d[k+1..] temporarily (d is overwritten by the diagonal afterwards).
        let mut ptv = 0.0;
        for j in k + 1..n {
            let mut s = 0.0;
            for i in k + 1..n {
                s += a[i + j * n] * a[i + col];
            }
            let p = b * s;
            d[j] = p;
            ptv += p * a[j + col];
        }
        let kk = 0.5 * b * ptv;
        for j in k + 1..n {
            d[j] -= kk * a[j + col];
        }
        for j in k + 1..n {
            let (vj, wj) = (a[j + col], d[j]);
            for i in k + 1..n {
                a[i + j * n] -= a[i + col] * wj + d[i] * vj;
            }
        }
    }
    if n >= 2 {
        e[n - 2] = a[n - 1 + (n - 2) * n];
    }
    e[n - 1] = 0.0;
    for i in 0..n {
        d[i] = a[i + i * n];
    }
}

/// Q = H_0 H_1 ⋯ H_{n−3} (backward accumulation) into `z`.
#[inline(always)]
fn accumulate<const N: usize>(n: usize, a: &[f64], beta: &[f64], z: &mut [f64]) {
    let n = size::<N>(n);
    z.fill(0.0);
    for i in 0..n {
        z[i + i * n] = 1.0;
    }
    for k in (0..n.saturating_sub(2)).rev() {
        let b = beta[k];
        if b == 0.0 {
            continue;
        }
        let col = k * n;
        for j in k + 1..n {
            let mut s = 0.0;
            for i in k + 1..n {
                s += a[i + col] * z[i + j * n];
            }
            let s = b * s;
            for i in k + 1..n {
                z[i + j * n] -= s * a[i + col];
            }
        }
    }
}

/// √(a² + b²) without libm's slow `hypot` (which guards against overflow this data never
/// approaches); falls back to it if the squares overflow or underflow.
#[inline]
fn pythag(a: f64, b: f64) -> f64 {
    let s = a * a + b * b;
    if s.is_finite() && s > f64::MIN_POSITIVE {
        s.sqrt()
    } else {
        a.hypot(b)
    }
}

fn negligible(e: f64, d0: f64, d1: f64) -> bool {
    e.abs() <= f64::EPSILON * (d0.abs() + d1.abs()) || e.abs() < f64::MIN_POSITIVE
}

/// Implicit symmetric QR on the tridiagonal (d, e); rotations accumulated into the columns of
/// `z` (Z ← Z Pᵀ) if given.
#[inline(always)]
fn tridiagonal_qr<const N: usize>(
    n: usize,
    d: &mut [f64],
    e: &mut [f64],
    mut z: Option<&mut [f64]>,
) -> bool {
    let n = size::<N>(n);
    let mut hi = n - 1;
    let mut steps = 0usize;
    while hi > 0 {
        if negligible(e[hi - 1], d[hi - 1], d[hi]) {
            e[hi - 1] = 0.0;
            hi -= 1;
            continue;
        }
        let mut lo = hi - 1;
        while lo > 0 && !negligible(e[lo - 1], d[lo - 1], d[lo]) {
            lo -= 1;
        }
        if lo > 0 {
            e[lo - 1] = 0.0;
        }
        steps += 1;
        if steps > 40 * n {
            return false;
        }
        // Wilkinson shift from the trailing 2×2 of the active block.
        let (a, b, c) = (d[hi - 1], e[hi - 1], d[hi]);
        let delta = 0.5 * (a - c);
        let root = pythag(delta, b);
        let mu = c - b * b / (delta + if delta >= 0.0 { root } else { -root });
        let mut x = d[lo] - mu;
        let mut y = e[lo];
        for k in lo..hi {
            let r = pythag(x, y);
            let (c, s) = if r == 0.0 {
                (1.0, 0.0)
            } else {
                let inv = 1.0 / r;
                (x * inv, -y * inv)
            };
            if k > lo {
                e[k - 1] = r;
            }
            let (a, b, dd) = (d[k], e[k], d[k + 1]);
            let (cc, ss, cs) = (c * c, s * s, c * s);
            d[k] = cc * a - 2.0 * cs * b + ss * dd;
            e[k] = cs * (a - dd) + (cc - ss) * b;
            d[k + 1] = ss * a + 2.0 * cs * b + cc * dd;
            if k + 1 < hi {
                y = -s * e[k + 1];
                e[k + 1] *= c;
                x = e[k];
            }
            if let Some(z) = z.as_deref_mut() {
                let (left, right) = z.split_at_mut((k + 1) * n);
                let zk = &mut left[k * n..];
                let zk1 = &mut right[..n];
                for (p, q) in zk.iter_mut().zip(zk1.iter_mut()) {
                    let (u, v) = (*p, *q);
                    *p = c * u - s * v;
                    *q = s * u + c * v;
                }
            }
        }
    }
    true
}

/// Sorts eigenvalues ascending (selection sort; n is small), permuting vector columns alike.
fn sort(n: usize, d: &mut [f64], mut z: Option<&mut [f64]>) {
    for i in 0..n {
        let mut m = i;
        for j in i + 1..n {
            if d[j] < d[m] {
                m = j;
            }
        }
        if m != i {
            d.swap(i, m);
            if let Some(z) = z.as_deref_mut() {
                for r in 0..n {
                    z.swap(r + i * n, r + m * n);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn check(a: &DMatrix<f64>) {
        let n = a.nrows();
        let mut work = EigWork::new(n);
        let mut w = vec![0.0; n];
        let mut v = vec![0.0; n * n];
        assert!(work.decompose(n, a.as_slice(), &mut w, Some(&mut v)));
        let vm = DMatrix::from_column_slice(n, n, &v);
        let scale = a.amax().max(1.0);
        let recon =
            &vm * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(w.clone())) * vm.transpose();
        assert!(
            (recon - a).amax() < 1e-13 * scale * n as f64,
            "reconstruction, n = {n}"
        );
        assert!((vm.transpose() * &vm - DMatrix::identity(n, n)).amax() < 1e-13 * n as f64);
        let mut reference: Vec<f64> = a
            .clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        reference.sort_by(f64::total_cmp);
        for (x, r) in w.iter().zip(&reference) {
            assert!((x - r).abs() < 1e-13 * scale * n as f64, "{x} vs {r}");
        }
        let mut w2 = vec![0.0; n];
        assert_eq!(work.min_eigenvalue(n, a.as_slice(), &mut w2), w[0]);
    }

    #[test]
    fn matches_nalgebra_on_random_and_structured_matrices() {
        let mut s: u64 = 7;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [1, 2, 3, 4, 5, 8, 13, 40] {
            let b = DMatrix::from_fn(n, n, |_, _| u());
            check(&(&b + b.transpose()));
        }
        // Repeated eigenvalues, a diagonal matrix, an already tridiagonal one, zeros.
        check(&DMatrix::identity(6, 6));
        check(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            3.0, -1.0, 2.0, 2.0,
        ])));
        check(&DMatrix::from_fn(5, 5, |i, j| {
            if i.abs_diff(j) == 1 { 1.0 } else { 0.0 }
        }));
        check(&DMatrix::zeros(3, 3));
        // Widely spread magnitudes (an interior-point iterate near convergence).
        check(&DMatrix::from_fn(4, 4, |i, j| {
            if i == j {
                10f64.powi(-3 * i as i32)
            } else {
                1e-9
            }
        }));
    }
}
