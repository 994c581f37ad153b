//! The matrices of the actuator-aware synthesis' LMIs (used by [`super::synthesis`] to build
//! them and by [`super::certificate`] to rebuild them): state and input scaling, the performance
//! and disturbance channels, the variable layout (Q, Y_i, the scalar), and the bounded-real
//! matrix in full (13×13) and Schur-reduced (11×11) form (the latter as the reference of the
//! fixed-size construction in [`super::vertex_lmi`]).

use nalgebra::DMatrix;

use super::design_model::{AwareModel, NX};
use super::synthesis::{STATE_SCALE, Tolerances};
use crate::model::actuator::SteeringActuator;

/// The scaled matrices of one vertex LMI.
pub(super) struct VertexData {
    pub(super) a: DMatrix<f64>,
    pub(super) b: DMatrix<f64>,
}

/// Scale of each state (the tolerances and [`STATE_SCALE`]).
pub fn state_scale(t: &Tolerances) -> [f64; NX] {
    [
        t.e_y * t.t_int,
        t.e_y,
        t.e_psi,
        STATE_SCALE[0],
        STATE_SCALE[1],
        t.delta,
        t.delta,
    ]
}

/// Output matrices (C, D) of z in physical units.
pub fn performance(t: &Tolerances) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut c = DMatrix::zeros(4, NX);
    c[(0, 0)] = 1.0 / (t.e_y * t.t_int);
    c[(1, 1)] = 1.0 / t.e_y;
    c[(2, 2)] = 1.0 / t.e_psi;
    let mut d = DMatrix::zeros(4, 1);
    d[(3, 0)] = 1.0 / t.delta;
    (c, d)
}

/// Disturbance matrix E in physical units (model errors on ṽ_y′, r̃′).
pub fn disturbance() -> DMatrix<f64> {
    let mut e = DMatrix::zeros(NX, 2);
    e[(3, 0)] = 1.0;
    e[(4, 1)] = 1.0;
    e
}

/// Which states the feedback may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainStructure {
    /// All seven states, the actuator copy included.
    Full,
    /// Only [∫e_y, e_y, Δψ̃, ṽ_y, r̃]: K has zeros on the actuator states, obtained with Q
    /// block-diagonal (vehicle 5×5, actuator 2×2) and Y zero on the actuator columns, so that
    /// K = Y Q⁻¹ inherits the zeros. The law then needs no copy of the actuator in the loop and the
    /// certificate covers an actuator box exactly (the true actuator states are not fed back).
    VehicleOnly,
}

/// Number of vehicle states (those before the actuator's).
const NV: usize = 5;

/// Layout of the decision variables: the free entries of Q (i ≤ j), of Y_1..Y_3, and one scalar
/// (γ² in step 1, t in step 2, where γ² is fixed).
pub(super) struct Layout {
    q: Vec<(usize, usize)>,
    y: Vec<usize>,
}

impl Layout {
    pub(super) fn new(structure: GainStructure) -> Self {
        let keep = |i: usize, j: usize| match structure {
            GainStructure::Full => true,
            GainStructure::VehicleOnly => (i < NV) == (j < NV),
        };
        let q = (0..NX)
            .flat_map(|j| (0..=j).map(move |i| (i, j)))
            .filter(|&(i, j)| keep(i, j))
            .collect();
        let y = (0..NX)
            .filter(|&j| structure == GainStructure::Full || j < NV)
            .collect();
        Layout { q, y }
    }

    pub(super) fn n_vars(&self) -> usize {
        self.q.len() + 3 * self.y.len() + 1
    }

    pub(super) fn scalar(&self) -> usize {
        self.n_vars() - 1
    }

    pub(super) fn q_of(&self, x: &[f64]) -> DMatrix<f64> {
        let mut q = DMatrix::zeros(NX, NX);
        self.fill_q(x, q.as_mut_slice());
        q
    }

    /// Writes the entries of Q into the column-major NX × NX `q` (zero elsewhere left as is).
    pub(super) fn fill_q(&self, x: &[f64], q: &mut [f64]) {
        for (k, &(i, j)) in self.q.iter().enumerate() {
            q[i + j * NX] = x[k];
            q[j + i * NX] = x[k];
        }
    }

    pub(super) fn y_of(&self, x: &[f64], vertex: usize) -> DMatrix<f64> {
        let mut y = DMatrix::zeros(1, NX);
        self.fill_y(x, vertex, y.as_mut_slice());
        y
    }

    /// Writes the entries of Y_vertex into the 1 × NX `y` (zero elsewhere left as is).
    pub(super) fn fill_y(&self, x: &[f64], vertex: usize, y: &mut [f64]) {
        let o = self.q.len() + vertex * self.y.len();
        for (k, &j) in self.y.iter().enumerate() {
            y[j] = x[o + k];
        }
    }
}

/// The bounded-real matrix (≺ 0 wanted) of vertex data `vd` at x, scaled units.
pub(super) fn brl(
    vd: &VertexData,
    e: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    q: &DMatrix<f64>,
    y: &DMatrix<f64>,
    g2: f64,
) -> DMatrix<f64> {
    let aq = &vd.a * q + &vd.b * y;
    let cq = c * q + d * y;
    let nw = e.ncols();
    let nz = c.nrows();
    let n = NX + nw + nz;
    let mut m = DMatrix::zeros(n, n);
    m.view_mut((0, 0), (NX, NX))
        .copy_from(&(&aq + aq.transpose()));
    m.view_mut((0, NX), (NX, nw)).copy_from(e);
    m.view_mut((NX, 0), (nw, NX)).copy_from(&e.transpose());
    m.view_mut((0, NX + nw), (NX, nz))
        .copy_from(&cq.transpose());
    m.view_mut((NX + nw, 0), (nz, NX)).copy_from(&cq);
    for k in 0..nw {
        m[(NX + k, NX + k)] = -g2;
    }
    for k in 0..nz {
        m[(NX + nw + k, NX + nw + k)] = -1.0;
    }
    m
}

/// The reduced bounded-real matrix actually solved (≺ 0 wanted), scaled units: the disturbance
/// block eliminated by a Schur complement,
/// `[He(A Q + B Y) + c_e E Eᵀ, (C Q + D Y)ᵀ; C Q + D Y, −c_z I]`.
/// Step 1 uses (Q̂, Ŷ) = γ²(Q, Y) with c_e = 1, c_z = γ² (multiply the Schur form by γ²); step 2
/// uses c_e = γ⁻², c_z = 1 at fixed γ. 11×11 instead of the 13×13 of eq. (25).
/// The synthesis builds it in fixed size ([`super::vertex_lmi`]); this heap version is the
/// reference its test compares with.
#[cfg(test)]
#[allow(clippy::too_many_arguments)]
pub(super) fn brl_reduced(
    vd: &VertexData,
    eet: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    q: &DMatrix<f64>,
    y: &DMatrix<f64>,
    c_e: f64,
    c_z: f64,
) -> DMatrix<f64> {
    let aq = &vd.a * q + &vd.b * y;
    let cq = c * q + d * y;
    let nz = c.nrows();
    let n = NX + nz;
    let mut m = DMatrix::zeros(n, n);
    m.view_mut((0, 0), (NX, NX))
        .copy_from(&(&aq + aq.transpose() + eet * c_e));
    m.view_mut((0, NX), (NX, nz)).copy_from(&cq.transpose());
    m.view_mut((NX, 0), (nz, NX)).copy_from(&cq);
    for k in 0..nz {
        m[(NX + k, NX + k)] = -c_z;
    }
    m
}

/// Largest eigenvalue of a symmetric matrix.
pub fn max_eig(m: &DMatrix<f64>) -> f64 {
    crate::eigen::symmetric_max(m)
}

/// The bounded-real matrix in physical units for the verification (rebuilt from Q, K_i, γ).
#[allow(clippy::too_many_arguments)] // the LMI's data, each named as in the module doc
pub fn brl_physical(
    model: &AwareModel,
    act: &SteeringActuator,
    h: f64,
    tol: &Tolerances,
    q: &DMatrix<f64>,
    k: &[f64; NX],
    gamma: f64,
    v: f64,
    w: f64,
    corner: &super::design_model::Corner,
) -> DMatrix<f64> {
    let (a, b) = model.matrices(v, w, corner, act.tau, act.pade_time(h));
    let vd = VertexData {
        a: DMatrix::from_column_slice(NX, NX, a.as_slice()),
        b: DMatrix::from_column_slice(NX, 1, b.as_slice()),
    };
    let (c, d) = performance(tol);
    let y = DMatrix::from_row_slice(1, NX, k) * q;
    brl(&vd, &disturbance(), &c, &d, q, &y, gamma * gamma)
}
