//! Fixed-step RK4 and adaptive Dormand-Prince 5(4), both allocation-free per step and both landing exactly
//! on the requested end time. A non-finite state is an error, never a silent NaN.

use crate::error::ModelError;

/// A state vector made of fixed-size parts; the integrators only need these two operations.
pub trait OdeState: Copy {
    /// self += a * d
    fn axpy(&mut self, a: f64, d: &Self);
    /// The parts as slices, in a fixed order: their concatenation is the state vector. Error norms run over
    /// these slice by slice (a chain of per-number iterators compiles to a branch per number).
    fn parts(&self) -> impl Iterator<Item = &[f64]> + '_;

    /// Every scalar component, in the order of [`OdeState::parts`].
    fn components(&self) -> impl Iterator<Item = f64> + '_ {
        self.parts().flat_map(|p| p.iter().copied())
    }

    fn is_finite(&self) -> bool {
        self.parts().all(|p| p.iter().all(|x| x.is_finite()))
    }
}

/// dy/dt = f(t, y), with the inputs of the system held constant during one call of [`advance`].
pub trait OdeSystem {
    type State: OdeState;
    fn derivative(&self, t: f64, y: &Self::State) -> Result<Self::State, ModelError>;
}

/// Which integrator to use and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solver {
    /// Classical Runge-Kutta with steps no longer than `step`; the interval is divided into equal steps.
    Rk4 { step: f64 },
    /// Dormand-Prince 5(4) with per-component error control |err_i| <= atol + rtol |y_i|, steps at most `max_step`
    /// (which may be infinite).
    DormandPrince { rtol: f64, atol: f64, max_step: f64 },
}

impl Solver {
    pub fn validate(&self) -> Result<(), ModelError> {
        use crate::error::require_positive;
        match *self {
            Solver::Rk4 { step } => require_positive("solver step", step).map(|_| ()),
            Solver::DormandPrince { rtol, atol, max_step } => {
                require_positive("rtol", rtol)?;
                require_positive("atol", atol)?;
                // Infinite means no limit beyond the interval itself (each call ends on its t_end anyway).
                if !(max_step > 0.0) {
                    return Err(ModelError::InvalidParameter {
                        name: "maximum solver step",
                        value: max_step,
                        requirement: "> 0 (or infinite: no limit)",
                    });
                }
                Ok(())
            }
        }
    }
}

/// What the adaptive solver carries from one call to the next (its step size), plus counters.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolverMemory {
    pub next_step: f64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
}

fn non_finite(time: f64) -> ModelError {
    ModelError::NonFinite { what: "the integrated state".into(), time }
}

/// Integrates `y` from `t` to exactly `t_end` (inputs held).
pub fn advance<S: OdeSystem>(
    system: &S,
    solver: &Solver,
    memory: &mut SolverMemory,
    t: f64,
    y: &mut S::State,
    t_end: f64,
) -> Result<(), ModelError> {
    if !(t_end > t) {
        return Ok(());
    }
    match *solver {
        Solver::Rk4 { step } => rk4(system, step, memory, t, y, t_end),
        Solver::DormandPrince { rtol, atol, max_step } => {
            dormand_prince(system, rtol, atol, max_step, memory, t, y, t_end)
        }
    }
}

fn rk4<S: OdeSystem>(
    system: &S,
    max_step: f64,
    memory: &mut SolverMemory,
    t0: f64,
    y: &mut S::State,
    t_end: f64,
) -> Result<(), ModelError> {
    let span = t_end - t0;
    // Equal steps, so the last one ends on t_end without a sliver step (1e-9 absorbs round-off in span / max_step).
    let n = ((span / max_step) - 1e-9).ceil().max(1.0) as u64;
    let h = span / n as f64;
    for k in 0..n {
        let t = t0 + k as f64 * h;
        let k1 = system.derivative(t, y)?;
        let k2 = system.derivative(t + 0.5 * h, &stage(y, h, &[(0.5, &k1)]))?;
        let k3 = system.derivative(t + 0.5 * h, &stage(y, h, &[(0.5, &k2)]))?;
        let k4 = system.derivative(t + h, &stage(y, h, &[(1.0, &k3)]))?;
        *y = stage(y, h, &[(1.0 / 6.0, &k1), (1.0 / 3.0, &k2), (1.0 / 3.0, &k3), (1.0 / 6.0, &k4)]);
        if !y.is_finite() {
            return Err(non_finite(t + h));
        }
        memory.accepted_steps += 1;
    }
    Ok(())
}

// Dormand & Prince (1980) coefficients, as in Hairer, Norsett & Wanner, "Solving ODEs I", table 5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: fifth-order weights minus the embedded fourth-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// y + h sum_j a_j k_j: one Runge-Kutta stage.
fn stage<T: OdeState>(y: &T, h: f64, terms: &[(f64, &T)]) -> T {
    let mut s = *y;
    for (a, k) in terms {
        s.axpy(h * a, k);
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn dormand_prince<S: OdeSystem>(
    system: &S,
    rtol: f64,
    atol: f64,
    max_step: f64,
    memory: &mut SolverMemory,
    t0: f64,
    y: &mut S::State,
    t_end: f64,
) -> Result<(), ModelError> {
    let mut t = t0;
    let mut h = if memory.next_step > 0.0 { memory.next_step } else { (0.01 * (t_end - t0)).min(max_step) };
    // Inputs may have changed since the last call, so the FSAL stage is recomputed once per call.
    let mut k1 = system.derivative(t, y)?;
    loop {
        let remaining = t_end - t;
        // Stretch a step by up to 1 % rather than leave a sliver before t_end.
        let last = h >= remaining * 0.99;
        let h_try = if last { remaining } else { h.min(max_step) };
        let k2 = system.derivative(t + C2 * h_try, &stage(y, h_try, &[(A21, &k1)]))?;
        let k3 = system.derivative(t + C3 * h_try, &stage(y, h_try, &[(A31, &k1), (A32, &k2)]))?;
        let k4 = system.derivative(t + C4 * h_try, &stage(y, h_try, &[(A41, &k1), (A42, &k2), (A43, &k3)]))?;
        let k5 =
            system.derivative(t + C5 * h_try, &stage(y, h_try, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]))?;
        let k6 = system
            .derivative(t + h_try, &stage(y, h_try, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]))?;
        let y_new = stage(y, h_try, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        let t_new = if last { t_end } else { t + h_try };
        let k7 = if y_new.is_finite() { Some(system.derivative(t_new, &y_new)?) } else { None };

        let error = match &k7 {
            Some(k7) => {
                let mut err = k1;
                // err = h * sum E_i k_i, built in place from k1 to stay allocation-free.
                err.axpy(E1 - 1.0, &k1);
                err.axpy(E3, &k3);
                err.axpy(E4, &k4);
                err.axpy(E5, &k5);
                err.axpy(E6, &k6);
                err.axpy(E7, k7);
                let mut sum = 0.0;
                let mut count = 0usize;
                for ((e, a), b) in err.parts().zip(y.parts()).zip(y_new.parts()) {
                    for ((e, a), b) in e.iter().zip(a).zip(b) {
                        let scale = atol + rtol * a.abs().max(b.abs());
                        let r = h_try * e / scale;
                        sum += r * r;
                    }
                    count += e.len();
                }
                (sum / count.max(1) as f64).sqrt()
            }
            None => f64::INFINITY,
        };

        if error.is_finite() && error <= 1.0 {
            *y = y_new;
            t = t_new;
            memory.accepted_steps += 1;
            let factor = if error == 0.0 { 5.0 } else { (0.9 * error.powf(-0.2)).clamp(0.2, 5.0) };
            // Remember the step the controller wants, not the shortened last one.
            let proposed = (h_try * factor).min(max_step);
            if !last {
                h = proposed;
                memory.next_step = h;
            } else {
                memory.next_step = proposed.max(h.min(max_step));
            }
            if last {
                return Ok(());
            }
            k1 = k7.expect("accepted steps have a finite derivative");
        } else {
            memory.rejected_steps += 1;
            let factor = if error.is_finite() { (0.9 * error.powf(-0.2)).clamp(0.2, 1.0) } else { 0.2 };
            h = h_try * factor;
            if h < 1e-14 * t.abs().max(1.0) {
                if !y_new.is_finite() {
                    return Err(non_finite(t));
                }
                return Err(ModelError::StepSizeUnderflow { time: t, step: h });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy)]
    struct Scalar(f64);
    impl OdeState for Scalar {
        fn axpy(&mut self, a: f64, d: &Self) {
            self.0 += a * d.0;
        }
        fn parts(&self) -> impl Iterator<Item = &[f64]> + '_ {
            std::iter::once(std::slice::from_ref(&self.0))
        }
    }
    struct Decay;
    impl OdeSystem for Decay {
        type State = Scalar;
        fn derivative(&self, _t: f64, y: &Scalar) -> Result<Scalar, ModelError> {
            Ok(Scalar(-y.0))
        }
    }
    struct Blowup;
    impl OdeSystem for Blowup {
        type State = Scalar;
        fn derivative(&self, _t: f64, y: &Scalar) -> Result<Scalar, ModelError> {
            Ok(Scalar(y.0 * y.0 * 1e300))
        }
    }

    #[test]
    fn rk4_is_fourth_order_and_lands_on_end() {
        let mut errors = vec![];
        for step in [0.1, 0.05] {
            let mut y = Scalar(1.0);
            advance(&Decay, &Solver::Rk4 { step }, &mut SolverMemory::default(), 0.0, &mut y, 1.0).unwrap();
            errors.push((y.0 - (-1.0f64).exp()).abs());
        }
        let order = (errors[0] / errors[1]).log2();
        assert!((order - 4.0).abs() < 0.2, "observed order {order}");
    }

    #[test]
    fn dormand_prince_meets_tolerance_across_many_calls() {
        let mut y = Scalar(1.0);
        let mut mem = SolverMemory::default();
        let solver = Solver::DormandPrince { rtol: 1e-10, atol: 1e-12, max_step: 1.0 };
        let mut t = 0.0;
        for k in 1..=1000 {
            let t_end = k as f64 * 0.003;
            advance(&Decay, &solver, &mut mem, t, &mut y, t_end).unwrap();
            t = t_end;
        }
        assert!((y.0 - (-3.0f64).exp()).abs() < 1e-9, "{}", y.0);
    }

    #[test]
    fn non_finite_state_is_an_error() {
        for solver in [Solver::Rk4 { step: 0.1 }, Solver::DormandPrince { rtol: 1e-6, atol: 1e-9, max_step: 1.0 }] {
            let mut y = Scalar(1e10);
            let r = advance(&Blowup, &solver, &mut SolverMemory::default(), 0.0, &mut y, 1.0);
            assert!(r.is_err(), "{solver:?} returned {:?}", y.0);
        }
    }
}
