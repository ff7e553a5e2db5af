//! Unpacking `.fmu` and `.ssp` archives without trusting them: every entry is checked before anything is
//! written (count, names, kind, declared sizes against the limits), and while streaming each entry is cut at its
//! declared size, since a header can lie. Extraction stops, and the caller's temporary folder goes, on Ctrl-C.

use std::io::Read;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{fail, Error, IoContext, Result};
use crate::interrupt;

/// Limits on what one archive may unpack to: large enough for any real FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Total uncompressed bytes.
    pub max_unpacked: u64,
    /// Entries (files and folders).
    pub max_entries: u64,
}

/// The limits unless [`set_limits`] says otherwise: 1 GiB unpacked, 100 000 entries.
pub const DEFAULT_LIMITS: Limits = Limits { max_unpacked: 1 << 30, max_entries: 100_000 };

static MAX_UNPACKED: AtomicU64 = AtomicU64::new(DEFAULT_LIMITS.max_unpacked);
static MAX_ENTRIES: AtomicU64 = AtomicU64::new(DEFAULT_LIMITS.max_entries);

/// The limits every archive of this process is opened with (the command line sets them once).
pub fn limits() -> Limits {
    Limits { max_unpacked: MAX_UNPACKED.load(Ordering::Relaxed), max_entries: MAX_ENTRIES.load(Ordering::Relaxed) }
}

/// Sets the limits every archive of this process is opened with from now on.
pub fn set_limits(limits: Limits) {
    MAX_UNPACKED.store(limits.max_unpacked, Ordering::Relaxed);
    MAX_ENTRIES.store(limits.max_entries, Ordering::Relaxed);
}

/// A byte count as given on the command line: a number with an optional K, M or G (powers of 1024).
pub fn parse_size(text: &str) -> std::result::Result<u64, String> {
    let t = text.trim();
    let (digits, factor) = match t.char_indices().last() {
        Some((i, c)) if c.eq_ignore_ascii_case(&'k') => (&t[..i], 1u64 << 10),
        Some((i, c)) if c.eq_ignore_ascii_case(&'m') => (&t[..i], 1 << 20),
        Some((i, c)) if c.eq_ignore_ascii_case(&'g') => (&t[..i], 1 << 30),
        _ => (t, 1),
    };
    let n: u64 = digits
        .trim()
        .parse()
        .map_err(|_| format!("\"{text}\" is not a size (a number of bytes, or with K, M or G)"))?;
    n.checked_mul(factor).filter(|&b| b > 0).ok_or_else(|| format!("\"{text}\" must be more than 0 and fit in 64 bits"))
}

fn human(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 30 && b % (1 << 30) == 0 => format!("{} GiB", b >> 30),
        b if b >= 1 << 20 && b % (1 << 20) == 0 => format!("{} MiB", b >> 20),
        b if b >= 1 << 10 && b % (1 << 10) == 0 => format!("{} KiB", b >> 10),
        b => format!("{b} bytes"),
    }
}

const SYMLINK: u32 = 0o120000;
const FILE_TYPE: u32 = 0o170000;

/// One entry, checked.
struct Planned {
    index: usize,
    name: String,
    relative: std::path::PathBuf,
    directory: bool,
    size: u64,
    /// The CRC-32 of the entry's bytes, as its header declares (the zip reader checks it while unpacking).
    crc32: u32,
}

fn entry_name<R: std::io::Read>(entry: &zip::read::ZipFile<'_, R>) -> String {
    entry.name().map(|n| n.into_owned()).unwrap_or_else(|_| "(an unreadable name)".into())
}

/// The largest text entry read into memory (a modelDescription.xml of a very large model is tens of MB).
pub const MAX_TEXT: u64 = 128 << 20;

/// An archive whose every entry has been checked, with nothing written: the count, names inside the archive
/// (no `..`, no absolute path), no links, and the declared sizes within the limits. It is then read from or
/// unpacked, each entry cut at its declared size.
pub struct Checked {
    path: std::path::PathBuf,
    zip: zip::ZipArchive<std::fs::File>,
    entries: Vec<Planned>,
}

impl Checked {
    /// Opens `archive` and checks every entry against the limits and for paths that leave the folder.
    pub fn open(archive: &Path) -> Result<Checked> {
        Checked::open_as(archive, &archive.display().to_string())
    }

    /// [`Checked::open`], its messages naming the archive `shown` (the user's name for it).
    pub fn open_as(archive: &Path, shown: &str) -> Result<Checked> {
        let limits = limits();
        let file = std::fs::File::open(archive).map_err(|e| Error::io(shown, e))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| fail!("{shown} is not a zip archive ({e})"))?;
        if zip.len() as u64 > limits.max_entries {
            return Err(fail!(
                "{shown}: the archive has {} entries, more than the limit of {} (--max-entries)",
                zip.len(),
                limits.max_entries
            ));
        }
        let mut total: u64 = 0;
        let mut entries = Vec::with_capacity(zip.len());
        for index in 0..zip.len() {
            let entry = zip.by_index_raw(index).map_err(|e| fail!("{shown}: entry {index}: {e}"))?;
            let name = entry_name(&entry);
            // The zip crate would take "/tmp/x" as "tmp/x": an absolute name is refused outright.
            let absolute = name.starts_with(['/', '\\']) || name.as_bytes().get(1) == Some(&b':');
            let Some(relative) = entry.enclosed_name().filter(|_| !absolute) else {
                return Err(fail!("{shown}: entry \"{name}\" points outside the archive"));
            };
            if entry.unix_mode().is_some_and(|m| m & FILE_TYPE == SYMLINK) {
                return Err(fail!("{shown}: entry \"{name}\" is a symbolic link, which an FMU or SSP may not hold"));
            }
            total = total.saturating_add(entry.size());
            if total > limits.max_unpacked {
                return Err(fail!(
                    "{shown}: entry \"{name}\" ({} declared) takes the archive past the limit of {} unpacked (--max-unpacked)",
                    human(entry.size()),
                    human(limits.max_unpacked)
                ));
            }
            let (directory, size, crc32) = (entry.is_dir(), entry.size(), entry.crc32());
            drop(entry);
            entries.push(Planned { index, name, relative, directory, size, crc32 });
        }
        Ok(Checked { path: shown.into(), zip, entries })
    }

    /// The declared size of entry `name`, if the archive has it.
    pub fn size_of(&self, name: &str) -> Option<u64> {
        self.entries.iter().find(|e| e.name == name).map(|e| e.size)
    }

    fn oversize(&self, name: &str, size: u64) -> crate::error::Error {
        fail!(
            "{}: entry \"{name}\" holds more than the {} its header declares; the archive is damaged or hostile",
            self.path.display(),
            human(size)
        )
    }

    /// Entry `name` as text, without unpacking anything; at most [`MAX_TEXT`].
    pub fn read_text(&mut self, name: &str) -> Result<Option<String>> {
        let shown = self.path.display().to_string();
        let Some((index, size)) = self.entries.iter().find(|e| e.name == name).map(|e| (e.index, e.size)) else {
            return Ok(None);
        };
        if size > MAX_TEXT {
            return Err(fail!(
                "{shown}: {name} declares {}, more than the {} this import reads",
                human(size),
                human(MAX_TEXT)
            ));
        }
        let entry = self.zip.by_index(index).map_err(|e| fail!("{shown}: {name}: {e}"))?;
        let mut bytes = vec![];
        entry
            .take(size.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(|e| fail!("{shown}: reading {name}: {e}"))?;
        if bytes.len() as u64 > size {
            return Err(self.oversize(name, size));
        }
        String::from_utf8(bytes).map(Some).map_err(|e| fail!("{shown}: {name} is not UTF-8 text ({e})"))
    }

    /// A fingerprint of what unpacking the entries `wanted` selects writes: each one's name, size and CRC-32 (the
    /// archive's own record of its content, checked against the bytes as they are unpacked), in archive order,
    /// hashed with FNV-1a over 128 bits. Two archives that unpack to different files differ in it unless some
    /// entry keeps its size and its CRC-32 while its bytes change.
    pub fn fingerprint(&self, wanted: &dyn Fn(&str) -> bool) -> u128 {
        const PRIME: u128 = 0x0000000001000000000000000000013B;
        let mut hash: u128 = 0x6c62272e07bb014262b821756295c58d;
        let mut eat = |bytes: &[u8]| {
            for &b in bytes {
                hash = (hash ^ b as u128).wrapping_mul(PRIME);
            }
        };
        for e in self.entries.iter().filter(|e| wanted(&e.name)) {
            eat(&(e.name.len() as u64).to_le_bytes());
            eat(e.name.as_bytes());
            eat(&[e.directory as u8]);
            eat(&e.size.to_le_bytes());
            eat(&e.crc32.to_le_bytes());
        }
        hash
    }

    /// Unpacks the entries `wanted` selects into `dir`. Ctrl-C stops it.
    pub fn extract(&mut self, dir: &Path, wanted: &dyn Fn(&str) -> bool) -> Result<()> {
        let shown = self.path.display().to_string();
        let mut buffer = vec![0u8; 1 << 16];
        for k in 0..self.entries.len() {
            let (index, size, directory) = (self.entries[k].index, self.entries[k].size, self.entries[k].directory);
            if !wanted(&self.entries[k].name) {
                continue;
            }
            interrupt::check()?;
            let target = dir.join(&self.entries[k].relative);
            if directory {
                std::fs::create_dir_all(&target).at(&target)?;
                continue;
            }
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).at(parent)?;
            }
            let name = self.entries[k].name.clone();
            let mut entry = self.zip.by_index(index).map_err(|e| fail!("{shown}: entry {name}: {e}"))?;
            let mut out = std::fs::File::create(&target).at(&target)?;
            let mut written: u64 = 0;
            loop {
                let n = entry.read(&mut buffer).map_err(|e| fail!("{shown}: extracting \"{name}\": {e}"))?;
                if n == 0 {
                    break;
                }
                written += n as u64;
                if written > size {
                    drop(entry);
                    return Err(self.oversize(&name, size));
                }
                std::io::Write::write_all(&mut out, &buffer[..n])
                    .map_err(|e| fail!("writing {}: {e}", target.display()))?;
                interrupt::check()?;
            }
        }
        Ok(())
    }
}

/// Extracts the entries of `archive` that `wanted` selects into `dir`, after checking every entry.
pub fn extract(archive: &Path, dir: &Path, wanted: &dyn Fn(&str) -> bool) -> Result<()> {
    Checked::open(archive)?.extract(dir, wanted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_with_their_suffixes_and_bad_ones_are_named() {
        assert_eq!(parse_size("1G"), Ok(1 << 30));
        assert_eq!(parse_size("500m"), Ok(500 << 20));
        assert_eq!(parse_size("4096"), Ok(4096));
        assert!(parse_size("lots").unwrap_err().contains("\"lots\" is not a size"));
        assert!(parse_size("0").is_err() && parse_size("99999999999G").is_err());
        assert_eq!(human(1 << 30), "1 GiB");
        assert_eq!(human(1000), "1000 bytes");
    }
}
