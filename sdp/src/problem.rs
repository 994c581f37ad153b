//! The problem form: minimise cᵀx subject to block LMIs F_k(x) = F_k0 + Σ_i x_i F_ki ⪰ 0.
//!
//! [`Problem`] is plain data (build it by hand or with [`crate::ProblemBuilder`]); every backend
//! checks it with [`Problem::validate`] before solving, so bad data is an [`SdpError`], never a
//! panic or a silent wrong answer.

use std::fmt;

use nalgebra::DMatrix;

/// One linear matrix inequality F(x) = F₀ + Σ_i x_i F_i ⪰ 0 of size n × n.
///
/// Only the variables that appear are listed (`terms`), which is what makes the Schur complement
/// cheap when most variables appear in few blocks. A linear inequality aᵀx ≤ b is the 1 × 1
/// block b − aᵀx ⪰ 0.
#[derive(Debug, Clone, PartialEq)]
pub struct LmiBlock {
    /// F₀, symmetric n × n.
    pub constant: DMatrix<f64>,
    /// (i, F_i) for the variables x_i that appear in this block: strictly increasing i, each F_i
    /// symmetric n × n.
    pub terms: Vec<(usize, DMatrix<f64>)>,
}

impl LmiBlock {
    /// Matrix size n of the block.
    pub fn dim(&self) -> usize {
        self.constant.nrows()
    }

    /// F(x) = F₀ + Σ x_i F_i (for a posteriori checks).
    pub fn eval(&self, x: &[f64]) -> DMatrix<f64> {
        let mut f = self.constant.clone();
        for (i, fi) in &self.terms {
            f += fi * x[*i];
        }
        f
    }
}

/// minimise cᵀx subject to F_k(x) ⪰ 0 for every block k; x is free (a sign constraint is a
/// 1 × 1 block).
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Number of scalar decision variables.
    pub n_vars: usize,
    /// Objective c (length `n_vars`).
    pub cost: Vec<f64>,
    /// The LMI blocks.
    pub blocks: Vec<LmiBlock>,
}

/// Why a problem (or a setting) cannot be solved at all. Numerical outcomes (infeasible,
/// not converged) are a [`crate::Status`] instead.
#[derive(Debug, Clone, PartialEq)]
pub enum SdpError {
    /// A matrix of a block has the wrong size.
    Dimension {
        /// Block index.
        block: usize,
        /// `None` for F₀, `Some(i)` for the coefficient of x_i.
        var: Option<usize>,
        /// Expected size n.
        expected: usize,
        /// Rows × columns found.
        found: (usize, usize),
    },
    /// A matrix is not symmetric (relative asymmetry shown).
    NotSymmetric {
        /// Block index.
        block: usize,
        /// `None` for F₀, `Some(i)` for the coefficient of x_i.
        var: Option<usize>,
        /// max |A − Aᵀ| / max(1, max |A|).
        asymmetry: f64,
    },
    /// A NaN or infinite entry in the data.
    NotFinite {
        /// What holds it ("cost", "block 3, F_0", …).
        what: String,
    },
    /// Term variables must be < `n_vars` and strictly increasing within a block.
    BadVariableIndex {
        /// Block index.
        block: usize,
        /// The offending index.
        var: usize,
        /// `n_vars`.
        n_vars: usize,
    },
    /// A variable appears in no block: x_i is undetermined (c_i = 0) or the problem is unbounded
    /// (c_i ≠ 0). Remove it.
    UnusedVariable {
        /// The variable.
        var: usize,
        /// Its cost c_i.
        cost: f64,
    },
    /// `cost.len() != n_vars`, zero variables, or an empty (0 × 0) block.
    Shape(String),
    /// A setting is out of range (message names it and its value).
    InvalidSettings(String),
    /// The clarabel backend refused the problem or its settings.
    Backend(String),
}

impl fmt::Display for SdpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let which = |var: &Option<usize>| match var {
            None => "F_0".to_string(),
            Some(i) => format!("the coefficient of x_{i}"),
        };
        match self {
            Self::Dimension {
                block,
                var,
                expected,
                found,
            } => write!(
                f,
                "block {block}: {} is {}×{}, expected {expected}×{expected}",
                which(var),
                found.0,
                found.1
            ),
            Self::NotSymmetric {
                block,
                var,
                asymmetry,
            } => write!(
                f,
                "block {block}: {} is not symmetric (relative asymmetry {asymmetry:.3e})",
                which(var)
            ),
            Self::NotFinite { what } => write!(f, "{what} has a NaN or infinite entry"),
            Self::BadVariableIndex { block, var, n_vars } => write!(
                f,
                "block {block}: variable index {var} is out of range (n_vars = {n_vars}) or not \
                 strictly increasing"
            ),
            Self::UnusedVariable { var, cost } => write!(
                f,
                "variable x_{var} appears in no block (cost {cost}): it is undetermined or the \
                 problem is unbounded; remove it"
            ),
            Self::Shape(m) => write!(f, "problem shape: {m}"),
            Self::InvalidSettings(m) => write!(f, "invalid settings: {m}"),
            Self::Backend(m) => write!(f, "backend: {m}"),
        }
    }
}

impl std::error::Error for SdpError {}

/// Relative asymmetry accepted in the data (floating-point products are rarely exactly
/// symmetric); the symmetric part is what is solved.
pub(crate) const SYMMETRY_TOL: f64 = 1e-10;

fn check_matrix(
    m: &DMatrix<f64>,
    block: usize,
    var: Option<usize>,
    n: usize,
) -> Result<(), SdpError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(SdpError::Dimension {
            block,
            var,
            expected: n,
            found: (m.nrows(), m.ncols()),
        });
    }
    // One pass over the column-major slice (no per-entry index checks): every solve of every
    // problem checks all its coefficient matrices, twice when they come from the builder.
    let s = m.as_slice();
    if s.iter().any(|v| !v.is_finite()) {
        return Err(SdpError::NotFinite {
            what: format!(
                "block {block}, {}",
                var.map_or("F_0".to_string(), |i| format!("coefficient of x_{i}"))
            ),
        });
    }
    let scale = s.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1.0);
    let mut asym = 0.0f64;
    for j in 0..n {
        let col = &s[j * n..j * n + j];
        for (i, &upper) in col.iter().enumerate() {
            asym = asym.max((upper - s[j + i * n]).abs());
        }
    }
    if asym > SYMMETRY_TOL * scale {
        return Err(SdpError::NotSymmetric {
            block,
            var,
            asymmetry: asym / scale,
        });
    }
    Ok(())
}

impl Problem {
    /// Checks sizes, symmetry, finiteness and the variable indices; every backend calls it.
    pub fn validate(&self) -> Result<(), SdpError> {
        if self.n_vars == 0 {
            return Err(SdpError::Shape("no variables".into()));
        }
        if self.cost.len() != self.n_vars {
            return Err(SdpError::Shape(format!(
                "cost has {} entries, n_vars = {}",
                self.cost.len(),
                self.n_vars
            )));
        }
        if self.cost.iter().any(|v| !v.is_finite()) {
            return Err(SdpError::NotFinite {
                what: "cost".into(),
            });
        }
        let mut used = vec![false; self.n_vars];
        for (k, b) in self.blocks.iter().enumerate() {
            let n = b.constant.nrows();
            if n == 0 {
                return Err(SdpError::Shape(format!("block {k} is 0×0")));
            }
            check_matrix(&b.constant, k, None, n)?;
            let mut prev: Option<usize> = None;
            for (i, fi) in &b.terms {
                if *i >= self.n_vars || prev.is_some_and(|p| p >= *i) {
                    return Err(SdpError::BadVariableIndex {
                        block: k,
                        var: *i,
                        n_vars: self.n_vars,
                    });
                }
                prev = Some(*i);
                check_matrix(fi, k, Some(*i), n)?;
                if fi.iter().any(|v| *v != 0.0) {
                    used[*i] = true;
                }
            }
        }
        if let Some(var) = used.iter().position(|u| !u) {
            return Err(SdpError::UnusedVariable {
                var,
                cost: self.cost[var],
            });
        }
        Ok(())
    }

    /// Objective value cᵀx.
    pub fn objective(&self, x: &[f64]) -> f64 {
        self.cost.iter().zip(x).map(|(c, x)| c * x).sum()
    }

    /// Total of the block sizes (the barrier parameter ν of the cone).
    pub fn cone_degree(&self) -> usize {
        self.blocks.iter().map(LmiBlock::dim).sum()
    }
}
