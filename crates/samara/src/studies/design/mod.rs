//! Design and calibration on the steady autorotation.
//!
//! [`optimize`] looks for the seed of a family (numeric keys within bounds)
//! with the best objective — the slowest descent, the fastest spin, the
//! longest flight — among those whose steady autorotation exists and is
//! stable with a margin, and that meet optional bounds on steady
//! quantities. It scans a coarse grid of the bounds (in parallel), then
//! refines from the best point with Nelder–Mead (`argmin`), the equilibrium
//! of each step warm-started from the one before; constraints enter as a
//! penalty that ranks every infeasible point behind every feasible one.
//!
//! [`fit`] is the inverse problem: the parameters (any numeric keys) whose
//! equilibrium matches measured steady values, by weighted least squares
//! with Levenberg–Marquardt (`levenberg-marquardt`), with standard errors
//! and correlations from the Jacobian at the solution.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::flight::analysis::Outcome;
use crate::flight::sim::{simulate, simulate_member, NoObserver};
use crate::model::seed::Seed;
use crate::stability::steady::{self, Equilibrium, Newton, Quantities, X};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Mutex;

mod fit;
mod optimize;
pub use fit::*;
pub use optimize::*;

/// A varied key and its bounds, `KEY=LO:HI`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bound {
    /// Configuration key path.
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Bound {
    /// Parses `KEY=LO:HI` (`LO < HI`, both finite).
    pub fn parse(spec: &str) -> Result<Bound> {
        let bad =
            |why: &str| Error::Request(format!("--bounds {spec}: {why} (expected KEY=LO:HI)"));
        let (key, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let (a, b) = range.split_once(':').ok_or_else(|| bad("no `:`"))?;
        let lo: f64 = a.trim().parse().map_err(|_| bad("LO is not a number"))?;
        let hi: f64 = b.trim().parse().map_err(|_| bad("HI is not a number"))?;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad("LO and HI must be finite with LO < HI"));
        }
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        Ok(Bound {
            key: key.to_string(),
            lo,
            hi,
        })
    }
}

/// A steady quantity an objective or a constraint is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Descent speed `w_d` [sqrt(g c)].
    WD,
    /// Spin `Ω` [sqrt(g/c)].
    Omega,
    /// Tip speed ratio `λ`.
    Lambda,
    /// Coning `β` [deg].
    BetaDeg,
    /// Pitch `θ` [deg].
    ThetaDeg,
    /// Radius of gyration `R_g` [c].
    RGyration,
    /// Flight time from `release.height` to the ground, simulated from rest.
    FlightTime,
    /// `w_d Ω` (= `w Ω / g`): free of the reference length (MODEL §11.2).
    WdOmega,
}

impl Quantity {
    /// Why a measured value of this quantity cannot be one of a seed's, in
    /// the units of MODEL §1 (`None` when it can be): a descent speed is
    /// positive, angles lie within ±180°, and no seed descends or spins a
    /// thousand times its scale (the thesis seed: `w_d` 2.8, `Ω` 1.4).
    pub fn implausible(self, v: f64) -> Option<&'static str> {
        const MOST: f64 = 1e3;
        match self {
            Quantity::WD if v <= 0.0 => Some("a descent speed is positive (downward)"),
            Quantity::RGyration if v < 0.0 => Some("a radius is not negative"),
            Quantity::BetaDeg | Quantity::ThetaDeg if v.abs() > 180.0 => {
                Some("an angle lies within -180..180 deg")
            }
            Quantity::WdOmega if v.abs() > MOST * MOST => {
                Some("beyond any seed's (at most 1e6 in the units of MODEL §1)")
            }
            Quantity::WD | Quantity::Omega | Quantity::Lambda | Quantity::RGyration
                if v.abs() > MOST =>
            {
                Some("beyond any seed's (at most 1000 in the units of MODEL §1)")
            }
            _ => None,
        }
    }
}

/// The quantities by name, as the command line writes them.
pub const QUANTITY_NAMES: &[(&str, Quantity)] = &[
    ("w_d", Quantity::WD),
    ("omega", Quantity::Omega),
    ("lambda", Quantity::Lambda),
    ("beta_deg", Quantity::BetaDeg),
    ("theta_deg", Quantity::ThetaDeg),
    ("r_gyration", Quantity::RGyration),
    ("flight_time", Quantity::FlightTime),
    ("w_d_omega", Quantity::WdOmega),
];

impl Quantity {
    /// By name (`w_d`, `omega`, `lambda`, `beta_deg`, `theta_deg`,
    /// `r_gyration`, `flight_time`, `w_d_omega`).
    pub fn parse(name: &str) -> Result<Quantity> {
        QUANTITY_NAMES
            .iter()
            .find(|(n, _)| *n == name.trim())
            .map(|(_, q)| *q)
            .ok_or_else(|| {
                Error::Request(format!(
                    "{name}: unknown quantity (known: {})",
                    QUANTITY_NAMES
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        QUANTITY_NAMES
            .iter()
            .find(|(_, q)| *q == self)
            .map_or("?", |(n, _)| n)
    }

    /// Its value at an equilibrium (`None` for the flight time).
    pub fn steady_value(self, q: &Quantities) -> Option<f64> {
        Some(match self {
            Quantity::WD => q.w_d,
            Quantity::Omega => q.omega,
            Quantity::Lambda => q.lambda,
            Quantity::BetaDeg => q.beta_deg,
            Quantity::ThetaDeg => q.theta_deg,
            Quantity::RGyration => q.r_gyration,
            Quantity::WdOmega => q.w_d * q.omega,
            Quantity::FlightTime => return None,
        })
    }
}

/// What is minimised: a quantity, or its negative (`-omega`: the fastest spin).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Objective {
    /// The quantity.
    pub quantity: Quantity,
    /// Maximise it instead (written with a leading `-`).
    pub maximize: bool,
}

impl Objective {
    /// `w_d` (minimise), `-omega` (maximise Ω), `-flight_time` (the longest flight), ...
    pub fn parse(spec: &str) -> Result<Objective> {
        let s = spec.trim();
        let (maximize, name) = match s.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, s),
        };
        Ok(Objective {
            quantity: Quantity::parse(name)
                .map_err(|e| Error::Request(format!("--objective {spec}: {e}")))?,
            maximize,
        })
    }

    /// As written on the command line.
    pub fn label(&self) -> String {
        format!(
            "{}{}",
            if self.maximize { "-" } else { "" },
            self.quantity.name()
        )
    }
}

/// A bound on a steady quantity, `beta_deg<30` or `omega>3`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Constraint {
    /// The quantity.
    pub quantity: Quantity,
    /// `true` for `<` (an upper bound), `false` for `>`.
    pub below: bool,
    /// The bound.
    pub value: f64,
}

impl Constraint {
    /// Parses `QUANTITY<VALUE` or `QUANTITY>VALUE`.
    pub fn parse(spec: &str) -> Result<Constraint> {
        let bad = |why: String| {
            Error::Request(format!(
                "--constraint {spec}: {why} (expected QUANTITY<VALUE or QUANTITY>VALUE)"
            ))
        };
        let (name, value, below) = match (spec.split_once('<'), spec.split_once('>')) {
            (Some((n, v)), None) => (n, v, true),
            (None, Some((n, v))) => (n, v, false),
            _ => return Err(bad("needs one `<` or `>`".into())),
        };
        let quantity = Quantity::parse(name).map_err(|e| bad(e.to_string()))?;
        if quantity == Quantity::FlightTime {
            return Err(bad("bounds are on steady quantities".into()));
        }
        let value: f64 = value
            .trim()
            .trim_start_matches('=')
            .parse()
            .map_err(|_| bad("VALUE is not a number".into()))?;
        if !value.is_finite() {
            return Err(bad("VALUE must be finite".into()));
        }
        Ok(Constraint {
            quantity,
            below,
            value,
        })
    }

    /// How far `v` is beyond the bound (0 when it is met).
    pub fn excess(&self, v: f64) -> f64 {
        if self.below {
            (v - self.value).max(0.0)
        } else {
            (self.value - v).max(0.0)
        }
    }
}

/// One evaluation of a point by the driver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// What is minimised (meaningful when feasible).
    pub cost: f64,
    /// How far the point is from feasible (0 when feasible).
    pub violation: f64,
}

/// A bounded minimisation problem for [`minimize`].
pub trait Problem: Sync {
    /// What the driver keeps of each evaluation besides its score.
    type Detail: Clone + Send;
    /// The bounds of each variable.
    fn bounds(&self) -> Vec<(f64, f64)>;
    /// Scores a point inside the bounds; `sequential` is true for the
    /// refinement steps, which may warm-start from the step before.
    fn evaluate(&self, x: &[f64], sequential: bool) -> (Score, Self::Detail);
}

/// How [`minimize`] searches.
#[derive(Debug, Clone, Copy)]
pub struct Search {
    /// Grid points per variable of the start scan (0: by dimension).
    pub scan: usize,
    /// Most refinement iterations (Nelder–Mead).
    pub max_iters: u64,
    /// Stop when the simplex's costs spread less than this.
    pub tol: f64,
}

impl Default for Search {
    fn default() -> Search {
        Search {
            scan: 0,
            max_iters: 200,
            tol: 1e-10,
        }
    }
}

/// One recorded evaluation.
#[derive(Debug, Clone)]
pub struct Trial<D> {
    /// The point.
    pub x: Vec<f64>,
    /// `scan` or `refine`.
    pub stage: &'static str,
    /// Its score.
    pub score: Score,
    /// What the problem kept.
    pub detail: D,
}

/// What [`minimize`] found.
#[derive(Debug, Clone)]
pub struct Minimum<D> {
    /// Every evaluation, in order.
    pub trace: Vec<Trial<D>>,
    /// Index in `trace` of the best point (the best feasible one, or the
    /// least infeasible when none is feasible).
    pub best: usize,
    /// Whether the best point is feasible.
    pub feasible: bool,
    /// Points of the start scan per variable.
    pub scan: usize,
    /// Why the refinement stopped.
    pub termination: String,
}

fn better(a: &Score, b: &Score) -> bool {
    match (a.violation == 0.0, b.violation == 0.0) {
        (true, true) => a.cost < b.cost,
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.violation < b.violation,
    }
}

/// Weight of the constraint violation in the refinement's cost.
const PENALTY: f64 = 1e3;

struct Penalized<'a, P: Problem> {
    problem: &'a P,
    bounds: Vec<(f64, f64)>,
    /// A cost worse than every feasible cost seen in the scan.
    worst: f64,
    trace: &'a Mutex<Vec<Trial<P::Detail>>>,
}

impl<P: Problem> Penalized<'_, P> {
    fn to_x(&self, u: &[f64]) -> (Vec<f64>, f64) {
        let mut outside = 0.0;
        let x = u
            .iter()
            .zip(&self.bounds)
            .map(|(&ui, &(lo, hi))| {
                outside += (ui - ui.clamp(0.0, 1.0)).abs();
                lo + ui.clamp(0.0, 1.0) * (hi - lo)
            })
            .collect();
        (x, outside)
    }
}

impl<P: Problem> argmin::core::CostFunction for Penalized<'_, P> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let (x, outside) = self.to_x(u);
        let (score, detail) = self.problem.evaluate(&x, true);
        if let Ok(mut t) = self.trace.lock() {
            t.push(Trial {
                x,
                stage: "refine",
                score,
                detail,
            });
        }
        // An exact (L1) penalty where the cost is known, continuous across
        // the frontier so that the simplex can slide along it; a point with
        // no cost at all (no equilibrium) ranks behind every other.
        let f = if score.cost.is_finite() {
            score.cost + PENALTY * score.violation
        } else {
            self.worst + 1.0 + PENALTY * score.violation.min(1e6)
        };
        Ok(f + 1e3 * outside)
    }
}

/// Scans a grid of the bounds, then refines from its best point with
/// Nelder–Mead in coordinates scaled to the unit box.
pub fn minimize<P: Problem>(problem: &P, search: &Search) -> Result<Minimum<P::Detail>> {
    use argmin::core::{Executor, State};
    use argmin::solver::neldermead::NelderMead;
    let bounds = problem.bounds();
    let n = bounds.len();
    if n == 0 {
        return Err(Error::Request(
            "nothing to vary: give at least one --bounds KEY=LO:HI (optimize) or --free KEY (fit)"
                .into(),
        ));
    }
    let per = match search.scan {
        0 => match n {
            1 => 21,
            2 => 15,
            3 => 6,
            _ => 4,
        },
        s => s.max(2),
    };
    let total = per
        .checked_pow(n as u32)
        .filter(|&t| t <= 100_000)
        .ok_or_else(|| {
            Error::Request(format!(
                "a scan of {per}^{n} points is too many; vary fewer keys"
            ))
        })?;
    let grid = |i: usize| -> Vec<f64> {
        let mut rest = i;
        let mut u = vec![0.0; n];
        for k in (0..n).rev() {
            u[k] = (rest % per) as f64 / (per - 1) as f64;
            rest /= per;
        }
        u
    };
    let scan: Vec<Trial<P::Detail>> = (0..total)
        .into_par_iter()
        .map(|i| {
            let u = grid(i);
            let x: Vec<f64> = u
                .iter()
                .zip(&bounds)
                .map(|(&ui, &(lo, hi))| lo + ui * (hi - lo))
                .collect();
            let (score, detail) = problem.evaluate(&x, false);
            Trial {
                x,
                stage: "scan",
                score,
                detail,
            }
        })
        .collect();
    let start = (0..scan.len())
        .reduce(|a, b| {
            if better(&scan[b].score, &scan[a].score) {
                b
            } else {
                a
            }
        })
        .expect("the scan has points");
    let worst = scan
        .iter()
        .filter(|t| t.score.violation == 0.0 && t.score.cost.is_finite())
        .map(|t| t.score.cost)
        .fold(f64::NEG_INFINITY, f64::max);
    let worst = if worst.is_finite() { worst } else { 0.0 };
    let u0: Vec<f64> = scan[start]
        .x
        .iter()
        .zip(&bounds)
        .map(|(&x, &(lo, hi))| (x - lo) / (hi - lo))
        .collect();
    let trace = Mutex::new(scan);
    let mut termination = String::new();
    let mut u_start = u0;
    // Nelder–Mead, restarted twice from its best point with a smaller
    // simplex (a simplex can stall on a kink such as a frontier).
    for size in [1.0, 0.25, 0.0625] {
        let h = size / (per - 1) as f64;
        let mut simplex = vec![u_start.clone()];
        for k in 0..n {
            let mut v = u_start.clone();
            v[k] = if v[k] + h <= 1.0 { v[k] + h } else { v[k] - h };
            simplex.push(v);
        }
        let cost = Penalized {
            problem,
            bounds: bounds.clone(),
            worst,
            trace: &trace,
        };
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(search.tol)
            .map_err(|e| Error::Numerical(format!("Nelder-Mead: {e}")))?;
        let res = Executor::new(cost, solver)
            .configure(|s| s.max_iters(search.max_iters))
            .run()
            .map_err(|e| Error::Numerical(format!("Nelder-Mead: {e}")))?;
        termination = termination_text(res.state().get_termination_status(), search.max_iters);
        if let Some(p) = res.state().get_best_param() {
            u_start = p.iter().map(|v| v.clamp(0.0, 1.0)).collect();
        }
    }

    let trace = trace.into_inner().unwrap_or_default();
    let best = (0..trace.len())
        .reduce(|a, b| {
            if better(&trace[b].score, &trace[a].score) {
                b
            } else {
                a
            }
        })
        .expect("the trace has points");
    Ok(Minimum {
        feasible: trace[best].score.violation == 0.0,
        best,
        trace,
        scan: per,
        termination,
    })
}

/// The time simulation from rest that checks an optimum: its outcome and
/// its steady values beside the equilibrium's.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    /// `autorotating`, `not_autorotating` or `diverged`.
    pub outcome: String,
    /// Its steady values over the last revolution, when it autorotates.
    pub w_d: Option<f64>,
    /// See `w_d`.
    pub omega: Option<f64>,
    /// See `w_d`.
    pub beta_deg: Option<f64>,
    /// See `w_d`.
    pub theta_deg: Option<f64>,
    /// Whether it settles on the equilibrium (w_d and Ω within 1 %).
    pub reaches_equilibrium: bool,
}

/// Flies `cfg` from rest and compares with the equilibrium `q`.
pub fn verify(cfg: &Config, q: Option<&Quantities>) -> Result<Verification> {
    let seed = Seed::from_config(cfg)?;
    // Over enough spin periods of the equilibrium (MODEL §15.7).
    let cfg = &match q {
        Some(q) => crate::flight::sim::from_rest_config(cfg, q.omega).0,
        None => cfg.clone(),
    };
    let r = simulate(&seed, cfg, &mut NoObserver)?;
    let st = r
        .summary
        .steady
        .as_ref()
        .filter(|_| r.summary.outcome == Outcome::Autorotating);
    let close = |a: f64, b: f64| (a - b).abs() <= 0.01 * b.abs();
    Ok(Verification {
        outcome: r.summary.outcome.as_str().to_string(),
        w_d: st.map(|s| s.w_d),
        omega: st.map(|s| s.omega),
        beta_deg: st.map(|s| s.beta_deg),
        theta_deg: st.map(|s| s.theta_deg),
        reaches_equilibrium: match (st, q) {
            (Some(s), Some(q)) => close(s.w_d, q.w_d) && close(s.omega, q.omega),
            _ => false,
        },
    })
}

/// How the last Nelder–Mead round ended, in words.
fn termination_text(status: &argmin::core::TerminationStatus, max_iters: u64) -> String {
    use argmin::core::{TerminationReason as R, TerminationStatus as S};
    match status {
        S::Terminated(R::SolverConverged) => "converged".into(),
        S::Terminated(R::MaxItersReached) => {
            format!("stopped at the iteration limit (--max-iters {max_iters})")
        }
        S::Terminated(r) => r.text().to_lowercase(),
        S::NotTerminated => "not finished".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_bad_ones_are_named() {
        let b = Bound::parse("geometry.rod.dx=0:0.3").unwrap();
        assert_eq!((b.lo, b.hi), (0.0, 0.3));
        assert!(Bound::parse("x=1:0")
            .unwrap_err()
            .to_string()
            .contains("LO < HI"));
        let o = Objective::parse("-omega").unwrap();
        assert!(o.maximize && o.quantity == Quantity::Omega);
        assert!(Objective::parse("speed")
            .unwrap_err()
            .to_string()
            .contains("unknown quantity"));
        let c = Constraint::parse("beta_deg<30").unwrap();
        assert!(c.below && c.value == 30.0 && c.excess(31.0) == 1.0 && c.excess(20.0) == 0.0);
        assert!(Constraint::parse("beta_deg=30").is_err());
    }
}
