//! The hot paths allocate nothing: a counting global allocator sees no allocation during plant steps
//! (RK4 and Dormand-Prince) and controller evaluations. (Its own test binary, so no other test interferes.)

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cablerobot::control::{CompositeController, ControllerInput, Reference};
use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::plant::{ElasticPlant, Plant, PlantInput};
use cablerobot::scenario::{paper_controller_params, paper_plant_params, PAPER_SOLVER};
use nalgebra::Vector3;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn plant_steps_and_controller_evaluations_do_not_allocate() {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let eq = plant.initial_state(Vector3::new(0.05, 0.2, 0.1), 10.0).unwrap();
    let input = PlantInput::torques(eq.holding_torques * 1.01);
    let mut controller = CompositeController::new(paper_controller_params()).unwrap();
    let dp = Solver::DormandPrince { rtol: 1e-8, atol: 1e-10, max_step: 1e-3 };
    let (mut s1, mut s2) = (eq.state, eq.state);
    let (mut m1, mut m2) = (SolverMemory::default(), SolverMemory::default());
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        plant.advance(&mut s1, &input, t, t + 1e-3, &Solver::Rk4 { step: 1e-4 }, &mut m1).unwrap();
        plant.advance(&mut s2, &input, t, t + 1e-3, &dp, &mut m2).unwrap();
        let out = plant.outputs(&s1, &input).unwrap();
        let u = controller
            .evaluate(&ControllerInput {
                pose: out.pose,
                pose_rate: out.pose_rate,
                cable_length_rates: out.cable_length_rates,
                motor_length_rates: out.motor_length_rates,
                reference: Reference::Paper.sample(t),
            })
            .unwrap();
        controller.advance_integral(&u.error, 1e-3);
    }
    let allocated = ALLOCATIONS.load(Ordering::SeqCst) - before;
    assert_eq!(allocated, 0, "{allocated} allocations in 200 steps");
}
