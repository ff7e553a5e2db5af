//! cablesim on the robot's FMUs: the paper's spec reproduces the paper under both schedules, and the faults
//! only these FMUs can produce (a controller whose integral overflows mid-run, a plant too stiff for its
//! solver step, a Boolean output wired to a Real input, the drives system's rates) give clear errors. Needs
//! `cargo xtask fmu` first (the test command runs it).

use cablerobot_integration_tests::{cablesim, fmu_dir, metric, paper_plan, paper_run};
use cablesim::sinks::Results;
use cablesim::ssp::SspSystem;
use cablesim::system::{ComponentSpec, ConnectionSpec, Schedule, System, SystemSpec};
use fmi_import::fmu::TempDir;

#[test]
fn the_paper_spec_reproduces_the_paper_with_both_schedules() {
    for schedule in [Schedule::GaussSeidel, Schedule::Jacobi] {
        let plan = paper_plan(schedule);
        let (_, rigid) = paper_run(&plan, "rigid");
        assert!(metric(&rigid, "diverged_at").is_some_and(|t| t < 10.0), "{schedule:?}: {rigid:?}");
        assert!(metric(&rigid, "left_workspace_at").is_some(), "{schedule:?}: the run ended when the platform left");
        let (r, composite) = paper_run(&plan, "composite");
        assert_eq!(metric(&composite, "diverged_at"), None, "{schedule:?}");
        assert_eq!(*r.times.last().unwrap(), 20.0, "{schedule:?}: the composite run reaches the stop time");
        // The paper spec's own bounds, which the composite run meets.
        let max = |n| metric(&composite, n).unwrap();
        assert!(max("max_e_x") <= 2e-3 && max("max_e_y") <= 5e-3 && max("max_e_phi") <= 5e-3, "{composite:?}");
        assert!(max("min_tension") > 1.0, "{composite:?}");
    }
}

fn pair(connections: Vec<ConnectionSpec>) -> SystemSpec {
    let dir = fmu_dir();
    SystemSpec {
        components: vec![
            ComponentSpec::new("plant", &dir.join("CableRobotPlant.fmu")),
            ComponentSpec::new("controller", &dir.join("CableRobotController.fmu")),
        ],
        connections,
        stop: 0.1,
        step: 1e-3,
        ..SystemSpec::default()
    }
}

#[test]
fn a_boolean_output_to_a_real_input_is_refused() {
    let c = ConnectionSpec::new(("controller", "tensions_feasible"), ("plant", "u[1]"), "the test");
    let err = System::new(pair(vec![c])).map(|_| ()).unwrap_err().to_string();
    assert!(err.contains("types differ (Boolean to Real)"), "{err}");
}

#[test]
fn an_fmu_error_mid_run_stops_with_its_log_and_keeps_the_rows_as_incomplete() {
    let controller = fmu_dir().join("CableRobotController.fmu");
    // The integral term overflows sooner the larger KI: the controller refuses to output a non-finite torque, at
    // a step that differs from run to run.
    let mut ends = vec![];
    for ki in ["1e308", "1e307", "1e306"] {
        let work = TempDir::new("midrun").unwrap();
        let csv = work.0.join("r.csv");
        let ki = format!("KI={ki}");
        let args = [
            "run",
            controller.to_str().unwrap(),
            "--set",
            &ki,
            "--set",
            "y=-1",
            "--stop",
            "20",
            "--csv",
            csv.to_str().unwrap(),
        ];
        let (code, _, stderr) = cablesim(&args, &work.0);
        assert_eq!(code, 1, "{stderr}");
        assert!(
            stderr.contains("returned Error")
                && stderr.contains("commanded torque u")
                && stderr.contains("the FMU's log"),
            "{stderr}"
        );
        assert_eq!(stderr.matches("commanded torque u").count(), 1, "the FMU's reason is said once: {stderr}");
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
fn a_plant_too_stiff_for_its_step_discards_with_its_last_successful_time() {
    let mut spec = pair(vec![]);
    spec.components.truncate(1);
    for (variable, value) in [("K", "1e9"), ("solver", "1"), ("solver_step", "1e-3")] {
        spec.components[0].set(variable, value, "the test");
    }
    spec.stop = 2.0;
    let report = System::new(spec).unwrap().run(&mut Results::default(), &mut |_| {}).unwrap();
    let d = &report.discarded[0];
    assert_eq!(d.component, "plant");
    assert!(d.last_successful_time < 2.0 && !report.complete, "{d}");
    assert!(d.to_string().contains("last successful time"), "{d}");
}

#[test]
fn step_of_and_the_ssp_annotations_set_the_rates_and_a_bad_one_is_an_error_naming_the_component() {
    let w = TempDir::new("multirate").unwrap();
    let ssp = fmu_dir().join("CableRobotWithDrives.ssp");
    let s = SspSystem::open(&ssp).unwrap();
    assert_eq!(s.base_step, Some(1e-4));
    let steps: Vec<(String, Option<f64>)> = s.components.iter().map(|c| (c.name.clone(), c.step_size_hint)).collect();
    assert_eq!(steps, [("controller".into(), Some(1e-3)), ("drives".into(), Some(1e-4)), ("plant".into(), Some(1e-4))]);
    let ssp = ssp.to_str().unwrap();
    let (code, _, stderr) =
        cablesim(&["run", ssp, "--stop", "0.01", "--step-of", "controller=0.00125", "--csv", "r.csv"], &w.0);
    assert!(code == 1 && stderr.contains("component controller: its step 0.00125 s is not a multiple of the base step 0.0001 s; the nearest valid step is 0.0013 s"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", ssp, "--stop", "0.01", "--step-of", "motor=0.001"], &w.0);
    assert!(code == 1 && stderr.contains("--step-of motor=0.001: no component is named motor"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", ssp, "--stop", "0.01", "--step", "3e-4", "--csv", "r.csv"], &w.0);
    assert!(
        code == 1
            && stderr.contains("component controller: its step 0.001 s is not a multiple of the base step 0.0003 s"),
        "{stderr}"
    );
    assert!(!w.0.join("r.csv").exists() && !w.0.join("r.csv.partial").exists());
    let args = [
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
    ];
    let (code, stdout, stderr) = cablesim(&args, &w.0);
    assert_eq!(code, 0, "{stderr}");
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

#[test]
fn the_tension_pattern_records_the_four_cables() {
    let w = TempDir::new("pattern").unwrap();
    let ssp = fmu_dir().join("CableRobot.ssp");
    let args = [
        "run",
        ssp.to_str().unwrap(),
        "--stop",
        "0.01",
        "--outputs",
        "plant.tension[*],controller.u[?]",
        "--csv",
        "r.csv",
    ];
    let (code, _, stderr) = cablesim(&args, &w.0);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(w.0.join("r.csv")).unwrap();
    let expected: Vec<String> = std::iter::once("\"time\"".to_string())
        .chain((1..=4).map(|i| format!("\"plant.tension[{i}]\"")))
        .chain((1..=4).map(|i| format!("\"controller.u[{i}]\"")))
        .collect();
    assert_eq!(text.lines().next().unwrap(), expected.join(","));
}

#[test]
fn a_value_outside_its_range_is_said_once_in_plain_numbers() {
    let w = TempDir::new("range").unwrap();
    let plant = fmu_dir().join("CableRobotPlant.fmu");
    let (code, _, stderr) = cablesim(&["run", plant.to_str().unwrap(), "--set", "solver=7", "--csv", "r.csv"], &w.0);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("--set solver=7: CableRobotPlant: fmi2SetInteger of solver returned Error"), "{stderr}");
    assert_eq!(stderr.matches("solver = 7 is outside [1, 2]").count(), 1, "{stderr}");
    assert!(!stderr.contains("Some("), "{stderr}");
    assert_eq!(std::fs::read_dir(&w.0).unwrap().count(), 0, "a run refused at its start writes nothing");
}

/// (times, x, y, phi) of a CSV cablesim wrote with `--outputs plant.x,plant.y,plant.phi`.
fn pose_csv(path: &std::path::Path) -> Vec<[f64; 4]> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| std::array::from_fn(|i| l.split(',').nth(i).unwrap().parse().unwrap())).collect()
}

fn pose_gap(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).flat_map(|(p, q)| (1..4).map(move |j| (p[j] - q[j]).abs())).fold(0.0, f64::max)
}

#[test]
fn the_continuous_time_loop_converges_and_the_sampled_loop_approaches_it_as_the_step_shrinks() {
    let work = TempDir::new("continuous-loop").unwrap();
    let ssp = fmu_dir().join("CableRobot.ssp");
    let ssp = ssp.to_str().unwrap();
    let run = |csv: &str, extra: &[&str]| {
        let mut args = vec!["run", ssp, "--outputs", "plant.x,plant.y,plant.phi", "--csv", csv];
        args.extend(extra);
        let (code, _, stderr) = cablesim(&args, &work.0);
        assert_eq!(code, 0, "{stderr}");
        pose_csv(&work.0.join(csv))
    };
    // The paper's loop as one ODE: plant and controller both model exchange, integrated by cablesim.
    let loose = run("me8.csv", &["--model-exchange", "plant,controller", "--tolerance", "1e-8"]);
    let tight = run("me10.csv", &["--model-exchange", "plant,controller", "--tolerance", "1e-10"]);
    assert_eq!(loose.len(), 20_001);
    assert!(pose_gap(&loose, &tight) < 1e-6, "{:.2e}", pose_gap(&loose, &tight));
    // The co-simulated loop samples the controller: its gap to the ODE shrinks tenfold per tenfold step.
    let gaps: Vec<f64> = [("1e-3", "1"), ("1e-4", "10"), ("1e-5", "100")]
        .iter()
        .map(|(step, every)| {
            let sampled = run(&format!("cs{step}.csv"), &["--step", step, "--output-interval", every]);
            pose_gap(&sampled, &tight)
        })
        .collect();
    for pair in gaps.windows(2) {
        assert!((7.0..14.0).contains(&(pair[0] / pair[1])), "{gaps:?}");
    }
    assert!(gaps[0] < 1e-4, "the 1 ms loop is within 1e-4 m or rad of the continuous-time one: {gaps:?}");
}

/// Every column as exact as its type: a String parameter as it is, an Integer's digits, a Boolean as 0
/// or 1, in FMI 2.0 and FMI 3.0 alike (the controller's `distribution`, `reference`, `tensions_feasible`).
#[test]
fn string_integer_and_boolean_columns_are_written_as_what_they_are() {
    for controller in [fmu_dir().join("CableRobotController.fmu"), fmu_dir().join("fmi3/CableRobotController.fmu")] {
        let w = TempDir::new("cells").unwrap();
        let args = [
            "run",
            controller.to_str().unwrap(),
            "--set",
            "distribution=centre",
            "--outputs",
            "distribution,reference,tensions_feasible",
            "--stop",
            "0.002",
            "--step",
            "0.001",
            "--csv",
            "r.csv",
        ];
        let (code, _, stderr) = cablesim(&args, &w.0);
        assert_eq!(code, 0, "{}: {stderr}", controller.display());
        let text = std::fs::read_to_string(w.0.join("r.csv")).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "\"time\",\"distribution\",\"reference\",\"tensions_feasible\"");
        assert_eq!(lines.len(), 4, "{text}");
        for (line, time) in lines[1..].iter().zip(["0.0", "0.001", "0.002"]) {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells[..2], [time, "centre"], "{}: {text}", controller.display());
            assert!(cells[2].parse::<i32>().is_ok(), "an Integer's digits: {line}");
            assert!(["0", "1"].contains(&cells[3]), "a Boolean as 0 or 1: {line}");
        }
    }
}

/// The figures behind the README's t_max (100 N) in the paper scenario table, measured on the composite run
/// (20 s at 1 ms): the cables' tensions stay within 7.19 and 54.65 N, but the rigid law's command t_r + lambda n
/// reaches 257 N (cable 4 at 0.80 s) in the start-up transient and is above t_max for 10.3 % of the run (until
/// 3.632 s; 84 N at most after 5 s), which `tensions_feasible` reports; the torque asked at t = 0 is 6.56 N m,
/// 1.9 r t_max (at most 3.42 N m after 1 s).
#[test]
fn the_composite_runs_tensions_and_commands_are_the_readmes_t_max_figures() {
    let w = TempDir::new("tmax").unwrap();
    let ssp = fmu_dir().join("CableRobot.ssp");
    let outputs = "plant.tension[*],controller.tension_cmd[*],controller.tensions_feasible,controller.u[*]";
    let args = ["run", ssp.to_str().unwrap(), "--stop", "20", "--step", "1e-3", "--outputs", outputs, "--csv", "r.csv"];
    let (code, _, stderr) = cablesim(&args, &w.0);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(w.0.join("r.csv")).unwrap();
    let rows: Vec<Vec<f64>> =
        text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let largest = |columns: std::ops::Range<usize>, after: f64| {
        let mut best = (f64::NEG_INFINITY, 0, 0.0);
        for r in rows.iter().filter(|r| r[0] > after) {
            for c in columns.clone() {
                if r[c].abs() > best.0 {
                    best = (r[c].abs(), c - columns.start + 1, r[0]);
                }
            }
        }
        best
    };
    let smallest_tension = rows.iter().flat_map(|r| r[1..5].to_vec()).fold(f64::INFINITY, f64::min);
    let (tension, _, _) = largest(1..5, -1.0);
    assert!((smallest_tension - 7.19).abs() < 0.005 && (tension - 54.65).abs() < 0.005, "{smallest_tension} {tension}");
    let (command, cable, at) = largest(5..9, -1.0);
    assert!((command - 257.46).abs() < 0.01 && cable == 4 && (at - 0.801).abs() < 1e-9, "{command} {cable} {at}");
    assert!((largest(5..9, 5.0).0 - 84.18).abs() < 0.01);
    let infeasible: Vec<f64> = rows.iter().filter(|r| r[9] == 0.0).map(|r| r[0]).collect();
    let fraction = infeasible.len() as f64 / rows.len() as f64;
    assert!((fraction - 0.103).abs() < 5e-4 && infeasible.last() == Some(&3.632), "{fraction} {:?}", infeasible.last());
    // Infeasible exactly where some command is above t_max (the commands never fall below t_min here).
    assert!(rows.iter().all(|r| (r[9] == 0.0) == r[5..9].iter().any(|&t| t > 100.0)));
    let (torque, _, at) = largest(10..14, -1.0);
    assert!((torque - 6.56).abs() < 0.005 && at == 0.0, "{torque} at {at}");
    assert!((largest(10..14, 1.0).0 - 3.42).abs() < 0.005);
}
