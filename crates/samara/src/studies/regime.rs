//! Regime maps: each point of a 2-D sweep classified as steady (a stable
//! equilibrium), oscillating (a stable periodic orbit) or none, with the
//! equilibrium and orbit solvers, flagging seeds whose drop from rest
//! tumbled although a stable state exists (outside its basin).

use crate::config::Config;
use crate::error::{Error, Result};
use crate::model::seed::Seed;
use crate::stability::orbit::{self, SeedOrbit};
use crate::stability::steady;
use crate::studies::engine::{point_config, Axis, Sweep};
use crate::table::{fmt_f64, Table};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// The regime of one point of a 2-D sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegimePoint {
    /// Row index in `results.csv`.
    pub index: usize,
    /// First axis value.
    pub x: f64,
    /// Second axis value.
    pub y: f64,
    /// Outcome of the drop from rest (the sweep's simulation).
    pub simulation: String,
    /// `steady`, `oscillating`, `unresolved` (autorotating in simulation but
    /// no stable equilibrium or periodic orbit found), `none` or `invalid`.
    pub regime: String,
    /// Whether the equilibrium found is stable (none when none was found).
    pub eq_stable: Option<bool>,
    /// Period of the stable orbit, when oscillating.
    pub orbit_period: Option<f64>,
    /// Largest non-trivial Floquet multiplier, when an orbit was found.
    pub orbit_max_multiplier: Option<f64>,
    /// A stable state exists but the drop from rest did not reach it.
    pub outside_basin: bool,
}

/// Classifies every point of the 2-D sweep in `dir` (re-simulating each
/// point for its end state), in parallel.
pub fn regime_map(
    dir: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<RegimePoint>> {
    if !dir.join("sweep.json").exists() {
        return Err(Error::Request(format!(
            "{}: not a sweep folder (it has no sweep.json); a regime map classifies the points \
             of a 2-D `samara sweep` or `samara study rod-position`",
            dir.display()
        )));
    }
    let rec: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("sweep.json"))
            .map_err(|e| Error::io(dir.join("sweep.json"), e))?,
    )
    .map_err(|e| Error::Request(format!("{}: {e}", dir.join("sweep.json").display())))?;
    let base = Config::from_toml_str(rec["base_config"].as_str().unwrap_or(""), None)?;
    let axes: Vec<Axis> = rec["axes"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|a| {
            Axis::numbers(
                a["key"].as_str().unwrap_or(""),
                a["values"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default()
                    .iter()
                    .map(|v| v.as_f64().unwrap_or(f64::NAN)),
            )
        })
        .collect();
    if axes.len() != 2
        || axes.iter().any(|a| {
            a.values
                .iter()
                .any(|v| v.as_float().is_none_or(|f| !f.is_finite()))
        })
    {
        return Err(Error::Request(format!(
            "{}: a regime map needs a sweep over two numeric keys",
            dir.display()
        )));
    }
    let sweep = Sweep {
        name: String::new(),
        base: base.clone(),
        axes: axes.clone(),
        command: String::new(),
    };
    let n = sweep.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let out: Vec<RegimePoint> = (0..n)
        .into_par_iter()
        .map(|i| {
            let values = sweep.point(i);
            let (x, y) = (
                values[0].as_float().unwrap_or(f64::NAN),
                values[1].as_float().unwrap_or(f64::NAN),
            );
            let r = classify(&base, &axes, &values, i, x, y);
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                n,
            );
            r
        })
        .collect();
    Ok(out)
}

fn classify(
    base: &Config,
    axes: &[Axis],
    values: &[toml::Value],
    index: usize,
    x: f64,
    y: f64,
) -> RegimePoint {
    let mut rp = RegimePoint {
        index,
        x,
        y,
        simulation: "invalid".into(),
        regime: "invalid".into(),
        eq_stable: None,
        orbit_period: None,
        orbit_max_multiplier: None,
        outside_basin: false,
    };
    let Ok(cfg) = point_config(base, axes, values) else {
        return rp;
    };
    let Ok(seed) = Seed::from_config(&cfg) else {
        return rp;
    };
    let Ok(sim) = crate::flight::sim::simulate(&seed, &cfg, &mut crate::flight::sim::NoObserver)
    else {
        return rp;
    };
    rp.simulation = sim.summary.outcome.as_str().into();
    let autorotating = sim.summary.outcome == crate::flight::analysis::Outcome::Autorotating;
    // Several equilibria can coexist: a stable one from any of the guesses
    // (the flight's end state, the default near the thesis autorotation)
    // makes the point steady.
    let opts = steady::Newton::default();
    for guess in [
        steady::x_of_state(&sim.final_state),
        steady::default_guess(),
    ] {
        if let Ok(eq) = steady::solve(&seed, &guess, &opts) {
            let stable = steady::stability(&seed, &eq).stable;
            rp.eq_stable = Some(rp.eq_stable.unwrap_or(false) || stable);
            if stable {
                rp.regime = "steady".into();
                rp.outside_basin = !autorotating;
                return rp;
            }
        }
    }
    if autorotating {
        let sys = SeedOrbit::single(&seed);
        if let Ok(o) = orbit::seed_orbit_from_simulation(&sys, 0.0, &sim.final_state) {
            rp.orbit_period = Some(o.period);
            rp.orbit_max_multiplier = Some(o.max_multiplier());
            if o.stable() {
                rp.regime = "oscillating".into();
                return rp;
            }
        }
    }
    // Autorotating in simulation but neither a stable equilibrium nor a
    // periodic orbit: a quasi-periodic wobble or a slow transient, typically
    // next to a frontier. Said so rather than called "none".
    rp.regime = if autorotating { "unresolved" } else { "none" }.into();
    rp
}

/// Columns of `regime.csv`.
pub const REGIME_COLUMNS: &[&str] = &[
    "index",
    "x",
    "y",
    "simulation",
    "regime",
    "eq_stable",
    "orbit_period",
    "orbit_max_multiplier",
    "outside_basin",
];

/// Writes `regime.csv` into the sweep folder.
pub fn write_regime(dir: &Path, pts: &[RegimePoint]) -> Result<()> {
    let opt = |v: Option<f64>| v.map_or_else(String::new, fmt_f64);
    let table = Table {
        header: REGIME_COLUMNS.iter().map(|s| s.to_string()).collect(),
        rows: pts
            .iter()
            .map(|p| {
                vec![
                    p.index.to_string(),
                    fmt_f64(p.x),
                    fmt_f64(p.y),
                    p.simulation.clone(),
                    p.regime.clone(),
                    p.eq_stable.map_or_else(String::new, |b| b.to_string()),
                    opt(p.orbit_period),
                    opt(p.orbit_max_multiplier),
                    p.outside_basin.to_string(),
                ]
            })
            .collect(),
    };
    table.write(&dir.join("regime.csv"))
}
