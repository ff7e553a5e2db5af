//! Cable-driven parallel robots with elastic cables, after Khosravi & Taghirad, "Robust PID Control of
//! Cable-Driven Robots with Elastic Cables": the physics and control core.
//!
//! What it is: the robot's geometry and kinematics, the elastic and rigid plant models, the integrators, the
//! control laws, the paper's reference trajectory and its scenario presets, all in safe Rust with
//! fixed-size nalgebra types so that the per-step code allocates nothing.
//!
//! What it is not: no FFI, no XML, no FMI. The FMUs (`fmus/plant`, `fmus/controller`) adapt these models to the
//! `fmi-export` crate's model trait; the `cablesim` master runs them without knowing this crate.
//!
//! | module | paper |
//! |---|---|
//! | [`geometry`], [`kinematics`] | cable lengths L1, Jacobian J (dL1/dt = J xdot), null space of J^T |
//! | [`plant::elastic`] | the elastic model, eqs. 10-11 |
//! | [`plant::rigid`] | the rigid model, eq. 1 (M_eq, C_eq, N_eq) |
//! | [`control::distribution`] | the internal force Q, eq. 4 |
//! | [`control::pid`] | robust PID, eq. 3, and the composite law, eq. 12 |
//! | [`control::trajectory`] | the reference of section IV |
//! | [`drives`] | the motor drives the paper takes as ideal (u delivered at once) |
//! | [`scenario`] | the section IV presets and the sampled closed loop |
//! | [`integrate`] | RK4 and Dormand-Prince 5(4) |

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod control;
pub mod drives;
pub mod error;
pub mod geometry;
pub mod integrate;
pub mod kinematics;
pub mod plant;
pub mod scenario;
pub mod spatial;

pub use error::ModelError;
