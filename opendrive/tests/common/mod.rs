//! Helpers shared by the integration tests: small OpenDRIVE documents written by hand, fixture
//! files, Simpson quadrature, and the error bookkeeping that the accuracy tests print.
#![allow(dead_code)]

pub mod broken;

use std::path::PathBuf;

/// A document with `roads` inside `<OpenDRIVE>` and a 1.6 header.
pub fn doc(roads: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<OpenDRIVE>\n  <header revMajor=\"1\" revMinor=\"6\"/>\n{roads}</OpenDRIVE>\n"
    )
}

/// A `<road>` (junction -1) with the given planView geometries and `<lanes>` content.
pub fn road(id: &str, length: f64, geometries: &str, lanes: &str) -> String {
    format!(
        "  <road id=\"{id}\" junction=\"-1\" length=\"{length}\">\n    <planView>\n{geometries}    </planView>\n    <lanes>\n{lanes}    </lanes>\n  </road>\n"
    )
}

/// One `<geometry>` with the curve element `curve` (e.g. `<line/>`).
pub fn geometry(s: f64, x: f64, y: f64, hdg: f64, length: f64, curve: &str) -> String {
    format!(
        "      <geometry s=\"{s}\" x=\"{x}\" y=\"{y}\" hdg=\"{hdg}\" length=\"{length}\">{curve}</geometry>\n"
    )
}

/// A `<lane>` with one constant `<width>`.
pub fn lane(id: i32, width: f64) -> String {
    lane_typed(id, "driving", &width_record(0.0, [width, 0.0, 0.0, 0.0]))
}

/// A `<lane>` of a type with the given `<width>` records.
pub fn lane_typed(id: i32, lane_type: &str, widths: &str) -> String {
    format!("          <lane id=\"{id}\" type=\"{lane_type}\" level=\"false\">{widths}</lane>\n")
}

/// A `<width>` record.
pub fn width_record(s_offset: f64, c: [f64; 4]) -> String {
    format!(
        "<width sOffset=\"{s_offset}\" a=\"{}\" b=\"{}\" c=\"{}\" d=\"{}\"/>",
        c[0], c[1], c[2], c[3]
    )
}

/// A `<laneSection>` with `left` and `right` lanes (already written) and the centre lane.
pub fn section(s: f64, left: &str, right: &str) -> String {
    format!(
        "      <laneSection s=\"{s}\">\n        <left>\n{left}        </left>\n        <center><lane id=\"0\" type=\"none\" level=\"false\"/></center>\n        <right>\n{right}        </right>\n      </laneSection>\n"
    )
}

/// One lane section at s = 0 with constant widths: `left[k]` is lane k + 1, `right[k]` lane −(k + 1).
pub fn simple_lanes(left: &[f64], right: &[f64]) -> String {
    let l: String = left
        .iter()
        .enumerate()
        .rev()
        .map(|(k, w)| lane(k as i32 + 1, *w))
        .collect();
    let r: String = right
        .iter()
        .enumerate()
        .map(|(k, w)| lane(-(k as i32 + 1), *w))
        .collect();
    section(0.0, &l, &r)
}

/// A `<laneOffset>` record.
pub fn lane_offset(s: f64, c: [f64; 4]) -> String {
    format!(
        "      <laneOffset s=\"{s}\" a=\"{}\" b=\"{}\" c=\"{}\" d=\"{}\"/>\n",
        c[0], c[1], c[2], c[3]
    )
}

/// Path of a file in tests/data.
pub fn data_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("data")
        .join(name)
}

/// Contents of a file in tests/data.
pub fn data(name: &str) -> String {
    std::fs::read_to_string(data_path(name)).expect("fixture readable")
}

/// ∫ f over [a, b] by composite Simpson with `n` (even) intervals.
pub fn simpson(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let n = n + n % 2;
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + i as f64 * h);
    }
    sum * h / 3.0
}

/// Value and first two derivatives of a + b·x + c·x² + d·x³.
pub fn cubic(c: [f64; 4], x: f64) -> [f64; 3] {
    [
        c[0] + x * (c[1] + x * (c[2] + x * c[3])),
        c[1] + x * (2.0 * c[2] + 3.0 * x * c[3]),
        2.0 * c[2] + 6.0 * x * c[3],
    ]
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    opendrive::wrap_angle(a)
}

/// Largest errors seen: position, heading, curvature, arc length.
#[derive(Debug, Default, Clone, Copy)]
pub struct MaxErr {
    pub pos: f64,
    pub psi: f64,
    pub kappa: f64,
    pub s: f64,
}

impl MaxErr {
    pub fn add(&mut self, pos: f64, psi: f64, kappa: f64, s: f64) {
        self.pos = self.pos.max(pos.abs());
        self.psi = self.psi.max(psi.abs());
        self.kappa = self.kappa.max(kappa.abs());
        self.s = self.s.max(s.abs());
    }

    /// Prints the figures (seen with `--nocapture`) and checks them against the bounds.
    pub fn check(&self, what: &str, pos: f64, psi: f64, kappa: f64, s: f64) {
        eprintln!(
            "{what}: max |position error| {:.3e} m, |heading error| {:.3e} rad, |curvature error| {:.3e} 1/m, |arc length error| {:.3e} m",
            self.pos, self.psi, self.kappa, self.s
        );
        assert!(
            self.pos <= pos,
            "{what}: position error {} > {pos}",
            self.pos
        );
        assert!(
            self.psi <= psi,
            "{what}: heading error {} > {psi}",
            self.psi
        );
        assert!(
            self.kappa <= kappa,
            "{what}: curvature error {} > {kappa}",
            self.kappa
        );
        assert!(self.s <= s, "{what}: arc length error {} > {s}", self.s);
    }
}

/// Checks the spacing of consecutive samples: ≤ `max` (to rounding) and > 0.
pub fn check_spacing(samples: &[opendrive::Sample], max: f64) {
    for w in samples.windows(2) {
        let ds = w[1].s - w[0].s;
        assert!(
            ds > 0.0 && ds <= max * (1.0 + 1e-9),
            "spacing {ds} at s = {}",
            w[0].s
        );
        let chord = (w[1].x - w[0].x).hypot(w[1].y - w[0].y);
        assert!(
            chord <= ds * (1.0 + 1e-9) + 1e-12,
            "chord {chord} longer than arc {ds}"
        );
    }
}
