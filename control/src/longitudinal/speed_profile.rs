//! Safe speed profile along the path (paper Sect. 3.4, eq. 51–57, corrected per errata 22–23).
//!
//! The friction ellipse √(a_x² + a_y²) ≤ μ g (eq. 51) with a_y = vx² ρ (eq. 52) gives
//! - the curvature limit v_max(s) = sf_v √(μ g/|ρ(s)|) (eq. 53–54), capped by the cruise speed;
//! - the admissible longitudinal acceleration magnitude
//!   a_max(v, ρ) = sf_ax √(max(0, (μ_s g)² − (v² ρ)²)) (eq. 55; errata 22: a bound on acceleration,
//!   with max(0, ·) under the root). For traction (speeding up) it is scaled by the driven axle's
//!   static load share `drive_share` (errata 23); braking uses all four wheels.
//!
//! **Deviation from eq. (55):** the ellipse uses μ_s = sf_v²·μ instead of μ, i.e. the same share of
//! the friction that the curvature limit itself uses (sf_v² = 81 % lateral at v_max with the default
//! sf_v = 0.9, 90 % with the paper's 0.95). With the full
//! μ g of eq. (55), braking continues into the clothoid at up to ≈ 97 % of μ g combined, and in
//! closed loop with the two-track plant (load transfer, actuator lag) the most loaded tyre
//! saturated (utilisation 1.1–1.5 on the `ramp` at μ = 0.35). With μ_s the combined demand never
//! exceeds sf_v² μ g, and the deceleration is done before and early in the turn-in. The curvature
//! limit of eq. (53) is unchanged (v_max ≈ 11.8 m/s on the `ramp` arc at sf_v = 0.95).
//!
//! Instead of evaluating eq. (56)–(57) only at the vehicle's position, the profile is computed once
//! along s on the path's samples (issue 4):
//! - **backward pass** (deceleration into curves): v_i = min(v_lim,i, √(v_{i+1}² + 2 a_max Δs)),
//!   i.e. the latest-braking profile at the admissible deceleration. Along it, the constant
//!   deceleration that reaches v_maxcur at the summit from any point, (v² − v_maxcur²)/(2 s_dis)
//!   (eq. 56 with the missing factor 2, errata 23), is the mean of the profile's deceleration over
//!   \[s, s_summit\] and hence ≤ a_max: the distance criterion of eq. (57) holds by construction and
//!   braking does not start earlier than needed;
//! - **forward pass** (acceleration out of the turn and from the entry speed):
//!   v_{i+1} = min(v_{i+1}, √(v_i² + 2 a_max,traction Δs)), started from the vehicle's entry speed at
//!   its first projected s (the vehicle's speed at the first control step).
//!
//! - **smoothing** of corners of the profile (jerk), see [`SpeedProfile::set_entry`] (not in the
//!   paper).
//!
//! a_max is evaluated at both ends of each interval with the larger |ρ| and the larger candidate
//! speed, so the discrete profile stays inside the ellipse. Outputs at s: vx_ref(s) (linear
//! interpolation) and ax_ref(s) = d(v²/2)/ds on the interval (the time derivative of vx_ref seen by
//! a vehicle that follows it).

use crate::model::G_ACC;
use crate::path::{Path, PathError, reserve_samples};

/// Speed profile parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedProfileParams {
    /// Cruise (desired) speed \[m/s\].
    pub v_cruise: f64,
    /// Friction estimate μ.
    pub mu: f64,
    /// Safety factor on speed sf_v (paper: 0.95).
    pub sf_v: f64,
    /// Safety factor on acceleration sf_ax (paper: 0.85).
    pub sf_ax: f64,
    /// Static load share of the driven axle(s) in (0, 1] (errata 23; 1 = all-wheel drive).
    pub drive_share: f64,
    /// Comfort cap on |a_x| of the profile \[m/s²\] (in addition to the friction ellipse).
    pub ax_max: f64,
    /// Width w of the smoothing window \[m\]; 0 disables smoothing (see [`SpeedProfile::set_entry`]).
    pub smoothing: f64,
}

/// A speed profile on the path's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    params: SpeedProfileParams,
    /// Arc-length samples \[m\] (those of the path).
    s: Vec<f64>,
    /// |ρ| at the samples \[1/m\].
    kabs: Vec<f64>,
    /// Curvature- and cruise-limited speed after the backward pass \[m/s\].
    v_backward: Vec<f64>,
    /// Final profile after the forward pass and smoothing \[m/s\].
    v: Vec<f64>,
    /// Scratch buffer for the smoothing (no allocation in `set_entry`).
    work: Vec<f64>,
}

impl SpeedProfileParams {
    /// Curvature limit min(v_cruise, sf_v √(μ g/|ρ|)) (eq. 53).
    pub fn v_limit(&self, kappa_abs: f64) -> f64 {
        if kappa_abs <= 1e-9 {
            self.v_cruise
        } else {
            self.v_cruise
                .min(self.sf_v * (self.mu * G_ACC / kappa_abs).sqrt())
        }
    }

    /// Admissible |a_x| at speed v and curvature |ρ| (eq. 55 with μ_s = sf_v² μ, errata 22; see
    /// the module doc), times `share`.
    pub fn a_limit(&self, v: f64, kappa_abs: f64, share: f64) -> f64 {
        let mg = self.sf_v * self.sf_v * self.mu * G_ACC;
        let ay = v * v * kappa_abs;
        (self.sf_ax * share * (mg * mg - ay * ay).max(0.0).sqrt()).min(self.ax_max)
    }
}

impl SpeedProfile {
    /// Build the profile (backward pass) on the samples of `path`; the forward pass starts at
    /// s = 0 with the cruise speed until [`SpeedProfile::set_entry`] is called. Its five arrays
    /// of the path's length are reserved fallibly: [`PathError::OutOfMemory`] if the system
    /// refuses the memory (the path's own arrays were reserved the same way).
    pub fn new(path: &Path, params: SpeedProfileParams) -> Result<Self, PathError> {
        let n = path.s_samples().len();
        let filled = |values: &mut dyn Iterator<Item = f64>| -> Result<Vec<f64>, PathError> {
            let mut v = reserve_samples(n)?;
            v.extend(values);
            Ok(v)
        };
        let s = filled(&mut path.s_samples().iter().copied())?;
        let kabs = filled(&mut path.kappa_samples().iter().map(|k| k.abs()))?;
        let mut vb = filled(&mut kabs.iter().map(|&k| params.v_limit(k)))?;
        for i in (0..n - 1).rev() {
            let ds = s[i + 1] - s[i];
            let k = kabs[i].max(kabs[i + 1]);
            let a1 = params.a_limit(vb[i + 1], k, 1.0);
            let cand = (vb[i + 1] * vb[i + 1] + 2.0 * a1 * ds).sqrt();
            let a2 = params.a_limit(cand, k, 1.0);
            let reach = (vb[i + 1] * vb[i + 1] + 2.0 * a1.min(a2) * ds).sqrt();
            vb[i] = vb[i].min(reach);
        }
        let v = filled(&mut vb.iter().copied())?;
        let work = filled(&mut vb.iter().copied())?;
        let mut p = SpeedProfile {
            params,
            s,
            kabs,
            v,
            work,
            v_backward: vb,
        };
        p.set_entry(0.0, params.v_cruise);
        Ok(p)
    }

    /// The parameters.
    pub fn params(&self) -> &SpeedProfileParams {
        &self.params
    }

    /// Forward pass from the entry speed `v_entry` \[m/s\] at arc length `s_entry` \[m\], then the
    /// smoothing below (no allocation). Before s_entry the profile is the backward-pass profile.
    pub fn set_entry(&mut self, s_entry: f64, v_entry: f64) {
        let n = self.s.len();
        self.v.copy_from_slice(&self.v_backward);
        let k0 = self
            .s
            .partition_point(|&x| x <= s_entry)
            .saturating_sub(1)
            .min(n - 1);
        let ve = v_entry.max(0.0);
        // The entry sample: the vehicle cannot be asked to jump above its speed; if it is faster
        // than the backward profile the profile still demands the backward-pass speed.
        self.v[k0] = self.v[k0].min(ve.max(0.0));
        for i in k0..n - 1 {
            let ds = self.s[i + 1] - self.s[i];
            let k = self.kabs[i].max(self.kabs[i + 1]);
            let a1 = self.params.a_limit(self.v[i], k, self.params.drive_share);
            let cand = (self.v[i] * self.v[i] + 2.0 * a1 * ds).sqrt();
            let a2 = self.params.a_limit(cand, k, self.params.drive_share);
            let reach = (self.v[i] * self.v[i] + 2.0 * a1.min(a2) * ds).sqrt();
            self.v[i + 1] = self.v[i + 1].min(reach);
        }
        self.smooth();
    }

    /// Jerk smoothing of the profile (a choice of pathfmu, not in the paper): the latest-braking
    /// profile has corners in v(s) where the deceleration jumps (e.g. from 0 to −2.2 m/s² at the
    /// braking point), which a vehicle with actuator lag cannot follow and which the τ̂ adaptation
    /// then misreads as mass. With half-width h = w/2, v²(s) is replaced by the moving average
    /// over \[s − h, s + h\] of the moving minimum over \[t − h, t + h\] of v². Every window of the
    /// minimum contains s, so the result is ≤ the unsmoothed profile everywhere (all speed limits
    /// hold), and v² is continuously differentiable across former corners (the acceleration
    /// ramps over ≈ w instead of jumping).
    fn smooth(&mut self) {
        let h = 0.5 * self.params.smoothing;
        if h <= 0.0 {
            return;
        }
        let n = self.s.len();
        let (mut lo, mut hi) = (0usize, 0usize);
        for i in 0..n {
            while self.s[i] - self.s[lo] > h {
                lo += 1;
            }
            while hi + 1 < n && self.s[hi + 1] - self.s[i] <= h {
                hi += 1;
            }
            let mut m = f64::INFINITY;
            for vj in &self.v[lo..=hi] {
                m = m.min(vj * vj);
            }
            self.work[i] = m;
        }
        let (mut lo, mut hi, mut sum) = (0usize, 0usize, self.work[0]);
        for i in 0..n {
            while hi + 1 < n && self.s[hi + 1] - self.s[i] <= h {
                hi += 1;
                sum += self.work[hi];
            }
            while self.s[i] - self.s[lo] > h {
                sum -= self.work[lo];
                lo += 1;
            }
            let mean = (sum / (hi - lo + 1) as f64).max(0.0);
            self.v[i] = mean.sqrt().min(self.v[i]);
        }
    }

    /// Profile samples \[m/s\] (on the path's s samples).
    pub fn v_samples(&self) -> &[f64] {
        &self.v
    }

    /// Arc-length samples \[m\].
    pub fn s_samples(&self) -> &[f64] {
        &self.s
    }

    /// (vx_ref, ax_ref) at arc length s \[m\] (clamped to the path).
    pub fn reference(&self, s: f64) -> (f64, f64) {
        let n = self.s.len();
        let s = s.clamp(self.s[0], self.s[n - 1]);
        let i = self
            .s
            .partition_point(|&x| x <= s)
            .saturating_sub(1)
            .min(n - 2);
        let ds = self.s[i + 1] - self.s[i];
        let u = ((s - self.s[i]) / ds).clamp(0.0, 1.0);
        let (v0, v1) = (self.v[i], self.v[i + 1]);
        let v = v0 + u * (v1 - v0);
        let a = (v1 * v1 - v0 * v0) / (2.0 * ds);
        (v, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::{RAMP_RADIUS, dlc, ramp};

    fn params(mu: f64, v: f64) -> SpeedProfileParams {
        SpeedProfileParams {
            v_cruise: v,
            mu,
            sf_v: 0.95,
            sf_ax: 0.85,
            drive_share: 1.0,
            ax_max: 10.0,
            smoothing: 10.0,
        }
    }

    #[test]
    fn ramp_profile_respects_friction_ellipse_and_arc_speed() {
        let path = ramp();
        let mut prof = SpeedProfile::new(&path, params(0.35, 15.0)).unwrap();
        prof.set_entry(0.0, 15.0);
        let vmax_arc = 0.95 * (0.35 * G_ACC * RAMP_RADIUS).sqrt();
        assert!((vmax_arc - 11.8).abs() < 0.05, "{vmax_arc}");
        let mg = 0.35 * G_ACC;
        let (s, v) = (prof.s_samples(), prof.v_samples());
        let mut worst: f64 = 0.0;
        for i in 0..s.len() - 1 {
            let sm = 0.5 * (s[i] + s[i + 1]);
            let (vr, ar) = prof.reference(sm);
            let k = path.kappa_at(sm).abs();
            let util = (ar * ar + (vr * vr * k).powi(2)).sqrt() / mg;
            worst = worst.max(util);
            for &j in &[i, i + 1] {
                let kj = path.kappa_samples()[j].abs();
                assert!(
                    v[j] * v[j] * kj <= 0.95 * 0.95 * mg * (1.0 + 1e-9),
                    "lateral at s {}",
                    s[j]
                );
            }
        }
        // Combined demand within sf_v² μ g (module doc), and the ellipse is actually used.
        assert!(worst <= 0.95 * 0.95 + 1e-9, "friction utilisation {worst}");
        assert!(worst > 0.85, "the profile should use the ellipse: {worst}");
        // On the arc the profile is the curvature limit.
        let mid_arc = 140.0 + RAMP_RADIUS * std::f64::consts::FRAC_PI_4;
        let (va, aa) = prof.reference(mid_arc);
        assert!((va - vmax_arc).abs() < 1e-9 && aa.abs() < 1e-9, "{va} {aa}");
        // Starts at the entry speed, brakes before the turn, recovers the cruise speed after.
        assert_eq!(prof.reference(0.0).0, 15.0);
        assert!(prof.reference(120.0).0 < 15.0 && prof.reference(120.0).1 < 0.0);
        assert!((prof.reference(path.length()).0 - 15.0).abs() < 1e-9);
    }

    #[test]
    fn braking_starts_no_earlier_than_needed() {
        // The backward pass brakes at the admissible deceleration: the first sample below cruise
        // is within one sample of where constant-friction braking would have to start.
        let path = ramp();
        let prof = SpeedProfile::new(&path, params(0.35, 15.0)).unwrap();
        let s_first = prof
            .s_samples()
            .iter()
            .zip(prof.v_samples())
            .find(|(_, v)| **v < 15.0 - 1e-9)
            .map(|(s, _)| *s)
            .unwrap();
        let a = 0.85 * 0.95 * 0.95 * 0.35 * G_ACC;
        // Lower bound of the distance needed (straight-line braking, ignores the clothoid's
        // reduced deceleration): (15² − 11.8²)/(2a) before the arc start at s = 140 m.
        let vmax_arc = 0.95 * (0.35 * G_ACC * RAMP_RADIUS).sqrt();
        let d_min = (15.0f64.powi(2) - vmax_arc.powi(2)) / (2.0 * a);
        assert!(s_first < 140.0 - d_min, "braking starts at {s_first}");
        assert!(s_first > 60.0, "braking starts too early at {s_first}");
    }

    #[test]
    fn smoothing_stays_below_unsmoothed_profile_and_limits_jerk() {
        let path = ramp();
        let raw = SpeedProfile::new(
            &path,
            SpeedProfileParams {
                smoothing: 0.0,
                ..params(0.35, 15.0)
            },
        )
        .unwrap();
        let smooth = SpeedProfile::new(&path, params(0.35, 15.0)).unwrap();
        let (vr, vs) = (raw.v_samples(), smooth.v_samples());
        assert!(vr.iter().zip(vs).all(|(r, s)| *s <= *r + 1e-12));
        // Largest change of a_x between neighbouring samples: a jump without smoothing.
        let jump = |p: &SpeedProfile| {
            let s = p.s_samples();
            let a: Vec<f64> = (0..s.len() - 1)
                .map(|i| p.reference(0.5 * (s[i] + s[i + 1])).1)
                .collect();
            a.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max)
        };
        assert!(jump(&raw) > 1.0, "raw profile jump {}", jump(&raw));
        assert!(
            jump(&smooth) < 0.2,
            "smoothed profile jump {}",
            jump(&smooth)
        );
    }

    #[test]
    fn dlc_at_25_is_constant() {
        let path = dlc();
        let prof = SpeedProfile::new(&path, params(0.75, 25.0)).unwrap();
        assert!(prof.v_samples().iter().all(|&v| (v - 25.0).abs() < 1e-12));
    }

    #[test]
    fn entry_below_cruise_accelerates_within_traction_limit() {
        let path = dlc();
        let mut prof = SpeedProfile::new(
            &path,
            SpeedProfileParams {
                drive_share: 0.6,
                ..params(0.75, 25.0)
            },
        )
        .unwrap();
        prof.set_entry(50.0, 20.0);
        let (v, a) = prof.reference(50.0);
        assert!((v - 20.0).abs() < 0.05, "v {v}");
        assert!(a > 0.0 && a <= 0.85 * 0.6 * 0.75 * G_ACC + 1e-9, "a {a}");
        assert_eq!(
            prof.reference(10.0).0,
            25.0,
            "before the entry point the backward profile applies"
        );
    }

    #[test]
    fn a_refused_reservation_is_an_error_not_an_abort() {
        // More samples than the address space holds: try_reserve refuses without allocating.
        let n = usize::MAX / 4;
        match crate::path::reserve_samples(n) {
            Err(PathError::OutOfMemory { samples, bytes }) => {
                assert_eq!((samples, bytes), (n, usize::MAX));
                let msg = PathError::OutOfMemory { samples, bytes }.to_string();
                assert!(msg.contains("cannot allocate"), "{msg}");
            }
            other => panic!("{other:?}"),
        }
    }
}
