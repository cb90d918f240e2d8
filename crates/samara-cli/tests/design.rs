//! `samara optimize` and `samara fit` end to end: their folders, figures,
//! the infeasible case (exit 0, said plainly) and bad input (exit 2).

mod common;
use common::samara;

#[test]
fn optimize_writes_the_optimum_its_trace_and_the_map_of_two_keys() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("o");
    let mut args = vec!["optimize"];
    args.extend(common::ROD_SEARCH);
    args.extend(["--out", out.to_str().unwrap()]);
    let (code, text, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("optimum:") && text.contains("from rest: autorotating"),
        "{text}"
    );
    let o: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimum.json")).unwrap()).unwrap();
    assert_eq!(o["feasible"], true);
    assert_eq!(o["steady"]["stable"], true);
    assert!(o["steady"]["beta_deg"].as_f64().unwrap() < 40.0);
    assert!(o["max_re"].as_f64().unwrap() < -1e-3);
    // The trace holds every evaluation, and the optimum is its best feasible one.
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    assert_eq!(
        trace.lines().count() - 1,
        o["evaluations"].as_u64().unwrap() as usize
    );
    let best = o["objective_value"].as_f64().unwrap();
    let header: Vec<&str> = trace.lines().next().unwrap().split(',').collect();
    let (ci, cf) = (
        header.iter().position(|h| *h == "objective").unwrap(),
        header.iter().position(|h| *h == "feasible").unwrap(),
    );
    for l in trace.lines().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        if c[cf] == "true" {
            assert!(c[ci].parse::<f64>().unwrap() >= best, "{l}");
        }
    }
    for f in [
        "convergence.svg",
        "convergence.png",
        "map.svg",
        "map.png",
        "report.html",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // `samara plot` redraws the folder.
    std::fs::remove_file(out.join("map.png")).unwrap();
    let (code, text, err) = samara(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("2 figures"), "{text}");
    assert!(out.join("map.png").exists());
}

#[test]
fn an_infeasible_optimisation_says_so_and_exits_0() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("o");
    let (code, text, err) = samara(&[
        "optimize",
        "--preset",
        "thesis-geometry",
        "--bounds",
        "geometry.rod.mass_fraction=0:0.1",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("no point within the bounds has a stable steady autorotation")
            && text.contains("least infeasible point"),
        "{text}"
    );
    let o: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimum.json")).unwrap()).unwrap();
    assert_eq!(o["feasible"], false);
    // Issue 40, item 14: the old spelling `--vary` (which means per-flight
    // draws in `disperse`) still searches the same bounds, and warns.
    let old = root.path().join("old");
    let (code, _, err) = samara(&[
        "optimize",
        "--preset",
        "thesis-geometry",
        "--vary",
        "geometry.rod.mass_fraction=0:0.1",
        "--no-plots",
        "--out",
        old.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: `samara optimize --vary` is now `--bounds"),
        "{err}"
    );
    let optimum = |d: &std::path::Path| -> serde_json::Value {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("optimum.json")).unwrap())
                .unwrap();
        for k in ["command", "wall_s", "timing"] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    assert_eq!(optimum(&old), optimum(&out), "the same search");
}

#[test]
fn fit_to_a_measured_maple_reports_values_errors_and_the_check_from_rest() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("f");
    let mut args = vec!["fit"];
    args.extend(common::SUGAR_MAPLE_FIT);
    args.extend(["--out", out.to_str().unwrap()]);
    let (code, text, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("std. error") && text.contains("from rest:"),
        "{text}"
    );
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    assert_eq!(f["keys"].as_array().unwrap().len(), 2);
    assert_eq!(f["residuals"].as_array().unwrap().len(), 4);
    assert_eq!(f["dof"], 2);
    assert!(out.join("fit.png").exists() && out.join("report.html").exists());
}

#[test]
fn bad_design_requests_name_what_is_wrong() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["optimize", "--bounds", "geometry.rod.nope=0:1"],
            "geometry.rod.nope",
        ),
        (
            &["optimize", "--bounds", "geometry.rod.dx=0.3:0"],
            "LO < HI",
        ),
        (
            &[
                "optimize",
                "--bounds",
                "geometry.rod.dx=0:0.3",
                "--objective",
                "speed",
            ],
            "unknown quantity",
        ),
        (
            &[
                "optimize",
                "--bounds",
                "geometry.rod.dx=0:0.3",
                "--constraint",
                "beta_deg=3",
            ],
            "--constraint",
        ),
        (
            &[
                "optimize",
                "--bounds",
                "geometry.rod.dx=0:0.3",
                "--objective",
                "-flight_time",
            ],
            "release.height",
        ),
        (
            &["fit", "--free", "aero.cm", "--measured", "Quercus"],
            "no such row",
        ),
        (
            &["fit", "--free", "aero.nope", "--measured", "Acer rubrum"],
            "aero.nope",
        ),
    ];
    for (args, want) in cases {
        let (code, _, err) = samara(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

/// Issue 24 items 3 and 4 (and issue 26 item 5): a malformed row of
/// `--data` was dropped and the rest fitted ("-1 degrees of freedom"), and
/// more free keys than measured values printed zero standard errors. Both
/// are refused, naming the line or the count.
#[test]
fn a_malformed_data_row_or_an_under_determined_fit_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let data = root.path().join("seed.csv");
    std::fs::write(&data, "quantity,value,sigma\nomega,6.7,0.2\nw_d,2.3\n").unwrap();
    let out = root.path().join("never");
    let (code, _, err) = samara(&[
        "fit",
        "--free",
        "aero.cm",
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("line 3") && err.contains("2 fields"), "{err}");
    std::fs::write(&data, "quantity,value,sigma\nomega,6.7,0.2\nw_d,2.3,0.1\n").unwrap();
    let (code, _, err) = samara(&[
        "fit",
        "--free",
        "aero.cm,aero.sinusoidal.a,aero.sinusoidal.b",
        "--set",
        "aero.polar=sinusoidal",
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("3 parameters against 2 measured values"),
        "{err}"
    );
    assert!(!out.exists());
    let (code, _, err) = samara(&["fit", "--free", "aero.cm", "--data", "/dev/zero"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/dev/zero: not a regular file"), "{err}");
}

/// `--bounds` and `--free` take continuous numbers only: a count, a word or
/// a switch is refused up front by name (exit 2), never half-scanned.
#[test]
fn non_numeric_keys_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    for (args, want) in [
        (
            vec!["optimize", "--bounds", "aero.polar=0:1", "--out", o],
            "--bounds aero.polar: a word",
        ),
        (
            vec!["optimize", "--bounds", "aero.strips=10:100", "--out", o],
            "--bounds aero.strips: a whole number",
        ),
        (
            vec![
                "fit",
                "--free",
                "aero.strips",
                "--measured",
                "Acer saccharum",
                "--out",
                o,
            ],
            "--free aero.strips: a whole number",
        ),
        (
            vec![
                "fit",
                "--free",
                "aero.nut_drag",
                "--measured",
                "Acer saccharum",
                "--out",
                o,
            ],
            "--free aero.nut_drag: a switch",
        ),
    ] {
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{err}");
        assert!(!out.exists());
    }
}

/// A huge or tiny number echoed in a message is written in scientific
/// notation, not in its 300 digits.
#[test]
fn huge_numbers_are_echoed_short() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = samara(&[
        "run",
        "--set",
        "integrator.t_end=1e300",
        "--quiet",
        "--out",
        dir.path().join("r").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("t_end = 1e300"), "{err}");
    assert!(err.len() < 250, "{err}");
}

/// Issue 38, item 15: bad measurements and keys a fit cannot use are
/// refused with exit 2, naming the line or the key. Before: 1e308 gave exit
/// 1 ("Jacobian could not be computed"), `--free wind.speed` exit 1 ("JᵀJ is
/// singular"), sigma 1e-300 exit 0 with `chi2 = inf`, a negative descent
/// speed was fitted, and an unknown key was "set it first".
#[test]
fn a_fit_refuses_measurements_and_keys_it_cannot_use() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("f");
    let data = root.path().join("d.csv");
    let cases: [(&str, &str, &str); 5] = [
        ("w_d,1e308,0.1", "aero.cm", "line 2: w_d = 1e308"),
        (
            "w_d,-2.8,0.1",
            "aero.cm",
            "line 2: w_d = -2.8: a descent speed is positive",
        ),
        (
            "w_d,2.8,1e-300",
            "aero.cm",
            "line 2: sigma = 1e-300 is below",
        ),
        (
            "w_d,2.8,0.1",
            "wind.speed",
            "--free wind.speed: changes none of the measured",
        ),
        (
            "w_d,2.8,0.1",
            "nonexist.key",
            "--free nonexist: unknown key",
        ),
    ];
    for (row, free, want) in cases {
        std::fs::write(
            &data,
            format!("quantity,value,sigma\n{row}\nomega,1.4,0.1\n"),
        )
        .unwrap();
        let (code, _, err) = samara(&[
            "fit",
            "--free",
            free,
            "--data",
            data.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{row} {free}: {err}");
        assert!(err.contains(want), "{want}: {err}");
        assert!(!out.exists());
    }
}
