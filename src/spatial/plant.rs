//! The elastic-cable spatial robot, eqs. 10-11 for x in R^6 with the twist nu = (v, omega):
//!   M(x) dnu/dt + C(x, nu) nu + G(x) + F_d nu + T_d = -J^T tau,   I_m,i qdd_i + D_i qdot_i + r_i tau_i' = u_i,
//! with L2 = L0 + r q, tau_i = K_i (L1_i - L2_i) + c_i (dL1_i/dt - dL2_i/dt) for a taut cable (c_i = 0 is the
//! paper's spring; a unilateral cable carries no tension while slack and never pushes), and the orientation
//! integrated as a quaternion, dq/dt = (0, omega) q / 2.

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector6};

use super::body::{stack, RigidBody};
use super::kinematics::{SpatialGeometry, SpatialKinematics};
use super::rotation::{quaternion_rate, SpatialPose};
use crate::error::{require_non_negative, require_positive, ModelError};
use crate::integrate::{advance, OdeState, OdeSystem, Solver, SolverMemory};
use crate::plant::CableModel;

/// Physical constants of a spatial robot: every cable and drum may differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialPlantParams<const N: usize> {
    pub geometry: SpatialGeometry<N>,
    pub body: RigidBody,
    /// The gravity vector in the world frame (m/s^2), e.g. (0, 0, -9.81).
    pub gravity: Vector3<f64>,
    /// K_i, axial stiffness of each cable (N/m).
    pub stiffness: SVector<f64, N>,
    /// c_i, axial damping of each cable (N s/m); 0 in the paper.
    pub cable_damping: SVector<f64, N>,
    /// r_i, drum radius (m).
    pub drum_radius: SVector<f64, N>,
    /// I_m,i, drum and motor inertia (kg m^2).
    pub motor_inertia: SVector<f64, N>,
    /// D_i, viscous damping of each drum (N m s/rad).
    pub motor_damping: SVector<f64, N>,
    /// F_d, viscous friction on the twist (v, omega).
    pub viscous_friction: Vector6<f64>,
    /// The pose at which q = 0 (L2 = L1): L0 = L1(home).
    pub home: SpatialPose,
    pub cable_model: CableModel,
}

const CABLE_FIELDS: [&str; 5] = ["stiffness", "cable damping", "drum radius", "motor inertia", "motor damping"];

impl<const N: usize> SpatialPlantParams<N> {
    pub fn validate(&self) -> Result<(), ModelError> {
        self.body.validate().map_err(ModelError::InvalidGeometry)?;
        for k in 0..3 {
            crate::error::require_finite("gravity", self.gravity[k])?;
        }
        for i in 0..N {
            let values = [
                self.stiffness[i],
                self.cable_damping[i],
                self.drum_radius[i],
                self.motor_inertia[i],
                self.motor_damping[i],
            ];
            for (k, (&name, &value)) in CABLE_FIELDS.iter().zip(values.iter()).enumerate() {
                let positive = matches!(k, 0 | 2 | 3);
                let check = if positive { require_positive(name, value) } else { require_non_negative(name, value) };
                check.map_err(|e| ModelError::InvalidGeometry(format!("cable {}: {e}", i + 1)))?;
            }
        }
        for k in 0..6 {
            require_non_negative("viscous friction Fd", self.viscous_friction[k])?;
        }
        Ok(())
    }
}

/// How fast a quaternion off unit norm is pulled back (1/s): dq/dt gains k (1 - |q|^2) q, which is zero on the unit
/// sphere, so the motion is unchanged. Without it |q| is a conserved quantity of the equations (every use
/// normalises q, so nothing depends on it): a zero eigenvalue of every linearization, which no stability verdict
/// could get past. With it that direction decays at 2k = 100 1/s: faster than the motion's slow modes (so it never
/// decides a verdict) and slower than the cable-drum modes (so it adds no stiffness).
pub const QUATERNION_NORM_RATE: f64 = 50.0;

/// (p, q, v, omega, motor angles, motor rates). The quaternion is kept as integrated (its norm drifts only by
/// rounding and the solver's error, and is pulled back at [`QUATERNION_NORM_RATE`]); every use normalises it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialState<const N: usize> {
    pub position: Vector3<f64>,
    pub orientation: Quaternion<f64>,
    pub velocity: Vector3<f64>,
    pub angular_velocity: Vector3<f64>,
    pub motor_angles: SVector<f64, N>,
    pub motor_rates: SVector<f64, N>,
}

impl<const N: usize> SpatialState<N> {
    pub fn pose(&self) -> SpatialPose {
        SpatialPose { position: self.position, orientation: UnitQuaternion::new_normalize(self.orientation) }
    }

    pub fn twist(&self) -> Vector6<f64> {
        stack(&self.velocity, &self.angular_velocity)
    }
}

impl<const N: usize> OdeState for SpatialState<N> {
    fn axpy(&mut self, a: f64, d: &Self) {
        self.position.axpy(a, &d.position, 1.0);
        self.orientation.coords.axpy(a, &d.orientation.coords, 1.0);
        self.velocity.axpy(a, &d.velocity, 1.0);
        self.angular_velocity.axpy(a, &d.angular_velocity, 1.0);
        self.motor_angles.axpy(a, &d.motor_angles, 1.0);
        self.motor_rates.axpy(a, &d.motor_rates, 1.0);
    }
    fn parts(&self) -> impl Iterator<Item = &[f64]> + '_ {
        [
            self.position.as_slice(),
            self.orientation.coords.as_slice(),
            self.velocity.as_slice(),
            self.angular_velocity.as_slice(),
            self.motor_angles.as_slice(),
            self.motor_rates.as_slice(),
        ]
        .into_iter()
    }
}

/// The inputs, held over one communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInput<const N: usize> {
    /// u, motor torques (N m); holding cable i at tension tau takes u_i = -r_i tau.
    pub torques: SVector<f64, N>,
    /// T_d, the disturbance wrench on the left of eq. 10 (force, moment about P).
    pub disturbance: Vector6<f64>,
}

/// The cables at one state: the kinematics, L1dot, L2, L2dot and the tensions.
#[derive(Debug, Clone, Copy)]
pub struct CableState<const N: usize> {
    pub kinematics: SpatialKinematics<N>,
    pub cable_length_rates: SVector<f64, N>,
    pub motor_lengths: SVector<f64, N>,
    pub motor_length_rates: SVector<f64, N>,
    pub tensions: SVector<f64, N>,
}

#[derive(Debug, Clone, Copy)]
pub struct SpatialElasticPlant<const N: usize> {
    params: SpatialPlantParams<N>,
    home_lengths: SVector<f64, N>,
}

impl<const N: usize> SpatialElasticPlant<N> {
    pub fn new(params: SpatialPlantParams<N>) -> Result<Self, ModelError> {
        params.validate()?;
        let home = SpatialKinematics::at(&params.geometry, &params.home)?;
        Ok(SpatialElasticPlant { params, home_lengths: home.cable_lengths })
    }

    pub fn params(&self) -> &SpatialPlantParams<N> {
        &self.params
    }

    /// L0 = L1 at the home pose.
    pub fn home_lengths(&self) -> &SVector<f64, N> {
        &self.home_lengths
    }

    /// Everything about the cables at a state.
    pub fn cables(&self, state: &SpatialState<N>) -> Result<CableState<N>, ModelError> {
        let p = &self.params;
        let kinematics = SpatialKinematics::at(&p.geometry, &state.pose())?;
        let cable_length_rates = kinematics.jacobian * state.twist();
        let motor_lengths = self.home_lengths + state.motor_angles.component_mul(&p.drum_radius);
        let motor_length_rates = state.motor_rates.component_mul(&p.drum_radius);
        let tensions = SVector::from_fn(|i, _| {
            let stretch = kinematics.cable_lengths[i] - motor_lengths[i];
            let rate = cable_length_rates[i] - motor_length_rates[i];
            let tension = p.stiffness[i] * stretch + p.cable_damping[i] * rate;
            match p.cable_model {
                CableModel::Bilateral => tension,
                CableModel::Unilateral if stretch > 0.0 => tension.max(0.0),
                CableModel::Unilateral => 0.0,
            }
        });
        Ok(CableState { kinematics, cable_length_rates, motor_lengths, motor_length_rates, tensions })
    }

    /// d/dt of the state with the inputs held.
    pub fn derivative(&self, state: &SpatialState<N>, input: &SpatialInput<N>) -> Result<SpatialState<N>, ModelError> {
        let p = &self.params;
        let cables = self.cables(state)?;
        let rotation = &cables.kinematics.rotation;
        let twist = state.twist();
        let load = p.body.velocity_terms(rotation, &twist)
            + p.body.gravity_load(rotation, &p.gravity)
            + p.viscous_friction.component_mul(&twist)
            + input.disturbance;
        let force = -(cables.kinematics.jacobian.transpose() * cables.tensions) - load;
        let accel = p
            .body
            .mass_matrix(rotation)
            .cholesky()
            .ok_or_else(|| ModelError::InvalidGeometry("the mass matrix is not positive definite".into()))?
            .solve(&force);
        let motor_accel = (input.torques - state.motor_rates.component_mul(&p.motor_damping)
            + cables.tensions.component_mul(&p.drum_radius))
        .component_div(&p.motor_inertia);
        Ok(SpatialState {
            position: state.velocity,
            orientation: quaternion_rate(&state.orientation, &state.angular_velocity)
                + state.orientation * (QUATERNION_NORM_RATE * (1.0 - state.orientation.norm_squared())),
            velocity: accel.fixed_rows::<3>(0).into_owned(),
            angular_velocity: accel.fixed_rows::<3>(3).into_owned(),
            motor_angles: state.motor_rates,
            motor_rates: motor_accel,
        })
    }

    /// Kinetic (platform and drums) + elastic + gravitational energy.
    pub fn energy(&self, state: &SpatialState<N>) -> Result<f64, ModelError> {
        let p = &self.params;
        let cables = self.cables(state)?;
        let rotation = &cables.kinematics.rotation;
        let elastic: f64 = (0..N)
            .map(|i| {
                let s = cables.kinematics.cable_lengths[i] - cables.motor_lengths[i];
                let s = if p.cable_model == CableModel::Unilateral { s.max(0.0) } else { s };
                0.5 * p.stiffness[i] * s * s
            })
            .sum();
        let drums = 0.5 * state.motor_rates.component_mul(&state.motor_rates).dot(&p.motor_inertia);
        Ok(p.body.kinetic_energy(rotation, &state.twist())
            + drums
            + elastic
            + p.body.potential_energy(&state.position, rotation, &p.gravity))
    }

    /// At rest at `pose` with the cables at `tensions` (L2 = L1 - tau / K), and the torques u = -r tau that hold
    /// the drums still. The platform is in equilibrium when J^T tau = -G (a test checks it).
    pub fn holding_state(
        &self,
        pose: &SpatialPose,
        tensions: &SVector<f64, N>,
    ) -> Result<(SpatialState<N>, SVector<f64, N>), ModelError> {
        let p = &self.params;
        let kin = SpatialKinematics::at(&p.geometry, pose)?;
        let motor_lengths = kin.cable_lengths - tensions.component_div(&p.stiffness);
        let state = SpatialState {
            position: pose.position,
            orientation: *pose.orientation.quaternion(),
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            motor_angles: (motor_lengths - self.home_lengths).component_div(&p.drum_radius),
            motor_rates: SVector::zeros(),
        };
        Ok((state, -tensions.component_mul(&p.drum_radius)))
    }

    /// Integrates from `t` to `t_end` with the inputs held, then normalises the quaternion.
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &self,
        state: &mut SpatialState<N>,
        input: &SpatialInput<N>,
        t: f64,
        t_end: f64,
        solver: &Solver,
        memory: &mut SolverMemory,
    ) -> Result<(), ModelError> {
        if !(input.torques.iter().all(|v| v.is_finite()) && input.disturbance.iter().all(|v| v.is_finite())) {
            return Err(ModelError::NonFinite { what: "the plant input (u or Td)".into(), time: t });
        }
        advance(&HeldInput { plant: self, input }, solver, memory, t, state, t_end)?;
        state.orientation = state.orientation.normalize();
        Ok(())
    }
}

struct HeldInput<'a, const N: usize> {
    plant: &'a SpatialElasticPlant<N>,
    input: &'a SpatialInput<N>,
}

impl<const N: usize> OdeSystem for HeldInput<'_, N> {
    type State = SpatialState<N>;
    fn derivative(&self, _t: f64, y: &SpatialState<N>) -> Result<SpatialState<N>, ModelError> {
        self.plant.derivative(y, self.input)
    }
}

#[cfg(test)]
mod tests;
