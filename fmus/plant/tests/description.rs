//! The checked-in modelDescription/CableRobotPlant.xml is exactly what the variable table generates, and the
//! GUID is a fingerprint of the description (so any change to a variable changes the GUID).

use CableRobotPlant::PlantFmu;
use fmi2_export::example::MassSpring;
use fmi2_export::testing::assert_description_checked_in;
use fmi2_export::{description, Definition};

#[test]
fn plant_description_is_checked_in() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription/CableRobotPlant.xml");
    assert_description_checked_in::<PlantFmu>(&path, "run `cargo xtask descriptions` and commit the result");
}

#[test]
fn guid_fingerprints_the_description() {
    let ours = Definition::<PlantFmu>::new();
    assert_ne!(ours.guid(), Definition::<MassSpring>::new().guid());
    assert!(ours.model_description().contains(&format!("guid=\"{}\"", ours.guid())));
    let mut changed = Definition::<PlantFmu>::new();
    changed.table[0].description.push('!');
    assert_ne!(description::fingerprint(&description::write::<PlantFmu>(&changed.table, "")), ours.guid());
}

#[test]
fn every_declared_unit_is_defined_and_outputs_have_no_start() {
    let xml = Definition::<PlantFmu>::new().model_description();
    assert!(!xml.contains("<InitialUnknowns/>"));
    for unit in xml.split("unit=\"").skip(1).map(|s| &s[..s.find('"').unwrap()]) {
        assert!(xml.contains(&format!("<Unit name=\"{unit}\">")), "unit {unit} is not in UnitDefinitions");
    }
    for block in xml.split("<ScalarVariable").skip(1) {
        if block.contains("causality=\"output\"") {
            assert!(!block.split("</ScalarVariable>").next().unwrap().contains("start="), "{block}");
        }
    }
}
