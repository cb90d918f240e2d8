//! Small things a newcomer trips over, each pinned by a test.

mod common;
use common::samara;

#[test]
fn plot_of_a_missing_folder_is_bad_input() {
    let (code, _, err) = samara(&["plot", "/nonexistent/samara"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("neither a run folder"), "{err}");
}

#[test]
fn plot_of_a_folder_of_results_draws_continuations_too_and_counts_in_words() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path();
    let run = out.join("run-a");
    let cont = out.join("continue-a");
    common::short_run(&run);
    let (code, _, err) = samara(&[
        "continue",
        "--param",
        "geometry.rod.dx=0:0.05",
        "--no-plots",
        "--out",
        cont.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, stdout, err) = samara(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("continue-a: 1 figure,"), "{stdout}");
    assert!(stdout.contains("run-a: 5 figures,"), "{stdout}");
}

#[test]
fn regime_of_a_run_folder_says_it_is_not_a_sweep_folder() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("run");
    common::short_run(&run);
    let (code, _, err) = samara(&["regime", run.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a sweep folder"), "{err}");
    assert!(err.matches("os error").count() <= 1, "{err}");
}

#[test]
fn help_texts_say_what_the_commands_do() {
    let (_, help, _) = samara(&["study", "--help"]);
    assert!(help.contains("out/study-<name>-<case>"), "{help}");
    let (_, help, _) = samara(&["help"]);
    assert!(
        help.contains("steady, oscillating, unresolved or none"),
        "{help}"
    );
}

/// The physics reference is in the repository, and every "MODEL §N" the
/// program, the README and the docs cite is a section of it.
#[test]
fn every_model_reference_points_at_a_section_of_docs_model_md() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let model = std::fs::read_to_string(root.join("docs/MODEL.md")).expect("docs/MODEL.md");
    let has_section = |sec: &str| {
        let depth = sec.matches('.').count();
        let hashes = "#".repeat(depth + 2);
        // "## 8. Steady…", "### 4.7 Rod…", or a numbered item "9. **…" of §10.
        model.lines().any(|l| {
            l.starts_with(&format!("{hashes} {sec}.")) || l.starts_with(&format!("{hashes} {sec} "))
        }) || (sec.starts_with("10.")
            && model.contains(&format!("\n{}. ", sec.trim_start_matches("10."))))
    };
    for n in 1..=10 {
        assert!(has_section(&n.to_string()), "docs/MODEL.md has no §{n}");
    }
    let mut files = vec![root.join("README.md")];
    for dir in ["docs", "crates/samara/src", "crates/samara-cli/src"] {
        let mut stack = vec![root.join(dir)];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap().flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "rs" || x == "md") {
                    files.push(p);
                }
            }
        }
    }
    // The folder beside the repository that a clone does not have (spelled
    // in parts, so that this file does not point at it itself).
    let outside = ["..", "shared"].join("/");
    let mut cited = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        assert!(
            !text.contains(&outside),
            "{} points outside the repository",
            f.display()
        );
        for (i, _) in text.match_indices("MODEL.md") {
            let before = &text[i.saturating_sub(5)..i];
            assert!(
                before.ends_with("docs/"),
                "{}: `MODEL.md` without docs/",
                f.display()
            );
        }
        for (i, _) in text.match_indices("MODEL §") {
            let rest = &text[i + "MODEL §".len()..];
            let sec: String = rest
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let sec = sec.trim_end_matches('.');
            if sec.is_empty() {
                continue; // "MODEL §N", the notation explained
            }
            assert!(
                has_section(sec),
                "{}: MODEL §{sec} is not a section",
                f.display()
            );
            cited += 1;
        }
    }
    assert!(cited > 10, "only {cited} citations found");
    for fact in [
        "0.0614505",
        "2.79260",
        "0.0139158",
        "−0.0655 ± 3.678i",
        "1.583157",
    ] {
        assert!(model.contains(fact), "docs/MODEL.md lacks {fact}");
    }
}

/// Every part of a continued branch has a verdict: the stability intervals
/// meet end to end and cover the branch (the Hopf point at f = 0.219 was
/// once followed by an unlabelled gap up to the next computed point).
#[test]
fn stability_intervals_of_a_branch_meet_end_to_end() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("c");
    let (code, stdout, err) = samara(&[
        "continue",
        "--param",
        "geometry.rod.mass_fraction=0:0.5",
        "--preset",
        "thesis-geometry",
        "--no-plots",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let segs = v["stability_segments"].as_array().unwrap();
    assert!(segs.len() >= 3, "{segs:?}");
    for w in segs.windows(2) {
        assert_eq!(w[0]["to"], w[1]["from"], "{segs:?}");
        assert_ne!(w[0]["stable"], w[1]["stable"], "{segs:?}");
    }
    let hopf = v["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["type"] == "hopf")
        .map(|b| b["p"].as_f64().unwrap())
        .find(|p| (p - 0.219).abs() < 1e-3)
        .expect("the Hopf point near f = 0.219");
    assert!(
        segs.iter()
            .any(|s| s["stable"] == false && s["from"].as_f64() == Some(hopf)),
        "the unstable part starts at the Hopf point: {segs:?}"
    );
}

/// Issue 24 item 21: the reason was printed after its own heading again
/// ("no steady autorotation found: no steady autorotation found: ...").
#[test]
fn steady_says_once_that_it_found_no_steady_autorotation() {
    let (code, text, err) = samara(&["steady", "--preset", "thesis-geometry"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        text.matches("no steady autorotation found").count(),
        1,
        "{text}"
    );
}

/// Issue 24 item 7: the same key twice made a 2-D search over one key.
#[test]
fn a_key_given_twice_to_optimize_or_fit_is_refused() {
    let (code, _, err) = samara(&[
        "optimize",
        "--preset",
        "thesis-geometry",
        "--bounds",
        "geometry.rod.mass_fraction=0.1:0.3",
        "--bounds",
        "geometry.rod.mass_fraction=0.1:0.2",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("geometry.rod.mass_fraction: given twice"),
        "{err}"
    );
    let (code, _, err) = samara(&[
        "fit",
        "--free",
        "aero.cm,aero.cm",
        "--measured",
        "Acer saccharum",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--free aero.cm: given twice"), "{err}");
}

/// Issue 40, bug 1: a run's `config.toml` repeats the run from any folder.
/// A polar table given relative to the working directory was written as
/// it was given (`polar.csv`) and could not be read back from beside the
/// run (`R/polar.csv: cannot read`); it is held as an absolute path. (A
/// seed's long outline, `outline.csv` beside `seed.toml`, is read relative
/// to that file: tests/seed.rs.)
#[test]
fn a_runs_configuration_replays_from_any_folder() {
    let root = tempfile::tempdir().unwrap();
    let work = root.path().join("work");
    std::fs::create_dir(&work).unwrap();
    // A flat plate over [0, 90] deg (folded to the circle by samara).
    let mut polar = String::from("alpha_deg,cl,cd\n");
    for a in 0..=90 {
        let r = (a as f64).to_radians();
        polar += &format!(
            "{a},{},{}\n",
            2.0 * r.sin() * r.cos(),
            2.0 * r.sin() * r.sin()
        );
    }
    std::fs::write(work.join("polar.csv"), polar).unwrap();
    let bin = env!("CARGO_BIN_EXE_samara");
    let run_in = |dir: &std::path::Path, args: &[&str]| {
        let o = std::process::Command::new(bin)
            .args(args)
            .current_dir(dir)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let common = ["--set", "integrator.t_end=2", "--no-plots", "--quiet"];
    let mut first = vec![
        "run",
        "--set",
        "aero.polar=table",
        "--set",
        "aero.table=polar.csv",
    ];
    first.extend(common);
    first.extend(["--out", "R"]);
    let (code, err) = run_in(&work, &first);
    assert_eq!(code, Some(0), "{err}");
    let elsewhere = root.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let cfg = work.join("R/config.toml");
    let out = root.path().join("R2");
    let mut again = vec!["run", "--config", cfg.to_str().unwrap()];
    again.extend(common);
    again.extend(["--out", out.to_str().unwrap()]);
    let (code, err) = run_in(&elsewhere, &again);
    assert_eq!(code, Some(0), "{err}");
    let a = std::fs::read_to_string(work.join("R/timeseries.csv")).unwrap();
    let b = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert_eq!(a, b, "the replay flies the same flight");
}

/// Issue 40, bug 2: `fluid.density_ratio` set for a measured seed was
/// silently ignored (its ratio follows from the weighings and
/// `units.fluid_density`); it is refused, naming the key that is used.
#[test]
fn a_density_ratio_for_a_measured_seed_is_refused_naming_the_key_used() {
    let seed = common::example_seed("sycamore-a.toml");
    let (code, _, err) = samara(&[
        "steady",
        "--config",
        seed.to_str().unwrap(),
        "--set",
        "fluid.density_ratio=1.5",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("fluid.density_ratio = 1.5") && err.contains("units.fluid_density"),
        "{err}"
    );
    let (code, _, err) = samara(&["steady", "--config", seed.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}

/// Issue 40, item 8: liquids said plainly. A seed lighter than the fluid
/// rises, and samara says so (exit 2, naming the key) instead of
/// integrating: a ratio below 1 on the parametric seed, a fluid denser
/// than Sycamore A's mean 1100 kg/m³ (its `samara seed` line) on the
/// measured one. Between 1 and 10 the fluid's left-out added mass is
/// named (MODEL §15.5: "important below ~10"); at the default 300 nothing
/// is said.
#[test]
fn a_seed_lighter_than_the_fluid_is_refused_and_a_dense_fluid_named() {
    let (code, _, err) = samara(&["steady", "--set", "fluid.density_ratio=0.8"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("fluid.density_ratio = 0.8") && err.contains("rises"),
        "{err}"
    );
    assert!(!err.contains("  "), "one line, single-spaced: {err}");
    let sycamore = common::example_seed("sycamore-a.toml");
    let cfg = sycamore.to_str().unwrap();
    let (code, _, err) = samara(&[
        "steady",
        "--config",
        cfg,
        "--set",
        "units.fluid_density=1200",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("units.fluid_density = 1200") && err.contains("rises"),
        "{err}"
    );
    // Just denser than the seed's mean in the other direction: it sinks,
    // slowly, and the note is given.
    let (code, _, err) = samara(&[
        "steady",
        "--config",
        cfg,
        "--set",
        "units.fluid_density=1000",
    ]);
    assert!(
        err.contains("note: ") && err.contains("added mass"),
        "{code}: {err}"
    );
    let (_, _, err) = samara(&["steady", "--set", "fluid.density_ratio=5"]);
    // The mean density of the thesis seed (nut, rod and lamina) is not
    // its lamina's: 5.43 times the fluid's at a ratio of 5.
    assert!(err.contains("only 5.43 times as dense"), "{err}");
    let (code, _, err) = samara(&["steady"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("note:"), "{err}");
}

/// Issue 40, item 6: smaller mismatches. `samara config` takes `--json`
/// and `--quiet` as every command does (its JSON is the TOML it prints);
/// `disperse --help` quotes the README's "twentieth"; `--preset` says a
/// measured seed starts from thesis-geometry, and `samara seed` honours
/// the preset it is given, refusing `thesis` (whose tabulated moments are
/// the thesis seed's, which made Sycamore A's γ −6.75°) and a `--config`
/// beside the measurement flags (ignored before).
#[test]
fn config_takes_json_and_help_texts_and_seed_presets_say_what_is_done() {
    let (code, json, err) = samara(&["config", "--json", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let (_, toml_text, _) = samara(&["config"]);
    let t: toml::Table = toml_text.parse().unwrap();
    assert_eq!(v, serde_json::to_value(&t).unwrap());
    let (_, help, _) = samara(&["disperse", "--help"]);
    assert!(help.contains("a twentieth of the"), "{help}");
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    assert!(readme.contains("about a twentieth of the cost"));
    let (_, help, _) = samara(&["seed", "--help"]);
    assert!(
        help.contains("thesis-geometry for a measured seed"),
        "{help}"
    );
    let csv = common::example_seed("sycamore-a.csv");
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("s");
    let seed = |extra: &[&str]| {
        let mut a = vec!["seed", "--no-plots", "--outline", csv.to_str().unwrap()];
        a.extend(common::SYCAMORE_MASSES);
        a.extend(extra);
        a.extend(["--out", out.to_str().unwrap()]);
        samara(&a)
    };
    let (code, _, err) = seed(&["--preset", "thesis"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("preset = thesis") && err.contains("tabulated"),
        "{err}"
    );
    let rotor = common::example_seed("sycamore-a.toml");
    let (code, _, err) = seed(&["--config", rotor.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("give the seed one way"), "{err}");
    assert!(!out.exists());
    let (code, text, err) = seed(&["--preset", "samara-plus"]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("gamma 1.63 deg"), "{text}");
    let written = std::fs::read_to_string(out.join("seed.toml")).unwrap();
    assert!(written.contains("preset = \"samara-plus\""), "{written}");
    // The same refusal for any command given a measured seed and `thesis`.
    let (code, _, err) = samara(&[
        "steady",
        "--preset",
        "thesis",
        "--config",
        rotor.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("preset = thesis"), "{err}");
}

/// Issue 40, item 9: a sweep of `measured.scale` named a "slowest
/// descent" among identical length-free `w_d`. The summary now says the
/// axis leaves `w_d` as it is and compares in SI, where the exact scaling
/// of MODEL §13.6 holds: speeds as `sqrt(k)`, so the smallest seed is the
/// slowest, at `sqrt(0.5)` of the unscaled one's speed.
#[test]
fn a_sweep_of_the_seed_scale_compares_descent_in_si() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("sw");
    let cfg = common::example_seed("sycamore-a.toml");
    let (code, text, err) = samara(&[
        "sweep",
        "--quiet",
        "--no-plots",
        "--config",
        cfg.to_str().unwrap(),
        "--grid",
        "measured.scale=0.5:2:4",
        "--set",
        "integrator.t_end=30",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("at every point"), "{text}");
    assert!(!text.contains("slowest descent: w_d"), "{text}");
    assert!(
        text.contains("slowest descent in SI:") && text.contains("m/s at measured.scale = 0.5"),
        "{text}"
    );
    let mut rdr = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    let num = |r: usize, n: &str| rows[r][col(n)].parse::<f64>().unwrap();
    // Scales 0.5, 1, 1.5, 2.
    let ratio = num(0, "w_m_s") / num(1, "w_m_s");
    assert!((ratio - 0.5f64.sqrt()).abs() < 1e-9, "{ratio}");
}

/// Issue 40, item 5: `samara frontier`, then a sweep of the same plane and
/// case, then `samara regime` (the README's order) left the regime map
/// without the frontier, which `frontier` copies only into a sweep that
/// already exists. `regime` now finds it beside the sweep, draws it, and
/// says where it came from; with none there it says so.
#[test]
fn regime_finds_the_frontier_written_before_the_sweep() {
    let root = tempfile::tempdir().unwrap();
    let sweep = root.path().join("sweep");
    let grid = |out: &std::path::Path| {
        samara(&[
            "sweep",
            "--quiet",
            "--no-plots",
            "--preset",
            "thesis-geometry",
            "--grid",
            "geometry.rod.dx=0:0.1:2",
            "--grid",
            "geometry.rod.dy=0.4:0.6:2",
            "--set",
            "integrator.t_end=2",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let (code, _, err) = grid(&sweep);
    assert_eq!(code, 0, "{err}");
    let (code, text, err) = samara(&["regime", "--quiet", sweep.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("frontier: none found"), "{text}");
    assert!(text.contains("frontier-dx-dy-thesis-geometry"), "{text}");
    let frontier = root.path().join("frontier-dx-dy-thesis-geometry");
    let (code, _, err) = samara(&[
        "frontier",
        "--quiet",
        "--lines",
        "2",
        "--preset",
        "thesis-geometry",
        "--out",
        frontier.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, text, err) = samara(&["regime", "--quiet", sweep.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains(&format!("frontier: drawn from {}", frontier.display())),
        "{text}"
    );
    assert_eq!(
        std::fs::read(sweep.join("frontier.json")).unwrap(),
        std::fs::read(frontier.join("frontier.json")).unwrap()
    );
}

/// Issue 40, item 14 (numbers with the digits they merit): a release height
/// of 333.33… c raised `t_end` to "3 H = 1000.0000000000001"; it prints
/// 1000.0. (A revolution count that rounds to zero prints 0.00, not -0.00.)
#[test]
fn a_raised_end_time_prints_without_round_off() {
    let root = tempfile::tempdir().unwrap();
    let (code, text, err) = samara(&[
        "run",
        "--no-plots",
        "--quiet",
        "--set",
        &format!("release.height={}", 1000.0f64 / 3.0),
        "--set",
        "integrator.output_every=100",
        "--out",
        root.path().join("r").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("to 3 H = 1000.0 so that"), "{text}");
    assert!(!text.contains("-0.00 revolutions"), "{text}");
}

/// MODEL §15.7: a seed in water spins ten times slower than the thesis
/// seed in its time unit, so the default 60 flies only three revolutions;
/// `run` says so and how long 20 spin periods are, and `steady`'s
/// from-rest verdict flies them itself.
#[test]
fn a_slow_spinner_is_told_how_long_a_verdict_over_enough_revolutions_is() {
    let root = tempfile::tempdir().unwrap();
    let seed = common::example_seed("rabault2019.toml");
    let run = |dir: &str, extra: &[&str]| {
        let out = root.path().join(dir);
        let mut args = vec![
            "run",
            "--quiet",
            "--no-plots",
            "--config",
            seed.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        samara(&args)
    };
    let (code, text, err) = run("short", &[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("only 3.73 revolutions by t = 60.00")
            && text.contains("integrator.t_end = 326.0 flies 20 spin periods"),
        "{text}"
    );
    let (code, text, err) = run("long", &["--set", "integrator.t_end=326"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        !text.contains("note:") && text.contains("20.04 revolutions"),
        "{text}"
    );
    let (code, text, err) = samara(&["steady", "--config", seed.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(!text.contains("from rest:"), "{text}");
}

/// Issue 40 item 14: one grammar. `--jobs` on every parallel command,
/// with `0` refused before anything is written; counts in words ("1
/// point"); one SI format for the spin ("rad/s (rev/s)", as `steady`); the
/// robustness study's folder named for the seed it flies.
#[test]
fn parallel_commands_take_jobs_and_counts_and_si_read_the_same_everywhere() {
    let root = tempfile::tempdir().unwrap();
    let at = |n: &str| root.path().join(n).to_str().unwrap().to_string();
    for (args, dir) in [
        (vec!["validate", "--jobs", "0", "--out"], "v"),
        (
            vec![
                "predict",
                "--dataset",
                "rabault2019",
                "--jobs",
                "0",
                "--out",
            ],
            "p",
        ),
        (
            vec![
                "optimize",
                "--bounds",
                "geometry.rod.dx=0:0.1",
                "--jobs",
                "0",
                "--out",
            ],
            "o",
        ),
        (
            vec![
                "fit",
                "--measured",
                "Acer rubrum",
                "--free",
                "mass.cg_x",
                "--jobs",
                "0",
                "--out",
            ],
            "f",
        ),
    ] {
        let out = at(dir);
        let mut a = args.clone();
        a.push(&out);
        let (code, _, err) = samara(&a);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("--jobs 0"), "{err}");
        assert!(!root.path().join(dir).exists(), "{args:?} wrote {dir}");
    }
    let (code, text, err) = samara(&[
        "sweep",
        "--list",
        "geometry.rod.dx=0.05",
        "--set",
        "integrator.t_end=2",
        "--no-plots",
        "--quiet",
        "--jobs",
        "1",
        "--out",
        &at("one"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("(1 point;"), "{text}");
    let seed = common::example_seed("rabault2019.toml");
    let (code, text, err) = samara(&[
        "run",
        "--config",
        seed.to_str().unwrap(),
        "--no-plots",
        "--quiet",
        "--out",
        &at("run"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("SI: descent 0.103 m/s, spin 8.5 rad/s (1.36 rev/s)"),
        "{text}"
    );
    let (code, text, err) = samara(&["steady", "--config", seed.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("SI: descent 0.103 m/s, spin 8.5 rad/s (1.36 rev/s)"),
        "{text}"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_samara"))
        .args([
            "study",
            "robustness",
            "--no-plots",
            "--quiet",
            "--jobs",
            "2",
        ])
        .current_dir(root.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(root.path().join("out/study-robustness-sycamore-a").is_dir());
}
