//! The checked robot: every field of the file validated, with the defaults of `[cables]` applied, and the
//! core's parameter types built from it.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

use cablerobot::control::distribution::TensionBounds;
use cablerobot::control::general::GeneralControllerParams;
use cablerobot::control::tension::{distribute, CableBounds, DistributionOutcome};
use cablerobot::control::trajectory::{CoordinateReference, SineTerm, Spline};
use cablerobot::control::DistributionRule;
use cablerobot::drives::{DriveParams, REFERENCE_DRIVE};
use cablerobot::spatial::kinematics::pseudo_inverse;
use cablerobot::spatial::rotation::euler_xyz_angular_velocity;
use cablerobot::spatial::{RigidBody, SpatialGeometry, SpatialKinematics, SpatialPlantParams, SpatialPose};

use crate::file::{CableFile, RobotError, RobotFile, SCHEMA};
use crate::{PLANAR_CABLES, SPATIAL_CABLES};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Pose (x, y, phi) in the x-y plane; three degrees of freedom.
    Planar,
    /// Pose (x, y, z) and CASPR's XYZ Euler angles (alpha, beta, gamma); six degrees of freedom.
    Spatial,
}

impl Kind {
    pub fn dof(self) -> usize {
        match self {
            Kind::Planar => 3,
            Kind::Spatial => 6,
        }
    }

    /// The pose coordinates' names, in order.
    pub fn coordinates(self) -> &'static [&'static str] {
        match self {
            Kind::Planar => &["x", "y", "phi"],
            Kind::Spatial => &["x", "y", "z", "alpha", "beta", "gamma"],
        }
    }

    /// The points' dimension: 2 in the plane, 3 in space.
    fn points(self) -> usize {
        match self {
            Kind::Planar => 2,
            Kind::Spatial => 3,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Kind::Planar => "planar",
            Kind::Spatial => "spatial",
        }
    }
}

/// How the robot holds its platform at the home pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Holding {
    /// Tensions in the null space of J^T can all be positive: any wrench can be resisted.
    FullyConstrained,
    /// They cannot: gravity keeps the cables taut (a crane-like robot).
    Suspended,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Cable {
    pub name: String,
    /// A_i, world frame (z = 0 for a planar robot).
    pub anchor: Vector3<f64>,
    /// b_i, platform frame from P.
    pub attachment: Vector3<f64>,
    pub stiffness: f64,
    pub damping: f64,
    pub tension_min: f64,
    pub tension_max: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drum {
    pub radius: f64,
    pub inertia: f64,
    pub damping: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSettings {
    pub kp: Vec<f64>,
    pub kv: Vec<f64>,
    pub ki: Vec<f64>,
    pub kd: f64,
    pub rule: DistributionRule,
    pub corrective: bool,
    pub gravity_feedforward: bool,
    /// How the gains were chosen.
    pub gains: String,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory {
    /// The paper's section IV reference (planar).
    Paper,
    /// Stay at the home pose.
    Hold,
    /// Waypoints or sinusoids in the pose coordinates.
    Data(CoordinateReference),
}

/// A robot file, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub file: PathBuf,
    pub name: String,
    pub description: String,
    pub source: String,
    pub kind: Kind,
    /// The gravity vector (world frame; z = 0 for a planar robot).
    pub gravity: Vector3<f64>,
    /// The home pose in the pose coordinates.
    pub home: Vec<f64>,
    pub body: RigidBody,
    pub drum: Drum,
    /// The file's motor drives, or the project's reference drive (`cablerobot::drives::REFERENCE_DRIVE`).
    pub drives: DriveParams,
    /// Whether `drives` is the file's (false: the reference drive).
    pub drives_given: bool,
    pub cables: Vec<Cable>,
    pub controller: ControllerSettings,
    pub trajectory: Trajectory,
    pub holding: Holding,
    pub stop: f64,
    pub step: f64,
}

/// Builds errors for one file.
struct Refuse<'a>(&'a Path);

impl Refuse<'_> {
    fn at(&self, field: impl Into<String>, message: impl Into<String>) -> RobotError {
        RobotError { file: self.0.to_path_buf(), field: field.into(), message: message.into() }
    }
}

fn finite_vector(r: &Refuse, field: &str, values: &[f64], len: usize, what: &str) -> Result<Vec<f64>, RobotError> {
    if values.len() != len {
        return Err(r.at(field, format!("{len} numbers expected ({what}), got {}", values.len())));
    }
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(r.at(field, format!("number {} is {}, not a finite number", k + 1, values[k])));
    }
    Ok(values.to_vec())
}

fn positive(r: &Refuse, field: &str, value: f64) -> Result<f64, RobotError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(r.at(field, format!("must be a finite number > 0, got {value}")))
    }
}

fn non_negative(r: &Refuse, field: &str, value: f64) -> Result<f64, RobotError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(r.at(field, format!("must be a finite number >= 0, got {value}")))
    }
}

/// A 2-D point in the plane z = 0, or a 3-D point.
fn point(r: &Refuse, field: &str, values: &[f64], kind: Kind) -> Result<Vector3<f64>, RobotError> {
    let v = finite_vector(r, field, values, kind.points(), &format!("a {} point", kind.name()))?;
    Ok(Vector3::new(v[0], v[1], v.get(2).copied().unwrap_or(0.0)))
}

impl Robot {
    /// Reads and checks a robot file.
    pub fn load(path: &Path) -> Result<Robot, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|e| Refuse(path).at("the file", e.to_string()))?;
        Robot::from_text(&text, path)
    }

    /// Checks the contents of a robot file named `path`.
    pub fn from_text(text: &str, path: &Path) -> Result<Robot, RobotError> {
        let file = RobotFile::parse(text, path)?;
        check(file, &Refuse(path))
    }

    pub fn dof(&self) -> usize {
        self.kind.dof()
    }

    /// The home pose as a spatial pose (a planar robot's in the plane z = 0, turned about z by phi).
    pub fn home_pose(&self) -> SpatialPose {
        pose_of(self.kind, &self.home)
    }

    /// Each cable's bounds.
    pub fn bounds<const N: usize>(&self) -> CableBounds<N> {
        CableBounds {
            min: SVector::from_fn(|i, _| self.cables[i].tension_min),
            max: SVector::from_fn(|i, _| self.cables[i].tension_max),
        }
    }

    fn require_cables<const N: usize>(&self) -> Result<(), String> {
        if self.cables.len() == N {
            Ok(())
        } else {
            Err(format!("{} has {} cables, not {N}", self.name, self.cables.len()))
        }
    }

    /// The spatial geometry (a planar robot's in the plane z = 0).
    pub fn spatial_geometry<const N: usize>(&self) -> Result<SpatialGeometry<N>, String> {
        self.require_cables::<N>()?;
        SpatialGeometry::new(
            std::array::from_fn(|i| self.cables[i].anchor),
            std::array::from_fn(|i| self.cables[i].attachment),
        )
        .map_err(|e| e.to_string())
    }

    /// The spatial plant's parameters.
    pub fn spatial_plant_params<const N: usize>(&self) -> Result<SpatialPlantParams<N>, String> {
        let d = &self.drum;
        Ok(SpatialPlantParams {
            geometry: self.spatial_geometry()?,
            body: self.body,
            gravity: self.gravity,
            stiffness: SVector::from_fn(|i, _| self.cables[i].stiffness),
            cable_damping: SVector::from_fn(|i, _| self.cables[i].damping),
            drum_radius: SVector::repeat(d.radius),
            motor_inertia: SVector::repeat(d.inertia),
            motor_damping: SVector::repeat(d.damping),
            viscous_friction: Vector6::zeros(),
            home: self.home_pose(),
            cable_model: cablerobot::plant::CableModel::Unilateral,
        })
    }

    /// The general controller's parameters for a spatial robot.
    pub fn spatial_controller_params<const N: usize>(
        &self,
    ) -> Result<GeneralControllerParams<SpatialGeometry<N>, 6, N>, String> {
        if self.kind != Kind::Spatial {
            return Err(format!("{} is a planar robot", self.name));
        }
        let c = &self.controller;
        let gains = |g: &[f64]| SVector::<f64, 6>::from_column_slice(g);
        Ok(GeneralControllerParams {
            platform: self.spatial_geometry()?,
            drum_radius: self.drum.radius,
            kp: gains(&c.kp),
            kv: gains(&c.kv),
            ki: gains(&c.ki),
            kd: c.kd,
            bounds: self.bounds(),
            rule: c.rule,
            corrective: c.corrective,
            gravity_feedforward: c.gravity_feedforward.then_some((self.body, self.gravity)),
        })
    }

    /// The reference pose and twist at t (spatial coordinates for either kind). Allocates nothing: the
    /// controller FMUs call it every step.
    pub fn reference(&self, t: f64) -> (SpatialPose, Vector6<f64>) {
        let (mut coordinates, mut rates) = ([0.0; 6], [0.0; 6]);
        let dof = self.dof();
        match &self.trajectory {
            Trajectory::Hold => coordinates[..dof].copy_from_slice(&self.home),
            Trajectory::Paper => {
                let s = cablerobot::control::Reference::Paper.sample(t);
                coordinates[..3].copy_from_slice(s.position.as_slice());
                rates[..3].copy_from_slice(s.velocity.as_slice());
            }
            Trajectory::Data(r) if self.kind == Kind::Planar => {
                let [p, v, _] = r.sample::<3>(t);
                coordinates[..3].copy_from_slice(p.as_slice());
                rates[..3].copy_from_slice(v.as_slice());
            }
            Trajectory::Data(r) => {
                let [p, v, _] = r.sample::<6>(t);
                coordinates.copy_from_slice(p.as_slice());
                rates.copy_from_slice(v.as_slice());
            }
        };
        (pose_of(self.kind, &coordinates), twist_of(self.kind, &coordinates, &rates))
    }
}

/// The pose of coordinates (x, y, phi) or (x, y, z, alpha, beta, gamma).
pub fn pose_of(kind: Kind, c: &[f64]) -> SpatialPose {
    match kind {
        Kind::Planar => SpatialPose::from_euler_xyz(Vector3::new(c[0], c[1], 0.0), Vector3::new(0.0, 0.0, c[2])),
        Kind::Spatial => SpatialPose::from_euler_xyz(Vector3::new(c[0], c[1], c[2]), Vector3::new(c[3], c[4], c[5])),
    }
}

/// The twist (v, omega) of coordinates changing at `rates`.
fn twist_of(kind: Kind, c: &[f64], rates: &[f64]) -> Vector6<f64> {
    match kind {
        Kind::Planar => Vector6::new(rates[0], rates[1], 0.0, 0.0, 0.0, rates[2]),
        Kind::Spatial => {
            let omega = euler_xyz_angular_velocity(
                &Vector3::new(c[3], c[4], c[5]),
                &Vector3::new(rates[3], rates[4], rates[5]),
            );
            Vector6::new(rates[0], rates[1], rates[2], omega.x, omega.y, omega.z)
        }
    }
}

/// A limit: > 0, `inf` for none.
fn limit(r: &Refuse, field: &str, value: f64) -> Result<f64, RobotError> {
    if value > 0.0 {
        Ok(value)
    } else {
        Err(r.at(field, format!("must be > 0 (inf: no limit), got {value}")))
    }
}

fn drives(r: &Refuse, d: &crate::file::DrivesFile) -> Result<DriveParams, RobotError> {
    Ok(DriveParams {
        torque_constant: positive(r, "drives.torque_constant", d.torque_constant)?,
        resistance: positive(r, "drives.resistance", d.resistance)?,
        inductance: positive(r, "drives.inductance", d.inductance)?,
        bandwidth: positive(r, "drives.bandwidth", d.bandwidth)?,
        voltage_limit: limit(r, "drives.voltage_limit", d.voltage_limit)?,
        current_limit: limit(r, "drives.current_limit", d.current_limit)?,
        substep: REFERENCE_DRIVE.substep,
    })
}

fn one_of<'a>(r: &Refuse, field: &str, value: &str, allowed: &[&'a str]) -> Result<&'a str, RobotError> {
    allowed.iter().copied().find(|a| *a == value).ok_or_else(|| {
        r.at(
            field,
            format!(
                "`{value}` is not one of {}{}",
                allowed.join(", "),
                suggest::did_you_mean(value, allowed.iter().copied())
            ),
        )
    })
}

fn check(f: RobotFile, r: &Refuse) -> Result<Robot, RobotError> {
    if f.name.is_empty()
        || !f.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || f.name.starts_with(|c: char| c.is_ascii_digit())
    {
        return Err(r.at(
            "name",
            format!("`{}`: letters, digits and _ only, not starting with a digit (it names the FMUs)", f.name),
        ));
    }
    if f.source.trim().is_empty() {
        return Err(r.at("source", "say where the numbers come from (a paper, a data sheet, a CASPR model)"));
    }
    let kind = match one_of(r, "kind", &f.kind, &["planar", "spatial"])? {
        "planar" => Kind::Planar,
        _ => Kind::Spatial,
    };
    match (kind, f.orientation.as_deref()) {
        (Kind::Spatial, None) => {}
        (Kind::Spatial, Some(o)) => {
            one_of(r, "orientation", o, &[SCHEMA])?;
        }
        (Kind::Planar, Some(_)) => {
            return Err(r.at("orientation", "a planar robot has one angle, phi: give no orientation convention"))
        }
        (Kind::Planar, None) => {}
    }
    let gravity = point(r, "gravity", &f.gravity, kind)?;
    if kind == Kind::Planar && gravity.x != 0.0 {
        return Err(r.at("gravity", "the planar model takes gravity along y: give [0, gy]"));
    }
    let dof = kind.dof();
    let home = finite_vector(r, "home", &f.home, dof, &format!("the pose {}", kind.coordinates().join(", ")))?;
    let body = body(r, &f, kind)?;
    let drum = Drum {
        radius: positive(r, "drums.radius", f.drums.radius)?,
        inertia: positive(r, "drums.inertia", f.drums.inertia)?,
        damping: non_negative(r, "drums.damping", f.drums.damping)?,
    };
    let (drives, drives_given) = match &f.drives {
        Some(d) => (drives(r, d)?, true),
        None => (REFERENCE_DRIVE, false),
    };
    let range = if kind == Kind::Planar { PLANAR_CABLES } else { SPATIAL_CABLES };
    if !range.contains(&f.cable.len()) {
        return Err(r.at(
            "cable",
            format!(
                "{} [[cable]] tables: a {} robot has {} to {} here",
                f.cable.len(),
                kind.name(),
                range.start(),
                range.end()
            ),
        ));
    }
    let cables = f.cable.iter().enumerate().map(|(i, c)| cable(r, i, c, &f, kind)).collect::<Result<Vec<_>, _>>()?;
    let controller = controller(r, &f, kind)?;
    let trajectory = trajectory(r, &f, kind, &home)?;
    let stop = positive(r, "simulation.stop", f.simulation.stop)?;
    let step = positive(r, "simulation.step", f.simulation.step)?;
    if step > stop {
        return Err(r.at("simulation.step", format!("{step} s is longer than the simulation ({stop} s)")));
    }
    let mut robot = Robot {
        file: r.0.to_path_buf(),
        name: f.name,
        description: f.description,
        source: f.source,
        kind,
        gravity,
        home,
        body,
        drum,
        drives,
        drives_given,
        cables,
        controller,
        trajectory,
        holding: Holding::FullyConstrained,
        stop,
        step,
    };
    robot.holding = holding(r, &robot)?;
    if robot.kind == Kind::Planar && robot.holding == Holding::Suspended {
        return Err(r.at(
            "cable",
            "a suspended planar robot: the planar model takes fully constrained robots only (its geometry check needs positive tensions in the null space of J^T); describe it as a spatial robot",
        ));
    }
    if robot.controller.rule == DistributionRule::Centre {
        if let Some(i) = robot.cables.iter().position(|c| !c.tension_max.is_finite()) {
            return Err(
                r.at(format!("cable[{}].tension_max", i + 1), "distribution = centre needs a finite tension_max")
            );
        }
    }
    Ok(robot)
}

fn body(r: &Refuse, f: &RobotFile, kind: Kind) -> Result<RigidBody, RobotError> {
    let p = &f.platform;
    let mass = positive(r, "platform.mass", p.mass)?;
    let com = match &p.centre_of_mass {
        None => Vector3::zeros(),
        Some(c) => point(r, "platform.centre_of_mass", c, kind)?,
    };
    let inertia = match (kind, &p.inertia, p.inertia_z) {
        (Kind::Planar, None, Some(iz)) => {
            if com != Vector3::zeros() {
                return Err(r.at(
                    "platform.centre_of_mass",
                    "the planar model takes the centre of mass at P: give [0, 0] or none",
                ));
            }
            // Only Iz acts in the plane; the other two moments make a body that could exist.
            let iz = positive(r, "platform.inertia_z", iz)?;
            Matrix3::from_diagonal(&Vector3::new(0.5 * iz, 0.5 * iz, iz))
        }
        (Kind::Planar, _, _) => {
            return Err(r.at("platform.inertia_z", "a planar robot gives inertia_z (kg m^2) and no inertia tensor"))
        }
        (Kind::Spatial, Some(rows), None) => {
            if rows.len() != 3 || rows.iter().any(|row| row.len() != 3) {
                return Err(r.at(
                    "platform.inertia",
                    "three rows of three numbers expected (kg m^2, about the centre of mass, platform frame)",
                ));
            }
            Matrix3::from_fn(|i, j| rows[i][j])
        }
        (Kind::Spatial, _, _) => {
            return Err(
                r.at("platform.inertia", "a spatial robot gives the inertia tensor as three rows, and no inertia_z")
            )
        }
    };
    let body = RigidBody { mass, centre_of_mass: com, inertia };
    body.validate().map_err(|e| r.at("platform.inertia", e))?;
    Ok(body)
}

fn cable(r: &Refuse, i: usize, c: &CableFile, f: &RobotFile, kind: Kind) -> Result<Cable, RobotError> {
    let field = |k: &str| format!("cable[{}].{k}", i + 1);
    let value = |k: &str, own: Option<f64>, default: Option<f64>| {
        own.or(default).ok_or_else(|| r.at(field(k), format!("no {k}: give it in this [[cable]] or in [cables]")))
    };
    let d = &f.cables;
    let tension_min = non_negative(r, &field("tension_min"), value("tension_min", c.tension_min, d.tension_min)?)?;
    let tension_max = value("tension_max", c.tension_max, d.tension_max)?;
    if tension_max.is_nan() || tension_max <= tension_min {
        return Err(r.at(field("tension_max"), format!("{tension_max} is not above tension_min = {tension_min}")));
    }
    Ok(Cable {
        name: c.name.clone().unwrap_or_else(|| format!("cable {}", i + 1)),
        anchor: point(r, &field("anchor"), &c.anchor, kind)?,
        attachment: point(r, &field("attachment"), &c.attachment, kind)?,
        stiffness: positive(r, &field("stiffness"), value("stiffness", c.stiffness, d.stiffness)?)?,
        damping: non_negative(r, &field("damping"), c.damping.or(d.damping).unwrap_or(0.0))?,
        tension_min,
        tension_max,
    })
}

fn gains(r: &Refuse, field: &str, g: &[f64], kind: Kind) -> Result<Vec<f64>, RobotError> {
    let g = finite_vector(r, field, g, kind.dof(), &format!("one per coordinate {}", kind.coordinates().join(", ")))?;
    match g.iter().position(|&v| v < 0.0) {
        Some(k) => Err(r.at(field, format!("gain {} ({}) is negative: {}", k + 1, kind.coordinates()[k], g[k]))),
        None => Ok(g),
    }
}

fn controller(r: &Refuse, f: &RobotFile, kind: Kind) -> Result<ControllerSettings, RobotError> {
    let c = &f.controller;
    if c.gains.trim().is_empty() {
        return Err(r.at("controller.gains", "say how the gains were chosen (the paper's need not suit this robot)"));
    }
    let rule = match one_of(r, "controller.distribution", &c.distribution, &["min_lift", "centre"])? {
        "min_lift" => DistributionRule::MinLift,
        _ => DistributionRule::Centre,
    };
    Ok(ControllerSettings {
        kp: gains(r, "controller.kp", &c.kp, kind)?,
        kv: gains(r, "controller.kv", &c.kv, kind)?,
        ki: gains(r, "controller.ki", &c.ki, kind)?,
        kd: non_negative(r, "controller.kd", c.kd)?,
        rule,
        corrective: c.corrective,
        gravity_feedforward: c.gravity_feedforward,
        gains: c.gains.clone(),
    })
}

fn trajectory(r: &Refuse, f: &RobotFile, kind: Kind, home: &[f64]) -> Result<Trajectory, RobotError> {
    let t = &f.trajectory;
    let dof = kind.dof();
    let unused = |k: &str, given: bool| {
        if given {
            Err(r.at(format!("trajectory.{k}"), format!("not used by kind = \"{}\"", t.kind)))
        } else {
            Ok(())
        }
    };
    match one_of(r, "trajectory.kind", &t.kind, &["paper", "hold", "waypoints", "sinusoids"])? {
        "paper" if kind == Kind::Spatial => {
            Err(r.at("trajectory.kind", "the paper's trajectory is planar (x, y, phi)"))
        }
        k @ ("paper" | "hold") => {
            unused("times", t.times.is_some())?;
            unused("poses", t.poses.is_some())?;
            unused("offset", t.offset.is_some())?;
            unused("term", !t.term.is_empty())?;
            Ok(if k == "paper" { Trajectory::Paper } else { Trajectory::Hold })
        }
        "waypoints" => {
            unused("offset", t.offset.is_some())?;
            unused("term", !t.term.is_empty())?;
            let times = t.times.clone().ok_or_else(|| r.at("trajectory.times", "waypoints need times"))?;
            let poses = t.poses.clone().ok_or_else(|| r.at("trajectory.poses", "waypoints need poses"))?;
            Spline::new(times, poses, dof)
                .map(|s| Trajectory::Data(CoordinateReference::Waypoints(s)))
                .map_err(|e| r.at("trajectory.poses", e))
        }
        _ => {
            unused("times", t.times.is_some())?;
            unused("poses", t.poses.is_some())?;
            let offset = match &t.offset {
                Some(o) => finite_vector(r, "trajectory.offset", o, dof, "the pose the sinusoids oscillate about")?,
                None => home.to_vec(),
            };
            let terms = t
                .term
                .iter()
                .enumerate()
                .map(|(k, s)| {
                    let field = |n: &str| format!("trajectory.term[{}].{n}", k + 1);
                    let name = one_of(r, &field("coordinate"), &s.coordinate, kind.coordinates())?;
                    let coordinate = kind.coordinates().iter().position(|c| *c == name).expect("found above");
                    for (n, v) in [("amplitude", s.amplitude), ("phase", s.phase)] {
                        if !v.is_finite() {
                            return Err(r.at(field(n), format!("{v} is not a finite number")));
                        }
                    }
                    let frequency = non_negative(r, &field("frequency"), s.frequency)?;
                    Ok(SineTerm { coordinate, amplitude: s.amplitude, frequency, phase: s.phase })
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Trajectory::Data(CoordinateReference::Sinusoids { offset, terms }))
        }
    }
}

/// The Jacobian at the home pose in the robot's own coordinates (the planar robot's x, y, phi columns).
fn home_jacobian<const N: usize>(
    robot: &Robot,
    r: &Refuse,
) -> Result<(SMatrix<f64, N, 6>, SpatialKinematics<N>), RobotError> {
    let geometry = robot.spatial_geometry::<N>().map_err(|e| r.at("cable", e))?;
    let kin = SpatialKinematics::at(&geometry, &robot.home_pose()).map_err(|e| {
        let text = e.to_string();
        // "cable 3 has zero length ..." names the cable: say it in the field.
        let n = text.split_whitespace().nth(3).and_then(|w| w.parse::<usize>().ok());
        r.at(
            n.map_or("cable".into(), |n| format!("cable[{n}].attachment")),
            format!("at the home pose {}", text.trim_start_matches("invalid geometry: ")),
        )
    })?;
    Ok((kin.jacobian, kin))
}

/// Fully constrained, or suspended and held by gravity, at the home pose, within the tension bounds there.
fn holding(r: &Refuse, robot: &Robot) -> Result<Holding, RobotError> {
    crate::with_cables!(
        robot.cables.len(),
        |N| holding_n::<N>(r, robot),
        unreachable!("the cable count is checked first")
    )
}

fn holding_n<const N: usize>(r: &Refuse, robot: &Robot) -> Result<Holding, RobotError> {
    let (j6, kin) = home_jacobian::<N>(robot, r)?;
    let gravity_load = robot.body.gravity_load(&kin.rotation, &robot.gravity);
    let bounds: CableBounds<N> = robot.bounds();
    let lifted = CableBounds::uniform(&TensionBounds { min: 1.0, max: f64::INFINITY });
    match robot.kind {
        Kind::Planar => {
            let j: SMatrix<f64, N, 3> = SMatrix::from_fn(|i, k| j6[(i, [0, 1, 5][k])]);
            let g = Vector3::new(gravity_load[0], gravity_load[1], gravity_load[5]);
            classify(r, robot, &j, &g, &bounds, &lifted)
        }
        Kind::Spatial => classify(r, robot, &j6, &gravity_load, &bounds, &lifted),
    }
}

fn classify<const N: usize, const D: usize>(
    r: &Refuse,
    robot: &Robot,
    j: &SMatrix<f64, N, D>,
    gravity_load: &SVector<f64, D>,
    bounds: &CableBounds<N>,
    lifted: &CableBounds<N>,
) -> Result<Holding, RobotError> {
    if pseudo_inverse(j).is_none() {
        return Err(r.at(
            "cable",
            format!(
                "the Jacobian is singular at the home pose {:?}: the cables cannot resist every wrench there (their lines do not span the {} wrench space)",
                robot.home,
                robot.kind.name()
            ),
        ));
    }
    let outcome = |f: &SVector<f64, D>, b: &CableBounds<N>| {
        distribute(j, f, &SVector::zeros(), b)
            .map(|d| (d.outcome, d.tensions))
            .map_err(|e| r.at("cable", e.to_string()))
    };
    let zero = SVector::<f64, D>::zeros();
    let fully = outcome(&zero, lifted)?.0 == DistributionOutcome::WithinBounds;
    let (weight, tensions) = outcome(&(-gravity_load), bounds)?;
    match (fully, weight) {
        (_, DistributionOutcome::WithinBounds) => Ok(if fully { Holding::FullyConstrained } else { Holding::Suspended }),
        (true, _) => Err(r.at(
            "home",
            format!("holding the platform at the home pose needs tensions outside the cables' bounds (nearest: {:?} N)", tensions.as_slice()),
        )),
        (false, _) => Err(r.at(
            "cable",
            "neither fully constrained nor held by gravity at the home pose: no positive tensions in the null space of J^T, and the weight cannot be held with every cable within its bounds",
        )),
    }
}
