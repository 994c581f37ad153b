//! Move blocking for the condensed QP ([`super::QpForm::Blocked`], the default): the N inputs
//! u_0 … u_{N−1} are held constant over blocks of consecutive steps, u = T v with T the N × B
//! 0/1 matrix that repeats block b's value v_b over its steps. The first moves are free (they are
//! the commands applied next), later blocks are longer: lengths [`SINGLE`] × 1, then
//! [`REPEAT`] × 2, [`REPEAT`] × 4, … , the last one cut so that the lengths sum to N (N = 40:
//! 1 1 1 1 2 2 4 4 8 8 8 → 11 moves instead of 40).
//!
//! The blocked QP is the condensed one restricted to u = T v: P_B = Tᵀ P T, q_B = Tᵀ q (block
//! sums of the full condensed cost, which keeps r_Δ's terms exact: the plan steps only at block
//! starts), and the same constraint rows on v as the condensed form's on u: |v_b| ≤ U,
//! |v_0 − u_{−1}| ≤ rate_max·h, |v_b − v_{b−1}| ≤ rate_max·dt_p. The expanded plan T v therefore
//! satisfies every constraint of the full problem, and its cost is the full problem's cost of
//! that plan.

/// Free single-step moves at the start of the horizon.
pub const SINGLE: usize = 4;

/// Blocks of each length after the single moves (lengths 2, 4, 8, … , each this many times).
pub const REPEAT: usize = 2;

/// The block structure of a horizon.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Blocking {
    /// First step of each block, and N at the end (B + 1 values).
    starts: Vec<usize>,
}

impl Blocking {
    /// The default schedule for horizon `n` (module documentation).
    pub fn schedule(n: usize) -> Self {
        let mut starts = vec![0];
        let (mut at, mut len, mut count) = (0, 1, 0);
        while at < n {
            at = (at + len).min(n);
            starts.push(at);
            count += 1;
            let limit = if len == 1 { SINGLE } else { REPEAT };
            if count >= limit {
                len *= 2;
                count = 0;
            }
        }
        Blocking { starts }
    }

    /// No blocking: N blocks of one step.
    pub fn none(n: usize) -> Self {
        Blocking {
            starts: (0..=n).collect(),
        }
    }

    /// Number of blocks B (decision variables).
    pub fn blocks(&self) -> usize {
        self.starts.len() - 1
    }

    /// Horizon N.
    pub fn steps(&self) -> usize {
        self.starts[self.starts.len() - 1]
    }

    /// The steps of block `b`.
    pub fn range(&self, b: usize) -> std::ops::Range<usize> {
        self.starts[b]..self.starts[b + 1]
    }

    /// P_B = Tᵀ P T and q_B = Tᵀ q from the full condensed P (upper triangle, column-major,
    /// N(N+1)/2 values) and q (N), written as the upper triangle of P_B and q_B (B(B+1)/2, B).
    pub fn compress(&self, p: &[f64], q: &[f64], p_b: &mut [f64], q_b: &mut [f64]) {
        let nb = self.blocks();
        // Full upper triangle entry (i, j), i ≤ j.
        let full = |i: usize, j: usize| p[j * (j + 1) / 2 + i];
        for b in 0..nb {
            for a in 0..=b {
                let mut sum = 0.0;
                for j in self.range(b) {
                    for i in self.range(a) {
                        // Symmetric: within a diagonal block both triangles count.
                        sum += if i <= j { full(i, j) } else { full(j, i) };
                    }
                }
                p_b[b * (b + 1) / 2 + a] = sum;
            }
            q_b[b] = self.range(b).map(|i| q[i]).sum();
        }
    }

    /// The full sequence u = T v (N values) of the block values `v` (B values).
    pub fn expand(&self, v: &[f64], u: &mut [f64]) {
        for (b, &vb) in v.iter().enumerate() {
            u[self.range(b)].fill(vb);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_schedule_of_forty_steps() {
        let b = Blocking::schedule(40);
        let lengths: Vec<usize> = (0..b.blocks()).map(|k| b.range(k).len()).collect();
        assert_eq!(lengths, [1, 1, 1, 1, 2, 2, 4, 4, 8, 8, 8]);
        assert_eq!(b.steps(), 40);
        for n in 1..100 {
            let b = Blocking::schedule(n);
            assert_eq!(b.steps(), n);
            assert!((0..b.blocks()).all(|k| !b.range(k).is_empty()));
        }
    }

    #[test]
    fn compressed_cost_is_the_full_cost_of_the_expanded_plan() {
        // A full symmetric P (upper triangle stored) and q; uᵀPu + 2qᵀu at u = T v must equal
        // vᵀ P_B v + 2 q_Bᵀ v.
        let n = 13;
        let b = Blocking::schedule(n);
        let nb = b.blocks();
        let entry = |i: usize, j: usize| 1.0 / (1.0 + i as f64 + j as f64) + (i == j) as u8 as f64;
        let mut p = vec![0.0; n * (n + 1) / 2];
        for j in 0..n {
            for i in 0..=j {
                p[j * (j + 1) / 2 + i] = entry(i, j);
            }
        }
        let q: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let (mut p_b, mut q_b) = (vec![0.0; nb * (nb + 1) / 2], vec![0.0; nb]);
        b.compress(&p, &q, &mut p_b, &mut q_b);
        let v: Vec<f64> = (0..nb).map(|k| (0.7 * k as f64).cos()).collect();
        let mut u = vec![0.0; n];
        b.expand(&v, &mut u);
        let quad = |m: &dyn Fn(usize, usize) -> f64, x: &[f64]| {
            let mut s = 0.0;
            for i in 0..x.len() {
                for j in 0..x.len() {
                    s += x[i] * m(i, j) * x[j];
                }
            }
            s
        };
        let full = quad(&|i, j| entry(i.min(j), i.max(j)), &u)
            + 2.0 * q.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>();
        let pb = |a: usize, c: usize| p_b[a.max(c) * (a.max(c) + 1) / 2 + a.min(c)];
        let blocked = quad(&pb, &v) + 2.0 * q_b.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>();
        assert!(
            (full - blocked).abs() < 1e-12 * full.abs(),
            "{full} vs {blocked}"
        );
    }
}
