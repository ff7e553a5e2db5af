//! What the cable-robot FMUs (`CableRobotPlant`, `CableRobotController`) share: the geometry parameters both
//! declare (they must be given the same values), the conversion of those values into the core's
//! [`Geometry`], and a helper that declares `name[1]..name[n]`.
//!
//! For the spatial FMUs: the robot a robot-configured binary serves ([`robot`]) and their shared geometry
//! parameters ([`spatial`]).
//!
//! It is not an FMU and exports nothing; each FMU crate adapts its own model.

pub mod robot;
pub mod spatial;

use nalgebra::Vector2;

use cablerobot::geometry::Geometry;
use cablerobot::integrate::Solver;
use cablerobot::scenario::CABLES;
use fmi_export::{TableBuilder, Values};

/// `version` of the FMUs' descriptions.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// `generationTool` of the FMUs' descriptions.
pub const GENERATION_TOOL: &str = concat!("cablerobot ", env!("CARGO_PKG_VERSION"));

/// Value references of the geometry parameters, which both FMUs have (they must be given the same values).
#[derive(Debug, Clone)]
pub struct GeometryVars {
    anchor: [[usize; 2]; CABLES],
    attachment: [[usize; 2]; CABLES],
}

/// `name[i].x` and `name[i].y` for each cable, in metres, starting at `points`.
fn declare_points(
    t: &mut TableBuilder,
    name: &str,
    symbol: &str,
    kind: &str,
    frame: &str,
    points: &[Vector2<f64>; CABLES],
) -> [[usize; 2]; CABLES] {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let axis = ["x", "y"][k];
            t.parameter(
                &format!("{name}[{}].{axis}", i + 1),
                points[i][k],
                Some("m"),
                &format!("{symbol}_{n}, {kind} of cable {n} in the {frame} frame", n = i + 1),
            )
        })
    })
}

/// Declares the geometry parameters, starting at `g`.
pub fn declare_geometry(t: &mut TableBuilder, g: &Geometry<CABLES>) -> GeometryVars {
    let anchor = declare_points(t, "anchor", "A", "base anchor", "world", g.anchors());
    let attachment = declare_points(t, "attachment", "b", "attachment point", "platform", g.attachments());
    GeometryVars { anchor, attachment }
}

pub fn geometry(values: &Values, vars: &GeometryVars) -> Result<Geometry<CABLES>, String> {
    let point = |vr: [usize; 2]| Vector2::new(values.real(vr[0]), values.real(vr[1]));
    Geometry::new(vars.anchor.map(point), vars.attachment.map(point)).map_err(|e| e.to_string())
}

/// Declares the scalars `name[1]..name[n]` with one call each to `declare(table, name_i, i)`: for a vector whose
/// components differ in unit (a wrench), which FMI 3.0 cannot hold in one array; a cable vector is
/// [`TableBuilder::array`].
pub fn array<const K: usize>(
    t: &mut TableBuilder,
    name: &str,
    mut declare: impl FnMut(&mut TableBuilder, &str, usize) -> usize,
) -> [usize; K] {
    std::array::from_fn(|i| declare(t, &format!("{name}[{}]", i + 1), i))
}

/// The paragraph of both FMUs' documentation/index.html that says what they are and how to connect them.
pub const ABOUT_HTML: &str = r#"<p>An FMI 2.0 and FMI 3.0 FMU (each archive co-simulation and model exchange, one binary for both standards) of the <code>cablerobot</code> project, implementing M. A. Khosravi and H. D. Taghirad,
<em>Robust PID Control of Cable-Driven Robots with Elastic Cables</em>. Plant and controller are separate FMUs
(<code>CableRobotPlant</code>, <code>CableRobotController</code>) that any FMI 2.0 master composes: connect the plant's
<code>x, y, phi, vx, vy, omega, L1dot[i], L2dot[i]</code> to the controller's inputs of the same name, and the controller's
<code>u[i]</code> to the plant's <code>u[i]</code>. Give both FMUs the same geometry parameters.</p>
<p>Defaults are those of the robot file the FMU carries (<code>resources/robot.toml</code>): for the paper's robot, its section IV
scenario (K = 1000 N/m, K<sub>P</sub> = 250, K<sub>V</sub> = 40, K<sub>I</sub> = 20, K<sub>d</sub> = 350) on the KNTU planar frame
with a 0.5 m end-effector bar.</p>
<p>Sign convention: holding cable i at tension &tau; takes u<sub>i</sub> = &minus;r &tau;.</p>
<p>Model exchange: the continuous states are the variables whose <code>der(&hellip;)</code> is listed below, in that order.</p>"#;

/// The plants' internal solver from their `solver` selector (1: RK4 with `solver_step`; 2: Dormand-Prince with
/// `rtol`, `atol`), checked.
pub fn solver_of(
    values: &Values,
    solver: usize,
    solver_step: usize,
    rtol: usize,
    atol: usize,
) -> Result<Solver, String> {
    let solver = match values.integer(solver) {
        1 => Solver::Rk4 { step: values.real(solver_step) },
        2 => Solver::DormandPrince { rtol: values.real(rtol), atol: values.real(atol), max_step: f64::INFINITY },
        other => return Err(format!("parameter solver = {other}: use 1 (RK4) or 2 (Dormand-Prince)")),
    };
    solver.validate().map_err(|e| e.to_string())?;
    Ok(solver)
}
