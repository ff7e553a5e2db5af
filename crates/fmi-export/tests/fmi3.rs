//! FMI 3.0 from the same table: how the layout groups a table's arrays and adds `time` and the event
//! indicators, the FMI 3.0 description of the example models, and an instance that logs FMI 3.0 names.

use fmi_export::example::{BouncingBall as Ball, MassSpring};
use fmi_export::fmi3::{Holds, Layout};
use fmi_export::instance::{Interface, Status, Version};
use fmi_export::testing::instance_of;
use fmi_export::{Definition, TableBuilder};

/// A table with a vector state and its derivatives, a vector input and a scalar output.
fn table() -> fmi_export::Table {
    let mut t = TableBuilder::default();
    let u: [usize; 3] = t.array("u", "three inputs", |t, n, _| t.input(n, 0.0, Some("N"), "an input"));
    let q: [usize; 2] = t.array("q", "two states", |t, n, _| t.output(n, Some("m"), "a state", &[]));
    t.output("y", None, "a sum", &u);
    for (k, &state) in q.iter().enumerate() {
        t.state_derivative(state, Some("m/s"), "dq/dt = u", &[u[k]]);
    }
    t.event_indicators(2);
    t.finish()
}

#[test]
fn the_layout_makes_arrays_of_declared_arrays_and_of_their_derivatives() {
    let table = table();
    let layout = Layout::of(&table);
    let names: Vec<(&str, u32, usize)> =
        layout.variables.iter().map(|v| (v.name.as_str(), v.value_reference, v.len())).collect();
    // time and the event indicators after the table's value references; an array has its first element's.
    assert_eq!(
        names,
        [("time", 8, 1), ("u", 0, 3), ("q", 3, 2), ("y", 5, 1), ("der(q)", 6, 2), ("eventIndicators", 9, 2)]
    );
    assert!(layout.variable(1).is_none(), "an element is no value reference of its own");
    assert_eq!(layout.scalar_refs(layout.variable(6).unwrap()), [6, 7]);
    assert_eq!(layout.owner(4).0.name, "q");
    assert_eq!(layout.owner(4).1, 1);
    assert_eq!(layout.variable(9).unwrap().holds, Holds::EventIndicators(2));
}

#[test]
#[should_panic(expected = "the elements of array v differ in causality, variability, type, unit or range")]
fn an_array_of_elements_that_differ_is_a_bug_in_the_table() {
    let mut t = TableBuilder::default();
    let _: [usize; 2] = t.array("v", "", |t, n, i| t.input(n, 0.0, Some(["N", "m"][i]), ""));
}

#[test]
fn the_fmi3_descriptions_of_the_examples_have_their_structure_and_a_fingerprint_token() {
    let ball = Definition::<Ball>::new();
    let xml = ball.model_description_fmi3();
    let token = ball.instantiation_token();
    assert!(xml.contains(&format!("instantiationToken=\"{token}\"")));
    assert_ne!(token, Definition::<MassSpring>::new().instantiation_token());
    for needle in [
        "fmiVersion=\"3.0\"",
        "<Float64 name=\"time\" valueReference=\"7\" description=\"simulation time\" causality=\"independent\"",
        "<ContinuousStateDerivative valueReference=\"5\" dependencies=\"1\"/>",
        "<EventIndicator valueReference=\"8\"/>",
        "hasEventMode=\"false\"",
        "needsCompletedIntegratorStep=\"false\"",
        "<Unit name=\"s\">",
    ] {
        assert!(xml.contains(needle), "{needle} not in\n{xml}");
    }
    let mut changed = Definition::<Ball>::new();
    changed.table[0].description.push('!');
    assert_ne!(changed.instantiation_token(), token, "the token ignores a variable's text");
}

#[test]
fn an_fmi3_instance_speaks_of_fmi3_functions() {
    let (mut i, log) = instance_of::<MassSpring>(Interface::CoSimulation, Version::Fmi3);
    assert_eq!(i.version(), Version::Fmi3);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, -1.0), Status::Error);
    let last = log.borrow().last().unwrap().2.clone();
    assert!(last.starts_with("fmi3DoStep: communicationStepSize = -1"), "{last}");
    let (mut me, log) = instance_of::<MassSpring>(Interface::ModelExchange, Version::Fmi3);
    assert_eq!(me.set_continuous_states(&[1.0]), Status::Error);
    let last = log.borrow().last().unwrap().2.clone();
    assert!(last.starts_with("fmi3SetContinuousStates: x has 1 elements"), "{last}");
    let mut dx = [0.0; 3];
    assert_eq!(me.get_derivatives(&mut dx), Status::Error);
    assert!(log.borrow().last().unwrap().2.starts_with("fmi3GetContinuousStateDerivatives: "));
}

#[test]
fn a_model_of_64_bit_integers_is_fmi3_only_and_carries_them_exactly() {
    use fmi_export::example::WideIntegers;
    use fmi_export::state::{deserialize, serialize};
    use fmi_export::{Value, VarType};
    let definition = Definition::<WideIntegers>::new();
    let refused = definition.model_description().unwrap_err();
    assert_eq!(refused, "base is of type UInt64, which FMI 2.0 does not have: WideIntegers is an FMI 3.0 FMU only");
    assert_eq!(definition.fmi2_refusal().as_deref(), Some(refused.as_str()));
    let xml = definition.model_description_fmi3();
    for needle in [
        "<UInt64 name=\"base\" valueReference=\"0\"",
        "start=\"9007199254740993\"",
        "<Int64 name=\"i64_in\" valueReference=\"3\"",
        "<Output valueReference=\"2\" dependencies=\"1\"/>",
    ] {
        assert!(xml.contains(needle), "{needle} not in\n{xml}");
    }

    let (mut i, log) = instance_of::<WideIntegers>(Interface::CoSimulation, Version::Fmi3);
    let get = |i: &mut fmi_export::instance::Instance<WideIntegers>, vr: u32, ty| {
        i.get("get", &[vr], ty).map(|v| v[0].clone())
    };
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(get(&mut i, 2, VarType::UInt64), Ok(Value::UInt64(WideIntegers::BASE)), "base + 0, not rounded");
    let largest = u64::MAX - WideIntegers::BASE;
    assert_eq!(i.set("set", &[1], vec![Value::UInt64(largest)]), Status::Ok);
    assert_eq!(i.set("set", &[3], vec![Value::Int64(i64::MIN)]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1), Status::Ok);
    assert_eq!(get(&mut i, 2, VarType::UInt64), Ok(Value::UInt64(u64::MAX)));
    assert_eq!(get(&mut i, 4, VarType::Int64), Ok(Value::Int64(i64::MIN)));

    // An FMU state keeps them exactly.
    let saved = serialize(i.definition(), &i.get_fmu_state());
    assert_eq!(i.set("set", &[3], vec![Value::Int64(7)]), Status::Ok);
    let restored = deserialize(i.definition(), &saved).unwrap();
    i.set_fmu_state(&restored).unwrap();
    assert_eq!(get(&mut i, 4, VarType::Int64), Ok(Value::Int64(i64::MIN)));

    // One more overflows: an error with the reason, not a wrapped sum.
    assert_eq!(i.set("set", &[1], vec![Value::UInt64(largest + 1)]), Status::Ok);
    assert_eq!(get(&mut i, 2, VarType::UInt64), Err(Status::Error));
    let last = log.borrow().last().unwrap().2.clone();
    assert!(
        last.contains(
            "u64_out = base + u64_in = 9007199254740993 + 18437736874454810623 exceeds UInt64's 18446744073709551615"
        ),
        "{last}"
    );
    let (mut i, _) = instance_of::<WideIntegers>(Interface::CoSimulation, Version::Fmi3);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(get(&mut i, 2, VarType::Integer), Err(Status::Error), "a UInt64 is not read as an Int32");
}
