//! Orientation: unit quaternions for the state, CASPR's XYZ Euler angles for people, and the orientation error
//! the controller uses.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Position of the platform's reference point and its orientation (platform frame to world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialPose {
    pub position: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

impl SpatialPose {
    pub fn identity() -> Self {
        SpatialPose { position: Vector3::zeros(), orientation: UnitQuaternion::identity() }
    }

    /// From a position and CASPR's `SPATIAL_EULER_XYZ` angles (alpha, beta, gamma).
    pub fn from_euler_xyz(position: Vector3<f64>, angles: Vector3<f64>) -> Self {
        SpatialPose { position, orientation: euler_xyz_to_quaternion(&angles) }
    }
}

/// [a]x, the matrix of the cross product a x (.).
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// R = R_x(alpha) R_y(beta) R_z(gamma), CASPR's `SPATIAL_EULER_XYZ` (intrinsic x-y-z), as a unit quaternion.
pub fn euler_xyz_to_quaternion(angles: &Vector3<f64>) -> UnitQuaternion<f64> {
    let qx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angles.x);
    let qy = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angles.y);
    let qz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angles.z);
    qx * qy * qz
}

/// The angles (alpha, beta, gamma) of R = R_x(alpha) R_y(beta) R_z(gamma), with beta in [-pi/2, pi/2]; at
/// beta = +-pi/2 (gimbal lock) alpha + -gamma alone is defined and gamma = 0 is returned.
pub fn quaternion_to_euler_xyz(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let r = q.to_rotation_matrix().into_inner();
    let beta = r[(0, 2)].clamp(-1.0, 1.0).asin();
    if r[(0, 2)].abs() < 1.0 - 1e-12 {
        Vector3::new((-r[(1, 2)]).atan2(r[(2, 2)]), beta, (-r[(0, 1)]).atan2(r[(0, 0)]))
    } else {
        // R = R_x(alpha +- gamma) R_y(+-pi/2): the first column's lower entries hold the sum or difference.
        Vector3::new(r[(2, 1)].atan2(r[(1, 1)]), beta, 0.0)
    }
}

/// The angular velocity (world frame) of R = R_x(alpha) R_y(beta) R_z(gamma) whose angles change at `rates`:
/// omega = alpha' e_x + beta' R_x(alpha) e_y + gamma' R_x(alpha) R_y(beta) e_z.
pub fn euler_xyz_angular_velocity(angles: &Vector3<f64>, rates: &Vector3<f64>) -> Vector3<f64> {
    let qx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angles.x);
    let qxy = qx * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angles.y);
    Vector3::x() * rates.x + qx * Vector3::y() * rates.y + qxy * Vector3::z() * rates.z
}

/// dq/dt = (0, omega) q / 2 for an angular velocity omega in the world frame, as a plain quaternion (its norm is
/// not 1: it is a rate).
pub fn quaternion_rate(q: &Quaternion<f64>, omega: &Vector3<f64>) -> Quaternion<f64> {
    Quaternion::from_imag(*omega) * q * 0.5
}

/// The orientation error of the controller: the rotation vector (axis times angle, in the world frame, angle in
/// [0, pi]) of R_d R^T, the rotation that takes the actual orientation to the desired one. For small errors it is
/// the difference of the angles about the world axes, so that the planar case is e_phi = phi_d - phi.
pub fn orientation_error(desired: &UnitQuaternion<f64>, actual: &UnitQuaternion<f64>) -> Vector3<f64> {
    (desired * actual.inverse()).scaled_axis()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rx(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    }
    fn ry(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    }
    fn rz(a: f64) -> Matrix3<f64> {
        let (s, c) = a.sin_cos();
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }

    #[test]
    fn euler_xyz_is_the_product_of_the_three_elementary_rotations_and_round_trips() {
        for angles in [
            Vector3::new(0.3, -0.2, 1.1),
            Vector3::new(-2.9, 1.2, -0.4),
            Vector3::new(0.0, 0.0, 3.0),
            Vector3::new(1.0, -1.5, 2.0),
        ] {
            let q = euler_xyz_to_quaternion(&angles);
            let expected = rx(angles.x) * ry(angles.y) * rz(angles.z);
            assert!((q.to_rotation_matrix().into_inner() - expected).abs().max() < 1e-15);
            let back = quaternion_to_euler_xyz(&q);
            assert!((back - angles).abs().max() < 1e-12, "{angles} -> {back}");
        }
        // Gimbal lock: the rotation is still reproduced.
        let q = euler_xyz_to_quaternion(&Vector3::new(0.4, std::f64::consts::FRAC_PI_2, 0.3));
        let back = euler_xyz_to_quaternion(&quaternion_to_euler_xyz(&q));
        assert!(q.angle_to(&back) < 1e-7);
    }

    #[test]
    fn the_quaternion_rate_is_the_derivative_of_the_rotation() {
        let q = euler_xyz_to_quaternion(&Vector3::new(0.3, -0.7, 0.2));
        let omega = Vector3::new(0.5, -1.2, 0.8);
        let h = 1e-6;
        // R(t + h) = exp([omega]x h) R(t): a rotation by omega h in the world frame.
        let ahead = UnitQuaternion::from_scaled_axis(omega * h) * q;
        let behind = UnitQuaternion::from_scaled_axis(-omega * h) * q;
        let fd = (ahead.into_inner() - behind.into_inner()) / (2.0 * h);
        let rate = quaternion_rate(q.quaternion(), &omega);
        assert!((fd.coords - rate.coords).abs().max() < 1e-9);
        // d|q|^2/dt = 0: the rate is orthogonal to q.
        assert!(q.coords.dot(&rate.coords).abs() < 1e-16);
    }

    #[test]
    fn the_angular_velocity_of_changing_euler_angles_is_that_of_the_rotation() {
        let (angles, rates) = (Vector3::new(0.4, -0.6, 1.1), Vector3::new(0.3, -0.8, 0.5));
        let h = 1e-6;
        let ahead = euler_xyz_to_quaternion(&(angles + rates * h));
        let behind = euler_xyz_to_quaternion(&(angles - rates * h));
        // exp([omega]x 2h) = R(t + h) R(t - h)^T
        let fd = (ahead * behind.inverse()).scaled_axis() / (2.0 * h);
        assert!((fd - euler_xyz_angular_velocity(&angles, &rates)).amax() < 1e-9);
    }

    #[test]
    fn the_orientation_error_is_the_rotation_vector_that_takes_actual_to_desired() {
        let actual = euler_xyz_to_quaternion(&Vector3::new(0.1, 0.2, -0.3));
        let e = Vector3::new(0.02, -0.05, 0.01);
        let desired = UnitQuaternion::from_scaled_axis(e) * actual;
        assert!((orientation_error(&desired, &actual) - e).abs().max() < 1e-15);
        // About z alone it is the planar error phi_d - phi.
        let (a, d) =
            (UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5));
        assert!((orientation_error(&d, &a) - Vector3::new(0.0, 0.0, 0.2)).norm() < 1e-15);
        assert_eq!(skew(&e) * actual.axis().unwrap().into_inner(), e.cross(&actual.axis().unwrap()));
    }
}
