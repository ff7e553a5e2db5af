//! The composite law (eq. 3 + eq. 12) for any robot: planar (n = 3) or spatial (n = 6), any m > n cables, any
//! degree of redundancy m - n. With e the pose error, edot its rate and w = K_V edot + K_P e + K_I integral(e),
//! the commanded tensions are those nearest the preferred ones with J^T t = -w / r (the paper's scaling, eq. 2:
//! J^T u_r = w with u_r = -r t) within [t_min, t_max] ([`super::tension`]); u = u_r + K_d (L1dot - L2dot).
//!
//! The pose error for a spatial robot is e = (p_d - p, the rotation vector of R_d R^T)
//! ([`crate::spatial::rotation::orientation_error`]) and edot = (v_d - v, omega_d - omega) with omega in the
//! world frame: for small errors both are the differences of the coordinates, and in the plane they are the
//! paper's (x_d - x, y_d - y, phi_d - phi).
//!
//! Gravity feed-forward (our addition beside the paper's law, off by default): J^T t = -w / r - G(x), so that the
//! PID need not hold the platform's weight through its integral. A suspended robot (no positive tensions in the
//! null space of J^T: gravity keeps the cables taut) needs it.

use nalgebra::{SMatrix, SVector, Vector3};

use super::distribution::DistributionRule;
use super::tension::{distribute, CableBounds, DistributionOutcome};
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::geometry::Geometry;
use crate::kinematics::Kinematics;
use crate::spatial::kinematics::{SpatialGeometry, SpatialKinematics};
use crate::spatial::rotation::{orientation_error, SpatialPose};
use crate::spatial::RigidBody;

/// What the controller needs of a robot's geometry with D degrees of freedom: J at a pose, the pose error, and
/// the gravity load on the platform.
pub trait Platform<const D: usize, const N: usize>: Copy + std::fmt::Debug + PartialEq {
    type Pose: Copy + std::fmt::Debug + PartialEq;
    /// What gravity acts on: the platform's weight, and for a spatial robot its centre of mass.
    type Load: Copy + std::fmt::Debug + PartialEq;
    fn jacobian(&self, pose: &Self::Pose) -> Result<SMatrix<f64, N, D>, ModelError>;
    /// e = x_d - x in the D coordinates the gains act on.
    fn pose_error(desired: &Self::Pose, actual: &Self::Pose) -> SVector<f64, D>;
    /// G(x), the load gravity puts on the left of eq. 1.
    fn gravity_load(load: &Self::Load, pose: &Self::Pose) -> SVector<f64, D>;
}

/// A planar robot, pose (x, y, phi); its load is m g, with gravity along -y.
impl<const N: usize> Platform<3, N> for Geometry<N> {
    type Pose = Vector3<f64>;
    type Load = f64;
    fn jacobian(&self, pose: &Vector3<f64>) -> Result<SMatrix<f64, N, 3>, ModelError> {
        Ok(Kinematics::at(self, pose)?.jacobian)
    }
    fn pose_error(desired: &Vector3<f64>, actual: &Vector3<f64>) -> Vector3<f64> {
        desired - actual
    }
    fn gravity_load(weight: &f64, _pose: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(0.0, *weight, 0.0)
    }
}

/// A spatial robot; its load is the body and the gravity vector.
impl<const N: usize> Platform<6, N> for SpatialGeometry<N> {
    type Pose = SpatialPose;
    type Load = (RigidBody, Vector3<f64>);
    fn jacobian(&self, pose: &SpatialPose) -> Result<SMatrix<f64, N, 6>, ModelError> {
        Ok(SpatialKinematics::at(self, pose)?.jacobian)
    }
    fn pose_error(desired: &SpatialPose, actual: &SpatialPose) -> SVector<f64, 6> {
        let (p, r) = (desired.position - actual.position, orientation_error(&desired.orientation, &actual.orientation));
        SVector::<f64, 6>::new(p.x, p.y, p.z, r.x, r.y, r.z)
    }
    fn gravity_load((body, gravity): &(RigidBody, Vector3<f64>), pose: &SpatialPose) -> SVector<f64, 6> {
        body.gravity_load(&pose.orientation.to_rotation_matrix(), gravity)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralControllerParams<P: Platform<D, N>, const D: usize, const N: usize> {
    pub platform: P,
    /// r, the drums' radius (m): u_i = -r t_i.
    pub drum_radius: f64,
    /// Diagonals of K_P, K_V, K_I.
    pub kp: SVector<f64, D>,
    pub kv: SVector<f64, D>,
    pub ki: SVector<f64, D>,
    /// K_d of the corrective term, the same for every cable.
    pub kd: f64,
    /// Each cable's [t_min, t_max].
    pub bounds: CableBounds<N>,
    /// `MinLift`: the least tensions (nearest 0); `Centre`: nearest the middle of the bounds.
    pub rule: DistributionRule,
    /// Adds the corrective term of eq. 12; off gives the rigid law u_r alone.
    pub corrective: bool,
    /// Gravity feed-forward G(x) in the commanded wrench (not in the paper).
    pub gravity_feedforward: Option<P::Load>,
}

impl<P: Platform<D, N>, const D: usize, const N: usize> GeneralControllerParams<P, D, N> {
    pub fn validate(&self) -> Result<(), ModelError> {
        require_positive("drum radius r", self.drum_radius)?;
        for k in 0..D {
            require_non_negative("KP", self.kp[k])?;
            require_non_negative("KV", self.kv[k])?;
            require_non_negative("KI", self.ki[k])?;
        }
        require_non_negative("Kd", self.kd)?;
        self.bounds.validate()?;
        if self.rule == DistributionRule::Centre {
            for i in 0..N {
                super::distribution::TensionBounds { min: self.bounds.min[i], max: self.bounds.max[i] }
                    .validate_for_centre()?;
            }
        }
        Ok(())
    }
}

/// What the controller reads at one sampling instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralInput<Pose, const D: usize, const N: usize> {
    pub pose: Pose,
    /// The twist: (vx, vy, omega) in the plane, (v, omega) in space with omega in the world frame.
    pub twist: SVector<f64, D>,
    pub cable_length_rates: SVector<f64, N>,
    pub motor_length_rates: SVector<f64, N>,
    pub reference_pose: Pose,
    pub reference_twist: SVector<f64, D>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralOutput<const D: usize, const N: usize> {
    /// u = u_r + K_d (L1dot - L2dot).
    pub torques: SVector<f64, N>,
    pub rigid_torques: SVector<f64, N>,
    pub error: SVector<f64, D>,
    pub error_rate: SVector<f64, D>,
    /// w = K_V edot + K_P e + K_I integral(e).
    pub wrench: SVector<f64, D>,
    /// t, with J^T t = -w / r (- G with feed-forward) where the outcome says so.
    pub commanded_tensions: SVector<f64, N>,
    pub outcome: DistributionOutcome,
}

/// The controller and its one piece of state, the integral of e.
#[derive(Debug, Clone, Copy)]
pub struct GeneralController<P: Platform<D, N>, const D: usize, const N: usize> {
    params: GeneralControllerParams<P, D, N>,
    integral: SVector<f64, D>,
}

impl<P: Platform<D, N>, const D: usize, const N: usize> GeneralController<P, D, N> {
    pub fn new(params: GeneralControllerParams<P, D, N>) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(GeneralController { params, integral: SVector::zeros() })
    }

    pub fn params(&self) -> &GeneralControllerParams<P, D, N> {
        &self.params
    }

    pub fn integral(&self) -> &SVector<f64, D> {
        &self.integral
    }

    pub fn set_integral(&mut self, integral: SVector<f64, D>) {
        self.integral = integral;
    }

    /// The torques at one instant from the inputs and the current integral. Does not change the state.
    pub fn evaluate(&self, input: &GeneralInput<P::Pose, D, N>) -> Result<GeneralOutput<D, N>, ModelError> {
        let p = &self.params;
        let finite = input.twist.iter().chain(input.reference_twist.iter()).all(|v| v.is_finite())
            && input.cable_length_rates.iter().chain(input.motor_length_rates.iter()).all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::NonFinite {
                what: "a controller input (rates, L1dot or L2dot)".into(),
                time: f64::NAN,
            });
        }
        let error = P::pose_error(&input.reference_pose, &input.pose);
        let error_rate = input.reference_twist - input.twist;
        if !error.iter().all(|v| v.is_finite()) {
            return Err(ModelError::NonFinite { what: "the pose or its reference".into(), time: f64::NAN });
        }
        let wrench = p.kv.component_mul(&error_rate) + p.kp.component_mul(&error) + p.ki.component_mul(&self.integral);
        let jacobian = p.platform.jacobian(&input.pose)?;
        let mut required = -wrench / p.drum_radius;
        if let Some(load) = &p.gravity_feedforward {
            required -= P::gravity_load(load, &input.pose);
        }
        let preferred = match p.rule {
            DistributionRule::MinLift => SVector::zeros(),
            DistributionRule::Centre => p.bounds.middle(),
        };
        let distribution = distribute(&jacobian, &required, &preferred, &p.bounds)?;
        let rigid_torques = -distribution.tensions * p.drum_radius;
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
        Ok(GeneralOutput {
            torques,
            rigid_torques,
            error,
            error_rate,
            wrench,
            commanded_tensions: distribution.tensions,
            outcome: distribution.outcome,
        })
    }

    /// The integral update over one sampling period with the error held: I += h e.
    pub fn advance_integral(&mut self, error: &SVector<f64, D>, h: f64) {
        self.integral += error * h;
    }
}

#[cfg(test)]
mod tests;
