//! The robot a robot-configured FMU binary serves: read from `resources/robot.toml` at instantiation
//! ([`fmi_export::Model::configure`]), or set by its describe tool and its tests. One binary per kind of FMU
//! serves every robot: `cargo xtask fmu --robot FILE` packages it with the robot's file and the description
//! generated from it, so no robot needs Rust compiled.

use std::path::Path;
use std::sync::Mutex;

use nalgebra::Vector3;

use cablerobot::control::{ControllerParams, TensionBounds};
use cablerobot::plant::PlantParams;
use cablerobot::scenario::CABLES;
use cablerobot_robots::{Kind, Robot};
use fmi_export::ModelInfo;

/// The file name of the robot in an FMU's resources.
pub const ROBOT_FILE: &str = "robot.toml";

/// The robot a loaded FMU binary serves: set once (by its `configure` or its describe tool), read for the rest of
/// the library's life, and freed when the library is unloaded ([`release_robot_at_unload`]), so that a master
/// that loads and unloads an FMU again and again keeps nothing of it (a `OnceLock` static would never be
/// dropped).
pub struct RobotSlot(Mutex<Option<&'static Robot>>);

impl RobotSlot {
    pub const fn new() -> RobotSlot {
        RobotSlot(Mutex::new(None))
    }

    /// The robot, once set. It lives until the library is unloaded, which no instance outlives.
    pub fn get(&self) -> Option<&'static Robot> {
        *self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Frees the robot (at unload).
    pub fn release(&self) {
        if let Some(robot) = self.0.lock().unwrap_or_else(|e| e.into_inner()).take() {
            // SAFETY: the robot was leaked from a Box by `set_robot` and is released once, when the library
            // is unloaded, after which nothing of the library runs.
            drop(unsafe { Box::from_raw(robot as *const Robot as *mut Robot) });
        }
    }
}

impl Default for RobotSlot {
    fn default() -> Self {
        Self::new()
    }
}

/// Registers `$slot.release()` as a destructor of the FMU's shared library, run at dlclose (ELF `.fini_array`,
/// Mach-O `__mod_term_func`), beside the export crate's own release of its definitions.
#[macro_export]
macro_rules! release_robot_at_unload {
    ($slot:path) => {
        extern "C" fn release_robot() {
            $slot.release();
        }
        #[cfg(any(target_os = "linux", target_os = "android", target_os = "freebsd"))]
        #[used]
        #[unsafe(link_section = ".fini_array")]
        static RELEASE_ROBOT: extern "C" fn() = release_robot;
        #[cfg(target_vendor = "apple")]
        #[used]
        #[unsafe(link_section = "__DATA,__mod_term_func")]
        static RELEASE_ROBOT: extern "C" fn() = release_robot;
    };
}

/// Sets the robot of `slot`: the first robot stays; another one is refused (one loaded binary, one robot).
pub fn set_robot(slot: &RobotSlot, robot: Robot) -> Result<(), String> {
    let same = |a: &Robot, b: &Robot| Robot { file: b.file.clone(), ..a.clone() } == *b;
    let mut held = slot.0.lock().unwrap_or_else(|e| e.into_inner());
    match *held {
        Some(existing) if same(&robot, existing) => Ok(()),
        Some(existing) => Err(format!(
            "this binary already serves robot {} ({}), not {} ({})",
            existing.name,
            existing.file.display(),
            robot.name,
            robot.file.display()
        )),
        None => {
            *held = Some(Box::leak(Box::new(robot)));
            Ok(())
        }
    }
}

/// [`fmi_export::Model::configure`] of a robot-configured FMU: reads `<resources>/robot.toml` (its errors name
/// the file and the field), unless the robot was set before and the FMU has no such file.
pub fn configure(slot: &RobotSlot, resources: Option<&Path>) -> Result<(), String> {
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
pub fn robot(slot: &RobotSlot) -> &'static Robot {
    slot.get().expect("the FMU's robot is configured before its variables are declared")
}

/// A `'static` copy of `text`, for a configured model's [`fmi_export::ModelInfo`] (made once per process).
pub fn leak(text: String) -> &'static str {
    Box::leak(text.into_boxed_str())
}

/// `describe_main` for a robot-configured FMU: `describe WHAT ROBOT_FILE`, the robot checked by `check` (what its
/// `configure` checks).
pub fn describe_robot_main<M: fmi_export::Model>(
    slot: &RobotSlot,
    about_html: &str,
    check: fn(&Robot) -> Result<(), String>,
) -> std::process::ExitCode {
    let Some(file) = std::env::args().nth(2) else {
        eprintln!("usage: describe model-description|model-description-fmi3|documentation ROBOT_FILE");
        return std::process::ExitCode::from(2);
    };
    let robot = Robot::load(Path::new(&file)).map_err(|e| e.to_string());
    if let Err(e) = robot.and_then(|r| check(&r).map(|()| r)).and_then(|r| set_robot(slot, r)) {
        eprintln!("{e}");
        return std::process::ExitCode::FAILURE;
    }
    fmi_export::documentation::describe_main::<M>(about_html)
}

/// `describe_main` of an FMU that serves the paper's robot or the one of a robot file given after `WHAT`.
pub fn describe_optional_robot_main<M: fmi_export::Model>(
    slot: &RobotSlot,
    about_html: &str,
    check: fn(&Robot) -> Result<(), String>,
) -> std::process::ExitCode {
    if std::env::args().nth(2).is_some() {
        describe_robot_main::<M>(slot, about_html, check)
    } else {
        fmi_export::documentation::describe_main::<M>(about_html)
    }
}

/// [`fmi_export::Model::configure`] of an FMU that serves the paper's robot unless its resources carry a robot
/// file: reads `<resources>/robot.toml` when there is one.
pub fn configure_optional(slot: &RobotSlot, resources: Option<&Path>) -> Result<(), String> {
    match resources.map(|r| r.join(ROBOT_FILE)).filter(|f| f.is_file()) {
        Some(file) => set_robot(slot, Robot::load(&file).map_err(|e| e.to_string())?),
        None => Ok(()),
    }
}

/// Any robot: the drives take one drive per cable of every robot.
pub fn any_robot(_: &Robot) -> Result<(), String> {
    Ok(())
}

/// [`configure`] for the spatial FMUs: a planar robot file is refused ([`check_spatial`]).
pub fn configure_spatial(slot: &RobotSlot, resources: Option<&Path>) -> Result<(), String> {
    configure(slot, resources)?;
    check_spatial(robot(slot))
}

/// What the spatial FMUs serve: a spatial robot.
pub fn check_spatial(r: &Robot) -> Result<(), String> {
    if r.kind != Kind::Spatial {
        return Err(format!("{} is a planar robot: its FMUs are the planar ones", r.name));
    }
    Ok(())
}

/// The name of the paper's robot file (`robots/paper.toml`): FMUs built from it keep the paper FMUs' names
/// (`CableRobotPlant`, ...) and descriptions, so that they are today's FMUs, byte for byte.
pub const PAPER_ROBOT: &str = "paper";

/// [`configure_optional`] for the planar FMUs: a robot file they cannot serve is refused ([`check_planar`]).
pub fn configure_planar(slot: &RobotSlot, resources: Option<&Path>) -> Result<(), String> {
    configure_optional(slot, resources)?;
    slot.get().map_or(Ok(()), check_planar)
}

/// What the planar FMUs serve, whose model has four cables, one stiffness, one pair of tension bounds and no
/// gravity feed-forward: a robot outside that is refused, saying what does not fit.
pub fn check_planar(r: &Robot) -> Result<(), String> {
    if r.kind != Kind::Planar {
        return Err(format!("{} is a spatial robot: its FMUs are SpatialPlant and SpatialController", r.name));
    }
    let unfit = |why: String| format!("{}: {why}", r.file.display());
    planar_plant_params(r).map_err(unfit)?;
    planar_controller_params(r).map_err(unfit)?;
    Ok(())
}

/// The planar plant FMU's parameters for `robot` (the planar core's: one stiffness, one drum, four cables).
pub fn planar_plant_params(robot: &Robot) -> Result<PlantParams<CABLES>, String> {
    if robot.cables.len() != CABLES {
        return Err(format!(
            "{} cables: the planar FMUs serve planar robots with {CABLES} (a one-dimensional null space, the paper's internal force)",
            robot.cables.len()
        ));
    }
    cablerobot_robots::scenario::planar_plant_params::<CABLES>(robot)
}

/// The planar controller FMU's parameters for `robot` (the paper's law: one pair of tension bounds, no gravity
/// feed-forward).
pub fn planar_controller_params(robot: &Robot) -> Result<ControllerParams<CABLES>, String> {
    let c = &robot.controller;
    let first = &robot.cables[0];
    if let Some(i) =
        robot.cables.iter().position(|k| k.tension_min != first.tension_min || k.tension_max != first.tension_max)
    {
        return Err(format!(
            "cable[{}]: the planar controller takes one tension_min and one tension_max for all cables (cable 1 has [{}, {}])",
            i + 1,
            first.tension_min,
            first.tension_max
        ));
    }
    if c.gravity_feedforward {
        return Err("controller.gravity_feedforward: the planar controller is the paper's law, without it".into());
    }
    let gains = |g: &[f64]| Vector3::from_column_slice(g);
    Ok(ControllerParams {
        geometry: cablerobot_robots::scenario::planar_geometry::<CABLES>(robot)?,
        pulley_radius: robot.drum.radius,
        kp: gains(&c.kp),
        kv: gains(&c.kv),
        ki: gains(&c.ki),
        kd: c.kd,
        bounds: TensionBounds { min: first.tension_min, max: first.tension_max },
        rule: c.rule,
        corrective: c.corrective,
    })
}

/// The [`ModelInfo`] of an FMU that serves the paper's robot by default: the paper's (`base`) without a robot
/// file or with the paper's, otherwise `<robot>_<part>` described by `describe(robot)`.
pub fn paper_or_robot_info(
    base: ModelInfo,
    slot: &RobotSlot,
    part: &str,
    describe: impl FnOnce(&Robot) -> String,
) -> ModelInfo {
    match slot.get() {
        Some(r) if r.name != PAPER_ROBOT => robot_info(base, r, part, describe(r)),
        _ => base,
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_text() -> String {
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/paper.toml")).unwrap()
    }

    fn planar(text: &str) -> Result<(), String> {
        check_planar(&Robot::from_text(text, Path::new("robots/x.toml")).map_err(|e| e.to_string())?)
    }

    #[test]
    fn the_paper_file_gives_the_paper_fmus_parameters() {
        let robot = Robot::from_text(&paper_text(), Path::new("robots/paper.toml")).unwrap();
        check_planar(&robot).unwrap();
        assert_eq!(planar_plant_params(&robot).unwrap(), cablerobot::scenario::paper_plant_params());
        assert_eq!(planar_controller_params(&robot).unwrap(), cablerobot::scenario::paper_controller_params());
    }

    #[test]
    fn a_planar_robot_the_planar_fmus_cannot_serve_is_refused_saying_why() {
        let fifth = "[[cable]]\nanchor = [0.0, 1.05]\nattachment = [0.0, 0.0]\n\n[controller]";
        let cases = [
            (paper_text().replacen("[controller]", fifth, 1), "5 cables: the planar FMUs serve planar robots with 4"),
            (
                paper_text().replacen(
                    "attachment = [-0.25, 0.0]\n",
                    "attachment = [-0.25, 0.0]\nstiffness = 900.0\n",
                    1,
                ),
                "cable[2]: the planar model takes one stiffness",
            ),
            (
                paper_text().replacen(
                    "attachment = [0.25, 0.0]\n",
                    "attachment = [0.25, 0.0]\ntension_max = 90.0\n",
                    1,
                ),
                "cable[3]: the planar controller takes one tension_min and one tension_max",
            ),
            (
                paper_text().replacen("kd = 350.0", "kd = 350.0\ngravity_feedforward = true", 1),
                "controller.gravity_feedforward: the planar controller is the paper's law",
            ),
        ];
        for (text, expected) in cases {
            let e = planar(&text).unwrap_err();
            assert!(e.starts_with("robots/x.toml: ") && e.contains(expected), "{e}");
        }
        let spatial = Robot::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/ipanema1.toml")));
        let e = check_planar(&spatial.unwrap()).unwrap_err();
        assert!(e.contains("a spatial robot: its FMUs are SpatialPlant and SpatialController"), "{e}");
    }
}
