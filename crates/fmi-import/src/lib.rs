//! fmi-import: opens FMI 2.0 and FMI 3.0 FMUs and calls them, co-simulation and model exchange, the import side
//! of the project beside `fmi-export`. It knows no model and runs no simulation: a master (`cablesim`) is built
//! on it.
//!
//! - [`fmu`] opens an `.fmu` archive or an extracted folder ([`archive`] unpacks within limits, into the unpack
//!   [`cache`] or a private temporary folder), reads its description and loads the binary of each interface it
//!   declares and ships for this platform (one library when co-simulation and model exchange share a
//!   modelIdentifier, two when not) through `libloading`, [`fmi2_sys`] and [`fmi3_sys`].
//! - [`description`] is one model of a modelDescription.xml for both standards, read by [`description::fmi2`] or
//!   [`description::fmi3`] (FMI 3.0 arrays become their scalars, named as FMI 2.0 names them).
//! - [`instance`] is one instance type over both standards ([`instance::Slave`]): safe calls for co-simulation
//!   and model exchange, and the directional derivatives an FMU provides, whose errors ([`error`]) keep the
//!   instance, the function, the status and the FMU's log.
//! - [`interrupt`] is a stop request that long work checks; [`suggest`] finds the names nearest to a wrong one;
//!   [`xml`] reads XML into serde structs with errors that name the line.
//!
//! - [`value`] is a value of any variable, exact (every integer width, Binary, String), and the one check of what
//!   a variable can hold ([`value::Kind`]).
//!
//! What it does not: no FMI 1.0, no scheduled execution, no FMU state (get/set/serialize); Clock variables are
//! neither read nor written.
//!
//! ```no_run
//! use fmi_import::fmu::Fmu;
//! use fmi_import::instance::{Experiment, Interface, Slave};
//! # fn main() -> fmi_import::Result<()> {
//! let fmu = std::rc::Rc::new(Fmu::open(std::path::Path::new("BouncingBall.fmu"))?);
//! let ball = Slave::instantiate(fmu, "ball", false, Interface::CoSimulation)?;
//! ball.setup_experiment(Experiment { start: 0.0, stop: Some(3.0), tolerance: None })?;
//! ball.enter_initialization_mode()?;
//! ball.exit_initialization_mode()?;
//! let h = ball.variable("h")?.clone();
//! for k in 0..300 {
//!     ball.do_step(k as f64 * 0.01, 0.01)?;
//!     println!("{:.2} {:?}", (k + 1) as f64 * 0.01, ball.get(&h)?);
//! }
//! ball.terminate()
//! # }
//! ```

#![warn(missing_docs)]

pub mod archive;
pub mod cache;
pub mod description;
pub mod error;
pub mod fmu;
pub mod instance;
pub mod interrupt;
pub use suggest;
pub mod value;
pub mod xml;

pub use error::{Error, Result};
