//! Data sets of measured flights, one file each (MODEL §15): which columns
//! of a row define its seed, how the seed is built from them and from the
//! model's settings, the measured rows samara ships, their sources, and the
//! parameters calibrated on them. `samara predict` flies the rows of any
//! file with a data set's columns; [`calibrate`] fits the few free
//! parameters on the shipped rows.
//!
//! Adding a data set: one file beside `rabault2019.rs` with a
//! [`DataSet`], listed in [`DATASETS`].

pub mod compare;
pub mod rabault2019;

use crate::config::Config;
use crate::error::{Error, Result};
use crate::model::seed::Seed;
use crate::stability::steady;
use rayon::prelude::*;

/// One data set of measured flights.
pub struct DataSet {
    /// Its name (`--dataset NAME`).
    pub name: &'static str,
    /// What it is and where it comes from, in one line.
    pub title: &'static str,
    /// The columns of a row that define its case, in order.
    pub columns: &'static [&'static str],
    /// The measured rows shipped with samara (a CSV with those columns and
    /// [`MEASURED`] ones).
    pub flights_csv: &'static str,
    /// The configuration of a case from its column values (in the order of
    /// [`DataSet::columns`]) and the calibration.
    pub build: fn(&[f64], &Calibration) -> Result<Config>,
    /// The calibration samara ships (fitted on `flights_csv`).
    pub calibration: fn() -> Calibration,
    /// Checks a row's values, naming the column that is wrong.
    pub check: fn(&[f64]) -> RowCheck,
    /// The column along which the cases of one series trace a curve, and
    /// whose value of slowest descent is the series' optimum (Rabault et
    /// al.: the radius of curvature).
    pub along: usize,
    /// The column that tells the series apart (Rabault et al.: the
    /// loading).
    pub series: usize,
    /// The figure's abscissa of a case (Rabault et al.: `KL = 60 mm / R`).
    pub curve_x: fn(&[f64]) -> f64,
    /// Its label.
    pub curve_x_label: &'static str,
}

/// A row's check: `Err((column index, why))`.
pub type RowCheck = std::result::Result<(), (usize, String)>;

/// The measured columns of a data set's rows.
pub const MEASURED: [&str; 2] = ["descent_m_s", "rotation_hz"];

/// The built-in data sets.
pub const DATASETS: &[DataSet] = &[rabault2019::DATASET];

/// The data set called `name`.
pub fn find(name: &str) -> Result<&'static DataSet> {
    DATASETS.iter().find(|d| d.name == name).ok_or_else(|| {
        Error::Request(format!(
            "--dataset {name}: no such data set; samara knows {}",
            DATASETS
                .iter()
                .map(|d| d.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })
}

/// The parameters a data set's seeds take from a fit rather than from
/// their geometry, with their values and standard errors.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Calibration {
    /// `(name, value, standard error)`; the names are the data set's own.
    #[serde(deserialize_with = "crate::table::json::named_pairs")]
    pub params: Vec<(String, f64, f64)>,
}

impl Calibration {
    /// The value of `name`.
    pub fn get(&self, name: &str) -> f64 {
        self.params
            .iter()
            .find(|p| p.0 == name)
            .map_or(f64::NAN, |p| p.1)
    }

    /// The same with new values.
    pub fn with(&self, values: &[f64]) -> Calibration {
        Calibration {
            params: self
                .params
                .iter()
                .zip(values)
                .map(|(p, &v)| (p.0.clone(), v, p.2))
                .collect(),
        }
    }
}

/// What the model predicts for one case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Prediction {
    /// Steady descent speed [m/s] (NaN: none).
    pub descent_m_s: f64,
    /// Rotation frequency [Hz].
    pub rotation_hz: f64,
    /// `autorotating` (an upright steady autorotation), `mirrored` (only
    /// the upside-down or backward-spinning equilibrium) or `none`.
    pub outcome: &'static str,
    /// Whether that equilibrium is linearly stable.
    pub stable: bool,
    /// The strips' area-weighted mean chord Reynolds number there (MODEL
    /// §15.4; NaN: none).
    pub reynolds: f64,
}

impl Prediction {
    fn none() -> Prediction {
        Prediction {
            descent_m_s: f64::NAN,
            rotation_hz: f64::NAN,
            outcome: "none",
            stable: false,
            reynolds: f64::NAN,
        }
    }
}

/// How long the simulation that gives the steady solver its first guess
/// flies [time units of the case]. The Rabault seeds settle within about
/// ten; 30 gives the equilibria of 100 to 2e-12 on all 28 measured cases,
/// in a third of the time.
pub const GUESS_TIME: f64 = 30.0;

/// The steady autorotation of one configuration, in SI.
pub fn predict_case(cfg: &Config) -> Result<Prediction> {
    let seed = Seed::from_config(cfg)?;
    let Some(scales) = crate::flight::output::scales_of(cfg)? else {
        return Err(Error::Request(
            "a data set's case needs [units] (its seeds are measured in SI)".into(),
        ));
    };
    let Ok(eq) = steady::solve_case(&seed, cfg, GUESS_TIME) else {
        return Ok(Prediction::none());
    };
    let q = eq.quantities(&seed);
    let st = steady::stability(&seed, &eq);
    Ok(Prediction {
        descent_m_s: q.w_d * scales.velocity_m_s,
        rotation_hz: q.omega * scales.rate_rad_s / std::f64::consts::TAU,
        outcome: if steady::is_upright(&q) {
            "autorotating"
        } else {
            "mirrored"
        },
        stable: st.stable,
        reynolds: cfg
            .units
            .as_ref()
            .and_then(|u| steady::reynolds(&seed, &eq, u))
            .map_or(f64::NAN, |r| r.mean),
    })
}

/// The rows of a CSV with a data set's columns: each row's case values, in
/// the data set's column order, and the whole record (kept for output).
/// Every bad row or missing column is an error naming it.
pub fn read_rows(ds: &DataSet, text: &str, file: &str) -> Result<(Vec<String>, Vec<RowCase>)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::Request(format!("{file}: no header line ({e})")))?
        .iter()
        .map(str::to_string)
        .collect();
    let idx: Vec<usize> = ds
        .columns
        .iter()
        .map(|c| {
            header.iter().position(|h| h == c).ok_or_else(|| {
                Error::Request(format!(
                    "{file}: has no column `{c}`; data set {} needs the columns {}",
                    ds.name,
                    ds.columns.join(",")
                ))
            })
        })
        .collect::<Result<_>>()?;
    let mut rows = Vec::new();
    for (i, rec) in rdr.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| Error::Request(format!("{file}, line {line}: {e}")))?;
        let mut values = Vec::with_capacity(idx.len());
        for (k, &j) in idx.iter().enumerate() {
            let cell = rec.get(j).unwrap_or("");
            let v: f64 = cell.parse().map_err(|_| {
                Error::Request(format!(
                    "{file}, line {line}, column {}: `{cell}` is not a number",
                    ds.columns[k]
                ))
            })?;
            if !v.is_finite() {
                return Err(Error::Request(format!(
                    "{file}, line {line}, column {}: {cell} is not a finite number",
                    ds.columns[k]
                )));
            }
            values.push(v);
        }
        (ds.check)(&values).map_err(|(k, why)| {
            Error::Request(format!(
                "{file}, line {line}, column {}: {} {why}",
                ds.columns[k], values[k]
            ))
        })?;
        rows.push(RowCase {
            values,
            record: rec.iter().map(str::to_string).collect(),
        });
    }
    if rows.is_empty() {
        return Err(Error::Request(format!("{file}: has no rows")));
    }
    Ok((header, rows))
}

/// One row: its case values and its cells as read.
#[derive(Debug, Clone, PartialEq)]
pub struct RowCase {
    /// The case values, in the data set's column order.
    pub values: Vec<f64>,
    /// Every cell of the row.
    pub record: Vec<String>,
}

/// Predicts every row (each distinct case solved once, in parallel).
pub fn predict_rows(ds: &DataSet, rows: &[RowCase], cal: &Calibration) -> Result<Vec<Prediction>> {
    let mut cases: Vec<Vec<f64>> = rows.iter().map(|r| r.values.clone()).collect();
    cases.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    cases.dedup();
    let solved: Vec<Result<Prediction>> = cases
        .par_iter()
        .map(|c| predict_case(&(ds.build)(c, cal)?))
        .collect();
    let solved: Vec<Prediction> = solved.into_iter().collect::<Result<_>>()?;
    Ok(rows
        .iter()
        .map(|r| {
            let k = cases
                .iter()
                .position(|c| *c == r.values)
                .expect("a case of the rows");
            solved[k].clone()
        })
        .collect())
}

/// A measured case: its values, and the mean and standard deviation of
/// its flights' descent speed and rotation frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeasuredCase {
    /// The case values, in the data set's column order.
    pub values: Vec<f64>,
    /// Flights.
    pub n: usize,
    /// Mean and standard deviation of the descent speed [m/s].
    pub descent: (f64, f64),
    /// Mean and standard deviation of the rotation frequency [Hz].
    pub rotation: (f64, f64),
}

/// The shipped flights of a data set, gathered by case.
pub fn measured_cases(ds: &DataSet) -> Result<Vec<MeasuredCase>> {
    let (header, rows) = read_rows(ds, ds.flights_csv, ds.name)?;
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(iw), Some(iz)) = (col(MEASURED[0]), col(MEASURED[1])) else {
        return Err(Error::Request(format!(
            "data set {}: its flights have no measured columns",
            ds.name
        )));
    };
    let mut out: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = Vec::new();
    for r in &rows {
        let w: f64 = r.record[iw].parse().unwrap_or(f64::NAN);
        let z: f64 = r.record[iz].parse().unwrap_or(f64::NAN);
        match out.iter_mut().find(|c| c.0 == r.values) {
            Some(c) => {
                c.1.push(w);
                c.2.push(z);
            }
            None => out.push((r.values.clone(), vec![w], vec![z])),
        }
    }
    let stats = |v: &[f64]| {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
        (m, var.sqrt())
    };
    Ok(out
        .into_iter()
        .map(|(values, w, z)| MeasuredCase {
            n: w.len(),
            descent: stats(&w),
            rotation: stats(&z),
            values,
        })
        .collect())
}

/// The relative uncertainty given to a case's mean in [`calibrate`]: the
/// flights' own scatter (3–5 %) is below what separates model and
/// measurement, so every case weighs the same, on `ln(predicted/measured)`.
pub const CALIBRATION_SIGMA: f64 = 0.05;

/// A calibration fitted on some measured cases.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fitted {
    /// The fitted values with standard errors (from `(JᵀJ)⁻¹` scaled by
    /// `χ²/dof`).
    pub calibration: Calibration,
    /// `Σ r²` at the fit.
    pub chi2: f64,
    /// Cases times two, less the parameters.
    pub dof: usize,
    /// Model evaluations (each a steady solve per case).
    pub evaluations: usize,
}

/// Residuals `ln(predicted/measured)/σ` of descent and rotation for each
/// case; a case without an upright autorotation counts 1e3.
fn residuals(ds: &DataSet, cases: &[MeasuredCase], cal: &Calibration) -> Vec<f64> {
    cases
        .par_iter()
        .flat_map_iter(|c| {
            let p = (ds.build)(&c.values, cal)
                .and_then(|cfg| predict_case(&cfg))
                .unwrap_or_else(|_| Prediction::none());
            let r = |pred: f64, meas: f64| {
                let v = (pred / meas).ln() / CALIBRATION_SIGMA;
                if v.is_finite() && p.outcome == "autorotating" {
                    v
                } else {
                    1e3
                }
            };
            [
                r(p.descent_m_s, c.descent.0),
                r(p.rotation_hz, c.rotation.0),
            ]
        })
        .collect()
}

/// Fits the calibration's parameters (starting from `start`) to the
/// measured cases by Gauss–Newton with a Levenberg damping on central
/// differences; `progress(iteration, chi2)` after each step.
pub fn calibrate(
    ds: &DataSet,
    cases: &[MeasuredCase],
    start: &Calibration,
    progress: &(dyn Fn(usize, f64) + Sync),
) -> Result<Fitted> {
    let n = start.params.len();
    let m = 2 * cases.len();
    if m <= n {
        return Err(Error::Request(format!(
            "{} measured cases cannot fit {n} parameters",
            cases.len()
        )));
    }
    let mut p: Vec<f64> = start.params.iter().map(|q| q.1).collect();
    let mut evaluations = 0;
    let mut eval = |p: &[f64]| {
        evaluations += 1;
        residuals(ds, cases, &start.with(p))
    };
    let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    let mut r = eval(&p);
    let mut c = cost(&r);
    let mut lambda = 1e-3;
    let jac = |p: &[f64], eval: &mut dyn FnMut(&[f64]) -> Vec<f64>| {
        let mut j = nalgebra::DMatrix::<f64>::zeros(m, n);
        for k in 0..n {
            let h = 1e-4 * p[k].abs().max(1e-2);
            let (mut a, mut b) = (p.to_vec(), p.to_vec());
            a[k] += h;
            b[k] -= h;
            let (ra, rb) = (eval(&a), eval(&b));
            for i in 0..m {
                j[(i, k)] = (ra[i] - rb[i]) / (2.0 * h);
            }
        }
        j
    };
    for it in 0..30 {
        let j = jac(&p, &mut eval);
        let rv = nalgebra::DVector::from_vec(r.clone());
        let jtj = j.transpose() * &j;
        let g = j.transpose() * rv;
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] *= 1.0 + lambda;
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = p.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
            let rt = eval(&trial);
            let ct = cost(&rt);
            if ct < c {
                let done = (c - ct) < 1e-4 * c;
                p = trial;
                r = rt;
                c = ct;
                lambda = (lambda / 10.0).max(1e-9);
                improved = !done;
                break;
            }
            lambda *= 10.0;
        }
        progress(it + 1, c);
        if !improved {
            break;
        }
    }
    let j = jac(&p, &mut eval);
    let dof = m - n;
    let scale = c / dof as f64;
    let cov = (j.transpose() * &j).try_inverse().ok_or_else(|| {
        Error::Numerical(
            "the calibrated parameters are not identifiable from these cases (JᵀJ is singular)"
                .into(),
        )
    })?;
    let params = start
        .params
        .iter()
        .enumerate()
        .map(|(k, q)| (q.0.clone(), p[k], (cov[(k, k)] * scale).max(0.0).sqrt()))
        .collect();
    Ok(Fitted {
        calibration: Calibration { params },
        chi2: c,
        dof,
        evaluations,
    })
}
