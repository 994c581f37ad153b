//! Symmetric-matrix vectorisation in Clarabel's `PSDTriangleConeT` convention.
//!
//! `svec` stacks the upper triangle column by column, `(0,0), (0,1), (1,1), (0,2), (1,2), (2,2), …`,
//! i.e. entry (i, j) with i ≤ j goes to index j(j+1)/2 + i, and scales off-diagonal entries by √2,
//! so that the trace inner product is preserved: ⟨A, B⟩ = tr(AB) = svec(A)·svec(B).
//! An LMI F(x) = F₀ + Σ x_k F_k ⪰ 0 becomes the conic constraint s = b − A x ∈ PSD with
//! b = svec(F₀) and column k of A equal to −svec(F_k).

use nalgebra::DMatrix;

/// Length of `svec` of an n×n symmetric matrix: n(n+1)/2.
pub const fn svec_len(n: usize) -> usize {
    n * (n + 1) / 2
}

/// Index of entry (i, j) (any order) in `svec` of a symmetric matrix: j(j+1)/2 + i for i ≤ j.
pub const fn svec_index(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    j * (j + 1) / 2 + i
}

/// Column-stacked upper triangle of the symmetric part of `a`, off-diagonals ×√2.
///
/// `a` must be square; its symmetric part (A + Aᵀ)/2 is used, so a slightly asymmetric
/// floating-point result of a matrix product is accepted.
pub fn svec(a: &DMatrix<f64>) -> Vec<f64> {
    assert!(
        a.is_square(),
        "svec: matrix is {}×{}, not square",
        a.nrows(),
        a.ncols()
    );
    let n = a.nrows();
    let mut v = vec![0.0; svec_len(n)];
    for j in 0..n {
        for i in 0..=j {
            let s = 0.5 * (a[(i, j)] + a[(j, i)]);
            v[svec_index(i, j)] = if i == j {
                s
            } else {
                s * std::f64::consts::SQRT_2
            };
        }
    }
    v
}

/// Inverse of [`svec`]: the symmetric n×n matrix whose `svec` is `v`.
///
/// Panics if `v.len()` is not a triangular number n(n+1)/2.
pub fn smat(v: &[f64]) -> DMatrix<f64> {
    let n = ((((8 * v.len() + 1) as f64).sqrt() - 1.0) / 2.0).round() as usize;
    assert_eq!(
        svec_len(n),
        v.len(),
        "smat: length {} is not n(n+1)/2",
        v.len()
    );
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        for i in 0..=j {
            let x = v[svec_index(i, j)];
            let x = if i == j {
                x
            } else {
                x / std::f64::consts::SQRT_2
            };
            a[(i, j)] = x;
            a[(j, i)] = x;
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_order_is_column_stacked_upper_triangle() {
        let order: Vec<(usize, usize)> =
            (0..3).flat_map(|j| (0..=j).map(move |i| (i, j))).collect();
        for (k, &(i, j)) in order.iter().enumerate() {
            assert_eq!(svec_index(i, j), k);
            assert_eq!(svec_index(j, i), k);
        }
    }

    #[test]
    fn smat_inverts_svec() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 5.0, -1.0, 3.0, -1.0, 7.0]);
        assert_eq!(smat(&svec(&a)), a);
    }
}
