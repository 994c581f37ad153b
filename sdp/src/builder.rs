//! Building a [`Problem`]: variables, the objective, LMIs and linear inequalities.
//!
//! ```
//! use nalgebra::DMatrix;
//! use sdp::{Lmi, ProblemBuilder};
//! // min t  s.t.  t·I − A ⪰ 0  (t* = λ_max(A))
//! let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
//! let mut b = ProblemBuilder::new();
//! let t = b.var();
//! b.minimise(t, 1.0);
//! let mut lmi = Lmi::new(2);
//! lmi.add_constant(&(-&a));
//! lmi.add_term(t, &DMatrix::identity(2, 2));
//! b.lmi(lmi);
//! let p = b.build().unwrap();
//! let sol = sdp::Backend::Native.solve(&p, &sdp::Settings::default()).unwrap();
//! assert_eq!(sol.status, sdp::Status::Solved);
//! assert!((sol.x[0] - 3.0).abs() < 1e-7);
//! ```
//!
//! Mistakes (an entry outside the block, a non-finite coefficient, an asymmetric matrix) are
//! recorded and returned by [`ProblemBuilder::build`] as an [`SdpError`]: the builder methods
//! never panic.

use std::collections::BTreeMap;

use nalgebra::DMatrix;

use crate::problem::{LmiBlock, Problem, SdpError};

/// A decision variable of a [`ProblemBuilder`] (its index in x).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Var(pub usize);

impl Var {
    /// Index of the variable in the solution vector x.
    pub fn index(self) -> usize {
        self.0
    }
}

/// A symmetric n × n matrix variable: n(n+1)/2 scalar variables, entry (i, j) for i ≤ j stored
/// column by column (order (0,0), (0,1), (1,1), (0,2), …).
#[derive(Debug, Clone, PartialEq)]
pub struct SymVar {
    n: usize,
    vars: Vec<Var>,
}

impl SymVar {
    /// Matrix size n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The scalar variable of entry (i, j) (either order).
    pub fn at(&self, i: usize, j: usize) -> Var {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        self.vars[j * (j + 1) / 2 + i]
    }

    /// All scalar variables, in storage order.
    pub fn vars(&self) -> &[Var] {
        &self.vars
    }

    /// The symmetric matrix with entries x[at(i, j)].
    pub fn value(&self, x: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| x[self.at(i, j).0])
    }
}

/// One LMI under construction: F(x) = F₀ + Σ x_i F_i ⪰ 0 of size n.
#[derive(Debug, Clone)]
pub struct Lmi {
    n: usize,
    constant: DMatrix<f64>,
    terms: BTreeMap<usize, DMatrix<f64>>,
    error: Option<String>,
}

impl Lmi {
    /// An n × n LMI with F₀ = 0 and no terms.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            constant: DMatrix::zeros(n, n),
            terms: BTreeMap::new(),
            error: None,
        }
    }

    /// Matrix size n.
    pub fn dim(&self) -> usize {
        self.n
    }

    fn fail(&mut self, msg: String) {
        if self.error.is_none() {
            self.error = Some(msg);
        }
    }

    fn target(&mut self, var: Option<Var>) -> &mut DMatrix<f64> {
        let n = self.n;
        match var {
            None => &mut self.constant,
            Some(v) => self
                .terms
                .entry(v.0)
                .or_insert_with(|| DMatrix::zeros(n, n)),
        }
    }

    fn add_at(&mut self, var: Option<Var>, row: usize, col: usize, m: &DMatrix<f64>) {
        let (r, c) = m.shape();
        if row + r > self.n || col + c > self.n {
            return self.fail(format!(
                "a {r}×{c} sub-matrix at ({row}, {col}) does not fit the {n}×{n} LMI",
                n = self.n
            ));
        }
        if m.iter().any(|v| !v.is_finite()) {
            return self.fail(format!("non-finite coefficient at ({row}, {col})"));
        }
        let overlaps_diagonal = row < col + c && col < row + r;
        if overlaps_diagonal && (row != col || r != c) {
            return self.fail(format!(
                "a {r}×{c} sub-matrix at ({row}, {col}) straddles the diagonal: place diagonal \
                 blocks at (i, i) and off-diagonal ones entirely on one side"
            ));
        }
        let t = self.target(var);
        if row == 0 && col == 0 && r == t.nrows() {
            // The whole matrix (`add_term`, `add_constant`, `from_affine`): entry by entry on
            // the column-major slices, the same sums as the general loop below.
            for (ti, v) in t.as_mut_slice().iter_mut().zip(m.as_slice()) {
                *ti += v;
            }
            return;
        }
        for j in 0..c {
            for i in 0..r {
                let v = m[(i, j)];
                if row == col {
                    t[(row + i, col + j)] += v;
                } else {
                    t[(row + i, col + j)] += v;
                    t[(col + j, row + i)] += v;
                }
            }
        }
    }

    /// F₀ += m (m must be n × n and symmetric; checked at build).
    pub fn add_constant(&mut self, m: &DMatrix<f64>) -> &mut Self {
        self.add_at(None, 0, 0, m);
        self
    }

    /// F_v += m (m must be n × n and symmetric; checked at build).
    pub fn add_term(&mut self, v: Var, m: &DMatrix<f64>) -> &mut Self {
        self.add_at(Some(v), 0, 0, m);
        self
    }

    /// Adds the sub-matrix m at (row, col) of F₀ (`None`) or of F_v, and its transpose at
    /// (col, row): a diagonal sub-block (row = col, m square and symmetric) is added once, an
    /// off-diagonal one (entirely above or below the diagonal) on both sides.
    pub fn add_block(&mut self, var: Option<Var>, row: usize, col: usize, m: &DMatrix<f64>) {
        self.add_at(var, row, col, m);
    }

    /// Adds `value` to entry (i, j) and (j, i) of F₀ (`None`) or of F_v (once if i = j).
    pub fn add_entry(&mut self, var: Option<Var>, i: usize, j: usize, value: f64) -> &mut Self {
        if i >= self.n || j >= self.n || !value.is_finite() {
            self.fail(format!(
                "entry ({i}, {j}) = {value} is outside the {n}×{n} LMI or not finite",
                n = self.n
            ));
            return self;
        }
        let t = self.target(var);
        t[(i, j)] += value;
        if i != j {
            t[(j, i)] += value;
        }
        self
    }

    /// Reads the coefficients of an affine symmetric-matrix function of `n_vars` variables by
    /// evaluating it at x = 0 and at the unit vectors: F₀ = eval(0), F_i = eval(e_i) − F₀
    /// (variables with F_i = 0 are left out). `eval` must be affine; its matrices must be n × n.
    pub fn from_affine(n_vars: usize, eval: impl Fn(&[f64]) -> DMatrix<f64>) -> Self {
        let mut x = vec![0.0; n_vars];
        let f0 = eval(&x);
        let mut lmi = Self::new(f0.nrows());
        if !f0.is_square() {
            lmi.fail(format!(
                "eval returned a {}×{} matrix",
                f0.nrows(),
                f0.ncols()
            ));
            return lmi;
        }
        lmi.add_constant(&f0);
        for i in 0..n_vars {
            x[i] = 1.0;
            let fi = eval(&x) - &f0;
            x[i] = 0.0;
            if fi.iter().any(|v| *v != 0.0) {
                lmi.add_term(Var(i), &fi);
            }
        }
        lmi
    }
}

/// Collects variables, the objective and constraints into a [`Problem`].
#[derive(Debug, Clone, Default)]
pub struct ProblemBuilder {
    cost: Vec<f64>,
    blocks: Vec<LmiBlock>,
    error: Option<SdpError>,
}

impl ProblemBuilder {
    /// An empty problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// A new free scalar variable (cost 0).
    pub fn var(&mut self) -> Var {
        self.cost.push(0.0);
        Var(self.cost.len() - 1)
    }

    /// `k` new free scalar variables.
    pub fn vars(&mut self, k: usize) -> Vec<Var> {
        (0..k).map(|_| self.var()).collect()
    }

    /// A new symmetric n × n matrix variable (n(n+1)/2 scalars; see [`SymVar`]).
    pub fn sym_var(&mut self, n: usize) -> SymVar {
        SymVar {
            n,
            vars: self.vars(n * (n + 1) / 2),
        }
    }

    /// Number of variables so far.
    pub fn n_vars(&self) -> usize {
        self.cost.len()
    }

    /// Adds `coef`·x_v to the objective (which is minimised).
    pub fn minimise(&mut self, v: Var, coef: f64) -> &mut Self {
        match self.cost.get_mut(v.0) {
            Some(c) => *c += coef,
            None => self.record(SdpError::BadVariableIndex {
                block: usize::MAX,
                var: v.0,
                n_vars: self.cost.len(),
            }),
        }
        self
    }

    fn record(&mut self, e: SdpError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Adds the constraint F(x) ⪰ 0 and returns its block index.
    pub fn lmi(&mut self, lmi: Lmi) -> usize {
        let k = self.blocks.len();
        if let Some(m) = lmi.error {
            self.record(SdpError::Shape(format!("block {k}: {m}")));
        }
        self.blocks.push(LmiBlock {
            constant: lmi.constant,
            terms: lmi.terms.into_iter().collect(),
        });
        k
    }

    /// Adds the linear inequality Σ a_v x_v ≤ rhs (a 1 × 1 block rhs − aᵀx ⪰ 0); returns its
    /// block index. Repeated variables are summed.
    pub fn inequality(&mut self, a: &[(Var, f64)], rhs: f64) -> usize {
        let mut lmi = Lmi::new(1);
        lmi.add_entry(None, 0, 0, rhs);
        for (v, coef) in a {
            lmi.add_entry(Some(*v), 0, 0, -coef);
        }
        self.lmi(lmi)
    }

    /// x_v ≥ lower (a 1 × 1 block).
    pub fn lower_bound(&mut self, v: Var, lower: f64) -> usize {
        self.inequality(&[(v, -1.0)], -lower)
    }

    /// The problem, validated ([`Problem::validate`]); or the first mistake recorded.
    pub fn build(self) -> Result<Problem, SdpError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        let p = Problem {
            n_vars: self.cost.len(),
            cost: self.cost,
            blocks: self.blocks,
        };
        p.validate()?;
        Ok(p)
    }
}
