//! `samara`: the command-line front end. Parses arguments, calls the
//! library, prints. Exit status 0 on success, 2 on bad input (the message
//! names the key or flag), 1 on other failures, 3 when a flight diverged.
//!
//! Each command is declared once, in its own file, as an entry of
//! [`commands::COMMANDS`]; the command line and the dispatch read that
//! list. `main.rs` only calls [`main`].

mod cases;
pub mod commands;
mod design;
mod disperse;
mod inertia;
mod merge;
mod orbit;
pub mod output_args;
mod plot;
mod predict;
mod print_config;
mod progress;
mod run;
mod seed;
mod steady;
mod sweep;
mod validate;
mod view;

pub use commands::{cli, typed, CommandSpec, COMMANDS};

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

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

/// The program: the command line of this process, parsed and run.
pub fn main() -> ExitCode {
    ExitCode::from(run_from(std::env::args_os()))
}

/// Parses `args` (the program's name first) and runs the command they
/// name: help and version print and succeed, a malformed command line is
/// told as clap tells it (exit 2), and a failure prints `error: …` with
/// the exit code of its kind ([`exit_code`]). Returns the exit status.
pub fn run_from<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let matches = match cli().try_get_matches_from(args) {
        Ok(m) => m,
        Err(e) => {
            let _ = e.print();
            return e.exit_code().clamp(0, 255) as u8;
        }
    };
    match commands::dispatch(&matches) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", samara::folder::public_paths(&format!("{e:#}")));
            exit_code(&e)
        }
    }
}

/// `1 figure`, `5 figures`.
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// 3 for a flight that diverged, 2 for the user's input, 1 for everything
/// else.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.downcast_ref::<run::Diverged>().is_some() {
        return 3;
    }
    match e.downcast_ref::<samara::Error>() {
        Some(se) if se.is_input() => 2,
        Some(_) => 1,
        None => 1,
    }
}
