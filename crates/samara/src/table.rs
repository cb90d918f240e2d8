//! Tables of results: a header and rows of text cells, as every sweep,
//! branch and frontier writes them to CSV, and the number format of their
//! cells (shortest round-trip decimals, empty for a missing value).
//!
//! Foundation: used by every layer; uses only [`crate::error`].

use crate::error::{Error, Result};
use std::path::Path;

/// A value as it appears in a CSV cell.
pub fn cell(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        // Whole numbers (strip counts, densities) without a trailing `.0`.
        toml::Value::Float(f) if f.fract() == 0.0 && f.abs() < 1e15 => format!("{}", *f as i64),
        toml::Value::Float(f) => fmt_f64(*f),
        other => other.to_string(),
    }
}

/// Shortest round-trip form of a finite number; empty for non-finite.
pub fn fmt_f64(x: f64) -> String {
    if x.is_finite() {
        ryu::Buffer::new().format_finite(x).to_string()
    } else {
        String::new()
    }
}

/// [`fmt_f64`] of a value that may be missing.
pub fn fmt_opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, fmt_f64)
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

    /// Reads a CSV file with a header.
    pub fn read(path: &Path) -> Result<Table> {
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(path)
            .map_err(|e| Error::Request(format!("{}: {e}", path.display())))?;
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
                // A truncated last line of a killed sweep: skip it.
                _ => continue,
            }
        }
        Ok(Table { header, rows })
    }

    /// Writes the table as CSV.
    pub fn write(&self, path: &Path) -> Result<()> {
        let tmp = path.with_extension("csv.tmp");
        {
            let mut w = csv::Writer::from_path(&tmp)
                .map_err(|e| Error::Request(format!("{}: {e}", tmp.display())))?;
            let io = |e: csv::Error| Error::Request(format!("{}: {e}", tmp.display()));
            w.write_record(&self.header).map_err(io)?;
            for r in &self.rows {
                w.write_record(r).map_err(io)?;
            }
            w.flush().map_err(|e| Error::io(&tmp, e))?;
        }
        std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
    }
}
