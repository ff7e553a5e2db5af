//! What other tools' FMUs need of a master, reproduced with the export crate's examples: a model's request to
//! end the simulation is the run's normal end (FMI 2.0 and 3.0, co-simulation and model exchange, as fmpy and
//! the Reference FMUs' Stair_out.csv have it); model exchange calls nothing a strict FMU refuses (no
//! fmi2SetTime in event mode after initialization, as Dymola's refuse it; no array call with n = 0, which
//! OpenModelica's refuse).

mod common;

use std::path::Path;

use common::{cablesim, example_fmu, example_fmu3, scratch};

fn rows(csv: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(csv).unwrap_or_else(|e| panic!("{}: {e}", csv.display()));
    text.lines().map(|l| l.split(',').map(|c| c.trim_matches('"').to_owned()).collect()).collect()
}

#[test]
fn a_model_that_asks_to_end_ends_the_run_normally_with_the_row_at_that_time() {
    let work = scratch("stair");
    for (standard, fmu) in [("FMI 2.0", example_fmu("Stair")), ("FMI 3.0", example_fmu3("Stair"))] {
        for me in [false, true] {
            let csv = work.0.join(format!("{}{}.csv", standard.replace(' ', ""), if me { "me" } else { "cs" }));
            let mut args = vec!["run", fmu.to_str().unwrap(), "--stop", "10", "--step", "0.2"];
            args.extend(["--csv", csv.to_str().unwrap()]);
            if me {
                args.extend(["--model-exchange", "Stair"]);
            }
            let (code, stdout, stderr) = cablesim(&args, &work.0);
            let what = format!("{standard}, {}: {stdout}{stderr}", if me { "ME" } else { "CS" });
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
