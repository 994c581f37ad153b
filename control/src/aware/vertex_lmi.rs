//! The synthesis' 11 × 11 vertex LMIs built in fixed-size (stack) arithmetic.
//!
//! [`sdp::Lmi::from_affine`] finds the coefficient matrices of an affine map by evaluating it at
//! x = 0 and at every unit vector e_k (F_k = eval(e_k) − eval(0)); with [`super::blocks::brl_reduced`]
//! on heap matrices that is ≈ 50 evaluations of a dozen allocated products per vertex LMI and
//! solve, a measurable part of the synthesis (`docs/performance.md`, section "Synthesis").
//! [`vertex_lmi`] does the same evaluations on `SMatrix`es, with the same element-wise
//! operations in the same order as `brl_reduced` and `from_affine`. The products A·Q, B·Y,
//! C·Q, D·Y are exact at x = 0 and at a unit vector (each entry has at most one non-zero term:
//! Q = E_ab + E_ba or E_aa, Y = e_jᵀ), whatever the summation order, so the coefficient matrices
//! (and hence the solver's iterates and results) are the same bit for bit; the test below
//! compares them with `from_affine`'s.

use nalgebra::{DMatrix, SMatrix};
use sdp::{Lmi, Var};

use super::blocks::{Layout, VertexData};
use super::design_model::NX;

/// Number of performance outputs (rows of C).
const NZ: usize = 4;
/// Size of a reduced bounded-real LMI.
const N: usize = NX + NZ;

type M = SMatrix<f64, N, N>;

/// The data of [`super::blocks::brl_reduced`] that does not depend on x, in fixed size.
pub(super) struct FixedData {
    a: SMatrix<f64, NX, NX>,
    b: SMatrix<f64, NX, 1>,
    eet: SMatrix<f64, NX, NX>,
    c: SMatrix<f64, NZ, NX>,
    d: SMatrix<f64, NZ, 1>,
}

impl FixedData {
    /// Copies the heap matrices (no arithmetic: the values are those `brl_reduced` reads).
    pub(super) fn new(
        vd: &VertexData,
        eet: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
    ) -> Self {
        FixedData {
            a: SMatrix::from_column_slice(vd.a.as_slice()),
            b: SMatrix::from_column_slice(vd.b.as_slice()),
            eet: SMatrix::from_column_slice(eet.as_slice()),
            c: SMatrix::from_column_slice(c.as_slice()),
            d: SMatrix::from_column_slice(d.as_slice()),
        }
    }

    /// −brl_reduced(Q, Y, c_e, c_z) − εI, element for element as the heap version computes it.
    fn eval(
        &self,
        q: &SMatrix<f64, NX, NX>,
        y: &SMatrix<f64, 1, NX>,
        c_e: f64,
        c_z: f64,
        eps: f64,
    ) -> M {
        let aq = self.a * q + self.b * y;
        let cq = self.c * q + self.d * y;
        let top = aq + aq.transpose() + self.eet * c_e;
        let mut m = M::zeros();
        m.fixed_view_mut::<NX, NX>(0, 0).copy_from(&top);
        m.fixed_view_mut::<NX, NZ>(0, NX).copy_from(&cq.transpose());
        m.fixed_view_mut::<NZ, NX>(NX, 0).copy_from(&cq);
        for k in 0..NZ {
            m[(NX + k, NX + k)] = -c_z;
        }
        -m - M::identity() * eps
    }
}

/// The vertex LMI −brl_reduced − εI ⪰ 0 of speed vertex `vertex`: step 1 (`step2 = None`, the
/// scalar is γ², c_e = 1, c_z = x_s) or step 2 (`Some(γ²)`, c_e = 1/γ², c_z = 1). The same
/// [`Lmi`] as `Lmi::from_affine` with the heap evaluation (module doc).
pub(super) fn vertex_lmi(
    lay: &Layout,
    data: &FixedData,
    vertex: usize,
    step2: Option<f64>,
    eps: f64,
) -> Lmi {
    let n_vars = lay.n_vars();
    let is = lay.scalar();
    let eval = |x: &[f64]| {
        let mut q = SMatrix::<f64, NX, NX>::zeros();
        lay.fill_q(x, q.as_mut_slice());
        let mut y = SMatrix::<f64, 1, NX>::zeros();
        lay.fill_y(x, vertex, y.as_mut_slice());
        match step2 {
            None => data.eval(&q, &y, 1.0, x[is], eps),
            Some(g2) => data.eval(&q, &y, 1.0 / g2, 1.0, eps),
        }
    };
    let mut x = vec![0.0; n_vars];
    let f0 = eval(&x);
    let mut lmi = Lmi::new(N);
    lmi.add_constant(&DMatrix::from_column_slice(N, N, f0.as_slice()));
    for k in 0..n_vars {
        x[k] = 1.0;
        let fk = eval(&x) - f0;
        x[k] = 0.0;
        if fk.iter().any(|v| *v != 0.0) {
            lmi.add_term(Var(k), &DMatrix::from_column_slice(N, N, fk.as_slice()));
        }
    }
    lmi
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aware::blocks::{GainStructure, brl_reduced, disturbance, performance};
    use crate::aware::synthesis::Tolerances;
    use sdp::ProblemBuilder;

    /// Dense pseudo-random entries (every product term non-zero, the hardest case for the
    /// exactness argument of the module doc).
    fn filled(r: usize, c: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed;
        DMatrix::from_fn(r, c, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 7.3
        })
    }

    #[test]
    fn fixed_size_lmis_equal_from_affine_on_the_heap_bit_for_bit() {
        let (c, d) = performance(&Tolerances::default());
        let c = c * filled(NX, NX, 7);
        let e = filled(NX, NX, 5) * disturbance();
        let eet = &e * e.transpose();
        let eps = 1e-6;
        for structure in [GainStructure::Full, GainStructure::VehicleOnly] {
            let lay = Layout::new(structure);
            let nvar = lay.n_vars();
            let is = lay.scalar();
            for (seed, step2) in [(1, None), (2, Some(3.7)), (3, Some(0.21))] {
                let vd = VertexData {
                    a: filled(NX, NX, seed),
                    b: filled(NX, 1, seed + 10),
                };
                let fd = FixedData::new(&vd, &eet, &c, &d);
                for vertex in 0..3 {
                    let problem = |lmi: Lmi| {
                        let mut pb = ProblemBuilder::new();
                        let _ = pb.vars(nvar);
                        pb.lmi(lmi);
                        // Every variable used (the other vertices' Y are not in this LMI).
                        let all: Vec<(Var, f64)> = (0..nvar).map(|k| (Var(k), 1.0)).collect();
                        pb.inequality(&all, 1.0);
                        pb.build().unwrap()
                    };
                    let heap = Lmi::from_affine(nvar, |x| {
                        let (q, y) = (lay.q_of(x), lay.y_of(x, vertex));
                        let m = match step2 {
                            None => brl_reduced(&vd, &eet, &c, &d, &q, &y, 1.0, x[is]),
                            Some(g2) => brl_reduced(&vd, &eet, &c, &d, &q, &y, 1.0 / g2, 1.0),
                        };
                        -m - DMatrix::identity(N, N) * eps
                    });
                    let fixed = vertex_lmi(&lay, &fd, vertex, step2, eps);
                    // f64 equality: the same values (an exact zero may differ in sign only,
                    // which no later operation of the solver can turn into a different value).
                    assert_eq!(
                        problem(fixed),
                        problem(heap),
                        "{structure:?} {step2:?} {vertex}"
                    );
                }
            }
        }
    }
}
