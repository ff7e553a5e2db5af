//! The crate's own co-simulation integrator over a model's model-exchange equations: a model written once as
//! a continuous model ([`Model::derivatives`], [`Model::event_indicators`], [`Model::event`]) steps in
//! co-simulation with [`rk4`] from its [`Model::do_step`]. State events are located by bisection; time events
//! are not handled (a model with time events steps itself).

use crate::{Model, StepError, Values};

/// More events than this inside one internal step is taken as chattering: the step is discarded.
const MAX_EVENTS_PER_STEP: usize = 100;

/// Advances `model` from `time` to `time + h` with classical Runge-Kutta in equal steps of at most
/// `max_step`, its `N` continuous states and `Z` event indicators on the stack (nothing is allocated). Where an
/// indicator changes sign inside a step, the crossing is located to about 1e-12 s by bisection, the model
/// steps to just past it, [`Model::event`] runs there, and integration goes on from the event.
pub fn rk4<M: Model, const N: usize, const Z: usize>(
    model: &mut M,
    values: &Values,
    vars: &M::Vars,
    time: f64,
    h: f64,
    max_step: f64,
) -> Result<(), StepError> {
    let steps = (h / max_step).ceil().max(1.0) as usize;
    let dt = h / steps as f64;
    let mut x = [0.0; N];
    model.continuous_states(&mut x);
    let mut z = [0.0; Z];
    indicators(model, values, vars, time, &mut z)?;
    let mut t = time;
    for _ in 0..steps {
        let mut left = dt;
        let mut events = 0;
        loop {
            let end = rk4_once(model, values, vars, t, &x, left)?;
            let mut z_end = [0.0; Z];
            indicators(model, values, vars, t + left, &mut z_end)?;
            if !crossed(&z, &z_end) {
                (x, z, t) = (end, z_end, t + left);
                break;
            }
            events += 1;
            if events > MAX_EVENTS_PER_STEP {
                return Err(StepError::Discard(format!(
                    "more than {MAX_EVENTS_PER_STEP} events within one step of {dt} s after t = {t}"
                )));
            }
            let after = locate(model, values, vars, t, &x, &z, left)?;
            t += after;
            left -= after;
            let update = model.event(values, vars, t).map_err(StepError::Error)?;
            if update.terminate {
                // The model is at the event (locate left it there, and the event updated it).
                return Err(StepError::Terminate(t));
            }
            model.continuous_states(&mut x);
            indicators(model, values, vars, t, &mut z)?;
            if !(left > 0.0) {
                break;
            }
        }
    }
    model.set_continuous_states(&x);
    Ok(())
}

/// The length of the shortest step from (`t`, `x`) after which an indicator has changed sign (to about 1e-12 s);
/// the model is left in the state at its end.
fn locate<M: Model, const N: usize, const Z: usize>(
    model: &mut M,
    values: &Values,
    vars: &M::Vars,
    t: f64,
    x: &[f64; N],
    z: &[f64; Z],
    step: f64,
) -> Result<f64, StepError> {
    let (mut before, mut after) = (0.0, step);
    let resolution = 1e-12 * (t + step).abs().max(1.0);
    while after - before > resolution {
        let mid = 0.5 * (before + after);
        rk4_once(model, values, vars, t, x, mid)?;
        let mut z_mid = [0.0; Z];
        indicators(model, values, vars, t + mid, &mut z_mid)?;
        if crossed(z, &z_mid) {
            after = mid;
        } else {
            before = mid;
        }
    }
    rk4_once(model, values, vars, t, x, after)?;
    Ok(after)
}

/// One classical Runge-Kutta step of length `dt` from (`t`, `x`); the model is left in the end state.
fn rk4_once<M: Model, const N: usize>(
    model: &mut M,
    values: &Values,
    vars: &M::Vars,
    t: f64,
    x: &[f64; N],
    dt: f64,
) -> Result<[f64; N], StepError> {
    let mut f = |at: &[f64; N], time: f64| -> Result<[f64; N], StepError> {
        model.set_continuous_states(at);
        let mut dx = [0.0; N];
        model.derivatives(values, vars, time, &mut dx).map_err(StepError::Discard)?;
        Ok(dx)
    };
    let stage = |k: &[f64; N], a: f64| std::array::from_fn(|i| x[i] + a * k[i]);
    let k1 = f(x, t)?;
    let k2 = f(&stage(&k1, 0.5 * dt), t + 0.5 * dt)?;
    let k3 = f(&stage(&k2, 0.5 * dt), t + 0.5 * dt)?;
    let k4 = f(&stage(&k3, dt), t + dt)?;
    let end: [f64; N] = std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    if !end.iter().all(|v| v.is_finite()) {
        return Err(StepError::Discard(format!("the state is not finite at t = {}", t + dt)));
    }
    model.set_continuous_states(&end);
    Ok(end)
}

fn indicators<M: Model, const Z: usize>(
    model: &M,
    values: &Values,
    vars: &M::Vars,
    t: f64,
    z: &mut [f64; Z],
) -> Result<(), StepError> {
    if Z == 0 {
        return Ok(());
    }
    model.event_indicators(values, vars, t, z).map_err(StepError::Discard)
}

/// Whether any indicator is on another side of zero (zero counts as negative, as a crossing from above lands there).
fn crossed<const Z: usize>(before: &[f64; Z], after: &[f64; Z]) -> bool {
    before.iter().zip(after).any(|(a, b)| (*a > 0.0) != (*b > 0.0))
}
