//! The general law against the planar one it generalises, and a spatial robot's closed loop.

use nalgebra::{SVector, Vector3, Vector6};

use super::*;
use crate::control::{CompositeController, ControllerInput, ReferenceSample};
use crate::integrate::{Solver, SolverMemory};
use crate::plant::CableModel;
use crate::scenario::paper_controller_params;
use crate::spatial::{SpatialElasticPlant, SpatialPlantParams};

#[test]
fn in_the_plane_with_one_redundant_cable_it_is_the_paper_law() {
    let paper = paper_controller_params();
    let mut planar = CompositeController::new(paper).unwrap();
    let mut general = GeneralController::new(GeneralControllerParams {
        platform: paper.geometry,
        drum_radius: paper.pulley_radius,
        kp: paper.kp,
        kv: paper.kv,
        ki: paper.ki,
        kd: paper.kd,
        bounds: CableBounds::uniform(&paper.bounds),
        rule: paper.rule,
        corrective: true,
        gravity_feedforward: None,
    })
    .unwrap();
    let integral = Vector3::new(0.01, -0.02, 0.005);
    planar.set_integral(integral);
    general.set_integral(integral);
    for (pose, rate, reference) in [
        (Vector3::new(0.01, 0.2, 0.05), Vector3::new(0.1, -0.3, 0.2), Vector3::new(0.0, 0.25, 0.1)),
        (Vector3::new(-0.1, -0.1, -0.1), Vector3::new(0.0, 0.5, -0.1), Vector3::new(0.05, 0.0, 0.0)),
    ] {
        let l1 = SVector::<f64, 4>::new(0.1, -0.2, 0.05, 0.3);
        let l2 = SVector::<f64, 4>::new(0.12, -0.1, 0.0, 0.25);
        let old = planar
            .evaluate(&ControllerInput {
                pose,
                pose_rate: rate,
                cable_length_rates: l1,
                motor_length_rates: l2,
                reference: ReferenceSample {
                    position: reference,
                    velocity: Vector3::zeros(),
                    acceleration: Vector3::zeros(),
                },
            })
            .unwrap();
        let new = general
            .evaluate(&GeneralInput {
                pose,
                twist: rate,
                cable_length_rates: l1,
                motor_length_rates: l2,
                reference_pose: reference,
                reference_twist: Vector3::zeros(),
            })
            .unwrap();
        assert!((old.torques - new.torques).amax() < 1e-11 * old.torques.amax(), "{} vs {}", old.torques, new.torques);
        assert_eq!(new.outcome == DistributionOutcome::WithinBounds, old.tensions_feasible);
    }
}

/// The box robot of the kinematics tests with a 25 kg platform.
fn spatial_plant() -> SpatialElasticPlant<8> {
    SpatialElasticPlant::new(SpatialPlantParams {
        geometry: crate::spatial::kinematics::tests::box_geometry(),
        body: crate::spatial::body::tests::body(),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        stiffness: SVector::repeat(2.0e4),
        cable_damping: SVector::zeros(),
        drum_radius: SVector::repeat(0.05),
        motor_inertia: SVector::repeat(1e-3),
        motor_damping: SVector::repeat(1e-3),
        viscous_friction: Vector6::zeros(),
        home: SpatialPose::identity(),
        cable_model: CableModel::Unilateral,
    })
    .unwrap()
}

/// Gains for a 2 Hz, 0.7-damped platform in the paper's scaling (w = r times the platform wrench).
fn spatial_controller(corrective: bool, feedforward: bool) -> GeneralController<SpatialGeometry<8>, 6, 8> {
    let plant = spatial_plant();
    let p = plant.params();
    let r = 0.05;
    let omega = 2.0 * std::f64::consts::PI * 2.0;
    let (m, i) = (p.body.mass, 1.0);
    let kp = SVector::<f64, 6>::new(m, m, m, i, i, i) * (omega * omega * r);
    let kv = SVector::<f64, 6>::new(m, m, m, i, i, i) * (1.4 * omega * r);
    GeneralController::new(GeneralControllerParams {
        platform: p.geometry,
        drum_radius: r,
        kp,
        kv,
        ki: kp * 0.5,
        kd: 20.0,
        bounds: CableBounds::uniform(&crate::control::TensionBounds { min: 10.0, max: 2000.0 }),
        rule: DistributionRule::MinLift,
        corrective,
        gravity_feedforward: feedforward.then_some((p.body, p.gravity)),
    })
    .unwrap()
}

/// The sampled loop of the paper's scenario: the controller reads at t_k, its torques are held over the step.
fn run(corrective: bool, feedforward: bool, target: &SpatialPose, seconds: f64) -> (SVector<f64, 6>, f64, usize) {
    let plant = spatial_plant();
    let mut controller = spatial_controller(corrective, feedforward);
    // Start at rest at home under the tensions the controller itself commands there.
    let kin = SpatialKinematics::at(&plant.params().geometry, &SpatialPose::identity()).unwrap();
    let g = plant.params().body.gravity_load(&kin.rotation, &plant.params().gravity);
    let bounds = CableBounds::uniform(&crate::control::TensionBounds { min: 10.0, max: 2000.0 });
    let start = distribute(&kin.jacobian, &(-g), &SVector::zeros(), &bounds).unwrap();
    let (mut state, _) = plant.holding_state(&SpatialPose::identity(), &start.tensions).unwrap();
    let solver = Solver::DormandPrince { rtol: 1e-9, atol: 1e-11, max_step: f64::INFINITY };
    let mut memory = SolverMemory::default();
    let h = 1e-3;
    let (mut min_tension, mut outside) = (f64::INFINITY, 0);
    let mut error = SVector::zeros();
    for k in 0..(seconds / h).round() as usize {
        let cables = plant.cables(&state).unwrap();
        min_tension = min_tension.min(cables.tensions.min());
        let out = controller
            .evaluate(&GeneralInput {
                pose: state.pose(),
                twist: state.twist(),
                cable_length_rates: cables.cable_length_rates,
                motor_length_rates: cables.motor_length_rates,
                reference_pose: *target,
                reference_twist: SVector::zeros(),
            })
            .unwrap();
        outside += usize::from(out.outcome != DistributionOutcome::WithinBounds);
        error = out.error;
        let input = crate::spatial::plant::SpatialInput { torques: out.torques, disturbance: Vector6::zeros() };
        plant.advance(&mut state, &input, k as f64 * h, (k + 1) as f64 * h, &solver, &mut memory).unwrap();
        controller.advance_integral(&out.error, h);
    }
    (error, min_tension, outside)
}

#[test]
fn a_spatial_robot_reaches_a_set_point_with_every_cable_taut() {
    let target = SpatialPose::from_euler_xyz(Vector3::new(0.05, -0.03, 0.04), Vector3::new(0.0, 0.05, -0.03));
    let (error, min_tension, outside) = run(true, true, &target, 4.0);
    assert!(error.amax() < 1e-3, "{error}");
    assert!(min_tension > 0.0 && outside == 0, "min tension {min_tension}, {outside} steps outside the bounds");
    // Without feed-forward the integral has to take up the weight (a sag of K_P^-1 r m g = 6 cm at first,
    // removed with the time constant K_P / K_I = 2 s): 8 mm left after 4 s, under 1 mm after 12 s.
    let (error, _, _) = run(true, false, &target, 4.0);
    assert!(error.amax() > 5e-3, "{error}");
    let (error, _, _) = run(true, false, &target, 12.0);
    assert!(error.amax() < 1e-3, "{error}");
}
