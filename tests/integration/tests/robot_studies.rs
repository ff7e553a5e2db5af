//! Studies of the robot from specs that include the paper's (`examples/paper/paper.toml`): under the same drawn
//! plants the composite law keeps every run while the rigid law loses every one, the pass flags follow the
//! paper spec's bounds, and a plant that cannot be built is a failed row that makes the exit status non-zero.
//! Needs `cargo xtask fmu` first (the test command runs it).

use std::path::Path;

use cablerobot_integration_tests::{cablesim, fmu_dir, workspace};
use fmi_import::fmu::TempDir;

/// Writes a spec that includes the paper's, on the packaged system, followed by `body`; runs `cablesim sweep`.
fn sweep(dir: &Path, body: &str, args: &[&str]) -> (i32, String, String) {
    let spec = dir.join("spec.toml");
    let paper = workspace().join("examples/paper/paper.toml");
    let system = fmu_dir().join("CableRobot.ssp");
    let text = format!("include = {:?}\nsystem = {:?}\n{body}", paper.to_str().unwrap(), system.to_str().unwrap());
    std::fs::write(&spec, text).unwrap();
    let mut all = vec!["sweep", spec.to_str().unwrap()];
    all.extend(args);
    cablesim(&all, dir)
}

const MONTE_CARLO: &str = r#"
stop = 6.0
stop_when = "diverged_at"
seed = 11
samples = 4

[[variant]]
name = "composite"
fixed = { "controller.corrective" = true }

[[variant]]
name = "rigid"
fixed = { "controller.corrective" = false }

[[parameter]]
name = "plant.m"
relative = true
distribution = "uniform"
low = 0.8
high = 1.2

[[parameter]]
name = "plant.K"
distribution = "lognormal"
mu = 6.9
sigma = 0.3
low = 500.0
high = 2000.0
"#;

fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(|h| h.trim_matches('"').to_owned()).collect();
    (header, lines.map(|l| l.split(',').map(|c| c.trim_matches('"').to_owned()).collect()).collect())
}

#[test]
fn under_the_same_plants_the_composite_law_keeps_every_run_and_the_rigid_law_loses_every_one() {
    let dir = TempDir::new("robot-mc").unwrap();
    let out = dir.0.join("out");
    let (code, stdout, stderr) = sweep(&dir.0, MONTE_CARLO, &["--out", out.to_str().unwrap(), "--no-plots"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("8 runs in ") && stdout.contains("4 ok, 4 stopped"), "{stdout}");
    let (header, rows) = table(&out.join("runs.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for k in 0..4 {
        let (composite, rigid) = (&rows[k], &rows[k + 4]);
        assert_eq!((composite[col("variant")].as_str(), rigid[col("variant")].as_str()), ("composite", "rigid"));
        assert_eq!(composite[col("plant.m")], rigid[col("plant.m")], "the same plant for both laws");
        assert_eq!(composite[col("status")], "ok");
        assert_eq!(composite[col("diverged_at")], "", "the composite law never diverges");
        let diverged: f64 = rigid[col("diverged_at")].parse().unwrap();
        assert!((1.5..3.5).contains(&diverged), "the rigid law diverges around 2 s: {diverged}");
        assert_eq!((rigid[col("status")].as_str(), rigid[col("passes")].as_str()), ("stopped", "0"));
        assert_eq!(rigid[col("end_time")], rigid[col("diverged_at")], "a diverged run ends there");
        // Its errors after 5 s were never measured: empty, not zero.
        assert_eq!(rigid[col("max_e_y")], "");
        // The composite run passes exactly when the paper spec's bounds hold.
        let v = |name: &str| composite[col(name)].parse::<f64>().unwrap();
        let within = v("max_e_x") <= 2e-3 && v("max_e_y") <= 5e-3 && v("max_e_phi") <= 5e-3 && v("min_tension") > 1.0;
        assert_eq!(composite[col("passes")], if within { "1" } else { "0" }, "{composite:?}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let passing = rows.iter().filter(|r| r[col("variant")] == "composite" && r[col("passes")] == "1").count();
    assert_eq!(summary["variants"]["composite"]["passing"].as_u64().unwrap() as usize, passing);
    assert_eq!(summary["variants"]["composite"]["fraction_passing"].as_f64().unwrap(), passing as f64 / 4.0);
    assert_eq!(summary["variants"]["rigid"]["fraction_passing"].as_f64().unwrap(), 0.0);
    assert!(summary["pass"][1]["source"].as_str().unwrap().contains("the paper states no number"), "{summary}");
}

#[test]
fn a_plant_that_cannot_be_built_is_a_failed_row_and_the_exit_status_says_so() {
    let dir = TempDir::new("robot-fail").unwrap();
    let body = "stop = 5.5\n[[parameter]]\nname = \"plant.K\"\nvalues = [1000.0, -5.0, 2000.0]\n";
    let out = dir.0.join("out");
    let (code, stdout, stderr) = sweep(&dir.0, body, &["--out", out.to_str().unwrap()]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("2 ok, 1 failed") && stderr.contains("1 of 3 runs failed"), "{stdout}{stderr}");
    let (header, rows) = table(&out.join("runs.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!((rows[0][col("status")].as_str(), rows[2][col("status")].as_str()), ("ok", "ok"));
    assert_eq!(rows[1][col("status")], "failed");
    assert!(rows[1][col("reason")].contains("stiffness"), "{:?}", rows[1]);
    let (code, _, stderr) = sweep(&dir.0, body, &["--out", out.to_str().unwrap(), "--allow-failures"]);
    assert_eq!(code, 0, "{stderr}");
}
