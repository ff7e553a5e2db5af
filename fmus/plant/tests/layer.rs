//! The CableRobotPlant model through the export layer's safe core: state machine, Set/Get rules, serialization.

use fmi_export::example::MassSpring;
use fmi_export::instance::Status;
use fmi_export::testing::{
    assert_illegal_calls_are_refused_without_changing_state, assert_state_round_trips, instance, vr,
};
use fmi_export::Value;
use CableRobotPlant::PlantFmu;

#[test]
fn allowed_state_masks_reject_and_log_without_changing_state() {
    assert_illegal_calls_are_refused_without_changing_state::<PlantFmu>();
}

#[test]
fn fixed_parameters_are_rejected_after_initialization_and_ranges_are_checked() {
    let (mut i, log) = instance::<PlantFmu>();
    let solver = vr::<PlantFmu>("solver");
    assert_eq!(i.set("fmi2SetInteger", &[solver], vec![Value::Integer(3)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("solver = 3 is outside"));
    let (mut i, log) = instance::<PlantFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let k = vr::<PlantFmu>("K");
    assert_eq!(i.set("fmi2SetReal", &[k], vec![Value::Real(2000.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("K is a fixed parameter"));
}

#[test]
fn serialized_state_round_trips_and_rejects_damage() {
    let u: Vec<u32> = (1..=4).map(|k| vr::<PlantFmu>(&format!("u[{k}]"))).collect();
    assert_state_round_trips::<PlantFmu, MassSpring>(
        |i, steps| {
            i.set("fmi2SetReal", &u, vec![Value::Real(-0.5); 4]);
            for k in steps {
                assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
            }
        },
        "y",
    );
}

#[test]
fn outputs_depend_on_no_input_they_do_not_declare() {
    fmi_export::testing::assert_outputs_depend_only_on_declared_inputs::<PlantFmu>();
}

#[test]
fn initial_unknowns_declare_every_input_they_read() {
    fmi_export::testing::assert_initial_unknowns_depend_only_on_declared_knowns::<PlantFmu>();
}
