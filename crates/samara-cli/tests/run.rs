//! `samara run` end to end: the output folder contract, outcomes, and bad
//! input (exit status 2 naming the key, never a panic).

mod common;
use common::samara;

use proptest::prelude::*;
use std::path::Path;
use std::process::Command;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn default_run_writes_the_folder_and_matches_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, stdout, err) = samara(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--json",
        "--no-plots",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        v,
        json(&out.join("summary.json")),
        "--json prints summary.json"
    );
    assert_eq!(v["outcome"], "autorotating");
    assert_eq!(v["regime"], "steady");
    assert!(v["reason"].is_null());
    let st = &v["steady"];
    let f = |k: &str| st[k].as_f64().unwrap();
    // MODEL §8's equilibrium to six digits; the last revolution's mean
    // at t = 60 is within 5e-6 of Ω and 0.0015° of β of it (the rest of
    // the transient), so 2e-5 and 0.005° (as in the library's flight.rs).
    assert!((f("w_d") / 2.79260 - 1.0).abs() < 2e-5);
    assert!((f("omega") / 3.54054 - 1.0).abs() < 2e-5);
    assert!((f("lambda") / 2.5386 - 1.0).abs() < 2e-5);
    assert!((f("beta_deg") - 17.023).abs() < 0.005);
    assert!((f("theta_deg") - -17.128).abs() < 0.005);
    assert!(f("r_gyration") > 0.0 && f("revolutions") > 25.0);
    for k in ["w_d", "omega", "beta_deg", "theta_deg"] {
        assert!(v["amplitude"][k].as_f64().unwrap() >= 0.0);
    }
    assert!((v["mass"]["mass"]["total"].as_f64().unwrap() - 0.0614505).abs() < 1e-7);
    assert!(v["timing"]["wall_s"].as_f64().unwrap() > 0.0);
    assert_eq!(v["timing"]["rhs_evals"].as_u64(), Some(6010));
    // The time series: named columns, one row per sample, no NaN.
    let ts = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = ts.lines().next().unwrap().split(',').collect();
    for col in [
        "t", "x", "y", "z", "u", "v", "w", "qw", "qx", "qy", "qz", "p", "q", "r", "w_d", "omega",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    for col in ["beta_deg", "theta_deg", "psi_deg", "lambda", "r_gyration"] {
        assert!(header.contains(&col), "missing column {col}");
    }
    assert_eq!(ts.lines().count(), 6002, "header + 6001 samples");
    assert!(!ts.contains("NaN") && !ts.contains("inf"));
    let span = std::fs::read_to_string(out.join("span.csv")).unwrap();
    assert_eq!(span.lines().count(), 101);
    // config.toml repeats the run exactly.
    let again = dir.path().join("again");
    let (code, stdout2, _) = samara(&[
        "run",
        "--config",
        out.join("config.toml").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--json",
        "--no-plots",
    ]);
    assert_eq!(code, 0);
    let w: serde_json::Value = serde_json::from_str(&stdout2).unwrap();
    assert_eq!(v["steady"], w["steady"]);
    assert_eq!(
        std::fs::read_to_string(again.join("timeseries.csv")).unwrap(),
        ts,
        "same configuration, same numbers"
    );
}

#[test]
fn table_shows_thesis_and_spec_references() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = samara(&["run", "--out", dir.path().to_str().unwrap(), "--no-plots"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("autorotating (steady)"), "{out}");
    assert!(
        out.contains("thesis 3.1") && out.contains("-20.4000"),
        "{out}"
    );
    assert!(out.contains("MODEL §8"), "{out}");
}

#[test]
fn thesis_geometry_is_not_autorotating_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, _) = samara(&[
        "run",
        "--preset",
        "thesis-geometry",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
        "--no-plots",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["outcome"], "not_autorotating");
    assert!(v["reason"].as_str().unwrap().contains("tumbling"));
    assert!(v["steady"].is_null());
}

#[test]
fn diverged_run_exits_3_with_a_message_its_results_and_no_nan() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = samara(&[
        "run",
        "--set",
        "integrator.dt=2",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
        "--no-plots",
    ]);
    // Issue 40, item 8: a diverged run says so in its exit status too; its
    // folder is written, the outcome in it.
    assert_eq!(code, 3, "a diverged run: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["outcome"], "diverged");
    assert!(err.contains("diverged"), "{err}");
    let ts = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    assert!(!ts.to_lowercase().contains("nan") && !ts.contains("inf"));
}

#[test]
fn si_units_add_columns_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("si.toml");
    std::fs::write(&cfg, "[units]\nchord_m = 0.02\n[integrator]\nt_end = 20\n").unwrap();
    let (code, out, err) = samara(&[
        "run",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        dir.path().join("o").to_str().unwrap(),
        "--json",
        "--no-plots",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = v["steady"]["w_d"].as_f64().unwrap();
    let w_si = v["si"]["steady"]["w_d_m_s"].as_f64().unwrap();
    assert!((w_si - w * (9.81f64 * 0.02).sqrt()).abs() < 1e-12);
    let ts = std::fs::read_to_string(dir.path().join("o/timeseries.csv")).unwrap();
    assert!(ts
        .lines()
        .next()
        .unwrap()
        .ends_with("w_d_m_s,omega_rad_s,omega_rev_s,r_gyration_m"));
}

#[test]
fn bad_configuration_exits_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    for (set, key) in [
        ("integrator.dt=0", "integrator.dt"),
        ("integrator.dt=-1", "integrator.dt"),
        ("integrator.t_end=nan", "integrator.t_end"),
        ("integrator.method=euler", "integrator.method"),
        ("integrator.output_every=0", "integrator.output_every"),
        ("integrator.dt=1e-12", "integrator.dt"),
        ("integrator.rtol=0", "integrator.rtol"),
        ("initial.omega0=inf", "initial.omega0"),
        ("initial.omega0=fast", "initial.omega0"),
        ("integrator.stepsize=1", "integrator.stepsize"),
        ("aero.strips=-3", "aero.strips"),
        ("aero.strips=1.5", "aero.strips"),
        ("units.chord_m=-1", "units.chord_m"),
        ("analysis.beta_max_deg=-5", "analysis.beta_max_deg"),
        ("aero.camber=0.5", "aero.camber"),
        ("aero.camber=nan", "aero.camber"),
        ("aero.drag_scale=0", "aero.drag_scale"),
        ("aero.alpha_shift_deg=45", "aero.alpha_shift_deg"),
        // Each term's coefficients, checked from its switch's declaration.
        ("aero.nut_cd=-1", "aero.nut_cd"),
        ("aero.rod_cd=-0.5", "aero.rod_cd"),
        ("aero.spanwise_cf=-0.01", "aero.spanwise_cf"),
        // The late step is RK4's (the default method is AB4).
        ("integrator.late_dt=0.05", "integrator.late_dt"),
        ("integrator.late_dt=-1", "integrator.late_dt"),
        ("integrator.late_from=nan", "integrator.late_from"),
    ] {
        let (code, _, err) = samara(&["run", "--out", o, "--no-plots", "--set", set]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(err.contains(key), "{set}: {err}");
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn bad_polar_input_exits_2_naming_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o");
    let o = o.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let nan = write("nan.csv", "-180,0,1\n0,nan,1\n180,0,1\n");
    let unsorted = write("unsorted.csv", "-180,0,1\n10,0,1\n5,0,1\n180,0,1\n");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "aero.polar=table".into(),
                "aero.table=/no/such/polar.csv".into(),
            ],
            "/no/such/polar.csv",
        ),
        (
            vec!["aero.polar=table".into(), format!("aero.table=\"{nan}\"")],
            "line 2",
        ),
        (
            vec![
                "aero.polar=table".into(),
                format!("aero.table=\"{unsorted}\""),
            ],
            "line 3",
        ),
        (vec!["aero.polar=table".into()], "aero.table"),
        (vec!["aero.polar=xfoil".into()], "aero.polar"),
    ];
    for (sets, needle) in cases {
        let mut args = vec!["run", "--out", o, "--no-plots"];
        for s in &sets {
            args.push("--set");
            args.push(s);
        }
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{sets:?}: {err}");
        assert!(err.contains(needle), "{sets:?}: {err}");
    }
}

const KEYS: &[&str] = &[
    "geometry.nut_radius",
    "geometry.max_chord_position",
    "geometry.rod.dx",
    "geometry.rod.dy",
    "geometry.rod.mass_fraction",
    "mass.inertia",
    "mass.principal.gamma_deg",
    "mass.cg",
    "fluid.density_ratio",
    "aero.strips",
    "aero.polar",
    "aero.cm",
    "initial.omega0",
    "integrator.method",
    "integrator.dt",
    "analysis.judge_revolutions",
    "preset",
    "nonsense.key",
    "geometry",
];

const VALUES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e-308",
    "nan",
    "inf",
    "\"x\"",
    "[1,2]",
    "{a=1}",
    "true",
    "0.3",
    "100000",
    "=",
    "",
    "thesis-geometry",
    "tensor",
    "fixed",
    "rk4",
    "adaptive",
    "sinusoidal",
    "1e-9",
    "9999999999999999999",
];

/// Output budget of one fuzz case [bytes].
const CASE_BYTES: u64 = 5_000_000;
/// Step budget of one fuzz case.
const CASE_STEPS: u64 = 1_000_000;

fn dir_bytes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .map(|it| {
            it.flatten()
                .map(|e| {
                    let m = e.metadata().unwrap();
                    if m.is_dir() {
                        dir_bytes(&e.path())
                    } else {
                        m.len()
                    }
                })
                .sum()
        })
        .unwrap_or(0)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a3a4a),
        .. ProptestConfig::default()
    })]

    /// Random overrides never make samara panic: it runs (0) or refuses (2).
    /// Whatever is drawn, a case may write at most `CASE_BYTES` (its output
    /// budget, which no drawn key can raise) and run for `CASE_STEPS` steps.
    #[test]
    fn random_overrides_never_panic(k in 0..KEYS.len(), v in 0..VALUES.len(), k2 in 0..KEYS.len(), v2 in 0..VALUES.len()) {
        let dir = tempfile::tempdir().unwrap();
        let a = format!("{}={}", KEYS[k], VALUES[v]);
        let b = format!("{}={}", KEYS[k2], VALUES[v2]);
        let budget = format!("output.max_bytes={CASE_BYTES}");
        let steps = format!("integrator.max_steps={CASE_STEPS}");
        let (code, _, err) = samara(&[
            "run", "--quiet", "--no-plots", "--out", dir.path().to_str().unwrap(),
            "--set", "integrator.t_end=0.3", "--set", &a, "--set", &b,
            "--set", &budget, "--set", &steps,
        ]);
        prop_assert!(code == 0 || code == 2, "{a} {b}: exit {code}: {err}");
        prop_assert!(!err.contains("panicked"), "{a} {b}: {err}");
        prop_assert!(dir_bytes(dir.path()) <= CASE_BYTES + 1_000_000, "{a} {b}: wrote too much");
    }
}

#[test]
fn a_closed_pipe_does_not_make_samara_panic() {
    use std::io::Read;
    use std::process::Stdio;
    let dir = tempfile::tempdir().unwrap();
    // `samara study` prints its summary, then draws figures for a while,
    // then prints again: that second write meets the closed pipe.
    let mut child = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args([
            "study",
            "rod-mass",
            "--quiet",
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read one byte, then hang up, as `samara … | head -c 1` does.
    let mut out = child.stdout.take().unwrap();
    let mut byte = [0u8; 1];
    let _ = out.read(&mut byte);
    drop(out);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let _ = child.wait();
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_optional_physics_values_exit_2_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    for (set, key) in [
        ("aero.nut_cd=-1", "aero.nut_cd"),
        ("aero.rod_cd=nan", "aero.rod_cd"),
        ("aero.spanwise_cf=inf", "aero.spanwise_cf"),
        ("aero.inflow=\"blade\"", "aero.inflow"),
        ("aero.tip_loss=true", "aero.tip_loss"),
        ("aero.polar=\"smooth\"", "aero.polar"),
    ] {
        let o = out.to_str().unwrap();
        for args in [
            vec!["run", "--set", set, "--out", o],
            vec!["steady", "--set", set],
            vec![
                "continue",
                "--param",
                "geometry.rod.dx=0:0.1",
                "--set",
                set,
                "--out",
                o,
            ],
        ] {
            let cmd = args[0];
            let (code, _, err) = samara(&args);
            assert_eq!(code, 2, "{cmd} --set {set}: {err}");
            assert!(
                err.starts_with(&format!("error: {key} = ")),
                "{cmd} --set {set}: {err}"
            );
        }
    }
    assert!(!out.exists(), "nothing is written for a bad configuration");
}

#[test]
fn a_run_with_inflow_reports_its_disk_and_the_strips_induced_velocity() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, tip: bool| {
        let out = dir.path().join(name);
        let tip = format!("aero.tip_loss={tip}");
        let (code, _, err) = samara(&[
            "run",
            "--quiet",
            "--no-plots",
            "--set",
            "aero.inflow=\"momentum\"",
            "--set",
            &tip,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        out
    };
    // A steady run: the disk of its last state is the steady one.
    let out = run("steady", false);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["regime"], "steady");
    let i = &s["inflow"];
    let (v_i, r_d, t, ct) = (
        i["v_i"].as_f64().unwrap(),
        i["disk_radius"].as_f64().unwrap(),
        i["thrust"].as_f64().unwrap(),
        i["thrust_coefficient"].as_f64().unwrap(),
    );
    let w_d = s["steady"]["w_d"].as_f64().unwrap();
    let omega = s["steady"]["omega_abs"].as_f64().unwrap();
    assert!((i["v_i_over_w_d"].as_f64().unwrap() - v_i / w_d).abs() < 1e-12);
    // The disk is about the span from G (2.17 c tip, CG near the root).
    assert!(r_d > 1.5 && r_d < 2.2, "{r_d}");
    // C_T = T / (π R_d² (|ω| R_d)²).
    let ct_steady = t / (std::f64::consts::PI * r_d.powi(2) * (omega * r_d).powi(2));
    assert!((ct / ct_steady - 1.0).abs() < 5e-3, "{ct} vs {ct_steady}");
    // In steady descent the thrust carries the net weight, nearly all of it
    // (the rest is the strips' drag off the axis).
    // Net weight rho m_s − V_s with rho = 300 (MODEL §6).
    let weight = 300.0 * s["mass"]["mass"]["total"].as_f64().unwrap()
        - s["mass"]["volume"].as_f64().unwrap();
    assert!(
        (t / weight - 1.0).abs() < 0.01,
        "thrust {t} vs net weight {weight}"
    );
    let span = std::fs::read_to_string(run("tip", true).join("span.csv")).unwrap();
    let mut lines = span.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&head[head.len() - 2..], &["v_i", "tip_factor"]);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 100);
    let n = head.len();
    assert!(rows
        .iter()
        .all(|r| (r[n - 2] - rows[0][n - 2]).abs() < 1e-15 && r[n - 2] > 0.0));
    // Prandtl's factor falls toward the tip, from nearly 1 at the root.
    assert!(rows[0][n - 1] > 0.99 && rows[99][n - 1] < 0.2);
    assert!(rows.windows(2).skip(10).all(|w| w[1][n - 1] <= w[0][n - 1]));
}

/// A run released at a height gets room to land, as an ensemble does: the
/// default t_end = 60 is raised to 3 H, said, and recorded in config.toml;
/// in a uniform wind of 1 the seed is carried about its flight time
/// downwind (Galilean invariance, MODEL §12.4: x = x_still + U t).
#[test]
fn a_run_with_a_ground_is_given_room_to_land_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let (code, text, err) = samara(&[
        "run",
        "--set",
        "release.height=500",
        "--set",
        "wind.model=\"uniform\"",
        "--set",
        "wind.speed=1",
        "--no-plots",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("integrator.t_end raised from 60.0 to 3 H = 1500.0"),
        "{text}"
    );
    let cfg = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(cfg.contains("t_end = 1500.0"), "{cfg}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let l = &s["landing"];
    let (x, t) = (l["x"].as_f64().unwrap(), l["time"].as_f64().unwrap());
    assert!((x - t).abs() < 2.0, "x {x} after t {t}");
}

#[test]
fn the_figures_a_run_draws_from_memory_are_those_plot_draws_from_its_files() {
    // `samara run` draws its figures and viewer from the samples it kept,
    // `samara plot` from `timeseries.csv`: the same numbers, so the same
    // files to the byte.
    let root = tempfile::tempdir().unwrap();
    let (a, b) = (root.path().join("a"), root.path().join("b"));
    let (code, _, err) = samara(&["run", "--quiet", "--out", a.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    std::fs::create_dir(&b).unwrap();
    for e in std::fs::read_dir(&a).unwrap().flatten() {
        std::fs::copy(e.path(), b.join(e.file_name())).unwrap();
    }
    let (code, _, err) = samara(&["plot", "--quiet", b.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let mut compared = 0;
    for e in std::fs::read_dir(&a).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".svg") || name.ends_with(".html") {
            let (x, y) = (
                std::fs::read(e.path()).unwrap(),
                std::fs::read(b.join(&name)).unwrap(),
            );
            assert!(x == y, "{name} differs");
            compared += 1;
        }
    }
    assert!(compared >= 7, "{compared} files compared");
}
