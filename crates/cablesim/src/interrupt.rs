//! Ctrl-C (SIGINT) and SIGTERM, turned into an error the run returns: so that every temporary folder and
//! partial CSV is removed by its owner's drop on the way out, instead of the process dying where it stands.
//! The signal sets the import's stop request ([`fmi_import::interrupt`]), which an archive being unpacked checks
//! too.

//!
//! An FMU inside a step that does not return (a step of days at a fixed internal step) never reaches a check:
//! a second signal then ends the process where it stands, exit status 130, removing the partial files
//! registered with [`remove_on_forced_exit`] first (what the unwinding would have removed).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};

use super::error::{Error, Result};

/// The files a forced exit removes: the partial files being written.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Catches SIGINT and SIGTERM from now on (once per process; later calls do nothing): the first asks the run to
/// stop at its next check, a second ends the process at once.
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if !is_set() {
                fmi_import::interrupt::request();
                return;
            }
            // ctrlc runs this on a thread of its own, not in the signal handler: removing files is safe here.
            if let Ok(pending) = PENDING.lock() {
                for path in pending.iter() {
                    let _ = std::fs::remove_file(path);
                }
            }
            eprintln!(
                "cablesim: a second signal: stopping at once (a component had not returned from its step); the partial files are removed"
            );
            std::process::exit(130);
        });
    });
}

/// Registers `path` (a partial file) for removal should a second signal end the process.
pub fn remove_on_forced_exit(path: &Path) {
    if let Ok(mut pending) = PENDING.lock() {
        pending.push(path.to_path_buf());
    }
}

/// Forgets `path` (renamed into place, or removed).
pub fn forget(path: &Path) {
    if let Ok(mut pending) = PENDING.lock() {
        pending.retain(|p| p != path);
    }
}

/// Whether Ctrl-C or SIGTERM came (once [`install`] has run).
pub fn is_set() -> bool {
    fmi_import::interrupt::is_set()
}

/// [`Error::Interrupted`] once a signal came.
pub fn check() -> Result<()> {
    if is_set() {
        Err(Error::Interrupted)
    } else {
        Ok(())
    }
}
