//! The command line's small parsers (`--connect A.OUT=B.IN`, `--set C.VAR=VALUE`, `--step-of C=SECONDS`,
//! `--outputs`, component names), in the library so that they are tested, fuzzed included, like every other
//! reader. Every error names the option and the text as the user wrote it.

use crate::error::{Error, Result};
use crate::names::{did_you_mean, split_qualified};

/// A name must be usable in `component.variable`: not empty, no `=` or `,` (the separators of --connect, --set
/// and --outputs), no surrounding space. Dots are fine: `a.b.x` is split after the longest component name.
pub fn check_component_name(name: &str, shown: &str) -> Result<()> {
    if name.is_empty() || name.contains(['=', ',', '*', '?']) || name.trim() != name {
        return Err(Error::option(
            "--name",
            name,
            format!("the component name of {shown} cannot be used in component.variable (it is empty or has a '=', ',', '*', '?' or surrounding space): give it another with --name"),
        ));
    }
    Ok(())
}

/// A component's default name: its file's stem (`A.fmu` is `A`), or the name of an extracted FMU's folder.
pub fn component_name(path: &std::path::Path) -> Result<String> {
    let name = if path.is_dir() { path.file_name() } else { path.file_stem() };
    name.map(|n| n.to_string_lossy().into_owned()).filter(|n| !n.is_empty()).ok_or_else(|| {
        Error::Invalid(format!("{}: cannot name a component after this path; give it one with --name", path.display()))
    })
}

/// `LEFT=RIGHT`, both sides trimmed of surrounding space.
pub fn split_pair(text: &str, option: &str) -> Result<(String, String)> {
    let (a, b) = text.split_once('=').ok_or_else(|| Error::option(option, text, "expected LEFT=RIGHT"))?;
    Ok((a.trim().to_owned(), b.trim().to_owned()))
}

/// `component.variable` among `components`; with one component, the variable alone will do.
pub fn qualified(text: &str, components: &[&str], option: &str, whole: &str) -> Result<(String, String)> {
    let text = text.trim();
    if let Some((c, v)) = split_qualified(text, components.iter().copied()) {
        return Ok((c.to_owned(), v.to_owned()));
    }
    if let [only] = components {
        // With one FMU a bare variable name is fine; variable names may themselves contain dots.
        return Ok(((*only).to_owned(), text.to_owned()));
    }
    let first = text.split('.').next().unwrap_or(text);
    let message = if text.contains('.') {
        format!("no component is named {first}{}", did_you_mean(first, components.iter().copied()))
    } else {
        format!("write component.variable (the components are {})", components.join(", "))
    };
    Err(Error::option(option, whole, message))
}

/// `--step-of COMPONENT=SECONDS`: the component and its step.
pub fn step_of(text: &str) -> Result<(String, f64)> {
    let (name, seconds) = split_pair(text, "--step-of")?;
    let value = seconds
        .parse::<f64>()
        .map_err(|_| Error::option("--step-of", text, format!("\"{seconds}\" is not a number of seconds")))?;
    Ok((name, value))
}

/// A time given as an option: a finite number.
pub fn finite_time(option: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::option(option, &value.to_string(), "a time must be a finite number of seconds"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_split_after_the_longest_component_and_errors_name_the_option() {
        let components = ["Modelica.Blocks.PID", "spring"];
        assert_eq!(
            qualified(" spring.x ", &components, "--outputs", "spring.x").unwrap(),
            ("spring".into(), "x".into())
        );
        let (c, v) = qualified("Modelica.Blocks.PID.y", &components, "--set", "").unwrap();
        assert_eq!((c.as_str(), v.as_str()), ("Modelica.Blocks.PID", "y"));
        let err = qualified("sprng.x", &components, "--set", "sprng.x=1").unwrap_err().to_string();
        assert_eq!(err, "--set sprng.x=1: no component is named sprng (did you mean spring?)");
        assert_eq!(qualified("x", &["only"], "--set", "x=1").unwrap(), ("only".into(), "x".into()));
        assert!(check_component_name("Modelica.Blocks.PID", "a.fmu").is_ok());
        assert!(check_component_name("a=b", "a=b.fmu").is_err());
        assert!(finite_time("--stop", f64::INFINITY).unwrap_err().to_string().starts_with("--stop inf:"));
    }
}
