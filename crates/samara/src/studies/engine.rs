//! Parallel, resumable sweeps over configuration key paths.
//!
//! A sweep is a full grid over one or more axes (each a key path and its
//! values). Every point is an independent case: the base configuration with
//! the point's values set. Points run in parallel; each finished row is
//! appended to `results.csv` in one write and flushed, so a killed sweep
//! leaves a readable file, and running the same sweep again computes only
//! the missing points. When all points are done the file is rewritten in
//! point order, so its content does not depend on the number of threads or
//! on interruptions (except the `wall_s` column, a measurement).

use crate::config::{parse_value, Config};
use crate::error::{Error, Result};
use crate::folder::{FolderKind, FolderLock};
use crate::table::{cell, fmt_f64, Table};
use rayon::prelude::*;
use serde::Serialize;
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// One axis of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Configuration key path, e.g. `geometry.rod.dx`.
    pub key: String,
    /// Values, as TOML values (numbers, or strings such as method names).
    #[serde(serialize_with = "ser_values")]
    pub values: Vec<toml::Value>,
}

fn ser_values<S: serde::Serializer>(
    v: &[toml::Value],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for x in v {
        match x {
            toml::Value::Float(f) => seq.serialize_element(f)?,
            toml::Value::Integer(i) => seq.serialize_element(i)?,
            other => seq.serialize_element(&cell(other))?,
        }
    }
    seq.end()
}

impl Axis {
    /// `KEY=START:STOP:COUNT`: `COUNT` equally spaced values, ends included.
    pub fn grid(spec: &str) -> Result<Axis> {
        let bad = |why: &str| {
            Error::Request(format!(
                "--grid {spec}: {why} (expected KEY=START:STOP:COUNT)"
            ))
        };
        let (key, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(bad("need three fields after `=`"));
        }
        let start: f64 = parts[0].parse().map_err(|_| bad("START is not a number"))?;
        let stop: f64 = parts[1].parse().map_err(|_| bad("STOP is not a number"))?;
        let count: usize = parts[2]
            .parse()
            .map_err(|_| bad("COUNT is not a whole number"))?;
        if !start.is_finite() || !stop.is_finite() {
            return Err(bad("START and STOP must be finite"));
        }
        if count == 0 || count > 1_000_000 {
            return Err(bad("COUNT must be in 1..=1000000"));
        }
        if count == 1 && start != stop {
            return Err(bad("COUNT = 1 needs START = STOP"));
        }
        let values = (0..count)
            .map(|i| {
                let v = if count == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (count - 1) as f64
                };
                // Integer keys (strip counts) get integers.
                toml::Value::Float(clean(v))
            })
            .collect();
        Ok(Axis {
            key: key.to_string(),
            values,
        })
    }

    /// `KEY=v1,v2,...`: the listed values (numbers or words).
    pub fn list(spec: &str) -> Result<Axis> {
        let bad =
            |why: &str| Error::Request(format!("--list {spec}: {why} (expected KEY=v1,v2,...)"));
        let (key, vals) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        let values: Vec<toml::Value> = vals
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(parse_value)
            .collect();
        if values.is_empty() {
            return Err(bad("no values"));
        }
        Ok(Axis {
            key: key.to_string(),
            values,
        })
    }

    /// An axis of numbers.
    pub fn numbers(key: &str, values: impl IntoIterator<Item = f64>) -> Axis {
        Axis {
            key: key.to_string(),
            values: values
                .into_iter()
                .map(|v| toml::Value::Float(clean(v)))
                .collect(),
        }
    }

    /// An axis of words (e.g. integration methods).
    pub fn words(key: &str, values: &[&str]) -> Axis {
        Axis {
            key: key.to_string(),
            values: values
                .iter()
                .map(|v| toml::Value::String((*v).to_string()))
                .collect(),
        }
    }
}

/// Rounds away the last-digit noise of `start + step i` (so 0.015·7 prints
/// as 0.105) without moving a value by more than 1e-12 relative.
fn clean(v: f64) -> f64 {
    let r = (v * 1e12).round() / 1e12;
    if (r - v).abs() <= 1e-12 * v.abs().max(1e-300) {
        r
    } else {
        v
    }
}

/// The configuration of one point: the base with the point's values set.
/// Whole numbers for integer keys are written as integers.
pub fn point_config(base: &Config, axes: &[Axis], values: &[&toml::Value]) -> Result<Config> {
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

/// How to run a sweep.
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Threads (default: all cores).
    pub jobs: Option<usize>,
    /// Ignore existing results.
    pub fresh: bool,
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
    fingerprint: String,
    points: usize,
    axes: &'a [Axis],
    columns: Vec<String>,
    base_config: String,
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
    pub fn point(&self, index: usize) -> Vec<&toml::Value> {
        let mut rest = index;
        let mut out = vec![&self.axes[0].values[0]; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len();
            out[k] = &a.values[rest % n];
            rest /= n;
        }
        out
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
        for a in &self.axes {
            for v in &a.values {
                point_config(&self.base, std::slice::from_ref(a), &[v]).map_err(|e| match e {
                    Error::Config(m) => Error::Request(format!("axis {}: {m}", a.key)),
                    other => other,
                })?;
            }
        }
        Ok(())
    }

    fn header(&self, ev: &dyn Evaluator) -> Vec<String> {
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

    /// Runs the sweep into `dir`, resuming what is there unless
    /// `opts.fresh`. `progress(done, total)` is called as points finish.
    pub fn run(
        &self,
        ev: &dyn Evaluator,
        dir: &Path,
        opts: &SweepOptions,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<SweepOutcome> {
        let clock = Instant::now();
        self.check_keys()?;
        let total = self.checked_len()?;
        if FolderKind::of(dir) == FolderKind::Run {
            return Err(Error::Request(format!(
                "{}: is a run folder; a sweep writes only into a new, an empty or a sweep folder \
                 (choose another --out)",
                dir.display()
            )));
        }
        // Held until this returns; the system drops it if the process dies.
        let _lock = FolderLock::take(dir)?;
        let header = self.header(ev);
        let fingerprint = self.fingerprint(ev);
        let results = dir.join("results.csv");
        let record_path = dir.join("sweep.json");

        // What an earlier run of the same sweep left.
        let mut done: Vec<Option<Vec<String>>> = vec![None; total];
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
            let old = Table::read(&results)?;
            if old.header == header {
                let naxes = self.axes.len();
                for r in old.rows {
                    let Some(i) = r[0].parse::<usize>().ok().filter(|&i| i < total) else {
                        continue;
                    };
                    let expected: Vec<String> = self.point(i).iter().map(|v| cell(v)).collect();
                    if r.get(1..=naxes) != Some(&expected[..]) {
                        return Err(Error::Request(format!(
                            "{}: results.csv row of point {i} has axis values {:?}, but point {i} \
                             is {:?}: the file was edited or mixed with another sweep; rerun \
                             with --fresh to start over",
                            dir.display(),
                            r.get(1..=naxes).unwrap_or(&[]),
                            expected
                        )));
                    }
                    done[i] = Some(r);
                }
            }
        }
        let record = SweepRecord {
            command: &self.command,
            name: &self.name,
            evaluator: ev.name(),
            fingerprint,
            points: total,
            axes: &self.axes,
            columns: header.clone(),
            base_config: self.base.to_toml_string(),
        };
        std::fs::write(
            &record_path,
            serde_json::to_string_pretty(&record).expect("record serialises") + "\n",
        )
        .map_err(|e| Error::io(&record_path, e))?;

        // Rewrite what is kept (dropping a truncated line), then append.
        let kept = Table {
            header: header.clone(),
            rows: done.iter().flatten().cloned().collect(),
        };
        kept.write(&results)?;
        let file = OpenOptions::new()
            .append(true)
            .open(&results)
            .map_err(|e| Error::io(&results, e))?;
        let sink = Mutex::new(file);
        let missing: Vec<usize> = (0..total).filter(|&i| done[i].is_none()).collect();
        let finished = std::sync::atomic::AtomicUsize::new(total - missing.len());
        progress(finished.load(std::sync::atomic::Ordering::Relaxed), total);
        let write_err: Mutex<Option<Error>> = Mutex::new(None);
        let work = || {
            missing
                .par_iter()
                .map(|&i| {
                    let t0 = Instant::now();
                    let values = self.point(i);
                    let mut row = vec![i.to_string()];
                    row.extend(values.iter().map(|v| cell(v)));
                    row.extend(ev.evaluate(point_config(&self.base, &self.axes, &values)));
                    row.push(fmt_f64(t0.elapsed().as_secs_f64()));
                    let line = csv_line(&row);
                    if let Ok(mut f) = sink.lock() {
                        if let Err(e) = f.write_all(line.as_bytes()).and_then(|_| f.flush()) {
                            if let Ok(mut w) = write_err.lock() {
                                w.get_or_insert(Error::io(&results, e));
                            }
                        }
                    }
                    let n = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    progress(n, total);
                    (i, row)
                })
                .collect::<Vec<_>>()
        };
        let new_rows = match opts.jobs {
            // More threads than points would only idle.
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n.clamp(1, missing.len().max(1)))
                .build()
                .map_err(|e| Error::Request(format!("--jobs {n}: {e}")))?
                .install(work),
            None => work(),
        };
        if let Some(e) = write_err.into_inner().ok().flatten() {
            return Err(e);
        }
        let computed = new_rows.len();
        for (i, row) in new_rows {
            done[i] = Some(row);
        }
        let table = Table {
            header,
            rows: done.into_iter().flatten().collect(),
        };
        drop(sink);
        table.write(&results)?;
        Ok(SweepOutcome {
            table,
            computed,
            wall_s: clock.elapsed().as_secs_f64(),
            dir: dir.to_path_buf(),
        })
    }
}

fn csv_line(row: &[String]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(row);
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_and_list_parse() {
        let a = Axis::grid("geometry.rod.dx=0:0.3:21").unwrap();
        assert_eq!(a.values.len(), 21);
        assert_eq!(a.values[7], toml::Value::Float(0.105));
        assert_eq!(a.values[20], toml::Value::Float(0.3));
        let l = Axis::list("integrator.method=ab4, rk4").unwrap();
        assert_eq!(l.values[1], toml::Value::String("rk4".into()));
        for bad in ["x", "x=1:2", "x=a:2:3", "x=0:1:0", "=0:1:3", "x=0:1:2.5"] {
            let e = Axis::grid(bad).unwrap_err().to_string();
            assert!(e.starts_with("--grid"), "{e}");
        }
    }

    #[test]
    fn points_enumerate_first_axis_slowest() {
        let s = Sweep {
            name: "t".into(),
            base: Config::default(),
            axes: vec![
                Axis::numbers("a.b", [1.0, 2.0]),
                Axis::numbers("c.d", [10.0, 20.0, 30.0]),
            ],
            command: String::new(),
        };
        assert_eq!(s.len(), 6);
        let p = s.point(4);
        assert_eq!((p[0].as_float(), p[1].as_float()), (Some(2.0), Some(20.0)));
    }
}
