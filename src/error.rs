//! One error type for the physics and control core: every message names the quantity that is wrong.

use std::fmt;

/// What went wrong in the core library. The `Display` text is what an FMU logs and what the master prints.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A scalar parameter is outside its valid range (e.g. `mass must be > 0, got -1`).
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// The geometry cannot be used at all (too few cables, non-finite coordinates, coincident points).
    InvalidGeometry(String),
    /// The Jacobian transpose loses rank at a pose: the platform cannot resist every wrench there.
    SingularJacobian { pose: [f64; 3] },
    /// No strictly positive vector spans the null space of J^T at a pose: cables cannot all be kept taut.
    NotFullyConstrained { pose: [f64; 3], null_vector: Vec<f64> },
    /// A state or input became NaN or infinite.
    NonFinite { what: String, time: f64 },
    /// The adaptive solver could not meet its tolerance with a usable step.
    StepSizeUnderflow { time: f64, step: f64 },
    /// The tension bounds cannot be met by any internal force along the null vector.
    InfeasibleTensions { lower: f64, upper: f64 },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::InvalidParameter { name, value, requirement } => {
                write!(f, "parameter {name} must be {requirement}, got {value}")
            }
            ModelError::InvalidGeometry(why) => write!(f, "invalid geometry: {why}"),
            ModelError::SingularJacobian { pose } => write!(
                f,
                "the Jacobian J^T is singular at pose (x={}, y={}, phi={}): the anchors and attachment points do not span the planar wrench space",
                pose[0], pose[1], pose[2]
            ),
            ModelError::NotFullyConstrained { pose, null_vector } => write!(
                f,
                "the robot is not fully constrained at pose (x={}, y={}, phi={}): the null vector of J^T {:?} is not strictly positive, so the cables cannot all be kept in tension",
                pose[0], pose[1], pose[2], null_vector
            ),
            ModelError::NonFinite { what, time } if time.is_nan() => write!(f, "{what} is not finite"),
            ModelError::NonFinite { what, time } => write!(f, "{what} is not finite at t = {time}"),
            ModelError::StepSizeUnderflow { time, step } => write!(
                f,
                "the Dormand-Prince solver cannot meet its tolerances at t = {time}: step size fell to {step:e}"
            ),
            ModelError::InfeasibleTensions { lower, upper } => write!(
                f,
                "tension bounds are infeasible: the internal force must satisfy {lower} <= lambda <= {upper}"
            ),
        }
    }
}

impl std::error::Error for ModelError {}

/// Checks `value > 0` and finite, naming the parameter otherwise.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "finite and > 0" })
    }
}

/// Checks `value >= 0` and finite, naming the parameter otherwise.
pub fn require_non_negative(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "finite and >= 0" })
    }
}

/// Checks that `value` is finite, naming the parameter otherwise.
pub fn require_finite(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter { name, value, requirement: "finite" })
    }
}
