//! The checked-in modelDescription/*.xml are exactly what the variable tables generate, and the GUID is a
//! fingerprint of the description (so any change to a variable changes the GUID).

use cablerobot::fmi2::{Definition, Model};
use cablerobot::fmu_models::{ControllerFmu, PlantFmu};

fn checked_in<M: Model>() {
    let id = M::INFO.model_identifier;
    let path = format!("{}/modelDescription/{id}.xml", env!("CARGO_MANIFEST_DIR"));
    let on_disk = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let generated = Definition::<M>::new().model_description();
    assert!(on_disk == generated, "{path} is stale: run `cargo xtask descriptions` and commit the result");
}

#[test]
fn plant_description_is_checked_in() {
    checked_in::<PlantFmu>();
}

#[test]
fn controller_description_is_checked_in() {
    checked_in::<ControllerFmu>();
}

#[test]
fn guid_fingerprints_the_description() {
    let plant = Definition::<PlantFmu>::new();
    let controller = Definition::<ControllerFmu>::new();
    assert_ne!(plant.guid(), controller.guid());
    assert!(plant.model_description().contains(&format!("guid=\"{}\"", plant.guid())));
    let mut changed = Definition::<PlantFmu>::new();
    changed.table[0].description.push('!');
    assert_ne!(
        cablerobot::fmi2::description::fingerprint(&cablerobot::fmi2::description::write::<PlantFmu>(&changed.table, "")),
        plant.guid()
    );
}

#[test]
fn every_declared_unit_is_defined_and_outputs_have_no_start() {
    for xml in [Definition::<PlantFmu>::new().model_description(), Definition::<ControllerFmu>::new().model_description()] {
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
}
