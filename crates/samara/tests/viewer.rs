//! The viewer's page (`flight.html`): the seed it draws is the run's
//! geometry, its frames are the time series, and it is self-contained.
//!
//! The planform area is checked against the closed form of MODEL §3.2,
//! written out here from the configuration's numbers: the quarter circle
//! of radius c = 1 plus the trapezium from the root chord 2 r_n to c at
//! y* = R b, with b = c/(1 − R).

use samara::config::Config;
use samara::flight::output::RunWriter;
use samara::flight::sim;
use samara::present::viewer;
use serde_json::Value;
use std::path::Path;

fn run_into(dir: &Path, cfg: &Config) {
    let seed = samara::Seed::from_config(cfg).unwrap();
    let mut w = RunWriter::create(dir, cfg).unwrap();
    let r = sim::simulate(&seed, cfg, &mut w).unwrap();
    w.finish(cfg, &seed, &r).unwrap();
}

fn shoelace(points: &[Value]) -> f64 {
    let p: Vec<(f64, f64)> = points
        .iter()
        .map(|v| (v[0].as_f64().unwrap(), v[1].as_f64().unwrap()))
        .collect();
    let mut a = 0.0;
    for i in 0..p.len() {
        let (x0, y0) = p[i];
        let (x1, y1) = p[(i + 1) % p.len()];
        a += x0 * y1 - x1 * y0;
    }
    0.5 * a.abs()
}

#[test]
fn the_exported_seed_is_the_runs_geometry() {
    for (preset, sets) in [
        ("thesis", vec![]),
        (
            "thesis-geometry",
            vec!["geometry.rod.dx=0.1", "geometry.nut_oblateness=0.6"],
        ),
    ] {
        let cfg = Config::preset(preset)
            .unwrap()
            .with_overrides(&sets)
            .unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        run_into(&dir, &cfg);
        let data = viewer::run_data(&dir).unwrap();
        let g = &data["geometry"];
        let gc = &cfg.geometry;
        let r_n = gc.nut_radius;
        let big_r = gc.max_chord_position;
        let b = 1.0 / (1.0 - big_r);
        let y_star = big_r * b;
        let area = std::f64::consts::PI / 4.0 + (2.0 * r_n + 1.0) * y_star / 2.0;
        let drawn = shoelace(g["planform"].as_array().unwrap());
        assert!(
            (drawn / area - 1.0).abs() < 0.005,
            "{preset}: drawn planform {drawn} vs {area}"
        );
        // The outline spans the seed: root to tip, leading to trailing edge.
        let ys: Vec<f64> = g["planform"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v[1].as_f64().unwrap())
            .collect();
        assert_eq!(ys.iter().cloned().fold(f64::NAN, f64::max), b);
        let nut = &g["nut"]["semi_axes"];
        assert_eq!(nut[0].as_f64(), Some(r_n));
        assert_eq!(nut[1].as_f64(), Some(r_n));
        assert_eq!(nut[2].as_f64(), Some(gc.nut_radius * gc.nut_oblateness));
        let seed = samara::Seed::from_config(&cfg).unwrap();
        let rod = seed.geometry.rod.unwrap();
        assert_eq!(g["rod"]["diameter"].as_f64(), Some(gc.rod.diameter));
        assert_eq!(g["rod"]["diameter"].as_f64(), Some(rod.diameter));
        assert_eq!(g["rod"]["length"].as_f64(), Some(rod.length));
        assert_eq!(
            g["rod"]["length"].as_f64(),
            Some(gc.rod.length_fraction * b)
        );
        assert_eq!(g["rod"]["x"].as_f64(), Some(rod.x));
        assert_eq!(g["cg_c"][0].as_f64(), Some(seed.mass.cg_c.x));
        assert!(g.get("wings").is_none(), "one wing needs no rotations");
    }
}

#[test]
fn a_rotor_exports_each_wing_turned_about_the_nut() {
    let cfg = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["rotor.wings=2", "rotor.dihedral_deg=15"])
        .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    run_into(&dir, &cfg);
    let data = viewer::run_data(&dir).unwrap();
    let wings = data["geometry"]["wings"].as_array().unwrap();
    assert_eq!(wings.len(), 2);
    // Each wing's span (the rotation's second column) rises by the
    // dihedral; the second points the other way about the nut's axis.
    let span = |w: &Value| [0, 1, 2].map(|i| w[i][1].as_f64().unwrap());
    let d = 15f64.to_radians();
    let (s0, s1) = (span(&wings[0]), span(&wings[1]));
    assert!((s0[1] - d.cos()).abs() < 1e-15 && (s0[2] - d.sin()).abs() < 1e-15);
    assert!((s1[1] + d.cos()).abs() < 1e-15 && (s1[2] - d.sin()).abs() < 1e-15);
    assert!(s0[0].abs() < 1e-15 && s1[0].abs() < 1e-15);
}

#[test]
fn the_frames_are_the_time_series_thinned_for_the_eye() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let cfg = Config::default();
    run_into(&dir, &cfg);
    let csv = samara::table::Table::read(&dir.join("timeseries.csv")).unwrap();
    let data = viewer::run_data(&dir).unwrap();
    let f = &data["frames"];
    let t: Vec<f64> = f["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    // 60 frames per time unit at most, and the last sample kept.
    let per_unit = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
    assert!(
        per_unit <= viewer::FRAMES_PER_TIME && per_unit > 30.0,
        "{per_unit}"
    );
    assert_eq!(t[t.len() - 1], cfg.integrator.t_end);
    // The readout's values are the CSV's, to the last digit.
    for (k, &tk) in t.iter().enumerate().step_by(97) {
        let row = (0..csv.rows.len())
            .find(|&i| csv.num(i, "t") == Some(tk))
            .unwrap();
        for col in ["w_d", "omega", "beta_deg", "theta_deg"] {
            assert_eq!(f[col][k].as_f64(), csv.num(row, col), "{col} at t = {tk}");
        }
        let q = f["qw"][k].as_f64().unwrap();
        assert!((q - csv.num(row, "qw").unwrap()).abs() <= 5e-7);
        // The others at six decimals.
        let x = csv.num(row, "x").unwrap();
        assert_eq!(f["x"][k].as_f64().unwrap(), (x * 1e6).round() / 1e6);
    }
}

#[test]
fn a_long_series_is_capped_and_a_missing_one_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    run_into(&dir, &Config::default());
    // 30 000 samples one time unit apart: the rate allows them all, the
    // cap does not.
    let ts = dir.join("timeseries.csv");
    let header = std::fs::read_to_string(&ts).unwrap();
    let header = header.lines().next().unwrap().to_string();
    let width = header.split(',').count();
    let mut text = header + "\n";
    for i in 0..30_000 {
        text += &format!("{i}{}\n", ",0.5".repeat(width - 1));
    }
    std::fs::write(&ts, text).unwrap();
    let data = viewer::run_data(&dir).unwrap();
    let t = data["frames"]["t"].as_array().unwrap();
    assert!(
        t.len() <= viewer::MAX_FRAMES && t.len() > viewer::MAX_FRAMES / 2,
        "{}",
        t.len()
    );
    assert_eq!(t[0].as_f64(), Some(0.0));
    assert_eq!(t[t.len() - 1].as_f64(), Some(29_999.0));
    std::fs::remove_file(&ts).unwrap();
    let e = viewer::run_data(&dir).unwrap_err().to_string();
    assert!(
        e.contains("timeseries.csv") && e.contains("output.timeseries"),
        "{e}"
    );
}

#[test]
fn the_page_is_self_contained_and_small() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    run_into(&dir, &Config::default());
    let path = viewer::write_viewer(&dir).unwrap();
    let html = std::fs::read_to_string(&path).unwrap();
    let size = html.len();
    assert!(size < 2_000_000, "{size} bytes");
    // Nothing the browser could fetch: no URL, no loader, and a policy
    // that forbids any request.
    for bad in [
        "http:",
        "https:",
        "src=",
        "href=",
        "fetch(",
        "XMLHttpRequest",
        "import(",
    ] {
        assert!(!html.contains(bad), "{bad}");
    }
    assert!(html.contains("default-src 'none'"));
    // Not a run folder: a clear refusal.
    let e = viewer::write_viewer(tmp.path()).unwrap_err().to_string();
    assert!(e.contains("neither a run folder"), "{e}");
}

/// The JSON text the page holds.
fn page_json(html: &str) -> &str {
    let start = html.find("const DATA = ").unwrap() + "const DATA = ".len();
    let end = start + html[start..].find(";\n").unwrap();
    &html[start..end]
}

#[test]
fn the_page_holds_the_runs_data() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let cfg = Config::default()
        .with_overrides(&["integrator.t_end=5"])
        .unwrap();
    run_into(&dir, &cfg);
    let html = std::fs::read_to_string(viewer::write_viewer(&dir).unwrap()).unwrap();
    let data = viewer::run_data(&dir).unwrap();
    assert!(data["frames"]["t"].as_array().unwrap().len() > 100);
    assert_eq!(page_json(&html), serde_json::to_string(&data).unwrap());
}

/// The data set's curved two-winged seed (a spine of 33 hinges, pitched):
/// the page gets every rigid piece placed in 3-D, not the flat wing. Each
/// piece keeps its flat shape (a rigid move), the span line runs on
/// through every hinge, and the span turns, from the first piece of the arc to the
/// last, by the hinges' angles between them; the arc's hinges add up to
/// its `arc_length / arc_radius` of the configuration.
#[test]
fn a_curved_spine_is_drawn_bent_at_every_hinge() {
    let cfg = Config::from_file(
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/seeds/rabault2019.toml"
        )),
        None,
    )
    .unwrap();
    let seed = samara::model::seed::Seed::from_config(&cfg).unwrap();
    let g = &seed.geometry;
    let hinges = &g.rotor.hinges;
    assert!(hinges.len() > 30, "{} hinges", hinges.len());
    // The root rises straight up the spin axis (base angle 0: a quarter
    // turn at the root offset), then the arc turns back by 60/26 rad.
    assert!((hinges[0].angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    let arc: f64 = hinges[1..].iter().map(|h| h.angle).sum();
    assert!((arc + 60.0 / 26.0).abs() < 1e-9, "the arc turns {arc} rad");
    let v = viewer::seed_geometry(g, [0.0; 3]);
    let pt = |p: &Value| [0, 1, 2].map(|i| p[i].as_f64().unwrap());
    let panels: Vec<Vec<[f64; 3]>> = v["panels3d"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| q.as_array().unwrap().iter().map(pt).collect())
        .collect();
    let pieces = hinges.len() + 1;
    assert_eq!(panels.len(), 2 * pieces, "every piece of both wings");
    // The flat pieces, cut as the page's are.
    let flat: Vec<Vec<[f64; 2]>> = {
        let outline = v["planform"].as_array().unwrap();
        let outline: Vec<[f64; 2]> = outline
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        let mut cuts = vec![f64::MIN];
        cuts.extend(hinges.iter().map(|h| h.y));
        cuts.push(f64::MAX);
        cuts.windows(2)
            .map(|w| samara::plane::clip_slab(&outline, w[0], w[1]))
            .collect()
    };
    let d3 = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let d2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let mut z_extent = 0.0f64;
    for wing in 0..2 {
        for j in 0..pieces {
            let (p3, p2) = (&panels[wing * pieces + j], &flat[j]);
            assert_eq!(p3.len(), p2.len());
            for a in 0..p2.len() {
                for b in (a + 1)..p2.len() {
                    assert!(
                        (d3(p3[a], p3[b]) - d2(p2[a], p2[b])).abs() < 1e-12,
                        "piece {j} is not rigid"
                    );
                }
                z_extent = z_extent.max(p3[a][2].abs());
            }
        }
        // The mean of a piece's two vertices on a cut is on its span line
        // (the outline is symmetric about it).
        let on_cut = |j: usize, y: f64| -> Vec<[f64; 3]> {
            flat[j]
                .iter()
                .zip(&panels[wing * pieces + j])
                .filter(|(p, _)| (p[1] - y).abs() < 1e-12)
                .map(|(_, q)| *q)
                .collect()
        };
        let mid = |q: &[[f64; 3]]| {
            let n = q.len() as f64;
            [0, 1, 2].map(|i| q.iter().map(|p| p[i]).sum::<f64>() / n)
        };
        for (j, h) in hinges.iter().enumerate() {
            let (a, b) = (on_cut(j, h.y), on_cut(j + 1, h.y));
            assert_eq!((a.len(), b.len()), (2, 2), "hinge {j}");
            // The span line is continuous through every hinge (each piece's
            // sections are pitched about it, so their edges part there).
            assert!(d3(mid(&a), mid(&b)) < 1e-12, "hinge {j}: the spine breaks");
        }
        let dir = |j: usize| {
            let (a, b) = (
                mid(&on_cut(j, hinges[j - 1].y)),
                mid(&on_cut(j, hinges[j].y)),
            );
            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            d.map(|x| x / n)
        };
        let (first, last) = (dir(1), dir(hinges.len() - 1));
        let cos = first.iter().zip(&last).map(|(a, b)| a * b).sum::<f64>();
        let between: f64 = hinges[1..hinges.len() - 1].iter().map(|h| h.angle).sum();
        assert!(
            (cos.clamp(-1.0, 1.0).acos() - between.abs()).abs() < 1e-9,
            "wing {wing}: the span turns {} rad, its hinges {between}",
            cos.acos()
        );
    }
    assert!(
        z_extent > 0.5,
        "the drawn wing rises out of its plane: {z_extent} c"
    );
}
