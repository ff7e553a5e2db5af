//! The spatial plant's variables and its adaptation to the export crate. In co-simulation it integrates its own
//! dynamics between communication points with the torques held; in model exchange it hands its 13 + 2m states
//! (position, quaternion, velocity, angular velocity, drum angles, drum rates) to the importer's solver, with one
//! event indicator per cable, the stretch L1 - L2, which changes sign where the cable goes slack or taut.

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3, Vector6};

use cablerobot::control::tension::{distribute, CableBounds};
use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::plant::CableModel;
use cablerobot::spatial::plant::SpatialInput;
use cablerobot::spatial::rotation::quaternion_to_euler_xyz;
use cablerobot::spatial::{RigidBody, SpatialElasticPlant, SpatialKinematics, SpatialPlantParams, SpatialState};
use cablerobot_fmu_common::robot::{configure_spatial, robot, robot_info};
use cablerobot_fmu_common::spatial::{declare_spatial_geometry, real_vector, spatial_geometry, SpatialGeometryVars};
use cablerobot_fmu_common::{solver_of, GENERATION_TOOL, VERSION};
use cablerobot_robots::{Kind, Robot};
use fmi_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values};

use crate::ROBOT;

/// |p| beyond which the platform is taken to have diverged (m): far outside any frame.
const DIVERGED: f64 = 1e3;

const POSITION: [&str; 3] = ["x", "y", "z"];
const QUATERNION: [&str; 4] = ["qw", "qx", "qy", "qz"];
const ANGLES: [&str; 3] = ["alpha", "beta", "gamma"];
const VELOCITY: [&str; 3] = ["vx", "vy", "vz"];
const OMEGA: [&str; 3] = ["wx", "wy", "wz"];
const WRENCH_UNITS: [&str; 6] = ["N", "N", "N", "N.m", "N.m", "N.m"];

#[derive(Debug, Clone)]
pub struct SpatialPlantVars {
    u: Vec<usize>,
    td: Vec<usize>,
    position: Vec<usize>,
    quaternion: Vec<usize>,
    angles: Vec<usize>,
    velocity: Vec<usize>,
    omega: Vec<usize>,
    l1: Vec<usize>,
    l1_dot: Vec<usize>,
    l2: Vec<usize>,
    l2_dot: Vec<usize>,
    q: Vec<usize>,
    q_dot: Vec<usize>,
    tension: Vec<usize>,
    mass: usize,
    com: Vec<usize>,
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
    inertia: Vec<usize>,
    gravity: Vec<usize>,
    stiffness: Vec<usize>,
    damping: Vec<usize>,
    r: usize,
    im: usize,
    d: usize,
    geometry: SpatialGeometryVars,
    home: Vec<usize>,
    tmin: Vec<usize>,
    tmax: Vec<usize>,
    unilateral: usize,
    solver: usize,
    solver_step: usize,
    rtol: usize,
    atol: usize,
}

/// The model for one cable count.
#[derive(Debug, Clone)]
pub struct Inner<const N: usize> {
    plant: SpatialElasticPlant<N>,
    state: SpatialState<N>,
    solver: Solver,
    memory: SolverMemory,
}

/// The model, for the robot's cable count (6 to 12).
#[derive(Debug, Clone)]
pub enum SpatialPlantFmu {
    C6(Inner<6>),
    C7(Inner<7>),
    C8(Inner<8>),
    C9(Inner<9>),
    C10(Inner<10>),
    C11(Inner<11>),
    C12(Inner<12>),
}

/// `$body` with `$inner` bound to the model of whichever cable count `$fmu` has.
macro_rules! each {
    ($fmu:expr, $inner:ident => $body:expr) => {
        match $fmu {
            SpatialPlantFmu::C6($inner) => $body,
            SpatialPlantFmu::C7($inner) => $body,
            SpatialPlantFmu::C8($inner) => $body,
            SpatialPlantFmu::C9($inner) => $body,
            SpatialPlantFmu::C10($inner) => $body,
            SpatialPlantFmu::C11($inner) => $body,
            SpatialPlantFmu::C12($inner) => $body,
        }
    };
}

fn the_robot() -> &'static Robot {
    robot(&ROBOT)
}

fn declare_derivatives(t: &mut TableBuilder, v: &SpatialPlantVars) {
    let n = v.q.len();
    let pose_and_angles: Vec<usize> = [v.position.as_slice(), &v.quaternion, &v.q].concat();
    for k in 0..3 {
        let text = format!("d{}/dt = {}", POSITION[k], VELOCITY[k]);
        t.state_derivative(v.position[k], Some("m/s"), &text, &[v.velocity[k]]);
    }
    let quaternion_deps: Vec<usize> = [v.quaternion.as_slice(), &v.omega].concat();
    for (&state, name) in v.quaternion.iter().zip(QUATERNION) {
        t.state_derivative(state, Some("1/s"), &format!("d{name}/dt: (0, omega) q / 2"), &quaternion_deps);
    }
    // The platform's accelerations read the pose, every drum angle and rate (tensions, their damping), the twist
    // (centrifugal terms, cable damping) and the disturbance.
    let accel_deps: Vec<usize> = [pose_and_angles.as_slice(), &v.q_dot, &v.velocity, &v.omega, &v.td].concat();
    for (&state, name) in v.velocity.iter().zip(VELOCITY) {
        t.state_derivative(state, Some("m/s2"), &format!("d{name}/dt from eq. 10"), &accel_deps);
    }
    for (&state, name) in v.omega.iter().zip(OMEGA) {
        t.state_derivative(state, Some("rad/s2"), &format!("d{name}/dt from eq. 10"), &accel_deps);
    }
    for i in 0..n {
        t.state_derivative(v.q[i], Some("rad/s"), &format!("dq_{n}/dt = qdot_{n}", n = i + 1), &[v.q_dot[i]]);
    }
    for i in 0..n {
        let deps: Vec<usize> =
            [v.position.as_slice(), &v.quaternion, &v.velocity, &v.omega, &[v.q[i], v.q_dot[i], v.u[i]]].concat();
        t.state_derivative(v.q_dot[i], Some("rad/s2"), &format!("dqdot_{}/dt from eq. 11", i + 1), &deps);
    }
    t.event_indicators(n);
}

impl SpatialPlantFmu {
    fn input<const N: usize>(values: &Values, v: &SpatialPlantVars) -> SpatialInput<N> {
        SpatialInput { torques: real_vector(values, &v.u), disturbance: real_vector::<6>(values, &v.td) }
    }
}

impl<const N: usize> Inner<N> {
    fn build(values: &Values, v: &SpatialPlantVars) -> Result<Self, String> {
        let geometry = spatial_geometry(values, &v.geometry)?;
        let i = |k: usize| values.real(v.inertia[k]);
        let body = RigidBody {
            mass: values.real(v.mass),
            centre_of_mass: real_vector(values, &v.com),
            inertia: Matrix3::new(i(0), i(3), i(4), i(3), i(1), i(5), i(4), i(5), i(2)),
        };
        let home_coordinates: Vec<f64> = v.home.iter().map(|&vr| values.real(vr)).collect();
        let home = cablerobot_robots::robot_pose(Kind::Spatial, &home_coordinates);
        let params = SpatialPlantParams {
            geometry,
            body,
            gravity: real_vector(values, &v.gravity),
            stiffness: real_vector(values, &v.stiffness),
            cable_damping: real_vector(values, &v.damping),
            drum_radius: SVector::repeat(values.real(v.r)),
            motor_inertia: SVector::repeat(values.real(v.im)),
            motor_damping: SVector::repeat(values.real(v.d)),
            viscous_friction: Vector6::zeros(),
            home,
            cable_model: if values.boolean(v.unilateral) { CableModel::Unilateral } else { CableModel::Bilateral },
        };
        let solver = solver_of(values, v.solver, v.solver_step, v.rtol, v.atol)?;
        let plant = SpatialElasticPlant::new(params).map_err(|e| e.to_string())?;
        // At rest at home under the least tensions within the bounds that hold the platform there.
        let bounds = CableBounds { min: real_vector(values, &v.tmin), max: real_vector(values, &v.tmax) };
        bounds.validate().map_err(|e| e.to_string())?;
        let kin = SpatialKinematics::at(&params.geometry, &home).map_err(|e| e.to_string())?;
        let load = body.gravity_load(&kin.rotation, &params.gravity);
        let held = distribute(&kin.jacobian, &(-load), &SVector::zeros(), &bounds).map_err(|e| e.to_string())?;
        let (state, _) = plant.holding_state(&home, &held.tensions).map_err(|e| e.to_string())?;
        Ok(Inner { plant, state, solver, memory: SolverMemory::default() })
    }

    fn update_outputs(&self, values: &mut Values, v: &SpatialPlantVars) -> Result<(), String> {
        let cables = self.plant.cables(&self.state).map_err(|e| e.to_string())?;
        let s = &self.state;
        let unit = UnitQuaternion::new_normalize(s.orientation);
        let angles = quaternion_to_euler_xyz(&unit);
        for k in 0..3 {
            values.set_real(v.position[k], s.position[k]);
            values.set_real(v.angles[k], angles[k]);
            values.set_real(v.velocity[k], s.velocity[k]);
            values.set_real(v.omega[k], s.angular_velocity[k]);
        }
        for (k, value) in [unit.w, unit.i, unit.j, unit.k].into_iter().enumerate() {
            values.set_real(v.quaternion[k], value);
        }
        for i in 0..N {
            values.set_real(v.l1[i], cables.kinematics.cable_lengths[i]);
            values.set_real(v.l1_dot[i], cables.cable_length_rates[i]);
            values.set_real(v.l2[i], cables.motor_lengths[i]);
            values.set_real(v.l2_dot[i], cables.motor_length_rates[i]);
            values.set_real(v.q[i], s.motor_angles[i]);
            values.set_real(v.q_dot[i], s.motor_rates[i]);
            values.set_real(v.tension[i], cables.tensions[i]);
        }
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &SpatialPlantVars, time: f64, h: f64) -> Result<(), StepError> {
        let input = SpatialPlantFmu::input::<N>(values, v);
        self.plant
            .advance(&mut self.state, &input, time, time + h, &self.solver, &mut self.memory)
            .map_err(|e| StepError::Discard(e.to_string()))?;
        if !(self.state.position.amax() <= DIVERGED) {
            return Err(StepError::Discard(format!(
                "the platform diverged to p = {:?} m by t = {}",
                self.state.position.as_slice(),
                time + h
            )));
        }
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        let s = &mut self.state;
        s.position = Vector3::from_column_slice(&x[0..3]);
        // The state's quaternion is stored (i, j, k, w); FMI's order is (qw, qx, qy, qz).
        s.orientation = Quaternion::new(x[3], x[4], x[5], x[6]);
        s.velocity = Vector3::from_column_slice(&x[7..10]);
        s.angular_velocity = Vector3::from_column_slice(&x[10..13]);
        s.motor_angles = SVector::from_column_slice(&x[13..13 + N]);
        s.motor_rates = SVector::from_column_slice(&x[13 + N..13 + 2 * N]);
    }

    /// The state in FMI order: p, (qw, qx, qy, qz), v, omega, q, qdot.
    fn write_state(s: &SpatialState<N>, x: &mut [f64]) {
        x[0..3].copy_from_slice(s.position.as_slice());
        x[3..7].copy_from_slice(&[s.orientation.w, s.orientation.i, s.orientation.j, s.orientation.k]);
        x[7..10].copy_from_slice(s.velocity.as_slice());
        x[10..13].copy_from_slice(s.angular_velocity.as_slice());
        x[13..13 + N].copy_from_slice(s.motor_angles.as_slice());
        x[13 + N..13 + 2 * N].copy_from_slice(s.motor_rates.as_slice());
    }

    fn derivatives(&self, values: &Values, v: &SpatialPlantVars, dx: &mut [f64]) -> Result<(), String> {
        let d =
            self.plant.derivative(&self.state, &SpatialPlantFmu::input::<N>(values, v)).map_err(|e| e.to_string())?;
        Self::write_state(&d, dx);
        Ok(())
    }

    fn event_indicators(&self, z: &mut [f64]) -> Result<(), String> {
        let cables = self.plant.cables(&self.state).map_err(|e| e.to_string())?;
        for (i, slot) in z.iter_mut().enumerate() {
            *slot = cables.kinematics.cable_lengths[i] - cables.motor_lengths[i];
        }
        Ok(())
    }

    /// Lengths scale with the frame (its farthest anchor), the quaternion and angles with 1, drum angles with
    /// the frame over the drum radius, and each rate as its state per second.
    fn nominals(&self, x: &mut [f64]) {
        let p = self.plant.params();
        let frame = p.geometry.anchors().iter().map(|a| a.norm()).fold(0.0, f64::max);
        let drum = frame / p.drum_radius[0];
        x[0..3].fill(frame);
        x[3..7].fill(1.0);
        x[7..10].fill(frame);
        x[10..13].fill(1.0);
        x[13..].fill(drum);
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        let mut x = vec![0.0; 13 + 2 * N];
        Self::write_state(&self.state, &mut x);
        out.extend(x);
        out.push(self.memory.next_step);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let n = 13 + 2 * N + 1;
        if state.len() != n {
            return Err(format!("the plant state has {} numbers, expected {n}", state.len()));
        }
        self.set_continuous_states(&state[..n - 1]);
        self.memory.next_step = state[n - 1];
        Ok(())
    }
}

fn declare_vars(t: &mut TableBuilder, robot: &Robot) -> SpatialPlantVars {
    let n = robot.cables.len();
    let u = t.array_of("u", "drum torques u (hold cable i at tension tau with u_i = -r tau)", n, |t, name, i| {
        t.input(
            name,
            0.0,
            Some("N.m"),
            &format!("drum torque u_{} (hold cable {} at tension tau with u = -r tau)", i + 1, i + 1),
        )
    });
    let td = (0..6)
        .map(|k| {
            t.input(
                &format!("Td[{}]", k + 1),
                0.0,
                Some(WRENCH_UNITS[k]),
                &format!("disturbance wrench T_d component {} (force, then moment about P)", k + 1),
            )
        })
        .collect();
    let output =
        |t: &mut TableBuilder, name: &str, unit: Option<&'static str>, text: String| t.output(name, unit, &text, &[]);
    let position =
        (0..3).map(|k| output(t, POSITION[k], Some("m"), format!("platform position {}", POSITION[k]))).collect();
    let quaternion = (0..4)
        .map(|k| {
            output(
                t,
                QUATERNION[k],
                None,
                format!("orientation quaternion component {} (platform to world)", QUATERNION[k]),
            )
        })
        .collect();
    let angles: Vec<usize> = (0..3)
        .map(|k| {
            output(
                t,
                ANGLES[k],
                Some("rad"),
                format!(
                    "orientation angle {} of R = Rx(alpha) Ry(beta) Rz(gamma) (CASPR's SPATIAL_EULER_XYZ)",
                    ANGLES[k]
                ),
            )
        })
        .collect();
    let velocity =
        (0..3).map(|k| output(t, VELOCITY[k], Some("m/s"), format!("platform velocity d{}/dt", POSITION[k]))).collect();
    let omega = (0..3)
        .map(|k| output(t, OMEGA[k], Some("rad/s"), format!("angular velocity about world axis {}", POSITION[k])))
        .collect();
    let cable_array = |t: &mut TableBuilder, name: &str, unit: &'static str, what: &str| {
        t.array_of(name, what, n, |t, element, i| {
            t.output(element, Some(unit), &format!("{what} of cable {}", i + 1), &[])
        })
    };
    let l1 = cable_array(t, "L1", "m", "length between anchor and platform");
    let l1_dot = cable_array(t, "L1dot", "m/s", "dL1/dt = J (v, omega)");
    let l2 = cable_array(t, "L2", "m", "length at the drum, L0 + r q");
    let l2_dot = cable_array(t, "L2dot", "m/s", "dL2/dt = r qdot");
    let q = cable_array(t, "q", "rad", "drum angle");
    let q_dot = cable_array(t, "qdot", "rad/s", "drum rate");
    let tension = cable_array(t, "tension", "N", "tension");
    let b = &robot.body;
    let mass = t.parameter("m", b.mass, Some("kg"), "platform mass");
    let com = (0..3)
        .map(|k| {
            t.parameter(
                &format!("com[{}]", k + 1),
                b.centre_of_mass[k],
                Some("m"),
                &format!("centre of mass {} in the platform frame, from P", POSITION[k]),
            )
        })
        .collect();
    let inertia_entries = [(0, 0, "Ixx"), (1, 1, "Iyy"), (2, 2, "Izz"), (0, 1, "Ixy"), (0, 2, "Ixz"), (1, 2, "Iyz")];
    let inertia = inertia_entries
        .iter()
        .map(|&(i, j, name)| {
            t.parameter(
                name,
                b.inertia[(i, j)],
                Some("kg.m2"),
                &format!("inertia tensor entry {name} about the centre of mass, platform frame"),
            )
        })
        .collect();
    let gravity = (0..3)
        .map(|k| {
            t.parameter(
                &format!("g[{}]", k + 1),
                robot.gravity[k],
                Some("m/s2"),
                &format!("gravity vector component {}", POSITION[k]),
            )
        })
        .collect();
    let stiffness = t.array_of("K", "axial stiffness of each cable", n, |t, name, i| {
        t.parameter(name, robot.cables[i].stiffness, Some("N/m"), &format!("axial stiffness of cable {}", i + 1))
    });
    let damping = t.array_of("c", "axial damping of each cable", n, |t, name, i| {
        t.parameter(name, robot.cables[i].damping, Some("N.s/m"), &format!("axial damping of cable {}", i + 1))
    });
    let r = t.parameter("r", robot.drum.radius, Some("m"), "drum radius");
    let im = t.parameter("Im", robot.drum.inertia, Some("kg.m2"), "inertia of each drum and motor");
    let d = t.parameter("D", robot.drum.damping, Some("N.m.s/rad"), "viscous damping of each drum");
    let geometry = declare_spatial_geometry(t, robot);
    let coordinates = Kind::Spatial.coordinates();
    let home = (0..6)
        .map(|k| {
            t.parameter(
                &format!("{}0", coordinates[k]),
                robot.home[k],
                Some(if k < 3 { "m" } else { "rad" }),
                &format!(
                    "home pose {} (XYZ Euler angles): q = 0 there, and the simulation starts there at rest",
                    coordinates[k]
                ),
            )
        })
        .collect();
    let tmin = t.array_of("tmin", "smallest tension of the initial distribution", n, |t, name, i| {
        t.parameter(
            name,
            robot.cables[i].tension_min,
            Some("N"),
            &format!("smallest tension of cable {} in the initial distribution", i + 1),
        )
    });
    let tmax = t.array_of("tmax", "largest tension of the initial distribution", n, |t, name, i| {
        t.parameter(
            name,
            robot.cables[i].tension_max,
            Some("N"),
            &format!("largest tension of cable {} in the initial distribution", i + 1),
        )
    });
    let unilateral = t.parameter_of(
        "unilateral",
        Value::Boolean(true),
        "true: a cable cannot push (tension >= 0); false: a bilateral spring",
    );
    let solver = t.parameter_of(
        "solver",
        Value::Integer(2),
        "internal solver: 1 = RK4 with step solver_step, 2 = Dormand-Prince 5(4) with rtol, atol (the default)",
    );
    t.range(solver, Some(1.0), Some(2.0));
    let solver_step = t.parameter(
        "solver_step",
        1e-4,
        Some("s"),
        "largest RK4 step (the communication step is divided into equal steps)",
    );
    let rtol = t.parameter("rtol", 1e-10, None, "Dormand-Prince relative tolerance");
    let atol = t.parameter("atol", 1e-12, None, "Dormand-Prince absolute tolerance");
    let v = SpatialPlantVars {
        u,
        td,
        position,
        quaternion,
        angles,
        velocity,
        omega,
        l1,
        l1_dot,
        l2,
        l2_dot,
        q,
        q_dot,
        tension,
        mass,
        com,
        inertia,
        gravity,
        stiffness,
        damping,
        r,
        im,
        d,
        geometry,
        home,
        tmin,
        tmax,
        unilateral,
        solver,
        solver_step,
        rtol,
        atol,
    };
    // Outputs that are not states depend on states only (no direct feedthrough).
    let pose: Vec<usize> = [v.position.as_slice(), &v.quaternion].concat();
    let twist: Vec<usize> = [v.velocity.as_slice(), &v.omega].concat();
    for &a in &v.angles {
        t.dependencies(a, &v.quaternion);
    }
    for i in 0..n {
        t.dependencies(v.l1[i], &pose);
        t.dependencies(v.l1_dot[i], &[pose.as_slice(), &twist].concat());
        t.dependencies(v.l2[i], &[v.q[i]]);
        t.dependencies(v.l2_dot[i], &[v.q_dot[i]]);
        t.dependencies(v.tension[i], &[pose.as_slice(), &twist, &[v.q[i], v.q_dot[i]]].concat());
    }
    declare_derivatives(t, &v);
    v
}

impl Model for SpatialPlantFmu {
    type Vars = SpatialPlantVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "SpatialPlant",
        model_identifier: "SpatialPlant",
        description: "The elastic-cable plant of a spatial cable robot (Khosravi & Taghirad, eqs. 10-11)",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 20.0,
        step_size: 1e-3,
    };

    fn info() -> ModelInfo {
        static INFO: std::sync::OnceLock<ModelInfo> = std::sync::OnceLock::new();
        *INFO.get_or_init(|| {
            let r = the_robot();
            ModelInfo {
                step_size: r.step,
                ..robot_info(
                    Self::INFO,
                    r,
                    "plant",
                    format!(
                        "{}: the elastic-cable plant (Khosravi & Taghirad, eqs. 10-11 for six degrees of freedom)",
                        r.description
                    ),
                )
            }
        })
    }

    fn configure(resources: Option<&std::path::Path>) -> Result<(), String> {
        configure_spatial(&ROBOT, resources)
    }

    fn declare(t: &mut TableBuilder) -> SpatialPlantVars {
        declare_vars(t, the_robot())
    }

    fn build(values: &Values, v: &SpatialPlantVars) -> Result<Self, String> {
        let n = v.u.len();
        Ok(match n {
            6 => Self::C6(Inner::build(values, v)?),
            7 => Self::C7(Inner::build(values, v)?),
            8 => Self::C8(Inner::build(values, v)?),
            9 => Self::C9(Inner::build(values, v)?),
            10 => Self::C10(Inner::build(values, v)?),
            11 => Self::C11(Inner::build(values, v)?),
            12 => Self::C12(Inner::build(values, v)?),
            _ => return Err(format!("{n} cables: the spatial FMUs take 6 to 12")),
        })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &SpatialPlantVars, _time: f64) -> Result<(), String> {
        each!(self, inner => inner.update_outputs(values, v))
    }

    fn do_step(&mut self, values: &Values, v: &SpatialPlantVars, time: f64, h: f64) -> Result<(), StepError> {
        each!(self, inner => inner.do_step(values, v, time, h))
    }

    fn continuous_states(&self, x: &mut [f64]) {
        each!(self, inner => Inner::write_state(&inner.state, x))
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        each!(self, inner => inner.set_continuous_states(x))
    }

    fn derivatives(&self, values: &Values, v: &SpatialPlantVars, _time: f64, dx: &mut [f64]) -> Result<(), String> {
        each!(self, inner => inner.derivatives(values, v, dx))
    }

    fn event_indicators(
        &self,
        _values: &Values,
        _v: &SpatialPlantVars,
        _time: f64,
        z: &mut [f64],
    ) -> Result<(), String> {
        each!(self, inner => inner.event_indicators(z))
    }

    fn nominals(&self, x: &mut [f64]) {
        each!(self, inner => inner.nominals(x))
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        each!(self, inner => inner.save_state(out))
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        each!(self, inner => inner.load_state(state))
    }
}
