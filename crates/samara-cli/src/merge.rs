//! `samara merge`: join the shard folders of one sweep, study or ensemble
//! (run with `--shard K/N`, e.g. as a Slurm job array) into one folder.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use samara::studies::disperse::{self, Ensemble};
use samara::studies::engine;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Options of `samara merge`.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shard folders (every shard of one `--shard K/N` run, once).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

/// Runs `samara merge`.
pub fn merge(args: &MergeArgs) -> anyhow::Result<()> {
    let Some(out_dir) = args.output.out.as_deref() else {
        return Err(samara::Error::Request(
            "samara merge needs --out DIR, the merged folder".into(),
        )
        .into());
    };
    // A study with one sweep per subfolder (fixed-cg) merges subfolder by
    // subfolder; one with a sweep of its own and more in subfolders
    // (physics: its tip-loss sweep) merges both.
    let top = args.dirs[0].join("sweep.json").exists();
    let mut names: Vec<String> = std::fs::read_dir(&args.dirs[0])
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.path().join("sweep.json").exists())
                .filter_map(|e| e.file_name().to_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    if !top && names.is_empty() {
        return Err(samara::Error::Request(format!(
            "{}: not a shard folder (no sweep.json)",
            args.dirs[0].display()
        ))
        .into());
    }
    let subs: Vec<Option<String>> = top
        .then_some(None)
        .into_iter()
        .chain(names.into_iter().map(Some))
        .collect();
    let spin = crate::progress::Spinner::new("merging", args.output.print.quiet);
    let mut merged = Vec::new();
    // Printed once the spinner is gone.
    let mut text = String::new();
    for sub in subs {
        let pick = |d: &Path| sub.as_ref().map_or(d.to_path_buf(), |s| d.join(s));
        let dirs: Vec<PathBuf> = args.dirs.iter().map(|d| pick(d)).collect();
        let out = pick(out_dir);
        let m = engine::merge(&dirs, &out)?;
        let mut entry = serde_json::json!({
            "results": out.join("results.csv"),
            "shards": m.shards,
            "points": m.rows,
        });
        if !args.output.print.json {
            let _ = writeln!(
                text,
                "merged {} into {} ({})",
                samara::table::counted(m.shards, "shard"),
                out.join("results.csv").display(),
                samara::table::counted(m.rows, "point")
            );
        }
        if let Some(request) = Ensemble::from_request(&m.record) {
            let base = m.record["base_config"].as_str().unwrap_or_default();
            let cfg = samara::Config::from_toml_str(base, None)?;
            let command = m.record["command"].as_str().unwrap_or_default();
            let plan = request.plan(&cfg, command)?;
            let landings = disperse::Landings::read(&m.results)?;
            let s = plan.summarize(&landings)?;
            disperse::write(&out, &m.results, &landings, &s, command)?;
            plan.write_paths(&out)?;
            if args.output.print.json {
                entry["ensemble"] = serde_json::to_value(&s)?;
            } else {
                text += &crate::disperse::summary_text(&plan, &s, None);
            }
        }
        if !args.output.no_plots {
            let (figs, html) = samara::present::report::plot_and_report(&out)?;
            entry["figures"] = serde_json::json!(figs.len());
            entry["report"] = serde_json::json!(html);
            if !args.output.print.json {
                let _ = writeln!(
                    text,
                    "figures: {} in {} ({})",
                    figs.len(),
                    out.display(),
                    html.display()
                );
            }
        }
        merged.push(entry);
    }
    spin.finish();
    print!("{text}");
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&merged)?);
    }
    Ok(())
}

#[distributed_slice(COMMANDS)]
static MERGE: CommandSpec = CommandSpec {
    name: "merge",
    place: 100,
    about: "Join the shard folders of a `--shard K/N` sweep, study or ensemble into one folder (no --preset/--config/--set: the shards hold their case)",
    args: <MergeArgs as clap::Args>::augment_args,
    run: |m| merge(&typed(m)?),
};
