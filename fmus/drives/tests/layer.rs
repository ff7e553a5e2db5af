//! The CableRobotDrives model through the export layer's safe core: state machine, bad values, serialization.

use fmi2_export::example::MassSpring;
use fmi2_export::instance::Status;
use fmi2_export::testing::{
    assert_illegal_calls_are_refused_without_changing_state, assert_state_round_trips, instance, real, vr,
};
use fmi2_export::Value;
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
