//! Runs the LMI synthesis for design parameters given as a flat JSON object and prints γ*, γ
//! and the gains as JSON (used by tests/python/test_lmi_crosscheck.py).
//!
//! Usage: `cargo run -p control --example lmi_json -- '{"m_min": 1200, ...}'`
//! Keys (all optional): controller (1 or 2: the FMU's default design of that controller,
//! `design::design_model(&ControllerParams::default(), ..)`; default 1), then overrides of that
//! design: m_min, m_max, iz_min, iz_max, lf, lr, cf0, cr0, c_unc, vx_min, vx_max; options
//! (defaults of `design::synthesis_options`): gamma_factor, w_weights (5 numbers),
//! z_weights (3), u_weight, tie_stiffness (0/1), theorem1 (0/1), lmi_margin, tol, verbose (0/1);
//! repeat (time n syntheses; prints time_min_s and time_median_s).
//! The output echoes the design model and gamma_factor actually used under `"design"`.
//!
//! The overrides go beyond the controller parameters (weights, formulation options), so this
//! example calls the synthesis itself on the design step's model and options.

use control::design::{DesignOptions, design_model, synthesis_options};
use control::lmi::{Formulation, synthesize};
use control::{ControllerKind, ControllerParams};

/// Minimal parser for a flat JSON object of numbers and arrays of numbers.
fn parse(s: &str) -> Result<Vec<(String, Vec<f64>)>, String> {
    let body = s
        .trim()
        .strip_prefix('{')
        .and_then(|b| b.strip_suffix('}'))
        .ok_or("not a JSON object")?;
    let mut out = Vec::new();
    let mut rest = body.trim();
    while !rest.is_empty() {
        let r = rest
            .strip_prefix('"')
            .ok_or_else(|| format!("expected key at `{rest}`"))?;
        let end = r.find('"').ok_or("unterminated key")?;
        let key = r[..end].to_string();
        let r = r[end + 1..]
            .trim_start()
            .strip_prefix(':')
            .ok_or("expected ':'")?
            .trim_start();
        let (vals, r) = if let Some(a) = r.strip_prefix('[') {
            let e = a.find(']').ok_or("unterminated array")?;
            let v: Result<Vec<f64>, _> =
                a[..e].split(',').map(|x| x.trim().parse::<f64>()).collect();
            (v.map_err(|e| format!("{key}: {e}"))?, &a[e + 1..])
        } else {
            let e = r.find(',').unwrap_or(r.len());
            let t = r[..e].trim();
            let v = match t {
                "true" => 1.0,
                "false" => 0.0,
                _ => t.parse::<f64>().map_err(|e| format!("{key}: {e}"))?,
            };
            (vec![v], &r[e..])
        };
        out.push((key, vals));
        rest = r.trim_start().strip_prefix(',').unwrap_or(r).trim();
    }
    Ok(out)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json = args.first().map(String::as_str).unwrap_or("{}");
    let kv = parse(json).unwrap_or_else(|e| {
        eprintln!("lmi_json: bad JSON: {e}");
        std::process::exit(2)
    });
    let defaults = ControllerParams::default();
    let kind = match kv
        .iter()
        .find(|(k, _)| k == "controller")
        .map(|(_, v)| v[0])
    {
        None | Some(1.0) => ControllerKind::Integrated,
        Some(2.0) => ControllerKind::Comparison,
        Some(c) => {
            eprintln!("lmi_json: controller = {c} must be 1 or 2");
            std::process::exit(2)
        }
    };
    let mut m = design_model(&defaults, kind);
    let mut o = synthesis_options(&defaults, &DesignOptions::default());
    let mut repeat = 1usize;
    for (k, v) in &kv {
        let x = v[0];
        match k.as_str() {
            "controller" => {}
            "m_min" => m.m_min = x,
            "m_max" => m.m_max = x,
            "iz_min" => m.iz_min = x,
            "iz_max" => m.iz_max = x,
            "lf" => m.lf = x,
            "lr" => m.lr = x,
            "cf0" => m.cf0 = x,
            "cr0" => m.cr0 = x,
            "c_unc" => m.c_unc = x,
            "vx_min" => m.vx_min = x,
            "vx_max" => m.vx_max = x,
            "gamma_factor" => o.gamma_factor = x,
            "u_weight" => o.u_weight = x,
            "lmi_margin" => o.lmi_margin = x,
            "tol" => o.tol = x,
            "tie_stiffness" => o.tie_stiffness = x != 0.0,
            "verbose" => o.verbose = x != 0.0,
            "repeat" if x >= 1.0 => repeat = x as usize,
            "theorem1" if x != 0.0 => o.formulation = Formulation::PaperTheorem1,
            "theorem1" => {}
            "w_weights" if v.len() == 5 => o.w_weights.copy_from_slice(v),
            "z_weights" if v.len() == 3 => o.z_weights.copy_from_slice(v),
            _ => {
                eprintln!("lmi_json: unknown or malformed key {k}");
                std::process::exit(2)
            }
        }
    }
    // `repeat` > 1: time repeated syntheses (for scripts/lmi_cvxpy.py --bench).
    let mut times = Vec::with_capacity(repeat);
    let mut result = synthesize(&m, &o);
    for _ in 1..repeat {
        let t = std::time::Instant::now();
        result = synthesize(&m, &o);
        times.push(t.elapsed().as_secs_f64());
    }
    if let Ok(r) = &result {
        times.push(r.solve_time_s);
    }
    times.sort_by(f64::total_cmp);
    let (t_min, t_med) = if times.is_empty() {
        (f64::NAN, f64::NAN)
    } else {
        (times[0], times[times.len() / 2])
    };
    let design = format!(
        "{{\"m_min\": {:e}, \"m_max\": {:e}, \"iz_min\": {:e}, \"iz_max\": {:e}, \"lf\": {:e}, \"lr\": {:e}, \"cf0\": {:e}, \"cr0\": {:e}, \"c_unc\": {:e}, \"vx_min\": {:e}, \"vx_max\": {:e}, \"gamma_factor\": {:e}}}",
        m.m_min,
        m.m_max,
        m.iz_min,
        m.iz_max,
        m.lf,
        m.lr,
        m.cf0,
        m.cr0,
        m.c_unc,
        m.vx_min,
        m.vx_max,
        o.gamma_factor
    );
    match result {
        Ok(r) => {
            let k: Vec<String> = r
                .gains
                .k
                .iter()
                .map(|row| format!("[{}]", row.map(|v| format!("{v:.10e}")).join(", ")))
                .collect();
            println!(
                "{{\"ok\": true, \"design\": {design}, \"time_min_s\": {t_min:.6}, \"time_median_s\": {t_med:.6}, \"gamma_star\": {:.10e}, \"gamma\": {:.10e}, \"status\": \"{}\", \"iterations\": {}, \"solve_time_s\": {:.6}, \"lmi_max_eig\": {:.6e}, \"closed_loop_max_re\": {:.6e}, \"actuator_max_re\": {:.6e}, \"K\": [{}]}}",
                r.gamma_star,
                r.gamma,
                r.status,
                r.iterations,
                r.solve_time_s,
                r.verification.lmi_max_eig,
                r.verification.closed_loop_max_re,
                r.verification.actuator_max_re.unwrap_or(f64::NAN),
                k.join(", ")
            );
        }
        Err(e) => {
            println!(
                "{{\"ok\": false, \"design\": {design}, \"error\": \"{}\"}}",
                e.to_string().replace('"', "'")
            );
        }
    }
}
