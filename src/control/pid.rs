//! Robust PID (eq. 3) and the composite law (eq. 12).
//!
//! With e = x_d - x and w = K_V edot + K_P e + K_I integral(e), the commanded tensions are t_r = -J^+ w / r
//! (J^+ = J (J^T J)^-1, the pseudo-inverse of J^T), lifted along the null vector: u_r = -r (t_r + lambda n),
//! so that J^T u_r = w (eq. 2) and Q = -lambda n. Holding a cable in tension needs u = -r tau in this sign
//! convention (eq. 11 at rest). The composite torque is u = u_r + K_d (L1dot - L2dot).

use nalgebra::{SMatrix, SVector, Vector3};

use super::distribution::{DistributionRule, TensionBounds, TensionInterval};
use super::trajectory::ReferenceSample;
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::geometry::Geometry;
use crate::kinematics::Kinematics;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams<const N: usize> {
    pub geometry: Geometry<N>,
    /// r, pulley radius (m).
    pub pulley_radius: f64,
    /// Diagonals of K_P, K_V, K_I.
    pub kp: Vector3<f64>,
    pub kv: Vector3<f64>,
    pub ki: Vector3<f64>,
    /// K_d of the corrective term, the same for every cable.
    pub kd: f64,
    pub bounds: TensionBounds,
    pub rule: DistributionRule,
    /// Adds the corrective term of eq. 12; off gives the rigid law u_r alone (the paper's Fig. 2).
    pub corrective: bool,
}

impl<const N: usize> ControllerParams<N> {
    pub fn validate(&self) -> Result<(), ModelError> {
        require_positive("pulley radius r", self.pulley_radius)?;
        for k in 0..3 {
            require_non_negative("KP", self.kp[k])?;
            require_non_negative("KV", self.kv[k])?;
            require_non_negative("KI", self.ki[k])?;
        }
        require_non_negative("Kd", self.kd)?;
        self.bounds.validate()?;
        if self.rule == DistributionRule::Centre {
            self.bounds.validate_for_centre()?;
        }
        Ok(())
    }
}

/// What the controller reads at one sampling instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerInput<const N: usize> {
    pub pose: Vector3<f64>,
    pub pose_rate: Vector3<f64>,
    /// dL1/dt, measured on the cables.
    pub cable_length_rates: SVector<f64, N>,
    /// dL2/dt = r qdot, measured at the motors.
    pub motor_length_rates: SVector<f64, N>,
    pub reference: ReferenceSample,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOutput<const N: usize> {
    /// u = u_r + K_d (L1dot - L2dot).
    pub torques: SVector<f64, N>,
    /// u_r of eq. 3.
    pub rigid_torques: SVector<f64, N>,
    /// e = x_d - x and its rate.
    pub error: Vector3<f64>,
    pub error_rate: Vector3<f64>,
    /// w = K_V edot + K_P e + K_I integral(e), the wrench the PID asks for.
    pub wrench: Vector3<f64>,
    /// t_r + lambda n: the tensions the rigid law commands.
    pub commanded_tensions: SVector<f64, N>,
    /// lambda, the magnitude of the internal force along n.
    pub internal_force: f64,
    /// False when no lambda met the tension bounds; lambda is then the lowest that meets t_min.
    pub tensions_feasible: bool,
}

/// The law's terms at one instant before the torques (see [`CompositeController::evaluate`]).
struct LawPoint<const N: usize> {
    error: Vector3<f64>,
    error_rate: Vector3<f64>,
    wrench: Vector3<f64>,
    kinematics: Kinematics<N>,
    pinv: SMatrix<f64, N, 3>,
    null: SVector<f64, N>,
    tensions_r: SVector<f64, N>,
    internal_force: f64,
    tensions_feasible: bool,
    /// The interval lambda was chosen in and its bounds: the controller's, or t_min alone where those cannot be
    /// met.
    chosen_in: (TensionInterval, TensionBounds),
}

/// The derivatives of the outputs along a direction of the inputs and integral
/// ([`CompositeController::sensitivity`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerSensitivity<const N: usize> {
    pub torques: SVector<f64, N>,
    pub commanded_tensions: SVector<f64, N>,
    pub internal_force: f64,
    pub error: Vector3<f64>,
}

/// The controller with its one piece of state, the integral of e.
#[derive(Debug, Clone, Copy)]
pub struct CompositeController<const N: usize> {
    params: ControllerParams<N>,
    integral: Vector3<f64>,
}

impl<const N: usize> CompositeController<N> {
    pub fn new(params: ControllerParams<N>) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(CompositeController { params, integral: Vector3::zeros() })
    }

    pub fn params(&self) -> &ControllerParams<N> {
        &self.params
    }

    pub fn integral(&self) -> &Vector3<f64> {
        &self.integral
    }

    pub fn set_integral(&mut self, integral: Vector3<f64>) {
        self.integral = integral;
    }

    /// The law at one instant up to the internal force: what [`CompositeController::evaluate`] and
    /// [`CompositeController::sensitivity`] share.
    fn law(&self, input: &ControllerInput<N>) -> Result<LawPoint<N>, ModelError> {
        let p = &self.params;
        let finite = input.pose.iter().chain(input.pose_rate.iter()).all(|v| v.is_finite())
            && input.cable_length_rates.iter().chain(input.motor_length_rates.iter()).all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::NonFinite {
                what: "a controller input (pose, rates, L1dot or L2dot)".into(),
                time: f64::NAN,
            });
        }
        let error = input.reference.position - input.pose;
        let error_rate = input.reference.velocity - input.pose_rate;
        let wrench = p.kv.component_mul(&error_rate) + p.kp.component_mul(&error) + p.ki.component_mul(&self.integral);

        let kinematics = Kinematics::at(&p.geometry, &input.pose)?;
        let pose = [input.pose.x, input.pose.y, input.pose.z];
        let pinv = kinematics.pseudo_inverse().ok_or(ModelError::SingularJacobian { pose })?;
        let null = kinematics.null_vector().ok_or(ModelError::SingularJacobian { pose })?;
        let tensions_r = -(pinv * wrench) / p.pulley_radius;
        let interval = TensionInterval::of(&tensions_r, &null, &p.bounds);
        let (internal_force, tensions_feasible, chosen_in) = match interval.choose(p.rule) {
            Ok(lambda) => (lambda, true, (interval, p.bounds)),
            // Slack cables are the worse failure: keep t_min and accept exceeding t_max.
            Err(_) => {
                let lift_bounds = TensionBounds { min: p.bounds.min, max: f64::INFINITY };
                let lift = TensionInterval::of(&tensions_r, &null, &lift_bounds);
                (if lift.lower.is_finite() { lift.lower.max(0.0) } else { 0.0 }, false, (lift, lift_bounds))
            }
        };
        Ok(LawPoint {
            error,
            error_rate,
            wrench,
            kinematics,
            pinv,
            null,
            tensions_r,
            internal_force,
            tensions_feasible,
            chosen_in,
        })
    }

    /// The torques at one instant from the inputs and the current integral. Does not change the state.
    pub fn evaluate(&self, input: &ControllerInput<N>) -> Result<ControllerOutput<N>, ModelError> {
        let p = &self.params;
        let law = self.law(input)?;
        let commanded_tensions = law.tensions_r + law.null * law.internal_force;
        let rigid_torques = -commanded_tensions * p.pulley_radius;
        let torques = if p.corrective {
            rigid_torques + (input.cable_length_rates - input.motor_length_rates) * p.kd
        } else {
            rigid_torques
        };
        if !torques.iter().all(|u| u.is_finite()) {
            return Err(ModelError::NonFinite {
                what: "the commanded torque u (gains or inputs too large)".into(),
                time: f64::NAN,
            });
        }
        Ok(ControllerOutput {
            torques,
            rigid_torques,
            error: law.error,
            error_rate: law.error_rate,
            wrench: law.wrench,
            commanded_tensions,
            internal_force: law.internal_force,
            tensions_feasible: law.tensions_feasible,
        })
    }

    /// How the outputs move along a direction `d` of the inputs (its reference the direction of x_d and its rate)
    /// and `d_integral` of the integral: exact, the cable that sets the internal force held (the law is smooth
    /// but where two cables tie for it).
    pub fn sensitivity(
        &self,
        input: &ControllerInput<N>,
        d: &ControllerInput<N>,
        d_integral: &Vector3<f64>,
    ) -> Result<ControllerSensitivity<N>, ModelError> {
        let p = &self.params;
        let law = self.law(input)?;
        let d_error = d.reference.position - d.pose;
        let d_error_rate = d.reference.velocity - d.pose_rate;
        let d_wrench =
            p.kv.component_mul(&d_error_rate) + p.kp.component_mul(&d_error) + p.ki.component_mul(d_integral);
        let pose = [input.pose.x, input.pose.y, input.pose.z];
        let (d_pinv, d_null) =
            law.kinematics.pseudo_inverse_and_null_derivatives(&d.pose).ok_or(ModelError::SingularJacobian { pose })?;
        let d_tensions_r = -(d_pinv * law.wrench + law.pinv * d_wrench) / p.pulley_radius;
        let (interval, bounds) = &law.chosen_in;
        let (d_lower, d_upper) =
            TensionInterval::derivative(&law.tensions_r, &law.null, bounds, &d_tensions_r, &d_null);
        let d_internal_force = if law.tensions_feasible {
            interval.choose_derivative(p.rule, d_lower, d_upper)
        } else if law.internal_force > 0.0 {
            d_lower
        } else {
            0.0
        };
        let d_commanded = d_tensions_r + d_null * law.internal_force + law.null * d_internal_force;
        let mut d_torques = -d_commanded * p.pulley_radius;
        if p.corrective {
            d_torques += (d.cable_length_rates - d.motor_length_rates) * p.kd;
        }
        Ok(ControllerSensitivity {
            torques: d_torques,
            commanded_tensions: d_commanded,
            internal_force: d_internal_force,
            error: d_error,
        })
    }

    /// The integral update over one sampling period with the error held: I += h e.
    pub fn advance_integral(&mut self, error: &Vector3<f64>, h: f64) {
        self.integral += error * h;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Reference;
    use crate::scenario::paper_controller_params;

    /// A direction of every input and of the integral, with nothing zero.
    fn direction() -> (ControllerInput<4>, Vector3<f64>) {
        let mut reference = Reference::SetPoint(Vector3::new(0.3, -0.2, 0.1)).sample(0.0);
        reference.velocity = Vector3::new(-0.4, 0.5, 0.2);
        let d = ControllerInput {
            pose: Vector3::new(0.7, -0.3, 0.5),
            pose_rate: Vector3::new(0.2, 0.9, -0.6),
            cable_length_rates: SVector::from([0.3, -0.1, 0.4, 0.2]),
            motor_length_rates: SVector::from([-0.2, 0.5, 0.1, -0.3]),
            reference,
        };
        (d, Vector3::new(0.05, -0.02, 0.03))
    }

    fn moved(input: &ControllerInput<4>, d: &ControllerInput<4>, s: f64) -> ControllerInput<4> {
        let mut reference = input.reference;
        reference.position += d.reference.position * s;
        reference.velocity += d.reference.velocity * s;
        ControllerInput {
            pose: input.pose + d.pose * s,
            pose_rate: input.pose_rate + d.pose_rate * s,
            cable_length_rates: input.cable_length_rates + d.cable_length_rates * s,
            motor_length_rates: input.motor_length_rates + d.motor_length_rates * s,
            reference,
        }
    }

    #[test]
    fn the_sensitivity_is_the_central_difference_of_the_law_for_each_rule_and_when_infeasible() {
        let reference = Reference::SetPoint(Vector3::new(0.05, 0.35, 0.05)).sample(0.0);
        let input = ControllerInput {
            pose: Vector3::new(0.02, 0.3, 0.04),
            pose_rate: Vector3::new(0.1, -0.2, 0.05),
            cable_length_rates: SVector::from([0.01, -0.02, 0.03, 0.0]),
            motor_length_rates: SVector::from([0.0, 0.01, -0.01, 0.02]),
            reference,
        };
        let (d, d_integral) = direction();
        let mut cases = vec![];
        for rule in [DistributionRule::MinLift, DistributionRule::Centre] {
            // Lifted by t_min, by a smaller t_min with a wider interval, and infeasible (t_max below what is needed).
            for (min, max) in [(20.0, 2000.0), (5.0, 900.0), (20.0, 21.0)] {
                let mut params = paper_controller_params();
                params.rule = rule;
                params.bounds = TensionBounds { min, max };
                cases.push(params);
            }
        }
        for params in cases {
            let mut c = CompositeController::new(params).unwrap();
            c.set_integral(Vector3::new(0.1, 0.4, -0.2));
            let at_input = c.evaluate(&input).unwrap();
            assert_eq!(at_input.tensions_feasible, params.bounds.max > 21.0, "{params:?}");
            assert!(at_input.internal_force > 0.0, "{params:?}: the internal force lifts a cable");
            let exact = c.sensitivity(&input, &d, &d_integral).unwrap();
            let h = 1e-6;
            let at = |s: f64| {
                let mut shifted = c;
                shifted.set_integral(c.integral() + d_integral * s);
                shifted.evaluate(&moved(&input, &d, s)).unwrap()
            };
            let (plus, minus) = (at(h), at(-h));
            let difference = (plus.torques - minus.torques) / (2.0 * h);
            let scale = difference.amax().max(1.0);
            assert!(
                (exact.torques - difference).amax() < 1e-6 * scale,
                "{params:?}: {} against {}",
                exact.torques,
                difference
            );
            let lambda = (plus.internal_force - minus.internal_force) / (2.0 * h);
            assert!((exact.internal_force - lambda).abs() < 1e-6 * lambda.abs().max(1.0), "{params:?}");
            let tensions = (plus.commanded_tensions - minus.commanded_tensions) / (2.0 * h);
            assert!((exact.commanded_tensions - tensions).amax() < 1e-6 * tensions.amax().max(1.0));
            assert_eq!(exact.error, d.reference.position - d.pose);
        }
    }
}
