//! The robot itself: the elastic-cable plant (eqs. 10-11) and the rigid model (eq. 1), behind one trait so
//! the closed loop can drive either.

pub mod elastic;
pub mod rigid;

use nalgebra::{SVector, Vector3};

use crate::error::{require_non_negative, require_positive, ModelError};
use crate::geometry::Geometry;
use crate::integrate::{Solver, SolverMemory};

pub use elastic::{ElasticPlant, ElasticState, Sensitivity};
pub use rigid::{RigidPlant, RigidState};

/// How a cable transmits force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CableModel {
    /// A cable cannot push: tau_i = max(K (L1_i - L2_i), 0).
    Unilateral,
    /// The paper's literal spring: tau_i = K (L1_i - L2_i), negative when compressed.
    Bilateral,
}

/// Physical constants of the robot. Matrices the paper writes as c * I are scalars here (its footnote 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantParams<const N: usize> {
    pub geometry: Geometry<N>,
    /// m, platform mass (kg).
    pub mass: f64,
    /// I_z, platform inertia about its centre of mass (kg m^2).
    pub inertia_z: f64,
    /// I_m, inertia of each motor (kg m^2), reflected as in eq. 11.
    pub motor_inertia: f64,
    /// r, pulley radius (m).
    pub pulley_radius: f64,
    /// K, axial stiffness of each cable (N/m).
    pub stiffness: f64,
    /// D, viscous damping of each motor (N m s/rad).
    pub motor_damping: f64,
    /// F_d, viscous friction on (x, y, phi).
    pub viscous_friction: Vector3<f64>,
    /// F_s, Coulomb friction magnitude on (x, y, phi), smoothed as F_s tanh(xdot / v_s).
    pub coulomb_friction: Vector3<f64>,
    /// v_s, the velocity scale of the Coulomb smoothing on (x, y, phi) (m/s, m/s, rad/s).
    pub coulomb_velocity: Vector3<f64>,
    /// g, gravity along -y (m/s^2).
    pub gravity: f64,
    pub cable_model: CableModel,
}

impl<const N: usize> PlantParams<N> {
    pub fn validate(&self) -> Result<(), ModelError> {
        require_positive("mass m", self.mass)?;
        require_positive("inertia Iz", self.inertia_z)?;
        require_positive("motor inertia Im", self.motor_inertia)?;
        require_positive("pulley radius r", self.pulley_radius)?;
        require_positive("cable stiffness K", self.stiffness)?;
        require_non_negative("motor damping D", self.motor_damping)?;
        for k in 0..3 {
            require_non_negative("viscous friction Fd", self.viscous_friction[k])?;
            require_non_negative("Coulomb friction Fs", self.coulomb_friction[k])?;
            require_positive("Coulomb velocity scale vs", self.coulomb_velocity[k])?;
        }
        crate::error::require_finite("gravity g", self.gravity)?;
        Ok(())
    }

    /// M = diag(m, m, Iz).
    pub fn mass_matrix(&self) -> Vector3<f64> {
        Vector3::new(self.mass, self.mass, self.inertia_z)
    }

    /// N(x, xdot) - C xdot = G + F_d xdot + F_s(xdot) + T_d (C = 0: M is constant for a planar platform about its centre).
    pub fn generalized_load(&self, pose_rate: &Vector3<f64>, disturbance: &Vector3<f64>) -> Vector3<f64> {
        let gravity = Vector3::new(0.0, self.mass * self.gravity, 0.0);
        // tanh only where there is Coulomb friction: three tanh per evaluation are a fifth of a plant step without it.
        let coulomb = Vector3::from_fn(|k, _| {
            let fs = self.coulomb_friction[k];
            if fs == 0.0 {
                0.0
            } else {
                fs * (pose_rate[k] / self.coulomb_velocity[k]).tanh()
            }
        });
        gravity + self.viscous_friction.component_mul(pose_rate) + coulomb + disturbance
    }
}

/// The inputs of the plant, held constant over one communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantInput<const N: usize> {
    /// u, motor torques (N m).
    pub torques: SVector<f64, N>,
    /// T_d, disturbance on (x, y, phi).
    pub disturbance: Vector3<f64>,
}

impl<const N: usize> PlantInput<N> {
    pub fn torques(torques: SVector<f64, N>) -> Self {
        PlantInput { torques, disturbance: Vector3::zeros() }
    }
}

/// What a sensor set on the robot measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantOutputs<const N: usize> {
    pub pose: Vector3<f64>,
    pub pose_rate: Vector3<f64>,
    /// L1, cable lengths between anchor and platform.
    pub cable_lengths: SVector<f64, N>,
    /// dL1/dt = J xdot.
    pub cable_length_rates: SVector<f64, N>,
    /// L2 = L0 + r q, cable lengths seen by the motors.
    pub motor_lengths: SVector<f64, N>,
    /// dL2/dt = r qdot.
    pub motor_length_rates: SVector<f64, N>,
    pub motor_angles: SVector<f64, N>,
    pub motor_rates: SVector<f64, N>,
    /// Cable tensions (N).
    pub tensions: SVector<f64, N>,
}

/// A plant the closed loop can drive: outputs from the state, and integration over one step with inputs held.
pub trait Plant<const N: usize> {
    type State: Copy;
    /// Whether [`Plant::outputs`] depends on the input (direct feedthrough): the rigid model's tensions do.
    const OUTPUTS_DEPEND_ON_INPUT: bool;
    fn outputs(&self, state: &Self::State, input: &PlantInput<N>) -> Result<PlantOutputs<N>, ModelError>;
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        state: &mut Self::State,
        input: &PlantInput<N>,
        t: f64,
        t_end: f64,
        solver: &Solver,
        memory: &mut SolverMemory,
    ) -> Result<(), ModelError>;
}
