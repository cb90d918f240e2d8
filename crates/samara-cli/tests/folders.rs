//! One rule for the folders of every command: a command writes only into
//! a new or empty folder or a folder of its own kind, which it replaces
//! whole; a file it rewrites in place (a redrawn figure, a viewer page) is
//! the old file or the new one, never a truncated mix.

mod common;
use common::samara;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file below `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.insert(
                    p.strip_prefix(root).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    walk(dir, dir, &mut out);
    out
}

/// Names of temporary or staging entries in `dir` and beside it.
fn debris(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for d in [dir, dir.parent().unwrap()] {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n.ends_with(".tmp") || n.contains(".staging-") {
                found.push(n);
            }
        }
    }
    found
}

/// The command lines that write a folder, each with `--out` last.
fn writers() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        (
            "run",
            vec!["run", "--quiet", "--set", "integrator.t_end=2", "--out"],
        ),
        (
            "sweep",
            vec![
                "sweep",
                "--quiet",
                "--grid",
                "geometry.rod.dy=0.5:0.7:2",
                "--set",
                "integrator.t_end=2",
                "--out",
            ],
        ),
        (
            "disperse",
            vec![
                "disperse",
                "--quiet",
                "--n",
                "2",
                "--set",
                "release.height=20",
                "--out",
            ],
        ),
        (
            "continue",
            vec!["continue", "--param", "aero.cm=-0.01:-0.011", "--out"],
        ),
        (
            "frontier",
            vec![
                "frontier",
                "--param",
                "geometry.rod.dx=0:0.1",
                "--param",
                "geometry.rod.dy=0:0.1",
                "--out",
            ],
        ),
        (
            "optimize",
            vec![
                "optimize",
                "--preset",
                "thesis-geometry",
                "--bounds",
                "geometry.rod.mass_fraction=0.1:0.3",
                "--out",
            ],
        ),
        (
            "fit",
            vec![
                "fit",
                "--measured",
                "Acer saccharum",
                "--free",
                "aero.cm",
                "--out",
            ],
        ),
        ("validate", vec!["validate", "--quiet", "--out"]),
    ]
}

/// The report of issue 24: a folder of the user's own files, named as a
/// command's outputs are, is refused by every command before it computes
/// (exit 2, the folder named) and left byte for byte as it was.
#[test]
fn no_command_writes_into_a_folder_of_the_users_files() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("mine");
    std::fs::create_dir(&d).unwrap();
    for f in [
        "trace.csv",
        "optimum.json",
        "fit.json",
        "report.html",
        "validation.csv",
        "landings.csv",
        "branch.csv",
        "frontier.csv",
    ] {
        std::fs::write(d.join(f), format!("the user's {f}\n")).unwrap();
    }
    let before = snapshot(&d);
    for (name, mut args) in writers() {
        args.push(s(&d));
        let clock = std::time::Instant::now();
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(
            err.contains(s(&d)) && err.contains("samara did not write"),
            "{name}: {err}"
        );
        assert_eq!(snapshot(&d), before, "{name} changed the user's folder");
        // Refused before the work: not a timing test of the product, a
        // refusal after an optimisation or a validation takes far longer.
        assert!(clock.elapsed().as_secs() < 20, "{name} computed first");
    }
    assert!(debris(&d).is_empty(), "{:?}", debris(&d));
}

/// A run folder is not an optimisation's, a fit's or a continuation's: the
/// report of issue 24 had `optimize` and `fit` write into a run folder,
/// whose next `samara run` then deleted their results.
#[test]
fn commands_do_not_write_into_each_others_folders() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("run");
    common::short_run(&run);
    let before = snapshot(&run);
    for (name, mut args) in writers() {
        if name == "run" {
            continue;
        }
        args.push(s(&run));
        let (code, _, err) = samara(&args);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains("is a run folder"), "{name}: {err}");
        assert_eq!(snapshot(&run), before, "{name} changed the run folder");
    }
    // And a run does not replace a continuation.
    let branch = root.path().join("branch");
    let (code, _, err) = samara(&[
        "continue",
        "--no-plots",
        "--param",
        "aero.cm=-0.01:-0.011",
        "--out",
        s(&branch),
    ]);
    assert_eq!(code, 0, "{err}");
    let before = snapshot(&branch);
    let (code, _, err) = samara(&["run", "--quiet", "--no-plots", "--out", s(&branch)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is a continuation folder"), "{err}");
    assert_eq!(snapshot(&branch), before);
}

/// A rerun into its own kind of folder replaces it whole: nothing of the
/// first result stays beside the second, and no staging folder is left.
#[test]
fn a_rerun_replaces_its_own_folder_whole() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("branch");
    let args = |to: &str| {
        vec![
            "continue".to_string(),
            "--param".into(),
            format!("aero.cm=-0.01:{to}"),
            "--out".into(),
            s(&d).to_string(),
        ]
    };
    let first: Vec<String> = args("-0.011");
    let (code, _, err) = samara(&first.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(d.join("report.html").exists());
    let mut second = args("-0.012");
    second.insert(1, "--no-plots".into());
    let (code, _, err) = samara(&second.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(
        !d.join("report.html").exists(),
        "the first continuation's report stays beside the second"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("continuation.json")).unwrap())
            .unwrap();
    assert!(v["command"].as_str().unwrap().contains("-0.012"), "{v}");
    assert!(debris(&d).is_empty(), "{:?}", debris(&d));
}

/// `samara` under a cap on the size of any file it writes (RLIMIT_FSIZE,
/// SIGXFSZ ignored so writes fail with EFBIG, as on a full disk).
#[cfg(target_os = "linux")]
fn capped(args: &[&str], bytes: u64) -> (i32, String) {
    use std::os::unix::process::CommandExt;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_samara"));
    cmd.args(args);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let lim = libc::rlimit {
                rlim_cur: bytes,
                rlim_max: bytes,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The report of issue 24: under a file-size limit, `samara view` cut
/// `flight.html` from 122 KB to 20 KB, `samara plot` cut the figures, and
/// a second `fit` left 1 KB of invalid JSON. Every file is now written
/// beside its name and renamed: a failed rewrite is an I/O error (exit
/// 1) that leaves every old file whole and no temporary file behind.
#[cfg(target_os = "linux")]
#[test]
fn a_rewrite_that_fails_leaves_every_old_file_whole() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("run");
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--set",
        "integrator.t_end=8",
        "--out",
        s(&run),
    ]);
    assert_eq!(code, 0, "{err}");
    let before = snapshot(&run);
    assert!(before[Path::new("flight.html")].len() > 40_000);
    for cmd in [["view", s(&run)], ["plot", s(&run)]] {
        let (code, err) = capped(&cmd, 20_000);
        assert_eq!(code, 1, "{cmd:?}: {err}");
        assert!(err.contains("File too large"), "{cmd:?}: {err}");
        assert_eq!(snapshot(&run), before, "{cmd:?} left a truncated file");
        assert!(debris(&run).is_empty(), "{cmd:?}: {:?}", debris(&run));
    }

    // A whole folder replaced under the cap: the old fit stays.
    let fit = root.path().join("fit");
    let args = [
        "fit",
        "--no-plots",
        "--measured",
        "Acer saccharum",
        "--free",
        "aero.cm",
        "--out",
        s(&fit),
    ];
    let (code, _, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    let before = snapshot(&fit);
    let (code, err) = capped(&args, 1_000);
    assert_eq!(code, 1, "{err}");
    assert_eq!(snapshot(&fit), before);
    serde_json::from_slice::<serde_json::Value>(&before[Path::new("fit.json")]).unwrap();
    assert!(debris(&fit).is_empty(), "{:?}", debris(&fit));
}
