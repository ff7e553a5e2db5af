//! What other tools' FMUs need of a master, reproduced with the export crate's examples: a model's request to
//! end the simulation is the run's normal end (FMI 2.0 and 3.0, co-simulation and model exchange, as fmpy and
//! the Reference FMUs' Stair_out.csv have it); model exchange calls nothing a strict FMU refuses (no
//! fmi2SetTime in event mode after initialization, as Dymola's refuse it; no array call with n = 0, which
//! OpenModelica's refuse); String outputs, which have no CSV column, are named where they are left out.

mod common;

use std::path::{Path, PathBuf};

use common::{cablesim, example_fmu, example_fmu3, scratch};

fn rows(csv: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(csv).unwrap_or_else(|e| panic!("{}: {e}", csv.display()));
    text.lines().map(|l| l.split(',').map(|c| c.trim_matches('"').to_owned()).collect()).collect()
}

#[test]
fn a_model_that_asks_to_end_ends_the_run_normally_with_the_row_at_that_time() {
    let work = scratch("stair");
    for (standard, fmu) in [("FMI 2.0", example_fmu("Stair")), ("FMI 3.0", example_fmu3("Stair"))] {
        // Co-simulation, and model exchange with either solver (BDF with no state to solve for steps between
        // the time events).
        for (interface, extra) in [
            ("CS", vec![]),
            ("ME", vec!["--model-exchange", "Stair"]),
            ("ME-BDF", vec!["--model-exchange", "Stair", "--solver", "bdf"]),
        ] {
            let csv = work.0.join(format!("{}{interface}.csv", standard.replace(' ', "")));
            let mut args = vec!["run", fmu.to_str().unwrap(), "--stop", "10", "--step", "0.2"];
            args.extend(["--csv", csv.to_str().unwrap()]);
            args.extend(extra);
            let (code, stdout, stderr) = cablesim(&args, &work.0);
            let what = format!("{standard}, {interface}: {stdout}{stderr}");
            assert_eq!(code, 0, "{what}");
            assert_eq!(stderr.matches("Stair ended the simulation at t = 9").count(), 1, "one line says who: {what}");
            assert!(!csv.with_extension("incomplete.csv").exists(), "{what}");
            let rows = rows(&csv);
            assert_eq!(rows[0], ["time", "counter"], "{what}");
            let last = rows.last().unwrap();
            let number = |r: &Vec<String>, k: usize| r[k].parse::<f64>().unwrap();
            assert_eq!((number(last, 0), number(last, 1)), (9.0, 10.0), "{what}");
            // One row per communication point up to 8.8 s, then the row at 9 s: 46 rows and the header.
            assert_eq!(rows.len(), 47, "{what}");
            let at = |t: f64| number(rows[1..].iter().find(|r| (number(r, 0) - t).abs() < 1e-9).unwrap(), 1);
            assert_eq!((at(0.0), at(0.8), at(1.0), at(8.8)), (1.0, 1.0, 2.0, 9.0), "{what}");
        }
    }
}

/// The FMI calls an example FMU logged (its `logAll` trace, which `--log` turns on), in order.
fn calls(fmu: &Path, me: &str, work: &Path) -> Vec<String> {
    let csv = work.join("trace.csv");
    let args =
        ["run", fmu.to_str().unwrap(), "--stop", "2", "--model-exchange", me, "--log", "--csv", csv.to_str().unwrap()];
    let (code, stdout, stderr) = cablesim(&args, work);
    assert_eq!(code, 0, "{stdout}{stderr}");
    stderr.lines().filter(|l| l.contains("(logAll)")).map(|l| l.rsplit(": ").next().unwrap().to_owned()).collect()
}

#[test]
fn model_exchange_calls_nothing_a_strict_fmu_refuses() {
    let work = scratch("sequence");
    for (fmu, name) in [
        (example_fmu("BouncingBall"), "BouncingBall"),
        (example_fmu3("BouncingBall"), "BouncingBall"),
        (example_fmu("Stair"), "Stair"),
        (example_fmu3("Stair"), "Stair"),
    ] {
        let calls = calls(&fmu, name, &work.0);
        let exit = calls.iter().position(|c| c.ends_with("ExitInitializationMode")).expect("initialized");
        let continuous = exit + calls[exit..].iter().position(|c| c.ends_with("EnterContinuousTimeMode")).unwrap();
        assert!(
            !calls[exit..continuous].iter().any(|c| c.ends_with("SetTime")),
            "{name}: no SetTime in event mode after initialization: {:?}",
            &calls[exit..continuous]
        );
        // Every later event: the time is set before EnterEventMode, never between it and EnterContinuousTimeMode.
        let mut in_event_mode = false;
        for c in &calls[continuous..] {
            in_event_mode = (in_event_mode || c.ends_with("EnterEventMode")) && !c.ends_with("EnterContinuousTimeMode");
            assert!(!(in_event_mode && c.ends_with("SetTime")), "{name}: SetTime in event mode");
        }
        if name == "Stair" {
            let arrays = ["ContinuousStates", "Nominals", "Derivatives", "EventIndicators"];
            let asked: Vec<&String> = calls.iter().filter(|c| arrays.iter().any(|a| c.contains(a))).collect();
            assert!(asked.is_empty(), "a model without states or indicators is asked for no array: {asked:?}");
        }
    }
}

/// A copy of an example FMU folder with its description edited and its binary under the names in `binaries`.
fn variant(source: &Path, dir: &Path, platform: &str, edit: impl Fn(&str) -> String, binaries: &[&str]) -> PathBuf {
    let folder = dir.join("binaries").join(platform);
    std::fs::create_dir_all(&folder).unwrap();
    let id = source.file_name().unwrap().to_str().unwrap();
    for name in binaries {
        std::fs::copy(
            source.join("binaries").join(platform).join(format!("{id}.so")),
            folder.join(format!("{name}.so")),
        )
        .unwrap();
    }
    let text = std::fs::read_to_string(source.join("modelDescription.xml")).unwrap();
    std::fs::write(dir.join("modelDescription.xml"), edit(&text)).unwrap();
    dir.to_path_buf()
}

/// The description without its `<CoSimulation .../>`.
fn without_co_simulation(text: &str) -> String {
    let start = text.find("<CoSimulation").unwrap();
    let end = start + text[start..].find("/>").unwrap() + 2;
    format!("{}{}", &text[..start], &text[end..])
}

#[test]
fn model_exchange_with_its_own_binary_and_model_exchange_alone_run() {
    let work = scratch("separate");
    let run = |fmu: &Path, me: bool, label: &str| {
        let csv = work.0.join(format!("{label}.csv"));
        let mut args = vec!["run", fmu.to_str().unwrap(), "--stop", "1", "--name", "spring"];
        args.extend(["--csv", csv.to_str().unwrap()]);
        if me {
            args.extend(["--model-exchange", "spring"]);
        }
        let (code, stdout, stderr) = cablesim(&args, &work.0);
        (code, std::fs::read_to_string(&csv).unwrap_or_default(), format!("{stdout}{stderr}"))
    };
    for (standard, source, platform) in
        [("fmi2", example_fmu("MassSpring"), "linux64"), ("fmi3", example_fmu3("MassSpring"), "x86_64-linux")]
    {
        let own_id = |t: &str| {
            t.replace(
                "<ModelExchange modelIdentifier=\"MassSpring\"",
                "<ModelExchange modelIdentifier=\"MassSpringME\"",
            )
        };
        let separate = variant(
            &source,
            &work.0.join(format!("{standard}-separate")),
            platform,
            own_id,
            &["MassSpring", "MassSpringME"],
        );
        let me_only = variant(
            &source,
            &work.0.join(format!("{standard}-me-only")),
            platform,
            |t| without_co_simulation(&own_id(t)),
            &["MassSpringME"],
        );
        let (_, reference_cs, _) = run(&source, false, &format!("{standard}-reference-cs"));
        let (_, reference_me, _) = run(&source, true, &format!("{standard}-reference-me"));
        assert!(reference_cs.lines().count() > 100 && reference_me.lines().count() > 100, "{standard}");
        let (code, cs, out) = run(&separate, false, &format!("{standard}-separate-cs"));
        assert_eq!((code, cs == reference_cs), (0, true), "{standard}, separate binaries, CS: {out}");
        let (code, me, out) = run(&separate, true, &format!("{standard}-separate-me"));
        assert_eq!(
            (code, me == reference_me),
            (0, true),
            "{standard}, separate binaries, ME from MassSpringME.so: {out}"
        );
        let (code, alone, out) = run(&me_only, false, &format!("{standard}-me-only"));
        assert_eq!((code, alone == reference_me), (0, true), "{standard}, ME alone runs as ME unasked: {out}");
        // The ME binary missing: CS still runs, ME says what is missing.
        std::fs::remove_file(separate.join("binaries").join(platform).join("MassSpringME.so")).unwrap();
        assert_eq!(run(&separate, false, &format!("{standard}-cs-left")).0, 0, "{standard}");
        let (code, _, out) = run(&separate, true, &format!("{standard}-me-missing"));
        assert!(
            code != 0 && out.contains("cannot run as model exchange: it ships no binary of it for this platform"),
            "{standard}: {out}"
        );
        std::fs::remove_file(me_only.join("binaries").join(platform).join("MassSpringME.so")).unwrap();
        let (code, _, out) = run(&me_only, false, &format!("{standard}-nothing"));
        let missing = format!("no binary for this platform: binaries/{platform}/MassSpringME.so is missing");
        assert!(code != 0 && out.contains(&missing), "{standard}: {out}");
    }
}

#[test]
fn a_model_exchange_input_from_a_file_is_interpolated_inside_the_step_so_the_output_step_does_not_matter() {
    let work = scratch("me-input");
    // The force ramps from 0 to -20 N over the first second, then holds.
    std::fs::write(work.0.join("F.csv"), "time,F\n0,0\n1,-20\n2,-20\n").unwrap();
    let fmu = example_fmu("MassSpring");
    let x_at_2 = |step: &str| {
        let csv = work.0.join(format!("r{step}.csv"));
        let args = ["run", fmu.to_str().unwrap(), "--model-exchange", "MassSpring", "--input", "F.csv", "--stop", "2"];
        let more = ["--step", step, "--tolerance", "1e-10", "--outputs", "x", "--csv", csv.to_str().unwrap()];
        let (code, stdout, stderr) = cablesim(&[&args[..], &more[..]].concat(), &work.0);
        assert_eq!(code, 0, "{stdout}{stderr}");
        let last = rows(&csv).pop().unwrap();
        assert_eq!(last[0].parse::<f64>().unwrap(), 2.0);
        last[1].parse::<f64>().unwrap()
    };
    let (coarse, fine) = (x_at_2("0.5"), x_at_2("0.001"));
    // Held over each 0.5 s step the force would lag the ramp by up to 5 N: x(2) would differ by about 1 m.
    assert!((coarse - fine).abs() < 1e-7, "x(2) = {coarse} at a 0.5 s output step, {fine} at 1 ms");
}

#[test]
fn every_variable_of_an_fmi3_fmu_records_time_once() {
    let work = scratch("star");
    let fmu = example_fmu3("MassSpring");
    let csv = work.0.join("all.csv");
    let args = ["run", fmu.to_str().unwrap(), "--outputs", "*", "--stop", "0.02", "--csv", csv.to_str().unwrap()];
    let (code, stdout, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let header = rows(&csv).remove(0);
    assert_eq!(header.iter().filter(|c| *c == "time").count(), 1, "{header:?}");
    assert_eq!(header.len(), 11, "time and the 10 other variables: {header:?}");
}

/// A discrete input of a model-exchange FMU is set in event mode: an input file's Integer column that changes at
/// 2.5 s is an event there, where the strict FMU takes it (the export crate refuses fmi2SetInteger in
/// continuous-time mode, as the Reference FMUs do), and an unchanged value is not set again. Co-simulation and
/// model exchange agree, FMI 2.0 and 3.0.
#[test]
fn a_discrete_input_of_model_exchange_is_set_in_event_mode_where_it_changes() {
    let work = scratch("discrete-input");
    std::fs::write(work.0.join("offset.csv"), "time,offset\n0,0\n2.5,100\n").unwrap();
    for fmu in [example_fmu("Stair"), example_fmu3("Stair")] {
        for extra in [vec![], vec!["--model-exchange", "Stair"], vec!["--model-exchange", "Stair", "--solver", "bdf"]] {
            let csv = work.0.join("r.csv");
            let mut args = vec!["run", fmu.to_str().unwrap(), "--input", "offset.csv", "--stop", "4", "--step", "0.5"];
            args.extend(["--log", "--csv", csv.to_str().unwrap()]);
            args.extend(&extra);
            let (code, stdout, stderr) = cablesim(&args, &work.0);
            let what = format!("{} {extra:?}: {stdout}{stderr}", fmu.display());
            assert_eq!(code, 0, "{what}");
            let counters: Vec<String> = rows(&csv)[1..].iter().map(|r| r[1].clone()).collect();
            // The row at 2.5 s is recorded before the inputs at 2.5 s are set (as fmpy does).
            assert_eq!(counters, ["1", "1", "2", "2", "3", "3", "104", "104", "105"], "{what}");
            if !extra.is_empty() {
                let sets = stderr.lines().filter(|l| l.contains("(logAll)") && l.contains("SetInt")).count();
                assert_eq!(
                    sets, 2,
                    "model exchange: set at the start and where it changed, not at every point; {what}"
                );
            }
        }
    }
}

/// An FMI 3.0 Clock output (scheduled-execution FMUs have them) has no value between its ticks to record: the
/// run says which it leaves out instead of dropping it silently, and a pattern that matches only Clocks says so.
/// The example oscillator, its FMI 3.0 description given a Clock output the run never reads.
#[test]
fn clock_outputs_left_out_of_the_csv_are_named() {
    let work = scratch("clocks");
    let dir = work.0.join("ticking");
    let with_clock = |t: &str| {
        let clock = "<Clock name=\"tick\" valueReference=\"99\" causality=\"output\" variability=\"discrete\" intervalVariability=\"triggered\"/>\n  </ModelVariables>";
        t.replace("</ModelVariables>", clock)
    };
    let fmu = variant(&example_fmu3("MassSpring"), &dir, "x86_64-linux", with_clock, &["MassSpring"]);
    let csv = work.0.join("r.csv");
    let base = ["run", fmu.to_str().unwrap(), "--stop", "0.1", "--csv", csv.to_str().unwrap()];
    let (code, _, stderr) = cablesim(&base, &work.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("not recorded (Clocks have no value between their ticks): tick"), "{stderr}");
    assert_eq!(rows(&csv)[0], ["time", "x", "v"]);
    let (code, _, stderr) = cablesim(&[&base[..], &["--outputs", "*"]].concat(), &work.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("not recorded (Clocks have no value between their ticks): tick"), "{stderr}");
    let (code, _, stderr) = cablesim(&[&base[..], &["--outputs", "x"]].concat(), &work.0);
    assert!(code == 0 && !stderr.contains("not recorded"), "asked for x alone: {stderr}");
    let (code, _, stderr) = cablesim(&[&base[..], &["--outputs", "tic*"]].concat(), &work.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("the pattern tic* matches only Clocks of ticking (tick)"), "{stderr}");
    let (code, _, stderr) = cablesim(&[&base[..], &["--outputs", "tick"]].concat(), &work.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("tick is a Clock, which has no value between its ticks to record"), "{stderr}");
}

/// FMI 3.0's 64-bit integers, as the Reference FMUs' Feedthrough has them, go through cablesim exactly: from
/// `--set`, an input file and a connection to the CSV, at both ends of Int64 and at UInt64's largest (the
/// example adds `base` = 2^53 + 1, which no f64 holds). A value beyond the type is refused naming the variable;
/// the FMU's own error (a sum beyond UInt64) ends the run with its reason; FMI 2.0, which has no 64-bit integer,
/// refuses the model at instantiation with the reason.
#[test]
fn sixty_four_bit_integers_go_through_exactly() {
    let work = scratch("wide");
    let fmu = example_fmu3("WideIntegers");
    let fmu = fmu.to_str().unwrap();
    let largest = (u64::MAX - fmi_export::example::WideIntegers::BASE).to_string();
    let last_row = |csv: &str| {
        let mut table = rows(&work.0.join(csv));
        let (header, last) = (table.remove(0), table.pop().unwrap());
        move |name: &str| last[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"))].clone()
    };

    let set = ["--set", &format!("u64_in={largest}"), "--set", "i64_in=-9223372036854775808"];
    let mut args = vec!["run", fmu, "--outputs", "*", "--stop", "0.3", "--csv", "set.csv"];
    args.extend(set);
    let (code, stdout, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let value = last_row("set.csv");
    assert_eq!(value("base"), "9007199254740993");
    assert_eq!(value("u64_out"), "18446744073709551615");
    assert_eq!(value("i64_out"), "-9223372036854775808");

    std::fs::write(
        work.0.join("in.csv"),
        format!("time,u64_in,i64_in\n0,1,9223372036854775807\n0.2,{largest},-9223372036854775807\n"),
    )
    .unwrap();
    let args = ["run", fmu, "--input", "in.csv", "--outputs", "*_out", "--stop", "0.3", "--csv", "in_out.csv"];
    let (code, stdout, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let table = rows(&work.0.join("in_out.csv"));
    assert_eq!(table[0], ["time", "u64_out", "i64_out"]);
    assert_eq!(table[1][1..], ["9007199254740994", "9223372036854775807"], "t = 0");
    assert_eq!(table[4][1..], ["18446744073709551615", "-9223372036854775807"], "t = 0.3");

    // One instance's UInt64 output into another's input, with the second's base set to 0 as a parameter.
    let (a, b) = (work.0.join("a.fmu"), work.0.join("b.fmu"));
    common::zip_folder(Path::new(fmu), &a);
    common::zip_folder(Path::new(fmu), &b);
    let args = [
        "run",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--connect",
        "a.u64_out=b.u64_in",
        "--connect",
        "a.i64_out=b.i64_in",
        "--set",
        &format!("a.u64_in={largest}"),
        "--set",
        "b.base=0",
        "--set",
        "a.i64_in=-9223372036854775808",
        "--outputs",
        "b.*_out",
        "--stop",
        "0.2",
        "--csv",
        "connected.csv",
    ];
    let (code, stdout, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let value = last_row("connected.csv");
    assert_eq!(value("b.u64_out"), "18446744073709551615");
    assert_eq!(value("b.i64_out"), "-9223372036854775808");

    let (code, _, stderr) = cablesim(&["run", fmu, "--set", "u64_in=18446744073709551616"], &work.0);
    assert_eq!(code, 1);
    assert!(
        stderr.contains(
            "u64_in is a UInt64 (a whole number from 0 to 18446744073709551615): cannot use \"18446744073709551616\""
        ),
        "{stderr}"
    );
    let (code, _, stderr) = cablesim(&["run", fmu, "--set", "i64_in=-9223372036854775809"], &work.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("i64_in is an Int64 (a whole number from -9223372036854775808"), "{stderr}");
    let over = (u64::MAX - fmi_export::example::WideIntegers::BASE + 1).to_string();
    let (code, _, stderr) = cablesim(&["run", fmu, "--set", &format!("u64_in={over}"), "--csv", "over.csv"], &work.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("exceeds UInt64's 18446744073709551615"), "the FMU's reason: {stderr}");

    // The same binary described as FMI 2.0: its fmi2Instantiate refuses, saying why.
    let fmi2 = variant(
        Path::new(fmu),
        &work.0.join("fmi2"),
        "x86_64-linux",
        |_| {
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WideIntegers" guid="{x}">
  <CoSimulation modelIdentifier="WideIntegers"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"#
            .into()
        },
        &["WideIntegers"],
    );
    std::fs::rename(fmi2.join("binaries/x86_64-linux"), fmi2.join("binaries/linux64")).unwrap();
    let (code, _, stderr) = cablesim(&["run", fmi2.to_str().unwrap()], &work.0);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("base is of type UInt64, which FMI 2.0 does not have: WideIntegers is an FMI 3.0 FMU only"),
        "{stderr}"
    );
}

/// A hand-written FMU (`tests/lacking/integrator.c`, compiled here with the system's C compiler) that exports only
/// what it supports, as OMSimulator's test FMUs and other hand-written ones do: no FMU-state functions, no
/// directional derivatives, no input or output derivatives, no asynchronous steps, no status queries. cablesim
/// runs it (fmpy refuses it at load: `undefined symbol: fmi2DeSerializeFMUstate`); a description that declares
/// directional derivatives it does not export is refused, naming the function.
#[test]
fn an_fmu_that_exports_only_what_it_supports_runs() {
    let work = scratch("lacking");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/lacking");
    let fmu = work.0.join("Integrator");
    std::fs::create_dir_all(fmu.join("binaries/linux64")).unwrap();
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = std::process::Command::new(&compiler)
        .args(["-shared", "-fPIC", "-O1", "-o"])
        .arg(fmu.join("binaries/linux64/integrator.so"))
        .arg(source.join("integrator.c"))
        .status()
        .unwrap_or_else(|e| panic!("{compiler}: {e}"));
    assert!(built.success(), "compiling integrator.c");
    let description = std::fs::read_to_string(source.join("modelDescription.xml")).unwrap();
    std::fs::write(fmu.join("modelDescription.xml"), &description).unwrap();
    let f = fmu.to_str().unwrap();
    let args = ["run", f, "--set", "u=2", "--set", "k=3", "--stop", "1", "--step", "0.125", "--csv", "r.csv"];
    let (code, stdout, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let table = rows(&work.0.join("r.csv"));
    assert_eq!(table[0], ["time", "y"]);
    assert_eq!(table.last().unwrap(), &["1.0", "6.0"], "y = k u t, stepped exactly");

    std::fs::write(
        fmu.join("modelDescription.xml"),
        description.replace(
            "canHandleVariableCommunicationStepSize",
            "providesDirectionalDerivative=\"true\" canHandleVariableCommunicationStepSize",
        ),
    )
    .unwrap();
    let (code, _, stderr) = cablesim(&["run", f], &work.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("binaries/linux64/integrator.so does not export fmi2GetDirectionalDerivative"), "{stderr}");
}
