//! The physics on each shipped spatial robot's own numbers (IPAnema 1: fully constrained, centred body;
//! CoGiRo: suspended, centre of mass off P, full inertia), against independent facts: the Jacobian against
//! finite differences, energy conserved while cables stretch and go slack, the platform held still by the
//! torques the distribution computes, a tumbling platform's momentum, and the distribution's wrench.

use std::path::Path;

use nalgebra::{SVector, UnitQuaternion, Vector3, Vector6};

use cablerobot::control::tension::{distribute, DistributionOutcome};
use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::spatial::plant::SpatialInput;
use cablerobot::spatial::{SpatialElasticPlant, SpatialKinematics, SpatialPose, SpatialState};
use cablerobot_robots::Robot;

const SPATIAL: [&str; 2] = ["ipanema1", "cogiro"];
const TIGHT: Solver = Solver::DormandPrince { rtol: 1e-12, atol: 1e-14, max_step: 1e-3 };

fn load(name: &str) -> Robot {
    Robot::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../robots/{name}.toml"))).unwrap()
}

fn plant(r: &Robot) -> SpatialElasticPlant<8> {
    SpatialElasticPlant::new(r.spatial_plant_params::<8>().unwrap()).unwrap()
}

/// A pose off home: 5 cm and a few degrees away.
fn off_home(r: &Robot) -> SpatialPose {
    let home = r.home_pose();
    SpatialPose {
        position: home.position + Vector3::new(0.05, -0.03, 0.04),
        orientation: UnitQuaternion::from_euler_angles(0.03, -0.02, 0.05) * home.orientation,
    }
}

/// At rest at `pose` under the least tensions within the robot's bounds that hold it, and the torques that hold
/// the drums.
fn held(r: &Robot, p: &SpatialElasticPlant<8>, pose: &SpatialPose) -> (SpatialState<8>, SVector<f64, 8>) {
    let kin = SpatialKinematics::at(&p.params().geometry, pose).unwrap();
    let load = r.body.gravity_load(&kin.rotation, &r.gravity);
    let d = distribute(&kin.jacobian, &(-load), &SVector::zeros(), &r.bounds()).unwrap();
    assert_eq!(d.outcome, DistributionOutcome::WithinBounds, "{}", r.name);
    p.holding_state(pose, &d.tensions).unwrap()
}

fn run(
    p: &SpatialElasticPlant<8>,
    state: &mut SpatialState<8>,
    torques: SVector<f64, 8>,
    seconds: f64,
    mut each: impl FnMut(&SpatialState<8>),
) {
    let input = SpatialInput { torques, disturbance: Vector6::zeros() };
    let mut memory = SolverMemory::default();
    for k in 0..(seconds / 1e-3).round() as usize {
        p.advance(state, &input, k as f64 * 1e-3, (k + 1) as f64 * 1e-3, &TIGHT, &mut memory).unwrap();
        each(state);
    }
}

#[test]
fn the_jacobian_is_the_derivative_of_the_cable_lengths() {
    for name in SPATIAL {
        let r = load(name);
        let g = r.spatial_geometry::<8>().unwrap();
        let x = off_home(&r);
        let kin = SpatialKinematics::at(&g, &x).unwrap();
        let twist = Vector6::new(0.3, -0.2, 0.4, 0.5, -0.7, 0.2);
        let h = 1e-6;
        let moved = |s: f64| SpatialPose {
            position: x.position + twist.fixed_rows::<3>(0) * s,
            orientation: UnitQuaternion::from_scaled_axis(twist.fixed_rows::<3>(3) * s) * x.orientation,
        };
        let (a, b) = (SpatialKinematics::at(&g, &moved(h)).unwrap(), SpatialKinematics::at(&g, &moved(-h)).unwrap());
        let fd = (a.cable_lengths - b.cable_lengths) / (2.0 * h);
        assert!((fd - kin.jacobian * twist).amax() < 1e-8, "{name}");
        assert!(((a.jacobian - b.jacobian) / (2.0 * h) - kin.jacobian_dot(&twist)).amax() < 1e-7, "{name}");
    }
}

#[test]
fn energy_is_conserved_while_cables_stretch_and_go_slack() {
    for name in SPATIAL {
        let r = load(name);
        let p = plant(&r);
        let (mut state, _) = held(&r, &p, &off_home(&r));
        state.velocity = Vector3::new(0.3, -0.2, 0.8);
        state.angular_velocity = Vector3::new(0.4, -0.3, 0.6);
        let e0 = p.energy(&state).unwrap();
        let (mut worst, mut slack, mut stretched) = (0.0f64, 0, 0.0f64);
        let start = p.cables(&state).unwrap().tensions.max();
        run(&p, &mut state, SVector::zeros(), 2.0, |s| {
            worst = worst.max((p.energy(s).unwrap() - e0).abs() / e0.abs());
            let t = p.cables(s).unwrap().tensions;
            slack += t.iter().filter(|&&x| x == 0.0).count();
            stretched = stretched.max(t.max());
        });
        assert!(slack > 0 && stretched > start, "{name}: slack {slack}, largest tension {stretched} from {start}");
        assert!(worst < 1e-8, "{name}: relative energy drift {worst:e}");
    }
}

#[test]
fn the_distributions_torques_hold_the_platform_still() {
    for name in SPATIAL {
        let r = load(name);
        let p = plant(&r);
        let x = off_home(&r);
        let (mut state, torques) = held(&r, &p, &x);
        run(&p, &mut state, torques, 1.0, |_| {});
        assert!((state.position - x.position).amax() < 1e-9, "{name}: {}", state.position - x.position);
        assert!(state.pose().orientation.angle_to(&x.orientation) < 1e-9, "{name}");
    }
}

#[test]
fn a_tumbling_platform_with_slack_cables_keeps_its_momentum() {
    for name in SPATIAL {
        let mut r = load(name);
        r.gravity = Vector3::zeros();
        let p = plant(&r);
        let x = off_home(&r);
        // Every drum paid out three metres more than its cable needs (CoGiRo's attachments are up to 1.2 m
        // from P): slack whatever the platform's rotation.
        let k = r.cables[0].stiffness;
        let (mut state, _) = p.holding_state(&x, &SVector::repeat(-3.0 * k)).unwrap();
        state.angular_velocity = Vector3::new(0.8, -1.1, 1.5);
        state.velocity = -state.angular_velocity.cross(&(x.orientation * r.body.centre_of_mass));
        let momentum = |s: &SpatialState<8>| r.body.momentum(&s.pose().orientation.to_rotation_matrix(), &s.twist());
        let (l0, h0) = momentum(&state);
        let mut worst = 0.0f64;
        run(&p, &mut state, SVector::zeros(), 2.0, |s| {
            assert!(p.cables(s).unwrap().tensions.amax() == 0.0, "{name}: a cable went taut");
            let (l, h) = momentum(s);
            worst = worst.max((h - h0).norm() / h0.norm()).max((l - l0).norm());
        });
        assert!(worst < 1e-9, "{name}: {worst:e}");
    }
}

#[test]
fn the_distribution_gives_the_wrench_within_bounds_where_it_can() {
    for name in SPATIAL {
        let r = load(name);
        let kin = SpatialKinematics::at(&r.spatial_geometry::<8>().unwrap(), &off_home(&r)).unwrap();
        let bounds = r.bounds::<8>();
        let weight = r.body.gravity_load(&kin.rotation, &r.gravity);
        let mut seed = 7u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut within = 0;
        for _ in 0..500 {
            // The weight and a disturbance of a tenth of it.
            let f = -weight + Vector6::from_fn(|k, _| rand() * 0.1 * weight.amax() * if k < 3 { 1.0 } else { 0.2 });
            let d = distribute(&kin.jacobian, &f, &SVector::zeros(), &bounds).unwrap();
            if d.outcome == DistributionOutcome::WithinBounds {
                within += 1;
                assert!((kin.jacobian.transpose() * d.tensions - f).amax() < 1e-9 * f.amax(), "{name}");
                assert!(bounds.contain(&d.tensions, 1e-9), "{name}: {}", d.tensions);
            }
        }
        assert!(within > 400, "{name}: {within} of 500 within bounds");
    }
}
