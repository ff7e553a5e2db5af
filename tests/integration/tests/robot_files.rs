//! A spatial robot's FMUs, built from its robot file by `cargo xtask fmu` (no Rust written for it), run by the
//! master: the closed loop through the FMUs equals the core's own loop of the robot's scenario. Needs
//! `cargo xtask fmu` first (the test command runs it).

use std::path::Path;

use cablerobot_integration_tests::{cablesim, fmu_dir, workspace};
use cablerobot_robots::Robot;

/// The columns of a CSV that cablesim wrote, by name.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(|s| s.trim_matches('"').to_owned()).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    (names, rows)
}

struct Scratch(std::path::PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("robot-files-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

#[test]
fn the_shipped_spatial_robots_fmus_run_as_the_core_does() {
    for (name, seconds) in [("ipanema1", 3.0), ("cogiro", 3.0)] {
        let robot = Robot::load(&workspace().join(format!("robots/{name}.toml"))).unwrap();
        let ssp = fmu_dir().join(name).join(format!("{name}.ssp"));
        let w = scratch(name);
        let stop = seconds.to_string();
        let (code, _, stderr) =
            cablesim(&["run", ssp.to_str().unwrap(), "--jacobi", "--stop", &stop, "--csv", "r.csv"], &w.0);
        assert_eq!(code, 0, "{stderr}");
        let (names, rows) = read_csv(&w.0.join("r.csv"));
        let column =
            |n: &str| names.iter().position(|c| c == n).unwrap_or_else(|| panic!("no column {n} in {names:?}"));
        let (x, z, beta, t1) = (column("plant.x"), column("plant.z"), column("plant.beta"), column("plant.tension[1]"));
        let mut core = vec![];
        let summary = cablerobot_robots::scenario::run(&robot, true, seconds, |s| core.push(s)).unwrap();
        assert!(summary.diverged_at.is_none());
        assert_eq!(core.len(), rows.len(), "{name}");
        let mut worst: f64 = 0.0;
        for (row, sample) in rows.iter().zip(&core) {
            for (a, b) in [
                (row[x], sample.pose[0]),
                (row[z], sample.pose[2]),
                (row[beta], sample.pose[4]),
                (row[t1], sample.tensions[0]),
            ] {
                worst = worst.max((a - b).abs() / (1.0 + b.abs()));
            }
        }
        // Only rounding differs (the FMUs pass the pose through their outputs, the quaternion normalised twice).
        assert!(worst < 1e-9, "{name}: FMUs and core differ by {worst:e}");
    }
}

/// A planar robot file's FMUs are the paper's binaries configured by it: KNTU's run as the core's scenario does,
/// started from the same rest (the plant's `pretension`, the smallest of the scenario's initial tensions) and
/// integrated at the scenario's tolerances. The controller FMU's internal force is the paper's rule, the core's
/// scenario the general distribution: with one degree of redundancy they agree.
#[test]
fn a_planar_robot_files_fmus_run_as_the_core_does() {
    let robot = Robot::load(&workspace().join("robots/kntu_planar.toml")).unwrap();
    let seconds = 3.0;
    let rest = cablerobot_robots::scenario::planar_rest_tensions::<4>(&robot).unwrap();
    let ssp = fmu_dir().join("kntu_planar/kntu_planar.ssp");
    let w = scratch("kntu_planar");
    let (stop, pretension) = (seconds.to_string(), format!("plant.pretension={:e}", rest.min()));
    let (code, _, stderr) = cablesim(
        &[
            "run",
            ssp.to_str().unwrap(),
            "--jacobi",
            "--stop",
            &stop,
            "--set",
            &pretension,
            "--set",
            "plant.rtol=1e-10",
            "--set",
            "plant.atol=1e-12",
            "--csv",
            "r.csv",
        ],
        &w.0,
    );
    assert_eq!(code, 0, "{stderr}");
    let (names, rows) = read_csv(&w.0.join("r.csv"));
    let column = |n: &str| names.iter().position(|c| c == n).unwrap_or_else(|| panic!("no column {n} in {names:?}"));
    let columns = ["plant.x", "plant.y", "plant.phi", "plant.tension[1]", "plant.tension[4]"].map(column);
    let mut core = vec![];
    let summary = cablerobot_robots::scenario::run(&robot, true, seconds, |s| core.push(s)).unwrap();
    assert!(summary.diverged_at.is_none());
    assert_eq!(core.len(), rows.len());
    let mut worst: f64 = 0.0;
    for (row, sample) in rows.iter().zip(&core) {
        let expected = [sample.pose[0], sample.pose[1], sample.pose[2], sample.tensions[0], sample.tensions[3]];
        for (&c, b) in columns.iter().zip(expected) {
            worst = worst.max((row[c] - b).abs() / (1.0 + b.abs()));
        }
    }
    assert!(worst < 1e-9, "kntu_planar: FMUs and core differ by {worst:e}");
    // The controller is KNTU's: its gains per axis, as the file gives them (250, 250, 25).
    let controller = fmu_dir().join("kntu_planar/kntu_planar_controller.fmu");
    let (code, info, stderr) = cablesim(&["info", controller.to_str().unwrap()], &w.0);
    assert_eq!(code, 0, "{stderr}");
    let kp: Vec<&str> = info.lines().filter(|l| l.starts_with("KP")).collect();
    assert_eq!(kp.len(), 3, "{info}");
    assert!(kp[2].starts_with("KP[3]") && kp[2].split_whitespace().nth(4) == Some("25"), "{kp:?}");
}

/// The spatial robots' K-Kd studies (examples/robots/*_K_Kd.toml) read as written (every cable's K varied
/// together, 9 x 10 runs), and their scenario at the nominal stiffness at two of their Kd factors: 0.01 of the
/// file's Kd, next to the rigid law, diverges; the file's own holds the robot with every cable taut.
#[test]
fn the_spatial_k_kd_studies_lose_the_robot_near_the_rigid_law_and_keep_it_at_the_files_gains() {
    for robot in ["ipanema1", "cogiro"] {
        let w = scratch(&format!("kkd-{robot}"));
        let study = workspace().join(format!("examples/robots/{robot}_K_Kd.toml"));
        let system = fmu_dir().join(robot).join(format!("{robot}.ssp"));
        let plan = cablesim::study::Plan::from_file(&study, Some(&system)).unwrap();
        assert_eq!(plan.parameters[0].targets.len(), 8, "{robot}: plant.K[*] is every cable's K");
        assert_eq!(plan.grid_sizes(), vec![9, 10]);
        let scenario = workspace().join(format!("examples/robots/{robot}.toml"));
        let spec = format!(
            "include = {:?}\nsystem = {:?}\nstop = 4.0\nstop_when = \"diverged_at\"\n[[parameter]]\nname = \"plant.K[*]\"\nrelative = true\nvalues = [1.0]\n[[parameter]]\nname = \"controller.Kd\"\nrelative = true\nvalues = [0.01, 1.0]\n",
            scenario.to_str().unwrap(),
            system.to_str().unwrap()
        );
        std::fs::write(w.0.join("spec.toml"), spec).unwrap();
        let (code, stdout, stderr) = cablesim(&["sweep", "spec.toml", "--out", "out"], &w.0);
        assert_eq!(code, 0, "{robot}: {stdout}{stderr}");
        let (names, rows) = {
            let text = std::fs::read_to_string(w.0.join("out/runs.csv")).unwrap();
            let mut lines = text.lines();
            let names: Vec<String> = lines.next().unwrap().split(',').map(|h| h.trim_matches('"').to_owned()).collect();
            let rows: Vec<Vec<String>> =
                lines.map(|l| l.split(',').map(|c| c.trim_matches('"').to_owned()).collect()).collect();
            (names, rows)
        };
        let at = |row: &[String], name: &str| row[names.iter().position(|n| n == name).unwrap()].clone();
        assert_eq!(rows.len(), 2, "{robot}");
        assert!(!at(&rows[0], "diverged_at").is_empty(), "{robot}: Kd x 0.01 diverges: {:?}", rows[0]);
        assert!(at(&rows[1], "diverged_at").is_empty(), "{robot}: the file's Kd holds it: {:?}", rows[1]);
        assert!(at(&rows[1], "min_tension").parse::<f64>().unwrap() > 0.0);
    }
}

/// `cargo xtask fmu --robot` writes each robot's scenario spec and its figures spec beside its system: the two
/// laws run from them as written, the rigid law alone diverging and the composite law holding the robot.
#[test]
fn the_generated_figures_specs_run_the_rigid_and_the_composite_law() {
    for name in ["kntu_planar", "ipanema1"] {
        let w = scratch(&format!("figures-{name}"));
        let spec = fmu_dir().join(name).join(format!("{name}_figures.toml"));
        let (code, stdout, stderr) = cablesim(&["sweep", spec.to_str().unwrap(), "--out", "out"], &w.0);
        assert_eq!(code, 0, "{name}: {stdout}{stderr}");
        let text = std::fs::read_to_string(w.0.join("out/runs.csv")).unwrap();
        let mut lines = text.lines();
        let names: Vec<String> = lines.next().unwrap().split(',').map(|h| h.trim_matches('"').to_owned()).collect();
        let rows: Vec<Vec<String>> =
            lines.map(|l| l.split(',').map(|c| c.trim_matches('"').to_owned()).collect()).collect();
        let at = |row: &[String], n: &str| row[names.iter().position(|c| c == n).unwrap()].clone();
        assert_eq!(rows.iter().map(|r| at(r, "variant")).collect::<Vec<_>>(), ["rigid", "composite"], "{name}");
        assert!(!at(&rows[0], "diverged_at").is_empty(), "{name}: the rigid law diverges: {:?}", rows[0]);
        assert!(at(&rows[1], "diverged_at").is_empty(), "{name}: the composite law holds: {:?}", rows[1]);
        assert!(at(&rows[1], "min_tension").parse::<f64>().unwrap() > 0.0, "{name}");
    }
}
