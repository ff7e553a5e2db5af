//! `cargo xtask fmu`: builds both FMU cdylibs in release mode and writes target/fmu/<modelIdentifier>.fmu
//! (modelDescription.xml, binaries/linux64/<modelIdentifier>.so, documentation/index.html; deflate, forward
//! slashes). `cargo xtask descriptions` rewrites the checked-in modelDescription/*.xml from the variable tables.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use cablerobot::fmi2::{Causality, Definition, Model, Value};
use cablerobot::fmu_models::{ControllerFmu, PlantFmu};

const USAGE: &str = "usage: cargo xtask <command>
  fmu           build both FMUs and the CableRobot.ssp system into target/fmu/
  paper         the main job: build the FMUs, run the paper scenario through cablesim (into out/paper)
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
        let causality = match (v.causality, v.variability) {
            (Causality::Parameter, cablerobot::fmi2::Variability::Tunable) => "parameter (tunable)".to_owned(),
            (c, _) => format!("{c:?}").to_lowercase(),
        };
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
    write_zip(
        &fmu,
        vec![
            ("modelDescription.xml".into(), definition.model_description().into_bytes()),
            (format!("binaries/linux64/{id}.so"), binary),
            ("documentation/index.html".into(), documentation(&definition).into_bytes()),
        ],
    )?;
    Ok(fmu)
}

/// Plant outputs that feed the controller, under the same names on both sides.
const MEASUREMENTS: [&str; 14] = ["x", "y", "phi", "vx", "vy", "omega", "L1dot[1]", "L1dot[2]", "L1dot[3]", "L1dot[4]", "L2dot[1]", "L2dot[2]", "L2dot[3]", "L2dot[4]"];
const TORQUES: [&str; 4] = ["u[1]", "u[2]", "u[3]", "u[4]"];

/// The parameters both FMUs must agree on: the geometry and the pulley radius.
fn shared_parameters() -> Vec<(String, f64)> {
    let plant = Definition::<PlantFmu>::new();
    let controller = Definition::<ControllerFmu>::new();
    plant
        .table
        .iter()
        .filter(|v| v.causality == Causality::Parameter && controller.table.iter().any(|w| w.name == v.name))
        .filter_map(|v| match v.start {
            Value::Real(x) => Some((v.name.clone(), x)),
            _ => None,
        })
        .collect()
}

/// SystemStructure.ssd (SSP 1.0): plant and controller, their connections, one shared parameter set.
fn system_structure() -> String {
    let connector = |name: &str, kind: &str| format!("          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n", escape(name));
    let shared = shared_parameters();
    let component = |name: &str, id: &str, outputs: &[&str], inputs: &[&str]| {
        let mut c = format!("      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n        <ssd:Connectors>\n");
        for o in outputs {
            c += &connector(o, "output");
        }
        for i in inputs {
            c += &connector(i, "input");
        }
        for (p, _) in &shared {
            c += &connector(p, "parameter");
        }
        c += "        </ssd:Connectors>\n        <ssd:ParameterBindings>\n          <ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" source=\"resources/geometry.ssv\"/>\n        </ssd:ParameterBindings>\n      </ssd:Component>\n";
        c
    };
    let mut connections = String::new();
    for m in MEASUREMENTS {
        connections += &format!("      <ssd:Connection startElement=\"plant\" startConnector=\"{m}\" endElement=\"controller\" endConnector=\"{m}\"/>\n");
    }
    for u in TORQUES {
        connections += &format!("      <ssd:Connection startElement=\"controller\" startConnector=\"{u}\" endElement=\"plant\" endConnector=\"{u}\"/>\n");
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="CableRobot">
  <ssd:System name="CableRobot" description="Elastic cable robot under the composite controller (Khosravi and Taghirad); the plant is stepped first">
    <ssd:Elements>
{plant}{controller}    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="20"/>
</ssd:SystemStructureDescription>
"#,
        plant = component("plant", PlantFmu::INFO.model_identifier, &MEASUREMENTS, &TORQUES),
        controller = component("controller", ControllerFmu::INFO.model_identifier, &TORQUES, &MEASUREMENTS),
    )
}

/// geometry.ssv: the parameter set both components bind.
fn geometry_ssv() -> String {
    let mut p = String::new();
    for (name, value) in shared_parameters() {
        p += &format!("    <ssv:Parameter name=\"{}\"><ssv:Real value=\"{}\"/></ssv:Parameter>\n", escape(&name), cablerobot::fmi2::description::format_real(value));
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"geometry\">\n  <ssv:Parameters>\n{p}  </ssv:Parameters>\n</ssv:ParameterSet>\n"
    )
}

/// Writes `entries` as a deflated zip at `path`, via a temporary file.
fn write_zip(path: &Path, entries: Vec<(String, Vec<u8>)>) -> Result<(), String> {
    let partial = path.with_extension("partial");
    let file = std::fs::File::create(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644)
        .large_file(false);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(&bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|e| format!("{}: {e}", path.display()))
}

fn package_ssp(fmus: &[PathBuf], out_dir: &Path) -> Result<PathBuf, String> {
    let mut entries = vec![
        ("SystemStructure.ssd".to_owned(), system_structure().into_bytes()),
        ("resources/geometry.ssv".to_owned(), geometry_ssv().into_bytes()),
    ];
    for f in fmus {
        let name = f.file_name().expect("an .fmu file").to_string_lossy().into_owned();
        entries.push((format!("resources/{name}"), std::fs::read(f).map_err(|e| format!("{}: {e}", f.display()))?));
    }
    let ssp = out_dir.join("CableRobot.ssp");
    write_zip(&ssp, entries)?;
    Ok(ssp)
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

/// The cargo that runs this tool.
fn cargo() -> PathBuf {
    PathBuf::from(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// Builds both FMU crates in release mode and writes the two .fmu files and the .ssp into target/fmu/.
fn build_fmus() -> Result<(), String> {
    run(&cargo(), &["build", "--release", "--package", "CableRobotPlant", "--package", "CableRobotController"], "cargo build of the FMU crates")?;
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace_root().join("target"));
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let release = target.join("release");
    let fmus = vec![package::<PlantFmu>(&release, &out_dir)?, package::<ControllerFmu>(&release, &out_dir)?];
    let ssp = package_ssp(&fmus, &out_dir)?;
    for f in fmus.iter().chain([&ssp]) {
        println!("wrote {}", f.display());
    }
    Ok(())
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

/// The main job: build the FMUs and the system, then run the paper's scenario through cablesim.
fn paper(extra: &[String]) -> Result<(), String> {
    build_fmus()?;
    let mut args: Vec<&str> = vec!["run", "--quiet", "--release", "--bin", "cablesim", "--", "paper"];
    args.extend(extra.iter().map(String::as_str));
    run(&cargo(), &args, "cablesim paper")
}

/// Every test: the Rust tests of the workspace, then the packaged FMUs from the outside with pytest.
fn test() -> Result<(), String> {
    // The FMUs first: the master's integration tests run them.
    build_fmus()?;
    run(&cargo(), &["build", "--release", "--bin", "cablesim"], "cargo build of cablesim")?;
    run(&cargo(), &["test", "--workspace"], "cargo test")?;
    let python = python_venv()?;
    run(&python, &["-m", "pytest", "-q", "tests/python"], "pytest")
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => build_fmus(),
        Some("descriptions") => descriptions(),
        Some("test") => test(),
        Some("paper") => paper(&args[1..]),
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
