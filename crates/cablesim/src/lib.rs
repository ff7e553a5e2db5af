//! cablesim: a small FMI 2.0 co-simulation master, as a library and the `cablesim` binary.
//!
//! What it is: it runs any FMI 2.0 co-simulation FMU, ours or not. [`fmu`] opens an `.fmu` (or an extracted
//! folder), reads its description ([`model_description`]) and loads its binary with all 34 functions through
//! `libloading` and [`fmi2_sys`]; [`slave`] wraps one instance in safe calls whose errors name the instance,
//! the function and the FMU's own log; [`ssp`] reads SSP 1.0 systems; [`system`] connects components and steps
//! them (Gauss-Seidel, Jacobi or sampled, each component at its own rate) and writes FMI cross-check CSVs;
//! [`archive`] unpacks archives within limits, and [`interrupt`] turns Ctrl-C into an error that cleans up.
//!
//! What it is not: no model exchange, no FMI 1.0 or 3.0, and no physics. Its one piece of robot knowledge is
//! [`paper`]: which SSP to run, which columns to record, the paper's divergence criterion, and the plots; every
//! figure it prints comes from the FMUs' outputs.

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod archive;
pub mod cli;
pub mod error;
pub mod fmu;
pub mod interrupt;
pub mod model_description;
pub mod paper;
pub mod slave;
pub mod ssp;
pub mod sweep;
pub mod system;
pub mod xml;

pub use error::{Error, Result};
