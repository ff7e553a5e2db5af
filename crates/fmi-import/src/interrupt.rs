//! A request to stop, from outside the work (a master's Ctrl-C handler, another thread): long loops of the
//! import (unpacking an archive) and of a master built on it check it and return [`Error::Interrupted`], so that
//! every temporary folder is removed by its owner's drop on the way out. The crate installs no signal handler.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Asks every loop that checks to stop (for the rest of the process).
pub fn request() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Withdraws the request, for a caller that has handled it and goes on (a library in a long-lived process, such
/// as the Python module after its KeyboardInterrupt). Every loop running in the process sees it withdrawn.
pub fn clear() {
    INTERRUPTED.store(false, Ordering::SeqCst);
}

/// Whether [`request`] has been called.
pub fn is_set() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// [`Error::Interrupted`] once [`request`] has been called.
pub fn check() -> Result<()> {
    if is_set() {
        Err(Error::Interrupted)
    } else {
        Ok(())
    }
}
