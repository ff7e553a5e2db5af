//! Ctrl-C (SIGINT) and SIGTERM, turned into an error the run returns: so that every temporary folder and
//! partial CSV is removed by its owner's drop on the way out, instead of the process dying where it stands.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

use super::error::{Error, Result};

/// Set by Ctrl-C or SIGTERM once [`install`] has run.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Catches SIGINT and SIGTERM from now on (once per process; later calls do nothing).
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    });
}

pub fn is_set() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// [`Error::Interrupted`] once a signal came.
pub fn check() -> Result<()> {
    if is_set() {
        Err(Error::Interrupted)
    } else {
        Ok(())
    }
}
