//! The export layer's safe core with the crate's own example model: the state machine, the Set/Get rules of
//! causality and variability, error states, FMU-state serialization; and the example's physics against the
//! closed-form damped oscillator.

use fmi_export::example::MassSpring;
use fmi_export::instance::{states, Status};
use fmi_export::testing::{instance, real, vr};
use fmi_export::{state, Definition, Model, ModelInfo, StepError, TableBuilder, Value, Values, VarType};

fn initialized() -> fmi_export::instance::Instance<MassSpring> {
    let (mut i, _) = instance::<MassSpring>();
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

#[test]
fn calls_outside_their_state_are_illegal_and_logged() {
    let (mut i, log) = instance::<MassSpring>();
    assert!(!i.allowed("fmi2DoStep", states::STEP_COMPLETE));
    assert_eq!(i.state(), states::INSTANTIATED);
    let (status, category, message) = log.borrow().last().cloned().unwrap();
    assert_eq!(
        (status, category.as_str(), message.as_str()),
        (Status::Error, "logStatusError", "fmi2DoStep: Illegal call sequence.")
    );
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.state(), states::INITIALIZATION_MODE);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.state(), states::STEP_COMPLETE);
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.state(), states::TERMINATED);
}

#[test]
fn setting_an_output_is_an_error_that_leaves_get_and_reset_working() {
    let (mut i, log) = instance::<MassSpring>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    let x = vr::<MassSpring>("x");
    assert_eq!(i.set("fmi2SetReal", &[x], vec![Value::Real(1.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("x is a calculated output"), "{:?}", log.borrow().last());
    assert_eq!(i.state(), states::ERROR);
    assert!(i.get("fmi2GetReal", &[x], VarType::Real).is_ok(), "Get works in the error state");
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.state(), states::INSTANTIATED);
}

#[test]
fn fixed_parameters_are_set_before_initialization_only_and_bad_values_are_named() {
    let (m, k) = (vr::<MassSpring>("m"), vr::<MassSpring>("k"));
    let (mut i, log) = instance::<MassSpring>();
    assert_eq!(i.set("fmi2SetReal", &[m], vec![Value::Real(2.0)]), Status::Ok);
    assert_eq!(i.set("fmi2SetInteger", &[m], vec![Value::Integer(2)]), Status::Error, "wrong type");
    let (mut i, log_negative) = instance::<MassSpring>();
    assert_eq!(i.set("fmi2SetReal", &[m], vec![Value::Real(-1.0)]), Status::Ok);
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Error, "a negative mass is refused when the model is built");
    assert!(
        log_negative.borrow().last().unwrap().2.contains("parameter m must be finite and > 0, got -1"),
        "{:?}",
        log_negative.borrow()
    );
    let mut i = initialized();
    assert_eq!(i.set("fmi2SetReal", &[k], vec![Value::Real(9.0)]), Status::Error);
    drop(log);
    let (mut j, log) = instance::<MassSpring>();
    j.enter_initialization_mode();
    j.exit_initialization_mode();
    assert_eq!(j.set("fmi2SetReal", &[k], vec![Value::Real(9.0)]), Status::Error);
    assert!(log.borrow().last().unwrap().2.contains("k is a fixed parameter"), "{:?}", log.borrow().last());
}

#[test]
fn the_example_oscillates_as_the_closed_form_says() {
    // F = 0, x(0) = 1, v(0) = 0: x(t) = e^(-zeta w t) (cos(wd t) + zeta w / wd sin(wd t)).
    let mut i = initialized();
    let (m, k, c) = (1.0f64, 4.0f64, 0.5f64);
    let (w, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let wd = w * (1.0 - zeta * zeta).sqrt();
    for n in 0..300 {
        assert_eq!(i.do_step(n as f64 * 0.01, 0.01), Status::Ok);
    }
    let t = 3.0;
    let exact = (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
    // RK4 at 1 ms: a global error of order (w h)^4 ~ 1e-11 per unit time.
    assert!((real(&mut i, "x") - exact).abs() < 1e-9, "{} vs {exact}", real(&mut i, "x"));
}

/// A second model, to show that one model's saved state is refused by another.
#[derive(Debug, Clone)]
struct Gain(f64);

impl Model for Gain {
    type Vars = (usize, usize);
    const INFO: ModelInfo = ModelInfo {
        model_name: "Gain",
        model_identifier: "Gain",
        description: "y = 2 u",
        version: "1",
        generation_tool: "test",
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
    };
    fn declare(t: &mut TableBuilder) -> (usize, usize) {
        let u = t.input("u", 0.0, None, "input");
        (u, t.output("y", None, "2 u", &[u]))
    }
    fn build(_: &Values, _: &(usize, usize)) -> Result<Self, String> {
        Ok(Gain(0.0))
    }
    fn update_outputs(&mut self, values: &mut Values, (u, y): &(usize, usize), _: f64) -> Result<(), String> {
        values.set_real(*y, 2.0 * values.real(*u));
        Ok(())
    }
    fn do_step(&mut self, _: &Values, _: &(usize, usize), _: f64, _: f64) -> Result<(), StepError> {
        Ok(())
    }
    fn save_state(&self, out: &mut Vec<f64>) {
        out.push(self.0);
    }
    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.0 = state[0];
        Ok(())
    }
}

#[test]
fn a_saved_state_round_trips_into_a_fresh_instance_and_damage_is_refused() {
    let mut i = initialized();
    let f = vr::<MassSpring>("F");
    i.set("fmi2SetReal", &[f], vec![Value::Real(0.3)]);
    for n in 0..10 {
        assert_eq!(i.do_step(n as f64 * 0.01, 0.01), Status::Ok);
    }
    let definition = Definition::<MassSpring>::new();
    let bytes = state::serialize(&definition, &i.get_fmu_state());
    let back = state::deserialize(&definition, &bytes).unwrap();
    assert_eq!(state::serialize(&definition, &back), bytes);
    let (mut fresh, _) = instance::<MassSpring>();
    fresh.set_fmu_state(&back).expect("a co-simulation state");
    for n in 10..20 {
        assert_eq!(i.do_step(n as f64 * 0.01, 0.01), Status::Ok);
        assert_eq!(fresh.do_step(n as f64 * 0.01, 0.01), Status::Ok);
    }
    assert_eq!(real(&mut i, "x").to_bits(), real(&mut fresh, "x").to_bits());
    for at in 0..bytes.len() {
        for bit in 0..8 {
            let mut damaged = bytes.clone();
            damaged[at] ^= 1 << bit;
            assert!(state::deserialize(&definition, &damaged).is_err(), "flip of bit {bit} at byte {at} was accepted");
        }
    }
    for cut in [0, 7, bytes.len() - 1] {
        assert!(state::deserialize(&definition, &bytes[..cut]).is_err(), "cut at {cut}");
    }
    assert!(state::deserialize(&Definition::<Gain>::new(), &bytes).unwrap_err().contains("another FMU"));
}

#[test]
fn get_after_set_recomputes_direct_feedthrough() {
    let (mut i, _) = instance::<Gain>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.set("fmi2SetReal", &[vr::<Gain>("u")], vec![Value::Real(1.5)]);
    assert_eq!(real(&mut i, "y"), 3.0);
}

#[test]
fn the_example_description_is_sound() {
    fmi_export::testing::assert_description_is_sound::<MassSpring, Gain>();
    fmi_export::testing::assert_description_is_sound::<fmi_export::example::WideIntegers, Gain>();
    fmi_export::testing::assert_description_is_sound::<fmi_export::example::BouncingBall, Gain>();
    fmi_export::testing::assert_description_is_sound::<fmi_export::example::Robertson, Gain>();
    fmi_export::testing::assert_description_is_sound::<fmi_export::example::Stair, Gain>();
}

#[test]
fn the_examples_outputs_depend_on_no_input_they_do_not_declare() {
    use fmi_export::example::{BouncingBall, Passthrough, Stair, WideIntegers};
    use fmi_export::testing::assert_outputs_depend_only_on_declared_inputs;
    assert_outputs_depend_only_on_declared_inputs::<MassSpring>();
    assert_outputs_depend_only_on_declared_inputs::<Passthrough>();
    assert_outputs_depend_only_on_declared_inputs::<BouncingBall>();
    assert_outputs_depend_only_on_declared_inputs::<Stair>();
    assert_outputs_depend_only_on_declared_inputs::<WideIntegers>();
    assert_outputs_depend_only_on_declared_inputs::<Gain>();
    use fmi_export::testing::assert_initial_unknowns_depend_only_on_declared_knowns as initially;
    initially::<MassSpring>();
    initially::<Passthrough>();
    initially::<BouncingBall>();
    initially::<Stair>();
    initially::<WideIntegers>();
    initially::<Gain>();
}

/// Gain's output without its declared dependency: Set then leaves it stale, which the check must catch.
#[derive(Debug, Clone)]
struct Undeclared(Gain);

impl Model for Undeclared {
    type Vars = (usize, usize);
    const INFO: ModelInfo = ModelInfo { model_identifier: "Undeclared", ..Gain::INFO };
    fn declare(t: &mut TableBuilder) -> (usize, usize) {
        let u = t.input("u", 0.0, None, "input");
        (u, t.output("y", None, "2 u, its dependency on u not declared", &[]))
    }
    fn build(values: &Values, vars: &(usize, usize)) -> Result<Self, String> {
        Gain::build(values, vars).map(Undeclared)
    }
    fn update_outputs(&mut self, values: &mut Values, vars: &(usize, usize), time: f64) -> Result<(), String> {
        self.0.update_outputs(values, vars, time)
    }
    fn do_step(&mut self, values: &Values, vars: &(usize, usize), time: f64, h: f64) -> Result<(), StepError> {
        self.0.do_step(values, vars, time, h)
    }
    fn save_state(&self, out: &mut Vec<f64>) {
        self.0.save_state(out)
    }
    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.0.load_state(state)
    }
}

#[test]
#[should_panic(expected = "output y changes with input u")]
fn an_output_computed_from_an_undeclared_input_is_caught() {
    fmi_export::testing::assert_outputs_depend_only_on_declared_inputs::<Undeclared>();
}
