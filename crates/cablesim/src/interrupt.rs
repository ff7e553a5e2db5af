//! Ctrl-C (SIGINT) and SIGTERM, turned into an error the run returns: so that every temporary folder and
//! partial CSV is removed by its owner's drop on the way out, instead of the process dying where it stands.
//! The signal sets the import's stop request ([`fmi_import::interrupt`]), which an archive being unpacked checks
//! too.

use std::sync::Once;

use super::error::{Error, Result};

/// Catches SIGINT and SIGTERM from now on (once per process; later calls do nothing).
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(fmi_import::interrupt::request);
    });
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
