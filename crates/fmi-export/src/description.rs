//! modelDescription.xml from the variable table, and the GUID fingerprint.
//! Written by hand on quick-xml because fmi-schema writes an invalid empty `<InitialUnknowns/>` and drops units.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use super::variables::{Causality, Table, Variable};
use super::{Model, LOG_CATEGORIES};

/// SI base-unit exponents of the units the models use: (name, kg, m, s, A, rad).
const UNITS: &[(&str, i32, i32, i32, i32, i32)] = &[
    ("m", 0, 1, 0, 0, 0),
    ("m/s", 0, 1, -1, 0, 0),
    ("m.s", 0, 1, 1, 0, 0),
    ("rad.s", 0, 0, 1, 0, 1),
    ("rad", 0, 0, 0, 0, 1),
    ("rad/s", 0, 0, -1, 0, 1),
    ("kg", 1, 0, 0, 0, 0),
    ("kg.m2", 1, 2, 0, 0, 0),
    ("N", 1, 1, -2, 0, 0),
    ("N.m", 1, 2, -2, 0, 0),
    ("N/m", 1, 0, -2, 0, 0),
    ("N.s/m", 1, 0, -1, 0, 0),
    ("N.s", 1, 1, -1, 0, 0),
    ("N.m.s/rad", 1, 2, -1, 0, -1),
    ("m/s2", 0, 1, -2, 0, 0),
    ("s", 0, 0, 1, 0, 0),
    ("1/s", 0, 0, -1, 0, 0),
    ("1/s2", 0, 0, -2, 0, 0),
    ("rad/s2", 0, 0, -2, 0, 1),
    ("A.s", 0, 0, 1, 1, 0),
    ("A/s", 0, 0, -1, 1, 0),
    ("A", 0, 0, 0, 1, 0),
    ("V", 1, 2, -3, -1, 0),
    ("Ohm", 1, 2, -3, -2, 0),
    ("H", 1, 2, -2, -2, 0),
    ("N.m/A", 1, 2, -2, -1, 0),
    ("Hz", 0, 0, -1, 0, 0),
];

/// The SI base-unit exponents (kg, m, s, A, rad) of a unit the models use, `None` for one this crate does not
/// define.
pub fn unit_exponents(name: &str) -> Option<[i32; 5]> {
    UNITS.iter().find(|u| u.0 == name).map(|&(_, kg, m, s, a, rad)| [kg, m, s, a, rad])
}

/// An xs:double the way FMI tools read it back exactly.
pub fn format_real(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "INF".into()
        } else {
            "-INF".into()
        }
    } else {
        let s = format!("{v:?}");
        s.strip_suffix(".0").map(str::to_owned).unwrap_or(s)
    }
}

pub(crate) fn element<'a>(name: &'a str, attrs: &[(&str, String)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    e
}

pub(crate) struct Xml(pub(crate) Writer<Vec<u8>>);

impl Xml {
    pub(crate) fn new() -> Self {
        let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
        x.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("writing to memory");
        x
    }
    pub(crate) fn finish(self) -> String {
        let mut text = String::from_utf8(self.0.into_inner()).expect("the writer only writes UTF-8");
        text.push('\n');
        text
    }
    pub(crate) fn comment(&mut self, text: &str) {
        self.0.write_event(Event::Comment(quick_xml::events::BytesText::new(text))).expect("writing to memory");
    }
    pub(crate) fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.0.write_event(Event::Empty(element(name, attrs))).expect("writing to memory");
    }
    pub(crate) fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.0.write_event(Event::Start(element(name, attrs))).expect("writing to memory");
    }
    pub(crate) fn close(&mut self, name: &str) {
        self.0.write_event(Event::End(BytesEnd::new(name))).expect("writing to memory");
    }
}

/// `<UnitDefinitions>` (the units the table uses), `<LogCategories>` and `<DefaultExperiment>`: the same in
/// FMI 2.0 and FMI 3.0.
pub(crate) fn write_units_categories_experiment<M: Model>(x: &mut Xml, table: &Table, more_units: &[&'static str]) {
    let info = M::info();
    let used: Vec<&str> = {
        let mut u: Vec<&str> = table.iter().filter_map(|v| v.unit).chain(more_units.iter().copied()).collect();
        u.sort_unstable();
        u.dedup();
        u
    };
    if !used.is_empty() {
        x.open("UnitDefinitions", &[]);
        for name in used {
            let &(_, kg, m, s, a, rad) =
                UNITS.iter().find(|u| u.0 == name).unwrap_or_else(|| panic!("unit {name} has no definition in UNITS"));
            x.open("Unit", &[("name", name.into())]);
            let exps: Vec<(&str, String)> = [("kg", kg), ("m", m), ("s", s), ("A", a), ("rad", rad)]
                .iter()
                .filter(|(_, e)| *e != 0)
                .map(|(k, e)| (*k, e.to_string()))
                .collect();
            x.empty("BaseUnit", &exps);
            x.close("Unit");
        }
        x.close("UnitDefinitions");
    }
    x.open("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        x.empty("Category", &[("name", name.into()), ("description", description.into())]);
    }
    x.close("LogCategories");
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", format_real(info.start_time)),
            ("stopTime", format_real(info.stop_time)),
            ("stepSize", format_real(info.step_size)),
        ],
    );
}

/// The `unit`, `min` and `max` attributes a variable has (the same in FMI 2.0 and 3.0).
pub(crate) fn unit_and_range(v: &Variable, attrs: &mut Vec<(&str, String)>) {
    if let Some(unit) = v.unit {
        attrs.push(("unit", unit.into()));
    }
    if let Some(min) = v.min {
        attrs.push(("min", format_real(min)));
    }
    if let Some(max) = v.max {
        attrs.push(("max", format_real(max)));
    }
}

/// Writes the description of model `M` with the given guid.
pub fn write<M: Model>(table: &Table, guid: &str) -> String {
    let info = M::info();
    let mut x = Xml::new();
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", info.model_name.into()),
            ("guid", guid.into()),
            ("description", info.description.into()),
            ("version", info.version.into()),
            ("generationTool", info.generation_tool.into()),
            ("variableNamingConvention", "structured".into()),
            ("numberOfEventIndicators", table.event_indicators.to_string()),
        ],
    );
    // Both interfaces in one archive and one binary, as the Reference FMUs do, with the same capabilities.
    let interface = |x: &mut Xml, element: &str, own: (&'static str, String)| {
        x.empty(
            element,
            &[
                ("modelIdentifier", info.model_identifier.into()),
                own,
                ("canNotUseMemoryManagementFunctions", "true".into()),
                ("canGetAndSetFMUstate", "true".into()),
                ("canSerializeFMUstate", "true".into()),
                ("providesDirectionalDerivative", M::PROVIDES_DIRECTIONAL_DERIVATIVE.to_string()),
            ],
        )
    };
    // fmi2CompletedIntegratorStep does nothing here: no model asks for an event after a step.
    interface(&mut x, "ModelExchange", ("completedIntegratorStepNotNeeded", "true".into()));
    interface(&mut x, "CoSimulation", ("canHandleVariableCommunicationStepSize", "true".into()));
    write_units_categories_experiment::<M>(&mut x, table, &[]);
    x.open("ModelVariables", &[]);
    for (vr, v) in table.iter().enumerate() {
        x.comment(&format!(" index {} ", vr + 1));
        let mut attrs = vec![("name", v.name.clone()), ("valueReference", vr.to_string())];
        if !v.description.is_empty() {
            attrs.push(("description", v.description.clone()));
        }
        attrs.push(("causality", v.causality.word().into()));
        attrs.push(("variability", v.variability.word().into()));
        if v.causality == Causality::Local {
            attrs.push(("initial", "calculated".into()));
        }
        x.open("ScalarVariable", &attrs);
        let mut type_attrs: Vec<(&str, String)> = vec![];
        if let Some(state) = v.derivative_of {
            type_attrs.push(("derivative", (state + 1).to_string()));
        }
        unit_and_range(v, &mut type_attrs);
        // Calculated outputs and locals have no start; parameters and inputs must have one.
        if !matches!(v.causality, Causality::Output | Causality::Local) {
            type_attrs.push(("start", v.start.attribute()));
        }
        let Some(element) = v.var_type().fmi2_name() else {
            unreachable!("{} is an FMI 3.0 type: the table has no FMI 2.0 description", v.name)
        };
        x.empty(element, &type_attrs);
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");
    write_model_structure(&mut x, table, M::INITIALIZATION_READS_INPUTS);
    x.close("fmiModelDescription");
    x.finish()
}

/// `<ModelStructure>`: the outputs and the state derivatives, each with the inputs and states it depends on
/// directly (the knowns of model exchange; "" means none), and the initial unknowns.
fn write_model_structure(x: &mut Xml, table: &Table, reads_inputs: bool) {
    let unknown = |x: &mut Xml, vr: usize, v: &Variable| {
        let deps: Vec<String> = v.dependencies.iter().map(|d| (d + 1).to_string()).collect();
        x.empty("Unknown", &[("index", (vr + 1).to_string()), ("dependencies", deps.join(" "))]);
    };
    x.open("ModelStructure", &[]);
    let outputs: Vec<usize> = (0..table.len()).filter(|&vr| table[vr].causality == Causality::Output).collect();
    let list = |x: &mut Xml, name: &str, vrs: &[usize]| {
        if !vrs.is_empty() {
            x.open(name, &[]);
            for &vr in vrs {
                unknown(x, vr, &table[vr]);
            }
            x.close(name);
        }
    };
    list(x, "Outputs", &outputs);
    list(x, "Derivatives", &table.derivatives);
    // Every output, state and derivative here is initial="calculated" (the default for outputs, written for
    // locals), so each is an initial unknown, depending on the parameters and on the inputs it reads (without
    // the attribute it would depend on every known, inputs included: OMSimulator then sees algebraic loops
    // between connected FMUs at initialization that are not there).
    let mut initial: Vec<usize> = outputs;
    initial
        .extend(table.states.iter().chain(&table.derivatives).filter(|&&vr| table[vr].causality == Causality::Local));
    initial.sort_unstable();
    if !initial.is_empty() {
        x.open("InitialUnknowns", &[]);
        for vr in initial {
            let deps: Vec<String> =
                table.initial_dependencies(vr, reads_inputs).iter().map(|d| (d + 1).to_string()).collect();
            x.empty("Unknown", &[("index", (vr + 1).to_string()), ("dependencies", deps.join(" "))]);
        }
        x.close("InitialUnknowns");
    }
    x.close("ModelStructure");
}

/// FNV-1a 128 of `text`, written as a braced GUID.
pub fn fingerprint(text: &str) -> String {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let h = text.bytes().fold(OFFSET, |h, b| (h ^ b as u128).wrapping_mul(PRIME));
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}
