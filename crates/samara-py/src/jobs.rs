//! Sweeps and ensembles from Python: planning a job, computing its rows
//! in chunks (the GIL released, Ctrl-C honoured), typed tables, and the
//! dispersal summary.

use super::*;

/// The columns of a table of text cells, typed as pandas' CSV reader would
/// type them: whole numbers without gaps as int64, numbers as float64 (a
/// gap is NaN; an empty column is all NaN), `true`/`false` as bool,
/// anything else as str (a gap None).
pub(crate) fn columns<'py>(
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
pub(crate) enum Job {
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

pub(crate) fn axes_of(grid: &Bound<'_, PyDict>) -> PyResult<Vec<Axis>> {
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

pub(crate) fn ensemble_of(spec: &Bound<'_, PyDict>) -> PyResult<Ensemble> {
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

pub(crate) fn job(cfg: &PyConfig, kind: &str, spec: &Bound<'_, PyDict>) -> PyResult<Job> {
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
            let sweep = Sweep::named_by_axes(
                cfg.resolve_with(SWEEP_DEFAULTS)?,
                axes,
                "samara.sweep (Python)".into(),
            );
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
pub(crate) fn plan(
    cfg: &PyConfig,
    kind: &str,
    spec: &Bound<'_, PyDict>,
) -> PyResult<(usize, Vec<String>)> {
    let j = job(cfg, kind, spec)?;
    j.sweep().check_keys().map_err(to_py)?;
    let n = j.sweep().checked_len().map_err(to_py)?;
    Ok((n, j.sweep().header(j.evaluator())))
}

pub(crate) fn options(jobs: Option<usize>, cancel: &Arc<AtomicBool>) -> PyResult<SweepOptions> {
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
pub(crate) fn rows(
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
pub(crate) fn table<'py>(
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
pub(crate) fn execute<'py>(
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

pub(crate) fn summary_of<'py>(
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
pub(crate) fn dispersal_summary<'py>(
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
