//! Prints the CableRobotDrives FMU's modelDescription.xml (`describe model-description`) or documentation/index.html
//! (`describe documentation`): the packaging tool runs it, as it cannot link two FMU crates into one binary. With
//! a robot file after it (`describe model-description ROBOT_FILE`), those of that robot's drives, one per cable.
fn main() -> std::process::ExitCode {
    cablerobot_fmu_common::robot::describe_optional_robot_main::<CableRobotDrives::DrivesFmu>(
        &CableRobotDrives::ROBOT,
        CableRobotDrives::ABOUT_HTML,
        cablerobot_fmu_common::robot::any_robot,
    )
}
