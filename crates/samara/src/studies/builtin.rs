//! The thesis's validation and parametric studies (MODEL §9), each a thin
//! definition over the sweep engine, with a text summary.

use crate::config::{Config, MethodKind};
use crate::error::{Error, Result};
use crate::flight::analysis::Outcome;
use crate::flight::dynamics::{Dynamics, State};
use crate::flight::integrate::{self, Control, End, Tolerances};
use crate::flight::sim::{simulate, NoObserver};
use crate::model::seed::Seed;
use crate::studies::engine::{Axis, Evaluator, Sweep, SweepOptions, SweepOutcome};
use crate::studies::evaluate::Simulate;
use crate::table::{fmt_f64, Table};
use std::fmt::Write as _;
use std::path::Path;

/// The built-in studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Study {
    /// Error against time step, per integrator, with the fitted order.
    Timestep,
    /// Steady values against the strip count.
    Strips,
    /// Rod moved over the MODEL §9 grid (21 × 18), exact mass properties.
    RodPosition,
    /// Rod mass fraction 0–0.5 at constant total mass.
    RodMass,
    /// `rod-position` and `rod-mass` with the CG fixed at its base value.
    FixedCg,
    /// The principal-axis angle varied with moments and CG held.
    Gamma,
}

/// Names, in the order they are listed.
pub const STUDIES: &[&str] = &[
    "timestep",
    "strips",
    "rod-position",
    "rod-mass",
    "fixed-cg",
    "gamma",
];

impl Study {
    /// Parses a study name.
    pub fn from_name(name: &str) -> Result<Study> {
        Ok(match name {
            "timestep" => Study::Timestep,
            "strips" => Study::Strips,
            "rod-position" => Study::RodPosition,
            "rod-mass" => Study::RodMass,
            "fixed-cg" => Study::FixedCg,
            "gamma" => Study::Gamma,
            other => {
                return Err(Error::Request(format!(
                    "unknown study `{other}` (known: {})",
                    STUDIES.join(", ")
                )))
            }
        })
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            Study::Timestep => "timestep",
            Study::Strips => "strips",
            Study::RodPosition => "rod-position",
            Study::RodMass => "rod-mass",
            Study::FixedCg => "fixed-cg",
            Study::Gamma => "gamma",
        }
    }

    /// The preset used when the user gives neither a preset nor a file: the
    /// rod and inertia studies need mass properties that follow the
    /// geometry, so they start from `thesis-geometry`.
    pub fn default_preset(self) -> &'static str {
        match self {
            Study::Timestep | Study::Strips => "thesis",
            _ => "thesis-geometry",
        }
    }

    /// Settings the study makes unless the user's file or `--set` says
    /// otherwise.
    pub fn defaults(self) -> Vec<String> {
        match self {
            // A smooth polar, so the integrators show their order (the
            // default polar's jumps at 0°/90° cap it), and full-length runs.
            Study::Timestep => vec![
                "aero.polar=sinusoidal".into(),
                "analysis.stop_when_steady=false".into(),
            ],
            Study::Strips => vec!["analysis.stop_when_steady=false".into()],
            _ => vec!["analysis.stop_when_steady=true".into()],
        }
    }
}

/// What a study produced.
#[derive(Debug, Clone)]
pub struct StudyReport {
    /// The printed summary.
    pub text: String,
    /// The sweeps run (one, or two for `fixed-cg`), with their folders.
    pub sweeps: Vec<SweepOutcome>,
}

/// Runs a study on `base` into `dir` and leaves its summary in
/// `summary.txt` beside the results.
pub fn run(
    study: Study,
    base: &Config,
    dir: &Path,
    opts: &SweepOptions,
    command: &str,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyReport> {
    run_with(
        study,
        base,
        dir,
        opts,
        Simulate::default(),
        command,
        progress,
    )
}

/// [`run`] with the evaluator's options (`--steady`).
pub fn run_with(
    study: Study,
    base: &Config,
    dir: &Path,
    opts: &SweepOptions,
    sim: Simulate,
    command: &str,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyReport> {
    let report = run_inner(study, base, dir, opts, sim, command, progress)?;
    for o in &report.sweeps {
        let path = o.dir.join("summary.txt");
        let text = format!(
            "samara study {} (base preset {})\n{}",
            study.name(),
            base.preset,
            report.text
        );
        std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    }
    Ok(report)
}

fn run_inner(
    study: Study,
    base: &Config,
    dir: &Path,
    opts: &SweepOptions,
    sim: Simulate,
    command: &str,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<StudyReport> {
    let sweep = |name: &str, base: Config, axes: Vec<Axis>| Sweep {
        name: name.to_string(),
        base,
        axes,
        command: command.to_string(),
    };
    match study {
        Study::RodPosition => {
            let s = sweep("rod-position", base.clone(), rod_position_axes());
            let o = s.run(&sim, dir, opts, progress)?;
            let text = summarize_2d(&s, &o.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::RodMass => {
            let s = sweep("rod-mass", base.clone(), vec![rod_mass_axis()]);
            let o = s.run(&sim, dir, opts, progress)?;
            let text = summarize_1d(
                &o.table,
                "geometry.rod.mass_fraction",
                "rod mass fraction f",
            );
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::FixedCg => {
            let fixed = with_fixed_cg(base)?;
            let s1 = sweep("fixed-cg/rod-position", fixed.clone(), rod_position_axes());
            let o1 = s1.run(&sim, &dir.join("rod-position"), opts, progress)?;
            let s2 = sweep("fixed-cg/rod-mass", fixed.clone(), vec![rod_mass_axis()]);
            let o2 = s2.run(&sim, &dir.join("rod-mass"), opts, progress)?;
            let mut text = format!(
                "CG fixed at (x_G, y_G) = ({:.6}, {:.6}) for every point; only the inertia follows the rod.\n\n",
                fixed.mass.cg_x, fixed.mass.cg_y
            );
            text += "rod position:\n";
            text += &summarize_2d(&s1, &o1.table);
            text += "\nrod mass:\n";
            text += &summarize_1d(
                &o2.table,
                "geometry.rod.mass_fraction",
                "rod mass fraction f",
            );
            Ok(StudyReport {
                text,
                sweeps: vec![o1, o2],
            })
        }
        Study::Gamma => {
            let seed = Seed::from_config(base)?;
            let p = seed.mass.principal;
            let held = with_fixed_cg(base)?.with_overrides(&[
                "mass.inertia=principal".to_string(),
                format!("mass.principal.I_px={}", p.i_px),
                format!("mass.principal.I_py={}", p.i_py),
                format!("mass.principal.I_pz={}", p.i_pz),
            ])?;
            let axis = Axis::numbers(
                "mass.principal.gamma_deg",
                (0..=25).map(|k| -5.0 + k as f64),
            );
            let s = sweep("gamma", held, vec![axis]);
            let o = s.run(&sim, dir, opts, progress)?;
            let mut text = format!(
                "principal moments held at I_px = {:.7}, I_py = {:.7}, I_pz = {:.7}, CG at ({:.6}, {:.6}); base gamma = {:.3} deg\n",
                p.i_px, p.i_py, p.i_pz, seed.mass.cg_c.x, seed.mass.cg_c.y, p.gamma_deg
            );
            text += &summarize_1d(&o.table, "mass.principal.gamma_deg", "gamma [deg]");
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::Strips => {
            let axis = Axis::numbers(
                "aero.strips",
                [
                    10.0, 20.0, 25.0, 40.0, 50.0, 80.0, 100.0, 200.0, 400.0, 800.0,
                ],
            );
            let s = sweep("strips", base.clone(), vec![axis]);
            let o = s.run(&sim, dir, opts, progress)?;
            let text = summarize_strips(&o.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
        Study::Timestep => {
            let ev = TimestepEval::new(base)?;
            let axes = vec![
                Axis::words("integrator.method", &["ab4", "rk4", "dp5"]),
                Axis::numbers("integrator.dt", TIMESTEPS.iter().copied()),
            ];
            let s = sweep("timestep", base.clone(), axes);
            let o = s.run(&ev, dir, opts, progress)?;
            let text = summarize_timestep(&o.table);
            Ok(StudyReport {
                text,
                sweeps: vec![o],
            })
        }
    }
}

/// MODEL §9: `Δx ∈ [0, 0.30]` step 0.015 (21), `Δy ∈ [0, 0.425]` step 0.025 (18).
pub fn rod_position_axes() -> Vec<Axis> {
    vec![
        Axis::numbers("geometry.rod.dx", (0..21).map(|i| 0.015 * i as f64)),
        Axis::numbers("geometry.rod.dy", (0..18).map(|j| 0.025 * j as f64)),
    ]
}

/// `f` from 0 to 0.5 in 41 points.
pub fn rod_mass_axis() -> Axis {
    Axis::numbers(
        "geometry.rod.mass_fraction",
        (0..41).map(|i| 0.0125 * i as f64),
    )
}

/// The base with its CG imposed at its own computed value.
pub fn with_fixed_cg(base: &Config) -> Result<Config> {
    let seed = Seed::from_config(base)?;
    base.with_overrides(&[
        "mass.cg=fixed".to_string(),
        format!("mass.cg_x={}", seed.mass.cg_c.x),
        format!("mass.cg_y={}", seed.mass.cg_c.y),
    ])
}

fn is_auto(t: &Table, r: usize) -> bool {
    t.text(r, "outcome") == Some(Outcome::Autorotating.as_str())
}

/// Counts of outcomes, one line.
pub fn summarize_counts(t: &Table) -> String {
    counts(t) + "\n"
}

fn counts(t: &Table) -> String {
    let n = t.rows.len();
    let count = |o: &str| (0..n).filter(|&r| t.text(r, "outcome") == Some(o)).count();
    format!(
        "{n} points: {} autorotating, {} not autorotating, {} diverged, {} invalid",
        count("autorotating"),
        count("not_autorotating"),
        count("diverged"),
        count("invalid")
    )
}

/// Minimum `w_d` and maximum `λ` among autorotating rows, described by `at`.
fn optima(t: &Table, at: &dyn Fn(usize) -> String) -> String {
    let auto: Vec<usize> = (0..t.rows.len()).filter(|&r| is_auto(t, r)).collect();
    let best = |key: &str, min: bool| {
        auto.iter()
            .filter_map(|&r| t.num(r, key).map(|v| (r, v)))
            .min_by(|a, b| {
                if min {
                    a.1.total_cmp(&b.1)
                } else {
                    b.1.total_cmp(&a.1)
                }
            })
    };
    let mut s = String::new();
    if let Some((r, v)) = best("w_d", true) {
        let _ = writeln!(s, "  slowest descent: w_d = {v:.4} at {}", at(r));
    }
    if let Some((r, v)) = best("lambda", false) {
        let _ = writeln!(s, "  highest tip speed ratio: lambda = {v:.4} at {}", at(r));
    }
    s
}

/// With `--steady`: how many autorotating points have a stable equilibrium,
/// and which do not.
fn summarize_stability(t: &Table, at: &dyn Fn(usize) -> String) -> String {
    if t.col("eq_stable").is_none() {
        return String::new();
    }
    let auto: Vec<usize> = (0..t.rows.len()).filter(|&r| is_auto(t, r)).collect();
    let stable = auto
        .iter()
        .filter(|&&r| t.text(r, "eq_stable") == Some("true"))
        .count();
    let unstable: Vec<String> = auto
        .iter()
        .filter(|&&r| t.text(r, "eq_stable") == Some("false"))
        .map(|&r| at(r))
        .collect();
    let missing = auto
        .iter()
        .filter(|&&r| t.text(r, "eq_status").is_some_and(|s| s != "converged"))
        .count();
    let mut s = format!(
        "  steady solver: of {} autorotating points, {stable} have a stable equilibrium, {} an unstable one, {missing} none found\n",
        auto.len(),
        unstable.len()
    );
    if !unstable.is_empty() {
        let shown: Vec<String> = unstable.iter().take(12).cloned().collect();
        s += &format!(
            "    unstable equilibrium although the simulation autorotates (a wobble or a slow divergence): {}{}\n",
            shown.join("; "),
            if unstable.len() > 12 { " …" } else { "" }
        );
    }
    s
}

/// Summary of a 1-D sweep: counts, the autorotating intervals, the optima.
pub fn summarize_1d(t: &Table, key: &str, label: &str) -> String {
    let mut s = counts(t) + "\n";
    let x = |r: usize| t.num(r, key).unwrap_or(f64::NAN);
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    for r in 0..t.rows.len() {
        if is_auto(t, r) {
            match intervals.last_mut() {
                Some(last) if r > 0 && is_auto(t, r - 1) => last.1 = x(r),
                _ => intervals.push((x(r), x(r))),
            }
        }
    }
    if intervals.is_empty() {
        let _ = writeln!(s, "  no autorotation anywhere in the sweep");
    } else {
        let list: Vec<String> = intervals
            .iter()
            .map(|(a, b)| format!("[{a}, {b}]"))
            .collect();
        let _ = writeln!(s, "  autorotating for {label} in {}", list.join(" ∪ "));
    }
    s + &optima(t, &|r| format!("{label} = {}", x(r)))
        + &summarize_stability(t, &|r| format!("{}", x(r)))
}

/// Summary of the rod-position grid: counts, the rearmost autorotating rod
/// position per spanwise row (the frontier), the Norberg line, the optima.
fn summarize_2d(sweep: &Sweep, t: &Table) -> String {
    let (kx, ky) = (&sweep.axes[0].key, &sweep.axes[1].key);
    let mut s = counts(t) + "\n";
    let ys: Vec<f64> = sweep.axes[1]
        .values
        .iter()
        .filter_map(|v| v.as_float())
        .collect();
    let mut any = false;
    let _ = writeln!(
        s,
        "  rearmost autorotating rod position (dx) for each spanwise shift dy:"
    );
    let mut line = String::new();
    for (j, y) in ys.iter().enumerate() {
        let rows: Vec<usize> = (0..t.rows.len())
            .filter(|&r| t.num(r, ky) == Some(*y))
            .collect();
        let auto: Vec<f64> = rows
            .iter()
            .filter(|&&r| is_auto(t, r))
            .filter_map(|&r| t.num(r, kx))
            .collect();
        let cellv = match auto.iter().copied().reduce(f64::max) {
            Some(m) => {
                any = true;
                format!("{m:.3}")
            }
            None => "none".into(),
        };
        let _ = write!(line, "    dy={y:.3}: {cellv}");
        if j % 3 == 2 {
            let _ = writeln!(s, "{line}");
            line.clear();
        }
    }
    if !line.is_empty() {
        let _ = writeln!(s, "{line}");
    }
    if !any {
        let _ = writeln!(s, "  no autorotation anywhere in the grid");
    }
    // Norberg (1973): stable autorotation needs the CG within 30 % of the
    // chord behind the leading edge, x_G + r_n <= 0.30 c.
    let all: Vec<f64> = (0..t.rows.len())
        .filter_map(|r| t.num(r, "norberg"))
        .collect();
    let constant = all.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-12);
    if constant && !all.is_empty() {
        let _ = writeln!(
            s,
            "  CG fixed: Norberg ratio (x_G + r_n)/c = {:.4} at every point",
            all[0]
        );
        return s + &optima(t, &|r| {
            format!(
                "dx = {}, dy = {}",
                t.num(r, kx).unwrap_or(f64::NAN),
                t.num(r, ky).unwrap_or(f64::NAN)
            )
        });
    }
    let norberg: Vec<f64> = (0..t.rows.len())
        .filter(|&r| t.num(r, ky) == Some(0.0))
        .filter_map(|r| Some((t.num(r, kx)?, t.num(r, "norberg")?)))
        .filter(|&(_, n)| n <= 0.30)
        .map(|(x, _)| x)
        .collect();
    if let Some(m) = norberg.iter().copied().reduce(f64::max) {
        let _ = writeln!(
            s,
            "  Norberg line (x_G + r_n = 0.30 c) at dy = 0: CG ahead of it up to dx = {m:.3}"
        );
    }
    s + &optima(t, &|r| {
        format!(
            "dx = {}, dy = {}",
            t.num(r, kx).unwrap_or(f64::NAN),
            t.num(r, ky).unwrap_or(f64::NAN)
        )
    })
}

fn summarize_strips(t: &Table) -> String {
    let mut s = counts(t) + "\n";
    let n = t.rows.len();
    let Some(reference) = (0..n).rev().find(|&r| is_auto(t, r)) else {
        return s + "  no autorotating point to compare\n";
    };
    let (rw, ro, rl) = (
        t.num(reference, "w_d").unwrap_or(f64::NAN),
        t.num(reference, "omega").unwrap_or(f64::NAN),
        t.num(reference, "lambda").unwrap_or(f64::NAN),
    );
    let _ = writeln!(
        s,
        "  reference N = {}: w_d = {rw:.6}, Omega = {ro:.6}, lambda = {rl:.6}",
        t.text(reference, "aero.strips").unwrap_or("?")
    );
    let _ = writeln!(
        s,
        "  {:>6} {:>10} {:>10} {:>10} {:>11} {:>11} {:>11}",
        "N", "w_d", "Omega", "lambda", "err w_d", "err Omega", "err lambda"
    );
    for r in 0..reference {
        if !is_auto(t, r) {
            let _ = writeln!(
                s,
                "  {:>6} {}",
                t.text(r, "aero.strips").unwrap_or("?"),
                t.text(r, "outcome").unwrap_or("")
            );
            continue;
        }
        let (w, o, l) = (
            t.num(r, "w_d").unwrap_or(f64::NAN),
            t.num(r, "omega").unwrap_or(f64::NAN),
            t.num(r, "lambda").unwrap_or(f64::NAN),
        );
        let _ = writeln!(
            s,
            "  {:>6} {w:>10.6} {o:>10.6} {l:>10.6} {:>11.2e} {:>11.2e} {:>11.2e}",
            t.text(r, "aero.strips").unwrap_or("?"),
            (w - rw).abs() / rw,
            (o - ro).abs() / ro,
            (l - rl).abs() / rl
        );
    }
    s
}

/// Time steps of the `timestep` study.
pub const TIMESTEPS: &[f64] = &[0.05, 0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125];

/// Time of the state comparison in the `timestep` study.
pub const T_COMPARE: f64 = 10.0;

/// Evaluator of the `timestep` study: at each (method, dt), the error of the
/// state at `t = 10` against an adaptive run at rtol 1e-12, and of the
/// steady `w_d` against an adaptive run at rtol 1e-12 sampled on the same
/// grid (so both share the averaging quadrature and only the integration
/// error remains).
pub struct TimestepEval {
    reference_state: nalgebra::SVector<f64, 13>,
}

/// Columns of the `timestep` study.
pub const TIMESTEP_COLUMNS: &[&str] = &[
    "outcome",
    "err_state_t10",
    "w_d",
    "w_d_reference",
    "err_w_d",
    "rhs_evals",
];

impl TimestepEval {
    /// Computes the reference state at `t = 10`.
    pub fn new(base: &Config) -> Result<TimestepEval> {
        let seed = Seed::from_config(base)?;
        let y = state_at(&seed, base, MethodKind::Adaptive, 0.01, 1e-12).ok_or_else(|| {
            Error::Numerical("the reference run of the timestep study diverged".into())
        })?;
        Ok(TimestepEval { reference_state: y })
    }
}

fn state_at(
    seed: &Seed,
    cfg: &Config,
    method: MethodKind,
    dt: f64,
    rtol: f64,
) -> Option<nalgebra::SVector<f64, 13>> {
    let sys = Dynamics::new(seed);
    let y0 = State::initial(&cfg.initial).ok()?.to_vec();
    let tol = Tolerances {
        rtol,
        atol: rtol * 1e-3,
    };
    let (end, p, _) = integrate::run(&sys, method, 0.0, y0, dt, T_COMPARE, tol, |_| {
        Control::Continue
    });
    (end == End::EndTime).then_some(p.y)
}

impl Evaluator for TimestepEval {
    fn name(&self) -> String {
        "timestep".into()
    }
    fn columns(&self) -> Vec<String> {
        TIMESTEP_COLUMNS.iter().map(|s| s.to_string()).collect()
    }
    fn evaluate(&self, cfg: Result<Config>) -> Vec<String> {
        let blank = |o: &str, why: String| {
            vec![
                o.to_string(),
                why,
                String::new(),
                String::new(),
                String::new(),
                String::new(),
            ]
        };
        let cfg = match cfg {
            Ok(c) => c,
            Err(e) => return blank("invalid", e.to_string()),
        };
        let seed = match Seed::from_config(&cfg) {
            Ok(s) => s,
            Err(e) => return blank("invalid", e.to_string()),
        };
        let ic = &cfg.integrator;
        let err_state = state_at(&seed, &cfg, ic.method, ic.dt, ic.rtol)
            .map(|y| (y - self.reference_state).norm() / self.reference_state.norm());
        let run = simulate(&seed, &cfg, &mut NoObserver);
        let mut ref_cfg = cfg.clone();
        ref_cfg.integrator.method = MethodKind::Adaptive;
        ref_cfg.integrator.rtol = 1e-12;
        ref_cfg.integrator.atol = 1e-15;
        let reference = simulate(&seed, &ref_cfg, &mut NoObserver);
        match (run, reference) {
            (Ok(r), Ok(rr)) => {
                let w = r.summary.steady.map(|s| s.w_d);
                let wr = rr.summary.steady.map(|s| s.w_d);
                let err_w = match (w, wr) {
                    (Some(a), Some(b)) => fmt_f64((a - b).abs() / b.abs()),
                    _ => String::new(),
                };
                vec![
                    r.summary.outcome.as_str().to_string(),
                    err_state.map_or_else(String::new, fmt_f64),
                    w.map_or_else(String::new, fmt_f64),
                    wr.map_or_else(String::new, fmt_f64),
                    err_w,
                    r.stats.rhs_evals.to_string(),
                ]
            }
            (Err(e), _) | (_, Err(e)) => blank("invalid", e.to_string()),
        }
    }
}

/// Least-squares slope of `ln err` against `ln dt`.
pub fn fitted_order(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(h, e)| *h > 0.0 && *e > 0.0 && e.is_finite())
        .map(|(h, e)| (h.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let den: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (den > 0.0).then(|| pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / den)
}

/// Errors above this are outside the asymptotic range of the fit; below
/// the floor they reach the reference's own accuracy.
const FIT_MAX: f64 = 1e-3;
const FIT_FLOOR: f64 = 1e-12;

/// The fitted orders per method, as `(method, order of the state error,
/// order of the steady w_d error)`.
pub fn timestep_orders(t: &Table) -> Vec<(String, Option<f64>, Option<f64>)> {
    let mut methods: Vec<String> = Vec::new();
    for r in 0..t.rows.len() {
        if let Some(m) = t.text(r, "integrator.method") {
            if !methods.iter().any(|x| x == m) {
                methods.push(m.to_string());
            }
        }
    }
    methods
        .into_iter()
        .map(|m| {
            let pick = |col: &str| {
                let pts: Vec<(f64, f64)> = (0..t.rows.len())
                    .filter(|&r| t.text(r, "integrator.method") == Some(m.as_str()))
                    .filter_map(|r| Some((t.num(r, "integrator.dt")?, t.num(r, col)?)))
                    .filter(|&(_, e)| e < FIT_MAX && e > FIT_FLOOR)
                    .collect();
                fitted_order(&pts)
            };
            let (a, b) = (pick("err_state_t10"), pick("err_w_d"));
            (m, a, b)
        })
        .collect()
}

fn summarize_timestep(t: &Table) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  error of the state at t = {T_COMPARE} and of the steady w_d against adaptive Dormand-Prince at rtol 1e-12"
    );
    let _ = writeln!(
        s,
        "  {:>9} {:>10} {:>14} {:>14}",
        "method", "dt", "err state", "err w_d"
    );
    for r in 0..t.rows.len() {
        let e = |c: &str| {
            t.num(r, c)
                .map_or_else(|| "-".to_string(), |v| format!("{v:.3e}"))
        };
        let _ = writeln!(
            s,
            "  {:>9} {:>10} {:>14} {:>14}{}",
            t.text(r, "integrator.method").unwrap_or(""),
            t.text(r, "integrator.dt").unwrap_or(""),
            e("err_state_t10"),
            e("err_w_d"),
            match t.text(r, "outcome") {
                Some("autorotating") | None => String::new(),
                Some(o) => format!("  ({o})"),
            }
        );
    }
    let _ = writeln!(
        s,
        "  fitted order (errors between {FIT_FLOOR:e} and {FIT_MAX:e}):"
    );
    for (m, a, b) in timestep_orders(t) {
        let f = |o: Option<f64>| o.map_or_else(|| "-".into(), |v| format!("{v:.2}"));
        let _ = writeln!(s, "    {m:>9}: state {}, steady w_d {}", f(a), f(b));
    }
    let _ = writeln!(
        s,
        "  (the thesis measured 1.16 with an Euler start; AB4 started by RK4 is 4th order)"
    );
    s
}
