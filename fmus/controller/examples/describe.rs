//! Prints the CableRobotController FMU's modelDescription.xml (`describe model-description`) or documentation/index.html
//! (`describe documentation`): the packaging tool runs it, as it cannot link two FMU crates into one binary. With
//! a planar robot file after it (`describe model-description ROBOT_FILE`), those of that robot's controller.
fn main() -> std::process::ExitCode {
    cablerobot_fmu_common::robot::describe_optional_robot_main::<CableRobotController::ControllerFmu>(
        &CableRobotController::ROBOT,
        CableRobotController::ABOUT_HTML,
        cablerobot_fmu_common::robot::check_planar,
    )
}
