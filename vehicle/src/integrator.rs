//! Fixed-step methods on a fixed-size state (allocation-free): classical fourth-order
//! Runge–Kutta and the explicit midpoint rule, selected by [`Integrator`].

use crate::params::Integrator;
use nalgebra::SVector;

/// One step of size `h` for ẋ = f(x) with the chosen method.
pub fn step<const N: usize>(
    method: Integrator,
    x: &SVector<f64, N>,
    h: f64,
    f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
) -> SVector<f64, N> {
    match method {
        Integrator::Rk4 => rk4(x, h, f),
        Integrator::Midpoint => midpoint(x, h, f),
    }
}

/// One explicit midpoint step of size `h`: x + h·f(x + (h/2)·f(x)) (second order, two
/// evaluations).
pub fn midpoint<const N: usize>(
    x: &SVector<f64, N>,
    h: f64,
    mut f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
) -> SVector<f64, N> {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (0.5 * h)));
    x + k2 * h
}

/// One RK4 step of size `h` for ẋ = f(x) (inputs are held by the caller's closure).
pub fn rk4<const N: usize>(
    x: &SVector<f64, N>,
    h: f64,
    mut f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
) -> SVector<f64, N> {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (0.5 * h)));
    let k3 = f(&(x + k2 * (0.5 * h)));
    let k4 = f(&(x + k3 * h));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// Number of equal substeps for a communication step `h` with substeps of at most `dt_max`
/// (`ceil(h/dt_max)`, with a relative tolerance so that h = 10·dt_max gives 10).
pub fn substeps(h: f64, dt_max: f64) -> usize {
    ((h / dt_max) * (1.0 - 1e-9)).ceil().max(1.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_decay_is_fourth_order() {
        let x0 = SVector::<f64, 1>::new(1.0);
        let mut x = x0;
        for _ in 0..10 {
            x = rk4(&x, 0.1, |x| -x);
        }
        assert!((x[0] - (-1.0f64).exp()).abs() < 1e-6);
    }

    #[test]
    fn midpoint_is_the_second_order_taylor_factor_and_second_order() {
        // For ẋ = −x one midpoint step multiplies by 1 − h + h²/2 exactly.
        let error = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = SVector::<f64, 1>::new(1.0);
            for _ in 0..n {
                x = step(Integrator::Midpoint, &x, h, |x| -x);
            }
            let factor: f64 = 1.0 - h + 0.5 * h * h;
            assert!((x[0] - factor.powi(n as i32)).abs() < 1e-15);
            (x[0] - (-1.0f64).exp()).abs()
        };
        // Halving the step divides the global error by ≈ 2² (by ≈ 2⁴ for RK4).
        let ratio = error(10) / error(20);
        assert!((3.8..4.2).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn step_dispatches_to_midpoint_by_default_and_to_rk4_with_code_1() {
        let x = SVector::<f64, 2>::new(1.0, -0.5);
        let f = |x: &SVector<f64, 2>| SVector::<f64, 2>::new(x[1], -x[0]);
        assert_eq!(Integrator::default(), Integrator::Midpoint);
        assert_eq!(
            step(Integrator::default(), &x, 0.01, f),
            midpoint(&x, 0.01, f)
        );
        let rk = Integrator::try_from(1).expect("code 1");
        assert_eq!(step(rk, &x, 0.01, f), rk4(&x, 0.01, f));
        assert_ne!(rk4(&x, 0.01, f), midpoint(&x, 0.01, f));
    }

    #[test]
    fn substep_count() {
        assert_eq!(substeps(0.01, 1e-3), 10);
        assert_eq!(substeps(0.0105, 1e-3), 11);
        assert_eq!(substeps(1e-4, 1e-3), 1);
    }
}
