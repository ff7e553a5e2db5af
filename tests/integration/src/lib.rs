//! Tests that need more than one of the project's crates, so that no crate has to depend on another only for
//! its tests: the master on the robot's FMUs and the paper's specs, the master's closed loop against the core
//! library's, and the export layer's C boundary driven with the master's callbacks. The tests are in `tests/`;
//! this library holds what they share: where the built artifacts are, and the paper run as a study.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use cablesim::sinks::Results;
use cablesim::study::Plan;
use cablesim::system::{open_fmus, Schedule};

/// The workspace's root folder.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The target folder: `CARGO_TARGET_DIR` when set (a relative one is the workspace's), else the workspace's.
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => workspace().join(dir),
        None => workspace().join("target"),
    }
}

/// The packaged FMUs and systems (`cargo xtask fmu` writes them; the test command runs it first).
pub fn fmu_dir() -> PathBuf {
    let dir = target_dir().join("fmu");
    assert!(dir.join("CableRobot.ssp").exists(), "{} is missing: run `cargo xtask fmu` first", dir.display());
    dir
}

/// The cablesim binary, built here (a no-op when it is fresh) so that a test never runs a stale one.
pub fn cablesim_binary() -> &'static PathBuf {
    static BINARY: OnceLock<PathBuf> = OnceLock::new();
    BINARY.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args(["build", "--quiet", "--release", "--package", "cablesim", "--bin", "cablesim"])
            .env("CARGO_TARGET_DIR", target_dir())
            .status()
            .expect("run cargo");
        assert!(status.success(), "building cablesim failed");
        target_dir().join("release/cablesim")
    })
}

/// Runs cablesim in `cwd`: (exit code, stdout, stderr).
pub fn cablesim(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let out = Command::new(cablesim_binary()).args(args).current_dir(cwd).output().expect("run cablesim");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The paper's spec of its two runs (`examples/paper/figures.toml`) on the packaged system.
pub fn paper_plan(schedule: Schedule) -> Plan {
    let spec = workspace().join("examples/paper/figures.toml");
    let mut plan = Plan::from_file(&spec, Some(&fmu_dir().join("CableRobot.ssp"))).unwrap();
    plan.schedule = schedule;
    plan
}

/// One of the paper's runs (`rigid` or `composite`): every recorded column in memory, and its metrics by name.
pub fn paper_run(plan: &Plan, variant: &str) -> (Results, Vec<(String, Option<f64>)>) {
    let index = plan.variants.iter().position(|v| v.name == variant).expect("a variant of the paper spec");
    let (_, values) = plan.values(index as u64);
    let fmus = open_fmus(&plan.system_spec(index, &values).unwrap()).unwrap();
    let mut results = Results::default();
    let (_, measured) = plan.run_into(&fmus, index as u64, &mut results).unwrap();
    let metrics = plan.metrics.iter().map(|m| m.name.clone()).zip(measured.values).collect();
    (results, metrics)
}

/// A metric of [`paper_run`]'s by name.
pub fn metric(metrics: &[(String, Option<f64>)], name: &str) -> Option<f64> {
    metrics.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no metric {name}")).1
}
