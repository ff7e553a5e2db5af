//! Where a run's rows go as the run goes: in memory ([`Results`]), to an FMI cross-check CSV streamed to disk
//! ([`CsvWriter`]), or to both (a pair of sinks), beside whatever a study measures.

use std::path::{Path, PathBuf};

use super::error::{fail, output_target, Error, IoContext, Result};
use fmi_import::instance::Value;

/// Where a run's recorded rows go, as the run goes.
pub trait Sink {
    /// The recorded columns' names (without `time`), once before the first row.
    fn begin(&mut self, names: &[String]) -> Result<()>;
    /// One recorded communication point, each column's value exact (an integer of any width, a String, a
    /// Binary). `Ok(false)` ends the run at this time (normally: the FMUs are terminated); an error ends it
    /// with that error.
    fn row(&mut self, time: f64, values: &[Value]) -> Result<bool>;
}

/// A sink that keeps nothing.
impl Sink for () {
    fn begin(&mut self, _: &[String]) -> Result<()> {
        Ok(())
    }

    fn row(&mut self, _: f64, _: &[Value]) -> Result<bool> {
        Ok(true)
    }
}

impl<S: Sink + ?Sized> Sink for &mut S {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        (**self).begin(names)
    }

    fn row(&mut self, time: f64, values: &[Value]) -> Result<bool> {
        (**self).row(time, values)
    }
}

/// Both sinks get every row; the run goes on while both want it to.
impl<A: Sink, B: Sink> Sink for (A, B) {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        self.0.begin(names)?;
        self.1.begin(names)
    }

    fn row(&mut self, time: f64, values: &[Value]) -> Result<bool> {
        let a = self.0.row(time, values)?;
        let b = self.1.row(time, values)?;
        Ok(a && b)
    }
}

/// Recorded rows in memory, one vector of numbers per column (so no allocation per row; a String or a Binary is
/// NaN, an integer beyond 2^53 the nearest f64: the CSV keeps them exact): all columns, or only those named in
/// [`Results::keeping`].
#[derive(Debug, Clone, Default)]
pub struct Results {
    pub names: Vec<String>,
    pub times: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
    keep: Option<Vec<String>>,
    /// For each kept column, its index in the recorded row.
    indices: Vec<usize>,
}

impl Results {
    /// Keeps only the named columns (the others are still recorded, for the sinks beside this one).
    pub fn keeping(names: &[String]) -> Results {
        Results { keep: Some(names.to_vec()), ..Results::default() }
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }
}

impl Sink for Results {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        let wanted: Vec<String> = self.keep.clone().unwrap_or_else(|| names.to_vec());
        self.indices = wanted
            .iter()
            .map(|w| names.iter().position(|n| n == w).ok_or_else(|| fail!("{w} is not recorded")))
            .collect::<Result<_>>()?;
        self.columns = vec![vec![]; wanted.len()];
        self.names = wanted;
        self.times.clear();
        Ok(())
    }

    fn row(&mut self, time: f64, values: &[Value]) -> Result<bool> {
        self.times.push(time);
        for (column, &i) in self.columns.iter_mut().zip(&self.indices) {
            column.push(values[i].as_f64());
        }
        Ok(true)
    }
}

/// The FMI cross-check CSV (first column `time`, quoted names), streamed through a buffer into
/// `<path>.partial` and renamed to `path` only by [`CsvWriter::finish`]; dropped unfinished, it removes the
/// partial file, so a failed run leaves nothing half-written under either name. A symlink is followed, and what
/// is no file is refused ([`output_target`]); `-` is standard output, streamed as the run goes.
pub struct CsvWriter {
    /// Recorded columns written as one column each (FMI 3.0 arrays, with [`CsvWriter::join_arrays`]).
    arrays: Vec<ArrayColumns>,
    path: PathBuf,
    partial: PathBuf,
    out: Option<std::fs::File>,
    /// Rows not yet written: filled in place and written in 64 KiB pieces (one copy, not two).
    buffer: Vec<u8>,
    rows: u64,
    digits: zmij::Buffer,
    /// A cell that is not a Real, written here first.
    cell: String,
}

const CSV_CHUNK: usize = 1 << 16;

/// Recorded columns `first..first + len` that are the elements of one array, written as one column `name` whose
/// cells hold the elements separated by spaces (row-major), as the Reference FMUs write FMI 3.0 arrays and
/// as `--input` and fmpy's `read_csv` read them.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayColumns {
    pub name: String,
    pub first: usize,
    pub len: usize,
}

impl CsvWriter {
    pub fn create(path: &Path) -> Result<CsvWriter> {
        let (path, partial, out) = if path == Path::new("-") {
            (path.to_path_buf(), PathBuf::new(), None)
        } else {
            let path = output_target(path)?;
            let partial = path.with_extension("csv.partial");
            let file = std::fs::File::create(&partial).at(&partial)?;
            crate::interrupt::remove_on_forced_exit(&partial);
            (path, partial, Some(file))
        };
        Ok(CsvWriter {
            arrays: vec![],
            path,
            partial,
            out,
            buffer: Vec::with_capacity(2 * CSV_CHUNK),
            rows: 0,
            digits: zmij::Buffer::new(),
            cell: String::new(),
        })
    }

    /// Writes each of `arrays` (in column order, not overlapping) as one column; call before the first row.
    pub fn join_arrays(&mut self, arrays: Vec<ArrayColumns>) {
        self.arrays = arrays;
    }

    /// The separator before recorded column `k`: a space inside an array column, a comma elsewhere.
    fn separator(&self, k: usize) -> u8 {
        if self.arrays.iter().any(|a| k > a.first && k < a.first + a.len) {
            b' '
        } else {
            b','
        }
    }

    /// Whether the rows go to standard output.
    pub fn is_stdout(&self) -> bool {
        self.path == Path::new("-")
    }

    /// Writes the buffered rows to the file (or standard output).
    fn flush(&mut self) -> Result<()> {
        use std::io::Write;
        match self.out.as_mut() {
            Some(out) => out.write_all(&self.buffer).at(&self.partial)?,
            None => {
                let mut stdout = std::io::stdout().lock();
                stdout.write_all(&self.buffer).and_then(|_| stdout.flush()).at(Path::new("standard output"))?
            }
        }
        self.buffer.clear();
        Ok(())
    }

    /// Keeps the rows written so far as `kept` (when a run fails midway: its last row says where it stopped);
    /// returns their number. Without a row, or if even that cannot be written, nothing is kept.
    pub fn keep_incomplete(mut self, kept: &Path) -> Result<u64> {
        if self.is_stdout() {
            // The rows are out already; the last one says where the run stopped.
            self.flush()?;
            return Ok(0);
        }
        if self.rows == 0 {
            return Ok(0);
        }
        self.close_as(kept)
    }

    /// The rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Flushes and renames the file into place; returns the number of rows written.
    pub fn finish(mut self) -> Result<u64> {
        if self.is_stdout() {
            self.flush()?;
            return Ok(self.rows);
        }
        let path = self.path.clone();
        self.close_as(&path)
    }

    /// Flushes, closes and renames the partial file to `target`; on any failure removes it instead.
    fn close_as(mut self, target: &Path) -> Result<u64> {
        let flushed = self.flush();
        let file = self.out.take().expect("open until closed");
        drop(file);
        let done = flushed.and_then(|_| std::fs::rename(&self.partial, target).map_err(|e| Error::io(target, e)));
        if done.is_err() {
            let _ = std::fs::remove_file(&self.partial);
        }
        crate::interrupt::forget(&self.partial);
        done.map(|_| self.rows)
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.partial);
            crate::interrupt::forget(&self.partial);
        }
    }
}

impl Sink for CsvWriter {
    fn begin(&mut self, names: &[String]) -> Result<()> {
        let shown = names.iter().enumerate().filter_map(|(k, n)| {
            match self.arrays.iter().find(|a| k >= a.first && k < a.first + a.len) {
                Some(a) if k == a.first => Some(a.name.as_str()),
                Some(_) => None,
                None => Some(n.as_str()),
            }
        });
        let header: Vec<String> =
            std::iter::once("time").chain(shown).map(|n| format!("\"{}\"", n.replace('"', "\"\""))).collect();
        self.buffer.extend_from_slice(header.join(",").as_bytes());
        self.buffer.push(b'\n');
        // The header goes to the partial file at once: a long run shows what it records from the start.
        self.flush()
    }

    fn row(&mut self, time: f64, values: &[Value]) -> Result<bool> {
        // zmij's shortest round-trip formatting (five times std's speed here), straight into the buffer: a row
        // costs no allocation and one copy.
        self.buffer.extend_from_slice(self.digits.format(time).as_bytes());
        for (k, v) in values.iter().enumerate() {
            let separator = if self.arrays.is_empty() { b',' } else { self.separator(k) };
            self.buffer.push(separator);
            match v {
                Value::Real(x) => self.buffer.extend_from_slice(self.digits.format(*x).as_bytes()),
                other => {
                    self.cell.clear();
                    other.write_cell(&mut self.cell);
                    self.buffer.extend_from_slice(self.cell.as_bytes());
                }
            }
        }
        self.buffer.push(b'\n');
        self.rows += 1;
        if self.buffer.len() >= CSV_CHUNK {
            self.flush()?;
        }
        Ok(true)
    }
}
