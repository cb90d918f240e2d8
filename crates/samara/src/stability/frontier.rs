//! Two-parameter stability frontiers and regime maps.
//!
//! The frontier is traced by following boundaries with refinement: along
//! many lines of the plane (each key fixed in turn at evenly spaced values)
//! the equilibrium branch is continued in the other key, and every fold and
//! Hopf point where the steady autorotation gains or loses stability is
//! located by bisection along the branch to the continuation's tolerance
//! (1e-7 of the range). The points of each kind are then joined into
//! curves; their accuracy is the location tolerance along the line, their
//! resolution the line spacing.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::stability::continuation::{self, Options, Param, PointKind, SeedProblem};
use crate::stability::steady;
use crate::table::{fmt_f64, Table};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// Most lines per direction a frontier may trace (`--lines`).
pub const MAX_LINES: usize = 10_000;

/// One located frontier point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontierPoint {
    /// `fold`, `hopf` or `branch_point`.
    pub kind: PointKind,
    /// First key's value.
    pub p1: f64,
    /// Second key's value.
    pub p2: f64,
    /// Which key was continued (1 or 2); the other was fixed.
    pub along: u8,
    /// Whether the point bounds a stable part of its branch (a frontier of
    /// stable autorotation) rather than a bifurcation among unstable states.
    pub bounds_stable: bool,
    /// Which way along the continued key the stable part lies: `1` towards
    /// larger values, `-1` towards smaller, `0` when neither or both
    /// neighbours are stable.
    pub stable_side: i8,
    /// Steady quantities there.
    pub w_d: f64,
    /// Spin there.
    pub omega: f64,
    /// Coning there [deg].
    pub beta_deg: f64,
}

/// A frontier curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// Kind of its points.
    pub kind: PointKind,
    /// Points in order.
    pub points: Vec<(f64, f64)>,
}

/// A traced frontier.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frontier {
    /// First key.
    pub key1: String,
    /// Second key.
    pub key2: String,
    /// Range of the first key.
    pub range1: (f64, f64),
    /// Range of the second key.
    pub range2: (f64, f64),
    /// Every located point.
    pub points: Vec<FrontierPoint>,
    /// The stability frontier as curves (points that bound stable branches).
    pub curves: Vec<Curve>,
    /// Location tolerance along each line, in that line's key.
    pub tolerance: [f64; 2],
    /// Lines per direction.
    pub lines: usize,
}

/// The bifurcations of one line: `fixed` is the other key's value.
fn line_points(
    base: &Config,
    key: &str,
    range: (f64, f64),
    other: &str,
    fixed: f64,
    along: u8,
) -> Vec<FrontierPoint> {
    let Ok(cfg) = base.with_number(other, fixed) else {
        return Vec::new();
    };
    let prob = SeedProblem::new(Param::Key {
        base: Box::new(cfg.clone()),
        key: key.to_string(),
    });
    let mut opts = Options::new(range.0, range.1);
    opts.max_points = 600;
    let Ok(branch) = continuation::continue_range(&prob, &cfg, range.0, range.1, &opts) else {
        return Vec::new();
    };
    let pts = &branch.points;
    let mut out = Vec::new();
    for (i, pt) in pts.iter().enumerate() {
        if !matches!(
            pt.kind,
            PointKind::Fold | PointKind::Hopf | PointKind::BranchPoint
        ) {
            continue;
        }
        // Stable on either side along the branch?
        let before = pts[..i]
            .iter()
            .rev()
            .find(|q| q.kind == PointKind::Regular || q.kind == PointKind::Start);
        let after = pts[i + 1..]
            .iter()
            .find(|q| q.kind == PointKind::Regular || q.kind == PointKind::End);
        let (before, after) = (
            before.filter(|q| q.unstable == 0),
            after.filter(|q| q.unstable == 0),
        );
        let bounds_stable = before.is_some() || after.is_some();
        // The side in the key where the stable neighbour lies (at a fold
        // both neighbours lie on one side: the side where states exist).
        let side = |q: Option<&continuation::BranchPoint>| {
            q.map_or(0i8, |q| if q.p > pt.p { 1 } else { -1 })
        };
        let stable_side = match (side(before), side(after)) {
            (a, b) if a == b => a,
            (0, b) => b,
            (a, 0) => a,
            _ => 0,
        };
        let q = prob.seed(pt.p).ok().map(|s| {
            steady::Equilibrium {
                x: steady::X::from_column_slice(pt.x.as_slice()),
                residual: 0.0,
                iterations: 0,
            }
            .quantities(&s)
        });
        let (p1, p2) = if along == 1 {
            (pt.p, fixed)
        } else {
            (fixed, pt.p)
        };
        out.push(FrontierPoint {
            kind: pt.kind,
            p1,
            p2,
            along,
            bounds_stable,
            stable_side,
            w_d: q.map_or(f64::NAN, |q| q.w_d),
            omega: q.map_or(f64::NAN, |q| q.omega),
            beta_deg: q.map_or(f64::NAN, |q| q.beta_deg),
        });
    }
    out
}

/// Traces the stability frontier in the plane of `key1 ∈ range1` and
/// `key2 ∈ range2`, with `lines` lines in each direction, in parallel.
pub fn trace(
    base: &Config,
    key1: &str,
    range1: (f64, f64),
    key2: &str,
    range2: (f64, f64),
    lines: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Frontier> {
    for (k, r) in [(key1, range1), (key2, range2)] {
        base.with_number(k, r.0).map_err(|e| match e {
            Error::Config(m) => Error::Request(format!("--param {k}: {m}")),
            other => other,
        })?;
        if !(r.0.is_finite() && r.1.is_finite() && r.0 != r.1) {
            return Err(Error::Request(format!(
                "--param {k}={}:{}: the range must be finite and not empty",
                r.0, r.1
            )));
        }
    }
    if !(2..=MAX_LINES).contains(&lines) {
        return Err(Error::Request(format!(
            "--lines {lines}: must be in 2..={MAX_LINES} (each line is one continuation)"
        )));
    }
    let jobs: Vec<(u8, f64)> = (0..lines)
        .map(|j| {
            (
                1u8,
                range2.0 + (range2.1 - range2.0) * j as f64 / (lines - 1) as f64,
            )
        })
        .chain((0..lines).map(|j| {
            (
                2u8,
                range1.0 + (range1.1 - range1.0) * j as f64 / (lines - 1) as f64,
            )
        }))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = jobs.len();
    progress(0, total);
    let mut points: Vec<FrontierPoint> = jobs
        .par_iter()
        .flat_map_iter(|&(along, fixed)| {
            let pts = if along == 1 {
                line_points(base, key1, range1, key2, fixed, 1)
            } else {
                line_points(base, key2, range2, key1, fixed, 2)
            };
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(n, total);
            pts
        })
        .collect();
    points.sort_by(|a, b| {
        (a.along, a.p2, a.p1)
            .partial_cmp(&(b.along, b.p2, b.p1))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let curves = join_curves(&points, range1, range2, lines);
    Ok(Frontier {
        key1: key1.into(),
        key2: key2.into(),
        range1,
        range2,
        points,
        curves,
        tolerance: [
            1e-7 * (range1.1 - range1.0).abs(),
            1e-7 * (range2.1 - range2.0).abs(),
        ],
        lines,
    })
}

/// Joins frontier points of the same kind into curves by nearest-neighbour
/// chaining in coordinates scaled by the ranges (a gap of more than three
/// line spacings starts a new curve).
fn join_curves(
    points: &[FrontierPoint],
    r1: (f64, f64),
    r2: (f64, f64),
    lines: usize,
) -> Vec<Curve> {
    let (s1, s2) = ((r1.1 - r1.0).abs(), (r2.1 - r2.0).abs());
    let gap = 3.0 / (lines.max(2) - 1) as f64;
    let mut curves = Vec::new();
    for kind in [PointKind::Fold, PointKind::Hopf] {
        let mut left: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.kind == kind && p.bounds_stable)
            .map(|p| (p.p1, p.p2))
            .collect();
        // Drop near-duplicates found along both directions.
        left.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        left.dedup_by(|a, b| ((a.0 - b.0) / s1).hypot((a.1 - b.1) / s2) < 1e-4);
        let dist = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0) / s1).hypot((a.1 - b.1) / s2);
        while !left.is_empty() {
            // Start at an end: the point farthest from the centroid.
            let (cx, cy) = left
                .iter()
                .fold((0.0, 0.0), |acc, p| (acc.0 + p.0, acc.1 + p.1));
            let c = (cx / left.len() as f64, cy / left.len() as f64);
            let k0 = (0..left.len())
                .max_by(|&a, &b| dist(left[a], c).total_cmp(&dist(left[b], c)))
                .unwrap_or(0);
            let mut curve = vec![left.remove(k0)];
            loop {
                let last = *curve.last().expect("non-empty");
                let Some(k) = (0..left.len())
                    .min_by(|&a, &b| dist(left[a], last).total_cmp(&dist(left[b], last)))
                else {
                    break;
                };
                if dist(left[k], last) > gap {
                    break;
                }
                curve.push(left.remove(k));
            }
            curves.push(Curve {
                kind,
                points: curve,
            });
        }
    }
    curves
}

/// Columns of `frontier.csv`.
pub const FRONTIER_COLUMNS: &[&str] = &[
    "kind",
    "p1",
    "p2",
    "along",
    "bounds_stable",
    "stable_side",
    "w_d",
    "omega",
    "beta_deg",
];

/// Writes `frontier.csv` and `frontier.json`.
pub fn write(dir: &Path, f: &Frontier, command: &str, wall_s: f64) -> Result<()> {
    let table = Table {
        header: FRONTIER_COLUMNS.iter().map(|s| s.to_string()).collect(),
        rows: f
            .points
            .iter()
            .map(|p| {
                vec![
                    p.kind.as_str().to_string(),
                    fmt_f64(p.p1),
                    fmt_f64(p.p2),
                    p.along.to_string(),
                    p.bounds_stable.to_string(),
                    p.stable_side.to_string(),
                    fmt_f64(p.w_d),
                    fmt_f64(p.omega),
                    fmt_f64(p.beta_deg),
                ]
            })
            .collect(),
    };
    table.write(&dir.join("frontier.csv"))?;
    let v = serde_json::json!({
        "command": command,
        "key1": f.key1, "key2": f.key2,
        "range1": [f.range1.0, f.range1.1], "range2": [f.range2.0, f.range2.1],
        "lines": f.lines,
        "tolerance": f.tolerance,
        "points": f.points.len(),
        "curves": f.curves,
        "wall_s": wall_s,
    });
    let path = dir.join("frontier.json");
    crate::folder::write_file(
        &path,
        serde_json::to_string_pretty(&v).expect("json") + "\n",
    )
}

/// Distance (in range-scaled coordinates) from `(p1, p2)` to the nearest
/// frontier curve of `kind`.
pub fn distance_to_curves(f: &Frontier, kind: PointKind, p1: f64, p2: f64) -> f64 {
    let (s1, s2) = (
        (f.range1.1 - f.range1.0).abs(),
        (f.range2.1 - f.range2.0).abs(),
    );
    let q = (p1 / s1, p2 / s2);
    let mut best = f64::INFINITY;
    for c in f.curves.iter().filter(|c| c.kind == kind) {
        let pts: Vec<(f64, f64)> = c.points.iter().map(|p| (p.0 / s1, p.1 / s2)).collect();
        if pts.len() == 1 {
            best = best.min((pts[0].0 - q.0).hypot(pts[0].1 - q.1));
        }
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 {
                (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            best = best.min((a.0 + t * dx - q.0).hypot(a.1 + t * dy - q.1));
        }
    }
    best
}
