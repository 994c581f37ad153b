//! Write the centre line PathController follows as CSV `s,x,y,psi,kappa` (m, m, m, rad, 1/m),
//! sampled every `ds` metres of arc length (default 0.05 m, at most 0.1 m) from s = 0 to the
//! path's length inclusive, so scripts can measure the lateral error from the plant's X, Y
//! independently of the controller's own projection (`pathfmu.geometry`).
//!
//! `cargo run --release -p control --example path_samples -- PATH [--road-id ID] [--lane-id N]
//! [--resources DIR] [--ds METRES] [--out FILE]`
//!
//! PATH is the FMU's `path` parameter and is resolved as the FMU resolves it
//! (`fmu-controller/src/model.rs`, `load_path`): a built-in name, else a relative file found in
//! `--resources` (the FMU's resources/ directory), else the name as given; an OpenDRIVE file
//! follows `road_id` and `lane_id` (empty / 0: the reader's defaults). Between the path's stored
//! samples (≤ 0.25 m apart) the points come from its Hermite interpolation
//! ([`Path::point_at`], [`Path::heading_at`], [`Path::kappa_at`]): the same curve the
//! controller's projection uses. psi is unwrapped (continuous). Without `--out` the CSV goes to
//! stdout. Bad arguments or an unreadable path: a message on stderr and exit status 2.

use control::path::{BUILTIN_PATHS, LaneChoice, Path};
use std::io::Write;

/// Default spacing of the written samples \[m\].
const DS_DEFAULT: f64 = 0.05;
/// Largest spacing accepted \[m\].
const DS_MAX_OUT: f64 = 0.1;

struct Args {
    spec: String,
    lane: LaneChoice,
    resources: Option<std::path::PathBuf>,
    ds: f64,
    out: Option<String>,
}

const USAGE: &str = "usage: path_samples PATH [--road-id ID] [--lane-id N] [--resources DIR] \
                     [--ds METRES (0 < ds <= 0.1, default 0.05)] [--out FILE]";

fn parse_args(argv: &[String]) -> Result<Args, String> {
    let mut spec = None;
    let mut lane = LaneChoice::default();
    let mut resources = None;
    let mut ds = DS_DEFAULT;
    let mut out = None;
    let mut it = argv.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match a.as_str() {
            "--road-id" => lane.road_id = value("--road-id")?,
            "--lane-id" => {
                let v = value("--lane-id")?;
                lane.lane_id = v
                    .parse()
                    .map_err(|_| format!("--lane-id must be an integer, got '{v}'"))?;
            }
            "--resources" => resources = Some(std::path::PathBuf::from(value("--resources")?)),
            "--ds" => {
                let v = value("--ds")?;
                ds = v
                    .parse()
                    .map_err(|_| format!("--ds must be a number, got '{v}'"))?;
            }
            "--out" => out = Some(value("--out")?),
            "-h" | "--help" => return Err(USAGE.to_string()),
            flag if flag.starts_with("--") => return Err(format!("unknown option '{flag}'")),
            positional if spec.is_none() => spec = Some(positional.to_string()),
            extra => return Err(format!("one PATH expected, also got '{extra}'")),
        }
    }
    if !(ds.is_finite() && ds > 0.0 && ds <= DS_MAX_OUT) {
        return Err(format!("--ds must be in (0, {DS_MAX_OUT}] m, got {ds}"));
    }
    let spec = spec.ok_or_else(|| "PATH is missing".to_string())?;
    Ok(Args {
        spec,
        lane,
        resources,
        ds,
        out,
    })
}

/// The `path` value as the FMU resolves it: built-in, then a file in the resources, then as given.
fn resolve(spec: &str, resources: Option<&std::path::Path>) -> String {
    let trimmed = spec.trim();
    if trimmed.is_empty() || BUILTIN_PATHS.contains(&trimmed) {
        return trimmed.to_string();
    }
    if let Some(dir) = resources {
        let candidate = dir.join(trimmed);
        if std::path::Path::new(trimmed).is_relative() && candidate.is_file() {
            return candidate.to_string_lossy().into_owned();
        }
    }
    trimmed.to_string()
}

/// The CSV text: header, then one row per sample at s = k·L/n, n = ceil(L/ds).
fn samples_csv(path: &Path, ds: f64) -> String {
    let length = path.length();
    let n = (length / ds).ceil().max(1.0) as usize;
    let mut text = String::with_capacity(64 * (n + 2));
    text.push_str("s,x,y,psi,kappa\n");
    for k in 0..=n {
        let s = if k == n {
            length
        } else {
            length * k as f64 / n as f64
        };
        let (x, y) = path.point_at(s);
        let psi = path.heading_at(s);
        let kappa = path.kappa_at(s);
        text.push_str(&format!("{s:.6},{x:.6},{y:.6},{psi:.9},{kappa:.9}\n"));
    }
    text
}

fn run() -> Result<(), String> {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = parse_args(&argv)?;
    let resolved = resolve(&args.spec, args.resources.as_deref());
    let path = Path::from_spec_in(&resolved, &args.lane)
        .map_err(|e| format!("path '{}': {e}", args.spec))?;
    let text = samples_csv(&path, args.ds);
    match &args.out {
        Some(file) => std::fs::write(file, text).map_err(|e| format!("cannot write {file}: {e}")),
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| format!("cannot write to stdout: {e}")),
    }
}

fn main() {
    if let Err(msg) = run() {
        eprintln!("path_samples: {msg}");
        std::process::exit(2);
    }
}
