//! The sparse QP: decision variables z = \[u_0 … u_{N−1}, x_1 … x_N\] (6N), the dynamics as
//! equality rows x_{k+1} − Φ_k x_k − Γ_k u_k = E_k ρ_k + G_k ŵ (+ Φ_0 x_0 for k = 0) in a zero cone, the
//! same 4N input rows as the condensed form. P is block diagonal (W per state, P_f on x_N) plus
//! the tridiagonal input block; q = −W x_ref on the states and −r_u u_ref (− r_Δ u_{−1}) on the
//! inputs. The patterns are fixed (structural zeros of Φ kept); the values of P (P_f), A (Φ_k,
//! Γ_k), q and b change per sample.
//!
//! The same routine lists the entries column by column for the pattern (at design time) and for
//! the values (each sample), so the two cannot disagree.

use super::horizon::{Horizon, Weights};
use super::model::NS;

/// Number of decision variables: 6N.
pub fn vars(n: usize) -> usize {
    n + NS * n
}

/// Number of equality rows: 5N.
pub fn eq_rows(n: usize) -> usize {
    NS * n
}

/// Number of constraint rows: 5N equalities + 4N inequalities.
pub fn rows(n: usize) -> usize {
    eq_rows(n) + 4 * n
}

fn x_col(n: usize, k: usize, i: usize) -> usize {
    n + NS * (k - 1) + i
}

/// Visit A's entries column by column, rows ascending: `f(column, row, value)`.
pub fn visit_a(hz: &Horizon, mut f: impl FnMut(usize, usize, f64)) {
    let n = hz.n;
    let ineq = eq_rows(n);
    for k in 0..n {
        for i in 0..NS {
            f(k, NS * k + i, -hz.steps[k].gamma[i]);
        }
        f(k, ineq + k, 1.0);
        f(k, ineq + n + k, -1.0);
        f(k, ineq + 2 * n + k, 1.0);
        if k + 1 < n {
            f(k, ineq + 2 * n + k + 1, -1.0);
        }
        f(k, ineq + 3 * n + k, -1.0);
        if k + 1 < n {
            f(k, ineq + 3 * n + k + 1, 1.0);
        }
    }
    for k in 1..=n {
        for i in 0..NS {
            let c = x_col(n, k, i);
            f(c, NS * (k - 1) + i, 1.0);
            if k < n {
                for r in 0..NS {
                    f(c, NS * k + r, -hz.steps[k].phi[(r, i)]);
                }
            }
        }
    }
}

/// Visit P's upper-triangle entries column by column, rows ascending.
pub fn visit_p(hz: &Horizon, w: &Weights, mut f: impl FnMut(usize, usize, f64)) {
    let n = hz.n;
    for k in 0..n {
        if k >= 1 {
            f(k, k - 1, -w.r_delta);
        }
        let extra = if k + 1 < n { w.r_delta } else { 0.0 };
        f(k, k, w.r + w.r_delta + extra);
    }
    let stage = w.stage();
    for k in 1..=n {
        for i in 0..NS {
            let c = x_col(n, k, i);
            if k < n {
                f(c, c, stage[(i, i)]);
            } else {
                for r in 0..=i {
                    f(c, x_col(n, k, r), hz.terminal[(r, i)]);
                }
            }
        }
    }
}

/// Fill P's and A's values (in pattern order), q (6N) and b (9N) for `hz`.
pub fn fill(hz: &Horizon, w: &Weights, p: &mut [f64], q: &mut [f64], a: &mut [f64], b: &mut [f64]) {
    let n = hz.n;
    let mut i = 0;
    visit_p(hz, w, |_, _, v| {
        p[i] = v;
        i += 1;
    });
    let mut i = 0;
    visit_a(hz, |_, _, v| {
        a[i] = v;
        i += 1;
    });
    let stage = w.stage();
    for (qk, ur) in q.iter_mut().zip(&hz.u_ref) {
        *qk = -w.r * ur;
    }
    q[0] -= w.r_delta * hz.u_prev;
    for k in 1..=n {
        let m = if k == n { &hz.terminal } else { &stage };
        let lin = -(m * hz.x_ref[k]);
        for r in 0..NS {
            q[x_col(n, k, r)] = lin[r];
        }
    }
    let first = hz.steps[0].phi * hz.x0;
    for k in 0..n {
        let e = hz.affine(k);
        for r in 0..NS {
            b[NS * k + r] = e[r] + if k == 0 { first[r] } else { 0.0 };
        }
    }
    let ineq = eq_rows(n);
    for k in 0..n {
        b[ineq + k] = hz.bound;
        b[ineq + n + k] = hz.bound;
        b[ineq + 2 * n + k] = hz.rate_bound(k);
        b[ineq + 3 * n + k] = hz.rate_bound(k);
    }
    b[ineq + 2 * n] += hz.u_prev;
    b[ineq + 3 * n] -= hz.u_prev;
}
