//! Nothing lost at the edges (issue 38, items 1–3): the viewer writes only
//! into folders samara wrote; a folder is locked from a command's first
//! look at it to its swap, so two commands into one folder never both
//! succeed; a fresh start of a sweep leaves no summary of the old one.

mod common;
use common::samara;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file below `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        if e.path().is_file() {
            out.insert(e.path(), std::fs::read(e.path()).unwrap());
        }
    }
    out
}

fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn wait_for(p: &Path) {
    let t0 = Instant::now();
    while !p.exists() && t0.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(p.exists(), "{} never appeared", p.display());
}

/// Item 1: a folder holding a run's files but no marker and no
/// `summary.json` is not a run folder; `view` refuses it and changes
/// nothing (it replaced the user's `flight.html` before).
#[test]
fn view_refuses_a_folder_samara_did_not_write() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("R");
    common::short_run(&run);
    let u1 = root.path().join("u1");
    std::fs::create_dir(&u1).unwrap();
    for f in ["timeseries.csv", "config.toml"] {
        std::fs::copy(run.join(f), u1.join(f)).unwrap();
    }
    std::fs::write(u1.join("flight.html"), "mine\n").unwrap();
    let before = snapshot(&u1);
    let (code, _, err) = samara(&["view", s(&u1)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("u1") && err.contains("neither a run folder"),
        "{err}"
    );
    assert_eq!(snapshot(&u1), before, "the folder is unchanged");
    // The run folder itself is shown, and keeps no lock file.
    let (code, _, err) = samara(&["view", s(&run)]);
    assert_eq!(code, 0, "{err}");
    assert!(run.join("flight.html").is_file());
    assert!(
        !run.join(".lock").exists(),
        "view leaves no lock file behind"
    );
}

/// Item 2, the reproduction: a long `run` holds its new folder from the
/// start; a `disperse` into it is told the folder is in use (exit 2), and
/// the other way round.
#[test]
fn a_second_command_into_a_folder_in_use_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let x = root.path().join("X");
    let mut run = spawn(&[
        "run",
        "--quiet",
        "--no-plots",
        "--out",
        s(&x),
        "--set",
        "integrator.t_end=40000",
        "--set",
        "integrator.output_every=10",
        "--set",
        "analysis.stop_when_tumbling=false",
    ]);
    // The run makes the folder (and locks it) before it computes.
    wait_for(&x);
    std::thread::sleep(Duration::from_millis(100));
    let (code, _, err) = samara(&[
        "disperse",
        "--quiet",
        "--no-plots",
        "--n",
        "4",
        "--set",
        "release.height=20",
        "--out",
        s(&x),
    ]);
    let running = run.try_wait().unwrap().is_none();
    run.kill().ok();
    run.wait().unwrap();
    assert!(running, "the run ended before the check; make it longer");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("in use by another samara command"), "{err}");

    // A disperse first: the run is refused, the ensemble's folder kept.
    let y = root.path().join("Y");
    let mut ens = spawn(&[
        "disperse",
        "--quiet",
        "--no-plots",
        "--n",
        "60000",
        "--set",
        "release.height=500",
        "--out",
        s(&y),
    ]);
    wait_for(&y.join("results.csv"));
    let (code, _, err) = samara(&["run", "--quiet", "--no-plots", "--out", s(&y)]);
    let running = ens.try_wait().unwrap().is_none();
    ens.kill().ok();
    ens.wait().unwrap();
    assert!(
        running,
        "the ensemble ended before the check; make it larger"
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("in use by another samara command"), "{err}");
    assert!(y.join("sweep.json").is_file() && y.join("results.csv").is_file());
    assert!(!y.join("summary.json").exists(), "no run swapped over it");
}

/// Item 2, the race: `run` and `fit` started together into one new folder,
/// ten times: exactly one succeeds each time, and the folder is wholly its.
#[test]
fn two_commands_started_together_never_both_succeed() {
    let root = tempfile::tempdir().unwrap();
    for trial in 0..10 {
        let x = root.path().join(format!("mix{trial}"));
        let a = spawn(&[
            "run",
            "--quiet",
            "--no-plots",
            "--set",
            "integrator.t_end=2",
            "--out",
            s(&x),
        ]);
        let b = spawn(&[
            "fit",
            "--quiet",
            "--no-plots",
            "--measured",
            "Acer saccharum",
            "--free",
            "aero.cm",
            "--out",
            s(&x),
        ]);
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let (ok_a, ok_b) = (a.status.success(), b.status.success());
        let why = format!(
            "trial {trial}: run {:?} {}; fit {:?} {}",
            a.status.code(),
            String::from_utf8_lossy(&a.stderr),
            b.status.code(),
            String::from_utf8_lossy(&b.stderr)
        );
        assert!(ok_a != ok_b, "exactly one succeeds: {why}");
        let loser = if ok_a { &b } else { &a };
        assert_eq!(loser.status.code(), Some(2), "{why}");
        let marker = std::fs::read_to_string(x.join(".samara-folder")).unwrap();
        if ok_a {
            assert_eq!(marker.trim(), "run", "{why}");
            assert!(x.join("summary.json").is_file() && !x.join("fit.json").exists());
        } else {
            assert_eq!(marker.trim(), "fit", "{why}");
            assert!(x.join("fit.json").is_file() && !x.join("summary.json").exists());
        }
    }
}

/// A command refused for its folder, or failing before its swap, leaves a
/// new folder as it found it: not there.
#[test]
fn a_failed_command_leaves_no_new_folder() {
    let root = tempfile::tempdir().unwrap();
    let x = root.path().join("new");
    let (code, _, err) = samara(&[
        "fit",
        "--quiet",
        "--measured",
        "no such seed",
        "--free",
        "aero.cm",
        "--out",
        s(&x),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        !x.exists(),
        "nothing made: {:?}",
        std::fs::read_dir(&x).ok()
    );
}

/// Item 18, last part: a write that fails inside the hidden staging folder
/// (here the file-size limit of a full disk, 1 kB) names the folder the user
/// asked for, not `.fit.staging-PID`, which is gone when they read it; the
/// exit status is 1 (the machine's fault) and nothing is left behind.
#[cfg(target_os = "linux")]
#[test]
fn a_failed_write_names_the_folder_asked_for_not_the_staging_folder() {
    let root = tempfile::tempdir().unwrap();
    let x = root.path().join("fit");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_samara"));
    cmd.args(["fit", "--quiet", "--no-plots"])
        .args(common::SUGAR_MAPLE_FIT)
        .args(["--out", s(&x)]);
    common::limit_file_size(&mut cmd, 1000);
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!("{}/fit.json", x.display())),
        "the file as the user will look for it: {err}"
    );
    assert!(!err.contains("staging"), "{err}");
    let left: Vec<_> = std::fs::read_dir(root.path()).unwrap().flatten().collect();
    assert!(left.is_empty(), "{left:?}");
}

/// Item 3: a `--fresh` rerun that fails (every flight diverges) leaves no
/// summary of the old ensemble beside its new record, and the folder is
/// then not shown as a complete ensemble.
#[test]
fn a_fresh_rerun_that_fails_leaves_no_old_summaries() {
    let root = tempfile::tempdir().unwrap();
    let fr = root.path().join("fr");
    let ens = |u_star: &str, fresh: bool| {
        let set = format!("wind.u_star={u_star}");
        let mut args = vec![
            "disperse",
            "--quiet",
            "--n",
            "50",
            "--set",
            "release.height=100",
            "--set",
            "wind.model=log",
            "--set",
            "wind.turbulence=ou",
            "--set",
            &set,
            "--out",
            s(&fr),
        ];
        if fresh {
            args.push("--fresh");
        }
        samara(&args)
    };
    let (code, _, err) = ens("0.55", false);
    assert_eq!(code, 0, "{err}");
    let summaries = [
        "landings.csv",
        "kernel.csv",
        "dispersal.json",
        "report.html",
    ];
    for f in summaries {
        assert!(fr.join(f).is_file(), "{f}");
    }
    let (code, _, err) = ens("1e10", true);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("diverged"), "{err}");
    for f in summaries
        .iter()
        .chain(&["paths.csv", "figures.json", "flight.html"])
    {
        assert!(
            !fr.join(f).exists(),
            "{f} of the old ensemble is still there"
        );
    }
    let (code, _, err) = samara(&["view", s(&fr)]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = samara(&["plot", s(&fr)]);
    assert_ne!(code, 0, "{err}");
    assert!(!fr.join("landings.png").exists());
}

/// Issue 38 item 7: `R_g` and the centre of rotation are those of the
/// motion relative to the air (MODEL §12), so a uniform wind changes no
/// steady value, `R_g` included (it read 0.2821 at wind 1 and 0.8466 at 3
/// against 0.0262 in still air).
#[test]
fn a_uniform_wind_changes_no_steady_value() {
    let steady = |sets: &[&str]| {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("r");
        let mut args = vec!["run", "--quiet", "--no-plots", "--json", "--out", s(&out)];
        for set in sets {
            args.extend(["--set", set]);
        }
        let (code, text, err) = samara(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let st = v.get("steady").cloned().unwrap_or(v);
        ["r_gyration", "w_d", "omega", "lambda"].map(|k| st[k].as_f64().unwrap())
    };
    let still = steady(&[]);
    for speed in ["1", "3"] {
        let w = format!("wind.speed={speed}");
        let windy = steady(&["wind.model=uniform", &w]);
        for (a, b) in still.iter().zip(&windy) {
            assert!(
                (a - b).abs() <= 1e-9 * a.abs(),
                "wind {speed}: {windy:?} vs {still:?}"
            );
        }
    }
    assert!(
        (still[0] - 0.0262).abs() < 5e-5,
        "R_g of the thesis case: {}",
        still[0]
    );
}

/// Issue 38 item 6: the same key twice in one command's axes is refused by
/// every command that takes axes (one shared check), with nothing written.
#[test]
fn the_same_key_twice_is_refused_by_every_command_with_axes() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("o");
    let o = s(&out);
    let cases: [Vec<&str>; 4] = [
        vec![
            "sweep",
            "--grid",
            "geometry.rod.dx=0:0.1:2",
            "--grid",
            "geometry.rod.dx=0:0.2:2",
            "--out",
            o,
        ],
        vec![
            "disperse",
            "--n",
            "2",
            "--set",
            "release.height=10",
            "--vary",
            "aero.cm=normal(0,1e308)",
            "--vary",
            "aero.cm=normal(0,1)",
            "--out",
            o,
        ],
        vec![
            "frontier",
            "--param",
            "rotor.dihedral_deg=0:40",
            "--param",
            "rotor.dihedral_deg=0:60",
            "--out",
            o,
        ],
        vec![
            "optimize",
            "--bounds",
            "aero.cm=-0.02:0",
            "--bounds",
            "aero.cm=-0.03:0",
            "--out",
            o,
        ],
    ];
    for args in cases {
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("given twice"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: nothing written");
    }
}
