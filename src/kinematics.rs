//! Cable vectors and lengths, the Jacobian J (dL1/dt = J xdot), its time derivative, and the null vector of J^T.

use nalgebra::{Matrix2, SMatrix, SVector, Vector2, Vector3};

use crate::error::ModelError;

/// Where the cables are fixed: base anchors A_i (world frame) and attachment points b_i (platform frame).
/// [`crate::geometry::Geometry`] is the validated implementation; kinematics needs only these points, so it
/// does not depend on how a geometry is built or checked (which itself uses kinematics).
pub trait CablePoints<const N: usize> {
    /// A_i, 0-based.
    fn anchor(&self, i: usize) -> Vector2<f64>;
    /// b_i, 0-based.
    fn attachment(&self, i: usize) -> Vector2<f64>;
}

/// Rotation of the platform frame by phi.
pub fn rotation(phi: f64) -> Matrix2<f64> {
    let (s, c) = phi.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// The planar cross product a_x b_y - a_y b_x.
pub fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// a rotated by +90 degrees: the derivative of R(phi) a is omega * perp(R(phi) a).
fn perp(a: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-a.y, a.x)
}

/// The error of a cable of zero length; out of line, so that the loop that computes the cables stays small.
#[cold]
#[inline(never)]
fn zero_length(i: usize, pose: &Vector3<f64>) -> ModelError {
    ModelError::InvalidGeometry(format!(
        "cable {} has zero length at pose ({}, {}, {}): its attachment point lies on its anchor",
        i + 1,
        pose.x,
        pose.y,
        pose.z
    ))
}

/// Everything about the cables that depends on the pose alone. Plain values, no allocation.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics<const N: usize> {
    /// R(phi) b_i: attachment points in the world frame, relative to P.
    pub rotated_attachments: [Vector2<f64>; N],
    /// Unit vectors u_i = l_i / L1_i, pointing from the platform to the anchor.
    pub unit_vectors: [Vector2<f64>; N],
    /// L1_i = |A_i - P - R(phi) b_i|.
    pub cable_lengths: SVector<f64, N>,
    /// Rows J_i = -[u_i^T, (R b_i) x u_i], so that dL1/dt = J xdot.
    pub jacobian: SMatrix<f64, N, 3>,
}

impl<const N: usize> Kinematics<N> {
    /// Cable geometry at pose x = (x_P, y_P, phi). Fails only when a cable has zero length.
    pub fn at(geometry: &impl CablePoints<N>, pose: &Vector3<f64>) -> Result<Self, ModelError> {
        let rot = rotation(pose.z);
        let p = Vector2::new(pose.x, pose.y);
        let mut rotated_attachments = [Vector2::zeros(); N];
        let mut unit_vectors = [Vector2::zeros(); N];
        let mut cable_lengths = SVector::<f64, N>::zeros();
        let mut jacobian = SMatrix::<f64, N, 3>::zeros();
        for i in 0..N {
            let rb = rot * geometry.attachment(i);
            let l = geometry.anchor(i) - p - rb;
            let length = l.norm();
            if !(length > 1e-12) {
                return Err(zero_length(i, pose));
            }
            let u = l / length;
            rotated_attachments[i] = rb;
            unit_vectors[i] = u;
            cable_lengths[i] = length;
            jacobian[(i, 0)] = -u.x;
            jacobian[(i, 1)] = -u.y;
            jacobian[(i, 2)] = -cross2(&rb, &u);
        }
        Ok(Kinematics { rotated_attachments, unit_vectors, cable_lengths, jacobian })
    }

    /// dJ/dt along the pose rate xdot = (vx, vy, omega).
    pub fn jacobian_dot(&self, pose_rate: &Vector3<f64>) -> SMatrix<f64, N, 3> {
        let v = Vector2::new(pose_rate.x, pose_rate.y);
        let omega = pose_rate.z;
        let mut jdot = SMatrix::<f64, N, 3>::zeros();
        for i in 0..N {
            let u = self.unit_vectors[i];
            let rb = self.rotated_attachments[i];
            let rb_dot = perp(&rb) * omega;
            let l_dot = -v - rb_dot;
            // Only the component of l_dot normal to the cable turns u.
            let u_dot = (l_dot - u * u.dot(&l_dot)) / self.cable_lengths[i];
            jdot[(i, 0)] = -u_dot.x;
            jdot[(i, 1)] = -u_dot.y;
            jdot[(i, 2)] = -(cross2(&rb_dot, &u) + cross2(&rb, &u_dot));
        }
        jdot
    }

    /// (J^T J)^-1, or `None` where J loses rank (checked against the scale of J^T J).
    fn gram_inverse(&self) -> Option<nalgebra::Matrix3<f64>> {
        let gram = self.jacobian.transpose() * self.jacobian;
        // For a symmetric positive semi-definite 3x3 matrix, det / trace^3 bounds lambda_min / lambda_max from
        // both sides up to constants, so this is a scale-free rank test without an eigen-decomposition.
        let trace = gram.trace();
        let det = gram.determinant();
        if !(trace > 0.0) || !(det > 1e-12 * trace * trace * trace) {
            return None;
        }
        gram.try_inverse()
    }

    /// J^+ = J (J^T J)^-1, the pseudo-inverse of J^T: J^T J^+ = I and J^+ w is the minimum-norm t with J^T t = w.
    pub fn pseudo_inverse(&self) -> Option<SMatrix<f64, N, 3>> {
        self.gram_inverse().map(|g| self.jacobian * g)
    }

    /// The unit vector of the null space of J^T closest to all-ones: n = (I - J J^+T) 1, normalised.
    /// For N = 4 it spans the null space; its sum is |n_unnormalised|^2 >= 0, so it is signed positive.
    pub fn null_vector(&self) -> Option<SVector<f64, N>> {
        let pinv = self.pseudo_inverse()?;
        let ones = SVector::<f64, N>::repeat(1.0);
        let n = ones - pinv * (self.jacobian.transpose() * ones);
        let norm = n.norm();
        if norm > 1e-9 {
            Some(n / norm)
        } else {
            None
        }
    }

    /// The derivatives of J^+ and of the null vector n along a pose direction `dpose` (J moves as
    /// [`Kinematics::jacobian_dot`] says with `dpose` for the rate): d(J^+) = dJ G + J dG with G = (J^T J)^-1 and
    /// dG = -G (dJ^T J + J^T dJ) G; n = m / |m| with m = 1 - J^+ J^T 1, so dn = (dm - n (n . dm)) / |m|. None where
    /// J^+ or n is (see [`Kinematics::null_vector`]).
    pub fn pseudo_inverse_and_null_derivatives(
        &self,
        dpose: &Vector3<f64>,
    ) -> Option<(SMatrix<f64, N, 3>, SVector<f64, N>)> {
        let g = self.gram_inverse()?;
        let j = &self.jacobian;
        let dj = self.jacobian_dot(dpose);
        let dg = -g * (dj.transpose() * j + j.transpose() * dj) * g;
        let pinv = j * g;
        let d_pinv = dj * g + j * dg;
        let ones = SVector::<f64, N>::repeat(1.0);
        let m = ones - pinv * (j.transpose() * ones);
        let norm = m.norm();
        if !(norm > 1e-9) {
            return None;
        }
        let dm = -(d_pinv * (j.transpose() * ones) + pinv * (dj.transpose() * ones));
        let n = m / norm;
        Some((d_pinv, (dm - n * n.dot(&dm)) / norm))
    }

    /// The null vector, or an error naming the failed condition (rank of J, or a cable that cannot be kept taut).
    pub fn null_vector_checked(&self, pose: &Vector3<f64>) -> Result<SVector<f64, N>, ModelError> {
        let pose_arr = [pose.x, pose.y, pose.z];
        if self.gram_inverse().is_none() {
            return Err(ModelError::SingularJacobian { pose: pose_arr });
        }
        match self.null_vector() {
            Some(n) if n.iter().all(|&ni| ni > 1e-9) => Ok(n),
            Some(n) => {
                Err(ModelError::NotFullyConstrained { pose: pose_arr, null_vector: n.iter().copied().collect() })
            }
            None => Err(ModelError::NotFullyConstrained { pose: pose_arr, null_vector: vec![0.0; N] }),
        }
    }
}
