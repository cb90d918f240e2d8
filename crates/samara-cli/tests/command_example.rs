//! Issue 41, item 8: a new command written once, in this file alone, as
//! ARCHITECTURE.md's "A new command" says (in the program it is this
//! file's contents as a file of `samara-cli/src/` and its `mod` line in
//! `lib.rs`, with the library module that computes it). It declares its
//! name, place, help, arguments and what it runs (`COMMANDS`); nothing
//! else names it, and the command line, its help, the shared flags, the
//! one validation of the case and the exit codes all take it up.
//!
//! The command writes the seed's net weight: `W = ρ m − V` in units of
//! `ρ_f g c³` with buoyancy (`ρ m` without), which the test computes again
//! from the seed's mass and volume.

use linkme::distributed_slice;
use samara_cli::output_args::OutputArgs;
use samara_cli::{cli, run_from, typed, CaseArgs, CommandSpec, COMMANDS};

/// Options of the example command: a case and the output flags.
#[derive(clap::Args)]
struct WeightArgs {
    #[command(flatten)]
    case: CaseArgs,
    #[command(flatten)]
    output: OutputArgs,
}

/// Writes `weight.json` into `--out`.
fn weight(a: &WeightArgs) -> anyhow::Result<()> {
    let (cfg, seed) = a.case.resolve()?;
    let dir = a
        .output
        .out
        .clone()
        .ok_or_else(|| anyhow::anyhow!("--out is needed"))?;
    std::fs::create_dir_all(&dir)?;
    let v = serde_json::json!({ "case": cfg.case_name(), "net_weight": seed.net_weight });
    std::fs::write(dir.join("weight.json"), v.to_string())?;
    Ok(())
}

#[distributed_slice(COMMANDS)]
static WEIGHT: CommandSpec = CommandSpec {
    name: "example-weight",
    place: 1000,
    about: "Write the seed's net weight into --out (a test's example)",
    args: <WeightArgs as clap::Args>::augment_args,
    run: |m| weight(&typed(m)?),
};

#[test]
fn a_command_declared_in_one_file_is_listed_parsed_run_and_checked() {
    // Listed in the help, after the program's own commands.
    let help = cli().render_help().to_string();
    let line = help
        .lines()
        .find(|l| l.trim_start().starts_with("example-weight"))
        .expect("listed");
    assert!(line.contains("net weight into --out"), "{line}");
    let at = |name: &str| help.find(&format!("\n  {name} ")).expect(name);
    assert!(at("config") < at("example-weight"));

    // It takes the case and the output flags every command shares.
    let c = cli();
    let sub = c.find_subcommand("example-weight").unwrap();
    let ids: Vec<&str> = sub.get_arguments().map(|a| a.get_id().as_str()).collect();
    for id in [
        "preset", "config", "sets", "out", "no_plots", "json", "quiet",
    ] {
        assert!(ids.contains(&id), "{id}: {ids:?}");
    }

    // Run: the case is resolved and checked as every command's is.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("w");
    let code = run_from([
        "samara",
        "example-weight",
        "--set",
        "fluid.density_ratio=500",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("weight.json")).unwrap()).unwrap();
    let cfg = samara::Config::preset("thesis")
        .unwrap()
        .with_overrides(&["fluid.density_ratio=500"])
        .unwrap();
    let seed = samara::Seed::from_config(&cfg).unwrap();
    let (m, vol) = (seed.mass.m_total, seed.mass.volume);
    let want = if seed.buoyancy {
        500.0 * m - vol
    } else {
        500.0 * m
    };
    let got = v["net_weight"].as_f64().unwrap();
    assert!((got - want).abs() <= 1e-14 * want, "{got} vs {want}");
    assert_eq!(v["case"], cfg.case_name());

    // A bad key is the user's input (exit 2), before anything is written;
    // a malformed command line is clap's (exit 2); help succeeds.
    let bad = tmp.path().join("bad");
    let code = run_from([
        "samara",
        "example-weight",
        "--set",
        "fluid.density_ratio=-1",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(!bad.exists());
    assert_eq!(run_from(["samara", "example-weight", "--bogus"]), 2);
    assert_eq!(run_from(["samara", "example-weight", "--help"]), 0);
}
