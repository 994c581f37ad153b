//! `pathfmu-master`: runs a scenario file through the packaged FMUs with the Rust master.
//!
//! ```text
//! pathfmu-master SCENARIO.toml [--fmu-dir target/fmu] [--controller N] [--out run.csv]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

const PLANT: [&str; 11] = [
    "X", "Y", "psi", "vx", "vy", "r", "ax", "ay", "delta", "beta", "util_max",
];
const CTRL: [&str; 12] = [
    "delta_cmd",
    "Fx_cmd",
    "e_y",
    "e_psi",
    "s",
    "kappa",
    "vx_ref",
    "delta_ffw",
    "delta_fb",
    "m_hat",
    "w5_hat",
    "S",
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut scenario = None;
    let mut fmu_dir = PathBuf::from("target/fmu");
    let mut out = None;
    let mut controller = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--fmu-dir" => fmu_dir = it.next().map(PathBuf::from).unwrap_or(fmu_dir),
            "--out" => out = it.next().map(PathBuf::from),
            "--controller" => controller = it.next().and_then(|s| s.parse::<i64>().ok()),
            "-h" | "--help" => {
                println!(
                    "usage: pathfmu-master SCENARIO.toml [--fmu-dir target/fmu] [--controller N] [--out run.csv]\n\nRuns PathController.fmu <-> VehiclePlant.fmu (Gauss-Seidel: controller steps first on y(t), then the plant on u(t))."
                );
                return ExitCode::SUCCESS;
            }
            s => scenario = Some(PathBuf::from(s)),
        }
    }
    let Some(scenario) = scenario else {
        eprintln!(
            "pathfmu-master: give a scenario file (e.g. scripts/scenarios/dlc.toml); --help for usage"
        );
        return ExitCode::from(2);
    };
    let text = match std::fs::read_to_string(&scenario) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("pathfmu-master: cannot read {}: {e}", scenario.display());
            return ExitCode::FAILURE;
        }
    };
    let mut sc = match master::Scenario::from_toml(&text) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("pathfmu-master: {}: {e}", scenario.display());
            return ExitCode::FAILURE;
        }
    };
    if let Some(c) = controller {
        sc.controller = c;
    }
    let t = std::time::Instant::now();
    match master::run(&fmu_dir, &sc, &PLANT, &CTRL) {
        Ok(traj) => {
            let ey = traj
                .columns
                .iter()
                .position(|c| c == "e_y")
                .expect("recorded");
            let rms = (traj.rows.iter().map(|r| r[ey] * r[ey]).sum::<f64>()
                / traj.rows.len() as f64)
                .sqrt();
            println!(
                "{} controller {}: {} steps in {:.3} s wall, RMS e_y {rms:.4} m",
                sc.name,
                sc.controller,
                traj.rows.len(),
                t.elapsed().as_secs_f64()
            );
            if let Some(o) = out
                && let Err(e) = std::fs::write(&o, traj.to_csv())
            {
                eprintln!("pathfmu-master: writing {}: {e}", o.display());
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("pathfmu-master: {e}");
            ExitCode::FAILURE
        }
    }
}
