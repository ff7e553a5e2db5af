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
