//! `samara inertia` end to end: the JSON contract (MODEL §4.1–4.3 values)
//! and every validation rule reported with exit status 2 and the field name.

mod common;
use common::samara;

#[test]
fn json_reproduces_model_4() {
    let (code, out, err) = samara(&["inertia", "--preset", "thesis-geometry", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = |p: &str| {
        v.pointer(p)
            .and_then(|x| x.as_f64())
            .unwrap_or_else(|| panic!("missing {p}"))
    };
    // Masses and CG to the printed digits (MODEL §4.1–4.2).
    assert!((f("/mass/total") - 0.0614505).abs() < 5e-8);
    assert!((f("/mass/wing") - (0.0027489 + 0.0027922)).abs() < 1e-7);
    assert!((f("/mass/nut") - 0.0497628).abs() < 5e-8);
    assert!((f("/mass/rod") - 0.0061466).abs() < 5e-8);
    assert!((f("/volume") - 0.0565332).abs() < 5e-8);
    assert!((f("/cg/0") - -0.018647).abs() < 5e-7);
    assert!((f("/cg/1") - 0.191464).abs() < 5e-7);
    assert_eq!(f("/cg/2"), 0.0);
    // Tensor elements within 1e-6 (MODEL §4.3).
    for (p, want) in [
        ("/inertia/tensor/0/0", 0.0139158),
        ("/inertia/tensor/0/1", 0.00060569),
        ("/inertia/tensor/1/0", 0.00060569),
        ("/inertia/tensor/1/1", 0.0020607),
        ("/inertia/tensor/2/2", 0.0156290),
        ("/inertia/tensor/0/2", 0.0),
        ("/inertia/tensor/1/2", 0.0),
        ("/inertia/principal/I_px", 0.0139466),
        ("/inertia/principal/I_py", 0.0020299),
        ("/inertia/principal/I_pz", 0.0156290),
    ] {
        assert!((f(p) - want).abs() < 1e-6, "{p}: {} vs {want}", f(p));
    }
    assert!((f("/inertia/gamma_deg") - 2.917).abs() < 0.01);
    assert_eq!(v["source"], "geometry");

    let (code, out, _) = samara(&["inertia", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["source"], "override");
    assert!((v["inertia"]["gamma_deg"].as_f64().unwrap() - 9.5797).abs() < 1e-9);
}

#[test]
fn table_shows_the_thesis_beside_ours() {
    let (code, out, _) = samara(&["inertia", "--preset", "thesis-geometry"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("thesis") && out.contains("0.0615") && out.contains("9.5797"),
        "{out}"
    );
    assert!(out.contains("2.917"), "{out}");
}

#[test]
fn overrides_from_the_command_line() {
    let (code, out, err) = samara(&[
        "inertia",
        "--preset",
        "thesis-geometry",
        "--json",
        "--set",
        "geometry.rod.mass_fraction=0.2",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let total = v["mass"]["total"].as_f64().unwrap();
    assert!((total - 0.0614505).abs() < 5e-8, "total mass is kept");
    assert!((v["mass"]["rod"].as_f64().unwrap() - 0.2 * total).abs() < 1e-12);

    let (code, out, _) = samara(&[
        "inertia",
        "--json",
        "--set",
        "mass.cg=fixed",
        "--set",
        "mass.cg_x=0.01",
        "--set",
        "mass.cg_y=0.2",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["cg"][0].as_f64(), Some(0.01));
    assert_eq!(v["cg_source"], "override");

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("seed.toml");
    std::fs::write(
        &path,
        "preset = \"thesis-geometry\"\n[geometry.rod]\ndx = 0.1\n",
    )
    .unwrap();
    let (code, out, err) = samara(&["inertia", "--json", "--config", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["source"], "geometry");
    let (_, nominal, _) = samara(&["inertia", "--json", "--preset", "thesis-geometry"]);
    let n: serde_json::Value = serde_json::from_str(&nominal).unwrap();
    assert!(
        v["cg"][0].as_f64().unwrap() > n["cg"][0].as_f64().unwrap(),
        "moving the rod back moves the CG back"
    );
}

/// Every validation rule of MODEL §3.2 (and the overrides of §4.5), fed
/// through the CLI: exit status 2 and a message naming the field.
#[test]
fn every_validation_rule_exits_2_naming_the_field() {
    let cases: &[(&[&str], &str)] = &[
        (&["geometry.nut_radius=0"], "geometry.nut_radius"),
        (&["geometry.nut_radius=-0.1"], "geometry.nut_radius"),
        (&["geometry.nut_radius=0.5"], "geometry.nut_radius"),
        (
            &["geometry.nut_radius=0.3", "geometry.max_chord_position=0.2"],
            "geometry.nut_radius",
        ),
        (&["geometry.nut_radius=nan"], "geometry.nut_radius"),
        (&["geometry.nut_radius=inf"], "geometry.nut_radius"),
        (&["geometry.nut_oblateness=0"], "geometry.nut_oblateness"),
        (&["geometry.nut_oblateness=1.2"], "geometry.nut_oblateness"),
        (
            &["geometry.max_chord_position=1.2"],
            "geometry.max_chord_position",
        ),
        (
            &["geometry.max_chord_position=0"],
            "geometry.max_chord_position",
        ),
        (
            &["geometry.max_chord_position=1"],
            "geometry.max_chord_position",
        ),
        (&["geometry.wing_thickness=0"], "geometry.wing_thickness"),
        (&["geometry.wing_thickness=0.5"], "geometry.wing_thickness"),
        (
            &["geometry.nut_density_ratio=-1"],
            "geometry.nut_density_ratio",
        ),
        (&["geometry.rod.diameter=0"], "geometry.rod.diameter"),
        (
            &["geometry.rod.length_fraction=0"],
            "geometry.rod.length_fraction",
        ),
        (
            &["geometry.rod.length_fraction=1.1"],
            "geometry.rod.length_fraction",
        ),
        (
            &["geometry.rod.density_ratio=0"],
            "geometry.rod.density_ratio",
        ),
        (&["geometry.rod.dx=-0.05"], "geometry.rod.dx"),
        (&["geometry.rod.dx=0.7"], "geometry.rod.dx"),
        (&["geometry.rod.dy=0.44"], "geometry.rod.dy"),
        (&["geometry.rod.dy=-0.1"], "geometry.rod.dy"),
        (
            &["geometry.rod.dx=0.2", "geometry.rod.dy=0.425"],
            "geometry.rod.dx",
        ),
        (&["geometry.rod.dx=nan"], "geometry.rod.dx"),
        (
            &["geometry.rod.mass_fraction=-0.1"],
            "geometry.rod.mass_fraction",
        ),
        (
            &["geometry.rod.mass_fraction=0.95"],
            "geometry.rod.mass_fraction",
        ),
        (
            &[
                "geometry.rod.enabled=false",
                "geometry.rod.mass_fraction=0.1",
            ],
            "geometry.rod.mass_fraction",
        ),
        (&["fluid.density_ratio=0"], "fluid.density_ratio"),
        (&["fluid.density_ratio=-300"], "fluid.density_ratio"),
        (&["mass.principal.I_px=-1"], "mass.principal.I_px"),
        (&["mass.principal.I_pz=0.1"], "mass.principal"),
        (
            &["mass.principal.gamma_deg=nan"],
            "mass.principal.gamma_deg",
        ),
        (
            &["mass.inertia=tensor", "mass.tensor.xy=0.05"],
            "mass.tensor",
        ),
        (&["mass.cg=fixed", "mass.cg_x=nan"], "mass.cg_x"),
        (&["mass.total=0"], "mass.total"),
        (&["aero.strips=0"], "aero.strips"),
        (&["geometry.rod.dx=abc"], "geometry.rod.dx"),
        (&["geometry.rod.length=1"], "geometry.rod.length"),
        (&["mass.inertia=magic"], "mass.inertia"),
        (&["preset=bogus"], "preset"),
    ];
    for (sets, field) in cases {
        let mut args = vec!["inertia"];
        for s in *sets {
            args.push("--set");
            args.push(s);
        }
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{sets:?} should be rejected; stderr: {err}");
        assert!(
            err.contains(field),
            "{sets:?}: message should name {field}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn bad_files_and_flags_exit_2() {
    let (code, _, err) = samara(&["inertia", "--config", "/nonexistent/seed.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/seed.toml"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "[geometry\n").unwrap();
    let (code, _, err) = samara(&["inertia", "--config", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad.toml"), "{err}");
    let (code, _, _) = samara(&["inertia", "--set", "novalue"]);
    assert_eq!(code, 2);
    let (code, _, _) = samara(&["inertia", "--bogus-flag"]);
    assert_eq!(code, 2);
}
