//! Cable vectors, lengths and the Jacobian of a spatial robot: L1_i = |A_i - p - R b_i|, dL1/dt = J (v, omega).

use nalgebra::{Rotation3, SMatrix, SVector, Vector3, Vector6};

use super::rotation::SpatialPose;
use crate::error::ModelError;

/// Base anchors A_i (world frame) and attachment points b_i (platform frame, from the reference point P).
/// Built only through [`SpatialGeometry::new`], which checks what the geometry alone decides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialGeometry<const N: usize> {
    anchors: [Vector3<f64>; N],
    attachments: [Vector3<f64>; N],
}

impl<const N: usize> SpatialGeometry<N> {
    /// Finite coordinates and, at the identity pose, no cable of zero length. Whether the cables can hold the
    /// platform (a Jacobian of full rank, and fully constrained or suspended under gravity) needs the body and the
    /// home pose too: the robot description checks it.
    pub fn new(anchors: [Vector3<f64>; N], attachments: [Vector3<f64>; N]) -> Result<Self, ModelError> {
        for i in 0..N {
            if !(anchors[i].iter().chain(attachments[i].iter()).all(|v| v.is_finite())) {
                return Err(ModelError::InvalidGeometry(format!(
                    "anchor A_{n} = {:?} or attachment b_{n} = {:?} is not finite",
                    anchors[i].as_slice(),
                    attachments[i].as_slice(),
                    n = i + 1
                )));
            }
        }
        let geometry = SpatialGeometry { anchors, attachments };
        SpatialKinematics::at(&geometry, &SpatialPose::identity())?;
        Ok(geometry)
    }

    pub fn anchors(&self) -> &[Vector3<f64>; N] {
        &self.anchors
    }

    pub fn attachments(&self) -> &[Vector3<f64>; N] {
        &self.attachments
    }
}

/// Everything about the cables that depends on the pose alone. Plain values, no allocation.
#[derive(Debug, Clone, Copy)]
pub struct SpatialKinematics<const N: usize> {
    /// R, platform frame to world frame.
    pub rotation: Rotation3<f64>,
    /// R b_i: attachment points in the world frame, relative to P.
    pub rotated_attachments: [Vector3<f64>; N],
    /// u_i = l_i / L1_i, from the platform towards the anchor.
    pub unit_vectors: [Vector3<f64>; N],
    /// L1_i = |A_i - p - R b_i|.
    pub cable_lengths: SVector<f64, N>,
    /// Rows J_i = -[u_i^T, ((R b_i) x u_i)^T], so that dL1/dt = J (v, omega) and the cables' wrench on the
    /// platform is -J^T tau.
    pub jacobian: SMatrix<f64, N, 6>,
}

#[cold]
#[inline(never)]
fn zero_length(i: usize, pose: &SpatialPose) -> ModelError {
    ModelError::InvalidGeometry(format!(
        "cable {} has zero length at position {:?}: its attachment point lies on its anchor",
        i + 1,
        pose.position.as_slice()
    ))
}

impl<const N: usize> SpatialKinematics<N> {
    /// Cable geometry at a pose. Fails only when a cable has zero length.
    pub fn at(geometry: &SpatialGeometry<N>, pose: &SpatialPose) -> Result<Self, ModelError> {
        let rotation = pose.orientation.to_rotation_matrix();
        let mut rotated_attachments = [Vector3::zeros(); N];
        let mut unit_vectors = [Vector3::zeros(); N];
        let mut cable_lengths = SVector::<f64, N>::zeros();
        let mut jacobian = SMatrix::<f64, N, 6>::zeros();
        for i in 0..N {
            let rb = rotation * geometry.attachments[i];
            let l = geometry.anchors[i] - pose.position - rb;
            let length = l.norm();
            if !(length > 1e-12) {
                return Err(zero_length(i, pose));
            }
            let u = l / length;
            let moment = rb.cross(&u);
            rotated_attachments[i] = rb;
            unit_vectors[i] = u;
            cable_lengths[i] = length;
            for k in 0..3 {
                jacobian[(i, k)] = -u[k];
                jacobian[(i, 3 + k)] = -moment[k];
            }
        }
        Ok(SpatialKinematics { rotation, rotated_attachments, unit_vectors, cable_lengths, jacobian })
    }

    /// dJ/dt along the twist (v, omega).
    pub fn jacobian_dot(&self, twist: &Vector6<f64>) -> SMatrix<f64, N, 6> {
        let v = twist.fixed_rows::<3>(0).into_owned();
        let omega = twist.fixed_rows::<3>(3).into_owned();
        let mut jdot = SMatrix::<f64, N, 6>::zeros();
        for i in 0..N {
            let (u, rb) = (self.unit_vectors[i], self.rotated_attachments[i]);
            let rb_dot = omega.cross(&rb);
            let l_dot = -v - rb_dot;
            // Only the component of l_dot normal to the cable turns u.
            let u_dot = (l_dot - u * u.dot(&l_dot)) / self.cable_lengths[i];
            let moment_dot = rb_dot.cross(&u) + rb.cross(&u_dot);
            for k in 0..3 {
                jdot[(i, k)] = -u_dot[k];
                jdot[(i, 3 + k)] = -moment_dot[k];
            }
        }
        jdot
    }
}

/// J^+ = J (J^T J)^-1, the pseudo-inverse of J^T (J^T J^+ = I; J^+ w is the least-norm t with J^T t = w), or
/// `None` where J^T J is not positive definite to working precision (its Cholesky pivots against its scale).
pub fn pseudo_inverse<const N: usize, const D: usize>(jacobian: &SMatrix<f64, N, D>) -> Option<SMatrix<f64, N, D>> {
    let gram = jacobian.transpose() * jacobian;
    let scale = gram.diagonal().max();
    if !(scale > 0.0) {
        return None;
    }
    let cholesky = gram.cholesky()?;
    let l = cholesky.l_dirty();
    let smallest_pivot = (0..D).map(|k| l[(k, k)] * l[(k, k)]).fold(f64::INFINITY, f64::min);
    if !(smallest_pivot > 1e-12 * scale) {
        return None;
    }
    Some(jacobian * cholesky.inverse())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::spatial::rotation::quaternion_rate;
    use nalgebra::UnitQuaternion;

    /// A box frame 4 x 3 x 2 m with eight crossed cables to a 0.3 m platform (IPAnema-like).
    pub(crate) fn box_geometry() -> SpatialGeometry<8> {
        let (a, b, c) = (2.0, 1.5, 1.0);
        let (p, q, r) = (0.15, 0.1, 0.05);
        let anchors =
            [[-a, -b, c], [a, -b, c], [a, b, c], [-a, b, c], [-a, -b, -c], [a, -b, -c], [a, b, -c], [-a, b, -c]]
                .map(Vector3::from);
        let attachments =
            [[-p, q, r], [p, -q, r], [p, q, r], [-p, -q, r], [-p, -q, -r], [p, q, -r], [p, -q, -r], [-p, q, -r]]
                .map(Vector3::from);
        SpatialGeometry::new(anchors, attachments).unwrap()
    }

    fn pose() -> SpatialPose {
        SpatialPose::from_euler_xyz(Vector3::new(0.2, -0.1, 0.15), Vector3::new(0.1, -0.2, 0.3))
    }

    /// The pose after a short motion along a twist: p + v h, exp([omega]x h) R.
    fn moved(pose: &SpatialPose, twist: &Vector6<f64>, h: f64) -> SpatialPose {
        let v = twist.fixed_rows::<3>(0).into_owned();
        let omega = twist.fixed_rows::<3>(3).into_owned();
        SpatialPose {
            position: pose.position + v * h,
            orientation: UnitQuaternion::from_scaled_axis(omega * h) * pose.orientation,
        }
    }

    #[test]
    fn the_jacobian_is_the_derivative_of_the_cable_lengths_along_any_twist() {
        let g = box_geometry();
        let x = pose();
        let kin = SpatialKinematics::at(&g, &x).unwrap();
        let h = 1e-6;
        for twist in [
            Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            Vector6::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0),
            Vector6::new(0.3, -0.5, 0.2, 0.7, -0.4, 0.9),
        ] {
            let ahead = SpatialKinematics::at(&g, &moved(&x, &twist, h)).unwrap();
            let behind = SpatialKinematics::at(&g, &moved(&x, &twist, -h)).unwrap();
            let fd = (ahead.cable_lengths - behind.cable_lengths) / (2.0 * h);
            assert!((fd - kin.jacobian * twist).abs().max() < 1e-8, "{twist}");
            let jdot_fd = (ahead.jacobian - behind.jacobian) / (2.0 * h);
            assert!((jdot_fd - kin.jacobian_dot(&twist)).abs().max() < 1e-8, "{twist}");
        }
    }

    #[test]
    fn the_quaternion_rate_moves_the_pose_as_the_twist_says() {
        // Integrating dq/dt = omega q / 2 by a small Euler step gives the same lengths as the exact rotation.
        let g = box_geometry();
        let x = pose();
        let omega = Vector3::new(0.2, 0.5, -0.3);
        let h = 1e-7;
        let q = x.orientation.into_inner() + quaternion_rate(x.orientation.quaternion(), &omega) * h;
        let euler_step = SpatialPose { position: x.position, orientation: UnitQuaternion::new_normalize(q) };
        let exact = moved(&x, &Vector6::new(0.0, 0.0, 0.0, omega.x, omega.y, omega.z), h);
        let (a, b) = (SpatialKinematics::at(&g, &euler_step).unwrap(), SpatialKinematics::at(&g, &exact).unwrap());
        assert!((a.cable_lengths - b.cable_lengths).abs().max() < 1e-13);
    }

    #[test]
    fn the_pseudo_inverse_solves_jt_t_equal_w_and_a_degenerate_geometry_has_none() {
        let g = box_geometry();
        let kin = SpatialKinematics::at(&g, &pose()).unwrap();
        let pinv = pseudo_inverse(&kin.jacobian).unwrap();
        assert!((kin.jacobian.transpose() * pinv - SMatrix::<f64, 6, 6>::identity()).abs().max() < 1e-12);
        // Every attachment at P: no cable exerts a moment, J^T loses rank.
        let point = SpatialGeometry::new(*g.anchors(), [Vector3::zeros(); 8]).unwrap();
        let kin = SpatialKinematics::at(&point, &SpatialPose::identity()).unwrap();
        assert!(pseudo_inverse(&kin.jacobian).is_none());
    }

    #[test]
    fn bad_geometries_are_refused_naming_the_cable() {
        let g = box_geometry();
        let mut attachments = *g.attachments();
        attachments[2] = g.anchors()[2];
        let err = SpatialGeometry::new(*g.anchors(), attachments).unwrap_err().to_string();
        assert!(err.contains("cable 3 has zero length"), "{err}");
        let mut anchors = *g.anchors();
        anchors[5].y = f64::NAN;
        let err = SpatialGeometry::new(anchors, *g.attachments()).unwrap_err().to_string();
        assert!(err.contains("A_6"), "{err}");
    }
}
