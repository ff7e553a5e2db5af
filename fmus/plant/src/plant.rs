//! `CableRobotPlant`: the elastic cable robot of eqs. 10-11. In co-simulation it integrates its own dynamics
//! between communication points with the torques held; in model exchange it hands its 14 states (pose, pose
//! rate, motor angles, motor rates) and their derivatives to the importer's solver, with one event indicator per
//! cable, the cable's stretch L1 - L2, which changes sign exactly where the cable goes slack or taut.

use nalgebra::{SVector, Vector3};

use cablerobot::integrate::{OdeState, Solver, SolverMemory};
use cablerobot::plant::{CableModel, ElasticPlant, ElasticState, Plant, PlantInput, PlantParams};
use cablerobot::scenario::{paper_plant_params, CABLES, PAPER_PRETENSION, PAPER_SOLVER};
use cablerobot_fmu_common::robot::{configure_planar, paper_or_robot_info, planar_plant_params};
use cablerobot_fmu_common::{array, declare_geometry, geometry, solver_of, GeometryVars, GENERATION_TOOL, VERSION};
use fmi_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values};

use crate::ROBOT;

/// |x| or |y| beyond which the platform is taken to have diverged (m): far outside any frame.
const DIVERGED: f64 = 1e3;

#[derive(Debug, Clone)]
pub struct PlantVars {
    u: [usize; CABLES],
    td: [usize; 3],
    pose: [usize; 3],
    pose_rate: [usize; 3],
    l1: [usize; CABLES],
    l1_dot: [usize; CABLES],
    l2: [usize; CABLES],
    l2_dot: [usize; CABLES],
    q: [usize; CABLES],
    q_dot: [usize; CABLES],
    tension: [usize; CABLES],
    m: usize,
    iz: usize,
    im: usize,
    r: usize,
    k: usize,
    d: usize,
    fd: [usize; 3],
    fs: [usize; 3],
    vs: [usize; 3],
    g: usize,
    geometry: GeometryVars,
    pose0: [usize; 3],
    pretension: usize,
    unilateral: usize,
    solver: usize,
    solver_step: usize,
    rtol: usize,
    atol: usize,
    /// der(x) ... der(qdot[4]), in state order.
    derivatives: [usize; STATES],
}

/// Declares the 14 state derivatives (eqs. 10-11), in the state order pose, pose rate, motor angles, motor
/// rates, each with the inputs and states it reads: the platform's acceleration reads the pose and every motor
/// angle (through the tensions), its own rate (friction) and its disturbance; a motor's acceleration reads the
/// pose, its own angle and rate, and its torque. And one event indicator per cable.
fn declare_derivatives(
    t: &mut TableBuilder,
    pose: [usize; 3],
    pose_rate: [usize; 3],
    q: [usize; CABLES],
    q_dot: [usize; CABLES],
    u: [usize; CABLES],
    td: [usize; 3],
) -> [usize; STATES] {
    let mut derivatives = [0; STATES];
    for k in 0..3 {
        derivatives[k] = t.state_derivative(
            pose[k],
            Some(AXES[k].3),
            &format!("d{}/dt = {}", AXES[k].0, AXES[k].1),
            &[pose_rate[k]],
        );
    }
    for k in 0..3 {
        let deps = [pose.as_slice(), &q, &[pose_rate[k], td[k]]].concat();
        let unit = ["m/s2", "m/s2", "rad/s2"][k];
        derivatives[3 + k] =
            t.state_derivative(pose_rate[k], Some(unit), &format!("d{}/dt from eq. 10", AXES[k].1), &deps);
    }
    for i in 0..CABLES {
        derivatives[6 + i] =
            t.state_derivative(q[i], Some("rad/s"), &format!("dq_{}/dt = qdot_{}", i + 1, i + 1), &[q_dot[i]]);
    }
    for i in 0..CABLES {
        let deps = [pose.as_slice(), &[q[i], q_dot[i], u[i]]].concat();
        derivatives[6 + CABLES + i] =
            t.state_derivative(q_dot[i], Some("rad/s2"), &format!("dqdot_{}/dt from eq. 11", i + 1), &deps);
    }
    t.event_indicators(CABLES);
    derivatives
}

/// The number of continuous states: pose, pose rate, motor angles, motor rates.
const STATES: usize = 6 + 2 * CABLES;

#[derive(Debug, Clone)]
pub struct PlantFmu {
    plant: ElasticPlant<CABLES>,
    state: ElasticState<CABLES>,
    solver: Solver,
    memory: SolverMemory,
}

impl PlantFmu {
    fn input(values: &Values, v: &PlantVars) -> PlantInput<CABLES> {
        PlantInput {
            torques: SVector::from(v.u.map(|vr| values.real(vr))),
            disturbance: Vector3::from(v.td.map(|vr| values.real(vr))),
        }
    }
}

const AXES: [(&str, &str, &str, &str); 3] =
    [("x", "vx", "m", "m/s"), ("y", "vy", "m", "m/s"), ("phi", "omega", "rad", "rad/s")];

/// The configured planar robot's plant parameters (checked by [`Model::configure`]), or the paper's.
fn plant_params() -> PlantParams<CABLES> {
    ROBOT.get().map_or_else(paper_plant_params, |r| planar_plant_params(r).expect("configure checked the robot"))
}

/// The configured robot's home pose, or the paper's start at the origin.
fn home_pose() -> [f64; 3] {
    ROBOT.get().map_or([0.0; 3], |r| std::array::from_fn(|k| r.home[k]))
}

impl Model for PlantFmu {
    type Vars = PlantVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "CableRobotPlant",
        model_identifier: "CableRobotPlant",
        description: "Planar cable-driven parallel robot with four elastic cables (Khosravi & Taghirad, eqs. 10-11)",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 20.0,
        step_size: 1e-3,
    };

    /// The paper's plant, or `<robot>_plant` for a planar robot file in the resources other than the paper's.
    fn info() -> ModelInfo {
        static INFO: std::sync::OnceLock<ModelInfo> = std::sync::OnceLock::new();
        *INFO.get_or_init(|| {
            paper_or_robot_info(Self::INFO, &ROBOT, "plant", |r| {
                format!("{}: the elastic plant (Khosravi & Taghirad, eqs. 10-11)", r.description)
            })
        })
    }

    /// A planar robot file in the resources makes this its plant; without one it is the paper's.
    fn configure(resources: Option<&std::path::Path>) -> Result<(), String> {
        configure_planar(&ROBOT, resources)
    }

    fn declare(t: &mut TableBuilder) -> PlantVars {
        let p = plant_params();
        let home = home_pose();
        let u = t.array("u", "motor torques u (hold cable i at tension tau with u_i = -r tau)", |t, n, i| {
            t.input(
                n,
                0.0,
                Some("N.m"),
                &format!("motor torque u_{} (hold cable {} at tension tau with u = -r tau)", i + 1, i + 1),
            )
        });
        let td = array(t, "Td", |t, n, i| {
            t.input(n, 0.0, Some(["N", "N", "N.m"][i]), &format!("disturbance T_d on {}", AXES[i].0))
        });
        // The states are outputs (no dependencies: an output that is a state depends on nothing else); the other
        // outputs depend on states only, never on an input (no direct feedthrough).
        let pose =
            std::array::from_fn(|i| t.output(AXES[i].0, Some(AXES[i].2), &format!("platform pose {}", AXES[i].0), &[]));
        let pose_rate: [usize; 3] = std::array::from_fn(|i| {
            t.output(AXES[i].1, Some(AXES[i].3), &format!("platform rate d{}/dt", AXES[i].0), &[])
        });
        let l1 = t.array("L1", "lengths of the cables between anchors and platform", |t, n, i| {
            t.output(n, Some("m"), &format!("length of cable {} between anchor and platform", i + 1), &pose)
        });
        let pose_and_rate = [pose, pose_rate].concat();
        let l1_dot = t.array("L1dot", "dL1/dt = J xdot", |t, n, i| {
            t.output(n, Some("m/s"), &format!("dL1_{}/dt = J_{} xdot", i + 1, i + 1), &pose_and_rate)
        });
        let l2 = t.array("L2", "cable lengths at the motors: L0 + r q", |t, n, i| {
            t.output(n, Some("m"), &format!("cable length at motor {}: L0 + r q", i + 1), &[])
        });
        let l2_dot = t.array("L2dot", "dL2/dt = r qdot", |t, n, i| {
            t.output(n, Some("m/s"), &format!("dL2_{}/dt = r qdot", i + 1), &[])
        });
        let q: [usize; CABLES] =
            t.array("q", "motor angles", |t, n, i| t.output(n, Some("rad"), &format!("angle of motor {}", i + 1), &[]));
        let q_dot: [usize; CABLES] = t.array("qdot", "motor rates", |t, n, i| {
            t.output(n, Some("rad/s"), &format!("rate of motor {}", i + 1), &[])
        });
        for i in 0..CABLES {
            t.dependencies(l2[i], &[q[i]]);
            t.dependencies(l2_dot[i], &[q_dot[i]]);
        }
        let tension = t.array("tension", "cable tensions", |t, n, i| {
            t.output(n, Some("N"), &format!("tension of cable {}", i + 1), &[pose.as_slice(), &[q[i]]].concat())
        });
        let m = t.parameter("m", p.mass, Some("kg"), "platform mass");
        let iz = t.parameter("Iz", p.inertia_z, Some("kg.m2"), "platform inertia about its centre of mass");
        let im = t.parameter("Im", p.motor_inertia, Some("kg.m2"), "inertia of each motor");
        let r = t.parameter("r", p.pulley_radius, Some("m"), "pulley radius");
        let k = t.parameter("K", p.stiffness, Some("N/m"), "axial stiffness of each cable");
        let d = t.parameter("D", p.motor_damping, Some("N.m.s/rad"), "viscous damping of each motor");
        let fd = array(t, "Fd", |t, n, i| {
            t.parameter(n, 0.0, Some(["N.s/m", "N.s/m", "N.m.s/rad"][i]), &format!("viscous friction on {}", AXES[i].0))
        });
        let fs = array(t, "Fs", |t, n, i| {
            t.parameter(
                n,
                0.0,
                Some(["N", "N", "N.m"][i]),
                &format!("Coulomb friction on {}, smoothed as Fs tanh(v / vs)", AXES[i].0),
            )
        });
        let vs = array(t, "vs", |t, n, i| {
            t.parameter(
                n,
                p.coulomb_velocity[i],
                Some(["m/s", "m/s", "rad/s"][i]),
                &format!("velocity scale of the Coulomb friction smoothing on {}", AXES[i].0),
            )
        });
        let g = t.parameter("g", p.gravity, Some("m/s2"), "gravity along -y");
        let geometry = declare_geometry(t, &p.geometry);
        let pose0 = std::array::from_fn(|i| {
            t.parameter(
                &format!("{}0", AXES[i].0),
                home[i],
                Some(AXES[i].2),
                &format!("initial {} (at rest)", AXES[i].0),
            )
        });
        let pretension = t.parameter(
            "pretension",
            PAPER_PRETENSION,
            Some("N"),
            "smallest cable tension of the initial static tension distribution",
        );
        let unilateral = t.parameter_of(
            "unilateral",
            Value::Boolean(true),
            "true: a cable cannot push (tension >= 0); false: the paper's bilateral spring",
        );
        let defaults = match PAPER_SOLVER {
            Solver::DormandPrince { rtol, atol, .. } => (rtol, atol),
            Solver::Rk4 { .. } => unreachable!("the default solver is Dormand-Prince"),
        };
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
        let rtol = t.parameter("rtol", defaults.0, None, "Dormand-Prince relative tolerance");
        let atol = t.parameter("atol", defaults.1, None, "Dormand-Prince absolute tolerance");
        // Last, so that the value references of the co-simulation variables stay as they were.
        let derivatives = declare_derivatives(t, pose, pose_rate, q, q_dot, u, td);
        PlantVars {
            derivatives,
            u,
            td,
            pose,
            pose_rate,
            l1,
            l1_dot,
            l2,
            l2_dot,
            q,
            q_dot,
            tension,
            m,
            iz,
            im,
            r,
            k,
            d,
            fd,
            fs,
            vs,
            g,
            geometry,
            pose0,
            pretension,
            unilateral,
            solver,
            solver_step,
            rtol,
            atol,
        }
    }

    fn build(values: &Values, v: &PlantVars) -> Result<Self, String> {
        let params = PlantParams {
            geometry: geometry(values, &v.geometry)?,
            mass: values.real(v.m),
            inertia_z: values.real(v.iz),
            motor_inertia: values.real(v.im),
            pulley_radius: values.real(v.r),
            stiffness: values.real(v.k),
            motor_damping: values.real(v.d),
            viscous_friction: Vector3::from(v.fd.map(|vr| values.real(vr))),
            coulomb_friction: Vector3::from(v.fs.map(|vr| values.real(vr))),
            coulomb_velocity: Vector3::from(v.vs.map(|vr| values.real(vr))),
            gravity: values.real(v.g),
            cable_model: if values.boolean(v.unilateral) { CableModel::Unilateral } else { CableModel::Bilateral },
        };
        let solver = solver_of(values, v.solver, v.solver_step, v.rtol, v.atol)?;
        let plant = ElasticPlant::new(params).map_err(|e| e.to_string())?;
        let pose0 = Vector3::from(v.pose0.map(|vr| values.real(vr)));
        let start = plant.initial_state(pose0, values.real(v.pretension)).map_err(|e| e.to_string())?;
        Ok(PlantFmu { plant, state: start.state, solver, memory: SolverMemory::default() })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &PlantVars, _time: f64) -> Result<(), String> {
        let input = PlantInput::torques(SVector::zeros());
        let out = self.plant.outputs(&self.state, &input).map_err(|e| e.to_string())?;
        for k in 0..3 {
            values.set_real(v.pose[k], out.pose[k]);
            values.set_real(v.pose_rate[k], out.pose_rate[k]);
        }
        for i in 0..CABLES {
            values.set_real(v.l1[i], out.cable_lengths[i]);
            values.set_real(v.l1_dot[i], out.cable_length_rates[i]);
            values.set_real(v.l2[i], out.motor_lengths[i]);
            values.set_real(v.l2_dot[i], out.motor_length_rates[i]);
            values.set_real(v.q[i], out.motor_angles[i]);
            values.set_real(v.q_dot[i], out.motor_rates[i]);
            values.set_real(v.tension[i], out.tensions[i]);
        }
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &PlantVars, time: f64, h: f64) -> Result<(), StepError> {
        let input = Self::input(values, v);
        self.plant
            .advance(&mut self.state, &input, time, time + h, &self.solver, &mut self.memory)
            .map_err(|e| StepError::Discard(e.to_string()))?;
        if self.state.pose.x.abs() > DIVERGED || self.state.pose.y.abs() > DIVERGED {
            return Err(StepError::Discard(format!(
                "the platform diverged to (x, y) = ({:.3e}, {:.3e}) m by t = {}",
                self.state.pose.x,
                self.state.pose.y,
                time + h
            )));
        }
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        for (slot, value) in x.iter_mut().zip(self.state.components()) {
            *slot = value;
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        let s = &mut self.state;
        s.pose = Vector3::from_column_slice(&x[0..3]);
        s.pose_rate = Vector3::from_column_slice(&x[3..6]);
        s.motor_angles = SVector::from_column_slice(&x[6..6 + CABLES]);
        s.motor_rates = SVector::from_column_slice(&x[6 + CABLES..STATES]);
    }

    /// Eqs. 10-11 with the torques and disturbance in `values`.
    fn derivatives(&self, values: &Values, v: &PlantVars, _time: f64, dx: &mut [f64]) -> Result<(), String> {
        let derivative = self.plant.derivative(&self.state, &Self::input(values, v)).map_err(|e| e.to_string())?;
        for (slot, value) in dx.iter_mut().zip(derivative.components()) {
            *slot = value;
        }
        Ok(())
    }

    /// The stretch L1 - L2 of each cable: its tension is K times it where positive, and 0 (slack) where not.
    fn event_indicators(&self, values: &Values, v: &PlantVars, _time: f64, z: &mut [f64]) -> Result<(), String> {
        let out = self.plant.outputs(&self.state, &Self::input(values, v)).map_err(|e| e.to_string())?;
        for (i, slot) in z.iter_mut().enumerate() {
            *slot = out.cable_lengths[i] - out.motor_lengths[i];
        }
        Ok(())
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    /// Exact: `ElasticPlant::sensitivity` along the seeded states and inputs (checked against finite differences
    /// in the core's tests and through the FMU).
    fn directional_derivative(
        &self,
        _values: &Values,
        v: &PlantVars,
        _time: f64,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let d_state = ElasticState {
            pose: Vector3::from_fn(|k, _| seed[v.pose[k]]),
            pose_rate: Vector3::from_fn(|k, _| seed[v.pose_rate[k]]),
            motor_angles: SVector::from_fn(|i, _| seed[v.q[i]]),
            motor_rates: SVector::from_fn(|i, _| seed[v.q_dot[i]]),
        };
        let d_input = PlantInput {
            torques: SVector::from_fn(|i, _| seed[v.u[i]]),
            disturbance: Vector3::from_fn(|k, _| seed[v.td[k]]),
        };
        let s = self.plant.sensitivity(&self.state, &d_state, &d_input).map_err(|e| e.to_string())?;
        for (&vr, value) in v.derivatives.iter().zip(s.derivative.components()) {
            out[vr] = value;
        }
        for (&vr, value) in v.pose.iter().chain(&v.pose_rate).chain(&v.q).chain(&v.q_dot).zip(d_state.components()) {
            out[vr] = value;
        }
        for i in 0..CABLES {
            out[v.l1[i]] = s.cable_lengths[i];
            out[v.l1_dot[i]] = s.cable_length_rates[i];
            out[v.l2[i]] = s.motor_lengths[i];
            out[v.l2_dot[i]] = s.motor_length_rates[i];
            out[v.tension[i]] = s.tensions[i];
        }
        Ok(())
    }

    /// Lengths scale with the frame (its farthest anchor), angles with 1 rad, motor angles with the frame over the
    /// pulley radius (the cable length a turn winds), and each rate as its state per second.
    fn nominals(&self, x: &mut [f64]) {
        let p = self.plant.params();
        let frame = p.geometry.anchors().iter().map(|a| a.norm()).fold(0.0, f64::max);
        let motor = frame / p.pulley_radius;
        let scales = [frame, frame, 1.0];
        for k in 0..3 {
            (x[k], x[3 + k]) = (scales[k], scales[k]);
        }
        x[6..STATES].fill(motor);
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        let s = &self.state;
        out.extend(s.pose.iter().chain(s.pose_rate.iter()).chain(s.motor_angles.iter()).chain(s.motor_rates.iter()));
        out.push(self.memory.next_step);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let n = 6 + 2 * CABLES + 1;
        if state.len() != n {
            return Err(format!("the plant state has {} numbers, expected {n}", state.len()));
        }
        self.state.pose = Vector3::from_column_slice(&state[0..3]);
        self.state.pose_rate = Vector3::from_column_slice(&state[3..6]);
        self.state.motor_angles = SVector::from_column_slice(&state[6..6 + CABLES]);
        self.state.motor_rates = SVector::from_column_slice(&state[6 + CABLES..6 + 2 * CABLES]);
        self.memory.next_step = state[n - 1];
        Ok(())
    }
}
