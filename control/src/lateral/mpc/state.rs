//! The MPC's saved state: a fixed-length vector for a given design (so that the controller's
//! saved state has a fixed length too).
//!
//! Layout: \[δ̂, u_{−1}, plan valid (0/1), plan age \[s\], QPs, fallbacks, samples since the
//! last warning, suppressed fallbacks, history length L, disturbance estimate ŵ (2), predicted
//! \[v_y, r\] (2), prediction valid (0/1), last command constrained (0/1), then the history's capacity C pairs (duration,
//! command) of which the first L are used (the rest 0), then the N plan values\].

use super::{MpcLaw, WARN_EVERY};

const HEAD: usize = 15;

fn whole(v: f64) -> bool {
    v >= 0.0 && v.fract() == 0.0 && v < 2f64.powi(53)
}

impl MpcLaw {
    /// Number of values [`MpcLaw::save_state`] writes: 15 + 2·C + N.
    pub fn state_len(&self) -> usize {
        HEAD + 2 * self.state.history.capacity() + self.cfg.horizon
    }

    /// Append the internal state ([`MpcLaw::state_len`] values) to `out`.
    pub fn save_state(&self, out: &mut Vec<f64>) {
        let st = &self.state;
        let h = &st.history;
        out.extend_from_slice(&[
            st.delta_hat,
            st.u_prev,
            if st.plan_valid { 1.0 } else { 0.0 },
            st.plan_age,
            st.solves as f64,
            st.fallbacks as f64,
            st.since_warning as f64,
            st.suppressed as f64,
            h.segments().count() as f64,
            st.w_hat[0],
            st.w_hat[1],
            st.pred[0],
            st.pred[1],
            if st.pred_valid { 1.0 } else { 0.0 },
            if st.constrained { 1.0 } else { 0.0 },
        ]);
        let mut written = 0;
        for (d, u) in h.segments() {
            out.push(d);
            out.push(u);
            written += 1;
        }
        for _ in written..h.capacity() {
            out.push(0.0);
            out.push(0.0);
        }
        out.extend_from_slice(&st.plan);
    }

    /// Restore a state written by [`MpcLaw::save_state`] (`data` has [`MpcLaw::state_len`]
    /// finite values). `Err(i)`: value `i` is invalid; the state is then unchanged.
    pub fn restore_state(&mut self, data: &[f64]) -> Result<(), usize> {
        debug_assert_eq!(data.len(), self.state_len());
        let cap = self.state.history.capacity();
        let angle = self.cfg.limits.delta_max;
        let ok_angle = |v: f64| v.abs() <= angle;
        let checks: [(usize, bool); HEAD] = [
            (0, ok_angle(data[0])),
            (1, ok_angle(data[1])),
            (2, data[2] == 0.0 || data[2] == 1.0),
            (3, data[3] >= 0.0),
            (4, whole(data[4])),
            (5, whole(data[5]) && data[5] <= data[4]),
            (6, whole(data[6]) && data[6] <= WARN_EVERY as f64),
            (7, whole(data[7]) && data[7] <= data[5]),
            (8, whole(data[8]) && data[8] >= 1.0 && data[8] <= cap as f64),
            (9, data[9].is_finite()),
            (10, data[10].is_finite()),
            (11, data[11].is_finite()),
            (12, data[12].is_finite()),
            (13, data[13] == 0.0 || data[13] == 1.0),
            (14, data[14] == 0.0 || data[14] == 1.0),
        ];
        if let Some(&(i, _)) = checks.iter().find(|c| !c.1) {
            return Err(i);
        }
        let len = data[8] as usize;
        for j in 0..len {
            let (i_d, i_u) = (HEAD + 2 * j, HEAD + 2 * j + 1);
            if data[i_d] < 0.0 {
                return Err(i_d);
            }
            if !ok_angle(data[i_u]) {
                return Err(i_u);
            }
        }
        let plan0 = HEAD + 2 * cap;
        if let Some(k) = data[plan0..].iter().position(|&v| !ok_angle(v)) {
            return Err(plan0 + k);
        }
        // Validated: written in place (no allocation).
        let st = &mut self.state;
        st.history
            .set((0..len).map(|j| (data[HEAD + 2 * j], data[HEAD + 2 * j + 1])));
        st.plan.copy_from_slice(&data[plan0..]);
        st.delta_hat = data[0];
        st.u_prev = data[1];
        st.plan_valid = data[2] == 1.0;
        st.plan_age = data[3];
        st.solves = data[4] as u64;
        st.fallbacks = data[5] as u64;
        st.since_warning = data[6] as u64;
        st.suppressed = data[7] as u64;
        st.w_hat = super::V2::new(data[9], data[10]);
        st.pred = super::V2::new(data[11], data[12]);
        st.pred_valid = data[13] == 1.0;
        st.constrained = data[14] == 1.0;
        self.warning = None;
        Ok(())
    }
}
