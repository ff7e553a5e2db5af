//! Cable robots as data. A robot is one TOML file ([`file`], documented in the README): planar (x, y, phi) or
//! spatial (position and CASPR's `SPATIAL_EULER_XYZ` angles), its cables, platform, drums, gravity, home pose,
//! controller gains (with how they were chosen) and reference trajectory, and where its numbers come from.
//! [`Robot::load`] reads and checks one, and refuses a bad one naming the file, the field and why. [`caspr`]
//! turns CASPR's `bodies` and `cables` XML into such a file.
//!
//! The checked [`Robot`] has plain vectors; [`with_cables!`] turns its cable count into the const generic the
//! core's fixed-size (allocation-free) models take.

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod caspr;
pub mod file;
mod robot;
pub mod scenario;

pub use file::{RobotError, SCHEMA};
pub use robot::{pose_of as robot_pose, Cable, ControllerSettings, Drum, Holding, Kind, Robot, Trajectory};

/// The cable counts the FMUs are built for: planar robots with 4 to 8 cables, spatial ones with 6 to 12.
pub const PLANAR_CABLES: std::ops::RangeInclusive<usize> = 4..=8;
pub const SPATIAL_CABLES: std::ops::RangeInclusive<usize> = 6..=12;

/// Runs `$body` with `const $n: usize` equal to `$count` (one of 3..=12), or evaluates `$otherwise`.
#[macro_export]
macro_rules! with_cables {
    ($count:expr, |$n:ident| $body:expr, $otherwise:expr) => {
        match $count {
            3 => {
                const $n: usize = 3;
                $body
            }
            4 => {
                const $n: usize = 4;
                $body
            }
            5 => {
                const $n: usize = 5;
                $body
            }
            6 => {
                const $n: usize = 6;
                $body
            }
            7 => {
                const $n: usize = 7;
                $body
            }
            8 => {
                const $n: usize = 8;
                $body
            }
            9 => {
                const $n: usize = 9;
                $body
            }
            10 => {
                const $n: usize = 10;
                $body
            }
            11 => {
                const $n: usize = 11;
                $body
            }
            12 => {
                const $n: usize = 12;
                $body
            }
            _ => $otherwise,
        }
    };
}
