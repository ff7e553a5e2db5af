//! `CableRobotPlant`: the elastic cable robot of eqs. 10-11 integrating its own dynamics between
//! communication points with the torques held.

use nalgebra::{SVector, Vector3};

use cablerobot::integrate::{Solver, SolverMemory};
use cablerobot::plant::{CableModel, ElasticPlant, ElasticState, Plant, PlantInput, PlantParams};
use cablerobot::scenario::{paper_plant_params, CABLES, PAPER_PRETENSION, PAPER_SOLVER};
use cablerobot_fmu_common::{array, declare_geometry, geometry, GeometryVars, GENERATION_TOOL, VERSION};
use fmi2_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values};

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
    vs: usize,
    g: usize,
    geometry: GeometryVars,
    pose0: [usize; 3],
    pretension: usize,
    unilateral: usize,
    solver: usize,
    solver_step: usize,
    rtol: usize,
    atol: usize,
}

#[derive(Debug, Clone)]
pub struct PlantFmu {
    plant: ElasticPlant<CABLES>,
    state: ElasticState<CABLES>,
    solver: Solver,
    memory: SolverMemory,
}

const AXES: [(&str, &str, &str, &str); 3] =
    [("x", "vx", "m", "m/s"), ("y", "vy", "m", "m/s"), ("phi", "omega", "rad", "rad/s")];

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

    fn declare(t: &mut TableBuilder) -> PlantVars {
        let p = paper_plant_params();
        let u = array(t, "u", |t, n, i| {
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
        let pose =
            std::array::from_fn(|i| t.output(AXES[i].0, Some(AXES[i].2), &format!("platform pose {}", AXES[i].0), &[]));
        let pose_rate = std::array::from_fn(|i| {
            t.output(AXES[i].1, Some(AXES[i].3), &format!("platform rate d{}/dt", AXES[i].0), &[])
        });
        let l1 = array(t, "L1", |t, n, i| {
            t.output(n, Some("m"), &format!("length of cable {} between anchor and platform", i + 1), &[])
        });
        let l1_dot =
            array(t, "L1dot", |t, n, i| t.output(n, Some("m/s"), &format!("dL1_{}/dt = J_{} xdot", i + 1, i + 1), &[]));
        let l2 = array(t, "L2", |t, n, i| {
            t.output(n, Some("m"), &format!("cable length at motor {}: L0 + r q", i + 1), &[])
        });
        let l2_dot = array(t, "L2dot", |t, n, i| t.output(n, Some("m/s"), &format!("dL2_{}/dt = r qdot", i + 1), &[]));
        let q = array(t, "q", |t, n, i| t.output(n, Some("rad"), &format!("angle of motor {}", i + 1), &[]));
        let q_dot = array(t, "qdot", |t, n, i| t.output(n, Some("rad/s"), &format!("rate of motor {}", i + 1), &[]));
        let tension =
            array(t, "tension", |t, n, i| t.output(n, Some("N"), &format!("tension of cable {}", i + 1), &[]));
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
        let vs = t.parameter("vs", p.coulomb_velocity, None, "velocity scale of the Coulomb friction smoothing");
        let g = t.parameter("g", p.gravity, Some("m/s2"), "gravity along -y");
        let geometry = declare_geometry(t);
        let pose0 = std::array::from_fn(|i| {
            t.parameter(&format!("{}0", AXES[i].0), 0.0, Some(AXES[i].2), &format!("initial {} (at rest)", AXES[i].0))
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
        PlantVars {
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
            coulomb_velocity: values.real(v.vs),
            gravity: values.real(v.g),
            cable_model: if values.boolean(v.unilateral) { CableModel::Unilateral } else { CableModel::Bilateral },
        };
        let solver = match values.integer(v.solver) {
            1 => Solver::Rk4 { step: values.real(v.solver_step) },
            2 => {
                Solver::DormandPrince { rtol: values.real(v.rtol), atol: values.real(v.atol), max_step: f64::INFINITY }
            }
            other => return Err(format!("parameter solver = {other}: use 1 (RK4) or 2 (Dormand-Prince)")),
        };
        solver.validate().map_err(|e| e.to_string())?;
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
        let input = PlantInput {
            torques: SVector::from(v.u.map(|vr| values.real(vr))),
            disturbance: Vector3::from(v.td.map(|vr| values.real(vr))),
        };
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
