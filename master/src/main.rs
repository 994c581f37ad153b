//! `pathfmu-master`: runs a scenario file through the packaged FMUs with the Rust master.
//!
//! ```text
//! pathfmu-master SCENARIO.toml [--fmu-dir target/fmu] [--controller N] [--set SECTION.KEY=VALUE]... [--out run.csv]
//! pathfmu-master --batch RUNS.toml [--fmu-dir target/fmu] [--set SECTION.KEY=VALUE]... [--threads N] [--out rows.csv]
//! ```
//!
//! `--set` overrides a value of the scenario file (sections scenario, road, plant, controller), as
//! the Python runner's `--set` does. `--batch` runs every `[[run]]` of a batch file
//! (`master::batch`) through one session per thread (one extraction and one loaded library per
//! FMU and thread) and writes one CSV row per run.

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

const USAGE: &str = "usage: pathfmu-master SCENARIO.toml [--fmu-dir target/fmu] [--controller N] [--set SECTION.KEY=VALUE]... [--out run.csv]
       pathfmu-master --batch RUNS.toml [--fmu-dir target/fmu] [--set SECTION.KEY=VALUE]... [--threads N] [--out rows.csv]

Runs PathController.fmu <-> VehiclePlant.fmu (Gauss-Seidel: controller steps first on y(t), then
the plant on u(t)). --set overrides a scenario value (sections scenario, road, plant, controller).
--batch runs every [[run]] of a batch file through one loaded pair of FMUs per thread and writes
one CSV row per run (master/src/batch.rs documents the file).";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut scenario = None;
    let mut batch_file = None;
    let mut fmu_dir = PathBuf::from("target/fmu");
    let mut out = None;
    let mut controller = None;
    let mut threads = 1usize;
    let mut sets = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--fmu-dir" => fmu_dir = it.next().map(PathBuf::from).unwrap_or(fmu_dir),
            "--out" => out = it.next().map(PathBuf::from),
            "--controller" => controller = it.next().and_then(|s| s.parse::<i64>().ok()),
            "--batch" => batch_file = it.next().map(PathBuf::from),
            "--threads" => match it.next().and_then(|s| s.parse::<usize>().ok()) {
                Some(n) if n >= 1 => threads = n,
                _ => {
                    eprintln!("pathfmu-master: --threads expects a whole number >= 1");
                    return ExitCode::from(2);
                }
            },
            "--set" => match it.next().map(|s| master::parse_set(s)) {
                Some(Ok(kv)) => sets.push(kv),
                Some(Err(e)) => {
                    eprintln!("pathfmu-master: {e}");
                    return ExitCode::from(2);
                }
                None => {
                    eprintln!("pathfmu-master: --set expects section.key=value");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            s => scenario = Some(PathBuf::from(s)),
        }
    }
    if let Some(c) = controller {
        sets.push(("scenario.controller".into(), toml::Value::Integer(c)));
    }
    if let Some(b) = batch_file {
        return run_batch(&b, &fmu_dir, &sets, threads, out.as_deref());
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
    let sc = match master::Scenario::from_toml_with(&text, &sets) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("pathfmu-master: {}: {e}", scenario.display());
            return ExitCode::FAILURE;
        }
    };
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

/// `--batch`: the runs split over `threads` sessions (run i on thread i mod threads), rows in
/// file order.
fn run_batch(
    file: &std::path::Path,
    fmu_dir: &std::path::Path,
    sets: &[(String, toml::Value)],
    threads: usize,
    out: Option<&std::path::Path>,
) -> ExitCode {
    use master::batch::{BatchRow, read_batch, run_one};
    let runs = match read_batch(file, sets) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("pathfmu-master: {e}");
            return ExitCode::FAILURE;
        }
    };
    let t = std::time::Instant::now();
    let threads = threads.min(runs.len()).max(1);
    let results: Vec<Result<Vec<(usize, BatchRow)>, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let runs = &runs;
                scope.spawn(move || {
                    let mut session = master::Session::load(fmu_dir)?;
                    Ok(runs
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % threads == k)
                        .map(|(i, r)| (i, run_one(&mut session, r)))
                        .collect())
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err("a batch thread panicked".into()))
            })
            .collect()
    });
    let mut rows = Vec::with_capacity(runs.len());
    for r in results {
        match r {
            Ok(part) => rows.extend(part),
            Err(e) => {
                eprintln!("pathfmu-master: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    let wall = t.elapsed().as_secs_f64();
    let failed = rows.iter().filter(|(_, r)| r.status != "ok").count();
    let mut csv = String::from(BatchRow::HEADER);
    csv.push('\n');
    for (_, r) in &rows {
        csv.push_str(&r.csv());
        csv.push('\n');
    }
    match out {
        Some(o) => {
            if let Err(e) = std::fs::write(o, &csv) {
                eprintln!("pathfmu-master: writing {}: {e}", o.display());
                return ExitCode::FAILURE;
            }
        }
        None => print!("{csv}"),
    }
    eprintln!(
        "pathfmu-master: {} runs ({failed} failed) in {wall:.2} s wall on {threads} thread(s): {:.1} runs/s",
        rows.len(),
        rows.len() as f64 / wall
    );
    if failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
