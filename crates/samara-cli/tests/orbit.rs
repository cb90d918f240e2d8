//! `samara orbit`, `samara frontier`, `samara regime` end to end.

mod common;
use common::samara;

#[test]
fn orbit_json_for_a_wobbling_seed_and_for_a_steady_one() {
    let (code, out, err) = samara(&[
        "orbit",
        "--json",
        "--preset",
        "thesis-geometry",
        "--set",
        "geometry.rod.mass_fraction=0.28",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], true);
    assert!(
        (v["period"].as_f64().unwrap() - 1.915).abs() < 0.01
            || (v["period"].as_f64().unwrap() - 3.83).abs() < 0.02
    );
    assert_eq!(v["verdict"], "stable");
    assert!(v["stats"]["beta_amplitude_deg"].as_f64().unwrap() > 10.0);
    assert_eq!(v["multipliers"].as_array().unwrap().len(), 7);
    // The thesis seed does not wobble: shooting has nothing periodic to find
    // or finds only the equilibrium's neighbourhood; either way no crash.
    let (code, out, _) = samara(&["orbit", "--json", "--preset", "thesis-geometry"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["found"], false);
    assert!(v["reason"]
        .as_str()
        .unwrap()
        .contains("does not autorotate"));
}

#[test]
fn frontier_and_regime_on_a_small_plane() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("sweep");
    let (code, _, err) = samara(&[
        "sweep",
        "--preset",
        "thesis-geometry",
        "--grid",
        "geometry.rod.dx=0:0.03:3",
        "--grid",
        "geometry.rod.dy=0.1:0.4:4",
        "--out",
        sweep.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let fr = dir.path().join("frontier");
    let (code, out, err) = samara(&[
        "frontier",
        "--param",
        "geometry.rod.dx=0:0.03",
        "--param",
        "geometry.rod.dy=0.1:0.4",
        "--lines",
        "5",
        "--sweep",
        sweep.to_str().unwrap(),
        "--out",
        fr.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("fold  curve"), "{out}");
    for f in [
        "frontier.csv",
        "frontier.json",
        "frontier.svg",
        "report.html",
    ] {
        assert!(fr.join(f).exists(), "{f}");
    }
    assert!(
        sweep.join("frontier.json").exists(),
        "copied into the sweep"
    );
    let svg = std::fs::read_to_string(sweep.join("contour-gamma_deg.svg")).unwrap();
    assert!(
        svg.contains("fold frontier"),
        "the contour map shows the frontier"
    );
    let (code, out, err) = samara(&["regime", sweep.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains(
            "every point where the simulation autorotates has a stable equilibrium or orbit"
        ),
        "{out}"
    );
    assert!(sweep.join("regime.csv").exists() && sweep.join("regime.svg").exists());
}

#[test]
fn bad_frontier_and_regime_requests_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    for (args, needle) in [
        (
            vec!["frontier", "--param", "geometry.rod.dx=0:0.3", "--out", o],
            "two --param",
        ),
        (
            vec!["frontier", "--param", "a=0", "--param", "b=0:1", "--out", o],
            "--param a=0",
        ),
        (
            vec![
                "frontier",
                "--param",
                "geometry.rod.len=0:1",
                "--param",
                "geometry.rod.dy=0:0.4",
                "--out",
                o,
            ],
            "geometry.rod.len",
        ),
        (vec!["regime", "/nonexistent/sweep"], "/nonexistent/sweep"),
    ] {
        let (code, _, err) = samara(&args);
        assert!(
            code == 2 || (code == 1 && needle.starts_with('/')),
            "{args:?}: {code} {err}"
        );
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
