//! The two FMUs' models: the core plant and controller adapted to the [`crate::fmi2::Model`] trait.
//! They live here, not in the cdylib crates, so the packaging tool and the tests can read their variable
//! tables without linking two sets of `fmi2*` symbols into one binary.

pub mod controller;
pub mod plant;

pub use controller::ControllerFmu;
pub use plant::PlantFmu;

use nalgebra::Vector2;

use crate::fmi2::{TableBuilder, Values};
use crate::geometry::Geometry;
use crate::scenario::{paper_geometry, CABLES};

/// Value references of the geometry parameters, which both FMUs have (they must be given the same values).
#[derive(Debug, Clone)]
pub struct GeometryVars {
    anchor: [[usize; 2]; CABLES],
    attachment: [[usize; 2]; CABLES],
}

/// `name[i].x` and `name[i].y` for each cable, in metres, starting at `points`.
fn declare_points(t: &mut TableBuilder, name: &str, symbol: &str, kind: &str, frame: &str, points: &[Vector2<f64>; CABLES]) -> [[usize; 2]; CABLES] {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            let axis = ["x", "y"][k];
            t.parameter(&format!("{name}[{}].{axis}", i + 1), points[i][k], Some("m"), &format!("{symbol}_{n}, {kind} of cable {n} in the {frame} frame", n = i + 1))
        })
    })
}

pub(crate) fn declare_geometry(t: &mut TableBuilder) -> GeometryVars {
    let g = paper_geometry();
    let anchor = declare_points(t, "anchor", "A", "base anchor", "world", g.anchors());
    let attachment = declare_points(t, "attachment", "b", "attachment point", "platform", g.attachments());
    GeometryVars { anchor, attachment }
}

pub(crate) fn geometry(values: &Values, vars: &GeometryVars) -> Result<Geometry<CABLES>, String> {
    let point = |vr: [usize; 2]| Vector2::new(values.real(vr[0]), values.real(vr[1]));
    Geometry::new(vars.anchor.map(point), vars.attachment.map(point)).map_err(|e| e.to_string())
}

/// Declares `name[1]..name[n]` with one call each to `declare(table, name_i, i)`.
pub(crate) fn array<const K: usize>(t: &mut TableBuilder, name: &str, mut declare: impl FnMut(&mut TableBuilder, &str, usize) -> usize) -> [usize; K] {
    std::array::from_fn(|i| declare(t, &format!("{name}[{}]", i + 1), i))
}
