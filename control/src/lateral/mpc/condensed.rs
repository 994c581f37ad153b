//! The condensed QP: the states are eliminated, the decision variables are u_0 … u_{N−1}.
//!
//! With the free response x̄ (x̄_0 = x_0, x̄_{k+1} = Φ_k x̄_k + E_k ρ_k + G_k ŵ), d_k = x̄_k − x_ref,k, the
//! input responses G_{k,j} = Φ_{k−1}⋯Φ_{j+1}Γ_j and W_k = W (k < N), W_N = P_f, the cost is
//! uᵀ M u + 2 cᵀ u + const, passed to clarabel as P = M (upper triangle, dense), q = c:
//!
//! ```text
//! S_N = W_N,  S_k = W_k + Φ_kᵀ S_{k+1} Φ_k          M_ij = G_{j+1,i}ᵀ S_{j+1} Γ_j   (i ≤ j)
//! λ_N = W_N d_N,  λ_k = W_k d_k + Φ_kᵀ λ_{k+1}     c_j = Γ_jᵀ λ_{j+1}
//! ```
//!
//! plus r_u and r_Δ on the diagonal and r_Δ's off-diagonal, c_j −= r_u u_ref,j, c_0 −= r_Δ u_{−1}.
//! The O(N²) recursions replace the O(N³) product of the stacked prediction matrices. The
//! constraint matrix (|u_k| ≤ U and the rate rows D u with (Du)_0 = u_0, (Du)_k = u_k − u_{k−1})
//! is constant; only its right-hand side changes.

use super::horizon::{Horizon, Weights};
use super::model::V5;

/// Scratch vectors of the recursions (allocated once).
#[derive(Debug, Clone, PartialEq)]
pub struct Scratch {
    xbar: Vec<V5>,
    w: Vec<V5>,
}

impl Scratch {
    /// For horizon `n`.
    pub fn new(n: usize) -> Self {
        Scratch {
            xbar: vec![V5::zeros(); n + 1],
            w: vec![V5::zeros(); n],
        }
    }
}

/// Number of constraint rows: 4N.
pub fn rows(n: usize) -> usize {
    4 * n
}

/// The sparsity pattern of P (upper triangle, column j holds rows 0 … j) as columns of rows.
pub fn p_pattern(n: usize) -> Vec<Vec<usize>> {
    (0..n).map(|j| (0..=j).collect()).collect()
}

/// The constraint matrix A (4N × N) as columns of (row, value).
pub fn a_matrix(n: usize) -> Vec<Vec<(usize, f64)>> {
    (0..n)
        .map(|j| {
            let mut c = vec![(j, 1.0), (n + j, -1.0), (2 * n + j, 1.0)];
            if j + 1 < n {
                c.push((2 * n + j + 1, -1.0));
            }
            c.push((3 * n + j, -1.0));
            if j + 1 < n {
                c.push((3 * n + j + 1, 1.0));
            }
            c
        })
        .collect()
}

/// Fill P's values (column-major upper triangle, N(N+1)/2), q (N) and b (4N) for `hz`.
pub fn fill(
    hz: &Horizon,
    w: &Weights,
    sc: &mut Scratch,
    p: &mut [f64],
    q: &mut [f64],
    b: &mut [f64],
) {
    fill_cost(hz, w, sc, p, q);
    fill_rhs(hz, hz.n, b);
}

/// Fill P's values (column-major upper triangle, N(N+1)/2) and q (N) for `hz`.
pub fn fill_cost(hz: &Horizon, w: &Weights, sc: &mut Scratch, p: &mut [f64], q: &mut [f64]) {
    let n = hz.n;
    let stage = w.stage();
    // Free response.
    sc.xbar[0] = hz.x0;
    for k in 0..n {
        let st = &hz.steps[k];
        sc.xbar[k + 1] = st.phi * sc.xbar[k] + hz.affine(k);
    }
    // Linear term: adjoint recursion λ.
    let mut lam = hz.terminal * (sc.xbar[n] - hz.x_ref[n]);
    q[n - 1] = hz.steps[n - 1].gamma.dot(&lam);
    for k in (1..n).rev() {
        lam = stage * (sc.xbar[k] - hz.x_ref[k]) + hz.steps[k].phi.transpose() * lam;
        q[k - 1] = hz.steps[k - 1].gamma.dot(&lam);
    }
    // Hessian: S recursion, w_j = S_{j+1} Γ_j.
    let mut s = hz.terminal;
    sc.w[n - 1] = s * hz.steps[n - 1].gamma;
    for j in (0..n.saturating_sub(1)).rev() {
        let phi = &hz.steps[j + 1].phi;
        s = stage + phi.transpose() * s * phi;
        sc.w[j] = s * hz.steps[j].gamma;
    }
    for i in 0..n {
        let mut g = hz.steps[i].gamma;
        p[i * (i + 1) / 2 + i] = g.dot(&sc.w[i]);
        for j in i + 1..n {
            g = hz.steps[j].phi * g;
            p[j * (j + 1) / 2 + i] = g.dot(&sc.w[j]);
        }
    }
    // Input weights.
    for (k, qk) in q.iter_mut().enumerate().take(n) {
        let diag = k * (k + 1) / 2 + k;
        p[diag] += w.r + w.r_delta + if k + 1 < n { w.r_delta } else { 0.0 };
        if k >= 1 {
            p[diag - 1] -= w.r_delta;
        }
        *qk -= w.r * hz.u_ref[k];
    }
    q[0] -= w.r_delta * hz.u_prev;
}

/// Fill the right-hand sides b (4M) of the rows of [`a_matrix`]`(m)` on M moves for `hz`:
/// |u| ≤ U, ±(Du)_k ≤ rate_k (rate_max·h for the first move, rate_max·dt_p for the others).
pub fn fill_rhs(hz: &Horizon, n: usize, b: &mut [f64]) {
    let (mag, rest) = b.split_at_mut(2 * n);
    let (up, down) = rest.split_at_mut(n);
    mag.fill(hz.bound);
    for k in 0..n {
        up[k] = hz.rate_bound(k);
        down[k] = hz.rate_bound(k);
    }
    b[2 * n] += hz.u_prev;
    b[3 * n] -= hz.u_prev;
}
