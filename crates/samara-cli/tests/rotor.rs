//! Rotors of several wings from the command line (docs/MODEL.md §14): the
//! rotor study, the optimiser over a rotor key, the mass report, and bad
//! rotor keys refused by name with exit 2 before anything is written.

mod common;
use common::samara;

/// A two-winged rotor of the thesis wing spins about its nut's axis, so a
/// flight's steady coning is the dihedral and its pitch zero (MODEL §14.4);
/// only two thesis wings fit about the nut.
#[test]
fn the_rotor_study_sweeps_wings_dihedral_and_fold() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let (code, text, err) = samara(&[
        "study",
        "rotor",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let table = |sub: &str| {
        let t = std::fs::read_to_string(out.join(sub).join("results.csv")).unwrap();
        let mut lines = t.lines();
        let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows: Vec<Vec<String>> = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        (head, rows)
    };
    let (head, rows) = table("wings");
    let ik = head.iter().position(|h| h == "rotor.wings").unwrap();
    let wings: Vec<&str> = rows.iter().map(|r| r[ik].as_str()).collect();
    assert_eq!(wings, ["1", "2"], "the thesis wing reaches round the nut");
    let (head, rows) = table("dihedral");
    assert_eq!(rows.len(), 9);
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let (id, ib, it, io) = (
        col("rotor.dihedral_deg"),
        col("beta_deg"),
        col("theta_deg"),
        col("outcome"),
    );
    for r in &rows {
        assert_eq!(r[io], "autorotating", "{r:?}");
        let d: f64 = r[id].parse().unwrap();
        let b: f64 = r[ib].parse().unwrap();
        let t: f64 = r[it].parse().unwrap();
        assert!(
            (b - d).abs() < 1e-6 && t.abs() < 1e-6,
            "dihedral {d}: beta {b}, theta {t}"
        );
    }
    let (_, rows) = table("fold");
    assert_eq!(rows.len(), 13);
    assert!(text.contains("fold angle [deg]:"), "{text}");
    assert!(text.contains("slowest descent: w_d ="), "{text}");
}

#[test]
fn optimize_finds_a_fold_angle_and_inertia_reports_the_rotor() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (code, text, err) = samara(&[
        "optimize",
        "--preset",
        "thesis-geometry",
        "--set",
        "rotor.wings=2",
        "--bounds",
        "rotor.fold_deg=0:60",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("optimum: rotor.fold_deg = "), "{text}");
    let (code, json, err) = samara(&[
        "inertia",
        "--preset",
        "thesis-geometry",
        "--set",
        "rotor.wings=2",
        "--set",
        "rotor.dihedral_deg=20",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["rotor"]["wings"], 2);
    let cg = &v["cg"];
    assert!(cg[0].as_f64().unwrap().abs() < 1e-15 && cg[1].as_f64().unwrap().abs() < 1e-15);
    assert!(cg[2].as_f64().unwrap() > 0.0, "the coned wings lift the CG");
    let (code, text, _) = samara(&[
        "inertia",
        "--preset",
        "thesis-geometry",
        "--set",
        "rotor.wings=2",
    ]);
    assert_eq!(code, 0);
    assert!(text.contains("rotor: 2 wing(s)"), "{text}");
    assert!(!text.contains("-0.0000000"), "{text}");
}

#[test]
fn bad_rotor_keys_exit_2_naming_the_key_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (set, key) in [
        ("rotor.wings=3", "rotor.wings = 3"),
        ("rotor.wings=0", "rotor.wings = 0"),
        ("rotor.wings=100", "rotor.wings = 100"),
        ("rotor.fold_station=2", "rotor.fold_station = 2"),
        ("rotor.dihedral_deg=-95", "rotor.dihedral_deg = -95"),
    ] {
        let out = dir.path().join("run");
        let (code, _, err) = samara(&["run", "--set", set, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(err.contains(key), "{set}: {err}");
        assert!(!out.exists(), "{set}: nothing written");
    }
}
