//! The drives of a robot file (one per cable), as `cargo xtask fmu --robot` packages them: CoGiRo's eight.

use std::path::Path;

use fmi_export::example::MassSpring;
use fmi_export::testing::{
    assert_description_is_sound, assert_illegal_calls_are_refused_without_changing_state,
    assert_outputs_depend_only_on_declared_inputs,
};
use fmi_export::{Definition, Model};
use CableRobotDrives::DrivesFmu;

fn configure() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/cogiro.toml");
    cablerobot_fmu_common::robot::set_robot(&CableRobotDrives::ROBOT, cablerobot_robots::Robot::load(&file).unwrap())
        .unwrap();
}

#[test]
fn a_robot_files_drives_are_one_per_cable_and_named_after_it() {
    configure();
    assert_eq!(DrivesFmu::info().model_identifier, "cogiro_drives");
    let xml = Definition::<DrivesFmu>::new().model_description().unwrap();
    assert!(xml.contains("name=\"u_cmd[8]\"") && !xml.contains("name=\"u_cmd[9]\""));
    assert!(xml.contains("numberOfEventIndicators=\"16\""));
    assert_description_is_sound::<DrivesFmu, MassSpring>();
    assert_illegal_calls_are_refused_without_changing_state::<DrivesFmu>();
    assert_outputs_depend_only_on_declared_inputs::<DrivesFmu>();
}
