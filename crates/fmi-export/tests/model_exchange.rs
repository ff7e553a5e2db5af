//! Model exchange through the export layer's safe core: the ME state machine and its masks, the ME getters and
//! setters with their length and finiteness checks, the description's `<ModelExchange>` and `<Derivatives>`,
//! and the crate's co-simulation integrator locating state events against the closed form of the example
//! bouncing ball.

use fmi_export::example::{BouncingBall as Ball, MassSpring};
use fmi_export::instance::{states, Interface, Status};
use fmi_export::testing::{instance_for, real, vr};
use fmi_export::{Definition, EventUpdate, Value};

fn me_instance() -> (fmi_export::instance::Instance<MassSpring>, fmi_export::testing::Log) {
    instance_for::<MassSpring>(Interface::ModelExchange)
}

#[test]
fn the_me_state_machine_goes_from_event_mode_to_continuous_time_and_back() {
    let (mut i, log) = me_instance();
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let mut x = [0.0; 2];
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x, [1.0, 0.0], "x0 = 1, v0 = 0 from the parameters");
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.state(), states::EVENT_MODE);
    assert_eq!(i.new_discrete_states(), Ok(EventUpdate::default()));
    assert!(!i.allowed("fmi2SetContinuousStates", states::SET_CONTINUOUS_STATES), "only in continuous-time mode");
    assert!(log.borrow().last().unwrap().2.ends_with("Illegal call sequence."));
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(i.state(), states::CONTINUOUS_TIME_MODE);
    assert!(!i.allowed("fmi2NewDiscreteStates", states::NEW_DISCRETE_STATES));
    assert!(!i.allowed("fmi2DoStep", states::STEP_COMPLETE), "a co-simulation call on an ME instance");
    assert_eq!(i.set_time(0.5), Status::Ok);
    assert_eq!(i.set_continuous_states(&[0.2, -0.3]), Status::Ok);
    let mut dx = [0.0; 2];
    assert_eq!(i.get_derivatives(&mut dx), Status::Ok);
    // dx/dt = v, dv/dt = (F - k x - c v) / m with F = 0, k = 4, c = 0.5, m = 1.
    assert_eq!(dx, [-0.3, -4.0 * 0.2 + 0.5 * 0.3]);
    assert_eq!(real(&mut i, "der(v)"), dx[1], "GetReal of a derivative variable");
    assert_eq!(real(&mut i, "x"), 0.2, "the outputs follow the states");
    i.set("fmi2SetReal", &[vr::<MassSpring>("F")], vec![Value::Real(1.0)]);
    assert_eq!(i.get_derivatives(&mut dx), Status::Ok);
    assert_eq!(dx[1], 1.0 - 4.0 * 0.2 + 0.5 * 0.3, "an input set in continuous-time mode is seen");
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.state(), states::EVENT_MODE);
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.get_derivatives(&mut dx), Status::Ok, "allowed after terminate");
}

#[test]
fn bad_arrays_and_sets_are_errors_that_name_what_is_wrong() {
    let (mut i, log) = me_instance();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.enter_continuous_time_mode();
    let last = |log: &fmi_export::testing::Log| log.borrow().last().unwrap().2.clone();
    assert_eq!(i.set_continuous_states(&[1.0]), Status::Error);
    assert_eq!(last(&log), "fmi2SetContinuousStates: x has 1 elements, this model has 2");
    i.reset();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.enter_continuous_time_mode();
    assert_eq!(i.set_continuous_states(&[1.0, f64::NAN]), Status::Error);
    assert_eq!(last(&log), "fmi2SetContinuousStates: state 1 (v) = NaN is not finite");
    assert_eq!(i.state(), states::ERROR);
    i.reset();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let mut z = [0.0; 1];
    assert_eq!(i.get_event_indicators(&mut z), Status::Error);
    assert_eq!(last(&log), "fmi2GetEventIndicators: eventIndicators has 1 elements, this model has 0");
    i.reset();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.enter_continuous_time_mode();
    assert_eq!(i.set("fmi2SetReal", &[vr::<MassSpring>("der(x)")], vec![Value::Real(1.0)]), Status::Error);
    assert_eq!(last(&log), "fmi2SetReal: der(x) is a local variable the model calculates and cannot be set");
}

#[test]
fn a_state_of_one_interface_is_refused_by_the_other() {
    let (mut me, _) = me_instance();
    me.enter_initialization_mode();
    me.exit_initialization_mode();
    let snapshot = me.get_fmu_state();
    let (mut cs, _) = instance_for::<MassSpring>(Interface::CoSimulation);
    let refused = cs.set_fmu_state(&snapshot).unwrap_err();
    assert!(refused.contains("not co-simulation"), "{refused}");
    let (mut other_me, _) = me_instance();
    other_me.set_fmu_state(&snapshot).expect("same interface");
    assert_eq!(other_me.state(), states::EVENT_MODE);
}

#[test]
fn the_description_declares_both_interfaces_the_states_and_their_derivatives() {
    let xml = Definition::<MassSpring>::new().model_description().unwrap();
    assert!(xml.contains("<ModelExchange modelIdentifier=\"MassSpring\""), "{xml}");
    assert!(xml.contains("<CoSimulation modelIdentifier=\"MassSpring\""));
    assert!(xml.contains("numberOfEventIndicators=\"0\""));
    let index = |name: &str| vr::<MassSpring>(name) + 1;
    assert!(xml.contains(&format!("<Real derivative=\"{}\" unit=\"m/s\"/>", index("x"))), "{xml}");
    assert!(xml.contains(&format!("<Real derivative=\"{}\" unit=\"m/s2\"/>", index("v"))));
    let derivatives = xml.split("<Derivatives>").nth(1).unwrap().split("</Derivatives>").next().unwrap();
    assert!(derivatives.contains(&format!("<Unknown index=\"{}\" dependencies=\"{}\"/>", index("der(x)"), index("v"))));
    let dv = format!(
        "<Unknown index=\"{}\" dependencies=\"{} {} {}\"/>",
        index("der(v)"),
        index("F"),
        index("x"),
        index("v")
    );
    assert!(derivatives.contains(&dv), "{derivatives}");
    let initial = xml.split("<InitialUnknowns>").nth(1).unwrap();
    // der(v) at initialization: from the force and the parameters (the states it reads are built from them).
    let parameters = ["m", "k", "c", "x0", "v0"].map(|p| index(p).to_string()).join(" ");
    let dv = format!("<Unknown index=\"{}\" dependencies=\"{} {parameters}\"/>", index("der(v)"), index("F"));
    assert!(initial.contains(&dv), "derivatives are initial unknowns: {initial}");
}

const G: f64 = 9.81;
const E: f64 = 0.7;

#[test]
fn the_crates_integrator_locates_state_events_as_the_closed_form_says() {
    let (mut i, _) = instance_for::<Ball>(Interface::CoSimulation);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let first = (2.0f64 / G).sqrt();
    let v1 = E * G * first;
    let second = first + 2.0 * v1 / G;
    // Step in 0.1 s communication steps to t = 1.0, between the first (0.452 s) and second (1.085 s) bounces.
    for n in 0..10 {
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), Status::Ok);
    }
    let t = 1.0;
    let since = t - first;
    let (h, v) = (v1 * since - 0.5 * G * since * since, v1 - G * since);
    // RK4 is exact on a parabola; what is left is the event location (about 1e-12 s) and rounding.
    assert!((real(&mut i, "h") - h).abs() < 1e-9, "{} vs {h}", real(&mut i, "h"));
    assert!((real(&mut i, "v") - v).abs() < 1e-9, "{} vs {v}", real(&mut i, "v"));
    for n in 10..12 {
        assert_eq!(i.do_step(n as f64 * 0.1, 0.1), Status::Ok);
    }
    let since = 1.2 - second;
    let v2 = E * v1;
    let h = v2 * since - 0.5 * G * since * since;
    assert!((real(&mut i, "h") - h).abs() < 1e-9, "after the second bounce: {} vs {h}", real(&mut i, "h"));
}

#[test]
fn the_me_ball_reports_its_event_indicator_and_state_change() {
    let (mut i, _) = instance_for::<Ball>(Interface::ModelExchange);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.enter_continuous_time_mode();
    let mut z = [0.0];
    assert_eq!(i.get_event_indicators(&mut z), Status::Ok);
    assert_eq!(z, [1.0]);
    assert_eq!(i.set_continuous_states(&[-1e-9, -4.0]), Status::Ok);
    assert_eq!(i.get_event_indicators(&mut z), Status::Ok);
    assert!(z[0] < 0.0);
    i.enter_event_mode();
    let update = i.new_discrete_states().unwrap();
    assert!(update.states_changed);
    let mut x = [0.0; 2];
    i.get_continuous_states(&mut x);
    assert_eq!(x, [0.0, 4.0 * E]);
    assert_eq!(i.new_discrete_states().unwrap(), EventUpdate::default(), "a second iteration changes nothing");
}
