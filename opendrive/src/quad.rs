//! Gauss–Legendre quadrature and a safeguarded Newton solver, the numerical kernels of the curve
//! evaluation and of the arc-length placement of samples.

/// 5-point Gauss–Legendre nodes on \[−1, 1\], in increasing order.
const X: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
/// The matching weights.
const W: [f64; 5] = [
    0.236_926_885_056_189_08,
    0.478_628_670_499_366_47,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_47,
    0.236_926_885_056_189_08,
];

/// ∫ f over \[a, b\] by 5-point Gauss–Legendre on `n` ≥ 1 equal panels (nodes visited in
/// increasing order when a < b). Exact for polynomials of degree ≤ 9 on each panel.
pub(crate) fn gauss5<E>(
    a: f64,
    b: f64,
    n: usize,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<f64, E> {
    let n = n.max(1);
    let h = (b - a) / n as f64;
    let mut sum = 0.0;
    for j in 0..n {
        let m = a + (j as f64 + 0.5) * h;
        let mut panel = 0.0;
        for (x, w) in X.iter().zip(W.iter()) {
            panel += w * f(m + 0.5 * h * x)?;
        }
        sum += panel * 0.5 * h;
    }
    Ok(sum)
}

/// ∫ (f₁, f₂) over \[a, b\] by 5-point Gauss–Legendre on `n` ≥ 1 equal panels.
pub(crate) fn gauss5_pair(a: f64, b: f64, n: usize, f: impl Fn(f64) -> (f64, f64)) -> (f64, f64) {
    let n = n.max(1);
    let h = (b - a) / n as f64;
    let (mut s1, mut s2) = (0.0, 0.0);
    for j in 0..n {
        let m = a + (j as f64 + 0.5) * h;
        let (mut p1, mut p2) = (0.0, 0.0);
        for (x, w) in X.iter().zip(W.iter()) {
            let (v1, v2) = f(m + 0.5 * h * x);
            p1 += w * v1;
            p2 += w * v2;
        }
        s1 += p1 * 0.5 * h;
        s2 += p2 * 0.5 * h;
    }
    (s1, s2)
}

/// Solves g(x) = 0 on \[lo, hi\] for an increasing g with g(lo) ≤ 0 ≤ g(hi); `g` returns the value
/// and the derivative. Newton steps from `x0`; a step that would leave the bracket is replaced by
/// bisection. Stops when a Newton step is below `tol`, or the bracket is (at most 200
/// iterations: enough for bisection alone to reach 1e-12 m from a bracket of 1e8 m).
pub(crate) fn solve_increasing<E>(
    mut lo: f64,
    mut hi: f64,
    x0: f64,
    tol: f64,
    mut g: impl FnMut(f64) -> Result<(f64, f64), E>,
) -> Result<f64, E> {
    let mut x = x0.clamp(lo, hi);
    for _ in 0..200 {
        let (v, d) = g(x)?;
        if v == 0.0 {
            return Ok(x);
        }
        if v < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if d > 0.0 {
            let step = v / d;
            if step.abs() <= tol {
                return Ok((x - step).clamp(lo, hi));
            }
            let newton = x - step;
            if newton > lo && newton < hi {
                x = newton;
                continue;
            }
        }
        if hi - lo <= tol {
            break;
        }
        x = 0.5 * (lo + hi);
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss5_is_exact_for_degree_nine() {
        let f = |t: f64| Ok::<f64, ()>(t.powi(9) - 3.0 * t.powi(4) + 1.0);
        let exact = |t: f64| t.powi(10) / 10.0 - 3.0 * t.powi(5) / 5.0 + t;
        let v = gauss5(-0.5, 2.0, 1, f).unwrap();
        assert!((v - (exact(2.0) - exact(-0.5))).abs() < 1e-12);
    }

    #[test]
    fn solver_finds_the_root_of_a_steep_monotone_function() {
        // x³ + x − 10 = 0 has its root at x = 2.
        let r = solve_increasing(0.0, 100.0, 90.0, 1e-14, |x| {
            Ok::<_, ()>((x * x * x + x - 10.0, 3.0 * x * x + 1.0))
        })
        .unwrap();
        assert!((r - 2.0).abs() < 1e-12);
    }
}
