//! Recorded time series and their CSV form.
//!
//! CSV format (the FMI cross-check convention): comma-separated, one header line whose
//! fields are all double-quoted, the first column `"time"`, then one column per recorded
//! variable named exactly as the FMI variable. When the system has more than one instance,
//! names are prefixed by the instance name and a dot: `"plant.q[1]"`, `"ekf.qd_hat[1]"`
//! (FMI structured names may contain dots themselves, e.g. `acc[1].x`, so the instance prefix
//! is everything before the FIRST dot). Reals are written as the shortest decimal that reads
//! back to the same f64 (the `ryu` crate: `0.001`, `1e-7`, `1.0`, `NaN`, `inf`), Integers as
//! integers and Booleans as 0/1.

use std::io::{self, BufRead, Write};
use std::path::Path;

/// The FMI type a column was recorded from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ColumnKind {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer` or an enumeration.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
}

/// Rows of `time` plus one value per column, stored row-major in one preallocated buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    names: Vec<String>,
    kinds: Vec<ColumnKind>,
    data: Vec<f64>,
}

/// Why a CSV could not be read back.
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    /// I/O failure.
    #[error("{0}")]
    Io(#[from] io::Error),
    /// Not in the format written by [`Results::write_csv`].
    #[error("line {line}: {message}")]
    Format {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

impl Results {
    /// An empty table with these columns (not counting `time`).
    pub fn new(names: Vec<String>, kinds: Vec<ColumnKind>) -> Self {
        assert_eq!(names.len(), kinds.len(), "one kind per column");
        Self {
            names,
            kinds,
            data: Vec::new(),
        }
    }

    /// Reserves room for `rows` more rows, so that recording allocates nothing per step.
    pub fn reserve_rows(&mut self, rows: usize) {
        self.data.reserve(rows.saturating_mul(self.names.len() + 1));
    }

    /// Column names, without `time`.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Column kinds, without `time`.
    pub fn kinds(&self) -> &[ColumnKind] {
        &self.kinds
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / (self.names.len() + 1)
    }

    /// True when no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Appends one row; `values` has one entry per column.
    pub fn push_row(&mut self, time: f64, values: impl IntoIterator<Item = f64>) {
        let before = self.data.len();
        self.data.push(time);
        self.data.extend(values);
        assert_eq!(self.data.len() - before, self.names.len() + 1, "row width");
    }

    /// Row `i` as `[time, values...]`.
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.names.len() + 1;
        &self.data[i * w..(i + 1) * w]
    }

    /// The time column.
    pub fn time(&self) -> Vec<f64> {
        self.data
            .iter()
            .step_by(self.names.len() + 1)
            .copied()
            .collect()
    }

    /// Index of the column called `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The column called `name`, copied out.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)? + 1;
        let w = self.names.len() + 1;
        Some(self.data.iter().skip(j).step_by(w).copied().collect())
    }

    /// Writes the CSV to `path` (creating parent directories).
    pub fn write_csv(&self, path: &Path) -> io::Result<()> {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let file = std::fs::File::create(path)?;
        let mut w = io::BufWriter::new(file);
        self.write_csv_to(&mut w)?;
        w.flush()
    }

    /// Writes the CSV to any writer. Reals go through `ryu` (shortest round-trip digits,
    /// no `core::fmt` on the hot path); one line buffer is reused for every row.
    pub fn write_csv_to(&self, w: &mut impl Write) -> io::Result<()> {
        let mut line: Vec<u8> = Vec::with_capacity(24 * (self.names.len() + 1));
        line.extend_from_slice(b"\"time\"");
        for n in &self.names {
            line.extend_from_slice(b",\"");
            line.extend_from_slice(n.replace('"', "\"\"").as_bytes());
            line.push(b'"');
        }
        line.push(b'\n');
        w.write_all(&line)?;
        let mut real = ryu::Buffer::new();
        for i in 0..self.len() {
            line.clear();
            let row = self.row(i);
            push_real(&mut line, &mut real, row[0]);
            for (&v, kind) in row[1..].iter().zip(&self.kinds) {
                line.push(b',');
                match kind {
                    ColumnKind::Real => push_real(&mut line, &mut real, v),
                    ColumnKind::Integer | ColumnKind::Boolean => {
                        // Integer and Boolean values are exact in f64 (|i32| < 2^53).
                        let _ = write!(line, "{}", v as i64);
                    }
                }
            }
            line.push(b'\n');
            w.write_all(&line)?;
        }
        Ok(())
    }

    /// Reads a CSV in the format written by [`Results::write_csv`]. Every value column is
    /// read as Real (the file does not say which columns were Integer or Boolean).
    pub fn read_csv(path: &Path) -> Result<Self, CsvError> {
        let file = std::fs::File::open(path)?;
        let mut lines = io::BufReader::new(file).lines();
        let header = lines.next().transpose()?.ok_or(CsvError::Format {
            line: 1,
            message: "empty file".into(),
        })?;
        let mut names =
            parse_header(&header).map_err(|message| CsvError::Format { line: 1, message })?;
        if names.first().map(String::as_str) != Some("time") {
            return Err(CsvError::Format {
                line: 1,
                message: "first column must be \"time\"".into(),
            });
        }
        names.remove(0);
        let kinds = vec![ColumnKind::Real; names.len()];
        let mut results = Results::new(names, kinds);
        for (i, line) in lines.enumerate() {
            let line = line?;
            if line.trim().is_empty() {
                continue;
            }
            let values = line
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| CsvError::Format {
                    line: i + 2,
                    message: e.to_string(),
                })?;
            if values.len() != results.names.len() + 1 {
                return Err(CsvError::Format {
                    line: i + 2,
                    message: format!(
                        "{} fields, expected {}",
                        values.len(),
                        results.names.len() + 1
                    ),
                });
            }
            results.push_row(values[0], values[1..].iter().copied());
        }
        Ok(results)
    }
}

/// Appends the shortest decimal that reads back as `v` (`ryu`; `NaN`, `inf`, `-inf` for the
/// non-finite values, as Rust's `{:?}` writes and `str::parse::<f64>` reads them).
fn push_real(line: &mut Vec<u8>, buf: &mut ryu::Buffer, v: f64) {
    line.extend_from_slice(buf.format(v).as_bytes());
}

/// Splits a header line of double-quoted fields (`""` inside a field is a quote).
fn parse_header(line: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut chars = line.trim_end_matches(['\r', '\n']).chars().peekable();
    loop {
        match chars.next() {
            Some('"') => {}
            Some(c) => return Err(format!("header field must be quoted, found {c:?}")),
            None => return Err("empty header".into()),
        }
        let mut field = String::new();
        loop {
            match chars.next() {
                Some('"') if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                Some('"') => break,
                Some(c) => field.push(c),
                None => return Err("unterminated quote".into()),
            }
        }
        out.push(field);
        match chars.next() {
            Some(',') => {}
            None => return Ok(out),
            Some(c) => return Err(format!("expected ',' after a field, found {c:?}")),
        }
    }
}

/// Matches `name` against a glob `pattern`: `*` is any run of characters (dots and brackets
/// included), `?` is one character, everything else (including `[` and `]`, which FMI names
/// use for array indices) is literal.
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    // Iterative wildcard matching with backtracking to the last `*`.
    let (mut pi, mut ni) = (0, 0);
    let (mut star, mut mark) = (None, 0);
    while ni < n.len() {
        if pi < p.len() && (p[pi] == '?' || p[pi] == n[ni]) {
            pi += 1;
            ni += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some(pi);
            mark = ni;
            pi += 1;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ni = mark;
        } else {
            return false;
        }
    }
    while pi < p.len() && p[pi] == '*' {
        pi += 1;
    }
    pi == p.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_examples() {
        assert!(glob_match("q_hat[*]", "q_hat[3]"));
        assert!(!glob_match("q_hat[*]", "qd_hat[3]"));
        assert!(glob_match("plant.*", "plant.acc[1].x"));
        assert!(!glob_match("plant.*", "plantx.q[1]"));
        assert!(glob_match("*.qd_hat[?]", "ekf.qd_hat[7]"));
        assert!(!glob_match("*.qd_hat[?]", "ekf.qd_hat[10]"));
        assert!(glob_match("*", ""));
        assert!(glob_match("a*b*c", "aXXbYYc"));
        assert!(!glob_match("a*b*c", "aXXbYY"));
    }

    #[test]
    fn header_parsing_handles_quotes() {
        assert_eq!(
            parse_header(r#""time","a ""b""",",""#).unwrap(),
            vec!["time", "a \"b\"", ","]
        );
        assert!(parse_header("time,a").is_err());
    }
}
