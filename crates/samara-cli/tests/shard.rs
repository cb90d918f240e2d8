//! `--shard K/N` and `samara merge`: three shards, one of them killed and
//! resumed, merge into the folder a single run writes, byte for byte but
//! for the timing column.

mod common;
use common::samara;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const GRID: [&str; 6] = [
    "--preset",
    "thesis-geometry",
    "--grid",
    "geometry.rod.dx=0:0.3:61",
    "--list",
    "geometry.rod.mass_fraction=0.1,0.3",
];

/// `results.csv` without its `wall_s` column (the last), as text.
fn without_timing(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.lines().next().unwrap().ends_with(",wall_s"));
    text.lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect()
}

fn sweep(dir: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "sweep",
        "--quiet",
        "--no-plots",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend(GRID);
    args.extend(extra);
    samara(&args)
}

fn rows(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

#[test]
fn three_shards_one_killed_and_resumed_merge_into_the_single_run() {
    let root = tempfile::tempdir().unwrap();
    let single = root.path().join("single");
    let (code, _, err) = sweep(&single, &[]);
    assert_eq!(code, 0, "{err}");

    let shard = |k: usize| root.path().join(format!("s{k}"));
    for k in [0, 2] {
        let (code, out, err) = sweep(&shard(k), &["--shard", &format!("{k}/3")]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(&format!("shard {k}/3")), "{out}");
    }
    // Shard 1 (41 of the 122 points, on one thread), killed after its first rows.
    let s1 = shard(1);
    let mut child = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args([
            "sweep",
            "--quiet",
            "--no-plots",
            "--jobs",
            "1",
            "--shard",
            "1/3",
        ])
        .args(["--out", s1.to_str().unwrap()])
        .args(GRID)
        .spawn()
        .unwrap();
    let begin = Instant::now();
    while rows(&s1.join("results.csv")) < 2 && begin.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "shard 1 finished before it could be killed"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = rows(&s1.join("results.csv"));
    assert!((2..41).contains(&kept), "{kept} rows kept");

    // Merging an unfinished shard is refused and names it.
    let (code, _, err) = samara(&[
        "merge",
        "--no-plots",
        "--out",
        root.path().join("early").to_str().unwrap(),
        shard(0).to_str().unwrap(),
        s1.to_str().unwrap(),
        shard(2).to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("shard 1/3") && err.contains("run its command again"),
        "{err}"
    );

    // The killed shard resumes: it computes only what it lacked.
    let (code, out, err) = sweep(&s1, &["--shard", "1/3"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains(&format!("computed {} now", 41 - kept)),
        "{kept} kept: {out}"
    );

    let merged = root.path().join("merged");
    let (code, out, err) = samara(&[
        "merge",
        "--no-plots",
        "--out",
        merged.to_str().unwrap(),
        shard(2).to_str().unwrap(),
        shard(0).to_str().unwrap(),
        s1.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("merged 3 shards") && out.contains("122 points"),
        "{out}"
    );
    assert_eq!(
        without_timing(&merged.join("results.csv")),
        without_timing(&single.join("results.csv"))
    );
    // The merged folder is the sweep's: running the sweep into it computes nothing.
    let (code, out, err) = sweep(&merged, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("computed 0 now"), "{out}");
}

#[test]
fn merge_refuses_missing_mixed_and_repeated_shards() {
    let root = tempfile::tempdir().unwrap();
    let d = |n: &str| root.path().join(n);
    let p = |n: &str| d(n).to_str().unwrap().to_string();
    for (name, shard) in [("a0", "0/2"), ("a1", "1/2"), ("b1", "1/3")] {
        let (code, _, err) = sweep(&d(name), &["--shard", shard]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = sweep(&d("c1"), &["--shard", "1/2", "--set", "aero.strips=30"]);
    assert_eq!(code, 0, "{err}");
    let merge = |dirs: &[&str]| {
        let mut args = vec![
            "merge".to_string(),
            "--no-plots".into(),
            "--out".into(),
            p("m"),
        ];
        args.extend(dirs.iter().map(|s| p(s)));
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        samara(&refs)
    };
    let (code, _, err) = merge(&["a0"]);
    assert_eq!(code, 2);
    assert!(err.contains("shard 1/2 is missing"), "{err}");
    let (code, _, err) = merge(&["a0", "b1"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("shard 1/3") && err.contains("one of 2"),
        "{err}"
    );
    let (code, _, err) = merge(&["a0", "c1"]);
    assert_eq!(code, 2);
    assert!(err.contains("another sweep"), "{err}");
    let (code, _, err) = merge(&["a0", "a0", "a1"]);
    assert_eq!(code, 2);
    assert!(err.contains("given twice"), "{err}");
    let (code, _, err) = sweep(&d("x"), &["--shard", "3/3"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--shard 3/3") && err.contains("less than N"),
        "{err}"
    );
    assert!(!d("m").join("results.csv").exists());
    // A missing shard folder is bad input (exit 2), not an I/O failure.
    let (code, _, err) = merge(&["a0", "nowhere"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("nowhere") && err.contains("not a shard folder"),
        "{err}"
    );
    // A row whose axis value was edited, or whose result was made NaN, is
    // refused as a resume refuses it.
    let results = d("a1").join("results.csv");
    let good = std::fs::read_to_string(&results).unwrap();
    let header: Vec<&str> = good.lines().next().unwrap().split(',').collect();
    let iw = header.iter().position(|h| *h == "w_d").unwrap();
    let edit = |c: usize, v: &str| {
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        let mut cells: Vec<String> = lines[1].split(',').map(str::to_string).collect();
        cells[c] = v.to_string();
        lines[1] = cells.join(",");
        lines.join("\n") + "\n"
    };
    for (text, want) in [
        (edit(1, "0.2999"), "has axis values"),
        (edit(iw, "NaN"), "w_d = NaN"),
    ] {
        std::fs::write(&results, text).unwrap();
        let (code, _, err) = merge(&["a0", "a1"]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(want), "{err}");
        assert!(!d("m").join("results.csv").exists());
    }
    std::fs::write(&results, &good).unwrap();
    let (code, _, err) = merge(&["a0", "a1"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_sharded_ensemble_merges_into_the_single_ensemble() {
    let root = tempfile::tempdir().unwrap();
    let case = [
        "--n",
        "30",
        "--quiet",
        "--no-plots",
        "--set",
        "release.height=40",
        "--set",
        "wind.model=log",
        "--set",
        "wind.u_star=0.55",
        "--set",
        "wind.turbulence=ou",
        "--vary",
        "geometry.rod.dx=uniform(0,0.1)",
        "--beyond",
        "60",
    ];
    let run = |dir: &Path, extra: &[&str]| {
        let mut args = vec!["disperse", "--out", dir.to_str().unwrap()];
        args.extend(case);
        args.extend(extra);
        samara(&args)
    };
    let single = root.path().join("single");
    let (code, _, err) = run(&single, &[]);
    assert_eq!(code, 0, "{err}");
    let mut dirs = Vec::new();
    for k in 0..3 {
        let d = root.path().join(format!("s{k}"));
        let (code, _, err) = run(&d, &["--shard", &format!("{k}/3")]);
        assert_eq!(code, 0, "{err}");
        assert!(!d.join("dispersal.json").exists(), "a shard has no summary");
        dirs.push(d.to_str().unwrap().to_string());
    }
    let merged = root.path().join("merged");
    let mut args = vec!["merge", "--no-plots", "--out", merged.to_str().unwrap()];
    args.extend(dirs.iter().map(String::as_str));
    let (code, out, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("beyond 60 c"), "{out}");
    for f in ["landings.csv", "kernel.csv"] {
        assert_eq!(
            std::fs::read(merged.join(f)).unwrap(),
            std::fs::read(single.join(f)).unwrap(),
            "{f}"
        );
    }
    let json = |d: &Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("dispersal.json")).unwrap())
                .unwrap();
        v.as_object_mut().unwrap().remove("command");
        v
    };
    assert_eq!(json(&merged), json(&single));
}

/// The documented Slurm recipe, run as Slurm would run it (one process per
/// array index, then the merge), on a small grid.
#[test]
fn the_slurm_example_scripts_shard_and_merge() {
    let root = tempfile::tempdir().unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let grid = "--grid geometry.rod.dx=0:0.3:5 --grid geometry.rod.dy=0:0.4:3";
    let script = |name: &str, task: Option<usize>| {
        let mut c = Command::new("bash");
        c.arg(repo.join("examples/slurm").join(name))
            .env("SAMARA", env!("CARGO_BIN_EXE_samara"))
            .env("SHARDS", "3")
            .env("GRID", grid)
            .env("OUT", root.path())
            .env("MERGE_FLAGS", "--no-plots");
        if let Some(k) = task {
            c.env("SLURM_ARRAY_TASK_ID", k.to_string());
        }
        let out = c.output().unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    for k in 0..3 {
        script("sweep-array.sh", Some(k));
    }
    script("merge.sh", None);
    let single = root.path().join("single");
    let mut args = vec![
        "sweep",
        "--preset",
        "thesis-geometry",
        "--steady",
        "--quiet",
        "--no-plots",
        "--out",
        single.to_str().unwrap(),
    ];
    args.extend(grid.split(' '));
    let (code, _, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        without_timing(&root.path().join("merged/results.csv")),
        without_timing(&single.join("results.csv"))
    );
}

#[test]
fn a_sharded_study_with_a_sweep_in_a_subfolder_merges_both() {
    // `study physics` runs its four terms in the folder and the tip-loss
    // combinations in `tip-loss/`: a merge of its shards keeps both.
    let root = tempfile::tempdir().unwrap();
    let d = |n: &str| root.path().join(n);
    let study = |out: &Path, shard: Option<&str>| {
        let o = out.to_str().unwrap().to_string();
        let mut args = vec![
            "study",
            "physics",
            "--quiet",
            "--no-plots",
            "--set",
            "integrator.t_end=3",
            "--out",
            &o,
        ];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let (code, out, err) = samara(&args);
        assert_eq!(code, 0, "{out}{err}");
    };
    study(&d("whole"), None);
    study(&d("s0"), Some("0/2"));
    study(&d("s1"), Some("1/2"));
    let (code, out, err) = samara(&[
        "merge",
        "--no-plots",
        "--out",
        d("merged").to_str().unwrap(),
        d("s0").to_str().unwrap(),
        d("s1").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    for f in ["results.csv", "tip-loss/results.csv"] {
        assert_eq!(
            without_timing(&d("merged").join(f)),
            without_timing(&d("whole").join(f)),
            "{f}"
        );
    }
}
