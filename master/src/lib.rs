//! A Rust FMI 2.0 master for the coupled scenario PathController ↔ VehiclePlant.
//!
//! It imports the packaged `.fmu` files with the `fmi` crate (the importer of the same bindgen
//! family as the FMUs' `fmi-sys` types), reads the scenario files of `scripts/scenarios/`
//! (the same files the Python runner reads) and runs the same Gauss–Seidel coupling as
//! `scripts/pathfmu_cosim.py`: at every communication point t = t0 + k·h the controller gets the
//! plant outputs y(t) and steps, then the plant gets the commands u(t) and the road and steps.
//! Both masters make the same calls in the same order on the same binaries, so their
//! trajectories agree to the last bit (checked by `tests/python/test_masters.py`).

pub mod batch;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::traits::FmiImport;
use std::collections::BTreeMap;
use std::ffi::CString;
use std::path::Path;

/// Plant outputs the controller reads (same names on both sides).
pub const PLANT_TO_CONTROLLER: [&str; 6] = ["X", "Y", "psi", "vx", "vy", "r"];
/// Controller outputs the plant reads.
pub const CONTROLLER_TO_PLANT: [&str; 2] = ["delta_cmd", "Fx_cmd"];

/// A start value from a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub enum StartValue {
    /// Real (or a number for a Real variable).
    Real(f64),
    /// Integer.
    Integer(i64),
    /// Boolean.
    Boolean(bool),
    /// String.
    Text(String),
}

/// A scenario: the subset of the scenario-file format this master runs (constant road).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// Simulated time [s].
    pub duration: f64,
    /// Communication step [s].
    pub step: f64,
    /// PathController `controller` option.
    pub controller: i64,
    /// Road friction.
    pub mu: f64,
    /// Road grade [rad].
    pub grade: f64,
    /// VehiclePlant start values.
    pub plant: BTreeMap<String, StartValue>,
    /// PathController start values (besides `controller`).
    pub controller_params: BTreeMap<String, StartValue>,
    /// End the run after the step in which the controller reports the path's end.
    pub stop_at_path_end: bool,
}

fn value(v: &toml::Value, what: &str) -> Result<StartValue, String> {
    match v {
        toml::Value::Float(x) => Ok(StartValue::Real(*x)),
        toml::Value::Integer(i) => Ok(StartValue::Integer(*i)),
        toml::Value::Boolean(b) => Ok(StartValue::Boolean(*b)),
        toml::Value::String(s) => Ok(StartValue::Text(s.clone())),
        _ => Err(format!("{what}: unsupported value {v}")),
    }
}

fn number(t: &toml::Table, key: &str, default: Option<f64>, section: &str) -> Result<f64, String> {
    match t.get(key) {
        Some(toml::Value::Float(x)) => Ok(*x),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        Some(other) => Err(format!(
            "[{section}] {key} must be a number (this master runs constant roads), got {other}"
        )),
        None => default.ok_or_else(|| format!("[{section}] {key} is missing")),
    }
}

impl Scenario {
    /// Parses a scenario file (TOML, the format of `scripts/scenarios/*.toml`).
    pub fn from_toml(text: &str) -> Result<Scenario, String> {
        Self::from_toml_with(text, &[])
    }

    /// Parses a scenario file and applies `section.key=value` overrides first (see [`apply_set`]).
    pub fn from_toml_with(text: &str, sets: &[(String, toml::Value)]) -> Result<Scenario, String> {
        let mut doc: toml::Table = text.parse().map_err(|e| format!("scenario file: {e}"))?;
        for (key, value) in sets {
            apply_set(&mut doc, key, value.clone())?;
        }
        Self::from_table(&doc)
    }

    /// The scenario of a parsed scenario document.
    pub fn from_table(doc: &toml::Table) -> Result<Scenario, String> {
        let section = |name: &str| -> toml::Table {
            doc.get(name)
                .and_then(|v| v.as_table())
                .cloned()
                .unwrap_or_default()
        };
        let sc = section("scenario");
        let road = section("road");
        let mut plant = BTreeMap::new();
        for (k, v) in &section("plant") {
            plant.insert(k.clone(), value(v, &format!("[plant] {k}"))?);
        }
        let mut controller_params = BTreeMap::new();
        for (k, v) in &section("controller") {
            controller_params.insert(k.clone(), value(v, &format!("[controller] {k}"))?);
        }
        let s = Scenario {
            name: sc
                .get("name")
                .and_then(|v| v.as_str())
                .unwrap_or("scenario")
                .to_string(),
            duration: number(&sc, "duration", None, "scenario")?,
            step: number(&sc, "step", Some(0.01), "scenario")?,
            controller: number(&sc, "controller", Some(1.0), "scenario")? as i64,
            mu: number(&road, "mu", Some(1.0), "road")?,
            grade: number(&road, "grade", Some(0.0), "road")?,
            plant,
            controller_params,
            stop_at_path_end: sc
                .get("stop_at_path_end")
                .and_then(|v| v.as_bool())
                .unwrap_or(true),
        };
        if let Some(c) = sc.get("coupling").and_then(|v| v.as_str())
            && c != "gauss-seidel"
        {
            return Err(format!(
                "[scenario] coupling = '{c}': this master runs gauss-seidel only"
            ));
        }
        if !(s.step > 0.0 && s.duration > 0.0) {
            return Err(format!(
                "duration {} and step {} must be > 0",
                s.duration, s.step
            ));
        }
        Ok(s)
    }
}

/// Sections a `section.key=value` override may name (those of the scenario files).
pub const SECTIONS: [&str; 4] = ["scenario", "road", "plant", "controller"];

/// Splits `section.key=value` (the Python runner's `--set` syntax) into the dotted key and a
/// TOML value: an integer, a float, `true`/`false`, or else the text as a string.
pub fn parse_set(item: &str) -> Result<(String, toml::Value), String> {
    let Some((lhs, rhs)) = item.split_once('=') else {
        return Err(format!("--set expects section.key=value, got '{item}'"));
    };
    let (lhs, rhs) = (lhs.trim(), rhs.trim());
    if !lhs.contains('.') {
        return Err(format!("--set expects section.key=value, got '{item}'"));
    }
    let value = if let Ok(i) = rhs.parse::<i64>() {
        toml::Value::Integer(i)
    } else if let Ok(x) = rhs.parse::<f64>() {
        toml::Value::Float(x)
    } else if rhs == "true" || rhs == "false" {
        toml::Value::Boolean(rhs == "true")
    } else {
        toml::Value::String(rhs.trim_matches('"').to_string())
    };
    Ok((lhs.to_string(), value))
}

/// Sets `section.key` (a section of [`SECTIONS`]) in a scenario document.
pub fn apply_set(doc: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let Some((section, name)) = key.split_once('.') else {
        return Err(format!("override '{key}': expected section.key"));
    };
    if !SECTIONS.contains(&section) {
        return Err(format!(
            "override '{key}': section must be one of {SECTIONS:?}, got '{section}'"
        ));
    }
    let table = doc
        .entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let toml::Value::Table(table) = table else {
        return Err(format!("override '{key}': [{section}] is not a table"));
    };
    table.insert(name.to_string(), value);
    Ok(())
}

/// One loaded FMU instance with name → value-reference lookup.
pub struct Slave {
    import: Fmi2Import,
    instance: Instance<fmi::CS>,
}

fn err<E: std::fmt::Debug>(what: &str) -> impl Fn(E) -> String + '_ {
    move |e| format!("{what}: {e:?}")
}

impl Slave {
    /// Loads `path` (a `.fmu`) and instantiates it for Co-Simulation.
    pub fn load(path: &Path, name: &str) -> Result<Slave, String> {
        let import: Fmi2Import =
            fmi::import::from_path(path).map_err(err(&format!("loading {}", path.display())))?;
        let instance = import
            .instantiate_cs(name, false, false)
            .map_err(err("fmi2Instantiate"))?;
        Ok(Slave { import, instance })
    }

    /// Makes the instance ready for a new run: `fmi2Terminate` (if it was running) and
    /// `fmi2Reset`; if the instance is unusable (e.g. after an error), a new one is instantiated
    /// from the same extracted FMU.
    pub fn reset(&mut self, name: &str) -> Result<(), String> {
        let _ = self.instance.terminate();
        if self.instance.reset().is_err() {
            self.instance = self
                .import
                .instantiate_cs(name, false, false)
                .map_err(err("fmi2Instantiate"))?;
        }
        Ok(())
    }

    /// Reads one Real value by name.
    pub fn get_real(&mut self, name: &str) -> Result<f64, String> {
        let vr = self.vr(name)?;
        let mut x = [0.0];
        self.get_reals(&[vr], &mut x)?;
        Ok(x[0])
    }

    fn vr(&self, name: &str) -> Result<u32, String> {
        self.import
            .model_description()
            .model_variable_by_name(name)
            .map(|v| v.value_reference)
            .map_err(|_| {
                format!(
                    "{}: no variable '{name}'",
                    self.import.model_description().model_name
                )
            })
    }

    /// Sets a start value or input by name, converting to the variable's declared type.
    pub fn set(&mut self, name: &str, v: &StartValue) -> Result<(), String> {
        let vr = self.vr(name)?;
        let sv = self
            .import
            .model_description()
            .model_variable_by_name(name)
            .map_err(err("lookup"))?;
        let kind = format!("{:?}", sv.elem);
        let r = if kind.starts_with("Real") {
            let x = match v {
                StartValue::Real(x) => *x,
                StartValue::Integer(i) => *i as f64,
                other => return Err(format!("{name} is Real, got {other:?}")),
            };
            self.instance.set_real(&[vr], &[x]).map(|_| ())
        } else if kind.starts_with("Integer") {
            let StartValue::Integer(i) = v else {
                return Err(format!("{name} is Integer, got {v:?}"));
            };
            self.instance.set_integer(&[vr], &[*i as i32]).map(|_| ())
        } else if kind.starts_with("Boolean") {
            let StartValue::Boolean(b) = v else {
                return Err(format!("{name} is Boolean, got {v:?}"));
            };
            self.instance
                .set_boolean(&[vr], &[i32::from(*b)])
                .map(|_| ())
        } else {
            let StartValue::Text(s) = v else {
                return Err(format!("{name} is String, got {v:?}"));
            };
            let c = CString::new(s.as_str()).map_err(err("string"))?;
            self.instance.set_string(&[vr], &[c]).map(|_| ())
        };
        let function = kind
            .split(|c: char| !c.is_alphanumeric())
            .next()
            .unwrap_or("");
        r.map_err(err(&format!("fmi2Set{function} of {name} = {v:?} refused")))
    }

    /// Value references of `names`.
    pub fn vrs(&self, names: &[&str]) -> Result<Vec<u32>, String> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    /// Reads one Boolean value.
    pub fn get_boolean(&mut self, vr: u32) -> Result<bool, String> {
        let mut b = [0];
        self.instance
            .get_boolean(&[vr], &mut b)
            .map_err(err("fmi2GetBoolean"))?;
        Ok(b[0] != 0)
    }

    /// Reads Real values.
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        self.instance
            .get_real(vrs, out)
            .map(|_| ())
            .map_err(err("fmi2GetReal"))
    }

    /// Writes Real values.
    pub fn set_reals(&mut self, vrs: &[u32], x: &[f64]) -> Result<(), String> {
        self.instance
            .set_real(vrs, x)
            .map(|_| ())
            .map_err(err("fmi2SetReal"))
    }

    /// `fmi2SetupExperiment(t0, stop)` + `fmi2EnterInitializationMode`.
    pub fn begin(&mut self, t0: f64, stop: f64) -> Result<(), String> {
        self.start(t0, stop)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn finish_init(&mut self) -> Result<(), String> {
        self.exit()
    }

    /// `fmi2DoStep(t, h)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.step(t, h)
    }

    fn start(&mut self, t0: f64, stop: f64) -> Result<(), String> {
        self.instance
            .setup_experiment(None, t0, Some(stop))
            .map_err(err("fmi2SetupExperiment"))?;
        self.instance
            .enter_initialization_mode()
            .map(|_| ())
            .map_err(err("fmi2EnterInitializationMode"))
    }

    fn exit(&mut self) -> Result<(), String> {
        self.instance
            .exit_initialization_mode()
            .map(|_| ())
            .map_err(err("fmi2ExitInitializationMode"))
    }

    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.instance
            .do_step(t, h, true)
            .map(|_| ())
            .map_err(err(&format!("fmi2DoStep at t = {t}")))
    }
}

/// Recorded trajectories: `columns` names, one row per communication point.
pub struct Trajectory {
    /// Column names (`time`, plant outputs, controller outputs).
    pub columns: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<f64>>,
}

impl Trajectory {
    /// CSV text (header + rows, full precision).
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }
}

/// Runs a scenario with the FMUs in `fmu_dir`, recording the given outputs.
pub fn run(
    fmu_dir: &Path,
    sc: &Scenario,
    plant_out: &[&str],
    ctrl_out: &[&str],
) -> Result<Trajectory, String> {
    Session::load(fmu_dir)?.run(sc, plant_out, ctrl_out)
}

/// The two FMUs extracted, loaded and instantiated once, for any number of runs: every run
/// after the first resets both instances (`fmi2Terminate` + `fmi2Reset`) instead of extracting
/// and loading the libraries again, so the controller's synthesis reuse (`reuse_synthesis`)
/// applies across runs with the same design parameters.
pub struct Session {
    plant: Slave,
    ctrl: Slave,
    used: bool,
}

impl Session {
    /// Loads `VehiclePlant.fmu` and `PathController.fmu` from `fmu_dir`.
    pub fn load(fmu_dir: &Path) -> Result<Session, String> {
        Ok(Session {
            plant: Slave::load(&fmu_dir.join("VehiclePlant.fmu"), "plant")?,
            ctrl: Slave::load(&fmu_dir.join("PathController.fmu"), "controller")?,
            used: false,
        })
    }

    /// The controller instance (e.g. to read its calculated parameters after a run).
    pub fn controller(&mut self) -> &mut Slave {
        &mut self.ctrl
    }

    /// Runs one scenario, recording the given outputs.
    pub fn run(
        &mut self,
        sc: &Scenario,
        plant_out: &[&str],
        ctrl_out: &[&str],
    ) -> Result<Trajectory, String> {
        if self.used {
            self.plant.reset("plant")?;
            self.ctrl.reset("controller")?;
        }
        self.used = true;
        simulate(&mut self.plant, &mut self.ctrl, sc, plant_out, ctrl_out)
    }
}

fn simulate(
    plant: &mut Slave,
    ctrl: &mut Slave,
    sc: &Scenario,
    plant_out: &[&str],
    ctrl_out: &[&str],
) -> Result<Trajectory, String> {
    let h = sc.step;
    let n = (sc.duration / h).round() as usize;
    let t0 = 0.0;
    let t_stop = t0 + n as f64 * h;
    let p_vr = plant.vrs(plant_out)?;
    let c_vr = ctrl.vrs(ctrl_out)?;
    let p2c: Vec<usize> = PLANT_TO_CONTROLLER
        .iter()
        .map(|n| {
            plant_out
                .iter()
                .position(|p| p == n)
                .ok_or(format!("record {n}"))
        })
        .collect::<Result<_, _>>()?;
    let c2p: Vec<usize> = CONTROLLER_TO_PLANT
        .iter()
        .map(|n| {
            ctrl_out
                .iter()
                .position(|p| p == n)
                .ok_or(format!("record {n}"))
        })
        .collect::<Result<_, _>>()?;
    let in_ctrl = ctrl.vrs(&PLANT_TO_CONTROLLER)?;
    let in_plant = plant.vrs(&["mu", "grade", "delta_cmd", "Fx_cmd"])?;
    let path_end = ctrl.vrs(&["path_end"])?[0];

    // Initialization: plant first; the controller sees y(t0).
    plant.start(t0, t_stop)?;
    for (k, v) in &sc.plant {
        plant.set(k, v)?;
    }
    plant.set_reals(&in_plant, &[sc.mu, sc.grade, 0.0, 0.0])?;
    plant.exit()?;
    let mut y = vec![0.0; plant_out.len()];
    plant.get_reals(&p_vr, &mut y)?;
    ctrl.start(t0, t_stop)?;
    ctrl.set("controller", &StartValue::Integer(sc.controller))?;
    for (k, v) in &sc.controller_params {
        ctrl.set(k, v)?;
    }
    let meas: Vec<f64> = p2c.iter().map(|&i| y[i]).collect();
    ctrl.set_reals(&in_ctrl, &meas)?;
    ctrl.exit()?;
    let mut u = vec![0.0; ctrl_out.len()];
    ctrl.get_reals(&c_vr, &mut u)?;

    let mut rows = Vec::with_capacity(n);
    for k in 0..n {
        let t = t0 + k as f64 * h;
        let meas: Vec<f64> = p2c.iter().map(|&i| y[i]).collect();
        ctrl.set_reals(&in_ctrl, &meas)?;
        ctrl.step(t, h)?;
        ctrl.get_reals(&c_vr, &mut u)?;
        plant.set_reals(&in_plant, &[sc.mu, sc.grade, u[c2p[0]], u[c2p[1]]])?;
        let mut row = Vec::with_capacity(1 + y.len() + u.len());
        row.push(t);
        row.extend_from_slice(&y);
        row.extend_from_slice(&u);
        rows.push(row);
        plant.step(t, h)?;
        plant.get_reals(&p_vr, &mut y)?;
        if y.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "plant outputs became non-finite after t = {}",
                t + h
            ));
        }
        if sc.stop_at_path_end && ctrl.get_boolean(path_end)? {
            break;
        }
    }
    let mut columns = vec!["time".to_string()];
    columns.extend(plant_out.iter().map(|s| s.to_string()));
    // Controller outputs that share a name with a plant output get a prefix (as in the Python runner).
    columns.extend(ctrl_out.iter().map(|s| {
        if plant_out.contains(s) {
            format!("ctrl.{s}")
        } else {
            s.to_string()
        }
    }));
    Ok(Trajectory { columns, rows })
}
