//! `cargo xtask wheel`: `target/wheels/cablerobot-<version>-cp39-abi3-<platform>.whl`, one wheel for every Python
//! from 3.9 on, holding two packages: `cablesim` (cablesim's library as the extension module `cablesim._native`,
//! built by maturin from `crates/cablesim-py`, and its Python face, `python/wheel/cablesim`) and `cablerobot`
//! (the project's FMUs, FMI 2.0 and 3.0, and SSP systems, the shipped robots' included, with `fmu()` and `ssp()`
//! to find them: `python/wheel/cablerobot`). The wheel is made in a staging folder, `target/wheel-src`, so that
//! nothing it packages is written into the sources.

use std::path::{Path, PathBuf};

/// Where the wheel's FMUs and systems go inside the `cablerobot` package.
const DATA: &str = "cablerobot/data";

fn copy(from: &Path, to: &Path) -> Result<(), String> {
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    std::fs::copy(from, to).map(drop).map_err(|e| format!("{} -> {}: {e}", from.display(), to.display()))
}

/// Every file of `dir` whose name ends with `suffix`, in name order.
fn files(dir: &Path, suffix: &str) -> Result<Vec<PathBuf>, String> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.to_string_lossy().ends_with(suffix))
        .collect();
    found.sort();
    Ok(found)
}

/// Copies the packaged FMUs and systems of `fmu_dir` (the paper's and each robot folder's) into the staging
/// folder's data: `fmi2/`, `fmi3/`, `ssp/` (with each robot's specs beside its system).
fn stage_data(fmu_dir: &Path, data: &Path, robots: &[&str]) -> Result<usize, String> {
    let mut count = 0;
    let mut folders = vec![fmu_dir.to_path_buf()];
    folders.extend(robots.iter().map(|r| fmu_dir.join(r)));
    for folder in &folders {
        for (from, to, suffix) in [(folder.clone(), "fmi2", ".fmu"), (folder.join("fmi3"), "fmi3", ".fmu")]
            .into_iter()
            .chain([(folder.clone(), "ssp", ".ssp"), (folder.clone(), "ssp", ".toml")])
        {
            for f in files(&from, suffix)? {
                copy(&f, &data.join(to).join(f.file_name().expect("a file has a name")))?;
                count += 1;
            }
        }
    }
    Ok(count)
}

fn pyproject(manifest: &Path) -> String {
    format!(
        r#"[build-system]
requires = ["maturin>=1.16,<2"]
build-backend = "maturin"

[project]
name = "cablerobot"
version = "{version}"
description = "FMUs of cable-driven parallel robots with elastic cables (Khosravi & Taghirad), and cablesim, an FMI 2.0 and 3.0 master, in Python"
requires-python = ">=3.9"
license = {{ text = "MIT OR Apache-2.0" }}
dependencies = ["numpy>=1.22"]

[project.optional-dependencies]
progress = ["tqdm"]

[tool.maturin]
manifest-path = {manifest:?}
module-name = "cablesim._native"
python-source = "python"
python-packages = ["cablerobot"]
"#,
        version = env!("CARGO_PKG_VERSION"),
        manifest = manifest.display().to_string(),
    )
}

/// Builds the wheel into `<target>/wheels/`; returns its path.
pub fn build(root: &Path, fmu_dir: &Path, target: &Path, maturin: &Path, robots: &[&str]) -> Result<PathBuf, String> {
    let stage = target.join("wheel-src");
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(|e| format!("{}: {e}", stage.display()))?;
    }
    for package in ["cablesim", "cablerobot"] {
        for f in files(&root.join("python/wheel").join(package), ".py")? {
            copy(&f, &stage.join("python").join(package).join(f.file_name().expect("a file has a name")))?;
        }
    }
    let staged = stage_data(fmu_dir, &stage.join("python").join(DATA), robots)?;
    if staged == 0 {
        return Err(format!("no FMU in {}: run `cargo xtask fmu` first", fmu_dir.display()));
    }
    std::fs::write(stage.join("pyproject.toml"), pyproject(&root.join("crates/cablesim-py/Cargo.toml")))
        .map_err(|e| format!("{}: {e}", stage.display()))?;
    let out = target.join("wheels");
    for old in files(&out, ".whl").unwrap_or_default() {
        std::fs::remove_file(&old).map_err(|e| format!("{}: {e}", old.display()))?;
    }
    let status = std::process::Command::new(maturin)
        .args(["build", "--release", "--quiet", "--out"])
        .arg(&out)
        .current_dir(&stage)
        .env("CARGO_TARGET_DIR", target)
        .status()
        .map_err(|e| format!("{}: {e}", maturin.display()))?;
    if !status.success() {
        return Err(format!("maturin build in {} failed", stage.display()));
    }
    match files(&out, ".whl")?.as_slice() {
        [wheel] => Ok(wheel.clone()),
        other => Err(format!("{} wheels in {}, expected one", other.len(), out.display())),
    }
}
