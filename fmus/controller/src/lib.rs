//! The CableRobotController FMU: the core model adapted in `cablerobot::fmu_models`, exported as the 34 FMI 2.0 functions.
#![allow(non_snake_case)]

cablerobot::export_fmu!(cablerobot::fmu_models::ControllerFmu);
