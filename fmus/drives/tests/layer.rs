//! The CableRobotDrives model through the export layer's safe core: state machine, bad values, serialization.

use fmi_export::example::MassSpring;
use fmi_export::instance::Status;
use fmi_export::testing::{
    assert_illegal_calls_are_refused_without_changing_state, assert_state_round_trips, instance, real, vr,
};
use fmi_export::Value;
use CableRobotDrives::DrivesFmu;

fn refs(name: &str) -> Vec<u32> {
    (1..=4).map(|k| vr::<DrivesFmu>(&format!("{name}[{k}]"))).collect()
}

#[test]
fn allowed_state_masks_reject_and_log_without_changing_state() {
    assert_illegal_calls_are_refused_without_changing_state::<DrivesFmu>();
}

#[test]
fn bad_parameters_and_inputs_are_refused_with_their_names() {
    let (mut i, log) = instance::<DrivesFmu>();
    assert_eq!(i.set("fmi2SetReal", &[vr::<DrivesFmu>("L")], vec![Value::Real(0.0)]), Status::Ok);
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("parameter L must be finite and > 0"), "{:?}", log.borrow().last());
    let (mut i, log) = instance::<DrivesFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(i.set("fmi2SetReal", &[vr::<DrivesFmu>("Vmax")], vec![Value::Real(12.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("Vmax is a fixed parameter"));
    assert_eq!(i.set("fmi2SetReal", &refs("u_cmd")[..1], vec![Value::Real(f64::NAN)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("u_cmd[1] = NaN is not finite"), "{:?}", log.borrow().last());
    assert_eq!(i.do_step(0.0, 1e-4), Status::Ok, "the refused value was not taken");
}

#[test]
fn steady_start_holds_the_first_command_and_the_torque_follows_a_step_at_the_bandwidth() {
    let (mut i, _) = instance::<DrivesFmu>();
    i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(-2.0); 4]);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert!((real(&mut i, "u[1]") + 2.0).abs() < 1e-12, "holds its first command from t = 0");
    i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(-4.0); 4]);
    assert_eq!(i.do_step(0.0, 1.0 / (2.0 * std::f64::consts::PI * 1000.0)), Status::Ok);
    // One time constant of the 1 kHz loop: 63.2 % of the -2 N.m step.
    let expected = -2.0 - 2.0 * (1.0 - (-1.0f64).exp());
    assert!((real(&mut i, "u[1]") - expected).abs() < 1e-9, "{}", real(&mut i, "u[1]"));
}

#[test]
fn serialized_state_round_trips_and_rejects_damage() {
    assert_state_round_trips::<DrivesFmu, MassSpring>(
        |i, steps| {
            // At rest, then a command that takes the drives into their limits after the state is saved.
            let command = if steps.start == 0 { -3.0 } else { -40.0 };
            i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(command); 4]);
            i.set("fmi2SetReal", &refs("qdot"), vec![Value::Real(2.0); 4]);
            for k in steps {
                assert_eq!(i.do_step(k as f64 * 1e-4, 1e-4), Status::Ok);
            }
        },
        "current[2]",
    );
}

fn set(i: &mut fmi_export::instance::Instance<DrivesFmu>, name: &str, value: Value) {
    let function = if matches!(value, Value::Boolean(_)) { "fmi2SetBoolean" } else { "fmi2SetReal" };
    assert_eq!(i.set(function, &[vr::<DrivesFmu>(name)], vec![value]), Status::Ok, "{name}");
}

fn saturated(i: &mut fmi_export::instance::Instance<DrivesFmu>, k: usize) -> bool {
    let refs = [vr::<DrivesFmu>(&format!("saturated[{k}]"))];
    matches!(i.get("fmi2GetBoolean", &refs, fmi_export::VarType::Boolean).unwrap()[0], Value::Boolean(true))
}

/// Steps 20 ms at 0.1 ms: many electrical time constants (L/R is 0.27 ms).
fn settle(i: &mut fmi_export::instance::Instance<DrivesFmu>) {
    for k in 0..200 {
        assert_eq!(i.do_step(k as f64 * 1e-4, 1e-4), Status::Ok);
    }
}

#[test]
fn the_torque_constant_the_limits_the_resistance_and_steady_start_act_through_the_fmu_as_their_closed_forms() {
    // kt: the current that delivers a torque is u / kt, held from the start.
    let (mut i, _) = instance::<DrivesFmu>();
    set(&mut i, "kt", Value::Real(1.5));
    i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(-2.0); 4]);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert!((real(&mut i, "current[1]") + 2.0 / 1.5).abs() < 1e-12 && (real(&mut i, "u[1]") + 2.0).abs() < 1e-12);
    settle(&mut i);
    assert!(!saturated(&mut i, 1), "well inside its limits");

    // Imax binds: the current command is clipped, the torque is kt Imax, and the drive says it is saturated.
    let (mut i, _) = instance::<DrivesFmu>();
    set(&mut i, "Imax", Value::Real(0.5));
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(-4.0); 4]);
    settle(&mut i);
    let kt = 3.02;
    assert!((real(&mut i, "current[2]") + 0.5).abs() < 1e-9, "{}", real(&mut i, "current[2]"));
    assert!((real(&mut i, "u[2]") + kt * 0.5).abs() < 1e-8);
    assert!(saturated(&mut i, 2));

    // Vmax binds, at the resistance R: the steady current is (Vmax - k_e w) / R, here at rest (w = 0) and at
    // speed; the voltage is at the limit.
    for (resistance, speed) in [(0.299, 0.0), (0.5, 0.0), (0.5, 0.2)] {
        let (mut i, _) = instance::<DrivesFmu>();
        set(&mut i, "Vmax", Value::Real(1.0));
        set(&mut i, "R", Value::Real(resistance));
        set(&mut i, "solver_step", Value::Real(1e-6));
        i.enter_initialization_mode();
        i.exit_initialization_mode();
        i.set("fmi2SetReal", &refs("qdot"), vec![Value::Real(speed); 4]);
        i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(-14.0); 4]);
        settle(&mut i);
        // -14 N.m asks 4.6 A (under Imax = 5 A) and 1.4 V at rest, more than the 1 V allowed.
        let expected = (-1.0 - kt * speed) / resistance;
        let current = real(&mut i, "current[3]");
        assert!((current - expected).abs() < 1e-9, "R = {resistance}, w = {speed}: {current} vs {expected}");
        assert!((real(&mut i, "voltage[3]") + 1.0).abs() < 1e-12 && saturated(&mut i, 3));
    }

    // steady_start = false: the drives start at zero current whatever the command, then follow it as the
    // first-order lag of the 1 kHz loop.
    let (mut i, _) = instance::<DrivesFmu>();
    set(&mut i, "steady_start", Value::Boolean(false));
    i.set("fmi2SetReal", &refs("u_cmd"), vec![Value::Real(-2.0); 4]);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(real(&mut i, "u[4]"), 0.0);
    let tau = 1.0 / (2.0 * std::f64::consts::PI * 1000.0);
    assert_eq!(i.do_step(0.0, tau), Status::Ok);
    let expected = -2.0 * (1.0 - (-1.0f64).exp());
    assert!((real(&mut i, "u[4]") - expected).abs() < 1e-9, "{}", real(&mut i, "u[4]"));

    // A solver step that is not a positive time is refused at initialization, named.
    let (mut i, log) = instance::<DrivesFmu>();
    set(&mut i, "solver_step", Value::Real(0.0));
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("solver_step"), "{:?}", log.borrow().last());
}

#[test]
fn outputs_depend_on_no_input_they_do_not_declare() {
    fmi_export::testing::assert_outputs_depend_only_on_declared_inputs::<DrivesFmu>();
}

#[test]
fn initial_unknowns_declare_every_input_they_read() {
    fmi_export::testing::assert_initial_unknowns_depend_only_on_declared_knowns::<DrivesFmu>();
}
