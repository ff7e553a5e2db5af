//! The master's Jacobi closed loop through the FMUs against the core library's own closed loop. Needs
//! `cargo xtask fmu` first (the test command runs it).

use cablerobot_integration_tests::{paper_plan, paper_run};
use cablesim::system::Schedule;

#[test]
fn jacobi_through_the_fmus_equals_the_core_library_loop() {
    // The core loop samples exactly as the Jacobi schedule does: u(t_k) from the plant at t_k, then I += h e(t_k).
    // Only rounding differs: the FMU integrates to t_k + h, the core loop to (k + 1) h.
    let mut core = vec![];
    cablerobot::scenario::run_paper(true, |s| core.push((s.plant.pose, s.plant.tensions))).unwrap();
    let (r, _) = paper_run(&paper_plan(Schedule::Jacobi), "composite");
    let (x, y, phi, t1) = (
        r.column("plant.x").unwrap(),
        r.column("plant.y").unwrap(),
        r.column("plant.phi").unwrap(),
        r.column("plant.tension[1]").unwrap(),
    );
    assert_eq!(core.len(), r.times.len());
    let mut worst: f64 = 0.0;
    for (k, (pose, tension)) in core.iter().enumerate() {
        for (a, b) in [(x[k], pose.x), (y[k], pose.y), (phi[k], pose.z), (t1[k], tension[0])] {
            worst = worst.max((a - b).abs() / (1.0 + b.abs()));
        }
    }
    assert!(worst < 1e-12, "FMUs and core library differ by {worst:e}");
}
