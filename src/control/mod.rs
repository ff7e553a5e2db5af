//! The composite controller: robust PID for the rigid model (eq. 3) with the internal force Q (eq. 4),
//! plus the corrective term K_d (L1dot - L2dot) of eq. 12 that damps the fast (cable) subsystem.

pub mod conditions;
pub mod distribution;
pub mod general;
pub mod pid;
pub mod tension;
pub mod trajectory;

pub use distribution::{DistributionRule, TensionBounds, TensionInterval};
pub use pid::{CompositeController, ControllerInput, ControllerOutput, ControllerParams, ControllerSensitivity};
pub use trajectory::{Reference, ReferenceSample};
