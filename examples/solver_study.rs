//! Which internal solver the plant needs: both paper runs (composite law, 20 s; rigid law alone, with slack
//! cables, until the platform leaves the workspace) with each candidate, against a converged reference
//! (Dormand-Prince at rtol 1e-13, itself checked against RK4 at 10 us), and the cost of one 1 ms plant step.
//! `cargo run --release --example solver_study` prints the table the README shows.

use std::time::Instant;

use cablerobot::control::{CompositeController, ControllerParams, Reference};
use cablerobot::integrate::Solver;
use cablerobot::plant::ElasticPlant;
use cablerobot::scenario::{
    paper_controller_params, paper_plant_params, run_closed_loop, PAPER_PRETENSION, PAPER_STEP,
};
use nalgebra::Vector3;

/// Every sampling instant's pose, whether some cable was slack, and the run's wall time.
fn run(solver: Solver, corrective: bool) -> (Vec<Vector3<f64>>, Vec<bool>, f64) {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let mut state = plant.initial_state(Vector3::zeros(), PAPER_PRETENSION).unwrap().state;
    let mut controller =
        CompositeController::new(ControllerParams { corrective, ..paper_controller_params() }).unwrap();
    let (mut poses, mut slack) = (vec![], vec![]);
    let began = Instant::now();
    run_closed_loop(&plant, &mut state, &mut controller, &Reference::Paper, 20.0, PAPER_STEP, &solver, 5.0, |s| {
        poses.push(s.plant.pose);
        slack.push(s.plant.tensions.min() <= 0.0);
    })
    .unwrap();
    (poses, slack, began.elapsed().as_secs_f64())
}

/// Largest |pose - reference| over the first `n` samples (at most), and the number of samples compared.
fn deviation(a: &[Vector3<f64>], b: &[Vector3<f64>], n: usize) -> (f64, usize) {
    let n = a.len().min(b.len()).min(n);
    ((0..n).map(|k| (a[k] - b[k]).amax()).fold(0.0, f64::max), n)
}

fn main() {
    let candidates = [
        ("RK4, h = 1 ms", Solver::Rk4 { step: 1e-3 }),
        ("RK4, h = 0.5 ms", Solver::Rk4 { step: 5e-4 }),
        ("RK4, h = 0.1 ms", Solver::Rk4 { step: 1e-4 }),
        (
            "Dormand-Prince, rtol 1e-6, atol 1e-8",
            Solver::DormandPrince { rtol: 1e-6, atol: 1e-8, max_step: f64::INFINITY },
        ),
        (
            "Dormand-Prince, rtol 1e-8, atol 1e-10",
            Solver::DormandPrince { rtol: 1e-8, atol: 1e-10, max_step: f64::INFINITY },
        ),
        (
            "Dormand-Prince, rtol 1e-10, atol 1e-12",
            Solver::DormandPrince { rtol: 1e-10, atol: 1e-12, max_step: f64::INFINITY },
        ),
        (
            "Dormand-Prince, rtol 1e-11, atol 1e-13",
            Solver::DormandPrince { rtol: 1e-11, atol: 1e-13, max_step: f64::INFINITY },
        ),
        (
            "Dormand-Prince, rtol 1e-12, atol 1e-14",
            Solver::DormandPrince { rtol: 1e-12, atol: 1e-14, max_step: f64::INFINITY },
        ),
        ("RK4, h = 25 us", Solver::Rk4 { step: 2.5e-5 }),
    ];
    let reference = Solver::DormandPrince { rtol: 1e-13, atol: 1e-15, max_step: f64::INFINITY };
    let check = Solver::Rk4 { step: 1e-5 };
    for (corrective, label) in
        [(true, "composite law (corrective term on), 20 s"), (false, "rigid law alone (corrective term off)")]
    {
        let (truth, slack, _) = run(reference, corrective);
        let (rk4_fine, _, _) = run(check, corrective);
        let events: Vec<usize> = (1..slack.len()).filter(|&k| slack[k] != slack[k - 1]).collect();
        // The rigid run diverges (the paper's Fig. 2): past |e| > 0.1 its trajectory is chaotic, and no two
        // solvers, nor the reference and RK4 at 10 us, stay within 1e-8 of each other. Accuracy is judged up to
        // the divergence (|y - y_d| > 0.1 in the reference) and reported over the whole run as well.
        let diverged = truth
            .iter()
            .enumerate()
            .position(|(k, p)| (p - Reference::Paper.sample(k as f64 * PAPER_STEP).position).amax() > 0.1)
            .unwrap_or(truth.len());
        let (spread_div, _) = deviation(&truth, &rk4_fine, diverged);
        let (spread_all, _) = deviation(&truth, &rk4_fine, usize::MAX);
        println!(
            "\n{label}: {} samples, |e| > 0.1 from {}, cables slack first at {}; reference vs RK4 at 10 us: {spread_div:.1e} before the divergence, {spread_all:.1e} over the run\n",
            truth.len(),
            if diverged < truth.len() { format!("t = {:.3} s", diverged as f64 * PAPER_STEP) } else { "no time".into() },
            events.first().map(|&k| format!("t = {:.3} s ({} changes)", k as f64 * PAPER_STEP, events.len())).unwrap_or_else(|| "no time".into()),
        );
        println!("| solver | max error before \\|e\\| > 0.1 (m, rad) | over the whole run | \\|e\\| > 0.1 at | first slack cable at | ended at | us per 1 ms step |");
        println!("|---|---|---|---|---|---|---|");
        let divergence = |poses: &[Vector3<f64>]| {
            poses
                .iter()
                .enumerate()
                .position(|(k, p)| (p - Reference::Paper.sample(k as f64 * PAPER_STEP).position).amax() > 0.1)
        };
        let when =
            |k: Option<usize>| k.map(|k| format!("{:.3} s", k as f64 * PAPER_STEP)).unwrap_or_else(|| "never".into());
        for (name, solver) in candidates {
            let (poses, slack, seconds) = run(solver, corrective);
            let (before, _) = deviation(&poses, &truth, diverged);
            let (all, n) = deviation(&poses, &truth, usize::MAX);
            let first_slack = slack.iter().position(|&s| s);
            println!(
                "| {name} | {before:.1e} | {all:.1e} | {} | {} | {:.3} s | {:.2} |",
                when(divergence(&poses)),
                when(first_slack),
                (poses.len() - 1) as f64 * PAPER_STEP,
                seconds / n as f64 * 1e6
            );
        }
    }
}
