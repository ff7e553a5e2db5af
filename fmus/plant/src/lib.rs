//! The `CableRobotPlant` FMU: the core library's elastic cable robot (eqs. 10-11 of Khosravi & Taghirad)
//! adapted to [`fmi_export::Model`] in [`plant`], and exported as an FMI 2.0 and an FMI 3.0 FMU (model exchange and co-simulation), both from one binary.
//!
//! The crate is the FMU's binary (`cdylib`) and a library for its own tests and its `describe` example, which
//! prints the FMU's modelDescription.xml and documentation for the packaging tool. It holds no physics (that is
//! the `cablerobot` crate's) and no FMI bookkeeping (that is `fmi-export`'s).
#![allow(non_snake_case)]

pub mod plant;

pub use plant::PlantFmu;

/// The planar robot this loaded binary serves when its FMU carries a robot file (none: the paper's, from the
/// core's preset).
pub static ROBOT: cablerobot_fmu_common::robot::RobotSlot = cablerobot_fmu_common::robot::RobotSlot::new();
cablerobot_fmu_common::release_robot_at_unload!(ROBOT);

fmi_export::export_fmu!(PlantFmu);
fmi_export::export_fmu3!(PlantFmu);

/// The FMU's `documentation/index.html` beyond its variables: what it is and how to connect it.
pub const ABOUT_HTML: &str = cablerobot_fmu_common::ABOUT_HTML;
