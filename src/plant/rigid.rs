//! The rigid-cable model of eq. 1: M_eq(x) xdd + N_eq(x, xdot) = J^T u_r, with
//!   M_eq = r M + r^-1 J^T I_m J,   C_eq = r C + r^-1 J^T I_m Jdot,
//!   N_eq = r N + r^-1 J^T I_m Jdot xdot + r^-1 J^T D J xdot.
//! It is the K -> infinity limit of the elastic plant (the quasi-steady-state system, eq. 22).

use nalgebra::{Matrix3, SVector, Vector3};

use super::{Plant, PlantInput, PlantOutputs, PlantParams};
use crate::error::ModelError;
use crate::integrate::{advance, OdeState, OdeSystem, Solver, SolverMemory};
use crate::kinematics::Kinematics;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidState {
    pub pose: Vector3<f64>,
    pub pose_rate: Vector3<f64>,
}

impl OdeState for RigidState {
    fn axpy(&mut self, a: f64, d: &Self) {
        self.pose.axpy(a, &d.pose, 1.0);
        self.pose_rate.axpy(a, &d.pose_rate, 1.0);
    }
    fn parts(&self) -> impl Iterator<Item = &[f64]> + '_ {
        [self.pose.as_slice(), self.pose_rate.as_slice()].into_iter()
    }
}

/// The rigid model; the stiffness and cable model of its parameters are not used.
#[derive(Debug, Clone, Copy)]
pub struct RigidPlant<const N: usize> {
    params: PlantParams<N>,
    home_lengths: SVector<f64, N>,
}

impl<const N: usize> RigidPlant<N> {
    pub fn new(params: PlantParams<N>) -> Result<Self, ModelError> {
        params.validate()?;
        let home = Kinematics::at(&params.geometry, &Vector3::zeros())?;
        Ok(RigidPlant { params, home_lengths: home.cable_lengths })
    }

    /// M_eq = r M + r^-1 J^T I_m J.
    pub fn mass_matrix_eq(&self, kin: &Kinematics<N>) -> Matrix3<f64> {
        let p = &self.params;
        Matrix3::from_diagonal(&(p.mass_matrix() * p.pulley_radius))
            + kin.jacobian.transpose() * kin.jacobian * (p.motor_inertia / p.pulley_radius)
    }

    /// C_eq = r C + r^-1 J^T I_m Jdot (C = 0 for the planar platform).
    pub fn coriolis_eq(&self, kin: &Kinematics<N>, pose_rate: &Vector3<f64>) -> Matrix3<f64> {
        let p = &self.params;
        kin.jacobian.transpose() * kin.jacobian_dot(pose_rate) * (p.motor_inertia / p.pulley_radius)
    }

    /// N_eq = r N + C_eq xdot + r^-1 J^T D J xdot.
    pub fn nonlinear_eq(
        &self,
        kin: &Kinematics<N>,
        pose_rate: &Vector3<f64>,
        disturbance: &Vector3<f64>,
    ) -> Vector3<f64> {
        let p = &self.params;
        p.generalized_load(pose_rate, disturbance) * p.pulley_radius
            + self.coriolis_eq(kin, pose_rate) * pose_rate
            + kin.jacobian.transpose() * (kin.jacobian * pose_rate) * (p.motor_damping / p.pulley_radius)
    }

    fn acceleration(
        &self,
        kin: &Kinematics<N>,
        state: &RigidState,
        input: &PlantInput<N>,
    ) -> Result<Vector3<f64>, ModelError> {
        let m_eq = self.mass_matrix_eq(kin);
        let rhs =
            kin.jacobian.transpose() * input.torques - self.nonlinear_eq(kin, &state.pose_rate, &input.disturbance);
        m_eq.cholesky()
            .map(|c| c.solve(&rhs))
            .ok_or(ModelError::SingularJacobian { pose: [state.pose.x, state.pose.y, state.pose.z] })
    }
}

struct HeldInput<'a, const N: usize> {
    plant: &'a RigidPlant<N>,
    input: &'a PlantInput<N>,
}

impl<const N: usize> OdeSystem for HeldInput<'_, N> {
    type State = RigidState;
    fn derivative(&self, _t: f64, y: &RigidState) -> Result<RigidState, ModelError> {
        let kin = Kinematics::at(&self.plant.params.geometry, &y.pose)?;
        Ok(RigidState { pose: y.pose_rate, pose_rate: self.plant.acceleration(&kin, y, self.input)? })
    }
}

impl<const N: usize> Plant<N> for RigidPlant<N> {
    type State = RigidState;
    const OUTPUTS_DEPEND_ON_INPUT: bool = true;

    /// Motor angles follow the cables (r q = L1 - L0); the tensions come from the motor equation
    /// tau = (I_m qdd + D qdot - u) / r with qdd = (J xdd + Jdot xdot) / r.
    fn outputs(&self, state: &RigidState, input: &PlantInput<N>) -> Result<PlantOutputs<N>, ModelError> {
        let p = &self.params;
        let kin = Kinematics::at(&p.geometry, &state.pose)?;
        let accel = self.acceleration(&kin, state, input)?;
        let l1_rate = kin.jacobian * state.pose_rate;
        let l1_accel = kin.jacobian * accel + kin.jacobian_dot(&state.pose_rate) * state.pose_rate;
        let r = p.pulley_radius;
        let motor_rates = l1_rate / r;
        let tensions = (l1_accel * (p.motor_inertia / r) + motor_rates * p.motor_damping - input.torques) / r;
        Ok(PlantOutputs {
            pose: state.pose,
            pose_rate: state.pose_rate,
            cable_lengths: kin.cable_lengths,
            cable_length_rates: l1_rate,
            motor_lengths: kin.cable_lengths,
            motor_length_rates: l1_rate,
            motor_angles: (kin.cable_lengths - self.home_lengths) / r,
            motor_rates,
            tensions,
        })
    }

    fn advance(
        &self,
        state: &mut RigidState,
        input: &PlantInput<N>,
        t: f64,
        t_end: f64,
        solver: &Solver,
        memory: &mut SolverMemory,
    ) -> Result<(), ModelError> {
        advance(&HeldInput { plant: self, input }, solver, memory, t, state, t_end)
    }
}
