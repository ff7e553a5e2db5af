//! Input files: a table of input signals over time (`cablesim run --input FILE.csv`), in the FMI cross-check's
//! `<Model>_in.csv` form: a `time` column, then one column per input, names quoted or not, one row per time.
//! Times may repeat (a discontinuity: the later row holds from that time on) but never go back. Continuous Reals
//! are interpolated linearly between rows; discrete Reals, Integers and Booleans are held from their row on; both
//! ends are held. An FMI 3.0 array is one column whose cells hold its elements separated by spaces, flattened in
//! row-major order (the Reference FMUs' convention: `u` holding `1 2`); the table keeps one column per element,
//! named `u[1]`, `u[2]`, … and remembering the array and the element's place in it. An integer is exact at any
//! width: one that an f64 cannot hold (beyond 2^53, a UInt64's or an Int64's) is kept as written beside it.

use std::collections::BTreeMap;
use std::path::Path;

use super::error::{fail, IoContext, Result};
use fmi_import::instance::Value;
use fmi_import::value::Kind;

/// An input file as read: its column names (without `time`) and its rows, every value a number.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// Where the table came from, as errors name it.
    pub origin: String,
    pub columns: Vec<String>,
    pub times: Vec<f64>,
    /// `values[row][column]`.
    pub values: Vec<Vec<f64>>,
    /// The file's line (from 1) of each row, for errors about a value.
    pub lines: Vec<usize>,
    /// For each column that is an element of an array column of the file: the array's name and the element's
    /// place in it (from 0, row-major); `None` for a scalar column.
    pub elements: Vec<Option<(String, usize)>>,
    /// For each column, its column in the file (from 1; `time` is 1), for errors.
    pub file_columns: Vec<usize>,
    /// The integers an f64 cannot hold exactly, by (row, column): their values as written.
    pub wide: BTreeMap<(usize, usize), i128>,
    /// Columns of text (a String variable's, in a result or a reference: [`Reading::Result`]): name and cells.
    pub text: Vec<(String, Vec<String>)>,
}

/// What a table is read as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// Signals to feed an FMU: every cell a finite number (or `true`/`false`).
    Input,
    /// A run's result or a cross-check reference, as fmpy and cablesim write them: `nan` is a value, and a column
    /// whose first cell is not a number is a column of text.
    Result,
}

/// The cells of one CSV line: split at commas outside double quotes (RFC 4180: `""` inside quotes is a quote).
fn cells(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted) = (vec![], String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => {
                quoted = !quoted;
                cell.push('"');
            }
            ',' if !quoted => cells.push(std::mem::take(&mut cell)),
            c => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// 2^53: below it every whole number is an f64 exactly.
const F64_EXACT_INTEGERS: f64 = 9_007_199_254_740_992.0;

/// One cell's text as a number: a decimal number, or `true`/`false` (`True`/`False`: 1/0) for a Boolean column;
/// `nan` too when reading a result.
fn number(text: &str, reading: Reading) -> Option<f64> {
    match text.trim() {
        "true" | "True" => Some(1.0),
        "false" | "False" => Some(0.0),
        "nan" | "NaN" if reading == Reading::Result => Some(f64::NAN),
        t => t.parse::<f64>().ok().filter(|v| v.is_finite()),
    }
}

fn unquoted(cell: &str) -> String {
    let t = cell.trim();
    match t.strip_prefix('"').and_then(|t| t.strip_suffix('"')) {
        Some(inner) => inner.replace("\"\"", "\""),
        None => t.to_owned(),
    }
}

impl InputTable {
    pub fn read(path: &Path) -> Result<InputTable> {
        InputTable::read_as(path, Reading::Input)
    }

    /// Reads the table at `path` as `reading` says.
    pub fn read_as(path: &Path, reading: Reading) -> Result<InputTable> {
        let text = std::fs::read_to_string(path).at(path)?;
        InputTable::parse_as(&text, &path.display().to_string(), reading)
    }

    /// Parses the text of an input file; errors name `origin`, and the row (the file's line) and the column.
    pub fn parse(text: &str, origin: &str) -> Result<InputTable> {
        InputTable::parse_as(text, origin, Reading::Input)
    }

    /// Parses a table as `reading` says; errors name `origin`, and the row (the file's line) and the column.
    pub fn parse_as(text: &str, origin: &str, reading: Reading) -> Result<InputTable> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| fail!("{origin}: the input file is empty"))?;
        let names: Vec<String> = cells(header).iter().map(|c| unquoted(c)).collect();
        if names.first().map(String::as_str) != Some("time") {
            return Err(fail!("{origin}: line 1: the first column must be \"time\", not \"{}\"", names[0]));
        }
        let columns = names[1..].to_vec();
        if let Some(k) = columns.iter().position(|c| c.is_empty()) {
            return Err(fail!("{origin}: line 1: column {} has no name", k + 2));
        }
        for (k, c) in columns.iter().enumerate() {
            if columns[..k].contains(c) {
                return Err(fail!("{origin}: line 1: column {} ({c}) is named twice", k + 2));
            }
        }
        let (mut times, mut values, mut line_numbers) = (vec![], vec![], vec![]);
        let mut wide = BTreeMap::new();
        // The number of elements in each column of the file, set by its first row (0: a column of text).
        let mut widths: Vec<usize> = vec![];
        let mut text_cells: Vec<Vec<String>> = vec![vec![]; names.len()];
        for (index, line) in lines {
            let row = index + 1;
            let cells = cells(line);
            if cells.len() != names.len() {
                return Err(fail!(
                    "{origin}: line {row}: {} values, the header has {} columns",
                    cells.len(),
                    names.len()
                ));
            }
            let mut numbers = Vec::with_capacity(cells.len());
            for (k, cell) in cells.iter().enumerate() {
                let text = unquoted(cell);
                // A cell of numbers, one or an array's separated by spaces, is not text.
                let numbers_only = || text.split_whitespace().all(|part| number(part, reading).is_some());
                // A column is text from its first row on (width 0), where that cell is not numbers.
                let starts_text = || reading == Reading::Result && k > 0 && !numbers_only();
                if widths.get(k) == Some(&0) || (widths.len() == k && starts_text()) {
                    if widths.len() == k {
                        widths.push(0);
                    }
                    text_cells[k].push(text);
                    continue;
                }
                let parts: Vec<&str> = text.split_whitespace().collect();
                let parts = if parts.is_empty() { vec![text.as_str()] } else { parts };
                let width = *widths.get(k).unwrap_or(&parts.len());
                if k == 0 && width != 1 || parts.len() != width {
                    return Err(fail!(
                        "{origin}: line {row}, column {} ({}): {} values, {}",
                        k + 1,
                        names[k],
                        parts.len(),
                        if k == 0 { "a time is one number".to_owned() } else { format!("the first row has {width}") }
                    ));
                }
                if widths.len() == k {
                    widths.push(width);
                }
                for part in parts {
                    let v = number(part, reading).ok_or_else(|| {
                        fail!(
                            "{origin}: line {row}, column {} ({}): \"{}\" is not a finite number",
                            k + 1,
                            names[k],
                            cell.trim()
                        )
                    })?;
                    // Beyond 2^53 an f64 is not every whole number: such an integer is kept as written too.
                    if k > 0 && v.abs() >= F64_EXACT_INTEGERS {
                        if let Ok(i) = part.trim().parse::<i128>() {
                            wide.insert((values.len(), numbers.len() - 1), i);
                        }
                    }
                    numbers.push(v);
                }
            }
            let t = numbers.remove(0);
            if let Some(&previous) = times.last() {
                if t < previous {
                    return Err(fail!("{origin}: line {row}: time {t} is before the previous row's {previous}"));
                }
            }
            times.push(t);
            values.push(numbers);
            line_numbers.push(row);
        }
        if times.is_empty() {
            return Err(fail!("{origin}: the input file has a header but no rows"));
        }
        let (mut flat, mut elements, mut file_columns) = (vec![], vec![], vec![]);
        let mut text = vec![];
        for (k, (name, &width)) in columns.iter().zip(&widths[1..]).enumerate() {
            if width == 0 {
                text.push((name.clone(), std::mem::take(&mut text_cells[k + 1])));
            } else if width == 1 {
                flat.push(name.clone());
                elements.push(None);
            } else {
                flat.extend((1..=width).map(|e| format!("{name}[{e}]")));
                elements.extend((0..width).map(|e| Some((name.clone(), e))));
            }
            file_columns.extend(std::iter::repeat_n(k + 2, width));
        }
        let lines = line_numbers;
        Ok(InputTable {
            origin: origin.to_owned(),
            columns: flat,
            times,
            values,
            lines,
            elements,
            file_columns,
            wide,
            text,
        })
    }

    /// Row `row`'s cell in `column` as a value of `kind`, exactly (see [`Kind::from_number`]); `None` where the
    /// cell is not one (a fraction for an integer, 0.3 for a Boolean, a number beyond an integer's range).
    pub fn exact(&self, row: usize, column: usize, kind: Kind) -> Option<Value> {
        match (self.wide.get(&(row, column)), kind) {
            (Some(&i), Kind::Integer { .. }) => Some(Value::Integer(i)).filter(|v| kind.holds(v)),
            _ => kind.from_number(self.values[row][column]),
        }
    }

    /// Row `row`'s cell in `column` as the file wrote it (for a message).
    pub fn shown(&self, row: usize, column: usize) -> String {
        match self.wide.get(&(row, column)) {
            Some(i) => i.to_string(),
            None => self.values[row][column].to_string(),
        }
    }

    /// The row that holds at `t`: the last row at or before `t` (the later of rows at the same time), or the
    /// first row before the table starts.
    pub fn row_at(&self, t: f64) -> usize {
        self.times.partition_point(|&time| time <= t).saturating_sub(1)
    }

    /// Column `column` at time `t`: interpolated linearly between rows, or held from its row on when `held`.
    pub fn value(&self, column: usize, t: f64, held: bool) -> f64 {
        self.value_from(self.row_at(t), column, t, held)
    }

    /// [`InputTable::value`] with the row that holds at `t` found already (once for every column at one time).
    pub fn value_from(&self, i: usize, column: usize, t: f64, held: bool) -> f64 {
        let (t0, v0) = (self.times[i], self.values[i][column]);
        if held || t <= t0 || i + 1 == self.times.len() {
            return v0;
        }
        let (t1, v1) = (self.times[i + 1], self.values[i + 1][column]);
        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = "\"time\",\"u\",\"on\"\n0,0,false\n1,2,true\n1,10,false\n3,14,true\n";

    #[test]
    fn reals_interpolate_between_rows_and_discrete_values_hold() {
        let t = InputTable::parse(TABLE, "in.csv").unwrap();
        assert_eq!(t.columns, ["u", "on"]);
        assert_eq!(t.value(0, -1.0, false), 0.0, "held before the first row");
        assert_eq!(t.value(0, 0.5, false), 1.0);
        assert_eq!(t.value(0, 1.0, false), 10.0, "the later of two rows at one time");
        assert_eq!(t.value(0, 2.0, false), 12.0);
        assert_eq!(t.value(0, 9.0, false), 14.0, "held after the last row");
        assert_eq!(t.value(1, 0.99, true), 0.0);
        assert_eq!(t.value(1, 2.5, true), 0.0);
        assert_eq!(t.value(1, 3.0, true), 1.0);
    }

    #[test]
    fn an_array_column_is_a_column_per_element_that_remembers_its_array() {
        let t = InputTable::parse("time,u,k\n0,1 2 3,7\n1,\"3 4 5\",8\n", "in.csv").unwrap();
        assert_eq!(t.columns, ["u[1]", "u[2]", "u[3]", "k"]);
        assert_eq!(t.elements[1], Some(("u".to_owned(), 1)));
        assert_eq!(t.elements[3], None);
        assert_eq!((t.value(1, 0.5, false), t.value(3, 1.0, false)), (3.0, 8.0));
    }

    #[test]
    fn integers_beyond_an_f64_are_kept_as_written() {
        let t = InputTable::parse("time,u,i\n0,18446744073709551615,-9223372036854775807\n1,3,4\n", "in.csv").unwrap();
        let int = |min: i128, max: i128| Kind::Integer { name: "Int", min, max };
        let uint64 = int(0, u64::MAX.into());
        assert_eq!(t.exact(0, 0, uint64), Some(Value::Integer(18446744073709551615)));
        assert_eq!(t.exact(0, 1, int(i64::MIN.into(), i64::MAX.into())), Some(Value::Integer(-9223372036854775807)));
        assert_eq!(t.exact(0, 0, int(0, u32::MAX.into())), None, "beyond a UInt32");
        assert_eq!(t.exact(1, 0, uint64), Some(Value::Integer(3)));
        assert_eq!(t.shown(0, 0), "18446744073709551615");
    }

    #[test]
    fn bad_tables_are_refused_naming_the_line_and_the_column() {
        for (text, expected) in [
            ("", "in.csv: the input file is empty"),
            ("t,u\n0,1\n", "line 1: the first column must be \"time\", not \"t\""),
            ("time,u,u\n0,1,2\n", "line 1: column 3 (u) is named twice"),
            ("time,u\n", "a header but no rows"),
            ("time,u\n0,1\n1,x\n", "in.csv: line 3, column 2 (u): \"x\" is not a finite number"),
            ("time,u\n0,1\n1,inf\n", "line 3, column 2 (u): \"inf\" is not a finite number"),
            ("time,u\n0,1\n2,1\n1,1\n", "in.csv: line 4: time 1 is before the previous row's 2"),
            ("time,u\n0,1,2\n", "line 2: 3 values, the header has 2 columns"),
            ("time,u\n0,1 2\n1,3\n", "in.csv: line 3, column 2 (u): 1 values, the first row has 2"),
            ("time,u\n0 1,1\n", "line 2, column 1 (time): 2 values, a time is one number"),
            ("time,u\n0,1 x\n", "line 2, column 2 (u): \"1 x\" is not a finite number"),
        ] {
            let err = InputTable::parse(text, "in.csv").unwrap_err().to_string();
            assert!(err.contains(expected), "{text:?}: {err}");
        }
    }
}
