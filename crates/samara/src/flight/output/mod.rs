//! Run folders: `timeseries.csv` (streamed), `span.csv`, `summary.json`,
//! `config.toml`. Written only when a caller asks for them; what
//! `summary.json` holds is [`summary`].

use crate::config::{Config, GeometryConfig, UnitsConfig};
use crate::error::{Error, Result};
use crate::flight::analysis::{Amplitude, Flight, Outcome, Regime, Steady, Window};
use crate::flight::sim::{Observer, RunResult};
use crate::folder::Staged;
use crate::model::mass::MassReport;
use crate::model::seed::Seed;
use crate::model::thesis;
use serde::Serialize;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

mod columns;
mod summary;
pub use columns::*;
pub use summary::*;

/// Dimensional scales from `[units]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scales {
    /// Length [m].
    pub length_m: f64,
    /// Velocity `sqrt(g c)` [m/s].
    pub velocity_m_s: f64,
    /// Time `sqrt(c/g)` [s].
    pub time_s: f64,
    /// Angular velocity `sqrt(g/c)` [rad/s].
    pub rate_rad_s: f64,
    /// Seed material density `rho rho_f` [kg/m³].
    pub seed_density: f64,
}

impl Scales {
    /// The scales of `[units]` for a seed of density ratio `rho`.
    pub fn new(u: &UnitsConfig, rho: f64) -> Result<Scales> {
        u.validate()?;
        Ok(Scales {
            length_m: u.chord_m,
            velocity_m_s: u.velocity_m_s(),
            time_s: (u.chord_m / u.g).sqrt(),
            rate_rad_s: u.rate_rad_s(),
            seed_density: rho * u.fluid_density,
        })
    }
}

/// Appends a number (shortest round-trip form) or, for a missing or
/// non-finite value, nothing: an empty CSV field, never `NaN`.
fn push_num(line: &mut String, buf: &mut zmij::Buffer, v: Option<f64>) {
    if let Some(x) = v.filter(|x| x.is_finite()) {
        crate::table::push_shortest(line, buf, x);
    }
}

/// Writes a run folder; as an [`Observer`] it streams `timeseries.csv`.
/// Everything is written into a staging folder beside the target and put
/// in place whole when the run is complete (see [`crate::folder::Staged`]):
/// a killed, failed or refused run leaves the target as it was.
pub struct RunWriter {
    staged: Staged,
    dir: PathBuf,
    csv: Option<CsvThread>,
    /// The time series in memory as well, for the figures of a run short
    /// enough ([`REMEMBERED_ROWS`]): they are drawn from these numbers, not
    /// from `timeseries.csv` parsed again.
    kept: Option<TimeseriesColumns>,
}

/// Longest time series (rows) a run keeps in memory for its figures
/// (about 8 MB at 48 columns); a longer one is read back from the file.
pub const REMEMBERED_ROWS: f64 = 20_000.0;

/// The scales of a configuration's `[units]`, if it has them.
pub fn scales_of(cfg: &Config) -> Result<Option<Scales>> {
    cfg.units
        .as_ref()
        .map(|u| Scales::new(u, cfg.fluid.density_ratio))
        .transpose()
}

/// The time series in memory, column by column (what `timeseries.csv`
/// holds, a missing value as NaN): an [`Observer`] for callers that want
/// arrays, not a file.
#[derive(Debug, Clone)]
pub struct TimeseriesColumns {
    /// Column names ([`column_names`]: the SI ones with units).
    pub names: Vec<&'static str>,
    /// One vector per column.
    pub values: Vec<Vec<f64>>,
    scales: Option<Scales>,
    cells: Vec<Option<f64>>,
}

impl TimeseriesColumns {
    /// Empty columns for a run of `cfg`.
    pub fn new(cfg: &Config) -> Result<TimeseriesColumns> {
        let scales = scales_of(cfg)?;
        let names = column_names(scales.is_some());
        Ok(TimeseriesColumns {
            values: vec![Vec::new(); names.len()],
            cells: Vec::with_capacity(names.len()),
            names,
            scales,
        })
    }
}

impl Observer for TimeseriesColumns {
    fn sample(&mut self, f: &Flight) {
        timeseries_values(f, self.scales.as_ref(), &mut self.cells);
        for (col, c) in self.values.iter_mut().zip(&self.cells) {
            col.push(c.unwrap_or(f64::NAN));
        }
    }
}

impl Rows {
    fn row(&mut self, f: &Flight) -> &str {
        timeseries_values(f, self.scales.as_ref(), &mut self.cells);
        let l = &mut self.line;
        l.clear();
        let mut buf = zmij::Buffer::new();
        for (i, c) in self.cells.iter().enumerate() {
            if i > 0 {
                l.push(',');
            }
            push_num(l, &mut buf, *c);
        }
        l.push('\n');
        l
    }
}

/// Samples handed to the writer thread at a time.
const BATCH: usize = 256;

/// Formats and writes `timeseries.csv` on its own thread, so that the
/// formatting overlaps the simulation (on two cores the run then costs
/// about the larger of the two, not their sum).
struct CsvThread {
    batch: Vec<Flight>,
    tx: Option<std::sync::mpsc::SyncSender<Vec<Flight>>>,
    handle: Option<std::thread::JoinHandle<Result<()>>>,
}

impl CsvThread {
    fn start(path: PathBuf, scales: Option<Scales>) -> Result<CsvThread> {
        let mut w = BufWriter::with_capacity(
            1 << 20,
            File::create(&path).map_err(|e| Error::io(&path, e))?,
        );
        let header = column_names(scales.is_some()).join(",");
        writeln!(w, "{header}").map_err(|e| Error::io(&path, e))?;
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Flight>>(16);
        let handle = std::thread::spawn(move || -> Result<()> {
            let mut rows = Rows {
                scales,
                line: String::with_capacity(1024),
                cells: Vec::new(),
            };
            let mut failed: Option<Error> = None;
            // Keep draining after a failure so the simulation never blocks.
            for batch in rx {
                if failed.is_some() {
                    continue;
                }
                for f in &batch {
                    if let Err(e) = w.write_all(rows.row(f).as_bytes()) {
                        failed = Some(Error::io(&path, e));
                        break;
                    }
                }
            }
            match failed {
                Some(e) => Err(e),
                None => w.flush().map_err(|e| Error::io(&path, e)),
            }
        });
        Ok(CsvThread {
            batch: Vec::with_capacity(BATCH),
            tx: Some(tx),
            handle: Some(handle),
        })
    }

    fn push(&mut self, f: &Flight) {
        self.batch.push(*f);
        if self.batch.len() == BATCH {
            self.send();
        }
    }

    fn send(&mut self) {
        let full = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        if let Some(tx) = &self.tx {
            let _ = tx.send(full);
        }
    }

    /// Writes what is left and waits for the file to be complete.
    fn finish(mut self) -> Result<()> {
        self.send();
        self.tx = None;
        match self.handle.take().map(|h| h.join()) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(Error::Numerical(
                "the timeseries.csv writer thread panicked".into(),
            )),
            None => Ok(()),
        }
    }
}

impl Drop for CsvThread {
    fn drop(&mut self) {
        self.tx = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// Turns samples into `timeseries.csv` lines.
struct Rows {
    scales: Option<Scales>,
    line: String,
    cells: Vec<Option<f64>>,
}

/// Bytes per cell assumed when estimating the size of `timeseries.csv`:
/// shortest round-trip decimals average about 18 characters with the comma
/// (732 bytes per 40-column row on the default run).
pub const BYTES_PER_CELL: f64 = 20.0;

/// The estimated size of the `timeseries.csv` a run writes [bytes] (0 when
/// the series is off).
pub fn estimated_timeseries_bytes(cfg: &Config) -> f64 {
    if !cfg.output.timeseries {
        return 0.0;
    }
    let cols = written_columns(cfg.units.is_some()).count();
    cfg.integrator.output_samples() * cols as f64 * BYTES_PER_CELL
}

/// Refuses a run of a valid configuration whose time series would exceed
/// `output.max_bytes`, before anything is written.
fn check_output_budget(cfg: &Config) -> Result<()> {
    let bytes = estimated_timeseries_bytes(cfg);
    if bytes > cfg.output.max_bytes as f64 {
        let samples = cfg.integrator.output_samples();
        return Err(Error::invalid(
            "integrator.output_every",
            cfg.integrator.output_every,
            format!(
                "timeseries.csv would be about {} ({samples:.3e} samples with integrator.dt = {}, \
                 t_end = {}), more than output.max_bytes = {}; write fewer samples with a larger \
                 integrator.output_every, set output.timeseries = false, or raise output.max_bytes",
                human_bytes(bytes),
                cfg.integrator.dt,
                cfg.integrator.t_end,
                cfg.output.max_bytes
            ),
        ));
    }
    Ok(())
}

/// `1.2 GB`, `35 MB`, `800 B`.
pub fn human_bytes(b: f64) -> String {
    const UNITS: [(&str, f64); 4] = [("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)];
    for (u, s) in UNITS {
        if b >= s {
            return format!("{:.1} {u}", b / s);
        }
    }
    format!("{b:.0} B")
}

impl RunWriter {
    /// Prepares the run folder `dir` (a new, empty or run folder), writes
    /// `config.toml` and opens `timeseries.csv` when the configuration asks
    /// for it, all in staging. A run whose output would exceed its budget,
    /// or whose target is a sweep or a foreign folder, is refused before
    /// anything is written.
    pub fn create(dir: &Path, cfg: &Config) -> Result<RunWriter> {
        cfg.validate()?;
        check_output_budget(cfg)?;
        let staged = Staged::run_folder(dir)?;
        let dir = staged.dir();
        let path = dir.join("config.toml");
        crate::folder::write_file(&path, cfg.to_toml_string())?;
        let scales = scales_of(cfg)?;
        let csv = if cfg.output.timeseries {
            Some(CsvThread::start(dir.join("timeseries.csv"), scales)?)
        } else {
            None
        };
        let rows = cfg.integrator.t_end / cfg.integrator.dt / cfg.integrator.output_every as f64;
        let kept = (cfg.output.plots && csv.is_some() && rows + 2.0 <= REMEMBERED_ROWS)
            .then(|| TimeseriesColumns::new(cfg))
            .transpose()?;
        Ok(RunWriter {
            dir: dir.to_path_buf(),
            staged,
            csv,
            kept,
        })
    }

    /// Where the files are until the run is complete (the staging folder).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The run folder the files will be in.
    pub fn target(&self) -> &Path {
        self.staged.target()
    }

    /// Flushes the time series, writes `span.csv` and `summary.json`,
    /// puts the folder in place and returns the summary it wrote.
    pub fn finish(self, cfg: &Config, seed: &Seed, result: &RunResult) -> Result<RunReport> {
        Ok(self.finish_with(cfg, seed, result, |_, _| Ok(()))?.0)
    }

    /// [`RunWriter::finish`], calling `extra` on the staged folder before
    /// it is put in place (to draw figures into it), so that the folder
    /// appears with everything or not at all. When the series is kept in
    /// memory, `extra` reads it from there and runs while the writer
    /// thread is still formatting `timeseries.csv` (on two cores the two
    /// overlap); otherwise the file is complete before `extra` starts.
    pub fn finish_with<T>(
        mut self,
        cfg: &Config,
        seed: &Seed,
        result: &RunResult,
        extra: impl FnOnce(&Path, &RunReport) -> Result<T>,
    ) -> Result<(RunReport, T)> {
        let series = self.dir.join("timeseries.csv");
        let kept = self.kept.take();
        if kept.is_none() {
            self.finish_series()?;
        }
        let report = match self.write_rest(cfg, seed, result) {
            Ok(r) => r,
            // On a full disk the series, the largest file, is what filled
            // it: its failure is the one to report.
            Err(e) => return Err(self.finish_series().err().unwrap_or(e)),
        };
        if let Some(k) = kept {
            let columns = crate::table::Columns {
                header: k.names.iter().map(|n| n.to_string()).collect(),
                cols: k.values,
                stride: 1,
            };
            crate::table::Columns::remember(&series, columns);
        }
        let value = extra(&self.dir, &report);
        crate::table::Columns::forget(&series);
        // The file's own failure (a full disk) is the first one to report.
        self.finish_series()?;
        let value = value?;
        self.staged.commit()?;
        Ok((report, value))
    }

    /// Waits until `timeseries.csv` is complete.
    fn finish_series(&mut self) -> Result<()> {
        match self.csv.take() {
            Some(csv) => csv.finish(),
            None => Ok(()),
        }
    }

    fn write_rest(&mut self, cfg: &Config, seed: &Seed, result: &RunResult) -> Result<RunReport> {
        write_span(&self.dir.join("span.csv"), result)?;
        let report = RunReport::new(cfg, seed, result)?;
        let path = self.dir.join("summary.json");
        let text = serde_json::to_string_pretty(&report).expect("summary serialises");
        crate::folder::write_file(&path, text + "\n")?;
        Ok(report)
    }
}

impl Observer for RunWriter {
    fn sample(&mut self, f: &Flight) {
        if let Some(csv) = self.csv.as_mut() {
            csv.push(f);
        }
        if let Some(k) = self.kept.as_mut() {
            k.sample(f);
        }
    }
}

/// Column names of `span.csv`.
pub const SPAN_COLUMNS: &[&str] = &[
    "j",
    "y",
    "chord",
    "alpha_deg",
    "cl",
    "cd",
    "cm",
    "q",
    "fx",
    "fz",
    "pitch_moment",
];

/// The span loads of a run as columns: [`SPAN_COLUMNS`] (with `j` as a
/// number), then `v_i` and `tip_factor` when the run solved an inflow.
pub fn span_columns(result: &RunResult) -> (Vec<&'static str>, Vec<Vec<f64>>) {
    let mut names = SPAN_COLUMNS.to_vec();
    if result.inflow.is_some() {
        names.extend(["v_i", "tip_factor"]);
    }
    let mut cols = vec![Vec::with_capacity(result.span.len()); names.len()];
    for (j, s) in result.span.iter().enumerate() {
        let mut row = vec![
            j as f64,
            s.y_c,
            s.chord,
            s.alpha.to_degrees(),
            s.cl,
            s.cd,
            s.cm,
            s.q,
            s.force.x,
            s.force.z,
            s.pitch_moment,
        ];
        if let Some(st) = &result.inflow {
            row.extend([st.v_i, s.tip_factor]);
        }
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
    (names, cols)
}

fn write_span(path: &Path, result: &RunResult) -> Result<()> {
    let mut w = BufWriter::new(File::create(path).map_err(|e| Error::io(path, e))?);
    let io = |e| Error::io(path, e);
    let (names, cols) = span_columns(result);
    writeln!(w, "{}", names.join(",")).map_err(io)?;
    for j in 0..result.span.len() {
        let cells: Vec<String> = std::iter::once(j.to_string())
            .chain(cols[1..].iter().map(|c| crate::table::fmt_f64(c[j])))
            .collect();
        writeln!(w, "{}", cells.join(",")).map_err(io)?;
    }
    w.flush().map_err(io)
}
