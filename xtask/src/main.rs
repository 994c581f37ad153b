//! `cargo xtask fmu`: builds the FMU crates in release mode and packages
//! `target/fmu/<modelIdentifier>.fmu` (modelDescription.xml, binaries/linux64/<id>.so,
//! documentation/index.html, resources/), then checks each binary: only `fmi2*` symbols exported
//! (`nm -D --defined-only`), only the C runtime as dynamic dependencies (`ldd`), and the size
//! budget of the binary and of the `.fmu` ([`Budget`]; `PATHFMU_SIZE_BUDGET=off` packages an
//! over-budget build anyway, e.g. one linked with `PATHFMU_BLAS=openblas`).
//!
//! `cargo xtask golden`: rewrites the reviewed golden copies `modelDescription/golden/<id>.xml`
//! from the current declarations (the tests compare against them).

use model_description::package::{Entry, pack_fmu};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// One FMU of the workspace.
struct Fmu {
    package: &'static str,
    id: &'static str,
    xml_bin: &'static str,
    doc: &'static str,
    resources: &'static str,
    budget: Budget,
}

/// Largest accepted sizes in bytes (decimal megabytes: 1 MB = 10⁶ bytes).
#[derive(Debug, Clone, Copy)]
struct Budget {
    binary: u64,
    fmu: u64,
}

impl Budget {
    /// `Err` naming what exceeds the budget, for a binary of `binary` and an archive of `fmu`
    /// bytes.
    fn check(&self, id: &str, binary: u64, fmu: u64) -> Result<(), String> {
        let mb = |b: u64| b as f64 / 1e6;
        let mut over = Vec::new();
        if binary > self.binary {
            over.push(format!(
                "binary {:.3} MB > {:.3} MB",
                mb(binary),
                mb(self.binary)
            ));
        }
        if fmu > self.fmu {
            over.push(format!(
                "archive {:.3} MB > {:.3} MB",
                mb(fmu),
                mb(self.fmu)
            ));
        }
        if over.is_empty() {
            return Ok(());
        }
        Err(format!(
            "{id} exceeds its size budget: {} (PATHFMU_SIZE_BUDGET=off packages it anyway)",
            over.join(", ")
        ))
    }
}

const FMUS: &[Fmu] = &[
    Fmu {
        package: "fmu-plant",
        id: "VehiclePlant",
        xml_bin: "fmu-plant-xml",
        doc: "docs/plant.md",
        resources: "fmu-plant/resources",
        // 0.75 / 0.34 MB when the budget was set
        budget: Budget {
            binary: 1_000_000,
            fmu: 500_000,
        },
    },
    Fmu {
        package: "fmu-controller",
        id: "PathController",
        xml_bin: "fmu-controller-xml",
        doc: "docs/controller.md",
        resources: "fmu-controller/resources",
        // issue 12: a light controller binary (3.15 / 1.47 MB with the reference BLAS/LAPACK)
        budget: Budget {
            binary: 4_000_000,
            fmu: 1_500_000,
        },
    },
];

/// Shared libraries a packaged binary may depend on (the C runtime).
const ALLOWED_LIBS: &[&str] = &[
    "linux-vdso.so",
    "libc.so",
    "libm.so",
    "libgcc_s.so",
    "ld-linux",
    "libpthread.so",
    "libdl.so",
    "librt.so",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

/// FMUs whose crate provides its XML printer (a crate without one is not an FMU yet).
fn available() -> Vec<&'static Fmu> {
    FMUS.iter()
        .filter(|f| {
            root()
                .join(f.package)
                .join("src/bin")
                .join(format!("{}.rs", f.xml_bin))
                .exists()
        })
        .collect()
}

struct Built {
    cdylib: PathBuf,
    xml_bin: PathBuf,
}

fn build(fmus: &[&Fmu]) -> Result<Vec<Built>, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root()).args([
        "build",
        "--release",
        "--message-format=json-render-diagnostics",
    ]);
    for f in fmus {
        cmd.args(["-p", f.package]);
    }
    let out = cmd
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !out.status.success() {
        return Err("cargo build --release failed".into());
    }
    let mut built = Vec::new();
    for f in fmus {
        let mut cdylib = None;
        let mut xml_bin = None;
        for line in String::from_utf8_lossy(&out.stdout).lines() {
            let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
                continue;
            };
            if msg["reason"] != "compiler-artifact" {
                continue;
            }
            let name = msg["target"]["name"].as_str().unwrap_or("");
            let kinds: Vec<&str> = msg["target"]["kind"]
                .as_array()
                .map(|k| k.iter().filter_map(|x| x.as_str()).collect())
                .unwrap_or_default();
            if kinds.contains(&"cdylib") && name == f.package.replace('-', "_") {
                cdylib = msg["filenames"].as_array().and_then(|fs| {
                    fs.iter()
                        .filter_map(|x| x.as_str())
                        .find(|p| p.ends_with(".so"))
                        .map(PathBuf::from)
                });
            }
            if kinds.contains(&"bin") && name == f.xml_bin {
                xml_bin = msg["executable"].as_str().map(PathBuf::from);
            }
        }
        built.push(Built {
            cdylib: cdylib.ok_or_else(|| format!("no cdylib artifact for {}", f.package))?,
            xml_bin: xml_bin.ok_or_else(|| format!("no {} binary", f.xml_bin))?,
        });
    }
    Ok(built)
}

fn xml_of(b: &Built) -> Result<String, String> {
    let out = Command::new(&b.xml_bin)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", b.xml_bin.display()))?;
    if !out.status.success() {
        return Err(format!("{} failed", b.xml_bin.display()));
    }
    String::from_utf8(out.stdout).map_err(|_| "XML is not UTF-8".into())
}

fn documentation(f: &Fmu, xml: &str) -> String {
    let md = std::fs::read_to_string(root().join(f.doc))
        .unwrap_or_else(|_| format!("# {}\n\n(no documentation page at {})\n", f.id, f.doc));
    let mut body = String::new();
    pulldown_cmark::html::push_html(
        &mut body,
        pulldown_cmark::Parser::new_ext(&md, pulldown_cmark::Options::ENABLE_TABLES),
    );
    let mut vars = String::from(
        "<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>vr</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n",
    );
    // The variable table is read back from the generated XML so it always matches the binary.
    let doc = quick_table(xml);
    vars.push_str(&doc);
    vars.push_str("</table>\n");
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\n<style>body{{font-family:sans-serif;max-width:60em;margin:auto}} table{{border-collapse:collapse}} td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head><body>\n{body}\n{vars}</body></html>\n",
        id = f.id
    )
}

/// Rows of the variable table from the XML's ScalarVariable elements (a small hand parser over
/// our own, known, generated XML).
fn quick_table(xml: &str) -> String {
    fn attr<'a>(tag: &'a str, name: &str) -> &'a str {
        let key = format!(" {name}=\"");
        tag.find(&key)
            .map(|i| &tag[i + key.len()..])
            .and_then(|r| r.find('"').map(|j| &r[..j]))
            .unwrap_or("")
    }
    let mut rows = String::new();
    for chunk in xml.split("<ScalarVariable").skip(1) {
        let head = chunk.split('>').next().unwrap_or("");
        let typ = chunk.split('>').nth(1).unwrap_or("");
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            attr(head, "name"),
            attr(head, "valueReference"),
            attr(head, "causality"),
            attr(head, "variability"),
            attr(typ, "unit"),
            attr(typ, "start"),
            attr(typ, "min"),
            attr(typ, "max"),
            attr(head, "description")
        ));
    }
    rows
}

fn check_symbols(so: &Path) -> Result<usize, String> {
    let out = Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(so)
        .output()
        .map_err(|e| format!("cannot run nm: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let syms: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    let bad: Vec<&&str> = syms.iter().filter(|s| !s.starts_with("fmi2")).collect();
    if !bad.is_empty() {
        return Err(format!("{} exports non-FMI symbols: {bad:?}", so.display()));
    }
    if syms.len() != 34 {
        return Err(format!(
            "{} exports {} fmi2 symbols, expected 34",
            so.display(),
            syms.len()
        ));
    }
    Ok(syms.len())
}

fn check_libs(so: &Path) -> Result<Vec<String>, String> {
    let out = Command::new("ldd")
        .arg(so)
        .output()
        .map_err(|e| format!("cannot run ldd: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let libs: Vec<String> = text
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect();
    let bad: Vec<&String> = libs
        .iter()
        .filter(|l| !ALLOWED_LIBS.iter().any(|a| l.contains(a)))
        .collect();
    if !bad.is_empty() {
        return Err(format!(
            "{} is not self-contained: depends on {bad:?}",
            so.display()
        ));
    }
    Ok(libs)
}

fn add_dir(entries: &mut Vec<(String, Vec<u8>)>, dir: &Path, prefix: &str) -> Result<(), String> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    let mut items: Vec<_> = rd.filter_map(Result::ok).collect();
    items.sort_by_key(|e| e.file_name());
    for e in items {
        let name = format!("{prefix}/{}", e.file_name().to_string_lossy());
        if e.path().is_dir() {
            add_dir(entries, &e.path(), &name)?;
        } else {
            entries.push((name, std::fs::read(e.path()).map_err(|x| x.to_string())?));
        }
    }
    Ok(())
}

fn fmu() -> Result<(), String> {
    let fmus = available();
    let built = build(&fmus)?;
    let out_dir = target_dir().join("fmu");
    for (f, b) in fmus.iter().zip(&built) {
        let xml = xml_of(b)?;
        let n = check_symbols(&b.cdylib)?;
        let libs = check_libs(&b.cdylib)?;
        let so = std::fs::read(&b.cdylib).map_err(|e| e.to_string())?;
        let doc = documentation(f, &xml);
        let mut extra = Vec::new();
        add_dir(&mut extra, &root().join(f.resources), "resources")?;
        let mut entries = vec![
            Entry {
                path: "modelDescription.xml".into(),
                data: xml.as_bytes(),
                executable: false,
            },
            Entry {
                path: format!("binaries/linux64/{}.so", f.id),
                data: &so,
                executable: true,
            },
            Entry {
                path: "documentation/index.html".into(),
                data: doc.as_bytes(),
                executable: false,
            },
        ];
        for (p, d) in &extra {
            entries.push(Entry {
                path: p.clone(),
                data: d,
                executable: false,
            });
        }
        let path = out_dir.join(format!("{}.fmu", f.id));
        pack_fmu(&path, &entries).map_err(|e| format!("writing {}: {e}", path.display()))?;
        let archive = std::fs::metadata(&path).map_or(0, |m| m.len());
        if std::env::var("PATHFMU_SIZE_BUDGET").is_ok_and(|v| v == "off") {
            println!(
                "{}: size budget not checked (PATHFMU_SIZE_BUDGET=off)",
                f.id
            );
        } else if let Err(e) = f.budget.check(f.id, so.len() as u64, archive) {
            std::fs::remove_file(&path).ok();
            return Err(e);
        }
        println!(
            "{} -> {} ({:.3} MB, binary {:.3} MB; {n} fmi2 symbols; ldd: {})",
            f.id,
            path.display(),
            archive as f64 / 1e6,
            so.len() as f64 / 1e6,
            libs.join(" ")
        );
    }
    for f in FMUS.iter().filter(|f| !fmus.iter().any(|a| a.id == f.id)) {
        println!("{}: crate {} has no FMU yet; skipped", f.id, f.package);
    }
    Ok(())
}

fn golden() -> Result<(), String> {
    let fmus = available();
    let built = build(&fmus)?;
    for (f, b) in fmus.iter().zip(&built) {
        let path = root()
            .join("modelDescription/golden")
            .join(format!("{}.xml", f.id));
        std::fs::create_dir_all(path.parent().expect("has parent")).map_err(|e| e.to_string())?;
        std::fs::write(&path, xml_of(b)?).map_err(|e| e.to_string())?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let cmd = std::env::args().nth(1).unwrap_or_default();
    let r = match cmd.as_str() {
        "fmu" => fmu(),
        "golden" => golden(),
        _ => {
            eprintln!(
                "usage: cargo xtask fmu     build and package target/fmu/*.fmu\n       cargo xtask golden  refresh modelDescription/golden/*.xml"
            );
            return ExitCode::from(2);
        }
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask {cmd}: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Budget;

    #[test]
    fn the_budget_refuses_what_exceeds_it_and_names_it() {
        let b = Budget {
            binary: 4_000_000,
            fmu: 1_500_000,
        };
        assert!(b.check("X", 4_000_000, 1_500_000).is_ok());
        let e = b.check("X", 28_000_000, 1_400_000).unwrap_err();
        assert!(
            e.contains("binary 28.000 MB > 4.000 MB") && !e.contains("archive"),
            "{e}"
        );
        let e = b.check("X", 3_000_000, 7_500_000).unwrap_err();
        assert!(
            e.contains("archive 7.500 MB > 1.500 MB") && !e.contains("binary"),
            "{e}"
        );
    }

    #[test]
    fn every_fmu_has_a_budget_above_zero() {
        for f in super::FMUS {
            assert!(f.budget.binary > 0 && f.budget.fmu > 0 && f.budget.fmu <= f.budget.binary);
        }
    }
}
