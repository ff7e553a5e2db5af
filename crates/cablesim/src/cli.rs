//! The command line's small parsers (`--connect A.OUT=B.IN`, `--set C.VAR=VALUE`, `--step-of C=SECONDS`,
//! component names), in the library so that they are tested, fuzzed included, like every other reader.

use std::path::Path;

use super::error::{fail, Result};

/// A name must be usable in `component.variable`: no dot, no `=` or `,` (the separators of --connect, --set
/// and --outputs), not empty.
pub fn check_component_name(name: &str, path: &Path) -> Result<()> {
    if name.is_empty() || name.contains(['.', '=', ',']) || name.trim() != name {
        return Err(fail!(
            "component name \"{name}\" of {} cannot be used in component.variable (it is empty or has a '.', '=', ',' or surrounding space): give it another with --name",
            path.display()
        ));
    }
    Ok(())
}

/// `LEFT=RIGHT`, trimmed on the left side.
pub fn split_pair(text: &str, what: &str) -> Result<(String, String)> {
    let (a, b) = text.split_once('=').ok_or_else(|| fail!("{what} \"{text}\": expected LEFT=RIGHT"))?;
    Ok((a.trim().to_owned(), b.to_owned()))
}

/// `component.variable`, or the variable alone when there is one component (`single`).
pub fn qualified(text: &str, single: Option<&str>, what: &str) -> Result<(String, String)> {
    match (text.split_once('.'), single) {
        // With one FMU a bare variable name is fine; variable names may themselves contain dots.
        (_, Some(only)) if !text.starts_with(&format!("{only}.")) => Ok((only.to_owned(), text.to_owned())),
        (Some((c, v)), _) => Ok((c.to_owned(), v.to_owned())),
        (None, _) => Err(fail!("{what} \"{text}\": write component.variable")),
    }
}

/// `--step-of COMPONENT=SECONDS`: the component and its step.
pub fn step_of(text: &str) -> Result<(String, f64)> {
    let (name, seconds) = split_pair(text, "--step-of")?;
    let value = seconds
        .trim()
        .parse::<f64>()
        .map_err(|_| fail!("--step-of {text}: \"{seconds}\" is not a number of seconds"))?;
    Ok((name, value))
}
