//! FMI 3.0 from the same variable table: the variables as FMI 3.0 sees them ([`Layout`]: the table's arrays as
//! arrays, the independent variable `time`, the event indicators as a variable of their own) and the FMI 3.0
//! `modelDescription.xml`.
//!
//! Value references: an FMI 3.0 variable has the value reference of its first scalar in the table (so a scalar
//! keeps its FMI 2.0 value reference, and an array takes its first element's); `time` and the event indicators
//! come after the table's last.

use std::ops::Range;

use super::description::{unit_and_range, write_units_categories_experiment, Xml};
use super::variables::{Causality, Table, VarType};
use super::Model;

/// What an FMI 3.0 variable holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Holds {
    /// Scalars of the table: one, or the elements of an array (`array` says which, even for an array of one).
    Scalars { elements: Range<usize>, array: bool },
    /// The independent variable.
    Time,
    /// The model's event indicators (a local array computed on Get).
    EventIndicators(usize),
}

/// One FMI 3.0 variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    pub value_reference: u32,
    pub name: String,
    pub description: String,
    pub holds: Holds,
}

impl Variable3 {
    /// The number of values a Get or Set of this variable moves.
    pub fn len(&self) -> usize {
        match &self.holds {
            Holds::Scalars { elements, .. } => elements.len(),
            Holds::Time => 1,
            Holds::EventIndicators(n) => *n,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The table's scalars behind it (none for time and the event indicators).
    pub fn elements(&self) -> Range<usize> {
        match &self.holds {
            Holds::Scalars { elements, .. } => elements.clone(),
            _ => 0..0,
        }
    }

    fn is_array(&self) -> bool {
        match &self.holds {
            Holds::Scalars { array, .. } => *array,
            Holds::Time => false,
            Holds::EventIndicators(_) => true,
        }
    }
}

/// The FMI 3.0 variables of a table, and the way from a value reference to them.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub variables: Vec<Variable3>,
    /// The index in `variables` of each value reference (None where a value reference names an array's later
    /// element, which FMI 3.0 does not address).
    index: Vec<Option<usize>>,
    /// For each scalar of the table: the index of its FMI 3.0 variable and its element index there.
    owner: Vec<(usize, usize)>,
    /// 0, 1, 2, … : the table's value references, so that a variable's scalars are a slice of it.
    identity: Vec<u32>,
    /// By value reference: the scalars of a variable of the table and their type (None for time, the event
    /// indicators and an array's later elements), for the step loop's Gets and Sets.
    scalars: Vec<Option<(VarType, Range<u32>)>>,
    pub time: u32,
}

impl Layout {
    pub fn of(table: &Table) -> Layout {
        let n = table.len();
        let mut variables = vec![];
        let mut vr = 0;
        // The table's arrays are in value-reference order, so the next one is all there is to look at.
        let mut arrays = table.arrays.iter().peekable();
        while vr < n {
            let (name, description, elements, array) = match arrays.next_if(|a| a.first == vr) {
                Some(a) => (a.name.clone(), a.description.clone(), a.elements(), true),
                None => (table[vr].name.clone(), table[vr].description.clone(), vr..vr + 1, false),
            };
            vr = elements.end;
            variables.push(Variable3 {
                value_reference: elements.start as u32,
                name,
                description,
                holds: Holds::Scalars { elements, array },
            });
        }
        variables.insert(
            0,
            Variable3 {
                value_reference: n as u32,
                name: "time".into(),
                description: "simulation time".into(),
                holds: Holds::Time,
            },
        );
        if table.event_indicators > 0 {
            variables.push(Variable3 {
                value_reference: n as u32 + 1,
                name: "eventIndicators".into(),
                description: "the event indicators: an event happens where one changes sign".into(),
                holds: Holds::EventIndicators(table.event_indicators),
            });
        }
        let mut index = vec![None; n + 2];
        let mut owner = vec![(0, 0); n];
        for (k, v) in variables.iter().enumerate() {
            index[v.value_reference as usize] = Some(k);
            for (e, scalar) in v.elements().enumerate() {
                owner[scalar] = (k, e);
            }
        }
        let scalars = index
            .iter()
            .map(|k| match &variables[(*k)?].holds {
                Holds::Scalars { elements, .. } => {
                    Some((table[elements.start].var_type(), elements.start as u32..elements.end as u32))
                }
                _ => None,
            })
            .collect();
        Layout { variables, index, owner, identity: (0..n as u32).collect(), scalars, time: n as u32 }
    }

    /// The scalars (value references of the table) of the variable `vr` and their type, where it is a variable
    /// of the table.
    pub fn scalars(&self, vr: u32) -> Option<&(VarType, Range<u32>)> {
        self.scalars.get(vr as usize)?.as_ref()
    }

    /// The variable with value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&Variable3> {
        self.index.get(vr as usize).copied().flatten().map(|k| &self.variables[k])
    }

    /// The table's value references of a variable's scalars, as a slice (for the instance's Get and Set).
    pub fn scalar_refs(&self, v: &Variable3) -> &[u32] {
        &self.identity[v.elements()]
    }

    /// The FMI 3.0 variable of scalar `scalar`, and the scalar's element index there (0 for a scalar).
    pub fn owner(&self, scalar: usize) -> (&Variable3, usize) {
        let (k, e) = self.owner[scalar];
        (&self.variables[k], e)
    }

    /// The value references of the variables that `scalars` belong to, in order, each once.
    fn owners_of(&self, scalars: impl Iterator<Item = usize>) -> Vec<u32> {
        let mut vrs: Vec<u32> = scalars.map(|s| self.owner(s).0.value_reference).collect();
        vrs.sort_unstable();
        vrs.dedup();
        vrs
    }
}

/// Writes the FMI 3.0 description of model `M` with the given instantiation token.
pub fn write<M: Model>(table: &Table, layout: &Layout, token: &str) -> String {
    let info = M::info();
    let mut x = Xml::new();
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0".into()),
            ("modelName", info.model_name.into()),
            ("instantiationToken", token.into()),
            ("description", info.description.into()),
            ("version", info.version.into()),
            ("generationTool", info.generation_tool.into()),
            ("variableNamingConvention", "structured".into()),
        ],
    );
    let capabilities = |own: &[(&'static str, String)]| {
        let mut attrs = vec![("modelIdentifier", info.model_identifier.into())];
        attrs.extend_from_slice(own);
        attrs.extend([
            ("canGetAndSetFMUState", "true".into()),
            ("canSerializeFMUState", "true".into()),
            ("providesDirectionalDerivatives", M::PROVIDES_DIRECTIONAL_DERIVATIVE.to_string()),
        ]);
        attrs
    };
    // fmi3CompletedIntegratorStep does nothing here: no model asks for an event after a step.
    x.empty("ModelExchange", &capabilities(&[("needsCompletedIntegratorStep", "false".into())]));
    // No event mode in co-simulation: each model handles its events inside its step.
    x.empty(
        "CoSimulation",
        &capabilities(&[("canHandleVariableCommunicationStepSize", "true".into()), ("hasEventMode", "false".into())]),
    );
    write_units_categories_experiment::<M>(&mut x, table, &["s"]);
    x.open("ModelVariables", &[]);
    for v in &layout.variables {
        write_variable(&mut x, table, layout, v);
    }
    x.close("ModelVariables");
    write_model_structure(&mut x, table, layout, M::INITIALIZATION_READS_INPUTS);
    x.close("fmiModelDescription");
    x.finish()
}

fn write_variable(x: &mut Xml, table: &Table, layout: &Layout, v: &Variable3) {
    let mut attrs = vec![("name", v.name.clone()), ("valueReference", v.value_reference.to_string())];
    if !v.description.is_empty() {
        attrs.push(("description", v.description.clone()));
    }
    let element = match &v.holds {
        Holds::Time => {
            attrs.extend([
                ("causality", "independent".into()),
                ("variability", "continuous".into()),
                ("unit", "s".into()),
            ]);
            "Float64"
        }
        Holds::EventIndicators(_) => {
            attrs.extend([
                ("causality", "local".into()),
                ("variability", "continuous".into()),
                ("initial", "calculated".into()),
            ]);
            "Float64"
        }
        Holds::Scalars { elements, .. } => {
            let first = &table[elements.start];
            attrs.push(("causality", first.causality.word().into()));
            attrs.push(("variability", first.variability.word().into()));
            if first.causality == Causality::Local {
                attrs.push(("initial", "calculated".into()));
            }
            unit_and_range(first, &mut attrs);
            let with_start = !matches!(first.causality, Causality::Output | Causality::Local);
            if with_start && first.var_type() != VarType::String {
                let starts: Vec<String> = elements.clone().map(|vr| table[vr].start.attribute()).collect();
                attrs.push(("start", starts.join(" ")));
            }
            if let Some(state) = first.derivative_of {
                attrs.push(("derivative", layout.owner(state).0.value_reference.to_string()));
            }
            first.var_type().fmi3_name()
        }
    };
    let string_starts: Vec<String> = match &v.holds {
        Holds::Scalars { elements, .. }
            if table[elements.start].var_type() == VarType::String
                && !matches!(table[elements.start].causality, Causality::Output | Causality::Local) =>
        {
            elements.clone().map(|vr| table[vr].start.attribute()).collect()
        }
        _ => vec![],
    };
    if !v.is_array() && string_starts.is_empty() {
        x.empty(element, &attrs);
        return;
    }
    x.open(element, &attrs);
    for s in string_starts {
        x.empty("Start", &[("value", s)]);
    }
    if v.is_array() {
        x.empty("Dimension", &[("start", v.len().to_string())]);
    }
    x.close(element);
}

/// `<ModelStructure>`: outputs, state derivatives (each with the variables it depends on directly, an array
/// depending on what any of its elements depends on), initial unknowns and the event indicators.
fn write_model_structure(x: &mut Xml, table: &Table, layout: &Layout, reads_inputs: bool) {
    let of_table = |causality: Causality| {
        layout.variables.iter().filter(move |v| v.elements().next().is_some_and(|s| table[s].causality == causality))
    };
    let dependencies = |v: &Variable3| {
        let scalars = v.elements().flat_map(|s| table[s].dependencies.iter().copied());
        layout.owners_of(scalars).iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
    };
    let derivative = |v: &&Variable3| v.elements().next().is_some_and(|s| table[s].derivative_of.is_some());
    x.open("ModelStructure", &[]);
    for v in of_table(Causality::Output) {
        x.empty("Output", &[("valueReference", v.value_reference.to_string()), ("dependencies", dependencies(v))]);
    }
    for v in layout.variables.iter().filter(derivative) {
        x.empty(
            "ContinuousStateDerivative",
            &[("valueReference", v.value_reference.to_string()), ("dependencies", dependencies(v))],
        );
    }
    // As in FMI 2.0: every output, and every state and derivative that is a local, is calculated in
    // initialization from the parameters and the inputs it reads.
    let states = layout.owners_of(table.states.iter().copied());
    let mut initial: Vec<u32> = of_table(Causality::Output).map(|v| v.value_reference).collect();
    initial.extend(
        layout
            .variables
            .iter()
            .filter(|v| derivative(v) || states.contains(&v.value_reference))
            .filter(|v| table[v.elements().start].causality == Causality::Local)
            .map(|v| v.value_reference),
    );
    initial.sort_unstable();
    for vr in initial {
        let owner = layout.variables.iter().find(|v| v.value_reference == vr).expect("a variable of the layout");
        let scalars = owner.elements().flat_map(|s| table.initial_dependencies(s, reads_inputs));
        let deps = layout.owners_of(scalars).iter().map(u32::to_string).collect::<Vec<_>>().join(" ");
        x.empty("InitialUnknown", &[("valueReference", vr.to_string()), ("dependencies", deps)]);
    }
    for v in layout.variables.iter().filter(|v| matches!(v.holds, Holds::EventIndicators(_))) {
        x.empty("EventIndicator", &[("valueReference", v.value_reference.to_string())]);
    }
    x.close("ModelStructure");
}
