//! `cablesim linearize` against independent facts: the export crate's mass-spring FMUs against the closed form
//! of a damped oscillator and of two coupled ones (FMI 2.0 and 3.0); an algebraic loop refused by name; and the
//! paper loop's linear model against its own nonlinear simulation, continuous and sampled: a small perturbation
//! of an equilibrium evolves as the linear model says, the error shrinking with the perturbation (first order).

use std::path::PathBuf;

use cablerobot_integration_tests::fmu_dir;
use cablesim::linear::{linearize, Linearization, LinearizeOptions};
use cablesim::run::RunOptions;
use cablesim::sinks::Results;
use cablesim::system::Schedule;
use nalgebra::{Complex, DMatrix, DVector};

fn example(fmi: &str, name: &str) -> PathBuf {
    match fmi {
        "2" => fmu_dir().join("examples").join(name),
        _ => fmu_dir().join("fmi3").join("examples").join(name),
    }
}

fn linearized(run: &RunOptions, options: &LinearizeOptions) -> Linearization {
    linearize(run, options, &mut |_| {}).unwrap()
}

/// The eigenvalues, conjugates included, sorted by imaginary then real part.
fn eigenvalues(l: &Linearization) -> Vec<Complex<f64>> {
    let mut all: Vec<Complex<f64>> =
        l.modes.iter().flat_map(|m| std::iter::once(m.eigenvalue).chain(m.pair.then(|| m.eigenvalue.conj()))).collect();
    all.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    all
}

/// The roots of s^2 + (c/m) s + k/m, for each k.
fn oscillator_roots(m: f64, c: f64, ks: &[f64]) -> Vec<Complex<f64>> {
    let mut roots = vec![];
    for &k in ks {
        let (re, im) = (-c / (2.0 * m), (k / m - (c / (2.0 * m)).powi(2)).sqrt());
        roots.extend([Complex::new(re, im), Complex::new(re, -im)]);
    }
    roots.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    roots
}

fn assert_close(found: &[Complex<f64>], expected: &[Complex<f64>], tolerance: f64) {
    assert_eq!(found.len(), expected.len(), "{found:?} against {expected:?}");
    for (f, e) in found.iter().zip(expected) {
        assert!((f - e).norm() <= tolerance * e.norm(), "{f} against {e} (all: {found:?})");
    }
}

#[test]
fn a_damped_oscillator_and_two_coupled_ones_have_their_closed_form_eigenvalues_in_fmi2_and_fmi3() {
    // MassSpring: m = 1, k = 4, c = 0.5. Two of them, each pushed by the other's position (F_a = x_b, F_b = x_a):
    // the modes x_a = x_b and x_a = -x_b, of stiffness k - 1 and k + 1.
    for fmi in ["2", "3"] {
        let one = RunOptions::new(vec![example(fmi, "MassSpring.fmu")]);
        let options = LinearizeOptions { inputs: vec!["F".into()], outputs: vec!["x".into()], ..Default::default() };
        let l = linearized(&one, &options);
        assert_close(&eigenvalues(&l), &oscillator_roots(1.0, 0.5, &[4.0]), 1e-9);
        // B and C: F enters v' as 1/m; x is the first state. D = 0.
        assert!((l.model.b[(1, 0)] - 1.0).abs() < 1e-9 && l.model.b[(0, 0)].abs() < 1e-9, "{}", l.model.b);
        assert!((&l.model.c - DMatrix::from_row_slice(1, 2, &[1.0, 0.0])).amax() < 1e-9, "{}", l.model.c);
        assert_eq!(l.model.d, DMatrix::zeros(1, 1));
        assert!(l.verdict.stable && (l.verdict.margin - 0.25).abs() < 1e-9);

        let mut two = RunOptions::new(vec![example(fmi, "MassSpring.fmu"), example(fmi, "MassSpring.fmu")]);
        two.names = vec!["a".into(), "b".into()];
        two.connections = vec!["a.x=b.F".into(), "b.x=a.F".into()];
        // Stiffer springs, and moved off the rest: the matrices do not depend on where.
        two.values = vec!["a.k=9".into(), "b.k=9".into(), "a.x0=0.3".into()];
        let l = linearized(&two, &LinearizeOptions { at: Some(0.7), ..Default::default() });
        assert_eq!(l.states, ["a.x", "a.v", "b.x", "b.v"]);
        assert_close(&eigenvalues(&l), &oscillator_roots(1.0, 0.5, &[8.0, 10.0]), 1e-9);
        assert_eq!(l.at, 0.7);
    }
}

#[test]
fn an_algebraic_loop_is_refused_naming_its_connections_and_bad_names_name_the_option() {
    let pass = example("2", "Passthrough.fmu");
    let mut run = RunOptions::new(vec![pass.clone(), pass]);
    run.names = vec!["p".into(), "q".into()];
    run.connections = vec!["p.y=q.u".into(), "q.y=p.u".into()];
    let err = linearize(&run, &LinearizeOptions::default(), &mut |_| {}).unwrap_err().to_string();
    assert!(err.contains("algebraic loop") && err.contains("p.y") && err.contains("q.y"), "{err}");

    let mut open = RunOptions::new(vec![example("2", "MassSpring.fmu"), example("2", "Passthrough.fmu")]);
    open.names = vec!["m".into(), "p".into()];
    open.connections = vec!["m.x=p.u".into(), "p.y=m.F".into()];
    let fed = LinearizeOptions { inputs: vec!["m.F".into()], ..Default::default() };
    let err = linearize(&open, &fed, &mut |_| {}).unwrap_err().to_string();
    assert!(err.starts_with("--inputs m.F") && err.contains("fed by the connection"), "{err}");
    let not_output = LinearizeOptions { outputs: vec!["m.k".into()], ..Default::default() };
    let err = linearize(&open, &not_output, &mut |_| {}).unwrap_err().to_string();
    assert!(err.contains("--outputs m.k") && err.contains("not a Real output"), "{err}");
    let err = linearize(&open, &LinearizeOptions { sampled: vec!["pp".into()], ..Default::default() }, &mut |_| {})
        .unwrap_err()
        .to_string();
    assert!(err.contains("--sampled pp") && err.contains("did you mean p"), "{err}");
    let before = LinearizeOptions { at: Some(-1.0), ..Default::default() };
    let err = linearize(&open, &before, &mut |_| {}).unwrap_err().to_string();
    assert!(err.starts_with("--at -1: the operating point must be at or after the start"), "{err}");
    // Through a feedthrough with no loop: the spring closed by y = u, x'' = x - k x - c v.
    let l = linearized(&open, &LinearizeOptions::default());
    assert_close(&eigenvalues(&l), &oscillator_roots(1.0, 0.5, &[3.0]), 1e-9);
}

/// The paper loop at an exact equilibrium: no gravity, the controller holding a pose off the centre (its
/// external reference) where the plant starts at rest, the plant's pretension the controller's smallest tension,
/// so that the commanded tensions are the plant's; `dx0` moves the plant's start off it. Off the centre, because
/// at the symmetric home pose every cable's share of the internal force is the same: the min-lift rule's
/// largest-of-four has a kink there, where no linear model holds on both sides. The smallest tension is 20 N
/// (2 cm of stretch at K = 1000 N/m), so that no cable goes slack within the perturbations.
fn paper_at_rest(dx0: f64) -> RunOptions {
    let mut run = RunOptions::new(vec![fmu_dir().join("CableRobot.ssp")]);
    run.values = vec![
        "plant.g=0".into(),
        "controller.reference=2".into(),
        "controller.xd=0.1".into(),
        "controller.yd=0.05".into(),
        "plant.y0=0.05".into(),
        "plant.pretension=20".into(),
        "controller.tmin=20".into(),
        format!("plant.x0={}", 0.1 + dx0),
    ];
    run.tolerance = Some(1e-12);
    run
}

/// Relative error of the linear prediction of the perturbation against the nonlinear one.
fn relative_error(nonlinear: &DVector<f64>, linear: &DVector<f64>) -> f64 {
    (nonlinear - linear).norm() / linear.norm()
}

#[test]
fn a_small_perturbation_of_the_paper_loop_evolves_as_its_continuous_linear_model_says() {
    let nominal = linearized(&paper_at_rest(0.0), &LinearizeOptions::default());
    let at_rest = DVector::from_vec(nominal.operating_point.clone());
    let later = linearized(&paper_at_rest(0.0), &LinearizeOptions { at: Some(0.5), ..Default::default() });
    assert!((DVector::from_vec(later.operating_point) - &at_rest).amax() < 1e-12, "the nominal is not at rest");
    let mut errors = vec![];
    for epsilon in [1e-4, 1e-5] {
        let start =
            DVector::from_vec(linearized(&paper_at_rest(epsilon), &LinearizeOptions::default()).operating_point);
        let delta0 = &start - &at_rest;
        let mut worst: f64 = 0.0;
        for t in [0.1, 0.5] {
            let run = linearized(&paper_at_rest(epsilon), &LinearizeOptions { at: Some(t), ..Default::default() });
            let nonlinear = DVector::from_vec(run.operating_point) - &at_rest;
            let linear = (&nominal.model.a * t).exp() * &delta0;
            worst = worst.max(relative_error(&nonlinear, &linear));
        }
        errors.push(worst);
    }
    // First order: a perturbation ten times smaller, an error about ten times smaller.
    assert!(errors[0] < 1e-3, "{errors:?}");
    assert!(errors[1] < errors[0] / 5.0, "the error does not shrink with the perturbation: {errors:?}");
}

#[test]
fn a_small_perturbation_of_the_sampled_paper_loop_evolves_as_its_discrete_linear_model_says() {
    // The controller as co-simulation at 1 ms, the plant as model exchange, exchanged as the sampled loop is
    // (Jacobi: every input at kH from the outputs at kH).
    let sampled = LinearizeOptions { sampled: vec!["controller".into()], ..Default::default() };
    let nominal = linearized(&paper_at_rest(0.0), &sampled);
    assert_eq!(nominal.model.period, Some(1e-3));
    let at_rest = DVector::from_vec(nominal.operating_point.clone());
    let plant_states: Vec<usize> =
        (0..nominal.states.len()).filter(|&k| nominal.states[k].starts_with("plant.")).collect();
    let steps = 300;
    let mut errors = vec![];
    for epsilon in [1e-4, 1e-5] {
        let start = DVector::from_vec(linearized(&paper_at_rest(epsilon), &sampled).operating_point);
        let mut linear = &start - &at_rest;
        for _ in 0..steps {
            linear = &nominal.model.a * linear;
        }
        let mut run = paper_at_rest(epsilon);
        run.schedule = Schedule::Jacobi;
        run.model_exchange = vec!["plant".into()];
        run.stop = Some(steps as f64 * 1e-3);
        let names: Vec<String> = plant_states.iter().map(|&k| nominal.states[k].clone()).collect();
        run.outputs = Some(names.clone());
        let (mut system, _ssp) = run.system(&mut |_| {}).unwrap();
        let mut results = Results::keeping(&names);
        system.run(&mut results, &mut |_| {}).unwrap();
        let nonlinear = DVector::from_iterator(
            plant_states.len(),
            plant_states.iter().zip(&names).map(|(&k, n)| results.column(n).unwrap().last().unwrap() - at_rest[k]),
        );
        let linear = DVector::from_iterator(plant_states.len(), plant_states.iter().map(|&k| linear[k]));
        errors.push(relative_error(&nonlinear, &linear));
    }
    assert!(errors[0] < 1e-3, "{errors:?}");
    assert!(errors[1] < errors[0] / 5.0, "the error does not shrink with the perturbation: {errors:?}");
}
