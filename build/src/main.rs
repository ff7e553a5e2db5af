//! `cargo xtask fmu`: builds both FMU cdylibs in release mode and writes target/fmu/<modelIdentifier>.fmu
//! (modelDescription.xml, binaries/linux64/<modelIdentifier>.so, documentation/index.html; deflate, forward
//! slashes). `cargo xtask descriptions` rewrites the checked-in modelDescription/*.xml from the variable tables.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use cablerobot::fmi2::{Causality, Definition, Model, Value};
use cablerobot::fmu_models::{ControllerFmu, PlantFmu};

const USAGE: &str = "usage: cargo xtask <command>
  fmu           build both FMUs into target/fmu/
  test          run every test: cargo test --workspace, then pytest on the FMUs (creates .venv)
  descriptions  rewrite modelDescription/*.xml from the variable tables";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("build/ is inside the workspace").to_path_buf()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// documentation/index.html: what the FMU is, its variables, and the paper it implements.
fn documentation<M: Model>(definition: &Definition<M>) -> String {
    let info = M::INFO;
    let mut rows = String::new();
    for (vr, v) in definition.table.iter().enumerate() {
        let start = match (&v.start, v.causality) {
            (_, Causality::Output) => String::new(),
            (Value::Real(x), _) => cablerobot::fmi2::description::format_real(*x),
            (Value::Integer(i), _) => i.to_string(),
            (Value::Boolean(b), _) => b.to_string(),
            (Value::String(s), _) => format!("\"{s}\""),
        };
        let causality = format!("{:?}", v.causality).to_lowercase();
        rows += &format!(
            "<tr><td><code>{}</code></td><td>{vr}</td><td>{causality}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.var_type().name(),
            v.unit.unwrap_or(""),
            escape(&start),
            escape(&v.description)
        );
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 8px;text-align:left}}</style>
</head><body>
<h1>{id}</h1>
<p>{description}.</p>
<p>An FMI 2.0 co-simulation FMU of the <code>cablerobot</code> project, implementing M. A. Khosravi and H. D. Taghirad,
<em>Robust PID Control of Cable-Driven Robots with Elastic Cables</em>. Plant and controller are separate FMUs
(<code>CableRobotPlant</code>, <code>CableRobotController</code>) that any FMI 2.0 master composes: connect the plant's
<code>x, y, phi, vx, vy, omega, L1dot[i], L2dot[i]</code> to the controller's inputs of the same name, and the controller's
<code>u[i]</code> to the plant's <code>u[i]</code>. Give both FMUs the same geometry parameters.</p>
<p>Default experiment: {start} s to {stop} s, communication step {step} s. Defaults are the paper's section IV scenario
(K = 1000 N/m, K<sub>P</sub> = 250, K<sub>V</sub> = 40, K<sub>I</sub> = 20, K<sub>d</sub> = 350) on the KNTU planar frame
with a 0.5 m end-effector bar.</p>
<p>Sign convention: holding cable i at tension &tau; takes u<sub>i</sub> = &minus;r &tau;.</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        id = info.model_identifier,
        description = escape(info.description),
        start = info.start_time,
        stop = info.stop_time,
        step = info.step_size,
    )
}

fn package<M: Model>(release_dir: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    let id = M::INFO.model_identifier;
    let definition = Definition::<M>::new();
    let so = release_dir.join(format!("lib{id}.so"));
    let binary = std::fs::read(&so).map_err(|e| format!("{}: {e}", so.display()))?;
    let fmu = out_dir.join(format!("{id}.fmu"));
    // Write beside the target and rename, so a failed run leaves no half-written .fmu.
    let partial = out_dir.join(format!(".{id}.fmu.partial"));
    let file = std::fs::File::create(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644)
        .large_file(false);
    let entries: [(String, Vec<u8>); 3] = [
        ("modelDescription.xml".into(), definition.model_description().into_bytes()),
        (format!("binaries/linux64/{id}.so"), binary),
        ("documentation/index.html".into(), documentation(&definition).into_bytes()),
    ];
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(&bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, &fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    Ok(fmu)
}

fn descriptions() -> Result<(), String> {
    let dir = workspace_root().join("modelDescription");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    for (id, xml) in [
        (PlantFmu::INFO.model_identifier, Definition::<PlantFmu>::new().model_description()),
        (ControllerFmu::INFO.model_identifier, Definition::<ControllerFmu>::new().model_description()),
    ] {
        let path = dir.join(format!("{id}.xml"));
        std::fs::write(&path, xml).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn build_fmus() -> Result<Vec<PathBuf>, String> {
    let root = workspace_root();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(&root)
        .args(["build", "--release", "--package", "CableRobotPlant", "--package", "CableRobotController"])
        .status()
        .map_err(|e| format!("running cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of the FMU crates failed ({status})"));
    }
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let release = target.join("release");
    Ok(vec![package::<PlantFmu>(&release, &out_dir)?, package::<ControllerFmu>(&release, &out_dir)?])
}

fn run(program: &Path, args: &[&str], what: &str) -> Result<(), String> {
    let status = Command::new(program)
        .args(args)
        .current_dir(workspace_root())
        .status()
        .map_err(|e| format!("{what}: cannot run {}: {e}", program.display()))?;
    match status.code() {
        Some(0) => Ok(()),
        // pytest's "no tests were collected" must not pass for success.
        Some(5) if what.contains("pytest") => Err(format!("{what}: no tests were collected")),
        _ => Err(format!("{what} failed ({status})")),
    }
}

/// The Python virtual environment of the tests (.venv at the workspace root), created on first use.
fn python_venv() -> Result<PathBuf, String> {
    let root = workspace_root();
    let python = root.join(".venv/bin/python");
    if !python.exists() {
        let system = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        run(Path::new(&system), &["-m", "venv", ".venv"], "creating the Python venv")?;
    }
    run(&python, &["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r", "tests/python/requirements.txt"], "pip install")?;
    Ok(python)
}

/// Every test: the Rust tests of the workspace, then the packaged FMUs from the outside with pytest.
fn test() -> Result<(), String> {
    let cargo = PathBuf::from(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    run(&cargo, &["test", "--workspace"], "cargo test")?;
    for f in build_fmus()? {
        println!("wrote {}", f.display());
    }
    let python = python_venv()?;
    run(&python, &["-m", "pytest", "-q", "tests/python"], "pytest")
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => build_fmus().map(|fmus| {
            for f in fmus {
                println!("wrote {}", f.display());
            }
        }),
        Some("descriptions") => descriptions(),
        Some("test") => test(),
        _ => Err(USAGE.into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}
