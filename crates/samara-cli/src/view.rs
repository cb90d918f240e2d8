//! `samara view`: the 3-D viewer page of a run or dispersal folder.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use std::path::PathBuf;

/// Options of `samara view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    /// A run folder (samara run) or a dispersal folder (samara disperse).
    pub dir: PathBuf,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Writes `flight.html` and says where it is.
pub fn view(args: &ViewArgs) -> anyhow::Result<()> {
    let spin = crate::progress::Spinner::new("writing the viewer", args.print.quiet);
    let path = samara::present::viewer::write_viewer(&args.dir)?;
    spin.finish();
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    if args.print.json {
        let v = serde_json::json!({"viewer": path, "bytes": size});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "wrote {} ({}; open it in any browser, it needs no network)",
        path.display(),
        samara::flight::output::human_bytes(size as f64)
    );
    Ok(())
}

#[distributed_slice(COMMANDS)]
static VIEW: CommandSpec = CommandSpec {
    name: "view",
    place: 150,
    about: "Write flight.html, the 3-D viewer of a run or dispersal folder (opens offline; no --preset/--config/--set: the folder holds its case)",
    args: <ViewArgs as clap::Args>::augment_args,
    run: |m| view(&typed(m)?),
};
