//! cablesim integrating model-exchange FMUs itself, on the export crate's examples, against closed forms: the
//! damped oscillator alone, the bouncing ball's events, two coupled oscillators as one ODE (the sampled
//! co-simulation of the same pair approaches it at first order as the step shrinks), a system mixing ME and CS,
//! and the errors a user meets.

mod common;

use cablesim::continuous::Solver;
use cablesim::sinks::Results;
use cablesim::system::{ComponentSpec, ConnectionSpec, Outputs, System, SystemSpec};
use common::{cablesim, example_fmu, scratch};
use fmi_import::instance::Interface;

fn component(name: &str, id: &str, interface: Interface) -> ComponentSpec {
    ComponentSpec { interface, ..ComponentSpec::new(name, &example_fmu(id)) }
}

fn run(spec: SystemSpec) -> (Results, System) {
    let mut results = Results::default();
    let mut system = System::new(spec).unwrap();
    system.run(&mut results, &mut |_| {}).unwrap();
    (results, system)
}

/// x(t) of the example's free oscillation (m = 1, k = 4, c = 0.5, x0 = 1, v0 = 0).
fn free_oscillation(t: f64) -> f64 {
    let (w, zeta) = (2.0f64, 0.5 / (2.0 * 2.0));
    let wd = w * (1.0f64 - zeta * zeta).sqrt();
    (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin())
}

#[test]
fn the_oscillator_as_model_exchange_is_the_closed_form_at_every_tolerance_with_either_solver() {
    for (solver, tolerance, bound) in [
        (Solver::DormandPrince, 1e-6, 1e-5),
        (Solver::DormandPrince, 1e-8, 1e-7),
        (Solver::DormandPrince, 1e-10, 1e-9),
        (Solver::Bdf, 1e-6, 1e-5),
        (Solver::Bdf, 1e-8, 1e-7),
        (Solver::Bdf, 1e-10, 1e-9),
    ] {
        let spec = SystemSpec {
            components: vec![component("spring", "MassSpring", Interface::ModelExchange)],
            stop: 10.0,
            step: 1e-2,
            tolerance: Some(tolerance),
            solver,
            ..SystemSpec::default()
        };
        let (r, system) = run(spec);
        let x = r.column("x").unwrap();
        let worst = r.times.iter().zip(x).map(|(&t, &x)| (x - free_oscillation(t)).abs()).fold(0.0, f64::max);
        assert!(worst < bound, "{solver:?}, tolerance {tolerance}: {worst:.2e}");
        let stats = system.solver_statistics().unwrap();
        assert!(stats.accepted_steps >= 1000, "at least one step per communication step: {stats:?}");
        assert_eq!((stats.state_events, stats.time_events), (0, 0));
    }
}

#[test]
fn the_bouncing_balls_bounces_are_located_as_the_closed_form_says_by_either_solver() {
    for solver in [Solver::DormandPrince, Solver::Bdf] {
        bounces_located_by(solver);
    }
}

fn bounces_located_by(solver: Solver) {
    let spec = SystemSpec {
        components: vec![component("ball", "BouncingBall", Interface::ModelExchange)],
        stop: 3.0,
        step: 1e-2,
        tolerance: Some(1e-10),
        solver,
        ..SystemSpec::default()
    };
    let (r, system) = run(spec);
    // Drop from 1 m, g = 9.81, e = 0.7: parabolas between bounces at t_1 = sqrt(2 / g), t_k+1 = t_k + 2 v_k / g.
    let g = 9.81;
    let mut bounces = vec![(2.0f64 / g).sqrt()];
    let mut speeds = vec![0.7 * g * bounces[0]];
    while bounces.len() < 6 {
        let (t, v) = (*bounces.last().unwrap(), *speeds.last().unwrap());
        bounces.push(t + 2.0 * v / g);
        speeds.push(0.7 * v);
    }
    let exact = |t: f64| {
        let k = bounces.iter().filter(|&&b| b <= t).count();
        if k == 0 {
            1.0 - 0.5 * g * t * t
        } else {
            let s = t - bounces[k - 1];
            speeds[k - 1] * s - 0.5 * g * s * s
        }
    };
    let h = r.column("h").unwrap();
    for (&t, &h) in r.times.iter().zip(h).filter(|(&t, _)| t < bounces[5] - 1e-3) {
        assert!((h - exact(t)).abs() < 1e-8, "{solver:?}, t = {t}: {h} vs {}", exact(t));
    }
    let stats = system.solver_statistics().unwrap();
    assert!(stats.state_events >= 6, "{stats:?}");
}

/// Robertson's stiff kinetics (the export crate's example): BDF reaches Hairer and Wanner's reference solution
/// at 40 s in a few hundred steps, where the explicit solver needs fifty times as many (stability, not accuracy,
/// bounds its step: the fast mode's eigenvalue stays near -3e3), and both agree.
#[test]
fn a_stiff_model_takes_few_bdf_steps_and_reaches_the_reference_solution() {
    let robertson = |solver: Solver, stop: f64| {
        let spec = SystemSpec {
            components: vec![component("kinetics", "Robertson", Interface::ModelExchange)],
            stop,
            step: stop / 100.0,
            tolerance: Some(1e-8),
            solver,
            ..SystemSpec::default()
        };
        let (r, system) = run(spec);
        let last = |name: &str| *r.column(name).unwrap().last().unwrap();
        ([last("y1"), last("y2"), last("y3")], system.solver_statistics().unwrap())
    };
    let (y, stats) = robertson(Solver::Bdf, 40.0);
    let reference = [0.7158270687193772, 9.18553476455727e-6, 0.2841637457458586];
    for (got, want) in y.iter().zip(reference) {
        assert!((got - want).abs() <= 1e-6 * want, "{y:?} against {reference:?}");
    }
    assert!(stats.accepted_steps < 1000 && stats.jacobians >= 1, "{stats:?}");
    let (explicit, dopri) = robertson(Solver::DormandPrince, 40.0);
    for (a, b) in y.iter().zip(explicit) {
        assert!((a - b).abs() <= 1e-6 * b.abs(), "{y:?} against {explicit:?}");
    }
    assert!(dopri.accepted_steps > 50 * stats.accepted_steps, "BDF {stats:?}, Dormand-Prince {dopri:?}");
}

fn coupled(interface: [Interface; 2], step: f64, tolerance: f64) -> Results {
    let spec = SystemSpec {
        components: vec![component("a", "MassSpring", interface[0]), component("b", "MassSpring", interface[1])],
        connections: vec![ConnectionSpec::new(("a", "x"), ("b", "F"), "the test")],
        stop: 10.0,
        step,
        tolerance: Some(tolerance),
        outputs: Some(Outputs { names: vec!["a.x".into(), "b.x".into()], origin: "the test".into() }),
        output_interval: (1e-2 / step).round() as u64,
        ..SystemSpec::default()
    };
    run(spec).0
}

fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn two_coupled_oscillators_are_one_ode_and_the_sampled_pair_approaches_it_at_first_order() {
    const ME: Interface = Interface::ModelExchange;
    const CS: Interface = Interface::CoSimulation;
    let ode = coupled([ME, ME], 1e-2, 1e-10);
    let tighter = coupled([ME, ME], 1e-2, 1e-12);
    assert!(max_gap(ode.column("b.x").unwrap(), tighter.column("b.x").unwrap()) < 1e-9);
    // a drives b and has no input: it is the closed form in every run.
    for (&t, &x) in ode.times.iter().zip(ode.column("a.x").unwrap()) {
        assert!((x - free_oscillation(t)).abs() < 1e-9, "t = {t}");
    }
    // The co-simulated pair holds a.x over each step: an O(h) error that shrinks tenfold per tenfold step.
    let gaps: Vec<f64> = [1e-2, 1e-3, 1e-4]
        .iter()
        .map(|&h| {
            let sampled = coupled([CS, CS], h, 1e-10);
            assert_eq!(sampled.times.len(), ode.times.len());
            max_gap(sampled.column("b.x").unwrap(), ode.column("b.x").unwrap())
        })
        .collect();
    for pair in gaps.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((7.0..14.0).contains(&ratio), "first order: gaps {gaps:?}");
    }
    // Mixed: a integrated by cablesim, b co-simulated from a.x held over each step; as close as the CS pair.
    let mixed = coupled([ME, CS], 1e-3, 1e-10);
    assert!(max_gap(mixed.column("b.x").unwrap(), ode.column("b.x").unwrap()) < 2.0 * gaps[1], "{gaps:?}");
}

#[test]
fn the_command_line_runs_model_exchange_and_names_what_is_wrong() {
    let w = scratch("me-cli");
    let fmu = example_fmu("MassSpring");
    let fmu = fmu.to_str().unwrap();
    let (code, stdout, stderr) =
        cablesim(&["run", fmu, "--model-exchange", "MassSpring", "--tolerance", "1e-9", "--stop", "1"], &w.0);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote results.csv"), "{stdout}");
    let (code, _, stderr) = cablesim(&["run", fmu, "--model-exchange", "MassSprnig"], &w.0);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("--model-exchange MassSprnig: no component is named MassSprnig (did you mean MassSpring?)"),
        "{stderr}"
    );
    let (code, _, stderr) = cablesim(&["run", fmu, "--model-exchange", "MassSpring", "--tolerance", "2"], &w.0);
    assert_eq!(code, 1);
    assert!(stderr.contains("--tolerance 2: the tolerance must be in (0, 1)"), "{stderr}");
    let (code, _, stderr) = cablesim(
        &["run", fmu, "--model-exchange", "MassSpring", "--step", "1e-3", "--step-of", "MassSpring=2e-3"],
        &w.0,
    );
    assert_eq!(code, 1);
    assert!(stderr.contains("component MassSpring: a model-exchange component takes no step of its own"), "{stderr}");
    let (code, _, stderr) = cablesim(&["run", fmu, "--model-exchange", "MassSpring", "--solver", "bfd"], &w.0);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("invalid value 'bfd' for '--solver <SOLVER>'") && stderr.contains("bdf"), "{stderr}");
    let robertson = example_fmu("Robertson");
    let args = ["run", robertson.to_str().unwrap(), "--model-exchange", "*", "--solver", "bdf", "--csv", "r.csv"];
    let (code, stdout, stderr) = cablesim(&args, &w.0);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let last = std::fs::read_to_string(w.0.join("r.csv")).unwrap().lines().last().unwrap().to_owned();
    assert!(last.starts_with("40.0,0.71582"), "{last}");
}

/// The example oscillator's FMU folder copied into `dir`, its DefaultExperiment declaring `tolerance`.
fn oscillator_made_for(dir: &std::path::Path, tolerance: &str) -> std::path::PathBuf {
    let from = example_fmu("MassSpring");
    let to = dir.join("MassSpring");
    let binaries = to.join("binaries/linux64");
    std::fs::create_dir_all(&binaries).unwrap();
    std::fs::copy(from.join("binaries/linux64/MassSpring.so"), binaries.join("MassSpring.so")).unwrap();
    let xml = std::fs::read_to_string(from.join("modelDescription.xml")).unwrap();
    let declared = xml.replace("<DefaultExperiment ", &format!("<DefaultExperiment tolerance=\"{tolerance}\" "));
    assert_ne!(declared, xml);
    std::fs::write(to.join("modelDescription.xml"), declared).unwrap();
    to
}

#[test]
fn without_a_tolerance_the_solver_keeps_the_one_the_fmu_was_made_for() {
    let dir = scratch("me-tolerance");
    let made_for = oscillator_made_for(&dir.0, "1e-4");
    let x = |fmu: &std::path::Path, tolerance: Option<f64>| {
        let spec = SystemSpec {
            components: vec![ComponentSpec { interface: Interface::ModelExchange, ..ComponentSpec::new("s", fmu) }],
            stop: 10.0,
            // Communication points 1 s apart: the solver's steps are its tolerance's.
            step: 1.0,
            tolerance,
            ..SystemSpec::default()
        };
        let (r, system) = run(spec);
        (r.column("x").unwrap().to_vec(), system.solver_statistics().unwrap().accepted_steps)
    };
    let gap = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
    let (declared, declared_steps) = x(&made_for, None);
    let (given, given_steps) = x(&example_fmu("MassSpring"), Some(1e-4));
    assert!(gap(&declared, &given) == 0.0 && declared_steps == given_steps, "the declared 1e-4 is --tolerance 1e-4");
    let (default, default_steps) = x(&example_fmu("MassSpring"), None);
    assert!(gap(&declared, &default) > 1e-8, "an FMU that declares none gets 1e-8");
    assert!(declared_steps < default_steps, "{declared_steps} steps at 1e-4, {default_steps} at 1e-8");
    // The run's tolerance wins over the FMU's.
    let (over, over_steps) = x(&made_for, Some(1e-8));
    assert!(gap(&over, &default) == 0.0 && over_steps == default_steps);
}

/// A loop of two model-exchange members, one feeding through (Passthrough: y = u) and one not (the oscillator:
/// outputs of its states): one pass of the connections per evaluation settles it (the feedthrough member fed
/// first), where two were made before; the spring pushed by its own position (F = x, so k = 4 - 1) is the
/// closed form of a k = 3 oscillator, which a stale input would miss.
#[test]
fn one_pass_of_the_connections_settles_members_of_which_one_feeds_through() {
    let work = scratch("one-pass");
    let (spring, pass) = (example_fmu("MassSpring"), example_fmu("Passthrough"));
    let csv = work.0.join("loop.csv");
    let args = [
        "run",
        spring.to_str().unwrap(),
        pass.to_str().unwrap(),
        "--name",
        "spring",
        "--name",
        "pass",
        "--connect",
        "spring.x=pass.u",
        "--connect",
        "pass.y=spring.F",
        "--model-exchange",
        "spring,pass",
        "--tolerance",
        "1e-10",
        "--stop",
        "5",
        "--step",
        "0.01",
        "--outputs",
        "spring.x",
        "--log",
        "--csv",
        csv.to_str().unwrap(),
    ];
    let (code, _, stderr) = cablesim(&args, &work.0);
    assert_eq!(code, 0, "{}", stderr.lines().rev().take(5).collect::<Vec<_>>().join("\n"));
    let count = |what: &str| stderr.lines().filter(|l| l.starts_with("[spring]") && l.ends_with(what)).count();
    let (sets, evaluations) = (count("fmi2SetReal"), count("fmi2GetDerivatives"));
    // One SetReal of F per evaluation, and one per communication point (501).
    assert!(evaluations > 1000 && sets <= evaluations + 600, "{sets} SetReal for {evaluations} evaluations");
    let (w, zeta): (f64, f64) = (3f64.sqrt(), 0.5 / (2.0 * 3f64.sqrt()));
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let text = std::fs::read_to_string(&csv).unwrap();
    for line in text.lines().skip(1) {
        let (t, x): (f64, f64) = match line.split(',').map(|c| c.parse().unwrap()).collect::<Vec<f64>>()[..] {
            [t, x] => (t, x),
            _ => panic!("{line}"),
        };
        let exact = (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
        assert!((x - exact).abs() < 1e-8, "t = {t}: x = {x}, closed form {exact}");
    }
}

/// `event_rows` records a row just before and just after each event, at the event's time, as fmpy's
/// record_events does: the bouncing ball's bounces (the closed-form times; the speed reversed and scaled by
/// e = 0.7 between the two), the communication points' rows unchanged.
#[test]
fn event_rows_show_each_bounce_from_both_sides_and_leave_the_grid_as_it_was() {
    let spec = |event_rows| SystemSpec {
        components: vec![component("ball", "BouncingBall", Interface::ModelExchange)],
        stop: 2.0,
        step: 0.1,
        tolerance: Some(1e-10),
        event_rows,
        ..SystemSpec::default()
    };
    let (plain, _) = run(spec(false));
    let (with_events, system) = run(spec(true));
    let bounces = system.solver_statistics().unwrap().state_events as usize;
    let (t, h, v) = (&with_events.times, with_events.column("h").unwrap(), with_events.column("v").unwrap());
    assert_eq!(t.len(), plain.times.len() + 2 * bounces, "two rows per bounce");
    let pairs: Vec<usize> = (1..t.len()).filter(|&k| t[k] == t[k - 1]).collect();
    assert_eq!(pairs.len(), bounces);
    let g: f64 = 9.81;
    let mut expected = (2.0 / g).sqrt();
    let mut speed = g * expected;
    for &k in &pairs {
        assert!((t[k] - expected).abs() < 1e-7, "a bounce at {} where the closed form has {expected}", t[k]);
        assert!(h[k - 1].abs() < 1e-8 && h[k].abs() < 1e-8, "on the ground: {} {}", h[k - 1], h[k]);
        assert!((v[k - 1] + speed).abs() < 1e-6, "falling at {speed}: {}", v[k - 1]);
        assert!((v[k] + 0.7 * v[k - 1]).abs() < 1e-12, "reversed and scaled by e: {} then {}", v[k - 1], v[k]);
        speed *= 0.7;
        expected += 2.0 * speed / g;
    }
    let grid: Vec<usize> = (0..t.len()).filter(|&k| !pairs.contains(&k) && !pairs.contains(&(k + 1))).collect();
    assert_eq!(grid.iter().map(|&k| t[k]).collect::<Vec<_>>(), plain.times);
    assert_eq!(grid.iter().map(|&k| h[k]).collect::<Vec<_>>(), plain.column("h").unwrap());
}

/// An event on a communication point: its row is the one after the event, and the event adds the one before
/// (Stair's time events every second); an input event likewise (a discrete input that changes at 2.5 s). The
/// rows are fmpy's (simulate_fmu as model exchange with its record_events, checked by hand on this FMU).
#[test]
fn event_rows_on_communication_points_are_fmpys() {
    let work = scratch("event-rows");
    std::fs::write(work.0.join("offset.csv"), "time,offset\n0,0\n2.5,100\n").unwrap();
    let fmu = example_fmu("Stair");
    let args = ["run", fmu.to_str().unwrap(), "--model-exchange", "Stair", "--stop", "4", "--step", "0.5"];
    let extra = ["--event-rows", "--input", "offset.csv", "--csv", "r.csv"];
    let (code, _, stderr) = cablesim(&[&args[..], &extra].concat(), &work.0);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(work.0.join("r.csv")).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    let fmpy = [
        "0.0,1", "0.5,1", "1.0,1", "1.0,2", "1.5,2", "2.0,2", "2.0,3", "2.5,3", "2.5,103", "3.0,103", "3.0,104",
        "3.5,104", "4.0,104", "4.0,105",
    ];
    assert_eq!(rows, fmpy);
}

/// Over 10 s the ball never goes through the floor, in co-simulation and as model exchange with either solver:
/// it rests from the bounce that would leave slower than 0.1 m/s on (the closed form's 11th, at 2.499 s), as the
/// Reference FMUs' ball does (before, it fell through from 2.55 s: h(3 s) = -0.96 m CS, -1.01 m ME).
#[test]
fn the_bouncing_ball_comes_to_rest_on_the_floor_and_stays_there() {
    let g: f64 = 9.81;
    let (mut t, mut v) = ((2.0 / g).sqrt(), 0.7 * g * (2.0 / g).sqrt());
    while v >= 0.1 {
        t += 2.0 * v / g;
        v *= 0.7;
    }
    let rest = t;
    assert!((rest - 2.499).abs() < 1e-3, "{rest}");
    for (interface, solver) in [
        (Interface::CoSimulation, Solver::DormandPrince),
        (Interface::ModelExchange, Solver::DormandPrince),
        (Interface::ModelExchange, Solver::Bdf),
    ] {
        let spec = SystemSpec {
            components: vec![component("ball", "BouncingBall", interface)],
            stop: 10.0,
            step: 1e-2,
            tolerance: Some(1e-10),
            solver,
            ..SystemSpec::default()
        };
        let (r, _) = run(spec);
        let (h, v) = (r.column("h").unwrap(), r.column("v").unwrap());
        let lowest = h.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(lowest >= -1e-9, "{interface:?} {solver:?}: h went down to {lowest}");
        for (k, &time) in r.times.iter().enumerate().filter(|(_, &time)| time > rest + 1e-3) {
            assert!(h[k] == 0.0 && v[k] == 0.0, "{interface:?} {solver:?} at {time}: h = {}, v = {}", h[k], v[k]);
        }
        assert_eq!(*r.times.last().unwrap(), 10.0);
    }
}
