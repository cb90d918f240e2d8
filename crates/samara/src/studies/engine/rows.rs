//! Where the rows of a `results.csv` lie: written as they finish, in any
//! order, and copied into point order (or from the shards of a merge)
//! without holding them.

use super::csv_line;
use crate::error::{Error, Result};
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Points taken at a time by the workers (see `Sweep::compute`).
pub(super) const CHUNK: usize = 1024;

/// Where each point's row lies in `results.csv` (start and length), for
/// the points that have one.
pub(super) struct RowIndex {
    start: Vec<u64>,
    len: Vec<u32>,
}

impl RowIndex {
    pub(super) fn new(total: usize) -> RowIndex {
        RowIndex {
            start: vec![0; total],
            len: vec![0; total],
        }
    }
    pub(super) fn len(&self) -> usize {
        self.start.len()
    }
    pub(super) fn has(&self, i: usize) -> bool {
        self.len[i] > 0
    }
    pub(super) fn set(&mut self, i: usize, start: u64, len: usize) {
        self.start[i] = start;
        // A row is bounded by MAX_LINE_BYTES times its cells: far below 4 GB.
        self.len[i] = len.min(u32::MAX as usize) as u32;
    }

    /// Writes `path` again (through a temporary file) with the header and
    /// the rows in point order; returns how many rows it holds. The rows
    /// are copied byte for byte from where they were written: they finish
    /// close to point order, so most copies come from the read buffer.
    pub(super) fn rewrite_in_order(&self, path: &Path, header: &[String]) -> Result<usize> {
        use std::io::{BufReader, BufWriter, Read};
        let io = |e: std::io::Error| Error::io(path, e);
        let mut src = BufReader::with_capacity(1 << 20, std::fs::File::open(path).map_err(io)?);
        let mut out = BufWriter::with_capacity(1 << 16, crate::folder::AtomicFile::create(path)?);
        out.write_all(csv_line(header).as_bytes()).map_err(io)?;
        let (mut pos, mut n) = (0u64, 0usize);
        let mut line = Vec::new();
        for i in (0..self.len()).filter(|&i| self.has(i)) {
            let (start, len) = (self.start[i], self.len[i] as usize);
            if start != pos {
                src.seek_relative(start as i64 - pos as i64).map_err(io)?;
            }
            line.resize(len, 0);
            src.read_exact(&mut line).map_err(io)?;
            pos = start + len as u64;
            if line.last() != Some(&b'\n') {
                line.push(b'\n');
            }
            out.write_all(&line).map_err(io)?;
            n += 1;
        }
        out.into_inner()
            .map_err(|e| Error::io(path, e.into_error()))?
            .commit()?;
        Ok(n)
    }
}

impl RowIndex {
    /// Writes `out` (through a temporary file) with the header and every
    /// point's row, point `i` copied from `files[i mod files.len()]`, the
    /// file of its shard.
    pub(super) fn merge_shards(
        &self,
        files: &[PathBuf],
        out: &Path,
        header: &[String],
    ) -> Result<usize> {
        use std::io::{BufReader, BufWriter, Read};
        let count = files.len().max(1);
        let mut src: Vec<Option<(BufReader<std::fs::File>, u64)>> =
            (0..count).map(|_| None).collect();
        let mut w = BufWriter::with_capacity(1 << 16, crate::folder::AtomicFile::create(out)?);
        w.write_all(csv_line(header).as_bytes())
            .map_err(|e| Error::io(out, e))?;
        let mut line = Vec::new();
        let mut n = 0;
        for i in (0..self.len()).filter(|&i| self.has(i)) {
            let k = i % count;
            let path = &files[k];
            let io = |e: std::io::Error| Error::io(path, e);
            if src[k].is_none() {
                let f = std::fs::File::open(path).map_err(io)?;
                src[k] = Some((BufReader::with_capacity(1 << 16, f), 0));
            }
            let Some((r, pos)) = src[k].as_mut() else {
                continue;
            };
            let (start, len) = (self.start[i], self.len[i] as usize);
            if start != *pos {
                r.seek_relative(start as i64 - *pos as i64).map_err(io)?;
            }
            line.resize(len, 0);
            r.read_exact(&mut line).map_err(io)?;
            *pos = start + len as u64;
            if line.last() != Some(&b'\n') {
                line.push(b'\n');
            }
            w.write_all(&line).map_err(|e| Error::io(out, e))?;
            n += 1;
        }
        w.into_inner()
            .map_err(|e| Error::io(out, e.into_error()))?
            .commit()?;
        Ok(n)
    }
}

/// Calls `f(row, start, length)` for every row of a CSV reader after its
/// header, with the bytes the row spans in the file. A row with another
/// number of cells than `width` (the torn last line of a killed run) is
/// passed over; so, with `skip_unreadable`, is one that is not text.
pub(super) fn each_row<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    path: &Path,
    width: usize,
    skip_unreadable: bool,
    mut f: impl FnMut(&csv::StringRecord, u64, usize) -> Result<()>,
) -> Result<()> {
    let mut rec = csv::StringRecord::new();
    loop {
        let start = rdr.position().byte();
        match rdr.read_record(&mut rec) {
            Ok(false) => return Ok(()),
            Ok(true) => {}
            Err(e) if skip_unreadable && !matches!(e.kind(), csv::ErrorKind::Io(_)) => continue,
            Err(e) => return Err(Error::Request(format!("{}: {e}", path.display()))),
        }
        let stop = rdr.position().byte();
        if rec.len() == width {
            f(&rec, start, (stop - start) as usize)?;
        }
    }
}

/// Cuts a half-written last line (a killed run's) off the end of `path`.
pub(super) fn drop_partial_line(path: &Path) -> Result<()> {
    use std::io::{Read, Seek, SeekFrom};
    let io = |e: std::io::Error| Error::io(path, e);
    let mut f = OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(io)?;
    let size = f.metadata().map_err(io)?.len();
    let mut end = size;
    let mut buf = vec![0u8; 1 << 16];
    while end > 0 {
        let from = end.saturating_sub(buf.len() as u64);
        let k = (end - from) as usize;
        f.seek(SeekFrom::Start(from)).map_err(io)?;
        f.read_exact(&mut buf[..k]).map_err(io)?;
        if let Some(p) = buf[..k].iter().rposition(|&b| b == b'\n') {
            let keep = from + p as u64 + 1;
            if keep < size {
                f.set_len(keep).map_err(io)?;
            }
            return Ok(());
        }
        end = from;
        if size - end > crate::table::MAX_LINE_BYTES as u64 {
            break;
        }
    }
    // No newline at all near the end: not a table samara wrote; start over.
    f.set_len(0).map_err(io)
}
