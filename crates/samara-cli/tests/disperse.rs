//! `samara disperse`: reproducible ensembles (any thread count, after an
//! interruption) and clear refusals of bad input.

mod common;
use common::samara;

const CASE: [&str; 8] = [
    "--set",
    "release.height=60",
    "--set",
    "wind.model=\"log\"",
    "--set",
    "wind.u_star=0.3",
    "--set",
    "wind.turbulence=\"ou\"",
];

fn ensemble(dir: &std::path::Path, jobs: &str, n: &str) -> (i32, String, String) {
    let mut args = vec![
        "disperse",
        "--quiet",
        "--n",
        n,
        "--jobs",
        jobs,
        "--vary",
        "geometry.rod.mass_fraction=normal(0.1,0.002)",
        "--set",
        "release.random_attitude=true",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend(CASE);
    samara(&args)
}

#[test]
fn an_ensemble_is_the_same_with_any_thread_count_and_after_an_interruption() {
    let root = tempfile::tempdir().unwrap();
    let (a, b) = (root.path().join("a"), root.path().join("b"));
    let (code, out, err) = ensemble(&a, "1", "24");
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("24 flights"), "{out}");
    let (code, _, err) = ensemble(&b, "2", "24");
    assert_eq!(code, 0, "{err}");
    let read = |d: &std::path::Path| std::fs::read(d.join("landings.csv")).unwrap();
    assert_eq!(
        read(&a),
        read(&b),
        "landings.csv differs between --jobs 1 and 2"
    );
    // As if killed after 9 flights: keep the header and 9 rows, rerun.
    let results = b.join("results.csv");
    let text = std::fs::read_to_string(&results).unwrap();
    let cut: Vec<&str> = text.lines().take(10).collect();
    std::fs::write(&results, cut.join("\n") + "\n").unwrap();
    let (code, out, err) = ensemble(&b, "2", "24");
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("computed 15 now"), "{out}");
    assert_eq!(read(&a), read(&b), "landings.csv differs after the resume");
    // Every flight drew its own rod mass fraction, landed and was judged.
    let land = String::from_utf8(read(&a)).unwrap();
    let rows: Vec<&str> = land.lines().skip(1).collect();
    assert_eq!(rows.len(), 24);
    let fracs: std::collections::BTreeSet<&str> =
        rows.iter().map(|r| r.split(',').nth(2).unwrap()).collect();
    assert_eq!(fracs.len(), 24, "draws repeat");
    assert!(rows.iter().all(|r| r.contains(",true,")));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("dispersal.json")).unwrap()).unwrap();
    assert_eq!(v["flights"], 24);
    assert!(v["median"].as_f64().unwrap() > 0.0);
    assert!(a.join("kernel.csv").exists());
}

#[test]
fn bad_dispersal_input_exits_2_naming_the_key() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("never");
    let o = out.to_str().unwrap();
    for (sets, key) in [
        (vec!["release.height=-5"], "release.height"),
        (
            vec![
                "release.height=50",
                "wind.model=\"log\"",
                "wind.u_star=0.3",
                "wind.roughness=0",
            ],
            "wind.roughness",
        ),
        (
            vec![
                "release.height=2",
                "wind.model=\"log\"",
                "wind.u_star=0.3",
                "wind.displacement=1.5",
            ],
            "release.height",
        ),
        (vec!["wind.model=\"log\"", "wind.u_star=0.3"], "wind.model"),
        (vec![], "release.height"),
    ] {
        // More threads than any machine has cores: a bad request still gets
        // its error alone, not the --jobs warning before it.
        let mut args = vec![
            "disperse", "--quiet", "--n", "3", "--jobs", "4096", "--out", o,
        ];
        for s in &sets {
            args.push("--set");
            args.push(s);
        }
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{sets:?}: {err}");
        assert!(err.starts_with(&format!("error: {key}")), "{sets:?}: {err}");
    }
    for bad in [
        "geometry.rod.dx=gauss(0,1)",
        "geometry.rod.dx=normal(0)",
        "geometry.rod.dx=uniform(2,1)",
        "nope.key=normal(0,1)",
    ] {
        let (code, _, err) = samara(&[
            "disperse",
            "--quiet",
            "--n",
            "3",
            "--set",
            "release.height=20",
            "--vary",
            bad,
            "--out",
            o,
        ]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(
            err.contains("--vary") || err.contains("nope"),
            "{bad}: {err}"
        );
    }
    // Issue 24 items 10 and 11: seeds past 2^63 panicked or wrapped, and
    // a huge --n allocated before checking; both are refused at once.
    for (extra, expect) in [
        (
            vec!["--seed", "9223372036854775808", "--n", "3"],
            "--seed 9223372036854775808",
        ),
        (
            vec!["--seed", "9223372036854775807", "--n", "6"],
            "must stay below 2^63",
        ),
        (
            vec!["--n", "1000000000000"],
            "--n 1000000000000: at most 10000000",
        ),
    ] {
        let mut args = vec![
            "disperse",
            "--quiet",
            "--set",
            "release.height=20",
            "--out",
            o,
        ];
        args.extend(extra);
        let clock = std::time::Instant::now();
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(expect), "{expect}: {err}");
        // Not a timing test of the product: a check after building 10^12
        // flights would abort or take hours, one before it is immediate.
        assert!(clock.elapsed().as_secs() < 30);
    }
    assert!(!out.exists(), "nothing written for bad input");
}

#[test]
fn the_point_particle_twin_is_the_particle_ensemble_with_the_same_gusts() {
    let root = tempfile::tempdir().unwrap();
    let (a, b) = (root.path().join("a"), root.path().join("b"));
    let run = |dir: &std::path::Path, particle: bool| {
        let mut args = vec![
            "disperse",
            "--quiet",
            "--no-plots",
            "--n",
            "16",
            "--seed",
            "7",
            "--out",
            dir.to_str().unwrap(),
        ];
        if particle {
            args.push("--particle");
        }
        args.extend(CASE);
        let (code, out, err) = samara(&args);
        assert_eq!(code, 0, "{err}");
        out
    };
    let seeds = run(&a, false);
    run(&b, true);
    let json = |d: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("dispersal.json")).unwrap()).unwrap()
    };
    let (twin, alone) = (json(&a), json(&b));
    assert_eq!(twin["particles"]["mean"], alone["mean"]);
    assert_eq!(twin["particles"]["median"], alone["median"]);
    assert!(
        seeds.contains("as point particles at w_d = 2.79"),
        "{seeds}"
    );
    // --seed 7 is wind.seed 7: flight 0 is seed 7.
    let land = std::fs::read_to_string(a.join("landings.csv")).unwrap();
    assert!(land.lines().nth(1).unwrap().starts_with("0,7,"), "{land}");
}

/// One flight is an ensemble, and identical distances (still air, no
/// turbulence) have no spread to fit: both say so, print no NaN or inf and
/// still write the landings.
#[test]
fn one_flight_or_identical_distances_give_landings_and_the_reason_no_kernel_fits() {
    let dir = tempfile::tempdir().unwrap();
    for (n, h, why) in [
        ("1", "release.height=200", "two or more distinct distances"),
        ("4", "release.height=20", "all 4 distances are the same"),
    ] {
        let out = dir.path().join(format!("d{n}"));
        let (code, text, err) = samara(&[
            "disperse",
            "--n",
            n,
            "--set",
            h,
            "--quiet",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(text.contains(why), "{text}");
        for bad in ["NaN", "inf"] {
            assert!(!text.contains(bad), "{text}");
        }
        assert!(out.join("landings.csv").exists());
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("dispersal.json")).unwrap())
                .unwrap();
        assert!(v["wald"].is_null() && v["two_dt"].is_null(), "{v}");
        assert!(v["no_fit"].as_str().unwrap().contains(why));
        // From 200 c the release height raised t_end from 60 to 3 H, and it
        // says so; from 20 c, 3 H = 60 needs no raise.
        assert_eq!(
            text.contains("integrator.t_end raised from 60.0 to 3 H = 600.0"),
            n == "1",
            "{text}"
        );
    }
}

/// Ensembles where nothing lands say why: every flight diverged, every
/// flight was invalid (with the input named), or the release height needs
/// more steps than allowed (the height named, not the step).
#[test]
fn ensembles_that_cannot_land_say_why_naming_the_input() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (set, want)) in [
        ("integrator.dt=1", "all 3 flights diverged"),
        // The key the user set (issue 38, item 18: `initial.state` before).
        ("initial.omega0=1e6", "invalid: initial.omega0"),
    ]
    .into_iter()
    .enumerate()
    {
        let out = dir.path().join(format!("x{i}"));
        let (code, _, err) = samara(&[
            "disperse",
            "--n",
            "3",
            "--set",
            "release.height=50",
            "--set",
            set,
            "--quiet",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(want), "{err}");
        assert!(!err.contains("raise integrator.t_end"), "{err}");
    }
    let out = dir.path().join("high");
    let (code, _, err) = samara(&[
        "disperse",
        "--n",
        "3",
        "--set",
        "release.height=1e12",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.starts_with("error: release.height = "), "{err}");
    assert!(err.len() < 300, "{err}");
    assert!(!out.exists());
}

#[test]
fn the_fast_accuracy_lands_where_the_reference_does_flight_by_flight() {
    // The error budget of `--accuracy fast` (docs/PERFORMANCE.md measures
    // it on 10 000 flights from 500 c): the same flights flown both ways
    // land within 0.1 % (median) and 1 % (99th percentile) of each other,
    // with the same outcome, and the kernel's mean within 0.5 %.
    let root = tempfile::tempdir().unwrap();
    let fly = |acc: &str| -> Vec<(String, f64)> {
        let dir = root.path().join(acc);
        let mut args = vec![
            "disperse",
            "--quiet",
            "--no-plots",
            "--n",
            "120",
            "--accuracy",
            acc,
            "--set",
            "release.height=150",
            "--set",
            "wind.model=\"log\"",
            "--set",
            "wind.u_star=0.55",
            "--set",
            "wind.turbulence=\"ou\"",
            "--out",
        ];
        let d = dir.to_str().unwrap().to_string();
        args.push(&d);
        let (code, out, err) = samara(&args);
        assert_eq!(code, 0, "{out}{err}");
        if acc == "fast" {
            assert!(
                out.contains("accuracy: fast (integrator.method=rk4, integrator.dt=0.25"),
                "{out}"
            );
        } else {
            assert!(out.contains("accuracy: reference"), "{out}");
        }
        let t = ::samara::table::Table::read(&dir.join("landings.csv")).unwrap();
        (0..t.rows.len())
            .map(|i| {
                (
                    t.text(i, "outcome").unwrap().to_string(),
                    t.num(i, "distance").unwrap_or(f64::NAN),
                )
            })
            .collect()
    };
    let (reference, fast) = (fly("reference"), fly("fast"));
    assert_eq!(reference.len(), 120);
    let mut rel = Vec::new();
    for ((oa, ra), (ob, rb)) in reference.iter().zip(&fast) {
        assert_eq!(oa, ob, "outcomes differ");
        rel.push((rb - ra).abs() / ra);
    }
    rel.sort_by(f64::total_cmp);
    let (median, p99) = (rel[60], rel[118]);
    assert!(
        median < 1e-3 && p99 < 1e-2,
        "median {median:e}, 99 % {p99:e}"
    );
    let mean = |v: &[(String, f64)]| v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(&reference), mean(&fast));
    assert!((mb / ma - 1.0).abs() < 5e-3, "means {ma} and {mb}");
}

#[test]
fn the_fast_accuracy_says_its_budget_is_not_for_tumbling_seeds() {
    // thesis-geometry has no steady autorotation: the budget measured on an
    // autorotating seed does not hold for its chaotic, tumbling flights.
    let root = tempfile::tempdir().unwrap();
    let run = |preset: &str| {
        let out = root.path().join(preset);
        let (code, text, err) = samara(&[
            "disperse",
            "--quiet",
            "--no-plots",
            "--preset",
            preset,
            "--n",
            "3",
            "--set",
            "release.height=20",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        text
    };
    assert!(run("thesis-geometry").contains("this case has no steady autorotation"));
    assert!(!run("thesis").contains("no steady autorotation"));
}

/// Issue 41, item 3: an ensemble's rows are typed. A flight whose drawn
/// configuration is invalid says so in `outcome`, `false` in `landed` (a
/// boolean column, whatever the row) and its error in `reason`; a flight
/// has an empty `reason`.
#[test]
fn an_invalid_draw_keeps_its_error_in_its_own_column() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let (code, _, err) = samara(&[
        "disperse",
        "--n",
        "6",
        "--set",
        "release.height=10",
        "--vary",
        "geometry.nut_radius=uniform(0.2,0.9)",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let t = samara::table::Table::read(&out.join("results.csv")).unwrap();
    let (mut invalid, mut flown) = (0, 0);
    for r in 0..t.rows.len() {
        let landed = t.text(r, "landed").unwrap();
        assert!(
            landed == "true" || landed == "false",
            "row {r}: landed = {landed}"
        );
        let reason = t.text(r, "reason").unwrap();
        if t.text(r, "outcome") == Some("invalid") {
            invalid += 1;
            assert_eq!(landed, "false");
            assert!(
                reason.contains("geometry.nut_radius") && reason.contains("must be < 0.5"),
                "{reason}"
            );
        } else {
            flown += 1;
            assert!(reason.is_empty(), "row {r}: {reason}");
        }
    }
    assert!(invalid > 0 && flown > 0, "{invalid} invalid, {flown} flown");
}
