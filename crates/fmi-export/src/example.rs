//! A complete model, and the template for a new one: a mass on a spring with a damper, driven by a force,
//!
//!   m x'' = F - k x - c x',
//!
//! written once as a continuous model (its states x and v, their derivatives, no events). Model exchange hands
//! the derivatives to the importer's solver; co-simulation integrates them with the crate's classical
//! Runge-Kutta ([`crate::integrate::rk4`]) at steps of at most 1 ms inside each communication step. It is
//! exported by `examples/mass_spring.rs` and tested as an FMU (fmpy validates and simulates it both ways).

use crate::{integrate, EventUpdate, Model, ModelInfo, StepError, TableBuilder, Value, Values};

/// Value references of the mass-spring's variables, as [`Model::declare`] returns them.
#[derive(Debug, Clone)]
pub struct MassSpringVars {
    force: usize,
    position: usize,
    velocity: usize,
    mass: usize,
    stiffness: usize,
    damping: usize,
    position0: usize,
    velocity0: usize,
}

/// The model's state and its fixed parameters.
#[derive(Debug, Clone)]
pub struct MassSpring {
    mass: f64,
    stiffness: f64,
    damping: f64,
    position: f64,
    velocity: f64,
}

/// The examples' version and the tool that made them: this crate.
const VERSION: &str = env!("CARGO_PKG_VERSION");
const GENERATION_TOOL: &str = concat!("fmi-export ", env!("CARGO_PKG_VERSION"));

/// The largest internal step (s).
const MAX_STEP: f64 = 1e-3;

impl Model for MassSpring {
    type Vars = MassSpringVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "MassSpring",
        model_identifier: "MassSpring",
        description: "A damped mass on a spring driven by a force: m x'' = F - k x - c x'",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 1e-2,
    };

    fn declare(t: &mut TableBuilder) -> MassSpringVars {
        let force = t.input("F", 0.0, Some("N"), "force on the mass");
        // x and v are states: they depend on no input directly.
        let position = t.output("x", Some("m"), "position of the mass", &[]);
        let velocity = t.output("v", Some("m/s"), "velocity of the mass", &[]);
        let mass = t.parameter("m", 1.0, Some("kg"), "mass");
        let stiffness = t.parameter("k", 4.0, Some("N/m"), "spring stiffness");
        let damping = t.parameter("c", 0.5, Some("N.s/m"), "viscous damping");
        let position0 = t.parameter("x0", 1.0, Some("m"), "initial position");
        let velocity0 = t.parameter("v0", 0.0, Some("m/s"), "initial velocity");
        // The continuous states x and v, in this order, and what each derivative reads directly.
        t.state_derivative(position, Some("m/s"), "dx/dt = v", &[velocity]);
        t.state_derivative(velocity, Some("m/s2"), "dv/dt = (F - k x - c v) / m", &[force, position, velocity]);
        MassSpringVars { force, position, velocity, mass, stiffness, damping, position0, velocity0 }
    }

    fn build(values: &Values, v: &MassSpringVars) -> Result<Self, String> {
        let (mass, stiffness, damping) = (values.real(v.mass), values.real(v.stiffness), values.real(v.damping));
        if !(mass > 0.0 && mass.is_finite()) {
            return Err(format!("parameter m must be finite and > 0, got {mass}"));
        }
        for (name, value) in [("k", stiffness), ("c", damping)] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(format!("parameter {name} must be finite and >= 0, got {value}"));
            }
        }
        let (position, velocity) = (values.real(v.position0), values.real(v.velocity0));
        if !(position.is_finite() && velocity.is_finite()) {
            return Err(format!("the initial state (x0, v0) = ({position}, {velocity}) is not finite"));
        }
        Ok(MassSpring { mass, stiffness, damping, position, velocity })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &MassSpringVars, _time: f64) -> Result<(), String> {
        values.set_real(v.position, self.position);
        values.set_real(v.velocity, self.velocity);
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &MassSpringVars, time: f64, h: f64) -> Result<(), StepError> {
        let force = values.real(v.force);
        if !force.is_finite() {
            return Err(StepError::Error(format!("the input F = {force} is not finite")));
        }
        integrate::rk4::<Self, 2, 0>(self, values, v, time, h, MAX_STEP)
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&[self.position, self.velocity]);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        (self.position, self.velocity) = (x[0], x[1]);
    }

    fn derivatives(&self, values: &Values, v: &MassSpringVars, _time: f64, dx: &mut [f64]) -> Result<(), String> {
        let force = values.real(v.force);
        let acceleration = (force - self.stiffness * self.position - self.damping * self.velocity) / self.mass;
        dx.copy_from_slice(&[self.velocity, acceleration]);
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend([self.position, self.velocity]);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        match state {
            [x, v] => {
                (self.position, self.velocity) = (*x, *v);
                Ok(())
            }
            _ => Err(format!("the mass-spring state has {} numbers, expected 2", state.len())),
        }
    }
}

/// The smallest useful model: `y = u`, with direct feedthrough and no state. Two of them connected both ways
/// measure what a master costs per step when the FMUs cost nothing (`examples/passthrough.rs` exports it).
#[derive(Debug, Clone)]
pub struct Passthrough;

/// Value references of [`Passthrough`]'s input and output.
#[derive(Debug, Clone)]
pub struct PassthroughVars {
    input: usize,
    output: usize,
}

impl Model for Passthrough {
    type Vars = PassthroughVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "Passthrough",
        model_identifier: "Passthrough",
        description: "y = u: a model that costs nothing, for measuring masters",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 1e-3,
    };

    fn declare(t: &mut TableBuilder) -> PassthroughVars {
        let input = t.input("u", 0.0, None, "input");
        let output = t.output("y", None, "the input, unchanged", &[input]);
        PassthroughVars { input, output }
    }

    fn build(_: &Values, _: &PassthroughVars) -> Result<Self, String> {
        Ok(Passthrough)
    }

    fn update_outputs(&mut self, values: &mut Values, v: &PassthroughVars, _time: f64) -> Result<(), String> {
        values.set_real(v.output, values.real(v.input));
        Ok(())
    }

    fn do_step(&mut self, _: &Values, _: &PassthroughVars, _: f64, _: f64) -> Result<(), StepError> {
        Ok(())
    }

    fn save_state(&self, _: &mut Vec<f64>) {}

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        stateless("the passthrough", state)
    }
}

/// A ball dropped from `h0` onto the floor, bouncing with restitution `e`: the template for a model with events.
/// One event indicator (the height); at the event the velocity reverses and shrinks. Between bounces the motion is
/// exact parabolas, so an importer's results can be checked against the closed form (the first bounce at
/// sqrt(2 h0 / g), each next one 2 e v / g later). A bounce slower than [`BouncingBall::V_MIN`] leaves the ball at
/// rest on the floor, as the Reference FMUs' ball comes to rest: without it the bounces come ever closer (a Zeno
/// point) until a solver misses one and the ball falls through the floor. Co-simulation steps it with
/// [`integrate::rk4`], which locates each bounce. `examples/bouncing_ball.rs` exports it.
#[derive(Debug, Clone)]
pub struct BouncingBall {
    gravity: f64,
    restitution: f64,
    height: f64,
    velocity: f64,
    /// On the floor for good (a discrete state: the height and the velocity stay 0).
    resting: bool,
}

impl BouncingBall {
    /// The slowest bounce, m/s: a ball that would leave the floor slower rests there.
    pub const V_MIN: f64 = 0.1;
}

/// Value references of [`BouncingBall`]'s variables.
#[derive(Debug, Clone)]
pub struct BouncingBallVars {
    height: usize,
    velocity: usize,
    gravity: usize,
    restitution: usize,
    height0: usize,
}

impl Model for BouncingBall {
    type Vars = BouncingBallVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "BouncingBall",
        model_identifier: "BouncingBall",
        description: "A ball bouncing on the floor: h'' = -g, and v := -e v where h reaches 0 falling; at rest once a bounce would be slower than 0.1 m/s",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 3.0,
        step_size: 1e-2,
    };

    fn declare(t: &mut TableBuilder) -> BouncingBallVars {
        let height = t.output("h", Some("m"), "height of the ball above the floor", &[]);
        let velocity = t.output("v", Some("m/s"), "velocity of the ball (up is positive)", &[]);
        let gravity = t.parameter("g", 9.81, Some("m/s2"), "gravity");
        let restitution = t.parameter("e", 0.7, None, "coefficient of restitution");
        t.range(restitution, Some(0.0), Some(1.0));
        let height0 = t.parameter("h0", 1.0, Some("m"), "height the ball is dropped from");
        t.state_derivative(height, Some("m/s"), "dh/dt = v", &[velocity]);
        t.state_derivative(velocity, Some("m/s2"), "dv/dt = -g", &[]);
        t.event_indicators(1);
        BouncingBallVars { height, velocity, gravity, restitution, height0 }
    }

    fn build(values: &Values, v: &BouncingBallVars) -> Result<Self, String> {
        let (gravity, height) = (values.real(v.gravity), values.real(v.height0));
        if !(gravity > 0.0 && gravity.is_finite()) {
            return Err(format!("parameter g must be finite and > 0, got {gravity}"));
        }
        if !(height > 0.0 && height.is_finite()) {
            return Err(format!("parameter h0 must be finite and > 0 (above the floor), got {height}"));
        }
        Ok(BouncingBall { gravity, restitution: values.real(v.restitution), height, velocity: 0.0, resting: false })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &BouncingBallVars, _time: f64) -> Result<(), String> {
        values.set_real(v.height, self.height);
        values.set_real(v.velocity, self.velocity);
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &BouncingBallVars, time: f64, h: f64) -> Result<(), StepError> {
        integrate::rk4::<Self, 2, 1>(self, values, v, time, h, MAX_STEP)
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend([self.height, self.velocity, self.resting as u8 as f64]);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        match state {
            [h, v, resting] => {
                (self.height, self.velocity, self.resting) = (*h, *v, *resting != 0.0);
                Ok(())
            }
            _ => Err(format!("the bouncing ball's state has {} numbers, expected 3", state.len())),
        }
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&[self.height, self.velocity]);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        (self.height, self.velocity) = (x[0], x[1]);
    }

    fn derivatives(&self, _: &Values, _: &BouncingBallVars, _: f64, dx: &mut [f64]) -> Result<(), String> {
        let falling = if self.resting { [0.0, 0.0] } else { [self.velocity, -self.gravity] };
        dx.copy_from_slice(&falling);
        Ok(())
    }

    /// The height; at rest a constant 1, which no crossing follows.
    fn event_indicators(&self, _: &Values, _: &BouncingBallVars, _: f64, z: &mut [f64]) -> Result<(), String> {
        z[0] = if self.resting { 1.0 } else { self.height };
        Ok(())
    }

    /// The bounce: where the ball is at or below the floor and falling, it leaves the floor upwards, or rests
    /// there if it would leave slower than [`BouncingBall::V_MIN`].
    fn event(&mut self, _: &Values, _: &BouncingBallVars, _: f64) -> Result<EventUpdate, String> {
        if !self.resting && self.height <= 0.0 && self.velocity < 0.0 {
            let up = -self.restitution * self.velocity;
            self.resting = up < Self::V_MIN;
            (self.height, self.velocity) = (0.0, if self.resting { 0.0 } else { up });
            return Ok(EventUpdate { states_changed: true, ..EventUpdate::default() });
        }
        Ok(EventUpdate::default())
    }
}

/// A counter that starts at 1 and steps up by one at every whole second, and asks the master to end the
/// simulation at `end` (9 s, where it reads 10), as the Reference FMUs' Stair does, plus its Integer input
/// `offset` (0 unless set): the template for a model without continuous states, with time events, a discrete
/// input (which model exchange takes in event mode), and that ends the simulation. Model exchange announces each
/// second as a time event and says terminateSimulation at `end`; co-simulation ends the step that reaches `end`
/// there ([`StepError::Terminate`]). `examples/stair.rs` exports it.
#[derive(Debug, Clone)]
pub struct Stair {
    counter: i32,
    end: f64,
}

impl Stair {
    /// The count at `time` with the input `offset` added.
    fn count_with(values: &Values, v: &StairVars, time: f64) -> i32 {
        Self::count_at(time).saturating_add(values.integer(v.offset))
    }
}

/// Value references of [`Stair`]'s variables.
#[derive(Debug, Clone)]
pub struct StairVars {
    counter: usize,
    end: usize,
    offset: usize,
}

/// A time within this of a whole second is that second (masters accumulate t += h in floating point).
const STAIR_EPSILON: f64 = 1e-9;

impl Stair {
    /// The count at `time`: 1 plus the whole seconds reached.
    fn count_at(time: f64) -> i32 {
        1 + (time + STAIR_EPSILON).floor() as i32
    }
}

impl Model for Stair {
    type Vars = StairVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "Stair",
        model_identifier: "Stair",
        description: "A counter that steps up every second and ends the simulation at `end`",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.2,
    };

    fn declare(t: &mut TableBuilder) -> StairVars {
        let counter = t.output_of("counter", Value::Integer(1), "1 plus the whole seconds since 0", &[]);
        let end = t.parameter("end", 9.0, Some("s"), "the time at which the model ends the simulation");
        let offset = t.input_of("offset", Value::Integer(0), "added to the count (taken at the next step or event)");
        StairVars { counter, end, offset }
    }

    fn build(values: &Values, v: &StairVars) -> Result<Self, String> {
        let end = values.real(v.end);
        if !(end > 0.0 && end < 1e9) {
            return Err(format!("parameter end must be in (0, 1e9) s, got {end}"));
        }
        Ok(Stair { counter: 1, end })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &StairVars, _time: f64) -> Result<(), String> {
        values.set_integer(v.counter, self.counter);
        Ok(())
    }

    fn do_step(&mut self, values: &Values, v: &StairVars, time: f64, h: f64) -> Result<(), StepError> {
        if time + h >= self.end - STAIR_EPSILON {
            self.counter = Self::count_with(values, v, self.end);
            return Err(StepError::Terminate(self.end));
        }
        self.counter = Self::count_with(values, v, time + h);
        Ok(())
    }

    fn event(&mut self, values: &Values, v: &StairVars, time: f64) -> Result<EventUpdate, String> {
        self.counter = Self::count_with(values, v, time);
        let next = (time + STAIR_EPSILON).floor() + 1.0;
        Ok(EventUpdate {
            next_event_time: Some(next.min(self.end)),
            terminate: time >= self.end - STAIR_EPSILON,
            ..EventUpdate::default()
        })
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.push(self.counter as f64);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        match state {
            [c] if c.fract() == 0.0 && c.abs() < i32::MAX as f64 => {
                self.counter = *c as i32;
                Ok(())
            }
            _ => Err(format!("the stair's state is one whole number, got {state:?}")),
        }
    }
}

/// Robertson's chemical kinetics (Hairer and Wanner, Solving Ordinary Differential Equations II, sec. IV.1),
/// the classic stiff test problem, as the Reference FMUs' Roberts is:
///
///   y1' = -k1 y1 + k3 y2 y3,  y2' = k1 y1 - k3 y2 y3 - k2 y2^2,  y3' = k2 y2^2,
///
/// with k1 = 0.04, k2 = 3e7, k3 = 1e4 and y(0) = (1, 0, 0): the fast mode's eigenvalue reaches -1e4 while the
/// solution changes over seconds, so an explicit solver must take steps below 3e-4 s throughout. The template for
/// a stiff model. Model exchange hands the derivatives to the importer's (stiff) solver; co-simulation steps
/// with backward Euler and Newton's method on the exact Jacobian at sub-steps of at most 1 ms (first order: an
/// example, not a reference solution). `examples/robertson.rs` exports it.
#[derive(Debug, Clone)]
pub struct Robertson {
    rates: [f64; 3],
    y: [f64; 3],
}

/// Value references of [`Robertson`]'s variables.
#[derive(Debug, Clone)]
pub struct RobertsonVars {
    y: [usize; 3],
    rates: [usize; 3],
}

impl Robertson {
    fn derivative(&self, y: &[f64; 3]) -> [f64; 3] {
        let [k1, k2, k3] = self.rates;
        let slow = k1 * y[0] - k3 * y[1] * y[2];
        let fast = k2 * y[1] * y[1];
        [-slow, slow - fast, fast]
    }

    /// One backward Euler step of `h`: y_new = y + h f(y_new), by Newton's method on I - h J.
    fn backward_euler(&mut self, h: f64) -> Result<(), String> {
        let [k1, k2, k3] = self.rates;
        let mut y = self.y;
        for _ in 0..20 {
            let f = self.derivative(&y);
            let residual: [f64; 3] = std::array::from_fn(|i| y[i] - self.y[i] - h * f[i]);
            let jacobian = [
                [-k1, k3 * y[2], k3 * y[1]],
                [k1, -k3 * y[2] - 2.0 * k2 * y[1], -k3 * y[1]],
                [0.0, 2.0 * k2 * y[1], 0.0],
            ];
            let matrix: [[f64; 3]; 3] =
                std::array::from_fn(|i| std::array::from_fn(|j| (i == j) as u8 as f64 - h * jacobian[i][j]));
            let delta = solve3(&matrix, &residual).ok_or("the backward Euler matrix is singular")?;
            for i in 0..3 {
                y[i] -= delta[i];
            }
            if delta.iter().zip(&y).all(|(d, v)| d.abs() <= 1e-12 * (1.0 + v.abs())) {
                self.y = y;
                return Ok(());
            }
        }
        Err(format!("Newton's method did not converge in a backward Euler step of {h} s"))
    }
}

/// x with m x = b by Cramer's rule, or None where m is singular.
fn solve3(m: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    Some(std::array::from_fn(|k| {
        let mut column = *m;
        for (row, value) in column.iter_mut().zip(b) {
            row[k] = *value;
        }
        det(&column) / d
    }))
}

impl Model for Robertson {
    type Vars = RobertsonVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "Robertson",
        model_identifier: "Robertson",
        description: "Robertson's stiff chemical kinetics: three species, rate constants 0.04, 3e7 and 1e4",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 40.0,
        step_size: 0.4,
    };

    fn declare(t: &mut TableBuilder) -> RobertsonVars {
        let y = ["y1", "y2", "y3"].map(|name| t.output(name, None, "concentration", &[]));
        let rates = [
            ("k1", 0.04, "rate of y1 -> y2"),
            ("k2", 3e7, "rate of 2 y2 -> y2 + y3"),
            ("k3", 1e4, "rate of y2 + y3 -> y1 + y3"),
        ]
        .map(|(name, value, description)| t.parameter(name, value, Some("1/s"), description));
        for (k, v) in y.iter().enumerate() {
            let description = ["dy1/dt", "dy2/dt", "dy3/dt"][k];
            t.state_derivative(*v, Some("1/s"), description, &y);
        }
        RobertsonVars { y, rates }
    }

    fn build(values: &Values, v: &RobertsonVars) -> Result<Self, String> {
        let rates = v.rates.map(|r| values.real(r));
        if let Some(k) = rates.iter().position(|r| !(*r >= 0.0 && r.is_finite())) {
            return Err(format!("parameter k{} must be finite and >= 0, got {}", k + 1, rates[k]));
        }
        Ok(Robertson { rates, y: [1.0, 0.0, 0.0] })
    }

    fn update_outputs(&mut self, values: &mut Values, v: &RobertsonVars, _time: f64) -> Result<(), String> {
        for (r, y) in v.y.iter().zip(self.y) {
            values.set_real(*r, y);
        }
        Ok(())
    }

    fn do_step(&mut self, _: &Values, _: &RobertsonVars, _time: f64, h: f64) -> Result<(), StepError> {
        let substeps = (h / MAX_STEP).ceil().max(1.0);
        for _ in 0..substeps as u64 {
            self.backward_euler(h / substeps).map_err(StepError::Error)?;
        }
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        out.extend(self.y);
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let y: [f64; 3] =
            state.try_into().map_err(|_| format!("Robertson's state has 3 numbers, got {}", state.len()))?;
        self.y = y;
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.y);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.y.copy_from_slice(x);
    }

    fn derivatives(&self, _: &Values, _: &RobertsonVars, _: f64, dx: &mut [f64]) -> Result<(), String> {
        dx.copy_from_slice(&self.derivative(&self.y));
        Ok(())
    }

    /// y2 stays below 4e-5: its absolute tolerance must be that much finer than the others'.
    fn nominals(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.0, 1e-4, 1.0]);
    }
}

/// FMI 3.0's 64-bit integers carried exactly: `u64_out = base + u64_in` (UInt64) and `i64_out = i64_in` (Int64),
/// as the Reference FMUs' Feedthrough carries them. `base` starts at 2^53 + 1, which no f64 holds, so an importer
/// that passes integers through floating point shows it at once. FMI 2.0 has no 64-bit integers: the model is an
/// FMI 3.0 FMU only (its FMI 2.0 description is refused, and so is fmi2Instantiate). A sum beyond UInt64's
/// largest is an error naming both terms, not a wrapped value. `examples/wide_integers.rs` exports it.
#[derive(Debug, Clone)]
pub struct WideIntegers;

/// Value references of [`WideIntegers`]'s variables.
#[derive(Debug, Clone)]
pub struct WideIntegersVars {
    base: usize,
    u64_in: usize,
    u64_out: usize,
    i64_in: usize,
    i64_out: usize,
}

impl WideIntegers {
    /// `base` at the start: 2^53 + 1.
    pub const BASE: u64 = (1 << 53) + 1;
}

impl Model for WideIntegers {
    type Vars = WideIntegersVars;
    const INFO: ModelInfo = ModelInfo {
        model_name: "WideIntegers",
        model_identifier: "WideIntegers",
        description: "64-bit integers through unchanged: u64_out = base + u64_in, i64_out = i64_in (FMI 3.0 only)",
        version: VERSION,
        generation_tool: GENERATION_TOOL,
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
    };

    fn declare(t: &mut TableBuilder) -> WideIntegersVars {
        let base = t.parameter_of("base", Value::UInt64(Self::BASE), "added to u64_in (2^53 + 1: no f64 holds it)");
        let u64_in = t.input_of("u64_in", Value::UInt64(0), "a UInt64 input");
        let u64_out = t.output_of("u64_out", Value::UInt64(0), "base + u64_in", &[u64_in]);
        let i64_in = t.input_of("i64_in", Value::Int64(0), "an Int64 input");
        let i64_out = t.output_of("i64_out", Value::Int64(0), "i64_in, unchanged", &[i64_in]);
        WideIntegersVars { base, u64_in, u64_out, i64_in, i64_out }
    }

    fn build(_: &Values, _: &WideIntegersVars) -> Result<Self, String> {
        Ok(WideIntegers)
    }

    fn update_outputs(&mut self, values: &mut Values, v: &WideIntegersVars, _time: f64) -> Result<(), String> {
        let (base, input) = (values.uint64(v.base), values.uint64(v.u64_in));
        let sum = base
            .checked_add(input)
            .ok_or_else(|| format!("u64_out = base + u64_in = {base} + {input} exceeds UInt64's {}", u64::MAX))?;
        values.set_uint64(v.u64_out, sum);
        values.set_int64(v.i64_out, values.int64(v.i64_in));
        Ok(())
    }

    fn do_step(&mut self, _: &Values, _: &WideIntegersVars, _: f64, _: f64) -> Result<(), StepError> {
        Ok(())
    }

    fn save_state(&self, _: &mut Vec<f64>) {}

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        stateless("the wide-integer model", state)
    }
}

/// A model without internal state: its saved state is empty, and anything else is refused naming the model.
fn stateless(model: &str, state: &[f64]) -> Result<(), String> {
    if state.is_empty() {
        Ok(())
    } else {
        Err(format!("{model} has no state, got {} numbers", state.len()))
    }
}
