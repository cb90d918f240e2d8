//! `samara._samara`: the compiled core of the Python package. A thin shell
//! over the library: every function resolves a [`Recipe`] the way the CLI
//! does, computes with the GIL released (on a worker thread, so that
//! Ctrl-C is seen within 50 ms and stops a sweep between points), and
//! hands back plain Python objects and NumPy arrays. The pandas frames are
//! made in `python/samara/__init__.py`.

use numpy::{Complex64, IntoPyArray};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use samara::config::{Document, Recipe};
use samara::flight::output::{span_columns, RunReport, TimeseriesColumns};
use samara::stability::continuation::{self as cont, Options, Param, SeedProblem};
use samara::stability::steady::{self as eq, SteadyReport};
use samara::studies::disperse::{self, Ensemble};
use samara::studies::engine::{Axis, Evaluator, Sweep, SweepOptions, SWEEP_DEFAULTS};
use samara::studies::evaluate::Simulate;
use samara::Seed;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

mod convert;
mod jobs;
use convert::*;
use jobs::*;

create_exception!(
    samara,
    ConfigError,
    PyValueError,
    "A configuration or request samara cannot use; the message names the key path."
);
create_exception!(
    samara,
    SamaraError,
    PyRuntimeError,
    "A computation that failed (no convergence, a singular system)."
);

fn to_py(e: samara::Error) -> PyErr {
    let text = samara::folder::public_paths(&e.to_string());
    match &e {
        samara::Error::Io { .. } => PyOSError::new_err(text),
        e if e.is_input() => ConfigError::new_err(text),
        _ => SamaraError::new_err(text),
    }
}

/// Runs `f` on a worker thread with the GIL released, checking for
/// signals every 50 ms; on Ctrl-C it sets `cancel` (which a sweep checks
/// between points), waits for the worker and raises `KeyboardInterrupt`.
fn compute<T: Send>(
    py: Python<'_>,
    cancel: Option<&Arc<AtomicBool>>,
    f: impl FnOnce() -> samara::Result<T> + Send,
) -> PyResult<T> {
    let done = Arc::new((Mutex::new(false), Condvar::new()));
    std::thread::scope(|s| {
        let flag = done.clone();
        let worker = s.spawn(move || {
            // A panic (even in a rayon worker, which re-raises it here) must
            // still say "done", or the caller would wait forever.
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
            let (m, c) = &*flag;
            if let Ok(mut d) = m.lock() {
                *d = true;
            }
            c.notify_all();
            r
        });
        let mut interrupted = None;
        loop {
            let finished = py.detach(|| {
                let (m, c) = &*done;
                let Ok(guard) = m.lock() else { return true };
                match c.wait_timeout_while(guard, Duration::from_millis(50), |d| !*d) {
                    Ok((g, _)) => *g,
                    Err(_) => true,
                }
            });
            if finished {
                break;
            }
            if let Err(e) = py.check_signals() {
                if let Some(c) = cancel {
                    c.store(true, Ordering::Relaxed);
                }
                interrupted = Some(e);
                // The worker stops at its next point; wait for it without the GIL.
                py.detach(|| {
                    let (m, c) = &*done;
                    if let Ok(g) = m.lock() {
                        drop(c.wait_while(g, |d| !*d));
                    }
                });
                break;
            }
        }
        let result = worker
            .join()
            .ok()
            .and_then(Result::ok)
            .ok_or_else(|| SamaraError::new_err("samara panicked; please report this"))?;
        match interrupted {
            Some(e) => Err(e),
            None => result.map_err(to_py),
        }
    })
}

/// A samara configuration: a preset, optionally a TOML document (a file,
/// a text or a dict) laid over it, then `set` overrides, checked at every
/// step exactly as the command line checks `--preset`, `--config` and
/// `--set`.
#[pyclass(module = "samara._samara", name = "Config")]
#[derive(Clone)]
struct PyConfig {
    recipe: Recipe,
    cfg: samara::Config,
}

impl PyConfig {
    fn with_recipe(recipe: Recipe) -> PyResult<PyConfig> {
        let cfg = recipe.resolve().map_err(to_py)?;
        Ok(PyConfig { recipe, cfg })
    }
    fn resolve_with(&self, defaults: &[&str]) -> PyResult<samara::Config> {
        let d: Vec<String> = defaults.iter().map(|s| s.to_string()).collect();
        self.recipe.resolve_with(&d).map_err(to_py)
    }
}

#[pymethods]
impl PyConfig {
    /// Config(preset=None, *, file=None, toml=None, values=None)
    #[new]
    #[pyo3(signature = (preset=None, *, file=None, toml=None, values=None))]
    fn new(
        preset: Option<String>,
        file: Option<PathBuf>,
        toml: Option<String>,
        values: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyConfig> {
        let given = [file.is_some(), toml.is_some(), values.is_some()]
            .iter()
            .filter(|&&b| b)
            .count();
        if given > 1 {
            return Err(ConfigError::new_err(
                "give at most one of file=, toml= and values=",
            ));
        }
        let document = match (file, toml, values) {
            (Some(f), _, _) => Document::File(f),
            (_, Some(t), _) => Document::Text(t),
            (_, _, Some(d)) => match py_to_toml(d.as_any())? {
                toml::Value::Table(t) => Document::Text(
                    toml::to_string(&t).map_err(|e| ConfigError::new_err(e.to_string()))?,
                ),
                _ => unreachable!("a dict is a table"),
            },
            _ => Document::None,
        };
        PyConfig::with_recipe(Recipe {
            preset,
            document,
            sets: Vec::new(),
        })
    }

    /// Sets one key path, as `--set KEY=VALUE` does; returns the config.
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        key: &str,
        value: &Bound<'py, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let mut recipe = slf.recipe.clone();
        recipe.sets.push(format!("{key}={}", toml_text(value)?));
        let cfg = recipe.resolve().map_err(to_py)?;
        slf.recipe = recipe;
        slf.cfg = cfg;
        Ok(slf)
    }

    /// Sets several key paths at once (checked together, so that keys that
    /// depend on each other, such as `wind.model` and `wind.u_star`, can
    /// change together); returns the config.
    fn update<'py>(
        mut slf: PyRefMut<'py, Self>,
        values: &Bound<'py, PyDict>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let mut recipe = slf.recipe.clone();
        for (k, v) in values.iter() {
            recipe
                .sets
                .push(format!("{}={}", k.extract::<String>()?, toml_text(&v)?));
        }
        let cfg = recipe.resolve().map_err(to_py)?;
        slf.recipe = recipe;
        slf.cfg = cfg;
        Ok(slf)
    }

    /// The value at a key path (`geometry.rod.dx`), or KeyError.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let table = self.cfg.to_table();
        let mut cur: Option<&toml::Value> = None;
        for (i, part) in key.split('.').enumerate() {
            cur = if i == 0 {
                table.get(part)
            } else {
                cur.and_then(|c| c.as_table()).and_then(|t| t.get(part))
            };
        }
        match cur {
            Some(v) => toml_to_py(py, v),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "{key}: not set in this configuration"
            ))),
        }
    }

    /// A copy (later `set` calls on one do not change the other).
    fn copy(&self) -> PyConfig {
        self.clone()
    }

    /// The fully resolved configuration as TOML (what `samara config` prints).
    fn to_toml(&self) -> String {
        self.cfg.to_toml_string()
    }

    /// The fully resolved configuration as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        toml_to_py(py, &toml::Value::Table(self.cfg.to_table()))
    }

    /// The preset it starts from.
    #[getter]
    fn preset(&self) -> String {
        self.cfg.preset.clone()
    }

    /// The case name (`name`, else the preset).
    #[getter]
    fn name(&self) -> String {
        self.cfg.case_name().to_string()
    }

    /// The recipe: (preset, document kind, document, overrides).
    fn _state(&self) -> (Option<String>, &'static str, Option<String>, Vec<String>) {
        let (kind, doc) = match &self.recipe.document {
            Document::None => ("none", None),
            Document::File(p) => ("file", Some(p.display().to_string())),
            Document::Text(t) => ("text", Some(t.clone())),
        };
        (
            self.recipe.preset.clone(),
            kind,
            doc,
            self.recipe.sets.clone(),
        )
    }

    /// Rebuilds a config from [`PyConfig::_state`] (for pickling to Dask workers).
    #[staticmethod]
    fn _from_state(
        preset: Option<String>,
        kind: &str,
        doc: Option<String>,
        sets: Vec<String>,
    ) -> PyResult<PyConfig> {
        let document = match (kind, doc) {
            ("file", Some(p)) => Document::File(PathBuf::from(p)),
            ("text", Some(t)) => Document::Text(t),
            _ => Document::None,
        };
        PyConfig::with_recipe(Recipe {
            preset,
            document,
            sets,
        })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.getattr("_from_state")?;
        let state = slf.borrow()._state().into_pyobject(py)?;
        Ok((ctor, state))
    }

    fn __eq__(&self, other: &PyConfig) -> bool {
        self.cfg == other.cfg
    }

    fn __repr__(&self) -> String {
        let mut parts = vec![format!("{:?}", self.cfg.preset)];
        match &self.recipe.document {
            Document::None => {}
            Document::File(p) => parts.push(format!("file={:?}", p.display().to_string())),
            Document::Text(_) => parts.push("toml=...".into()),
        }
        let mut s = format!("samara.Config({})", parts.join(", "));
        for set in &self.recipe.sets {
            if let Some((k, v)) = set.split_once('=') {
                s.push_str(&format!(".set({k:?}, {v})"));
            }
        }
        s
    }
}

/// Mass properties: masses, CG, inertia tensors, principal axes (what
/// `samara inertia --json` prints).
#[pyfunction]
fn inertia<'py>(py: Python<'py>, cfg: &PyConfig) -> PyResult<Bound<'py, PyAny>> {
    let seed = Seed::from_config(&cfg.cfg).map_err(to_py)?;
    json_to_py(py, &seed.inertia_json(&cfg.cfg))
}

/// Flies the case: its summary (the `summary.json` dict), its time series
/// and span loads as column names and NumPy arrays.
#[pyfunction]
fn run<'py>(py: Python<'py>, cfg: &PyConfig) -> PyResult<Bound<'py, PyDict>> {
    let mut c = cfg.cfg.clone();
    let (summary, ts, span) = compute(py, None, move || {
        // As the command line: a flight with a ground has room to reach it.
        c.room_to_land()?;
        let seed = Seed::from_config(&c)?;
        let mut ts = TimeseriesColumns::new(&c)?;
        let result = samara::flight::sim::simulate(&seed, &c, &mut ts)?;
        let report = RunReport::new(&c, &seed, &result)?;
        let summary = serde_json::to_value(&report).expect("summary serialises");
        Ok((summary, ts, span_columns(&result)))
    })?;
    let out = PyDict::new(py);
    out.set_item("summary", json_to_py(py, &summary)?)?;
    out.set_item("timeseries_columns", ts.names)?;
    let arrays = PyList::empty(py);
    for v in ts.values {
        arrays.append(v.into_pyarray(py))?;
    }
    out.set_item("timeseries", arrays)?;
    out.set_item("span_columns", span.0)?;
    let arrays = PyList::empty(py);
    for v in span.1 {
        arrays.append(v.into_pyarray(py))?;
    }
    out.set_item("span", arrays)?;
    Ok(out)
}

/// The steady autorotation of the case (Newton from a short simulation,
/// as `samara steady`), with its eigenvalues as a complex array.
#[pyfunction]
#[pyo3(signature = (cfg, guess_time=30.0))]
fn steady<'py>(py: Python<'py>, cfg: &PyConfig, guess_time: f64) -> PyResult<Bound<'py, PyDict>> {
    if !(guess_time.is_finite() && guess_time > 0.0) {
        return Err(ConfigError::new_err(format!(
            "guess_time = {guess_time}: must be > 0"
        )));
    }
    let c = cfg.cfg.clone();
    let found = compute(py, None, move || {
        let seed = Seed::from_config(&c)?;
        Ok(match eq::solve_case(&seed, &c, guess_time) {
            Ok(eq) => Ok(SteadyReport::new(&seed, &eq)),
            Err(e) => Err(e.to_string()),
        })
    })?;
    let out = PyDict::new(py);
    match found {
        Ok(r) => {
            let v = serde_json::to_value(&r).expect("report serialises");
            if let Ok(d) = json_to_py(py, &v)?.cast_into::<PyDict>() {
                out.update(d.as_mapping())?;
            }
            out.set_item("found", true)?;
            let ev: Vec<Complex64> = r
                .eigenvalues
                .iter()
                .map(|[re, im]| Complex64::new(*re, *im))
                .collect();
            out.set_item("eigenvalues", ev.into_pyarray(py))?;
        }
        Err(reason) => {
            out.set_item("found", false)?;
            out.set_item("reason", reason)?;
        }
    }
    Ok(out)
}

/// Follows the steady autorotation along `key` from `start` to `stop` (as
/// `samara continue --param KEY=START:STOP`): the branch table and the
/// `continuation.json` summary.
#[pyfunction]
#[pyo3(signature = (cfg, key, start, stop, max_points=2000, max_step=0.05))]
fn continuation<'py>(
    py: Python<'py>,
    cfg: &PyConfig,
    key: String,
    start: f64,
    stop: f64,
    max_points: usize,
    max_step: f64,
) -> PyResult<Bound<'py, PyDict>> {
    if !start.is_finite() || !stop.is_finite() || start == stop {
        return Err(ConfigError::new_err(format!(
            "start = {start}, stop = {stop}: must be finite and different"
        )));
    }
    let base = cfg.cfg.clone();
    let (table, summary) = compute(py, None, move || {
        let start_cfg = base.with_number(&key, start)?;
        let prob = SeedProblem::new(Param::Key {
            base: Box::new(base.clone()),
            key,
        });
        let mut opts = Options::new(start, stop);
        opts.max_points = max_points;
        opts.h_max = max_step;
        let clock = std::time::Instant::now();
        let branch = cont::continue_range(&prob, &start_cfg, start, stop, &opts)?;
        let wall = clock.elapsed().as_secs_f64();
        let summary =
            cont::branch_summary(&prob, &branch, (start, stop), wall, "samara.continuation");
        Ok((cont::branch_table(&prob, &branch), summary))
    })?;
    let out = PyDict::new(py);
    out.set_item("columns", columns(py, &table.header, &table.rows)?)?;
    out.set_item("header", &table.header)?;
    out.set_item("summary", json_to_py(py, &summary)?)?;
    Ok(out)
}

/// Optimises a seed design (as `samara optimize`): `optimum.json` as a
/// dict and `trace.csv` as columns.
#[pyfunction]
#[pyo3(signature = (cfg, vary, objective="w_d", constraints=Vec::new(), margin=1e-3, scan=0, max_iters=200))]
#[allow(clippy::too_many_arguments)]
fn optimize<'py>(
    py: Python<'py>,
    cfg: &PyConfig,
    vary: Vec<(String, f64, f64)>,
    objective: &str,
    constraints: Vec<String>,
    margin: f64,
    scan: usize,
    max_iters: u64,
) -> PyResult<Bound<'py, PyDict>> {
    use samara::studies::design;
    let bounds = vary
        .iter()
        .map(|(k, lo, hi)| design::Bound::parse(&format!("{k}={lo}:{hi}")))
        .collect::<samara::Result<Vec<_>>>()
        .map_err(to_py)?;
    let constraints = constraints
        .iter()
        .map(|c| design::Constraint::parse(c))
        .collect::<samara::Result<Vec<_>>>()
        .map_err(to_py)?;
    let objective = design::Objective::parse(objective).map_err(to_py)?;
    let d = design::Design::new(cfg.cfg.clone(), bounds, objective, constraints, margin)
        .map_err(to_py)?;
    let search = design::Search {
        scan,
        max_iters,
        ..design::Search::default()
    };
    let r = compute(py, None, || {
        design::optimize(&d, &search, "samara.optimize (Python)")
    })?;
    let out = PyDict::new(py);
    out.set_item("optimum", json_to_py(py, &r.optimum)?)?;
    out.set_item("header", &r.trace.header)?;
    out.set_item("columns", columns(py, &r.trace.header, &r.trace.rows)?)?;
    Ok(out)
}

/// Fits free keys to measured steady values (as `samara fit`): `fit.json`
/// as a dict. `measured` names a row of the measured table; `data` maps
/// quantities to `(value, sigma)`.
#[pyfunction]
#[pyo3(signature = (cfg, free, measured=None, data=None))]
fn fit<'py>(
    py: Python<'py>,
    cfg: &PyConfig,
    free: Vec<String>,
    measured: Option<String>,
    data: Option<Vec<(String, f64, f64)>>,
) -> PyResult<Bound<'py, PyAny>> {
    use samara::studies::design;
    let (source, targets) = match (measured, data) {
        (Some(name), None) => design::measured_targets(&name).map_err(to_py)?,
        (None, Some(rows)) => {
            let t = rows
                .iter()
                .map(|(q, value, sigma)| {
                    let quantity = design::Quantity::parse(q).map_err(to_py)?;
                    if !(value.is_finite() && sigma.is_finite() && *sigma > 0.0) {
                        return Err(ConfigError::new_err(format!(
                            "data {q}: value must be a number and sigma a number > 0"
                        )));
                    }
                    Ok(design::Target {
                        quantity,
                        value: *value,
                        sigma: *sigma,
                    })
                })
                .collect::<PyResult<Vec<_>>>()?;
            ("data".to_string(), t)
        }
        _ => return Err(ConfigError::new_err(
            "give measured= (a row of the measured table) or data= ({quantity: (value, sigma)})",
        )),
    };
    let base = cfg.cfg.clone();
    let (_, v) = compute(py, None, move || {
        design::fit_report(&base, &free, &targets, &source, "samara.fit (Python)")
    })?;
    json_to_py(py, &v)
}

/// The compiled core of the `samara` package.
#[pymodule]
fn _samara(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add("SamaraError", m.py().get_type::<SamaraError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyConfig>()?;
    m.add_function(wrap_pyfunction!(inertia, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(steady, m)?)?;
    m.add_function(wrap_pyfunction!(continuation, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(rows, m)?)?;
    m.add_function(wrap_pyfunction!(table, m)?)?;
    m.add_function(wrap_pyfunction!(execute, m)?)?;
    m.add_function(wrap_pyfunction!(dispersal_summary, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    Ok(())
}
