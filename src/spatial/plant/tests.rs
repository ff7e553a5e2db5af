//! The spatial plant against independent facts: conservation of energy and momentum, static equilibrium, and
//! the planar model as the case of a robot whose geometry lies in a plane.

use nalgebra::{Matrix3, SVector, UnitQuaternion, Vector3, Vector6};

use super::*;
use crate::control::distribution::TensionBounds;
use crate::control::tension::{distribute, CableBounds, DistributionOutcome};
use crate::plant::{ElasticPlant, ElasticState, Plant, PlantInput, PlantParams};
use crate::spatial::body::tests::body;
use crate::spatial::kinematics::tests::box_geometry;

const TIGHT: Solver = Solver::DormandPrince { rtol: 1e-12, atol: 1e-14, max_step: 1e-3 };

fn params() -> SpatialPlantParams<8> {
    SpatialPlantParams {
        geometry: box_geometry(),
        body: body(),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        stiffness: SVector::repeat(2.0e4),
        cable_damping: SVector::zeros(),
        drum_radius: SVector::repeat(0.05),
        motor_inertia: SVector::repeat(1e-3),
        motor_damping: SVector::zeros(),
        viscous_friction: Vector6::zeros(),
        home: SpatialPose::identity(),
        cable_model: CableModel::Unilateral,
    }
}

fn pose() -> SpatialPose {
    SpatialPose::from_euler_xyz(Vector3::new(0.3, -0.2, 0.1), Vector3::new(0.1, 0.05, -0.2))
}

/// Tensions that hold the platform still at `pose` under gravity: J^T tau = -G.
fn holding(plant: &SpatialElasticPlant<8>, pose: &SpatialPose) -> (SpatialState<8>, SVector<f64, 8>) {
    let p = plant.params();
    let kin = SpatialKinematics::at(&p.geometry, pose).unwrap();
    let g = p.body.gravity_load(&kin.rotation, &p.gravity);
    let d = distribute(
        &kin.jacobian,
        &(-g),
        &SVector::zeros(),
        &CableBounds::uniform(&TensionBounds { min: 20.0, max: 2000.0 }),
    )
    .unwrap();
    assert_eq!(d.outcome, DistributionOutcome::WithinBounds);
    plant.holding_state(pose, &d.tensions).unwrap()
}

fn run(
    plant: &SpatialElasticPlant<8>,
    state: &mut SpatialState<8>,
    input: &SpatialInput<8>,
    seconds: f64,
    mut each: impl FnMut(&SpatialState<8>),
) {
    let mut memory = SolverMemory::default();
    let h = 1e-3;
    let steps = (seconds / h).round() as usize;
    for k in 0..steps {
        plant.advance(state, input, k as f64 * h, (k + 1) as f64 * h, &TIGHT, &mut memory).unwrap();
        each(state);
    }
}

#[test]
fn energy_is_conserved_while_cables_stretch_and_go_slack() {
    let plant = SpatialElasticPlant::new(params()).unwrap();
    let (mut state, _) = holding(&plant, &pose());
    // Thrown upwards and spinning: the upper cables go slack, the lower ones stretch; no torque on the drums.
    state.velocity = Vector3::new(0.2, -0.3, 0.6);
    state.angular_velocity = Vector3::new(0.8, -0.5, 1.2);
    let input = SpatialInput { torques: SVector::zeros(), disturbance: Vector6::zeros() };
    let e0 = plant.energy(&state).unwrap();
    let (mut worst, mut slack_seen, mut max_stretch) = (0.0f64, 0, 0.0f64);
    let start = plant.cables(&state).unwrap().tensions.max();
    run(&plant, &mut state, &input, 2.0, |s| {
        worst = worst.max((plant.energy(s).unwrap() - e0).abs() / e0.abs());
        let tensions = plant.cables(s).unwrap().tensions;
        slack_seen += tensions.iter().filter(|&&t| t == 0.0).count();
        max_stretch = max_stretch.max(tensions.max());
    });
    assert!(slack_seen > 100 && max_stretch > 1.1 * start, "slack {slack_seen}, tension {max_stretch} from {start}");
    assert!(worst < 1e-8, "relative energy drift {worst:e}");
}

#[test]
fn the_platform_stays_at_rest_under_the_holding_torques() {
    let plant = SpatialElasticPlant::new(params()).unwrap();
    let x = pose();
    let (mut state, torques) = holding(&plant, &x);
    let input = SpatialInput { torques, disturbance: Vector6::zeros() };
    let d = plant.derivative(&state, &input).unwrap();
    assert!(d.velocity.amax() < 1e-11 && d.angular_velocity.amax() < 1e-11, "{} {}", d.velocity, d.angular_velocity);
    assert!(d.motor_rates.amax() < 1e-9, "{}", d.motor_rates);
    run(&plant, &mut state, &input, 1.0, |_| {});
    assert!((state.position - x.position).amax() < 1e-10);
    assert!(state.pose().orientation.angle_to(&x.orientation) < 1e-10);
}

#[test]
fn a_torque_free_spinning_platform_keeps_its_momentum() {
    let mut p = params();
    p.gravity = Vector3::zeros();
    let plant = SpatialElasticPlant::new(p).unwrap();
    let x = pose();
    // A tension of -K: every drum paid out one metre more than the cable needs, every cable slack whatever the
    // platform's rotation.
    let (mut state, _) = plant.holding_state(&x, &SVector::repeat(-2.0e4)).unwrap();
    state.angular_velocity = Vector3::new(1.5, -2.0, 3.0);
    // Centre of mass at rest: v = -omega x rho.
    let rho = x.orientation * p.body.centre_of_mass;
    state.velocity = -state.angular_velocity.cross(&rho);
    let input = SpatialInput { torques: SVector::zeros(), disturbance: Vector6::zeros() };
    let momentum = |s: &SpatialState<8>| p.body.momentum(&s.pose().orientation.to_rotation_matrix(), &s.twist());
    let (l0, h0) = momentum(&state);
    let mut worst = 0.0f64;
    run(&plant, &mut state, &input, 2.0, |s| {
        assert!(plant.cables(s).unwrap().tensions.amax() == 0.0);
        let (l, h) = momentum(s);
        worst = worst.max((h - h0).norm() / h0.norm()).max((l - l0).norm());
    });
    // The body's angular velocity has changed (it tumbles: the inertia is not that of a sphere) ...
    assert!((state.angular_velocity - Vector3::new(1.5, -2.0, 3.0)).norm() > 0.1);
    // ... its momentum has not.
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn a_spatial_robot_whose_geometry_lies_in_a_plane_moves_as_the_planar_model() {
    let planar = crate::scenario::paper_plant_params();
    let planar = PlantParams { viscous_friction: Vector3::zeros(), coulomb_friction: Vector3::zeros(), ..planar };
    let lift = |a: &[nalgebra::Vector2<f64>; 4]| a.map(|v| Vector3::new(v.x, v.y, 0.0));
    let spatial = SpatialPlantParams {
        geometry: SpatialGeometry::new(lift(planar.geometry.anchors()), lift(planar.geometry.attachments())).unwrap(),
        body: RigidBody {
            mass: planar.mass,
            centre_of_mass: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(
                0.6 * planar.inertia_z,
                0.5 * planar.inertia_z,
                planar.inertia_z,
            )),
        },
        gravity: Vector3::new(0.0, -planar.gravity, 0.0),
        stiffness: SVector::repeat(planar.stiffness),
        cable_damping: SVector::zeros(),
        drum_radius: SVector::repeat(planar.pulley_radius),
        motor_inertia: SVector::repeat(planar.motor_inertia),
        motor_damping: SVector::repeat(planar.motor_damping),
        viscous_friction: Vector6::zeros(),
        home: SpatialPose::identity(),
        cable_model: CableModel::Unilateral,
    };
    let flat = ElasticPlant::new(planar).unwrap();
    let solid = SpatialElasticPlant::new(spatial).unwrap();
    let eq = flat.initial_state(Vector3::new(0.05, -0.03, 0.1), 10.0).unwrap();
    let mut a: ElasticState<4> = eq.state;
    a.pose_rate = Vector3::new(0.1, -0.2, 0.5);
    let mut b = SpatialState {
        position: Vector3::new(a.pose.x, a.pose.y, 0.0),
        orientation: *UnitQuaternion::from_euler_angles(0.0, 0.0, a.pose.z).quaternion(),
        velocity: Vector3::new(a.pose_rate.x, a.pose_rate.y, 0.0),
        angular_velocity: Vector3::new(0.0, 0.0, a.pose_rate.z),
        motor_angles: a.motor_angles,
        motor_rates: a.motor_rates,
    };
    let torques = eq.holding_torques + SVector::<f64, 4>::new(0.05, -0.02, 0.03, 0.0);
    let (mut ma, mut mb) = (SolverMemory::default(), SolverMemory::default());
    let mut worst = 0.0f64;
    for k in 0..1000 {
        let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
        flat.advance(&mut a, &PlantInput::torques(torques), t0, t1, &TIGHT, &mut ma).unwrap();
        solid
            .advance(&mut b, &SpatialInput { torques, disturbance: Vector6::zeros() }, t0, t1, &TIGHT, &mut mb)
            .unwrap();
        let phi = 2.0 * b.orientation.k.atan2(b.orientation.w);
        let diff = Vector3::new(b.position.x - a.pose.x, b.position.y - a.pose.y, phi - a.pose.z);
        worst = worst.max(diff.amax()).max((b.motor_angles - a.motor_angles).amax());
        assert!(b.position.z.abs() < 1e-15 && b.angular_velocity.xy().amax() < 1e-15);
    }
    assert!(a.pose_rate.amax() > 0.05, "it moves: {}", a.pose_rate);
    assert!(worst < 1e-9, "{worst:e}");
}
