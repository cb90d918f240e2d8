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
use crate::flight::output::{scales_of, timeseries_columns};
use crate::model::geometry::Geometry;
use crate::model::seed::Seed;
use crate::table::{Columns, Selected};
use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};
use serde_json::{json, Number, Value};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const TEMPLATE: &str = include_str!("viewer.html");

/// Frames per time unit the page keeps at most (the eye needs no more;
/// the page interpolates between them, attitudes by slerp).
pub const FRAMES_PER_TIME: f64 = 60.0;
/// Most frames a page holds (longer flights are thinned further).
pub const MAX_FRAMES: usize = 20_000;
/// Points of the planform outline along the quarter-circle tip.
const ARC_POINTS: usize = 96;

/// The columns of `timeseries.csv` the page plays: those declared for it
/// (`Column::viewer` in `flight::output::TIMESERIES`), in the file's order.
fn frame_columns() -> &'static [&'static str] {
    static NAMES: OnceLock<Vec<&'static str>> = OnceLock::new();
    NAMES.get_or_init(|| {
        timeseries_columns()
            .iter()
            .filter(|c| c.viewer)
            .map(|c| c.name)
            .collect()
    })
}

/// Where the column `name` stands among [`frame_columns`].
fn frame_index(name: &str) -> usize {
    frame_columns()
        .iter()
        .position(|c| *c == name)
        .expect("a column the viewer plays")
}

/// Columns shown in the readout, kept to the last digit.
const EXACT: &[&str] = &["t", "w_d", "omega", "beta_deg", "theta_deg"];

/// The seed's geometry as the page draws it, in the seed frame C [c]:
/// the planform outline (leading edge, then the trailing edge back to the
/// root), the nut's centre and semi-axes, the rod, the CG, and for a
/// rotor the rotation of each wing.
pub fn seed_geometry(g: &Geometry, cg_c: [f64; 3]) -> Value {
    let outline = g.outline_drawn(ARC_POINTS);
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
        // Every rigid piece of every wing placed in C as the model holds it
        // (bent at each hinge of its spine, pitched, turned into place):
        // the page draws these as they are, however many hinges there are.
        let stations = g.rotor.stations();
        let mut cuts = vec![f64::MIN];
        cuts.extend(&stations);
        cuts.push(f64::MAX);
        // The flat pieces, cut once for all the wings.
        let pieces: Vec<Vec<[f64; 2]>> = cuts
            .windows(2)
            .map(|w| crate::plane::clip_slab(&outline, w[0], w[1]))
            .collect();
        let place = |k: usize, piece: usize, p: [f64; 3]| {
            let q = g
                .rotor
                .place_on(k, piece, nalgebra::Vector3::new(p[0], p[1], p[2]));
            [q.x, q.y, q.z]
        };
        let mut panels = Vec::new();
        let mut rods = Vec::new();
        for k in 0..g.rotor.axes.len() {
            for (j, piece) in pieces.iter().enumerate() {
                if piece.len() >= 3 {
                    panels.push(
                        piece
                            .iter()
                            .map(|p| place(k, j, [p[0], p[1], 0.0]))
                            .collect::<Vec<_>>(),
                    );
                }
            }
            if let Some(r) = &g.rod {
                // The rod in pieces between the hinges it crosses, each
                // placed by its own piece.
                const NS: usize = 12;
                let (y0, y1) = (r.y - r.length / 2.0, r.y + r.length / 2.0);
                let mut ys = vec![y0];
                ys.extend(stations.iter().copied().filter(|&h| y0 < h && h < y1));
                ys.push(y1);
                let ring = |y: f64, piece: usize| {
                    (0..NS)
                        .map(|i| {
                            let a = std::f64::consts::TAU * i as f64 / NS as f64;
                            let rad = r.diameter / 2.0;
                            place(k, piece, [r.x + rad * a.cos(), y, rad * a.sin()])
                        })
                        .collect::<Vec<_>>()
                };
                let piece_of = |y: f64| stations.iter().filter(|&&h| h < y).count();
                for s in ys.windows(2) {
                    let j = piece_of(0.5 * (s[0] + s[1]));
                    rods.push(json!([ring(s[0], j), ring(s[1], j)]));
                }
            }
        }
        v["panels3d"] = json!(panels);
        if g.rod.is_some() {
            v["rods3d"] = json!(rods);
        }
    }
    v
}

fn num(v: f64, exact: bool) -> Value {
    Number::from_f64(frame_value(v, exact)).map_or(Value::Null, Value::Number)
}

/// A value as the page keeps it: six decimals, far below a pixel, keep
/// the page small; the readout's columns keep every digit.
fn frame_value(v: f64, exact: bool) -> f64 {
    if exact || !v.is_finite() {
        v
    } else {
        (v * 1e6).round() / 1e6
    }
}

/// Refuses a series no flight writes, naming the row: a value that is not
/// finite or beyond any flight (|v| > 1e12), time that does not increase,
/// an attitude that is not a unit quaternion. Rows are counted as in the
/// file (the first data row is 1) when every row is read.
fn check_frames(path: &Path, cols: &[&[f64]], stride: usize) -> Result<()> {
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
    for (c, name) in cols.iter().zip(frame_columns()) {
        if let Some(i) = c.iter().position(|v| !(v.is_finite() && v.abs() <= 1e12)) {
            return bad(format!(
                "{}: {name} = {} is not a value of a flight",
                row(i),
                c[i]
            ));
        }
    }
    let t = cols[frame_index("t")];
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return bad(format!(
            "{}: t = {} does not increase",
            row(i + 1),
            t[i + 1]
        ));
    }
    let quaternion = ["qw", "qx", "qy", "qz"].map(|q| cols[frame_index(q)]);
    for i in 0..t.len() {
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

/// The frames a page plays: the columns [`frame_columns`] of a run's
/// series (shared with the figures while the run still holds it), at the
/// rows kept. Serialised straight to the page's JSON, as an object of
/// columns in the order of their names (a `serde_json` object's order),
/// each an array of [`frame_value`]s: tens of thousands of numbers that
/// need no `Value` of their own.
pub struct Frames {
    cols: Selected,
    keep: Vec<usize>,
}

impl Frames {
    /// The first frame's value of the column `name`, as the page holds it.
    fn first(&self, name: &str) -> f64 {
        let k = frame_index(name);
        frame_value(self.cols.col(k)[self.keep[0]], EXACT.contains(&name))
    }
}

/// One kept column, as an array of numbers (`serde_json` writes a
/// non-finite one as `null`, as a `Value` holds it).
struct FrameColumn<'a> {
    col: &'a [f64],
    keep: &'a [usize],
    exact: bool,
}

impl Serialize for FrameColumn<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.keep.len()))?;
        for &i in self.keep {
            seq.serialize_element(&frame_value(self.col[i], self.exact))?;
        }
        seq.end()
    }
}

impl Serialize for Frames {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let names = frame_columns();
        let mut order: Vec<usize> = (0..names.len()).collect();
        order.sort_by_key(|&k| names[k]);
        let mut map = s.serialize_map(Some(order.len()))?;
        for k in order {
            let name = names[k];
            map.serialize_entry(
                name,
                &FrameColumn {
                    col: self.cols.col(k),
                    keep: &self.keep,
                    exact: EXACT.contains(&name),
                },
            )?;
        }
        map.end()
    }
}

/// The frames of a run's time series: at most [`MAX_FRAMES`] rows, read
/// with the figures' bounded reader, then thinned to at most
/// [`FRAMES_PER_TIME`] per time unit; the last row is always kept.
fn frames(path: &Path) -> Result<Frames> {
    if !path.is_file() {
        return Err(Error::Request(format!(
            "{}: cannot be read; the viewer needs the run's time series \
             (run with output.timeseries = true)",
            path.display()
        )));
    }
    let read = Columns::read_selected_shared(path, frame_columns(), MAX_FRAMES)?;
    let t = read.col(frame_index("t"));
    if t.is_empty() {
        return Err(Error::Request(format!(
            "{}: no samples to play",
            path.display()
        )));
    }
    check_frames(path, &read.cols(), read.stride())?;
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
    Ok(Frames { cols: read, keep })
}

fn page(data: &impl Serialize, title: &str) -> String {
    let escape = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let (head, tail) = TEMPLATE
        .split_once("__DATA__")
        .expect("the template has a place for the data");
    // The JSON (half a megabyte of frames) is written into the page itself.
    let mut out = head.replace("__TITLE__", &escape(title)).into_bytes();
    let start = out.len();
    serde_json::to_writer(&mut out, data).expect("viewer data serialises");
    // `</` cannot end the script early inside the JSON (only a string
    // can hold a `<`, and rarely does).
    if out[start..].contains(&b'<') {
        let json = String::from_utf8_lossy(&out[start..]).replace("</", "<\\/");
        out.truncate(start);
        out.extend_from_slice(json.as_bytes());
    }
    out.extend_from_slice(tail.as_bytes());
    String::from_utf8(out).expect("JSON and the template are UTF-8")
}

/// The page's data for a run folder (fields in the order of their names,
/// as the `Value` of [`run_data`] holds them).
#[derive(serde::Serialize)]
pub struct RunPage {
    case: String,
    frames: Frames,
    geometry: Value,
    ground_z: Option<f64>,
    landing: Option<Value>,
    title: String,
    units: Option<Value>,
}

/// The page's data for a run folder, as JSON values.
pub fn run_data(dir: &Path) -> Result<Value> {
    Ok(serde_json::to_value(run_page(dir)?).expect("viewer data serialises"))
}

/// The configuration of the run folder `dir` and its seed, refused
/// (naming `config.toml`) when the file is missing, not TOML, or not a
/// configuration samara can fly.
pub fn run_config(dir: &Path) -> Result<(Config, Seed)> {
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
    let seed = Seed::from_config(&cfg)
        .map_err(|e| Error::Request(format!("{}: {e}", cfg_path.display())))?;
    Ok((cfg, seed))
}

/// The page's data for a run folder.
pub fn run_page(dir: &Path) -> Result<RunPage> {
    let (cfg, seed) = run_config(dir)?;
    let summary = crate::present::read_json(&dir.join("summary.json")).unwrap_or(Value::Null);
    let frames = frames(&dir.join("timeseries.csv"))?;
    // Where the page's first frame is (there is one).
    let (x0, y0, z0) = (frames.first("x"), frames.first("y"), frames.first("z"));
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
    Ok(RunPage {
        title: format!("`{}`: {outcome}", cfg.case_name()),
        case: cfg.case_name().to_string(),
        geometry: seed_geometry(&seed.geometry, [cg.x, cg.y, cg.z]),
        frames,
        units,
        ground_z: height.map(|h| z0 + h),
        landing,
    })
}

/// The page's data for a dispersal folder (read and checked by
/// [`crate::present::dispersal::read_ensemble`]).
pub fn dispersal_data(dir: &Path) -> Result<Value> {
    let e = crate::present::dispersal::read_ensemble(dir)?;
    let h = e.summary["release_height"].as_f64().unwrap_or(0.0);
    let (mut t_min, mut t_max, mut r_max) = (f64::INFINITY, f64::NEG_INFINITY, 1.0f64);
    let mut points = Vec::new();
    for &[x, y, time] in &e.points {
        t_min = t_min.min(time);
        t_max = t_max.max(time);
        r_max = r_max.max(x.hypot(y));
        points.push([num(x, false), num(y, false), num(time, false)]);
    }
    let paths = e.paths;
    Ok(json!({
        "title": format!("dispersal: {} flights from {h} c", e.flights),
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
///
/// Only a folder samara wrote is written into: a run folder (its marker,
/// or the `summary.json` of an earlier version) or a dispersal folder;
/// anything else is refused and left as it is. The folder's lock is held
/// while the page is written, so a command writing the folder meanwhile
/// is not raced.
pub fn write_viewer(dir: &Path) -> Result<PathBuf> {
    use crate::folder::{FolderKind, FolderLock, MARKER};
    let has = |f: &str| dir.join(f).is_file();
    let ours = match FolderKind::of(dir) {
        FolderKind::Run => has(MARKER) || has("summary.json"),
        FolderKind::Sweep => has("dispersal.json"),
        _ => false,
    };
    if !ours {
        return Err(Error::Request(format!(
            "{}: neither a run folder nor a dispersal folder that samara wrote (it has no \
             `{MARKER}` marker of a run or dispersal, and no summary.json); the viewer \
             writes flight.html only into what `samara run` or `samara disperse` wrote, \
             and the folder is left as it is",
            dir.display(),
        )));
    }
    let _lock = FolderLock::take(dir)?;
    let (path, text) = viewer_page(dir)?;
    crate::folder::write_file(&path, text)?;
    Ok(path)
}

/// Where [`write_viewer`] writes the page of `dir`, and the page, not yet
/// written (so that it can be made while the figures are drawn and written
/// only when they were).
pub fn viewer_page(dir: &Path) -> Result<(PathBuf, String)> {
    if dir.join("dispersal.json").exists() {
        let data = dispersal_data(dir)?;
        let title = data["title"].as_str().unwrap_or("flight").to_string();
        Ok((dir.join("flight.html"), page(&data, &title)))
    } else if dir.join("config.toml").exists() && dir.join("timeseries.csv").exists() {
        let data = run_page(dir)?;
        Ok((dir.join("flight.html"), page(&data, &data.title)))
    } else {
        Err(Error::Request(format!(
            "{}: neither a run folder with a time series nor a dispersal folder; \
             the viewer plays what `samara run` or `samara disperse` wrote",
            dir.display()
        )))
    }
}

#[cfg(test)]
mod tests {
    /// The page plays the columns it moves the seed by and shows in its
    /// readout, all of them columns every run writes.
    #[test]
    fn the_played_columns_are_the_runs_own() {
        let plain = crate::flight::output::column_names(false);
        let needed = [
            "t", "x", "y", "z", "qw", "qx", "qy", "qz", "tip_x", "tip_y", "tip_z",
        ];
        for c in needed.iter().chain(super::EXACT) {
            assert!(super::frame_columns().contains(c), "{c}");
        }
        for c in super::frame_columns() {
            assert!(plain.contains(c), "{c}");
        }
    }

    use super::*;

    #[test]
    fn no_string_of_the_data_ends_the_script_early() {
        let html = page(&json!({ "case": "a</script><b>", "n": [1.5, -0.0] }), "t<");
        assert_eq!(html.matches("</script>").count(), 1, "the page's own");
        assert!(
            html.contains(r#"{"case":"a<\/script><b>","n":[1.5,-0.0]}"#),
            "escaped"
        );
        assert!(html.contains("samara viewer: t&lt;</title>"));
    }

    #[test]
    fn a_frame_column_is_six_decimals_or_every_digit_and_null_when_not_finite() {
        let col = [f64::NAN, 1.234_567_89, f64::INFINITY, -0.5];
        let text = |exact| {
            let c = FrameColumn {
                col: &col,
                keep: &[0, 1, 2, 3],
                exact,
            };
            (
                serde_json::to_string(&c).unwrap(),
                serde_json::to_value(&c).unwrap(),
            )
        };
        assert_eq!(text(false).0, "[null,1.234568,null,-0.5]");
        assert_eq!(text(true).0, "[null,1.23456789,null,-0.5]");
        assert_eq!(text(false).1, json!([null, 1.234568, null, -0.5]));
    }
}
