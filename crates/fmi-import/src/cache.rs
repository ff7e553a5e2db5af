//! The unpack cache: each `.fmu` and `.ssp` is unpacked once per content into a folder that later runs (and every
//! worker of a sweep) reuse, instead of into a temporary folder per open. An entry is named by the fingerprint
//! of what it holds ([`Checked::fingerprint`]: every unpacked entry's name, size and CRC-32), so a changed
//! archive gets a new entry and an unchanged one, wherever it lies, finds its old one. The archive checks are
//! the same either way: the archive is opened and every header checked before the cache is looked at, and an
//! entry is only ever filled by the checked unpacking.
//!
//! Where: `--cache DIR` or `CABLESIM_CACHE`, else `$XDG_CACHE_HOME/cablesim`, else `$HOME/.cache/cablesim`
//! (`off` for either turns it off: temporary folders as before). How big: `--cache-size` or `CABLESIM_CACHE_SIZE`
//! (default 1 GiB); after each fill the least recently used entries go until the cache fits, except those a
//! process is using.
//!
//! Concurrency: an entry is unpacked into a private `.fill-…` folder and renamed into place, so it appears whole
//! or not at all; a second process that filled the same entry meanwhile keeps the first one's. Every user of an
//! entry holds a shared lock on its `<entry>.lock` file for as long as it has the FMU open, and eviction takes
//! that lock exclusively without waiting, so an entry in use is never removed.

use std::fs::{self, File, OpenOptions};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, SystemTime};

use crate::archive::Checked;
use crate::error::{fail, IoContext, Result};

/// The default size limit.
pub const DEFAULT_SIZE: u64 = 1 << 30;
/// A `.fill-…` folder older than this was left by a process that died mid-fill.
const STALE_FILL: Duration = Duration::from_secs(3600);

/// A cache folder and its size limit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cache {
    /// The folder.
    pub dir: PathBuf,
    /// How many bytes it may hold before the least recently used entries are removed.
    pub limit: u64,
}

/// What the command line chose: `None` until it chooses (then the environment decides).
static CHOSEN: Mutex<Option<Option<Cache>>> = Mutex::new(None);

/// Sets the cache every later open uses (`None`: no cache).
pub fn configure(cache: Option<Cache>) {
    *CHOSEN.lock().unwrap_or_else(|e| e.into_inner()) = Some(cache);
}

/// The cache in use: as configured, or as the environment says.
pub fn current() -> Option<Cache> {
    if let Some(chosen) = CHOSEN.lock().unwrap_or_else(|e| e.into_inner()).clone() {
        return chosen;
    }
    from_settings(None, None)
}

/// The cache a location setting (a folder, or `off`) and a size limit give, each falling back on the
/// environment (`CABLESIM_CACHE`, `CABLESIM_CACHE_SIZE`) and then on the defaults.
pub fn from_settings(setting: Option<&std::ffi::OsStr>, limit: Option<u64>) -> Option<Cache> {
    let limit = limit
        .or_else(|| std::env::var("CABLESIM_CACHE_SIZE").ok().and_then(|s| crate::archive::parse_size(&s).ok()))
        .unwrap_or(DEFAULT_SIZE);
    let from_env = std::env::var_os("CABLESIM_CACHE");
    location(setting.or(from_env.as_deref())).map(|dir| Cache { dir, limit })
}

/// The folder `setting` names (`off`: none), or the default location when there is no setting.
fn location(setting: Option<&std::ffi::OsStr>) -> Option<PathBuf> {
    match setting {
        Some(s) if s == "off" => None,
        Some(s) if !s.is_empty() => Some(PathBuf::from(s)),
        _ => {
            let base = std::env::var_os("XDG_CACHE_HOME").filter(|s| !s.is_empty()).map(PathBuf::from).or_else(|| {
                std::env::var_os("HOME").filter(|s| !s.is_empty()).map(|h| PathBuf::from(h).join(".cache"))
            });
            base.map(|b| b.join("cablesim"))
        }
    }
}

/// An unpacked archive in the cache, kept from eviction while this is alive.
#[derive(Debug)]
pub struct Entry {
    /// The folder the archive is unpacked in.
    pub path: PathBuf,
    _lock: File,
}

/// A fill folder, removed when dropped unless it was renamed into place.
struct Fill(Option<PathBuf>);

impl Drop for Fill {
    fn drop(&mut self) {
        if let Some(dir) = self.0.take() {
            let _ = fs::remove_dir_all(dir);
        }
    }
}

impl Cache {
    /// The entries of `archive` that `wanted` selects, unpacked in the cache (now, or by an earlier run).
    /// `Ok(None)` when the cache folder cannot be used (then the caller unpacks to a temporary folder);
    /// errors are the archive's (a hostile entry, a damaged stream) or a failed write while filling.
    pub fn unpack(&self, archive: &mut Checked, wanted: &dyn Fn(&str) -> bool) -> Result<Option<Entry>> {
        let key = format!("{:032x}", archive.fingerprint(wanted));
        let Some(lock) = self.lock_shared(&key) else { return Ok(None) };
        let path = self.dir.join(&key);
        // The lock file's time is the entry's last use, for eviction.
        let _ = lock.set_modified(SystemTime::now());
        if path.is_dir() {
            return Ok(Some(Entry { path, _lock: lock }));
        }
        static FILLS: AtomicU64 = AtomicU64::new(0);
        let fill_dir =
            self.dir.join(format!(".fill-{key}-{}-{}", std::process::id(), FILLS.fetch_add(1, Ordering::Relaxed)));
        let mut fill = Fill(Some(fill_dir.clone()));
        fs::create_dir(&fill_dir).at(&fill_dir)?;
        archive.extract(&fill_dir, wanted)?;
        match fs::rename(&fill_dir, &path) {
            Ok(()) => fill.0 = None,
            // Another process filled it meanwhile: theirs is the same content; ours goes with `fill`.
            Err(_) if path.is_dir() => {}
            Err(e) => return Err(fail!("cache: moving {} to {}: {e}", fill_dir.display(), path.display())),
        }
        drop(fill);
        self.evict(&key);
        Ok(Some(Entry { path, _lock: lock }))
    }

    /// A shared lock on `<key>.lock`, on the file that is at that path once locked (eviction may have replaced
    /// it meanwhile); `None` when the cache folder cannot be created or written.
    fn lock_shared(&self, key: &str) -> Option<File> {
        fs::create_dir_all(&self.dir).ok()?;
        let path = self.dir.join(format!("{key}.lock"));
        loop {
            let file = OpenOptions::new().create(true).truncate(false).read(true).write(true).open(&path).ok()?;
            file.lock_shared().ok()?;
            if same_file(&file, &path) {
                return Some(file);
            }
        }
    }

    /// Removes the least recently used entries until the cache fits its limit, never `keep` nor an entry some
    /// process holds; and fill folders that a process left when it died.
    fn evict(&self, keep: &str) {
        let Ok(listing) = fs::read_dir(&self.dir) else { return };
        let mut entries = vec![];
        for item in listing.flatten() {
            let name = item.file_name().to_string_lossy().into_owned();
            let path = item.path();
            if name.starts_with(".fill-") {
                let old = item.metadata().and_then(|m| m.modified()).is_ok_and(|t| age(t) > STALE_FILL);
                if old {
                    let _ = fs::remove_dir_all(&path);
                }
                continue;
            }
            if !path.is_dir() || name.starts_with('.') {
                continue;
            }
            let lock = self.dir.join(format!("{name}.lock"));
            let used = fs::metadata(&lock).or_else(|_| item.metadata()).and_then(|m| m.modified()).ok();
            entries.push((used.unwrap_or(SystemTime::UNIX_EPOCH), size_of(&path), name, lock));
        }
        let mut total: u64 = entries.iter().map(|e| e.1).sum();
        entries.sort();
        for (_, size, name, lock) in entries {
            if total <= self.limit {
                break;
            }
            if name == keep {
                continue;
            }
            let Ok(file) = OpenOptions::new().read(true).write(true).open(&lock) else { continue };
            if file.try_lock().is_ok() && same_file(&file, &lock) {
                let _ = fs::remove_dir_all(self.dir.join(&name));
                total = total.saturating_sub(size);
                // Under the exclusive lock: a process waiting for it on this file finds it replaced and locks
                // the new one (see `lock_shared`).
                if cfg!(unix) {
                    let _ = fs::remove_file(&lock);
                }
            }
        }
    }
}

fn age(t: SystemTime) -> Duration {
    SystemTime::now().duration_since(t).unwrap_or_default()
}

/// The bytes of the files under `dir`.
fn size_of(dir: &Path) -> u64 {
    let Ok(listing) = fs::read_dir(dir) else { return 0 };
    listing
        .flatten()
        .map(|i| match i.file_type() {
            Ok(t) if t.is_dir() => size_of(&i.path()),
            _ => i.metadata().map(|m| m.len()).unwrap_or(0),
        })
        .sum()
}

/// Whether the open `file` is the one now at `path` (eviction may have removed and recreated it).
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Elsewhere eviction leaves lock files in place, so the open file is the one at the path.
#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    path.exists()
}
