//! `samara sweep` and `samara study`.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::progress::Progress;
use crate::CaseArgs;
use samara::studies::builtin::{self, Study};
use samara::studies::engine::{Axis, Shard, Sweep, SweepOptions, SweepOutcome};
use samara::studies::evaluate::Simulate;
use std::path::{Path, PathBuf};

/// Options shared by sweeps and studies.
#[derive(clap::Args, Clone)]
pub struct SweepRunArgs {
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Ignore results already in the folder and start over.
    #[arg(long)]
    pub fresh: bool,
    /// Also solve every point's steady autorotation directly and report its
    /// stability (columns eq_*).
    #[arg(long)]
    pub steady: bool,
    /// Run only the K-th of N slices of the points (0 <= K < N; point i is
    /// in slice i mod N) into the folder; `samara merge` joins the N
    /// folders (one Slurm array task per slice).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

/// Options of `samara sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// A grid axis: COUNT equally spaced values from START to STOP (repeat for a full grid).
    #[arg(long = "grid", value_name = "KEY=START:STOP:COUNT")]
    pub grids: Vec<String>,
    /// A list axis: the given values (numbers or words).
    #[arg(long = "list", value_name = "KEY=V1,V2,...")]
    pub lists: Vec<String>,
    #[command(flatten)]
    pub run: SweepRunArgs,
}

/// Options of `samara study`.
#[derive(clap::Args)]
pub struct StudyArgs {
    /// timestep, strips, rod-position, rod-mass, fixed-cg, gamma, physics,
    /// robustness or rotor.
    pub name: String,
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub run: SweepRunArgs,
}

fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

fn bar(quiet: bool) -> Progress {
    Progress::new(1, "{pos}/{len} points [{bar:30}] {rate}, {eta} left", quiet)
}

fn options(r: &SweepRunArgs) -> anyhow::Result<SweepOptions> {
    if r.jobs == Some(0) {
        return Err(samara::Error::Request("--jobs 0: need at least one thread".into()).into());
    }
    warn_above_cores(r.jobs);
    Ok(SweepOptions {
        jobs: r.jobs,
        fresh: r.fresh,
        shard: r.shard.as_deref().map(Shard::parse).transpose()?,
        ..Default::default()
    })
}

/// Runs `work` on `--jobs` worker threads (all cores without it): `0` is
/// refused (exit 2) and more than the cores is warned about, before any
/// work.
pub fn in_pool<T: Send>(
    jobs: Option<usize>,
    work: impl FnOnce() -> anyhow::Result<T> + Send,
) -> anyhow::Result<T> {
    if jobs == Some(0) {
        return Err(samara::Error::Request("--jobs 0: need at least one thread".into()).into());
    }
    warn_above_cores(jobs);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| samara::Error::Numerical(format!("--jobs: no thread pool ({e})")))?;
    pool.install(work)
}

/// Warns (on stderr) when `--jobs` asks for more threads than there are
/// cores: they would only share them.
pub fn warn_above_cores(jobs: Option<usize>) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(j) = jobs.filter(|&j| j > cores) {
        eprintln!(
            "warning: --jobs {j} is more than the {cores} cores of this machine; \
             the extra threads only share them"
        );
    }
}

/// `-shard-K-of-N` for the default folder of a shard (empty without one).
pub fn shard_suffix(shard: Option<Shard>) -> String {
    shard.map_or(String::new(), |s| {
        format!("-shard-{}-of-{}", s.index, s.count)
    })
}

/// What a shard says instead of a summary of a slice of points.
fn report_shard(o: &SweepOutcome, sh: Shard) {
    println!(
        "wrote {} (shard {}/{}: {}; computed {} now in {:.2} s); when every shard is \
         done: samara merge --out DIR <the shard folders>",
        o.dir.join("results.csv").display(),
        sh.index,
        sh.count,
        samara::table::counted(o.table.rows.len(), "point"),
        o.computed,
        o.wall_s
    );
}

/// What a sweep wrote, as JSON.
fn outcome_json(
    o: &SweepOutcome,
    plots: bool,
    shard: Option<Shard>,
) -> anyhow::Result<serde_json::Value> {
    let mut v = serde_json::json!({
        "results": o.dir.join("results.csv"),
        "points": o.table.rows.len(),
        "computed": o.computed,
        "wall_s": o.wall_s,
    });
    if let Some(sh) = shard {
        v["shard"] = serde_json::json!(format!("{}/{}", sh.index, sh.count));
    } else if plots {
        let (figs, html) = samara::present::report::plot_and_report(&o.dir)?;
        v["figures"] = serde_json::json!(figs.len());
        v["report"] = serde_json::json!(html);
    }
    Ok(v)
}

fn report_outcome(o: &SweepOutcome, plots: bool) -> anyhow::Result<()> {
    let n = o.table.rows.len();
    let rate = if o.wall_s > 0.0 {
        o.computed as f64 / o.wall_s
    } else {
        0.0
    };
    println!(
        "wrote {} ({}; computed {} now in {:.2} s, {:.0} points/s)",
        o.dir.join("results.csv").display(),
        samara::table::counted(n, "point"),
        o.computed,
        o.wall_s,
        rate
    );
    if plots {
        let (figs, html) = samara::present::report::plot_and_report(&o.dir)?;
        println!(
            "figures: {} in {} ({})",
            figs.len(),
            o.dir.display(),
            html.display()
        );
    }
    Ok(())
}

/// Runs `samara sweep`.
pub fn sweep(args: &SweepArgs) -> anyhow::Result<()> {
    let defaults: Vec<String> = samara::studies::engine::SWEEP_DEFAULTS
        .iter()
        .map(|s| s.to_string())
        .collect();
    let base = samara::config::resolve_with(
        args.case.preset.as_deref(),
        &defaults,
        args.case.config.as_deref(),
        &args.case.sets,
    )?;
    let mut axes = Vec::new();
    for g in &args.grids {
        axes.push(Axis::grid(g)?);
    }
    for l in &args.lists {
        axes.push(Axis::list(l)?);
    }
    if axes.is_empty() {
        return Err(samara::Error::Request(
            "samara sweep needs at least one --grid or --list".into(),
        )
        .into());
    }
    let sweep = Sweep::named_by_axes(base, axes, command_line());
    // The axes are checked (as the engine does again) before the options,
    // so that a bad sweep gets its error alone, not the --jobs warning.
    sweep.check_keys()?;
    sweep.checked_len()?;
    let opts = options(&args.run)?;
    let dir = args.run.output.out.clone().unwrap_or_else(|| {
        let suffix = if args.run.steady { "-steady" } else { "" };
        let name = &sweep.name;
        PathBuf::from("out").join(format!("sweep-{name}{suffix}{}", shard_suffix(opts.shard)))
    });
    let p = bar(args.run.output.print.quiet);
    let sim = Simulate {
        steady: args.run.steady,
    };
    let o = sweep.run(&sim, &dir, &opts, &|d, n| p.set(d as u64, n as u64))?;
    p.finish();
    if args.run.output.print.json {
        let v = outcome_json(&o, !args.run.output.no_plots, opts.shard)?;
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    if let Some(sh) = opts.shard {
        report_shard(&o, sh);
        return Ok(());
    }
    let key = &sweep.axes[0].key;
    if sweep.axes.len() == 1 {
        print!("{}", builtin::summarize_1d(&o.table, key, key));
    } else {
        print!("{}", samara::studies::builtin::summarize_counts(&o.table));
    }
    report_outcome(&o, !args.run.output.no_plots)?;
    Ok(())
}

/// Runs `samara study NAME`.
pub fn study(args: &StudyArgs) -> anyhow::Result<()> {
    let study = Study::from_name(&args.name)?;
    let preset = args.case.preset.as_deref().or(args
        .case
        .config
        .is_none()
        .then(|| study.default_preset()));
    let base = samara::config::resolve_with(
        preset,
        &study.defaults(),
        args.case.config.as_deref(),
        &args.case.sets,
    )?;
    // The robustness study perturbs a measured seed: with no case given it
    // flies the built-in Sycamore A, and a parametric case the user named is
    // refused rather than quietly replaced.
    let base = if study == Study::Robustness && base.measured.is_none() {
        if args.case.preset.is_some() || args.case.config.is_some() {
            return Err(samara::error::Error::Request(format!(
                "the robustness study perturbs a measured seed, and `{}` has no [measured] \
                 section: give --config SEED.toml of a measured seed (`samara seed` writes \
                 one), or no preset for the built-in Sycamore A",
                base.case_name()
            ))
            .into());
        }
        builtin::robustness_base(&base)?
    } else {
        base
    };
    let opts = options(&args.run)?;
    let dir = args.run.output.out.clone().unwrap_or_else(|| {
        let suffix = if args.run.steady { "-steady" } else { "" };
        Path::new("out").join(format!(
            "study-{}-{}{suffix}{}",
            study.name(),
            base.case_name(),
            shard_suffix(opts.shard)
        ))
    });
    let p = bar(args.run.output.print.quiet);
    let report = builtin::run_with(
        study,
        &base,
        &dir,
        &opts,
        Simulate {
            steady: args.run.steady,
        },
        &command_line(),
        &|d, n| p.set(d as u64, n as u64),
    )?;
    p.finish();
    if args.run.output.print.json {
        let sweeps = report
            .sweeps
            .iter()
            .map(|o| outcome_json(o, !args.run.output.no_plots, opts.shard))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let v = serde_json::json!({
            "study": study.name(),
            "preset": base.preset,
            "sweeps": sweeps,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("{}", builtin::header(study, &base));
    print!("{}", report.text);
    for o in &report.sweeps {
        match opts.shard {
            Some(sh) => report_shard(o, sh),
            None => report_outcome(o, !args.run.output.no_plots)?,
        }
    }
    Ok(())
}

#[distributed_slice(COMMANDS)]
static SWEEP: CommandSpec = CommandSpec {
    name: "sweep",
    place: 20,
    about: "Sweep any numeric configuration keys over a grid, in parallel and resumable (into out/sweep-<keys> unless --out says otherwise; -steady is added with --steady)",
    args: <SweepArgs as clap::Args>::augment_args,
    run: |m| sweep(&typed(m)?),
};

#[distributed_slice(COMMANDS)]
static STUDY: CommandSpec = CommandSpec {
    name: "study",
    place: 30,
    about: "Run a built-in study: timestep, strips, rod-position, rod-mass, fixed-cg, gamma, physics, robustness, rotor. Without --preset or --config, timestep, strips and physics start from `thesis`, the others from `thesis-geometry`. Writes out/study-<name>-<case> unless --out says otherwise (-steady is added with --steady)",
    args: <StudyArgs as clap::Args>::augment_args,
    run: |m| study(&typed(m)?),
};
