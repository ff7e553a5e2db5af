//! Base anchors A_i (world frame) and platform attachment points b_i (platform frame) of a planar robot
//! with `N` cables and pose x = (x_P, y_P, phi).

use nalgebra::{Vector2, Vector3};

use crate::error::ModelError;
use crate::kinematics::{CablePoints, Kinematics};

/// The fixed geometry of a planar cable robot. Built only through [`Geometry::new`], which validates it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry<const N: usize> {
    anchors: [Vector2<f64>; N],
    attachments: [Vector2<f64>; N],
}

impl<const N: usize> Geometry<N> {
    /// Validates and builds a geometry: at least four cables, finite coordinates, and at the home pose
    /// (the origin) a Jacobian of full rank whose transpose has a strictly positive null vector.
    pub fn new(anchors: [Vector2<f64>; N], attachments: [Vector2<f64>; N]) -> Result<Self, ModelError> {
        if N < 4 {
            return Err(ModelError::InvalidGeometry(format!(
                "a planar robot with 3 degrees of freedom needs at least 4 cables to be fully constrained, got {N}"
            )));
        }
        for (i, (a, b)) in anchors.iter().zip(attachments.iter()).enumerate() {
            if !(a.iter().all(|v| v.is_finite()) && b.iter().all(|v| v.is_finite())) {
                return Err(ModelError::InvalidGeometry(format!(
                    "anchor A_{} = ({}, {}) or attachment b_{} = ({}, {}) is not finite",
                    i + 1,
                    a.x,
                    a.y,
                    i + 1,
                    b.x,
                    b.y
                )));
            }
        }
        let geometry = Geometry { anchors, attachments };
        let home = Vector3::zeros();
        let kin = Kinematics::at(&geometry, &home)?;
        kin.null_vector_checked(&home)?;
        Ok(geometry)
    }

    /// Base anchor A_i in the world frame (0-based index).
    pub fn anchor(&self, i: usize) -> Vector2<f64> {
        self.anchors[i]
    }

    /// Attachment point b_i in the platform frame (0-based index).
    pub fn attachment(&self, i: usize) -> Vector2<f64> {
        self.attachments[i]
    }

    pub fn anchors(&self) -> &[Vector2<f64>; N] {
        &self.anchors
    }

    pub fn attachments(&self) -> &[Vector2<f64>; N] {
        &self.attachments
    }
}

impl<const N: usize> CablePoints<N> for Geometry<N> {
    fn anchor(&self, i: usize) -> Vector2<f64> {
        self.anchors[i]
    }

    fn attachment(&self, i: usize) -> Vector2<f64> {
        self.attachments[i]
    }
}
