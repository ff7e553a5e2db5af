//! Helpers for testing a model through the export layer without a C master: an [`Instance`] whose log is
//! kept in memory, value references by name, and the check that a checked-in modelDescription.xml is what the
//! variable table generates.

use std::cell::RefCell;
use std::rc::Rc;

use crate::instance::{Instance, Interface, Status, Version};
use crate::{Definition, Model, Value, VarType};

/// Every message an instance logged: (status, category, message).
pub type Log = Rc<RefCell<Vec<(Status, String, String)>>>;

/// A fresh co-simulation instance of `M` named "test", logging off, no resources, its log kept in the returned
/// [`Log`].
pub fn instance<M: Model>() -> (Instance<M>, Log) {
    instance_for::<M>(Interface::CoSimulation)
}

/// [`instance`] for the given interface.
pub fn instance_for<M: Model>(interface: Interface) -> (Instance<M>, Log) {
    instance_of::<M>(interface, Version::Fmi2)
}

/// [`instance`] for the given interface and standard.
pub fn instance_of<M: Model>(interface: Interface, version: Version) -> (Instance<M>, Log) {
    let log: Log = Rc::default();
    let sink = log.clone();
    let i = Instance::<M>::new(
        Definition::<M>::new(),
        "test",
        interface,
        version,
        false,
        None,
        Box::new(move |s, c, m| sink.borrow_mut().push((s, c.to_owned(), m.to_owned()))),
    );
    (i, log)
}

/// The value reference of `M`'s variable `name`.
///
/// # Panics
/// When `M` has no such variable.
pub fn vr<M: Model>(name: &str) -> u32 {
    Definition::<M>::new()
        .table
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::info().model_identifier)) as u32
}

/// The current value of the Real variable `name`.
///
/// # Panics
/// When the variable is not a Real or Get fails.
pub fn real<M: Model>(i: &mut Instance<M>, name: &str) -> f64 {
    match i.get("get", &[vr::<M>(name)], VarType::Real).unwrap_or_else(|s| panic!("get {name}: {s:?}"))[0] {
        Value::Real(x) => x,
        _ => unreachable!("get with VarType::Real returns Reals"),
    }
}

/// Checks that the file at `path` is exactly the FMI 2.0 description `M`'s table generates, and `fmi3/<same
/// name>` beside it the FMI 3.0 one.
///
/// # Panics
/// When a file is missing or differs, with how to regenerate it.
pub fn assert_description_checked_in<M: Model>(path: &std::path::Path, regenerate: &str) {
    let definition = Definition::<M>::new();
    let fmi3 = path.parent().expect("a file has a folder").join("fmi3").join(path.file_name().expect("a file name"));
    let fmi2 = definition.model_description();
    if let Err(why) = &fmi2 {
        assert!(!path.exists(), "{} is checked in, but {why}", path.display());
    }
    for (path, generated) in [(path, fmi2.ok()), (&fmi3, Some(definition.model_description_fmi3()))] {
        let Some(generated) = generated else { continue };
        let on_disk = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(on_disk == generated, "{} is stale: {regenerate}", path.display());
    }
}

/// Checks what every generated description must satisfy: the GUID is a fingerprint of the description (the
/// description carries it, and changing one variable's text changes it, as does being another model `Other`),
/// every unit used is defined, every state derivative's unit is its state's per second
/// ([`assert_derivative_units_are_state_units_per_second`]), there is no empty `<InitialUnknowns/>`, and no
/// output has a start value.
///
/// # Panics
/// On the first property that fails.
pub fn assert_description_is_sound<M: Model, Other: Model>() {
    assert_derivative_units_are_state_units_per_second::<M>();
    let ours = Definition::<M>::new();
    // A model of FMI 3.0 types only has no FMI 2.0 description to check: its FMI 3.0 one is checked below.
    let xml = ours.model_description().unwrap_or_default();
    assert_ne!(ours.guid(), Definition::<Other>::new().guid(), "two models share a GUID");
    if !xml.is_empty() {
        assert!(xml.contains(&format!("guid=\"{}\"", ours.guid())));
        let mut changed = Definition::<M>::new();
        changed.table[0].description.push('!');
        assert_ne!(
            crate::description::fingerprint(&crate::description::write::<M>(&changed.table, "")),
            ours.guid(),
            "the GUID ignores a variable's text"
        );
        assert!(!xml.contains("<InitialUnknowns/>"));
    }
    let token = ours.instantiation_token();
    assert_ne!(token, Definition::<Other>::new().instantiation_token(), "two models share an instantiationToken");
    if !xml.is_empty() {
        assert_ne!(token, ours.guid(), "the FMI 3.0 token is the FMI 2.0 GUID");
    }
    let xml3 = ours.model_description_fmi3();
    assert!(xml3.contains(&format!("instantiationToken=\"{token}\"")));
    for unit in xml3.split(" unit=\"").skip(1).map(|s| &s[..s.find('"').expect("a closing quote")]) {
        assert!(xml3.contains(&format!("<Unit name=\"{unit}\">")), "FMI 3.0: unit {unit} is not in UnitDefinitions");
    }
    for unit in xml.split("unit=\"").skip(1).map(|s| &s[..s.find('"').expect("a closing quote")]) {
        assert!(xml.contains(&format!("<Unit name=\"{unit}\">")), "unit {unit} is not in UnitDefinitions");
    }
    for block in xml.split("<ScalarVariable").skip(1) {
        if block.contains("causality=\"output\"") {
            assert!(
                !block.split("</ScalarVariable>").next().expect("split yields one part").contains("start="),
                "{block}"
            );
        }
    }
}

/// Checks that every state derivative's unit is its state's per second, in SI base units (`rad/s2` for the
/// derivative of a `rad/s` state, `A` for an `A.s` one, `1/s` for a dimensionless state's, which has no unit).
///
/// # Panics
/// On the first derivative whose unit is not its state's over time, naming both.
pub fn assert_derivative_units_are_state_units_per_second<M: Model>() {
    let definition = Definition::<M>::new();
    let table = &definition.table;
    for (&state, &derivative) in table.states.iter().zip(&table.derivatives) {
        let (x, dx) = (&table[state], &table[derivative]);
        // No unit: a dimensionless quantity (whose derivative is then in 1/s).
        let exponents = |v: &crate::Variable| match v.unit {
            None => [0; 5],
            Some(unit) => {
                crate::description::unit_exponents(unit).unwrap_or_else(|| panic!("unit {unit} is not defined"))
            }
        };
        let mut per_second = exponents(x);
        per_second[2] -= 1;
        assert_eq!(
            exponents(dx),
            per_second,
            "{}: {} is in {}, but its state {} is in {}",
            M::info().model_identifier,
            dx.name,
            dx.unit.unwrap_or("no unit"),
            x.name,
            x.unit.unwrap_or("no unit")
        );
    }
}

/// The allowed-state masks: fmi2DoStep before initialization is refused with the standard's "Illegal call
/// sequence", logged as an error, and changes nothing; initialization then proceeds.
///
/// # Panics
/// When any of that does not hold.
pub fn assert_illegal_calls_are_refused_without_changing_state<M: Model>() {
    use crate::instance::states;
    let (mut i, log) = instance::<M>();
    assert!(!i.allowed("fmi2DoStep", states::STEP_COMPLETE));
    assert_eq!(i.state(), states::INSTANTIATED);
    let (status, category, message) = log.borrow().last().cloned().expect("the refusal is logged");
    assert_eq!(
        (status, category.as_str(), message.as_str()),
        (Status::Error, "logStatusError", "fmi2DoStep: Illegal call sequence.")
    );
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.state(), states::STEP_COMPLETE);
}

/// FMU-state serialization: an initialized instance is run by `run(instance, steps)` over steps 0..10 (setting
/// its inputs and stepping), its state serialized, deserialized and set into a fresh instance; both then run
/// steps 10..20 and end with bit-identical Real `observed`. Truncated bytes, a flipped bit and another model's
/// definition (`Other`) are refused.
///
/// # Panics
/// When any of that does not hold.
pub fn assert_state_round_trips<M: Model, Other: Model>(
    run: impl Fn(&mut Instance<M>, std::ops::Range<usize>),
    observed: &str,
) {
    let (mut i, _) = instance::<M>();
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    run(&mut i, 0..10);
    let definition = Definition::<M>::new();
    let bytes = crate::state::serialize(&definition, &i.get_fmu_state());
    let back = crate::state::deserialize(&definition, &bytes).expect("its own state deserializes");
    assert_eq!(crate::state::serialize(&definition, &back), bytes);
    let (mut fresh, _) = instance::<M>();
    fresh.set_fmu_state(&back).expect("a state of the same interface");
    run(&mut i, 10..20);
    run(&mut fresh, 10..20);
    assert_eq!(real(&mut i, observed).to_bits(), real(&mut fresh, observed).to_bits());
    for cut in [0, 7, 20, bytes.len() - 1] {
        assert!(crate::state::deserialize(&definition, &bytes[..cut]).is_err(), "cut at {cut}");
    }
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 0x10;
    assert!(crate::state::deserialize(&definition, &flipped)
        .err()
        .expect("a flipped bit is refused")
        .contains("checksum"));
    let other = Definition::<Other>::new();
    assert!(crate::state::deserialize(&other, &bytes)
        .err()
        .expect("another model's state is refused")
        .contains("another FMU"));
}

/// Setting an input leaves the outputs as they are unless some output declares a dependency on it (the Set
/// skips recomputing them): that is only right if the declarations are complete. After initialization and one
/// step, each input in turn is set to a new value, and every output then read equals the outputs recomputed
/// from scratch.
///
/// # Panics
/// On the first output that the model computes from an input it does not declare, naming both.
pub fn assert_outputs_depend_only_on_declared_inputs<M: Model>() {
    use crate::variables::Causality;
    let definition = Definition::<M>::new();
    let table = &definition.table;
    let outputs: Vec<u32> =
        (0..table.len()).filter(|&vr| table[vr].causality == Causality::Output).map(|vr| vr as u32).collect();
    let read = |i: &mut Instance<M>| -> Vec<Value> {
        outputs
            .iter()
            .map(|&o| i.get("get", &[o], table[o as usize].var_type()).expect("outputs can be read").remove(0))
            .collect()
    };
    let (mut i, _) = instance::<M>();
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(M::info().start_time, M::info().step_size), Status::Ok);
    read(&mut i);
    for input in (0..table.len()).filter(|&vr| table[vr].causality == Causality::Input) {
        let changed = nudged(&i.get("get", &[input as u32], table[input].var_type()).expect("inputs can be read")[0]);
        if i.set("set", &[input as u32], vec![changed]) != Status::Ok {
            continue;
        }
        let kept = read(&mut i);
        i.core.outputs_stale = true;
        let recomputed = read(&mut i);
        for ((&o, a), b) in outputs.iter().zip(&kept).zip(&recomputed) {
            let same = match (a, b) {
                (Value::Real(x), Value::Real(y)) => x.to_bits() == y.to_bits(),
                _ => a == b,
            };
            assert!(
                same,
                "{}: output {} changes with input {} ({a:?} kept, {b:?} recomputed) but does not declare it",
                M::info().model_identifier,
                table[o as usize].name,
                table[input].name
            );
        }
    }
}

/// Another value of the same type, near `v` (an integer one more, or one less at its type's largest).
fn nudged(v: &Value) -> Value {
    match *v {
        Value::Real(x) => Value::Real(x + 0.25 * (1.0 + x.abs())),
        Value::Integer(n) => Value::Integer(n.checked_add(1).unwrap_or_else(|| n - 1)),
        Value::Int64(n) => Value::Int64(n.checked_add(1).unwrap_or_else(|| n - 1)),
        Value::UInt64(n) => Value::UInt64(n.checked_add(1).unwrap_or_else(|| n - 1)),
        Value::Boolean(b) => Value::Boolean(!b),
        Value::String(ref s) => Value::String(format!("{s}!")),
    }
}

/// Checks that `<InitialUnknowns>` declares every input an initial unknown reads: for each input in turn, a
/// fresh model-exchange instance is initialized with that input changed, and every initial unknown (the
/// outputs, the local states and derivatives) that then differs from an initialization without the change must
/// list the input in [`crate::variables::Table::initial_dependencies`]. Parameters are all declared, so only
/// inputs are tried.
///
/// # Panics
/// On the first initial unknown that reads an input it does not declare, naming both.
pub fn assert_initial_unknowns_depend_only_on_declared_knowns<M: Model>() {
    use crate::variables::Causality;
    let definition = Definition::<M>::new();
    let table = &definition.table;
    let mut unknowns: Vec<usize> = (0..table.len()).filter(|&vr| table[vr].causality == Causality::Output).collect();
    unknowns
        .extend(table.states.iter().chain(&table.derivatives).filter(|&&vr| table[vr].causality == Causality::Local));
    let initialized = |change: Option<(usize, Value)>| -> Vec<Value> {
        let (mut i, _) = instance_for::<M>(Interface::ModelExchange);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        if let Some((input, value)) = change {
            assert_eq!(i.set("set", &[input as u32], vec![value]), Status::Ok, "input {}", table[input].name);
        }
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        unknowns
            .iter()
            .map(|&u| i.get("get", &[u as u32], table[u].var_type()).expect("initial unknowns can be read").remove(0))
            .collect()
    };
    let baseline = initialized(None);
    for input in (0..table.len()).filter(|&vr| table[vr].causality == Causality::Input) {
        let changed = nudged(&table[input].start);
        let after = initialized(Some((input, changed)));
        for ((&u, a), b) in unknowns.iter().zip(&baseline).zip(&after) {
            let same = match (a, b) {
                (Value::Real(x), Value::Real(y)) => x.to_bits() == y.to_bits(),
                _ => a == b,
            };
            assert!(
                same || table.initial_dependencies(u, M::INITIALIZATION_READS_INPUTS).contains(&input),
                "{}: initial unknown {} changes with input {} ({a:?}, then {b:?}) but <InitialUnknowns> does not declare it",
                M::info().model_identifier,
                table[u].name,
                table[input].name
            );
        }
    }
}
