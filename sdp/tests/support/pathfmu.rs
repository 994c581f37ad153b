//! The pathfmu design LMIs of `control/src/lmi` (errata 11–13), rebuilt with this crate's
//! builder: bounded-real lemma at every (speed vertex, parameter corner), step 1 min γ² and
//! step 2 min gain energy at fixed γ, with the FMU's default design values
//! (`ControllerParams::default()`: controller 1, and controller 2 with m, Iz fixed) and the
//! default `SynthesisOptions` (z weights [1, 1, 0.1], u weight 1, w weights [1, 0, 1, 1, 0],
//! margin ε = 1e-7, input scaling s_u = 1/max|B1| at the nominal point, no state scaling).
//!
//! Decision vector (as in `control/src/lmi/vertex.rs`): Q (10 entries, upper triangle column by
//! column), H_1..H_4 (4 each), then one scalar (γ² in step 1, the gain bound t in step 2).
#![allow(dead_code, non_snake_case)]

use nalgebra::{DMatrix, SMatrix};
use sdp::{Lmi, Problem, ProblemBuilder, SymVar, Var};

/// State dimension of the error model x = [e_y, Δψ, v_y, r].
pub const NX: usize = 4;

/// Design values of the vehicle and its uncertainty box.
#[derive(Debug, Clone, Copy)]
pub struct Design {
    pub m_min: f64,
    pub m_max: f64,
    pub iz_min: f64,
    pub iz_max: f64,
    pub lf: f64,
    pub lr: f64,
    pub cf0: f64,
    pub cr0: f64,
    pub c_unc: f64,
    pub vx_min: f64,
    pub vx_max: f64,
}

impl Design {
    /// Controller 1: `ControllerParams::default()` (m ∈ [1200, 1600], Iz ∈ [1081, 1900]).
    pub fn controller1() -> Self {
        Self {
            m_min: 1200.0,
            m_max: 1600.0,
            iz_min: 1081.0,
            iz_max: 1900.0,
            lf: 1.06,
            lr: 1.85,
            cf0: 160_000.0,
            cr0: 103_500.0,
            c_unc: 0.3,
            vx_min: 5.0,
            vx_max: 30.0,
        }
    }

    /// Controller 2: m = m_nom = 1200, Iz = Iz_nom = 1081 fixed.
    pub fn controller2() -> Self {
        Self {
            m_max: 1200.0,
            iz_max: 1081.0,
            ..Self::controller1()
        }
    }

    /// (C_f, C_r, 1/m, 1/I_z) at the corners of the box (coinciding corners once), in the order
    /// of `DesignModel::corners`.
    pub fn corners(&self) -> Vec<[f64; 4]> {
        let ends = |lo: f64, hi: f64| if lo == hi { vec![lo] } else { vec![lo, hi] };
        let mut out = Vec::new();
        for cf in ends(self.cf0 * (1.0 - self.c_unc), self.cf0 * (1.0 + self.c_unc)) {
            for cr in ends(self.cr0 * (1.0 - self.c_unc), self.cr0 * (1.0 + self.c_unc)) {
                for a in ends(1.0 / self.m_max, 1.0 / self.m_min) {
                    for b in ends(1.0 / self.iz_max, 1.0 / self.iz_min) {
                        out.push([cf, cr, a, b]);
                    }
                }
            }
        }
        out
    }

    /// (vx, 1/vx) vertices in the order of eq. (19).
    pub fn speed_vertices(&self) -> [(f64, f64); 4] {
        let (v0, v1) = (self.vx_min, self.vx_max);
        [
            (v0, 1.0 / v0),
            (v0, 1.0 / v1),
            (v1, 1.0 / v0),
            (v1, 1.0 / v1),
        ]
    }

    /// A and B1 of eq. (13) at (vx, w = 1/vx) and corner p = (Cf, Cr, 1/m, 1/Iz).
    pub fn plant(&self, vx: f64, w: f64, p: [f64; 4]) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 1>) {
        let (lf, lr) = (self.lf, self.lr);
        let [cf, cr, a, b] = p;
        #[rustfmt::skip]
        let A = SMatrix::<f64, 4, 4>::new(
            0.0, vx,  1.0,                          0.0,
            0.0, 0.0, 0.0,                          1.0,
            0.0, 0.0, -(cf + cr) * a * w,           -vx - (cf * lf - cr * lr) * a * w,
            0.0, 0.0, (cr * lr - cf * lf) * b * w,  -(cf * lf * lf + cr * lr * lr) * b * w,
        );
        let B1 = SMatrix::<f64, 4, 1>::new(0.0, 0.0, cf * a, cf * lf * b);
        (A, B1)
    }

    /// s_u = 1/max|B1| at (vx_max, nominal parameters).
    pub fn input_scale(&self) -> f64 {
        let a = (self.m_min + self.m_max) / (2.0 * self.m_min * self.m_max);
        let b = (self.iz_min + self.iz_max) / (2.0 * self.iz_min * self.iz_max);
        let (_, b1) = self.plant(self.vx_max, 1.0 / self.vx_max, [self.cf0, self.cr0, a, b]);
        1.0 / b1.amax()
    }
}

/// Strictness margin ε of `SynthesisOptions::lmi_margin`.
pub const MARGIN: f64 = 1e-7;

/// Which of the two problems.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// min γ² (γ² on the output block).
    MinGamma,
    /// min t subject to H_i Q⁻¹ H_iᵀ ≤ t at fixed γ².
    MinGain { g2: f64 },
}

/// The variables of the problem.
pub struct Vars {
    pub q: SymVar,
    pub h: [Vec<Var>; 4],
    pub s: Var,
}

/// Performance output z = C x + D u (rows e_y, Δψ, 0.1 v_y, u) and B2 W_w (columns w1, w2, w3).
fn performance() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut C = DMatrix::zeros(4, NX);
    C[(0, 0)] = 1.0;
    C[(1, 1)] = 1.0;
    C[(2, 2)] = 0.1;
    let mut D = DMatrix::zeros(4, 1);
    D[(3, 0)] = 1.0;
    let mut B2 = DMatrix::zeros(NX, 3);
    B2[(0, 0)] = 1.0;
    B2[(2, 1)] = 1.0;
    B2[(3, 2)] = 1.0;
    (C, D, B2)
}

/// Adds −(coefficient) of one variable to the 8 × 8 BRL LMI: top-left He(A E + B1 h) part
/// `tl` (4 × 4 symmetric) and output part `z` (4 × 4: rows of z, columns of x).
fn add_brl_term(lmi: &mut Lmi, v: Var, tl: &DMatrix<f64>, z: &DMatrix<f64>) {
    lmi.add_block(Some(v), 0, 0, &(-tl));
    lmi.add_block(Some(v), NX, 0, &(-z));
}

/// The step-1 or step-2 problem for `design` (see the module docs) and its variables.
pub fn problem(design: &Design, step: Step) -> (Problem, Vars) {
    let (C, D0, B2) = performance();
    let su = design.input_scale();
    let D = &D0 * su;
    let mut b = ProblemBuilder::new();
    let q = b.sym_var(NX);
    let h: [Vec<Var>; 4] = std::array::from_fn(|_| b.vars(NX));
    let s = b.var();
    b.minimise(s, 1.0);
    // Q ⪰ εI.
    let mut lq = Lmi::new(NX);
    lq.add_constant(&(DMatrix::identity(NX, NX) * -MARGIN));
    for i in 0..NX {
        for j in i..NX {
            lq.add_entry(Some(q.at(i, j)), i, j, 1.0);
        }
    }
    b.lmi(lq);
    let bbt = &B2 * B2.transpose();
    for (i, &(vx, w)) in design.speed_vertices().iter().enumerate() {
        for p in design.corners() {
            let (A, B1) = design.plant(vx, w, p);
            let A = DMatrix::from_fn(NX, NX, |r, c| A[(r, c)]);
            let B1 = DMatrix::from_fn(NX, 1, |r, _| B1[(r, 0)] * su);
            let mut lmi = Lmi::new(2 * NX);
            // Constant: −[B2B2ᵀ/g, 0; 0, −I (step 2)] − εI.
            let mut c0 = DMatrix::identity(2 * NX, 2 * NX) * -MARGIN;
            match step {
                Step::MinGamma => {
                    let mut tl = c0.view_mut((0, 0), (NX, NX));
                    tl -= &bbt;
                    let mut g = DMatrix::zeros(2 * NX, 2 * NX);
                    for k in NX..2 * NX {
                        g[(k, k)] = 1.0;
                    }
                    lmi.add_term(s, &g);
                }
                Step::MinGain { g2 } => {
                    let mut tl = c0.view_mut((0, 0), (NX, NX));
                    tl -= &bbt / g2;
                    for k in NX..2 * NX {
                        c0[(k, k)] += 1.0;
                    }
                }
            }
            lmi.add_constant(&c0);
            for r in 0..NX {
                for c in r..NX {
                    let mut e = DMatrix::zeros(NX, NX);
                    e[(r, c)] = 1.0;
                    e[(c, r)] = 1.0;
                    let ae = &A * &e;
                    add_brl_term(&mut lmi, q.at(r, c), &(&ae + ae.transpose()), &(&C * &e));
                }
            }
            for (j, &hj) in h[i].iter().enumerate() {
                let mut ej = DMatrix::zeros(1, NX);
                ej[(0, j)] = 1.0;
                let be = &B1 * &ej;
                add_brl_term(&mut lmi, hj, &(&be + be.transpose()), &(&D * &ej));
            }
            b.lmi(lmi);
        }
    }
    if let Step::MinGain { .. } = step {
        // [t, H_i; H_iᵀ, Q] ⪰ 0.
        for hi in &h {
            let mut lmi = Lmi::new(NX + 1);
            lmi.add_entry(Some(s), 0, 0, 1.0);
            for (j, &hj) in hi.iter().enumerate() {
                lmi.add_entry(Some(hj), 0, j + 1, 1.0);
            }
            for r in 0..NX {
                for c in r..NX {
                    lmi.add_entry(Some(q.at(r, c)), r + 1, c + 1, 1.0);
                }
            }
            b.lmi(lmi);
        }
    }
    (b.build().expect("pathfmu LMIs"), Vars { q, h, s })
}

/// K_i = s_u H_i Q⁻¹ from a step-2 solution (eq. 36), as rows of 4.
pub fn gains(design: &Design, vars: &Vars, x: &[f64]) -> [[f64; NX]; 4] {
    let q = vars.q.value(x);
    let qi = q.try_inverse().expect("Q invertible");
    let su = design.input_scale();
    std::array::from_fn(|i| {
        let hrow = DMatrix::from_fn(1, NX, |_, j| x[vars.h[i][j].index()]);
        let k = hrow * &qi * su;
        std::array::from_fn(|j| k[(0, j)])
    })
}

/// Today's synthesis (`cargo run --release -p control --example lmi_json`, clarabel, tol 1e-7):
/// γ*, γ and K_1..K_4 of controller 1 (f = 2.5).
pub const TODAY_C1: (f64, f64, [[f64; 4]; 4]) = (
    2.4606004560,
    6.1515011399,
    [
        [
            -4.6950570539e-2,
            -1.3326467182e0,
            -1.3912836926e-2,
            -3.5804686717e-2,
        ],
        [
            -3.6856875472e-2,
            -1.0494602017e0,
            -5.4649379050e-3,
            -1.2502060347e-1,
        ],
        [
            -3.5178160020e-2,
            -1.2219076262e0,
            -8.4901660734e-3,
            -1.6752219010e-2,
        ],
        [
            -2.9264694797e-2,
            -9.0107183918e-1,
            1.3380703022e-2,
            -1.2044539374e-1,
        ],
    ],
);

/// The same for controller 2 (f = 2.5·1.25³ after the actuator relaxation).
pub const TODAY_C2: (f64, f64, [[f64; 4]; 4]) = (
    1.2883685770,
    6.2908621925,
    [
        [
            -3.5323157891e-2,
            -1.0304000638e0,
            -2.7818029426e-3,
            -1.3439144427e-2,
        ],
        [
            -3.3640280750e-2,
            -1.0095948159e0,
            -2.3848511109e-3,
            -5.9906941139e-2,
        ],
        [
            -2.8690844388e-2,
            -1.0622953462e0,
            -6.0911012994e-3,
            -9.2268325976e-3,
        ],
        [
            -2.3471835358e-2,
            -7.9058634131e-1,
            2.2910732242e-2,
            -6.7971185035e-2,
        ],
    ],
);

/// f = γ/γ* of the two designs (controller 2: relaxed ×1.25 three times for the actuator).
pub const GAMMA_FACTOR_C1: f64 = 2.5;
/// See [`GAMMA_FACTOR_C1`].
pub const GAMMA_FACTOR_C2: f64 = 2.5 * 1.25 * 1.25 * 1.25;
