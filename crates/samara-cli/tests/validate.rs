//! `samara validate` and `samara study physics`: the model's variants set
//! beside the thesis's Table 3.1 of measured samaras (docs/MODEL.md §11.7,
//! copied here: Green 1980; Azuma & Yasuda 1989; Yasuda & Azuma 1997;
//! Salcedo & Vargas 2013; Arranz et al. 2018).

mod common;
use common::samara;

#[test]
fn validate_sets_the_variants_beside_the_measured_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("v");
    let (code, text, err) = samara(&[
        "validate",
        "--json",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The measured rows, as the thesis's Table 3.1 prints them, and the
    // Lee et al. (2014) row in SI.
    let m = v["measured"].as_array().unwrap();
    assert_eq!(m.len(), 12);
    let rubrum = m.iter().find(|r| r["species"] == "Acer rubrum").unwrap();
    assert_eq!(rubrum["w_d"], 1.49);
    assert_eq!(rubrum["beta_deg"], 36.3);
    // r_t/c = λ w_d / Ω by hand: 2.89 × 1.49 / 5.96 = 0.7225.
    assert!((rubrum["r_t_over_c"].as_f64().unwrap() - 0.7225).abs() < 1e-9);
    // The envelope is on the length-free groups λ, β, |θ|, w_d Ω.
    assert_eq!(v["groups"][3], "w_d_omega");
    let env = &v["envelope"];
    assert_eq!(env[0], serde_json::json!([2.04, 4.29]));
    assert_eq!(env[1], serde_json::json!([9.0, 36.3]));
    assert_eq!(env[2], serde_json::json!([0.9, 12.6]));
    // The thesis variant is the thesis run: w_d 2.79260 (MODEL §8); on the
    // common basis it is inside on λ 2.54, β 17.0 and w_d Ω 9.9 (MODEL
    // §11.2), outside only in pitch, by |θ| − 12.6.
    let vs = v["variants"].as_array().unwrap();
    let thesis = vs.iter().find(|j| j["name"] == "thesis").unwrap();
    assert_eq!(thesis["outcome"], "autorotating");
    let w = thesis["values"][0].as_f64().unwrap();
    assert!((w - 2.79260).abs() < 1e-3, "{w}");
    let g = |k: usize| thesis["groups"][k].as_f64().unwrap();
    assert!((g(3) - w * thesis["values"][1].as_f64().unwrap()).abs() < 1e-12);
    for k in [0, 1, 3] {
        assert_eq!(thesis["misses"][k], 0.0, "group {k}");
    }
    let th = g(2);
    assert!((th - 17.13).abs() < 0.05, "{th}");
    assert!((thesis["misses"][2].as_f64().unwrap() - (th - 12.6)).abs() < 1e-12);
    assert_eq!(thesis["in_envelope"], false);
    // The library seed, predicted, beside its quoted descent 0.97 m/s and
    // F = 1.25 (MODEL §11.2); the variants on the published inertia cannot
    // fly it.
    let s = &v["seeds"][0];
    assert_eq!(s["seed"], "sycamore-a");
    assert_eq!(s["measured"]["w_m_s"], 0.97);
    let f = s["measured"]["descent_factor"].as_f64().unwrap();
    assert!((f - 1.25).abs() < 0.01, "{f}");
    let preds = s["predictions"].as_array().unwrap();
    assert_eq!(preds.len(), 9);
    assert!(preds.iter().all(|p| p["variant"] != "thesis"));
    // The exact-inertia seed tumbles, and every variant is there.
    let tg = vs.iter().find(|j| j["name"] == "thesis-geometry").unwrap();
    assert_eq!(tg["outcome"], "not_autorotating");
    assert!(tg["values"].is_null());
    for name in [
        "+nut drag",
        "+rod drag",
        "+spanwise friction",
        "+inflow",
        "samara-plus",
    ] {
        assert!(vs.iter().any(|j| j["name"] == name), "{name}");
    }
    // The files, the figure and the report.
    for f in [
        "validation.csv",
        "predictions.csv",
        "validation.json",
        "validation.svg",
        "validation.png",
        "report.html",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("validation.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 12 + vs.len());
    let p = std::fs::read_to_string(out.join("predictions.csv")).unwrap();
    assert_eq!(p.lines().count(), 1 + 9);
    assert!(csv.contains("\"Arranz et al. (2018), DNS\""));
    // The data set of measured flights (Rabault, Fauli & Carlson, PRL 122,
    // 024501, 2019): its 28 cases, each case's mean as the flights give
    // it (recomputed here from the shipped flights), the slowest descent
    // at R = 26 mm for every loading (the paper's optimum, KL = 2.3), and
    // the medians of the case errors.
    for f in [
        "dataset-rabault2019.csv",
        "dataset-rabault2019.png",
        "dataset-rabault2019.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let d = &v["datasets"][0];
    assert_eq!(d["name"], "rabault2019");
    let cases = d["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 28);
    let flights = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../samara/data/rabault2019/flights.csv"
    ))
    .unwrap();
    let mut head = flights.lines().filter(|l| !l.starts_with('#'));
    let cols: Vec<&str> = head.next().unwrap().split(',').collect();
    let at = |n: &str| cols.iter().position(|c| *c == n).unwrap();
    let (ir, il, iw) = (
        at("radius_of_curvature_mm"),
        at("loading_key_g"),
        at("descent_m_s"),
    );
    let w: Vec<f64> = head
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[ir] == "26" && c[il] == "2.16")
        .map(|c| c[iw].parse().unwrap())
        .collect();
    assert_eq!(w.len(), 10);
    let mean = w.iter().sum::<f64>() / 10.0;
    let case = cases
        .iter()
        .find(|c| c["values"][1] == 26.0 && c["values"][2] == 2.16)
        .unwrap();
    assert!((case["descent_measured"].as_f64().unwrap() - mean).abs() < 1e-12);
    let optima = d["optima"].as_array().unwrap();
    assert_eq!(optima.len(), 7);
    assert!(optima.iter().all(|o| o["measured"] == 26.0), "{optima:?}");
    let mut errs: Vec<f64> = cases
        .iter()
        .map(|c| c["descent_error"].as_f64().unwrap().abs())
        .collect();
    errs.sort_by(f64::total_cmp);
    let median = 0.5 * (errs[13] + errs[14]);
    assert!((d["median_errors"][0].as_f64().unwrap() - median).abs() < 1e-15);
    let table = std::fs::read_to_string(out.join("dataset-rabault2019.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 28);
    // The figures and the report read the file into the types that wrote
    // it (issue 41: its fields are named once): read back and written
    // again, it is the same document, missing numbers (NaN, null) and all.
    let typed = samara::studies::validation::read(&out).unwrap();
    assert_eq!(serde_json::to_value(&typed).unwrap(), v);
}

#[test]
fn validate_refuses_to_write_into_a_run_folder() {
    let dir = tempfile::tempdir().unwrap();
    common::short_run(dir.path());
    let before = std::fs::read_dir(dir.path()).unwrap().count();
    let (code, _, err) = samara(&["validate", "--quiet", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is a run folder"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), before);
}

#[test]
fn study_physics_runs_every_combination_on_both_presets() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p");
    let (code, text, err) = samara(&[
        "study",
        "physics",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("32 points: 16 autorotating"), "{text}");
    assert!(text.contains("16 points: 8 autorotating"), "{text}");
    let t = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let tip = std::fs::read_to_string(out.join("tip-loss/results.csv")).unwrap();
    assert_eq!(t.lines().count(), 33);
    assert_eq!(tip.lines().count(), 17);
    // The all-off thesis row is the thesis seed (MODEL §8 w_d 2.79260,
    // here from a run stopped once steady).
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("thesis ") && l.contains(" -    -    -      none"))
        .expect("the all-off thesis row");
    // w_d shown unjudged; on the length-free groups only |θ| is outside.
    assert!(line.contains("2.79 ") && line.contains("stable"), "{line}");
    assert_eq!(line.matches('+').count(), 1, "{line}");
    assert!(line.contains("17.1") && line.contains("+ "), "{line}");
    assert!(text.contains("0 combination(s) inside on all four"));
}

/// The optional terms enter the equilibrium solvers as they enter the
/// flight: with the `samara-plus` physics, every rod-mass fraction at which
/// a drop from rest autorotates (simulation) has a stable equilibrium on
/// the continued branch with the same descent speed (continuation), two
/// routes through the same load function.
#[test]
fn with_the_full_physics_the_continued_branch_holds_every_simulated_autorotation() {
    let dir = tempfile::tempdir().unwrap();
    let (s, c) = (dir.path().join("s"), dir.path().join("c"));
    let (code, _, err) = samara(&[
        "study",
        "rod-mass",
        "--preset",
        "samara-plus",
        "--quiet",
        "--out",
        s.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = samara(&[
        "continue",
        "--param",
        "geometry.rod.mass_fraction=0:0.5",
        "--preset",
        "samara-plus",
        "--quiet",
        "--out",
        c.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let read = |p: std::path::PathBuf| {
        let text = std::fs::read_to_string(p).unwrap();
        let mut l = text.lines();
        let head: Vec<String> = l.next().unwrap().split(',').map(str::to_string).collect();
        let rows: Vec<Vec<String>> = l
            .map(|r| r.split(',').map(str::to_string).collect())
            .collect();
        (head, rows)
    };
    let (sh, sr) = read(s.join("results.csv"));
    let (bh, br) = read(c.join("branch.csv"));
    let col = |h: &[String], n: &str| h.iter().position(|x| x == n).unwrap();
    let (sf, so, sw) = (
        col(&sh, "geometry.rod.mass_fraction"),
        col(&sh, "outcome"),
        col(&sh, "w_d"),
    );
    let (bp, bs, bw, bb) = (
        col(&bh, "p"),
        col(&bh, "stable"),
        col(&bh, "w_d"),
        col(&bh, "beta_deg"),
    );
    let mut checked = 0;
    for r in sr.iter().filter(|r| r[so] == "autorotating") {
        let f: f64 = r[sf].parse().unwrap();
        let w: f64 = r[sw].parse().unwrap();
        // The branch points within 0.01 of f, on the autorotation sheet
        // (not the span-first states near β = 85°).
        let near: Vec<&Vec<String>> = br
            .iter()
            .filter(|b| {
                let p: f64 = b[bp].parse().unwrap();
                let beta: f64 = b[bb].parse().unwrap();
                (p - f).abs() < 0.01 && beta < 60.0
            })
            .collect();
        assert!(!near.is_empty(), "no branch point near f = {f}");
        for b in &near {
            assert_eq!(b[bs], "true", "unstable branch point near f = {f}");
        }
        let wb: f64 = near
            .iter()
            .min_by(|a, b| {
                let d = |x: &Vec<String>| (x[bp].parse::<f64>().unwrap() - f).abs();
                d(a).total_cmp(&d(b))
            })
            .map(|b| b[bw].parse().unwrap())
            .unwrap();
        assert!(
            (wb / w - 1.0).abs() < 0.01,
            "f = {f}: branch w_d {wb} vs flight {w}"
        );
        checked += 1;
    }
    assert!(checked >= 15, "{checked} autorotating fractions");
}

/// The robustness study on the library's Sycamore A: four perturbations,
/// each a sweep. Scaling the whole seed (MODEL §13.6) leaves every
/// non-dimensional result unchanged, so the SI descent speed goes as
/// `sqrt(k)`: 0.707 of the seed's at k = 0.5, 1.414 at k = 2.
#[test]
fn study_robustness_perturbs_a_measured_seed_four_ways() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let (code, text, err) = samara(&[
        "study",
        "robustness",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    for (sub, rows) in [
        ("added-mass", 9),
        ("trim", 7),
        ("scale", 5),
        ("nut-mass", 5),
    ] {
        let t = std::fs::read_to_string(out.join(sub).join("results.csv")).unwrap();
        assert_eq!(t.lines().count(), 1 + rows, "{sub}");
    }
    let t = std::fs::read_to_string(out.join("scale/results.csv")).unwrap();
    let mut l = t.lines();
    let head: Vec<&str> = l.next().unwrap().split(',').collect();
    let iw = head.iter().position(|h| *h == "w_d").unwrap();
    let w: Vec<f64> = l
        .map(|r| r.split(',').nth(iw).unwrap().parse().unwrap())
        .collect();
    for x in &w {
        assert!((x / w[0] - 1.0).abs() < 1e-9, "{w:?}");
    }
    // The SI and length-free columns of results.csv: w [m/s] as sqrt(k),
    // F unchanged (MODEL §13.6).
    let col = |name: &str| -> Vec<f64> {
        let i = head.iter().position(|h| *h == name).unwrap();
        t.lines()
            .skip(1)
            .map(|r| r.split(',').nth(i).unwrap().parse().unwrap())
            .collect()
    };
    let (k, wsi, f) = (col("measured.scale"), col("w_m_s"), col("descent_factor"));
    let at1 = k.iter().position(|x| *x == 1.0).unwrap();
    for j in 0..k.len() {
        assert!((wsi[j] / wsi[at1] - k[j].sqrt()).abs() < 1e-9, "{wsi:?}");
        assert!((f[j] / f[at1] - 1.0).abs() < 1e-9, "{f:?}");
    }
    let scaled = &text[text.find("the whole seed scaled").unwrap()..];
    let line = |v: &str| {
        scaled
            .lines()
            .find(|l| l.trim_start().starts_with(v))
            .unwrap_or_else(|| panic!("{v}: {text}"))
            .to_string()
    };
    assert!(line("0.5000").contains(" 0.707 "), "{text}");
    assert!(line("2.0000").contains(" 1.414 "), "{text}");
    assert!(text.contains("wing cut from the tip"), "{text}");
}
