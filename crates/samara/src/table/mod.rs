//! Tables of results: a header and rows of text cells, as every sweep,
//! branch and frontier writes them to CSV, read back bounded and by
//! column; the number format of their cells is in [`format`]; input
//! tables as people write them (outlines, polars) in [`records`]; the
//! numbers and words of JSON files read back in [`json`].
//!
//! Foundation: used by every layer; uses only [`crate::error`].

use crate::error::{Error, Result};
use std::path::Path;

mod format;
pub mod json;
pub mod records;
pub use format::*;

/// Longest line of a CSV samara reads: far beyond any row it writes, and a
/// bound on what one corrupt line (say, 2 GB of NUL bytes) can cost.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A file read through a check on its line lengths (see
/// [`MAX_LINE_BYTES`]).
pub struct BoundedLines {
    inner: std::fs::File,
    run: usize,
}

impl BoundedLines {
    /// Opens a file for a CSV reader.
    pub fn open(path: &Path) -> Result<BoundedLines> {
        Ok(BoundedLines {
            inner: std::fs::File::open(path).map_err(|e| Error::io(path, e))?,
            run: 0,
        })
    }
}

impl std::io::Read for BoundedLines {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        // Only the bytes after the last newline matter, found from the end:
        // a few hundred bytes of a 64 kB read, not every byte.
        match buf[..n].iter().rposition(|&b| b == b'\n') {
            Some(p) => self.run = n - p - 1,
            None => self.run += n,
        }
        if self.run > MAX_LINE_BYTES {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("a line longer than {MAX_LINE_BYTES} bytes: not a table samara wrote"),
            ));
        }
        Ok(n)
    }
}

/// The results of a sweep: a header and rows of cells, in point order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows (cells as written in `results.csv`).
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Index of a column.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// A cell as a number (none when empty or missing).
    pub fn num(&self, row: usize, name: &str) -> Option<f64> {
        let c = self.col(name)?;
        self.rows.get(row)?.get(c)?.parse().ok()
    }

    /// A cell as text.
    pub fn text(&self, row: usize, name: &str) -> Option<&str> {
        let c = self.col(name)?;
        self.rows.get(row)?.get(c).map(String::as_str)
    }

    /// Reads a CSV file with a header; a torn row (a killed sweep's last
    /// line) is skipped.
    pub fn read(path: &Path) -> Result<Table> {
        Table::read_rows(path, false)
    }

    /// Reads a CSV file samara writes whole (in one atomic replace: the
    /// landings and paths of an ensemble): a row with another number of
    /// fields than the header is refused, naming its line, since the file
    /// was not left so by samara.
    pub fn read_whole(path: &Path) -> Result<Table> {
        Table::read_rows(path, true)
    }

    /// Refuses a cell of the columns `names` that is neither empty (a
    /// missing value) nor a finite number within `±limit`, naming its line
    /// and column: what samara writes is never `NaN`, `inf` or `1e308`.
    pub fn check_numbers(&self, path: &Path, names: &[&str], limit: f64) -> Result<()> {
        for name in names {
            let Some(c) = self.col(name) else {
                return Err(Error::Request(format!(
                    "{}: no column `{name}`",
                    path.display()
                )));
            };
            for (i, r) in self.rows.iter().enumerate() {
                let cell = r[c].trim();
                if cell.is_empty() {
                    continue;
                }
                let ok = cell
                    .parse::<f64>()
                    .is_ok_and(|v| v.is_finite() && v.abs() <= limit);
                if !ok {
                    return Err(Error::Request(format!(
                        "{}: row {} (line {}), column `{name}`: `{}` is not a finite number \
                         within ±{limit:e}, so the file is not as samara wrote it",
                        path.display(),
                        i + 1,
                        i + 2,
                        crate::error::abbreviate(cell)
                    )));
                }
            }
        }
        Ok(())
    }

    fn read_rows(path: &Path, whole: bool) -> Result<Table> {
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(BoundedLines::open(path)?);
        let header: Vec<String> = rdr
            .headers()
            .map_err(|e| Error::Request(format!("{}: {e}", path.display())))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for rec in rdr.records() {
            match rec {
                Ok(r) if r.len() == header.len() => {
                    rows.push(r.iter().map(str::to_string).collect())
                }
                Ok(r) if whole => {
                    return Err(Error::Request(format!(
                        "{}: line {} has {} of the header's {} fields: the file is torn or not \
                         as samara wrote it",
                        path.display(),
                        r.position().map_or(rows.len() + 2, |p| p.line() as usize),
                        r.len(),
                        header.len()
                    )))
                }
                Err(e) if whole => return Err(Error::Request(format!("{}: {e}", path.display()))),
                // A truncated last line of a killed sweep: skip it.
                _ => continue,
            }
        }
        Ok(Table { header, rows })
    }

    /// Writes the table as CSV.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut file = crate::folder::AtomicFile::create(path)?;
        {
            let mut w = csv::Writer::from_writer(&mut file);
            let io = |e: csv::Error| match e.into_kind() {
                csv::ErrorKind::Io(e) => Error::io(path, e),
                other => Error::Request(format!("{}: {other:?}", path.display())),
            };
            w.write_record(&self.header).map_err(io)?;
            for r in &self.rows {
                w.write_record(r).map_err(io)?;
            }
            w.flush().map_err(|e| Error::io(path, e))?;
        }
        file.commit()
    }
}

/// Where the columns `names` (all without names) are in `header`; a
/// missing one is named with the file.
fn pick_columns(path: &Path, header: &[String], names: Option<&[&str]>) -> Result<Vec<usize>> {
    match names {
        None => Ok((0..header.len()).collect()),
        Some(names) => names
            .iter()
            .map(|c| {
                header
                    .iter()
                    .position(|h| h == c)
                    .ok_or_else(|| Error::Request(format!("{}: no column `{c}`", path.display())))
            })
            .collect(),
    }
}

/// The uniform stride that keeps at most `max_rows` of `rows` rows, the
/// last among them.
fn stride_for(rows: usize, max_rows: usize) -> usize {
    rows.div_ceil(max_rows.max(2) - 1).max(1)
}

/// Columns picked out of a [`Columns`] that may be shared (see
/// [`Columns::read_selected_shared`]).
#[derive(Debug, Clone)]
pub struct Selected {
    all: std::sync::Arc<Columns>,
    pick: Vec<usize>,
}

impl Selected {
    /// The `k`-th of the names asked for.
    pub fn col(&self, k: usize) -> &[f64] {
        &self.all.cols[self.pick[k]]
    }

    /// The picked columns, in the order asked for.
    pub fn cols(&self) -> Vec<&[f64]> {
        (0..self.pick.len()).map(|k| self.col(k)).collect()
    }

    /// Every `stride`-th data row was kept.
    pub fn stride(&self) -> usize {
        self.all.stride
    }
}

/// What [`Columns::remember`] holds: the columns of the last files written.
static REMEMBERED: std::sync::Mutex<Vec<Remembered>> = std::sync::Mutex::new(Vec::new());

/// Most files [`Columns::remember`] holds at once: one a run being
/// written, each until its [`Columns::forget`]; runs written on several
/// threads at once (Python's) each keep their own.
const REMEMBER_FILES: usize = 64;

/// One file's remembered columns.
struct Remembered {
    path: std::path::PathBuf,
    columns: std::sync::Arc<Columns>,
}

/// Numeric columns of a large CSV file, read with a uniform stride so that
/// at most `max_rows` rows (the first and the last among them) are kept:
/// what a figure needs of a long time series, in memory that does not
/// grow with the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// Column names.
    pub header: Vec<String>,
    /// One vector per column; a cell that is not a number is NaN.
    pub cols: Vec<Vec<f64>>,
    /// Every `stride`-th data row was kept.
    pub stride: usize,
}

/// Whether `v` is empty or, by its bytes alone, a finite decimal number
/// as samara writes them (`-12.5`, `3e-7`): an optional sign, digits with
/// at most one point, an optional exponent of one or two digits. A `false`
/// is not a refusal, only "parse it to know" (a three-digit exponent may
/// still be finite); this is the cheap check of the cells a reader skips.
fn plainly_finite(v: &[u8]) -> bool {
    let mut i = usize::from(matches!(v.first(), Some(b'-' | b'+')));
    let (mut digits, mut point) = (0usize, false);
    while let Some(&b) = v.get(i) {
        match b {
            b'0'..=b'9' => digits += 1,
            b'.' if !point => point = true,
            _ => break,
        }
        i += 1;
    }
    if v.is_empty() {
        return true;
    }
    if digits == 0 || digits > 300 {
        return false;
    }
    if i == v.len() {
        return true;
    }
    if !matches!(v[i], b'e' | b'E') {
        return false;
    }
    i += 1;
    i += usize::from(matches!(v.get(i), Some(b'-' | b'+')));
    let exp = v.len().saturating_sub(i);
    (1..=2).contains(&exp) && v[i..].iter().all(u8::is_ascii_digit)
}

impl Columns {
    /// Reads `path` (a header, then rows, all of its width: a torn row or
    /// a cell that is neither empty nor a finite number is refused).
    pub fn read_decimated(path: &Path, max_rows: usize) -> Result<Columns> {
        Columns::read(path, max_rows, None)
    }

    /// The same, keeping only the columns `names` (in that order), which
    /// must all be present.
    pub fn read_selected(path: &Path, names: &[&str], max_rows: usize) -> Result<Columns> {
        Columns::read(path, max_rows, Some(names))
    }

    /// [`Columns::read_selected`], shared as [`Columns::read_shared`] is:
    /// the remembered columns themselves when they need no stride.
    pub fn read_selected_shared(path: &Path, names: &[&str], max_rows: usize) -> Result<Selected> {
        if let Some(all) = Columns::remembered_whole(path, max_rows) {
            let pick = pick_columns(path, &all.header, Some(names))?;
            return Ok(Selected { all, pick });
        }
        let all = Columns::read_selected(path, names, max_rows)?;
        Ok(Selected {
            pick: (0..all.cols.len()).collect(),
            all: std::sync::Arc::new(all),
        })
    }

    /// [`Columns::read_decimated`], shared: the remembered columns
    /// themselves when they need no stride (a run's figures read its
    /// megabytes of series without a copy), else a read of the file.
    pub fn read_shared(path: &Path, max_rows: usize) -> Result<std::sync::Arc<Columns>> {
        match Columns::remembered_whole(path, max_rows) {
            Some(all) => Ok(all),
            None => Columns::read_decimated(path, max_rows).map(std::sync::Arc::new),
        }
    }

    /// The remembered columns of `path` when a read of at most `max_rows`
    /// rows keeps every one of them (no stride): they can be shared as
    /// they are.
    fn remembered_whole(path: &Path, max_rows: usize) -> Option<std::sync::Arc<Columns>> {
        Columns::remembered_all(path)
            .filter(|all| stride_for(all.cols.first().map_or(0, Vec::len), max_rows) == 1)
    }

    /// Holds `columns` as what the file `path` holds, for the reads of this
    /// process until [`Columns::forget`]: a command that has just written
    /// the file and still has its numbers draws from them, not from a
    /// second parse (the numbers are written shortest-round-trip, so both
    /// are the same to the bit).
    pub fn remember(path: &Path, columns: Columns) {
        if let Ok(mut c) = REMEMBERED.lock() {
            c.retain(|r| r.path != path);
            c.insert(
                0,
                Remembered {
                    path: path.to_path_buf(),
                    columns: std::sync::Arc::new(columns),
                },
            );
            c.truncate(REMEMBER_FILES);
        }
    }

    /// Drops what [`Columns::remember`] holds for `path`.
    pub fn forget(path: &Path) {
        if let Ok(mut c) = REMEMBERED.lock() {
            c.retain(|r| r.path != path);
        }
    }

    /// Everything [`Columns::remember`] holds for `path`.
    fn remembered_all(path: &Path) -> Option<std::sync::Arc<Columns>> {
        let c = REMEMBERED.lock().ok()?;
        c.iter().find(|r| r.path == path).map(|r| r.columns.clone())
    }

    /// The remembered columns of `path`, decimated as a read of the file
    /// would be.
    fn remembered(path: &Path, max_rows: usize, names: Option<&[&str]>) -> Option<Result<Columns>> {
        let all = Columns::remembered_all(path)?;
        let pick = match pick_columns(path, &all.header, names) {
            Ok(p) => p,
            Err(e) => return Some(Err(e)),
        };
        let rows = all.cols.first().map_or(0, Vec::len);
        let stride = stride_for(rows, max_rows);
        let keep = |i: usize| i.is_multiple_of(stride) || i + 1 == rows;
        Some(Ok(Columns {
            header: pick.iter().map(|&j| all.header[j].clone()).collect(),
            cols: pick
                .iter()
                .map(|&j| {
                    all.cols[j]
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| keep(*i))
                        .map(|(_, v)| *v)
                        .collect()
                })
                .collect(),
            stride,
        }))
    }

    fn read(path: &Path, max_rows: usize, names: Option<&[&str]>) -> Result<Columns> {
        if let Some(r) = Columns::remembered(path, max_rows, names) {
            return r;
        }
        let bad = |e: csv::Error| Error::Request(format!("{}: {e}", path.display()));
        let open = || -> Result<_> {
            Ok(csv::ReaderBuilder::new()
                .flexible(true)
                .from_reader(BoundedLines::open(path)?))
        };
        let mut rdr = open()?;
        let header: Vec<String> = rdr
            .headers()
            .map_err(bad)?
            .iter()
            .map(str::to_string)
            .collect();
        let width = header.len();
        let pick = pick_columns(path, &header, names)?;
        // Pass 1 only counts lines (bytes, no parsing): an upper bound on the
        // rows, off by at most a truncated last line.
        let rows = {
            use std::io::Read;
            // Through the line-length check, so that one endless line stops
            // the count at the limit, not at its end.
            let mut f = BoundedLines::open(path)?;
            let mut buf = vec![0u8; 1 << 16];
            let (mut lines, mut last) = (0usize, b'\n');
            loop {
                let n = f.read(&mut buf).map_err(|e| match e.kind() {
                    std::io::ErrorKind::InvalidData => {
                        Error::Request(format!("{}: {e}", path.display()))
                    }
                    _ => Error::io(path, e),
                })?;
                if n == 0 {
                    break;
                }
                lines += buf[..n].iter().filter(|&&b| b == b'\n').count();
                last = buf[n - 1];
            }
            (lines + usize::from(last != b'\n')).saturating_sub(1)
        };
        let stride = stride_for(rows, max_rows);
        let mut cols = vec![Vec::with_capacity(rows / stride + 2); pick.len()];
        let mut picked = vec![false; width];
        for &j in &pick {
            picked[j] = true;
        }
        // An empty cell is a missing value (NaN); any other cell must be a
        // finite number, as samara writes them.
        let parse = |v: &[u8], line: u64, col: usize| -> Result<f64> {
            if v.is_empty() {
                return Ok(f64::NAN);
            }
            std::str::from_utf8(v)
                .ok()
                .and_then(|t| t.trim().parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    Error::Request(format!(
                        "{}: line {line}: {} = {} is not a finite number, so the file is not as \
                         samara wrote it",
                        path.display(),
                        header[col],
                        crate::error::abbreviate(&String::from_utf8_lossy(v))
                    ))
                })
        };
        let mut rdr = open()?;
        // Two records, swapped after each row, so the last row can be added
        // at the end without copying every row that is skipped.
        let (mut rec, mut prev) = (csv::ByteRecord::new(), csv::ByteRecord::new());
        let mut prev_skipped = false;
        let mut i = 0usize;
        let line_of = |r: &csv::ByteRecord| r.position().map_or(0, |p| p.line());
        while rdr.read_byte_record(&mut rec).map_err(bad)? {
            if rec.len() != width {
                // samara writes these files whole: a torn row is damage.
                return Err(Error::Request(format!(
                    "{}: line {} has {} of the header's {width} fields: the file is torn or not \
                     as samara wrote it",
                    path.display(),
                    line_of(&rec),
                    rec.len()
                )));
            }
            let keep = i.is_multiple_of(stride);
            if keep {
                for (c, &j) in cols.iter_mut().zip(&pick) {
                    c.push(parse(&rec[j], line_of(&rec), j)?);
                }
            }
            // Every other cell is checked too (not kept): a damaged cell in
            // a column or a row the reader skips is damage all the same.
            for j in 0..width {
                let read = keep && picked[j];
                if !read && !plainly_finite(&rec[j]) {
                    parse(&rec[j], line_of(&rec), j)?;
                }
            }
            prev_skipped = !keep;
            std::mem::swap(&mut rec, &mut prev);
            i += 1;
        }
        // The last row is always kept.
        if prev_skipped {
            for (c, &j) in cols.iter_mut().zip(&pick) {
                c.push(parse(&prev[j], line_of(&prev), j)?);
            }
        }
        Ok(Columns {
            header: pick.iter().map(|&j| header[j].clone()).collect(),
            cols,
            stride,
        })
    }

    /// A column by name.
    pub fn col(&self, name: &str) -> Option<&[f64]> {
        let c = self.header.iter().position(|h| h == name)?;
        Some(&self.cols[c])
    }
}

#[cfg(test)]
mod tests {
    /// Runs written at once each keep their own columns: one remembered
    /// file does not push out another's (a single slot did, and the run
    /// that lost it drew from its own half-written file).
    #[test]
    fn files_remembered_at_once_are_each_answered() {
        let dir = tempfile::tempdir().unwrap();
        let cols = |v: f64| Columns {
            header: vec!["t".into(), "w_d".into()],
            cols: vec![vec![0.0, 1.0], vec![v, v]],
            stride: 1,
        };
        let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
        Columns::remember(&a, cols(7.0));
        Columns::remember(&b, cols(8.0));
        // Neither file exists: both answers come from memory.
        assert_eq!(
            Columns::read_shared(&a, 100).unwrap().cols[1],
            vec![7.0, 7.0]
        );
        assert_eq!(
            Columns::read_shared(&b, 100).unwrap().cols[1],
            vec![8.0, 8.0]
        );
        Columns::forget(&a);
        assert!(
            Columns::read_shared(&a, 100).is_err(),
            "forgotten, and no file"
        );
        assert_eq!(
            Columns::read_shared(&b, 100).unwrap().cols[1],
            vec![8.0, 8.0]
        );
        Columns::forget(&b);
    }

    #[test]
    fn the_cheap_check_accepts_only_what_parses_to_a_finite_number() {
        let yes = [
            "", "0", "-12.5", "+3", "3e-7", "1E+05", ".5", "5.", "-0.0e0", "1e99",
        ];
        let no = [
            "NaN", "inf", "-inf", "abc", "0x10", "1.2.3", "1e400", "1e", "e5", "-", ".", " 1",
            "1e-", "1.0f", "1e5.0",
        ];
        for v in yes {
            assert!(super::plainly_finite(v.as_bytes()), "{v}");
            assert!(
                v.is_empty() || v.parse::<f64>().is_ok_and(f64::is_finite),
                "{v}"
            );
        }
        for v in no {
            assert!(!super::plainly_finite(v.as_bytes()), "{v}");
        }
    }

    use super::*;

    #[test]
    fn a_line_longer_than_the_bound_is_refused_wherever_reads_split_it() {
        use std::io::Read;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let read_all = |text: &[u8]| {
            std::fs::write(&path, text).unwrap();
            let mut r = BoundedLines::open(&path).unwrap();
            let mut out = Vec::new();
            // Small reads, so the long line spans many of them.
            let mut buf = [0u8; 4096];
            loop {
                match r.read(&mut buf) {
                    Ok(0) => return Ok(out.len()),
                    Ok(n) => out.extend_from_slice(&buf[..n]),
                    Err(e) => return Err(e.to_string()),
                }
            }
        };
        let mut ok = b"a,b\n".to_vec();
        ok.extend(std::iter::repeat_n(b'x', MAX_LINE_BYTES));
        ok.extend(b"\n1,2\n");
        assert_eq!(read_all(&ok), Ok(ok.len()));
        let mut long = b"a,b\n1,2\n".to_vec();
        long.extend(std::iter::repeat_n(0u8, MAX_LINE_BYTES + 1));
        let e = read_all(&long).unwrap_err();
        assert!(e.contains("longer than"), "{e}");
    }

    #[test]
    fn decimated_columns_keep_the_first_and_last_rows_within_the_cap() {
        // Removed on drop, even when an assertion fails.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let mut text = String::from("t,x\n");
        for i in 0..1001 {
            text += &format!("{i},{}\n", 2 * i);
        }
        // A torn last line (one cell short) is refused, naming its line:
        // samara writes a time series whole (issue 38, item 12).
        std::fs::write(&path, format!("{text}10")).unwrap();
        let e = Columns::read_decimated(&path, 5000)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1003 has 1 of the header's 2 fields"),
            "{e}"
        );
        std::fs::write(&path, format!("{text}10,NaN\n")).unwrap();
        let e = Columns::read_decimated(&path, 5000)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1003: x = NaN is not a finite number"),
            "{e}"
        );
        std::fs::write(&path, &text).unwrap();
        let all = Columns::read_decimated(&path, 5000).unwrap();
        assert_eq!(all.col("t").unwrap().len(), 1001);
        let few = Columns::read_decimated(&path, 100).unwrap();
        let t = few.col("t").unwrap();
        assert!(t.len() <= 101, "{}", t.len());
        assert_eq!((t[0], *t.last().unwrap()), (0.0, 1000.0));
        assert_eq!(few.col("x").unwrap()[1], 2.0 * few.stride as f64);
        let x = Columns::read_selected(&path, &["x"], 100).unwrap();
        assert_eq!(x.header, ["x"]);
        assert_eq!(x.cols[0], few.col("x").unwrap());
        let e = Columns::read_selected(&path, &["x", "y"], 100).unwrap_err();
        assert!(e.to_string().contains("no column `y`"), "{e}");
    }

    #[test]
    fn remembered_columns_read_as_the_file_does() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        let mut text = String::from("t,x,y\n");
        for i in 0..997 {
            text += &format!("{i},{},{}\n", 0.1 * i as f64, (i as f64).sqrt());
        }
        std::fs::write(&path, &text).unwrap();
        let reads = |p: &Path| {
            [5000usize, 998, 997, 100, 7, 2]
                .iter()
                .map(|&m| {
                    let all = Columns::read_decimated(p, m).unwrap();
                    assert_eq!(*Columns::read_shared(p, m).unwrap(), all, "{m} rows");
                    let picked = Columns::read_selected(p, &["y", "t"], m).unwrap();
                    let shared = Columns::read_selected_shared(p, &["y", "t"], m).unwrap();
                    let owned: Vec<&[f64]> = picked.cols.iter().map(Vec::as_slice).collect();
                    assert_eq!(shared.cols(), owned, "{m} rows");
                    assert_eq!(shared.stride(), picked.stride, "{m} rows");
                    let e = Columns::read_selected_shared(p, &["t", "z"], m).unwrap_err();
                    assert!(e.to_string().contains("no column `z`"), "{e}");
                    (all, picked)
                })
                .collect::<Vec<_>>()
        };
        let from_file = reads(&path);
        Columns::remember(&path, Columns::read_decimated(&path, usize::MAX).unwrap());
        // The file is gone: what is read now is what was remembered.
        std::fs::remove_file(&path).unwrap();
        let remembered = reads(&path);
        Columns::forget(&path);
        assert_eq!(from_file, remembered);
        assert!(Columns::read_decimated(&path, 100).is_err(), "forgotten");
    }
}
