//! `CableRobotDrives`: four motor drives between the controller's torque commands and the plant's torques. In
//! co-simulation each drive steps exactly (`Drive::advance`); in model exchange its armature current and its
//! current loop's integral are continuous states, with two event indicators per drive where the voltage and the
//! current command enter or leave their limits.

use cablerobot::drives::{Drive, DriveParams, DriveState, REFERENCE_DRIVE};
use cablerobot_fmu_common::robot::{configure_optional, paper_or_robot_info};
use cablerobot_fmu_common::{GENERATION_TOOL, VERSION};

/// The paper robot's four drives.
const PAPER_DRIVES: usize = 4;

/// One drive per cable of the configured robot, or the paper's four.
fn drive_count() -> usize {
    crate::ROBOT.get().map_or(PAPER_DRIVES, |r| r.cables.len())
}
use fmi_export::{Model, ModelInfo, StepError, TableBuilder, Value, Values};

#[derive(Debug, Clone)]
pub struct DrivesVars {
    u_cmd: Vec<usize>,
    q_dot: Vec<usize>,
    u: Vec<usize>,
    current: Vec<usize>,
    voltage: Vec<usize>,
    saturated: Vec<usize>,
    kt: usize,
    r: usize,
    l: usize,
    bandwidth: usize,
    vmax: usize,
    imax: usize,
    steady_start: usize,
    solver_step: usize,
    integral: Vec<usize>,
    /// The derivatives di/dt and dz/dt of each drive's states.
    current_rate: Vec<usize>,
    integral_rate: Vec<usize>,
}

#[derive(Debug, Clone)]
pub struct DrivesFmu {
    drive: Drive,
    states: Vec<DriveState>,
    /// Whether a limit was reached during the last step, per drive.
    saturated: Vec<bool>,
    /// False until initialization ends: until then, with `steady_start`, the state follows the inputs.
    started: bool,
    steady_start: bool,
}

/// The model-exchange states, the currents then the loop integrals z (local variables), their derivatives and
/// two event indicators per drive; and each output's dependencies on the states. Returns the integrals, and the
/// derivatives of the currents and of the integrals.
fn declare_states(
    t: &mut TableBuilder,
    u_cmd: &[usize],
    q_dot: &[usize],
    u: &[usize],
    current: &[usize],
    voltage: &[usize],
    saturated: &[usize],
) -> [Vec<usize>; 3] {
    let drives = u_cmd.len();
    let integral: Vec<usize> =
        t.array_of("z", "integrals of the current errors i* - i of the drives (A.s)", drives, |t, n, i| {
            t.local(n, Some("A.s"), &format!("integral of the current error i* - i of drive {}", i + 1))
        });
    for i in 0..drives {
        let loop_state = [u_cmd[i], current[i], integral[i]];
        t.dependencies(u[i], &[current[i]]);
        t.dependencies(voltage[i], &loop_state);
        t.dependencies(saturated[i], &loop_state);
    }
    let mut current_rate = vec![];
    for i in 0..drives {
        let deps = [u_cmd[i], q_dot[i], current[i], integral[i]];
        current_rate.push(t.state_derivative(
            current[i],
            Some("A/s"),
            &format!("di/dt of drive {}: (V - R i - k_e qdot) / L", i + 1),
            &deps,
        ));
    }
    let mut integral_rate = vec![];
    for i in 0..drives {
        let deps = [u_cmd[i], current[i], integral[i]];
        integral_rate.push(t.state_derivative(
            integral[i],
            Some("A"),
            &format!("dz/dt of drive {}: i* - i, 0 at the voltage limit", i + 1),
            &deps,
        ));
    }
    t.event_indicators(2 * drives);
    [integral, current_rate, integral_rate]
}

impl DrivesFmu {
    fn inputs(values: &Values, v: &DrivesVars, i: usize) -> (f64, f64) {
        (values.real(v.u_cmd[i]), values.real(v.q_dot[i]))
    }

    /// Until initialization ends, with `steady_start`, the drives hold their current command at the current speed.
    fn settle_if_not_started(&mut self, values: &Values, v: &DrivesVars) {
        if !self.started && self.steady_start {
            for i in 0..self.states.len() {
                let (command, speed) = Self::inputs(values, v, i);
                self.states[i] = self.drive.steady_state(command, speed);
            }
        }
    }
}

impl Model for DrivesFmu {
    type Vars = DrivesVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "CableRobotDrives",
        model_identifier: "CableRobotDrives",
        description: "Four DC motor drives with PI current loops and voltage and current limits, for the elastic cable robot's motors",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 20.0,
        step_size: 1e-4,
    };
    /// The drives start settled on their first command (exit_initialization): every initial unknown reads the
    /// inputs.
    const INITIALIZATION_READS_INPUTS: bool = true;

    /// The paper's four drives, or one per cable of the robot in the FMU's resources/robot.toml (packaged by
    /// `cargo xtask fmu --robot`), named `<robot>_drives` (the paper's robot file: the paper's drives).
    fn info() -> ModelInfo {
        static INFO: std::sync::OnceLock<ModelInfo> = std::sync::OnceLock::new();
        *INFO.get_or_init(|| {
            paper_or_robot_info(Self::INFO, &crate::ROBOT, "drives", |r| {
                format!(
                    "{} DC motor drives with PI current loops and voltage and current limits, for {}",
                    r.cables.len(),
                    r.description
                )
            })
        })
    }

    /// A robot file in the resources makes these its drives; without one they are the paper's four.
    fn configure(resources: Option<&std::path::Path>) -> Result<(), String> {
        configure_optional(&crate::ROBOT, resources)
    }

    fn declare(t: &mut TableBuilder) -> DrivesVars {
        // A robot file's drives, or the reference drive.
        let p = crate::ROBOT.get().map_or(REFERENCE_DRIVE, |r| r.drives);
        let drives = drive_count();
        let u_cmd: Vec<usize> =
            t.array_of("u_cmd", "torque commands of the motors (the controller's u)", drives, |t, n, i| {
                t.input(
                    n,
                    0.0,
                    Some("N.m"),
                    &format!("torque command of motor {} (the controller's u[{}])", i + 1, i + 1),
                )
            });
        let q_dot: Vec<usize> =
            t.array_of("qdot", "motor speeds (the plant's qdot), for the back-EMF", drives, |t, n, i| {
                t.input(
                    n,
                    0.0,
                    Some("rad/s"),
                    &format!("speed of motor {} (the plant's qdot[{}]), for the back-EMF", i + 1, i + 1),
                )
            });
        let both = |i: usize| {
            let mut d = vec![u_cmd[i], q_dot[i]];
            d.sort_unstable();
            d
        };
        // The torque and current follow the inputs only during initialization (the steady start): after it, they
        // are the current state's (the dependencies on the integral z are added with it, below).
        let u = t.array_of("u", "torques k_t i delivered by the motors", drives, |t, n, i| {
            t.output(n, Some("N.m"), &format!("torque k_t i delivered by motor {}", i + 1), &[])
        });
        let current: Vec<usize> = t.array_of("current", "armature currents i of the motors", drives, |t, n, i| {
            t.output(n, Some("A"), &format!("armature current i of motor {}", i + 1), &[])
        });
        let voltage =
            t.array_of("voltage", "armature voltages: K_p (i* - i) + K_i z within Vmax", drives, |t, n, i| {
                t.output(
                    n,
                    Some("V"),
                    &format!("armature voltage of motor {}: K_p (i* - i) + K_i z within Vmax", i + 1),
                    &both(i),
                )
            });
        let saturated = t.array_of(
            "saturated",
            "each drive met its voltage or current limit during the last step (or does now)",
            drives,
            |t, n, i| {
                t.output_of(
                    n,
                    Value::Boolean(false),
                    &format!("drive {} met its voltage or current limit during the last step (or does now)", i + 1),
                    &both(i),
                )
            },
        );
        let kt = t.parameter(
            "kt",
            p.torque_constant,
            Some("N.m/A"),
            "torque constant k_t at the pulley (= back-EMF constant k_e in V.s/rad)",
        );
        let r = t.parameter("R", p.resistance, Some("Ohm"), "armature resistance");
        let l = t.parameter("L", p.inductance, Some("H"), "armature inductance");
        let bandwidth = t.parameter(
            "bandwidth",
            p.bandwidth,
            Some("Hz"),
            "current-loop bandwidth omega_c / 2 pi (K_p = L omega_c, K_i = R omega_c)",
        );
        let vmax =
            t.parameter("Vmax", p.voltage_limit, Some("V"), "voltage limit of the power stage (a huge value for none)");
        let imax =
            t.parameter("Imax", p.current_limit, Some("A"), "limit of the current command i* (a huge value for none)");
        let steady_start = t.parameter_of("steady_start", Value::Boolean(true), "true: start holding the torque command and speed set during initialization (in steady state); false: start at zero current");
        let solver_step = t.parameter(
            "solver_step",
            p.substep,
            Some("s"),
            "largest sub-step at which entering the voltage limit is checked (the loop is exact between)",
        );
        // Last, so that the value references of the co-simulation variables stay as they were.
        let [integral, current_rate, integral_rate] =
            declare_states(t, &u_cmd, &q_dot, &u, &current, &voltage, &saturated);
        DrivesVars {
            integral,
            current_rate,
            integral_rate,
            u_cmd,
            q_dot,
            u,
            current,
            voltage,
            saturated,
            kt,
            r,
            l,
            bandwidth,
            vmax,
            imax,
            steady_start,
            solver_step,
        }
    }

    fn build(values: &Values, v: &DrivesVars) -> Result<Self, String> {
        let params = DriveParams {
            torque_constant: values.real(v.kt),
            resistance: values.real(v.r),
            inductance: values.real(v.l),
            bandwidth: values.real(v.bandwidth),
            voltage_limit: values.real(v.vmax),
            current_limit: values.real(v.imax),
            substep: values.real(v.solver_step),
        };
        let drive = Drive::new(params).map_err(|e| e.to_string())?;
        Ok(DrivesFmu {
            drive,
            states: vec![DriveState::default(); v.u.len()],
            saturated: vec![false; v.u.len()],
            started: false,
            steady_start: values.boolean(v.steady_start),
        })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &DrivesVars, _time: f64) -> Result<(), String> {
        self.settle_if_not_started(values, v);
        for i in 0..self.states.len() {
            let (command, _) = Self::inputs(values, v, i);
            let state = &self.states[i];
            let (voltage, voltage_clipped) = self.drive.voltage(state, command);
            let current_clipped = self.drive.current_command(command).1;
            values.set_real(v.u[i], self.drive.torque(state));
            values.set_real(v.current[i], state.current);
            values.set_real(v.voltage[i], voltage);
            values.set_boolean(v.saturated[i], self.saturated[i] || voltage_clipped || current_clipped);
            values.set_real(v.integral[i], state.integral);
        }
        Ok(())
    }

    fn exit_initialization(&mut self, values: &Values, v: &DrivesVars) -> Result<(), String> {
        self.settle_if_not_started(values, v);
        self.started = true;
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &DrivesVars, time: f64, h: f64) -> Result<(), StepError> {
        for i in 0..self.states.len() {
            let (command, speed) = Self::inputs(values, v, i);
            if !(command.is_finite() && speed.is_finite()) {
                return Err(StepError::Error(format!(
                    "drive {}: u_cmd[{}] = {command}, qdot[{}] = {speed} at t = {time}: inputs must be finite",
                    i + 1,
                    i + 1,
                    i + 1
                )));
            }
            let report = self
                .drive
                .advance(&mut self.states[i], command, speed, h)
                .map_err(|e| StepError::Error(format!("drive {} at t = {}: {e}", i + 1, time + h)))?;
            self.saturated[i] = report.saturated;
        }
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        let n = self.states.len();
        for (i, s) in self.states.iter().enumerate() {
            (x[i], x[n + i]) = (s.current, s.integral);
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        let n = self.states.len();
        for (i, s) in self.states.iter_mut().enumerate() {
            *s = DriveState { current: x[i], integral: x[n + i] };
        }
    }

    fn derivatives(&self, values: &Values, v: &DrivesVars, _time: f64, dx: &mut [f64]) -> Result<(), String> {
        let n = self.states.len();
        for (i, s) in self.states.iter().enumerate() {
            let (command, speed) = Self::inputs(values, v, i);
            (dx[i], dx[n + i]) = self.drive.derivative(s, command, speed);
        }
        Ok(())
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    /// Exact: `Drive::derivative_sensitivity` per drive, on the side of each limit the drive is on (checked
    /// against central differences in the core's tests and through the FMU).
    fn directional_derivative(
        &self,
        values: &Values,
        v: &DrivesVars,
        _time: f64,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        for (i, state) in self.states.iter().enumerate() {
            let d_state = DriveState { current: seed[v.current[i]], integral: seed[v.integral[i]] };
            let d_inputs = (seed[v.u_cmd[i]], seed[v.q_dot[i]]);
            let (d_di, d_dz, d_voltage) =
                self.drive.derivative_sensitivity(state, Self::inputs(values, v, i), &d_state, d_inputs);
            out[v.current_rate[i]] = d_di;
            out[v.integral_rate[i]] = d_dz;
            out[v.u[i]] = self.drive.params().torque_constant * d_state.current;
            out[v.current[i]] = d_state.current;
            out[v.voltage[i]] = d_voltage;
        }
        Ok(())
    }

    /// Per drive: the voltage margin, then the current-command margin (`Drive::limit_margins`).
    fn event_indicators(&self, values: &Values, v: &DrivesVars, _time: f64, z: &mut [f64]) -> Result<(), String> {
        for (i, s) in self.states.iter().enumerate() {
            (z[2 * i], z[2 * i + 1]) = self.drive.limit_margins(s, Self::inputs(values, v, i).0);
        }
        Ok(())
    }

    /// The current scales with the current limit (1 A where there is none); the integral with it over the loop's
    /// bandwidth.
    fn nominals(&self, x: &mut [f64]) {
        let p = self.drive.params();
        let current = if p.current_limit.is_finite() { p.current_limit } else { 1.0 };
        let omega_c = 2.0 * std::f64::consts::PI * p.bandwidth;
        let n = self.states.len();
        x[..n].fill(current);
        x[n..].fill(current / omega_c);
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        for (s, &saturated) in self.states.iter().zip(&self.saturated) {
            out.extend([s.current, s.integral, saturated as u8 as f64]);
        }
        out.push(self.started as u8 as f64);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let drives = self.states.len();
        let n = 3 * drives + 1;
        if state.len() != n {
            return Err(format!("the drives' state has {} numbers, expected {n}", state.len()));
        }
        for (i, chunk) in state[..3 * drives].chunks_exact(3).enumerate() {
            self.states[i] = DriveState { current: chunk[0], integral: chunk[1] };
            self.saturated[i] = chunk[2] != 0.0;
        }
        self.started = state[n - 1] != 0.0;
        Ok(())
    }
}
