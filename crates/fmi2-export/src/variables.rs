//! The variable table: the one source of truth for a model's variables. The instance dispatches Get/Set
//! through it and [`super::description`] writes modelDescription.xml from it. Value references are the
//! table indices, unique across types.

/// The standard's causalities and variabilities, shared with the master; a model declares parameters, inputs and
/// outputs (the [`TableBuilder`] offers no other).
pub use fmi2_sys::scalar::{Causality, Value, VarType, Variability};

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
    /// For outputs: the value references of the inputs it depends on directly.
    pub dependencies: Vec<usize>,
}

impl Variable {
    pub fn var_type(&self) -> VarType {
        self.start.var_type()
    }
}

/// Builds a table; each declaration returns the new variable's value reference.
#[derive(Debug, Default, Clone)]
pub struct TableBuilder {
    variables: Vec<Variable>,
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

    pub fn finish(self) -> Vec<Variable> {
        self.variables
    }
}

/// The current values of all variables, indexed by value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Values(Vec<Value>);

impl Values {
    pub fn from_starts(table: &[Variable]) -> Self {
        Values(table.iter().map(|v| v.start.clone()).collect())
    }

    pub fn all(&self) -> &[Value] {
        &self.0
    }

    pub(crate) fn slot(&mut self, vr: usize) -> &mut Value {
        &mut self.0[vr]
    }

    /// The Real at `vr`. Panics on a type mismatch: that is a bug in a model's own table, not a user error.
    pub fn real(&self, vr: usize) -> f64 {
        match self.0[vr] {
            Value::Real(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not Real"),
        }
    }

    pub fn integer(&self, vr: usize) -> i32 {
        match self.0[vr] {
            Value::Integer(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not Integer"),
        }
    }

    pub fn boolean(&self, vr: usize) -> bool {
        match self.0[vr] {
            Value::Boolean(v) => v,
            ref other => panic!("value reference {vr} is {other:?}, not Boolean"),
        }
    }

    pub fn string(&self, vr: usize) -> &str {
        match &self.0[vr] {
            Value::String(v) => v,
            other => panic!("value reference {vr} is {other:?}, not String"),
        }
    }

    pub fn set_real(&mut self, vr: usize, v: f64) {
        self.0[vr] = Value::Real(v);
    }

    pub fn set_boolean(&mut self, vr: usize, v: bool) {
        self.0[vr] = Value::Boolean(v);
    }
}
