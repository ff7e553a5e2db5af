//! The export layer's safe core, driven directly: state machine, Set/Get rules, serialization.

use std::cell::RefCell;
use std::rc::Rc;

use cablerobot::fmi2::instance::{states, Instance, Status};
use cablerobot::fmi2::{state, Value, VarType};
use cablerobot::fmu_models::{ControllerFmu, PlantFmu};

type Log = Rc<RefCell<Vec<(Status, String, String)>>>;

fn instance<M: cablerobot::fmi2::Model>() -> (Instance<M>, Log) {
    let log: Log = Rc::default();
    let sink = log.clone();
    let i = Instance::<M>::new(
        cablerobot::fmi2::Definition::<M>::new(),
        "test",
        false,
        None,
        Box::new(move |s, c, m| sink.borrow_mut().push((s, c.to_owned(), m.to_owned()))),
    );
    (i, log)
}

fn vr<M: cablerobot::fmi2::Model>(i: &Instance<M>, name: &str) -> u32 {
    let _ = i;
    cablerobot::fmi2::Definition::<M>::new().table.iter().position(|v| v.name == name).expect(name) as u32
}

fn real<M: cablerobot::fmi2::Model>(i: &mut Instance<M>, name: &str) -> f64 {
    let r = vr(i, name);
    match i.get("get", &[r], VarType::Real).unwrap()[0] {
        Value::Real(x) => *x,
        _ => unreachable!(),
    }
}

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
fn errors_move_to_the_error_state_and_reset_recovers() {
    let (mut i, log) = instance::<ControllerFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let u1 = vr(&i, "u[1]");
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
    let y = vr(&i, "y");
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
fn fixed_parameters_are_rejected_after_initialization_and_ranges_are_checked() {
    let (mut i, log) = instance::<PlantFmu>();
    let solver = vr(&i, "solver");
    assert_eq!(i.set("fmi2SetInteger", &[solver], vec![Value::Integer(3)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("solver = 3 is outside"));
    let (mut i, log) = instance::<PlantFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let k = vr(&i, "K");
    assert_eq!(i.set("fmi2SetReal", &[k], vec![Value::Real(2000.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("K is a fixed parameter"));
}

#[test]
fn serialized_state_round_trips_and_rejects_damage() {
    let (mut i, _) = instance::<PlantFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let u: Vec<u32> = (1..=4).map(|k| vr(&i, &format!("u[{k}]"))).collect();
    i.set("fmi2SetReal", &u, vec![Value::Real(-0.5); 4]);
    for k in 0..10 {
        assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    let definition = cablerobot::fmi2::Definition::<PlantFmu>::new();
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
    let other = cablerobot::fmi2::Definition::<ControllerFmu>::new();
    assert!(state::deserialize(&other, &bytes).unwrap_err().contains("another FMU"));
}

#[test]
fn tunable_gains_are_retuned_between_steps_and_the_integral_is_kept() {
    let (mut i, log) = instance::<ControllerFmu>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let (y, kp, ki, r) = (vr(&i, "y"), vr(&i, "KP"), vr(&i, "KI"), vr(&i, "r"));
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
    let definition = cablerobot::fmi2::Definition::<ControllerFmu>::new();
    let bytes = state::serialize(&definition, &i.get_fmu_state());
    for at in 0..bytes.len() {
        for bit in 0..8 {
            let mut damaged = bytes.clone();
            damaged[at] ^= 1 << bit;
            assert!(state::deserialize(&definition, &damaged).is_err(), "flip of bit {bit} at byte {at} was accepted");
        }
    }
}
