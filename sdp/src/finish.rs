//! The end of a native solve: the previous iterate kept for a step back, the reduced-tolerance
//! test when the solver stops early, and the [`Solution`](crate::Solution) from the final
//! iterate (undoing the homogenisation ÷τ and the equilibration, or normalising an
//! infeasibility certificate).

use crate::info::Info;
use crate::ipm::Solver;
use crate::solution::Status;

impl Solver {
    /// Keeps the current iterate (before a step) for [`Solver::fall_back`].
    pub(crate) fn save_iterate(&mut self) {
        self.have_prev = true;
        self.x_prev.copy_from_slice(&self.x);
        self.tau_prev = self.tau;
        self.kappa_prev = self.kappa;
        for b in &mut self.blocks {
            b.s_prev.copy_from_slice(&b.s);
            b.z_prev.copy_from_slice(&b.z);
        }
    }

    /// Returns to the iterate kept by [`Solver::save_iterate`].
    pub(crate) fn restore_iterate(&mut self) {
        self.x.copy_from_slice(&self.x_prev);
        self.tau = self.tau_prev;
        self.kappa = self.kappa_prev;
        for b in &mut self.blocks {
            b.s.copy_from_slice(&b.s_prev);
            b.z.copy_from_slice(&b.z_prev);
        }
    }

    /// Stops early: the reduced-tolerance status of the current iterate if it has one.
    pub(crate) fn stop(&mut self, status: Status, info: &Info) -> Status {
        info.status(&self.settings, true).unwrap_or(status)
    }

    /// After a failure: back to the previous iterate, and its reduced-tolerance status if any.
    pub(crate) fn fall_back(&mut self, status: Status) -> Status {
        if !self.have_prev {
            return status;
        }
        self.restore_iterate();
        let info = self.residuals();
        if info.is_finite() {
            self.stop(status, &info)
        } else {
            status
        }
    }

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
