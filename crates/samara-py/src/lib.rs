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
    match &e {
        samara::Error::Io { .. } => PyOSError::new_err(e.to_string()),
        e if e.is_input() => ConfigError::new_err(e.to_string()),
        _ => SamaraError::new_err(e.to_string()),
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

/// A Python value as the text of a TOML value (what `--set key=TEXT` takes).
fn toml_text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(py_to_toml(v)?.to_string())
}

fn py_to_toml(v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            t.insert(k.extract::<String>()?, py_to_toml(&x)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .map(|x| py_to_toml(&x?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // NumPy scalars and other numbers.
    if v.hasattr("__index__")? {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyTypeError::new_err(format!(
        "cannot use a {} as a configuration value (numbers, strings, booleans, lists and dicts can be)",
        v.get_type().name()?
    )))
}

fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(toml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        J::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(f)) => f.into_pyobject(py)?.into_any(),
            _ => n.to_string().into_pyobject(py)?.into_any(),
        },
        J::String(s) => s.into_pyobject(py)?.into_any(),
        J::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        J::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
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

/// The columns of a table of text cells, typed as pandas' CSV reader would
/// type them: whole numbers without gaps as int64, numbers as float64 (a
/// gap is NaN; an empty column is all NaN), `true`/`false` as bool,
/// anything else as str (a gap None).
fn columns<'py>(
    py: Python<'py>,
    header: &[String],
    rows: &[Vec<String>],
) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for (j, _) in header.iter().enumerate() {
        let cells: Vec<&str> = rows
            .iter()
            .map(|r| r.get(j).map_or("", String::as_str))
            .collect();
        let filled = cells.iter().filter(|c| !c.is_empty()).count();
        // An empty column reads as float64 NaN in pandas' CSV reader.
        if filled == 0 {
            out.append(vec![f64::NAN; cells.len()].into_pyarray(py))?;
            continue;
        }
        let ints: Option<Vec<i64>> = (filled == cells.len())
            .then(|| cells.iter().map(|c| c.parse::<i64>().ok()).collect())
            .flatten();
        if let (Some(v), true) = (ints, filled > 0) {
            out.append(v.into_pyarray(py))?;
            continue;
        }
        let floats: Option<Vec<f64>> = cells
            .iter()
            .map(|c| {
                if c.is_empty() {
                    Some(f64::NAN)
                } else {
                    c.parse::<f64>().ok()
                }
            })
            .collect();
        if let (Some(v), true) = (floats, filled > 0) {
            out.append(v.into_pyarray(py))?;
            continue;
        }
        if filled > 0 && cells.iter().all(|c| matches!(*c, "true" | "false" | "")) {
            if filled == cells.len() {
                let v: Vec<bool> = cells.iter().map(|c| *c == "true").collect();
                out.append(v.into_pyarray(py))?;
            } else {
                let l = PyList::empty(py);
                for c in cells {
                    match c {
                        "" => l.append(py.None())?,
                        c => l.append(c == "true")?,
                    }
                }
                out.append(l)?;
            }
            continue;
        }
        let l = PyList::empty(py);
        for c in cells {
            if c.is_empty() {
                l.append(py.None())?;
            } else {
                l.append(c)?;
            }
        }
        out.append(l)?;
    }
    Ok(out)
}

/// What a chunk of points computes: a sweep over a grid, or an ensemble.
enum Job {
    Sweep(Box<Sweep>, Simulate),
    Disperse(Box<disperse::Plan>),
}

impl Job {
    fn sweep(&self) -> &Sweep {
        match self {
            Job::Sweep(s, _) => s.as_ref(),
            Job::Disperse(p) => &p.sweep,
        }
    }
    fn evaluator(&self) -> &dyn Evaluator {
        match self {
            Job::Sweep(_, e) => e,
            Job::Disperse(p) => &p.evaluator,
        }
    }
}

fn axes_of(grid: &Bound<'_, PyDict>) -> PyResult<Vec<Axis>> {
    let mut axes = Vec::new();
    for (k, v) in grid.iter() {
        let key: String = k.extract()?;
        let mut nums = Vec::new();
        let mut words = Vec::new();
        for x in v.try_iter()? {
            let x = x?;
            if x.is_instance_of::<PyString>() {
                words.push(x.extract::<String>()?);
            } else if x.is_instance_of::<PyBool>() {
                words.push(x.extract::<bool>()?.to_string());
            } else {
                nums.push(x.extract::<f64>().map_err(|_| {
                    ConfigError::new_err(format!("grid {key}: values must be numbers or words"))
                })?);
            }
        }
        match (nums.is_empty(), words.is_empty()) {
            (false, true) => axes.push(Axis::numbers(&key, nums)),
            (true, false) => {
                let w: Vec<&str> = words.iter().map(String::as_str).collect();
                axes.push(Axis::words(&key, &w));
            }
            (true, true) => {
                return Err(ConfigError::new_err(format!("grid {key}: no values")));
            }
            (false, false) => {
                return Err(ConfigError::new_err(format!(
                    "grid {key}: mixes numbers and words"
                )))
            }
        }
    }
    if axes.is_empty() {
        return Err(ConfigError::new_err(
            "a sweep needs a grid of at least one key",
        ));
    }
    Ok(axes)
}

fn ensemble_of(spec: &Bound<'_, PyDict>) -> PyResult<Ensemble> {
    let get = |k: &str| spec.get_item(k);
    let n: usize = match get("n")? {
        Some(v) => v.extract()?,
        None => 1000,
    };
    let varies: Vec<String> = match get("vary")? {
        None => Vec::new(),
        Some(v) if v.is_none() => Vec::new(),
        Some(v) => match v.cast::<PyDict>() {
            Ok(d) => d
                .iter()
                .map(|(k, x)| {
                    Ok(format!(
                        "{}={}",
                        k.extract::<String>()?,
                        x.extract::<String>()?
                    ))
                })
                .collect::<PyResult<_>>()?,
            Err(_) => v.extract()?,
        },
    };
    let opt =
        |k: &str| -> PyResult<Option<Bound<'_, PyAny>>> { Ok(get(k)?.filter(|v| !v.is_none())) };
    Ok(Ensemble {
        n,
        varies,
        particle: opt("particle")?
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or(false),
        seed: opt("seed")?.map(|v| v.extract()).transpose()?,
        beyond: opt("beyond")?.map(|v| v.extract()).transpose()?,
        accuracy: match opt("accuracy")? {
            Some(v) => disperse::Accuracy::parse(&v.extract::<String>()?).map_err(to_py)?,
            None => disperse::Accuracy::Fast,
        },
    })
}

fn job(cfg: &PyConfig, kind: &str, spec: &Bound<'_, PyDict>) -> PyResult<Job> {
    match kind {
        "sweep" => {
            let grid = spec
                .get_item("grid")?
                .ok_or_else(|| ConfigError::new_err("a sweep needs grid="))?;
            let grid = grid
                .cast::<PyDict>()
                .map_err(|_| ConfigError::new_err("grid must be a dict {key: values}"))?;
            let axes = axes_of(grid)?;
            let steady: bool = match spec.get_item("steady")? {
                Some(v) => v.extract()?,
                None => false,
            };
            let name = axes
                .iter()
                .map(|a| a.key.rsplit('.').next().unwrap_or(&a.key).to_string())
                .collect::<Vec<_>>()
                .join("-");
            let sweep = Sweep {
                name,
                base: cfg.resolve_with(SWEEP_DEFAULTS)?,
                axes,
                command: "samara.sweep (Python)".into(),
            };
            Ok(Job::Sweep(Box::new(sweep), Simulate { steady }))
        }
        "disperse" => {
            let e = ensemble_of(spec)?;
            let plan = e
                .plan(&cfg.cfg, "samara.disperse (Python)")
                .map_err(to_py)?;
            Ok(Job::Disperse(Box::new(plan)))
        }
        other => Err(ConfigError::new_err(format!(
            "unknown job {other:?} (sweep or disperse)"
        ))),
    }
}

/// Checks a job (before its chunks go to workers) and returns its number
/// of points and its column names.
#[pyfunction]
fn plan(cfg: &PyConfig, kind: &str, spec: &Bound<'_, PyDict>) -> PyResult<(usize, Vec<String>)> {
    let j = job(cfg, kind, spec)?;
    j.sweep().check_keys().map_err(to_py)?;
    let n = j.sweep().checked_len().map_err(to_py)?;
    Ok((n, j.sweep().header(j.evaluator())))
}

fn options(jobs: Option<usize>, cancel: &Arc<AtomicBool>) -> PyResult<SweepOptions> {
    if jobs == Some(0) {
        return Err(ConfigError::new_err("jobs = 0: need at least one thread"));
    }
    Ok(SweepOptions {
        jobs,
        cancel: Some(cancel.clone()),
        ..Default::default()
    })
}

/// Computes points `indices` (default: all) of a job and returns their
/// rows as text cells (what `results.csv` holds), for Dask workers.
#[pyfunction]
#[pyo3(signature = (cfg, kind, spec, indices=None, jobs=None))]
fn rows(
    py: Python<'_>,
    cfg: &PyConfig,
    kind: &str,
    spec: &Bound<'_, PyDict>,
    indices: Option<Vec<usize>>,
    jobs: Option<usize>,
) -> PyResult<Vec<Vec<String>>> {
    let j = job(cfg, kind, spec)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let opts = options(jobs, &cancel)?;
    let idx = match indices {
        Some(i) => i,
        None => (0..j.sweep().checked_len().map_err(to_py)?).collect(),
    };
    compute(py, Some(&cancel), || {
        j.sweep().evaluate(j.evaluator(), &idx, &opts, &|_, _| {})
    })
}

/// Typed columns of rows (see [`columns`]).
#[pyfunction]
fn table<'py>(
    py: Python<'py>,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
) -> PyResult<Bound<'py, PyList>> {
    columns(py, &header, &rows)
}

/// Runs a whole job, in memory or (with `out`) into a resumable sweep
/// folder as `samara sweep`/`samara disperse` would: its header, typed
/// columns and, for an ensemble, the `dispersal.json` summary.
#[pyfunction]
#[pyo3(signature = (cfg, kind, spec, jobs=None, out=None))]
fn execute<'py>(
    py: Python<'py>,
    cfg: &PyConfig,
    kind: &str,
    spec: &Bound<'py, PyDict>,
    jobs: Option<usize>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let j = job(cfg, kind, spec)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let mut opts = options(jobs, &cancel)?;
    if let Job::Disperse(p) = &j {
        opts.request = Some(p.request.to_request());
    }
    let header = j.sweep().header(j.evaluator());
    let rows = compute(py, Some(&cancel), || match &out {
        Some(dir) => {
            let o = j.sweep().run(j.evaluator(), dir, &opts, &|_, _| {})?;
            if let Job::Disperse(p) = &j {
                let landings = disperse::Landings::of_table(&o.table);
                let s = p.summarize(&landings)?;
                disperse::write(
                    dir,
                    &dir.join("results.csv"),
                    &landings,
                    &s,
                    &p.sweep.command,
                )?;
                p.write_paths(dir)?;
            }
            Ok(o.table.rows)
        }
        None => {
            let all: Vec<usize> = (0..j.sweep().checked_len()?).collect();
            j.sweep().evaluate(j.evaluator(), &all, &opts, &|_, _| {})
        }
    })?;
    let result = PyDict::new(py);
    if let Job::Disperse(p) = &j {
        result.set_item("summary", summary_of(py, p, &header, &rows)?)?;
    }
    result.set_item("columns", columns(py, &header, &rows)?)?;
    result.set_item("header", header)?;
    Ok(result)
}

fn summary_of<'py>(
    py: Python<'py>,
    p: &disperse::Plan,
    header: &[String],
    rows: &[Vec<String>],
) -> PyResult<Bound<'py, PyAny>> {
    let t = samara::table::Table {
        header: header.to_vec(),
        rows: rows.to_vec(),
    };
    let s = py
        .detach(|| p.summarize(&disperse::Landings::of_table(&t)))
        .map_err(to_py)?;
    json_to_py(py, &serde_json::to_value(&s).expect("summary serialises"))
}

/// The `dispersal.json` summary of an ensemble's rows (computed elsewhere,
/// e.g. on Dask workers).
#[pyfunction]
fn dispersal_summary<'py>(
    py: Python<'py>,
    cfg: &PyConfig,
    spec: &Bound<'py, PyDict>,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
) -> PyResult<Bound<'py, PyAny>> {
    let Job::Disperse(p) = job(cfg, "disperse", spec)? else {
        unreachable!("job(disperse) is an ensemble")
    };
    summary_of(py, &p, &header, &rows)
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
