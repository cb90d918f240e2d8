//! `optimize`: the seed of a family (numeric keys within bounds) with the
//! best objective among those whose steady autorotation is stable with a
//! margin — a [`Design`] is the [`Problem`] the search driver of
//! [`super`] minimises — and its report (`optimum.json`, `trace.csv`).

use super::*;

/// A seed-design problem: the base case, its varied keys, objective and
/// constraints.
#[derive(Debug)]
pub struct Design {
    /// The case the varied keys are set in.
    pub base: Config,
    /// The varied keys.
    pub vary: Vec<Bound>,
    /// What is minimised.
    pub objective: Objective,
    /// Bounds on steady quantities.
    pub constraints: Vec<Constraint>,
    /// Stable with margin: every eigenvalue has `Re λ < −margin`.
    pub margin: f64,
    warm: Mutex<Option<X>>,
}

/// What an evaluation of a design found.
#[derive(Debug, Clone, Default)]
pub struct DesignPoint {
    /// The steady quantities, when an equilibrium was found.
    pub steady: Option<Quantities>,
    /// The largest real part of the eigenvalues.
    pub max_re: Option<f64>,
    /// The objective quantity's value.
    pub value: Option<f64>,
    /// Why the point is infeasible (empty when it is feasible).
    pub note: String,
    /// The equilibrium's unknowns (to solve the point again exactly).
    pub x_eq: Option<X>,
}

impl Design {
    /// A checked design problem: every key sets to both its bounds, the
    /// flight time has a release height, the margin is a number >= 0.
    pub fn new(
        base: Config,
        vary: Vec<Bound>,
        objective: Objective,
        constraints: Vec<Constraint>,
        margin: f64,
    ) -> Result<Design> {
        if vary.is_empty() {
            return Err(Error::Request(
                "nothing to vary: give at least one --bounds KEY=LO:HI".into(),
            ));
        }
        // Eigenvalues are of order one in the units of MODEL §1 (the
        // thesis seed's least damped: -0.05): a margin beyond 1000 asks for
        // a damping no seed has.
        if !(margin.is_finite() && (0.0..=1000.0).contains(&margin)) {
            return Err(Error::Request(format!(
                "--stability-margin {}: must lie in 0..=1000 (eigenvalues are of order 1 in the \
                 units of MODEL §1)",
                if margin.is_finite() {
                    crate::table::fmt_f64(margin)
                } else {
                    margin.to_string()
                }
            )));
        }
        let keys: Vec<&str> = vary.iter().map(|b| b.key.as_str()).collect();
        crate::config::check_distinct("--bounds", &keys, "dimension of the search")?;
        for b in &vary {
            base.check_continuous(&b.key)
                .map_err(|e| Error::Request(format!("--bounds {}", e)))?;
            for v in [b.lo, b.hi] {
                base.with_number(&b.key, v).map_err(|e| match e {
                    Error::Config(m) => Error::Request(format!("--bounds {}: {m}", b.key)),
                    other => other,
                })?;
            }
        }
        if objective.quantity == Quantity::FlightTime && base.release_height().is_none() {
            return Err(Error::invalid(
                "release.height",
                "unset",
                "the objective flight_time needs a release height (--set release.height=H)",
            ));
        }
        Ok(Design {
            base,
            vary,
            objective,
            constraints,
            margin,
            warm: Mutex::new(None),
        })
    }

    /// The configuration of a point.
    pub fn config(&self, x: &[f64]) -> Result<Config> {
        let mut cfg = self.base.clone();
        for (b, &v) in self.vary.iter().zip(x) {
            cfg = cfg.with_number(&b.key, v)?;
        }
        Ok(cfg)
    }

    /// The equilibrium of a point: Newton from `warm` (the last step's),
    /// else from a short simulation, as `samara steady` finds it.
    pub fn equilibrium(seed: &Seed, cfg: &Config, warm: Option<&X>) -> Result<Equilibrium> {
        if let Some(g) = warm {
            if let Ok(eq) = steady::solve(seed, g, &Newton::default()) {
                return Ok(eq);
            }
        }
        steady::solve_case(seed, cfg, 30.0)
    }
}

impl Problem for Design {
    type Detail = DesignPoint;
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.vary.iter().map(|b| (b.lo, b.hi)).collect()
    }
    fn evaluate(&self, x: &[f64], sequential: bool) -> (Score, DesignPoint) {
        let fail = |note: String| {
            (
                Score {
                    cost: f64::INFINITY,
                    violation: 1e3,
                },
                DesignPoint {
                    note,
                    ..Default::default()
                },
            )
        };
        let cfg = match self.config(x) {
            Ok(c) => c,
            Err(e) => return fail(format!("invalid: {e}")),
        };
        let seed = match Seed::from_config(&cfg) {
            Ok(s) => s,
            Err(e) => return fail(format!("invalid: {e}")),
        };
        let warm = if sequential {
            self.warm.lock().ok().and_then(|w| *w)
        } else {
            None
        };
        let eq = match Design::equilibrium(&seed, &cfg, warm.as_ref()) {
            Ok(eq) => eq,
            Err(e) => return fail(format!("no equilibrium: {e}")),
        };
        if sequential {
            if let Ok(mut w) = self.warm.lock() {
                *w = Some(eq.x);
            }
        }
        let q = eq.quantities(&seed);
        let st = steady::stability(&seed, &eq);
        let max_re = st.eigenvalues.first().map_or(f64::NAN, |e| e[0]);
        let mut violation = (max_re + self.margin).max(0.0);
        let mut notes = Vec::new();
        if max_re >= -self.margin {
            notes.push(format!(
                "max Re(lambda) = {max_re:.5} >= -{}",
                crate::table::fmt_f64(self.margin)
            ));
            // Exactly on the margin still counts as violating it.
            violation = violation.max(1e-12);
        }
        // Equilibria spinning against the seed's own sense, upside down
        // (|θ| > 90°) or coned beyond the limit at which a flight counts as
        // tumbling are other branches, not the autorotation a dropped
        // seed falls into: the same solver finds them, so they are refused.
        if q.omega <= 0.0 || q.omega.is_nan() {
            violation += q.omega.abs().max(1e-12);
            notes.push(format!(
                "Omega = {:.4} <= 0: not the seed's autorotation",
                q.omega
            ));
        }
        if q.theta_deg.abs() >= 90.0 || q.theta_deg.is_nan() {
            violation += (q.theta_deg.abs() - 90.0).max(1e-12);
            notes.push(format!("theta = {:.2} deg: upside down", q.theta_deg));
        }
        let beta_max = crate::flight::analysis::coning_limit_deg(
            self.base.analysis.beta_max_deg,
            seed.geometry.rotor.dihedral,
        );
        if q.beta_deg.abs() >= beta_max || q.beta_deg.is_nan() {
            violation += (q.beta_deg.abs() - beta_max).max(1e-12);
            notes.push(format!(
                "|beta| = {:.2} deg >= {beta_max} deg: tumbling",
                q.beta_deg.abs()
            ));
        }
        for c in &self.constraints {
            let v = c.quantity.steady_value(&q).unwrap_or(f64::NAN);
            let e = c.excess(v);
            if e > 0.0 || !v.is_finite() {
                violation += if e.is_finite() { e } else { 1.0 };
                notes.push(format!(
                    "{} = {v:.4} not {} {}",
                    c.quantity.name(),
                    if c.below { "<" } else { ">" },
                    c.value
                ));
            }
        }
        let value = match self.objective.quantity {
            Quantity::FlightTime => simulate_member(&seed, &cfg, 0, &mut NoObserver)
                .ok()
                .and_then(|r| r.landing.map(|l| l.time)),
            other => other.steady_value(&q),
        };
        let cost = match value {
            Some(v) if self.objective.maximize => -v,
            Some(v) => v,
            None => {
                notes.push("the seed did not land by integrator.t_end".into());
                violation += 1.0;
                f64::INFINITY
            }
        };
        (
            Score { cost, violation },
            DesignPoint {
                steady: Some(q),
                max_re: Some(max_re),
                value,
                note: notes.join("; "),
                x_eq: Some(eq.x),
            },
        )
    }
}

/// The columns of `trace.csv` after the varied keys.
pub const TRACE_COLUMNS: &[&str] = &[
    "objective",
    "feasible",
    "violation",
    "w_d",
    "omega",
    "beta_deg",
    "theta_deg",
    "max_re",
    "note",
];

/// An optimisation's results: `optimum.json` and `trace.csv` as values.
#[derive(Debug, Clone)]
pub struct OptimizeReport {
    /// `optimum.json`.
    pub optimum: serde_json::Value,
    /// `trace.csv`: `index, stage`, the varied keys, [`TRACE_COLUMNS`].
    pub trace: crate::table::Table,
    /// Whether a feasible point was found.
    pub feasible: bool,
}

/// Runs [`minimize`] on a design and assembles what it found: the design,
/// its mass properties, its steady state and eigenvalues, the time
/// simulation from rest that checks it, and every evaluation.
pub fn optimize(design: &Design, search: &Search, command: &str) -> Result<OptimizeReport> {
    use crate::table::{fmt_f64, fmt_opt};
    let clock = std::time::Instant::now();
    let m = minimize(design, search)?;
    let wall = clock.elapsed().as_secs_f64();
    let best = &m.trace[m.best];
    let cfg = design.config(&best.x)?;
    let seed = Seed::from_config(&cfg)?;
    let (steady, verification) = match Design::equilibrium(&seed, &cfg, best.detail.x_eq.as_ref()) {
        Ok(eq) => {
            let r = crate::stability::steady::SteadyReport::new(&seed, &eq);
            let v = verify(&cfg, Some(&r.steady))?;
            (
                serde_json::to_value(&r).expect("report serialises"),
                Some(v),
            )
        }
        Err(e) => (
            serde_json::json!({ "found": false, "reason": e.to_string() }),
            None,
        ),
    };
    let design_values: serde_json::Map<String, serde_json::Value> = design
        .vary
        .iter()
        .zip(&best.x)
        .map(|(b, &v)| (b.key.clone(), serde_json::json!(v)))
        .collect();
    let optimum = serde_json::json!({
        "command": command,
        "case": design.base.case_name(),
        "objective": design.objective.label(),
        "vary": design.vary,
        "constraints": design.constraints,
        "stability_margin": design.margin,
        "feasible": m.feasible,
        "design": design_values,
        "objective_value": best.detail.value,
        "max_re": best.detail.max_re,
        "note": best.detail.note,
        "steady": steady,
        "mass": seed.mass.report(seed.geometry.r_n),
        "verification": verification,
        "evaluations": m.trace.len(),
        "scan_per_key": m.scan,
        "termination": m.termination,
        "wall_s": wall,
    });
    let mut header = vec!["index".to_string(), "stage".to_string()];
    header.extend(design.vary.iter().map(|b| b.key.clone()));
    header.extend(TRACE_COLUMNS.iter().map(|s| s.to_string()));
    let rows = m
        .trace
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let q = t.detail.steady.as_ref();
            let mut r = vec![i.to_string(), t.stage.to_string()];
            r.extend(t.x.iter().map(|v| fmt_f64(*v)));
            r.push(fmt_opt(t.detail.value));
            r.push((t.score.violation == 0.0).to_string());
            r.push(fmt_f64(t.score.violation));
            r.push(fmt_opt(q.map(|q| q.w_d)));
            r.push(fmt_opt(q.map(|q| q.omega)));
            r.push(fmt_opt(q.map(|q| q.beta_deg)));
            r.push(fmt_opt(q.map(|q| q.theta_deg)));
            r.push(fmt_opt(t.detail.max_re));
            r.push(t.detail.note.clone());
            r
        })
        .collect();
    Ok(OptimizeReport {
        optimum,
        trace: crate::table::Table { header, rows },
        feasible: m.feasible,
    })
}

impl OptimizeReport {
    /// Writes `optimum.json` and `trace.csv` into `dir`.
    pub fn write(&self, dir: &std::path::Path) -> Result<()> {
        self.trace.write(&dir.join("trace.csv"))?;
        let path = dir.join("optimum.json");
        crate::folder::write_file(
            &path,
            serde_json::to_string_pretty(&self.optimum).expect("json") + "\n",
        )
    }
}
