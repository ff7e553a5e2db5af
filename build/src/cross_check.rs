//! `cargo xtask cross-check`: our FMUs as a vendor tree of the FMI cross-check (modelica/fmi-cross-check's
//! layout, which `fmpy.cross_check` validates) under `target/cross-check/`:
//! `fmus/<FMI version>/<cs|me>/<platform>/cablerobot/<version>/<Model>/` with `<Model>.fmu`, `<Model>_in.csv`,
//! `<Model>_ref.csv`, `<Model>_ref.opt` and `ReadMe.txt`, for FMI 2.0 (`linux64`) and FMI 3.0 (`x86_64-linux`).
//! The FMI 3.0 files name FMI 3.0 variables: an array is one column whose cells hold its elements separated by
//! spaces (`"u"` holding `u[1] u[2] u[3] u[4]`), as the Reference FMUs' files and fmpy's `read_csv` have them; the
//! numbers are the FMI 2.0 files' own.
//!
//! Each FMU's input file is the history of its inputs in the start of the paper's composite run (the plant's
//! torques and the controller's measurements from `CableRobot.ssp`, the drives' torque commands and motor speeds
//! from `CableRobotWithDrives.ssp`) at every communication point; the spatial robots' two binaries are in the
//! tree once, as IPAnema 1's plant and controller fed from `ipanema1/ipanema1.ssp`; its reference is cablesim's run of the FMU
//! alone fed that file, at the FMU's own step (co-simulation) or by cablesim's solver (model exchange). Each run
//! is 1000 of the FMU's steps (1 s of the plant and the controller, 0.1 s of the drives): fmpy's cross-check
//! harness, which gives no output interval, steps a co-simulation FMU at its default step only up to 1000 steps
//! (and doubles it beyond), so the reference is made at the step every importer takes.

use std::path::{Path, PathBuf};
use std::process::Command;

use cablesim::input::InputTable;

/// One FMU of the tree: the system run whose history feeds it, its inputs as the system names them and as the
/// FMU does, what its reference records, and its step.
struct Model {
    id: String,
    /// The FMI 2.0 archive and the system, under the FMU folder; the FMI 3.0 archive is in `fmi3/` beside it.
    folder: &'static str,
    system: &'static str,
    /// (the system's column, the FMU's input).
    inputs: Vec<(String, String)>,
    reference: Vec<String>,
    /// The FMU's default step, the communication step of the reference run, and its stop time (1000 steps).
    step: f64,
    /// The relative tolerance the options file asks of an importer's solver (the reference's own is 1e-10).
    importer_rtol: f64,
}

impl Model {
    fn stop(&self) -> f64 {
        STEPS as f64 * self.step
    }
}

fn indexed(prefix: &str, name: &str) -> Vec<String> {
    indexed_n(prefix, name, 4)
}

fn indexed_n(prefix: &str, name: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{name}[{i}]")).collect()
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// The importer's tolerance for the paper's FMUs: fmpy's CVODE at it passes.
const PAPER_RTOL: f64 = 1e-6;

/// The importer's tolerance for IPAnema 1's FMUs. Its cables are 40 times stiffer than the paper's (4e4 N/m): an
/// importer's absolute error on a drum angle (rtol times the state's nominal, 1 rad) moves a tension by
/// K r atol, and at 1e-6 fmpy's CVODE is 0.17 N off on tensions that vary by 0.2 N in the run (1e-8: 2e-3 N), and
/// the controller's integral, 1e-4 m.s in size, is off by as much as it is large (its torques 1.3 N.m off on a
/// range of 2.5 N.m; 1e-8: 0.09 N.m).
const STIFF_CABLES_RTOL: f64 = 1e-8;

/// The spatial robots' FMUs, once (every spatial robot's are the same two binaries): IPAnema 1's plant and
/// controller, fed from its own system's run.
fn spatial_models() -> Vec<Model> {
    let cables = 8;
    let pose = ["x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"];
    let measured: Vec<String> =
        names(&pose).into_iter().chain(indexed_n("", "L1dot", cables)).chain(indexed_n("", "L2dot", cables)).collect();
    let u = indexed_n("", "u", cables);
    vec![
        Model {
            id: "ipanema1_plant".into(),
            folder: "ipanema1",
            system: "ipanema1/ipanema1.ssp",
            inputs: indexed_n("controller.", "u", cables).into_iter().zip(u.clone()).collect(),
            reference: names(&["x", "y", "z", "qz"]).into_iter().chain(indexed_n("", "tension", cables)).collect(),
            step: 1e-3,
            importer_rtol: STIFF_CABLES_RTOL,
        },
        Model {
            id: "ipanema1_controller".into(),
            folder: "ipanema1",
            system: "ipanema1/ipanema1.ssp",
            inputs: measured.iter().map(|m| (format!("plant.{m}"), m.clone())).collect(),
            // e[3] alone: the error's components are scalars in FMI 3.0 too (their units differ).
            reference: u.into_iter().chain(names(&["e[3]"])).collect(),
            step: 1e-3,
            importer_rtol: STIFF_CABLES_RTOL,
        },
    ]
}

fn models() -> Vec<Model> {
    let measured: Vec<String> = ["x", "y", "phi", "vx", "vy", "omega"]
        .iter()
        .map(|s| s.to_string())
        .chain(indexed("", "L1dot"))
        .chain(indexed("", "L2dot"))
        .collect();
    // x and phi stay at rounding noise in the paper's symmetric scenario: no signal to compare.
    let heave: Vec<String> = ["y", "vy"].iter().map(|s| s.to_string()).collect();
    let paper = vec![
        Model {
            id: "CableRobotPlant".into(),
            folder: "",
            system: "CableRobot.ssp",
            inputs: indexed("controller.", "u").into_iter().zip(indexed("", "u")).collect(),
            reference: heave.iter().cloned().chain(indexed("", "tension")).chain(indexed("", "L1")).collect(),
            step: 1e-3,
            importer_rtol: PAPER_RTOL,
        },
        Model {
            id: "CableRobotController".into(),
            folder: "",
            system: "CableRobot.ssp",
            inputs: measured.iter().map(|m| (format!("plant.{m}"), m.clone())).collect(),
            reference: indexed("", "u").into_iter().chain(["e_y", "lambda"].map(String::from)).collect(),
            step: 1e-3,
            importer_rtol: PAPER_RTOL,
        },
        Model {
            id: "CableRobotDrives".into(),
            folder: "",
            system: "CableRobotWithDrives.ssp",
            inputs: indexed("controller.", "u")
                .into_iter()
                .zip(indexed("", "u_cmd"))
                .chain(indexed("plant.", "qdot").into_iter().zip(indexed("", "qdot")))
                .collect(),
            reference: indexed("", "u")
                .into_iter()
                .chain(indexed("", "current"))
                .chain(indexed("", "voltage"))
                .collect(),
            step: 1e-4,
            importer_rtol: PAPER_RTOL,
        },
    ];
    paper.into_iter().chain(spatial_models()).collect()
}

/// The steps of each reference run, and the rows of its files (within the cross-check's 1 MB).
const STEPS: u64 = 1000;

fn cablesim(binary: &Path, args: &[String]) -> Result<(), String> {
    let out = Command::new(binary).arg("run").args(args).output().map_err(|e| format!("{}: {e}", binary.display()))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!("cablesim run {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr)))
    }
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The composite run's history of `model`'s inputs, renamed as the FMU names them: the `_in.csv` text.
fn input_file(binary: &Path, fmu_dir: &Path, model: &Model, scratch: &Path) -> Result<String, String> {
    let history = scratch.join(format!("{}_history.csv", model.id));
    let outputs: Vec<&str> = model.inputs.iter().map(|(from, _)| from.as_str()).collect();
    // The system at the FMU's step (its own base step, for both systems), so a row for every point.
    let args = [
        fmu_dir.join(model.system).display().to_string(),
        "--stop".into(),
        model.stop().to_string(),
        "--step".into(),
        model.step.to_string(),
        "--outputs".into(),
        outputs.join(","),
        "--csv".into(),
        history.display().to_string(),
    ];
    cablesim(binary, &args)?;
    let table = InputTable::read(&history).map_err(|e| e.to_string())?;
    let mut text = std::iter::once("\"time\"".to_string())
        .chain(model.inputs.iter().map(|(_, to)| format!("\"{to}\"")))
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for (t, row) in table.times.iter().zip(&table.values) {
        let cells: Vec<String> = std::iter::once(t).chain(row).map(|v| format!("{v:?}")).collect();
        text += &cells.join(",");
        text.push('\n');
    }
    Ok(text)
}

/// Each run of names `b[1]`, `b[2]`, ..., `b[n]` (n >= 2, in order) as one name `b` of width n, the others as
/// they are (width 1): FMI 3.0's arrays among FMI 2.0's scalars.
fn array_runs(names: &[&str]) -> Vec<(String, usize)> {
    let mut runs = vec![];
    let mut k = 0;
    while k < names.len() {
        let base = names[k].strip_suffix("[1]");
        let len = base
            .map_or(1, |b| (1..).take_while(|&i| names.get(k + i - 1) == Some(&format!("{b}[{i}]").as_str())).count());
        runs.push(match base {
            Some(b) if len >= 2 => (b.to_owned(), len),
            _ => (names[k].to_owned(), 1),
        });
        k += runs.last().map_or(1, |r| r.1);
    }
    runs
}

/// The text of an input file with its arrays' columns written as one column each, whose cells hold the values
/// separated by spaces ([`array_runs`]).
fn with_array_columns(text: &str) -> String {
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap_or_default().split(',').map(|c| c.trim_matches('"')).collect();
    let runs = array_runs(&names);
    let header: Vec<String> = runs.iter().map(|(n, _)| format!("\"{n}\"")).collect();
    // The separator before each column: a comma where a column of the file starts, a space inside an array.
    let separators: Vec<char> =
        runs.iter().flat_map(|(_, w)| std::iter::once(',').chain(std::iter::repeat_n(' ', w - 1))).collect();
    let mut out = header.join(",") + "\n";
    for line in lines {
        for (k, cell) in line.split(',').enumerate() {
            if k > 0 {
                out.push(separators[k]);
            }
            out += cell;
        }
        out.push('\n');
    }
    out
}

/// The recorded outputs as the FMI `version`'s variables name them (FMI 3.0: the arrays whole).
fn outputs(model: &Model, version: &str) -> String {
    if version == "3.0" {
        let names: Vec<&str> = model.reference.iter().map(String::as_str).collect();
        array_runs(&names).into_iter().map(|(n, _)| n).collect::<Vec<_>>().join(",")
    } else {
        model.reference.join(",")
    }
}

fn readme(model: &Model, interface: &str, version: &str) -> String {
    let how = if interface == "me" {
        "as model exchange, integrated by cablesim's Dormand-Prince 5(4) at relative tolerance 1e-10 (its inputs set at every communication point)"
    } else {
        "as co-simulation at its default step"
    };
    let mut me =
        if interface == "me" { format!(" --model-exchange {} --tolerance 1e-10", model.id) } else { String::new() };
    if version == "3.0" {
        me += " --array-columns";
    }
    format!(
        "{id} (FMI {version}, {interface}) of the cablerobot project: an elastic cable-driven parallel robot after Khosravi & Taghirad,\n\
         \"Robust PID Control of Cable-Driven Robots with Elastic Cables\".\n\n\
         {id}_in.csv: the history of its inputs in the first {stop} s of the composite run of the system {system} (run by\n\
         cablesim at {step} s), a row at every step. Reals are meant to be interpolated linearly between rows.{arrays}\n\
         {id}_ref.csv: cablesim's run of this FMU alone, fed {id}_in.csv, {how}, step {step} s:\n\
         \n    cablesim run {id}.fmu --input {id}_in.csv --stop {stop} --step {step}{me} --outputs \"{outputs}\" --csv {id}_ref.csv\n\n\
         {id}_ref.opt: the start and stop time and the step of that run, and the relative tolerance asked of an importer's solver.\n",
        id = model.id,
        system = model.system,
        step = model.step,
        stop = model.stop(),
        outputs = outputs(model, version),
        arrays = if version == "3.0" {
            "\nAn FMI 3.0 array is one column whose cells hold its elements separated by spaces (row-major)."
        } else {
            ""
        },
    )
}

/// Writes the tree for every model, both interfaces and both standards; returns the tree's root.
pub fn vendor_tree(binary: &Path, fmu_dir: &Path, target: &Path) -> Result<PathBuf, String> {
    let root = target.join("cross-check");
    if root.exists() {
        std::fs::remove_dir_all(&root).map_err(|e| format!("{}: {e}", root.display()))?;
    }
    let scratch = root.join("scratch");
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let version = env!("CARGO_PKG_VERSION");
    for model in models() {
        let input = input_file(binary, fmu_dir, &model, &scratch)?;
        for (fmi, platform, fmu) in [
            ("2.0", "linux64", fmu_dir.join(model.folder).join(format!("{}.fmu", model.id))),
            ("3.0", "x86_64-linux", fmu_dir.join(model.folder).join("fmi3").join(format!("{}.fmu", model.id))),
        ] {
            for interface in ["cs", "me"] {
                let dir = root.join(format!("fmus/{fmi}/{interface}/{platform}/cablerobot/{version}/{}", model.id));
                std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
                let fmu_copy = dir.join(format!("{}.fmu", model.id));
                std::fs::copy(&fmu, &fmu_copy).map_err(|e| format!("{}: {e}", fmu.display()))?;
                let input_path = dir.join(format!("{}_in.csv", model.id));
                write(&input_path, &if fmi == "3.0" { with_array_columns(&input) } else { input.clone() })?;
                let mut args = vec![
                    fmu_copy.display().to_string(),
                    "--input".into(),
                    input_path.display().to_string(),
                    "--stop".into(),
                    model.stop().to_string(),
                    "--step".into(),
                    model.step.to_string(),
                    "--outputs".into(),
                    outputs(&model, fmi),
                    "--csv".into(),
                    dir.join(format!("{}_ref.csv", model.id)).display().to_string(),
                ];
                if interface == "me" {
                    args.extend(["--model-exchange".into(), model.id.clone(), "--tolerance".into(), "1e-10".into()]);
                }
                if fmi == "3.0" {
                    args.push("--array-columns".into());
                }
                cablesim(binary, &args)?;
                // The tolerance an importer's solver is asked for (the reference's own is tighter).
                write(
                    &dir.join(format!("{}_ref.opt", model.id)),
                    &format!(
                        "StartTime, 0.0\nStopTime, {:?}\nStepSize, {:?}\nRelTol, {:e}\n",
                        model.stop(),
                        model.step,
                        model.importer_rtol
                    ),
                )?;
                write(&dir.join("ReadMe.txt"), &readme(&model, interface, fmi))?;
            }
        }
    }
    std::fs::remove_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    Ok(root)
}
