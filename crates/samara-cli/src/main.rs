//! `samara`: the command-line front end. Parses arguments, calls the
//! library, prints. Exit status 0 on success, 2 on bad input (the message
//! names the key or flag), 1 on other failures.

mod cases;
mod design;
mod disperse;
mod inertia;
mod merge;
mod orbit;
mod output_args;
mod predict;
mod progress;
mod run;
mod seed;
mod steady;
mod sweep;
mod validate;
mod view;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Simulator of the autorotating descent of winged seeds.
#[derive(Parser)]
#[command(name = "samara", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate the descent of a seed (default: the thesis case) and write an output folder.
    Run(run::RunArgs),
    /// Sweep any numeric configuration keys over a grid, in parallel and resumable
    /// (into out/sweep-<keys> unless --out says otherwise; -steady is added with --steady).
    Sweep(sweep::SweepArgs),
    /// Run a built-in study: timestep, strips, rod-position, rod-mass, fixed-cg, gamma, physics,
    /// robustness, rotor. Without --preset or --config, timestep, strips and physics start from
    /// `thesis`, the others from `thesis-geometry`. Writes out/study-<name>-<case> unless
    /// --out says otherwise (-steady is added with --steady).
    Study(sweep::StudyArgs),
    /// Solve the steady autorotation directly and report its stability eigenvalues.
    Steady(steady::SteadyArgs),
    /// Follow the steady autorotation along a parameter, with fold and Hopf detection.
    Continue(steady::ContinueArgs),
    /// Find the periodic (wobbling) autorotation the simulated flight settles on, with its Floquet multipliers.
    Orbit(orbit::OrbitArgs),
    /// Trace the two-parameter frontier where steady autorotation stops being stable.
    Frontier(orbit::FrontierArgs),
    /// Classify every point of a 2-D sweep as steady, oscillating, unresolved or none
    /// (no --preset/--config/--set: the sweep folder holds its case).
    Regime(orbit::RegimeArgs),
    /// Fly an ensemble from a release height through wind and report where the seeds land.
    Disperse(disperse::DisperseArgs),
    /// Join the shard folders of a `--shard K/N` sweep, study or ensemble into one folder
    /// (no --preset/--config/--set: the shards hold their case).
    Merge(merge::MergeArgs),
    /// Find the seed of a family with the best objective whose steady autorotation is stable.
    Optimize(design::OptimizeArgs),
    /// Fit parameters so that the equilibrium matches a measured seed (weighted least squares).
    Fit(design::FitArgs),
    /// Judge the physics variants against measured samaras (docs/MODEL.md §11.7; no
    /// --preset/--config/--set: it flies every variant and every library seed).
    Validate(validate::ValidateArgs),
    /// Predict the rows of a measurement file of a data set from their geometry
    /// (`--dataset rabault2019`), or calibrate the data set's free parameters
    /// (no --preset/--config/--set: each row's seed is built by the data set).
    Predict(predict::PredictArgs),
    /// Write flight.html, the 3-D viewer of a run or dispersal folder (opens offline; no
    /// --preset/--config/--set: the folder holds its case).
    View(view::ViewArgs),
    /// Draw the figures and report.html of an existing result folder (of
    /// run, sweep, study, continue, frontier, optimize, fit, validate, seed
    /// or disperse), or of every result folder in a folder such as `out`.
    /// Takes no --preset/--config/--set: the folder holds its case.
    Plot {
        /// The folder.
        dir: std::path::PathBuf,
        #[command(flatten)]
        print: output_args::Printing,
    },
    /// Build a seed from its measurements (outline CSV or photograph, weighings) in SI.
    Seed(Box<seed::SeedArgs>),
    /// Mass properties, CG, inertia tensor, principal axes.
    Inertia {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        print: output_args::Printing,
    },
    /// Print the fully resolved configuration as TOML.
    Config {
        #[command(flatten)]
        case: CaseArgs,
        #[command(flatten)]
        print: output_args::Printing,
    },
}

/// How a case is described: preset, then file, then overrides.
#[derive(Args, Clone, Default)]
pub struct CaseArgs {
    /// Built-in preset to start from: thesis (the default; thesis-geometry
    /// for a measured seed, whose inertia is its own), thesis-geometry or
    /// samara-plus (exact inertia with the optional physics of MODEL §11).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// TOML configuration file laid over the preset.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one key, e.g. --set geometry.rod.dx=0.1 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

impl CaseArgs {
    /// Resolves the configuration and checks all of it, the rules that
    /// need the geometry included (by building the seed, which the
    /// command then uses), before a command does anything else.
    pub fn resolve(&self) -> samara::Result<(samara::Config, samara::Seed)> {
        let cfg =
            samara::config::resolve(self.preset.as_deref(), self.config.as_deref(), &self.sets)?;
        let seed = samara::Seed::from_config(&cfg)?;
        if let Some(note) = seed.dense_fluid_note() {
            eprintln!("note: {note}");
        }
        Ok((cfg, seed))
    }
}

fn main() -> ExitCode {
    // Exit quietly when the reader of our output goes away (`samara … | head`),
    // as command-line tools do, instead of failing on the broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any
    // thread is started has no other effect.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Sweep(args) => sweep::sweep(&args),
        Command::Steady(args) => steady::steady(&args),
        Command::Orbit(args) => orbit::orbit(&args),
        Command::Frontier(args) => orbit::frontier(&args),
        Command::Regime(args) => orbit::regime(&args),
        Command::Validate(args) => sweep::in_pool(args.jobs, || validate::validate(&args)),
        Command::Predict(args) => sweep::in_pool(args.jobs, || predict::predict(&args)),
        Command::Disperse(args) => disperse::disperse(&args),
        Command::Merge(args) => merge::merge(&args),
        Command::Optimize(args) => sweep::in_pool(args.jobs, || design::optimize(&args)),
        Command::Fit(args) => sweep::in_pool(args.jobs, || design::fit(&args)),
        Command::View(args) => view::view(&args),
        Command::Continue(args) => steady::continue_(&args),
        Command::Study(args) => sweep::study(&args),
        Command::Inertia { case, print } => inertia::run(&case, print.json),
        Command::Seed(args) => seed::seed(&args),
        Command::Plot { dir, print } => plot(&dir, print.quiet, print.json),
        Command::Config { case, print } => {
            let json = print.json;
            case.resolve()
                .map_err(anyhow::Error::from)
                .and_then(|(c, _)| {
                    if json {
                        let t: toml::Table = c.to_toml_string().parse()?;
                        println!("{}", serde_json::to_string_pretty(&t)?);
                    } else {
                        print!("{}", c.to_toml_string());
                    }
                    Ok(())
                })
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", samara::folder::public_paths(&format!("{e:#}")));
            ExitCode::from(exit_code(&e))
        }
    }
}

fn plot(dir: &std::path::Path, quiet: bool, json: bool) -> anyhow::Result<()> {
    let mut dirs = vec![dir.to_path_buf()];
    // A folder of results (`out`, or a fixed-cg study with one sweep per
    // subfolder) is drawn folder by folder.
    let is_result = samara::present::is_drawn;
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
    let bar = progress::Progress::new(dirs.len() as u64, "{pos}/{len} folders [{bar:30}]", quiet);
    let (mut drawn, mut text) = (Vec::new(), String::new());
    for (i, d) in dirs.iter().enumerate() {
        let (figs, html) = samara::present::report::plot_and_report(d)?;
        bar.set(i as u64 + 1, dirs.len() as u64);
        text += &format!(
            "{}: {}, {}\n",
            d.display(),
            count(figs.len(), "figure"),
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

/// `1 figure`, `5 figures`.
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// 2 for the user's input, 1 for everything else.
fn exit_code(e: &anyhow::Error) -> u8 {
    if e.downcast_ref::<run::Diverged>().is_some() {
        return 3;
    }
    match e.downcast_ref::<samara::Error>() {
        Some(se) if se.is_input() => 2,
        Some(_) => 1,
        None => 1,
    }
}
