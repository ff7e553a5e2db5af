//! `cargo xtask fmu`: builds the FMU cdylibs in release mode and writes `target/fmu/<modelIdentifier>.fmu`
//! (`modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so`, `documentation/index.html`; deflate, forward
//! slashes), the same binary as an FMI 3.0 FMU in `target/fmu/fmi3/` (`binaries/x86_64-linux/`), the SSP
//! systems, and the export crate's example FMUs (`examples/` in both). `cargo xtask descriptions` rewrites the
//! checked-in modelDescription/*.xml and modelDescription/fmi3/*.xml from the variable tables.
//!
//! `cargo xtask cross-check` writes the FMI cross-check vendor tree (see `cross_check.rs`).
//!
//! Every FMU crate carries the same 44 `fmi2*` and 75 `fmi3*` symbols, so no binary can link two of them: each FMU's
//! description and documentation come from its `<crate>-describe` example, which links only that crate.

// `!(x > 0.0)` is deliberate: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod conditions;
mod cross_check;
mod merge;
mod paper;
mod platform;
mod robot;
mod robot_figures;
mod robots;
mod wheel;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmi_export::documentation::{escape, html};
use fmi_export::example::{BouncingBall, MassSpring, Passthrough, Robertson, Stair, WideIntegers};
use fmi_export::{Definition, Model};
use fmi_import::description::{parse, ModelDescription, VarType};

/// The project's FMU crates; each crate's library is named after its FMU's modelIdentifier.
const FMUS: [&str; 3] = ["CableRobotPlant", "CableRobotController", "CableRobotDrives"];

/// The paper's robot, from which the project FMUs are built.
const PAPER_ROBOT_FILE: &str = "robots/paper.toml";

/// The robot-configured FMU crates: one binary each serves every spatial robot (`fmu --robot`).
const ROBOT_FMUS: [&str; 2] = ["SpatialPlant", "SpatialController"];

/// The shipped robots, whose FMUs `fmu` packages beside the paper's.
const SHIPPED_ROBOTS: [&str; 3] = ["robots/kntu_planar.toml", "robots/ipanema1.toml", "robots/cogiro.toml"];

const USAGE: &str = "usage: cargo xtask <command>
  fmu           build the FMUs and the CableRobot.ssp and CableRobotWithDrives.ssp systems into target/fmu/
  fmu --robot FILE...
                build the FMUs of each robot file (plant and controller, FMI 2.0 and 3.0, and <robot>.ssp) into
                target/fmu/<robot>/ (planar or spatial); the shipped robots' are built by `fmu` itself
  fmu --merge DIR...
                build them, then add the binaries of other platforms' target/fmu folders (each DIR, as the
                release workflow uploads them) into one archive per FMU in target/fmu/merged/
  paper         the main job: build the FMUs, run the paper scenario (examples/paper/figures.toml) into out/paper
  test          run every test: cargo test --workspace, then pytest on the FMUs (creates .venv)
  wheel         build the FMUs, then target/wheels/cablerobot-<version>-cp39-abi3-<platform>.whl: the Python
                packages cablesim (the master in-process) and cablerobot (the FMUs and systems)
  robot-figures [--out DIR] [FILE...]
                each robot file's scenario in the core under the rigid law alone and the composite law (Figs.
                2-4's analogues): errors, tensions, CSVs and the robot drawn in 3-D, into DIR/<robot>/ (default
                out/robots; the shipped spatial robots when no file is given)
  paper-conditions [--out DIR]
                the paper's sufficient conditions (Lemma 1, Theorem 1, Lemma 2, Theorem 3) for its robot and
                gains, every quantity printed, and over study 2's K-Kd grid beside the simulated and linear
                verdicts: DIR/conditions.csv and DIR/conditions_K_Kd.png (default out/paper_conditions)
  robot-from-caspr BODIES.xml CABLES.xml --rest REST.toml [--name NAME] --out ROBOT.toml
                CASPR's model files as a robot file; REST.toml gives what CASPR does not (drums, cable
                stiffness, controller, trajectory)
  descriptions  rewrite modelDescription/*.xml from the variable tables
  bench         build everything, then time cablesim against fmpy, libcosim and ecos (benches/compare.py)
  cross-check   build the FMUs and cablesim, then write the FMI cross-check vendor tree into target/cross-check/";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("build/ is inside the workspace").to_path_buf()
}

/// One FMU to package: its binary, description and documentation.
struct Packaged {
    id: String,
    binary: PathBuf,
    /// The FMI 2.0 description (None: a model of FMI 3.0 types, FMI 3.0 only).
    description: Option<String>,
    /// The FMI 3.0 description of the same binary.
    description3: String,
    documentation: String,
    /// Files under `resources/` (a robot-configured FMU's robot.toml).
    resources: Vec<(String, Vec<u8>)>,
}

impl Packaged {
    /// A project FMU: `lib<id>.so` and what its describe example prints for the paper's robot file, which it
    /// carries as `resources/robot.toml` and reads when it is instantiated.
    fn project(id: &str, release_dir: &Path) -> Result<Self, String> {
        Self::of_robot(id, id, &workspace_root().join(PAPER_ROBOT_FILE), release_dir)
    }

    /// The FMU `fmu_id` of crate `crate_id`'s binary for the robot `file`, described for it and carrying it.
    fn of_robot(crate_id: &str, fmu_id: &str, file: &Path, release_dir: &Path) -> Result<Self, String> {
        let text = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let file_arg = file.to_str().ok_or_else(|| format!("{}: not a UTF-8 path", file.display()))?;
        let mut p = Self::described(crate_id, fmu_id, &[file_arg], release_dir)?;
        p.resources.push(("robot.toml".into(), text));
        Ok(p)
    }

    /// The FMU `fmu_id` of the binary of crate `crate_id`, described by its describe example run with `args`
    /// after what it is to print.
    fn described(crate_id: &str, fmu_id: &str, args: &[&str], release_dir: &Path) -> Result<Self, String> {
        let describe = release_dir.join("examples").join(format!("{crate_id}-describe"));
        let print = |what: &str| -> Result<String, String> {
            let out = Command::new(&describe)
                .arg(what)
                .args(args)
                .output()
                .map_err(|e| format!("{}: {e}", describe.display()))?;
            if !out.status.success() {
                return Err(format!("{} {what} failed: {}", describe.display(), String::from_utf8_lossy(&out.stderr)));
            }
            String::from_utf8(out.stdout).map_err(|e| format!("{} {what}: {e}", describe.display()))
        };
        Ok(Packaged {
            id: fmu_id.into(),
            binary: release_dir.join(platform::library(crate_id)),
            description: Some(print("model-description")?),
            description3: print("model-description-fmi3")?,
            documentation: print("documentation")?,
            resources: vec![],
        })
    }

    /// A model this tool links directly (the export crate's example), built as `examples/lib<example>.so`.
    fn linked<M: Model>(example: &str, release_dir: &Path, about_html: &str) -> Self {
        let definition = Definition::<M>::new();
        Packaged {
            id: M::INFO.model_identifier.into(),
            binary: release_dir.join("examples").join(platform::library(example)),
            description: definition.model_description().ok(),
            description3: definition.model_description_fmi3(),
            documentation: html(&definition, about_html),
            resources: vec![],
        }
    }

    /// Writes `<out_dir>/<id>.fmu`, the FMI 2.0 archive (None for a model that is FMI 3.0 only).
    fn write(&self, out_dir: &Path) -> Result<Option<PathBuf>, String> {
        self.description.as_ref().map(|d| self.archive(out_dir, d, platform::FMI2)).transpose()
    }

    /// The FMI 2.0 description of a project FMU (which every one has).
    fn description(&self) -> Result<&str, String> {
        self.description.as_deref().ok_or_else(|| format!("{} has no FMI 2.0 description", self.id))
    }

    /// Writes `<out_dir>/<id>.fmu`, the FMI 3.0 archive of the same binary (which exports both standards).
    fn write3(&self, out_dir: &Path) -> Result<PathBuf, String> {
        self.archive(out_dir, &self.description3, &platform::fmi3())
    }

    fn archive(&self, out_dir: &Path, description: &str, platform: &str) -> Result<PathBuf, String> {
        let binary = std::fs::read(&self.binary).map_err(|e| format!("{}: {e}", self.binary.display()))?;
        std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
        let fmu = out_dir.join(format!("{}.fmu", self.id));
        let mut entries = vec![
            ("modelDescription.xml".into(), description.as_bytes().to_vec()),
            (format!("binaries/{platform}/{}{}", self.id, std::env::consts::DLL_SUFFIX), binary),
            ("documentation/index.html".into(), self.documentation.clone().into_bytes()),
        ];
        entries.extend(self.resources.iter().map(|(name, bytes)| (format!("resources/{name}"), bytes.clone())));
        write_zip(&fmu, entries)?;
        Ok(fmu)
    }

    fn read(&self) -> Result<ModelDescription, String> {
        parse(self.description()?).map_err(|e| format!("{}: {e}", self.id))
    }
}

/// Plant outputs that feed the controller, under the same names on both sides.
const MEASUREMENTS: [&str; 14] = [
    "x", "y", "phi", "vx", "vy", "omega", "L1dot[1]", "L1dot[2]", "L1dot[3]", "L1dot[4]", "L2dot[1]", "L2dot[2]",
    "L2dot[3]", "L2dot[4]",
];

fn indexed(name: &str) -> Vec<String> {
    (1..=4).map(|i| format!("{name}[{i}]")).collect()
}

/// The Real parameters both FMUs must agree on (the geometry and the pulley radius), with their start values.
fn shared_parameters(plant: &ModelDescription, controller: &ModelDescription) -> Vec<(String, String)> {
    plant
        .variables
        .iter()
        .filter(|v| {
            v.causality == fmi_export::Causality::Parameter
                && v.var_type == VarType::Real
                && controller.variable(&v.name).is_some()
        })
        .filter_map(|v| Some((v.name.clone(), v.start.clone()?)))
        .collect()
}

/// A component of an SSP system: its FMU and own step (an `osp:StepSizeHint`); its connectors are those its
/// connections name.
struct Element<'a> {
    name: &'a str,
    id: &'a str,
    /// Binds geometry.ssv (the plant and the controller).
    shared: bool,
    step: Option<f64>,
}

/// One system to package as `<name>.ssp`: SystemStructure.ssd (SSP 1.0) with its components in stepping order,
/// their connections, the shared parameter set, and the OSP step annotations that libcosim and cablesim read.
struct SystemPackage<'a> {
    name: &'a str,
    description: &'a str,
    elements: Vec<Element<'a>>,
    /// (from component, from connector, to component, to connector).
    connections: Vec<(&'a str, String, &'a str, String)>,
    base_step: Option<f64>,
    /// The default experiment's stop time (s).
    stop: f64,
}

const OSP: &str = "com.opensimulationplatform";

impl SystemPackage<'_> {
    /// The plant and the controller, both at the FMUs' 1 ms; the plant steps first.
    fn cable_robot() -> Self {
        let mut connections = vec![];
        for m in MEASUREMENTS {
            connections.push(("plant", m.to_string(), "controller", m.to_string()));
        }
        for u in indexed("u") {
            connections.push(("controller", u.clone(), "plant", u));
        }
        SystemPackage {
            name: "CableRobot",
            description:
                "Elastic cable robot under the composite controller (Khosravi and Taghirad); the plant is stepped first",
            elements: vec![
                Element { name: "plant", id: FMUS[0], shared: true, step: None },
                Element { name: "controller", id: FMUS[1], shared: true, step: None },
            ],
            connections,
            base_step: None,
            stop: 20.0,
        }
    }

    /// The controller at 1 ms, the drives and the plant at 0.1 ms: the controller samples the plant, the
    /// drives turn its torque commands into torques against the motors' back-EMF.
    fn with_drives() -> Self {
        let mut connections = vec![];
        for m in MEASUREMENTS {
            connections.push(("plant", m.to_string(), "controller", m.to_string()));
        }
        for (u, cmd) in indexed("u").into_iter().zip(indexed("u_cmd")) {
            connections.push(("controller", u.clone(), "drives", cmd));
            connections.push(("drives", u.clone(), "plant", u));
        }
        for q in indexed("qdot") {
            connections.push(("plant", q.clone(), "drives", q));
        }
        SystemPackage {
            name: "CableRobotWithDrives",
            description: "Elastic cable robot under the composite controller, its torques delivered by four motor drives; stepped controller, drives, plant",
            elements: vec![
                Element { name: "controller", id: FMUS[1], shared: true, step: Some(1e-3) },
                Element { name: "drives", id: FMUS[2], shared: false, step: Some(1e-4) },
                Element { name: "plant", id: FMUS[0], shared: true, step: Some(1e-4) },
            ],
            connections,
            base_step: Some(1e-4),
            stop: 20.0,
        }
    }

    fn system_structure(&self, shared: &[(String, String)]) -> String {
        let connector = |name: &str, kind: &str| {
            format!("          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n", escape(name))
        };
        let mut elements = String::new();
        for e in &self.elements {
            elements += &format!("      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}.fmu\">\n        <ssd:Connectors>\n", e.name, e.id);
            let mut outputs: Vec<&str> = vec![];
            let mut inputs: Vec<&str> = vec![];
            for (a, av, b, bv) in &self.connections {
                if *a == e.name && !outputs.contains(&av.as_str()) {
                    outputs.push(av);
                }
                if *b == e.name && !inputs.contains(&bv.as_str()) {
                    inputs.push(bv);
                }
            }
            for o in outputs {
                elements += &connector(o, "output");
            }
            for i in inputs {
                elements += &connector(i, "input");
            }
            if e.shared {
                for (p, _) in shared {
                    elements += &connector(p, "parameter");
                }
            }
            elements += "        </ssd:Connectors>\n";
            if e.shared {
                elements += "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" source=\"resources/geometry.ssv\"/>\n        </ssd:ParameterBindings>\n";
            }
            if let Some(step) = e.step {
                elements += &format!("        <ssd:Annotations><ssc:Annotation type=\"{OSP}\"><osp:StepSizeHint value=\"{step:?}\"/></ssc:Annotation></ssd:Annotations>\n");
            }
            elements += "      </ssd:Component>\n";
        }
        let mut connections = String::new();
        for (a, av, b, bv) in &self.connections {
            connections += &format!("      <ssd:Connection startElement=\"{a}\" startConnector=\"{}\" endElement=\"{b}\" endConnector=\"{}\"/>\n", escape(av), escape(bv));
        }
        let experiment = match self.base_step {
            None => format!("  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{:?}\"/>\n", self.stop).replace(".0\"", "\""),
            Some(base) => format!(
                "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{stop}\">\n    <ssd:Annotations><ssc:Annotation type=\"{OSP}\"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{base:?}\"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>\n  </ssd:DefaultExperiment>\n",
                stop = format!("{:?}", self.stop).trim_end_matches(".0")
            ),
        };
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" version="1.0" name="{name}">
  <ssd:System name="{name}" description="{description}">
    <ssd:Elements>
{elements}    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
{experiment}</ssd:SystemStructureDescription>
"#,
            name = self.name,
            description = escape(self.description),
        )
    }

    /// Writes `<out_dir>/<name>.ssp` with the FMUs it uses (from `fmus`, named `<id>.fmu`).
    fn write(&self, fmus: &[PathBuf], shared: &[(String, String)], out_dir: &Path) -> Result<PathBuf, String> {
        let mut entries = vec![
            ("SystemStructure.ssd".to_owned(), self.system_structure(shared).into_bytes()),
            ("resources/geometry.ssv".to_owned(), geometry_ssv(shared).into_bytes()),
        ];
        for e in &self.elements {
            let name = format!("{}.fmu", e.id);
            let f = fmus
                .iter()
                .find(|f| f.file_name().is_some_and(|n| n.to_string_lossy() == name))
                .ok_or_else(|| format!("{name} was not packaged"))?;
            entries.push((format!("resources/{name}"), std::fs::read(f).map_err(|e| format!("{}: {e}", f.display()))?));
        }
        let ssp = out_dir.join(format!("{}.ssp", self.name));
        write_zip(&ssp, entries)?;
        Ok(ssp)
    }
}

/// geometry.ssv: the parameter set both components bind.
fn geometry_ssv(shared: &[(String, String)]) -> String {
    let mut p = String::new();
    for (name, value) in shared {
        p += &format!(
            "    <ssv:Parameter name=\"{}\"><ssv:Real value=\"{}\"/></ssv:Parameter>\n",
            escape(name),
            escape(value)
        );
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"geometry\">\n  <ssv:Parameters>\n{p}  </ssv:Parameters>\n</ssv:ParameterSet>\n"
    )
}

/// Writes `entries` as a zip at `path`, via a temporary file: deflated, except entries that are zips
/// themselves (the FMUs inside an SSP), which are stored, as deflating them again gains nothing and costs every
/// master that opens the system an inflate.
fn write_zip(path: &Path, entries: Vec<(String, Vec<u8>)>) -> Result<(), String> {
    use cablesim::error::Error;
    let written = cablesim::error::write_via_partial(path, |partial| {
        let file = std::fs::File::create(partial).map_err(|e| Error::io(partial, e))?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(0o644)
            .large_file(false);
        for (name, bytes) in entries {
            let method =
                if name.ends_with(".fmu") { zip::CompressionMethod::Stored } else { zip::CompressionMethod::Deflated };
            let entry = |e: &dyn std::fmt::Display| Error::Invalid(format!("{}: {name}: {e}", path.display()));
            zip.start_file(name.as_str(), options.compression_method(method)).map_err(|e| entry(&e))?;
            zip.write_all(&bytes).map_err(|e| entry(&e))?;
        }
        zip.finish().map(drop).map_err(|e| Error::Invalid(format!("{}: {e}", path.display())))
    });
    written.map(drop).map_err(|e| e.to_string())
}

fn descriptions() -> Result<(), String> {
    let release = build_release()?;
    let dir = workspace_root().join("modelDescription");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(dir.join("fmi3")).map_err(|e| e.to_string())?;
    for id in FMUS {
        let packaged = Packaged::project(id, &release)?;
        for (path, text) in [
            (dir.join(format!("{id}.xml")), packaged.description()?),
            (dir.join("fmi3").join(format!("{id}.xml")), packaged.description3.as_str()),
        ] {
            std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// The cargo that runs this tool.
fn cargo() -> PathBuf {
    PathBuf::from(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// Builds the FMU crates, their describe examples and the export crate's example FMU in release mode; returns
/// the release folder.
fn build_release() -> Result<PathBuf, String> {
    let mut args = vec!["build", "--release", "--lib", "--examples", "--package", "fmi-export"];
    for id in FMUS.iter().chain(&ROBOT_FMUS) {
        args.extend(["--package", id]);
    }
    run(&cargo(), &args, "cargo build of the FMU crates")?;
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace_root().join("target"));
    Ok(target.join("release"))
}

/// Writes the .fmu files and the .ssp systems into target/fmu/, and the example FMUs into target/fmu/examples/;
/// returns that folder.
fn build_fmus() -> Result<PathBuf, String> {
    let release = build_release()?;
    let out_dir = release.parent().expect("the release folder is inside the target folder").join("fmu");
    let examples = out_dir.join("examples");
    std::fs::create_dir_all(&examples).map_err(|e| format!("{}: {e}", examples.display()))?;
    let packaged: Vec<Packaged> = FMUS.iter().map(|id| Packaged::project(id, &release)).collect::<Result<_, _>>()?;
    let fmus: Vec<PathBuf> = packaged.iter().filter_map(|p| p.write(&out_dir).transpose()).collect::<Result<_, _>>()?;
    let fmi3 = out_dir.join("fmi3");
    let fmus3: Vec<PathBuf> = packaged.iter().map(|p| p.write3(&fmi3)).collect::<Result<_, _>>()?;
    let shared = shared_parameters(&packaged[0].read()?, &packaged[1].read()?);
    let ssp = SystemPackage::cable_robot().write(&fmus, &shared, &out_dir)?;
    let with_drives = SystemPackage::with_drives().write(&fmus, &shared, &out_dir)?;
    let about = "<p>The example model of the <code>fmi-export</code> crate: how to export any Rust model as an FMI 2.0 and FMI 3.0 FMU for model exchange and co-simulation.</p>";
    let linked = [
        Packaged::linked::<MassSpring>("mass_spring", &release, about),
        Packaged::linked::<Passthrough>("passthrough", &release, "<p>y = u: for measuring what a master costs per step.</p>"),
        Packaged::linked::<BouncingBall>(
            "bouncing_ball",
            &release,
            "<p>A bouncing ball: the export crate's example of a model with events (its event indicator is the height).</p>",
        ),
        Packaged::linked::<Stair>(
            "stair",
            &release,
            "<p>A counter that steps up every second and ends the simulation at 9 s: the export crate's example of a model without continuous states, with time events, that ends the simulation.</p>",
        ),
        Packaged::linked::<Robertson>(
            "robertson",
            &release,
            "<p>Robertson's chemical kinetics: the export crate's example of a stiff model (run it as model exchange with a stiff solver, <code>cablesim run Robertson.fmu --model-exchange '*' --solver bdf</code>).</p>",
        ),
        Packaged::linked::<WideIntegers>(
            "wide_integers",
            &release,
            "<p>FMI 3.0's 64-bit integers carried exactly (u64_out = base + u64_in, i64_out = i64_in): the export crate's example of a model of FMI 3.0 types, an FMI 3.0 FMU only.</p>",
        ),
    ];
    let mut examples_written = vec![];
    for p in &linked {
        examples_written.extend(p.write(&examples)?);
        examples_written.push(p.write3(&fmi3.join("examples"))?);
    }
    let shipped: Vec<PathBuf> = SHIPPED_ROBOTS.iter().map(|f| workspace_root().join(f)).collect();
    let robots_written = robots::package(&shipped, &release, &out_dir)?;
    for f in fmus.iter().chain(&fmus3).chain([&ssp, &with_drives]).chain(&examples_written).chain(&robots_written) {
        println!("wrote {}", f.display());
    }
    Ok(out_dir)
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
/// The folder of a venv's executables: `bin`, or `Scripts` on Windows.
fn venv_bin(venv: &Path) -> PathBuf {
    venv.join(if cfg!(windows) { "Scripts" } else { "bin" })
}

fn python_venv() -> Result<PathBuf, String> {
    let root = workspace_root();
    let python = venv_bin(&root.join(".venv")).join(format!("python{}", std::env::consts::EXE_SUFFIX));
    if !python.exists() {
        let system = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        run(Path::new(&system), &["-m", "venv", ".venv"], "creating the Python venv")?;
    }
    run(
        &python,
        &["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r", "tests/python/requirements.txt"],
        "pip install",
    )?;
    Ok(python)
}

/// The main job: build the FMUs and the system, then run the paper's scenario (`examples/paper/figures.toml`)
/// through cablesim's library. Options: `--out DIR` (default `out/paper`), `--jacobi`, `--spec FILE`.
fn paper(extra: &[String]) -> Result<(), String> {
    let mut out = PathBuf::from("out/paper");
    let mut spec = workspace_root().join("examples/paper/figures.toml");
    let mut jacobi = false;
    let mut args = extra.iter();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a folder")?),
            "--spec" => spec = PathBuf::from(args.next().ok_or("--spec needs a file")?),
            "--jacobi" => jacobi = true,
            other => return Err(format!("paper: unknown option {other} (use --out DIR, --spec FILE, --jacobi)")),
        }
    }
    let fmu_dir = build_fmus()?;
    // The spec names the system under ./target; a CARGO_TARGET_DIR elsewhere holds the one just built.
    let system = fmu_dir.join("CableRobot.ssp");
    let (summaries, json) = paper::run_paper(&spec, Some(&system), &out, jacobi).map_err(|e| e.to_string())?;
    for summary in summaries {
        println!("{summary}");
    }
    println!("wrote {}", json.display());
    Ok(())
}

/// `cargo xtask fmu --robot FILE...`: each robot file's FMUs and system, in target/fmu/<robot>/.
/// The wheel's build tool, in a venv of its own (`target/wheel-tools`) that has nothing else: the release
/// workflow builds wheels where the test venv's packages may not install.
const MATURIN: &str = "maturin>=1.16,<2";

fn maturin(target: &Path) -> Result<PathBuf, String> {
    let venv = target.join("wheel-tools");
    let bin = venv_bin(&venv);
    let python = bin.join(format!("python{}", std::env::consts::EXE_SUFFIX));
    if !python.exists() {
        let system = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        let venv_arg = venv.to_str().ok_or("the target folder's path is not UTF-8")?;
        run(Path::new(&system), &["-m", "venv", venv_arg], "creating the wheel tools' venv")?;
    }
    run(&python, &["-m", "pip", "install", "--quiet", "--disable-pip-version-check", MATURIN], "pip install maturin")?;
    Ok(bin.join(format!("maturin{}", std::env::consts::EXE_SUFFIX)))
}

/// `wheel`: see [`wheel::build`]; returns the wheel's path.
fn wheel() -> Result<PathBuf, String> {
    let fmu_dir = build_fmus()?;
    let target = fmu_dir.parent().expect("the fmu folder is inside the target folder");
    let maturin = maturin(target)?;
    let robots: Vec<String> = SHIPPED_ROBOTS
        .iter()
        .map(|f| Path::new(f).file_stem().expect("a robot file").to_string_lossy().into_owned())
        .collect();
    let robots: Vec<&str> = robots.iter().map(String::as_str).collect();
    wheel::build(&workspace_root(), &fmu_dir, target, &maturin, &robots)
}

/// `robot-figures [--out DIR] [FILE...]`: see [`robot_figures::figures`].
fn robot_figures(args: &[String]) -> Result<(), String> {
    let mut out = PathBuf::from("out/robots");
    let mut files = vec![];
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(it.next().ok_or("--out needs a folder")?),
            other if other.starts_with("--") => {
                return Err(format!("robot-figures: unknown option {other} (use --out DIR, then robot files)"))
            }
            file => files.push(PathBuf::from(file)),
        }
    }
    if files.is_empty() {
        files = robot_figures::DEFAULT_ROBOTS.iter().map(|f| workspace_root().join(f)).collect();
    }
    let (written, lines) = robot_figures::figures(&files, &out)?;
    for line in lines {
        println!("{line}");
    }
    for f in written {
        println!("  wrote {}", f.display());
    }
    Ok(())
}

fn robot_fmus(files: &[String]) -> Result<(), String> {
    if files.is_empty() {
        return Err("fmu --robot needs robot files (robots/<name>.toml)".into());
    }
    let release = build_release()?;
    let out_dir = release.parent().expect("the release folder is inside the target folder").join("fmu");
    let files: Vec<PathBuf> = files.iter().map(PathBuf::from).collect();
    for written in robots::package(&files, &release, &out_dir)? {
        println!("wrote {}", written.display());
    }
    Ok(())
}

/// `cargo xtask fmu --merge DIR...`: this platform's FMUs with the binaries of the other platforms' builds.
fn merge_fmus(dirs: &[String]) -> Result<(), String> {
    if dirs.is_empty() {
        return Err("fmu --merge needs the folders of other platforms' builds (their target/fmu)".into());
    }
    let fmu_dir = build_fmus()?;
    let others: Vec<PathBuf> = dirs.iter().map(PathBuf::from).collect();
    for written in merge::merge(&fmu_dir, &others, &fmu_dir.join("merged"))? {
        println!("wrote {}", written.display());
    }
    Ok(())
}

/// The FMUs, cablesim, and the cross-check vendor tree made with them; returns the tree's root.
fn cross_check_tree() -> Result<PathBuf, String> {
    let fmu_dir = build_fmus()?;
    run(&cargo(), &["build", "--release", "--package", "cablesim", "--bin", "cablesim"], "cargo build of cablesim")?;
    let target = fmu_dir.parent().expect("target/fmu is inside the target folder");
    let root = cross_check::vendor_tree(&target.join("release/cablesim"), &fmu_dir, target)?;
    println!("wrote {}", root.display());
    Ok(root)
}

/// Every test: the Rust tests of the workspace, then the packaged FMUs from the outside with pytest.
fn test() -> Result<(), String> {
    // The FMUs first (the master's integration tests run them), and the cross-check tree made with them.
    cross_check_tree()?;
    run(&cargo(), &["test", "--workspace"], "cargo test")?;
    // The wheel, which the Python tests install into a fresh venv of their own.
    wheel()?;
    let python = python_venv()?;
    run(&python, &["-m", "pytest", "-q", "tests/python"], "pytest")
}

/// The benchmark: the FMUs and cablesim in release mode, then benches/compare.py in the test venv.
fn bench(extra: &[String]) -> Result<(), String> {
    // The FMUs, and the wheel for the in-process rows, installed into the bench's venv.
    let wheel = wheel()?;
    run(&cargo(), &["build", "--release", "--package", "cablesim", "--bin", "cablesim"], "cargo build of cablesim")?;
    run(&cargo(), &["build", "--release", "--example", "physics_loop"], "cargo build of the physics loop")?;
    let python = python_venv()?;
    let wheel = wheel.to_str().ok_or("the wheel's path is not UTF-8")?;
    run(
        &python,
        &["-m", "pip", "install", "--quiet", "--force-reinstall", "--no-deps", wheel],
        "pip install of the wheel",
    )?;
    run(
        &python,
        &["-m", "pip", "install", "--quiet", "-r", "benches/requirements.txt"],
        "pip install of the bench's peers",
    )?;
    let mut args: Vec<&str> = vec!["benches/compare.py"];
    args.extend(extra.iter().map(String::as_str));
    run(&python, &args, "benches/compare.py")
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") if args.get(1).map(String::as_str) == Some("--merge") => merge_fmus(&args[2..]),
        Some("fmu") if args.get(1).map(String::as_str) == Some("--robot") => robot_fmus(&args[2..]),
        Some("fmu") => build_fmus().map(drop),
        Some("descriptions") => descriptions(),
        Some("robot-from-caspr") => robots::from_caspr(&args[1..]).map(|p| println!("wrote {}", p.display())),
        Some("robot-figures") => robot_figures(&args[1..]),
        Some("paper-conditions") => conditions::paper_conditions(&args[1..]),
        Some("wheel") => wheel().map(|w| println!("wrote {}", w.display())),
        Some("test") => test(),
        Some("paper") => paper(&args[1..]),
        Some("bench") => bench(&args[1..]),
        Some("cross-check") => cross_check_tree().map(drop),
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
