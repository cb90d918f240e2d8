//! `samara seed` end to end: a seed from its outline and weighings, bad
//! measurements refused before anything is written, and the written
//! `seed.toml` flown by the other commands.

mod common;
use common::samara;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn example(name: &str) -> PathBuf {
    common::example_seed(name)
}

use common::SYCAMORE_MASSES as MASSES;

/// Issue 40, item 12: `outline.png` uses the CSV's origin along the span,
/// the nut end, as `--cg-mm` and the printed CG do (it was drawn from the
/// nut centre, y from −5 mm): its y range is the outline's 0..44.7 mm with
/// the figure's 6 % margin of the longer extent.
#[test]
fn the_outline_figure_measures_the_span_from_the_nut_end() {
    let root = tempfile::tempdir().unwrap();
    let out = seed_folder(root.path());
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figures.json")).unwrap()).unwrap();
    let y = &f[0]["panels"][0]["y_range"];
    let pad = 0.06 * 44.7;
    assert!((y[0].as_f64().unwrap() + pad).abs() < 1e-9, "{y}");
    assert!((y[1].as_f64().unwrap() - 44.7 - pad).abs() < 1e-9, "{y}");
    assert!(f[0]["caption"]
        .as_str()
        .unwrap()
        .contains("y from the nut end"));
}

fn seed_folder(root: &Path) -> PathBuf {
    let out = root.join("seed");
    let csv = example("sycamore-a.csv");
    let mut args = vec!["seed", "--outline", s(&csv)];
    args.extend(MASSES);
    args.extend(["--out", s(&out)]);
    let (code, text, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("length (nut end to tip) 44.70 mm"), "{text}");
    for f in [
        "seed.toml",
        "seed.json",
        "outline.svg",
        "outline.png",
        "report.html",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    out
}

#[test]
fn a_seed_from_an_outline_and_weighings_reports_its_morphology_in_si() {
    let root = tempfile::tempdir().unwrap();
    let out = seed_folder(root.path());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("seed.json")).unwrap()).unwrap();
    let m = &v["morphology"];
    // The outline was made to the quoted length and area (scripts/render-seed.py).
    assert!(
        (m["length_mm"].as_f64().unwrap() - 44.7).abs() < 1e-9,
        "{m}"
    );
    assert!(
        (m["outline_area_mm2"].as_f64().unwrap() - 514.0).abs() < 0.05,
        "{m}"
    );
    assert!((m["mass_mg"].as_f64().unwrap() - 232.0).abs() < 1e-9);
    // Wing loading m g / A and disk loading m g / (π L²), by hand.
    let w = 232e-6 * 9.81;
    assert!((m["wing_loading_n_m2"].as_f64().unwrap() - w / 514e-6).abs() < 1e-3);
    let disk = w / (std::f64::consts::PI * 0.0447f64.powi(2));
    assert!((m["disk_loading_n_m2"].as_f64().unwrap() - disk).abs() < 1e-9);
    // samara inertia --json reports the same, in SI too.
    let (code, text, err) = samara(&["inertia", "--json", "--config", s(&out.join("seed.toml"))]);
    assert_eq!(code, 0, "{err}");
    let i: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(i["si"]["principal_kg_m2"], m["principal_kg_m2"]);
}

#[test]
fn every_command_flies_the_written_seed() {
    let root = tempfile::tempdir().unwrap();
    let out = seed_folder(root.path());
    let cfg = out.join("seed.toml");
    let c = s(&cfg);
    let o = |n: &str| root.path().join(n).to_str().unwrap().to_string();
    let runs: Vec<Vec<String>> = vec![
        vec!["steady".into(), "--config".into(), c.into()],
        vec![
            "run".into(),
            "--quiet".into(),
            "--config".into(),
            c.into(),
            "--set".into(),
            "integrator.t_end=20".into(),
            "--out".into(),
            o("run"),
        ],
        vec!["view".into(), o("run")],
        vec![
            "sweep".into(),
            "--quiet".into(),
            "--no-plots".into(),
            "--config".into(),
            c.into(),
            "--set".into(),
            "integrator.t_end=10".into(),
            "--grid".into(),
            "measured.nut_mass_mg=120:160:2".into(),
            "--out".into(),
            o("sweep"),
        ],
        vec![
            "disperse".into(),
            "--quiet".into(),
            "--no-plots".into(),
            "--n".into(),
            "4".into(),
            "--config".into(),
            c.into(),
            "--set".into(),
            "release.height_m=2".into(),
            "--set".into(),
            "wind.model=log".into(),
            "--set".into(),
            "wind.u_star=0.3".into(),
            "--set".into(),
            "wind.turbulence=ou".into(),
            "--out".into(),
            o("disperse"),
        ],
        vec![
            "continue".into(),
            "--no-plots".into(),
            "--config".into(),
            c.into(),
            "--param".into(),
            "measured.nut_mass_mg=140:145".into(),
            "--out".into(),
            o("branch"),
        ],
        // Design and calibration vary and fit a measured seed's keys.
        vec![
            "optimize".into(),
            "--quiet".into(),
            "--no-plots".into(),
            "--config".into(),
            c.into(),
            "--bounds".into(),
            "measured.nut_mass_mg=120:160".into(),
            "--scan".into(),
            "5".into(),
            "--max-iters".into(),
            "5".into(),
            "--out".into(),
            o("optimize"),
        ],
        vec![
            "fit".into(),
            "--quiet".into(),
            "--no-plots".into(),
            "--config".into(),
            c.into(),
            "--free".into(),
            "aero.cm".into(),
            "--measured".into(),
            "Acer_saccharum".into(),
            "--out".into(),
            o("fit"),
        ],
    ];
    for args in runs {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, text, err) = samara(&a);
        assert_eq!(code, 0, "{a:?}: {err}");
        assert!(
            !text.contains("NaN") && !text.contains("inf "),
            "{a:?}: {text}"
        );
    }
    // The run reports SI and the length-free groups.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.path().join("run/summary.json")).unwrap(),
    )
    .unwrap();
    assert!(
        summary["si"]["steady"]["w_d_m_s"].as_f64().unwrap() > 0.5,
        "{summary}"
    );
    assert!(summary["groups"]["descent_factor"].as_f64().unwrap() > 0.5);
    let sweep = std::fs::read_to_string(root.path().join("sweep/results.csv")).unwrap();
    assert_eq!(sweep.lines().count(), 3, "{sweep}");
    let json = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(root.path().join(f)).unwrap()).unwrap()
    };
    // The optimizer searched the measured nut mass within its bounds.
    let opt = json("optimize/optimum.json");
    let m = opt["design"]["measured.nut_mass_mg"].as_f64().unwrap();
    assert!((120.0..=160.0).contains(&m), "{opt}");
    // The fit moved aero.cm on the measured seed and reports its error.
    let fit = json("fit/fit.json");
    let (start, value) = (fit["start"][0].as_f64(), fit["values"][0].as_f64());
    assert!(value.is_some() && value != start, "{fit}");
    assert!(
        fit["std_errors"][0].as_f64().is_some_and(f64::is_finite),
        "{fit}"
    );
    // The branch's first point is the seed itself: its SI and length-free
    // columns are what `samara steady` reports of it.
    let (code, text, err) = samara(&["steady", "--json", "--config", c]);
    assert_eq!(code, 0, "{err}");
    let st: serde_json::Value = serde_json::from_str(&text).unwrap();
    let b = ::samara::table::Table::read(&root.path().join("branch/branch.csv")).unwrap();
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs();
    let first = |k: &str| b.num(0, k).unwrap();
    assert!(near(first("w_m_s"), st["si"]["w_d_m_s"].as_f64().unwrap()));
    assert!(near(
        first("omega_rad_s"),
        st["si"]["omega_rad_s"].as_f64().unwrap()
    ));
    assert!(near(
        first("descent_factor"),
        st["groups"]["descent_factor"].as_f64().unwrap()
    ));
    assert!(near(first("w_d_omega"), first("w_d") * first("omega")));
    // A periodic orbit's means in SI: the same scale as the steady ones.
    let (code, text, err) = samara(&["orbit", "--json", "--quiet", "--config", c]);
    assert_eq!(code, 0, "{err}");
    let orb: serde_json::Value = serde_json::from_str(&text).unwrap();
    if orb["found"] == true {
        let scale = st["si"]["w_d_m_s"].as_f64().unwrap() / st["w_d"].as_f64().unwrap();
        let w = orb["stats"]["w_d_mean"].as_f64().unwrap();
        assert!(
            near(orb["si"]["w_d_m_s"].as_f64().unwrap(), w * scale),
            "{orb}"
        );
    } else {
        assert!(orb["si"].is_null(), "{orb}");
    }
}

#[test]
fn bad_measurements_exit_2_naming_the_input_and_write_nothing() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("never");
    let csv = |name: &str, body: &str| {
        let p = root.path().join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    let bowtie = csv("bowtie.csv", "x_mm,y_mm\n0,0\n10,40\n10,0\n0,40\n");
    let not_a_number = csv("typo.csv", "x_mm,y_mm\n0,0\n10,0\nten,40\n");
    let no_header = csv("header.csv", "a,b\n0,0\n");
    let good = example("sycamore-a.csv");
    let blank = root.path().join("blank.png");
    image::GrayImage::from_pixel(60, 40, image::Luma([200]))
        .save(&blank)
        .unwrap();
    let with = |outline: &Path, extra: &[&str]| {
        let mut a: Vec<String> = vec!["seed".into(), "--outline".into(), s(outline).into()];
        let mut masses: Vec<&str> = MASSES.to_vec();
        // Replace a flag's value where `extra` gives it again.
        for pair in extra.chunks(2) {
            if let Some(i) = masses.iter().position(|m| *m == pair[0]) {
                masses.remove(i);
                masses.remove(i);
            }
        }
        a.extend(masses.iter().map(|m| m.to_string()));
        a.extend(extra.iter().map(|m| m.to_string()));
        a
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (with(&bowtie, &[]), "crosses itself"),
        (with(&not_a_number, &[]), "typo.csv: line 4"),
        (with(&no_header, &[]), "has neither columns x_mm,y_mm"),
        (
            with(&good, &["--nut-mass-mg", "300"]),
            "measured.nut_mass_mg",
        ),
        (
            with(&good, &["--nut-width-mm", "40"]),
            "measured.nut_width_mm",
        ),
        (
            with(&good, &["--nut-length-mm", "60"]),
            "measured.nut_length_mm",
        ),
        (with(&good, &["--cg-mm", "30"]), "measured.cg_mm"),
        (
            vec![
                "seed".into(),
                "--image".into(),
                s(&blank).into(),
                "--mm-per-pixel".into(),
                "0.1".into(),
            ]
            .into_iter()
            .chain(MASSES.iter().map(|m| m.to_string()))
            .collect(),
            "no seed found",
        ),
        (
            vec![
                "seed".into(),
                "--image".into(),
                s(&example("rendered-seed.png")).into(),
            ]
            .into_iter()
            .chain(MASSES.iter().map(|m| m.to_string()))
            .collect(),
            "give the image's scale",
        ),
    ];
    for (mut args, expect) in cases {
        args.extend(["--out".to_string(), s(&out).to_string()]);
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = samara(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(expect), "{expect}: {err}");
        assert!(!out.exists(), "{a:?} wrote {}", out.display());
    }
}

/// Issue 40, item 3: the photograph and the CSV of one outline are one
/// seed. `rendered-seed.png` is `sycamore-a.csv` drawn at 12 px/mm and
/// turned by 35° (scripts/render-seed.py); traced, it gave `γ` 4.78° for
/// the CSV's 1.63° and `θ` −5.21° for −7.11°, because its span axis was
/// the area's principal axis, 4° off the CSV's leading edge, and the vein
/// then lay outside the leading edge near the nut. Every reported
/// quantity now agrees within the pixel size `δ` = 1/12 mm: lengths within
/// `δ`; the area within `δ` times the perimeter; angles within `δ / L`;
/// moments (∝ length²) within `2 δ / c` relative; SI speeds, spin and the
/// steady angles within `δ / c` relative or `δ / L` rad.
#[test]
fn the_rendered_photograph_gives_the_seed_of_its_outline() {
    let root = tempfile::tempdir().unwrap();
    let seed = |input: &[&str], out: &Path| -> serde_json::Value {
        let mut args = vec!["seed", "--json", "--no-plots"];
        args.extend(input);
        args.extend(MASSES);
        args.extend(["--out", s(out)]);
        let (code, text, err) = samara(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&text).unwrap()
    };
    let (csv, img) = (root.path().join("csv"), root.path().join("img"));
    let a = seed(&["--outline", s(&example("sycamore-a.csv"))], &csv);
    let b = seed(
        &[
            "--image",
            s(&example("rendered-seed.png")),
            "--mm-per-pixel",
            "0.0833333333",
        ],
        &img,
    );
    let (ma, mb) = (&a["morphology"], &b["morphology"]);
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    let delta = 1.0 / 12.0;
    let (length, chord) = (f(ma, "length_mm"), f(ma, "chord_mm"));
    let angle = (delta / length).to_degrees();
    for k in ["length_mm", "chord_mm"] {
        assert!((f(ma, k) - f(mb, k)).abs() <= delta, "{k}: {ma} {mb}");
    }
    for i in 0..2 {
        let (x, y) = (
            ma["cg_mm"][i].as_f64().unwrap(),
            mb["cg_mm"][i].as_f64().unwrap(),
        );
        assert!((x - y).abs() <= delta, "cg_mm[{i}]: {x} {y}");
    }
    // The outline's perimeter is about 130 mm (scripts/render-seed.py).
    for k in ["outline_area_mm2", "wing_area_mm2"] {
        assert!(
            (f(ma, k) - f(mb, k)).abs() <= 130.0 * delta,
            "{k}: {ma} {mb}"
        );
    }
    let (ga, gb) = (f(ma, "gamma_deg"), f(mb, "gamma_deg"));
    assert!(
        (ga - gb).abs() <= angle,
        "gamma {ga} {gb} (within {angle} deg)"
    );
    for i in 0..3 {
        let (x, y) = (
            ma["principal_kg_m2"][i].as_f64().unwrap(),
            mb["principal_kg_m2"][i].as_f64().unwrap(),
        );
        assert!(
            (x - y).abs() <= 2.0 * delta / chord * x,
            "principal[{i}]: {x} {y}"
        );
    }
    let steady = |dir: &Path| -> serde_json::Value {
        let (code, text, err) =
            samara(&["steady", "--json", "--config", s(&dir.join("seed.toml"))]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&text).unwrap()
    };
    let (sa, sb) = (steady(&csv), steady(&img));
    for k in ["w_d_m_s", "omega_rad_s"] {
        let (x, y) = (f(&sa["si"], k), f(&sb["si"], k));
        assert!((x - y).abs() <= delta / chord * x, "{k}: {x} {y}");
    }
    for k in ["theta_deg", "beta_deg"] {
        let (x, y) = (f(&sa, k), f(&sb, k));
        assert!((x - y).abs() <= angle, "{k}: {x} {y} (within {angle} deg)");
    }
}

/// Issue 38, item 13: a 100 000-point tracing (the documented maximum) was
/// checked in 208 s, written as a 4.1 MB `seed.toml` that every command
/// then refused. The outline goes into `outline.csv` beside a small
/// `seed.toml`, and the seed flies from another folder, with the same
/// morphology as its 8-point original (the points between the corners lie
/// on its edges).
#[test]
fn a_seed_of_100000_points_is_written_so_that_every_command_reads_it() {
    let root = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("sycamore-a.csv")).unwrap();
    let pts: Vec<[f64; 2]> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut f = l.split(',').map(|v| v.trim().parse::<f64>().unwrap());
            [f.next().unwrap(), f.next().unwrap()]
        })
        .collect();
    let n = 100_000;
    let per = n / pts.len();
    let mut dense = String::from("x_mm,y_mm\n");
    let mut count = 0;
    for i in 0..pts.len() {
        let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
        let k_max = if i + 1 == pts.len() { n - count } else { per };
        for k in 0..k_max {
            let t = k as f64 / k_max as f64;
            dense += &format!(
                "{},{}\n",
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1])
            );
            count += 1;
        }
    }
    assert_eq!(count, n);
    let csv = root.path().join("dense.csv");
    std::fs::write(&csv, dense).unwrap();
    let out = root.path().join("dense");
    let mut args = vec!["seed", "--outline", s(&csv)];
    args.extend(MASSES);
    args.extend(["--no-plots", "--json", "--out", s(&out)]);
    let (code, stdout, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    let dense_v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(out.join("outline.csv").is_file());
    let toml_len = std::fs::metadata(out.join("seed.toml")).unwrap().len();
    assert!(toml_len < 10_000, "seed.toml is {toml_len} bytes");
    // The original outline's seed, for its area and length.
    let orig = root.path().join("orig");
    let mut args = vec!["seed", "--outline"];
    let orig_csv = example("sycamore-a.csv");
    args.push(s(&orig_csv));
    args.extend(MASSES);
    args.extend(["--no-plots", "--json", "--out", s(&orig)]);
    let (code, stdout, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    let orig_v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for k in ["outline_area_mm2", "length_mm"] {
        let (a, b) = (
            dense_v["morphology"][k].as_f64().unwrap(),
            orig_v["morphology"][k].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-9 * b.abs(), "{k}: {a} against {b}");
    }
    // Flown from another working directory.
    let elsewhere = root.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let out_seed = out.join("seed.toml");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(["inertia", "--config", s(&out_seed)])
        .current_dir(&elsewhere)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Issue 38, item 18: an outline CSV with a UTF-8 byte-order mark (as
/// spreadsheets write it) was refused for its header; it gives the seed of
/// the same file without one. The image's scale flags with an outline in
/// mm were silently ignored; they are refused by name (the flips turn an
/// outline of either kind: `tests/outlines.rs`).
#[test]
fn an_outline_with_a_byte_order_mark_is_read_and_scale_flags_are_refused() {
    let root = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("sycamore-a.csv")).unwrap();
    let bom = root.path().join("bom.csv");
    std::fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let json = |csv: &Path, out: &str| -> serde_json::Value {
        let o = root.path().join(out);
        let mut args = vec!["seed", "--outline", s(csv)];
        args.extend(MASSES);
        args.extend(["--no-plots", "--json", "--out", s(&o)]);
        let (code, stdout, err) = samara(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&stdout).unwrap()
    };
    let plain = example("sycamore-a.csv");
    assert_eq!(
        json(&bom, "b")["morphology"],
        json(&plain, "p")["morphology"]
    );
    for extra in [
        &["--mm-per-pixel", "0.1"][..],
        &["--length-mm", "44"][..],
        &["--outline-unit", "px"][..],
    ] {
        let out = root.path().join("x");
        let mut args = vec!["seed", "--outline", s(&plain)];
        args.extend(MASSES);
        args.extend(extra);
        args.extend(["--out", s(&out)]);
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains(extra[0]), "{extra:?}: {err}");
        assert!(!out.exists());
    }
}

/// Issue 38, item 18: sizes no seed has are named where they come from. An
/// outline in metres read as mm (×1e6 here) or scaled by 1e300, a mass of
/// 1e308 mg, a scale of 1e300 or 1e-300 mm per pixel all blamed "a density
/// or size under [geometry] or [mass]" or "encloses no area" before; each
/// is named by the flag the user typed, with the key it fills.
#[test]
fn sizes_no_seed_has_are_named_at_their_source() {
    let root = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("sycamore-a.csv")).unwrap();
    let scaled = |k: f64| {
        let mut out = String::from("x_mm,y_mm\n");
        for l in text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .filter(|l| !l.trim().is_empty())
        {
            let v: Vec<f64> = l.split(',').map(|c| c.trim().parse().unwrap()).collect();
            out += &format!("{:e},{:e}\n", v[0] * k, v[1] * k);
        }
        let p = root.path().join(format!("x{k:e}.csv"));
        std::fs::write(&p, out).unwrap();
        p
    };
    let (m6, m300) = (scaled(1e6), scaled(1e300));
    let plain = example("sycamore-a.csv");
    let img = example("rendered-seed.png");
    let masses: Vec<&str> = MASSES.to_vec();
    let with_mass = |m: &str| {
        let mut v = masses.clone();
        v[1] = m;
        v.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            ["--outline", s(&m6)]
                .iter()
                .map(|a| a.to_string())
                .chain(with_mass("232"))
                .collect(),
            "x1e6.csv (measured.outline_mm) = 44700000.0 mm long",
        ),
        (
            ["--outline", s(&m300)]
                .iter()
                .map(|a| a.to_string())
                .chain(with_mass("232"))
                .collect(),
            "far outside any seed",
        ),
        (
            ["--outline", s(&plain)]
                .iter()
                .map(|a| a.to_string())
                .chain(with_mass("1e308"))
                .collect(),
            "--mass-mg (measured.mass_mg) = 1e308",
        ),
        (
            ["--image", s(&img), "--mm-per-pixel", "1e300"]
                .iter()
                .map(|a| a.to_string())
                .chain(with_mass("232"))
                .collect(),
            "at 1e300 mm per pixel the seed would be",
        ),
        (
            ["--image", s(&img), "--mm-per-pixel", "1e-300"]
                .iter()
                .map(|a| a.to_string())
                .chain(with_mass("232"))
                .collect(),
            "at 1e-300 mm per pixel the seed would be",
        ),
    ];
    let out = root.path().join("o");
    for (flags, want) in cases {
        let mut a: Vec<&str> = vec!["seed"];
        a.extend(flags.iter().map(String::as_str));
        a.extend(["--out", s(&out)]);
        let (code, _, err) = samara(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(want), "{want}: {err}");
        assert!(!out.exists());
    }
}
