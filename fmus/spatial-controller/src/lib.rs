//! The controller FMU of any spatial robot: the composite law (eq. 3 + eq. 12) for six degrees of freedom and
//! m cables, with the bounded tension distribution, adapted to [`fmi_export::Model`] in [`controller`]. One
//! binary serves every robot: the robot is the FMU's `resources/robot.toml`, read at instantiation.
#![allow(non_snake_case)]
// `!(x > y)` is deliberate: unlike `x <= y` it also catches NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod controller;

pub use controller::SpatialControllerFmu;

/// The robot this loaded binary serves.
pub static ROBOT: cablerobot_fmu_common::robot::RobotSlot = cablerobot_fmu_common::robot::RobotSlot::new();
cablerobot_fmu_common::release_robot_at_unload!(ROBOT);

fmi_export::export_fmu!(SpatialControllerFmu);
fmi_export::export_fmu3!(SpatialControllerFmu);

/// The FMU's `documentation/index.html` beyond its variables.
pub const ABOUT_HTML: &str = r#"<p>The composite controller of a spatial cable robot (M. A. Khosravi and H. D. Taghirad, <em>Robust PID Control of Cable-Driven Robots with Elastic Cables</em>, eqs. 3 and 12 for six degrees of freedom), built by the <code>cablerobot</code> project from the robot file in <code>resources/robot.toml</code>, whose trajectory it follows. Connect the plant's pose, quaternion, twist, <code>L1dot[i]</code> and <code>L2dot[i]</code> to the inputs of the same names, and <code>u[i]</code> to the plant's <code>u[i]</code>.</p>
<p>The pose error is (p_d - p, the rotation vector of R_d R<sup>T</sup>) and its rate (v_d - v, omega_d - omega), with omega in the world frame. The commanded tensions are the least (distribution = min-lift) or those nearest the middle of the bounds (centre) with J<sup>T</sup> t = -w / r (- G with gravity feed-forward) within [tmin, tmax]; <code>outcome</code> says 0 (within the bounds), 1 (above tmax where nothing within gives the wrench) or 2 (the wrench could not be given: a cable would have to push).</p>
<p>Sign convention: holding cable i at tension &tau; takes u<sub>i</sub> = &minus;r &tau;.</p>"#;
