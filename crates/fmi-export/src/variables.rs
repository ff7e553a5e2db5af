//! The variable table: the one source of truth for a model's variables. The instance dispatches Get/Set
//! through it and [`super::description`] writes modelDescription.xml from it. Value references are the
//! table indices, unique across types.

/// The standard's causalities and variabilities, shared with the master; a model declares parameters, inputs and
/// outputs, plus local variables and the derivatives of continuous states (the [`TableBuilder`] offers no other).
pub use fmi2_sys::scalar::{Causality, Variability};

/// The type of a variable: FMI 2.0's four, and FMI 3.0's 64-bit integers, which FMI 2.0 has no type for (a
/// model that declares one is an FMI 3.0 FMU only: [`crate::Definition::model_description`] says so).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// FMI 2.0 Real, FMI 3.0 Float64.
    Real,
    /// FMI 2.0 Integer, FMI 3.0 Int32.
    Integer,
    Boolean,
    String,
    /// FMI 3.0 Int64.
    Int64,
    /// FMI 3.0 UInt64.
    UInt64,
}

impl VarType {
    /// The FMI 2.0 element name, where FMI 2.0 has the type.
    pub fn fmi2_name(self) -> Option<&'static str> {
        match self {
            VarType::Real => Some("Real"),
            VarType::Integer => Some("Integer"),
            VarType::Boolean => Some("Boolean"),
            VarType::String => Some("String"),
            VarType::Int64 | VarType::UInt64 => None,
        }
    }

    /// The name messages use: FMI 2.0's where it has the type, FMI 3.0's otherwise.
    pub fn name(self) -> &'static str {
        self.fmi2_name().unwrap_or(self.fmi3_name())
    }

    /// The FMI 3.0 element name.
    pub fn fmi3_name(self) -> &'static str {
        match self {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Int64 => "Int64",
            VarType::UInt64 => "UInt64",
        }
    }
}

/// A value of one of the types.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
    Int64(i64),
    UInt64(u64),
}

impl Value {
    pub fn var_type(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
            Value::String(_) => VarType::String,
            Value::Int64(_) => VarType::Int64,
            Value::UInt64(_) => VarType::UInt64,
        }
    }

    /// As modelDescription.xml writes it (a Real with [`crate::description::format_real`]).
    pub fn attribute(&self) -> String {
        match self {
            Value::Real(r) => super::description::format_real(*r),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
            Value::String(s) => s.clone(),
            Value::Int64(i) => i.to_string(),
            Value::UInt64(u) => u.to_string(),
        }
    }

    /// Whether the value lies outside `min`..`max` (compared exactly: a 64-bit integer is not rounded to an f64).
    pub fn outside(&self, min: Option<f64>, max: Option<f64>) -> bool {
        let below = |m: f64| match self {
            Value::Real(x) => *x < m,
            Value::Integer(i) => (*i as f64) < m,
            Value::Int64(i) => (*i as i128) < m.ceil() as i128,
            Value::UInt64(u) => (*u as i128) < m.ceil() as i128,
            Value::Boolean(_) | Value::String(_) => false,
        };
        let above = |m: f64| match self {
            Value::Real(x) => *x > m,
            Value::Integer(i) => (*i as f64) > m,
            Value::Int64(i) => (*i as i128) > m.floor() as i128,
            Value::UInt64(u) => (*u as i128) > m.floor() as i128,
            Value::Boolean(_) | Value::String(_) => false,
        };
        min.is_some_and(below) || max.is_some_and(above)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    /// The start value for parameters and inputs; for outputs only the type (no start is written).
    pub start: Value,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs and state derivatives: the value references of the inputs and continuous states it depends
    /// on directly (the knowns of model exchange; at a co-simulation communication point only the inputs count).
    pub dependencies: Vec<usize>,
    /// For a state derivative: the value reference of its state.
    pub derivative_of: Option<usize>,
}

impl Variable {
    pub fn var_type(&self) -> VarType {
        self.start.var_type()
    }
}

/// Builds a table; each declaration returns the new variable's value reference.
/// An array of FMI 3.0: the consecutive scalars `name[1]`..`name[len]` of one causality, variability, type, unit
/// and range. FMI 2.0 sees the scalars; FMI 3.0 sees one variable with `<Dimension start="len"/>`, whose value
/// reference is that of its first element.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    pub name: String,
    pub description: String,
    /// The value reference of the first element.
    pub first: usize,
    pub len: usize,
}

impl Array {
    pub fn elements(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.len
    }
}

#[derive(Debug, Default, Clone)]
pub struct TableBuilder {
    variables: Vec<Variable>,
    arrays: Vec<Array>,
    event_indicators: usize,
}

impl TableBuilder {
    fn push(&mut self, v: Variable) -> usize {
        assert!(!self.variables.iter().any(|w| w.name == v.name), "variable {} declared twice", v.name);
        self.variables.push(v);
        self.variables.len() - 1
    }

    fn declare(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        start: Value,
        unit: Option<&'static str>,
        description: &str,
    ) -> usize {
        self.push(Variable {
            name: name.into(),
            description: description.into(),
            causality,
            variability,
            start,
            unit,
            min: None,
            max: None,
            dependencies: vec![],
            derivative_of: None,
        })
    }

    /// A fixed Real parameter.
    pub fn parameter(&mut self, name: &str, start: f64, unit: Option<&'static str>, description: &str) -> usize {
        self.declare(name, Causality::Parameter, Variability::Fixed, Value::Real(start), unit, description)
    }

    /// A fixed parameter of another type (Integer, Boolean or String).
    pub fn parameter_of(&mut self, name: &str, start: Value, description: &str) -> usize {
        self.declare(name, Causality::Parameter, Variability::Fixed, start, None, description)
    }

    /// A continuous Real input with its start value.
    pub fn input(&mut self, name: &str, start: f64, unit: Option<&'static str>, description: &str) -> usize {
        self.declare(name, Causality::Input, Variability::Continuous, Value::Real(start), unit, description)
    }

    /// A discrete input of any type (Integer, Boolean, or a discrete Real): model exchange takes it in event mode.
    pub fn input_of(&mut self, name: &str, start: Value, description: &str) -> usize {
        self.declare(name, Causality::Input, Variability::Discrete, start, None, description)
    }

    /// A calculated output that depends directly on the inputs `dependencies`.
    pub fn output(
        &mut self,
        name: &str,
        unit: Option<&'static str>,
        description: &str,
        dependencies: &[usize],
    ) -> usize {
        let vr = self.declare(name, Causality::Output, Variability::Continuous, Value::Real(0.0), unit, description);
        self.variables[vr].dependencies = dependencies.to_vec();
        vr
    }

    /// A discrete output of another type.
    pub fn output_of(&mut self, name: &str, start: Value, description: &str, dependencies: &[usize]) -> usize {
        let vr = self.declare(name, Causality::Output, Variability::Discrete, start, None, description);
        self.variables[vr].dependencies = dependencies.to_vec();
        vr
    }

    /// A local Real variable that the model computes (for example a continuous state that is not an output).
    pub fn local(&mut self, name: &str, unit: Option<&'static str>, description: &str) -> usize {
        self.declare(name, Causality::Local, Variability::Continuous, Value::Real(0.0), unit, description)
    }

    /// Declares the Real variable `state` a continuous state of model exchange and returns the value reference
    /// of its derivative `der(<state>)`, which depends directly on the inputs and states `dependencies`. The
    /// order of these declarations is the order of the state vector (fmi2GetContinuousStates and the model's
    /// [`crate::Model::continuous_states`]).
    pub fn state_derivative(
        &mut self,
        state: usize,
        unit: Option<&'static str>,
        description: &str,
        dependencies: &[usize],
    ) -> usize {
        let of = &self.variables[state];
        assert!(
            of.var_type() == VarType::Real && of.variability == Variability::Continuous,
            "state {} must be a continuous Real",
            of.name
        );
        assert!(
            !self.variables.iter().any(|v| v.derivative_of == Some(state)),
            "state {} has a derivative already",
            of.name
        );
        let name = format!("der({})", of.name);
        let vr = self.declare(&name, Causality::Local, Variability::Continuous, Value::Real(0.0), unit, description);
        self.variables[vr].dependencies = dependencies.to_vec();
        self.variables[vr].derivative_of = Some(state);
        vr
    }

    /// Declares the array `name` of `K` elements, each declared by `declare(builder, "name[i]", i - 1)`: FMI 2.0
    /// scalars `name[1]`..`name[K]`, one FMI 3.0 array. The elements must agree in everything but description,
    /// start and dependencies (a bug in a model's table otherwise, so it panics).
    pub fn array<const K: usize>(
        &mut self,
        name: &str,
        description: &str,
        declare: impl FnMut(&mut Self, &str, usize) -> usize,
    ) -> [usize; K] {
        let vrs = self.array_of(name, description, K, declare);
        std::array::from_fn(|i| vrs[i])
    }

    /// [`TableBuilder::array`] with a length known only at run time (a configured model's).
    pub fn array_of(
        &mut self,
        name: &str,
        description: &str,
        len: usize,
        mut declare: impl FnMut(&mut Self, &str, usize) -> usize,
    ) -> Vec<usize> {
        let vrs: Vec<usize> = (0..len).map(|i| declare(self, &format!("{name}[{}]", i + 1), i)).collect();
        let first = &self.variables[vrs[0]];
        for (i, &vr) in vrs.iter().enumerate() {
            let v = &self.variables[vr];
            assert_eq!(vr, vrs[0] + i, "the elements of array {name} must be declared one after another");
            assert!(
                v.causality == first.causality
                    && v.variability == first.variability
                    && v.var_type() == first.var_type()
                    && v.unit == first.unit
                    && v.min == first.min
                    && v.max == first.max,
                "the elements of array {name} differ in causality, variability, type, unit or range"
            );
        }
        self.arrays.push(Array { name: name.into(), description: description.into(), first: vrs[0], len });
        vrs
    }

    /// Declares `n` event indicators (the model's [`crate::Model::event_indicators`] computes them).
    pub fn event_indicators(&mut self, n: usize) {
        self.event_indicators = n;
    }

    /// What output or state derivative `vr` depends on directly, as declared so far.
    pub fn dependencies_of(&self, vr: usize) -> &[usize] {
        &self.variables[vr].dependencies
    }

    /// Sets what output or state derivative `vr` depends on directly (for a dependency declared after it).
    pub fn dependencies(&mut self, vr: usize, dependencies: &[usize]) {
        self.variables[vr].dependencies = dependencies.to_vec();
    }

    /// Makes parameter `vr` tunable: it may then be set between steps, and the model is rebuilt keeping its state.
    pub fn tunable(&mut self, vr: usize) {
        assert_eq!(self.variables[vr].causality, Causality::Parameter, "only parameters are tunable");
        self.variables[vr].variability = Variability::Tunable;
    }

    /// Sets min and max of the variable `vr`.
    pub fn range(&mut self, vr: usize, min: Option<f64>, max: Option<f64>) {
        self.variables[vr].min = min;
        self.variables[vr].max = max;
    }

    pub fn finish(self) -> Table {
        let states = self.variables.iter().filter_map(|v| v.derivative_of).collect();
        let derivatives =
            self.variables.iter().enumerate().filter(|(_, v)| v.derivative_of.is_some()).map(|(vr, _)| vr);
        let mut arrays = self.arrays;
        arrays.extend(derivative_arrays(&self.variables, &arrays));
        arrays.sort_by_key(|a| a.first);
        Table {
            derivatives: derivatives.collect(),
            states,
            arrays,
            event_indicators: self.event_indicators,
            variables: self.variables,
        }
    }
}

/// The derivatives of an array of states, declared one after another in the array's order, are an array too:
/// `der(q)` of `q`.
fn derivative_arrays(variables: &[Variable], arrays: &[Array]) -> Vec<Array> {
    let mut found = vec![];
    for a in arrays {
        let Some(first) = variables.iter().position(|v| v.derivative_of == Some(a.first)) else { continue };
        let consecutive = a
            .elements()
            .enumerate()
            .all(|(i, state)| variables.get(first + i).is_some_and(|d| d.derivative_of == Some(state)));
        if consecutive {
            found.push(Array {
                name: format!("der({})", a.name),
                description: format!("d{}/dt", a.name),
                first,
                len: a.len,
            });
        }
    }
    found
}

/// A model's variables and what model exchange needs to know of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub variables: Vec<Variable>,
    /// The value reference of each continuous state, in state-vector order.
    pub states: Vec<usize>,
    /// The value reference of each state's derivative, in the same order.
    pub derivatives: Vec<usize>,
    /// The arrays of FMI 3.0, in value-reference order.
    pub arrays: Vec<Array>,
    pub event_indicators: usize,
}

impl Table {
    /// The knowns of initialization that the initial unknown `vr` (an output, or a local state or derivative)
    /// depends on, sorted: every parameter (the model is built from them), and the inputs it depends on
    /// directly, or every input when the model's initialization reads its inputs ([`crate::Model::INITIALIZATION_READS_INPUTS`]).
    pub fn initial_dependencies(&self, vr: usize, reads_inputs: bool) -> Vec<usize> {
        let is = |c: Causality| move |&k: &usize| self.variables[k].causality == c;
        let mut knowns: Vec<usize> = (0..self.variables.len()).filter(is(Causality::Parameter)).collect();
        if reads_inputs {
            knowns.extend((0..self.variables.len()).filter(is(Causality::Input)));
        } else {
            knowns.extend(self.variables[vr].dependencies.iter().copied().filter(is(Causality::Input)));
        }
        knowns.sort_unstable();
        knowns.dedup();
        knowns
    }
}

impl Table {
    /// The first variable of a type FMI 2.0 does not have (the table then has no FMI 2.0 description).
    pub fn fmi3_only(&self) -> Option<&Variable> {
        self.variables.iter().find(|v| v.var_type().fmi2_name().is_none())
    }
}

impl std::ops::Deref for Table {
    type Target = [Variable];
    fn deref(&self) -> &[Variable] {
        &self.variables
    }
}

impl std::ops::DerefMut for Table {
    fn deref_mut(&mut self) -> &mut [Variable] {
        &mut self.variables
    }
}

/// The current values of all variables, indexed by value reference. The Reals, nearly every value a model
/// has and the ones every step reads and writes, live in a plain `f64` array beside the others, so that
/// reading or writing one is an index (the slot of a Real in `others` only records its type).
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    reals: Vec<f64>,
    others: Vec<Value>,
}

impl Values {
    pub fn from_starts(table: &[Variable]) -> Self {
        let reals = table.iter().map(|v| if let Value::Real(x) = v.start { x } else { 0.0 }).collect();
        let others = table
            .iter()
            .map(|v| if let Value::Real(_) = v.start { Value::Real(0.0) } else { v.start.clone() })
            .collect();
        Values { reals, others }
    }

    /// How many variables there are.
    pub fn len(&self) -> usize {
        self.others.len()
    }

    pub fn is_empty(&self) -> bool {
        self.others.is_empty()
    }

    /// The value at `vr` (a copy; a String is cloned).
    pub fn value(&self, vr: usize) -> Value {
        self.with_value(vr, Value::clone)
    }

    /// Hands the value at `vr` to `f` without copying a String.
    #[inline]
    pub(crate) fn with_value<R>(&self, vr: usize, f: impl FnOnce(&Value) -> R) -> R {
        match &self.others[vr] {
            Value::Real(_) => f(&Value::Real(self.reals[vr])),
            other => f(other),
        }
    }

    /// Stores `value` at `vr`, whose type it has (checked by the caller against the table).
    #[inline]
    pub(crate) fn store(&mut self, vr: usize, value: Value) {
        match value {
            Value::Real(x) => self.reals[vr] = x,
            other => self.others[vr] = other,
        }
    }

    /// The Real at `vr`. A model that reads another type's variable as a Real has a bug in its own table: debug
    /// builds (every test) panic on it; release builds read the Real store, which for it holds 0.
    #[inline]
    pub fn real(&self, vr: usize) -> f64 {
        debug_assert!(
            matches!(self.others[vr], Value::Real(_)),
            "value reference {vr} is {:?}, not Real",
            self.others[vr]
        );
        self.reals[vr]
    }

    #[inline]
    pub fn integer(&self, vr: usize) -> i32 {
        match self.others[vr] {
            Value::Integer(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not Integer"),
        }
    }

    /// The FMI 3.0 Int64 at `vr`.
    #[inline]
    pub fn int64(&self, vr: usize) -> i64 {
        match self.others[vr] {
            Value::Int64(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not Int64"),
        }
    }

    /// The FMI 3.0 UInt64 at `vr`.
    #[inline]
    pub fn uint64(&self, vr: usize) -> u64 {
        match self.others[vr] {
            Value::UInt64(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not UInt64"),
        }
    }

    #[inline]
    pub fn boolean(&self, vr: usize) -> bool {
        match self.others[vr] {
            Value::Boolean(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not Boolean"),
        }
    }

    pub fn string(&self, vr: usize) -> &str {
        match &self.others[vr] {
            Value::String(v) => v,
            other => panic!("value reference {vr} is {other:?}, not String"),
        }
    }

    /// Writes the Real at `vr`; as [`Values::real`], a type mismatch panics in debug builds.
    #[inline]
    pub fn set_real(&mut self, vr: usize, v: f64) {
        debug_assert!(
            matches!(self.others[vr], Value::Real(_)),
            "value reference {vr} is {:?}, not Real",
            self.others[vr]
        );
        self.reals[vr] = v;
    }

    #[inline]
    pub fn set_integer(&mut self, vr: usize, v: i32) {
        match &mut self.others[vr] {
            Value::Integer(x) => *x = v,
            other => panic!("value reference {vr} is {other:?}, not Integer"),
        }
    }

    #[inline]
    pub fn set_int64(&mut self, vr: usize, v: i64) {
        match &mut self.others[vr] {
            Value::Int64(x) => *x = v,
            other => panic!("value reference {vr} is {other:?}, not Int64"),
        }
    }

    #[inline]
    pub fn set_uint64(&mut self, vr: usize, v: u64) {
        match &mut self.others[vr] {
            Value::UInt64(x) => *x = v,
            other => panic!("value reference {vr} is {other:?}, not UInt64"),
        }
    }

    #[inline]
    pub fn set_boolean(&mut self, vr: usize, v: bool) {
        match &mut self.others[vr] {
            Value::Boolean(x) => *x = v,
            other => panic!("value reference {vr} is {other:?}, not Boolean"),
        }
    }
}

/// What a Set may do to a variable, from its causality and variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Settable {
    Input,
    FixedParameter,
    TunableParameter,
    /// An output or a local variable: the model calculates it.
    Calculated,
}

/// One variable as Get and Set check it, read once from the table so that a call's per-value work is a lookup
/// (the table's variables hold names, strings and dependency lists the hot path never needs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Access {
    pub ty: VarType,
    pub settable: Settable,
    /// A state derivative (computed only when a Get asks for one).
    pub derivative: bool,
    /// The variable has a min or a max a Set is checked against.
    pub ranged: bool,
    /// Some output depends on it directly: setting it makes the outputs out of date (a parameter always does).
    pub feeds_outputs: bool,
}

impl Access {
    pub(crate) fn of_table(table: &Table) -> Vec<Access> {
        let mut feeds = vec![false; table.len()];
        for v in table.iter().filter(|v| v.causality == Causality::Output) {
            for &d in &v.dependencies {
                feeds[d] = true;
            }
        }
        table
            .iter()
            .zip(feeds)
            .map(|(v, feeds_outputs)| Access {
                ty: v.var_type(),
                settable: match (v.causality, v.variability) {
                    (Causality::Input, _) => Settable::Input,
                    (Causality::Parameter, Variability::Tunable) => Settable::TunableParameter,
                    (Causality::Parameter, _) => Settable::FixedParameter,
                    _ => Settable::Calculated,
                },
                derivative: v.derivative_of.is_some(),
                ranged: v.min.is_some() || v.max.is_some(),
                feeds_outputs: feeds_outputs || v.causality == Causality::Parameter,
            })
            .collect()
    }
}
