//! Layer 5, presentation: figures and pages drawn from result folders.
//!
//! Every figure is drawn from the files of its folder, so `samara plot DIR`
//! redraws any run, sweep, branch, frontier or regime folder. [`chart`] is
//! the toolkit every figure uses (panels with axes and units, legends,
//! colour maps and iso-lines, log-log panels, the SVG+PNG writer and
//! `figures.json` records); each figure family has its own file; [`report`]
//! inlines them into one self-contained `report.html`.
//!
//! Text is rendered with the DejaVu Sans font embedded in the binary, so
//! nothing depends on the fonts of the machine. Next to the figures,
//! `figures.json` records each panel's data ranges and pixel area, and the
//! values of its marked lines, so tests (and users) can check a drawing
//! against the data.
//!
//! May use: every layer below; reads folders, never runs a simulation.

pub mod report;
pub mod viewer;

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

mod chart;
mod polyline;
use polyline::*;
mod pixels;
pub use chart::*;
mod axes;
pub use axes::*;
// Where a legend goes so that it hides no data.
mod placement;
mod run_figures;
pub use run_figures::*;
mod sweep_maps;
pub use sweep_maps::*;
mod line_plots;
use line_plots::*;
mod convergence;
use convergence::*;
mod stability_maps;
pub use stability_maps::*;
mod branch;
pub use branch::*;
mod validation;
pub use validation::*;
mod dataset;
pub use dataset::*;
mod dispersal;
pub use dispersal::*;
mod seed;
pub use seed::*;
pub mod design;

/// A JSON record of a folder (`summary.json`, `optimum.json`, ...).
pub(crate) fn read_json(path: &Path) -> Result<serde_json::Value> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::Request(format!("{}: {e}", path.display())))
}

/// Draws whatever the folder holds (a run or a sweep). A failure inside
/// the drawing library (it panics on some degenerate inputs) becomes an
/// error instead of a crash.
pub fn plot_dir(dir: &Path) -> Result<Vec<FigureInfo>> {
    let drawn = plot_figures(dir);
    pixels::release_pixels();
    drawn
}

/// Whether the sweep record in `dir` is a dispersal ensemble's.
fn is_ensemble(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("sweep.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| {
            v["evaluator"]
                .as_str()
                .is_some_and(|e| e.starts_with("disperse"))
        })
}

/// What a result folder holds, for drawing and for its page: read from
/// the kind marker `folder.rs` writes ([`crate::folder::MARKER`]), and from
/// the files a folder of an earlier version holds when it has none. The
/// one place the figures and the report tell folders apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Drawn {
    Run,
    Sweep,
    Dispersal,
    Branch,
    Frontier,
    Optimize,
    Fit,
    Validate,
    Seed,
}

/// Whether `dir` is a result folder that figures and a report are drawn
/// for (what `samara plot` draws, rather than looking inside it).
pub fn is_drawn(dir: &Path) -> bool {
    drawn_kind(dir).is_ok()
}

pub(crate) fn drawn_kind(dir: &Path) -> Result<Drawn> {
    use crate::folder::FolderKind as K;
    let has = |f: &str| dir.join(f).exists();
    let kind = match K::of(dir) {
        K::Run => Some(Drawn::Run),
        // A dispersal ensemble is a sweep of flights with its landings.
        K::Sweep if has("dispersal.json") => Some(Drawn::Dispersal),
        K::Sweep => Some(Drawn::Sweep),
        K::Branch => Some(Drawn::Branch),
        K::Frontier => Some(Drawn::Frontier),
        K::Optimize => Some(Drawn::Optimize),
        K::Fit => Some(Drawn::Fit),
        K::Validate => Some(Drawn::Validate),
        K::Seed => Some(Drawn::Seed),
        K::Predict | K::Empty | K::Other => None,
    };
    let by_files = || {
        [
            ("dispersal.json", Drawn::Dispersal),
            ("summary.json", Drawn::Run),
            ("sweep.json", Drawn::Sweep),
            ("branch.csv", Drawn::Branch),
            ("frontier.json", Drawn::Frontier),
            ("optimum.json", Drawn::Optimize),
            ("fit.json", Drawn::Fit),
            ("validation.json", Drawn::Validate),
            ("seed.json", Drawn::Seed),
        ]
        .into_iter()
        .find(|(f, _)| has(f))
        .map(|(_, k)| k)
    };
    kind.or_else(by_files).ok_or_else(|| {
        Error::Request(format!(
            "{}: neither a run folder (summary.json), a sweep folder (sweep.json), a continuation folder (branch.csv), a frontier (frontier.json), a validation (validation.json), an optimisation (optimum.json), a fit (fit.json) nor a seed (seed.json)",
            dir.display()
        ))
    })
}

thread_local! {
    /// Whether this thread is inside [`guarded`], whose panics are turned
    /// into errors and so are not printed.
    static QUIET_PANICS: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with a panic inside it (the drawing library panics on some
/// degenerate inputs) turned into an error. The panic hook is installed
/// once for the process and stays quiet only on the thread inside, so that
/// calls from several threads (Python's) do not race over it.
fn guarded<T>(what: &Path, f: impl FnOnce() -> Result<T>) -> Result<T> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET_PANICS.with(|q| q.get()) {
                prev(info);
            }
        }));
    });
    let was = QUIET_PANICS.with(|q| q.replace(true));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    QUIET_PANICS.with(|q| q.set(was));
    r.unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "the plotting library failed".into());
        Err(Error::Plot {
            name: what.display().to_string(),
            msg,
        })
    })
}

fn plot_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let indexed = |figs: Vec<FigureInfo>| -> Result<Vec<FigureInfo>> {
        write_index(dir, &figs)?;
        Ok(figs)
    };
    let kind = drawn_kind(dir)?;
    if kind == Drawn::Sweep && is_ensemble(dir) {
        return Err(Error::Request(format!(
            "{}: a dispersal ensemble with no dispersal.json: it did not finish (or its \
             last run failed), so there are no landings to draw; run its command again",
            dir.display()
        )));
    }
    guarded(dir, || match kind {
        Drawn::Dispersal => dispersal_figures(dir),
        Drawn::Run => run_figures(dir),
        Drawn::Sweep => sweep_figures(dir),
        Drawn::Branch => branch_figures(dir),
        Drawn::Frontier => indexed(vec![frontier_figure(dir)?]),
        Drawn::Optimize => indexed(design::optimize_figures(dir)?),
        Drawn::Fit => indexed(vec![design::fit_figure(dir)?]),
        Drawn::Validate => {
            let mut figs = vec![validation_figure(dir)?, polar_figure(dir)?];
            figs.extend(dataset_figures(dir)?);
            indexed(figs)
        }
        Drawn::Seed => indexed(vec![seed_figure(dir)?]),
    })
}

/// The figure files of a folder, for reports.
pub fn figure_files(dir: &Path, figs: &[FigureInfo]) -> Vec<(PathBuf, String)> {
    figs.iter()
        .map(|f| (dir.join(format!("{}.svg", f.name)), f.caption.clone()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_segments_cross_where_the_linear_field_has_the_level() {
        let tri = [(0.0, 0.0, 0.0), (1.0, 0.0, 1.0), (0.0, 1.0, 2.0)];
        let seg = iso_segment(&tri, 1.0).unwrap();
        // v = x + 2y = 1 crosses the edges at (1, 0) and (0, 0.5).
        let has = |p: (f64, f64)| {
            seg.iter()
                .any(|q| (q.0 - p.0).abs() < 1e-12 && (q.1 - p.1).abs() < 1e-12)
        };
        assert!(has((1.0, 0.0)) && has((0.0, 0.5)));
    }

    #[test]
    fn the_viewer_colours_landings_on_the_scale_of_the_figure() {
        // The page's VIRIDIS anchors are colormap() at k/8, so that a
        // landing reads the same colour in flight.html and landings.png.
        let page = include_str!("viewer.html");
        let at = page
            .find("const VIRIDIS = [")
            .expect("the page's colour scale")
            + 17;
        let end = at + page[at..].find("];").unwrap();
        let nums: Vec<u8> = page[at..end]
            .split(|c: char| !c.is_ascii_digit())
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(nums.len(), 27);
        for k in 0..9 {
            let c = colormap(k as f64 / 8.0);
            assert_eq!([c.0, c.1, c.2], nums[3 * k..3 * k + 3], "anchor {k}");
        }
    }

    #[test]
    fn colormap_is_ordered_dark_to_light() {
        let lum = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let mut prev = -1.0;
        for k in 0..=20 {
            let l = lum(colormap(k as f64 / 20.0));
            assert!(l > prev);
            prev = l;
        }
    }
}
