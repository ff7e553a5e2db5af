//! A robot file's own scenario in the core alone (no FMU): its plant under the composite law or the rigid law
//! alone, sampled at the file's step, following its trajectory from rest at home. The FMUs compose the same
//! loop; this is the reference their results are compared with, and what the README's robot table reports.

use nalgebra::{SVector, Vector3};

use cablerobot::control::general::{GeneralController, GeneralControllerParams, GeneralInput};
use cablerobot::control::tension::{distribute, DistributionOutcome};
use cablerobot::geometry::Geometry;
use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::plant::{CableModel, ElasticPlant, Plant, PlantInput, PlantParams};
use cablerobot::spatial::plant::SpatialInput;
use cablerobot::spatial::{SpatialElasticPlant, SpatialKinematics};

use crate::robot::{Kind, Robot};

/// The solver of the robot scenarios: the paper's tolerances.
pub const SOLVER: Solver = Solver::DormandPrince { rtol: 1e-10, atol: 1e-12, max_step: f64::INFINITY };

/// |e| beyond which a run is stopped as diverged (m or rad).
pub const RUNAWAY: f64 = 1.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSummary {
    /// The largest position error |p_d - p| component (m) and orientation error component (rad).
    pub max_position_error: f64,
    pub max_angle_error: f64,
    pub min_tension: f64,
    pub max_tension: f64,
    /// Sampling instants at which the commanded tensions had to exceed t_max to give the wrench ...
    pub above_maximum: usize,
    /// ... and at which not even that gave it (a cable would have had to push).
    pub wrench_not_met: usize,
    /// Where |e| exceeded [`RUNAWAY`] and the run was stopped.
    pub diverged_at: Option<f64>,
    pub end_time: f64,
}

/// One sampling instant, for plots: time, pose error, tensions.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSample {
    pub time: f64,
    /// The pose in the robot's coordinates (x, y, phi or x, y, z and the quaternion's XYZ angles).
    pub pose: Vec<f64>,
    pub error: Vec<f64>,
    pub tensions: Vec<f64>,
}

impl RobotSummary {
    fn new() -> Self {
        RobotSummary {
            max_position_error: 0.0,
            max_angle_error: 0.0,
            min_tension: f64::INFINITY,
            max_tension: f64::NEG_INFINITY,
            above_maximum: 0,
            wrench_not_met: 0,
            diverged_at: None,
            end_time: 0.0,
        }
    }

    /// Takes one instant in; false when the run must stop.
    fn record(&mut self, time: f64, error: &[f64], tensions: &[f64], outcome: DistributionOutcome, dof: usize) -> bool {
        let translations = if dof == 3 { 2 } else { 3 };
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        self.max_position_error = self.max_position_error.max(amax(&error[..translations]));
        self.max_angle_error = self.max_angle_error.max(amax(&error[translations..]));
        self.min_tension = tensions.iter().fold(self.min_tension, |m, &t| m.min(t));
        self.max_tension = tensions.iter().fold(self.max_tension, |m, &t| m.max(t));
        self.above_maximum += usize::from(outcome == DistributionOutcome::AboveMaximum);
        self.wrench_not_met += usize::from(outcome == DistributionOutcome::WrenchNotMet);
        self.end_time = time;
        if !(amax(error) <= RUNAWAY) {
            self.diverged_at = Some(time);
            return false;
        }
        true
    }
}

/// Runs the robot's scenario to `stop` with the composite law (`corrective`) or the rigid law alone.
pub fn run(
    robot: &Robot,
    corrective: bool,
    stop: f64,
    observe: impl FnMut(RobotSample),
) -> Result<RobotSummary, String> {
    let n = robot.cables.len();
    match robot.kind {
        Kind::Planar => crate::with_cables!(n, |N| run_planar::<N>(robot, corrective, stop, observe), unreachable!()),
        Kind::Spatial => crate::with_cables!(n, |N| run_spatial::<N>(robot, corrective, stop, observe), unreachable!()),
    }
}

/// The planar robot's plant parameters (one stiffness, drum and no friction: what the planar core takes).
pub fn planar_plant_params<const N: usize>(robot: &Robot) -> Result<PlantParams<N>, String> {
    let stiffness = robot.cables[0].stiffness;
    if let Some(i) = robot.cables.iter().position(|c| c.stiffness != stiffness || c.damping != 0.0) {
        return Err(format!(
            "cable[{}]: the planar model takes one stiffness and no cable damping for all cables (cable 1 has K = {stiffness})",
            i + 1
        ));
    }
    Ok(PlantParams {
        geometry: planar_geometry(robot)?,
        mass: robot.body.mass,
        inertia_z: robot.body.inertia[(2, 2)],
        motor_inertia: robot.drum.inertia,
        pulley_radius: robot.drum.radius,
        stiffness,
        motor_damping: robot.drum.damping,
        viscous_friction: Vector3::zeros(),
        coulomb_friction: Vector3::zeros(),
        coulomb_velocity: Vector3::repeat(1e-3),
        gravity: -robot.gravity.y,
        cable_model: CableModel::Unilateral,
    })
}

pub fn planar_geometry<const N: usize>(robot: &Robot) -> Result<Geometry<N>, String> {
    if robot.cables.len() != N {
        return Err(format!("{} has {} cables, not {N}", robot.name, robot.cables.len()));
    }
    Geometry::new(
        std::array::from_fn(|i| robot.cables[i].anchor.xy()),
        std::array::from_fn(|i| robot.cables[i].attachment.xy()),
    )
    .map_err(|e| e.to_string())
}

/// The general law's parameters for a planar robot.
pub fn planar_controller_params<const N: usize>(
    robot: &Robot,
) -> Result<GeneralControllerParams<Geometry<N>, 3, N>, String> {
    let c = &robot.controller;
    let gains = |g: &[f64]| Vector3::from_column_slice(g);
    Ok(GeneralControllerParams {
        platform: planar_geometry(robot)?,
        drum_radius: robot.drum.radius,
        kp: gains(&c.kp),
        kv: gains(&c.kv),
        ki: gains(&c.ki),
        kd: c.kd,
        bounds: robot.bounds(),
        rule: c.rule,
        corrective: c.corrective,
        gravity_feedforward: c.gravity_feedforward.then_some(robot.body.mass * -robot.gravity.y),
    })
}

/// The tensions a planar robot's scenario starts with, at rest at home: the least within bounds that hold it.
pub fn planar_rest_tensions<const N: usize>(robot: &Robot) -> Result<SVector<f64, N>, String> {
    let home = Vector3::from_column_slice(&robot.home);
    let kin =
        cablerobot::kinematics::Kinematics::at(&planar_geometry::<N>(robot)?, &home).map_err(|e| e.to_string())?;
    let weight = Vector3::new(0.0, robot.body.mass * -robot.gravity.y, 0.0);
    let held = distribute(&kin.jacobian, &(-weight), &SVector::zeros(), &robot.bounds()).map_err(|e| e.to_string())?;
    Ok(held.tensions)
}

fn step_count(robot: &Robot, stop: f64) -> usize {
    (stop / robot.step).round() as usize
}

fn run_planar<const N: usize>(
    robot: &Robot,
    corrective: bool,
    stop: f64,
    mut observe: impl FnMut(RobotSample),
) -> Result<RobotSummary, String> {
    let plant = ElasticPlant::new(planar_plant_params::<N>(robot)?).map_err(|e| e.to_string())?;
    let mut params = planar_controller_params::<N>(robot)?;
    params.corrective = corrective;
    let mut controller = GeneralController::new(params).map_err(|e| e.to_string())?;
    let home = Vector3::from_column_slice(&robot.home);
    let kin = cablerobot::kinematics::Kinematics::at(&params.platform, &home).map_err(|e| e.to_string())?;
    let held = planar_rest_tensions::<N>(robot)?;
    let p = plant.params();
    let mut state = cablerobot::plant::ElasticState {
        pose: home,
        pose_rate: Vector3::zeros(),
        motor_angles: (kin.cable_lengths - plant.home_lengths() - held / p.stiffness) / p.pulley_radius,
        motor_rates: SVector::zeros(),
    };
    let mut summary = RobotSummary::new();
    let mut memory = SolverMemory::default();
    let mut input = PlantInput::torques(SVector::zeros());
    for k in 0..=step_count(robot, stop) {
        let t = k as f64 * robot.step;
        let measured = plant.outputs(&state, &input).map_err(|e| e.to_string())?;
        let (reference, twist) = robot.reference(t);
        let reference_pose =
            Vector3::new(reference.position.x, reference.position.y, reference.orientation.euler_angles().2);
        let out = controller
            .evaluate(&GeneralInput {
                pose: measured.pose,
                twist: measured.pose_rate,
                cable_length_rates: measured.cable_length_rates,
                motor_length_rates: measured.motor_length_rates,
                reference_pose,
                reference_twist: Vector3::new(twist[0], twist[1], twist[5]),
            })
            .map_err(|e| format!("t = {t}: {e}"))?;
        observe(RobotSample {
            time: t,
            pose: measured.pose.as_slice().to_vec(),
            error: out.error.as_slice().to_vec(),
            tensions: measured.tensions.as_slice().to_vec(),
        });
        if !summary.record(t, out.error.as_slice(), measured.tensions.as_slice(), out.outcome, 3)
            || k == step_count(robot, stop)
        {
            break;
        }
        input.torques = out.torques;
        plant
            .advance(&mut state, &input, t, t + robot.step, &SOLVER, &mut memory)
            .map_err(|e| format!("t = {t}: {e}"))?;
        controller.advance_integral(&out.error, robot.step);
    }
    Ok(summary)
}

fn run_spatial<const N: usize>(
    robot: &Robot,
    corrective: bool,
    stop: f64,
    mut observe: impl FnMut(RobotSample),
) -> Result<RobotSummary, String> {
    let plant = SpatialElasticPlant::new(robot.spatial_plant_params::<N>()?).map_err(|e| e.to_string())?;
    let mut params = robot.spatial_controller_params::<N>()?;
    params.corrective = corrective;
    let mut controller = GeneralController::new(params).map_err(|e| e.to_string())?;
    let home = robot.home_pose();
    let kin = SpatialKinematics::at(&params.platform, &home).map_err(|e| e.to_string())?;
    let load = robot.body.gravity_load(&kin.rotation, &robot.gravity);
    let held = distribute(&kin.jacobian, &(-load), &SVector::zeros(), &robot.bounds()).map_err(|e| e.to_string())?;
    let (mut state, _) = plant.holding_state(&home, &held.tensions).map_err(|e| e.to_string())?;
    let mut summary = RobotSummary::new();
    let mut memory = SolverMemory::default();
    for k in 0..=step_count(robot, stop) {
        let t = k as f64 * robot.step;
        let cables = plant.cables(&state).map_err(|e| format!("t = {t}: {e}"))?;
        let (reference_pose, reference_twist) = robot.reference(t);
        let out = controller
            .evaluate(&GeneralInput {
                pose: state.pose(),
                twist: state.twist(),
                cable_length_rates: cables.cable_length_rates,
                motor_length_rates: cables.motor_length_rates,
                reference_pose,
                reference_twist,
            })
            .map_err(|e| format!("t = {t}: {e}"))?;
        let angles = cablerobot::spatial::rotation::quaternion_to_euler_xyz(&state.pose().orientation);
        observe(RobotSample {
            time: t,
            pose: [state.position.as_slice(), angles.as_slice()].concat(),
            error: out.error.as_slice().to_vec(),
            tensions: cables.tensions.as_slice().to_vec(),
        });
        if !summary.record(t, out.error.as_slice(), cables.tensions.as_slice(), out.outcome, 6)
            || k == step_count(robot, stop)
        {
            break;
        }
        let input = SpatialInput { torques: out.torques, disturbance: SVector::zeros() };
        plant
            .advance(&mut state, &input, t, t + robot.step, &SOLVER, &mut memory)
            .map_err(|e| format!("t = {t}: {e}"))?;
        controller.advance_integral(&out.error, robot.step);
    }
    Ok(summary)
}
