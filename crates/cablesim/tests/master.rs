//! cablesim against our FMUs: the paper's thresholds, and a clear error
//! (non-zero exit, nothing half-written) for every kind of bad input. Needs `cargo xtask fmu` first
//! (the test command runs it).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use cablesim::fmu::{Fmu, TempDir};
use cablesim::paper::{run_once, summarize};
use cablesim::ssp::SspSystem;
use cablesim::system::{ComponentSpec, ConnectionSpec, Results, Schedule, System, SystemSpec};

fn fmu_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu");
    assert!(dir.join("CableRobot.ssp").exists(), "{} is missing: run `cargo xtask fmu` first", dir.display());
    dir
}

fn cablesim(args: &[&str], cwd: &Path) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cablesim")).args(args).current_dir(cwd).output().expect("run cablesim");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn master_reproduces_the_paper_with_both_schedules() {
    let system = SspSystem::open(&fmu_dir().join("CableRobot.ssp")).unwrap();
    for schedule in [Schedule::GaussSeidel, Schedule::Jacobi] {
        let off = summarize("off", false, &run_once(&system, false, schedule).unwrap(), 20.0);
        assert!(off.diverged_at.is_some_and(|t| t < 10.0), "{schedule:?}: {off}");
        let on = summarize("on", true, &run_once(&system, true, schedule).unwrap(), 20.0);
        assert!(on.diverged_at.is_none() && on.ended_at.is_none(), "{schedule:?}: {on}");
        let [ex, ey, ep] = on.max_error_after_settle;
        assert!(ex <= 2e-3 && ey <= 5e-3 && ep <= 5e-3, "{schedule:?}: {on}");
        assert!(on.min_tension > 1.0, "{schedule:?}: {on}");
    }
}

#[test]
fn paper_command_writes_csvs_plots_and_a_summary() {
    let out = TempDir::new("paper-out").unwrap();
    let ssp = fmu_dir().join("CableRobot.ssp");
    let (ok, stdout, stderr) =
        cablesim(&["paper", "--ssp", ssp.to_str().unwrap(), "--out", out.0.to_str().unwrap()], &out.0);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("diverged: yes") && stdout.contains("diverged: no"), "{stdout}");
    for f in [
        "fig2_rigid_law.csv",
        "fig3_composite_law.csv",
        "fig2_rigid_law_pose.png",
        "fig3_composite_law_errors.png",
        "fig3_composite_law_tensions.png",
    ] {
        let p = out.0.join(f);
        assert!(std::fs::metadata(&p).map(|m| m.len() > 1000).unwrap_or(false), "{} missing or empty", p.display());
    }
    let csv = std::fs::read_to_string(out.0.join("fig3_composite_law.csv")).unwrap();
    assert!(csv.starts_with("\"time\",\"plant.x\",\"plant.y\""), "{}", &csv[..80]);
    assert_eq!(csv.lines().count(), 20_002);
    // summary.json holds the printed figures, in SI units.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.0.join("summary.json")).unwrap()).unwrap();
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert!(runs[0]["diverged_at"].as_f64().is_some_and(|t| t < 10.0) && runs[1]["diverged_at"].is_null(), "{json}");
    let composite: Vec<f64> =
        runs[1]["max_error_after_settle"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(composite[0] <= 2e-3 && composite[1] <= 5e-3 && composite[2] <= 5e-3, "{composite:?}");
    let printed = format!(
        "max |e| after 5 s: x {:.3} mm, y {:.3} mm, phi {:.3} mrad",
        composite[0] * 1e3,
        composite[1] * 1e3,
        composite[2] * 1e3
    );
    assert!(stdout.contains(&printed), "{printed} not in {stdout}");
    assert!(stdout.ends_with(&format!("wrote {}\n", out.0.join("summary.json").display())), "{stdout}");
}

#[test]
fn last_step_is_shortened_to_hit_the_stop_time() {
    let dir = fmu_dir();
    let work = TempDir::new("short").unwrap();
    let csv = work.0.join("r.csv");
    let (ok, _, stderr) = cablesim(
        &[
            "run",
            dir.join("CableRobotPlant.fmu").to_str().unwrap(),
            "--stop",
            "0.0105",
            "--step",
            "0.001",
            "--csv",
            csv.to_str().unwrap(),
            "--outputs",
            "y",
        ],
        &work.0,
    );
    assert!(ok, "{stderr}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("0.0105,"), "{last}");
}

/// A copy of our plant FMU as a folder, with `edit` applied to its modelDescription.xml.
fn broken_plant(work: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let dir = work.join(name);
    cablesim::fmu::extract_zip(&fmu_dir().join("CableRobotPlant.fmu"), &dir).unwrap();
    let md = dir.join("modelDescription.xml");
    let text = std::fs::read_to_string(&md).unwrap();
    std::fs::write(&md, edit(&text)).unwrap();
    dir
}

fn open_error(path: &Path) -> String {
    Fmu::open(path).map(|_| ()).unwrap_err().0
}

#[test]
fn bad_fmus_give_errors_that_name_the_problem() {
    let work = TempDir::new("bad").unwrap();
    let w = &work.0;
    assert!(open_error(&w.join("nothing.fmu")).contains("no such file"));
    let not_zip = w.join("text.fmu");
    std::fs::write(&not_zip, "hello").unwrap();
    assert!(open_error(&not_zip).contains("is not a zip archive"));
    let empty_zip = w.join("empty.fmu");
    {
        let mut z = zip::ZipWriter::new(std::fs::File::create(&empty_zip).unwrap());
        z.start_file("readme.txt", zip::write::SimpleFileOptions::default()).unwrap();
        z.write_all(b"no description").unwrap();
        z.finish().unwrap();
    }
    assert!(open_error(&empty_zip).contains("no modelDescription.xml"));
    let malformed = broken_plant(w, "malformed", |t| t.replace("</ModelVariables>", ""));
    assert!(open_error(&malformed).contains("malformed XML"), "{}", open_error(&malformed));
    let me_only = broken_plant(w, "me", |t| {
        let start = t.find("<CoSimulation").unwrap();
        let end = start + t[start..].find("/>").unwrap() + 2;
        format!("{}<ModelExchange modelIdentifier=\"CableRobotPlant\"/>{}", &t[..start], &t[end..])
    });
    assert!(open_error(&me_only).contains("model-exchange-only"), "{}", open_error(&me_only));
    let fmi1 = broken_plant(w, "fmi1", |t| t.replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\""));
    assert!(open_error(&fmi1).contains("fmiVersion is \"1.0\""));
    let no_binary = broken_plant(w, "nobinary", |t| t.to_owned());
    std::fs::remove_file(no_binary.join("binaries/linux64/CableRobotPlant.so")).unwrap();
    assert!(open_error(&no_binary).contains("binaries/linux64/CableRobotPlant.so is missing"));
    // A binary that exports only one of the 34 functions.
    let partial = broken_plant(w, "partial", |t| t.to_owned());
    let c = w.join("partial.c");
    std::fs::write(&c, "const char* fmi2GetVersion(void) { return \"2.0\"; }\n").unwrap();
    let so = partial.join("binaries/linux64/CableRobotPlant.so");
    let status = Command::new("cc").args(["-shared", "-fPIC", "-o"]).arg(&so).arg(&c).status().unwrap();
    assert!(status.success());
    let err = open_error(&partial);
    assert!(err.contains("does not export fmi2GetTypesPlatform"), "{err}");
    // The GUID is checked by the binary: Instantiate returns NULL and says why.
    let guid = broken_plant(w, "guid", |t| {
        let start = t.find("guid=\"").unwrap() + 6;
        let end = start + t[start..].find('"').unwrap();
        format!("{}{{00000000-0000-0000-0000-000000000000}}{}", &t[..start], &t[end..])
    });
    let (ok, _, stderr) = cablesim(&["run", guid.to_str().unwrap(), "--stop", "0.01"], w);
    assert!(!ok);
    assert!(stderr.contains("fmi2Instantiate") && stderr.contains("GUID"), "{stderr}");
}

fn pair_spec(connections: Vec<ConnectionSpec>) -> SystemSpec {
    let dir = fmu_dir();
    SystemSpec {
        components: vec![
            ComponentSpec { name: "plant".into(), fmu: dir.join("CableRobotPlant.fmu"), values: vec![], step: None },
            ComponentSpec {
                name: "controller".into(),
                fmu: dir.join("CableRobotController.fmu"),
                values: vec![],
                step: None,
            },
        ],
        connections,
        start: 0.0,
        stop: 0.1,
        step: 1e-3,
        schedule: Schedule::GaussSeidel,
        outputs: None,
        log_all: false,
        progress: false,
        output_interval: 1,
    }
}

fn connect(a: &str, b: &str) -> ConnectionSpec {
    let (c, v) = a.split_once('.').unwrap();
    let (d, w) = b.split_once('.').unwrap();
    ConnectionSpec { from: (c.into(), v.into()), to: (d.into(), w.into()) }
}

#[test]
fn bad_connections_are_named() {
    let err = System::new(pair_spec(vec![connect("plant.nonsense", "controller.x")])).map(|_| ()).unwrap_err().0;
    assert!(err.contains("plant") && err.contains("nonsense"), "{err}");
    let err = System::new(pair_spec(vec![connect("robot.x", "controller.x")])).map(|_| ()).unwrap_err().0;
    assert!(err.contains("unknown component robot"), "{err}");
    let err =
        System::new(pair_spec(vec![connect("controller.tensions_feasible", "plant.u[1]")])).map(|_| ()).unwrap_err().0;
    assert!(err.contains("types differ (Boolean to Real)"), "{err}");
    let err = System::new(pair_spec(vec![connect("controller.x", "plant.u[1]")])).map(|_| ()).unwrap_err().0;
    assert!(err.contains("is not an output"), "{err}");
}

#[test]
fn an_fmu_error_mid_run_stops_with_its_log_and_keeps_the_rows_as_incomplete() {
    let dir = fmu_dir();
    // The integral term overflows sooner the larger KI: the controller refuses to output a non-finite torque, at
    // a step that differs from run to run.
    let mut ends = vec![];
    for ki in ["1e308", "1e307", "1e306"] {
        let work = TempDir::new("midrun").unwrap();
        let csv = work.0.join("r.csv");
        let (ok, _, stderr) = cablesim(
            &[
                "run",
                dir.join("CableRobotController.fmu").to_str().unwrap(),
                "--set",
                &format!("KI={ki}"),
                "--set",
                "y=-1",
                "--stop",
                "20",
                "--csv",
                csv.to_str().unwrap(),
            ],
            &work.0,
        );
        assert!(!ok, "{stderr}");
        assert!(
            stderr.contains("returned Error")
                && stderr.contains("commanded torque u")
                && stderr.contains("the FMU's log"),
            "{stderr}"
        );
        assert!(!csv.exists() && !work.0.join("r.csv.partial").exists(), "nothing under the target name");
        // The rows up to the last good time are kept, under a name that says so, and the message says where.
        let kept = work.0.join("r.incomplete.csv");
        assert!(stderr.contains("rows recorded before it are in") && stderr.contains("r.incomplete.csv"), "{stderr}");
        let text = std::fs::read_to_string(&kept).unwrap();
        let last: f64 = text.lines().last().unwrap().split(',').next().unwrap().parse().unwrap();
        let failed_at: f64 = stderr
            .split("fmi2DoStep at t = ")
            .nth(1)
            .and_then(|t| t.split_whitespace().next())
            .and_then(|t| t.parse().ok())
            .expect("the failing step's time");
        assert_eq!(last, failed_at, "the last row is the last good time");
        assert_eq!(text.lines().count() as f64 - 1.0, (last / 1e-3).round() + 1.0, "every row up to it");
        ends.push(last);
    }
    assert!(ends[0] < ends[1] && ends[1] < ends[2], "{ends:?}");
}

#[test]
fn a_discarding_fmu_stops_stepping_with_its_last_successful_time() {
    let mut spec = pair_spec(vec![]);
    spec.components.truncate(1);
    spec.components[0].values =
        vec![("K".into(), "1e9".into()), ("solver".into(), "1".into()), ("solver_step".into(), "1e-3".into())];
    spec.stop = 2.0;
    let r = System::new(spec).unwrap().run(&mut Results::default()).unwrap();
    let (name, last, message) = &r.discarded[0];
    assert_eq!(name, "plant");
    assert!(*last < 2.0 && message.contains("last successful time"), "{message}");
}

#[test]
fn a_long_runs_streamed_csv_is_complete_and_equals_a_short_run_in_memory() {
    let work = TempDir::new("long-run").unwrap();
    let ssp = fmu_dir().join("CableRobot.ssp");
    let csv = work.0.join("long.csv");
    let (ok, stdout, stderr) =
        cablesim(&["run", ssp.to_str().unwrap(), "--stop", "20", "--csv", csv.to_str().unwrap()], &work.0);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("20001 rows"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(|h| h.trim_matches('"').to_owned()).collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 20_001);
    assert_eq!(rows.last().unwrap()[0], 20.0);
    assert!(rows.iter().all(|r| r.len() == header.len()), "every row is complete");

    let system = SspSystem::open(&ssp).unwrap();
    let spec = SystemSpec {
        outputs: None,
        stop: 2.0,
        progress: false,
        ..cablesim::paper::spec_from_ssp(&system, Schedule::GaussSeidel)
    };
    let mut short = Results::default();
    System::new(spec).unwrap().run(&mut short).unwrap();
    assert_eq!(short.names, header[1..]);
    assert_eq!(short.times.len(), 2001);
    for (k, row) in rows.iter().take(2001).enumerate() {
        assert_eq!(row[0].to_bits(), short.times[k].to_bits(), "time of row {k}");
        for (c, column) in short.columns.iter().enumerate() {
            assert_eq!(row[c + 1].to_bits(), column[k].to_bits(), "row {k}, {}", short.names[c]);
        }
    }
}

#[test]
fn output_interval_records_every_kth_point_and_the_last() {
    let work = TempDir::new("interval").unwrap();
    let ssp = fmu_dir().join("CableRobot.ssp");
    let csv = work.0.join("r.csv");
    let (ok, _, stderr) = cablesim(
        &[
            "run",
            ssp.to_str().unwrap(),
            "--stop",
            "1.0005",
            "--output-interval",
            "100",
            "--outputs",
            "plant.y",
            "--csv",
            csv.to_str().unwrap(),
        ],
        &work.0,
    );
    assert!(ok, "{stderr}");
    let times: Vec<f64> = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let expected: Vec<f64> = (0..=10).map(|k| k as f64 * 0.1).chain([1.0005]).collect();
    assert_eq!(times.len(), expected.len(), "{times:?}");
    for (t, e) in times.iter().zip(&expected) {
        assert!((t - e).abs() < 1e-12, "{times:?}");
    }
    let (ok, _, stderr) = cablesim(&["run", ssp.to_str().unwrap(), "--output-interval", "0"], &work.0);
    assert!(!ok && stderr.contains("output-interval"), "{stderr}");
}

fn examples_spec(steps: [Option<f64>; 2], schedule: Schedule) -> SystemSpec {
    let dir = fmu_dir().join("examples");
    SystemSpec {
        components: vec![
            ComponentSpec { name: "spring".into(), fmu: dir.join("MassSpring.fmu"), values: vec![], step: steps[0] },
            ComponentSpec { name: "sampler".into(), fmu: dir.join("Passthrough.fmu"), values: vec![], step: steps[1] },
        ],
        connections: vec![connect("spring.x", "sampler.u")],
        start: 0.0,
        stop: 0.2,
        step: 1e-3,
        schedule,
        outputs: Some(vec!["spring.x".into(), "sampler.y".into()]),
        log_all: false,
        progress: false,
        output_interval: 1,
    }
}

#[test]
fn a_slow_component_samples_its_inputs_where_it_steps_and_holds_them_between() {
    let mut single = Results::default();
    System::new(examples_spec([None, None], Schedule::Jacobi)).unwrap().run(&mut single).unwrap();
    for schedule in [Schedule::Jacobi, Schedule::GaussSeidel, Schedule::Sampled] {
        let mut system = System::new(examples_spec([None, Some(4e-3)], schedule)).unwrap();
        assert_eq!(system.decimation(), [1, 4]);
        let mut multi = Results::default();
        system.run(&mut multi).unwrap();
        assert_eq!(multi.times.len(), 201);
        let (x, y) = (multi.column("spring.x").unwrap(), multi.column("sampler.y").unwrap());
        assert_eq!(x, single.column("spring.x").unwrap(), "{schedule:?}: the fast component is not affected");
        for (k, &yk) in y.iter().enumerate() {
            // Jacobi settles the feedthrough at the sampling point itself, before the row is recorded. Sampled
            // hands the sample over after the row is recorded. Gauss-Seidel too, and the spring, stepped first,
            // is then one step further.
            let sampled_at = match schedule {
                Schedule::Jacobi => k / 4 * 4,
                _ if k == 0 => 0,
                Schedule::Sampled => (k - 1) / 4 * 4,
                Schedule::GaussSeidel => (k - 1) / 4 * 4 + 1,
            };
            assert_eq!(yk, x[sampled_at], "{schedule:?}, row {k}");
        }
    }
}

#[test]
fn a_step_that_is_not_a_multiple_of_the_base_step_names_the_component_and_the_nearest_valid_one() {
    let err = System::new(examples_spec([None, Some(2.6e-3)], Schedule::GaussSeidel)).map(|_| ()).unwrap_err().0;
    assert!(err.contains("component sampler: its step 0.0026 s is not a multiple of the base step 0.001 s; the nearest valid step is 0.003 s"), "{err}");
    let err = System::new(examples_spec([Some(1e-4), None], Schedule::GaussSeidel)).map(|_| ()).unwrap_err().0;
    assert!(err.contains("component spring") && err.contains("the nearest valid step is 0.001 s"), "{err}");
    let err = System::new(examples_spec([None, Some(-1.0)], Schedule::GaussSeidel)).map(|_| ()).unwrap_err().0;
    assert!(err.contains("component sampler: its step must be > 0"), "{err}");
    let spec = SystemSpec { stop: 0.201, ..examples_spec([None, Some(4e-3)], Schedule::GaussSeidel) };
    let err = System::new(spec).unwrap().run(&mut Results::default()).unwrap_err().0;
    assert!(
        err.contains("component sampler: the run from 0 to 0.201 s is not a whole number of its steps (0.004 s)"),
        "{err}"
    );
}

#[test]
fn step_of_and_the_ssp_annotations_set_the_rates_and_a_bad_one_is_an_error_naming_the_component() {
    let dir = fmu_dir();
    let w = TempDir::new("multirate").unwrap();
    let ssp = dir.join("CableRobotWithDrives.ssp");
    let s = SspSystem::open(&ssp).unwrap();
    assert_eq!(s.base_step, Some(1e-4));
    let steps: Vec<(String, Option<f64>)> = s.components.iter().map(|c| (c.name.clone(), c.step_size_hint)).collect();
    assert_eq!(steps, [("controller".into(), Some(1e-3)), ("drives".into(), Some(1e-4)), ("plant".into(), Some(1e-4))]);
    let ssp = ssp.to_str().unwrap();
    let (ok, _, stderr) =
        cablesim(&["run", ssp, "--stop", "0.01", "--step-of", "controller=0.00125", "--csv", "r.csv"], &w.0);
    assert!(!ok && stderr.contains("component controller: its step 0.00125 s is not a multiple of the base step 0.0001 s; the nearest valid step is 0.0013 s"), "{stderr}");
    let (ok, _, stderr) = cablesim(&["run", ssp, "--stop", "0.01", "--step-of", "motor=0.001"], &w.0);
    assert!(!ok && stderr.contains("--step-of motor=0.001: unknown component motor"), "{stderr}");
    let (ok, _, stderr) = cablesim(&["run", ssp, "--stop", "0.01", "--step", "3e-4", "--csv", "r.csv"], &w.0);
    assert!(
        !ok && stderr.contains("component controller: its step 0.001 s is not a multiple of the base step 0.0003 s"),
        "{stderr}"
    );
    assert!(!w.0.join("r.csv").exists() && !w.0.join("r.csv.partial").exists());
    let (ok, stdout, stderr) = cablesim(
        &[
            "run",
            ssp,
            "--stop",
            "0.01",
            "--step-of",
            "controller=0.002",
            "--outputs",
            "controller.u[1]",
            "--csv",
            "r.csv",
        ],
        &w.0,
    );
    assert!(ok, "{stderr}");
    assert!(stdout.contains("101 rows"), "{stdout}");
    // The controller's torque changes only where it steps (every 20 base steps), and it does change.
    let text = std::fs::read_to_string(w.0.join("r.csv")).unwrap();
    let u: Vec<f64> = text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    for (k, pair) in u.windows(2).enumerate() {
        if (k + 1) % 20 != 1 {
            assert_eq!(pair[0], pair[1], "row {}", k + 1);
        }
    }
    assert!(u[0] != u[100]);
}
