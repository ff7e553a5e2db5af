//! The elastic-cable robot of eqs. 10-11:
//!   M xdd + G + F_d xdot + F_s(xdot) + T_d = -J^T tau,   I_m qdd + D qdot + r K (L2 - L1) = u,
//! with L2 = L0 + r q and tau = K (L1 - L2) (clipped at zero for a unilateral cable).

use nalgebra::{SVector, Vector3};

use super::{CableModel, Plant, PlantInput, PlantOutputs, PlantParams};
use crate::error::{require_positive, ModelError};
use crate::integrate::{advance, OdeState, OdeSystem, Solver, SolverMemory};
use crate::kinematics::Kinematics;

/// (x, xdot, q, qdot): platform pose and rate, motor angles and rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticState<const N: usize> {
    pub pose: Vector3<f64>,
    pub pose_rate: Vector3<f64>,
    pub motor_angles: SVector<f64, N>,
    pub motor_rates: SVector<f64, N>,
}

impl<const N: usize> OdeState for ElasticState<N> {
    fn axpy(&mut self, a: f64, d: &Self) {
        self.pose.axpy(a, &d.pose, 1.0);
        self.pose_rate.axpy(a, &d.pose_rate, 1.0);
        self.motor_angles.axpy(a, &d.motor_angles, 1.0);
        self.motor_rates.axpy(a, &d.motor_rates, 1.0);
    }
    fn parts(&self) -> impl Iterator<Item = &[f64]> + '_ {
        [self.pose.as_slice(), self.pose_rate.as_slice(), self.motor_angles.as_slice(), self.motor_rates.as_slice()]
            .into_iter()
    }
}

/// The elastic plant: validated parameters plus L0 = L1(home pose).
#[derive(Debug, Clone, Copy)]
pub struct ElasticPlant<const N: usize> {
    params: PlantParams<N>,
    home_lengths: SVector<f64, N>,
}

/// The rest state of [`ElasticPlant::initial_state`] and the tension distribution t0 that holds it.
#[derive(Debug, Clone, Copy)]
pub struct Equilibrium<const N: usize> {
    pub state: ElasticState<N>,
    pub tensions: SVector<f64, N>,
    /// The torques u = -r t0 that hold the platform at rest.
    pub holding_torques: SVector<f64, N>,
}

impl<const N: usize> ElasticPlant<N> {
    pub fn new(params: PlantParams<N>) -> Result<Self, ModelError> {
        params.validate()?;
        let home = Kinematics::at(&params.geometry, &Vector3::zeros())?;
        Ok(ElasticPlant { params, home_lengths: home.cable_lengths })
    }

    pub fn params(&self) -> &PlantParams<N> {
        &self.params
    }

    /// L0, the cable lengths at the home pose x = 0 (where q = 0 means L2 = L1).
    pub fn home_lengths(&self) -> &SVector<f64, N> {
        &self.home_lengths
    }

    /// L2 = L0 + r q.
    pub fn motor_lengths(&self, motor_angles: &SVector<f64, N>) -> SVector<f64, N> {
        self.home_lengths + motor_angles * self.params.pulley_radius
    }

    /// tau = K (L1 - L2), clipped at 0 for a unilateral cable.
    pub fn tensions(&self, cable_lengths: &SVector<f64, N>, motor_angles: &SVector<f64, N>) -> SVector<f64, N> {
        let stretch = cable_lengths - self.motor_lengths(motor_angles);
        let spring = stretch * self.params.stiffness;
        match self.params.cable_model {
            CableModel::Bilateral => spring,
            CableModel::Unilateral => spring.map(|t| t.max(0.0)),
        }
    }

    /// At rest at x0, with q0 such that the tensions are the gravity distribution whose smallest tension is
    /// `pretension`: t0 = t_p + lambda n, t_p = -J^+ G, lambda = max_i (pretension - t_p,i) / n_i,
    /// q0 = (L1(x0) - L0 - t0 / K) / r.
    pub fn initial_state(&self, pose: Vector3<f64>, pretension: f64) -> Result<Equilibrium<N>, ModelError> {
        require_positive("pretension", pretension)?;
        for k in 0..3 {
            crate::error::require_finite("initial pose", pose[k])?;
        }
        let p = &self.params;
        let kin = Kinematics::at(&p.geometry, &pose)?;
        let null = kin.null_vector_checked(&pose)?;
        let pinv = kin.pseudo_inverse().ok_or(ModelError::SingularJacobian { pose: [pose.x, pose.y, pose.z] })?;
        let gravity = Vector3::new(0.0, p.mass * p.gravity, 0.0);
        let t_p = -(pinv * gravity);
        let lambda = (0..N).map(|i| (pretension - t_p[i]) / null[i]).fold(f64::NEG_INFINITY, f64::max);
        let tensions = t_p + null * lambda;
        let motor_angles = (kin.cable_lengths - self.home_lengths - tensions / p.stiffness) / p.pulley_radius;
        Ok(Equilibrium {
            state: ElasticState { pose, pose_rate: Vector3::zeros(), motor_angles, motor_rates: SVector::zeros() },
            tensions,
            holding_torques: -tensions * p.pulley_radius,
        })
    }

    /// Kinetic (platform and motors) + elastic + gravitational energy.
    pub fn energy(&self, state: &ElasticState<N>) -> Result<f64, ModelError> {
        let p = &self.params;
        let kin = Kinematics::at(&p.geometry, &state.pose)?;
        let stretch = kin.cable_lengths - self.motor_lengths(&state.motor_angles);
        let elastic: f64 = stretch
            .iter()
            .map(|&s| match p.cable_model {
                CableModel::Bilateral => s * s,
                CableModel::Unilateral => s.max(0.0).powi(2),
            })
            .sum::<f64>()
            * 0.5
            * p.stiffness;
        let platform = 0.5 * state.pose_rate.component_mul(&state.pose_rate).dot(&p.mass_matrix());
        let motors = 0.5 * p.motor_inertia * state.motor_rates.norm_squared();
        Ok(platform + motors + elastic + p.mass * p.gravity * state.pose.y)
    }

    /// d/dt (x, xdot, q, qdot) with the inputs held.
    pub fn derivative(&self, state: &ElasticState<N>, input: &PlantInput<N>) -> Result<ElasticState<N>, ModelError> {
        let p = &self.params;
        let kin = Kinematics::at(&p.geometry, &state.pose)?;
        let tau = self.tensions(&kin.cable_lengths, &state.motor_angles);
        let force = -(kin.jacobian.transpose() * tau) - p.generalized_load(&state.pose_rate, &input.disturbance);
        let pose_accel = force.component_div(&p.mass_matrix());
        let motor_accel =
            (input.torques - state.motor_rates * p.motor_damping + tau * p.pulley_radius) / p.motor_inertia;
        Ok(ElasticState {
            pose: state.pose_rate,
            pose_rate: pose_accel,
            motor_angles: state.motor_rates,
            motor_rates: motor_accel,
        })
    }
}

/// The directional derivatives of eqs. 10-11 and of the plant's outputs at a state and input, along a direction
/// `d_state`, `d_input`: exact (the Jacobian times the direction), for an importing tool's implicit solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensitivity<const N: usize> {
    /// d of (xdot, xddot, qdot, qddot).
    pub derivative: ElasticState<N>,
    /// d of L1, L1dot, L2, L2dot and the tensions (the pose and motor outputs are the state's own directions).
    pub cable_lengths: SVector<f64, N>,
    pub cable_length_rates: SVector<f64, N>,
    pub motor_lengths: SVector<f64, N>,
    pub motor_length_rates: SVector<f64, N>,
    pub tensions: SVector<f64, N>,
}

impl<const N: usize> ElasticPlant<N> {
    /// [`ElasticPlant::derivative`] and the outputs differentiated along (`d_state`, `d_input`) at `state` (the
    /// model is affine in its inputs, so their values do not matter). Where a unilateral cable is exactly at zero
    /// stretch the one-sided derivative of the slack side (0) is taken.
    pub fn sensitivity(
        &self,
        state: &ElasticState<N>,
        d_state: &ElasticState<N>,
        d_input: &PlantInput<N>,
    ) -> Result<Sensitivity<N>, ModelError> {
        let p = &self.params;
        let kin = Kinematics::at(&p.geometry, &state.pose)?;
        let tau = self.tensions(&kin.cable_lengths, &state.motor_angles);
        let stretch = kin.cable_lengths - self.motor_lengths(&state.motor_angles);
        // dL1 = J dx; dJ along dx is J's time derivative with xdot = dx.
        let d_lengths = kin.jacobian * d_state.pose;
        let d_jacobian = kin.jacobian_dot(&d_state.pose);
        let d_stretch = d_lengths - d_state.motor_angles * p.pulley_radius;
        let d_tau = SVector::<f64, N>::from_fn(|i, _| match p.cable_model {
            CableModel::Unilateral if !(stretch[i] > 0.0) => 0.0,
            _ => p.stiffness * d_stretch[i],
        });
        // d(G + Fd xdot + Fs tanh(xdot / vs) + Td) = Fd dxdot + Fs (1 - tanh^2) / vs dxdot + dTd.
        let d_load = Vector3::from_fn(|k, _| {
            let coulomb = if p.coulomb_friction[k] == 0.0 {
                0.0
            } else {
                let th = (state.pose_rate[k] / p.coulomb_velocity[k]).tanh();
                p.coulomb_friction[k] * (1.0 - th * th) / p.coulomb_velocity[k]
            };
            (p.viscous_friction[k] + coulomb) * d_state.pose_rate[k] + d_input.disturbance[k]
        });
        let d_force = -(d_jacobian.transpose() * tau + kin.jacobian.transpose() * d_tau) - d_load;
        let d_motor_accel =
            (d_input.torques - d_state.motor_rates * p.motor_damping + d_tau * p.pulley_radius) / p.motor_inertia;
        Ok(Sensitivity {
            derivative: ElasticState {
                pose: d_state.pose_rate,
                pose_rate: d_force.component_div(&p.mass_matrix()),
                motor_angles: d_state.motor_rates,
                motor_rates: d_motor_accel,
            },
            cable_lengths: d_lengths,
            cable_length_rates: d_jacobian * state.pose_rate + kin.jacobian * d_state.pose_rate,
            motor_lengths: d_state.motor_angles * p.pulley_radius,
            motor_length_rates: d_state.motor_rates * p.pulley_radius,
            tensions: d_tau,
        })
    }
}

struct HeldInput<'a, const N: usize> {
    plant: &'a ElasticPlant<N>,
    input: &'a PlantInput<N>,
}

impl<const N: usize> OdeSystem for HeldInput<'_, N> {
    type State = ElasticState<N>;
    fn derivative(&self, _t: f64, y: &ElasticState<N>) -> Result<ElasticState<N>, ModelError> {
        self.plant.derivative(y, self.input)
    }
}

impl<const N: usize> Plant<N> for ElasticPlant<N> {
    type State = ElasticState<N>;
    const OUTPUTS_DEPEND_ON_INPUT: bool = false;

    fn outputs(&self, state: &ElasticState<N>, _input: &PlantInput<N>) -> Result<PlantOutputs<N>, ModelError> {
        let kin = Kinematics::at(&self.params.geometry, &state.pose)?;
        Ok(PlantOutputs {
            pose: state.pose,
            pose_rate: state.pose_rate,
            cable_lengths: kin.cable_lengths,
            cable_length_rates: kin.jacobian * state.pose_rate,
            motor_lengths: self.motor_lengths(&state.motor_angles),
            motor_length_rates: state.motor_rates * self.params.pulley_radius,
            motor_angles: state.motor_angles,
            motor_rates: state.motor_rates,
            tensions: self.tensions(&kin.cable_lengths, &state.motor_angles),
        })
    }

    fn advance(
        &self,
        state: &mut ElasticState<N>,
        input: &PlantInput<N>,
        t: f64,
        t_end: f64,
        solver: &Solver,
        memory: &mut SolverMemory,
    ) -> Result<(), ModelError> {
        if !(input.torques.iter().all(|v| v.is_finite()) && input.disturbance.iter().all(|v| v.is_finite())) {
            return Err(ModelError::NonFinite { what: "the plant input (u or Td)".into(), time: t });
        }
        advance(&HeldInput { plant: self, input }, solver, memory, t, state, t_end)
    }
}
