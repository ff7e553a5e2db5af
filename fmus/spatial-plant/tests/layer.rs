//! The spatial plant FMU, configured with each shipped spatial robot, through the export layer's safe core and
//! its description checks; and its physics through the FMU against the core.

use std::path::Path;

use fmi_export::example::MassSpring;
use fmi_export::instance::Status;
use fmi_export::testing::{
    assert_description_is_sound, assert_illegal_calls_are_refused_without_changing_state,
    assert_initial_unknowns_depend_only_on_declared_knowns, assert_outputs_depend_only_on_declared_inputs,
    assert_state_round_trips, instance, real, vr,
};
use fmi_export::{Definition, Model, Value};
use SpatialPlant::SpatialPlantFmu;

/// Configures this test binary's FMU with robots/<name>.toml (one robot per test binary: the FMU's slot keeps
/// the first, as a loaded FMU does).
fn configure(name: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let robot = cablerobot_robots::Robot::load(&dir.join(format!("{name}.toml"))).unwrap();
    cablerobot_fmu_common::robot::set_robot(&SpatialPlant::ROBOT, robot).unwrap();
}

#[test]
fn the_description_is_sound_and_named_after_the_robot() {
    configure("ipanema1");
    assert_description_is_sound::<SpatialPlantFmu, MassSpring>();
    let d = Definition::<SpatialPlantFmu>::new();
    let xml = d.model_description().unwrap();
    assert!(xml.contains("modelName=\"ipanema1_plant\""), "{}", &xml[..400]);
    assert_eq!(SpatialPlantFmu::info().step_size, 1e-3);
    // 13 + 2 m states.
    assert_eq!(xml.matches("derivative=").count(), 13 + 16);
}

#[test]
fn the_export_layer_rules_hold() {
    configure("ipanema1");
    assert_illegal_calls_are_refused_without_changing_state::<SpatialPlantFmu>();
    assert_outputs_depend_only_on_declared_inputs::<SpatialPlantFmu>();
    assert_initial_unknowns_depend_only_on_declared_knowns::<SpatialPlantFmu>();
    let u: Vec<u32> = (1..=8).map(|k| vr::<SpatialPlantFmu>(&format!("u[{k}]"))).collect();
    assert_state_round_trips::<SpatialPlantFmu, MassSpring>(
        |i, steps| {
            i.set("fmi2SetReal", &u, vec![Value::Real(-5.0); 8]);
            for k in steps {
                assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
            }
        },
        "z",
    );
}

#[test]
fn under_the_torques_that_hold_it_the_platform_stays_home() {
    configure("ipanema1");
    let (mut i, _log) = instance::<SpatialPlantFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    // u = -r tau holds each drum still.
    let r = real(&mut i, "r");
    let u: Vec<u32> = (1..=8).map(|k| vr::<SpatialPlantFmu>(&format!("u[{k}]"))).collect();
    let tensions: Vec<f64> = (1..=8).map(|k| real(&mut i, &format!("tension[{k}]"))).collect();
    assert!(tensions.iter().all(|&t| t >= 10.0 - 1e-9), "{tensions:?}");
    i.set("fmi2SetReal", &u, tensions.iter().map(|t| Value::Real(-r * t)).collect());
    for k in 0..500 {
        assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    for (name, home) in [("x", 0.0), ("y", 0.0), ("z", 1.0), ("qw", 1.0), ("alpha", 0.0), ("gamma", 0.0)] {
        assert!((real(&mut i, name) - home).abs() < 1e-9, "{name} = {}", real(&mut i, name));
    }
}
