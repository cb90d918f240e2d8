//! Parallel, resumable sweeps over configuration key paths.
//!
//! A sweep is a full grid over one or more axes (each a key path and its
//! values). Every point is an independent case: the base configuration with
//! the point's values set. Points run in parallel; each finished row is
//! appended to `results.csv` in one write and flushed, so a killed sweep
//! leaves a readable file, and running the same sweep again computes only
//! the missing points. When all points are done the file is rewritten in
//! point order, so its content does not depend on the number of threads or
//! on interruptions (except the `wall_s` column, a measurement). Nothing is
//! held per point but where its row lies (`rows.rs`), so a sweep of
//! millions of points runs in flat memory.
//!
//! A sweep can be cut into `N` deterministic shards (point `i` belongs to
//! shard `i mod N`), each run into its own folder, on its own machine (a
//! Slurm job array); [`merge`] joins complete shard folders into the folder
//! the unsharded sweep would have written. [`Sweep::evaluate`] computes
//! points without any folder (the Python API and Dask workers).

use crate::config::Config;
use crate::error::{Error, Result};
use crate::folder::{FolderKind, FolderLock};
use crate::table::{cell, fmt_f64, BoundedLines, Table};
use rayon::prelude::*;
use serde::Serialize;
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

mod axis;
mod merge;
mod rows;

pub use axis::{Axis, Values};
pub use merge::{merge, MergeOutcome};
use rows::{drop_partial_line, each_row, RowIndex, CHUNK};

/// The configuration of one point: the base with the point's values set.
/// Whole numbers for integer keys are written as integers.
pub fn point_config(base: &Config, axes: &[Axis], values: &[toml::Value]) -> Result<Config> {
    // The flights of an ensemble differ in `wind.seed` alone, which no
    // other setting depends on: set it without the round trip through a
    // TOML table (tens of microseconds, a few per cent of a fast flight).
    if let ([a], [toml::Value::Integer(s)]) = (axes, values) {
        if a.key == "wind.seed" && *s >= 0 {
            let mut c = base.clone();
            c.wind.seed = *s as u64;
            return Ok(c);
        }
    }
    let sets: Vec<String> = axes
        .iter()
        .zip(values)
        .map(|(a, v)| {
            let text = match v {
                toml::Value::Float(f)
                    if f.fract() == 0.0 && crate::config::is_integer_key(&a.key) =>
                {
                    format!("{}", *f as i64)
                }
                toml::Value::String(s) => format!("\"{s}\""),
                other => other.to_string(),
            };
            format!("{}={text}", a.key)
        })
        .collect();
    base.with_overrides(&sets)
}

/// The values of point `index` of a grid over `axes` (first axis slowest).
pub fn point_of(axes: &[Axis], index: usize) -> Vec<toml::Value> {
    let mut rest = index;
    let mut out = vec![toml::Value::Boolean(false); axes.len()];
    for (k, a) in axes.iter().enumerate().rev() {
        let n = a.values.len().max(1);
        if let Some(v) = a.values.get(rest % n) {
            out[k] = v;
        }
        rest /= n;
    }
    out
}

/// Defaults a sweep lays over its preset, under the user's settings: a
/// point stops flying once its autorotation is steady.
pub const SWEEP_DEFAULTS: &[&str] = &["analysis.stop_when_steady=true"];

/// Most points one sweep may have (a million flights is about an hour on
/// two cores; more is almost always a typo in a `--grid`).
pub const MAX_POINTS: usize = 10_000_000;

/// What is computed at every point.
pub trait Evaluator: Sync {
    /// Short name, recorded in `sweep.json`.
    fn name(&self) -> String;
    /// Column names of the computed part of a row.
    fn columns(&self) -> Vec<String>;
    /// The computed cells for one point (its configuration, or why it has
    /// none). Never panics; an invalid point is a row saying so.
    fn evaluate(&self, cfg: Result<Config>) -> Vec<String>;
}

/// A sweep request.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Name (for the default output folder).
    pub name: String,
    /// The base configuration.
    pub base: Config,
    /// The axes; the first varies slowest.
    pub axes: Vec<Axis>,
    /// The command line that asked for it (recorded in `sweep.json`).
    pub command: String,
}

impl Sweep {
    /// A sweep over `axes` named by them (`dx-dy`: each key's last part,
    /// joined), as `samara sweep` and Python's `samara.sweep` name theirs.
    pub fn named_by_axes(base: Config, axes: Vec<Axis>, command: String) -> Sweep {
        let name = axes
            .iter()
            .map(|a| a.key.rsplit('.').next().unwrap_or(&a.key).to_string())
            .collect::<Vec<_>>()
            .join("-");
        Sweep {
            name,
            base,
            axes,
            command,
        }
    }
}

/// One of `count` deterministic slices of a sweep's points: point `i`
/// belongs to shard `i mod count` (round robin, so that slow corners of a
/// grid are shared out).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Shard {
    /// Which slice, `0..count`.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// `K/N` with `0 <= K < N` (as `--shard` takes it; `$SLURM_ARRAY_TASK_ID/N`).
    pub fn parse(spec: &str) -> Result<Shard> {
        let bad =
            |why: &str| Error::Request(format!("--shard {spec}: {why} (expected K/N, 0 <= K < N)"));
        let (k, n) = spec.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let index: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if count == 0 || count > MAX_POINTS {
            return Err(bad("N must be in 1..=10000000"));
        }
        if index >= count {
            return Err(bad("K must be less than N (shards are numbered from 0)"));
        }
        Ok(Shard { index, count })
    }

    /// How many of `total` points are in this shard.
    pub fn len(&self, total: usize) -> usize {
        (total + self.count - 1 - self.index) / self.count
    }

    /// Whether point `i` is in this shard.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

/// How to run a sweep.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Threads (default: all cores).
    pub jobs: Option<usize>,
    /// Ignore existing results.
    pub fresh: bool,
    /// Run only this slice of the points.
    pub shard: Option<Shard>,
    /// Set to stop: points not yet started are skipped and the sweep ends
    /// with [`Error::Cancelled`] (what finished is kept and resumes).
    pub cancel: Option<Arc<AtomicBool>>,
    /// What the command asked for beyond the grid (recorded in
    /// `sweep.json` as `request`, for a later [`merge`] to finish with).
    pub request: Option<serde_json::Value>,
}

/// What a finished sweep did.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    /// All rows, in point order.
    pub table: Table,
    /// Points computed now (the rest came from an earlier, interrupted run).
    pub computed: usize,
    /// Wall time [s].
    pub wall_s: f64,
    /// The folder.
    pub dir: PathBuf,
}

/// `sweep.json`.
#[derive(Debug, Serialize)]
struct SweepRecord<'a> {
    command: &'a str,
    name: &'a str,
    evaluator: String,
    /// Of this folder's content (the sweep and, when sharded, the shard).
    fingerprint: String,
    /// Of the whole sweep, the same for all its shards.
    sweep_fingerprint: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    shard: Option<Shard>,
    points: usize,
    axes: &'a [Axis],
    columns: Vec<String>,
    base_config: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    request: Option<&'a serde_json::Value>,
}

/// FNV-1a, stable across Rust versions (unlike `DefaultHasher`).
fn fnv1a(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl Sweep {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// The number of points, refused above [`MAX_POINTS`] before anything
    /// is allocated (the product of the axes, counted without overflow).
    pub fn checked_len(&self) -> Result<usize> {
        let mut n: u128 = 1;
        for a in &self.axes {
            n = n.saturating_mul(a.values.len() as u128);
        }
        if n > MAX_POINTS as u128 {
            let sizes: Vec<String> = self
                .axes
                .iter()
                .map(|a| format!("{} ({})", a.key, a.values.len()))
                .collect();
            return Err(Error::Request(format!(
                "the grid {} has {n} points, more than the {MAX_POINTS} a sweep may have; \
                 use coarser axes or split the sweep",
                sizes.join(" × ")
            )));
        }
        Ok(n as usize)
    }

    /// Whether the sweep has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of point `index` (first axis slowest).
    pub fn point(&self, index: usize) -> Vec<toml::Value> {
        point_of(&self.axes, index)
    }

    /// Checks that every key exists with the right type (a configuration
    /// error, exit 2), separately from values that make a point invalid
    /// (a row).
    pub fn check_keys(&self) -> Result<()> {
        if self.axes.is_empty() {
            return Err(Error::Request(
                "a sweep needs at least one --grid or --list axis".into(),
            ));
        }
        let keys: Vec<&str> = self.axes.iter().map(|a| a.key.as_str()).collect();
        crate::config::check_distinct("--grid/--list", &keys, "axis of the sweep")?;
        for a in &self.axes {
            for v in a.values.representatives() {
                point_config(&self.base, std::slice::from_ref(a), &[v]).map_err(|e| match e {
                    Error::Config(m) => Error::Request(format!("axis {}: {m}", a.key)),
                    other => other,
                })?;
            }
        }
        Ok(())
    }

    /// The columns of `results.csv`: `index`, the axes, the evaluator's, `wall_s`.
    pub fn header(&self, ev: &dyn Evaluator) -> Vec<String> {
        let mut h = vec!["index".to_string()];
        h.extend(self.axes.iter().map(|a| a.key.clone()));
        h.extend(ev.columns());
        h.push("wall_s".into());
        h
    }

    fn fingerprint(&self, ev: &dyn Evaluator) -> String {
        let axes = serde_json::to_string(&self.axes).expect("axes serialise");
        fnv1a(&format!(
            "{}\n{}\n{}\n{}",
            self.base.to_toml_string(),
            axes,
            ev.name(),
            self.header(ev).join(",")
        ))
    }

    /// Computes the points `indices` in parallel, without any folder:
    /// the rows `results.csv` would hold for them, in the order given.
    pub fn evaluate(
        &self,
        ev: &dyn Evaluator,
        indices: &[usize],
        opts: &SweepOptions,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Vec<Vec<String>>> {
        self.check_keys()?;
        let total = self.checked_len()?;
        if let Some(&i) = indices.iter().find(|&&i| i >= total) {
            return Err(Error::Request(format!(
                "point {i} does not exist: the sweep has {total} points"
            )));
        }
        let finished = AtomicUsize::new(0);
        let n = indices.len();
        let slots: Mutex<Vec<Option<Vec<String>>>> = Mutex::new(vec![None; n]);
        self.compute(ev, indices, opts, &|k, _, row| {
            slots
                .lock()
                .map_err(|_| Error::Request("a worker panicked".into()))?[k] = Some(row);
            progress(finished.fetch_add(1, Ordering::Relaxed) + 1, n);
            Ok(())
        })?;
        let rows: Vec<Vec<String>> = slots
            .into_inner()
            .map_err(|_| Error::Request("a worker panicked".into()))?
            .into_iter()
            .flatten()
            .collect();
        if rows.len() < n {
            return Err(Error::Cancelled(format!(
                "stopped after {} of {n} points",
                rows.len()
            )));
        }
        Ok(rows)
    }

    /// Computes every point of `indices`, calling `sink(position in
    /// indices, point, row)` with each finished row, and returns how many
    /// were skipped after a cancel. The points are taken in chunks of
    /// [`CHUNK`], in order, so rows finish close to point order and
    /// nothing is kept per point.
    fn compute(
        &self,
        ev: &dyn Evaluator,
        indices: &[usize],
        opts: &SweepOptions,
        sink: &(dyn Fn(usize, usize, Vec<String>) -> Result<()> + Sync),
    ) -> Result<usize> {
        let failure: Mutex<Option<Error>> = Mutex::new(None);
        let skipped = AtomicUsize::new(0);
        let stop = || {
            opts.cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
                || failure.lock().map_or(true, |f| f.is_some())
        };
        let work = || {
            for (c, chunk) in indices.chunks(CHUNK).enumerate() {
                chunk.par_iter().enumerate().for_each(|(k, &i)| {
                    if stop() {
                        skipped.fetch_add(1, Ordering::Relaxed);
                        return;
                    }
                    let t0 = Instant::now();
                    let values = self.point(i);
                    let mut row = vec![i.to_string()];
                    row.extend(values.iter().map(cell));
                    row.extend(ev.evaluate(point_config(&self.base, &self.axes, &values)));
                    row.push(fmt_f64(t0.elapsed().as_secs_f64()));
                    if let Err(e) = sink(c * CHUNK + k, i, row) {
                        if let Ok(mut f) = failure.lock() {
                            f.get_or_insert(e);
                        }
                    }
                });
            }
        };
        match opts.jobs {
            // More threads than points would only idle.
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n.clamp(1, indices.len().max(1)))
                .build()
                .map_err(|e| Error::Request(format!("--jobs {n}: {e}")))?
                .install(work),
            None => work(),
        }
        if let Some(e) = failure.into_inner().ok().flatten() {
            return Err(e);
        }
        Ok(skipped.into_inner())
    }

    /// Runs the sweep into `dir`, resuming what is there unless
    /// `opts.fresh`, and reads its `results.csv` back (for sweeps whose
    /// table fits in memory; [`Sweep::run_to_file`] keeps nothing per point).
    pub fn run(
        &self,
        ev: &dyn Evaluator,
        dir: &Path,
        opts: &SweepOptions,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<SweepOutcome> {
        let f = self.run_to_file(ev, dir, opts, progress)?;
        Ok(SweepOutcome {
            table: Table::read(&f.results)?,
            computed: f.computed,
            wall_s: f.wall_s,
            dir: f.dir,
        })
    }

    /// Runs the sweep into `dir`, resuming what is there unless
    /// `opts.fresh`. `progress(done, total)` is called as points finish.
    /// Memory does not grow with the points beyond about 20 bytes each: rows go
    /// to the file as they finish, and the file is put in point order at
    /// the end by copying each row from where it was written.
    pub fn run_to_file(
        &self,
        ev: &dyn Evaluator,
        dir: &Path,
        opts: &SweepOptions,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<SweepFile> {
        let clock = Instant::now();
        self.check_keys()?;
        let total = self.checked_len()?;
        if dir.exists() && !dir.is_dir() {
            FolderKind::Sweep.check_target(dir)?;
        }
        // Taken before the folder is looked at, and handed to the caller in
        // the outcome: held while its summaries are written; the system
        // drops it if the process dies.
        let lock = Arc::new(FolderLock::take(dir)?);
        FolderKind::Sweep.check_target(dir)?;
        FolderKind::Sweep.mark(dir)?;
        let header = self.header(ev);
        let sweep_fingerprint = self.fingerprint(ev);
        let fingerprint = match opts.shard {
            Some(sh) => fnv1a(&format!(
                "{sweep_fingerprint}\nshard {}/{}",
                sh.index, sh.count
            )),
            None => sweep_fingerprint.clone(),
        };
        let owns = |i: usize| opts.shard.is_none_or(|sh| sh.owns(i));
        let results = dir.join("results.csv");
        let record_path = dir.join("sweep.json");

        // Where each row an earlier run of the same sweep left starts.
        let mut rows = RowIndex::new(total);
        let mut resumable = false;
        if !opts.fresh && results.exists() {
            let record = std::fs::read_to_string(&record_path).map_err(|e| {
                Error::Request(format!(
                    "{}: results.csv is there but its sweep.json cannot be read ({e}), so the \
                     results cannot be checked; rerun with --fresh to start over",
                    dir.display()
                ))
            })?;
            let old_fp = serde_json::from_str::<serde_json::Value>(&record)
                .map_err(|e| {
                    Error::Request(format!(
                        "{}: sweep.json is corrupt ({e}); rerun with --fresh to start over",
                        dir.display()
                    ))
                })?
                .get("fingerprint")
                .and_then(|v| v.as_str().map(str::to_string));
            if old_fp.as_deref() != Some(fingerprint.as_str()) {
                return Err(Error::Request(format!(
                    "{} holds results of a different sweep (configuration, axes or columns differ); \
                     rerun with --fresh to overwrite it, or choose another --out",
                    dir.display()
                )));
            }
            // A killed run may have left half a line: appending after it
            // would join two rows.
            drop_partial_line(&results)?;
            resumable = self.scan(&results, &header, &owns, &mut rows, dir)?;
        }
        if !resumable {
            // Nothing of an earlier sweep may stand beside this one's record:
            // its summaries, figures and report go before the new record is
            // written, so a failed or killed fresh start shows no old result.
            clear_results(dir)?;
        }
        let record = SweepRecord {
            command: &self.command,
            name: &self.name,
            evaluator: ev.name(),
            fingerprint,
            sweep_fingerprint,
            shard: opts.shard,
            points: total,
            axes: &self.axes,
            columns: header.clone(),
            base_config: self.base.to_toml_string(),
            request: opts.request.as_ref(),
        };
        crate::folder::write_file(
            &record_path,
            serde_json::to_string_pretty(&record).expect("record serialises") + "\n",
        )?;
        if !resumable {
            Table {
                header: header.clone(),
                rows: Vec::new(),
            }
            .write(&results)?;
        }
        let file = OpenOptions::new()
            .append(true)
            .open(&results)
            .map_err(|e| Error::io(&results, e))?;
        let end = file.metadata().map_err(|e| Error::io(&results, e))?.len();
        let missing: Vec<usize> = (0..total).filter(|&i| owns(i) && !rows.has(i)).collect();
        let owned = match opts.shard {
            Some(sh) => sh.len(total),
            None => total,
        };
        let finished = AtomicUsize::new(owned - missing.len());
        progress(finished.load(Ordering::Relaxed), owned);
        let log = Mutex::new((file, end, rows));
        let skipped = self.compute(ev, &missing, opts, &|_, i, row| {
            let line = csv_line(&row);
            let mut g = log
                .lock()
                .map_err(|_| Error::Request("results.csv writer poisoned".into()))?;
            let (f, end, rows) = &mut *g;
            f.write_all(line.as_bytes())
                .and_then(|_| f.flush())
                .map_err(|e| Error::io(&results, e))?;
            rows.set(i, *end, line.len());
            *end += line.len() as u64;
            drop(g);
            let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
            progress(n, owned);
            Ok(())
        })?;
        let (file, _, rows) = log
            .into_inner()
            .map_err(|_| Error::Request("results.csv writer poisoned".into()))?;
        drop(file);
        let written = rows.rewrite_in_order(&results, &header)?;
        if skipped > 0 {
            return Err(Error::Cancelled(format!(
                "stopped after {written} of {owned} points; {} holds them, and running the same \
                 sweep into it again computes only the rest",
                dir.display()
            )));
        }
        Ok(SweepFile {
            rows: written,
            computed: missing.len(),
            wall_s: clock.elapsed().as_secs_f64(),
            dir: dir.to_path_buf(),
            results,
            lock,
        })
    }

    /// Finds the rows of an earlier run in `results.csv`, checking each
    /// one's axis values; false when the file has other columns (it is
    /// then started again).
    fn scan(
        &self,
        path: &Path,
        header: &[String],
        owns: &dyn Fn(usize) -> bool,
        rows: &mut RowIndex,
        dir: &Path,
    ) -> Result<bool> {
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(BoundedLines::open(path)?);
        let old: Vec<String> = match rdr.headers() {
            Ok(h) => h.iter().map(str::to_string).collect(),
            Err(_) => return Ok(false),
        };
        if old != header {
            return Ok(false);
        }
        let total = rows.len();
        let naxes = self.axes.len();
        // A row that is not text is not one samara wrote: the rewrite drops it.
        each_row(&mut rdr, path, header.len(), true, |rec, start, len| {
            let Some(i) = rec[0]
                .parse::<usize>()
                .ok()
                .filter(|&i| i < total && owns(i))
            else {
                return Ok(());
            };
            let expected: Vec<String> = self.point(i).iter().map(cell).collect();
            let got: Vec<&str> = rec.iter().skip(1).take(naxes).collect();
            if got != expected {
                return Err(Error::Request(format!(
                    "{}: results.csv row of point {i} has axis values {got:?}, but point {i} \
                     is {expected:?}: the file was edited or mixed with another sweep; rerun \
                     with --fresh to start over",
                    dir.display(),
                )));
            }
            rows.set(i, start, len);
            Ok(())
        })?;
        Ok(true)
    }
}

/// A sweep run into its folder, its rows left in `results.csv`.
#[derive(Debug, Clone)]
pub struct SweepFile {
    /// Rows in `results.csv`.
    pub rows: usize,
    /// Points computed now (the rest came from an earlier, interrupted run).
    pub computed: usize,
    /// Wall time [s].
    pub wall_s: f64,
    /// The folder.
    pub dir: PathBuf,
    /// Its `results.csv`, in point order.
    pub results: PathBuf,
    /// The folder's lock: the folder stays this command's while the caller
    /// writes its summaries beside `results.csv` (drop the outcome, or
    /// this, before running into the same folder again).
    pub lock: Arc<FolderLock>,
}

/// Removes the files a sweep folder's earlier contents left at its top
/// (results, summaries, figures, report), keeping its marker and lock;
/// sub-folders (a study's parts) are sweeps of their own and left to them.
fn clear_results(dir: &Path) -> Result<()> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for e in rd.flatten() {
        let name = e.file_name();
        if name == ".lock" || name == crate::folder::MARKER {
            continue;
        }
        if e.file_type().is_ok_and(|t| t.is_file() || t.is_symlink()) {
            std::fs::remove_file(e.path()).map_err(|err| Error::io(e.path(), err))?;
        }
    }
    Ok(())
}

pub(crate) fn csv_line(row: &[String]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(row);
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

#[cfg(test)]
mod tests;
