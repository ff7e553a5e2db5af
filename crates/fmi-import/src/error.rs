//! The import's errors, as values that keep the facts: the instance, function, status and log of a failed FMI
//! call, the file at fault. Callers decide by matching on them ([`Error::root`], [`Error::is_interrupted`],
//! [`Error::fmi_failure`]); the text is only for people.

use std::fmt;
use std::path::PathBuf;

/// An FMI status, as the master reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// fmi2OK / fmi3OK.
    Ok,
    /// The call succeeded with something worth logging.
    Warning,
    /// The call could not be done as asked (a step that was not taken, a value that was refused).
    Discard,
    /// The call failed; the instance can be freed, and for FMI 3.0 reset.
    Error,
    /// The call failed and no instance of the FMU can be used any more.
    Fatal,
    /// FMI 2.0 asynchronous co-simulation: the step is still being done.
    Pending,
    /// A number outside the standard's enumeration.
    Unknown(u32),
}

impl Status {
    /// The status an FMI function returned, as the number it is in C.
    pub fn from_raw(status: u32) -> Status {
        match status {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            n => Status::Unknown(n),
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Ok => f.write_str("OK"),
            Status::Warning => f.write_str("Warning"),
            Status::Discard => f.write_str("Discard"),
            Status::Error => f.write_str("Error"),
            Status::Fatal => f.write_str("Fatal"),
            Status::Pending => f.write_str("Pending"),
            Status::Unknown(n) => write!(f, "status {n}"),
        }
    }
}

/// The last lines of an FMU's log, as shown under a failed call.
pub const LOG_LINES_SHOWN: usize = 10;

fn log_suffix(log: &[String]) -> String {
    if log.is_empty() {
        String::new()
    } else {
        format!("\nthe FMU's log:\n{}", log[log.len().saturating_sub(LOG_LINES_SHOWN)..].join("\n"))
    }
}

/// What failed in opening, reading or calling an FMU, with the facts.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An FMI function returned a status worse than Warning.
    #[error("{instance}: {function} returned {status}{}", log_suffix(.log))]
    Fmi {
        /// The instance's name.
        instance: String,
        /// The FMI function, as the standard names it (`fmi2DoStep`).
        function: String,
        /// What it returned.
        status: Status,
        /// The last lines the FMU logged before it returned.
        log: Vec<String>,
    },
    /// fmi2Instantiate (or an fmi3Instantiate function) returned NULL.
    #[error("{instance}: fmi2Instantiate of {} returned NULL{}", .fmu.display(), log_suffix(.log))]
    NotInstantiated {
        /// The instance's name.
        instance: String,
        /// The FMU it was to be an instance of.
        fmu: PathBuf,
        /// What the FMU logged before it returned NULL.
        log: Vec<String>,
    },
    /// [`crate::interrupt::request`] came during the work (a master's Ctrl-C).
    #[error("interrupted")]
    Interrupted,
    /// A file could not be read or written.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// Anything else an FMU or its caller gets wrong, said in words.
    #[error("{0}")]
    Invalid(String),
    /// What was being done when `source` happened.
    #[error("{context}: {source}")]
    Context {
        /// What was being done.
        context: String,
        /// What happened.
        source: Box<Error>,
    },
}

impl Error {
    /// The innermost error, under every [`Error::Context`].
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. } => source.root(),
            other => other,
        }
    }

    /// Whether the work stopped because it was asked to ([`Error::Interrupted`] under any context).
    pub fn is_interrupted(&self) -> bool {
        matches!(self.root(), Error::Interrupted)
    }

    /// The failed FMI call underneath, if that is what this is: (instance, function, status, log lines).
    pub fn fmi_failure(&self) -> Option<(&str, &str, Status, &[String])> {
        match self.root() {
            Error::Fmi { instance, function, status, log } => Some((instance, function, *status, log)),
            _ => None,
        }
    }

    /// The message in one line: the context and what failed, without the FMU's log.
    pub fn headline(&self) -> String {
        match self {
            Error::Fmi { instance, function, status, .. } => format!("{instance}: {function} returned {status}"),
            Error::NotInstantiated { instance, fmu, .. } => {
                format!("{instance}: fmi2Instantiate of {} returned NULL", fmu.display())
            }
            Error::Context { context, source } => format!("{context}: {}", source.headline()),
            other => other.to_string().lines().next().unwrap_or_default().to_owned(),
        }
    }

    /// An [`Error::Io`] on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::Io { path: path.into(), source }
    }

    /// This error with `context` said in front of it.
    pub fn within(self, context: impl Into<String>) -> Error {
        Error::Context { context: context.into(), source: Box::new(self) }
    }
}

/// A result whose error is the import's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Builds an [`Error::Invalid`] from a format string.
macro_rules! fail {
    ($($arg:tt)*) => { $crate::error::Error::Invalid(format!($($arg)*)) };
}
pub(crate) use fail;

/// Adds what was being done in front of an error.
pub trait Context<T> {
    /// The error, if any, within `what()`.
    fn context(self, what: impl FnOnce() -> String) -> Result<T>;
}

impl<T> Context<T> for Result<T> {
    fn context(self, what: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| e.within(what()))
    }
}

/// Wraps an I/O error with the path it happened on.
pub trait IoContext<T> {
    /// The error, if any, as an [`Error::Io`] on `path`.
    fn at(self, path: &std::path::Path) -> Result<T>;
}

impl<T> IoContext<T> for std::io::Result<T> {
    fn at(self, path: &std::path::Path) -> Result<T> {
        self.map_err(|e| Error::io(path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_and_the_facts_are_found_under_any_context() {
        let e = Error::Fmi {
            instance: "a".into(),
            function: "fmi2DoStep".into(),
            status: Status::Error,
            log: vec!["why".into()],
        };
        let wrapped = e.within("component a").within("run 3");
        assert_eq!(
            wrapped.fmi_failure().map(|f| (f.0, f.1, f.2, f.3.len())),
            Some(("a", "fmi2DoStep", Status::Error, 1))
        );
        assert_eq!(wrapped.to_string(), "run 3: component a: a: fmi2DoStep returned Error\nthe FMU's log:\nwhy");
        assert_eq!(wrapped.headline(), "run 3: component a: a: fmi2DoStep returned Error");
        assert!(Error::Interrupted.within("x").is_interrupted());
        assert!(!fail!("no").is_interrupted());
    }
}
