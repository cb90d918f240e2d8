//! `fit`: the parameters whose equilibrium matches measured steady values,
//! by weighted least squares (Levenberg–Marquardt), with standard errors,
//! correlations and identifiability, and its report (`fit.json`).

use super::*;

/// One measured steady value with its standard uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Target {
    /// The quantity.
    pub quantity: Quantity,
    /// Its measured value.
    pub value: f64,
    /// Its standard uncertainty (> 0).
    pub sigma: f64,
}

/// Uncertainties assumed for a row of the measured table, which gives
/// none: 5 % of `w_d` and `Ω` (so 7 % of `λ` and of `w_d Ω`), 2° on `β`
/// and `θ`.
pub const TABLE_SIGMA: (f64, f64) = (0.05, 2.0);

/// The targets of a row of the measured table (docs/MODEL.md §11.7),
/// found by species (`Acer rubrum`) or `species (source)`.
pub fn measured_targets(name: &str) -> Result<(String, Vec<Target>)> {
    use crate::model::measured::TABLE_3_1;
    // `Acer_rubrum` for a shell word.
    let want = name.trim().replace('_', " ").to_lowercase();
    let label = |m: &crate::model::measured::Measured| format!("{} ({})", m.species, m.source);
    let hits: Vec<_> = TABLE_3_1
        .iter()
        .filter(|m| m.species.to_lowercase() == want || label(m).to_lowercase() == want)
        .collect();
    let m = match hits.as_slice() {
        [m] => *m,
        [] => {
            return Err(Error::Request(format!(
                "--measured {name}: no such row; the measured table has: {}",
                TABLE_3_1.iter().map(label).collect::<Vec<_>>().join("; ")
            )))
        }
        many => {
            return Err(Error::Request(format!(
                "--measured {name}: several rows; name one of: {}",
                many.iter().map(|m| label(m)).collect::<Vec<_>>().join("; ")
            )))
        }
    };
    // Only the length-free groups (MODEL §11.2): the table's w_d and Ω are
    // each in a reference length of the source's own, so their product is
    // comparable and they are not.
    let (rel, deg) = TABLE_SIGMA;
    let wo = m.w_d * m.omega;
    let mut t = Vec::new();
    if let Some(l) = m.lambda {
        // λ = r_t Ω / w_d carries the errors of both.
        t.push(Target {
            quantity: Quantity::Lambda,
            value: l,
            sigma: rel * std::f64::consts::SQRT_2 * l,
        });
    }
    t.push(Target {
        quantity: Quantity::BetaDeg,
        value: m.beta_deg,
        sigma: deg,
    });
    if let Some(th) = m.theta_deg {
        // The table gives |θ|; the model's pitch is nose down (negative).
        t.push(Target {
            quantity: Quantity::ThetaDeg,
            value: -th.abs(),
            sigma: deg,
        });
    }
    t.push(Target {
        quantity: Quantity::WdOmega,
        value: wo,
        sigma: rel * std::f64::consts::SQRT_2 * wo,
    });
    Ok((label(m), t))
}

/// The smallest `sigma` a target may have, as a share of its value: the
/// steady solver converges the equilibrium to about 1e-10, so a narrower
/// uncertainty would weigh its round-off as data.
pub const SIGMA_RESOLUTION: f64 = 1e-9;

/// Reads targets from a CSV with the columns `quantity,value,sigma`.
pub fn targets_from_csv(path: &std::path::Path) -> Result<Vec<Target>> {
    let name = path.display();
    // A regular file under 1 MB; every row read, none dropped.
    let text = crate::config::read_input_file(path, 1_000_000)
        .map_err(|e| Error::Request(format!("{name}: {e}")))?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::Request(format!("{name}: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    let col = |c: &str| header.iter().position(|h| h == c);
    let (Some(iq), Some(iv), Some(is)) = (col("quantity"), col("value"), col("sigma")) else {
        return Err(Error::Request(format!(
            "{name}: the header must name the columns quantity,value,sigma"
        )));
    };
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            Error::Request(format!(
                "{name}: line {line}: not a row of quantity,value,sigma ({})",
                match e.kind() {
                    csv::ErrorKind::UnequalLengths {
                        expected_len, len, ..
                    } => format!("{len} fields where the header has {expected_len}"),
                    _ => e.to_string(),
                }
            ))
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        let q = Quantity::parse(rec.get(iq).unwrap_or(""))
            .map_err(|e| Error::Request(format!("{name}: line {line}: {e}")))?;
        if q == Quantity::FlightTime {
            return Err(Error::Request(format!(
                "{name}: line {line}: a fit is to steady quantities"
            )));
        }
        let num = |k: usize| rec.get(k).and_then(|c| c.parse::<f64>().ok());
        let value = num(iv).filter(|v| v.is_finite());
        let sigma = num(is).filter(|s| s.is_finite() && *s > 0.0);
        if let Some(v) = value {
            if let Some(why) = q.implausible(v) {
                return Err(Error::Request(format!(
                    "{name}: line {line}: {} = {}: {why}",
                    q.name(),
                    crate::table::fmt_f64(v)
                )));
            }
            if let Some(s) = sigma.filter(|s| *s < SIGMA_RESOLUTION * v.abs()) {
                return Err(Error::Request(format!(
                    "{name}: line {line}: sigma = {} is below {SIGMA_RESOLUTION:e} of the value, \
                     finer than the steady solver resolves the model: give the measurement's \
                     own uncertainty",
                    crate::table::fmt_f64(s)
                )));
            }
        }
        match (value, sigma) {
            (Some(value), Some(sigma)) => out.push(Target {
                quantity: q,
                value,
                sigma,
            }),
            _ => {
                return Err(Error::Request(format!(
                    "{name}: line {line}: value must be a number and sigma a number > 0"
                )))
            }
        }
    }
    if out.is_empty() {
        return Err(Error::Request(format!("{name}: no measured values")));
    }
    Ok(out)
}

/// A fitted calibration.
#[derive(Debug, Clone, Serialize)]
pub struct Fit {
    /// The free keys.
    pub keys: Vec<String>,
    /// Their starting values (the base case's).
    pub start: Vec<f64>,
    /// Their fitted values.
    pub values: Vec<f64>,
    /// Their standard errors, from `(JᵀJ)⁻¹` of the weighted residuals.
    pub std_errors: Vec<f64>,
    /// Their correlation matrix.
    pub correlations: Vec<Vec<f64>>,
    /// Per target: measured, fitted, sigma, normalised residual.
    pub residuals: Vec<FitResidual>,
    /// `Σ r²` of the normalised residuals.
    pub chi2: f64,
    /// Targets minus free parameters.
    pub dof: isize,
    /// Whether the fitted equilibrium is linearly stable.
    pub stable: bool,
    /// The fitted steady state.
    pub steady: Option<Quantities>,
    /// Equilibrium evaluations used.
    pub evaluations: usize,
    /// Why Levenberg–Marquardt stopped.
    pub termination: String,
}

/// One target's fit.
#[derive(Debug, Clone, Serialize)]
pub struct FitResidual {
    /// Quantity name.
    pub quantity: &'static str,
    /// Measured value.
    pub measured: f64,
    /// Its uncertainty.
    pub sigma: f64,
    /// Fitted model value.
    pub fitted: f64,
    /// `(fitted − measured)/sigma`.
    pub normalized: f64,
}

type LmVector = nalgebra_lm::DVector<f64>;
type LmMatrix = nalgebra_lm::DMatrix<f64>;

struct Calibration<'a> {
    base: &'a Config,
    keys: &'a [String],
    targets: &'a [Target],
    p: LmVector,
    warm: std::cell::Cell<Option<X>>,
    evaluations: std::cell::Cell<usize>,
    /// The best parameters evaluated, with their `Σ r²`.
    best: std::cell::RefCell<Option<(Vec<f64>, f64)>>,
}

/// The normalised residual given to a point without an equilibrium (or
/// with an invalid configuration): the step there is rejected.
const NO_EQUILIBRIUM: f64 = 1e3;

impl Calibration<'_> {
    fn model(&self, p: &[f64]) -> Option<(Vec<f64>, Quantities, Seed, Equilibrium)> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut cfg = self.base.clone();
        for (k, &v) in self.keys.iter().zip(p) {
            cfg = cfg.with_number(k, v).ok()?;
        }
        let seed = Seed::from_config(&cfg).ok()?;
        let eq = Design::equilibrium(&seed, &cfg, self.warm.get().as_ref()).ok()?;
        self.warm.set(Some(eq.x));
        let q = eq.quantities(&seed);
        let r = self
            .targets
            .iter()
            .map(|t| (t.quantity.steady_value(&q).unwrap_or(f64::NAN) - t.value) / t.sigma)
            .collect();
        Some((r, q, seed, eq))
    }
}

impl levenberg_marquardt::LeastSquaresProblem<f64, nalgebra_lm::Dyn, nalgebra_lm::Dyn>
    for Calibration<'_>
{
    type ResidualStorage = nalgebra_lm::VecStorage<f64, nalgebra_lm::Dyn, nalgebra_lm::U1>;
    type JacobianStorage = nalgebra_lm::VecStorage<f64, nalgebra_lm::Dyn, nalgebra_lm::Dyn>;
    type ParameterStorage = nalgebra_lm::VecStorage<f64, nalgebra_lm::Dyn, nalgebra_lm::U1>;

    fn set_params(&mut self, p: &LmVector) {
        self.p = p.clone();
    }
    fn params(&self) -> LmVector {
        self.p.clone()
    }
    fn residuals(&self) -> Option<LmVector> {
        let m = self.targets.len();
        let r = match self.model(self.p.as_slice()) {
            Some((r, ..)) if r.iter().all(|v| v.is_finite()) => r,
            _ => vec![NO_EQUILIBRIUM; m],
        };
        let cost: f64 = r.iter().map(|v| v * v).sum();
        let mut best = self.best.borrow_mut();
        if best.as_ref().is_none_or(|(_, c)| cost < *c) {
            *best = Some((self.p.as_slice().to_vec(), cost));
        }
        Some(LmVector::from_vec(r))
    }
    fn jacobian(&self) -> Option<LmMatrix> {
        let n = self.p.len();
        let m = self.targets.len();
        let mut j = LmMatrix::zeros(m, n);
        let warm = self.warm.get();
        let at = |p: &[f64]| {
            let r = self.model(p).map(|(r, ..)| r);
            self.warm.set(warm);
            r
        };
        // The residuals here, needed only for a one-sided difference.
        let r0 = std::cell::OnceCell::new();
        let here = || r0.get_or_init(|| at(self.p.as_slice())).clone();
        for k in 0..n {
            let h = 1e-6 * self.p[k].abs().max(1e-2);
            let mut plus = self.p.as_slice().to_vec();
            let mut minus = plus.clone();
            plus[k] += h;
            minus[k] -= h;
            // Central differences; one-sided next to a point without an
            // equilibrium (a bound of the polar, the edge of autorotation).
            let (a, b, d) = match (at(&plus), at(&minus)) {
                (Some(rp), Some(rm)) => (rp, rm, 2.0 * h),
                (Some(rp), None) => (rp, here()?, h),
                (None, Some(rm)) => (here()?, rm, h),
                (None, None) => return None,
            };
            for i in 0..m {
                j[(i, k)] = (a[i] - b[i]) / d;
            }
        }
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// Fits the free keys of `base` to the targets by weighted least squares
/// on the equilibrium.
pub fn fit(base: &Config, keys: &[String], targets: &[Target]) -> Result<Fit> {
    if keys.is_empty() {
        return Err(Error::Request(
            "--free: give at least one key to fit".into(),
        ));
    }
    if targets.is_empty() {
        return Err(Error::Request("no measured values to fit".into()));
    }
    if keys.len() > targets.len() {
        return Err(Error::Request(format!(
            "--free: {} parameters against {} measured values: the fit is under-determined \
             (its parameters cannot all be identified); free at most {} of {}",
            keys.len(),
            targets.len(),
            targets.len(),
            keys.join(", ")
        )));
    }
    crate::config::check_distinct("--free", keys, "parameter of the fit")?;
    for k in keys.iter() {
        base.check_continuous(k)
            .map_err(|e| Error::Request(format!("--free {e}")))?;
    }
    let start: Vec<f64> = keys
        .iter()
        .map(|k| {
            base.get_number(k).ok_or_else(|| {
                // A key the configuration does not have is named as such;
                // only an unset optional key is worth setting first.
                match base.with_number(k, 1.0) {
                    Err(Error::Config(m)) if m.contains("unknown key") => {
                        Error::Request(format!("--free {m}"))
                    }
                    _ => Error::Request(format!(
                        "--free {k}: not a number in this configuration (set it first, e.g. --set {k}=...)"
                    )),
                }
            })
        })
        .collect::<Result<_>>()?;
    for (k, &v) in keys.iter().zip(&start) {
        base.with_number(k, v)
            .map_err(|e| Error::Request(format!("--free {k}: {e}")))?;
    }
    let problem = Calibration {
        base,
        keys,
        targets,
        p: LmVector::from_vec(start.clone()),
        warm: std::cell::Cell::new(None),
        evaluations: std::cell::Cell::new(0),
        best: std::cell::RefCell::new(None),
    };
    if problem.model(&start).is_none() {
        return Err(Error::Numerical(
            "the starting case has no steady autorotation to fit from (samara steady finds none)"
                .into(),
        ));
    }
    let (mut problem, report) = levenberg_marquardt::LevenbergMarquardt::new()
        .with_patience(200)
        .minimize(problem);
    // Where the search ended, or the best point it saw if that is better
    // (it may stop on a rejected trial).
    let end: Vec<f64> = problem.p.iter().copied().collect();
    let at_end = problem.model(&end);
    let end_cost = at_end.as_ref().map_or(f64::INFINITY, |(r, ..)| {
        r.iter().map(|v| v * v).sum::<f64>()
    });
    let best = problem.best.borrow().clone();
    let (values, model) = match best {
        Some((p, c)) if c < end_cost => {
            let m = problem.model(&p);
            (p, m)
        }
        _ => (end, at_end),
    };
    problem.p = LmVector::from_vec(values.clone());
    let (r, q, seed, eq) = model.ok_or_else(|| {
        Error::Numerical("the fitted parameters have no steady autorotation".into())
    })?;
    let j = levenberg_marquardt::LeastSquaresProblem::jacobian(&problem)
        .ok_or_else(|| Error::Numerical("the Jacobian at the fit could not be computed".into()))?;
    // A key that moves none of the fitted quantities cannot be fitted:
    // named, rather than left to a singular matrix.
    for (k, key) in keys.iter().enumerate() {
        let scale = j.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if (0..j.nrows()).all(|i| j[(i, k)].abs() <= 1e-12 * scale.max(f64::MIN_POSITIVE)) {
            return Err(Error::Request(format!(
                "--free {key}: changes none of the measured quantities ({}) of this case, so the \
                 measurements cannot fix it; free another key",
                targets
                    .iter()
                    .map(|t| t.quantity.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    let jtj = j.transpose() * &j;
    let cov = jtj.clone().try_inverse().ok_or_else(|| {
        Error::Numerical(
            "the fitted parameters are not identifiable from these measurements (JᵀJ is singular); \
             free fewer keys or add measured quantities"
                .into(),
        )
    })?;
    let n = values.len();
    let se: Vec<f64> = (0..n).map(|k| cov[(k, k)].max(0.0).sqrt()).collect();
    let corr = (0..n)
        .map(|a| (0..n).map(|b| cov[(a, b)] / (se[a] * se[b])).collect())
        .collect();
    let st = steady::stability(&seed, &eq);
    Ok(Fit {
        keys: keys.to_vec(),
        start,
        std_errors: se,
        correlations: corr,
        residuals: targets
            .iter()
            .zip(&r)
            .map(|(t, &ri)| FitResidual {
                quantity: t.quantity.name(),
                measured: t.value,
                sigma: t.sigma,
                fitted: t.value + ri * t.sigma,
                normalized: ri,
            })
            .collect(),
        chi2: r.iter().map(|v| v * v).sum(),
        dof: targets.len() as isize - n as isize,
        stable: st.stable,
        steady: Some(q),
        evaluations: problem.evaluations.get(),
        termination: termination_text(&report.termination),
        values,
    })
}

/// How Levenberg–Marquardt ended, in words.
fn termination_text(t: &levenberg_marquardt::TerminationReason) -> String {
    use levenberg_marquardt::TerminationReason as T;
    match t {
        T::Converged {
            ftol: true,
            xtol: true,
        } => "converged (cost and step)".into(),
        T::Converged { ftol: true, .. } => "converged (the cost stopped falling)".into(),
        T::Converged { .. } => "converged (the step became negligible)".into(),
        T::ResidualsZero => "converged (every residual zero)".into(),
        T::Orthogonal => "converged (the residuals are orthogonal to the Jacobian)".into(),
        T::LostPatience => "stopped at the evaluation limit".into(),
        T::NoImprovementPossible(what) => format!("stopped: no improvement possible ({what})"),
        T::User(why) | T::Numerical(why) | T::WrongDimensions(why) => format!("failed: {why}"),
        T::NoParameters => "no free parameters".into(),
        T::NoResiduals => "no measured quantities".into(),
    }
}

/// A calibration with its check by simulation: `fit.json` as a value.
pub fn fit_report(
    base: &Config,
    keys: &[String],
    targets: &[Target],
    source: &str,
    command: &str,
) -> Result<(Fit, serde_json::Value)> {
    let clock = std::time::Instant::now();
    let f = fit(base, keys, targets)?;
    let wall = clock.elapsed().as_secs_f64();
    let mut cfg = base.clone();
    for (k, &v) in keys.iter().zip(&f.values) {
        cfg = cfg.with_number(k, v)?;
    }
    let check = verify(&cfg, f.steady.as_ref())?;
    let mut v = serde_json::to_value(&f).expect("fit serialises");
    v["command"] = serde_json::json!(command);
    v["case"] = serde_json::json!(base.case_name());
    v["measured"] = serde_json::json!(source);
    v["targets"] = serde_json::json!(targets);
    v["verification"] = serde_json::json!(check);
    v["wall_s"] = serde_json::json!(wall);
    Ok((f, v))
}
