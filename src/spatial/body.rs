//! The platform as a rigid body with its centre of mass off the reference point P and a full inertia tensor:
//! the M(x), C(x, xdot) xdot and G(x) of the paper's eq. 1 for x in R^6, written for the twist (v, omega).
//!
//! With rho = R c the centre of mass seen from P (world frame) and I = R I_c R^T the inertia about it, Newton's
//! and Euler's laws about P give
//!   M = [[m 1, -m [rho]x], [m [rho]x, I - m [rho]x [rho]x]],
//!   C nu = [m omega x (omega x rho); omega x (I omega) + m rho x (omega x (omega x rho))],
//!   G = -[m g; rho x m g]   (g the gravity vector),
//! so that M dnu/dt + C nu + G = the wrench (force, moment about P) applied to the platform.

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

use super::rotation::skew;
use crate::error::require_positive;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// m (kg).
    pub mass: f64,
    /// c, the centre of mass in the platform frame, from P (m).
    pub centre_of_mass: Vector3<f64>,
    /// I_c, the inertia tensor about the centre of mass in the platform frame (kg m^2).
    pub inertia: Matrix3<f64>,
}

fn top(nu: &Vector6<f64>) -> Vector3<f64> {
    nu.fixed_rows::<3>(0).into_owned()
}

fn bottom(nu: &Vector6<f64>) -> Vector3<f64> {
    nu.fixed_rows::<3>(3).into_owned()
}

/// (a, b) as one 6-vector.
pub fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

impl RigidBody {
    /// A positive finite mass, a finite centre of mass, and an inertia tensor that is symmetric, positive
    /// definite and physically realisable (each principal moment at most the sum of the other two).
    pub fn validate(&self) -> Result<(), String> {
        require_positive("mass", self.mass).map_err(|e| e.to_string())?;
        if !self.centre_of_mass.iter().all(|v| v.is_finite()) {
            return Err(format!("the centre of mass {:?} is not finite", self.centre_of_mass.as_slice()));
        }
        let i = &self.inertia;
        if !i.iter().all(|v| v.is_finite()) {
            return Err("the inertia tensor has a value that is not finite".into());
        }
        let scale = i.abs().max();
        if !((i - i.transpose()).abs().max() <= 1e-12 * scale) {
            return Err(format!(
                "the inertia tensor is not symmetric: Ixy = {} but Iyx = {}, Ixz = {} but Izx = {}, Iyz = {} but Izy = {}",
                i[(0, 1)], i[(1, 0)], i[(0, 2)], i[(2, 0)], i[(1, 2)], i[(2, 1)]
            ));
        }
        let moments = i.symmetric_eigenvalues();
        let smallest = moments.min();
        if !(smallest > 1e-12 * scale) || !(scale > 0.0) {
            return Err(format!(
                "the inertia tensor is not positive definite: its principal moments are {:?} kg m^2",
                moments.as_slice()
            ));
        }
        let sum = moments.sum();
        if moments.iter().any(|&m| m > (sum - m) * (1.0 + 1e-9)) {
            return Err(format!(
                "the inertia tensor is not that of a body: a principal moment exceeds the sum of the other two ({:?} kg m^2)",
                moments.as_slice()
            ));
        }
        Ok(())
    }

    /// rho = R c and I = R I_c R^T, the two quantities every term below needs.
    fn in_world(&self, rotation: &Rotation3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        let r = rotation.matrix();
        (r * self.centre_of_mass, r * self.inertia * r.transpose())
    }

    /// M(x), symmetric positive definite.
    pub fn mass_matrix(&self, rotation: &Rotation3<f64>) -> Matrix6<f64> {
        let (rho, inertia) = self.in_world(rotation);
        let s = skew(&rho) * self.mass;
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&(inertia - s * skew(&rho)));
        m
    }

    /// C(x, nu) nu: the centrifugal and gyroscopic wrench.
    pub fn velocity_terms(&self, rotation: &Rotation3<f64>, twist: &Vector6<f64>) -> Vector6<f64> {
        let (rho, inertia) = self.in_world(rotation);
        let omega = bottom(twist);
        let centripetal = omega.cross(&omega.cross(&rho)) * self.mass;
        stack(&centripetal, &(omega.cross(&(inertia * omega)) + rho.cross(&centripetal)))
    }

    /// G(x) = -[m g; rho x m g], the load gravity puts on the left-hand side of eq. 1.
    pub fn gravity_load(&self, rotation: &Rotation3<f64>, gravity: &Vector3<f64>) -> Vector6<f64> {
        let rho = rotation * self.centre_of_mass;
        let weight = gravity * self.mass;
        -stack(&weight, &rho.cross(&weight))
    }

    /// 1/2 nu^T M nu.
    pub fn kinetic_energy(&self, rotation: &Rotation3<f64>, twist: &Vector6<f64>) -> f64 {
        0.5 * twist.dot(&(self.mass_matrix(rotation) * twist))
    }

    /// -m g . (p + rho): the potential of gravity, zero at the world origin.
    pub fn potential_energy(&self, position: &Vector3<f64>, rotation: &Rotation3<f64>, gravity: &Vector3<f64>) -> f64 {
        -self.mass * gravity.dot(&(position + rotation * self.centre_of_mass))
    }

    /// The linear momentum m v_c and the angular momentum about the centre of mass I omega (world frame).
    pub fn momentum(&self, rotation: &Rotation3<f64>, twist: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let (rho, inertia) = self.in_world(rotation);
        let omega = bottom(twist);
        ((top(twist) + omega.cross(&rho)) * self.mass, inertia * omega)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::spatial::rotation::euler_xyz_to_quaternion;

    pub(crate) fn body() -> RigidBody {
        RigidBody {
            mass: 25.0,
            centre_of_mass: Vector3::new(0.02, -0.03, 0.05),
            inertia: Matrix3::new(0.8, 0.05, -0.02, 0.05, 0.6, 0.03, -0.02, 0.03, 1.1),
        }
    }

    #[test]
    fn the_mass_matrix_is_the_kinetic_energy_of_every_particle() {
        // Eight point masses at the corners of a box, with the centre of mass off P: the kinetic energy
        // sum 1/2 m_k |v + omega x R r_k|^2 against 1/2 nu^T M nu.
        let corners: Vec<Vector3<f64>> = (0..8)
            .map(|k| Vector3::new([0.3, -0.2][k & 1], [0.25, -0.15][(k >> 1) & 1], [0.1, -0.2][(k >> 2) & 1]))
            .collect();
        let masses = [1.0, 2.0, 1.5, 0.5, 3.0, 1.0, 2.5, 0.7];
        let mass: f64 = masses.iter().sum();
        let com = corners.iter().zip(masses).map(|(r, m)| r * m).sum::<Vector3<f64>>() / mass;
        let inertia = corners
            .iter()
            .zip(masses)
            .map(|(r, m)| {
                let d = r - com;
                (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
            })
            .sum::<Matrix3<f64>>();
        let b = RigidBody { mass, centre_of_mass: com, inertia };
        b.validate().unwrap();
        let rotation = euler_xyz_to_quaternion(&Vector3::new(0.4, -0.3, 1.2)).to_rotation_matrix();
        let twist = Vector6::new(0.3, -0.2, 0.5, 1.1, -0.7, 0.4);
        let (v, omega) = (top(&twist), bottom(&twist));
        let particles: f64 =
            corners.iter().zip(masses).map(|(r, m)| 0.5 * m * (v + omega.cross(&(rotation * r))).norm_squared()).sum();
        assert!((b.kinetic_energy(&rotation, &twist) - particles).abs() < 1e-12 * particles);
        // The momenta of the particles.
        let (linear, angular) = b.momentum(&rotation, &twist);
        let c = rotation * com;
        let (mut l, mut h) = (Vector3::zeros(), Vector3::zeros());
        for (r, m) in corners.iter().zip(masses) {
            let (rr, vel) = (rotation * r, v + omega.cross(&(rotation * r)));
            l += vel * m;
            h += (rr - c).cross(&(vel * m));
        }
        assert!((linear - l).norm() < 1e-12 && (angular - h).norm() < 1e-12);
    }

    #[test]
    fn the_velocity_terms_are_the_rate_of_the_momentum_about_p() {
        // With no applied wrench, M dnu/dt = -C nu must keep d/dt (m v_c) = 0 and d/dt (I omega) = 0.
        let b = body();
        let q = euler_xyz_to_quaternion(&Vector3::new(0.2, 0.1, -0.4));
        let twist = Vector6::new(0.1, 0.2, -0.3, 0.9, -1.3, 0.6);
        let accel = b
            .mass_matrix(&q.to_rotation_matrix())
            .cholesky()
            .unwrap()
            .solve(&(-b.velocity_terms(&q.to_rotation_matrix(), &twist)));
        let h = 1e-6;
        let at = |s: f64| {
            let omega = bottom(&twist);
            let rot = (nalgebra::UnitQuaternion::from_scaled_axis(omega * s) * q).to_rotation_matrix();
            b.momentum(&rot, &(twist + accel * s))
        };
        let ((l1, h1), (l0, h0)) = (at(h), at(-h));
        assert!(((l1 - l0) / (2.0 * h)).norm() < 1e-7, "{}", (l1 - l0) / (2.0 * h));
        assert!(((h1 - h0) / (2.0 * h)).norm() < 1e-7, "{}", (h1 - h0) / (2.0 * h));
    }

    #[test]
    fn bodies_that_cannot_exist_are_refused() {
        let mut b = body();
        b.mass = -1.0;
        assert!(b.validate().unwrap_err().contains("mass"));
        let mut b = body();
        b.inertia[(0, 1)] = 0.2;
        assert!(b.validate().unwrap_err().contains("not symmetric"));
        let mut b = body();
        b.inertia = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -0.1));
        assert!(b.validate().unwrap_err().contains("not positive definite"));
        let mut b = body();
        b.inertia = Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 1.0));
        assert!(b.validate().unwrap_err().contains("not that of a body"));
    }
}
