//! Prints the CableRobotDrives FMU's modelDescription.xml (`describe model-description`) or documentation/index.html
//! (`describe documentation`): the packaging tool runs it, as it cannot link two FMU crates into one binary. With
//! a robot file after it (`describe model-description ROBOT_FILE`), those of that robot's drives, one per cable.
fn main() -> std::process::ExitCode {
    if std::env::args().nth(2).is_some() {
        cablerobot_fmu_common::robot::describe_robot_main::<CableRobotDrives::DrivesFmu>(
            &CableRobotDrives::ROBOT,
            CableRobotDrives::ABOUT_HTML,
        )
    } else {
        fmi_export::documentation::describe_main::<CableRobotDrives::DrivesFmu>(CableRobotDrives::ABOUT_HTML)
    }
}
