//! The master knows no model: no name, default or constant of the cable robot (or of its paper) anywhere in
//! the crate's sources and manifest, nor in those of the import crate below it (`fmi-import`) and its build
//! script. What a study records, measures and passes is its spec's.

use std::path::{Path, PathBuf};

/// Words that would mean the master knows the robot: its components, its variables, its paper.
const ROBOT_WORDS: [&str; 14] = [
    "plant",
    "controller",
    "drives",
    "robot",
    "cable",
    "tension",
    "corrective",
    "paper",
    "khosravi",
    "taghirad",
    "e_x",
    "e_y",
    "e_phi",
    "geometry",
];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// The words of `text` (letters, digits and underscores), lower-cased; `cablesim` is one word, not `cable`.
fn words(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|w| !w.is_empty()).map(str::to_lowercase).collect()
}

#[test]
fn the_master_names_nothing_of_the_robot() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let import = root.join("../fmi-import");
    let suggest = root.join("../suggest");
    let mut files =
        vec![root.join("Cargo.toml"), import.join("Cargo.toml"), import.join("build.rs"), suggest.join("Cargo.toml")];
    sources(&root.join("src"), &mut files);
    sources(&suggest.join("src"), &mut files);
    sources(&import.join("src"), &mut files);
    sources(&import.join("examples"), &mut files);
    assert!(files.len() > 20, "{files:?}");
    let mut found = vec![];
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for (n, line) in text.lines().enumerate() {
            for w in words(line) {
                let hit =
                    ROBOT_WORDS.iter().any(|r| w == *r || w.starts_with(&format!("{r}_")) || w == format!("{r}s"));
                if hit {
                    found.push(format!("{}:{}: {line}", file.display(), n + 1));
                }
            }
        }
    }
    assert!(found.is_empty(), "robot words in the master:\n{}", found.join("\n"));
    // The check itself sees such a word where there is one.
    assert!(words("let t = plant.tension[1];").iter().any(|w| ROBOT_WORDS.contains(&w.as_str())));
}
