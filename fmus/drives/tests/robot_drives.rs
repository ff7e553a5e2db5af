//! A robot file's `[drives]` table is its drives FMU's defaults (its own test binary: a loaded binary serves one
//! robot). Here CoGiRo's file with a 48 V, 10 A motor of 12 N.m/A at the drum.

use std::path::Path;

use fmi_export::Definition;
use CableRobotDrives::DrivesFmu;

#[test]
fn a_robot_files_drives_table_gives_the_drives_fmu_its_motor() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/cogiro.toml");
    let shipped = cablerobot_robots::Robot::load(&file).unwrap();
    assert!(!shipped.drives_given && shipped.drives == cablerobot::drives::REFERENCE_DRIVE);
    let text = std::fs::read_to_string(&file).unwrap().replacen(
        "[controller]",
        "[drives]\ntorque_constant = 12.0\nresistance = 0.5\ninductance = 2e-4\nbandwidth = 800.0\nvoltage_limit = 48.0\ncurrent_limit = 10.0\n\n[controller]",
        1,
    );
    let robot = cablerobot_robots::Robot::from_text(&text, &file).unwrap();
    cablerobot_fmu_common::robot::set_robot(&CableRobotDrives::ROBOT, robot).unwrap();
    let xml = Definition::<DrivesFmu>::new().model_description().unwrap();
    for (name, start) in
        [("kt", "12"), ("R", "0.5"), ("L", "0.0002"), ("bandwidth", "800"), ("Vmax", "48"), ("Imax", "10")]
    {
        let at = xml.find(&format!("name=\"{name}\"")).unwrap_or_else(|| panic!("no {name}"));
        let variable = &xml[at..at + xml[at..].find("</ScalarVariable>").unwrap()];
        assert!(variable.contains(&format!("start=\"{start}\"")), "{name}: {variable}");
    }
}
