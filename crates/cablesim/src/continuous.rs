//! The model-exchange components of a system, integrated together as one ODE by one of cablesim's own
//! variable-step solvers ([`Solver`]): Dormand-Prince 5(4) with per-state error control
//! (|err_i| <= tol (nominal_i + |x_i|)), or for stiff models the BDF of [`super::bdf`] (the same weights, as a
//! root mean square). State events are located from the event indicators by bisection (on the step for
//! Dormand-Prince, on the interpolating polynomial for BDF, which restarts at order 1 after every event), time
//! events are landed on exactly, and fmi2CompletedIntegratorStep is called after every accepted step, as the
//! standard's master loop does.
//!
//! The solver only sees the joint state vector and a right-hand side; [`Rhs`] is how a system evaluates it: set
//! every member's time and states, pass the connections between members, read the derivatives. Between the
//! system's communication points the inputs that come from co-simulation components are held.

use std::ops::Range;

use nalgebra::DMatrix;

use super::bdf::{Bdf, Ode, Step};
use super::error::{fail, Result};

/// The model-exchange solver (`--solver`, a spec's `solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Explicit Runge-Kutta, Dormand-Prince 5(4): for models that are not stiff.
    #[default]
    DormandPrince,
    /// Backward differentiation formulas of orders 1 to 5 with a Newton iteration on a finite-difference
    /// Jacobian: for stiff models (fast modes the explicit method must resolve at every step).
    Bdf,
}

impl Solver {
    /// The name `--solver` and a spec take.
    pub fn name(self) -> &'static str {
        match self {
            Solver::DormandPrince => "dormand-prince",
            Solver::Bdf => "bdf",
        }
    }
}

/// One model-exchange component: its slave index in the system and its parts of the state and indicator vectors.
#[derive(Debug, Clone)]
pub struct Member {
    pub slave: usize,
    pub states: Range<usize>,
    pub indicators: Range<usize>,
}

/// How the solver evaluates the system (implemented by [`super::system::System`]).
pub trait Rhs {
    /// Puts every member at time `t` with states `x` (connections between members passed), and writes the
    /// derivatives into `dx`.
    fn derivatives(&mut self, members: &[Member], t: f64, x: &[f64], dx: &mut [f64]) -> Result<()>;
    /// The event indicators of every member at the point the last [`Rhs::derivatives`] put them at.
    fn indicators(&mut self, members: &[Member], z: &mut [f64]) -> Result<()>;
    /// One event iteration of every member at time `t` (entering event mode first if `enter`), back in
    /// continuous-time mode after it, with their states read into `x` where an event changed them.
    fn event_iteration(&mut self, members: &[Member], t: f64, enter: bool, x: &mut [f64]) -> Result<EventOutcome>;
    /// fmi2CompletedIntegratorStep of every member: whether one asks for an event, and which asks to terminate.
    fn completed_step(&mut self, members: &[Member]) -> Result<(bool, Option<usize>)>;
    /// The Jacobian d dx / d x at (`t`, `x`), where [`Rhs::derivatives`] last put the members, into `j`, where
    /// the members give it exactly; false where they do not (the BDF solver takes finite differences then).
    fn jacobian(&mut self, _members: &[Member], _t: f64, _x: &[f64], _j: &mut DMatrix<f64>) -> Result<bool> {
        Ok(false)
    }
}

/// The members through an [`Rhs`], as the BDF solver sees them.
struct MembersOde<'a, R: Rhs> {
    rhs: &'a mut R,
    members: &'a [Member],
}

impl<R: Rhs> Ode for MembersOde<'_, R> {
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        self.rhs.derivatives(self.members, t, x, dx)
    }

    fn jacobian(&mut self, t: f64, x: &[f64], j: &mut DMatrix<f64>) -> Result<bool> {
        self.rhs.jacobian(self.members, t, x, j)
    }
}

/// What an event iteration found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventOutcome {
    /// The earliest next time event any member announced.
    pub next_time_event: Option<f64>,
    /// The slave index of a member that asked to end the simulation.
    pub terminate: Option<usize>,
}

/// How an [`Continuous::advance`] ended short of its end time.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The member with this slave index asked to end the simulation at `at`.
    Terminated { slave: usize, at: f64 },
    /// The solver could not go on from `at` within its tolerance (its step fell below the time resolution):
    /// the model has a discontinuity no event indicator announces, or it ran away.
    Stuck { at: f64, reason: String },
}

/// Counters of one run, for the user and for tests.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Statistics {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub state_events: u64,
    pub time_events: u64,
    /// Events for a discrete input that changed at a communication point.
    pub input_events: u64,
    /// Jacobians the BDF solver computed (by finite differences, one evaluation per state, unless exact).
    pub jacobians: u64,
    /// Of those, the ones from the member's directional derivatives (a single model-exchange member that
    /// provides them).
    pub exact_jacobians: u64,
}

/// The Dormand-Prince 5(4) tableau (the 5th-order solution is the 7th stage's point: first same as last).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// 5th-order weights minus the embedded 4th-order ones: the local error estimate.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// The joint state of the model-exchange members and the solver's memory.
pub struct Continuous {
    pub members: Vec<Member>,
    tolerance: f64,
    solver: Solver,
    /// The BDF solver's memory, and whether it must start afresh (after initialization and every event).
    bdf: Option<Bdf>,
    restart: bool,
    x: Vec<f64>,
    nominal: Vec<f64>,
    z: Vec<f64>,
    z_trial: Vec<f64>,
    trial: Vec<f64>,
    stages: Vec<Vec<f64>>,
    scratch: Vec<f64>,
    /// The step size the error control proposes next.
    h: f64,
    next_time_event: Option<f64>,
    pub statistics: Statistics,
}

impl Continuous {
    pub fn new(members: Vec<Member>, tolerance: f64, solver: Solver) -> Result<Continuous> {
        if !(tolerance > 0.0 && tolerance < 1.0) {
            return Err(fail!("the model-exchange tolerance must be in (0, 1), got {tolerance}"));
        }
        let n = members.last().map_or(0, |m| m.states.end);
        let nz = members.last().map_or(0, |m| m.indicators.end);
        Ok(Continuous {
            members,
            tolerance,
            solver,
            bdf: None,
            restart: true,
            x: vec![0.0; n],
            nominal: vec![1.0; n],
            z: vec![0.0; nz],
            z_trial: vec![0.0; nz],
            trial: vec![0.0; n],
            stages: vec![vec![0.0; n]; 7],
            scratch: vec![0.0; n],
            h: 0.0,
            next_time_event: None,
            statistics: Statistics::default(),
        })
    }

    /// The members, in the order of the state vector.
    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// The relative tolerance the solver keeps (what the members are given in their setup, too).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The members' states and nominals as initialization left them (the system has read them into `x` and
    /// `nominal`), after the first event iteration at `t`.
    pub fn start(&mut self, rhs: &mut impl Rhs, t: f64, x: Vec<f64>, nominal: Vec<f64>) -> Result<Option<usize>> {
        self.x = x;
        if self.solver == Solver::Bdf {
            self.bdf = Some(Bdf::new(self.tolerance, nominal.clone()));
            self.restart = true;
        }
        self.nominal = nominal;
        let outcome = rhs.event_iteration(&self.members, t, false, &mut self.x)?;
        self.next_time_event = outcome.next_time_event;
        self.refresh_indicators(rhs, t)?;
        Ok(outcome.terminate)
    }

    /// An event at `t` for inputs that changed (a discrete input set by a connection or an input file, which the
    /// members take only in event mode): the event iteration, then the solver restarts. The slave index of a
    /// member that asks to end the simulation there.
    pub fn input_event(&mut self, rhs: &mut impl Rhs, t: f64) -> Result<Option<usize>> {
        self.statistics.input_events += 1;
        let outcome = rhs.event_iteration(&self.members, t, true, &mut self.x)?;
        self.next_time_event = outcome.next_time_event;
        if outcome.terminate.is_some() {
            return Ok(outcome.terminate);
        }
        self.refresh_indicators(rhs, t)?;
        self.restart = true;
        Ok(None)
    }

    fn refresh_indicators(&mut self, rhs: &mut impl Rhs, t: f64) -> Result<()> {
        rhs.derivatives(&self.members, t, &self.x, &mut self.stages[0])?;
        rhs.indicators(&self.members, &mut self.z)
    }

    /// Integrates from `t` to `end`, handling every event on the way; the members are left at `end` with the
    /// joint state, or the reason it stopped short is returned.
    pub fn advance(&mut self, rhs: &mut impl Rhs, t: f64, end: f64) -> Result<Option<Stop>> {
        if self.x.is_empty() && self.z.is_empty() && self.next_time_event.is_none() {
            // Nothing to integrate: the members only need the time.
            rhs.derivatives(&self.members, end, &self.x, &mut self.scratch)?;
            return Ok(None);
        }
        let stop = match self.solver {
            Solver::DormandPrince => self.advance_explicit(rhs, t, end)?,
            Solver::Bdf => self.advance_bdf(rhs, t, end)?,
        };
        if stop.is_none() {
            // Leave every member at `end` with the joint state (the last step may have ended a rounding away).
            rhs.derivatives(&self.members, end, &self.x, &mut self.scratch)?;
        }
        Ok(stop)
    }

    fn advance_explicit(&mut self, rhs: &mut impl Rhs, mut t: f64, end: f64) -> Result<Option<Stop>> {
        if self.h <= 0.0 {
            self.h = (end - t) * 1e-2;
        }
        while end - t > resolution(end) {
            // Ctrl-C or SIGTERM within a long communication step (a stiff model takes millions of steps in one):
            // an atomic load beside seven evaluations of the model.
            super::interrupt::check()?;
            let proposal = self.h;
            let mut h = proposal.min(end - t);
            // A next event time that is not after now (a sloppy FMU's) is no event to wait for.
            let time_event = self.next_time_event.filter(|&te| te > t && te <= t + h + resolution(te));
            if let Some(te) = time_event {
                h = te - t;
            }
            let error = self.step(rhs, t, h)?;
            if !(error <= 1.0) {
                self.statistics.rejected_steps += 1;
                self.h = h * (0.9 * error.powf(-0.2)).clamp(0.2, 1.0);
                if !(self.h > resolution(t)) {
                    let reason = format!(
                        "the model-exchange solver's step fell below {:.1e} s at t = {t} (error estimate {error:.3e} times the tolerance)",
                        resolution(t)
                    );
                    return Ok(Some(Stop::Stuck { at: t, reason }));
                }
                continue;
            }
            rhs.indicators(&self.members, &mut self.z_trial)?;
            let state_event = crossed(&self.z, &self.z_trial);
            let taken = if state_event { self.locate(rhs, t, h)? } else { h };
            std::mem::swap(&mut self.x, &mut self.trial);
            std::mem::swap(&mut self.z, &mut self.z_trial);
            t = match time_event {
                Some(te) if !state_event => te,
                _ => t + taken,
            };
            // A step cut short by the communication point or an event says nothing against the proposal.
            let grown = h * (0.9 * error.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
            self.h = if state_event || h < proposal { proposal.max(grown) } else { grown };
            if let Some(stop) = self.completed(rhs, t, state_event, time_event.is_some() && !state_event)? {
                return Ok(Some(stop));
            }
        }
        Ok(None)
    }

    fn advance_bdf(&mut self, rhs: &mut impl Rhs, mut t: f64, end: f64) -> Result<Option<Stop>> {
        while end - t > resolution(end) {
            let time_event = self.next_time_event.filter(|&te| te > t && te <= end + resolution(te));
            let bound = time_event.unwrap_or(end);
            let Continuous { members, bdf, x, stages, statistics, .. } = self;
            let bdf = bdf.as_mut().expect("the BDF solver is made at the start");
            let mut f = MembersOde { rhs: &mut *rhs, members };
            if std::mem::take(&mut self.restart) {
                bdf.restart(&mut f, t, x, &stages[0], bound - t)?;
            }
            let step = bdf.step(&mut f, bound)?;
            statistics.jacobians = bdf.jacobian_evaluations;
            statistics.exact_jacobians = bdf.exact_jacobians;
            let t_new = match step {
                Step::Accepted { t, rejected } => {
                    statistics.rejected_steps += rejected;
                    t
                }
                Step::Stuck { at, rejected, reason } => {
                    statistics.rejected_steps += rejected;
                    return Ok(Some(Stop::Stuck { at, reason }));
                }
            };
            // The members at the step's end (the last evaluation was the Newton iteration's, before its update).
            self.trial.copy_from_slice(bdf.state());
            rhs.derivatives(&self.members, t_new, &self.trial, &mut self.scratch)?;
            rhs.indicators(&self.members, &mut self.z_trial)?;
            let state_event = crossed(&self.z, &self.z_trial);
            let reached = if state_event { self.locate_interpolated(rhs, t, t_new)? } else { t_new };
            std::mem::swap(&mut self.x, &mut self.trial);
            std::mem::swap(&mut self.z, &mut self.z_trial);
            t = reached;
            let time_event = !state_event && time_event == Some(t_new);
            if let Some(stop) = self.completed(rhs, t, state_event, time_event)? {
                return Ok(Some(stop));
            }
        }
        Ok(None)
    }

    /// After an accepted step to `t`: fmi2CompletedIntegratorStep, then the event iteration where an event is
    /// due (the BDF solver restarts after it).
    fn completed(&mut self, rhs: &mut impl Rhs, t: f64, state_event: bool, time_event: bool) -> Result<Option<Stop>> {
        self.statistics.accepted_steps += 1;
        let (step_event, terminate) = rhs.completed_step(&self.members)?;
        if let Some(slave) = terminate {
            return Ok(Some(Stop::Terminated { slave, at: t }));
        }
        if state_event || time_event || step_event {
            self.statistics.state_events += state_event as u64;
            self.statistics.time_events += time_event as u64;
            let outcome = rhs.event_iteration(&self.members, t, true, &mut self.x)?;
            self.next_time_event = outcome.next_time_event;
            if let Some(slave) = outcome.terminate {
                return Ok(Some(Stop::Terminated { slave, at: t }));
            }
            self.refresh_indicators(rhs, t)?;
            self.restart = true;
        }
        Ok(None)
    }

    /// The earliest time in the BDF step from `t` to `t_new` at which an indicator has changed sign, to about
    /// 1e-12 s, from the solver's interpolating polynomial; `trial` and `z_trial` hold that point, where the
    /// members are left.
    fn locate_interpolated(&mut self, rhs: &mut impl Rhs, t: f64, t_new: f64) -> Result<f64> {
        let Continuous { members, bdf, trial, scratch, z, z_trial, .. } = self;
        let bdf = bdf.as_ref().expect("the BDF solver is made at the start");
        let (mut before, mut after) = (t, t_new);
        let mut at = |s: f64, trial: &mut Vec<f64>, z_trial: &mut Vec<f64>| -> Result<bool> {
            bdf.interpolate(s, trial);
            rhs.derivatives(members, s, trial, scratch)?;
            rhs.indicators(members, z_trial)?;
            Ok(crossed(z, z_trial))
        };
        while after - before > resolution(t_new) {
            let mid = 0.5 * (before + after);
            if at(mid, trial, z_trial)? {
                after = mid;
            } else {
                before = mid;
            }
        }
        at(after, trial, z_trial)?;
        Ok(after)
    }

    /// The shortest step from (`t`, x) after which an indicator has changed sign, to about 1e-12 s; `trial` and
    /// `z_trial` hold that step's end, where the members are left.
    fn locate(&mut self, rhs: &mut impl Rhs, t: f64, h: f64) -> Result<f64> {
        let (mut before, mut after) = (0.0, h);
        while after - before > resolution(t + h) {
            let mid = 0.5 * (before + after);
            self.step(rhs, t, mid)?;
            rhs.indicators(&self.members, &mut self.z_trial)?;
            if crossed(&self.z, &self.z_trial) {
                after = mid;
            } else {
                before = mid;
            }
        }
        self.step(rhs, t, after)?;
        rhs.indicators(&self.members, &mut self.z_trial)?;
        Ok(after)
    }

    /// One Dormand-Prince step of `h` from (`t`, x) into `trial`, the members left at its end; the error
    /// estimate in units of the tolerance (<= 1: acceptable).
    fn step(&mut self, rhs: &mut impl Rhs, t: f64, h: f64) -> Result<f64> {
        let n = self.x.len();
        rhs.derivatives(&self.members, t, &self.x, &mut self.stages[0])?;
        for s in 1..7 {
            for i in 0..n {
                let mut v = self.x[i];
                for (j, a) in A[s][..s].iter().enumerate() {
                    v += h * a * self.stages[j][i];
                }
                self.scratch[i] = v;
            }
            rhs.derivatives(&self.members, t + C[s] * h, &self.scratch, &mut self.stages[s])?;
        }
        // The 7th stage was evaluated at the 5th-order solution itself.
        self.trial.copy_from_slice(&self.scratch);
        let mut error: f64 = 0.0;
        for i in 0..n {
            let e: f64 = h * (0..7).map(|s| E[s] * self.stages[s][i]).sum::<f64>();
            let scale = self.tolerance * (self.nominal[i] + self.x[i].abs().max(self.trial[i].abs()));
            error = error.max(e.abs() / scale);
        }
        if !self.trial.iter().all(|v| v.is_finite()) {
            return Ok(f64::INFINITY);
        }
        Ok(error)
    }

    /// The joint state vector.
    pub fn states(&self) -> &[f64] {
        &self.x
    }
}

/// The time resolution at `t`: steps shorter than this are no steps.
pub(crate) fn resolution(t: f64) -> f64 {
    1e-12 * t.abs().max(1.0)
}

/// Whether any indicator is on another side of zero: from positive to zero or below (where a crossing from above
/// lands), or from negative to positive. An indicator that is exactly zero before (a model that put it there at
/// an event, as the bouncing ball its height) crosses nothing by leaving zero, as CVODE's root finding sees it.
fn crossed(before: &[f64], after: &[f64]) -> bool {
    before.iter().zip(after).any(|(&a, &b)| (a > 0.0 && b <= 0.0) || (a < 0.0 && b > 0.0))
}
