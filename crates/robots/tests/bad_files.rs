//! Each kind of bad robot file is refused with the file, the field and why.

use std::path::Path;

use cablerobot_robots::Robot;

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots").join(format!("{name}.toml")))
        .unwrap()
}

/// The error of `text` as robots/bad.toml.
fn refused(text: &str) -> String {
    Robot::from_text(text, Path::new("robots/bad.toml")).unwrap_err().to_string()
}

fn expect(text: &str, prefix: &str, words: &[&str]) {
    let e = refused(text);
    assert!(e.starts_with(prefix), "{e}");
    for w in words {
        assert!(e.contains(w), "{w:?} not in: {e}");
    }
}

#[test]
fn bad_numbers_and_shapes_name_their_field() {
    let ip = shipped("ipanema1");
    expect(&ip.replace("mass = 25.0", "mass = -25.0"), "robots/bad.toml: platform.mass:", &["> 0", "-25"]);
    expect(
        &ip.replace("[0.0, 14.0, 0.0], [0.0, 0.0, 14.0]", "[0.0, 14.0, 0.0], [0.0, 0.0, -14.0]"),
        "robots/bad.toml: platform.inertia:",
        &["not positive definite"],
    );
    expect(
        &ip.replace("[[14.0, 0.0, 0.0], [0.0, 14.0, 0.0]", "[[14.0, 1.0, 0.0], [0.0, 14.0, 0.0]"),
        "robots/bad.toml: platform.inertia:",
        &["not symmetric"],
    );
    expect(
        &ip.replace("anchor = [2.0, 1.5, 2.0]", "anchor = [2.0, 1.5]"),
        "robots/bad.toml: cable[2].anchor:",
        &["3 numbers expected", "got 2"],
    );
    expect(
        &ip.replace("kp = [88.83, 88.83, 88.83, ", "kp = [88.83, -1.0, 88.83, "),
        "robots/bad.toml: controller.kp:",
        &["gain 2 (y) is negative"],
    );
    expect(&ip.replace("mass = 25.0", "mass = \"heavy\""), "robots/bad.toml: platform.mass (line", &["invalid type"]);
    expect(
        &ip.replace("kind = \"waypoints\"", "kind = \"waypoint\""),
        "robots/bad.toml: trajectory.kind:",
        &["did you mean waypoints"],
    );
    expect(
        &ip.replace("tension_max = 720.0", "tension_max = 5.0"),
        "robots/bad.toml: cable[1].tension_max:",
        &["not above tension_min = 10"],
    );
    expect(&ip.replace("radius = 0.04", "radius = 0.0"), "robots/bad.toml: drums.radius:", &["> 0"]);
    let drives = "[drives]\ntorque_constant = 3.0\nresistance = 0.3\ninductance = 1e-4\nbandwidth = 1000.0\nvoltage_limit = 48.0\ncurrent_limit = inf\n\n[controller]";
    let with_drives = ip.replacen("[controller]", drives, 1);
    assert!(Robot::from_text(&with_drives, Path::new("robots/good.toml")).unwrap().drives_given);
    expect(
        &with_drives.replace("resistance = 0.3", "resistance = -0.3"),
        "robots/bad.toml: drives.resistance:",
        &["> 0", "-0.3"],
    );
    expect(
        &with_drives.replace("voltage_limit = 48.0", "voltage_limit = 0.0"),
        "robots/bad.toml: drives.voltage_limit:",
        &["> 0 (inf: no limit)"],
    );
    expect(
        &with_drives.replace("bandwidth = 1000.0\n", ""),
        "robots/bad.toml: drives (line",
        &["missing field `bandwidth`"],
    );
    expect(
        &ip.replacen("attachment = [0.06, 0.06, 0.0]\n", "", 1),
        "robots/bad.toml: cable[",
        &["missing field `attachment`"],
    );
}

#[test]
fn an_unknown_key_is_refused_with_the_nearest_names() {
    let ip = shipped("ipanema1");
    expect(
        &ip.replace("stiffness = 4.0e4", "stifness = 4.0e4"),
        "robots/bad.toml: cables.stifness (line 21):",
        &["unknown field `stifness`", "did you mean stiffness?"],
    );
    expect(&ip.replace("[drums]\n", "[drum]\n"), "robots/bad.toml:", &["unknown field `drum`", "did you mean drums?"]);
}

#[test]
fn geometry_that_cannot_hold_the_platform_is_refused() {
    let ip = shipped("ipanema1");
    // An attachment on its anchor at the home pose (the platform's P at (0, 0, 1)).
    expect(
        &ip.replace(
            "anchor = [-2.0, -1.5, 0.0]\nattachment = [-0.06, -0.06, 0.0]",
            "anchor = [-2.0, -1.5, 0.0]\nattachment = [-2.0, -1.5, -1.0]",
        ),
        "robots/bad.toml: cable[8].attachment:",
        &["zero length", "home pose"],
    );
    // Every attachment at P: no cable has a moment arm, J^T loses rank.
    let point = ip
        .replace("attachment = [-0.06, 0.06, 0.0]", "attachment = [0.0, 0.0, 0.0]")
        .replace("attachment = [0.06, 0.06, 0.0]", "attachment = [0.0, 0.0, 0.0]")
        .replace("attachment = [0.06, -0.06, 0.0]", "attachment = [0.0, 0.0, 0.0]")
        .replace("attachment = [-0.06, -0.06, 0.0]", "attachment = [0.0, 0.0, 0.0]");
    expect(&point, "robots/bad.toml: cable:", &["Jacobian is singular at the home pose"]);
    // CoGiRo's cables all pull upwards: with gravity reversed nothing keeps them taut.
    let up = shipped("cogiro").replace("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, 9.81]");
    expect(&up, "robots/bad.toml: cable:", &["neither fully constrained nor held by gravity"]);
    // CoGiRo is suspended: held by its weight. Without gravity it is neither.
    let cogiro = shipped("cogiro").replace("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, 0.0]");
    expect(&cogiro, "robots/bad.toml: cable:", &["neither fully constrained nor held by gravity"]);
    // Fully constrained, but the bounds cannot hold the weight.
    expect(
        &ip.replace("tension_max = 720.0", "tension_max = 20.0"),
        "robots/bad.toml: home:",
        &["outside the cables' bounds"],
    );
}

#[test]
fn a_missing_file_and_a_planar_robot_with_spatial_parts_are_refused() {
    let e = Robot::load(Path::new("robots/none.toml")).unwrap_err().to_string();
    assert!(e.starts_with("robots/none.toml: the file:"), "{e}");
    let paper = shipped("paper");
    expect(
        &paper.replace("kind = \"planar\"", "kind = \"planar\"\norientation = \"SPATIAL_EULER_XYZ\""),
        "robots/bad.toml: orientation:",
        &["one angle"],
    );
    expect(
        &paper.replace("gravity = [0.0, -9.81]", "gravity = [1.0, -9.81]"),
        "robots/bad.toml: gravity:",
        &["along y"],
    );
    expect(
        &shipped("ipanema1").replace("kind = \"waypoints\"", "kind = \"paper\""),
        "robots/bad.toml: trajectory.kind:",
        &["planar"],
    );
    // The paper robot's lower anchors moved up beside the upper ones: gravity keeps all four cables taut.
    let suspended = paper
        .replace("anchor = [-1.12, -1.05]", "anchor = [-0.6, 1.05]")
        .replace("anchor = [1.12, -1.05]", "anchor = [0.6, 1.05]");
    expect(&suspended, "robots/bad.toml: cable:", &["a suspended planar robot"]);
}
