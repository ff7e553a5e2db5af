//! cablesim on the export crate's example models (a mass on a spring, and y = u): stepping, rates, recording,
//! and a clear error (non-zero exit, nothing half-written, the user's own names) for every kind of bad input.
//! Nothing here needs the robot's FMUs.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use cablesim::error::Error;
use cablesim::sinks::Results;
use cablesim::system::{ComponentSpec, ConnectionSpec, Event, OnDiscard, Outputs, Schedule, System, SystemSpec};
use common::{cablesim, coupled_ssp, example_archive, example_fmu, scratch, zip_folder};
use fmi_import::fmu::Fmu;

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A copy of the MassSpring FMU folder with `edit` applied to its modelDescription.xml.
fn broken(work: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let dir = work.join(name);
    let binaries = dir.join("binaries/linux64");
    std::fs::create_dir_all(&binaries).unwrap();
    let source = example_fmu("MassSpring");
    std::fs::copy(source.join("binaries/linux64/MassSpring.so"), binaries.join("MassSpring.so")).unwrap();
    let text = std::fs::read_to_string(source.join("modelDescription.xml")).unwrap();
    std::fs::write(dir.join("modelDescription.xml"), edit(&text)).unwrap();
    dir
}

fn open_error(path: &Path) -> String {
    Fmu::open(path).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn bad_fmus_give_errors_that_name_the_problem() {
    let work = scratch("bad");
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
    let malformed = broken(w, "malformed", |t| t.replace("</ModelVariables>", ""));
    assert!(open_error(&malformed).contains("malformed XML"), "{}", open_error(&malformed));
    // Neither interface declared.
    let neither = broken(w, "neither", |t| {
        let mut t = t.to_owned();
        for element in ["<CoSimulation", "<ModelExchange"] {
            let start = t.find(element).unwrap();
            let end = start + t[start..].find("/>").unwrap() + 2;
            t = format!("{}{}", &t[..start], &t[end..]);
        }
        t
    });
    assert!(
        open_error(&neither).contains("declares neither <CoSimulation> nor <ModelExchange>"),
        "{}",
        open_error(&neither)
    );
    let fmi1 = broken(w, "fmi1", |t| t.replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\""));
    assert!(open_error(&fmi1).contains("fmiVersion is \"1.0\""));
    let causality = broken(w, "causality", |t| t.replacen("causality=\"input\"", "causality=\"inptu\"", 1));
    assert!(open_error(&causality).contains("variable F: causality=\"inptu\" is none of the standard's"));
    let no_binary = broken(w, "nobinary", |t| t.to_owned());
    std::fs::remove_file(no_binary.join("binaries/linux64/MassSpring.so")).unwrap();
    assert!(open_error(&no_binary).contains("binaries/linux64/MassSpring.so is missing"));
    // A binary that exports only one of the 34 functions.
    let partial = broken(w, "partial", |t| t.to_owned());
    let c = w.join("partial.c");
    std::fs::write(&c, "const char* fmi2GetVersion(void) { return \"2.0\"; }\n").unwrap();
    let so = partial.join("binaries/linux64/MassSpring.so");
    let status = Command::new("cc").args(["-shared", "-fPIC", "-o"]).arg(&so).arg(&c).status().unwrap();
    assert!(status.success());
    let err = open_error(&partial);
    assert!(err.contains("does not export fmi2GetTypesPlatform"), "{err}");
    // The GUID is checked by the binary: Instantiate returns NULL and says why.
    let guid = broken(w, "guid", |t| {
        let start = t.find("guid=\"").unwrap() + 6;
        let end = start + t[start..].find('"').unwrap();
        format!("{}{{00000000-0000-0000-0000-000000000000}}{}", &t[..start], &t[end..])
    });
    let (code, _, stderr) = cablesim(&["run", path(&guid), "--stop", "0.01"], w);
    assert_eq!(code, 1);
    assert!(stderr.contains("fmi2Instantiate") && stderr.contains("GUID"), "{stderr}");
}

fn pair(connections: Vec<ConnectionSpec>) -> SystemSpec {
    SystemSpec {
        components: vec![
            ComponentSpec::new("spring", &example_fmu("MassSpring")),
            ComponentSpec::new("sampler", &example_fmu("Passthrough")),
        ],
        connections,
        stop: 0.2,
        step: 1e-3,
        ..SystemSpec::default()
    }
}

fn connect(a: &str, b: &str) -> ConnectionSpec {
    let (c, v) = a.split_once('.').unwrap();
    let (d, w) = b.split_once('.').unwrap();
    ConnectionSpec::new((c, v), (d, w), "the test")
}

fn system_error(spec: SystemSpec) -> Error {
    System::new(spec).map(|_| ()).unwrap_err()
}

#[test]
fn bad_connections_are_named_with_the_nearest_names() {
    let err = system_error(pair(vec![connect("spring.xx", "sampler.u")])).to_string();
    assert!(err.starts_with("the test: connection spring.xx -> sampler.u: spring"), "{err}");
    assert!(err.contains("has no variable xx (did you mean x, x0?)"), "{err}");
    let err = system_error(pair(vec![connect("sprung.x", "sampler.u")])).to_string();
    assert!(err.contains("no component is named sprung (did you mean spring?)"), "{err}");
    let err = system_error(pair(vec![connect("sampler.u", "spring.F")])).to_string();
    assert!(err.contains("sampler.u is not an output (causality input)"), "{err}");
    let err = system_error(pair(vec![connect("spring.x", "sampler.y")])).to_string();
    assert!(err.contains("sampler.y is not an input (causality output)"), "{err}");
}

/// One input, two sources: refused before any run naming both connections and where each was declared (the
/// last one used to win silently), from the command line and from an SSP alike; and a value set for an input a
/// connection feeds (it would be overwritten at the first exchange).
#[test]
fn an_input_fed_twice_is_refused_naming_both_sources() {
    let twice =
        vec![connect("spring.x", "sampler.u"), ConnectionSpec::new(("spring", "v"), ("sampler", "u"), "in.ssd")];
    let err = system_error(pair(twice)).to_string();
    assert!(
        err.contains(
            "in.ssd: connection spring.v -> sampler.u: sampler.u is fed already by spring.x -> sampler.u (the test)"
        ),
        "{err}"
    );
    let mut set = pair(vec![connect("spring.x", "sampler.u")]);
    set.components[1].set("u", "2", "--set sampler.u=2");
    let err = system_error(set).to_string();
    assert!(
        err.contains("--set sampler.u=2: sampler.u is fed by the connection spring.x -> sampler.u (the test)"),
        "{err}"
    );
    let work = scratch("fed-twice");
    let folder = coupled_ssp(&work.0);
    let ssd = folder.join("SystemStructure.ssd");
    let text = std::fs::read_to_string(&ssd).unwrap();
    let doubled = text.replace(
        "</ssd:Connections>",
        "  <ssd:Connection startElement=\"a\" startConnector=\"v\" endElement=\"b\" endConnector=\"F\"/>\n    </ssd:Connections>",
    );
    std::fs::write(&ssd, doubled).unwrap();
    let (code, _, stderr) = cablesim(&["run", path(&folder), "--stop", "0.1", "--csv", "r.csv"], &work.0);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("b.F is fed already by a.x -> b.F"), "{stderr}");
    assert!(!work.0.join("r.csv").exists());
}

/// `--csv -` is standard output (it wrote a file named `-`), the summary line on standard error; a folder that
/// does not exist is named as such (it was `.../o.csv.partial: No such file or directory`).
#[test]
fn the_csv_goes_to_standard_output_with_a_dash_and_a_missing_folder_is_named() {
    let work = scratch("csv-targets");
    let fmu = example_fmu("MassSpring");
    let args = ["run", path(&fmu), "--stop", "0.002", "--step", "0.001", "--csv"];
    let (code, stdout, stderr) = cablesim(&[&args[..], &["-"]].concat(), &work.0);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout.lines().next(), Some("\"time\",\"x\",\"v\""));
    assert_eq!(stdout.lines().count(), 4, "{stdout}");
    assert!(stderr.contains("wrote 3 rows, 3 columns to standard output"), "{stderr}");
    assert_eq!(std::fs::read_dir(&work.0).unwrap().count(), 0, "no file named -");
    let (code, _, stderr) = cablesim(&[&args[..], &["no/such/o.csv"]].concat(), &work.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("no/such/o.csv: the folder no/such does not exist"), "{stderr}");
}

#[test]
fn non_finite_and_reversed_times_are_refused() {
    for (start, stop, step, expected) in [
        (0.0, f64::INFINITY, 1e-3, "the stop time must be a finite number, got inf"),
        (f64::NAN, 1.0, 1e-3, "the start time must be a finite number, got NaN"),
        (0.0, 1.0, f64::INFINITY, "the communication step must be > 0 and finite, got inf"),
        (1.0, 0.5, 1e-3, "the stop time 0.5 is before the start time 1"),
    ] {
        let err = system_error(SystemSpec { start, stop, step, ..pair(vec![]) }).to_string();
        assert_eq!(err, expected);
    }
    let w = scratch("times");
    let fmu = example_fmu("MassSpring");
    let (code, stdout, stderr) = cablesim(&["run", path(&fmu), "--stop", "inf", "--csv", "r.csv"], &w.0);
    assert_eq!((code, stdout.as_str()), (1, ""), "{stderr}");
    assert!(stderr.contains("--stop inf: a time must be a finite number of seconds"), "{stderr}");
    // A negative number is a value, not an option, and it is refused as a step.
    let (code, _, stderr) = cablesim(&["run", path(&fmu), "--step", "-0.001"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--step -0.001: the step must be a number of seconds > 0"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", path(&fmu), "--start", "-1", "--stop", "0", "--csv", "neg.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    let first = std::fs::read_to_string(w.0.join("neg.csv")).unwrap().lines().nth(1).unwrap().to_owned();
    assert!(first.starts_with("-1.0,"), "{first}");
    assert!(!w.0.join("r.csv").exists() && !w.0.join("r.incomplete.csv").exists());
}

/// With no step anywhere (no --step, no DefaultExperiment stepSize) the step is (stop - start) / 500, and the run
/// says so; with no stop either, the stop is the start + 1 s, said too; a run that starts where it stops records
/// its start alone (it was refused as `--step 0`, which the user never gave); a reversed one is refused as such.
#[test]
fn the_default_step_and_stop_are_said_where_they_apply() {
    let w = scratch("defaults");
    let bare = w.0.join("Bare");
    let fmu = example_fmu("MassSpring");
    std::fs::create_dir_all(bare.join("binaries/linux64")).unwrap();
    std::fs::copy(fmu.join("binaries/linux64/MassSpring.so"), bare.join("binaries/linux64/MassSpring.so")).unwrap();
    let description = std::fs::read_to_string(fmu.join("modelDescription.xml")).unwrap();
    let no_step = description.replace(" stepSize=\"0.01\"", "");
    assert!(no_step.contains("<DefaultExperiment startTime=\"0\" stopTime=\"10\"/>"), "{no_step}");
    std::fs::write(bare.join("modelDescription.xml"), &no_step).unwrap();
    let (code, stdout, stderr) = cablesim(&["run", path(&bare), "--stop", "4", "--csv", "a.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("no step given (--step, the SSP's baseStepSize or the DefaultExperiment's stepSize): (stop - start) / 500 = 0.008 s"), "{stderr}");
    assert!(stdout.contains("(501 rows"), "{stdout}");
    let (code, _, stderr) = cablesim(&["run", path(&bare), "--stop", "4", "--step", "0.5", "--csv", "b.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("no step given"), "nothing said where the step is given: {stderr}");

    let no_experiment = no_step.replace("<DefaultExperiment startTime=\"0\" stopTime=\"10\"/>", "");
    std::fs::write(bare.join("modelDescription.xml"), no_experiment).unwrap();
    let (code, _, stderr) = cablesim(&["run", path(&bare), "--csv", "c.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr
            .contains("no stop time given (--stop, the SSP's or the DefaultExperiment's): stopping at start + 1 s = 1"),
        "{stderr}"
    );
    assert!(stderr.contains("(stop - start) / 500 = 0.002 s"), "{stderr}");
    let (code, stdout, stderr) = cablesim(&["run", path(&bare), "--start", "2", "--stop", "2", "--csv", "d.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("(1 rows"), "{stdout}");
    assert!(!stderr.contains("--step"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", path(&bare), "--start", "2", "--stop", "1"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("the stop time 1 is before the start time 2"), "{stderr}");
}

#[test]
fn last_step_is_shortened_to_hit_the_stop_time() {
    let work = scratch("short");
    let csv = work.0.join("r.csv");
    let fmu = example_fmu("MassSpring");
    let args = ["run", path(&fmu), "--stop", "0.0105", "--step", "0.001", "--csv", path(&csv), "--outputs", "x"];
    let (code, _, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 13);
    assert!(text.lines().last().unwrap().starts_with("0.0105,"), "{text}");
}

/// The mass-spring's position at `t` from x0 = 1, v0 = 0 (m = 1, k = 4, c = 0.5): the closed form of the
/// under-damped oscillator.
fn free_oscillation(t: f64) -> f64 {
    let (zeta_omega, omega_d) = (0.25, (4.0f64 - 0.0625).sqrt());
    (-zeta_omega * t).exp() * ((omega_d * t).cos() + zeta_omega / omega_d * (omega_d * t).sin())
}

#[test]
fn a_run_follows_the_closed_form_and_a_long_streamed_csv_equals_a_short_run_in_memory() {
    let work = scratch("long-run");
    let fmu = example_fmu("MassSpring");
    let csv = work.0.join("long.csv");
    let (code, stdout, stderr) = cablesim(&["run", path(&fmu), "--stop", "200", "--csv", path(&csv)], &work.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("20001 rows, 3 columns"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "\"time\",\"x\",\"v\"");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 20_001);
    assert_eq!(rows.last().unwrap()[0], 200.0);
    for row in rows.iter().step_by(97) {
        assert!(
            (row[1] - free_oscillation(row[0])).abs() < 1e-9,
            "t = {}: {} vs {}",
            row[0],
            row[1],
            free_oscillation(row[0])
        );
    }
    let spec = SystemSpec {
        components: vec![ComponentSpec::new("spring", &fmu)],
        stop: 2.0,
        step: 1e-2,
        ..SystemSpec::default()
    };
    let mut short = Results::default();
    System::new(spec).unwrap().run(&mut short, &mut |_| {}).unwrap();
    assert_eq!(short.names, ["x", "v"]);
    for (k, row) in rows.iter().take(201).enumerate() {
        assert_eq!(row[0].to_bits(), short.times[k].to_bits(), "time of row {k}");
        assert_eq!(row[1].to_bits(), short.columns[0][k].to_bits(), "row {k}");
    }
}

#[test]
fn output_interval_records_every_kth_point_and_the_last() {
    let work = scratch("interval");
    let fmu = example_fmu("MassSpring");
    let csv = work.0.join("r.csv");
    let args =
        ["run", path(&fmu), "--stop", "1.0005", "--step", "1e-3", "--output-interval", "100", "--csv", path(&csv)];
    let (code, _, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stderr}");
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
    let (code, _, stderr) = cablesim(&["run", path(&fmu), "--output-interval", "0"], &work.0);
    assert!(code != 0 && stderr.contains("output-interval"), "{stderr}");
}

fn examples_spec(steps: [Option<f64>; 2], schedule: Schedule) -> SystemSpec {
    let mut spec = pair(vec![connect("spring.x", "sampler.u")]);
    spec.components[0].step = steps[0];
    spec.components[1].step = steps[1];
    spec.schedule = schedule;
    spec.outputs = Some(Outputs { names: vec!["spring.x".into(), "sampler.y".into()], origin: "the test".into() });
    spec
}

fn run_into(spec: SystemSpec) -> Results {
    let mut r = Results::default();
    System::new(spec).unwrap().run(&mut r, &mut |_| {}).unwrap();
    r
}

#[test]
fn a_slow_component_samples_its_inputs_where_it_steps_and_holds_them_between() {
    let single = run_into(examples_spec([None, None], Schedule::Jacobi));
    for schedule in [Schedule::Jacobi, Schedule::GaussSeidel, Schedule::Sampled] {
        let system = System::new(examples_spec([None, Some(4e-3)], schedule)).unwrap();
        assert_eq!(system.decimation(), [1, 4]);
        let multi = run_into(examples_spec([None, Some(4e-3)], schedule));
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
    let err = system_error(examples_spec([None, Some(2.6e-3)], Schedule::GaussSeidel)).to_string();
    assert!(err.contains("component sampler: its step 0.0026 s is not a multiple of the base step 0.001 s; the nearest valid step is 0.003 s"), "{err}");
    let err = system_error(examples_spec([Some(1e-4), None], Schedule::GaussSeidel)).to_string();
    assert!(err.contains("component spring") && err.contains("the nearest valid step is 0.001 s"), "{err}");
    let err = system_error(examples_spec([None, Some(-1.0)], Schedule::GaussSeidel)).to_string();
    assert!(err.contains("component sampler: its step must be > 0"), "{err}");
    let spec = SystemSpec { stop: 0.201, ..examples_spec([None, Some(4e-3)], Schedule::GaussSeidel) };
    let err = System::new(spec).unwrap().run(&mut Results::default(), &mut |_| {}).unwrap_err().to_string();
    assert!(
        err.contains("component sampler: the run from 0 to 0.201 s is not a whole number of its steps (0.004 s)"),
        "{err}"
    );
}

/// A mass so light that the state overflows within a few steps: the FMU discards the step.
fn exploding(spec: &mut SystemSpec) {
    spec.components[0].set("m", "1e-300", "the test");
}

#[test]
fn a_discard_ends_the_run_unless_the_component_is_to_be_held() {
    let mut spec = examples_spec([None, None], Schedule::GaussSeidel);
    exploding(&mut spec);
    let mut events = vec![];
    let mut r = Results::default();
    let report = System::new(spec.clone()).unwrap().run(&mut r, &mut |e| {
        if let Event::Discarded(d) = e {
            events.push((*d).clone());
        }
    });
    let report = report.unwrap();
    assert!(!report.complete);
    let d = &report.discarded[0];
    assert_eq!((d.component.as_str(), report.ended_by.as_ref()), ("spring", None));
    assert_eq!(events, report.discarded, "the observer hears of it");
    assert!(d.to_string().contains("the state is not finite"), "the FMU's reason: {d}");
    assert_eq!(report.end_time, d.time, "the last row is the last time both components reached");
    assert!(r.times.len() < 10 && *r.times.last().unwrap() == d.time);
    spec.on_discard = OnDiscard::HoldComponent;
    let mut held = Results::default();
    let report = System::new(spec).unwrap().run(&mut held, &mut |_| {}).unwrap();
    assert_eq!(report.end_time, 0.2, "the others go on to the stop time");
    let x = held.column("spring.x").unwrap();
    assert!(x[x.len() - 1] == x[r.times.len() - 1], "the discarded component holds its outputs");

    // From the command line: exit 1, the rows kept as <stem>.incomplete.csv, the reason said.
    let w = scratch("discard");
    let fmu = example_fmu("MassSpring");
    let (code, _, stderr) = cablesim(&["run", path(&fmu), "--set", "m=1e-300", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("MassSpring discarded the step from t = ") && stderr.contains("--allow-discard"),
        "{stderr}"
    );
    assert!(!w.0.join("r.csv").exists() && w.0.join("r.incomplete.csv").exists(), "{stderr}");
    let (code, stdout, stderr) =
        cablesim(&["run", path(&fmu), "--set", "m=1e-300", "--allow-discard", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote r.csv") && stderr.contains("discarded the step"), "{stdout}{stderr}");
}

#[test]
fn names_errors_offer_the_nearest_and_name_the_option_and_the_users_file() {
    let w = scratch("names");
    let folder = coupled_ssp(&w.0);
    // An archive, which cablesim unpacks into a temporary folder that no message may name.
    let ssp = zip_folder(&folder, &w.0.join("coupled.ssp"));
    let s = path(&ssp);
    let (code, _, stderr) = cablesim(&["run", s, "--set", "a.kk=2", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--set a.kk=2: a ("), "{stderr}");
    assert!(stderr.contains("has no variable kk (did you mean k?)"), "{stderr}");
    assert!(
        stderr.contains(&format!("{s}: resources/MassSpring.fmu")),
        "the user's SSP, not a temporary folder: {stderr}"
    );
    assert!(!stderr.contains("-ssp/"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", s, "--outputs", "a.x,b.vv", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--outputs b.vv: b has no variable vv (did you mean v, v0?)"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", s, "--set", "c.k=2"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--set c.k=2: no component is named c (did you mean a, b?)"), "{stderr}");
    // A setup error writes nothing: no CSV, no partial, no header-only incomplete file.
    let names: Vec<String> =
        std::fs::read_dir(&w.0).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.iter().for_each(|n| assert!(n == "coupled" || n == "coupled.ssp", "{names:?}"));
    // An SSP whose FMU is missing names the SSP's entry, an archive's as a folder's.
    std::fs::remove_file(folder.join("resources/MassSpring.fmu")).unwrap();
    let without = zip_folder(&folder, &w.0.join("without.ssp"));
    for system in [path(&folder), path(&without)] {
        let (code, _, stderr) = cablesim(&["run", system], &w.0);
        assert_eq!(code, 1);
        assert!(stderr.contains(&format!("{system}: resources/MassSpring.fmu: no such file")), "{stderr}");
        assert!(!stderr.contains("-ssp/"), "{stderr}");
    }
}

#[test]
fn outputs_are_trimmed_and_take_patterns_and_dotted_file_names_make_components() {
    let w = scratch("outputs");
    let dotted = example_archive("MassSpring", &w.0, "Modelica.Mechanics.MassSpring.fmu");
    let other = example_archive("Passthrough", &w.0, "p.fmu");
    let args = [
        "run",
        path(&dotted),
        path(&other),
        "--connect",
        "Modelica.Mechanics.MassSpring.x=p.u",
        "--set",
        "Modelica.Mechanics.MassSpring.k = 9",
        "--outputs",
        "Modelica.Mechanics.MassSpring.*, p.y",
        "--stop",
        "1",
        "--csv",
        "r.csv",
    ];
    let (code, _, stderr) = cablesim(&args, &w.0);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(w.0.join("r.csv")).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "\"time\",\"Modelica.Mechanics.MassSpring.F\",\"Modelica.Mechanics.MassSpring.x\",\"Modelica.Mechanics.MassSpring.v\",\"Modelica.Mechanics.MassSpring.m\",\"Modelica.Mechanics.MassSpring.k\",\"Modelica.Mechanics.MassSpring.c\",\"Modelica.Mechanics.MassSpring.x0\",\"Modelica.Mechanics.MassSpring.v0\",\"Modelica.Mechanics.MassSpring.der(x)\",\"Modelica.Mechanics.MassSpring.der(v)\",\"p.y\""
    );
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(last[5], 9.0, "--set trims around the name and the value");
    assert_eq!(last[2], last[11], "p.y is the spring's x");
    let (code, _, stderr) = cablesim(&["run", path(&other), "--outputs", "z*"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--outputs p.z*: the pattern z* matches no variable of p"), "{stderr}");
}

#[test]
fn info_lists_the_variables_and_bare_cablesim_prints_help() {
    let w = scratch("info");
    let ssp = coupled_ssp(&w.0);
    let (code, stdout, stderr) = cablesim(&["info", path(&example_fmu("MassSpring"))], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("(FMI 2.0, co-simulation and model exchange; model MassSpring, 10 variables)"), "{stdout}");
    let k = stdout.lines().find(|l| l.starts_with("k ")).unwrap();
    let cells: Vec<&str> = k.split("  ").map(str::trim).filter(|c| !c.is_empty()).collect();
    assert_eq!(cells, ["k", "parameter", "fixed", "Real", "N/m", "4", "spring stiffness"]);
    // b's stiffness bound by the system: info shows the value a run uses beside the FMU's start, then the
    // system's experiment and its connections.
    let ssd = ssp.join("SystemStructure.ssd");
    let bound = std::fs::read_to_string(&ssd).unwrap().replace(
        r#"<ssd:Component name="b" source="resources/MassSpring.fmu"/>"#,
        r#"<ssd:Component name="b" source="resources/MassSpring.fmu"><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="k"><ssv:Real value="9"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>"#,
    );
    std::fs::write(&ssd, bound).unwrap();
    let (code, stdout, stderr) = cablesim(&["info", path(&ssp)], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("component a: ") && stdout.contains("component b: ") && stdout.contains("b.F "),
        "{stdout}"
    );
    let row = |name: &str| stdout.lines().find(|l| l.starts_with(name)).unwrap().to_owned();
    assert!(row("b.k ").contains("9 (bound; FMU: 4)") && row("a.k ").contains(" 4 "), "{stdout}");
    assert!(
        stdout.contains("system coupled (") && stdout.contains("start 0 s, stop 10 s, base step not given"),
        "{stdout}"
    );
    assert!(stdout.contains("1 connections:\n  a.x -> b.F\n"), "{stdout}");
    let (code, stdout, stderr) = cablesim(&[], &w.0);
    assert_eq!(code, 2, "clap's usage status");
    assert!(stderr.contains("Usage: cablesim") && stderr.contains("info") && stdout.is_empty(), "{stderr}");
    assert_eq!(std::fs::read_dir(&w.0).unwrap().count(), 1, "a bare cablesim writes nothing");
}

#[test]
fn a_run_that_fails_at_initialization_writes_nothing_not_even_a_header() {
    let w = scratch("init");
    let fmu = example_fmu("MassSpring");
    let (code, _, stderr) = cablesim(&["run", path(&fmu), "--set", "m=-1", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("fmi2ExitInitializationMode returned Error")
            && stderr.contains("parameter m must be finite and > 0"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_dir(&w.0).unwrap().count(), 0, "no r.csv, no partial, no header-only incomplete file");
}

/// An SSP folder in `dir/name` holding MassSpring as `m` and Passthrough as `p`, with `elements` (their
/// `<ssd:Component>`s, between `<ssd:Elements>`) and `connections`; `files` are written beside it.
fn ssp_of(dir: &Path, name: &str, elements: &str, connections: &str, files: &[(&str, &str)]) -> PathBuf {
    let root = dir.join(name);
    std::fs::create_dir_all(root.join("resources")).unwrap();
    example_archive("MassSpring", &root.join("resources"), "MassSpring.fmu");
    example_archive("Passthrough", &root.join("resources"), "Passthrough.fmu");
    for (file, text) in files {
        std::fs::write(root.join(file), text).unwrap();
    }
    std::fs::write(
        root.join("SystemStructure.ssd"),
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" version="1.0" name="{name}">
  <ssd:System name="{name}">
    <ssd:Elements>{elements}</ssd:Elements>
    <ssd:Connections>{connections}</ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#
        ),
    )
    .unwrap();
    root
}

const M: &str = r#"<ssd:Component name="m" source="resources/MassSpring.fmu"/>"#;
const P: &str = r#"<ssd:Component name="p" source="resources/Passthrough.fmu"/>"#;

/// SSP as written: a connection's `ssc:LinearTransformation` is applied (p.y = 0.5 m.x + 1 at every row, to the
/// last bit), a map transformation and a linear one on a non-Real are refused naming the connection.
#[test]
fn an_ssp_connections_linear_transformation_is_applied_and_a_map_one_refused() {
    let w = scratch("ssp-linear");
    let linear = r#"<ssd:Connection startElement="m" startConnector="x" endElement="p" endConnector="u"><ssc:LinearTransformation factor="0.5" offset="1"/></ssd:Connection>"#;
    let ssp = ssp_of(&w.0, "linear", &format!("{M}{P}"), linear, &[]);
    let (code, _, stderr) = cablesim(&["run", path(&ssp), "--outputs", "m.x,p.y", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(w.0.join("r.csv")).unwrap();
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(v[2], 0.5 * v[1] + 1.0, "{line}");
    }
    let map = r#"<ssd:Connection startElement="m" startConnector="x" endElement="p" endConnector="u"><ssc:BooleanMappingTransformation/></ssd:Connection>"#;
    let ssp = ssp_of(&w.0, "map", &format!("{M}{P}"), map, &[]);
    let (code, _, stderr) = cablesim(&["run", path(&ssp)], &w.0);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("connection m.x -> p.u: an ssc:BooleanMappingTransformation, which cablesim does not apply"),
        "{stderr}"
    );
    let bad = r#"<ssd:Connection startElement="m" startConnector="x" endElement="p" endConnector="u"><ssc:LinearTransformation factor="x2"/></ssd:Connection>"#;
    let (code, _, stderr) = cablesim(&["run", path(&ssp_of(&w.0, "bad", &format!("{M}{P}"), bad, &[]))], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("ssc:LinearTransformation factor=\"x2\" is not a finite number"), "{stderr}");
}

/// Declared connectors are checked against the FMU (exists, kind, type), and a connection may use only declared
/// ones where a component declares any; each refusal names the connector and says what differs.
#[test]
fn an_ssps_connectors_are_checked_against_the_fmus_variables() {
    let w = scratch("ssp-connectors");
    let connection = r#"<ssd:Connection startElement="m" startConnector="x" endElement="p" endConnector="u"/>"#;
    let with = |connectors: &str| {
        format!(
            r#"<ssd:Component name="m" source="resources/MassSpring.fmu"><ssd:Connectors>{connectors}</ssd:Connectors></ssd:Component>{P}"#
        )
    };
    let run = |name: &str, connectors: &str| {
        let ssp = ssp_of(&w.0, name, &with(connectors), connection, &[]);
        cablesim(&["run", path(&ssp), "--stop", "0.01"], &w.0)
    };
    let (code, _, stderr) = run("good", r#"<ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>"#);
    assert_eq!(code, 0, "{stderr}");
    for (name, connectors, expected) in [
        (
            "kind",
            r#"<ssd:Connector name="x" kind="input"><ssc:Real/></ssd:Connector>"#,
            "connector m.x: declared of kind input, but the FMU's x is output",
        ),
        (
            "type",
            r#"<ssd:Connector name="x" kind="output"><ssc:Integer/></ssd:Connector>"#,
            "connector m.x: declared Integer, but the FMU's x is Real",
        ),
        (
            "name",
            r#"<ssd:Connector name="x" kind="output"/><ssd:Connector name="xx" kind="output"><ssc:Real/></ssd:Connector>"#,
            "connector m.xx: m (",
        ),
        (
            "undeclared",
            r#"<ssd:Connector name="v" kind="output"><ssc:Real/></ssd:Connector>"#,
            "connection m.x -> p.u: component m declares no connector x",
        ),
        ("word", r#"<ssd:Connector name="x" kind="out"><ssc:Real/></ssd:Connector>"#, "kind \"out\" is none of SSP's"),
    ] {
        let (code, _, stderr) = run(name, connectors);
        assert_eq!(code, 1, "{name}: {stderr}");
        assert!(stderr.contains(expected), "{name}: {stderr}");
    }
}

/// A binding's parameter mapping is applied: its entries rename a bound parameter and transform it linearly
/// (inline and from an `.ssm` file), the others keep their names; a map transformation in an entry and a
/// binding's prefix are refused, named.
#[test]
fn an_ssps_parameter_mapping_renames_and_transforms_the_bound_values() {
    let w = scratch("ssp-mapping");
    let set = r#"<ssv:ParameterSet version="1.0" name="s"><ssv:Parameters><ssv:Parameter name="stiffness"><ssv:Real value="3"/></ssv:Parameter><ssv:Parameter name="c"><ssv:Real value="0.25"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#;
    let ssm = r#"<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0"><ssm:MappingEntry source="stiffness" target="k"><ssc:LinearTransformation factor="2" offset="0.5"/></ssm:MappingEntry></ssm:ParameterMapping>"#;
    let component = |mapping: &str, prefix: &str| {
        format!(
            r#"<ssd:Component name="m" source="resources/MassSpring.fmu"><ssd:ParameterBindings><ssd:ParameterBinding{prefix}><ssd:ParameterValues>{set}</ssd:ParameterValues>{mapping}</ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>"#
        )
    };
    let values = |ssp: &Path| {
        let (code, _, stderr) =
            cablesim(&["run", path(ssp), "--stop", "0.01", "--outputs", "m.k,m.c", "--csv", "v.csv"], &w.0);
        assert_eq!(code, 0, "{stderr}");
        std::fs::read_to_string(w.0.join("v.csv")).unwrap().lines().nth(1).unwrap().to_owned()
    };
    let from_file = component(r#"<ssd:ParameterMapping source="map.ssm"/>"#, "");
    assert_eq!(values(&ssp_of(&w.0, "file", &from_file, "", &[("map.ssm", ssm)])), "0.0,6.5,0.25", "k = 2 * 3 + 0.5");
    let inline = component(&format!("<ssd:ParameterMapping>{}</ssd:ParameterMapping>", ssm), "");
    assert_eq!(values(&ssp_of(&w.0, "inline", &inline, "", &[])), "0.0,6.5,0.25");
    let refused = |name: &str, component: String, expected: &str| {
        let (code, _, stderr) = cablesim(&["run", path(&ssp_of(&w.0, name, &component, "", &[]))], &w.0);
        assert_eq!(code, 1, "{name}");
        assert!(stderr.contains(expected), "{name}: {stderr}");
    };
    let map =
        ssm.replace(r#"<ssc:LinearTransformation factor="2" offset="0.5"/>"#, "<ssc:IntegerMappingTransformation/>");
    refused(
        "entry-map",
        component(&format!("<ssd:ParameterMapping>{map}</ssd:ParameterMapping>"), ""),
        "the MappingEntry stiffness -> k: an ssc:IntegerMappingTransformation, which cablesim does not apply",
    );
    refused(
        "prefix",
        component("", r#" prefix="m.""#),
        "a ParameterBinding with prefix=\"m.\", which cablesim does not apply",
    );
}
