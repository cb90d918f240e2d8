//! The 3-D flight viewer: `flight.html`, one self-contained page that
//! opens offline from disk. The seed is drawn from the run's own geometry
//! (the planform of MODEL §3.2 as a thin plate, the nut as its spheroid,
//! the rod as its cylinder, exported here from `config.toml`), flying its
//! recorded attitude and path from `timeseries.csv`; a dispersal folder
//! shows its release point, its landings by flight time and the sampled
//! trajectories of `paths.csv`.
//!
//! The renderer is a small Canvas 2D painter (depth-sorted, flat-shaded
//! triangles) written for this page rather than a vendored WebGL library:
//! a seed is a few hundred triangles, Canvas 2D draws them in any browser
//! without a GPU (headless Chromium included), and the page stays a few
//! kilobytes of script with nothing to vendor or update.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::flight::output::scales_of;
use crate::model::geometry::Geometry;
use crate::model::seed::Seed;
use crate::table::Columns;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const TEMPLATE: &str = include_str!("viewer.html");

/// Frames per time unit the page keeps at most (the eye needs no more;
/// the page interpolates between them, attitudes by slerp).
pub const FRAMES_PER_TIME: f64 = 60.0;
/// Most frames a page holds (longer flights are thinned further).
pub const MAX_FRAMES: usize = 20_000;
/// Points of the planform outline along the quarter-circle tip.
const ARC_POINTS: usize = 96;

/// The columns of `timeseries.csv` the page plays.
const FRAME_COLUMNS: &[&str] = &[
    "t",
    "x",
    "y",
    "z",
    "qw",
    "qx",
    "qy",
    "qz",
    "p",
    "q",
    "r",
    "w_d",
    "omega",
    "beta_deg",
    "theta_deg",
    "tip_x",
    "tip_y",
    "tip_z",
];
/// Columns shown in the readout, kept to the last digit.
const EXACT: &[&str] = &["t", "w_d", "omega", "beta_deg", "theta_deg"];

/// The seed's geometry as the page draws it, in the seed frame C [c]:
/// the planform outline (leading edge, then the trailing edge back to the
/// root), the nut's centre and semi-axes, the rod, the CG, and for a
/// rotor the rotation of each wing.
pub fn seed_geometry(g: &Geometry, cg_c: [f64; 3]) -> Value {
    let outline = planform(g);
    let mut v = json!({
        "planform": outline,
        "thickness": g.t_w,
        "nut": { "center": [0.0, 0.0, 0.0], "semi_axes": g.nut_axes() },
        "rod": g.rod.map(|r| json!({ "x": r.x, "y": r.y, "diameter": r.diameter, "length": r.length })),
        "cg_c": cg_c,
    });
    if !g.rotor.is_single() {
        // A rotor (MODEL §14): the page turns the wing and its rod into
        // place for each of these rotations (rows, C axes).
        let rows = |m: &nalgebra::Matrix3<f64>| {
            (0..3)
                .map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])
                .collect::<Vec<_>>()
        };
        v["wings"] = json!(g.rotor.axes.iter().map(rows).collect::<Vec<_>>());
        if let Some(f) = &g.rotor.fold {
            // The outline in two pieces, before and beyond the fold line,
            // each drawn flat, so that the bend is drawn where it is.
            v["pieces"] = json!([
                crate::plane::clip_slab(&outline, f64::MIN, f.y),
                crate::plane::clip_slab(&outline, f.y, f64::MAX)
            ]);
            v["fold"] = json!({ "y": f.y, "axes": rows(&f.axes) });
        }
    }
    v
}

/// The outline the page draws: a measured seed's own (nut included), or
/// the parametric planform with its tip arc in [`ARC_POINTS`] pieces.
fn planform(g: &Geometry) -> Vec<[f64; 2]> {
    if let Some(sp) = &g.specimen {
        return sp.outline.clone();
    }
    let mut outline = vec![[g.x_le(), 0.0], [g.x_le(), g.b]];
    // The tip quarter circle about (−r_n, y*) of radius c = 1, from the
    // tip back to the maximum chord, then the straight trailing edge.
    for k in 1..ARC_POINTS {
        let phi = std::f64::consts::FRAC_PI_2 * (1.0 - k as f64 / ARC_POINTS as f64);
        outline.push([g.x_le() + phi.cos(), g.y_star + phi.sin()]);
    }
    outline.push([g.x_te(g.y_star), g.y_star]);
    outline.push([g.x_te(0.0), 0.0]);
    outline
}

fn num(v: f64, exact: bool) -> Value {
    if !v.is_finite() {
        return Value::Null;
    }
    if exact {
        return json!(v);
    }
    // Six decimals are far below a pixel; they keep the page small.
    let r = (v * 1e6).round() / 1e6;
    json!(r)
}

/// Refuses a series no flight writes, naming the row: a value that is not
/// finite or beyond any flight (|v| > 1e12), time that does not increase,
/// an attitude that is not a unit quaternion. Rows are counted as in the
/// file (the first data row is 1) when every row is read.
fn check_frames(path: &Path, cols: &[Vec<f64>], stride: usize) -> Result<()> {
    let row = |i: usize| {
        if stride == 1 {
            format!("row {}", i + 1)
        } else {
            format!("row about {}", i * stride + 1)
        }
    };
    let bad = |what: String| {
        Err(Error::Request(format!(
            "{}: {what}: the series is corrupt; rerun the case",
            path.display()
        )))
    };
    for (c, name) in cols.iter().zip(FRAME_COLUMNS) {
        if let Some(i) = c.iter().position(|v| !(v.is_finite() && v.abs() <= 1e12)) {
            return bad(format!(
                "{}: {name} = {} is not a value of a flight",
                row(i),
                c[i]
            ));
        }
    }
    if let Some(i) = cols[0].windows(2).position(|w| w[1] <= w[0]) {
        return bad(format!(
            "{}: t = {} does not increase",
            row(i + 1),
            cols[0][i + 1]
        ));
    }
    let quaternion = &cols[4..8];
    for i in 0..cols[0].len() {
        let n = quaternion.iter().map(|c| c[i] * c[i]).sum::<f64>().sqrt();
        if (n - 1.0).abs() > 1e-3 {
            return bad(format!(
                "{}: the attitude (qw, qx, qy, qz) has norm {n:.4}, not 1",
                row(i)
            ));
        }
    }
    Ok(())
}

/// The frames of a run's time series: at most [`MAX_FRAMES`] rows, read
/// with the figures' bounded reader, then thinned to at most
/// [`FRAMES_PER_TIME`] per time unit; the last row is always kept.
fn frames(path: &Path) -> Result<Value> {
    if !path.is_file() {
        return Err(Error::Request(format!(
            "{}: cannot be read; the viewer needs the run's time series \
             (run with output.timeseries = true)",
            path.display()
        )));
    }
    let read = Columns::read_selected(path, FRAME_COLUMNS, MAX_FRAMES)?;
    let (cols, stride) = (read.cols, read.stride);
    let t = &cols[0];
    if t.is_empty() {
        return Err(Error::Request(format!(
            "{}: no samples to play",
            path.display()
        )));
    }
    check_frames(path, &cols, stride)?;
    // A run that diverged at once has one sample: the page shows it.
    let dt = match t.get(1) {
        Some(t1) => (t1 - t[0]).abs().max(1e-12),
        None => 1.0,
    };
    let stride = (1.0 / (FRAMES_PER_TIME * dt)).ceil().max(1.0) as usize;
    let last = t.len() - 1;
    let keep: Vec<usize> = (0..t.len())
        .filter(|&i| i % stride == 0 || i == last)
        .collect();
    let mut out = serde_json::Map::new();
    for (col, name) in cols.iter().zip(FRAME_COLUMNS) {
        let exact = EXACT.contains(name);
        out.insert(
            name.to_string(),
            Value::Array(keep.iter().map(|&i| num(col[i], exact)).collect()),
        );
    }
    Ok(Value::Object(out))
}

fn page(data: &Value, title: &str) -> String {
    let escape = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    // `</` cannot end the script early inside the JSON.
    let json = serde_json::to_string(data)
        .expect("viewer data serialises")
        .replace("</", "<\\/");
    TEMPLATE
        .replace("__TITLE__", &escape(title))
        .replace("__DATA__", &json)
}

/// The page's data for a run folder.
pub fn run_data(dir: &Path) -> Result<Value> {
    let cfg_path = dir.join("config.toml");
    let text = crate::config::read_input_file(&cfg_path, 1_000_000).map_err(|e| {
        Error::Request(format!(
            "{}: not a run folder ({}: {e})",
            dir.display(),
            cfg_path.display()
        ))
    })?;
    let cfg = Config::from_toml_str(&text, None)
        .map_err(|e| Error::Request(format!("{}: {e}", cfg_path.display())))?;
    let seed = Seed::from_config(&cfg)?;
    let summary = crate::present::read_json(&dir.join("summary.json")).unwrap_or(Value::Null);
    let frames = frames(&dir.join("timeseries.csv"))?;
    let z0 = frames["z"][0].as_f64().unwrap_or(0.0);
    let (x0, y0) = (
        frames["x"][0].as_f64().unwrap_or(0.0),
        frames["y"][0].as_f64().unwrap_or(0.0),
    );
    let height = cfg.release_height();
    let landing = summary["landing"].as_object().and_then(|l| {
        Some(json!({
            "x": x0 + l.get("x")?.as_f64()?,
            "y": y0 + l.get("y")?.as_f64()?,
            "distance": l.get("distance")?.as_f64()?,
            "time": l.get("time")?.as_f64()?,
        }))
    });
    let units = scales_of(&cfg)?.map(|s| {
        json!({ "length_m": s.length_m, "velocity_m_s": s.velocity_m_s, "time_s": s.time_s, "rate_rad_s": s.rate_rad_s })
    });
    let outcome = summary["outcome"].as_str().unwrap_or("").replace('_', " ");
    let cg = seed.mass.cg_c;
    Ok(json!({
        "title": format!("`{}`: {outcome}", cfg.case_name()),
        "case": cfg.case_name(),
        "geometry": seed_geometry(&seed.geometry, [cg.x, cg.y, cg.z]),
        "frames": frames,
        "units": units,
        "ground_z": height.map(|h| z0 + h),
        "landing": landing,
    }))
}

/// The page's data for a dispersal folder.
pub fn dispersal_data(dir: &Path) -> Result<Value> {
    let summary = crate::present::read_json(&dir.join("dispersal.json"))?;
    let h = summary["release_height"].as_f64().unwrap_or(0.0);
    let t = crate::table::Table::read(&dir.join("landings.csv"))?;
    let mut points = Vec::new();
    let (mut t_min, mut t_max, mut r_max) = (f64::INFINITY, f64::NEG_INFINITY, 1.0f64);
    for i in 0..t.rows.len() {
        if let (Some(x), Some(y), Some(time)) = (t.num(i, "x"), t.num(i, "y"), t.num(i, "time")) {
            t_min = t_min.min(time);
            t_max = t_max.max(time);
            r_max = r_max.max(x.hypot(y));
            points.push([num(x, false), num(y, false), num(time, false)]);
        }
    }
    let mut paths: Vec<Vec<[f64; 3]>> = Vec::new();
    // samara writes the paths of a few flights, thinned (a few hundred kB):
    // a larger file is not one of its own and is not drawn.
    let paths_csv = dir.join("paths.csv");
    let small = std::fs::metadata(&paths_csv).is_ok_and(|m| m.is_file() && m.len() <= 20_000_000);
    if let Some(Ok(p)) = small.then(|| crate::table::Table::read(&paths_csv)) {
        for i in 0..p.rows.len() {
            let k = p.num(i, "flight").unwrap_or(0.0) as usize;
            if paths.len() <= k {
                paths.resize(k + 1, Vec::new());
            }
            if let (Some(x), Some(y), Some(z)) = (p.num(i, "x"), p.num(i, "y"), p.num(i, "z")) {
                paths[k].push([x, y, z]);
            }
        }
    }
    Ok(json!({
        "title": format!("dispersal: {} flights from {h} c", t.rows.len()),
        "geometry": Value::Null,
        "frames": Value::Null,
        "units": Value::Null,
        "ground_z": h,
        "landing": Value::Null,
        "dispersal": {
            "height": h,
            "points": points,
            "t_min": if t_min.is_finite() { t_min } else { 0.0 },
            "t_max": if t_max.is_finite() { t_max } else { 1.0 },
            "extent": 1.15 * r_max.max(0.3 * h),
            "paths": paths,
        },
    }))
}

/// Writes `flight.html` into a run or dispersal folder and returns its path.
pub fn write_viewer(dir: &Path) -> Result<PathBuf> {
    let (path, text) = viewer_page(dir)?;
    crate::folder::write_file(&path, text)?;
    Ok(path)
}

/// Where [`write_viewer`] writes the page of `dir`, and the page, not yet
/// written (so that it can be made while the figures are drawn and written
/// only when they were).
pub fn viewer_page(dir: &Path) -> Result<(PathBuf, String)> {
    let data = if dir.join("dispersal.json").exists() {
        dispersal_data(dir)?
    } else if dir.join("config.toml").exists() && dir.join("timeseries.csv").exists() {
        run_data(dir)?
    } else {
        return Err(Error::Request(format!(
            "{}: neither a run folder with a time series nor a dispersal folder; \
             the viewer plays what `samara run` or `samara disperse` wrote",
            dir.display()
        )));
    };
    let title = data["title"].as_str().unwrap_or("flight").to_string();
    Ok((dir.join("flight.html"), page(&data, &title)))
}
