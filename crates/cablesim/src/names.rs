//! Variable names as users write them: patterns (`body.force[*]`), and the names nearest to a misspelt one
//! ("did you mean"), for every place that takes a name (`--set`, `--outputs`, connections, specs).

use crate::error::{fail, Result};
use fmi_import::description::{ModelDescription, ScalarVariable};
pub use fmi_import::suggest::{did_you_mean, nearest};
use fmi_import::value::Kind;

/// The variables `text` names among `components` (name, description): `component.variable`, the variable part
/// possibly a pattern (`body.force[*]`, which skips FMI 3.0 Clocks: they have no value between ticks); a Clock
/// named exactly is refused. Errors offer the nearest names.
pub fn select(text: &str, components: &[(&str, &ModelDescription)]) -> Result<Vec<(usize, ScalarVariable)>> {
    let names = || components.iter().map(|c| c.0);
    let (component, variable) = split_qualified(text, names()).ok_or_else(|| {
        let first = text.split('.').next().unwrap_or(text);
        fail!("{text}: no component is named {first}{}; write component.variable", did_you_mean(first, names()))
    })?;
    let i = names().position(|c| c == component).expect("split_qualified found it");
    let description = components[i].1;
    if !is_pattern(variable) {
        // A variable, or every element of an FMI 3.0 array.
        let vars = description.elements(variable).ok_or_else(|| {
            fail!(
                "{component} has no variable {variable}{}",
                did_you_mean(variable, description.variables.iter().map(|v| v.name.as_str()))
            )
        })?;
        if vars.iter().any(is_clock) {
            return Err(fail!("{text} is a Clock, which has no value between its ticks to record"));
        }
        return Ok(vars.iter().map(|v| (i, v.clone())).collect());
    }
    let found: Vec<(usize, ScalarVariable)> = description
        .variables
        .iter()
        .filter(|v| !is_clock(v) && matches(variable, &v.name))
        .map(|v| (i, v.clone()))
        .collect();
    if found.is_empty() {
        let clocks: Vec<&str> =
            description.variables.iter().filter(|v| matches(variable, &v.name)).map(|v| v.name.as_str()).collect();
        if !clocks.is_empty() {
            return Err(fail!(
                "the pattern {variable} matches only Clocks of {component} ({}), which have no value between their ticks to record",
                clocks.join(", ")
            ));
        }
        return Err(fail!("the pattern {variable} matches no variable of {component}"));
    }
    Ok(found)
}

/// The indices of the component `names` that `pattern` ([`matches`]) names, or, where it names none, why: "no
/// component is named P (did you mean Q?)", for the caller to put beside its option or field.
pub fn matching_components(pattern: &str, names: &[&str]) -> std::result::Result<Vec<usize>, String> {
    let found: Vec<usize> = (0..names.len()).filter(|&k| matches(pattern, names[k])).collect();
    if found.is_empty() {
        return Err(format!("no component is named {pattern}{}", did_you_mean(pattern, names.iter().copied())));
    }
    Ok(found)
}

/// An FMI 3.0 Clock: no value to read between its ticks, so never recorded.
pub fn is_clock(v: &ScalarVariable) -> bool {
    Kind::of(v) == Kind::Clock
}

/// Whether `name` matches `pattern`, where `*` stands for any run of characters (none included) and `?` for
/// exactly one; every other character stands for itself (so `[` and `]` in `u[1]` need no escaping).
pub fn matches(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // Iterative glob matching with one backtrack point: linear in practice, never exponential.
    let (mut i, mut j, mut star, mut mark) = (0, 0, None, 0);
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some(i);
            mark = j;
            i += 1;
        } else if let Some(s) = star {
            i = s + 1;
            mark += 1;
            j = mark;
        } else {
            return false;
        }
    }
    p[i..].iter().all(|&c| c == '*')
}

/// `component.variable` split after the longest component name that `text` starts with (followed by a dot):
/// component names may hold dots themselves (`Modelica.Blocks.Examples.PID_Controller`), and so may variable
/// names (`body.mass`).
pub fn split_qualified<'t, 'c>(
    text: &'t str,
    components: impl IntoIterator<Item = &'c str>,
) -> Option<(&'t str, &'t str)> {
    components
        .into_iter()
        .filter(|c| text.len() > c.len() && text.starts_with(c) && text.as_bytes()[c.len()] == b'.')
        .max_by_key(|c| c.len())
        .map(|c| (&text[..c.len()], &text[c.len() + 1..]))
}

pub fn is_pattern(text: &str) -> bool {
    text.contains(['*', '?'])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_match_runs_and_single_characters_and_brackets_literally() {
        assert!(matches("force[*]", "force[1]"));
        assert!(matches("*", ""));
        assert!(matches("L?dot[2]", "L1dot[2]"));
        assert!(matches("a*b*c", "aXXbYYc"));
        assert!(!matches("force[*]", "force"));
        assert!(!matches("L?dot", "Ldot"));
        assert!(matches("x", "x") && !matches("x", "xy"));
    }

    #[test]
    fn qualified_names_split_after_the_longest_component_name() {
        let components = ["a", "a.b", "spring"];
        assert_eq!(split_qualified("a.b.x", components), Some(("a.b", "x")));
        assert_eq!(split_qualified("a.y.z", components), Some(("a", "y.z")));
        assert_eq!(split_qualified("spring", components), None);
        assert_eq!(split_qualified("other.x", components), None);
    }
}
