//! The stiff solver: backward differentiation formulas of orders 1 to 5 with variable step and order, in the
//! quasi-constant step form with modified divided differences (Shampine and Reichelt, "The MATLAB ODE Suite",
//! 1997; the form SciPy's `BDF` uses, here with the plain BDF coefficients, not the NDF ones). Each step solves
//! the implicit formula by a simplified Newton iteration on I - c J, J from forward differences of the model's
//! derivatives, kept while the iteration converges and recomputed once when it does not; the error estimate is
//! the next difference times the order's error constant; the order moves by at most one after order + 1 steps
//! of equal size. Between steps the difference table is the interpolating polynomial of the last points, which
//! [`Bdf::interpolate`] evaluates to locate events.
//!
//! The solver only sees the state vector and a right-hand side `f(t, x, dx)`; [`super::continuous`] runs it,
//! landing on communication points and time events and restarting it at order 1 after every event.

// The loops index rows and states of the difference table as the formulas do.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};

use super::error::Result;

const MAX_ORDER: usize = 5;
/// Rows of the difference table: orders 0..=MAX_ORDER and the two differences above the order.
const ROWS: usize = MAX_ORDER + 3;
const NEWTON_ITERATIONS: usize = 4;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// gamma_k = sum over j = 1..k of 1/j: alpha_k of the BDF of order k (c = h / gamma_k).
const GAMMA: [f64; MAX_ORDER + 2] =
    [0.0, 1.0, 1.5, 1.0 + 0.5 + 1.0 / 3.0, 1.0 + 0.5 + 1.0 / 3.0 + 0.25, 1.0 + 0.5 + 1.0 / 3.0 + 0.25 + 0.2, 2.45];

/// The local error constant of the BDF of order k: 1 / (k + 1).
fn error_constant(order: usize) -> f64 {
    1.0 / (order as f64 + 1.0)
}

/// The right-hand side the solver integrates: `dx = f(t, x)`.
pub type Derivatives<'a> = dyn Ode + 'a;

/// What the solver integrates, x' = f(t, x): its derivatives, and its Jacobian where the model gives it
/// exactly (from the FMU's directional derivatives; finite differences otherwise). A closure of
/// (t, x, dx) is an `Ode` without a Jacobian.
pub trait Ode {
    /// dx = f(t, x).
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()>;
    /// J = df/dx at (t, x), where [`Ode::derivatives`] was last called, into `j`; false where the model gives
    /// none (the solver then takes finite differences).
    fn jacobian(&mut self, _t: f64, _x: &[f64], _j: &mut DMatrix<f64>) -> Result<bool> {
        Ok(false)
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>> Ode for F {
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        self(t, x, dx)
    }
}

/// How one [`Bdf::step`] ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// The solution is at `t` (the step's end), after `rejected` tries that failed.
    Accepted { t: f64, rejected: u64 },
    /// The step fell below the time resolution at `at`.
    Stuck { at: f64, rejected: u64, reason: String },
}

/// The solver's memory between steps.
pub struct Bdf {
    n: usize,
    tolerance: f64,
    nominal: Vec<f64>,
    order: usize,
    /// The time the difference table is at, and the step it is scaled to.
    t: f64,
    h: f64,
    /// The step the error control asks for next (a communication point or an event may cut a step shorter).
    proposal: f64,
    equal_steps: usize,
    /// Row r, elements r n .. (r + 1) n: the r-th modified divided difference times h^r.
    differences: Vec<f64>,
    jacobian: DMatrix<f64>,
    /// Whether J is from this step's predicted point, and whether it must be computed before the next Newton
    /// iteration (after a restart: an event may have changed the dynamics).
    jacobian_current: bool,
    jacobian_needed: bool,
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    /// Work vectors: the predicted point, the iterate, the correction, a derivative, a second derivative.
    predicted: Vec<f64>,
    iterate: Vec<f64>,
    correction: Vec<f64>,
    psi: Vec<f64>,
    f: Vec<f64>,
    f2: Vec<f64>,
    pub jacobian_evaluations: u64,
    /// Of those, the Jacobians the model gave exactly ([`Ode::jacobian`]).
    pub exact_jacobians: u64,
}

impl Bdf {
    /// A solver for `nominal.len()` states with relative `tolerance`, the absolute one being `tolerance` times
    /// each state's nominal.
    pub fn new(tolerance: f64, nominal: Vec<f64>) -> Bdf {
        let n = nominal.len();
        Bdf {
            n,
            tolerance,
            nominal,
            order: 1,
            t: 0.0,
            h: 0.0,
            proposal: 0.0,
            equal_steps: 0,
            differences: vec![0.0; ROWS * n],
            jacobian: DMatrix::zeros(n, n),
            jacobian_current: false,
            jacobian_needed: true,
            lu: None,
            predicted: vec![0.0; n],
            iterate: vec![0.0; n],
            correction: vec![0.0; n],
            psi: vec![0.0; n],
            f: vec![0.0; n],
            f2: vec![0.0; n],
            jacobian_evaluations: 0,
            exact_jacobians: 0,
        }
    }

    fn row(&self, r: usize) -> &[f64] {
        &self.differences[r * self.n..(r + 1) * self.n]
    }

    /// The state at the table's time.
    pub fn state(&self) -> &[f64] {
        self.row(0)
    }

    /// The weight of state i's error: its absolute tolerance plus the relative one of `x_i`.
    fn scale(&self, i: usize, x: f64) -> f64 {
        self.tolerance * (self.nominal[i] + x.abs())
    }

    /// The root mean square of `v` in units of the tolerance at `x`.
    fn norm(&self, v: impl Fn(usize) -> f64, x: &[f64]) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        let sum: f64 = (0..self.n).map(|i| (v(i) / self.scale(i, x[i])).powi(2)).sum();
        (sum / self.n as f64).sqrt()
    }

    /// Starts at order 1 from (`t`, `x`) whose derivative is `dx` (after initialization or an event), with a
    /// first step chosen from the derivatives at and just after the start (SciPy's `select_initial_step`),
    /// at most `limit`.
    pub fn restart(&mut self, f: &mut Derivatives, t: f64, x: &[f64], dx: &[f64], limit: f64) -> Result<()> {
        let d0 = self.norm(|i| x[i], x);
        let d1 = self.norm(|i| dx[i], x);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(limit);
        for i in 0..self.n {
            self.iterate[i] = x[i] + h0 * dx[i];
        }
        f.derivatives(t + h0, &self.iterate, &mut self.f2)?;
        let d2 = self.norm(|i| self.f2[i] - dx[i], x) / h0;
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).sqrt() };
        let h = (100.0 * h0).min(h1).min(limit);
        self.t = t;
        self.h = h;
        self.proposal = h;
        self.order = 1;
        self.equal_steps = 0;
        self.differences.fill(0.0);
        let n = self.n;
        self.differences[..n].copy_from_slice(x);
        for i in 0..n {
            self.differences[n + i] = h * dx[i];
        }
        self.lu = None;
        self.jacobian_current = false;
        self.jacobian_needed = true;
        Ok(())
    }

    /// Rescales the table from step `h` to `h * factor` (the same interpolating polynomial on the new spacing).
    fn rescale(&mut self, factor: f64) {
        let order = self.order;
        let r = spacing_change(order, factor);
        let u = spacing_change(order, 1.0);
        // RU = R U; the new rows are (RU)^T times the old ones.
        let mut ru = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
        for (i, row) in ru.iter_mut().enumerate().take(order + 1) {
            for (j, v) in row.iter_mut().enumerate().take(order + 1) {
                *v = (0..=order).map(|k| r[i][k] * u[k][j]).sum();
            }
        }
        let n = self.n;
        let old: Vec<f64> = self.differences[..(order + 1) * n].to_vec();
        for j in 0..=order {
            for e in 0..n {
                self.differences[j * n + e] = (0..=order).map(|i| ru[i][j] * old[i * n + e]).sum();
            }
        }
        self.h *= factor;
        self.equal_steps = 0;
        self.lu = None;
    }

    /// One accepted step from the table's time towards `bound` (never past it), retried with smaller steps
    /// until the Newton iteration converges and the error is within the tolerance.
    pub fn step(&mut self, f: &mut Derivatives, bound: f64) -> Result<Step> {
        if self.n == 0 {
            // No state to solve for (a model of time events or indicators of time alone): straight to the bound.
            self.t = bound;
            return Ok(Step::Accepted { t: bound, rejected: 0 });
        }
        let t = self.t;
        let resolution = 1e-12 * t.abs().max(1.0);
        let mut rejected = 0;
        loop {
            super::interrupt::check()?;
            let remaining = bound - t;
            // Land on the bound in one or two even steps rather than with a sliver.
            let h = if remaining <= self.proposal * (1.0 + 1e-9) {
                remaining
            } else if remaining < 2.0 * self.proposal {
                0.5 * remaining
            } else {
                self.proposal
            };
            if !(h > resolution) {
                let reason = format!(
                    "the BDF solver's step fell below {resolution:.1e} s at t = {t} ({rejected} tries rejected, order {})",
                    self.order
                );
                return Ok(Step::Stuck { at: t, rejected, reason });
            }
            if (h / self.h - 1.0).abs() > 1e-12 {
                self.rescale(h / self.h);
            }
            let t_new = if h == remaining { bound } else { t + h };
            let order = self.order;
            let n = self.n;
            for e in 0..n {
                self.predicted[e] = (0..=order).map(|r| self.differences[r * n + e]).sum();
                self.psi[e] = (1..=order).map(|r| self.differences[r * n + e] * GAMMA[r]).sum::<f64>() / GAMMA[order];
            }
            let c = h / GAMMA[order];
            if std::mem::take(&mut self.jacobian_needed) {
                self.update_jacobian(f, t_new)?;
            }
            let mut outcome = self.newton(f, t_new, c)?;
            if outcome.is_none() && !self.jacobian_current {
                self.update_jacobian(f, t_new)?;
                outcome = self.newton(f, t_new, c)?;
            }
            let Some(iterations) = outcome else {
                rejected += 1;
                self.proposal = 0.5 * h;
                continue;
            };
            let safety = 0.9 * (2 * NEWTON_ITERATIONS + 1) as f64 / (2 * NEWTON_ITERATIONS + iterations) as f64;
            let error = self.norm(|i| error_constant(order) * self.correction[i], &self.iterate);
            if error > 1.0 {
                rejected += 1;
                self.proposal = h * (safety * error.powf(-1.0 / (order as f64 + 1.0))).max(MIN_FACTOR);
                continue;
            }
            self.accept(t_new, safety, error);
            return Ok(Step::Accepted { t: t_new, rejected });
        }
    }

    /// The simplified Newton iteration of the implicit formula at `t_new` from the predicted point; `None` where
    /// it diverges or converges too slowly, else the iterations it took (`iterate`, `correction` hold the result).
    fn newton(&mut self, f: &mut Derivatives, t_new: f64, c: f64) -> Result<Option<usize>> {
        if self.lu.is_none() {
            let matrix = DMatrix::identity(self.n, self.n) - &self.jacobian * c;
            self.lu = Some(matrix.lu());
        }
        let tolerance = (10.0 * f64::EPSILON / self.tolerance).max(0.03f64.min(self.tolerance.sqrt()));
        self.iterate.copy_from_slice(&self.predicted);
        self.correction.fill(0.0);
        let mut previous: Option<f64> = None;
        for k in 0..NEWTON_ITERATIONS {
            f.derivatives(t_new, &self.iterate, &mut self.f)?;
            if !self.f.iter().all(|v| v.is_finite()) {
                return Ok(None);
            }
            let rhs = DVector::from_fn(self.n, |i, _| c * self.f[i] - self.psi[i] - self.correction[i]);
            let Some(dy) = self.lu.as_ref().and_then(|lu| lu.solve(&rhs)) else {
                return Ok(None);
            };
            let dy_norm = self.norm(|i| dy[i], &self.iterate);
            let rate = previous.map(|p| dy_norm / p);
            if let Some(rate) = rate {
                if rate >= 1.0 || rate.powi((NEWTON_ITERATIONS - k) as i32) / (1.0 - rate) * dy_norm > tolerance {
                    return Ok(None);
                }
            }
            for i in 0..self.n {
                self.iterate[i] += dy[i];
                self.correction[i] += dy[i];
            }
            if dy_norm == 0.0 || rate.is_some_and(|rate| rate / (1.0 - rate) * dy_norm < tolerance) {
                return Ok(Some(k + 1));
            }
            previous = Some(dy_norm);
        }
        Ok(None)
    }

    /// J = df/dx at (`t`, predicted): the model's own where it gives it, else by forward differences, one
    /// evaluation per state.
    fn update_jacobian(&mut self, f: &mut Derivatives, t: f64) -> Result<()> {
        f.derivatives(t, &self.predicted, &mut self.f)?;
        self.jacobian_evaluations += 1;
        self.jacobian_current = true;
        self.lu = None;
        if f.jacobian(t, &self.predicted, &mut self.jacobian)? {
            self.exact_jacobians += 1;
            return Ok(());
        }
        self.iterate.copy_from_slice(&self.predicted);
        for j in 0..self.n {
            let x = self.predicted[j];
            let stepped = x + f64::EPSILON.sqrt() * x.abs().max(self.nominal[j]);
            let delta = stepped - x;
            self.iterate[j] = stepped;
            f.derivatives(t, &self.iterate, &mut self.f2)?;
            self.iterate[j] = x;
            for i in 0..self.n {
                self.jacobian[(i, j)] = (self.f2[i] - self.f[i]) / delta;
            }
        }
        Ok(())
    }

    /// Takes the converged step into the table, then chooses the next order and step after order + 1 equal ones.
    fn accept(&mut self, t_new: f64, safety: f64, error: f64) {
        let (n, order) = (self.n, self.order);
        self.t = t_new;
        self.jacobian_current = false;
        self.equal_steps += 1;
        for e in 0..n {
            let d = self.correction[e];
            self.differences[(order + 2) * n + e] = d - self.differences[(order + 1) * n + e];
            self.differences[(order + 1) * n + e] = d;
        }
        for r in (0..=order).rev() {
            for e in 0..n {
                self.differences[r * n + e] += self.differences[(r + 1) * n + e];
            }
        }
        if self.equal_steps < order + 1 {
            self.proposal = self.h;
            return;
        }
        let x: Vec<f64> = self.row(0).to_vec();
        let lower = if order > 1 {
            self.norm(|i| error_constant(order - 1) * self.differences[order * n + i], &x)
        } else {
            f64::INFINITY
        };
        let higher = if order < MAX_ORDER {
            self.norm(|i| error_constant(order + 1) * self.differences[(order + 2) * n + i], &x)
        } else {
            f64::INFINITY
        };
        let factors = [(lower, order), (error, order + 1), (higher, order + 2)].map(|(norm, p)| {
            if norm == 0.0 {
                f64::INFINITY
            } else {
                norm.powf(-1.0 / p as f64)
            }
        });
        let best = (0..3).fold(1, |b, k| if factors[k] > factors[b] { k } else { b });
        self.order = order + best - 1;
        self.proposal = self.h * (safety * factors[best]).min(MAX_FACTOR);
        self.equal_steps = 0;
    }

    /// The solution at `t` between the last two steps' ends (the table's interpolating polynomial).
    pub fn interpolate(&self, t: f64, x: &mut [f64]) {
        let n = self.n;
        x.copy_from_slice(self.row(0));
        let mut product = 1.0;
        for j in 0..self.order {
            product *= (t - (self.t - self.h * j as f64)) / (self.h * (j as f64 + 1.0));
            for (e, v) in x.iter_mut().enumerate() {
                *v += self.differences[(j + 1) * n + e] * product;
            }
        }
    }
}

/// The matrix R(order, factor) that changes the backward differences from step h to h * factor (Shampine and
/// Reichelt's eq. for the quasi-constant step BDF): R[0][j] = 1, R[i][j] = prod over k = 1..i of
/// (k - 1 - factor j) / k.
fn spacing_change(order: usize, factor: f64) -> [[f64; MAX_ORDER + 1]; MAX_ORDER + 1] {
    let mut r = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
    r[0][..=order].fill(1.0);
    for i in 1..=order {
        for j in 1..=order {
            r[i][j] = r[i - 1][j] * (i as f64 - 1.0 - factor * j as f64) / i as f64;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates `f` from (0, x0) to `end` with communication points every `interval`; the end state and the
    /// accepted steps.
    fn integrate(f: &mut Derivatives, x0: &[f64], end: f64, interval: f64, tolerance: f64) -> (Vec<f64>, u64) {
        let mut bdf = Bdf::new(tolerance, vec![1e-3; x0.len()]);
        let mut dx = vec![0.0; x0.len()];
        f.derivatives(0.0, x0, &mut dx).unwrap();
        bdf.restart(f, 0.0, x0, &dx, interval).unwrap();
        let (mut t, mut steps) = (0.0, 0);
        while t < end {
            let bound = (t + interval).min(end);
            while bdf.t < bound {
                match bdf.step(f, bound).unwrap() {
                    Step::Accepted { .. } => steps += 1,
                    Step::Stuck { reason, .. } => panic!("{reason}"),
                }
            }
            t = bound;
        }
        (bdf.state().to_vec(), steps)
    }

    #[test]
    fn a_linear_decay_reaches_its_closed_form() {
        let mut f = |_: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = -2.0 * x[0];
            dx[1] = -0.5 * x[1];
            Ok(())
        };
        let (x, _) = integrate(&mut f, &[1.0, 3.0], 4.0, 0.5, 1e-8);
        assert!((x[0] - (-8.0f64).exp()).abs() < 1e-7, "{x:?}");
        assert!((x[1] - 3.0 * (-2.0f64).exp()).abs() < 1e-6, "{x:?}");
    }

    /// Robertson's chemical kinetics (Hairer and Wanner, Solving ODEs II, sec. IV.1): eigenvalues to -1e4 over
    /// 40 s; their reference solution at 40 s, in a few hundred steps where an explicit method needs millions.
    #[test]
    fn robertson_reaches_the_reference_solution_in_few_steps() {
        let mut f = |_: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
            dy[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
            dy[2] = 3e7 * y[1] * y[1];
            Ok(())
        };
        let (y, steps) = integrate(&mut f, &[1.0, 0.0, 0.0], 40.0, 40.0, 1e-8);
        let reference = [0.7158270687193772, 9.18553476455727e-6, 0.2841637457458586];
        for (got, want) in y.iter().zip(reference) {
            assert!((got - want).abs() <= 1e-6 * want.abs(), "{y:?} against {reference:?}");
        }
        assert!(steps < 1000, "{steps} steps");
    }

    #[test]
    fn rescaling_keeps_the_interpolating_polynomial() {
        let mut bdf = Bdf::new(1e-6, vec![1.0]);
        bdf.order = 3;
        bdf.t = 1.0;
        bdf.h = 0.1;
        // The differences of p(t) = t^3 at 1.0, 0.9, 0.8, 0.7 (backward differences, scaled as the table is).
        let p = |t: f64| t * t * t;
        let points = [p(1.0), p(0.9), p(0.8), p(0.7)];
        let d1 = [points[0] - points[1], points[1] - points[2], points[2] - points[3]];
        let d2 = [d1[0] - d1[1], d1[1] - d1[2]];
        let d3 = d2[0] - d2[1];
        bdf.differences[..4].copy_from_slice(&[points[0], d1[0], d2[0], d3]);
        let mut before = [0.0];
        bdf.interpolate(0.95, &mut before);
        assert!((before[0] - p(0.95)).abs() < 1e-12);
        bdf.rescale(0.37);
        let mut after = [0.0];
        bdf.interpolate(0.95, &mut after);
        assert!((after[0] - p(0.95)).abs() < 1e-12, "{} against {}", after[0], p(0.95));
    }
}
