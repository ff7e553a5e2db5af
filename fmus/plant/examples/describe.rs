//! Prints the CableRobotPlant FMU's modelDescription.xml (`describe model-description`) or documentation/index.html
//! (`describe documentation`): the packaging tool runs it, as it cannot link two FMU crates into one binary. With
//! a planar robot file after it (`describe model-description ROBOT_FILE`), those of that robot's plant.
fn main() -> std::process::ExitCode {
    cablerobot_fmu_common::robot::describe_optional_robot_main::<CableRobotPlant::PlantFmu>(
        &CableRobotPlant::ROBOT,
        CableRobotPlant::ABOUT_HTML,
        cablerobot_fmu_common::robot::check_planar,
    )
}
