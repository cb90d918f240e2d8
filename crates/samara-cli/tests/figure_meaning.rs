//! Issue 40, item 13: figures that do not mislead. A dispersal of a seed
//! with `[units]` is drawn in metres (the landings' and the kernel's axes
//! and ranges are the CSV's distances times the chord); a sweep draws no
//! figure of a quantity that is the same at every point and its report
//! says which were left out; a frontier records on which side of each
//! located point its branch is stable.

mod common;
use common::samara;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn a_dispersal_with_units_is_drawn_in_metres() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::example_seed("sycamore-a.toml");
    let out = dir.path().join("d");
    let (code, _, err) = samara(&[
        "disperse",
        "--config",
        s(&cfg),
        "--n",
        "40",
        "--set",
        "release.height_m=3",
        "--set",
        "wind.model=log",
        "--set",
        "wind.u_star=0.3",
        "--set",
        "wind.turbulence=ou",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    let chord = json(&out.join("dispersal.json"))["chord_m"]
        .as_f64()
        .unwrap();
    assert!((chord - 0.0153897).abs() < 1e-6, "{chord}");
    // The farthest landing along x, in c from the CSV, in m on the axes.
    let text = std::fs::read_to_string(out.join("landings.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let ix = header.iter().position(|c| *c == "x").unwrap();
    let x_max = rows
        .filter_map(|l| l.split(',').nth(ix)?.parse::<f64>().ok())
        .fold(f64::NEG_INFINITY, f64::max);
    let figs = json(&out.join("figures.json"));
    let landings = &figs[0]["panels"][0];
    let (lo, hi) = (
        landings["x_range"][0].as_f64().unwrap(),
        landings["x_range"][1].as_f64().unwrap(),
    );
    assert!(
        lo < x_max * chord && x_max * chord < hi && hi < 2.0 * x_max * chord,
        "x range [{lo}, {hi}] m against the farthest landing {} m",
        x_max * chord
    );
    let svg = std::fs::read_to_string(out.join("landings.svg")).unwrap();
    assert!(
        svg.contains("x_L [m]") && svg.contains("flight time"),
        "landings axes"
    );
    let svg = std::fs::read_to_string(out.join("kernel.svg")).unwrap();
    assert!(svg.contains("landing distance r [m]") && svg.contains("[1/m]"));
    let k = &figs[1]["panels"][0]["x_range"];
    assert!(
        k[1].as_f64().unwrap() < 3.0 * x_max * chord,
        "kernel in m: {k}"
    );
}

#[test]
fn a_sweep_draws_no_flat_quantity_and_says_which() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sw");
    let (code, _, err) = samara(&[
        "sweep",
        "--grid",
        "aero.cm=-0.024:0.0:4",
        "--list",
        "aero.polar=dickinson1999,dickinson1999-smooth",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    // The moment coefficient moves neither the mass nor the CG.
    for flat in ["ixx_c", "iyy_c", "cg_x", "gamma_deg"] {
        assert!(
            !out.join(format!("line-{flat}.png")).exists(),
            "{flat} drawn"
        );
    }
    for moving in ["w_d", "omega", "beta_deg"] {
        assert!(
            out.join(format!("line-{moving}.png")).exists(),
            "{moving} not drawn"
        );
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("Not drawn, the same at every point of the sweep: gamma_deg, ixx_c"),
        "the report names what it left out"
    );
}

/// At a fold both neighbours of the turning point lie on one side of it
/// in the key: the side where the branch exists. Every located point that
/// bounds stable autorotation says which side that is.
#[test]
fn a_frontier_records_the_side_where_its_branch_is_stable() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fr");
    let (code, _, err) = samara(&["frontier", "--lines", "6", "--quiet", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(out.join("frontier.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|c| *c == n).unwrap();
    let (kind, stable, side) = (col("kind"), col("bounds_stable"), col("stable_side"));
    let mut sided = 0;
    for r in rows {
        let c: Vec<&str> = r.split(',').collect();
        assert!(["-1", "0", "1"].contains(&c[side]), "{r}");
        if c[stable] == "true" && c[kind] == "fold" {
            assert_ne!(
                c[side], "0",
                "a fold bounding a stable branch has a side: {r}"
            );
            sided += 1;
        }
        if c[stable] == "false" {
            assert_eq!(c[side], "0", "{r}");
        }
    }
    assert!(sided > 0, "no fold bounding stable autorotation located");
    let figs = json(&out.join("figures.json"));
    assert!(figs[0]["caption"].as_str().unwrap().contains("blue stroke"));
}
