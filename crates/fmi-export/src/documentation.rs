//! `documentation/index.html` of an FMU: what the model is, its default experiment and every variable with its
//! value reference, causality, type, unit, start and meaning, from the same table as modelDescription.xml.

use crate::variables::{Causality, Value, Variability};
use crate::{Definition, Model};

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The page for model `M`; `about_html` (already HTML) says what the model is for and how to connect it.
pub fn html<M: Model>(definition: &Definition<M>, about_html: &str) -> String {
    let info = M::info();
    let mut rows = String::new();
    for (vr, v) in definition.table.iter().enumerate() {
        let start = match (&v.start, v.causality) {
            (_, Causality::Output) => String::new(),
            (Value::String(s), _) => format!("\"{s}\""),
            (other, _) => other.attribute(),
        };
        let causality = match (v.causality, v.variability) {
            (Causality::Parameter, Variability::Tunable) => "parameter (tunable)".to_owned(),
            (c, _) => format!("{c:?}").to_lowercase(),
        };
        rows += &format!(
            "<tr><td><code>{}</code></td><td>{vr}</td><td>{causality}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.var_type().name(),
            v.unit.unwrap_or(""),
            escape(&start),
            escape(&v.description)
        );
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 8px;text-align:left}}</style>
</head><body>
<h1>{id}</h1>
<p>{description}.</p>
{about_html}
<p>Default experiment: {start} s to {stop} s, communication step {step} s.</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        id = info.model_identifier,
        description = escape(info.description),
        start = info.start_time,
        stop = info.stop_time,
        step = info.step_size,
    )
}

/// The `main` of a describe program: prints the model's `modelDescription.xml` (argument `model-description`)
/// or `documentation/index.html` (`documentation`). A build tool runs it to package an FMU whose crate it
/// cannot link (every FMU crate carries the same 44 `fmi2*` symbols, so two cannot share one binary).
pub fn describe_main<M: Model>(about_html: &str) -> std::process::ExitCode {
    let definition = Definition::<M>::new();
    match std::env::args().nth(1).as_deref() {
        Some("model-description") => match definition.model_description() {
            Ok(xml) => print!("{xml}"),
            Err(why) => {
                eprintln!("{why}");
                return std::process::ExitCode::FAILURE;
            }
        },
        Some("model-description-fmi3") => print!("{}", definition.model_description_fmi3()),
        Some("documentation") => print!("{}", html(&definition, about_html)),
        _ => {
            eprintln!("usage: describe model-description|model-description-fmi3|documentation");
            return std::process::ExitCode::from(2);
        }
    }
    std::process::ExitCode::SUCCESS
}
