//! `samara plot`: the figures and `report.html` of a result folder, or of
//! every result folder in a folder such as `out`.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;
use std::path::{Path, PathBuf};

/// Options of `samara plot`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// The folder.
    pub dir: PathBuf,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Draws the folder (or each result folder in it) and says what it drew.
pub fn plot(args: &PlotArgs) -> anyhow::Result<()> {
    let (dir, quiet, json) = (args.dir.as_path(), args.print.quiet, args.print.json);
    let mut dirs = vec![dir.to_path_buf()];
    // A folder of results (`out`, or a fixed-cg study with one sweep per
    // subfolder) is drawn folder by folder.
    let is_result = |p: &Path| samara::present::is_drawn(p);
    if !is_result(dir) {
        if let Ok(rd) = std::fs::read_dir(dir) {
            let mut subs: Vec<_> = rd
                .flatten()
                .map(|e| e.path())
                .filter(|p| is_result(p))
                .collect();
            subs.sort();
            if !subs.is_empty() {
                dirs = subs;
            }
        }
    }
    let bar =
        crate::progress::Progress::new(dirs.len() as u64, "{pos}/{len} folders [{bar:30}]", quiet);
    let (mut drawn, mut text) = (Vec::new(), String::new());
    for (i, d) in dirs.iter().enumerate() {
        let (figs, html) = samara::present::report::plot_and_report(d)?;
        bar.set(i as u64 + 1, dirs.len() as u64);
        text += &format!(
            "{}: {}, {}\n",
            d.display(),
            crate::count(figs.len(), "figure"),
            html.display()
        );
        drawn.push(serde_json::json!({"folder": d, "figures": figs, "report": html}));
    }
    // Printed once the bar is gone.
    bar.finish();
    if json {
        println!("{}", serde_json::to_string_pretty(&drawn)?);
    } else {
        print!("{text}");
    }
    Ok(())
}

#[distributed_slice(COMMANDS)]
static PLOT: CommandSpec = CommandSpec {
    name: "plot",
    place: 160,
    about: "Draw the figures and report.html of an existing result folder (of run, sweep, study, continue, frontier, optimize, fit, validate, seed or disperse), or of every result folder in a folder such as `out`. Takes no --preset/--config/--set: the folder holds its case",
    args: <PlotArgs as clap::Args>::augment_args,
    run: |m| plot(&typed(m)?),
};
