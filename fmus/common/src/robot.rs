//! The robot a robot-configured FMU binary serves: read from `resources/robot.toml` at instantiation
//! ([`fmi_export::Model::configure`]), or set by its describe tool and its tests. One binary per kind of FMU
//! serves every robot: `cargo xtask fmu --robot FILE` packages it with the robot's file and the description
//! generated from it, so no robot needs Rust compiled.

use std::path::Path;
use std::sync::OnceLock;

use cablerobot_robots::{Kind, Robot};
use fmi_export::ModelInfo;

/// The file name of the robot in an FMU's resources.
pub const ROBOT_FILE: &str = "robot.toml";

/// Sets the robot of `slot`: the first robot stays; another one is refused (one loaded binary, one robot).
pub fn set_robot(slot: &OnceLock<Robot>, robot: Robot) -> Result<(), String> {
    let same = |a: &Robot, b: &Robot| Robot { file: b.file.clone(), ..a.clone() } == *b;
    match slot.get() {
        Some(existing) if same(&robot, existing) => Ok(()),
        Some(existing) => Err(format!(
            "this binary already serves robot {} ({}), not {} ({})",
            existing.name,
            existing.file.display(),
            robot.name,
            robot.file.display()
        )),
        None => {
            let _ = slot.set(robot);
            Ok(())
        }
    }
}

/// [`fmi_export::Model::configure`] of a robot-configured FMU: reads `<resources>/robot.toml` (its errors name
/// the file and the field), unless the robot was set before and the FMU has no such file.
pub fn configure(slot: &OnceLock<Robot>, resources: Option<&Path>) -> Result<(), String> {
    let file = resources.map(|r| r.join(ROBOT_FILE)).filter(|f| f.is_file());
    match (file, slot.get()) {
        (Some(file), _) => set_robot(slot, Robot::load(&file).map_err(|e| e.to_string())?),
        (None, Some(_)) => Ok(()),
        (None, None) => Err(format!(
            "no {ROBOT_FILE} in the FMU's resources ({}): this FMU serves the robot described there (built by `cargo xtask fmu --robot FILE`)",
            resources.map_or("none given".into(), |r| r.display().to_string())
        )),
    }
}

/// The robot of `slot`, set by [`configure`] or [`set_robot`] before any description is made.
pub fn robot(slot: &OnceLock<Robot>) -> &Robot {
    slot.get().expect("the FMU's robot is configured before its variables are declared")
}

/// A `'static` copy of `text`, for a configured model's [`fmi_export::ModelInfo`] (made once per process).
pub fn leak(text: String) -> &'static str {
    Box::leak(text.into_boxed_str())
}

/// `describe_main` for a robot-configured FMU: `describe WHAT ROBOT_FILE`.
pub fn describe_robot_main<M: fmi_export::Model>(slot: &OnceLock<Robot>, about_html: &str) -> std::process::ExitCode {
    let Some(file) = std::env::args().nth(2) else {
        eprintln!("usage: describe model-description|model-description-fmi3|documentation ROBOT_FILE");
        return std::process::ExitCode::from(2);
    };
    if let Err(e) = Robot::load(Path::new(&file)).map_err(|e| e.to_string()).and_then(|r| set_robot(slot, r)) {
        eprintln!("{e}");
        return std::process::ExitCode::FAILURE;
    }
    fmi_export::documentation::describe_main::<M>(about_html)
}

/// [`configure`] for the spatial FMUs: a planar robot file is refused.
pub fn configure_spatial(slot: &OnceLock<Robot>, resources: Option<&Path>) -> Result<(), String> {
    configure(slot, resources)?;
    let r = robot(slot);
    if r.kind != Kind::Spatial {
        return Err(format!("{} is a planar robot: its FMUs are the planar ones", r.name));
    }
    Ok(())
}

/// The [`ModelInfo`] of `robot`'s FMU `<robot>_<part>`: `base` named after the robot, with its description and
/// its scenario's stop time.
pub fn robot_info(base: ModelInfo, robot: &Robot, part: &str, description: String) -> ModelInfo {
    let name = leak(format!("{}_{part}", robot.name));
    ModelInfo {
        model_name: name,
        model_identifier: name,
        description: leak(description),
        stop_time: robot.stop,
        ..base
    }
}
