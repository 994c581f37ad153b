//! Analytic path pieces (line, arc, clothoid) and the two built-in paths `dlc` and `ramp`
//! (issue 4; the paper's Figs 8 and 13 are not available, so both are defined here in code).

use crate::path::interpolation::gauss_legendre5;
use crate::path::{DS_MAX, Path, PathError};

/// First X of the `dlc` path \[m\]: 50 m of (numerically) straight lead-in before X = 0.
pub const DLC_X_START: f64 = -50.0;
/// Last X of the `dlc` path \[m\]: the second transition has settled (|ρ| < 1e-6 1/m) long before.
pub const DLC_X_END: f64 = 250.0;
/// Radius of the `ramp` arc \[m\].
pub const RAMP_RADIUS: f64 = 45.0;

/// Builds a path from analytic pieces whose curvature is linear in arc length (line, arc,
/// clothoid), starting at a pose. Each piece is sampled at ≤ [`DS_MAX`]; heading and curvature at
/// the samples are exact and positions are integrated with 5-point Gauss–Legendre quadrature per
/// sample interval (error ≪ 1 µm).
#[derive(Debug, Clone)]
pub struct PathBuilder {
    s: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    psi: Vec<f64>,
    kappa: Vec<f64>,
    error: Option<PathError>,
}

impl PathBuilder {
    /// Start at (x0, y0) \[m\] with heading ψ0 \[rad\].
    pub fn new(x0: f64, y0: f64, psi0: f64) -> Self {
        PathBuilder {
            s: vec![0.0],
            x: vec![x0],
            y: vec![y0],
            psi: vec![psi0],
            kappa: vec![0.0],
            error: None,
        }
    }

    /// Straight line of `length` \[m\].
    pub fn line(self, length: f64) -> Self {
        self.piece(length, 0.0, 0.0)
    }

    /// Circular arc of curvature `kappa` \[1/m\] (> 0 left) and `length` \[m\].
    pub fn arc(self, kappa: f64, length: f64) -> Self {
        self.piece(length, kappa, kappa)
    }

    /// Clothoid of `length` \[m\] with curvature varying linearly from `kappa_start` to `kappa_end`.
    pub fn clothoid(self, length: f64, kappa_start: f64, kappa_end: f64) -> Self {
        self.piece(length, kappa_start, kappa_end)
    }

    fn piece(mut self, length: f64, k0: f64, k1: f64) -> Self {
        if self.error.is_some() {
            return self;
        }
        if !(length.is_finite() && length > 0.0 && k0.is_finite() && k1.is_finite()) {
            self.error = Some(PathError::InvalidPiece {
                what: format!(
                    "length {length} m, curvature {k0} → {k1} 1/m (need length > 0 and finite values)"
                ),
            });
            return self;
        }
        let n = (length / DS_MAX).ceil().max(1.0) as usize;
        let h = length / n as f64;
        let last = self.s.len() - 1;
        let (s0, x0, y0, p0) = (self.s[last], self.x[last], self.y[last], self.psi[last]);
        // The joint sample takes the new piece's starting curvature.
        self.kappa[last] = k0;
        let dk = (k1 - k0) / length;
        let heading = |sig: f64| p0 + k0 * sig + 0.5 * dk * sig * sig;
        let (mut x, mut y) = (x0, y0);
        for j in 1..=n {
            let (a, b) = ((j - 1) as f64 * h, j as f64 * h);
            x += gauss_legendre5(a, b, |t| heading(t).cos());
            y += gauss_legendre5(a, b, |t| heading(t).sin());
            self.s.push(s0 + b);
            self.x.push(x);
            self.y.push(y);
            self.psi.push(heading(b));
            self.kappa.push(k0 + dk * b);
        }
        self
    }

    /// Finish the path.
    pub fn build(self) -> Result<Path, PathError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        Path::from_samples(self.s, self.x, self.y, self.psi, self.kappa)
    }
}

/// The `dlc` double lane change (issue 4, Falcone-style tanh steps of 3.5 m each):
/// y(X) = 1.75(1 + tanh z1) − 1.75(1 + tanh z2), z1 = 2.4/37.5·(X − 40.785) − 1.2,
/// z2 = 2.4/32.925·(X − 84.69) − 1.2, for X ∈ \[−50, 250\] m. The formula's own tails are the
/// straight lead-in and lead-out (|ρ| < 3e-5 1/m for X < 0 and X > 160 m). s = 0 at X = −50 m, so a
/// vehicle starting at the origin starts at s ≈ 50 m. Peak offset ≈ 3.1 m, peak |ρ| ≈ 0.008 1/m.
/// Heading and curvature are analytic; arc length by Gauss–Legendre quadrature of √(1 + y′²).
pub fn dlc() -> Path {
    let (a1, c1) = (2.4 / 37.5, 40.785);
    let (a2, c2) = (2.4 / 32.925, 84.69);
    let yfun = |xx: f64| {
        let z1 = a1 * (xx - c1) - 1.2;
        let z2 = a2 * (xx - c2) - 1.2;
        let (t1, t2) = (z1.tanh(), z2.tanh());
        let (s1, s2) = (1.0 - t1 * t1, 1.0 - t2 * t2);
        let y = 1.75 * (1.0 + t1) - 1.75 * (1.0 + t2);
        let dy = 1.75 * a1 * s1 - 1.75 * a2 * s2;
        let ddy = -3.5 * a1 * a1 * s1 * t1 + 3.5 * a2 * a2 * s2 * t2;
        (y, dy, ddy)
    };
    let dx = 0.2;
    let n = ((DLC_X_END - DLC_X_START) / dx).round() as usize;
    let (mut s, mut xs, mut ys, mut ps, mut ks) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut acc = 0.0;
    for i in 0..=n {
        let xx = DLC_X_START + i as f64 * dx;
        if i > 0 {
            acc += gauss_legendre5(xx - dx, xx, |t| {
                let (_, d, _) = yfun(t);
                (1.0 + d * d).sqrt()
            });
        }
        let (y, d, dd) = yfun(xx);
        s.push(acc);
        xs.push(xx);
        ys.push(y);
        ps.push(d.atan());
        ks.push(dd / (1.0 + d * d).powf(1.5));
    }
    Path::from_samples(s, xs, ys, ps, ks).expect("built-in dlc path is valid")
}

/// The `ramp` highway exit (issue 4): from the origin heading +x, 100 m straight → 40 m clothoid
/// (ρ 0 → 1/45 1/m) → circular arc R = 45 m sweeping 90° (70.69 m) → 40 m clothoid (1/45 → 0) →
/// 100 m straight; a left turn (ρ > 0), total heading change 90° + 2·25.46° = 140.9°.
/// "Arc through 90°" is read as the arc's own sweep. At μ = 0.35 the arc allows
/// v_max = sf_v·√(μ g R) ≈ 11.2 m/s (sf_v = 0.9, the default; 11.8 m/s at the paper's 0.95).
pub fn ramp() -> Path {
    let k = 1.0 / RAMP_RADIUS;
    PathBuilder::new(0.0, 0.0, 0.0)
        .line(100.0)
        .clothoid(40.0, 0.0, k)
        .arc(k, RAMP_RADIUS * std::f64::consts::FRAC_PI_2)
        .clothoid(40.0, k, 0.0)
        .line(100.0)
        .build()
        .expect("built-in ramp path is valid")
}
