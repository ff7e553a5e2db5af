//! The motor drives that the paper idealises: its plant takes the motor torque `u` as given, while a real
//! drive delivers torque through a current loop of limited bandwidth and voltage.
//!
//! Each drive is a DC motor's armature circuit, L di/dt = V - R i - k_e omega, under a PI current loop on
//! e = i* - i with i* = u_cmd / k_t clamped to the current limit, and V = K_p e + K_i z (z the integral of e)
//! clamped to the voltage limit. The loop is tuned from its bandwidth omega_c by pole-zero cancellation,
//! K_p = L omega_c and K_i = R omega_c, so that with the voltage unsaturated i(s)/i*(s) = omega_c / (s + omega_c)
//! whatever L and R are, and a constant back-EMF is rejected by the integral. The delivered torque is k_t i.
//!
//! Everything is on the cable side of the gear (torque in N.m at the pulley, speed in rad/s of the pulley), so
//! k_t [N.m/A] and k_e [V.s/rad] are the same number. [`advance`](Drive::advance) is exact for inputs held over
//! the step while the voltage is unsaturated (the 2x2 linear system's matrix exponential); the time at which the
//! voltage limit is left is found exactly, the time it is entered to within a sub-step, and the integral is frozen while it is (anti-windup).

use nalgebra::{Matrix2, Vector2};

use crate::error::{require_positive, ModelError};

/// One drive's parameters (every drive of a robot has the same).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveParams {
    /// k_t = k_e, N.m/A and V.s/rad, at the pulley.
    pub torque_constant: f64,
    /// Armature resistance R (ohm).
    pub resistance: f64,
    /// Armature inductance L (H).
    pub inductance: f64,
    /// Current-loop bandwidth omega_c / 2 pi (Hz).
    pub bandwidth: f64,
    /// |V| limit of the power stage (V); infinite: none.
    pub voltage_limit: f64,
    /// |i*| limit (A); infinite: none.
    pub current_limit: f64,
    /// Largest sub-step (s) at which entering the voltage limit is checked (leaving it is found exactly).
    pub substep: f64,
}

/// The default drive: a 150 W, 24 V brushed DC motor (armature R = 0.299 ohm, L = 0.082 mH, k_t = 30.2 mN.m/A,
/// rotor 142 g.cm^2: maxon's RE 40 datasheet values) behind a 100:1 gearhead, on a 24 V servo amplifier whose
/// current loop has a 1 kHz bandwidth and which limits the current command to 5 A.
///
/// Why this size: the paper's composite run asks at most 6.56 N.m at a pulley and at most 4.84 rad/s of it
/// (measured on `cablesim paper`). At 100:1, k_t = 3.02 N.m/A at the pulley, so 6.56 N.m takes 2.2 A of the
/// 5 A limit (15.1 N.m: 2.3 times the need), and 4.84 rad/s makes 14.6 V of back-EMF, which with the
/// 0.65 V drop in R leaves 37 % of the 24 V supply for the loop. The reflected rotor inertia
/// 100^2 x 142 g.cm^2 = 0.14 kg.m^2 is part of the paper's I_m = 0.6 (gearhead, drum and spool make the rest).
/// Gear losses are not modelled.
pub const REFERENCE_DRIVE: DriveParams = DriveParams {
    torque_constant: 100.0 * 0.0302,
    resistance: 0.299,
    inductance: 0.082e-3,
    bandwidth: 1000.0,
    voltage_limit: 24.0,
    current_limit: 5.0,
    substep: 1e-6,
};

/// A drive's state: the armature current and the current loop's integral of its error.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveState {
    pub current: f64,
    /// z, the integral of e = i* - i (A.s).
    pub integral: f64,
}

/// A drive with its loop gains and the transition matrix of its last sub-step.
#[derive(Debug, Clone)]
pub struct Drive {
    params: DriveParams,
    kp: f64,
    ki: f64,
    /// (sub-step, exp(A sub-step)) of the unsaturated loop, kept while the step size stays the same.
    transition: (f64, Matrix2<f64>),
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The voltage or the current command was at its limit at some point of the step.
    pub saturated: bool,
}

impl Drive {
    pub fn new(params: DriveParams) -> Result<Drive, ModelError> {
        require_positive("k_t", params.torque_constant)?;
        require_positive("R", params.resistance)?;
        require_positive("L", params.inductance)?;
        require_positive("bandwidth", params.bandwidth)?;
        require_positive("solver_step", params.substep)?;
        for (name, limit) in [("Vmax", params.voltage_limit), ("Imax", params.current_limit)] {
            if !(limit > 0.0) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value: limit,
                    requirement: "> 0 (infinite: no limit)",
                });
            }
        }
        let omega_c = 2.0 * std::f64::consts::PI * params.bandwidth;
        Ok(Drive {
            params,
            kp: params.inductance * omega_c,
            ki: params.resistance * omega_c,
            transition: (f64::NAN, Matrix2::zeros()),
        })
    }

    pub fn params(&self) -> &DriveParams {
        &self.params
    }

    /// (K_p, K_i) of the current loop.
    pub fn gains(&self) -> (f64, f64) {
        (self.kp, self.ki)
    }

    /// i* = u_cmd / k_t within the current limit; and whether it was clipped.
    pub fn current_command(&self, torque_command: f64) -> (f64, bool) {
        let wanted = torque_command / self.params.torque_constant;
        let limit = self.params.current_limit;
        (wanted.clamp(-limit, limit), wanted.abs() > limit)
    }

    /// The loop's voltage K_p e + K_i z within the voltage limit; and whether it was clipped.
    pub fn voltage(&self, state: &DriveState, torque_command: f64) -> (f64, bool) {
        let (command, _) = self.current_command(torque_command);
        let wanted = self.kp * (command - state.current) + self.ki * state.integral;
        let limit = self.params.voltage_limit;
        (wanted.clamp(-limit, limit), wanted.abs() > limit)
    }

    /// The delivered torque k_t i.
    pub fn torque(&self, state: &DriveState) -> f64 {
        self.params.torque_constant * state.current
    }

    /// The state in which the drive holds `torque_command` at `speed` for ever: i = i* and the integral that
    /// makes V = R i + k_e omega; where that voltage is beyond the limit, the current the limit can drive.
    pub fn steady_state(&self, torque_command: f64, speed: f64) -> DriveState {
        let p = &self.params;
        let (command, _) = self.current_command(torque_command);
        let needed = p.resistance * command + p.torque_constant * speed;
        if needed.abs() <= p.voltage_limit {
            DriveState { current: command, integral: needed / self.ki }
        } else {
            let v = needed.signum() * p.voltage_limit;
            DriveState { current: (v - p.torque_constant * speed) / p.resistance, integral: v / self.ki }
        }
    }

    /// d(i, z)/dt with the torque command and speed held: L di/dt = V - R i - k_e omega with V the clamped loop
    /// voltage, and dz/dt = i* - i, frozen (0) while the voltage is at its limit (the anti-windup of `advance`).
    pub fn derivative(&self, state: &DriveState, torque_command: f64, speed: f64) -> (f64, f64) {
        let p = &self.params;
        let (command, _) = self.current_command(torque_command);
        let (v, clipped) = self.voltage(state, torque_command);
        let di = (v - p.resistance * state.current - p.torque_constant * speed) / p.inductance;
        (di, if clipped { 0.0 } else { command - state.current })
    }

    /// How [`Drive::derivative`] and the loop voltage move along a direction `d_state` of the state and
    /// (`d_torque_command`, `d_speed`) of the inputs: (d(di/dt), d(dz/dt), dV). Exact on the side of each limit
    /// the drive is on: a clipped current command or voltage does not move, and neither does z while the voltage
    /// is clipped.
    pub fn derivative_sensitivity(
        &self,
        state: &DriveState,
        (torque_command, _speed): (f64, f64),
        d_state: &DriveState,
        (d_torque_command, d_speed): (f64, f64),
    ) -> (f64, f64, f64) {
        let p = &self.params;
        let (_, command_clipped) = self.current_command(torque_command);
        let d_command = if command_clipped { 0.0 } else { d_torque_command / p.torque_constant };
        let (_, voltage_clipped) = self.voltage(state, torque_command);
        let d_voltage =
            if voltage_clipped { 0.0 } else { self.kp * (d_command - d_state.current) + self.ki * d_state.integral };
        let d_di = (d_voltage - p.resistance * d_state.current - p.torque_constant * d_speed) / p.inductance;
        let d_dz = if voltage_clipped { 0.0 } else { d_command - d_state.current };
        (d_di, d_dz, d_voltage)
    }

    /// How far the drive is from each limit: (Vmax - |K_p e + K_i z|, Imax - |u_cmd / k_t|), each changing sign
    /// exactly where the voltage or the current command enters or leaves its limit; 1 for a limit that is
    /// infinite (none).
    pub fn limit_margins(&self, state: &DriveState, torque_command: f64) -> (f64, f64) {
        let p = &self.params;
        let (command, _) = self.current_command(torque_command);
        let wanted_voltage = self.kp * (command - state.current) + self.ki * state.integral;
        let margin = |limit: f64, value: f64| if limit.is_finite() { limit - value.abs() } else { 1.0 };
        (margin(p.voltage_limit, wanted_voltage), margin(p.current_limit, torque_command / p.torque_constant))
    }

    /// A of the unsaturated loop, d(i, z)/dt = A (i, z) + b.
    fn system_matrix(&self) -> Matrix2<f64> {
        let p = &self.params;
        Matrix2::new(-(self.kp + p.resistance) / p.inductance, self.ki / p.inductance, -1.0, 0.0)
    }

    /// Advances `state` by `h` with the torque command and the speed held.
    pub fn advance(
        &mut self,
        state: &mut DriveState,
        torque_command: f64,
        speed: f64,
        h: f64,
    ) -> Result<StepReport, ModelError> {
        let p = self.params;
        let (command, mut saturated) = self.current_command(torque_command);
        let n = (h / p.substep).ceil().max(1.0);
        let sub = h / n;
        if self.transition.0 != sub {
            self.transition = (sub, (self.system_matrix() * sub).exp());
        }
        let phi = self.transition.1;
        let emf = p.torque_constant * speed;
        // The unsaturated loop's equilibrium for these inputs: i = i*, K_i z = R i* + k_e omega.
        let equilibrium = Vector2::new(command, (p.resistance * command + emf) / self.ki);
        let decay = (-p.resistance * sub / p.inductance).exp();
        for _ in 0..n as u64 {
            let (v, clipped) = self.voltage(state, torque_command);
            if clipped {
                // V held at the limit, z frozen: L di/dt = V - R i - k_e omega, until the loop's own voltage
                // K_p (i* - i) + K_i z comes back to the limit at i = crossing; the rest of the sub-step is the
                // unsaturated loop's.
                saturated = true;
                let target = (v - emf) / p.resistance;
                let crossing = command - (v - self.ki * state.integral) / self.kp;
                let end = target + (state.current - target) * decay;
                let back = (crossing - state.current) * (crossing - end) <= 0.0;
                if !back {
                    state.current = end;
                    continue;
                }
                let t = p.inductance / p.resistance * ((state.current - target) / (crossing - target)).ln();
                state.current = crossing;
                let rest = (sub - t).clamp(0.0, sub);
                let x = equilibrium
                    + (self.system_matrix() * rest).exp() * (Vector2::new(state.current, state.integral) - equilibrium);
                (state.current, state.integral) = (x[0], x[1]);
            } else {
                let x = equilibrium + phi * (Vector2::new(state.current, state.integral) - equilibrium);
                (state.current, state.integral) = (x[0], x[1]);
            }
        }
        if !(state.current.is_finite() && state.integral.is_finite()) {
            return Err(ModelError::NonFinite { what: "the drive current".into(), time: f64::NAN });
        }
        Ok(StepReport { saturated })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> DriveParams {
        DriveParams {
            torque_constant: 3.0,
            resistance: 0.3,
            inductance: 8e-5,
            bandwidth: 1000.0,
            voltage_limit: f64::INFINITY,
            current_limit: f64::INFINITY,
            substep: 1e-6,
        }
    }

    #[test]
    fn the_derivative_is_the_slope_of_the_exact_step_on_both_sides_of_the_voltage_limit() {
        let mut d = Drive::new(DriveParams { voltage_limit: 24.0, current_limit: 5.0, ..params() }).unwrap();
        // Unsaturated (a small command change), then a command beyond the current limit at a speed whose
        // back-EMF leaves too little voltage: both limits.
        for (command, speed, limited) in [(0.5, 1.0, false), (30.0, 7.5, true)] {
            let s = d.steady_state(0.0, speed);
            let (di, dz) = d.derivative(&s, command, speed);
            let h = 1e-9;
            let mut end = s;
            d.advance(&mut end, command, speed, h).unwrap();
            let slope = ((end.current - s.current) / h, (end.integral - s.integral) / h);
            assert!((slope.0 - di).abs() < 1e-4 * di.abs().max(1.0), "{command}: di {di} vs {}", slope.0);
            assert!((slope.1 - dz).abs() < 1e-4 * dz.abs().max(1.0), "{command}: dz {dz} vs {}", slope.1);
            let (voltage_margin, current_margin) = d.limit_margins(&s, command);
            assert_eq!(d.voltage(&s, command).1, limited);
            assert_eq!(d.current_command(command).1, limited);
            assert_eq!(voltage_margin < 0.0, limited, "{command}: {voltage_margin}");
            assert_eq!(current_margin < 0.0, limited, "{command}: {current_margin}");
        }
        assert_eq!(Drive::new(params()).unwrap().limit_margins(&DriveState::default(), 1e9), (1.0, 1.0));
    }

    #[test]
    fn unsaturated_current_is_a_first_order_lag_at_the_bandwidth_whatever_the_back_emf() {
        let mut d = Drive::new(params()).unwrap();
        let omega_c = 2.0 * std::f64::consts::PI * 1000.0;
        for speed in [0.0, 4.0] {
            // Start in the steady state of zero torque at this speed, then command 6 N.m (2 A).
            let mut s = d.steady_state(0.0, speed);
            let mut t = 0.0;
            for _ in 0..50 {
                d.advance(&mut s, 6.0, speed, 1e-5).unwrap();
                t += 1e-5;
                let exact = 2.0 * (1.0 - (-omega_c * t).exp());
                assert!((s.current - exact).abs() < 1e-12, "speed {speed}, t {t}: {} vs {exact}", s.current);
            }
        }
    }

    #[test]
    fn steady_state_is_a_fixed_point_and_the_voltage_limit_bounds_the_current() {
        let mut d = Drive::new(DriveParams { voltage_limit: 12.0, current_limit: 5.0, ..params() }).unwrap();
        let s0 = d.steady_state(6.0, 2.0);
        assert_eq!(s0.current, 2.0);
        let mut s = s0;
        d.advance(&mut s, 6.0, 2.0, 1e-3).unwrap();
        assert!((s.current - 2.0).abs() < 1e-12 && (s.integral - s0.integral).abs() < 1e-12);
        // 12 V against 3 V.s/rad x 3.9 rad/s = 11.7 V of back-EMF leaves 0.3 V: 1 A, not the 2 A commanded.
        let mut s = d.steady_state(0.0, 3.9);
        let report = d.advance(&mut s, 6.0, 3.9, 0.05).unwrap();
        assert!(report.saturated);
        assert!((s.current - 1.0).abs() < 1e-9, "{}", s.current);
        assert!((d.torque(&s) - 3.0).abs() < 1e-8);
        // The current command is clipped at 5 A: 30 N.m asked, 15 N.m delivered.
        let mut s = d.steady_state(0.0, 0.0);
        assert!(d.advance(&mut s, 30.0, 0.0, 0.05).unwrap().saturated);
        assert!((d.torque(&s) - 15.0).abs() < 1e-9);
    }

    #[test]
    fn leaving_the_voltage_limit_follows_the_closed_form_of_the_switched_circuit() {
        // 6 A commanded from the steady state of 0 A at 1 rad/s (3 V of back-EMF): the loop asks 6 V, the 5 V
        // limit holds it until K_p (6 - i) + 3 = 5, then the unsaturated loop, i'' + (omega_c + R/L) i' +
        // omega_c R/L (i - i*) = 0, takes over from that current and slope.
        let p = DriveParams { voltage_limit: 5.0, ..params() };
        let mut d = Drive::new(p).unwrap();
        let (kp, _) = d.gains();
        let (r, l, emf, command) = (p.resistance, p.inductance, 3.0, 6.0);
        let tau = l / r;
        let target = (5.0 - emf) / r;
        let crossing = command - 2.0 / kp;
        let t_c = tau * (target / (target - crossing)).ln();
        let omega_c = 2.0 * std::f64::consts::PI * p.bandwidth;
        let slope = (5.0 - r * crossing - emf) / l;
        // i = i* + a e^(-omega_c s) + b e^(-s / tau), s = t - t_c.
        let b = (slope + omega_c * (crossing - command)) / (omega_c - 1.0 / tau);
        let a = crossing - command - b;
        let exact = |t: f64| {
            if t <= t_c {
                target * (1.0 - (-t / tau).exp())
            } else {
                command + a * (-omega_c * (t - t_c)).exp() + b * (-(t - t_c) / tau).exp()
            }
        };
        assert!(t_c > 5e-5 && t_c < 1.5e-4, "the limit holds for part of the run: {t_c}");
        let mut s = d.steady_state(0.0, 1.0);
        for k in 1..=20 {
            let report = d.advance(&mut s, 18.0, 1.0, 2e-5).unwrap();
            let t = k as f64 * 2e-5;
            assert_eq!(report.saturated, t - 2e-5 < t_c, "t = {t}");
            assert!((s.current - exact(t)).abs() < 1e-9, "t = {t}: {} vs {}", s.current, exact(t));
        }
    }

    #[test]
    fn electrical_energy_balances_resistive_loss_magnetic_energy_and_mechanical_work() {
        // V i = R i^2 + d(L i^2 / 2)/dt + k_e omega i, summed over 20 ms of changing commands at 2 rad/s.
        let p = params();
        let mut d = Drive::new(p).unwrap();
        let (omega, h) = (2.0, 1e-6);
        let mut s = d.steady_state(0.5, omega);
        let start_energy = 0.5 * p.inductance * s.current * s.current;
        let (mut supplied, mut lost, mut work) = (0.0, 0.0, 0.0);
        for k in 0..20_000 {
            let command = [0.5, 4.0, -2.0, 6.0][k / 5000];
            let before = (d.voltage(&s, command).0, s.current);
            d.advance(&mut s, command, omega, h).unwrap();
            let after = (d.voltage(&s, command).0, s.current);
            // Trapezoids: the step is 0.6 % of the fastest time constant.
            supplied += 0.5 * h * (before.0 * before.1 + after.0 * after.1);
            lost += 0.5 * h * p.resistance * (before.1 * before.1 + after.1 * after.1);
            work += 0.5 * h * p.torque_constant * omega * (before.1 + after.1);
        }
        let stored = 0.5 * p.inductance * s.current * s.current - start_energy;
        let balance = supplied - lost - work - stored;
        assert!(
            balance.abs() < 1e-6 * supplied.abs().max(lost),
            "supplied {supplied}, lost {lost}, work {work}, stored {stored}"
        );
    }

    #[test]
    fn the_derivatives_sensitivity_is_their_central_difference_within_and_at_each_limit() {
        let limited = DriveParams { voltage_limit: 24.0, current_limit: 10.0, ..params() };
        let drive = Drive::new(limited).unwrap();
        let limit = limited.current_limit * limited.torque_constant;
        // Unsaturated; the current command clipped; the voltage clipped (a large error, the integral wound up).
        let cases = [
            (DriveState { current: 0.3, integral: 0.01 }, (0.2, 5.0)),
            (DriveState { current: 0.3, integral: 0.01 }, (2.0 * limit, 5.0)),
            (DriveState { current: -3.0, integral: 5.0 }, (0.5, 1.0)),
        ];
        for (state, (u, w)) in cases {
            let direction = (DriveState { current: 0.7, integral: -0.4 }, (0.9, -1.3));
            let (d_di, d_dz, d_v) = drive.derivative_sensitivity(&state, (u, w), &direction.0, direction.1);
            let h = 1e-7;
            let at = |s: f64| {
                let moved = DriveState {
                    current: state.current + s * direction.0.current,
                    integral: state.integral + s * direction.0.integral,
                };
                let (u, w) = (u + s * direction.1 .0, w + s * direction.1 .1);
                let (di, dz) = drive.derivative(&moved, u, w);
                (di, dz, drive.voltage(&moved, u).0)
            };
            let (plus, minus) = (at(h), at(-h));
            for (exact, p, m) in [(d_di, plus.0, minus.0), (d_dz, plus.1, minus.1), (d_v, plus.2, minus.2)] {
                let difference = (p - m) / (2.0 * h);
                assert!((exact - difference).abs() <= 1e-6 * (1.0 + difference.abs()), "{exact} against {difference}");
            }
        }
    }

    #[test]
    fn invalid_parameters_are_named() {
        let err = Drive::new(DriveParams { inductance: 0.0, ..params() }).unwrap_err();
        assert!(err.to_string().contains("L must be"), "{err}");
        let err = Drive::new(DriveParams { voltage_limit: f64::NAN, ..params() }).unwrap_err();
        assert!(err.to_string().contains("Vmax"), "{err}");
    }
}
