//! The data of one MPC problem (one sample): the predicted initial state, the discretised steps
//! along the horizon, the curvature preview, the references, the terminal cost and the
//! constraints. Filled by [`super::MpcLaw`] into storage allocated at design time; read by the
//! QP builders ([`super::condensed`], [`super::sparse`]) and by the tests' independent LQ solution.
//!
//! The problem (k = 0 … N−1 prediction steps of dt_p, x_0 the state predicted over the dead time):
//!
//! ```text
//! min  Σ_{k=1}^{N−1} q_ey e_y,k² + q_ψ (Δψ_k − Δψ_ref,k)²  +  (x_N − x_ref,N)ᵀ P_f (x_N − x_ref,N)
//!    + Σ_{k=0}^{N−1} r_u (u_k − u_ref,k)² + r_Δ (u_k − u_{k−1})²
//! s.t. x_{k+1} = Φ_k x_k + Γ_k u_k + E_k ρ_k + G_k ŵ,   |u_k| ≤ U,
//!      |u_0 − u_{−1}| ≤ rate_max·h,   |u_k − u_{k−1}| ≤ rate_max·dt_p (k ≥ 1)
//! ```
//!
//! with ŵ the estimated disturbance (held over the horizon), u_{−1} the command applied at the previous sample, h the sample time, r_Δ = r_rate/dt_p²
//! (the weight on the planned steering rate) and U = S_δ·min(δ_max, δ_frp(vx)) (eq. 38–39 at the
//! current speed).

use super::model::{Discrete, M5, V5};

/// Cost weights of the QP (per prediction step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Weight q_ey on e_y² \[1/m²\].
    pub q_ey: f64,
    /// Weight q_ψ on (Δψ − Δψ_ref)² \[1/rad²\].
    pub q_epsi: f64,
    /// Weight r_u on (u − u_ref)² \[1/rad²\].
    pub r: f64,
    /// Weight r_Δ on (u_k − u_{k−1})² \[1/rad²\] (= `mpc_r_rate`/dt_p²).
    pub r_delta: f64,
}

impl Weights {
    /// The stage weight W = diag(q_ey, q_ψ, 0, 0, 0) on x − x_ref.
    pub fn stage(&self) -> M5 {
        M5::from_diagonal(&V5::new(self.q_ey, self.q_epsi, 0.0, 0.0, 0.0))
    }
}

/// One problem's data.
#[derive(Debug, Clone, PartialEq)]
pub struct Horizon {
    /// Horizon N \[steps\].
    pub n: usize,
    /// Initial state x_0 (predicted over the dead time).
    pub x0: V5,
    /// Steps k = 0 … N−1: x_{k+1} = Φ_k x_k + Γ_k u_k + E_k ρ_k + G_k ŵ.
    pub steps: Vec<Discrete>,
    /// The disturbance's part of each step, G_k ŵ, k = 0 … N−1.
    pub dist: Vec<V5>,
    /// Mean path curvature over each step, k = 0 … N (the last one for the terminal reference)
    /// \[1/m\].
    pub rho: Vec<f64>,
    /// Model speed of each step, k = 0 … N \[m/s\].
    pub speed: Vec<f64>,
    /// Arc length at the start of each step, k = 0 … N+1 \[m\].
    pub s: Vec<f64>,
    /// Reference states x_ref,k, k = 0 … N (index 0 unused by the cost).
    pub x_ref: Vec<V5>,
    /// Reference inputs u_ref,k = δ_ref, k = 0 … N−1 \[rad\].
    pub u_ref: Vec<f64>,
    /// Terminal cost P_f.
    pub terminal: M5,
    /// The command of the previous sample u_{−1} (clamped to ±U) \[rad\].
    pub u_prev: f64,
    /// Magnitude bound U \[rad\].
    pub bound: f64,
    /// Rate bound of the first move, rate_max·h \[rad\].
    pub rate_first: f64,
    /// Rate bound of the later moves, rate_max·dt_p \[rad\].
    pub rate: f64,
}

impl Horizon {
    /// Storage for horizon `n`, all zero.
    pub fn new(n: usize) -> Self {
        Horizon {
            n,
            x0: V5::zeros(),
            steps: vec![Discrete::zero(); n],
            dist: vec![V5::zeros(); n],
            rho: vec![0.0; n + 1],
            speed: vec![0.0; n + 1],
            s: vec![0.0; n + 2],
            x_ref: vec![V5::zeros(); n + 1],
            u_ref: vec![0.0; n],
            terminal: M5::zeros(),
            u_prev: 0.0,
            bound: 0.0,
            rate_first: 0.0,
            rate: 0.0,
        }
    }

    /// The affine part of step k: E_k ρ_k + G_k ŵ.
    pub fn affine(&self, k: usize) -> V5 {
        self.steps[k].e * self.rho[k] + self.dist[k]
    }

    /// Lower and upper bound of the rate constraint of move k on u_k − u_{k−1}.
    pub fn rate_bound(&self, k: usize) -> f64 {
        if k == 0 { self.rate_first } else { self.rate }
    }

    /// The predicted states x_1 … x_N for the inputs `u` (N values), pushed onto `out` (cleared).
    pub fn simulate(&self, u: &[f64], out: &mut Vec<V5>) {
        out.clear();
        let mut x = self.x0;
        for (k, st) in self.steps.iter().enumerate() {
            x = st.phi * x + st.gamma * u[k] + self.affine(k);
            out.push(x);
        }
    }

    /// The QP's cost of the inputs `u` (N values) with weights `w` (allocates; for tests and
    /// diagnostics).
    pub fn cost(&self, u: &[f64], w: &Weights) -> f64 {
        let mut xs = Vec::with_capacity(self.n);
        self.simulate(u, &mut xs);
        let stage = w.stage();
        let mut j = 0.0;
        for k in 1..=self.n {
            let d = xs[k - 1] - self.x_ref[k];
            let m = if k == self.n { &self.terminal } else { &stage };
            j += (d.transpose() * m * d)[0];
        }
        for k in 0..self.n {
            let prev = if k == 0 { self.u_prev } else { u[k - 1] };
            j += w.r * (u[k] - self.u_ref[k]).powi(2) + w.r_delta * (u[k] - prev).powi(2);
        }
        j
    }

    /// Whether `u` satisfies every constraint within `tol`.
    pub fn feasible(&self, u: &[f64], tol: f64) -> bool {
        (0..self.n).all(|k| {
            let prev = if k == 0 { self.u_prev } else { u[k - 1] };
            u[k].abs() <= self.bound + tol && (u[k] - prev).abs() <= self.rate_bound(k) + tol
        })
    }
}
