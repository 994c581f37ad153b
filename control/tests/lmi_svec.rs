//! `svec`/`smat` in Clarabel's PSDTriangleConeT convention: the inner-product identity
//! ⟨A, B⟩ = tr(AB) = svec(A)·svec(B), the index formula j(j+1)/2 + i, and the round trip.

use control::lmi::{smat, svec, svec_index, svec_len};
use nalgebra::DMatrix;

/// Deterministic pseudo-random symmetric matrix (LCG), entries in [−1, 1].
fn sym(n: usize, seed: u64) -> DMatrix<f64> {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        for i in 0..=j {
            let v = next();
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
    }
    a
}

#[test]
fn inner_product_identity_holds_for_all_sizes() {
    for n in 1..=13 {
        for seed in 0..5u64 {
            let a = sym(n, 2 * seed + 1);
            let b = sym(n, 2 * seed + 2);
            let tr = (&a * &b).trace();
            let dot: f64 = svec(&a).iter().zip(svec(&b)).map(|(x, y)| x * y).sum();
            assert!(
                (tr - dot).abs() <= 1e-12 * (1.0 + tr.abs()),
                "n = {n}: tr(AB) = {tr}, svec·svec = {dot}"
            );
        }
    }
}

#[test]
fn layout_is_column_stacked_upper_triangle_with_sqrt2() {
    // A = [[1, 2, 4], [2, 3, 5], [4, 5, 6]] → (0,0), (0,1), (1,1), (0,2), (1,2), (2,2).
    let a = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 4.0, 2.0, 3.0, 5.0, 4.0, 5.0, 6.0]);
    let r2 = std::f64::consts::SQRT_2;
    let expect = [1.0, 2.0 * r2, 3.0, 4.0 * r2, 5.0 * r2, 6.0];
    let v = svec(&a);
    assert_eq!(v.len(), svec_len(3));
    for (k, (x, e)) in v.iter().zip(expect).enumerate() {
        assert!((x - e).abs() < 1e-15, "entry {k}: {x} vs {e}");
    }
    assert_eq!(svec_index(1, 2), 4);
    assert_eq!(svec_index(2, 1), 4);
    assert_eq!(svec_index(0, 3), 6);
}

#[test]
fn smat_is_the_inverse_of_svec() {
    for n in [1, 4, 8, 13] {
        let a = sym(n, 99 + n as u64);
        let back = smat(&svec(&a));
        assert!((back - &a).amax() < 1e-15, "n = {n}");
    }
}
