//! The core library against independent facts: finite differences, conservation of energy, static
//! equilibrium, the rigid limit K -> infinity, and the paper's figures 2-4.

use cablerobot::control::{CompositeController, ControllerParams, DistributionRule, Reference};
use cablerobot::geometry::Geometry;
use cablerobot::integrate::{OdeState, Solver, SolverMemory};
use cablerobot::kinematics::Kinematics;
use cablerobot::plant::{
    CableModel, ElasticPlant, ElasticState, Plant, PlantInput, PlantParams, RigidPlant, RigidState,
};
use cablerobot::scenario::{self, paper_controller_params, paper_geometry, paper_plant_params, run_closed_loop};
use cablerobot::ModelError;
use nalgebra::{SVector, Vector2, Vector3};

/// xorshift64*: a fixed, dependency-free sequence of poses.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn jacobian_and_its_derivative_match_central_finite_differences() {
    let geometry = paper_geometry();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let h = 1e-6;
    for _ in 0..20 {
        let pose = Vector3::new(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-0.5, 0.5));
        let rate = Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-2.0, 2.0));
        let kin = Kinematics::at(&geometry, &pose).unwrap();
        for j in 0..3 {
            let mut dx = Vector3::zeros();
            dx[j] = h;
            let plus = Kinematics::at(&geometry, &(pose + dx)).unwrap().cable_lengths;
            let minus = Kinematics::at(&geometry, &(pose - dx)).unwrap().cable_lengths;
            let column = (plus - minus) / (2.0 * h);
            let diff = (column - kin.jacobian.column(j)).amax();
            assert!(diff < 1e-6, "dL1/dx_{j} at {pose:?}: off by {diff}");
        }
        let ahead = Kinematics::at(&geometry, &(pose + rate * h)).unwrap().jacobian;
        let behind = Kinematics::at(&geometry, &(pose - rate * h)).unwrap().jacobian;
        let jdot_fd = (ahead - behind) / (2.0 * h);
        let diff = (jdot_fd - kin.jacobian_dot(&rate)).amax();
        assert!(diff < 1e-6, "Jdot at {pose:?} along {rate:?}: off by {diff}");
    }
}

#[test]
fn null_vector_spans_the_null_space_of_j_transpose_and_is_positive_at_home() {
    let kin = Kinematics::at(&paper_geometry(), &Vector3::zeros()).unwrap();
    let n = kin.null_vector().unwrap();
    assert!((kin.jacobian.transpose() * n).amax() < 1e-12);
    assert!((n.norm() - 1.0).abs() < 1e-12);
    assert!(n.iter().all(|&v| v > 0.0), "{n:?}");
    let pinv = kin.pseudo_inverse().unwrap();
    assert!((kin.jacobian.transpose() * pinv - nalgebra::Matrix3::identity()).amax() < 1e-12);
}

fn conservative_params() -> PlantParams<4> {
    PlantParams { gravity: 0.0, cable_model: CableModel::Bilateral, ..paper_plant_params() }
}

#[test]
fn energy_is_conserved_without_gravity_friction_or_input() {
    let plant = ElasticPlant::new(conservative_params()).unwrap();
    let mut state = ElasticState {
        pose: Vector3::new(0.05, -0.03, 0.1),
        pose_rate: Vector3::new(0.1, 0.0, -0.2),
        motor_angles: SVector::from([0.2, -0.1, 0.0, 0.3]),
        motor_rates: SVector::from([0.0, 0.5, 0.0, 0.0]),
    };
    let e0 = plant.energy(&state).unwrap();
    let input = PlantInput::torques(SVector::zeros());
    let solver = Solver::DormandPrince { rtol: 1e-12, atol: 1e-12, max_step: 0.01 };
    let mut memory = SolverMemory::default();
    let mut worst: f64 = 0.0;
    let mut moved: f64 = 0.0;
    for k in 0..1000 {
        let t = k as f64 * 0.01;
        plant.advance(&mut state, &input, t, t + 0.01, &solver, &mut memory).unwrap();
        worst = worst.max(((plant.energy(&state).unwrap() - e0) / e0).abs());
        moved = moved.max((state.pose - Vector3::new(0.05, -0.03, 0.1)).norm());
    }
    assert!(moved > 0.01, "the test must start off equilibrium (moved {moved})");
    assert!(worst < 1e-8, "relative energy drift {worst:e}");
}

#[test]
fn initial_state_is_a_static_equilibrium_under_the_holding_torques() {
    for pose in [Vector3::zeros(), Vector3::new(0.2, -0.1, 0.1)] {
        let plant = ElasticPlant::new(paper_plant_params()).unwrap();
        let eq = plant.initial_state(pose, 10.0).unwrap();
        assert!((eq.tensions.min() - 10.0).abs() < 1e-9, "smallest tension {}", eq.tensions.min());
        let out = plant.outputs(&eq.state, &PlantInput::torques(eq.holding_torques)).unwrap();
        assert!((out.tensions - eq.tensions).amax() < 1e-9);
        let mut state = eq.state;
        let mut memory = SolverMemory::default();
        let input = PlantInput::torques(eq.holding_torques);
        let mut drift: f64 = 0.0;
        for k in 0..10_000 {
            let t = k as f64 * 1e-3;
            plant.advance(&mut state, &input, t, t + 1e-3, &scenario::PAPER_SOLVER, &mut memory).unwrap();
            drift = drift.max((state.pose - pose).amax());
        }
        assert!(drift < 1e-9, "platform drifted {drift:e} from {pose:?}");
    }
}

#[test]
fn paper_fig2_rigid_law_alone_destabilises_the_elastic_robot() {
    let summary = scenario::run_paper(false, |_| {}).unwrap();
    let t = summary.diverged_at.expect("the rigid law alone must lose the robot");
    assert!(t < 10.0, "diverged only at {t}");
}

#[test]
fn paper_figs3_and_4_composite_law_tracks_with_all_cables_taut() {
    let mut min_tension = f64::INFINITY;
    let mut max_err = Vector3::<f64>::zeros();
    let summary = scenario::run_paper(true, |s| {
        min_tension = min_tension.min(s.plant.tensions.min());
        if s.time >= 5.0 {
            max_err = max_err.sup(&s.control.error.abs());
        }
    })
    .unwrap();
    assert_eq!(summary.end_time, 20.0);
    assert!(summary.diverged_at.is_none());
    assert_eq!(max_err, summary.max_error_after_settle);
    assert!(max_err.x <= 2e-3, "|e_x| = {}", max_err.x);
    assert!(max_err.y <= 5e-3, "|e_y| = {}", max_err.y);
    assert!(max_err.z <= 5e-3, "|e_phi| = {}", max_err.z);
    assert!(min_tension > 1.0, "a cable tension fell to {min_tension}");
}

#[test]
fn centre_distribution_with_the_default_bounds_meets_the_paper_thresholds() {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let mut state = plant.initial_state(Vector3::zeros(), scenario::PAPER_PRETENSION).unwrap().state;
    let params = ControllerParams { rule: DistributionRule::Centre, ..paper_controller_params() };
    assert_eq!(params.bounds.max, scenario::PAPER_TMAX);
    let mut controller = CompositeController::new(params).unwrap();
    let summary = run_closed_loop(
        &plant,
        &mut state,
        &mut controller,
        &Reference::Paper,
        20.0,
        scenario::PAPER_STEP,
        &scenario::PAPER_SOLVER,
        5.0,
        |_| {},
    )
    .unwrap();
    let e = summary.max_error_after_settle;
    assert!(summary.diverged_at.is_none() && summary.end_time == 20.0);
    assert!(e.x <= 2e-3 && e.y <= 5e-3 && e.z <= 5e-3, "max |e| after 5 s: {e:?}");
    assert!(summary.min_tension > 1.0 && summary.max_tension <= scenario::PAPER_TMAX, "{summary:?}");
}

#[test]
fn centre_refuses_an_unbounded_interval() {
    for max in [f64::INFINITY, 1e6] {
        let mut params = ControllerParams { rule: DistributionRule::Centre, ..paper_controller_params() };
        params.bounds.max = max;
        let err = CompositeController::new(params).unwrap_err().to_string();
        assert!(err.contains("tmax") && err.contains("centre"), "{err}");
    }
}

/// The platform pose at every sampling instant of the paper's composite run over `duration`, with `solver`.
fn paper_poses(solver: Solver, duration: f64) -> Vec<Vector3<f64>> {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let mut state = plant.initial_state(Vector3::zeros(), 10.0).unwrap().state;
    let mut controller = CompositeController::new(paper_controller_params()).unwrap();
    let mut ys = vec![];
    run_closed_loop(&plant, &mut state, &mut controller, &Reference::Paper, duration, 1e-3, &solver, 0.0, |s| {
        ys.push(s.plant.pose)
    })
    .unwrap();
    ys
}

#[test]
fn dormand_prince_without_a_step_limit_is_valid_and_matches_rk4() {
    let run = |solver: Solver| paper_poses(solver, 20.0);
    let unlimited = Solver::DormandPrince { rtol: 1e-8, atol: 1e-10, max_step: f64::INFINITY };
    unlimited.validate().unwrap();
    let diff =
        run(Solver::Rk4 { step: 1e-4 }).iter().zip(&run(unlimited)).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
    assert!(diff < 1e-8, "RK4 and Dormand-Prince (no step limit, rtol 1e-8) differ by {diff:e} over 20 s");
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(Solver::DormandPrince { rtol: 1e-8, atol: 1e-10, max_step: bad }.validate().is_err(), "{bad}");
    }
}

#[test]
fn adaptive_and_fixed_step_solvers_agree_on_the_paper_run() {
    let run = |solver: Solver| paper_poses(solver, 5.0);
    let rk4 = run(Solver::Rk4 { step: 1e-4 });
    let dp = run(Solver::DormandPrince { rtol: 1e-10, atol: 1e-12, max_step: 1e-3 });
    let diff = rk4.iter().zip(&dp).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
    assert!(diff < 1e-7, "RK4 (h = 1e-4) and Dormand-Prince differ by {diff:e}");
}

/// Largest |y_elastic - y_rigid| over 10 s, elastic plant under the composite law with K_d = 350 sqrt(K / 1000).
/// The largest |y| difference over 10 s between the elastic plant under the composite law and the rigid plant
/// under the rigid law, both sampled at 1 ms. The cables are bilateral, as the rigid model's are: a unilateral
/// cable goes slack in the stiff limit (at K = 1e6 one does near 6.1 s), where the rigid model has no counterpart.
/// K_d stays the paper's: the corrective term K_d (L1dot - L2dot) then vanishes with the stretch as K grows.
fn rigid_limit_deviation(stiffness: f64) -> f64 {
    let params = PlantParams { stiffness, cable_model: CableModel::Bilateral, ..paper_plant_params() };
    let solver = Solver::Rk4 { step: 1e-4 };
    let rigid = RigidPlant::new(params).unwrap();
    let mut rigid_state = RigidState { pose: Vector3::zeros(), pose_rate: Vector3::zeros() };
    let mut rigid_controller =
        CompositeController::new(ControllerParams { corrective: false, ..paper_controller_params() }).unwrap();
    let mut rigid_y = vec![];
    run_closed_loop(
        &rigid,
        &mut rigid_state,
        &mut rigid_controller,
        &Reference::Paper,
        10.0,
        1e-3,
        &solver,
        0.0,
        |s| rigid_y.push(s.plant.pose.y),
    )
    .unwrap();

    let elastic = ElasticPlant::new(params).unwrap();
    let mut state = elastic.initial_state(Vector3::zeros(), 10.0).unwrap().state;
    let mut controller = CompositeController::new(paper_controller_params()).unwrap();
    let mut deviation: f64 = 0.0;
    let mut k = 0;
    run_closed_loop(&elastic, &mut state, &mut controller, &Reference::Paper, 10.0, 1e-3, &solver, 0.0, |s| {
        deviation = deviation.max((s.plant.pose.y - rigid_y[k]).abs());
        k += 1;
    })
    .unwrap();
    assert_eq!(k, rigid_y.len());
    deviation
}

#[test]
fn stiff_cables_approach_the_rigid_model() {
    let stiffness = [1e3, 1e4, 1e5, 1e6];
    let deviations: Vec<f64> = stiffness.iter().map(|&k| rigid_limit_deviation(k)).collect();
    // The order of convergence between successive decades, deviation ~ K^-p: measured 0.60, 0.98, 1.06 (the
    // deviation 11 mm, 2.8 mm, 0.30 mm, 26 um). The stretch is tension / K, so the limit is approached at first
    // order once K is past the pre-asymptotic first decade.
    let orders: Vec<f64> = deviations.windows(2).map(|d| (d[0] / d[1]).log10()).collect();
    assert!(orders[0] > 0.3, "K = 1e3 to 1e4: {orders:?} from {deviations:?}");
    for p in &orders[1..] {
        assert!((0.9..1.2).contains(p), "first order from K = 1e4 on: {orders:?} from {deviations:?}");
    }
    assert!(deviations[3] < 5e-5, "the rigid limit: {deviations:?}");
}

fn message(e: ModelError) -> String {
    e.to_string()
}

#[test]
fn invalid_parameters_and_geometry_are_named() {
    let p = paper_plant_params();
    let cases: [(PlantParams<4>, &str); 4] = [
        (PlantParams { mass: 0.0, ..p }, "mass"),
        (PlantParams { mass: -2.0, ..p }, "mass"),
        (PlantParams { stiffness: 0.0, ..p }, "stiffness K"),
        (PlantParams { pulley_radius: -0.01, ..p }, "pulley radius r"),
    ];
    for (params, name) in cases {
        let err = message(ElasticPlant::new(params).unwrap_err());
        assert!(err.contains(name), "{err}");
        let err = message(RigidPlant::new(params).unwrap_err());
        assert!(err.contains(name), "{err}");
    }
    let c = paper_controller_params();
    let err = message(CompositeController::new(ControllerParams { pulley_radius: 0.0, ..c }).unwrap_err());
    assert!(err.contains("pulley radius r"), "{err}");
    let err = message(CompositeController::new(ControllerParams { kp: Vector3::repeat(f64::NAN), ..c }).unwrap_err());
    assert!(err.contains("KP"), "{err}");

    let three = Geometry::new(
        [Vector2::new(-1.0, -1.0), Vector2::new(-1.0, 1.0), Vector2::new(1.0, 0.0)],
        [Vector2::zeros(); 3],
    );
    let err = message(three.unwrap_err());
    assert!(err.contains("at least 4 cables"), "{err}");

    // All cables horizontal: J^T has rank 2, no vertical force.
    let collinear = Geometry::new(
        [Vector2::new(-1.0, 0.0), Vector2::new(-2.0, 0.0), Vector2::new(1.0, 0.0), Vector2::new(2.0, 0.0)],
        [Vector2::zeros(); 4],
    );
    let err = message(collinear.unwrap_err());
    assert!(err.contains("singular"), "{err}");

    // Full rank, but all four anchors on the left: the cables cannot pull right, so n has mixed signs.
    let one_sided = Geometry::new(
        [Vector2::new(-1.0, -1.0), Vector2::new(-1.0, 1.0), Vector2::new(-1.5, -1.0), Vector2::new(-1.5, 1.0)],
        [Vector2::new(-0.2, 0.0), Vector2::new(-0.2, 0.0), Vector2::new(0.2, 0.0), Vector2::new(0.2, 0.0)],
    );
    let err = message(one_sided.unwrap_err());
    assert!(err.contains("not fully constrained"), "{err}");

    let nan = Geometry::new([Vector2::new(f64::NAN, 0.0); 4], [Vector2::zeros(); 4]);
    assert!(message(nan.unwrap_err()).contains("not finite"));

    let plant = ElasticPlant::new(p).unwrap();
    let err = message(plant.initial_state(Vector3::zeros(), -1.0).unwrap_err());
    assert!(err.contains("pretension"), "{err}");
}

#[test]
fn nan_torque_is_an_error_not_a_silent_nan() {
    let plant = ElasticPlant::new(paper_plant_params()).unwrap();
    let mut state = plant.initial_state(Vector3::zeros(), 10.0).unwrap().state;
    let input = PlantInput::torques(SVector::from([f64::NAN, 0.0, 0.0, 0.0]));
    let err = plant.advance(&mut state, &input, 0.0, 1e-3, &scenario::PAPER_SOLVER, &mut SolverMemory::default());
    assert!(message(err.unwrap_err()).contains("not finite"));
}
#[test]
fn caspr_bar_is_not_stabilised_by_the_paper_gains() {
    // Why the paper preset widens the bar: on CASPR's own 0.30 m bar the same gains lose the robot.
    let geometry = scenario::caspr_geometry();
    let plant = ElasticPlant::new(PlantParams { geometry, ..paper_plant_params() }).unwrap();
    let mut state = plant.initial_state(Vector3::zeros(), 10.0).unwrap().state;
    let mut controller = CompositeController::new(ControllerParams { geometry, ..paper_controller_params() }).unwrap();
    let summary = run_closed_loop(
        &plant,
        &mut state,
        &mut controller,
        &Reference::Paper,
        20.0,
        1e-3,
        &scenario::PAPER_SOLVER,
        5.0,
        |_| {},
    )
    .unwrap();
    assert!(summary.diverged_at.is_some(), "{summary:?}");
}

/// A state and input near the paper's with every component excited (cables taut, some friction), and a random
/// direction: the exact directional derivatives against central finite differences of the derivative and the
/// outputs, for both cable models; and a slack cable contributes nothing.
#[test]
fn the_plants_sensitivity_is_its_jacobian_along_a_direction() {
    let mut params = paper_plant_params();
    params.viscous_friction = Vector3::new(0.3, 0.2, 0.05);
    params.coulomb_friction = Vector3::new(0.5, 0.4, 0.02);
    let mut rng = Rng(0x5DEE_CE66_D1CE_4E5B);
    for model in [CableModel::Unilateral, CableModel::Bilateral] {
        params.cable_model = model;
        let plant = ElasticPlant::new(params).unwrap();
        let start = plant.initial_state(Vector3::new(0.05, 0.3, 0.05), 5.0).unwrap();
        for _ in 0..20 {
            let mut state = start.state;
            state.pose_rate = Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
            state.motor_rates = SVector::from_fn(|_, _| rng.uniform(-0.5, 0.5));
            let input = PlantInput { torques: start.holding_torques, disturbance: Vector3::new(0.2, -0.1, 0.01) };
            let d_state = ElasticState {
                pose: Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                pose_rate: Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                motor_angles: SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                motor_rates: SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
            };
            let d_input = PlantInput {
                torques: SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
                disturbance: Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
            };
            let exact = plant.sensitivity(&state, &d_state, &d_input).unwrap();
            let h = 1e-6;
            let at = |e: f64| {
                let mut s = state;
                s.pose += d_state.pose * e;
                s.pose_rate += d_state.pose_rate * e;
                s.motor_angles += d_state.motor_angles * e;
                s.motor_rates += d_state.motor_rates * e;
                let i = PlantInput {
                    torques: input.torques + d_input.torques * e,
                    disturbance: input.disturbance + d_input.disturbance * e,
                };
                (plant.derivative(&s, &i).unwrap(), plant.outputs(&s, &i).unwrap())
            };
            let ((f_plus, o_plus), (f_minus, o_minus)) = (at(h), at(-h));
            let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
            let check = |what: &str, exact: f64, fd: f64| {
                assert!((exact - fd).abs() < 1e-6 * fd.abs().max(1.0), "{model:?} {what}: {exact} vs {fd}");
            };
            for (k, (p, m)) in f_plus.components().zip(f_minus.components()).enumerate() {
                check(&format!("derivative {k}"), exact.derivative.components().nth(k).unwrap(), fd(p, m));
            }
            for i in 0..4 {
                check("L1", exact.cable_lengths[i], fd(o_plus.cable_lengths[i], o_minus.cable_lengths[i]));
                check(
                    "L1dot",
                    exact.cable_length_rates[i],
                    fd(o_plus.cable_length_rates[i], o_minus.cable_length_rates[i]),
                );
                check("L2", exact.motor_lengths[i], fd(o_plus.motor_lengths[i], o_minus.motor_lengths[i]));
                check(
                    "L2dot",
                    exact.motor_length_rates[i],
                    fd(o_plus.motor_length_rates[i], o_minus.motor_length_rates[i]),
                );
                check("tension", exact.tensions[i], fd(o_plus.tensions[i], o_minus.tensions[i]));
            }
        }
    }
    // A slack cable (motor wound out far) has no tension, and no sensitivity of it.
    params.cable_model = CableModel::Unilateral;
    let plant = ElasticPlant::new(params).unwrap();
    let mut state = plant.initial_state(Vector3::new(0.0, 0.3, 0.0), 5.0).unwrap().state;
    state.motor_angles[0] += 1.0;
    let input = PlantInput::torques(SVector::zeros());
    let unit = ElasticState { pose: Vector3::x(), ..state };
    let s = plant.sensitivity(&state, &unit, &PlantInput::torques(SVector::zeros())).unwrap();
    assert_eq!(plant.outputs(&state, &input).unwrap().tensions[0], 0.0);
    assert_eq!(s.tensions[0], 0.0);
}
