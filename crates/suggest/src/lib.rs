//! The names nearest to a misspelt one ("did you mean"), for every message that refuses a name.

/// The edit distance between `a` and `b` (insertions, deletions, substitutions), case-insensitive.
fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.to_lowercase().chars().collect(), b.to_lowercase().chars().collect());
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut current = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            current[j + 1] = (previous[j] + usize::from(ca != cb)).min(previous[j + 1] + 1).min(current[j] + 1);
        }
        previous = current;
    }
    previous[b.len()]
}

/// Up to three of `candidates` nearest to `wanted` (all at the smallest distance found), if that distance is
/// within a third of its length (at least 2 edits).
pub fn nearest<'a>(wanted: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let limit = (wanted.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &str)> =
        candidates.into_iter().map(|c| (distance(wanted, c), c)).filter(|(d, _)| *d <= limit).collect();
    scored.sort();
    scored.dedup_by(|a, b| a.1 == b.1);
    let best = scored.first().map_or(0, |s| s.0);
    scored.into_iter().take_while(|s| s.0 == best).take(3).map(|(_, c)| c).collect()
}

/// " (did you mean a, b?)", or nothing when no candidate is near.
pub fn did_you_mean<'a>(wanted: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let near = nearest(wanted, candidates);
    if near.is_empty() {
        String::new()
    } else {
        format!(" (did you mean {}?)", near.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_names_are_offered() {
        let names = ["damping", "KP", "KV", "Kd", "force[1]"];
        assert_eq!(nearest("dampng", names), ["damping"]);
        assert_eq!(nearest("kp", names), ["KP"]);
        assert_eq!(nearest("Kx", names), ["KP", "KV", "Kd"]);
        assert_eq!(did_you_mean("force[5]", names), " (did you mean force[1]?)");
        assert_eq!(did_you_mean("something else", names), "");
    }
}
