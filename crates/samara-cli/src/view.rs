//! `samara view`: the 3-D viewer page of a run or dispersal folder.

use std::path::PathBuf;

/// Options of `samara view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    /// A run folder (samara run) or a dispersal folder (samara disperse).
    pub dir: PathBuf,
}

/// Writes `flight.html` and says where it is.
pub fn view(args: &ViewArgs) -> anyhow::Result<()> {
    let path = samara::present::viewer::write_viewer(&args.dir)?;
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    println!(
        "wrote {} ({}; open it in any browser, it needs no network)",
        path.display(),
        samara::flight::output::human_bytes(size as f64)
    );
    Ok(())
}
