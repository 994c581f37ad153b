//! The [`Solution`](crate::Solution) of the native solver from its final iterate: undoing the
//! homogenisation (÷τ) and the equilibration, or normalising an infeasibility certificate.

use crate::ipm::Solver;
use crate::solution::Status;

impl Solver {
    /// Writes the solution for `status` (no allocation: the buffers exist from setup).
    pub(crate) fn finish(&mut self, status: Status) {
        let info = self.info;
        let sc = &self.scaling;
        let sol = &mut self.solution;
        sol.status = status;
        sol.res_primal = info.res_primal;
        sol.res_dual = info.res_dual;
        sol.gap_abs = info.gap_abs;
        sol.gap_rel = info.gap_rel;
        // x = D x̂ · fx and Z_k = e_k Ẑ_k / σ · fz for the applicable normalisations.
        let (fx, fz) = if status.is_primal_infeasible() {
            (f64::NAN, 1.0 / -info.dot_bz)
        } else if status.is_dual_infeasible() {
            (1.0 / -info.dot_cx, f64::NAN)
        } else {
            (1.0 / self.tau, 1.0 / self.tau)
        };
        for ((x, xh), d) in sol.x.iter_mut().zip(&self.x).zip(&sc.d) {
            *x = d * xh * fx;
        }
        for ((z, b), e) in sol.z.iter_mut().zip(&self.blocks).zip(&sc.e) {
            let f = e / sc.sigma * fz;
            for (zi, bi) in z.as_mut_slice().iter_mut().zip(&b.z) {
                *zi = bi * f;
            }
        }
        if status.is_primal_infeasible() {
            sol.primal_objective = f64::INFINITY;
            sol.dual_objective = f64::INFINITY;
        } else if status.is_dual_infeasible() {
            sol.primal_objective = f64::NEG_INFINITY;
            sol.dual_objective = f64::NEG_INFINITY;
        } else {
            sol.primal_objective = info.cost_primal;
            sol.dual_objective = info.cost_dual;
        }
    }
}
