//! Equilibration: x = D x̂, block k multiplied by e_k > 0, objective by σ > 0.
//!
//! The scaled problem min σ(Dc)ᵀx̂ s.t. e_k F_k(D x̂) ⪰ 0 has the same solutions (a positive
//! scalar per block keeps each cone; D only renames variables). D and e come from Ruiz-type
//! passes on the table N_ki = max |F_ki| (each pass divides every column and every block by the
//! square root of its largest entry), clamped to [1/b, b]; σ = 1/‖Dc‖∞ clamped alike.

use crate::problem::Problem;
use crate::settings::Settings;

/// The scaling factors.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Scaling {
    /// Variable scaling D (x = D x̂).
    pub d: Vec<f64>,
    /// Block scaling e_k.
    pub e: Vec<f64>,
    /// Objective scaling σ.
    pub sigma: f64,
}

impl Scaling {
    /// The identity scaling.
    pub fn identity(n_vars: usize, n_blocks: usize) -> Self {
        Self {
            d: vec![1.0; n_vars],
            e: vec![1.0; n_blocks],
            sigma: 1.0,
        }
    }
}

/// Computes the scaling for `p` (identity if `settings.equilibrate` is off).
pub(crate) fn equilibrate(p: &Problem, settings: &Settings) -> Scaling {
    let mut sc = Scaling::identity(p.n_vars, p.blocks.len());
    if !settings.equilibrate {
        return sc;
    }
    let bound = settings.equilibrate_bound;
    let clamp = |v: f64| v.clamp(1.0 / bound, bound);
    // N_ki as a sparse list (block, var, max |F_ki|).
    let table: Vec<(usize, usize, f64)> = p
        .blocks
        .iter()
        .enumerate()
        .flat_map(|(k, b)| b.terms.iter().map(move |(i, f)| (k, *i, f.amax())))
        .filter(|t| t.2 > 0.0)
        .collect();
    let mut col = vec![0.0f64; p.n_vars];
    let mut row = vec![0.0f64; p.blocks.len()];
    for _ in 0..settings.equilibrate_max_iter {
        col.fill(0.0);
        row.fill(0.0);
        for &(k, i, nki) in &table {
            let v = sc.e[k] * sc.d[i] * nki;
            col[i] = col[i].max(v);
            row[k] = row[k].max(v);
        }
        for (d, c) in sc.d.iter_mut().zip(&col) {
            if *c > 0.0 {
                *d = clamp(*d / c.sqrt());
            }
        }
        for (e, r) in sc.e.iter_mut().zip(&row) {
            if *r > 0.0 {
                *e = clamp(*e / r.sqrt());
            }
        }
    }
    let c_norm = p
        .cost
        .iter()
        .zip(&sc.d)
        .fold(0.0f64, |m, (c, d)| m.max((c * d).abs()));
    if c_norm > 0.0 {
        sc.sigma = clamp(1.0 / c_norm);
    }
    sc
}
