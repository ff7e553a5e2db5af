//! The plant FMU of any spatial robot: the core's elastic spatial plant (eqs. 10-11 for x in R^6) adapted to
//! [`fmi_export::Model`] in [`plant`]. One binary serves every robot: the robot is the FMU's
//! `resources/robot.toml`, read at instantiation; its cable count picks the fixed-size model.
#![allow(non_snake_case)]
// `!(x <= y)` is deliberate: unlike `x > y` it also catches NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod plant;

pub use plant::SpatialPlantFmu;

/// The robot this loaded binary serves.
pub static ROBOT: cablerobot_fmu_common::robot::RobotSlot = cablerobot_fmu_common::robot::RobotSlot::new();
cablerobot_fmu_common::release_robot_at_unload!(ROBOT);

fmi_export::export_fmu!(SpatialPlantFmu);
fmi_export::export_fmu3!(SpatialPlantFmu);

/// The FMU's `documentation/index.html` beyond its variables.
pub const ABOUT_HTML: &str = r#"<p>The elastic-cable plant of a spatial cable robot (M. A. Khosravi and H. D. Taghirad, <em>Robust PID Control of Cable-Driven Robots with Elastic Cables</em>, eqs. 10-11 for a platform with six degrees of freedom), built by the <code>cablerobot</code> project from the robot file in <code>resources/robot.toml</code>. Connect its pose, quaternion, twist, <code>L1dot[i]</code> and <code>L2dot[i]</code> to the robot's controller FMU, and the controller's <code>u[i]</code> to <code>u[i]</code>.</p>
<p>Pose: position (x, y, z) of the platform's reference point; orientation as the unit quaternion (qw, qx, qy, qz) from the platform frame to the world frame, and as CASPR's SPATIAL_EULER_XYZ angles (alpha, beta, gamma) with R = Rx(alpha) Ry(beta) Rz(gamma). Twist: (vx, vy, vz) and the angular velocity (wx, wy, wz) in the world frame.</p>
<p>Sign convention: holding cable i at tension &tau; takes u<sub>i</sub> = &minus;r &tau;.</p>"#;
