//! The paper loop with no FMI and no master: the plant's 1 ms Dormand-Prince step, its outputs and the composite
//! law, 20 s of the composite run, in one Rust loop (`scenario::run_closed_loop`, as `run_paper` runs it).
//! `cargo xtask bench` compares the same loop through both FMUs in cablesim with it: what the FMI layer and the
//! master cost over the physics. The parameters pass through `black_box`, so that, as in an FMU, they are known
//! only at run time (the compiler would otherwise fold the paper's constants into the loop).
//! `--stop SECONDS` (default 20) runs the loop longer; prints the best wall time of `--runs N` (default 5) in
//! seconds, and the steps of one run.

use std::hint::black_box;
use std::time::Instant;

use cablerobot::control::{CompositeController, Reference};
use cablerobot::plant::ElasticPlant;
use cablerobot::scenario::{
    paper_controller_params, paper_plant_params, run_closed_loop, PAPER_PRETENSION, PAPER_SOLVER, PAPER_STEP,
};
use nalgebra::Vector3;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut runs, mut stop) = (5, 20.0);
    for pair in args.chunks(2) {
        match pair {
            [flag, n] if flag == "--runs" => runs = n.parse().expect("--runs takes a positive number"),
            [flag, t] if flag == "--stop" => stop = t.parse().expect("--stop takes a number of seconds"),
            _ => panic!("usage: physics_loop [--runs N] [--stop SECONDS]"),
        }
    }
    let mut best = f64::INFINITY;
    let mut steps = 0u64;
    for _ in 0..runs {
        let mut samples = 0u64;
        let began = Instant::now();
        let plant = ElasticPlant::new(black_box(paper_plant_params())).expect("the paper plant");
        let mut state = plant.initial_state(Vector3::zeros(), PAPER_PRETENSION).expect("its equilibrium").state;
        let mut controller = CompositeController::new(black_box(paper_controller_params())).expect("the law");
        let (step, solver) = (black_box(PAPER_STEP), black_box(PAPER_SOLVER));
        let summary =
            run_closed_loop(&plant, &mut state, &mut controller, &Reference::Paper, stop, step, &solver, 5.0, |_| {
                samples += 1
            })
            .expect("the paper run");
        best = best.min(began.elapsed().as_secs_f64());
        assert!(summary.diverged_at.is_none(), "the composite run must track");
        steps = samples - 1;
    }
    println!("{best:.6} {steps}");
}
