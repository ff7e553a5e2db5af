//! `CableRobotController`: the composite law u = u_r + K_d (L1dot - L2dot) (eqs. 3, 4, 12). Its torques are
//! direct feedthrough: u(t_k) uses the inputs at t_k and the integral at t_k. In co-simulation fmi2DoStep then
//! samples the integral, I += h e; in model exchange the integral is a continuous state with dI/dt = e, the
//! paper's continuous-time law itself.

use nalgebra::{SVector, Vector3};

use cablerobot::control::trajectory::CoordinateReference;
use cablerobot::control::{
    CompositeController, ControllerInput, ControllerParams, DistributionRule, Reference, ReferenceSample, TensionBounds,
};
use cablerobot::scenario::{paper_controller_params, CABLES};
use cablerobot_fmu_common::robot::{configure_planar, paper_or_robot_info, planar_controller_params};
use cablerobot_fmu_common::{array, declare_geometry, geometry, GeometryVars, GENERATION_TOOL, VERSION};
use fmi_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values};

use crate::ROBOT;

/// The trajectory `reference = 1` follows: the paper's, or the robot file's.
#[derive(Debug, Clone)]
enum Trajectory {
    Paper,
    Hold(Vector3<f64>),
    Data(CoordinateReference),
}

impl Trajectory {
    fn of_robot() -> Self {
        use cablerobot_robots::Trajectory as File;
        match ROBOT.get().map(|r| (&r.trajectory, &r.home)) {
            None | Some((File::Paper, _)) => Trajectory::Paper,
            Some((File::Hold, home)) => Trajectory::Hold(Vector3::from_column_slice(home)),
            Some((File::Data(data), _)) => Trajectory::Data(data.clone()),
        }
    }

    fn sample(&self, time: f64) -> ReferenceSample {
        match self {
            Trajectory::Paper => Reference::Paper.sample(time),
            Trajectory::Hold(home) => {
                ReferenceSample { position: *home, velocity: Vector3::zeros(), acceleration: Vector3::zeros() }
            }
            Trajectory::Data(data) => {
                let [position, velocity, acceleration] = data.sample::<3>(time);
                ReferenceSample { position, velocity, acceleration }
            }
        }
    }
}

/// The configured planar robot's controller parameters (checked by [`Model::configure`]), or the paper's.
fn controller_params() -> ControllerParams<CABLES> {
    ROBOT
        .get()
        .map_or_else(paper_controller_params, |r| planar_controller_params(r).expect("configure checked the robot"))
}

/// Declares a gain of every axis: one parameter `name` when the three are equal (the paper's `K = name I`),
/// otherwise `name[1..3]`, one per axis.
fn declare_gain(t: &mut TableBuilder, name: &str, values: &Vector3<f64>, what: &str) -> [usize; 3] {
    if values.x == values.y && values.y == values.z {
        [t.parameter(name, values.x, None, &format!("{what} ({} = {name} I)", what_symbol(name))); 3]
    } else {
        array(t, name, |t, n, k| t.parameter(n, values[k], None, &format!("{what} on {}", AXES[k].0)))
    }
}

/// The `distribution` parameter's value of `rule`.
fn rule_name(rule: DistributionRule) -> &'static str {
    match rule {
        DistributionRule::MinLift => "min-lift",
        DistributionRule::Centre => "centre",
    }
}

/// K_P for KP, and so on.
fn what_symbol(name: &str) -> String {
    format!("K_{}", &name[1..])
}

#[derive(Debug, Clone)]
pub struct ControllerVars {
    pose: [usize; 3],
    pose_rate: [usize; 3],
    l1_dot: [usize; CABLES],
    l2_dot: [usize; CABLES],
    reference_position: [usize; 3],
    reference_velocity: [usize; 3],
    u: [usize; CABLES],
    error: [usize; 3],
    reference_out: [usize; 3],
    commanded_tension: [usize; CABLES],
    lambda: usize,
    feasible: usize,
    /// K_P, K_V, K_I per axis: one parameter thrice (the paper's K_P = KP I) or KP[1..3].
    kp: [usize; 3],
    kv: [usize; 3],
    ki: [usize; 3],
    kd: usize,
    tmin: usize,
    tmax: usize,
    corrective: usize,
    r: usize,
    geometry: GeometryVars,
    reference: usize,
    distribution: usize,
    integral: [usize; 3],
    /// dI/dt, the derivatives of the integral.
    integral_rate: [usize; 3],
}

/// Reference selector values of the `reference` parameter.
pub const REFERENCE_PAPER: i32 = 1;
pub const REFERENCE_EXTERNAL: i32 = 2;

#[derive(Debug, Clone)]
pub struct ControllerFmu {
    controller: CompositeController<CABLES>,
    trajectory: Trajectory,
    external_reference: bool,
    /// The paper trajectory's last sample and its time: a step at t reads the sample its outputs at t took.
    sampled: Option<(f64, ReferenceSample)>,
}

const AXES: [(&str, &str, &str, &str); 3] =
    [("x", "vx", "m", "m/s"), ("y", "vy", "m", "m/s"), ("phi", "omega", "rad", "rad/s")];

/// The integral of the tracking error as a local variable per axis, the continuous state of model exchange with
/// dI/dt = e = x_d - x; the outputs of the PID law (`pid_outputs`) depend on it. Returns the integrals and their
/// derivatives.
fn declare_integral(
    t: &mut TableBuilder,
    pose: [usize; 3],
    reference_position: [usize; 3],
    pid_outputs: Vec<usize>,
) -> ([usize; 3], [usize; 3]) {
    let integral: [usize; 3] = std::array::from_fn(|k| {
        t.local(&format!("I_{}", AXES[k].0), Some(["m.s", "m.s", "rad.s"][k]), &format!("integral of e_{}", AXES[k].0))
    });
    for &vr in &pid_outputs {
        let mut deps = t.dependencies_of(vr).to_vec();
        deps.extend(integral);
        t.dependencies(vr, &deps);
    }
    let rates = std::array::from_fn(|k| {
        let deps = [pose[k], reference_position[k]];
        t.state_derivative(integral[k], Some(AXES[k].2), &format!("dI_{}/dt = e_{}", AXES[k].0, AXES[k].0), &deps)
    });
    (integral, rates)
}

impl ControllerFmu {
    fn input(&self, values: &Values, v: &ControllerVars, time: f64) -> ControllerInput<CABLES> {
        Self::input_with(values, v, self.reference(values, v, time))
    }

    fn input_with(values: &Values, v: &ControllerVars, reference: ReferenceSample) -> ControllerInput<CABLES> {
        ControllerInput {
            pose: Self::pose(values, v),
            pose_rate: Vector3::from(v.pose_rate.map(|vr| values.real(vr))),
            cable_length_rates: SVector::from(v.l1_dot.map(|vr| values.real(vr))),
            motor_length_rates: SVector::from(v.l2_dot.map(|vr| values.real(vr))),
            reference,
        }
    }

    fn pose(values: &Values, v: &ControllerVars) -> Vector3<f64> {
        Vector3::from(v.pose.map(|vr| values.real(vr)))
    }

    /// x_d(t) and its rates: the external inputs, or the paper trajectory.
    fn reference(&self, values: &Values, v: &ControllerVars, time: f64) -> ReferenceSample {
        if self.external_reference {
            ReferenceSample {
                position: Vector3::from(v.reference_position.map(|vr| values.real(vr))),
                velocity: Vector3::from(v.reference_velocity.map(|vr| values.real(vr))),
                acceleration: Vector3::zeros(),
            }
        } else {
            self.trajectory.sample(time)
        }
    }

    /// [`ControllerFmu::reference`], the trajectory sampled once per time.
    fn reference_once(&mut self, values: &Values, v: &ControllerVars, time: f64) -> ReferenceSample {
        match self.sampled {
            Some((t, sample)) if t == time && !self.external_reference => sample,
            _ => {
                let sample = self.reference(values, v, time);
                self.sampled = Some((time, sample));
                sample
            }
        }
    }
}

impl Model for ControllerFmu {
    type Vars = ControllerVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "CableRobotController",
        model_identifier: "CableRobotController",
        description: "Robust PID with internal force plus corrective term for an elastic cable robot (Khosravi & Taghirad, eqs. 3, 4, 12)",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 20.0,
        step_size: 1e-3,
    };

    /// The paper's controller, or `<robot>_controller` for a planar robot file in the resources other than the
    /// paper's.
    fn info() -> ModelInfo {
        static INFO: std::sync::OnceLock<ModelInfo> = std::sync::OnceLock::new();
        *INFO.get_or_init(|| {
            paper_or_robot_info(Self::INFO, &ROBOT, "controller", |r| {
                format!(
                    "{}: robust PID with internal force plus corrective term (Khosravi & Taghirad, eqs. 3, 4, 12)",
                    r.description
                )
            })
        })
    }

    /// A planar robot file in the resources makes this its controller; without one it is the paper's.
    fn configure(resources: Option<&std::path::Path>) -> Result<(), String> {
        configure_planar(&ROBOT, resources)
    }

    fn declare(t: &mut TableBuilder) -> ControllerVars {
        let c = controller_params();
        let pose: [usize; 3] = std::array::from_fn(|i| {
            t.input(AXES[i].0, 0.0, Some(AXES[i].2), &format!("measured platform {}", AXES[i].0))
        });
        let pose_rate: [usize; 3] =
            std::array::from_fn(|i| t.input(AXES[i].1, 0.0, Some(AXES[i].3), &format!("measured d{}/dt", AXES[i].0)));
        let l1_dot: [usize; CABLES] = t.array("L1dot", "measured dL1/dt (cable side)", |t, n, i| {
            t.input(n, 0.0, Some("m/s"), &format!("measured dL1_{}/dt (cable side)", i + 1))
        });
        let l2_dot: [usize; CABLES] = t.array("L2dot", "measured dL2/dt = r qdot (motor side)", |t, n, i| {
            t.input(n, 0.0, Some("m/s"), &format!("measured dL2_{}/dt = r qdot (motor side)", i + 1))
        });
        let reference_position: [usize; 3] = std::array::from_fn(|i| {
            t.input(
                &format!("{}d", AXES[i].0),
                0.0,
                Some(AXES[i].2),
                &format!("external reference {}_d (used when reference = 2)", AXES[i].0),
            )
        });
        let reference_velocity: [usize; 3] = std::array::from_fn(|i| {
            t.input(
                &format!("{}d", AXES[i].1),
                0.0,
                Some(AXES[i].3),
                &format!("external reference d{}_d/dt (used when reference = 2)", AXES[i].0),
            )
        });
        let all_pose_inputs: Vec<usize> =
            pose.iter().chain(&pose_rate).chain(&reference_position).chain(&reference_velocity).copied().collect();
        let u = t.array("u", "motor torques u = u_r + Kd (L1dot - L2dot)", |t, n, i| {
            let mut deps = all_pose_inputs.clone();
            deps.extend([l1_dot[i], l2_dot[i]]);
            deps.sort_unstable();
            t.output(n, Some("N.m"), &format!("motor torque u_{} = u_r + Kd (L1dot - L2dot)", i + 1), &deps)
        });
        let error = std::array::from_fn(|i| {
            t.output(
                &format!("e_{}", AXES[i].0),
                Some(AXES[i].2),
                &format!("tracking error {}_d - {}", AXES[i].0, AXES[i].0),
                &[pose[i], reference_position[i]],
            )
        });
        let reference_out = std::array::from_fn(|i| {
            t.output(
                &format!("{}_ref", AXES[i].0),
                Some(AXES[i].2),
                &format!("the reference {}_d in use", AXES[i].0),
                &[reference_position[i]],
            )
        });
        let commanded_tension = t.array("tension_cmd", "tensions the rigid law commands: t_r + lambda n", |t, n, i| {
            t.output(
                n,
                Some("N"),
                &format!("tension the rigid law commands in cable {}: t_r + lambda n", i + 1),
                &all_pose_inputs,
            )
        });
        let lambda = t.output(
            "lambda",
            Some("N"),
            "internal force lambda along the null vector n of J^T (Q = -lambda n)",
            &all_pose_inputs,
        );
        let feasible = t.output_of(
            "tensions_feasible",
            Value::Boolean(true),
            "false when no lambda keeps every commanded tension within [tmin, tmax]",
            &all_pose_inputs,
        );
        let kp = declare_gain(t, "KP", &c.kp, "proportional gain");
        let kv = declare_gain(t, "KV", &c.kv, "derivative gain");
        let ki = declare_gain(t, "KI", &c.ki, "integral gain");
        let kd = t.parameter("Kd", c.kd, None, "corrective-term gain (K_d = Kd I)");
        let tmin =
            t.parameter("tmin", c.bounds.min, Some("N"), "smallest tension the internal force keeps in every cable");
        let tmax = t.parameter(
            "tmax",
            c.bounds.max,
            Some("N"),
            "largest commanded tension (the cables' and motors' rating; centre keeps cables near (tmin + tmax) / 2)",
        );
        let corrective = t.parameter_of(
            "corrective",
            Value::Boolean(c.corrective),
            "add the corrective term Kd (L1dot - L2dot) of eq. 12 (false: the rigid law u_r alone)",
        );
        // The gains, bounds and the corrective switch may be changed between steps; the integral is kept.
        let mut tunable = [kp.as_slice(), &kv, &ki, &[kd, tmin, tmax, corrective]].concat();
        tunable.dedup();
        for vr in tunable {
            t.tunable(vr);
        }
        let r = t.parameter("r", c.pulley_radius, Some("m"), "pulley radius");
        let geometry = declare_geometry(t, &c.geometry);
        let reference = t.parameter_of(
            "reference",
            Value::Integer(REFERENCE_PAPER),
            match Trajectory::of_robot() {
                Trajectory::Paper => "1: the paper's trajectory; 2: the external inputs xd, yd, phid, vxd, vyd, omegad",
                _ => "1: the robot file's trajectory; 2: the external inputs xd, yd, phid, vxd, vyd, omegad",
            },
        );
        t.range(reference, Some(1.0), Some(2.0));
        let distribution = t.parameter_of("distribution", Value::String(rule_name(c.rule).into()), "how lambda is chosen: \"min-lift\" (only when a cable would go below tmin) or \"centre\" (middle of the feasible interval)");
        // Last, so that the value references of the co-simulation variables stay as they were.
        let (integral, integral_rate) = declare_integral(
            t,
            pose,
            reference_position,
            [u.as_slice(), &commanded_tension, &[lambda, feasible]].concat(),
        );
        ControllerVars {
            pose,
            pose_rate,
            l1_dot,
            l2_dot,
            reference_position,
            reference_velocity,
            u,
            error,
            reference_out,
            commanded_tension,
            lambda,
            feasible,
            kp,
            kv,
            ki,
            kd,
            tmin,
            tmax,
            corrective,
            r,
            geometry,
            reference,
            distribution,
            integral,
            integral_rate,
        }
    }

    fn build(values: &Values, v: &ControllerVars) -> Result<Self, String> {
        let rule = match values.string(v.distribution) {
            "min-lift" => DistributionRule::MinLift,
            "centre" | "center" => DistributionRule::Centre,
            other => return Err(format!("parameter distribution = \"{other}\": use \"min-lift\" or \"centre\"")),
        };
        let external_reference = match values.integer(v.reference) {
            REFERENCE_PAPER => false,
            REFERENCE_EXTERNAL => true,
            other => {
                return Err(format!("parameter reference = {other}: use 1 (paper trajectory) or 2 (external inputs)"))
            }
        };
        let params = ControllerParams {
            geometry: geometry(values, &v.geometry)?,
            pulley_radius: values.real(v.r),
            kp: Vector3::from(v.kp.map(|vr| values.real(vr))),
            kv: Vector3::from(v.kv.map(|vr| values.real(vr))),
            ki: Vector3::from(v.ki.map(|vr| values.real(vr))),
            kd: values.real(v.kd),
            bounds: TensionBounds { min: values.real(v.tmin), max: values.real(v.tmax) },
            rule,
            corrective: values.boolean(v.corrective),
        };
        let controller = CompositeController::new(params).map_err(|e| e.to_string())?;
        Ok(ControllerFmu { controller, trajectory: Trajectory::of_robot(), external_reference, sampled: None })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &ControllerVars, time: f64) -> Result<(), String> {
        let input = Self::input_with(values, v, self.reference_once(values, v, time));
        let out = self.controller.evaluate(&input).map_err(|e| format!("at t = {time}: {e}"))?;
        for i in 0..CABLES {
            values.set_real(v.u[i], out.torques[i]);
            values.set_real(v.commanded_tension[i], out.commanded_tensions[i]);
        }
        for k in 0..3 {
            values.set_real(v.error[k], out.error[k]);
            values.set_real(v.reference_out[k], input.reference.position[k]);
        }
        values.set_real(v.lambda, out.internal_force);
        values.set_boolean(v.feasible, out.tensions_feasible);
        for k in 0..3 {
            values.set_real(v.integral[k], self.controller.integral()[k]);
        }
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &ControllerVars, time: f64, h: f64) -> Result<(), StepError> {
        let error = self.reference_once(values, v, time).position - Self::pose(values, v);
        self.controller.advance_integral(&error, h);
        if !self.controller.integral().iter().all(|x| x.is_finite()) {
            return Err(StepError::Error(format!(
                "the integral of the tracking error is not finite at t = {}",
                time + h
            )));
        }
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend(self.controller.integral().iter());
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.controller.integral().as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.controller.set_integral(Vector3::from_column_slice(x));
    }

    /// dI/dt = e = x_d(t) - x.
    fn derivatives(&self, values: &Values, v: &ControllerVars, time: f64, dx: &mut [f64]) -> Result<(), String> {
        let input = self.input(values, v, time);
        dx.copy_from_slice((input.reference.position - input.pose).as_slice());
        Ok(())
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    /// Exact: `CompositeController::sensitivity` along the seeded inputs and integral (the paper's trajectory,
    /// when it is the reference, does not depend on them; checked against central differences in the core's
    /// tests and through the FMU).
    fn directional_derivative(
        &self,
        values: &Values,
        v: &ControllerVars,
        time: f64,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let input = self.input(values, v, time);
        let of = |vrs: &[usize; 3]| Vector3::from_fn(|k, _| seed[vrs[k]]);
        let (reference_position, reference_velocity) = if self.external_reference {
            (of(&v.reference_position), of(&v.reference_velocity))
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        let d = ControllerInput {
            pose: of(&v.pose),
            pose_rate: of(&v.pose_rate),
            cable_length_rates: SVector::from_fn(|i, _| seed[v.l1_dot[i]]),
            motor_length_rates: SVector::from_fn(|i, _| seed[v.l2_dot[i]]),
            reference: ReferenceSample {
                position: reference_position,
                velocity: reference_velocity,
                acceleration: Vector3::zeros(),
            },
        };
        let s = self.controller.sensitivity(&input, &d, &of(&v.integral)).map_err(|e| format!("at t = {time}: {e}"))?;
        for i in 0..CABLES {
            out[v.u[i]] = s.torques[i];
            out[v.commanded_tension[i]] = s.commanded_tensions[i];
        }
        for k in 0..3 {
            out[v.error[k]] = s.error[k];
            out[v.reference_out[k]] = reference_position[k];
            out[v.integral_rate[k]] = s.error[k];
        }
        out[v.lambda] = s.internal_force;
        Ok(())
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        if state.len() != 3 {
            return Err(format!("the controller state has {} numbers, expected 3", state.len()));
        }
        self.controller.set_integral(Vector3::from_column_slice(state));
        Ok(())
    }
}
