//! Robust PID (eq. 3) and the composite law (eq. 12).
//!
//! With e = x_d - x and w = K_V edot + K_P e + K_I integral(e), the commanded tensions are t_r = -J^+ w / r
//! (J^+ = J (J^T J)^-1, the pseudo-inverse of J^T), lifted along the null vector: u_r = -r (t_r + lambda n),
//! so that J^T u_r = w (eq. 2) and Q = -lambda n. Holding a cable in tension needs u = -r tau in this sign
//! convention (eq. 11 at rest). The composite torque is u = u_r + K_d (L1dot - L2dot).

use nalgebra::{SVector, Vector3};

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

    /// The torques at one instant from the inputs and the current integral. Does not change the state.
    pub fn evaluate(&self, input: &ControllerInput<N>) -> Result<ControllerOutput<N>, ModelError> {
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

        let kin = Kinematics::at(&p.geometry, &input.pose)?;
        let pose = [input.pose.x, input.pose.y, input.pose.z];
        let pinv = kin.pseudo_inverse().ok_or(ModelError::SingularJacobian { pose })?;
        let null = kin.null_vector().ok_or(ModelError::SingularJacobian { pose })?;
        let tensions_r = -(pinv * wrench) / p.pulley_radius;
        let interval = TensionInterval::of(&tensions_r, &null, &p.bounds);
        let (internal_force, tensions_feasible) = match interval.choose(p.rule) {
            Ok(lambda) => (lambda, true),
            // Slack cables are the worse failure: keep t_min and accept exceeding t_max.
            Err(_) => {
                let lift =
                    TensionInterval::of(&tensions_r, &null, &TensionBounds { min: p.bounds.min, max: f64::INFINITY });
                (if lift.lower.is_finite() { lift.lower.max(0.0) } else { 0.0 }, false)
            }
        };
        let commanded_tensions = tensions_r + null * internal_force;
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
            error,
            error_rate,
            wrench,
            commanded_tensions,
            internal_force,
            tensions_feasible,
        })
    }

    /// The integral update over one sampling period with the error held: I += h e.
    pub fn advance_integral(&mut self, error: &Vector3<f64>, h: f64) {
        self.integral += error * h;
    }
}
