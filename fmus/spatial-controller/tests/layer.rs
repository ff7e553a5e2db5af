//! The spatial controller FMU, configured with CoGiRo (suspended, centre of mass off P), through the export
//! layer's safe core and its description checks; and its torques against the core's law.

use std::path::Path;

use fmi_export::example::MassSpring;
use fmi_export::instance::Status;
use fmi_export::testing::{
    assert_description_is_sound, assert_illegal_calls_are_refused_without_changing_state,
    assert_initial_unknowns_depend_only_on_declared_knowns, assert_outputs_depend_only_on_declared_inputs,
    assert_state_round_trips, instance, real, vr,
};
use fmi_export::{Definition, Value};
use SpatialController::SpatialControllerFmu;

fn robot() -> cablerobot_robots::Robot {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    cablerobot_robots::Robot::load(&dir.join("cogiro.toml")).unwrap()
}

fn configure() {
    cablerobot_fmu_common::robot::set_robot(&SpatialController::ROBOT, robot()).unwrap();
}

#[test]
fn the_description_is_sound_and_named_after_the_robot() {
    configure();
    assert_description_is_sound::<SpatialControllerFmu, MassSpring>();
    let xml = Definition::<SpatialControllerFmu>::new().model_description().unwrap();
    assert!(xml.contains("modelName=\"cogiro_controller\""));
    assert!(xml.contains("name=\"gravity_feedforward\"") && xml.contains("name=\"tension_cmd[8]\""));
}

#[test]
fn the_export_layer_rules_hold() {
    configure();
    assert_illegal_calls_are_refused_without_changing_state::<SpatialControllerFmu>();
    assert_outputs_depend_only_on_declared_inputs::<SpatialControllerFmu>();
    assert_initial_unknowns_depend_only_on_declared_knowns::<SpatialControllerFmu>();
    let z = vr::<SpatialControllerFmu>("z");
    assert_state_round_trips::<SpatialControllerFmu, MassSpring>(
        |i, steps| {
            i.set("fmi2SetReal", &[z], vec![Value::Real(1.9)]);
            for k in steps {
                assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
            }
        },
        "u[1]",
    );
}

#[test]
fn at_home_at_rest_it_commands_the_tensions_that_hold_the_weight() {
    configure();
    let (mut i, _log) = instance::<SpatialControllerFmu>();
    // The inputs start at the home pose, where the trajectory starts (its sinusoids at zero phase); moving as
    // the trajectory does, there is no error and no error rate.
    let r = robot();
    let (_, twist) = r.reference(0.0);
    let rates: Vec<u32> = ["vx", "vy", "vz", "wx", "wy", "wz"].iter().map(|n| vr::<SpatialControllerFmu>(n)).collect();
    assert_eq!(i.set("fmi2SetReal", &rates, twist.iter().map(|&w| Value::Real(w)).collect()), Status::Ok);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert!(twist.amax() > 0.1, "the trajectory starts moving: {twist}");
    let p = r.spatial_plant_params::<8>().unwrap();
    let kin = cablerobot::spatial::SpatialKinematics::at(&p.geometry, &r.home_pose()).unwrap();
    let weight = r.body.gravity_load(&kin.rotation, &r.gravity);
    let commanded: Vec<f64> = (1..=8).map(|k| real(&mut i, &format!("tension_cmd[{k}]"))).collect();
    let wrench = kin.jacobian.transpose() * nalgebra::SVector::<f64, 8>::from_column_slice(&commanded);
    // J^T t = -G (the PID's part is zero at t = 0: no error, no error rate, no integral).
    assert!((wrench + weight).amax() < 1e-9 * weight.amax(), "{wrench} vs {weight}");
    assert!(commanded.iter().all(|&t| (100.0 - 1e-9..=5000.0).contains(&t)), "{commanded:?}");
    assert_eq!(real(&mut i, "u[3]"), -0.1 * commanded[2]);
}

#[test]
fn an_external_reference_equal_to_the_robots_trajectory_gives_the_same_torques() {
    configure();
    let r = robot();
    let torques = |external: bool| {
        let (mut i, _log) = instance::<SpatialControllerFmu>();
        let set = |i: &mut fmi_export::instance::Instance<SpatialControllerFmu>, name: &str, value: f64| {
            assert_eq!(i.set("fmi2SetReal", &[vr::<SpatialControllerFmu>(name)], vec![Value::Real(value)]), Status::Ok);
        };
        // Off the trajectory, so that the law has something to do.
        set(&mut i, "x", 0.05);
        set(&mut i, "vz", -0.1);
        if external {
            let (pose, twist) = r.reference(0.0);
            let q = pose.orientation;
            let reference = [
                ("xd", pose.position.x),
                ("yd", pose.position.y),
                ("zd", pose.position.z),
                ("qwd", q.w),
                ("qxd", q.i),
                ("qyd", q.j),
                ("qzd", q.k),
            ];
            for (name, value) in reference {
                set(&mut i, name, value);
            }
            for (k, name) in ["vxd", "vyd", "vzd", "wxd", "wyd", "wzd"].iter().enumerate() {
                set(&mut i, name, twist[k]);
            }
            let source = vr::<SpatialControllerFmu>("reference");
            assert_eq!(i.set("fmi2SetInteger", &[source], vec![Value::Integer(2)]), Status::Ok);
        }
        i.enter_initialization_mode();
        i.exit_initialization_mode();
        (1..=8).map(|k| real(&mut i, &format!("u[{k}]"))).collect::<Vec<f64>>()
    };
    let (own, external) = (torques(false), torques(true));
    for (a, b) in own.iter().zip(&external) {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{own:?} vs {external:?}");
    }
    // A reference selector other than 1 or 2 is refused.
    let (mut i, log) = instance::<SpatialControllerFmu>();
    let source = vr::<SpatialControllerFmu>("reference");
    assert_eq!(i.set("fmi2SetInteger", &[source], vec![Value::Integer(3)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("reference = 3 is outside"), "{:?}", log.borrow().last());
}
