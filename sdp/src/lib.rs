//! A small dense SDP interior-point solver for block-diagonal LMI problems, with a clarabel
//! backend for cross-checks. Pure Rust (nalgebra for the API), no `unsafe`, no C symbols.
//!
//! # Problem form
//! minimise cᵀx subject to F_k(x) = F_k0 + Σ_i x_i F_ki ⪰ 0 (k = 1..K), each block a small dense
//! symmetric n_k × n_k matrix; x is free; a linear inequality aᵀx ≤ b is a 1 × 1 block. Build it
//! with [`ProblemBuilder`] and [`Lmi`] (or fill the plain data of [`Problem`]); each block lists
//! only the variables that appear in it.
//!
//! # Algorithm (native backend, [`Solver`])
//! * Homogeneous self-dual embedding (x, s, z, τ, κ), so that infeasibility and unboundedness end
//!   in certificates instead of divergence; see [`solution`] for the stopping tests (clarabel's
//!   criteria and tolerances).
//! * Nesterov–Todd scaling per block (Cholesky of S, eigen-decomposition of Lᵀ Z L) and
//!   Mehrotra's predictor–corrector with σ = (1 − α_aff)³.
//! * A dense m × m Schur complement M_ij = Σ_k ⟨F_ki, G_k F_kj G_k⟩ (G_k = W_k⁻¹), summed block
//!   by block over the variable pairs that share a block; each F_ki is held in a low-rank
//!   *support form* F = U Y + Yᵀ Uᵀ (`block.rs`) so that G F G costs O(r n²) with r the number
//!   of rows F touches. Two right-hand sides per iteration share one Cholesky factorisation
//!   (tiny pivots regularised, iterative refinement).
//! * Ruiz-type equilibration (a scalar per block, one per variable, one for the objective).
//! * All work space allocated by [`Solver::new`]; [`Solver::solve`] does not allocate
//!   (test `alloc_free`). Deterministic: no threads, fixed summation order.
//!
//! # Backends
//! [`Backend::Native`] and (feature `clarabel`, on by default) [`Backend::Clarabel`] solve the
//! same [`Problem`] and return the same [`Solution`] form, so every problem can be cross-checked.
//!
//! # Example
//! ```
//! use nalgebra::DMatrix;
//! use sdp::{Backend, Lmi, ProblemBuilder, Settings, Status};
//!
//! // min t  s.t.  [t, hᵀ; h, Q] ⪰ 0,  Q ⪰ I,  Q₁₁ ≤ 3,  Q₂₂ ≤ 3,  h = (1, 2): t ≥ hᵀQ⁻¹h,
//! // t* = 4/3 (e.g. at Q = [3, 1.5; 1.5, 3]; the optimal Q are a segment).
//! let mut b = ProblemBuilder::new();
//! let q = b.sym_var(2);
//! let t = b.var();
//! b.minimise(t, 1.0);
//! let mut gain = Lmi::new(3);
//! gain.add_entry(Some(t), 0, 0, 1.0);
//! gain.add_entry(None, 0, 1, 1.0).add_entry(None, 0, 2, 2.0);
//! let mut lower = Lmi::new(2);
//! lower.add_constant(&(-DMatrix::identity(2, 2)));
//! for i in 0..2 {
//!     for j in i..2 {
//!         gain.add_entry(Some(q.at(i, j)), i + 1, j + 1, 1.0);
//!         lower.add_entry(Some(q.at(i, j)), i, j, 1.0);
//!     }
//! }
//! b.lmi(gain);
//! b.lmi(lower);
//! b.inequality(&[(q.at(0, 0), 1.0)], 3.0);
//! b.inequality(&[(q.at(1, 1), 1.0)], 3.0);
//! let problem = b.build().unwrap();
//! let sol = Backend::Native.solve(&problem, &Settings::with_tol(1e-7)).unwrap();
//! assert_eq!(sol.status, Status::Solved);
//! assert!((sol.x[t.index()] - 4.0 / 3.0).abs() < 1e-6);
//! #[cfg(feature = "clarabel")]
//! {
//!     let cl = Backend::Clarabel.solve(&problem, &Settings::with_tol(1e-7)).unwrap();
//!     assert!((cl.x[t.index()] - 4.0 / 3.0).abs() < 1e-6);
//! }
//! ```
//!
//! See `sdp/README.md` for measured figures.
#![forbid(unsafe_code)]

mod backend;
mod block;
mod builder;
mod dense;
mod eig;
mod equilibrate;
mod finish;
mod info;
mod ipm;
mod problem;
mod schur;
mod settings;
pub mod solution;
mod support;

#[cfg(feature = "clarabel")]
pub mod clarabel_backend;

pub use backend::Backend;
pub use builder::{Lmi, ProblemBuilder, SymVar, Var};
pub use ipm::Solver;
pub use problem::{LmiBlock, Problem, SdpError};
pub use settings::Settings;
pub use solution::{Solution, Status};
