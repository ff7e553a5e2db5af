//! Presets (the paper's section IV, with the geometry assumptions written in the README) and the sampled
//! closed loop: the controller reads the plant at t_k, its torques are held over [t_k, t_k + h], then the
//! integral is updated with e(t_k). The FMU composition and the master step in this same order.

use nalgebra::{SVector, Vector2, Vector3};

use crate::control::{
    CompositeController, ControllerInput, ControllerOutput, ControllerParams, DistributionRule, Reference,
    TensionBounds,
};
use crate::error::ModelError;
use crate::geometry::Geometry;
use crate::integrate::{Solver, SolverMemory};
use crate::plant::{CableModel, ElasticPlant, Plant, PlantInput, PlantOutputs, PlantParams};

/// The four-cable planar robot of the paper.
pub const CABLES: usize = 4;

/// Anchors of CASPR's `KNTU_planar` frame (m).
pub const KNTU_ANCHORS: [[f64; 2]; CABLES] = [[-1.12, -1.05], [-1.12, 1.05], [1.12, -1.05], [1.12, 1.05]];
/// Half-width of the end-effector bar of the paper preset (m): widened from CASPR's 0.15 so that the paper's
/// gains stabilise the robot.
pub const WIDE_BAR_HALF_WIDTH: f64 = 0.25;
/// Half-width of CASPR's own KNTU end-effector bar (m).
pub const CASPR_BAR_HALF_WIDTH: f64 = 0.15;

/// The KNTU frame with a bar of half-width `half_width`: cables 1, 2 attach at the left end, 3, 4 at the right.
pub fn kntu_geometry(half_width: f64) -> Result<Geometry<CABLES>, ModelError> {
    let anchors = KNTU_ANCHORS.map(|[x, y]| Vector2::new(x, y));
    let b = [-half_width, -half_width, half_width, half_width].map(|x| Vector2::new(x, 0.0));
    Geometry::new(anchors, b)
}

/// The paper preset's geometry: the KNTU frame with the 0.5 m bar.
pub fn paper_geometry() -> Geometry<CABLES> {
    kntu_geometry(WIDE_BAR_HALF_WIDTH).expect("the paper geometry is valid")
}

/// CASPR's exact KNTU geometry (0.30 m bar), on which the paper's gains do not stabilise the robot.
pub fn caspr_geometry() -> Geometry<CABLES> {
    kntu_geometry(CASPR_BAR_HALF_WIDTH).expect("the CASPR geometry is valid")
}

/// Section IV: m = 2.5 kg, Iz = 0.03 kg m^2, Im = 0.6, r = 0.035 m, K = 1000 N/m, no damping or friction.
pub fn paper_plant_params() -> PlantParams<CABLES> {
    PlantParams {
        geometry: paper_geometry(),
        mass: 2.5,
        inertia_z: 0.03,
        motor_inertia: 0.6,
        pulley_radius: 0.035,
        stiffness: 1000.0,
        motor_damping: 0.0,
        viscous_friction: Vector3::zeros(),
        coulomb_friction: Vector3::zeros(),
        coulomb_velocity: Vector3::repeat(1e-3),
        gravity: 9.81,
        cable_model: CableModel::Unilateral,
    }
}

/// Section IV gains: K_P = 250, K_V = 40, K_I = 20, K_d = 350; t_min = 1 N with the min-lift rule.
pub fn paper_controller_params() -> ControllerParams<CABLES> {
    ControllerParams {
        geometry: paper_geometry(),
        pulley_radius: 0.035,
        kp: Vector3::repeat(250.0),
        kv: Vector3::repeat(40.0),
        ki: Vector3::repeat(20.0),
        kd: 350.0,
        bounds: TensionBounds { min: 1.0, max: PAPER_TMAX },
        rule: DistributionRule::MinLift,
        corrective: true,
    }
}

/// The largest commanded cable tension (N). The paper gives none; the composite run's largest tension is 54.65 N,
/// so 100 N leaves over 80 % margin, and holding it takes r t_max = 3.5 N m, a small geared DC motor's rating.
/// The min-lift rule only reports commands above it (`tensions_feasible`); `centre` uses it as its upper bound.
pub const PAPER_TMAX: f64 = 100.0;
/// The smallest cable tension at the initial rest state (N).
pub const PAPER_PRETENSION: f64 = 10.0;
/// Controller sampling period and communication step (s).
pub const PAPER_STEP: f64 = 1e-3;
/// The plant's default internal solver: Dormand-Prince 5(4) at rtol 1e-11, atol 1e-13, steps limited only by the
/// communication step. The cheapest measured candidate (README, `examples/solver_study.rs`) within 1e-8 (m, rad) of
/// a converged reference on both paper runs up to the rigid run's divergence: one step per 1 ms on the composite run
/// (0.8 us with the controller, against 2.9 us for RK4 at 0.1 ms), and small steps only while the rigid law loses
/// the robot.
pub const PAPER_SOLVER: Solver = Solver::DormandPrince { rtol: 1e-11, atol: 1e-13, max_step: f64::INFINITY };
/// |e| beyond which a run counts as diverged (m or rad).
pub const DIVERGENCE_THRESHOLD: f64 = 0.1;
/// |e| beyond which the platform has left the workspace and a run is ended (m or rad).
pub const RUNAWAY_THRESHOLD: f64 = 1.0;

/// One sampling instant of a closed-loop run.
#[derive(Debug, Clone, Copy)]
pub struct Sample<const N: usize> {
    pub time: f64,
    pub plant: PlantOutputs<N>,
    pub control: ControllerOutput<N>,
    pub reference: Vector3<f64>,
}

/// Figures of merit of a run, as printed by the main job.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// First time some |e| exceeded [`DIVERGENCE_THRESHOLD`].
    pub diverged_at: Option<f64>,
    /// max |e| per axis over t >= `settle_time`.
    pub max_error_after_settle: Vector3<f64>,
    pub min_tension: f64,
    pub max_tension: f64,
    /// The last sampling instant simulated.
    pub end_time: f64,
    /// True when the run was ended early because some |e| exceeded [`RUNAWAY_THRESHOLD`].
    pub ran_away: bool,
}

/// Runs `plant` under `controller` from `state` for `duration` at sampling period `step`, calling `observe`
/// at every sampling instant (t = 0 included). `settle_time` is where the error statistics start.
#[allow(clippy::too_many_arguments)]
pub fn run_closed_loop<P: Plant<N>, const N: usize>(
    plant: &P,
    state: &mut P::State,
    controller: &mut CompositeController<N>,
    reference: &Reference,
    duration: f64,
    step: f64,
    solver: &Solver,
    settle_time: f64,
    mut observe: impl FnMut(&Sample<N>),
) -> Result<Summary, ModelError> {
    crate::error::require_positive("communication step", step)?;
    let steps = (duration / step).round() as u64;
    let mut memory = SolverMemory::default();
    let mut summary = Summary {
        diverged_at: None,
        max_error_after_settle: Vector3::zeros(),
        min_tension: f64::INFINITY,
        max_tension: f64::NEG_INFINITY,
        end_time: 0.0,
        ran_away: false,
    };
    let mut input = PlantInput::torques(SVector::zeros());
    for k in 0..=steps {
        let t = k as f64 * step;
        let measured = plant.outputs(state, &input)?;
        let reference_sample = reference.sample(t);
        let control = controller.evaluate(&ControllerInput {
            pose: measured.pose,
            pose_rate: measured.pose_rate,
            cable_length_rates: measured.cable_length_rates,
            motor_length_rates: measured.motor_length_rates,
            reference: reference_sample,
        })?;
        input.torques = control.torques;
        // Only a plant with direct feedthrough (the rigid model's tensions) needs reading again with the new torques.
        let outputs = if P::OUTPUTS_DEPEND_ON_INPUT { plant.outputs(state, &input)? } else { measured };
        let sample = Sample { time: t, plant: outputs, control, reference: reference_sample.position };
        observe(&sample);
        if summary.diverged_at.is_none() && control.error.amax() > DIVERGENCE_THRESHOLD {
            summary.diverged_at = Some(t);
        }
        if t >= settle_time - 1e-12 {
            summary.max_error_after_settle = summary.max_error_after_settle.sup(&control.error.abs());
        }
        summary.min_tension = summary.min_tension.min(outputs.tensions.min());
        summary.max_tension = summary.max_tension.max(outputs.tensions.max());
        summary.end_time = t;
        if control.error.amax() > RUNAWAY_THRESHOLD {
            summary.ran_away = true;
            break;
        }
        if k == steps {
            break;
        }
        let t_next = (k + 1) as f64 * step;
        plant.advance(state, &input, t, t_next, solver, &mut memory)?;
        controller.advance_integral(&control.error, t_next - t);
    }
    Ok(summary)
}

/// The paper scenario on the elastic plant, with or without the corrective term.
pub fn run_paper(corrective: bool, observe: impl FnMut(&Sample<CABLES>)) -> Result<Summary, ModelError> {
    let plant = ElasticPlant::new(paper_plant_params())?;
    let mut state = plant.initial_state(Vector3::zeros(), PAPER_PRETENSION)?.state;
    let mut controller = CompositeController::new(ControllerParams { corrective, ..paper_controller_params() })?;
    run_closed_loop(
        &plant,
        &mut state,
        &mut controller,
        &Reference::Paper,
        20.0,
        PAPER_STEP,
        &PAPER_SOLVER,
        5.0,
        observe,
    )
}
