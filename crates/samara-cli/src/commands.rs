//! The commands, each declared once in the file that runs it: its name,
//! its place in `samara --help`, its one-line help, its arguments and what
//! it runs. The command line ([`cli`]) and the dispatch read this one list,
//! a `linkme` distributed slice sorted on the places (so neither depends on
//! how the program was linked). A new command is its file and its `mod`
//! line in `lib.rs`, as `tests/command_example.rs` does in a test.

use linkme::distributed_slice;

/// One command of `samara`.
pub struct CommandSpec {
    /// Its name on the command line (`run`).
    pub name: &'static str,
    /// Where it stands in `samara --help` (commands are sorted on it).
    pub place: u16,
    /// Its one-line help.
    pub about: &'static str,
    /// Adds its arguments to its `clap::Command` (a derived
    /// `clap::Args::augment_args`).
    pub args: fn(clap::Command) -> clap::Command,
    /// Runs it on its parsed arguments (read them with [`typed`]).
    pub run: fn(&clap::ArgMatches) -> anyhow::Result<()>,
}

/// Every command, wherever declared.
#[distributed_slice]
pub static COMMANDS: [CommandSpec];

/// The commands in their order.
pub fn commands() -> Vec<&'static CommandSpec> {
    let mut v: Vec<&'static CommandSpec> = COMMANDS.iter().collect();
    v.sort_by_key(|c| (c.place, c.name));
    v
}

/// The command line of `samara`: every declared command.
pub fn cli() -> clap::Command {
    let mut cmd = clap::Command::new("samara")
        .version(env!("CARGO_PKG_VERSION"))
        .about(env!("CARGO_PKG_DESCRIPTION"))
        .subcommand_required(true)
        .arg_required_else_help(true);
    for c in commands() {
        // The help is the declared one, not the arguments type's own
        // doc comment, which `augment_args` would set.
        let sub = (c.args)(clap::Command::new(c.name))
            .about(c.about)
            .long_about(None);
        cmd = cmd.subcommand(sub);
    }
    cmd
}

/// A command's arguments as its derived type.
pub fn typed<A: clap::FromArgMatches>(m: &clap::ArgMatches) -> anyhow::Result<A> {
    Ok(A::from_arg_matches(m)?)
}

/// Runs the command `matches` names.
pub fn dispatch(matches: &clap::ArgMatches) -> anyhow::Result<()> {
    let (name, sub) = matches
        .subcommand()
        .ok_or_else(|| anyhow::anyhow!("no command given (samara --help lists them)"))?;
    let spec = COMMANDS
        .iter()
        .find(|c| c.name == name)
        .ok_or_else(|| anyhow::anyhow!("unknown command {name}"))?;
    (spec.run)(sub)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_is_declared_once_and_the_command_line_is_well_formed() {
        let names: Vec<&str> = commands().iter().map(|c| c.name).collect();
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "{names:?}");
        cli().debug_assert();
    }
}
