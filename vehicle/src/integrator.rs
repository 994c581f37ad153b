//! Classical fourth-order Runge–Kutta step on a fixed-size state (allocation-free).

use nalgebra::SVector;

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
    fn substep_count() {
        assert_eq!(substeps(0.01, 1e-3), 10);
        assert_eq!(substeps(0.0105, 1e-3), 11);
        assert_eq!(substeps(1e-4, 1e-3), 1);
    }
}
