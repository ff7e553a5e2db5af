//! The import crate's directional derivatives (`Slave::directional_derivative`) through the plant, controller and
//! drives FMUs, FMI 2.0 and FMI 3.0 (whose knowns and unknowns are whole arrays), against central differences of
//! the same FMU away from rest: d(derivatives, outputs) / d(states, inputs), every column.

use std::rc::Rc;

use cablerobot_integration_tests::fmu_dir;
use fmi_import::description::{Causality, ScalarVariable, VarType};
use fmi_import::fmu::Fmu;
use fmi_import::instance::{parse_value, Experiment, Interface, Slave};

/// An FMU as model exchange in continuous-time mode, its parameters set first; its states, Real inputs and
/// state values.
fn instance(fmu: &std::path::Path, parameters: &[(&str, &str)]) -> (Slave, Vec<ScalarVariable>, Vec<ScalarVariable>) {
    let slave = Slave::instantiate(Rc::new(Fmu::open(fmu).unwrap()), "m", false, Interface::ModelExchange).unwrap();
    slave.setup_experiment(Experiment { start: 0.0, stop: Some(1.0), tolerance: None }).unwrap();
    for (name, value) in parameters {
        let v = slave.variable(name).unwrap().clone();
        slave.set(&v, &parse_value(&v, value).unwrap()).unwrap();
    }
    slave.enter_initialization_mode().unwrap();
    slave.exit_initialization_mode().unwrap();
    while slave.new_discrete_states().unwrap().new_discrete_states_needed {}
    slave.enter_continuous_time_mode().unwrap();
    let d = &slave.fmu.description;
    let states: Vec<ScalarVariable> = d.continuous_states().into_iter().cloned().collect();
    let inputs: Vec<ScalarVariable> = d
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.var_type == VarType::Real)
        .cloned()
        .collect();
    (slave, states, inputs)
}

/// Moves the states by `shift(k)` and sets each named input.
fn move_to(slave: &Slave, shift: impl Fn(usize) -> f64, inputs: &[(&str, f64)]) {
    let n = slave.fmu.description.model_structure.derivatives.len();
    let mut x = vec![0.0; n];
    slave.get_continuous_states(&mut x).unwrap();
    for (k, xk) in x.iter_mut().enumerate() {
        *xk += shift(k);
    }
    slave.set_continuous_states(&x).unwrap();
    for (name, value) in inputs {
        let v = slave.variable(name).unwrap();
        slave.set_real(&[v.value_reference], &[*value]).unwrap();
    }
}

/// The derivatives and the Real outputs, in that order.
fn unknowns_now(slave: &Slave, outputs: &[ScalarVariable]) -> Vec<f64> {
    let n = slave.fmu.description.model_structure.derivatives.len();
    let mut dx = vec![0.0; n];
    slave.get_derivatives(&mut dx).unwrap();
    let mut y = vec![0.0; outputs.len()];
    let refs: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    slave.get_real(&refs, &mut y).unwrap();
    dx.extend(y);
    dx
}

/// Every column of the exact Jacobian against its central difference, to 1e-6 of each entry's size.
fn check(shown: &str, slave: &Slave, states: &[ScalarVariable], inputs: &[ScalarVariable]) {
    let d = &slave.fmu.description;
    let derivatives: Vec<ScalarVariable> =
        d.model_structure.derivatives.iter().map(|u| d.variables[u.variable].clone()).collect();
    let outputs: Vec<ScalarVariable> = d
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .cloned()
        .collect();
    let unknowns: Vec<&ScalarVariable> = derivatives.iter().chain(&outputs).collect();
    let knowns: Vec<&ScalarVariable> = states.iter().chain(inputs).collect();
    let mut x = vec![0.0; states.len()];
    slave.get_continuous_states(&mut x).unwrap();
    let mut u = vec![0.0; inputs.len()];
    let refs: Vec<u32> = inputs.iter().map(|v| v.value_reference).collect();
    slave.get_real(&refs, &mut u).unwrap();
    let mut worst = 0.0f64;
    for j in 0..knowns.len() {
        let mut seed = vec![0.0; knowns.len()];
        seed[j] = 1.0;
        let mut exact = vec![0.0; unknowns.len()];
        slave.directional_derivative(&unknowns, &knowns, &seed, &mut exact).unwrap();
        // Central differences of the same column.
        let base = if j < states.len() { x[j] } else { u[j - states.len()] };
        let h = 1e-6 * (1.0 + base.abs());
        let at = |sign: f64| {
            if j < states.len() {
                let mut moved = x.clone();
                moved[j] += sign * h;
                slave.set_continuous_states(&moved).unwrap();
            } else {
                slave.set_real(&[knowns[j].value_reference], &[base + sign * h]).unwrap();
            }
            unknowns_now(slave, &outputs)
        };
        let (plus, minus) = (at(1.0), at(-1.0));
        slave.set_continuous_states(&x).unwrap();
        if j >= states.len() {
            slave.set_real(&[knowns[j].value_reference], &[base]).unwrap();
        }
        for i in 0..unknowns.len() {
            let numeric = (plus[i] - minus[i]) / (2.0 * h);
            let scale = 1.0 + numeric.abs().max(exact[i].abs());
            let error = (exact[i] - numeric).abs() / scale;
            worst = worst.max(error);
            assert!(
                error < 1e-6,
                "{shown}: d {} / d {}: exact {} vs central difference {numeric}",
                unknowns[i].name,
                knowns[j].name,
                exact[i]
            );
        }
    }
    assert!(worst > 0.0 || knowns.is_empty());
    // A seed of the wrong length is refused, named.
    let mut out = vec![0.0; unknowns.len()];
    let err = slave.directional_derivative(&unknowns, &knowns, &[1.0], &mut out).unwrap_err().to_string();
    assert!(err.contains("one seed per known"), "{err}");
}

/// The plant away from the home pose (nonzero velocities and angle, so that no column is trivially zero), its
/// inputs holding torques.
fn check_plant(fmu: &std::path::Path) {
    let (slave, states, inputs) = instance(fmu, &[]);
    let shift = |k: usize| 0.01 * (k as f64 + 1.0) * if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    let torques: Vec<(String, f64)> = inputs.iter().map(|v| (v.name.clone(), -15.0)).collect();
    let torques: Vec<(&str, f64)> = torques.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    move_to(&slave, shift, &torques);
    check(&fmu.display().to_string(), &slave, &states, &inputs);
}

/// The controller off the centre, moving, following its external reference (so that its columns are not zero),
/// with its smallest tension lifting a cable; for each rule of the internal force.
fn check_controller(fmu: &std::path::Path) {
    for distribution in ["min-lift", "centre"] {
        let parameters = [("reference", "2"), ("tmin", "20"), ("distribution", distribution)];
        let (slave, states, inputs) = instance(fmu, &parameters);
        let at = [
            ("x", 0.02),
            ("y", 0.3),
            ("phi", 0.04),
            ("vx", 0.1),
            ("vy", -0.2),
            ("omega", 0.05),
            ("L1dot[1]", 0.01),
            ("L1dot[2]", -0.02),
            ("L1dot[3]", 0.03),
            ("L2dot[2]", 0.01),
            ("L2dot[4]", 0.02),
            ("xd", 0.05),
            ("yd", 0.35),
            ("phid", 0.05),
            ("vyd", 0.1),
        ];
        move_to(&slave, |k| [0.1, 0.4, -0.2][k], &at);
        check(&format!("{} ({distribution})", fmu.display()), &slave, &states, &inputs);
    }
}

/// The drives with currents and integrals away from rest and unequal commands and speeds.
fn check_drives(fmu: &std::path::Path) {
    let (slave, states, inputs) = instance(fmu, &[]);
    let commands = [("u_cmd[1]", -5.0), ("u_cmd[2]", -3.0), ("u_cmd[3]", 2.0), ("u_cmd[4]", -8.0)];
    let speeds = [("qdot[1]", 3.0), ("qdot[2]", -1.0), ("qdot[3]", 0.5), ("qdot[4]", 6.0)];
    move_to(&slave, |k| 0.1 * (k as f64 + 1.0), &[commands, speeds].concat());
    check(&fmu.display().to_string(), &slave, &states, &inputs);
}

#[test]
fn the_plants_directional_derivatives_are_its_central_differences_in_fmi2_and_fmi3() {
    check_plant(&fmu_dir().join("CableRobotPlant.fmu"));
    check_plant(&fmu_dir().join("fmi3/CableRobotPlant.fmu"));
    // An FMU that does not provide them is refused, named.
    let example = fmu_dir().join("examples/MassSpring.fmu");
    let slave =
        Slave::instantiate(Rc::new(Fmu::open(&example).unwrap()), "m", false, Interface::ModelExchange).unwrap();
    let v = slave.fmu.description.variables.iter().find(|v| v.var_type == VarType::Real).unwrap().clone();
    let err = slave.directional_derivative(&[&v], &[&v], &[1.0], &mut [0.0]).unwrap_err().to_string();
    assert!(err.contains("does not provide directional derivatives"), "{err}");
}

#[test]
fn the_controllers_and_drives_directional_derivatives_are_their_central_differences_in_fmi2_and_fmi3() {
    for dir in ["", "fmi3/"] {
        check_controller(&fmu_dir().join(format!("{dir}CableRobotController.fmu")));
        check_drives(&fmu_dir().join(format!("{dir}CableRobotDrives.fmu")));
    }
}

/// The plant alone as model exchange under the BDF solver, 0.5 s from rest with holding torques from an input
/// file (unequal, so that it moves): its Jacobians from the FMU's directional derivatives (`exact_jacobians`), and the same run of a copy
/// that does not declare them (finite differences) agree with each other and with a tight explicit run.
#[test]
fn the_bdf_solver_takes_its_jacobian_from_the_fmus_directional_derivatives() {
    use cablesim::continuous::Solver;
    use cablesim::input::InputTable;
    use cablesim::sinks::Results;
    use cablesim::system::{ComponentSpec, Outputs, System, SystemSpec};
    let exact_fmu = fmu_dir().join("CableRobotPlant.fmu");
    let dir = fmi_import::fmu::TempDir::new("no-derivatives").unwrap();
    let copy = dir.0.join("CableRobotPlant");
    fmi_import::archive::extract(&exact_fmu, &copy, &|_| true).unwrap();
    let xml = std::fs::read_to_string(copy.join("modelDescription.xml")).unwrap();
    let without = xml.replace("providesDirectionalDerivative=\"true\"", "providesDirectionalDerivative=\"false\"");
    assert_ne!(without, xml);
    std::fs::write(copy.join("modelDescription.xml"), without).unwrap();
    let torques = "time,plant.u[1],plant.u[2],plant.u[3],plant.u[4]\n0,-20,-10,-15,-12\n0.5,-20,-10,-15,-12\n";
    let run = |fmu: &std::path::Path, solver: Solver, tolerance: f64| {
        let spec = SystemSpec {
            components: vec![ComponentSpec { interface: Interface::ModelExchange, ..ComponentSpec::new("plant", fmu) }],
            stop: 0.5,
            step: 0.01,
            tolerance: Some(tolerance),
            solver,
            input: Some(InputTable::parse(torques, "the test").unwrap()),
            outputs: Some(Outputs {
                names: ["x", "y", "phi"].map(|n| format!("plant.{n}")).to_vec(),
                origin: "t".into(),
            }),
            ..SystemSpec::default()
        };
        let mut results = Results::default();
        let mut system = System::new(spec).unwrap();
        system.run(&mut results, &mut |_| {}).unwrap();
        (results, system.solver_statistics().unwrap())
    };
    let (exact, exact_stats) = run(&exact_fmu, Solver::Bdf, 1e-8);
    let (differences, fd_stats) = run(&copy, Solver::Bdf, 1e-8);
    let (reference, _) = run(&exact_fmu, Solver::DormandPrince, 1e-12);
    assert!(exact_stats.jacobians > 0 && exact_stats.exact_jacobians == exact_stats.jacobians, "{exact_stats:?}");
    assert!(fd_stats.jacobians > 0 && fd_stats.exact_jacobians == 0, "{fd_stats:?}");
    for name in ["x", "y", "phi"] {
        let gap = |a: &Results, b: &Results| {
            let (a, b) = (a.column(name).unwrap(), b.column(name).unwrap());
            a.iter().zip(b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max)
        };
        assert!(
            gap(&exact, &reference) < 1e-6,
            "{name}: exact-Jacobian BDF vs reference {:.2e}",
            gap(&exact, &reference)
        );
        assert!(gap(&differences, &reference) < 1e-6, "{name}: {:.2e}", gap(&differences, &reference));
    }
    let x = reference.column("x").unwrap();
    let span = x.iter().fold(f64::MIN, |a, &b| a.max(b)) - x.iter().fold(f64::MAX, |a, &b| a.min(b));
    assert!(span > 1e-4, "the platform moves ({span:.2e} m in x), so that the runs are compared on something");
    // Fed by itself (x into a torque, a Real connection), its Jacobian has the connection's term the FMU's
    // derivatives of the states alone do not give: finite differences then.
    let own = "time,plant.u[2],plant.u[3],plant.u[4]\n0,-10,-15,-12\n0.5,-10,-15,-12\n";
    let spec = SystemSpec {
        components: vec![ComponentSpec {
            interface: Interface::ModelExchange,
            ..ComponentSpec::new("plant", &exact_fmu)
        }],
        connections: vec![cablesim::system::ConnectionSpec::new(("plant", "x"), ("plant", "u[1]"), "the test")],
        stop: 0.1,
        step: 0.01,
        tolerance: Some(1e-8),
        solver: Solver::Bdf,
        input: Some(InputTable::parse(own, "the test").unwrap()),
        ..SystemSpec::default()
    };
    let mut system = System::new(spec).unwrap();
    system.run(&mut Results::default(), &mut |_| {}).unwrap();
    let stats = system.solver_statistics().unwrap();
    assert!(stats.jacobians > 0 && stats.exact_jacobians == 0, "{stats:?}");
}
