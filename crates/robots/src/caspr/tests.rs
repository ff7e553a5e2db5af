//! The reader on small files of CASPR's schema written for these tests (none of CASPR's own files).

use std::path::Path;

use super::*;
use crate::Robot;

const BODIES: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE bodies_system SYSTEM "../../../../templates/bodies.dtd">
<bodies_system>
  <links display_range="-3 3 -3 3 0 3" view_angle="-37 32">
    <link_rigid num="1" name="Test box">
      <joint type="SPATIAL_EULER_XYZ" q_initial="0 0 1.0 0 0 0"/>
      <physical>
        <mass>12.5</mass>
        <com_location>0.01 0.0 -0.02</com_location>
        <end_location>0 0 0</end_location>
        <inertia ref="com">
          <Ixx>0.5</Ixx><Iyy>0.6</Iyy><Izz>0.7</Izz><Ixy>0.01</Ixy><Ixz>0.0</Ixz><Iyz>-0.02</Iyz>
        </inertia>
      </physical>
      <parent><num>0</num><location>0 0 0</location></parent>
    </link_rigid>
  </links>
</bodies_system>"#;

/// Eight cables of a 3 x 2 x 2 m box to a flat 0.2 m platform (IPAnema-like); the first set is not the default.
fn cables(reference: &str) -> String {
    let corners: [(f64, f64); 4] = [(-1.5, -1.0), (1.5, -1.0), (1.5, 1.0), (-1.5, 1.0)];
    let mut s = String::from("<?xml version=\"1.0\"?>\n<cables default_cable_set=\"used\">\n<cable_set id=\"other\"></cable_set>\n<cable_set id=\"used\">\n");
    for (k, z) in [(0, 2.0), (1, 0.0)] {
        for (i, (x, y)) in corners.iter().enumerate() {
            let (bx, by, bz) = (0.1 * x.signum(), 0.1 * y.signum(), 0.0);
            s.push_str(&format!(
                "<cable_ideal name=\"c{}\" attachment_reference=\"{reference}\"><properties><force_min>5</force_min><force_max>500</force_max></properties>\
                 <attachments><attachment><link>0</link><location>{x} {y} {z}</location></attachment>\
                 <attachment><link>1</link><location>{bx} {by} {bz}</location></attachment></attachments></cable_ideal>\n",
                4 * k + i + 1
            ));
        }
    }
    s.push_str("</cable_set>\n</cables>\n");
    s
}

const REST: &str = r#"
[drums]
radius = 0.04
inertia = 2e-3

[cables]
stiffness = 5e4

[controller]
kp = [30, 30, 30, 5, 5, 5]
kv = [4, 4, 4, 0.5, 0.5, 0.5]
ki = [5, 5, 5, 1, 1, 1]
kd = 20
gravity_feedforward = true
gains = "a test"

[trajectory]
kind = "hold"
"#;

#[test]
fn a_spatial_model_becomes_a_robot_file_that_loads() {
    let (b, c) = (Path::new("box_bodies.xml"), Path::new("box_cables.xml"));
    let model = read(BODIES, b, &cables("joint"), c).unwrap();
    assert!(model.spatial && model.mass == 12.5 && model.home == [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(model.cable_set, "used");
    assert_eq!(model.cables.len(), 8);
    assert_eq!(model.cables[4].anchor, [-1.5, -1.0, 0.0]);
    let text = model.to_robot_file("test_box", "tests: box_bodies.xml, box_cables.xml", REST);
    let robot = Robot::from_text(&text, Path::new("test_box.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(robot.cables.len(), 8);
    assert_eq!(robot.cables[0].tension_max, 500.0);
    assert_eq!(robot.body.inertia[(1, 2)], -0.02);
    assert_eq!(robot.body.inertia[(2, 1)], -0.02);
    assert_eq!(robot.body.centre_of_mass.z, -0.02);
    // Attachments given from the centre of mass are shifted to the joint.
    let from_com = read(BODIES, b, &cables("com"), c).unwrap();
    assert_eq!(from_com.cables[0].attachment, [-0.1 + 0.01, -0.1, -0.02]);
}

#[test]
fn what_is_not_read_is_refused_by_name() {
    let (b, c) = (Path::new("b.xml"), Path::new("c.xml"));
    let revolute = BODIES.replace("SPATIAL_EULER_XYZ", "SPATIAL_EULER_XZY");
    let e = read(&revolute, b, &cables("joint"), c).unwrap_err().to_string();
    assert!(
        e.starts_with("b.xml: link_rigid.joint.type: SPATIAL_EULER_XZY")
            && e.contains("did you mean SPATIAL_EULER_XYZ"),
        "{e}"
    );
    let vsd = cables("joint").replacen("<cable_ideal", "<cable_vsd", 1).replacen("</cable_ideal>", "</cable_vsd>", 1);
    let e = read(BODIES, b, &vsd, c).unwrap_err().to_string();
    assert!(e.contains("c.xml: cable_set used, cable 1") && e.contains("only cable_ideal"), "{e}");
    let wrong_set = cables("joint").replace("default_cable_set=\"used\"", "default_cable_set=\"usd\"");
    let e = read(BODIES, b, &wrong_set, c).unwrap_err().to_string();
    assert!(e.contains("no cable_set has id usd (did you mean used?)"), "{e}");
    let two = BODIES.replace("</link_rigid>", "</link_rigid><link_rigid num=\"2\" name=\"x\"><joint type=\"PLANAR_XY\"/><physical><mass>1</mass><com_location>0 0 0</com_location><inertia><Ixx>1</Ixx><Iyy>1</Iyy><Izz>1</Izz></inertia></physical><parent><num>1</num><location>0 0 0</location></parent></link_rigid>");
    let e = read(&two, b, &cables("joint"), c).unwrap_err().to_string();
    assert!(e.contains("more than one link"), "{e}");
}
