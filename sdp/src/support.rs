//! Coefficient matrices in *support form* and the kernels on them.
//!
//! A symmetric F whose non-zeros all lie in the rows or columns of an index set J (|J| = r) is
//! F = U Y + Yᵀ Uᵀ with U = I[:, J] and Y = F[J, :] (entries in the J × J part halved). J is a
//! greedy vertex cover of F's non-zero pattern. For an LMI coefficient such as
//! Q_ab ↦ A Q + Q Aᵀ (a 2-entry change of Q) r = 2 whatever n is, so
//! * F(x) costs 2 r n per term instead of n², ⟨F, U⟩ costs r n,
//! * G F G (the Schur complement's inner product) costs 3 r n² instead of 2 n³.

use crate::dense::{by_size, size};

/// One coefficient matrix F = U Y + Yᵀ Uᵀ in support form.
#[derive(Debug, Clone)]
pub(crate) struct Term {
    /// Variable index (`usize::MAX` for F₀).
    pub var: usize,
    /// The support J.
    pub rows: Vec<usize>,
    /// Y, r × n, row-major (row a is `y[a*n..(a+1)*n]`).
    pub y: Vec<f64>,
    /// Columns of G F G the Schur pass needs when this term is the second of a pair (the
    /// supports of the terms before it and its own; all columns for F₀).
    pub need: Vec<usize>,
    /// The non-zeros of Y as (J_a, q, Y[a, q]), row by row and q ascending: the order in which
    /// the dense loop of `add_to_k` meets them, so that skipping Y's zeros (≈ ⅔ of the entries
    /// of pathfmu's vertex LMIs: A, B, C are sparse) leaves every sum of 𝓕(x) unchanged (adding
    /// β·0 = ±0 to a partial sum never changes its value).
    pub nz: Vec<(usize, usize, f64)>,
}

impl Term {
    /// Support form of the symmetric column-major n × n `f` (entries with |f| ≤ 0 ignored).
    pub fn new(var: usize, n: usize, f: &[f64]) -> Self {
        let nz = |i: usize, j: usize| f[i + j * n] != 0.0;
        let mut in_j = vec![false; n];
        // Diagonal non-zeros must be covered by their own index.
        for (p, covered) in in_j.iter_mut().enumerate() {
            *covered = nz(p, p);
        }
        // Greedy cover of the remaining off-diagonal pattern (largest uncovered degree first,
        // ties to the smaller index: deterministic). deg[p] = number of uncovered q ≠ p with
        // F[p, q] ≠ 0, updated when an index joins the cover instead of recounted.
        let mut deg: Vec<usize> = (0..n)
            .map(|p| (0..n).filter(|&q| q != p && !in_j[q] && nz(p, q)).count())
            .collect();
        loop {
            let mut best: Option<usize> = None;
            for p in (0..n).filter(|&p| !in_j[p] && deg[p] > 0) {
                if best.is_none_or(|b| deg[p] > deg[b]) {
                    best = Some(p);
                }
            }
            let Some(p) = best else { break };
            in_j[p] = true;
            for (q, dq) in deg.iter_mut().enumerate() {
                if q != p && nz(q, p) {
                    *dq -= 1;
                }
            }
        }
        let rows: Vec<usize> = (0..n).filter(|&p| in_j[p]).collect();
        let mut y = vec![0.0; rows.len() * n];
        for (a, &p) in rows.iter().enumerate() {
            for q in 0..n {
                let half = if in_j[q] { 0.5 } else { 1.0 };
                y[a * n + q] = half * f[p + q * n];
            }
        }
        let need = rows.clone();
        let nz = rows
            .iter()
            .enumerate()
            .flat_map(|(a, &p)| (0..n).map(move |q| (a, p, q)))
            .filter(|&(a, _, q)| y[a * n + q] != 0.0)
            .map(|(a, p, q)| (p, q, y[a * n + q]))
            .collect();
        Self {
            var,
            rows,
            y,
            need,
            nz,
        }
    }

    /// Rank bound r = |J|.
    pub fn r(&self) -> usize {
        self.rows.len()
    }

    /// U += β F.
    #[cfg(test)]
    pub fn add_to(&self, n: usize, beta: f64, u: &mut [f64]) {
        if beta != 0.0 {
            by_size!(n, add_to_k(self, n, beta, u))
        }
    }

    /// ⟨F, U⟩ = tr(F U) for symmetric U.
    #[cfg(test)]
    pub fn inner(&self, n: usize, u: &[f64]) -> f64 {
        by_size!(n, inner_k(self, n, u))
    }
}

#[inline(always)]
fn add_to_k<const N: usize>(t: &Term, n: usize, beta: f64, u: &mut [f64]) {
    let n = size::<N>(n);
    let u = &mut u[..n * n];
    // F = U Y + Yᵀ Uᵀ: entry Y[a, q] goes to (J_a, q) and (q, J_a); only Y's non-zeros.
    for &(p, q, y) in &t.nz {
        let v = beta * y;
        u[p + q * n] += v;
        u[q + p * n] += v;
    }
}

#[inline(always)]
pub(crate) fn inner_k<const N: usize>(t: &Term, n: usize, u: &[f64]) -> f64 {
    let n = size::<N>(n);
    // Four partial sums (vectorised), reduced once at the end.
    let mut acc = [0.0f64; 4];
    let mut tail = 0.0;
    for (a, &p) in t.rows.iter().enumerate() {
        let ya = &t.y[a * n..(a + 1) * n];
        let up = &u[p * n..(p + 1) * n];
        let (yc, uc) = (ya.chunks_exact(4), up.chunks_exact(4));
        for (yr, ur) in yc.remainder().iter().zip(uc.remainder()) {
            tail += yr * ur;
        }
        for (y4, u4) in yc.zip(uc) {
            for k in 0..4 {
                acc[k] += y4[k] * u4[k];
            }
        }
    }
    2.0 * ((acc[0] + acc[1]) + (acc[2] + acc[3]) + tail)
}

/// U += β Σ_i x_i F_i over `terms` (the linear part 𝓕(x) of a block, not F₀).
pub(crate) fn apply(terms: &[Term], n: usize, x: &[f64], beta: f64, u: &mut [f64]) {
    by_size!(n, apply_k(terms, n, x, beta, u))
}

#[inline(always)]
fn apply_k<const N: usize>(terms: &[Term], n: usize, x: &[f64], beta: f64, u: &mut [f64]) {
    for t in terms {
        let b = beta * x[t.var];
        if b != 0.0 {
            add_to_k::<N>(t, n, b, u);
        }
    }
}

/// out_i += β ⟨F_i, U⟩ over `terms` (the adjoint 𝓕*(U) of a block).
pub(crate) fn adjoint(terms: &[Term], n: usize, u: &[f64], beta: f64, out: &mut [f64]) {
    by_size!(n, adjoint_k(terms, n, u, beta, out))
}

#[inline(always)]
fn adjoint_k<const N: usize>(terms: &[Term], n: usize, u: &[f64], beta: f64, out: &mut [f64]) {
    for t in terms {
        out[t.var] += beta * inner_k::<N>(t, n, u);
    }
}

/// X = G F G for F in support form, in the columns `t.need`: P = Y G (r × n),
/// X = G[:, J] P + Pᵀ G[J, :].
#[cfg(test)]
fn gfg(n: usize, g: &[f64], t: &Term, p: &mut [f64], x: &mut [f64]) {
    by_size!(n, gfg_k(n, g, t, p, x))
}

#[inline(always)]
pub(crate) fn gfg_k<const N: usize>(n: usize, g: &[f64], t: &Term, p: &mut [f64], x: &mut [f64]) {
    let n = size::<N>(n);
    let (g, x) = (&g[..n * n], &mut x[..n * n]);
    let r = t.r();
    // Row a of P = Σ_i Y[a, i] G[i, :] = Σ_i Y[a, i] G[:, i] (G symmetric): column updates.
    for a in 0..r {
        let ya = &t.y[a * n..(a + 1) * n];
        let pa = &mut p[a * n..(a + 1) * n];
        pa.fill(0.0);
        for (i, &yai) in ya.iter().enumerate() {
            if yai != 0.0 {
                let gi = &g[i * n..(i + 1) * n];
                for q in 0..n {
                    pa[q] += yai * gi[q];
                }
            }
        }
    }
    for &q in &t.need {
        let xq = &mut x[q * n..(q + 1) * n];
        xq.fill(0.0);
        for (a, &ja) in t.rows.iter().enumerate() {
            let gcol = &g[ja * n..(ja + 1) * n];
            let pa = &p[a * n..(a + 1) * n];
            let (paq, gq) = (pa[q], g[ja + q * n]);
            for i in 0..n {
                xq[i] += gcol[i] * paq + pa[i] * gq;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn support_form_reproduces_the_matrix_with_small_rank() {
        // F = A E + E Aᵀ with E = e_1 e_3ᵀ + e_3 e_1ᵀ: non-zeros in rows/columns 1 and 3 only.
        let n = 6;
        let a = DMatrix::from_fn(n, n, |i, j| (1 + i + 2 * j) as f64);
        let mut e = DMatrix::zeros(n, n);
        e[(1, 3)] = 1.0;
        e[(3, 1)] = 1.0;
        let f = &a * &e + &e * a.transpose();
        let mut t = Term::new(0, n, f.as_slice());
        assert_eq!(t.rows, vec![1, 3]);
        t.need = (0..n).collect();
        let mut u = vec![0.0; n * n];
        t.add_to(n, 1.0, &mut u);
        assert!((DMatrix::from_column_slice(n, n, &u) - &f).amax() < 1e-14);
        let w = DMatrix::from_fn(n, n, |i, j| ((i * j) as f64).cos() + ((j * i) as f64).cos());
        assert!((t.inner(n, w.as_slice()) - (&f * &w).trace()).abs() < 1e-12);
        let g = &w * w.transpose();
        let (mut p, mut x) = (vec![0.0; n * n], vec![0.0; n * n]);
        gfg(n, g.as_slice(), &t, &mut p, &mut x);
        assert!((DMatrix::from_column_slice(n, n, &x) - &g * &f * &g).amax() < 1e-9);
    }
}
