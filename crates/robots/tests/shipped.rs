//! Every robot file in robots/ loads and is what its source says.

use std::path::Path;

use cablerobot_robots::{Holding, Kind, Robot};

fn load(name: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots").join(format!("{name}.toml"));
    Robot::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_shipped_robots_load() {
    for (name, kind, cables, holding) in [
        ("paper", Kind::Planar, 4, Holding::FullyConstrained),
        ("kntu_planar", Kind::Planar, 4, Holding::FullyConstrained),
        ("ipanema1", Kind::Spatial, 8, Holding::FullyConstrained),
        ("cogiro", Kind::Spatial, 8, Holding::Suspended),
    ] {
        let r = load(name);
        assert_eq!((r.kind, r.cables.len(), r.holding), (kind, cables, holding), "{name}");
        assert!(!r.source.is_empty() && !r.controller.gains.is_empty());
    }
}

/// The paper's claim on every shipped robot: the composite law follows the robot's trajectory with its cables
/// taut; the rigid law alone, on the same elastic cables, does not hold the spatial robots (it diverges). The
/// numbers are the README's robot table (`--nocapture` prints them).
#[test]
fn the_composite_law_holds_every_shipped_robot_and_the_rigid_law_alone_loses_the_spatial_ones() {
    for (name, max_position_error) in [("paper", 0.05), ("kntu_planar", 0.05), ("ipanema1", 0.005), ("cogiro", 0.05)] {
        let r = load(name);
        let composite = cablerobot_robots::scenario::run(&r, true, r.stop, |_| {}).unwrap();
        let rigid = cablerobot_robots::scenario::run(&r, false, r.stop, |_| {}).unwrap();
        println!("{name}: composite {composite:?}\n{name}: rigid {rigid:?}");
        assert!(composite.diverged_at.is_none() && composite.wrench_not_met == 0, "{name}: {composite:?}");
        assert!(
            composite.max_position_error < max_position_error && composite.min_tension > 0.5,
            "{name}: {composite:?}"
        );
        if r.kind == Kind::Spatial {
            assert!(rigid.diverged_at.is_some(), "{name}: {rigid:?}");
        }
    }
}

/// robots/paper.toml is the paper's section IV preset of the core, number for number: the planar FMUs and the
/// paper job take their defaults from that preset, so the file cannot drift from what they run.
#[test]
fn the_paper_robot_file_is_the_cores_paper_preset() {
    use cablerobot::control::tension::CableBounds;
    use cablerobot::scenario::{paper_controller_params, paper_plant_params, PAPER_STEP};
    use cablerobot_robots::scenario::{planar_controller_params, planar_plant_params};
    let r = load("paper");
    assert_eq!(planar_plant_params::<4>(&r).unwrap(), paper_plant_params());
    let (general, paper) = (planar_controller_params::<4>(&r).unwrap(), paper_controller_params());
    assert_eq!(general.platform, paper.geometry);
    assert_eq!((general.kp, general.kv, general.ki, general.kd), (paper.kp, paper.kv, paper.ki, paper.kd));
    assert_eq!(
        (general.drum_radius, general.rule, general.corrective),
        (paper.pulley_radius, paper.rule, paper.corrective)
    );
    assert_eq!(general.bounds, CableBounds::uniform(&paper.bounds));
    assert_eq!(general.gravity_feedforward, None);
    assert_eq!((r.trajectory.clone(), r.step, r.stop), (cablerobot_robots::Trajectory::Paper, PAPER_STEP, 20.0));
}
