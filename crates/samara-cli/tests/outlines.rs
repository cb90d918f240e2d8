//! Issue 40, item 7: outlines as real tools write them. ImageJ's "Save XY
//! Coordinates" and its Results table write an image's `X,Y` (with or
//! without an index column, comma- or tab-separated) in pixels or in the
//! units of a set scale; `samara seed --outline` reads them with
//! `--outline-unit` and turns them into the seed's frame by the rules the
//! photograph's tracer uses. An outline in the seed's frame given tip
//! first or mirrored is said so, and turned by the flag the note names.
//!
//! The exact case: the Sycamore A example outline put into an image
//! (turned, scaled, moved, `y` down) must give the CSV's seed, every
//! reported quantity to the rounding of the written pixel coordinates.

mod common;
use common::{samara, SYCAMORE_MASSES as MASSES};
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The example outline's points [mm], in the seed's frame.
fn sycamore() -> Vec<[f64; 2]> {
    let text = std::fs::read_to_string(common::example_seed("sycamore-a.csv")).unwrap();
    let mut rows = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty());
    let header: Vec<String> = rows
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.trim().to_lowercase())
        .collect();
    let ix = header.iter().position(|c| c == "x_mm").unwrap();
    let iy = header.iter().position(|c| c == "y_mm").unwrap();
    rows.map(|l| {
        let c: Vec<f64> = l.split(',').map(|v| v.trim().parse().unwrap()).collect();
        [c[ix], c[iy]]
    })
    .collect()
}

/// `samara seed --json` of `csv` with the example's weighings and `extra`.
fn seed(dir: &Path, csv: &Path, extra: &[&str]) -> serde_json::Value {
    let out = dir.join(format!(
        "out-{}",
        csv.file_name().unwrap().to_string_lossy()
    ));
    let mut args = vec!["seed", "--outline", s(csv)];
    args.extend(MASSES);
    args.extend(extra);
    args.extend(["--no-plots", "--json", "--out", s(&out)]);
    let (code, stdout, err) = samara(&args);
    assert_eq!(code, 0, "{extra:?}: {err}");
    std::fs::remove_dir_all(&out).unwrap();
    serde_json::from_str(&stdout).unwrap()
}

/// Every number of `a` and `b` (morphology and mass properties) agrees to
/// `rel` of its size (or `rel` absolute for an angle in degrees, which
/// may be near zero).
fn same_seed(a: &serde_json::Value, b: &serde_json::Value, rel: f64, path: &str) {
    use serde_json::Value as V;
    match (a, b) {
        (V::Object(x), V::Object(y)) => {
            for (k, v) in x {
                same_seed(v, &y[k], rel, &format!("{path}.{k}"));
            }
        }
        (V::Array(x), V::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                same_seed(u, v, rel, &format!("{path}[{i}]"));
            }
        }
        (V::Number(x), V::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let scale = if path.ends_with("_deg") {
                1.0
            } else {
                x.abs().max(1e-300)
            };
            assert!((x - y).abs() <= rel * scale, "{path}: {x} against {y}");
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

fn compare(a: &serde_json::Value, b: &serde_json::Value, rel: f64) {
    same_seed(&a["morphology"], &b["morphology"], rel, "morphology");
    same_seed(&a["mass"], &b["mass"], rel, "mass");
}

/// The outline put into an image at `px_per_mm`, turned by `turn_deg`,
/// `y` down; written in ImageJ's forms.
fn in_image(p: &[[f64; 2]], px_per_mm: f64, turn_deg: f64) -> Vec<[f64; 2]> {
    let (sn, cs) = turn_deg.to_radians().sin_cos();
    p.iter()
        .map(|q| {
            let (x, y) = (q[0] * px_per_mm, q[1] * px_per_mm);
            [812.0 + x * cs - y * sn, 640.0 - (x * sn + y * cs)]
        })
        .collect()
}

#[test]
fn imagej_outlines_in_pixels_or_mm_give_the_csv_seed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = common::example_seed("sycamore-a.csv");
    let want = seed(dir.path(), &csv, &[]);
    let pts = sycamore();
    let write = |name: &str, text: String| -> PathBuf {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        f
    };
    // Pixels at 25 per mm, written to 1e-3 px: 4e-5 mm, a relative 1e-5
    // of the 15 mm chord at worst on any moment.
    let px = in_image(&pts, 25.0, 28.0);
    let results = px
        .iter()
        .enumerate()
        .map(|(i, q)| format!("{}\t{:.3}\t{:.3}\n", i + 1, q[0], q[1]))
        .collect::<String>();
    let tab = write("results.txt", format!(" \tX\tY\n{results}"));
    let got = seed(
        dir.path(),
        &tab,
        &["--outline-unit", "px", "--mm-per-pixel", "0.04"],
    );
    compare(&want, &got, 1e-4);
    let trace = got["trace"].as_str().unwrap();
    assert!(trace.contains("columns X,Y, tab-separated"), "{trace}");
    assert!(trace.contains("--flip-span or --flip-chord"), "{trace}");
    // The same by the seed's length as the scale.
    let got = seed(
        dir.path(),
        &tab,
        &["--outline-unit", "px", "--length-mm", "44.7"],
    );
    compare(&want, &got, 1e-4);
    // Calibrated (ImageJ's Set Scale): X,Y in mm, comma-separated, no index.
    let mm = in_image(&pts, 1.0, -115.0);
    let xy = write(
        "xy.csv",
        std::iter::once("X,Y\n".to_string())
            .chain(mm.iter().map(|q| format!("{:.6},{:.6}\n", q[0], q[1])))
            .collect(),
    );
    let got = seed(dir.path(), &xy, &["--outline-unit", "mm"]);
    compare(&want, &got, 1e-4);
}

#[test]
fn an_outline_given_tip_first_or_mirrored_is_said_and_turned_by_its_flag() {
    let dir = tempfile::tempdir().unwrap();
    let csv = common::example_seed("sycamore-a.csv");
    let want = seed(dir.path(), &csv, &[]);
    assert!(
        !want["trace"].as_str().unwrap().contains("suggests"),
        "the example is read as given without a word: {}",
        want["trace"]
    );
    let pts = sycamore();
    let top = pts.iter().map(|q| q[1]).fold(0.0, f64::max);
    let write = |name: &str, f: &dyn Fn(&[f64; 2]) -> [f64; 2]| -> PathBuf {
        let file = dir.path().join(name);
        let text: String = std::iter::once("x_mm,y_mm\n".to_string())
            .chain(pts.iter().map(|q| {
                let r = f(q);
                format!("{},{}\n", r[0], r[1])
            }))
            .collect();
        std::fs::write(&file, text).unwrap();
        file
    };
    let tip_first = write("tip-first.csv", &|q| [q[0], top - q[1]]);
    let read = seed(dir.path(), &tip_first, &[]);
    let note = read["trace"].as_str().unwrap();
    assert!(
        note.contains("suggests the nut is at the other end") && note.contains("--flip-span"),
        "{note}"
    );
    compare(&want, &seed(dir.path(), &tip_first, &["--flip-span"]), 1e-9);
    let mirrored = write("mirrored.csv", &|q| [-q[0], q[1]]);
    let read = seed(dir.path(), &mirrored, &[]);
    let note = read["trace"].as_str().unwrap();
    assert!(
        note.contains("suggests the leading edge is on the other side")
            && note.contains("--flip-chord"),
        "{note}"
    );
    compare(&want, &seed(dir.path(), &mirrored, &["--flip-chord"]), 1e-9);
}

/// Bad outline tables exit 2 naming the flag to give (not a TOML key), and
/// write nothing; a configuration naming an X,Y table is told how to make
/// the seed from it.
#[test]
fn an_outline_in_an_image_frame_needs_its_unit_and_scale_named() {
    let dir = tempfile::tempdir().unwrap();
    let xy = dir.path().join("xy.csv");
    let px = in_image(&sycamore(), 25.0, 10.0);
    std::fs::write(
        &xy,
        std::iter::once("X,Y\n".to_string())
            .chain(px.iter().map(|q| format!("{:.3},{:.3}\n", q[0], q[1])))
            .collect::<String>(),
    )
    .unwrap();
    let out = dir.path().join("never");
    for (extra, says) in [
        (&[][..], "--outline-unit mm"),
        (
            &["--outline-unit", "px"][..],
            "--mm-per-pixel MM or --length-mm MM",
        ),
        (
            &["--outline-unit", "mm", "--mm-per-pixel", "0.1"][..],
            "is for --outline-unit px",
        ),
        (
            &["--outline-unit", "px", "--mm-per-pixel", "100"][..],
            "check --mm-per-pixel",
        ),
    ] {
        let mut args = vec!["seed", "--outline", s(&xy)];
        args.extend(MASSES);
        args.extend(extra);
        args.extend(["--out", s(&out)]);
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: {err}");
        assert!(!err.contains("measured."), "{extra:?}: {err}");
        assert!(!out.exists());
    }
    let cfg = dir.path().join("seed.toml");
    std::fs::write(
        &cfg,
        "[measured]\noutline_csv = \"xy.csv\"\nmass_mg = 232\nnut_length_mm = 10\n\
         nut_width_mm = 7\nnut_thickness_mm = 4.5\nnut_mass_mg = 140\n",
    )
    .unwrap();
    let (code, _, err) = samara(&["steady", "--config", s(&cfg)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("samara seed --outline") && err.contains("--outline-unit"),
        "{err}"
    );
}
