//! The CableRobotPlant model through the export layer's safe core: state machine, Set/Get rules, serialization.

use fmi2_export::instance::{states, Status};
use fmi2_export::testing::{instance, real, vr};
use fmi2_export::{state, Definition, Value};
use fmi2_export::example::MassSpring;
use CableRobotPlant::PlantFmu;

#[test]
fn allowed_state_masks_reject_and_log_without_changing_state() {
    let (mut i, log) = instance::<PlantFmu>();
    assert!(!i.allowed("fmi2DoStep", states::STEP_COMPLETE));
    assert_eq!(i.state(), states::INSTANTIATED);
    let (status, category, message) = log.borrow().last().cloned().unwrap();
    assert_eq!((status, category.as_str(), message.as_str()), (Status::Error, "logStatusError", "fmi2DoStep: Illegal call sequence."));
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.state(), states::STEP_COMPLETE);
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
    let (mut i, _) = instance::<PlantFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let u: Vec<u32> = (1..=4).map(|k| vr::<PlantFmu>(&format!("u[{k}]"))).collect();
    i.set("fmi2SetReal", &u, vec![Value::Real(-0.5); 4]);
    for k in 0..10 {
        assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    let definition = Definition::<PlantFmu>::new();
    let bytes = state::serialize(&definition, &i.get_fmu_state());
    let back = state::deserialize(&definition, &bytes).unwrap();
    assert_eq!(state::serialize(&definition, &back), bytes);
    let (mut fresh, _) = instance::<PlantFmu>();
    fresh.set_fmu_state(&back);
    for k in 10..20 {
        assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
        assert_eq!(fresh.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    assert_eq!(real(&mut i, "y").to_bits(), real(&mut fresh, "y").to_bits());
    for cut in [0, 7, 20, bytes.len() - 1] {
        assert!(state::deserialize(&definition, &bytes[..cut]).is_err(), "cut at {cut}");
    }
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 0x10;
    assert!(state::deserialize(&definition, &flipped).unwrap_err().contains("checksum"));
    let other = Definition::<MassSpring>::new();
    assert!(state::deserialize(&other, &bytes).unwrap_err().contains("another FMU"));
}
