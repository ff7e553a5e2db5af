//! The master's errors, as values that keep the facts: the instance, function, status and log of a failed FMI
//! call (the import's [`fmi_import::Error`], kept whole), the file, the spec field or the command-line option at
//! fault. Callers decide by matching on them
//! ([`Error::root`], [`Error::is_interrupted`], [`Error::fmi_failure`]); the text is only for people.

use std::path::PathBuf;

pub use fmi_import::error::{Status, LOG_LINES_SHOWN};

#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Opening, reading or calling an FMU failed: a failed FMI call, a NULL instance, a bad archive or
    /// description.
    #[error(transparent)]
    Fmu(fmi_import::Error),
    /// Ctrl-C or SIGTERM came during the work.
    #[error("interrupted")]
    Interrupted,
    /// A file could not be read or written.
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: std::io::Error },
    /// A field of a spec file (a study, a sweep) is wrong; `field` is its path in the file (`parameter[0].count`).
    #[error("{}: {field}: {message}", .file.display())]
    Spec { file: PathBuf, field: String, message: String },
    /// A command-line option's value is wrong; `option` is the option as written (`--set`).
    #[error("{option} {value}: {message}")]
    Option { option: String, value: String, message: String },
    /// Anything else the input gets wrong, said in words.
    #[error("{0}")]
    Invalid(String),
    /// What was being done when `source` happened.
    #[error("{context}: {source}")]
    Context { context: String, source: Box<Error> },
}

impl Error {
    /// The innermost error, under every [`Error::Context`].
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. } => source.root(),
            other => other,
        }
    }

    pub fn is_interrupted(&self) -> bool {
        match self.root() {
            Error::Interrupted => true,
            Error::Fmu(e) => e.is_interrupted(),
            _ => false,
        }
    }

    /// The failed FMI call underneath, if that is what this is: (instance, function, status, log lines).
    pub fn fmi_failure(&self) -> Option<(&str, &str, Status, &[String])> {
        match self.root() {
            Error::Fmu(e) => e.fmi_failure(),
            _ => None,
        }
    }

    /// The message in one line: the context and what failed, without the FMU's log.
    pub fn headline(&self) -> String {
        match self {
            Error::Fmu(e) => e.headline(),
            Error::Context { context, source } => format!("{context}: {}", source.headline()),
            other => other.to_string().lines().next().unwrap_or_default().to_owned(),
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::Io { path: path.into(), source }
    }

    pub fn option(option: &str, value: &str, message: impl Into<String>) -> Error {
        Error::Option { option: option.into(), value: value.into(), message: message.into() }
    }

    /// This error with `context` said in front of it.
    pub fn within(self, context: impl Into<String>) -> Error {
        Error::Context { context: context.into(), source: Box::new(self) }
    }

    /// A [`Error::Spec`] for `file` from an error said about one of its fields, or else with the error as
    /// the message.
    pub fn in_spec(self, file: impl Into<PathBuf>) -> Error {
        match self {
            Error::Spec { field, message, .. } => Error::Spec { file: file.into(), field, message },
            other => other.within(file.into().display().to_string()),
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

impl From<fmi_import::Error> for Error {
    fn from(e: fmi_import::Error) -> Error {
        match e {
            fmi_import::Error::Interrupted => Error::Interrupted,
            other => Error::Fmu(other),
        }
    }
}

/// Builds an [`Error::Invalid`] from a format string.
macro_rules! fail {
    ($($arg:tt)*) => { $crate::error::Error::Invalid(format!($($arg)*)) };
}
pub(crate) use fail;

/// Builds an [`Error::Spec`] (with the file filled in later, by [`Error::in_spec`]) from a field and a message.
macro_rules! spec_error {
    ($field:expr, $($arg:tt)*) => {
        $crate::error::Error::Spec { file: std::path::PathBuf::new(), field: $field.to_string(), message: format!($($arg)*) }
    };
}
pub(crate) use spec_error;

/// Adds what was being done in front of an error.
pub trait Context<T> {
    fn context(self, what: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: Into<Error>> Context<T> for std::result::Result<T, E> {
    fn context(self, what: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| e.into().within(what()))
    }
}

/// Wraps an I/O error with the path it happened on.
pub trait IoContext<T> {
    fn at(self, path: &std::path::Path) -> Result<T>;
}

impl<T> IoContext<T> for std::io::Result<T> {
    fn at(self, path: &std::path::Path) -> Result<T> {
        self.map_err(|e| Error::io(path, e))
    }
}

/// Where a file is written before it is renamed into place: `.partial` before its extension (`a.png` is
/// `a.partial.png`, so that a writer that goes by the extension still knows the format).
pub fn partial_path(path: &std::path::Path) -> PathBuf {
    match (path.file_stem(), path.extension()) {
        (Some(stem), Some(ext)) => {
            let mut name = stem.to_owned();
            name.push(".partial.");
            name.push(ext);
            path.with_file_name(name)
        }
        _ => path.with_extension("partial"),
    }
}

/// Where output `path` is written: the file itself, or a symlink's target (followed, so that the link stays a
/// link); refused, named, where it is not a file cablesim may replace through a rename (a directory, a device
/// such as /dev/full, a FIFO, a socket) or its folder does not exist.
pub fn output_target(path: &std::path::Path) -> Result<PathBuf> {
    use std::os::unix::fs::FileTypeExt;
    let refuse = |why: String| Error::Invalid(format!("{}: {why}", path.display()));
    let mut target = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&target) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&target).map_err(|e| Error::io(&target, e))?;
                target = target.parent().map_or(link.clone(), |p| p.join(&link));
            }
            _ => break,
        }
    }
    if let Ok(m) = std::fs::metadata(&target) {
        let t = m.file_type();
        let what = if t.is_dir() {
            "a directory"
        } else if t.is_char_device() || t.is_block_device() {
            "a device"
        } else if t.is_fifo() {
            "a FIFO"
        } else if t.is_socket() {
            "a socket"
        } else {
            ""
        };
        if !what.is_empty() {
            return Err(refuse(format!(
                "is {what}, not a file cablesim may replace (it writes a new file and renames it into place)"
            )));
        }
    }
    let folder = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    if !folder.is_dir() {
        return Err(refuse(format!("the folder {} does not exist", folder.display())));
    }
    Ok(target)
}

/// Writes `path` through its [`partial_path`] with `write`, renamed into place once whole: a reader never sees a
/// half-written file, and a failure leaves neither. A symlink is followed; what is no file is refused
/// ([`output_target`]).
pub fn write_via_partial(
    path: &std::path::Path,
    write: impl FnOnce(&std::path::Path) -> Result<()>,
) -> Result<PathBuf> {
    let path = &output_target(path)?;
    let partial = partial_path(path);
    let done = write(&partial).and_then(|_| std::fs::rename(&partial, path).map_err(|e| Error::io(path, e)));
    if done.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    done.map(|_| path.to_path_buf())
}

/// Writes `bytes` to `path` through [`write_via_partial`].
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    write_via_partial(path, |partial| std::fs::write(partial, bytes).map_err(|e| Error::io(path, e))).map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_and_the_facts_are_found_under_any_context() {
        let e = Error::from(fmi_import::Error::Fmi {
            instance: "a".into(),
            function: "fmi2DoStep".into(),
            status: Status::Error,
            log: vec!["why".into()],
        });
        let wrapped = e.within("component a").within("run 3");
        assert_eq!(
            wrapped.fmi_failure().map(|f| (f.0, f.1, f.2, f.3.len())),
            Some(("a", "fmi2DoStep", Status::Error, 1))
        );
        assert_eq!(wrapped.to_string(), "run 3: component a: a: fmi2DoStep returned Error\nthe FMU's log:\nwhy");
        assert!(Error::Interrupted.within("x").is_interrupted());
        assert!(!fail!("no").is_interrupted());
    }

    #[test]
    fn a_failed_atomic_write_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("cablesim-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("a.json");
        write_atomically(&target, b"1").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"1");
        let missing = dir.join("no/such/folder.json");
        let err = write_atomically(&missing, b"1").unwrap_err().to_string();
        assert!(err.contains(&format!("the folder {} does not exist", dir.join("no/such").display())), "{err}");
        assert_eq!(partial_path(std::path::Path::new("o/a.png")), std::path::Path::new("o/a.partial.png"));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// What cablesim writes goes through a rename: a device, a FIFO or a directory in its place is refused by
    /// name (as root, /dev/full used to be replaced by a regular file), and a symlink is followed, so that the
    /// link stays and its target gets the bytes.
    #[test]
    fn outputs_that_are_no_file_are_refused_and_a_symlink_is_followed() {
        use std::os::unix::fs::FileTypeExt;
        let dir = std::env::temp_dir().join(format!("cablesim-targets-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        for (path, says) in [
            (std::path::PathBuf::from("/dev/full"), "/dev/full: is a device, not a file cablesim may replace"),
            (dir.join("sub"), "sub: is a directory, not a file cablesim may replace"),
        ] {
            let err = write_atomically(&path, b"1").unwrap_err().to_string();
            assert!(err.contains(says), "{err}");
        }
        assert!(std::path::Path::new("/dev/full").metadata().unwrap().file_type().is_char_device());
        let fifo = dir.join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success());
        let err = write_atomically(&fifo, b"1").unwrap_err().to_string();
        assert!(err.contains("fifo: is a FIFO"), "{err}");
        let (target, link) = (dir.join("sub/target.csv"), dir.join("link.csv"));
        std::os::unix::fs::symlink("sub/target.csv", &link).unwrap();
        write_atomically(&link, b"2").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link stays a link");
        assert_eq!(std::fs::read(&target).unwrap(), b"2");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
