//! Input files: a table of input signals over time (`cablesim run --input FILE.csv`), in the FMI cross-check's
//! `<Model>_in.csv` form: a `time` column, then one column per input, names quoted or not, one row per time.
//! Times may repeat (a discontinuity: the later row holds from that time on) but never go back. Continuous Reals
//! are interpolated linearly between rows; discrete Reals, Integers and Booleans are held from their row on; both
//! ends are held.

use std::path::Path;

use super::error::{fail, IoContext, Result};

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
}

/// One cell's text as a number: a decimal number, or `true`/`false` (`True`/`False`: 1/0) for a Boolean column.
fn number(text: &str) -> Option<f64> {
    match text.trim() {
        "true" | "True" => Some(1.0),
        "false" | "False" => Some(0.0),
        t => t.parse::<f64>().ok().filter(|v| v.is_finite()),
    }
}

fn unquoted(cell: &str) -> &str {
    let t = cell.trim();
    t.strip_prefix('"').and_then(|t| t.strip_suffix('"')).unwrap_or(t)
}

impl InputTable {
    pub fn read(path: &Path) -> Result<InputTable> {
        let text = std::fs::read_to_string(path).at(path)?;
        InputTable::parse(&text, &path.display().to_string())
    }

    /// Parses the text of an input file; errors name `origin`, and the row (the file's line) and the column.
    pub fn parse(text: &str, origin: &str) -> Result<InputTable> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| fail!("{origin}: the input file is empty"))?;
        let names: Vec<String> = header.split(',').map(|c| unquoted(c).to_owned()).collect();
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
        for (index, line) in lines {
            let row = index + 1;
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(fail!(
                    "{origin}: line {row}: {} values, the header has {} columns",
                    cells.len(),
                    names.len()
                ));
            }
            let mut numbers = Vec::with_capacity(cells.len());
            for (k, cell) in cells.iter().enumerate() {
                let v = number(unquoted(cell)).ok_or_else(|| {
                    fail!(
                        "{origin}: line {row}, column {} ({}): \"{}\" is not a finite number",
                        k + 1,
                        names[k],
                        cell.trim()
                    )
                })?;
                numbers.push(v);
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
        Ok(InputTable { origin: origin.to_owned(), columns, times, values, lines: line_numbers })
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
        ] {
            let err = InputTable::parse(text, "in.csv").unwrap_err().to_string();
            assert!(err.contains(expected), "{text:?}: {err}");
        }
    }
}
