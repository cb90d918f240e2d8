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

use crate::analysis::Outcome;
use crate::config::{parse_value, Config};
use crate::error::{Error, Result};
use crate::seed::Seed;
use crate::sim::{simulate, NoObserver};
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

fn fmt_opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, fmt_f64)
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
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let header = self.header(ev);
        let fingerprint = self.fingerprint(ev);
        let results = dir.join("results.csv");
        let record_path = dir.join("sweep.json");
        let total = self.len();

        // What an earlier run of the same sweep left.
        let mut done: Vec<Option<Vec<String>>> = vec![None; total];
        if !opts.fresh && results.exists() {
            let old_fp = std::fs::read_to_string(&record_path)
                .ok()
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                .and_then(|v| v["fingerprint"].as_str().map(str::to_string));
            if old_fp.as_deref() != Some(fingerprint.as_str()) {
                return Err(Error::Request(format!(
                    "{} holds results of a different sweep (configuration, axes or columns differ); \
                     rerun with --fresh to overwrite it, or choose another --out",
                    dir.display()
                )));
            }
            let old = Table::read(&results)?;
            if old.header == header {
                for r in old.rows {
                    if let Some(i) = r[0].parse::<usize>().ok().filter(|&i| i < total) {
                        done[i] = Some(r);
                    }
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
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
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

/// The standard evaluator: simulate the point and report the flight, the
/// mass properties and the outcome; with `steady`, also the equilibrium
/// found from the point's end state and its stability.
#[derive(Debug, Clone, Copy, Default)]
pub struct Simulate {
    /// Add the steady-solver columns ([`STEADY_COLUMNS`]).
    pub steady: bool,
}

/// Columns added by `--steady`.
pub const STEADY_COLUMNS: &[&str] = &[
    "eq_status",
    "eq_w_d",
    "eq_omega",
    "eq_lambda",
    "eq_beta_deg",
    "eq_theta_deg",
    "eq_residual",
    "eq_stable",
    "eq_lead_re",
    "eq_lead_im",
];

/// The steady-solver cells of a point: Newton from the end state of its
/// simulation, then from the default guess.
pub fn steady_cells(seed: &Seed, end: Option<&crate::dynamics::State>) -> Vec<String> {
    use crate::steady;
    let opts = steady::Newton::default();
    let first = end.map(|s| steady::solve(seed, &steady::x_of_state(s), &opts));
    let eq = match first {
        Some(Ok(eq)) => Ok(eq),
        _ => steady::solve(seed, &steady::default_guess(), &opts),
    };
    match eq {
        Ok(eq) => {
            let q = eq.quantities(seed);
            let st = steady::stability(seed, &eq);
            let lead = st
                .eigenvalues
                .first()
                .copied()
                .unwrap_or([f64::NAN, f64::NAN]);
            vec![
                "converged".into(),
                fmt_f64(q.w_d),
                fmt_f64(q.omega),
                fmt_f64(q.lambda),
                fmt_f64(q.beta_deg),
                fmt_f64(q.theta_deg),
                fmt_f64(eq.residual),
                st.stable.to_string(),
                fmt_f64(lead[0]),
                fmt_f64(lead[1]),
            ]
        }
        Err(e) => {
            let mut v = vec![format!("not found: {e}")];
            v.extend((1..STEADY_COLUMNS.len()).map(|_| String::new()));
            v
        }
    }
}

/// Columns of [`Simulate`].
pub const SIM_COLUMNS: &[&str] = &[
    "outcome",
    "regime",
    "reason",
    "w_d",
    "omega",
    "lambda",
    "beta_deg",
    "theta_deg",
    "r_gyration",
    "revolutions",
    "t_final",
    "cf_x",
    "cf_y",
    "cf_z",
    "cm_x",
    "cm_y",
    "cm_z",
    "cg_x",
    "cg_y",
    "ixx_c",
    "iyy_c",
    "izz_c",
    "ixy_c",
    "ixz_c",
    "iyz_c",
    "ixx_b",
    "iyy_b",
    "izz_b",
    "ixy_b",
    "ixz_b",
    "iyz_b",
    "I_px",
    "I_py",
    "I_pz",
    "gamma_deg",
    "norberg",
    "m_total",
    "m_rod",
];

impl Simulate {
    /// The cells of one point, given its seed and configuration.
    pub fn row(&self, cfg: &Config, seed: &Seed) -> Vec<String> {
        let mut out = Vec::with_capacity(SIM_COLUMNS.len() + STEADY_COLUMNS.len());
        let mut end_state = None;
        match simulate(seed, cfg, &mut NoObserver) {
            Err(e) => {
                out.push("invalid".into());
                out.push(String::new());
                out.push(e.to_string());
                out.extend((0..14).map(|_| String::new()));
            }
            Ok(r) => {
                end_state = Some(r.final_state);
                let s = &r.summary;
                out.push(s.outcome.as_str().into());
                out.push(s.regime.map_or("", |g| g.as_str()).into());
                out.push(s.reason.clone().unwrap_or_default());
                match (&s.steady, s.outcome == Outcome::Autorotating) {
                    (Some(st), true) => {
                        for v in [st.w_d, st.omega, st.lambda, st.beta_deg, st.theta_deg] {
                            out.push(fmt_f64(v));
                        }
                        out.push(fmt_opt(st.r_gyration));
                        out.push(fmt_f64(s.revolutions));
                        out.push(fmt_f64(s.t_final));
                        out.extend(st.cf.iter().map(|&v| fmt_opt(v)));
                        out.extend(st.cm.iter().map(|&v| fmt_opt(v)));
                    }
                    _ => {
                        out.extend((0..6).map(|_| String::new()));
                        out.push(fmt_f64(s.revolutions));
                        out.push(fmt_f64(s.t_final));
                        out.extend((0..6).map(|_| String::new()));
                    }
                }
            }
        }
        let m = &seed.mass;
        out.push(fmt_f64(m.cg_c.x));
        out.push(fmt_f64(m.cg_c.y));
        for t in [&m.inertia_c, &m.inertia_b] {
            for (i, j) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
                out.push(fmt_f64(t[(i, j)]));
            }
        }
        out.push(fmt_f64(m.principal.i_px));
        out.push(fmt_f64(m.principal.i_py));
        out.push(fmt_f64(m.principal.i_pz));
        out.push(fmt_f64(m.principal.gamma_deg));
        out.push(fmt_f64(m.cg_c.x + seed.geometry.r_n));
        out.push(fmt_f64(m.m_total));
        out.push(fmt_f64(m.m_rod));
        if self.steady {
            out.extend(steady_cells(seed, end_state.as_ref()));
        }
        out
    }

    /// The cells of a point that has no valid configuration or seed.
    pub fn invalid(&self, e: &Error) -> Vec<String> {
        let mut out = vec!["invalid".to_string(), String::new(), e.to_string()];
        let n = SIM_COLUMNS.len() + if self.steady { STEADY_COLUMNS.len() } else { 0 };
        out.extend((3..n).map(|_| String::new()));
        out
    }
}

impl Evaluator for Simulate {
    fn name(&self) -> String {
        if self.steady {
            "simulate+steady"
        } else {
            "simulate"
        }
        .into()
    }
    fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = SIM_COLUMNS.iter().map(|s| s.to_string()).collect();
        if self.steady {
            c.extend(STEADY_COLUMNS.iter().map(|s| s.to_string()));
        }
        c
    }
    fn evaluate(&self, cfg: Result<Config>) -> Vec<String> {
        match cfg.and_then(|c| Seed::from_config(&c).map(|s| (c, s))) {
            Ok((c, s)) => self.row(&c, &s),
            Err(e) => self.invalid(&e),
        }
    }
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
