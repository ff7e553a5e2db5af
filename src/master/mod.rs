//! The import side: a small FMI 2.0 co-simulation master that runs any FMI 2.0 CS FMU, ours or not.
//! [`fmu`] opens and loads an FMU, [`slave`] wraps one instance, [`ssp`] reads SSP 1.0 systems, and
//! [`system`] connects and steps them; [`paper`] runs the paper's scenario and draws its figures.

pub mod error;
pub mod fmu;
pub mod model_description;
pub mod paper;
pub mod slave;
pub mod ssp;
pub mod system;

pub use error::{Error, Result};
