//! Batch runs: many scenario runs through one [`Session`] (one extraction and one loaded
//! library per FMU), one result row per run.
//!
//! A batch file (TOML):
//!
//! ```toml
//! scenario = "../scripts/scenarios/dlc.toml"   # default scenario, relative to this file
//! set = { "controller.lateral_design" = 2 }     # overrides for every run (optional)
//!
//! [[run]]
//! name = "m1500"                                # optional; default "run-<index>"
//! set = { "plant.m" = 1500.0, "plant.Iz" = 2089.4 }
//!
//! [[run]]
//! scenario = "../scripts/scenarios/ramp.toml"  # a run may name its own scenario
//! ```
//!
//! Overrides apply in the order: the batch's `set`, the command line's `--set`, the run's `set`.
//! A run that fails (bad override, refused parameter, failed FMI call) gives a row with
//! `status = error` and the message; the session resets its instances and the batch goes on.

use crate::{Scenario, Session, apply_set};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Plant outputs a batch run records (for its metrics).
const PLANT_OUT: [&str; 7] = ["X", "Y", "psi", "vx", "vy", "r", "util_max"];
/// Controller outputs a batch run records.
const CTRL_OUT: [&str; 4] = ["delta_cmd", "Fx_cmd", "e_y", "e_psi"];

/// One run of a batch file.
#[derive(Debug, Clone)]
pub struct BatchRun {
    /// Row name.
    pub name: String,
    /// Scenario file.
    pub scenario: PathBuf,
    /// Overrides, applied in order.
    pub sets: Vec<(String, toml::Value)>,
}

/// Reads a batch file; `cli_sets` (from `--set`) go between the batch's and each run's own.
pub fn read_batch(
    path: &Path,
    cli_sets: &[(String, toml::Value)],
) -> Result<Vec<BatchRun>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read batch file {}: {e}", path.display()))?;
    let doc: toml::Table = text
        .parse()
        .map_err(|e| format!("batch file {}: {e}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    for key in doc.keys() {
        if !["scenario", "set", "run"].contains(&key.as_str()) {
            return Err(format!(
                "batch file {}: unknown key '{key}' (expected scenario, set, [[run]])",
                path.display()
            ));
        }
    }
    let default_scenario = doc
        .get("scenario")
        .map(|v| scenario_path(v, base))
        .transpose()?;
    let mut common = sets_of(doc.get("set"), "set")?;
    common.extend(cli_sets.iter().cloned());
    let runs = match doc.get("run") {
        Some(toml::Value::Array(a)) => a.clone(),
        Some(_) => return Err("batch file: 'run' must be an array of tables ([[run]])".into()),
        None => return Err(format!("batch file {}: no [[run]] entries", path.display())),
    };
    runs.iter()
        .enumerate()
        .map(|(i, r)| {
            let what = format!("[[run]] {}", i + 1);
            let toml::Value::Table(t) = r else {
                return Err(format!("{what} is not a table"));
            };
            for key in t.keys() {
                if !["name", "scenario", "set"].contains(&key.as_str()) {
                    return Err(format!(
                        "{what}: unknown key '{key}' (expected name, scenario, set)"
                    ));
                }
            }
            let scenario = match t.get("scenario") {
                Some(v) => scenario_path(v, base)?,
                None => default_scenario.clone().ok_or_else(|| {
                    format!("{what}: no scenario (and no default 'scenario' in the file)")
                })?,
            };
            let mut sets = common.clone();
            sets.extend(sets_of(t.get("set"), &format!("{what} set"))?);
            let name = match t.get("name") {
                Some(toml::Value::String(s)) => s.clone(),
                Some(other) => return Err(format!("{what}: name must be a string, got {other}")),
                None => format!("run-{}", i + 1),
            };
            Ok(BatchRun {
                name,
                scenario,
                sets,
            })
        })
        .collect()
}

fn scenario_path(v: &toml::Value, base: &Path) -> Result<PathBuf, String> {
    match v {
        toml::Value::String(s) => Ok(base.join(s)),
        other => Err(format!("scenario must be a file name, got {other}")),
    }
}

fn sets_of(v: Option<&toml::Value>, what: &str) -> Result<Vec<(String, toml::Value)>, String> {
    match v {
        None => Ok(Vec::new()),
        Some(toml::Value::Table(t)) => Ok(t.iter().map(|(k, v)| (k.clone(), v.clone())).collect()),
        Some(other) => Err(format!(
            "{what} must be a table of \"section.key\" = value, got {other}"
        )),
    }
}

/// The result row of one batch run.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchRow {
    /// Run name.
    pub name: String,
    /// Scenario name (from its file).
    pub scenario: String,
    /// Controller option.
    pub controller: i64,
    /// `ok` or `error`.
    pub status: &'static str,
    /// Error message (empty when ok).
    pub error: String,
    /// Communication steps done.
    pub steps: usize,
    /// max |e_y| over the run [m] (the controller's `e_y` output).
    pub max_ey: f64,
    /// RMS e_y [m].
    pub rms_ey: f64,
    /// max |e_ψ| [rad].
    pub max_epsi: f64,
    /// Largest tyre utilisation (plant `util_max`).
    pub max_util: f64,
    /// The controller's `synthesis_reused` (1: gains from an earlier synthesis of the process).
    pub synthesis_reused: f64,
    /// Wall time of the run [s].
    pub wall_s: f64,
}

impl BatchRow {
    /// CSV header of [`BatchRow::csv`].
    pub const HEADER: &'static str = "name,scenario,controller,status,error,steps,max_ey,rms_ey,max_epsi,max_util,synthesis_reused,wall_s";

    /// One CSV line (full precision; the error quoted).
    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{},\"{}\",{},{:?},{:?},{:?},{:?},{:?},{:?}",
            self.name,
            self.scenario,
            self.controller,
            self.status,
            self.error.replace('"', "'"),
            self.steps,
            self.max_ey,
            self.rms_ey,
            self.max_epsi,
            self.max_util,
            self.synthesis_reused,
            self.wall_s
        )
    }
}

/// Runs one batch entry in `session`; never fails: errors become the row's status.
pub fn run_one(session: &mut Session, run: &BatchRun) -> BatchRow {
    let t = Instant::now();
    let mut row = BatchRow {
        name: run.name.clone(),
        scenario: String::new(),
        controller: 0,
        status: "error",
        error: String::new(),
        steps: 0,
        max_ey: f64::NAN,
        rms_ey: f64::NAN,
        max_epsi: f64::NAN,
        max_util: f64::NAN,
        synthesis_reused: f64::NAN,
        wall_s: 0.0,
    };
    let result = scenario_of(run).and_then(|sc| {
        row.scenario.clone_from(&sc.name);
        row.controller = sc.controller;
        let traj = session.run(&sc, &PLANT_OUT, &CTRL_OUT)?;
        let reused = session
            .controller()
            .get_real("synthesis_reused")
            .unwrap_or(f64::NAN);
        Ok((traj, reused))
    });
    match result {
        Ok((traj, reused)) => {
            let col = |n: &str| traj.columns.iter().position(|c| c == n).expect("recorded");
            let (ey, epsi, util) = (col("e_y"), col("e_psi"), col("util_max"));
            let n = traj.rows.len().max(1) as f64;
            row.status = "ok";
            row.steps = traj.rows.len();
            row.max_ey = traj.rows.iter().map(|r| r[ey].abs()).fold(0.0, f64::max);
            row.rms_ey = (traj.rows.iter().map(|r| r[ey] * r[ey]).sum::<f64>() / n).sqrt();
            row.max_epsi = traj.rows.iter().map(|r| r[epsi].abs()).fold(0.0, f64::max);
            row.max_util = traj.rows.iter().map(|r| r[util]).fold(0.0, f64::max);
            row.synthesis_reused = reused;
        }
        Err(e) => row.error = e,
    }
    row.wall_s = t.elapsed().as_secs_f64();
    row
}

fn scenario_of(run: &BatchRun) -> Result<Scenario, String> {
    let text = std::fs::read_to_string(&run.scenario)
        .map_err(|e| format!("cannot read {}: {e}", run.scenario.display()))?;
    let mut doc: toml::Table = text
        .parse()
        .map_err(|e| format!("{}: {e}", run.scenario.display()))?;
    for (k, v) in &run.sets {
        apply_set(&mut doc, k, v.clone())?;
    }
    Scenario::from_table(&doc)
}
