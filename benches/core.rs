//! ns per call of the hot paths: one 1 ms plant step (RK4 at 0.1 ms and 1 ms, and the default Dormand-Prince) and one
//! controller evaluation, on the paper preset mid-manoeuvre.

use cablerobot::control::{CompositeController, ControllerInput, Reference};
use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::plant::{ElasticPlant, Plant, PlantInput};
use cablerobot::scenario::{paper_controller_params, paper_plant_params, PAPER_SOLVER};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let eq = plant.initial_state(Vector3::new(0.05, 0.2, 0.1), 10.0).unwrap();
    let input = PlantInput::torques(eq.holding_torques * 1.01);
    for (name, solver) in [
        ("plant step 1 ms, RK4 h=0.1 ms", Solver::Rk4 { step: 1e-4 }),
        ("plant step 1 ms, RK4 h=1 ms", Solver::Rk4 { step: 1e-3 }),
        ("plant step 1 ms, Dormand-Prince rtol 1e-11 (the default)", PAPER_SOLVER),
    ] {
        let mut memory = SolverMemory::default();
        c.bench_function(name, |b| {
            b.iter(|| {
                let mut state = eq.state;
                plant.advance(&mut state, black_box(&input), 0.0, 1e-3, &solver, &mut memory).unwrap();
                black_box(state)
            })
        });
    }
    let controller = CompositeController::new(paper_controller_params()).unwrap();
    let out = plant.outputs(&eq.state, &input).unwrap();
    let control_input = ControllerInput {
        pose: out.pose,
        pose_rate: Vector3::new(0.01, -0.02, 0.03),
        cable_length_rates: out.cable_length_rates,
        motor_length_rates: out.motor_length_rates,
        reference: Reference::Paper.sample(1.3),
    };
    c.bench_function("controller evaluation", |b| b.iter(|| controller.evaluate(black_box(&control_input)).unwrap()));
}

criterion_group!(core, benches);
criterion_main!(core);
