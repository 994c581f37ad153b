//! The steering actuator as the controller models it (issue 11 item 2): a dead time d followed
//! by a first-order lag τ, with the controller's own zero-order hold adding h/2 of effective delay
//! (the command computed at t_k acts on [t_k, t_k + h); its mean age is h/2).
//!
//! The delay T = d + h/2 is represented by its first-order Padé approximation, so the model is
//! the rational, 2-state system (states [p, δ], input u, output δ):
//!
//! ```text
//! ṗ = (2/T)(u − p)              y = 2p − u   ≈ u(t − T)
//! δ̇ = (y − δ)/τ = (2p − u − δ)/τ
//! ```
//!
//! Its DC gain is 1 and its mean delay −G′(0)/G(0) is T + τ (tested). The design model of the
//! synthesis uses these continuous-time matrices; the controller propagates its own copy of the
//! actuator with their exact zero-order-hold discretisation over the sample time
//! ([`ActuatorModel`]), so the copy agrees with the design model at every sample.

use nalgebra::{Matrix2, Matrix3, Vector2};

/// Parameters of the steering actuator the controller is told about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringActuator {
    /// First-order lag τ \[s\] (> 0).
    pub tau: f64,
    /// Dead time d \[s\] (≥ 0).
    pub delay: f64,
}

impl SteeringActuator {
    /// The effective delay T = d + h/2 that the Padé stage stands for \[s\].
    pub fn pade_time(&self, h: f64) -> f64 {
        self.delay + 0.5 * h
    }

    /// Continuous-time (A, B) of the 2-state model for Padé time `t` = T and lag τ.
    pub fn continuous(tau: f64, t: f64) -> (Matrix2<f64>, Vector2<f64>) {
        let a = Matrix2::new(-2.0 / t, 0.0, 2.0 / tau, -1.0 / tau);
        let b = Vector2::new(2.0 / t, -1.0 / tau);
        (a, b)
    }
}

/// The controller's running copy of the actuator: exact ZOH discretisation of
/// [`SteeringActuator::continuous`] over the sample time h, and its state [p, δ].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorModel {
    ad: Matrix2<f64>,
    bd: Vector2<f64>,
    /// State [p, δ]: Padé state and modelled road-wheel angle \[rad\].
    pub z: Vector2<f64>,
}

impl ActuatorModel {
    /// The discretised model of `act` for sample time `h`, at rest (z = 0).
    pub fn new(act: &SteeringActuator, h: f64) -> Self {
        let (a, b) = SteeringActuator::continuous(act.tau, act.pade_time(h));
        let (ad, bd) = zoh2(&a, &b, h);
        ActuatorModel {
            ad,
            bd,
            z: Vector2::zeros(),
        }
    }

    /// One sample with the command `u` held over it.
    pub fn step(&mut self, u: f64) {
        self.z = self.ad * self.z + self.bd * u;
    }

    /// The discrete matrices (A_d, B_d).
    pub fn discrete(&self) -> (Matrix2<f64>, Vector2<f64>) {
        (self.ad, self.bd)
    }
}

/// Exact zero-order-hold discretisation of a 2-state system: exp([[A h, B h], [0, 0]]).
pub fn zoh2(a: &Matrix2<f64>, b: &Vector2<f64>, h: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let mut m = Matrix3::zeros();
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(a * h));
    m.fixed_view_mut::<2, 1>(0, 2).copy_from(&(b * h));
    let e = m.exp();
    (
        e.fixed_view::<2, 2>(0, 0).into_owned(),
        e.fixed_view::<2, 1>(0, 2).into_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const ACT: SteeringActuator = SteeringActuator {
        tau: 0.1,
        delay: 0.05,
    };

    #[test]
    fn dc_gain_is_one_and_mean_delay_is_pade_time_plus_lag() {
        let t = ACT.pade_time(0.01);
        let (a, b) = SteeringActuator::continuous(ACT.tau, t);
        let ainv = a.try_inverse().unwrap();
        let c = nalgebra::RowVector2::new(0.0, 1.0);
        // G(0) = −C A⁻¹ B, G'(0) = −C A⁻² B.
        let g0 = -(c * ainv * b)[0];
        let g1 = -(c * ainv * ainv * b)[0];
        assert!((g0 - 1.0).abs() < 1e-12, "DC gain {g0}");
        assert!(
            (-g1 / g0 - (t + ACT.tau)).abs() < 1e-12,
            "mean delay {}",
            -g1 / g0
        );
    }

    #[test]
    fn discrete_copy_matches_the_continuous_step_response() {
        // Step response of the continuous model in closed form vs the sampled copy.
        let h = 0.01;
        let t = ACT.pade_time(h);
        let (a, b) = SteeringActuator::continuous(ACT.tau, t);
        let mut m = ActuatorModel::new(&ACT, h);
        for k in 1..=200 {
            m.step(1.0);
            let tk = k as f64 * h;
            // x(t) = A⁻¹(e^{At} − I) B for a unit step from rest.
            let x = a.try_inverse().unwrap() * ((a * tk).exp() - Matrix2::identity()) * b;
            assert!((m.z - x).norm() < 1e-12, "k = {k}: {:?} vs {:?}", m.z, x);
        }
        assert!((m.z[1] - 1.0).abs() < 1e-6, "settles at 1: {}", m.z[1]);
    }
}
