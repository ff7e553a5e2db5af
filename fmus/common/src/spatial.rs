//! What the spatial FMUs (`SpatialPlant`, `SpatialController`) share: the geometry parameters both declare
//! (`anchor[i].x` ... `attachment[i].z`, which they must be given alike), and reading values into vectors.

use nalgebra::{SVector, Vector3};

use cablerobot::spatial::SpatialGeometry;
use cablerobot_robots::Robot;
use fmi_export::{TableBuilder, Values};

const AXES: [&str; 3] = ["x", "y", "z"];

/// Value references of each cable's anchor and attachment point.
#[derive(Debug, Clone)]
pub struct SpatialGeometryVars {
    anchor: Vec<[usize; 3]>,
    attachment: Vec<[usize; 3]>,
}

fn declare_point(t: &mut TableBuilder, name: &str, what: &str, frame: &str, i: usize, p: &Vector3<f64>) -> [usize; 3] {
    std::array::from_fn(|k| {
        t.parameter(
            &format!("{name}[{}].{}", i + 1, AXES[k]),
            p[k],
            Some("m"),
            &format!("{what} of cable {} in the {frame} frame", i + 1),
        )
    })
}

/// The robot's anchors and attachment points as parameters, starting at the robot file's values.
pub fn declare_spatial_geometry(t: &mut TableBuilder, robot: &Robot) -> SpatialGeometryVars {
    let n = robot.cables.len();
    let anchor =
        (0..n).map(|i| declare_point(t, "anchor", "base anchor A", "world", i, &robot.cables[i].anchor)).collect();
    let attachment = (0..n)
        .map(|i| declare_point(t, "attachment", "attachment point b", "platform", i, &robot.cables[i].attachment))
        .collect();
    SpatialGeometryVars { anchor, attachment }
}

/// The geometry of the parameters' current values.
pub fn spatial_geometry<const N: usize>(
    values: &Values,
    v: &SpatialGeometryVars,
) -> Result<SpatialGeometry<N>, String> {
    let point = |vr: &[usize; 3]| Vector3::new(values.real(vr[0]), values.real(vr[1]), values.real(vr[2]));
    SpatialGeometry::new(std::array::from_fn(|i| point(&v.anchor[i])), std::array::from_fn(|i| point(&v.attachment[i])))
        .map_err(|e| e.to_string())
}

/// The Reals at `vrs` as a vector.
pub fn real_vector<const K: usize>(values: &Values, vrs: &[usize]) -> SVector<f64, K> {
    SVector::from_fn(|i, _| values.real(vrs[i]))
}
