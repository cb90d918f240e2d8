//! `samara config`: the fully resolved configuration, as TOML (or JSON).

use crate::commands::{typed, CommandSpec, COMMANDS};
use crate::CaseArgs;
use linkme::distributed_slice;

/// Options of `samara config`.
#[derive(clap::Args)]
pub struct ConfigArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Prints the configuration the case resolves to, checked whole.
pub fn print_config(args: &ConfigArgs) -> anyhow::Result<()> {
    let (c, _) = args.case.resolve()?;
    if args.print.json {
        let t: toml::Table = c.to_toml_string().parse()?;
        println!("{}", serde_json::to_string_pretty(&t)?);
    } else {
        print!("{}", c.to_toml_string());
    }
    Ok(())
}

#[distributed_slice(COMMANDS)]
static CONFIG: CommandSpec = CommandSpec {
    name: "config",
    place: 190,
    about: "Print the fully resolved configuration as TOML",
    args: <ConfigArgs as clap::Args>::augment_args,
    run: |m| print_config(&typed(m)?),
};
