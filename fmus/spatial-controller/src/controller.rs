//! The spatial controller's variables. Its torques are direct feedthrough: u(t_k) uses the inputs at t_k and
//! the integral at t_k. In co-simulation the step then samples the integral, I += h e; in model exchange the
//! integral is a continuous state with dI/dt = e.

use nalgebra::{Quaternion, SVector, UnitQuaternion};

use cablerobot::control::general::{GeneralController, GeneralControllerParams, GeneralInput, Platform};
use cablerobot::control::tension::{CableBounds, DistributionOutcome};
use cablerobot::control::DistributionRule;
use cablerobot::spatial::{RigidBody, SpatialGeometry, SpatialPose};
use cablerobot_fmu_common::robot::{configure_spatial, leak, robot, robot_info};
use cablerobot_fmu_common::spatial::{declare_spatial_geometry, real_vector, spatial_geometry, SpatialGeometryVars};
use cablerobot_fmu_common::{GENERATION_TOOL, VERSION};
use cablerobot_robots::{Kind, Robot};
use fmi_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values};

use crate::ROBOT;

const POSITION: [&str; 3] = ["x", "y", "z"];
const QUATERNION: [&str; 4] = ["qw", "qx", "qy", "qz"];
const VELOCITY: [&str; 3] = ["vx", "vy", "vz"];
const OMEGA: [&str; 3] = ["wx", "wy", "wz"];
/// The six error coordinates: position, then the rotation vector.
const ERRORS: [(&str, &str); 6] = [("x", "m"), ("y", "m"), ("z", "m"), ("rx", "rad"), ("ry", "rad"), ("rz", "rad")];

#[derive(Debug, Clone)]
pub struct SpatialControllerVars {
    position: Vec<usize>,
    quaternion: Vec<usize>,
    velocity: Vec<usize>,
    omega: Vec<usize>,
    l1_dot: Vec<usize>,
    l2_dot: Vec<usize>,
    /// The external reference: pose (xd, yd, zd, qwd, qxd, qyd, qzd) and twist (vxd ... wzd).
    reference_pose_in: Vec<usize>,
    reference_twist_in: Vec<usize>,
    /// 1: the robot's trajectory; 2: the external reference.
    reference_source: usize,
    u: Vec<usize>,
    error: Vec<usize>,
    reference: Vec<usize>,
    commanded_tension: Vec<usize>,
    outcome: usize,
    kp: Vec<usize>,
    kv: Vec<usize>,
    ki: Vec<usize>,
    kd: usize,
    r: usize,
    geometry: SpatialGeometryVars,
    tmin: Vec<usize>,
    tmax: Vec<usize>,
    distribution: usize,
    corrective: usize,
    feedforward: usize,
    mass: usize,
    com: Vec<usize>,
    gravity: Vec<usize>,
    integral: Vec<usize>,
}

#[derive(Debug, Clone)]
pub struct Inner<const N: usize> {
    controller: GeneralController<SpatialGeometry<N>, 6, N>,
}

/// The model, for the robot's cable count (6 to 12).
#[derive(Debug, Clone)]
pub enum SpatialControllerFmu {
    C6(Inner<6>),
    C7(Inner<7>),
    C8(Inner<8>),
    C9(Inner<9>),
    C10(Inner<10>),
    C11(Inner<11>),
    C12(Inner<12>),
}

macro_rules! each {
    ($fmu:expr, $inner:ident => $body:expr) => {
        match $fmu {
            SpatialControllerFmu::C6($inner) => $body,
            SpatialControllerFmu::C7($inner) => $body,
            SpatialControllerFmu::C8($inner) => $body,
            SpatialControllerFmu::C9($inner) => $body,
            SpatialControllerFmu::C10($inner) => $body,
            SpatialControllerFmu::C11($inner) => $body,
            SpatialControllerFmu::C12($inner) => $body,
        }
    };
}

fn the_robot() -> &'static Robot {
    robot(&ROBOT)
}

/// The pose at the position and quaternion inputs `position`, `quaternion` (the quaternion normalised: an
/// importer's rounding must not change R).
fn pose_of(values: &Values, position: &[usize], quaternion: &[usize], what: &str) -> Result<SpatialPose, String> {
    let c = |k: usize| values.real(quaternion[k]);
    let q = Quaternion::new(c(0), c(1), c(2), c(3));
    if !(q.norm() > 1e-9) || !q.coords.iter().all(|c| c.is_finite()) {
        return Err(format!("the {what} quaternion {:?} is not a rotation", [q.w, q.i, q.j, q.k]));
    }
    Ok(SpatialPose { position: real_vector(values, position), orientation: UnitQuaternion::new_normalize(q) })
}

/// The reference selector's values.
pub const REFERENCE_ROBOT: i32 = 1;
pub const REFERENCE_EXTERNAL: i32 = 2;

impl<const N: usize> Inner<N> {
    fn build(values: &Values, v: &SpatialControllerVars) -> Result<Self, String> {
        let source = values.integer(v.reference_source);
        if ![REFERENCE_ROBOT, REFERENCE_EXTERNAL].contains(&source) {
            return Err(format!(
                "parameter reference = {source}: use 1 (the robot's trajectory) or 2 (the external inputs)"
            ));
        }
        let platform = spatial_geometry(values, &v.geometry)?;
        let rule = match values.string(v.distribution) {
            "min-lift" => DistributionRule::MinLift,
            "centre" | "center" => DistributionRule::Centre,
            other => return Err(format!("parameter distribution = \"{other}\": use \"min-lift\" or \"centre\"")),
        };
        // The feed-forward's body: its weight and centre of mass (its inertia does not enter G).
        let body = RigidBody {
            mass: values.real(v.mass),
            centre_of_mass: real_vector(values, &v.com),
            inertia: the_robot().body.inertia,
        };
        let params = GeneralControllerParams {
            platform,
            drum_radius: values.real(v.r),
            kp: real_vector(values, &v.kp),
            kv: real_vector(values, &v.kv),
            ki: real_vector(values, &v.ki),
            kd: values.real(v.kd),
            bounds: CableBounds { min: real_vector(values, &v.tmin), max: real_vector(values, &v.tmax) },
            rule,
            corrective: values.boolean(v.corrective),
            gravity_feedforward: values.boolean(v.feedforward).then_some((body, real_vector(values, &v.gravity))),
        };
        Ok(Inner { controller: GeneralController::new(params).map_err(|e| e.to_string())? })
    }

    fn input(values: &Values, v: &SpatialControllerVars, time: f64) -> Result<GeneralInput<SpatialPose, 6, N>, String> {
        let (reference_pose, reference_twist) = match values.integer(v.reference_source) {
            REFERENCE_EXTERNAL => (
                pose_of(
                    values,
                    &v.reference_pose_in[..3],
                    &v.reference_pose_in[3..],
                    "reference (qwd, qxd, qyd, qzd)",
                )?,
                real_vector(values, &v.reference_twist_in),
            ),
            _ => the_robot().reference(time),
        };
        let twist = SVector::<f64, 6>::from_fn(|k, _| values.real(if k < 3 { v.velocity[k] } else { v.omega[k - 3] }));
        Ok(GeneralInput {
            pose: pose_of(values, &v.position, &v.quaternion, "input (qw, qx, qy, qz)")?,
            twist,
            cable_length_rates: real_vector(values, &v.l1_dot),
            motor_length_rates: real_vector(values, &v.l2_dot),
            reference_pose,
            reference_twist,
        })
    }

    fn error(values: &Values, v: &SpatialControllerVars, time: f64) -> Result<SVector<f64, 6>, String> {
        let input = Self::input(values, v, time)?;
        Ok(<SpatialGeometry<N> as Platform<6, N>>::pose_error(&input.reference_pose, &input.pose))
    }

    fn update_outputs(&self, values: &mut Values, v: &SpatialControllerVars, time: f64) -> Result<(), String> {
        let input = Self::input(values, v, time)?;
        let out = self.controller.evaluate(&input).map_err(|e| format!("at t = {time}: {e}"))?;
        for i in 0..N {
            values.set_real(v.u[i], out.torques[i]);
            values.set_real(v.commanded_tension[i], out.commanded_tensions[i]);
        }
        let angles = cablerobot::spatial::rotation::quaternion_to_euler_xyz(&input.reference_pose.orientation);
        for k in 0..6 {
            values.set_real(v.error[k], out.error[k]);
            values.set_real(v.integral[k], self.controller.integral()[k]);
            values.set_real(v.reference[k], if k < 3 { input.reference_pose.position[k] } else { angles[k - 3] });
        }
        let outcome = match out.outcome {
            DistributionOutcome::WithinBounds => 0,
            DistributionOutcome::AboveMaximum => 1,
            DistributionOutcome::WrenchNotMet => 2,
        };
        values.set_integer(v.outcome, outcome);
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &SpatialControllerVars, time: f64, h: f64) -> Result<(), StepError> {
        let error = Self::error(values, v, time).map_err(StepError::Error)?;
        self.controller.advance_integral(&error, h);
        if !self.controller.integral().iter().all(|x| x.is_finite()) {
            return Err(StepError::Error(format!(
                "the integral of the tracking error is not finite at t = {}",
                time + h
            )));
        }
        Ok(())
    }
}

fn declare_vars(t: &mut TableBuilder, robot: &Robot) -> SpatialControllerVars {
    let n = robot.cables.len();
    let input = |t: &mut TableBuilder, name: &str, start: f64, unit: Option<&'static str>, text: String| {
        t.input(name, start, unit, &text)
    };
    let position: Vec<usize> = (0..3)
        .map(|k| input(t, POSITION[k], robot.home[k], Some("m"), format!("measured platform position {}", POSITION[k])))
        .collect();
    let home_q = robot.home_pose().orientation;
    let quaternion: Vec<usize> = [home_q.w, home_q.i, home_q.j, home_q.k]
        .iter()
        .enumerate()
        .map(|(k, &start)| {
            input(t, QUATERNION[k], start, None, format!("measured orientation quaternion component {}", QUATERNION[k]))
        })
        .collect();
    let velocity: Vec<usize> = (0..3)
        .map(|k| input(t, VELOCITY[k], 0.0, Some("m/s"), format!("measured platform velocity d{}/dt", POSITION[k])))
        .collect();
    let omega: Vec<usize> = (0..3)
        .map(|k| {
            input(
                t,
                OMEGA[k],
                0.0,
                Some("rad/s"),
                format!("measured angular velocity about world axis {}", POSITION[k]),
            )
        })
        .collect();
    let l1_dot = t.array_of("L1dot", "dL1/dt measured on the cables", n, |t, name, i| {
        t.input(name, 0.0, Some("m/s"), &format!("dL1/dt of cable {}", i + 1))
    });
    let l2_dot = t.array_of("L2dot", "dL2/dt = r qdot measured at the drums", n, |t, name, i| {
        t.input(name, 0.0, Some("m/s"), &format!("dL2/dt of drum {}", i + 1))
    });
    // The external reference starts at rest at home (used when reference = 2).
    let reference_pose_in: Vec<usize> = ["xd", "yd", "zd", "qwd", "qxd", "qyd", "qzd"]
        .iter()
        .zip(robot.home[..3].iter().chain(&[home_q.w, home_q.i, home_q.j, home_q.k]))
        .enumerate()
        .map(|(k, (name, &start))| {
            let unit = if k < 3 { Some("m") } else { None };
            input(t, name, start, unit, format!("external reference pose {name} (used when reference = 2)"))
        })
        .collect();
    let reference_twist_in: Vec<usize> = ["vxd", "vyd", "vzd", "wxd", "wyd", "wzd"]
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let unit = if k < 3 { Some("m/s") } else { Some("rad/s") };
            input(
                t,
                name,
                0.0,
                unit,
                format!("external reference twist {name}, omega in the world frame (used when reference = 2)"),
            )
        })
        .collect();
    let pose_inputs: Vec<usize> = [position.as_slice(), &quaternion, &reference_pose_in].concat();
    let motion_inputs: Vec<usize> = [pose_inputs.as_slice(), &velocity, &omega, &reference_twist_in].concat();
    let all_inputs: Vec<usize> = [motion_inputs.as_slice(), &l1_dot, &l2_dot].concat();
    let u = t.array_of("u", "drum torques u = u_r + Kd (L1dot - L2dot)", n, |t, name, i| {
        t.output(name, Some("N.m"), &format!("drum torque u_{}", i + 1), &all_inputs)
    });
    let error = ERRORS
        .iter()
        .enumerate()
        .map(|(k, &(name, unit))| {
            t.output(
                &format!("e[{}]", k + 1),
                Some(unit),
                &format!("pose error {name}: position, then the rotation vector of R_d R^T"),
                &pose_inputs,
            )
        })
        .collect();
    let coordinates = Kind::Spatial.coordinates();
    let reference = (0..6)
        .map(|k| {
            t.output(
                &format!("{}_d", coordinates[k]),
                Some(if k < 3 { "m" } else { "rad" }),
                &format!("the reference pose {} (XYZ Euler angles) in use", coordinates[k]),
                &reference_pose_in,
            )
        })
        .collect();
    let commanded_tension = t.array_of("tension_cmd", "commanded tensions", n, |t, name, i| {
        t.output(name, Some("N"), &format!("commanded tension of cable {}", i + 1), &motion_inputs)
    });
    let outcome = t.output_of(
        "outcome",
        Value::Integer(0),
        "0: tensions within bounds; 1: above tmax (nothing within gives the wrench); 2: the wrench could not be given",
        &motion_inputs,
    );
    let c = &robot.controller;
    let gains = |t: &mut TableBuilder, name: &str, values: &[f64], what: &str| -> Vec<usize> {
        (0..6)
            .map(|k| {
                t.parameter(
                    &format!("{name}[{}]", k + 1),
                    values[k],
                    None,
                    &format!("{what} on error coordinate {}", ERRORS[k].0),
                )
            })
            .collect()
    };
    let kp = gains(t, "KP", &c.kp, "proportional gain K_P");
    let kv = gains(t, "KV", &c.kv, "derivative gain K_V");
    let ki = gains(t, "KI", &c.ki, "integral gain K_I");
    let kd = t.parameter("Kd", c.kd, Some("N.s"), "K_d of the corrective term (eq. 12), the same for every cable");
    let r = t.parameter("r", robot.drum.radius, Some("m"), "drum radius");
    let geometry = declare_spatial_geometry(t, robot);
    let tmin = t.array_of("tmin", "smallest commanded tension", n, |t, name, i| {
        t.parameter(
            name,
            robot.cables[i].tension_min,
            Some("N"),
            &format!("smallest commanded tension of cable {}", i + 1),
        )
    });
    let tmax = t.array_of("tmax", "largest commanded tension", n, |t, name, i| {
        t.parameter(
            name,
            robot.cables[i].tension_max,
            Some("N"),
            &format!("largest commanded tension of cable {}", i + 1),
        )
    });
    let rule = match c.rule {
        DistributionRule::MinLift => "min-lift",
        DistributionRule::Centre => "centre",
    };
    let distribution = t.parameter_of(
        "distribution",
        Value::String(rule.into()),
        "tension distribution: min-lift (the least tensions) or centre (nearest the middle of the bounds)",
    );
    let corrective = t.parameter_of(
        "corrective",
        Value::Boolean(c.corrective),
        "true: add K_d (L1dot - L2dot) (eq. 12); false: the rigid law alone",
    );
    let feedforward = t.parameter_of(
        "gravity_feedforward",
        Value::Boolean(c.gravity_feedforward),
        "true: add G(x) to the commanded wrench (not in the paper; a suspended robot needs it)",
    );
    let mass = t.parameter("m", robot.body.mass, Some("kg"), "platform mass (for the gravity feed-forward)");
    let com = (0..3)
        .map(|k| {
            t.parameter(
                &format!("com[{}]", k + 1),
                robot.body.centre_of_mass[k],
                Some("m"),
                &format!("centre of mass {} in the platform frame (for the feed-forward)", POSITION[k]),
            )
        })
        .collect();
    let gravity = (0..3)
        .map(|k| {
            t.parameter(
                &format!("g[{}]", k + 1),
                robot.gravity[k],
                Some("m/s2"),
                &format!("gravity vector component {} (for the feed-forward)", POSITION[k]),
            )
        })
        .collect();
    let integral: Vec<usize> = ERRORS
        .iter()
        .map(|&(name, unit)| {
            t.local(&format!("I_{name}"), Some(leak(format!("{unit}.s"))), &format!("integral of the error {name}"))
        })
        .collect();
    for &vr in u.iter().chain(&commanded_tension).chain([&outcome]) {
        let mut deps = t.dependencies_of(vr).to_vec();
        deps.extend(&integral);
        t.dependencies(vr, &deps);
    }
    for (k, &state) in integral.iter().enumerate() {
        t.state_derivative(state, Some(ERRORS[k].1), &format!("dI/dt = e[{}]", k + 1), &pose_inputs);
    }
    let reference_source = t.parameter_of(
        "reference",
        Value::Integer(REFERENCE_ROBOT),
        "1: the robot file's trajectory; 2: the external inputs xd ... qzd and vxd ... wzd",
    );
    t.range(reference_source, Some(1.0), Some(2.0));
    SpatialControllerVars {
        position,
        quaternion,
        velocity,
        omega,
        l1_dot,
        l2_dot,
        reference_pose_in,
        reference_twist_in,
        reference_source,
        u,
        error,
        reference,
        commanded_tension,
        outcome,
        kp,
        kv,
        ki,
        kd,
        r,
        geometry,
        tmin,
        tmax,
        distribution,
        corrective,
        feedforward,
        mass,
        com,
        gravity,
        integral,
    }
}

impl Model for SpatialControllerFmu {
    type Vars = SpatialControllerVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "SpatialController",
        model_identifier: "SpatialController",
        description: "The composite controller of a spatial cable robot (Khosravi & Taghirad, eqs. 3 and 12)",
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
                    "controller",
                    format!(
                        "{}: the composite controller (Khosravi & Taghirad, eqs. 3 and 12 for six degrees of freedom)",
                        r.description
                    ),
                )
            }
        })
    }

    fn configure(resources: Option<&std::path::Path>) -> Result<(), String> {
        configure_spatial(&ROBOT, resources)
    }

    fn declare(t: &mut TableBuilder) -> SpatialControllerVars {
        declare_vars(t, the_robot())
    }

    fn build(values: &Values, v: &SpatialControllerVars) -> Result<Self, String> {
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

    fn update_outputs(&mut self, values: &mut Values, v: &SpatialControllerVars, time: f64) -> Result<(), String> {
        each!(self, inner => inner.update_outputs(values, v, time))
    }

    fn do_step(&mut self, values: &Values, v: &SpatialControllerVars, time: f64, h: f64) -> Result<(), StepError> {
        each!(self, inner => inner.do_step(values, v, time, h))
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        each!(self, inner => out.extend(inner.controller.integral().iter()))
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        if state.len() != 6 {
            return Err(format!("the controller state has {} numbers, expected 6", state.len()));
        }
        each!(self, inner => inner.controller.set_integral(SVector::from_column_slice(state)));
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        each!(self, inner => x.copy_from_slice(inner.controller.integral().as_slice()))
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        each!(self, inner => inner.controller.set_integral(SVector::from_column_slice(x)))
    }

    /// dI/dt = e(t) of the inputs and the robot's trajectory.
    fn derivatives(&self, values: &Values, v: &SpatialControllerVars, time: f64, dx: &mut [f64]) -> Result<(), String> {
        let e = match self {
            SpatialControllerFmu::C6(_) => Inner::<6>::error(values, v, time),
            SpatialControllerFmu::C7(_) => Inner::<7>::error(values, v, time),
            SpatialControllerFmu::C8(_) => Inner::<8>::error(values, v, time),
            SpatialControllerFmu::C9(_) => Inner::<9>::error(values, v, time),
            SpatialControllerFmu::C10(_) => Inner::<10>::error(values, v, time),
            SpatialControllerFmu::C11(_) => Inner::<11>::error(values, v, time),
            SpatialControllerFmu::C12(_) => Inner::<12>::error(values, v, time),
        }?;
        dx.copy_from_slice(e.as_slice());
        Ok(())
    }
}
