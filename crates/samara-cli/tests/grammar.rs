//! One grammar for every command: each takes `--quiet` and `--json`, and
//! with `--json` prints one JSON document on stdout and nothing else.

mod common;
use common::samara;

/// Every subcommand the CLI lists in its help (all but `config`, which
/// prints TOML, and `help`): a new command is checked without being
/// listed here.
fn commands() -> Vec<String> {
    let (code, top, err) = samara(&["--help"]);
    assert_eq!(code, 0, "{err}");
    let list = top
        .split_once("Commands:")
        .map(|(_, rest)| rest.split("\n\n").next().unwrap_or(""))
        .unwrap_or_else(|| panic!("no command list in\n{top}"));
    let names: Vec<String> = list
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| !["config", "help"].contains(c))
        .map(String::from)
        .collect();
    // The commands of the issue that asked for this grammar are among them.
    for c in [
        "run", "sweep", "study", "steady", "continue", "orbit", "frontier", "regime", "disperse",
        "merge", "optimize", "fit", "validate", "view", "plot", "seed", "inertia", "predict",
    ] {
        assert!(names.iter().any(|n| n == c), "{c} is not listed in\n{top}");
    }
    names
}

#[test]
fn every_command_takes_quiet_and_json() {
    for c in commands() {
        let (code, out, err) = samara(&[&c, "--help"]);
        assert_eq!(code, 0, "{c}: {err}");
        for flag in ["--quiet", "--json"] {
            assert!(out.contains(flag), "samara {c} has no {flag}:\n{out}");
        }
    }
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = samara(args);
    assert_eq!(code, 0, "{args:?}: {out}{err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?} printed no JSON ({e}):\n{out}"))
}

#[test]
fn json_is_the_whole_output_of_the_computing_commands() {
    let root = tempfile::tempdir().unwrap();
    let at = |name: &str| root.path().join(name).to_str().unwrap().to_string();
    let (sweep, disperse, plotted) = (at("sweep"), at("disperse"), at("sweep"));
    let v = json_of(&[
        "sweep",
        "--json",
        "--quiet",
        "--no-plots",
        "--grid",
        "geometry.rod.dx=0:0.1:2",
        "--set",
        "integrator.t_end=5",
        "--out",
        &sweep,
    ]);
    assert_eq!(v["points"], 2);
    assert_eq!(v["computed"], 2);
    let v = json_of(&[
        "disperse",
        "--json",
        "--quiet",
        "--no-plots",
        "--n",
        "3",
        "--set",
        "release.height=20",
        "--out",
        &disperse,
    ]);
    assert_eq!(v["flights"], 3);
    assert_eq!(v["accuracy"], "fast");
    let v = json_of(&["plot", "--json", "--quiet", &plotted]);
    let figures = v[0]["figures"].as_array().unwrap();
    assert!(!figures.is_empty(), "{v}");
    let v = json_of(&["view", "--json", "--quiet", &disperse]);
    assert!(v["bytes"].as_u64().unwrap() > 1000, "{v}");
}
