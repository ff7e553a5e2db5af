//! cablesim: an FMI 2.0 and FMI 3.0 master for co-simulation and model-exchange FMUs, as a library and the
//! `cablesim` binary. It knows no model: what it runs, records and measures is said by the user, on the command
//! line or in a study spec.
//!
//! It is built on [`fmi_import`], which opens FMUs (archive, unpack cache, FMI 2.0 and 3.0 descriptions,
//! binaries) and calls their instances. On top of it: [`ssp`] reads SSP 1.0 systems; [`system`] connects
//! components and steps them (Gauss-Seidel, Jacobi or sampled, each component at its own rate; the
//! model-exchange components integrated together by [`continuous`], explicitly or with the stiff [`bdf`]
//! solver) into [`sinks`] (memory, streamed CSV), feeding [`input`] files; a component's request to end the
//! simulation is the run's normal end; [`study`] runs a system many times from a spec (grids, random draws,
//! variants) and measures, judges and plots each run; [`cross_check`] runs an FMI cross-check vendor tree;
//! [`names`] resolves the names and patterns users write; [`error`] keeps the facts of what failed, the
//! import's errors whole; [`interrupt`] turns Ctrl-C into an error that cleans up; [`linear`] linearizes a system
//! at an operating point into its closed loop's matrices and modes.
//!
//! What it is not: no FMI 1.0, no scheduled execution, no exact Jacobian of several coupled model-exchange
//! members in the stiff solver (finite differences; one member's own comes from its directional derivatives),
//! Clock variables neither read nor written; no physics, no plots of any particular model.

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod bdf;
pub mod cli;
pub mod continuous;
pub mod cross_check;
pub mod error;
pub mod info;
pub mod input;
pub mod interrupt;
pub mod linear;
pub mod names;
pub mod plot;
pub mod run;
pub mod sinks;
pub mod ssp;
pub mod study;
pub mod system;

pub use error::{Error, Result};
