//! Cable-driven parallel robots with elastic cables, after Khosravi & Taghirad, "Robust PID Control of
//! Cable-Driven Robots with Elastic Cables".
//!
//! | module | paper |
//! |---|---|
//! | [`geometry`], [`kinematics`] | cable lengths L1, Jacobian J (dL1/dt = J xdot), null space of J^T |
//! | [`plant::elastic`] | the elastic model, eqs. 10-11 |
//! | [`plant::rigid`] | the rigid model, eq. 1 (M_eq, C_eq, N_eq) |
//! | [`control::distribution`] | the internal force Q, eq. 4 |
//! | [`control::pid`] | robust PID, eq. 3, and the composite law, eq. 12 |
//! | [`control::trajectory`] | the reference of section IV |
//! | [`scenario`] | the section IV presets and the sampled closed loop |
//! | [`integrate`] | RK4 and Dormand-Prince 5(4) |
//! | [`fmi2`] | the FMI 2.0 co-simulation export layer (the FMUs' side of the C boundary) |
//! | `master` | the import side: a co-simulation master for any FMI 2.0 FMU (feature `master`) |

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod control;
pub mod error;
pub mod fmi2;
pub mod fmu_models;
pub mod geometry;
pub mod integrate;
pub mod kinematics;
#[cfg(feature = "master")]
pub mod master;
pub mod plant;
pub mod scenario;

pub use error::ModelError;
