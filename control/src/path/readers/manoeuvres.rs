//! The built-in test-track paths beside `dlc` and `ramp` (issue 10): `iso3888_2`, a smooth
//! centre line through the cone layout of the ISO 3888-2 obstacle-avoidance lane change, and
//! `slalom`, a weave around a row of cones 18 m apart. Both are curves y(X) given in closed form
//! with continuous curvature (the second derivative is continuous and zero where a straight
//! joins), sampled like `dlc` (heading and curvature analytic, arc length by Gauss–Legendre
//! quadrature of √(1 + y′²)).
//!
//! **ISO 3888-2 layout** (section lengths as in the standard's Table 1, total 61 m; widths as
//! functions of the vehicle width b, here b = [`ISO_VEHICLE_WIDTH`]):
//!
//! | section | length \[m\] | width \[m\] | lane centre y \[m\] |
//! |---|---|---|---|
//! | 1 entry | 12 | 1.1·b + 0.25 = 2.23 | 0 |
//! | 2 lane change | 13.5 | — | — |
//! | 3 side lane | 11 | b + 1 = 2.8 | 3.515 |
//! | 4 lane change | 12.5 | — | — |
//! | 5 exit | 12 | min(1.3·b + 0.25, 3) = 2.59 | 0 |
//!
//! Section 3 is offset to the left so that its right cone line is 1 m left of section 1's left
//! cone line: its centre is at w1/2 + 1 + w3/2 = 3.515 m. Section 5 is taken on the entry's
//! centre line (return to the original lane). The path is the centre line of sections 1, 3, 5
//! joined by two cycloidal ramps y = A·(ξ − sin 2πξ / 2π), ξ ∈ \[0, 1\] (curvature zero at both
//! ends), over X ∈ \[7, 31\] and \[31, 54\] m from the start of section 1. Those spans are the
//! longest (lowest curvature) for which a vehicle of width b centred on the path stays inside
//! every gate (its sides within the cone lines over each section's whole length; pinned by the
//! tests), so the path is one a real vehicle could drive between the cones.
//!
//! **Slalom**: cones on the line y = 0 every [`SLALOM_SPACING`] m (the spacing of the usual 18 m
//! passenger-car slalom), [`SLALOM_CONES`] of them, passed alternately on the left and right at
//! a lateral distance [`SLALOM_AMPLITUDE`] of the vehicle's centre (0.6 m between the side of a
//! 1.8 m wide car and the cone): y = a·e(X)·cos(π(X − X_c1)/18) with an envelope e rising and
//! falling over the [`SLALOM_RAMP`] = 36 m before the first and after the last cone (quintic
//! smoothstep), so the curvature is continuous everywhere. Over 36 m the envelope adds 1.9 % to
//! the peak curvature a·(π/18)² = 0.0457 1/m of the cones (over 9 m it would almost triple it).

use crate::path::Path;
use crate::path::interpolation::gauss_legendre5;

/// Vehicle width b the ISO 3888-2 gate widths are computed for \[m\] (a mid-size car; the plant
/// models no body width).
pub const ISO_VEHICLE_WIDTH: f64 = 1.8;
/// X of the start of ISO 3888-2 section 1 \[m\]: 60 m of straight from the origin first.
pub const ISO_X_SECTION1: f64 = 60.0;
/// Lengths of the five ISO 3888-2 sections \[m\] (total 61 m).
pub const ISO_SECTION_LENGTHS: [f64; 5] = [12.0, 13.5, 11.0, 12.5, 12.0];
/// First X of the `iso3888_2` path \[m\] (a vehicle at the origin starts 20 m along it).
pub const ISO_X_START: f64 = -20.0;
/// Last X of the `iso3888_2` path \[m\]: 60 m of straight after section 5.
pub const ISO_X_END: f64 = ISO_X_SECTION1 + 61.0 + 60.0;
/// Cone spacing of the slalom \[m\].
pub const SLALOM_SPACING: f64 = 18.0;
/// Number of slalom cones.
pub const SLALOM_CONES: usize = 8;
/// Lateral distance of the path from each cone \[m\].
pub const SLALOM_AMPLITUDE: f64 = 1.5;
/// Length over which the slalom's amplitude grows before the first cone and decays after the
/// last \[m\]: two cone spacings.
pub const SLALOM_RAMP: f64 = 2.0 * SLALOM_SPACING;
/// X of the first slalom cone \[m\].
pub const SLALOM_X_FIRST_CONE: f64 = 60.0;
/// First X of the `slalom` path \[m\].
pub const SLALOM_X_START: f64 = -20.0;
/// Last X of the `slalom` path \[m\]: 50 m of straight after the envelope has closed.
pub const SLALOM_X_END: f64 = SLALOM_X_FIRST_CONE
    + SLALOM_SPACING * (SLALOM_CONES as f64 - 1.0)
    + 0.5 * SLALOM_SPACING
    + 50.0;

/// One gate of the ISO 3888-2 layout: X range, width and lane centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    /// First X of the section \[m\].
    pub x_start: f64,
    /// Last X of the section \[m\].
    pub x_end: f64,
    /// Width between the cone lines \[m\].
    pub width: f64,
    /// y of the lane's centre \[m\].
    pub centre: f64,
}

/// The three gated sections (1, 3, 5) of the ISO 3888-2 layout for vehicle width
/// [`ISO_VEHICLE_WIDTH`], in path coordinates.
pub fn iso3888_2_gates() -> [Gate; 3] {
    let b = ISO_VEHICLE_WIDTH;
    let l = ISO_SECTION_LENGTHS;
    let w1 = 1.1 * b + 0.25;
    let w3 = b + 1.0;
    let w5 = (1.3 * b + 0.25).min(3.0);
    let x1 = ISO_X_SECTION1;
    let x3 = x1 + l[0] + l[1];
    let x5 = x3 + l[2] + l[3];
    [
        Gate {
            x_start: x1,
            x_end: x1 + l[0],
            width: w1,
            centre: 0.0,
        },
        Gate {
            x_start: x3,
            x_end: x3 + l[2],
            width: w3,
            centre: 0.5 * w1 + 1.0 + 0.5 * w3,
        },
        Gate {
            x_start: x5,
            x_end: x5 + l[4],
            width: w5,
            centre: 0.0,
        },
    ]
}

/// The two cycloidal ramps of `iso3888_2`: (X start, X end) relative to section 1's start.
pub const ISO_RAMPS: [(f64, f64); 2] = [(7.0, 31.0), (31.0, 54.0)];

/// Cycloidal ramp from 0 to `a` over \[x0, x1\]: (y, y′, y″).
fn ramp(x: f64, x0: f64, x1: f64, a: f64) -> (f64, f64, f64) {
    use std::f64::consts::TAU;
    let l = x1 - x0;
    if x <= x0 {
        return (0.0, 0.0, 0.0);
    }
    if x >= x1 {
        return (a, 0.0, 0.0);
    }
    let xi = (x - x0) / l;
    let (s, c) = (TAU * xi).sin_cos();
    (a * (xi - s / TAU), a / l * (1.0 - c), a * TAU / (l * l) * s)
}

/// y(X), y′, y″ of the `iso3888_2` centre line.
pub fn iso3888_2_y(x: f64) -> (f64, f64, f64) {
    let a = iso3888_2_gates()[1].centre;
    let (u0, u1) = ISO_RAMPS[0];
    let (d0, d1) = ISO_RAMPS[1];
    let up = ramp(x, ISO_X_SECTION1 + u0, ISO_X_SECTION1 + u1, a);
    let down = ramp(x, ISO_X_SECTION1 + d0, ISO_X_SECTION1 + d1, a);
    (up.0 - down.0, up.1 - down.1, up.2 - down.2)
}

/// Quintic smoothstep e(t) = t³(10 − 15t + 6t²) on \[0, 1\] and its first two derivatives in t.
fn smoothstep(t: f64) -> (f64, f64, f64) {
    if t <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if t >= 1.0 {
        return (1.0, 0.0, 0.0);
    }
    let u = 1.0 - t;
    (
        t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
        30.0 * t * t * u * u,
        60.0 * t * u * (1.0 - 2.0 * t),
    )
}

/// y(X), y′, y″ of the `slalom` path.
pub fn slalom_y(x: f64) -> (f64, f64, f64) {
    use std::f64::consts::PI;
    let ramp_len = SLALOM_RAMP;
    let last = SLALOM_X_FIRST_CONE + SLALOM_SPACING * (SLALOM_CONES as f64 - 1.0);
    // Envelope: rises over [first − 36, first], falls over [last, last + 36]; derivatives in X.
    let (rise, fall) = (
        smoothstep((x - (SLALOM_X_FIRST_CONE - ramp_len)) / ramp_len),
        smoothstep((last + ramp_len - x) / ramp_len),
    );
    let e = rise.0 * fall.0;
    let de = (rise.1 * fall.0 - rise.0 * fall.1) / ramp_len;
    let dde = (rise.2 * fall.0 - 2.0 * rise.1 * fall.1 + rise.0 * fall.2) / (ramp_len * ramp_len);
    let w = PI / SLALOM_SPACING;
    let (s, c) = (w * (x - SLALOM_X_FIRST_CONE)).sin_cos();
    let a = SLALOM_AMPLITUDE;
    (
        a * e * c,
        a * (de * c - e * w * s),
        a * (dde * c - 2.0 * de * w * s - e * w * w * c),
    )
}

/// A path along the graph y(X) for X ∈ \[x_start, x_end\], sampled every `dx` in X.
fn graph(x_start: f64, x_end: f64, dx: f64, yfun: impl Fn(f64) -> (f64, f64, f64)) -> Path {
    let n = ((x_end - x_start) / dx).round() as usize;
    let mut cols: [Vec<f64>; 5] = Default::default();
    let mut acc = 0.0;
    for i in 0..=n {
        let xx = x_start + i as f64 * dx;
        if i > 0 {
            acc += gauss_legendre5(xx - dx, xx, |t| {
                let (_, d, _) = yfun(t);
                (1.0 + d * d).sqrt()
            });
        }
        let (y, d, dd) = yfun(xx);
        for (col, v) in cols
            .iter_mut()
            .zip([acc, xx, y, d.atan(), dd / (1.0 + d * d).powf(1.5)])
        {
            col.push(v);
        }
    }
    let [s, xs, ys, ps, ks] = cols;
    Path::from_samples(s, xs, ys, ps, ks).expect("built-in graph path is valid")
}

/// The `iso3888_2` path (see the module documentation): X ∈ \[−20, 181\] m, section 1 from
/// X = 60 m, back on y = 0 from X = 114 m.
pub fn iso3888_2() -> Path {
    graph(ISO_X_START, ISO_X_END, 0.2, iso3888_2_y)
}

/// The `slalom` path (see the module documentation): X ∈ \[−20, 272\] m, cones at
/// X = 60, 78, …, 186 m, the first passed on the left (y = +1.5 m).
pub fn slalom() -> Path {
    graph(SLALOM_X_START, SLALOM_X_END, 0.2, slalom_y)
}
