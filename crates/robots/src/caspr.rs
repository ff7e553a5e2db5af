//! CASPR's model files read into a robot file. CASPR (Lau et al., github.com/darwinlau/CASPR) describes a robot
//! by a `bodies` XML (the links: joint type, mass, centre of mass, inertia) and a `cables` XML (each cable's two
//! attachments and force limits). One rigid link with a `PLANAR_XY` or `SPATIAL_EULER_XYZ` joint and
//! `cable_ideal` cables is read; anything else is refused by name.
//!
//! What CASPR does not describe (cable stiffness, drums, controller gains, trajectory, the plant's simulation
//! settings) comes from a second robot file's sections (`rest`), so that nothing is invented: the written file
//! says which values came from where.

use std::path::Path;

use serde::Deserialize;

use crate::file::RobotError;

#[derive(Debug, Deserialize)]
struct BodiesSystem {
    links: Links,
}

#[derive(Debug, Deserialize)]
struct Links {
    #[serde(rename = "$value", default)]
    items: Vec<LinkElement>,
}

#[derive(Debug, Deserialize)]
enum LinkElement {
    #[serde(rename = "link_rigid")]
    Rigid(Box<LinkRigid>),
    #[serde(other)]
    Other,
}

#[derive(Debug, Deserialize)]
struct LinkRigid {
    #[serde(rename = "@name", default)]
    name: String,
    joint: Joint,
    physical: Physical,
    parent: Parent,
}

#[derive(Debug, Deserialize)]
struct Joint {
    #[serde(rename = "@type")]
    kind: String,
    #[serde(rename = "@q_initial", default)]
    q_initial: Option<String>,
}

#[derive(Debug, Deserialize)]
struct Physical {
    mass: f64,
    com_location: String,
    inertia: Inertia,
}

#[derive(Debug, Deserialize)]
struct Inertia {
    #[serde(rename = "@ref", default)]
    reference: Option<String>,
    #[serde(rename = "Ixx")]
    ixx: f64,
    #[serde(rename = "Iyy")]
    iyy: f64,
    #[serde(rename = "Izz")]
    izz: f64,
    #[serde(rename = "Ixy", default)]
    ixy: f64,
    #[serde(rename = "Ixz", default)]
    ixz: f64,
    #[serde(rename = "Iyz", default)]
    iyz: f64,
}

#[derive(Debug, Deserialize)]
struct Parent {
    num: u32,
    location: String,
}

#[derive(Debug, Deserialize)]
struct Cables {
    #[serde(rename = "@default_cable_set")]
    default_cable_set: String,
    #[serde(rename = "cable_set", default)]
    sets: Vec<CableSet>,
}

#[derive(Debug, Deserialize)]
struct CableSet {
    #[serde(rename = "@id")]
    id: String,
    #[serde(rename = "$value", default)]
    items: Vec<CableElement>,
}

#[derive(Debug, Deserialize)]
enum CableElement {
    #[serde(rename = "cable_ideal")]
    Ideal(CableIdeal),
    #[serde(other)]
    Other,
}

#[derive(Debug, Deserialize)]
struct CableIdeal {
    #[serde(rename = "@name", default)]
    name: String,
    #[serde(rename = "@attachment_reference", default)]
    attachment_reference: Option<String>,
    properties: CableProperties,
    attachments: Attachments,
}

#[derive(Debug, Deserialize)]
struct CableProperties {
    force_min: f64,
    force_max: f64,
}

#[derive(Debug, Deserialize)]
struct Attachments {
    #[serde(rename = "attachment", default)]
    list: Vec<Attachment>,
}

#[derive(Debug, Deserialize)]
struct Attachment {
    link: u32,
    location: String,
}

/// A CASPR robot as read: one rigid body and its cables, in CASPR's frames (attachments from the joint).
#[derive(Debug, Clone, PartialEq)]
pub struct CasprRobot {
    pub link_name: String,
    /// true for `SPATIAL_EULER_XYZ`, false for `PLANAR_XY`.
    pub spatial: bool,
    pub mass: f64,
    pub centre_of_mass: [f64; 3],
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the centre of mass.
    pub inertia: [f64; 6],
    pub home: Vec<f64>,
    pub cable_set: String,
    pub cables: Vec<CasprCable>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CasprCable {
    pub name: String,
    pub anchor: [f64; 3],
    /// From the joint (the platform's reference point), whatever CASPR's `attachment_reference`.
    pub attachment: [f64; 3],
    pub force_min: f64,
    pub force_max: f64,
}

fn refuse(file: &Path, field: impl Into<String>, message: impl Into<String>) -> RobotError {
    RobotError { file: file.to_path_buf(), field: field.into(), message: message.into() }
}

fn numbers(file: &Path, field: &str, text: &str, len: usize) -> Result<Vec<f64>, RobotError> {
    let values: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
    match values {
        Ok(v) if v.len() == len && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(refuse(file, field, format!("`{text}`: {len} finite numbers separated by spaces expected"))),
    }
}

fn triple(file: &Path, field: &str, text: &str) -> Result<[f64; 3], RobotError> {
    let v = numbers(file, field, text, 3)?;
    Ok([v[0], v[1], v[2]])
}

fn parse<T: for<'de> Deserialize<'de>>(text: &str, file: &Path) -> Result<T, RobotError> {
    quick_xml::de::from_str(text).map_err(|e| refuse(file, "the file", format!("not a CASPR file of this kind: {e}")))
}

/// Reads CASPR's bodies and cables XML (their texts and their paths, for the messages).
pub fn read(bodies: &str, bodies_path: &Path, cables: &str, cables_path: &Path) -> Result<CasprRobot, RobotError> {
    let system: BodiesSystem = parse(bodies, bodies_path)?;
    let mut links = system.links.items.into_iter();
    let link = match (links.next(), links.next()) {
        (Some(LinkElement::Rigid(l)), None) => *l,
        (Some(LinkElement::Rigid(_)), Some(_)) => {
            return Err(refuse(
                bodies_path,
                "links",
                "more than one link: only single-body robots (one link_rigid) are read",
            ))
        }
        _ => {
            return Err(refuse(
                bodies_path,
                "links",
                "no link_rigid: only single-body robots (one link_rigid) are read",
            ))
        }
    };
    let spatial = match link.joint.kind.as_str() {
        "SPATIAL_EULER_XYZ" => true,
        "PLANAR_XY" => false,
        other => {
            return Err(refuse(
                bodies_path,
                "link_rigid.joint.type",
                format!(
                    "{other}: only PLANAR_XY and SPATIAL_EULER_XYZ are read{}",
                    suggest::did_you_mean(other, ["PLANAR_XY", "SPATIAL_EULER_XYZ"])
                ),
            ))
        }
    };
    if link.parent.num != 0 || triple(bodies_path, "link_rigid.parent.location", &link.parent.location)? != [0.0; 3] {
        return Err(refuse(bodies_path, "link_rigid.parent", "the link must hang from the base (num 0) at its origin"));
    }
    if link.physical.inertia.reference.as_deref().is_some_and(|r| r != "com") {
        return Err(refuse(
            bodies_path,
            "link_rigid.physical.inertia.ref",
            "only inertia about the centre of mass (ref=\"com\") is read",
        ));
    }
    let dof = if spatial { 6 } else { 3 };
    let home = match &link.joint.q_initial {
        Some(q) => numbers(bodies_path, "link_rigid.joint.q_initial", q, dof)?,
        None => vec![0.0; dof],
    };
    let com = triple(bodies_path, "link_rigid.physical.com_location", &link.physical.com_location)?;
    let i = &link.physical.inertia;
    let set: Cables = parse(cables, cables_path)?;
    let ids: Vec<&str> = set.sets.iter().map(|s| s.id.as_str()).collect();
    let chosen = set.sets.iter().find(|s| s.id == set.default_cable_set).ok_or_else(|| {
        refuse(
            cables_path,
            "cables.default_cable_set",
            format!(
                "no cable_set has id {}{}",
                set.default_cable_set,
                suggest::did_you_mean(&set.default_cable_set, ids.iter().copied())
            ),
        )
    })?;
    let cables = chosen
        .items
        .iter()
        .enumerate()
        .map(|(k, c)| match c {
            CableElement::Ideal(c) => cable(cables_path, k, c, com),
            CableElement::Other => Err(refuse(
                cables_path,
                format!("cable_set {}, cable {}", chosen.id, k + 1),
                "only cable_ideal cables are read",
            )),
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CasprRobot {
        link_name: link.name,
        spatial,
        mass: link.physical.mass,
        centre_of_mass: com,
        inertia: [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz],
        home,
        cable_set: chosen.id.clone(),
        cables,
    })
}

fn cable(file: &Path, k: usize, c: &CableIdeal, com: [f64; 3]) -> Result<CasprCable, RobotError> {
    let field = format!("cable {} ({})", k + 1, c.name);
    let on = |link: u32| c.attachments.list.iter().filter(move |a| a.link == link);
    let (base, platform): (Vec<_>, Vec<_>) = (on(0).collect(), on(1).collect());
    if base.len() != 1 || platform.len() != 1 || c.attachments.list.len() != 2 {
        return Err(refuse(
            file,
            field,
            "one attachment on link 0 (the base) and one on link 1 (the platform) expected",
        ));
    }
    let anchor = triple(file, &format!("{field}: base location"), &base[0].location)?;
    let mut attachment = triple(file, &format!("{field}: platform location"), &platform[0].location)?;
    match c.attachment_reference.as_deref() {
        None | Some("joint") => {}
        // From the centre of mass: shift to the joint, which is what our attachment points are measured from.
        Some("com") => (0..3).for_each(|a| attachment[a] += com[a]),
        Some(other) => {
            return Err(refuse(
                file,
                format!("{field}: attachment_reference"),
                format!("{other}: only joint and com are read"),
            ))
        }
    }
    Ok(CasprCable {
        name: c.name.clone(),
        anchor,
        attachment,
        force_min: c.properties.force_min,
        force_max: c.properties.force_max,
    })
}

fn list(v: &[f64]) -> String {
    format!("[{}]", v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "))
}

impl CasprRobot {
    /// The robot file: CASPR's numbers, and `rest` (the text of a robot file's drums, `[cables]` stiffness and
    /// damping, controller, trajectory and simulation sections) for what CASPR does not give. `gravity` is
    /// CASPR's, (0, 0, -9.81): normal to a `PLANAR_XY` robot's plane, so [0, 0] in the plane.
    pub fn to_robot_file(&self, name: &str, source: &str, rest: &str) -> String {
        let spatial = self.spatial;
        let point = |p: &[f64; 3]| if spatial { list(p) } else { list(&p[..2]) };
        let mut out = String::new();
        out.push_str(&format!(
            "# Written from CASPR's model files by `cargo xtask robot-from-caspr`: {}.\n",
            self.link_name
        ));
        out.push_str(&format!(
            "name = {name:?}\nsource = {source:?}\nkind = \"{}\"\n",
            if spatial { "spatial" } else { "planar" }
        ));
        if spatial {
            out.push_str("orientation = \"SPATIAL_EULER_XYZ\"\ngravity = [0.0, 0.0, -9.81]\n");
        } else {
            out.push_str("# CASPR's gravity is along -z, normal to a PLANAR_XY robot's plane.\ngravity = [0.0, 0.0]\n");
        }
        out.push_str(&format!("home = {}\n\n[platform]\nmass = {:?}\n", list(&self.home), self.mass));
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        if spatial {
            out.push_str(&format!("centre_of_mass = {}\n", point(&self.centre_of_mass)));
            out.push_str(&format!(
                "inertia = [{}, {}, {}]\n",
                list(&[ixx, ixy, ixz]),
                list(&[ixy, iyy, iyz]),
                list(&[ixz, iyz, izz])
            ));
        } else {
            out.push_str(&format!("inertia_z = {izz:?}\n"));
        }
        for c in &self.cables {
            out.push_str(&format!(
                "\n[[cable]]\nname = {:?}\nanchor = {}\nattachment = {}\ntension_min = {:?}\ntension_max = {:?}\n",
                c.name,
                point(&c.anchor),
                point(&c.attachment),
                c.force_min,
                c.force_max
            ));
        }
        out.push_str("\n# Not in CASPR's files: from the rest file.\n");
        out.push_str(rest);
        out
    }
}

#[cfg(test)]
mod tests;
