//! Online estimate of the cornering stiffness (issue 11 item 3, beyond the paper).
//!
//! The single-track equations (paper eq. 2–4) are linear in four ratios once the slip angles are
//! known:
//!
//! ```text
//! v̇_y + v_x r = (C_f/m) α_f + (C_r/m) α_r                      (lateral, eq. 2 with eq. 4)
//! ṙ           = (C_f/I_z) l_f α_f − (C_r/I_z) l_r α_r          (yaw, eq. 3 with eq. 4)
//! α_f = δ − (v_y + l_f r)/v_x,   α_r = −(v_y − l_r r)/v_x
//! ```
//!
//! with δ the road-wheel angle the controller's own actuator model gives for the commands it
//! sent (the plant's angle is not an input of the controller). θ_lat = [C_f/m, C_r/m] and
//! θ_yaw = [C_f/I_z, C_r/I_z] are estimated by two recursive least-squares filters with
//! directional forgetting (see [`rls`]). Both sides pass the same first-order low-pass F (time constant T_f,
//! exact discretisation): the derivatives as backward differences (x_k − x_{k−1})/h, which are
//! centred half a sample back, and every other signal as the mean of its last two samples, which
//! is centred at the same time — so regressand and regressors agree to O(h²). (Forming
//! F[s·x] = (x − F[x])/T_f from a sampled F instead biases the estimate by O(h/T_f), measured 12 %
//! on C_f/I_z with h = 0.01 s, T_f = 0.05 s.) The estimate is
//! - **gated**: updated only while the filtered slip angles exceed `alpha_min` (enough excitation)
//!   and v_x ≥ `v_min`; between updates nothing is forgotten, so the covariance cannot wind up;
//! - **projected** onto the box the feedback is certified for, so it never leaves it;
//! - used by the feedforward only: the certified feedback does not depend on it, so adaptation
//!   cannot destabilise the loop.
//!
//! What it estimates is the *effective* stiffness of the plant as the single-track model sees it
//! (two-track load transfer, tyre non-linearity and actuator mismatch included), which is what the
//! feedforward needs.

use nalgebra::{Matrix2, Vector2};

/// Settings of the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSettings {
    /// Low-pass time constant T_f \[s\].
    pub t_filter: f64,
    /// Forgetting time constant (λ = exp(−h/T)) \[s\].
    pub t_forget: f64,
    /// Smallest filtered |α_f| or |α_r| that updates the estimate \[rad\].
    pub alpha_min: f64,
    /// Smallest speed that updates the estimate \[m/s\].
    pub v_min: f64,
    /// Initial covariance (identity times this) in units of θ².
    pub p0: f64,
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        EstimatorSettings {
            t_filter: 0.05,
            t_forget: 5.0,
            alpha_min: 0.004,
            v_min: 3.0,
            p0: 1e4,
        }
    }
}

/// The four estimated ratios, in the order [C_f/m, C_r/m, C_f/I_z, C_r/I_z] \[N/(rad·kg)\] and
/// \[N/(rad·kg·m²)\].
pub type Stiffness = [f64; 4];

/// Number of values in [`StiffnessEstimator::save`].
pub const ESTIMATOR_STATE_LEN: usize = 4 + 6 + 2 * SIGNALS + 2;

/// Signals kept per sample: [v̇_y + v_x r, ṙ, α_f, α_r] filtered, and the raw previous
/// [v_y, r, v_x r, α_f, α_r] (the last slot unused by the filter, kept for a fixed layout).
const SIGNALS: usize = 5;

/// The recursive least-squares estimator.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessEstimator {
    lf: f64,
    lr: f64,
    h: f64,
    lambda: f64,
    a: f64,
    settings: EstimatorSettings,
    lo: Stiffness,
    hi: Stiffness,
    theta: Stiffness,
    p_lat: Matrix2<f64>,
    p_yaw: Matrix2<f64>,
    /// Filtered [v̇_y + v_x r, ṙ, α_f, α_r, 0].
    f: [f64; SIGNALS],
    /// Previous raw [v_y, r, v_x r, α_f, α_r].
    prev: [f64; SIGNALS],
    started: bool,
    updates: u64,
}

impl StiffnessEstimator {
    /// Starts at `theta0`, projected onto [`lo`, `hi`] (per component), for sample time `h`.
    pub fn new(
        theta0: Stiffness,
        lo: Stiffness,
        hi: Stiffness,
        lf: f64,
        lr: f64,
        h: f64,
        settings: EstimatorSettings,
    ) -> Self {
        let mut theta = theta0;
        for i in 0..4 {
            theta[i] = theta[i].clamp(lo[i], hi[i]);
        }
        StiffnessEstimator {
            lf,
            lr,
            h,
            lambda: (-h / settings.t_forget).exp(),
            a: (-h / settings.t_filter).exp(),
            settings,
            lo,
            hi,
            theta,
            p_lat: Matrix2::identity() * settings.p0,
            p_yaw: Matrix2::identity() * settings.p0,
            f: [0.0; SIGNALS],
            prev: [0.0; SIGNALS],
            started: false,
            updates: 0,
        }
    }

    /// The current estimate.
    pub fn theta(&self) -> Stiffness {
        self.theta
    }

    /// Number of samples that updated the estimate.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// Whether a component sits on its projection bound (the plant looks outside the box).
    pub fn at_bound(&self) -> bool {
        (0..4).any(|i| self.theta[i] <= self.lo[i] || self.theta[i] >= self.hi[i])
    }

    /// The understeer gradient of the estimate, K_us = (l_r/(C_f/m) − l_f/(C_r/m))/L
    /// \[rad·s²/m\] (errata 1: G = m(C_r l_r − C_f l_f)/(C_f C_r L)).
    pub fn understeer_gradient(&self) -> f64 {
        (self.lr / self.theta[0] - self.lf / self.theta[1]) / (self.lf + self.lr)
    }

    /// One sample: measured v_x, v_y, r and the modelled road-wheel angle δ̂.
    pub fn update(&mut self, vx: f64, vy: f64, r: f64, delta_hat: f64) {
        if vx < self.settings.v_min {
            return;
        }
        let af = delta_hat - (vy + self.lf * r) / vx;
        let ar = -(vy - self.lr * r) / vx;
        let raw = [vy, r, vx * r, af, ar];
        if !self.started {
            self.prev = raw;
            self.f = [0.0, 0.0, af, ar, 0.0];
            self.started = true;
            return;
        }
        let p = self.prev;
        let mid = |i: usize| 0.5 * (raw[i] + p[i]);
        let x = [
            (raw[0] - p[0]) / self.h + mid(2),
            (raw[1] - p[1]) / self.h,
            mid(3),
            mid(4),
            0.0,
        ];
        self.prev = raw;
        for (fi, xi) in self.f.iter_mut().zip(x) {
            *fi = self.a * *fi + (1.0 - self.a) * xi;
        }
        if self.f[2].abs().max(self.f[3].abs()) < self.settings.alpha_min {
            return;
        }
        let (y_lat, y_yaw) = (self.f[0], self.f[1]);
        let phi_lat = Vector2::new(self.f[2], self.f[3]);
        let phi_yaw = Vector2::new(self.lf * self.f[2], -self.lr * self.f[3]);
        let mut lat = Vector2::new(self.theta[0], self.theta[1]);
        let mut yaw = Vector2::new(self.theta[2], self.theta[3]);
        rls(&mut lat, &mut self.p_lat, &phi_lat, y_lat, self.lambda);
        rls(&mut yaw, &mut self.p_yaw, &phi_yaw, y_yaw, self.lambda);
        self.theta = [lat[0], lat[1], yaw[0], yaw[1]];
        for i in 0..4 {
            self.theta[i] = self.theta[i].clamp(self.lo[i], self.hi[i]);
        }
        self.updates += 1;
    }

    /// Append the state ([`ESTIMATOR_STATE_LEN`] values) to `out`.
    pub fn save(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.theta);
        for p in [&self.p_lat, &self.p_yaw] {
            out.extend_from_slice(&[p[(0, 0)], p[(0, 1)], p[(1, 1)]]);
        }
        out.extend_from_slice(&self.f);
        out.extend_from_slice(&self.prev);
        out.push(if self.started { 1.0 } else { 0.0 });
        out.push(self.updates as f64);
    }

    /// Restore a state written by [`StiffnessEstimator::save`]; `Err(index)` names the first
    /// invalid value (the state is then unchanged).
    pub fn restore(&mut self, d: &[f64]) -> Result<(), usize> {
        if d.len() != ESTIMATOR_STATE_LEN {
            return Err(d.len().min(ESTIMATOR_STATE_LEN));
        }
        if let Some(i) = d.iter().position(|v| !v.is_finite()) {
            return Err(i);
        }
        if let Some(i) = (0..4).find(|&i| !(self.lo[i]..=self.hi[i]).contains(&d[i])) {
            return Err(i);
        }
        let p = |o: usize| Matrix2::new(d[o], d[o + 1], d[o + 1], d[o + 2]);
        let (p_lat, p_yaw) = (p(4), p(7));
        for (k, m) in [(4, &p_lat), (7, &p_yaw)] {
            // A covariance is symmetric positive definite.
            if !(m[(0, 0)] > 0.0 && m.determinant() > 0.0) {
                return Err(k);
            }
        }
        let (i_started, i_updates) = (10 + 2 * SIGNALS, 11 + 2 * SIGNALS);
        if d[i_started] != 0.0 && d[i_started] != 1.0 {
            return Err(i_started);
        }
        if d[i_updates] < 0.0 || d[i_updates].fract() != 0.0 {
            return Err(i_updates);
        }
        self.theta = [d[0], d[1], d[2], d[3]];
        self.p_lat = p_lat;
        self.p_yaw = p_yaw;
        self.f.copy_from_slice(&d[10..10 + SIGNALS]);
        self.prev
            .copy_from_slice(&d[10 + SIGNALS..10 + 2 * SIGNALS]);
        self.started = d[i_started] == 1.0;
        self.updates = d[i_updates] as u64;
        Ok(())
    }
}

/// One RLS step with *directional* forgetting, on the information matrix R = P⁻¹:
/// R ← R − (1 − λ) (Rφ)(Rφ)ᵀ/(φᵀRφ) + φφᵀ, then θ ← θ + R⁻¹φ (y − φᵀθ).
///
/// Only the information along the direction being measured again is forgotten; what the
/// regressor does not excite is kept. With plain exponential forgetting, a steady turn (φ nearly
/// constant) lets P grow in the unexcited direction, and the estimate then wanders along it (both
/// lateral ratios swept the whole box on the ramp's arc, measured).
fn rls(theta: &mut Vector2<f64>, p: &mut Matrix2<f64>, phi: &Vector2<f64>, y: f64, lambda: f64) {
    let Some(mut r) = p.try_inverse() else {
        return;
    };
    let rphi = r * phi;
    let q = phi.dot(&rphi);
    if q > 0.0 {
        r -= (1.0 - lambda) * rphi * rphi.transpose() / q;
    }
    r += phi * phi.transpose();
    let Some(pn) = r.try_inverse() else {
        return;
    };
    *theta += pn * phi * (y - phi.dot(theta));
    *p = pn;
    // Keep P exactly symmetric against round-off.
    let off = 0.5 * (p[(0, 1)] + p[(1, 0)]);
    p[(0, 1)] = off;
    p[(1, 0)] = off;
}

#[cfg(test)]
mod tests {
    use super::*;

    const LF: f64 = 1.06;
    const LR: f64 = 1.85;

    fn est(theta0: Stiffness) -> StiffnessEstimator {
        StiffnessEstimator::new(
            theta0,
            [10.0; 4],
            [500.0; 4],
            LF,
            LR,
            0.01,
            EstimatorSettings::default(),
        )
    }

    /// Simulates the linear single-track model (eq. 2–4) with the given ratios under a smooth
    /// two-sine road-wheel angle (continuous, as the plant's lagged angle is) and feeds the
    /// estimator with the samples.
    fn excite(e: &mut StiffnessEstimator, truth: Stiffness, seconds: f64) {
        let (h, vx) = (0.01, 20.0);
        let (mut vy, mut r) = (0.0, 0.0);
        let steer = |t: f64| 0.02 * (1.3 * t).sin() + 0.01 * (3.1 * t).sin();
        let n = (seconds / h) as usize;
        for k in 0..n {
            let t0 = k as f64 * h;
            e.update(vx, vy, r, steer(t0));
            let f = |t: f64, vy: f64, r: f64| {
                let af = steer(t) - (vy + LF * r) / vx;
                let ar = -(vy - LR * r) / vx;
                (
                    truth[0] * af + truth[1] * ar - vx * r,
                    truth[2] * LF * af - truth[3] * LR * ar,
                )
            };
            let hs = h / 10.0;
            for j in 0..10 {
                let t = t0 + j as f64 * hs;
                let k1 = f(t, vy, r);
                let k2 = f(t + 0.5 * hs, vy + 0.5 * hs * k1.0, r + 0.5 * hs * k1.1);
                let k3 = f(t + 0.5 * hs, vy + 0.5 * hs * k2.0, r + 0.5 * hs * k2.1);
                let k4 = f(t + hs, vy + hs * k3.0, r + hs * k3.1);
                vy += hs / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                r += hs / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
        }
    }

    #[test]
    fn converges_to_the_true_ratios_of_a_single_track_plant() {
        let truth = [70.0, 60.0, 50.0, 35.0];
        let mut e = est([133.3, 86.25, 148.0, 95.7]);
        excite(&mut e, truth, 40.0);
        let th = e.theta();
        // Measured after 40 s: 0.12 %, 0.17 %, 0.77 %, 0.75 %; the error falls as 1/T (3.4 % in
        // C_f/I_z after 10 s, 1.6 % after 20 s): the start-up transient stays in the information
        // matrix, which the directional forgetting discounts only slowly here.
        for i in 0..4 {
            let rel = (th[i] - truth[i]).abs() / truth[i];
            assert!(
                rel < 0.02,
                "component {i}: {} vs {} ({rel})",
                th[i],
                truth[i]
            );
        }
        assert!(e.updates() > 500);
    }

    #[test]
    fn understeer_gradient_matches_errata_1() {
        let (m, cf, cr) = (1200.0, 160000.0, 103500.0);
        let e = est([cf / m, cr / m, cf / 1081.0, cr / 1081.0]);
        let g = m * (cr * LR - cf * LF) / (cf * cr * (LF + LR));
        assert!((e.understeer_gradient() - g).abs() < 1e-15 * g.abs().max(1.0) + 1e-15);
    }

    #[test]
    fn no_excitation_leaves_the_estimate_and_covariance_alone() {
        let mut e = est([100.0, 80.0, 90.0, 70.0]);
        let before = e.clone();
        for _ in 0..1000 {
            e.update(20.0, 0.0, 0.0, 0.0);
        }
        assert_eq!(e.theta(), before.theta());
        assert_eq!(e.p_lat, before.p_lat);
        assert_eq!(e.updates(), 0);
    }

    #[test]
    fn projection_keeps_the_estimate_in_the_box() {
        // A plant far softer than the box allows.
        let mut e = StiffnessEstimator::new(
            [100.0; 4],
            [60.0; 4],
            [200.0; 4],
            LF,
            LR,
            0.01,
            EstimatorSettings::default(),
        );
        excite(&mut e, [20.0, 15.0, 20.0, 15.0], 5.0);
        assert!(e.theta().iter().all(|&t| (60.0..=200.0).contains(&t)));
        assert!(e.at_bound());
    }

    #[test]
    fn save_and_restore_round_trip_and_reject_bad_values() {
        let mut e = est([133.3, 86.25, 148.0, 95.7]);
        excite(&mut e, [70.0, 60.0, 50.0, 35.0], 2.0);
        let mut s = Vec::new();
        e.save(&mut s);
        assert_eq!(s.len(), ESTIMATOR_STATE_LEN);
        let mut f = est([133.3, 86.25, 148.0, 95.7]);
        f.restore(&s).unwrap();
        assert_eq!(e, f);
        let mut bad = s.clone();
        bad[0] = 1e6; // outside the box
        assert_eq!(f.restore(&bad), Err(0));
        let mut bad = s.clone();
        bad[4] = -1.0; // covariance not positive definite
        assert_eq!(f.restore(&bad), Err(4));
        let mut bad = s;
        let last = ESTIMATOR_STATE_LEN - 1;
        bad[last] = 1.5;
        assert_eq!(f.restore(&bad), Err(last));
        assert_eq!(e, f, "a refused restore leaves the state unchanged");
    }
}
