//! The seed's steady autorotation as a continuation problem: the parameters
//! (any numeric key, or the inertia homotopy), finding a start point,
//! following a range, and the branch files (`branch.csv`, `continuation.json`).

use super::*;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::model::seed::Seed;
use crate::stability::steady::{self, Equilibrium, X};
use nalgebra::{Complex, DVector, Matrix3};
use serde::Serialize;
use std::cell::RefCell;
use std::rc::Rc;

/// What a seed's continuation parameter is.
#[derive(Debug, Clone)]
pub enum Param {
    /// A numeric configuration key.
    Key {
        /// The base configuration.
        base: Box<Config>,
        /// The key path.
        key: String,
    },
    /// `I(s) = (1 − s) I_0 + s I_1` in B axes, everything else of `seed`.
    Homotopy {
        /// The seed at `s = 0` (its CG and geometry are kept).
        seed: Box<Seed>,
        /// Inertia at `s = 0`.
        i0: Matrix3<f64>,
        /// Inertia at `s = 1`.
        i1: Matrix3<f64>,
    },
}

impl Param {
    /// The seed at parameter `p`.
    pub fn seed(&self, p: f64) -> Result<Seed> {
        match self {
            Param::Key { base, key } => Seed::from_config(&base.with_number(key, p)?),
            Param::Homotopy { seed, i0, i1 } => Ok(seed.with_inertia(i0 * (1.0 - p) + i1 * p)),
        }
    }

    /// The SI scale at parameter `p`, when the case has `[units]` (a
    /// measured seed always; the homotopy has none).
    pub fn units(&self, p: f64) -> Option<crate::config::UnitsConfig> {
        match self {
            Param::Key { base, key } => base.with_number(key, p).ok()?.units,
            Param::Homotopy { .. } => None,
        }
    }

    /// A short name for output (`s` for the homotopy).
    pub fn name(&self) -> String {
        match self {
            Param::Key { key, .. } => key.clone(),
            Param::Homotopy { .. } => "s".into(),
        }
    }
}

/// The seed's steady autorotation as a continuation problem.
pub struct SeedProblem {
    /// The parameter.
    pub param: Param,
    cache: RefCell<Vec<(u64, Rc<Seed>)>>,
}

impl SeedProblem {
    /// A problem over `param`.
    pub fn new(param: Param) -> SeedProblem {
        SeedProblem {
            param,
            cache: RefCell::new(Vec::new()),
        }
    }

    /// The (cached) seed at `p`.
    pub fn seed(&self, p: f64) -> Result<Rc<Seed>> {
        let key = p.to_bits();
        if let Some((_, s)) = self.cache.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
        let s = Rc::new(self.param.seed(p)?);
        let mut c = self.cache.borrow_mut();
        if c.len() >= 6 {
            c.remove(0);
        }
        c.push((key, s.clone()));
        Ok(s)
    }
}

pub(crate) fn to_x(x: &DVector<f64>) -> X {
    X::from_column_slice(x.as_slice())
}

impl Problem for SeedProblem {
    fn dim(&self) -> usize {
        6
    }
    fn param_name(&self) -> String {
        self.param.name()
    }
    fn residual(&self, x: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
        let seed = self.seed(p)?;
        let r = steady::residual(&seed, &to_x(x));
        Ok(DVector::from_column_slice(r.as_slice()))
    }
    fn eigenvalues(&self, x: &DVector<f64>, p: f64) -> Result<Vec<Complex<f64>>> {
        let seed = self.seed(p)?;
        let eq = Equilibrium {
            x: to_x(x),
            residual: 0.0,
            iterations: 0,
        };
        Ok(steady::stability(&seed, &eq)
            .eigenvalues
            .iter()
            .map(|e| Complex::new(e[0], e[1]))
            .collect())
    }
}

/// Where to start a branch in `[start, stop]`: `start` itself when it has
/// a stable steady autorotation, else the first of `tries` evenly spaced
/// values that has a stable one, else the first that has any (a
/// simulation of the case provides each guess). Several branches can
/// coexist; the stable one is the one that matters for autorotation.
pub fn find_start(
    prob: &SeedProblem,
    cfg: &Config,
    start: f64,
    stop: f64,
    tries: usize,
) -> Result<(f64, Equilibrium)> {
    let mut last = None;
    let mut first_any: Option<(f64, Equilibrium)> = None;
    for k in 0..=tries.max(1) {
        let p = start + (stop - start) * k as f64 / tries.max(1) as f64;
        let seed = match prob.seed(p) {
            Ok(s) => s,
            Err(e) => {
                last = Some(e);
                continue;
            }
        };
        match steady::solve_case(&seed, cfg, 30.0) {
            Ok(eq) => {
                if steady::stability(&seed, &eq).stable {
                    return Ok((p, eq));
                }
                first_any.get_or_insert((p, eq));
            }
            Err(e) => last = Some(e),
        }
    }
    first_any.ok_or_else(|| {
        Error::Numerical(format!(
            "no steady autorotation anywhere in {} = {start}..{stop} ({} tries); the last attempt: {}",
            prob.param.name(),
            tries + 1,
            last.map_or_else(|| "no attempt".to_string(), |e| e.to_string())
        ))
    })
}

/// Continues over `[start, stop]`: from `start` if it has a steady
/// autorotation, otherwise from the first value inside the range that has
/// one, in both directions (the two halves joined, in parameter order at
/// the joint).
pub fn continue_range(
    prob: &SeedProblem,
    cfg: &Config,
    start: f64,
    stop: f64,
    opts: &Options,
) -> Result<Branch> {
    opts.validate()?;
    let (p0, eq) = find_start(prob, cfg, start, stop, 40)?;
    let forward = continue_branch(
        prob,
        &DVector::from_column_slice(eq.x.as_slice()),
        &Options {
            p_start: p0,
            p_stop: stop,
            ..*opts
        },
    )?;
    if p0 == start {
        return Ok(forward);
    }
    let backward = continue_branch(
        prob,
        &DVector::from_column_slice(eq.x.as_slice()),
        &Options {
            p_start: p0,
            p_stop: start,
            ..*opts
        },
    )?;
    // Backward branch reversed, then the forward one from its second point.
    let s_max = backward.points.last().map_or(0.0, |p| p.s);
    let mut points: Vec<BranchPoint> = backward
        .points
        .into_iter()
        .rev()
        .map(|mut p| {
            p.s = s_max - p.s;
            p.dp_ds = -p.dp_ds;
            if p.kind == PointKind::Start {
                p.kind = PointKind::Regular;
            } else if p.kind == PointKind::End {
                p.kind = PointKind::Start;
            }
            p
        })
        .collect();
    for mut p in forward.points.into_iter().skip(1) {
        p.s += s_max;
        points.push(p);
    }
    Ok(Branch {
        points,
        end_reason: format!(
            "started inside the range at {} = {p0} (none at {start}); towards {start}: {}; towards {stop}: {}",
            prob.param.name(),
            backward.end_reason,
            forward.end_reason
        ),
    })
}

/// Continues a seed's branch from a solved equilibrium.
pub fn continue_equilibrium(
    prob: &SeedProblem,
    eq: &Equilibrium,
    opts: &Options,
) -> Result<Branch> {
    continue_branch(prob, &DVector::from_column_slice(eq.x.as_slice()), opts)
}

/// Columns of `branch.csv`.
pub const BRANCH_COLUMNS: &[&str] = &[
    "index",
    "kind",
    "p",
    "s",
    "u_x",
    "u_y",
    "u_z",
    "omega",
    "beta_deg",
    "theta_deg",
    "w_d",
    "lambda",
    "r_gyration",
    "stable",
    "unstable",
    "lead_re",
    "lead_im",
    "dp_ds",
    // The length-free groups (MODEL §11.2) and, with [units], SI.
    "w_d_omega",
    "descent_factor",
    "w_m_s",
    "omega_rad_s",
];

/// A branch point's row.
pub fn branch_row(prob: &SeedProblem, i: usize, pt: &BranchPoint) -> Vec<String> {
    use crate::table::fmt_f64;
    let eq = Equilibrium {
        x: to_x(&pt.x),
        residual: 0.0,
        iterations: 0,
    };
    let seed = prob.seed(pt.p);
    let q = seed.as_ref().map(|s| eq.quantities(s));
    let lead = pt.lead();
    let mut row = vec![
        i.to_string(),
        pt.kind.as_str().to_string(),
        fmt_f64(pt.p),
        fmt_f64(pt.s),
    ];
    row.extend(pt.x.iter().take(4).map(|&v| fmt_f64(v)));
    row.push(fmt_f64(pt.x[4].to_degrees()));
    row.push(fmt_f64(pt.x[5].to_degrees()));
    match &q {
        Ok(q) => {
            row.push(fmt_f64(q.w_d));
            row.push(fmt_f64(q.lambda));
            row.push(fmt_f64(q.r_gyration));
        }
        Err(_) => row.extend((0..3).map(|_| String::new())),
    }
    row.push((pt.unstable == 0).to_string());
    row.push(pt.unstable.to_string());
    row.push(fmt_f64(lead.re));
    row.push(fmt_f64(lead.im));
    row.push(fmt_f64(pt.dp_ds));
    match (&q, &seed) {
        (Ok(q), Ok(seed)) => {
            let si = prob.param.units(pt.p);
            let opt = |v: Option<f64>| v.map_or(String::new(), fmt_f64);
            row.push(fmt_f64(q.w_d * q.omega));
            row.push(fmt_f64(seed.descent_factor(q.w_d)));
            row.push(opt(si.as_ref().map(|u| q.w_d * u.velocity_m_s())));
            row.push(opt(si.as_ref().map(|u| q.omega * u.rate_rad_s())));
        }
        _ => row.extend((0..4).map(|_| String::new())),
    }
    row
}

/// The JSON summary of a special point.
#[derive(Debug, Clone, Serialize)]
pub struct Special {
    /// `"fold"`, `"hopf"` or `"branch_point"`.
    #[serde(rename = "type")]
    pub kind: PointKind,
    /// Parameter value.
    pub p: f64,
    /// Steady quantities there.
    pub steady: Option<steady::Quantities>,
    /// The least-damped eigenvalue `[re, im]` there.
    pub lead_eigenvalue: [f64; 2],
}

/// Writes `branch.csv` and `continuation.json` into `dir` (the staging
/// folder of `target`) and returns the JSON summary (bifurcations listed
/// with their type and the parameter under its own name, `s` for the
/// homotopy).
pub fn write_outputs(
    dir: &std::path::Path,
    target: &std::path::Path,
    prob: &SeedProblem,
    branch: &Branch,
    range: (f64, f64),
    wall_s: f64,
    command: &str,
) -> Result<serde_json::Value> {
    branch_table(prob, branch).write(&dir.join("branch.csv"))?;
    let mut v = branch_summary(prob, branch, range, wall_s, command);
    v["branch_csv"] = serde_json::json!(target.join("branch.csv"));
    let path = dir.join("continuation.json");
    crate::folder::write_file(
        &path,
        serde_json::to_string_pretty(&v).expect("json") + "\n",
    )?;
    Ok(v)
}

/// The rows of `branch.csv`.
pub fn branch_table(prob: &SeedProblem, branch: &Branch) -> crate::table::Table {
    crate::table::Table {
        header: BRANCH_COLUMNS.iter().map(|c| c.to_string()).collect(),
        rows: branch
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| branch_row(prob, i, p))
            .collect(),
    }
}

/// What `continuation.json` says of a branch: its end, its bifurcations
/// with their type and the parameter under its own name (`s` for the
/// homotopy), and its stability as intervals of the parameter.
pub fn branch_summary(
    prob: &SeedProblem,
    branch: &Branch,
    range: (f64, f64),
    wall_s: f64,
    command: &str,
) -> serde_json::Value {
    let name = prob.param.name();
    let specials: Vec<serde_json::Value> = branch
        .bifurcations()
        .into_iter()
        .map(|pt| {
            let eq = Equilibrium {
                x: to_x(&pt.x),
                residual: 0.0,
                iterations: 0,
            };
            let q = prob.seed(pt.p).ok().map(|s| eq.quantities(&s));
            let lead = pt.lead();
            let mut m = serde_json::Map::new();
            m.insert("type".into(), serde_json::json!(pt.kind.as_str()));
            m.insert(name.clone(), serde_json::json!(pt.p));
            m.insert("p".into(), serde_json::json!(pt.p));
            m.insert("steady".into(), serde_json::to_value(q).unwrap_or_default());
            m.insert(
                "lead_eigenvalue".into(),
                serde_json::json!([lead.re, lead.im]),
            );
            m.insert("unstable_after".into(), serde_json::json!(pt.unstable));
            serde_json::Value::Object(m)
        })
        .collect();
    let segments: Vec<serde_json::Value> = stability_segments(&branch.points)
        .into_iter()
        .map(|(stable, from, to)| serde_json::json!({"stable": stable, "from": from, "to": to}))
        .collect();
    serde_json::json!({
        "command": command,
        "parameter": name,
        "range": [range.0, range.1],
        "points": branch.points.len(),
        "end": branch.end_reason,
        "bifurcations": specials,
        "stability_segments": segments,
        "wall_s": wall_s,
    })
}

/// Stability along a branch as intervals of the parameter, in branch order:
/// `(stable, from, to)`. The intervals meet: each begins where the one
/// before ended, so every part of the branch has a verdict however far apart
/// its computed points are. Where the verdict changes next to a located
/// bifurcation (fold, Hopf or branch point) the interval ends exactly there,
/// whichever side of it the located point's own verdict fell on; a change
/// with no located point between ends at the last point of the old verdict.
pub fn stability_segments(points: &[super::BranchPoint]) -> Vec<(bool, f64, f64)> {
    let special = |k: usize| {
        matches!(
            points[k].kind,
            PointKind::Fold | PointKind::Hopf | PointKind::BranchPoint
        )
    };
    let stable = |k: usize| points[k].unstable == 0;
    let mut segments = Vec::new();
    let Some(first) = points.first() else {
        return segments;
    };
    let mut from = first.p;
    let mut verdict = stable(0);
    for i in 1..points.len() {
        if stable(i) == verdict {
            continue;
        }
        let at = if special(i) {
            points[i].p
        } else {
            points[i - 1].p
        };
        segments.push((verdict, from, at));
        from = at;
        verdict = stable(i);
    }
    segments.push((verdict, from, points[points.len() - 1].p));
    segments
}

/// The inertia homotopy of a case: from its imposed inertia (`s = 0`) to
/// the exact inertia of its geometry (`s = 1`), CG and everything else
/// kept.
pub fn inertia_homotopy(cfg: &Config) -> Result<Param> {
    if cfg.mass.inertia == crate::config::InertiaSource::Geometry {
        return Err(Error::Request(
            "--homotopy thesis-inertia needs a case with imposed inertia (mass.inertia = \"principal\" or \"tensor\"), \
             such as the thesis preset; this case already uses the exact inertia"
                .into(),
        ));
    }
    let seed = Seed::from_config(cfg)?;
    let mut exact_cfg = cfg.clone();
    exact_cfg.mass.inertia = crate::config::InertiaSource::Geometry;
    let exact = Seed::from_config(&exact_cfg)?;
    Ok(Param::Homotopy {
        i0: seed.mass.inertia_b,
        i1: exact.mass.inertia_b,
        seed: Box::new(seed),
    })
}
