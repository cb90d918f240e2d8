//! `samara sweep` and `samara study` end to end: flags, exit codes, and a
//! real kill-and-resume.

mod common;
use common::samara;

use std::path::Path;
use std::process::{Command, Stdio};

/// `results.csv` without its last column (`wall_s`, a measurement).
fn results(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("results.csv"))
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string())
        .collect()
}

#[test]
fn malformed_axes_exit_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    for (args, needle) in [
        (
            vec!["sweep", "--grid", "geometry.rod.dx=0:0.3", "--out", o],
            "--grid geometry.rod.dx=0:0.3",
        ),
        (
            vec!["sweep", "--grid", "geometry.rod.dx=0:x:3", "--out", o],
            "--grid",
        ),
        (vec!["sweep", "--grid", "=0:1:3", "--out", o], "--grid"),
        (
            vec!["sweep", "--list", "geometry.rod.dx", "--out", o],
            "--list",
        ),
        (vec!["sweep", "--out", o], "--grid"),
        (
            vec!["sweep", "--grid", "geometry.rod.length=0:1:3", "--out", o],
            "geometry.rod.length",
        ),
        // More threads than any machine has cores: the bad axis gets its
        // error alone, not the --jobs warning before it.
        (
            vec![
                "sweep",
                "--grid",
                "geometry.rod.nope=0:1:3",
                "--jobs",
                "4096",
                "--out",
                o,
            ],
            "error: axis geometry.rod.nope",
        ),
        (
            vec![
                "sweep",
                "--grid",
                "geometry.rod.dx=0:0.1:2",
                "--jobs",
                "0",
                "--out",
                o,
            ],
            "--jobs",
        ),
        (vec!["study", "rod-speed", "--out", o], "rod-speed"),
    ] {
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
    }
}

#[test]
fn an_all_invalid_sweep_exits_0_with_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = samara(&[
        "sweep",
        "--grid",
        "geometry.rod.dy=0.5:0.7:3",
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("3 points: 0 autorotating, 0 not autorotating, 0 diverged, 3 invalid"),
        "{out}"
    );
    assert!(out.contains("no autorotation"), "{out}");
    let text = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
    assert_eq!(text.lines().count(), 4);
    assert!(dir.path().join("sweep.json").exists());
}

#[test]
fn sweep_json_records_the_command_config_and_grid() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = samara(&[
        "sweep",
        "--grid",
        "fluid.density_ratio=250:350:3",
        "--list",
        "integrator.method=ab4,rk4",
        "--set",
        "integrator.t_end=20",
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("sweep.json")).unwrap())
            .unwrap();
    assert!(v["command"]
        .as_str()
        .unwrap()
        .contains("--grid fluid.density_ratio=250:350:3"));
    assert!(v["base_config"].as_str().unwrap().contains("t_end = 20"));
    assert_eq!(v["axes"][0]["key"], "fluid.density_ratio");
    assert_eq!(v["axes"][0]["values"][1].as_f64(), Some(300.0));
    assert_eq!(v["axes"][1]["values"][1], "rk4");
    assert_eq!(v["points"].as_u64(), Some(6));
    let header = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
    let header = header.lines().next().unwrap();
    for col in [
        "index",
        "fluid.density_ratio",
        "integrator.method",
        "outcome",
        "reason",
        "w_d",
        "omega",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    for col in [
        "lambda",
        "beta_deg",
        "theta_deg",
        "r_gyration",
        "cf_x",
        "cm_z",
        "cg_x",
        "ixx_c",
        "ixy_b",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    for col in ["I_px", "I_py", "I_pz", "gamma_deg", "norberg", "wall_s"] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
}

#[test]
fn killed_sweep_resumes_to_the_same_results() {
    let args = |dir: &Path| {
        vec![
            "sweep".to_string(),
            "--grid".into(),
            "initial.omega0=1:3:30".into(),
            "--set".into(),
            "integrator.t_end=200".into(),
            "--set".into(),
            "analysis.stop_when_steady=false".into(),
            "--jobs".into(),
            "1".into(),
            "--quiet".into(),
            "--out".into(),
            dir.to_str().unwrap().into(),
        ]
    };
    let whole = tempfile::tempdir().unwrap();
    let a: Vec<String> = args(whole.path());
    let (code, _, err) = samara(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");

    let dir = tempfile::tempdir().unwrap();
    let a = args(dir.path());
    let mut child = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(&a)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once a few rows have landed (or let it finish on a fast machine).
    let csv = dir.path().join("results.csv");
    loop {
        let rows = std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count());
        if rows >= 6 {
            let _ = child.kill();
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.wait();
    let (code, out, err) = samara(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("computed"), "{out}");
    assert_eq!(results(dir.path()), results(whole.path()));
}

#[test]
fn study_runs_and_summarises() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = samara(&[
        "study",
        "rod-mass",
        "--preset",
        "thesis-geometry",
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("41 points"), "{out}");
    assert!(
        out.contains("autorotating for rod mass fraction f in"),
        "{out}"
    );
    assert!(
        out.contains("slowest descent") && out.contains("highest tip speed ratio"),
        "{out}"
    );
}
