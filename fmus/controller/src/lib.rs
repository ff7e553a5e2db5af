//! The `CableRobotController` FMU: the core library's composite controller (robust PID, eq. 3, with the
//! internal force of eq. 4 and the corrective term of eq. 12) adapted to [`fmi_export::Model`] in
//! [`controller`], and exported as the 34 FMI 2.0 co-simulation functions.
//!
//! The crate is the FMU's binary (`cdylib`) and a library for its own tests and its `describe` example, which
//! prints the FMU's modelDescription.xml and documentation for the packaging tool. It holds no control law
//! (that is the `cablerobot` crate's) and no FMI bookkeeping (that is `fmi-export`'s).
#![allow(non_snake_case)]

pub mod controller;

pub use controller::ControllerFmu;

/// The planar robot this loaded binary serves when its FMU carries a robot file (none: the paper's, from the
/// core's preset).
pub static ROBOT: cablerobot_fmu_common::robot::RobotSlot = cablerobot_fmu_common::robot::RobotSlot::new();
cablerobot_fmu_common::release_robot_at_unload!(ROBOT);

fmi_export::export_fmu!(ControllerFmu);
fmi_export::export_fmu3!(ControllerFmu);

/// The FMU's `documentation/index.html` beyond its variables: what it is and how to connect it.
pub const ABOUT_HTML: &str = cablerobot_fmu_common::ABOUT_HTML;
