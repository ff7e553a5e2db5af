//! The robot file's schema as written (serde), and its errors. [`crate::Robot::load`] reads one and checks it.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;

/// The one orientation convention of spatial robot files (CASPR's `SPATIAL_EULER_XYZ`).
pub const SCHEMA: &str = "SPATIAL_EULER_XYZ";

/// A robot file refused: which file, which field, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotError {
    pub file: PathBuf,
    /// The field as a path (`cable[3].attachment`, `platform.inertia`), or `line N` where only that is known.
    pub field: String,
    pub message: String,
}

impl fmt::Display for RobotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file.display(), self.field, self.message)
    }
}

impl std::error::Error for RobotError {}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from (a paper, a data sheet, a CASPR model): required.
    pub source: String,
    /// `planar` (pose x, y, phi) or `spatial` (x, y, z and three angles).
    pub kind: String,
    /// Spatial robots: the convention of the angles in `home` and the trajectory; only `SPATIAL_EULER_XYZ`.
    pub orientation: Option<String>,
    /// The gravity vector in the world frame (m/s^2): [gx, gy] for a planar robot (its plane is vertical when
    /// gy != 0), [gx, gy, gz] for a spatial one.
    pub gravity: Vec<f64>,
    /// The pose at which the drums read zero (L2 = L1) and the simulation starts: [x, y, phi] or
    /// [x, y, z, alpha, beta, gamma].
    pub home: Vec<f64>,
    pub platform: PlatformFile,
    pub drums: DrumsFile,
    /// The motor drives (one per cable, all alike): the drives FMU's defaults; without it, the project's
    /// reference drive.
    pub drives: Option<DrivesFile>,
    /// Values every `[[cable]]` takes unless it gives its own.
    #[serde(default)]
    pub cables: CableDefaults,
    #[serde(rename = "cable", default)]
    pub cable: Vec<CableFile>,
    pub controller: ControllerFile,
    pub trajectory: TrajectoryFile,
    #[serde(default)]
    pub simulation: SimulationFile,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    /// m (kg).
    pub mass: f64,
    /// From the reference point P, in the platform frame (m); [0, 0, 0] if not given.
    pub centre_of_mass: Option<Vec<f64>>,
    /// Spatial: the inertia tensor about the centre of mass in the platform frame, three rows (kg m^2).
    pub inertia: Option<Vec<Vec<f64>>>,
    /// Planar: the inertia about the centre of mass, normal to the plane (kg m^2).
    pub inertia_z: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrumsFile {
    /// r (m).
    pub radius: f64,
    /// I_m, drum and motor inertia (kg m^2).
    pub inertia: f64,
    /// D, viscous damping (N m s/rad).
    #[serde(default)]
    pub damping: f64,
}

/// A motor drive's data sheet, at the drum (after the gear): every key required, as one motor's.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivesFile {
    /// k_t = k_e at the drum (N.m/A and V.s/rad).
    pub torque_constant: f64,
    /// Armature resistance R (ohm).
    pub resistance: f64,
    /// Armature inductance L (H).
    pub inductance: f64,
    /// The current loop's bandwidth (Hz).
    pub bandwidth: f64,
    /// The power stage's |V| limit (V); `inf` for none.
    pub voltage_limit: f64,
    /// The current command's |i*| limit (A); `inf` for none.
    pub current_limit: f64,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableDefaults {
    pub stiffness: Option<f64>,
    pub damping: Option<f64>,
    pub tension_min: Option<f64>,
    pub tension_max: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableFile {
    pub name: Option<String>,
    /// A_i, world frame (m).
    pub anchor: Vec<f64>,
    /// b_i, platform frame from P (m).
    pub attachment: Vec<f64>,
    /// K_i (N/m).
    pub stiffness: Option<f64>,
    /// c_i (N s/m).
    pub damping: Option<f64>,
    pub tension_min: Option<f64>,
    pub tension_max: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// Diagonals of K_P, K_V, K_I: one per pose coordinate.
    pub kp: Vec<f64>,
    pub kv: Vec<f64>,
    pub ki: Vec<f64>,
    /// K_d of eq. 12.
    pub kd: f64,
    /// `min_lift` (the least tensions) or `centre` (nearest the middle of the bounds).
    #[serde(default = "min_lift")]
    pub distribution: String,
    #[serde(default = "yes")]
    pub corrective: bool,
    #[serde(default)]
    pub gravity_feedforward: bool,
    /// How the gains were chosen: required, since the paper's gains need not suit another robot.
    pub gains: String,
}

fn min_lift() -> String {
    "min_lift".into()
}

fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryFile {
    /// `paper` (section IV, planar only), `hold` (stay at home), `waypoints` or `sinusoids`.
    pub kind: String,
    /// waypoints: strictly increasing times (s) ...
    pub times: Option<Vec<f64>>,
    /// ... and a pose at each, in the pose coordinates.
    pub poses: Option<Vec<Vec<f64>>>,
    /// sinusoids: the pose about which they oscillate (home if not given) ...
    pub offset: Option<Vec<f64>>,
    /// ... and the terms.
    #[serde(default)]
    pub term: Vec<SineFile>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineFile {
    /// A pose coordinate by name: x, y, phi (planar); x, y, z, alpha, beta, gamma (spatial).
    pub coordinate: String,
    pub amplitude: f64,
    /// (Hz)
    pub frequency: f64,
    /// (rad)
    #[serde(default)]
    pub phase: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationFile {
    /// Stop time (s) of the robot's own scenario.
    #[serde(default = "twenty")]
    pub stop: f64,
    /// The controller's sampling period and the communication step (s).
    #[serde(default = "millisecond")]
    pub step: f64,
}

impl Default for SimulationFile {
    fn default() -> Self {
        SimulationFile { stop: twenty(), step: millisecond() }
    }
}

fn twenty() -> f64 {
    20.0
}

fn millisecond() -> f64 {
    1e-3
}

/// The dotted path of the key on the line at `offset`: its table header (`[platform]`, `[[cable]]` counted)
/// and its own key, so that a type error names the field.
fn field_at(text: &str, offset: usize) -> String {
    let line_start = text[..offset.min(text.len())].rfind('\n').map_or(0, |k| k + 1);
    let line_number = text[..line_start].matches('\n').count() + 1;
    let line = text[line_start..].lines().next().unwrap_or("");
    let key = line.split('=').next().map(str::trim).filter(|k| !k.is_empty() && !k.starts_with('['));
    let mut table = String::new();
    let mut cable_count = 0;
    let mut term_count = 0;
    // Up to this line, itself included: a table's header names the table (a key missing from it).
    for l in text[..line_start].lines().chain(std::iter::once(line)) {
        let l = l.trim();
        if l == "[[cable]]" {
            cable_count += 1;
            table = format!("cable[{cable_count}]");
        } else if l == "[[trajectory.term]]" {
            term_count += 1;
            table = format!("trajectory.term[{term_count}]");
        } else if l.starts_with('[') {
            table = l.trim_matches(|c| c == '[' || c == ']').trim().to_owned();
        }
    }
    let header = line.trim();
    match (key, table.is_empty()) {
        (Some(k), true) => format!("{k} (line {line_number})"),
        (Some(k), false) => format!("{table}.{k} (line {line_number})"),
        // A table's own header (a key missing from it): the table.
        (None, _) if header.starts_with('[') => format!("{table} (line {line_number})"),
        (None, _) => format!("line {line_number}"),
    }
}

/// serde's "unknown field `x`, expected one of `a`, `b`" with the nearest names offered.
fn with_suggestion(message: &str) -> String {
    let Some(rest) = message.strip_prefix("unknown field `") else { return message.to_owned() };
    let Some((wanted, expected)) = rest.split_once('`') else { return message.to_owned() };
    let names: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    format!("{message}{}", suggest::did_you_mean(wanted, names))
}

impl RobotFile {
    /// Parses `text` (the contents of `file`): syntax, types and unknown keys.
    pub fn parse(text: &str, file: &Path) -> Result<RobotFile, RobotError> {
        toml::from_str(text).map_err(|e| RobotError {
            file: file.to_path_buf(),
            field: e.span().map(|s| field_at(text, s.start)).unwrap_or_else(|| "the file".into()),
            message: with_suggestion(e.message()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_is_named_by_its_table_and_key() {
        let text =
            "name = 1\n[platform]\nmass = \"heavy\"\n[[cable]]\nanchor = 1\n[[cable]]\nanchor = [1]\nattachment = 2\n";
        assert_eq!(field_at(text, text.find("\"heavy").unwrap()), "platform.mass (line 3)");
        assert_eq!(field_at(text, text.find("2\n").unwrap()), "cable[2].attachment (line 8)");
        assert_eq!(field_at(text, 0), "name (line 1)");
    }

    #[test]
    fn an_unknown_key_gets_the_nearest_names() {
        let m = with_suggestion("unknown field `stifness`, expected one of `name`, `anchor`, `stiffness`, `damping`");
        assert!(m.ends_with("(did you mean stiffness?)"), "{m}");
    }
}
