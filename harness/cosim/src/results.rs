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

use crate::model_description::BaseType;

/// Receives every recorded row as it is recorded (`[time, values...]`), e.g. to stream the
/// CSV on another thread while the run goes on ([`CsvStream`]).
pub trait RowSink {
    /// One recorded row.
    fn row(&mut self, row: &[f64]);
}

/// A [`RowSink`] that drops every row.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoSink;

impl RowSink for NoSink {
    fn row(&mut self, _: &[f64]) {}
}

/// Rows of `time` plus one value per column, stored row-major in one preallocated buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    names: Vec<String>,
    kinds: Vec<BaseType>,
    data: Vec<f64>,
}

/// The columns of a [`Results`], column-major (see [`Results::columns`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    names: Vec<String>,
    /// `time`, then one vector per name.
    cols: Vec<Vec<f64>>,
}

impl Columns {
    /// The time column.
    pub fn time(&self) -> &[f64] {
        self.cols.first().map_or(&[], Vec::as_slice)
    }

    /// The column called `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let j = self.names.iter().position(|n| n == name)?;
        self.cols.get(j + 1).map(Vec::as_slice)
    }

    /// Column names, without `time`.
    pub fn names(&self) -> &[String] {
        &self.names
    }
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
    pub fn new(names: Vec<String>, kinds: Vec<BaseType>) -> Self {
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
    pub fn kinds(&self) -> &[BaseType] {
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

    /// Appends one row: `time`, then whatever `fill` appends to the buffer, which must be
    /// exactly one value per column (checked). For the master's recording: slice copies
    /// straight into the flat buffer.
    pub fn push_row_with(&mut self, time: f64, fill: impl FnOnce(&mut Vec<f64>)) {
        let before = self.data.len();
        self.data.push(time);
        fill(&mut self.data);
        assert_eq!(self.data.len() - before, self.names.len() + 1, "row width");
    }

    /// Removes every row (the reserved room stays).
    pub fn clear(&mut self) {
        self.data.clear();
    }

    /// The last row as `[time, values...]`.
    pub fn last_row(&self) -> Option<&[f64]> {
        let w = self.names.len() + 1;
        let n = self.len();
        (n > 0).then(|| &self.data[(n - 1) * w..n * w])
    }

    /// Every column copied out in one pass over the buffer ([`Columns`]), for consumers that
    /// read whole columns (metrics, figures).
    pub fn columns(&self) -> Columns {
        let w = self.names.len() + 1;
        let n = self.len();
        let mut cols: Vec<Vec<f64>> = (0..w).map(|_| Vec::with_capacity(n)).collect();
        for row in self.data.chunks_exact(w) {
            for (c, &v) in cols.iter_mut().zip(row) {
                c.push(v);
            }
        }
        Columns {
            names: self.names.clone(),
            cols,
        }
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

    /// Writes the CSV to any writer. Reals go through `ryu` (shortest round-trip digits),
    /// Integers and Booleans through `itoa`; no `core::fmt` on the hot path.
    pub fn write_csv_to(&self, w: &mut impl Write) -> io::Result<()> {
        let mut f = CsvFormatter::new(self.kinds.clone());
        let mut out = f.header(&self.names);
        w.write_all(&out)?;
        for rows in self.data.chunks(f.width() * 512) {
            out.clear();
            f.rows(rows, &mut out);
            w.write_all(&out)?;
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
        let kinds = vec![BaseType::Real; names.len()];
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

/// Formats rows (`[time, values...]`, row-major) as CSV lines in the module's format.
struct CsvFormatter {
    kinds: Vec<BaseType>,
    real: ryu::Buffer,
    int: itoa::Buffer,
}

impl CsvFormatter {
    fn new(kinds: Vec<BaseType>) -> Self {
        Self {
            kinds,
            real: ryu::Buffer::new(),
            int: itoa::Buffer::new(),
        }
    }

    /// Values per row, `time` included.
    fn width(&self) -> usize {
        self.kinds.len() + 1
    }

    /// The header line: every field double-quoted (`"` inside a name doubled).
    fn header(&self, names: &[String]) -> Vec<u8> {
        let mut line: Vec<u8> = Vec::with_capacity(24 * (names.len() + 1));
        line.extend_from_slice(b"\"time\"");
        for n in names {
            line.extend_from_slice(b",\"");
            line.extend_from_slice(n.replace('"', "\"\"").as_bytes());
            line.push(b'"');
        }
        line.push(b'\n');
        line
    }

    /// Appends one line per row of `rows` (a multiple of [`CsvFormatter::width`] values).
    fn rows(&mut self, rows: &[f64], out: &mut Vec<u8>) {
        for row in rows.chunks_exact(self.width()) {
            push_real(out, &mut self.real, row[0]);
            for (&v, kind) in row[1..].iter().zip(&self.kinds) {
                out.push(b',');
                match kind {
                    BaseType::Real => push_real(out, &mut self.real, v),
                    _ => {
                        // Integer and Boolean values are exact in f64 (|i32| < 2^53).
                        out.extend_from_slice(self.int.format(v as i64).as_bytes());
                    }
                }
            }
            out.push(b'\n');
        }
    }
}

/// Appends the shortest decimal that reads back as `v` (`ryu`; `NaN`, `inf`, `-inf` for the
/// non-finite values, as Rust's `{:?}` writes and `str::parse::<f64>` reads them).
fn push_real(out: &mut Vec<u8>, buf: &mut ryu::Buffer, v: f64) {
    out.extend_from_slice(buf.format(v).as_bytes());
}

/// Rows per chunk handed to the [`CsvStream`] writer thread.
const STREAM_CHUNK_ROWS: usize = 256;

/// Chunks in flight between the recording thread and the [`CsvStream`] writer: the recording
/// thread waits when the writer is this far behind (8192 rows, ~10 MB for the demo's 148
/// columns: the writer may lose its core to other work for a while without slowing the run).
const STREAM_DEPTH: usize = 32;

/// What a finished [`CsvStream`] did.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CsvStreamStats {
    /// Rows written.
    pub rows: usize,
    /// Wall time the writer thread spent formatting and writing (s), header and flush
    /// included (it runs beside the co-simulation).
    pub busy_seconds: f64,
    /// Wall time [`CsvStream::finish`] waited for the writer to catch up and flush (s).
    pub finish_seconds: f64,
}

/// What the [`CsvStream`] writer thread returns: its busy time (s) and the columns it kept.
type WriterResult = io::Result<(f64, Option<Columns>)>;

/// Writes a CSV (the module's format) on its own thread while rows are recorded: rows are
/// copied into chunks of 256 rows handed over through a bounded channel; the
/// writer formats them with `ryu`/`itoa` into a `BufWriter` and sends the emptied buffers back
/// for reuse (so the recording side allocates only the first few chunks, never per row).
///
/// [`CsvStream::finish`] hands over the last partial chunk, waits for the writer and flushes
/// the file: call it on error too, and every row given so far is in the file. An I/O error
/// stops the writer; later rows are dropped and `finish` returns the error.
pub struct CsvStream {
    width: usize,
    chunk: Vec<f64>,
    rows: usize,
    tx: Option<std::sync::mpsc::SyncSender<Vec<f64>>>,
    spare: std::sync::mpsc::Receiver<Vec<f64>>,
    writer: Option<std::thread::JoinHandle<WriterResult>>,
}

impl std::fmt::Debug for CsvStream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvStream")
            .field("width", &self.width)
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl CsvStream {
    /// Creates `path` (and its parent directories) now, and starts the writer thread, which
    /// writes the header line of `names` first. Rows are `[time, values...]` with one value
    /// per entry of `kinds`.
    pub fn create(path: &Path, names: &[String], kinds: &[BaseType]) -> io::Result<Self> {
        Self::start(path, names, kinds, None)
    }

    /// [`CsvStream::create`], the writer also copying every row into [`Columns`] (room for
    /// `rows` rows reserved) for [`CsvStream::finish_with_columns`]: the transposition for
    /// the metrics and figures is done beside the run, not after it.
    pub fn create_keeping_columns(
        path: &Path,
        names: &[String],
        kinds: &[BaseType],
        rows: usize,
    ) -> io::Result<Self> {
        Self::start(path, names, kinds, Some(rows))
    }

    fn start(
        path: &Path,
        names: &[String],
        kinds: &[BaseType],
        keep_rows: Option<usize>,
    ) -> io::Result<Self> {
        assert_eq!(names.len(), kinds.len(), "one kind per column");
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        // Opened here (so that a bad path fails now), emptied by the writer thread: dropping
        // the pages of a previous 60 MB results.csv is not the recording thread's work.
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)?;
        let mut fmt = CsvFormatter::new(kinds.to_vec());
        let header = fmt.header(names);
        let width = fmt.width();
        let names = names.to_vec();
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<f64>>(STREAM_DEPTH);
        let (back, spare) = std::sync::mpsc::sync_channel::<Vec<f64>>(STREAM_DEPTH + 2);
        let writer = std::thread::Builder::new()
            .name("csv-writer".into())
            .spawn(move || -> WriterResult {
                let mut busy = 0.0;
                let t = std::time::Instant::now();
                file.set_len(0)?;
                let mut cols: Option<Vec<Vec<f64>>> =
                    keep_rows.map(|n| (0..width).map(|_| Vec::with_capacity(n)).collect());
                let mut w = io::BufWriter::with_capacity(1 << 20, file);
                w.write_all(&header)?;
                let mut out = Vec::with_capacity(STREAM_CHUNK_ROWS * width * 24);
                busy += t.elapsed().as_secs_f64();
                while let Ok(mut chunk) = rx.recv() {
                    let t = std::time::Instant::now();
                    out.clear();
                    fmt.rows(&chunk, &mut out);
                    w.write_all(&out)?;
                    if let Some(cols) = &mut cols {
                        for row in chunk.chunks_exact(width) {
                            for (c, &v) in cols.iter_mut().zip(row) {
                                c.push(v);
                            }
                        }
                    }
                    chunk.clear();
                    // The recording side may have finished: a failed send only drops the buffer.
                    let _ = back.try_send(chunk);
                    busy += t.elapsed().as_secs_f64();
                }
                let t = std::time::Instant::now();
                w.flush()?;
                let columns = cols.map(|cols| Columns { names, cols });
                Ok((busy + t.elapsed().as_secs_f64(), columns))
            })?;
        Ok(Self {
            width,
            chunk: Vec::with_capacity(STREAM_CHUNK_ROWS * width),
            rows: 0,
            tx: Some(tx),
            spare,
            writer: Some(writer),
        })
    }

    /// [`CsvStream::create`] with the columns of `results` (its rows are not written).
    pub fn for_results(path: &Path, results: &Results) -> io::Result<Self> {
        Self::create(path, results.names(), results.kinds())
    }

    /// Hands one row (`[time, values...]`) to the writer.
    pub fn push(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.width, "row width");
        if self.tx.is_none() {
            return;
        }
        self.chunk.extend_from_slice(row);
        self.rows += 1;
        if self.chunk.len() >= STREAM_CHUNK_ROWS * self.width {
            self.hand_over();
        }
    }

    fn hand_over(&mut self) {
        let next = self
            .spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(STREAM_CHUNK_ROWS * self.width));
        let full = std::mem::replace(&mut self.chunk, next);
        if let Some(tx) = &self.tx
            && tx.send(full).is_err()
        {
            // The writer stopped (an I/O error, returned by `finish`).
            self.tx = None;
        }
    }

    /// Hands over the last rows, waits for the writer and flushes the file.
    pub fn finish(self) -> io::Result<CsvStreamStats> {
        self.finish_with_columns().map(|(stats, _)| stats)
    }

    /// [`CsvStream::finish`], also returning the rows as [`Columns`] when the stream was
    /// created by [`CsvStream::create_keeping_columns`].
    pub fn finish_with_columns(mut self) -> io::Result<(CsvStreamStats, Option<Columns>)> {
        let t = std::time::Instant::now();
        if !self.chunk.is_empty() {
            self.hand_over();
        }
        self.tx = None;
        let (busy, columns) = match self.writer.take().map(std::thread::JoinHandle::join) {
            Some(Ok(r)) => r?,
            Some(Err(_)) => return Err(io::Error::other("the CSV writer thread panicked")),
            None => (0.0, None),
        };
        let stats = CsvStreamStats {
            rows: self.rows,
            busy_seconds: busy,
            finish_seconds: t.elapsed().as_secs_f64(),
        };
        Ok((stats, columns))
    }
}

impl RowSink for CsvStream {
    fn row(&mut self, row: &[f64]) {
        self.push(row);
    }
}

impl Drop for CsvStream {
    fn drop(&mut self) {
        // Not finished (a panic or an early return): still hand over what was given and let
        // the writer flush, so that no recorded row is lost.
        if self.writer.is_some() {
            if !self.chunk.is_empty() {
                self.hand_over();
            }
            self.tx = None;
            if let Some(w) = self.writer.take() {
                let _ = w.join();
            }
        }
    }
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
