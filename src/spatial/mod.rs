//! The spatial robot: a platform with six degrees of freedom (position p and orientation R) held by N cables,
//! the general case of the paper's eq. 1 (x in R^6). The planar robot of [`crate::geometry`] and
//! [`crate::kinematics`] is the case the paper simulates; [`plant`]'s tests check that a spatial robot whose
//! geometry lies in a plane moves as the planar model does.
//!
//! Conventions, the same in every module and every FMU built on them:
//! - the pose is the position p of the platform's reference point P (where the attachment points b_i are
//!   measured from) and a unit quaternion for R, the rotation from the platform frame to the world frame;
//! - the velocity is the twist (v, omega): v = dp/dt and omega the angular velocity in the world frame, so that
//!   dL1/dt = J (v, omega) with rows J_i = -[u_i^T, ((R b_i) x u_i)^T]. Integrating the quaternion
//!   (dq/dt = omega q / 2) has no singularity anywhere, unlike three angles;
//! - three angles are offered for input and output only, as CASPR's `SPATIAL_EULER_XYZ`:
//!   R = R_x(alpha) R_y(beta) R_z(gamma) (rotations about the moving x, then y, then z axis).

pub mod body;
pub mod kinematics;
pub mod plant;
pub mod rotation;

pub use body::RigidBody;
pub use kinematics::{SpatialGeometry, SpatialKinematics};
pub use plant::{SpatialElasticPlant, SpatialPlantParams, SpatialState};
pub use rotation::SpatialPose;
