//! Faults a user can provoke: each test reproduces one way samara could lose
//! data, mislead, or exhaust the machine, and checks that it does not.

mod common;
use common::samara;
use std::time::Instant;

/// The case that once wrote 77 GB: `dt = 1e-9` to `t_end = 0.3` is 3e8
/// steps. It must be refused up front, naming the key, with nothing written.
#[test]
fn a_run_of_hundreds_of_millions_of_steps_is_refused_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let clock = Instant::now();
    let (code, _, err) = run_no_plots(
        out.to_str().unwrap(),
        &["integrator.t_end=0.3", "integrator.dt=1e-9"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("integrator.dt"), "{err}");
    assert!(err.contains("integrator.max_steps"), "{err}");
    assert!(!out.exists(), "nothing may be written");
    // Not a timing assertion on the product: a refusal that ran the
    // 3e8 steps would take minutes, a refusal up front well under 30 s.
    assert!(clock.elapsed().as_secs() < 30);
}

/// Within the step budget but over the output budget: 6e7 samples of
/// about 800 bytes is about 48 GB.
#[test]
fn a_run_whose_series_would_be_tens_of_gigabytes_is_refused_with_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, _, err) = run_no_plots(out.to_str().unwrap(), &["integrator.dt=1e-6"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("integrator.output_every"), "{err}");
    assert!(err.contains("output.max_bytes"), "{err}");
    assert!(err.contains("48.0 GB"), "the estimate: {err}");
    assert!(!out.exists(), "nothing may be written");
}

/// The budget is the user's to raise: with it raised, the same series is
/// refused only by the step budget, and a small series under a small
/// budget runs.
#[test]
fn the_output_budget_is_a_setting() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, _, err) = run_no_plots(
        out.to_str().unwrap(),
        &["integrator.t_end=1", "output.max_bytes=10000"],
    );
    // 1 / 0.01 = 100 steps: at most 102 samples of 40 cells of 20 bytes.
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("81.6 kB"), "{err}");
    let (code, _, err) = run_no_plots(
        out.to_str().unwrap(),
        &["integrator.t_end=1", "output.max_bytes=100000"],
    );
    assert_eq!(code, 0, "{err}");
    let size = std::fs::metadata(out.join("timeseries.csv")).unwrap().len();
    assert!(size <= 100_000, "{size}");
}

// ---------------------------------------------------------------------------
// Helpers

/// `samara run --quiet --no-plots --out OUT` with `--set` for each of `sets`.
fn run_no_plots(out: impl AsRef<std::ffi::OsStr>, sets: &[&str]) -> (i32, String, String) {
    let out = Path::new(out.as_ref()).to_str().unwrap().to_string();
    let mut args = vec!["run", "--quiet", "--no-plots", "--out", &out];
    for set in sets {
        args.extend(["--set", set]);
    }
    samara(&args)
}

use proptest::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_samara"))
}

/// Every file below `dir` with its bytes (empty when `dir` is absent).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    walk(dir, dir, &mut out);
    out
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A long run into `dir` in the background (it does not stop when the seed
/// tumbles), writing every `every`-th sample, with or without figures.
fn long_run(dir: &Path, t_end: u32, every: u32, plots: bool) -> std::process::Child {
    let mut cmd = bin();
    cmd.args(["run", "--quiet", "--out", s(dir)]);
    if !plots {
        cmd.arg("--no-plots");
    }
    cmd.args(["--set", &format!("integrator.t_end={t_end}")])
        .args(["--set", &format!("integrator.output_every={every}")])
        .args(["--set", "analysis.stop_when_tumbling=false"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// A short complete run in `dir` (no figures): the "old run" of a test.
fn old_run(dir: &Path) {
    common::short_run(dir);
}

/// Files or folders beside `dir` whose names start with `.<dir name>.`
/// (staging folders).
fn leftovers(dir: &Path) -> Vec<String> {
    let name = format!(".{}.", dir.file_name().unwrap().to_str().unwrap());
    std::fs::read_dir(dir.parent().unwrap())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&name))
        .collect()
}

// ---------------------------------------------------------------------------
// 1. A rejected configuration never touches an existing run folder.

#[test]
fn a_rejected_configuration_leaves_an_existing_run_folder_byte_identical() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("run");
    old_run(&d);
    let before = snapshot(&d);
    for (set, key) in [
        ("analysis.tumble_time=nan", "analysis.tumble_time"),
        ("analysis.steady_tol=-1", "analysis.steady_tol"),
        ("initial.omega0=inf", "initial.omega0"),
        ("initial.state.q=[0,0,0,0]", "initial.state"),
        ("units.g=-1", "units.g"),
        ("units.chord_m=0", "units.chord_m"),
        ("integrator.rtol=nan", "integrator.rtol"),
        ("output.max_bytes=0", "output.max_bytes"),
    ] {
        let (code, _, err) = samara(&["run", "--quiet", "--out", s(&d), "--set", set]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(err.contains(key), "{set}: {err}");
        assert_eq!(snapshot(&d), before, "{set} changed the folder");
    }
}

// ---------------------------------------------------------------------------
// 2. Writes are atomic: a killed rerun, or a failing disk, leaves the old
//    complete run; a rerun replaces the old run whole.

#[test]
fn a_rerun_killed_mid_write_leaves_the_old_complete_run() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("run");
    old_run(&d);
    let before = snapshot(&d);
    // About two million steps: seconds of work, killed well before the end.
    let mut child = long_run(&d, 20000, 100, false);
    // Wait until it is writing (its staging folder exists), then SIGKILL.
    let t0 = Instant::now();
    while leftovers(&d).is_empty() && t0.elapsed().as_secs() < 20 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(!leftovers(&d).is_empty(), "the rerun never started writing");
    std::thread::sleep(std::time::Duration::from_millis(150));
    child.kill().unwrap();
    assert!(!child.wait().unwrap().success());
    assert_eq!(snapshot(&d), before, "the old run, untouched");
    // The next run clears what the killed one left and replaces the folder.
    let (code, _, err) = run_no_plots(s(&d), &["integrator.t_end=3"]);
    assert_eq!(code, 0, "{err}");
    assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
    let cfg = std::fs::read_to_string(d.join("config.toml")).unwrap();
    assert!(cfg.contains("t_end = 3.0"), "the new run's config");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["t_final"].as_f64(),
        Some(3.0),
        "the new run's summary"
    );
}

#[test]
fn a_no_plots_rerun_leaves_no_figures_of_the_old_run() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("run");
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--out",
        s(&d),
        "--set",
        "integrator.t_end=2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(d.join("report.html").exists() && d.join("velocities.svg").exists());
    old_run(&d);
    assert!(!d.join("report.html").exists() && !d.join("velocities.svg").exists());
    assert!(d.join("summary.json").exists());
}

/// A disk that fills up: the child may write at most 200 kB per file
/// (RLIMIT_FSIZE, with SIGXFSZ ignored so writes fail with EFBIG). With
/// figures, they are drawn while the series is still being written, and
/// the series' failure is still the one reported, also when at 10 kB
/// `span.csv` fails too, after it.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_leaves_no_partial_summary_and_the_old_run_intact() {
    for (plots, limit) in [(false, 200_000), (true, 200_000), (true, 10_000)] {
        full_disk_run(plots, limit);
    }
}

#[cfg(target_os = "linux")]
fn full_disk_run(plots: bool, limit: u64) {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("run");
    old_run(&d);
    let before = snapshot(&d);
    let mut cmd = bin();
    cmd.args(["run", "--quiet", "--out", s(&d)]);
    if !plots {
        cmd.arg("--no-plots");
    }
    common::limit_file_size(&mut cmd, limit);
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "plots {plots}: {err}");
    assert!(
        err.contains(&format!("{}/timeseries.csv", d.display())),
        "the file named in the folder asked for: plots {plots}: {err}"
    );
    assert!(!err.contains("staging"), "plots {plots}: {err}");
    assert_eq!(
        snapshot(&d),
        before,
        "plots {plots}: the old run, untouched"
    );
    assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
}

#[test]
fn run_and_sweep_folders_are_not_written_into_each_other() {
    let root = tempfile::tempdir().unwrap();
    let sweep = root.path().join("sweep");
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--no-plots",
        "--grid",
        "geometry.rod.dy=0.5:0.7:2",
        "--out",
        s(&sweep),
        "--set",
        "integrator.t_end=2",
    ]);
    assert_eq!(code, 0, "{err}");
    let before = snapshot(&sweep);
    let (code, _, err) = samara(&["run", "--quiet", "--out", s(&sweep)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is a sweep folder"), "{err}");
    assert_eq!(snapshot(&sweep), before);
    let run = root.path().join("run");
    old_run(&run);
    let before = snapshot(&run);
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--grid",
        "geometry.rod.dy=0.5:0.7:2",
        "--out",
        s(&run),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is a run folder"), "{err}");
    assert_eq!(snapshot(&run), before);
    // A folder of the user's own files is not replaced by a run.
    let mine = root.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep me").unwrap();
    let (code, _, err) = samara(&["run", "--quiet", "--out", s(&mine)]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "keep me"
    );
}

// ---------------------------------------------------------------------------
// 3. Sweep folders: one writer at a time, checked records, checked rows.

#[test]
fn a_second_sweep_into_a_running_sweeps_folder_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("sweep");
    let mut first = bin()
        .args([
            "sweep",
            "--quiet",
            "--no-plots",
            "--jobs",
            "1",
            "--out",
            s(&d),
        ])
        .args([
            "--grid",
            "geometry.rod.dy=0:0.4:400",
            "--set",
            "aero.strips=300",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !d.join("results.csv").exists() && t0.elapsed().as_secs() < 20 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let fresh_sweep = |grid: &str, sets: &[&str]| {
        let mut args = vec!["sweep", "--quiet", "--no-plots", "--fresh", "--out", s(&d)];
        args.extend(["--grid", grid]);
        for set in sets {
            args.extend(["--set", set]);
        }
        samara(&args)
    };
    let (code, _, err) = fresh_sweep("geometry.rod.dy=0:0.4:400", &["aero.strips=100"]);
    let still_running = first.try_wait().unwrap().is_none();
    first.kill().ok();
    first.wait().unwrap();
    assert!(
        still_running,
        "the first sweep ended before the check; make it longer"
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("another samara is writing"), "{err}");
    let record = std::fs::read_to_string(d.join("sweep.json")).unwrap();
    assert!(
        record.contains("strips = 300"),
        "the first sweep's record stays"
    );
    // The killed first sweep released its lock: a resume may go on.
    let (code, _, err) = fresh_sweep("geometry.rod.dy=0:0.4:3", &[]);
    assert_eq!(code, 0, "{err}");
}

fn small_sweep(d: &Path) -> (i32, String) {
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--no-plots",
        "--out",
        s(d),
        "--grid",
        "geometry.rod.dy=0.5:0.7:3",
        "--set",
        "integrator.t_end=2",
    ]);
    (code, err)
}

#[test]
fn a_missing_or_corrupt_sweep_record_is_named_as_such() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("sweep");
    assert_eq!(small_sweep(&d).0, 0);
    std::fs::write(d.join("sweep.json"), "{ not json").unwrap();
    let (code, err) = small_sweep(&d);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sweep.json is corrupt"), "{err}");
    std::fs::remove_file(d.join("sweep.json")).unwrap();
    let (code, err) = small_sweep(&d);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sweep.json cannot be read"), "{err}");
}

#[test]
fn a_hand_edited_row_is_rejected_on_resume() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("sweep");
    assert_eq!(small_sweep(&d).0, 0);
    let path = d.join("results.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // Point 1 is dy = 0.6; claim it was 0.65, and drop point 2 so the
    // resume has work to do.
    assert!(lines[2].starts_with("1,0.6,"), "{}", lines[2]);
    lines[2] = lines[2].replacen("1,0.6,", "1,0.65,", 1);
    lines.truncate(3);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let (code, err) = small_sweep(&d);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("point 1") && err.contains("edited"), "{err}");
}

// ---------------------------------------------------------------------------
// 4–5. Wrong answers: blow-ups are `diverged`, no NaN is written; a step
//      longer than the run is refused.

#[test]
fn divergence_at_a_large_step_is_diverged_with_no_nan_anywhere_in_the_folder() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("run");
    let (code, out, err) = samara(&[
        "run",
        "--quiet",
        "--out",
        s(&d),
        "--set",
        "integrator.dt=30",
    ]);
    assert_eq!(code, 3, "diverged: {err}");
    assert!(out.contains("outcome: diverged"), "{out}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"], "diverged");
    for (name, bytes) in snapshot(&d) {
        let text = String::from_utf8_lossy(&bytes);
        for word in ["NaN", "nan,", ",nan", "inf,", ",inf", "Infinity", "e282"] {
            assert!(!text.contains(word), "{name:?} contains {word}");
        }
    }
    assert!(!out.contains("NaN") && !out.contains("inf deg"), "{out}");
}

#[test]
fn a_step_longer_than_the_run_is_refused() {
    for (method, dt) in [("ab4", "100"), ("adaptive", "30")] {
        let (code, _, err) = run_no_plots(
            "/nonexistent/never",
            &[
                &format!("integrator.method=\"{method}\""),
                &format!("integrator.dt={dt}"),
                "integrator.t_end=20",
            ],
        );
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("integrator.dt") && err.contains("t_end"),
            "{err}"
        );
    }
}

// ---------------------------------------------------------------------------
// 6. Memory does not grow with t_end when figures are drawn.

#[cfg(target_os = "linux")]
#[test]
fn a_long_run_with_figures_stays_under_50_mb() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("run");
    // 600 000 steps, 30 000 rows written (about 22 MB), figures drawn.
    let child = long_run(&d, 6000, 20, true);
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is valid; wait4 fills it for our child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid);
    assert!(libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0);
    let peak_mb = usage.ru_maxrss as f64 / 1024.0;
    assert!(peak_mb < 50.0, "peak RSS {peak_mb:.1} MB");
    assert!(d.join("velocities.svg").exists());
    std::mem::forget(child); // already reaped by wait4
}

// ---------------------------------------------------------------------------
// 7–8. Unbounded inputs are refused up front.

#[test]
fn huge_grids_line_counts_and_thread_counts_are_bounded() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("sweep");
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--out",
        s(&d),
        "--grid",
        "geometry.rod.dx=0:0.1:100000",
        "--grid",
        "geometry.rod.dy=0:0.1:100000",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("10000000000 points"), "{err}");
    assert!(!d.exists());
    for lines in ["10000000000", "100000000", "0"] {
        let (code, _, err) = samara(&["frontier", "--quiet", "--lines", lines, "--out", s(&d)]);
        assert_eq!(code, 2, "{lines}: {err}");
        assert!(err.contains("--lines"), "{err}");
        assert!(!d.exists());
    }
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--no-plots",
        "--jobs",
        "100000",
        "--out",
        s(&d),
        "--grid",
        "geometry.rod.dy=0.5:0.7:2",
        "--set",
        "integrator.t_end=2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("more than the") && err.contains("cores"),
        "{err}"
    );
}

#[test]
fn non_regular_files_are_refused_as_inputs() {
    let (code, _, err) = samara(&["config", "--config", "/dev/zero"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a regular file"), "{err}");
    let (code, _, err) = samara(&[
        "inertia",
        "--set",
        "aero.polar=\"table\"",
        "--set",
        "aero.table=\"/dev/zero\"",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a regular file"), "{err}");
}

// ---------------------------------------------------------------------------
// 9–10. The same checks everywhere, and messages a user can act on.

#[test]
fn every_command_applies_the_same_checks() {
    for cmd in [&["steady"][..], &["inertia"], &["config"], &["orbit"]] {
        let mut args = cmd.to_vec();
        args.extend(["--set", "integrator.dt=nan"]);
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(err.contains("integrator.dt"), "{cmd:?}: {err}");
    }
    let root = tempfile::tempdir().unwrap();
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--grid",
        "geometry.rod.dy=0.5:0.7:2",
        "--set",
        "units.g=-1",
        "--out",
        s(&root.path().join("s")),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("units.g"), "{err}");
    for max_step in ["0", "nan", "inf"] {
        let (code, _, err) = samara(&[
            "continue",
            "--param",
            "geometry.rod.dx=0:0.1",
            "--max-step",
            max_step,
            "--no-plots",
            "--out",
            s(&root.path().join("c")),
        ]);
        assert_eq!(code, 2, "{max_step}: {err}");
        assert!(err.contains("--max-step"), "{err}");
    }
    for (sets, key) in [
        (
            &["aero.polar=\"sinusoidal\"", "aero.sinusoidal.b=-1"][..],
            "aero.sinusoidal.b",
        ),
        (&["geometry.rod.diameter=1e300"], "geometry.rod.diameter"),
    ] {
        let mut args = vec!["inertia"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{sets:?}: {err}");
        assert!(err.contains(key), "{err}");
    }
    let table = root.path().join("polar.csv");
    std::fs::write(&table, "alpha_deg,cl,cd\n0,0,0.1\n45,1,-0.5\n90,0,2\n").unwrap();
    let (code, _, err) = samara(&[
        "inertia",
        "--set",
        "aero.polar=\"table\"",
        "--set",
        &format!("aero.table=\"{}\"", table.display()),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("line 3") && err.contains("negative"), "{err}");
}

#[test]
fn messages_name_the_right_key_once_and_briefly() {
    let (_, _, err) = samara(&["config", "--set", "analysis.judge_revolutions=0"]);
    assert!(err.contains("analysis.judge_revolutions = 0"), "{err}");
    let (_, _, err) = samara(&["config", "--set", "geometry.rod.diameter=1e300"]);
    assert!(err.contains("= 1e300:"), "{err}");
    // (one argument may be at most 128 kB on Linux)
    let long = format!("{}=1", "k".repeat(100_000));
    let (code, _, err) = samara(&["config", "--set", &long]);
    assert_eq!(code, 2);
    assert!(err.len() < 1000, "{} bytes of message", err.len());
    let (code, _, err) = samara(&["config", "--set", "name=\"../../escape\""]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("name = "), "{err}");
    // An I/O error says its cause once.
    let root = tempfile::tempdir().unwrap();
    let file = root.path().join("a-file");
    std::fs::write(&file, "").unwrap();
    let (code, _, err) = samara(&["run", "--quiet", "--out", s(&file.join("sub"))]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.matches("os error").count(), 1, "{err}");
}

// ---------------------------------------------------------------------------
// Every command, random invalid values: exit 2, the key named, the target
// folder byte-identical.

/// Keys with values that break their own rule, whatever else is set.
const BAD: &[(&str, &[&str])] = &[
    ("geometry.nut_radius", &["-1", "nan", "0.6"]),
    ("geometry.max_chord_position", &["0", "1", "nan"]),
    ("geometry.rod.diameter", &["1e300", "-1", "inf"]),
    ("mass.principal.I_px", &["-1", "nan"]),
    ("fluid.density_ratio", &["0", "-1", "nan"]),
    ("aero.strips", &["0", "1000000"]),
    ("aero.cm", &["nan", "inf"]),
    ("initial.omega0", &["nan", "-inf"]),
    ("integrator.dt", &["0", "nan", "-1", "1000"]),
    ("integrator.t_end", &["0", "nan", "-5"]),
    ("integrator.output_every", &["0"]),
    ("integrator.max_steps", &["0"]),
    ("analysis.judge_revolutions", &["0"]),
    ("analysis.average_revolutions", &["0"]),
    ("analysis.tumble_time", &["nan", "-1"]),
    ("units.g", &["-1", "0", "nan"]),
    ("output.max_bytes", &["0"]),
];

/// Commands and whether their configuration's geometry is checked before
/// they start (sweeps check it per point: a point may be the invalid one).
const COMMANDS: &[(&[&str], bool)] = &[
    (&["run", "--quiet"], true),
    (&["inertia"], true),
    (&["config"], true),
    (&["steady"], true),
    (&["orbit"], true),
    (
        &["sweep", "--quiet", "--grid", "geometry.rod.dy=0.5:0.7:2"],
        false,
    ),
    (&["study", "rod-mass", "--quiet"], false),
    (
        &["continue", "--param", "geometry.rod.dx=0:0.1", "--no-plots"],
        true,
    ),
    (&["frontier", "--quiet", "--lines", "2"], true),
    (
        &[
            "disperse",
            "--quiet",
            "--n",
            "3",
            "--set",
            "release.height=20",
        ],
        false,
    ),
    (
        &["optimize", "--bounds", "geometry.rod.mass_fraction=0.1:0.3"],
        false,
    ),
    (
        &[
            "fit",
            "--set",
            "aero.polar=sinusoidal",
            "--free",
            "aero.sinusoidal.a,aero.sinusoidal.b,aero.cm",
            "--measured",
            "Acer_saccharum",
        ],
        false,
    ),
];

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a3a4a),
        .. ProptestConfig::default()
    })]

    #[test]
    fn invalid_values_are_refused_by_every_command_without_touching_the_folder(
        c in 0..COMMANDS.len(), k in 0..BAD.len(), v in 0..4usize,
    ) {
        let (cmd, geometry_checked) = COMMANDS[c];
        let (key, values) = BAD[k];
        let value = values[v % values.len()];
        let is_geometry = key.starts_with("geometry.") || key.starts_with("mass.");
        prop_assume!(geometry_checked || !is_geometry);
        let root = tempfile::tempdir().unwrap();
        let target = root.path().join("target");
        let takes_out = !matches!(cmd[0], "inertia" | "config" | "steady" | "orbit");
        if cmd[0] == "run" {
            old_run(&target);
        }
        let before = snapshot(&target);
        let set = format!("{key}={value}");
        let mut args: Vec<&str> = cmd.to_vec();
        args.extend(["--set", &set]);
        if takes_out {
            args.extend(["--out", s(&target)]);
        }
        let (code, _, err) = samara(&args);
        prop_assert_eq!(code, 2, "{:?} {}: {}", cmd, set, err);
        prop_assert!(err.contains(key), "{:?} {}: {}", cmd, set, err);
        prop_assert!(snapshot(&target) == before, "{:?} {}: the folder changed", cmd, set);
        prop_assert_eq!(target.exists(), cmd[0] == "run", "{:?} {}", cmd, set);
    }
}

/// `regime` reads its configuration from the sweep's record, `plot` only
/// files: a bad value in the record, or a corrupt file, is refused with
/// exit 2 and the folder left as it was.
#[test]
fn regime_and_plot_refuse_bad_folders_without_changing_them() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("sweep");
    let (code, _, err) = samara(&[
        "sweep",
        "--quiet",
        "--no-plots",
        "--grid",
        "geometry.rod.dx=0:0.1:2",
        "--grid",
        "geometry.rod.dy=0:0.1:2",
        "--set",
        "integrator.t_end=2",
        "--out",
        s(&d),
    ]);
    assert_eq!(code, 0, "{err}");
    let record = std::fs::read_to_string(d.join("sweep.json")).unwrap();
    // Geometry is checked per point in a sweep (a point may be the invalid
    // one), so only the keys with a range of their own are refused here.
    let own_range = |k: &str| {
        !["units.", "geometry.", "mass."]
            .iter()
            .any(|p| k.starts_with(p))
    };
    for (key, values) in BAD.iter().filter(|(k, _)| own_range(k)) {
        let (section, leaf) = key.rsplit_once('.').unwrap();
        let v: serde_json::Value = serde_json::from_str(&record).unwrap();
        let mut base: toml::Table = v["base_config"].as_str().unwrap().parse().unwrap();
        let mut t = &mut base;
        for part in section.split('.') {
            t = t.get_mut(part).and_then(|x| x.as_table_mut()).unwrap();
        }
        let value: toml::Value = format!("x = {}", values[0])
            .parse::<toml::Table>()
            .unwrap()
            .remove("x")
            .unwrap();
        t.insert(leaf.to_string(), value);
        let mut v = v;
        v["base_config"] = serde_json::Value::String(toml::to_string(&base).unwrap());
        std::fs::write(
            d.join("sweep.json"),
            serde_json::to_string_pretty(&v).unwrap(),
        )
        .unwrap();
        let before = snapshot(&d);
        let (code, _, err) = samara(&["regime", "--quiet", s(&d)]);
        assert_eq!(code, 2, "{key}: {err}");
        assert!(err.contains(key), "{key}: {err}");
        assert_eq!(snapshot(&d), before, "{key}");
    }
    let run = root.path().join("run");
    old_run(&run);
    std::fs::write(run.join("summary.json"), "{ truncated").unwrap();
    let before = snapshot(&run);
    let (code, _, err) = samara(&["plot", s(&run)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("summary.json"), "{err}");
    assert_eq!(snapshot(&run), before);
}

/// `samara view` plays only a series a flight could have written: a value
/// that is not finite, time that goes back, an attitude that is not a unit
/// quaternion, a line longer than any row (a NUL-filled tail), or a corrupt
/// `config.toml` is refused (exit 2) naming the file, and no page is
/// written.
#[test]
fn view_refuses_a_corrupt_series_or_configuration_naming_the_file() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("r");
    common::short_run(&run);
    let ts = run.join("timeseries.csv");
    let good = std::fs::read_to_string(&ts).unwrap();
    let header: Vec<&str> = good.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    // Row 3 edited in one cell.
    let edit_all = |cs: &[usize], v: &str| {
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        let mut cells: Vec<String> = lines[3].split(',').map(str::to_string).collect();
        for &c in cs {
            cells[c] = v.to_string();
        }
        lines[3] = cells.join(",");
        lines.join("\n") + "\n"
    };
    let edit = |c: usize, v: &str| edit_all(&[c], v);
    let t2 = good
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .to_string();
    let cases: Vec<(String, &str)> = vec![
        (edit(col("x"), "NaN"), "x = NaN"),
        (edit(col("z"), "1e308"), "z = 1e308"),
        (edit(col("t"), &t2), "does not increase"),
        (
            edit_all(&[col("qw"), col("qx"), col("qy"), col("qz")], "0"),
            "norm 0.0000",
        ),
        (good.clone() + &"\0".repeat(2 << 20), "longer than"),
    ];
    for (text, want) in cases {
        std::fs::write(&ts, text).unwrap();
        let _ = std::fs::remove_file(run.join("flight.html"));
        let (code, _, err) = common::samara(&["view", s(&run)]);
        assert_eq!(code, 2, "{want}: {err}");
        assert!(
            err.contains("timeseries.csv") && err.contains(want),
            "{err}"
        );
        assert!(!run.join("flight.html").exists());
    }
    std::fs::write(&ts, &good).unwrap();
    std::fs::write(run.join("config.toml"), "[aero\nstrips = ").unwrap();
    let (code, _, err) = common::samara(&["view", s(&run)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("config.toml") && err.contains("not valid TOML"),
        "{err}"
    );
}
