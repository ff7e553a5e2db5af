//! The CableRobotController model through the export layer's safe core: state machine, Set/Get rules, serialization.

use fmi_export::instance::{states, Status};
use fmi_export::testing::{assert_illegal_calls_are_refused_without_changing_state, instance, real, vr};
use fmi_export::{state, Definition, Value, VarType};

use CableRobotController::ControllerFmu;

#[test]
fn allowed_state_masks_reject_and_log_without_changing_state() {
    assert_illegal_calls_are_refused_without_changing_state::<ControllerFmu>();
}

#[test]
fn errors_move_to_the_error_state_and_reset_recovers() {
    let (mut i, log) = instance::<ControllerFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let u1 = vr::<ControllerFmu>("u[1]");
    assert_eq!(i.set("fmi2SetReal", &[u1], vec![Value::Real(1.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("u[1] is a calculated output"));
    assert_eq!(i.state(), states::ERROR);
    assert!(i.get("fmi2GetReal", &[u1], VarType::Real).is_ok(), "Get works in the error state");
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.state(), states::INSTANTIATED);
}

#[test]
fn controller_outputs_are_direct_feedthrough_and_the_integral_advances_on_do_step() {
    let (mut i, _) = instance::<ControllerFmu>();
    i.setup_experiment(0.0, None);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let y = vr::<ControllerFmu>("y");
    let u_at_rest = real(&mut i, "u[1]");
    assert_eq!(i.set("fmi2SetReal", &[y], vec![Value::Real(-0.01)]), Status::Ok);
    let u_pushed = real(&mut i, "u[1]");
    assert_ne!(u_at_rest, u_pushed, "Get after Set recomputes the torques");
    assert_eq!(i.do_step(0.0, 1e-3), Status::Ok);
    // e_y = 0.01 was held for 1 ms: the integral term KI * 1e-5 now contributes to the torque.
    assert_ne!(real(&mut i, "u[1]"), u_pushed);
    assert_eq!(real(&mut i, "e_y"), 0.4 + 2.0 * (-1e-3f64).exp() - 2.4 * (-1e-3f64 / 1.2).exp() + 0.01);
}

#[test]
fn tunable_gains_are_retuned_between_steps_and_the_integral_is_kept() {
    let (mut i, log) = instance::<ControllerFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let (y, kp, ki, r) =
        (vr::<ControllerFmu>("y"), vr::<ControllerFmu>("KP"), vr::<ControllerFmu>("KI"), vr::<ControllerFmu>("r"));
    i.set("fmi2SetReal", &[y], vec![Value::Real(-0.01)]);
    for k in 0..100 {
        assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    let before = real(&mut i, "u[1]");
    assert_eq!(i.set("fmi2SetReal", &[kp], vec![Value::Real(250.0)]), Status::Ok);
    assert_eq!(real(&mut i, "u[1]").to_bits(), before.to_bits(), "same gains, same integral: same torque");
    assert_eq!(i.set("fmi2SetReal", &[ki], vec![Value::Real(0.0)]), Status::Ok);
    assert_ne!(real(&mut i, "u[1]"), before, "the integral term is gone");
    assert_eq!(i.set("fmi2SetReal", &[ki], vec![Value::Real(20.0)]), Status::Ok);
    assert_eq!(real(&mut i, "u[1]").to_bits(), before.to_bits(), "the integral survived both rebuilds");
    assert_eq!(i.set("fmi2SetReal", &[ki], vec![Value::Real(-1.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("KI"), "an invalid retune is named");
    let (mut j, log) = instance::<ControllerFmu>();
    j.enter_initialization_mode();
    j.exit_initialization_mode();
    assert_eq!(j.set("fmi2SetReal", &[r], vec![Value::Real(0.04)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("r is a fixed parameter"));
}

#[test]
fn every_single_bit_flip_of_a_serialized_state_is_rejected() {
    let (mut i, _) = instance::<ControllerFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let definition = Definition::<ControllerFmu>::new();
    let bytes = state::serialize(&definition, &i.get_fmu_state());
    for at in 0..bytes.len() {
        for bit in 0..8 {
            let mut damaged = bytes.clone();
            damaged[at] ^= 1 << bit;
            assert!(state::deserialize(&definition, &damaged).is_err(), "flip of bit {bit} at byte {at} was accepted");
        }
    }
}

#[test]
fn outputs_depend_on_no_input_they_do_not_declare() {
    fmi_export::testing::assert_outputs_depend_only_on_declared_inputs::<ControllerFmu>();
}

#[test]
fn initial_unknowns_declare_every_input_they_read() {
    fmi_export::testing::assert_initial_unknowns_depend_only_on_declared_knowns::<ControllerFmu>();
}
