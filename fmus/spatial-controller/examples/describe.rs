//! Prints a spatial robot's controller FMU description (`describe model-description ROBOT_FILE`,
//! `model-description-fmi3`) or documentation (`documentation`), for the packaging tool.
fn main() -> std::process::ExitCode {
    cablerobot_fmu_common::robot::describe_robot_main::<SpatialController::SpatialControllerFmu>(
        &SpatialController::ROBOT,
        SpatialController::ABOUT_HTML,
        cablerobot_fmu_common::robot::check_spatial,
    )
}
