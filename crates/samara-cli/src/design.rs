//! `samara optimize` and `samara fit`: the best stable seed of a family,
//! and the parameters that make the model fly like a measured seed.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::CaseArgs;
use samara::folder::{FolderKind, Staged};
use samara::studies::design::{self, Bound, Constraint, Design, Objective, Search};
use std::path::PathBuf;

/// Options of `samara optimize`.
#[derive(clap::Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// A key to search within bounds, e.g. --bounds geometry.rod.dx=0:0.3 (repeatable).
    #[arg(
        long = "bounds",
        value_name = "KEY=LO:HI",
        required_unless_present = "vary_old"
    )]
    pub bounds: Vec<String>,
    /// The old spelling of --bounds (warns: `--vary` draws a key per flight
    /// in `disperse`).
    #[arg(long = "vary", value_name = "KEY=LO:HI", hide = true)]
    pub vary_old: Vec<String>,
    /// What to minimise: w_d, omega, lambda, beta_deg, theta_deg, r_gyration or
    /// flight_time (from release.height); a leading `-` maximises (-omega).
    #[arg(long, default_value = "w_d", allow_hyphen_values = true)]
    pub objective: String,
    /// A bound on a steady quantity, e.g. --constraint beta_deg<30 (repeatable).
    #[arg(long = "constraint", value_name = "QUANTITY<VALUE")]
    pub constraints: Vec<String>,
    /// Stable with margin: every eigenvalue must have Re < -MARGIN (the
    /// default keeps optima off the frontier itself, where the verdict
    /// would rest on the last digits).
    #[arg(long, value_name = "MARGIN", default_value_t = 1e-3)]
    pub stability_margin: f64,
    /// Grid points per key of the start scan (default: 21, 15, 6, 4 for 1–4+ keys).
    #[arg(long, value_name = "N")]
    pub scan: Option<usize>,
    /// Most Nelder–Mead iterations.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub max_iters: u64,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

/// Options of `samara fit`.
#[derive(clap::Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// The keys to fit, comma-separated (repeatable), e.g.
    /// --free aero.sinusoidal.a,aero.sinusoidal.b,aero.sinusoidal.c,aero.cm
    #[arg(
        long = "free",
        value_name = "KEYS",
        required = true,
        value_delimiter = ','
    )]
    pub free: Vec<String>,
    /// A row of the measured table (docs/MODEL.md §11.7) by species, e.g. "Acer rubrum".
    #[arg(long, value_name = "NAME", conflicts_with = "data")]
    pub measured: Option<String>,
    /// A CSV of measured values: columns quantity,value,sigma.
    #[arg(long, value_name = "FILE")]
    pub data: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Runs `samara optimize`.
pub fn optimize(args: &OptimizeArgs) -> anyhow::Result<()> {
    let (cfg, _) = args.case.resolve()?;
    if !args.vary_old.is_empty() {
        eprintln!(
            "warning: `samara optimize --vary` is now `--bounds KEY=LO:HI` (`--vary` draws a \
             key per flight in `samara disperse`); read as --bounds"
        );
    }
    let vary = args
        .bounds
        .iter()
        .chain(&args.vary_old)
        .map(|v| Bound::parse(v))
        .collect::<samara::Result<Vec<_>>>()?;
    let constraints = args
        .constraints
        .iter()
        .map(|c| Constraint::parse(c))
        .collect::<samara::Result<Vec<_>>>()?;
    let objective = Objective::parse(&args.objective)?;
    let design = Design::new(cfg, vary, objective, constraints, args.stability_margin)?;
    let search = Search {
        scan: args.scan.unwrap_or(0),
        max_iters: args.max_iters,
        ..Search::default()
    };
    let dir = args.output.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("optimize-{}", design.base.case_name()))
    });
    // Locked and checked before the work, swapped in whole after it.
    let staged = Staged::folder(&dir, FolderKind::Optimize)?;
    let spin = crate::progress::Spinner::new("searching", args.output.print.quiet);
    let r = design::optimize(&design, &search, &command_line())?;
    spin.finish();
    r.write(staged.dir())?;
    let figs = if args.output.no_plots {
        Vec::new()
    } else {
        samara::present::report::plot_and_report(staged.dir())?.0
    };
    staged.commit()?;
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&r.optimum)?);
        return Ok(());
    }
    let o = &r.optimum;
    let d = o["design"].as_object().cloned().unwrap_or_default();
    // The optimum is located to the simplex tolerance, not to 17 digits.
    let values: Vec<String> = d
        .iter()
        .map(|(k, v)| match v.as_f64() {
            Some(x) => format!("{k} = {}", significant(x, 6)),
            None => format!("{k} = {v}"),
        })
        .collect();
    let label = o["objective"].as_str().unwrap_or("");
    if r.feasible {
        println!(
            "samara optimize: {label} of `{}` over {} (stable with margin {})",
            o["case"].as_str().unwrap_or(""),
            design
                .vary
                .iter()
                .map(|b| format!("{} in [{}, {}]", b.key, b.lo, b.hi))
                .collect::<Vec<_>>()
                .join(", "),
            design.margin
        );
        println!(
            "  optimum: {}: {} = {:.6}, max Re(lambda) = {:.5}",
            values.join(", "),
            label.trim_start_matches('-'),
            o["objective_value"].as_f64().unwrap_or(f64::NAN),
            o["max_re"].as_f64().unwrap_or(f64::NAN)
        );
    } else {
        println!(
            "samara optimize: no point within the bounds has a stable steady autorotation (margin {}) \
             that meets the constraints; the least infeasible point is {} ({})",
            design.margin,
            values.join(", "),
            o["note"].as_str().unwrap_or("")
        );
    }
    let st = &o["steady"];
    if st["w_d"].is_number() {
        println!(
            "  steady: w_d = {:.5}, Omega = {:.5}, beta = {:.3} deg, theta = {:.3} deg, stable: {}",
            st["w_d"].as_f64().unwrap_or(f64::NAN),
            st["omega"].as_f64().unwrap_or(f64::NAN),
            st["beta_deg"].as_f64().unwrap_or(f64::NAN),
            st["theta_deg"].as_f64().unwrap_or(f64::NAN),
            st["stable"]
        );
    }
    let v = &o["verification"];
    if let Some(outcome) = v["outcome"].as_str() {
        println!(
            "  from rest: {}{}",
            outcome.replace('_', " "),
            match v["w_d"].as_f64() {
                Some(w) => format!(
                    ", w_d = {w:.5}, Omega = {:.5} ({} the equilibrium)",
                    v["omega"].as_f64().unwrap_or(f64::NAN),
                    if v["reaches_equilibrium"] == true {
                        "settles on"
                    } else {
                        "does not settle on"
                    }
                ),
                None => String::new(),
            }
        );
    }
    println!(
        "  {} evaluations ({} per key in the scan, then Nelder-Mead: {}) in {:.2} s",
        o["evaluations"],
        o["scan_per_key"],
        o["termination"].as_str().unwrap_or(""),
        o["wall_s"].as_f64().unwrap_or(f64::NAN)
    );
    println!(
        "output: {} (optimum.json, trace.csv{})",
        dir.display(),
        if figs.is_empty() {
            String::new()
        } else {
            format!(", {}, report.html", crate::count(figs.len(), "figure"))
        }
    );
    Ok(())
}

/// Runs `samara fit`.
pub fn fit(args: &FitArgs) -> anyhow::Result<()> {
    let (cfg, _) = args.case.resolve()?;
    let (source, targets) = match (&args.measured, &args.data) {
        (Some(name), None) => design::measured_targets(name)?,
        (None, Some(path)) => (path.display().to_string(), design::targets_from_csv(path)?),
        _ => {
            return Err(samara::Error::Request(
                "samara fit needs --measured NAME (a row of the measured table) or --data FILE"
                    .into(),
            )
            .into())
        }
    };
    let free: Vec<String> = args
        .free
        .iter()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    let dir = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("fit-{}", cfg.case_name())));
    // Locked and checked before the work, swapped in whole after it.
    let staged = Staged::folder(&dir, FolderKind::Fit)?;
    let spin = crate::progress::Spinner::new("fitting", args.output.print.quiet);
    let (f, v) = design::fit_report(&cfg, &free, &targets, &source, &command_line())?;
    spin.finish();
    samara::folder::write_file(
        &staged.dir().join("fit.json"),
        serde_json::to_string_pretty(&v)? + "\n",
    )?;
    if !args.output.no_plots {
        samara::present::report::plot_and_report(staged.dir())?;
    }
    staged.commit()?;
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("samara fit: `{}` to {source}", cfg.case_name());
    println!(
        "  {:<24} {:>12} {:>12} {:>12}",
        "parameter", "start", "fitted", "std. error"
    );
    for k in 0..f.keys.len() {
        println!(
            "  {:<24} {:>12.6} {:>12.6} {:>12.6}",
            f.keys[k], f.start[k], f.values[k], f.std_errors[k]
        );
    }
    println!(
        "  {:<24} {:>12} {:>12} {:>12} {:>9}",
        "quantity", "measured", "sigma", "fitted", "residual"
    );
    for r in &f.residuals {
        println!(
            "  {:<24} {:>12.4} {:>12.4} {:>12.4} {:>+9.3}",
            r.quantity, r.measured, r.sigma, r.fitted, r.normalized
        );
    }
    let strong: Vec<String> = (0..f.keys.len())
        .flat_map(|a| (a + 1..f.keys.len()).map(move |b| (a, b)))
        .filter(|&(a, b)| f.correlations[a][b].abs() > 0.9)
        .map(|(a, b)| {
            format!(
                "{} ~ {} ({:+.3})",
                f.keys[a], f.keys[b], f.correlations[a][b]
            )
        })
        .collect();
    println!(
        "  chi2 = {:.4} with {} degrees of freedom; {} equilibrium evaluations; {}",
        f.chi2, f.dof, f.evaluations, f.termination
    );
    if !strong.is_empty() {
        println!("  strongly correlated: {}", strong.join(", "));
    }
    let check = &v["verification"];
    println!(
        "  fitted equilibrium: {}; from rest: {}{}",
        if f.stable { "stable" } else { "unstable" },
        check["outcome"].as_str().unwrap_or("").replace('_', " "),
        if check["reaches_equilibrium"] == true {
            ", settles on it"
        } else {
            ", does not settle on it"
        }
    );
    println!(
        "output: {} (fit.json{})",
        dir.display(),
        if args.output.no_plots {
            ""
        } else {
            ", fit.svg/png, report.html"
        }
    );
    Ok(())
}

/// `x` to `digits` significant digits, without trailing zeros (and 0 for
/// -0).
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return samara::table::fmt_f64(x);
    }
    let mag = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[distributed_slice(COMMANDS)]
static OPTIMIZE: CommandSpec = CommandSpec {
    name: "optimize",
    place: 110,
    about: "Find the seed of a family with the best objective whose steady autorotation is stable",
    args: <OptimizeArgs as clap::Args>::augment_args,
    run: |m| {
        let a: OptimizeArgs = typed(m)?;
        crate::sweep::in_pool(a.jobs, || optimize(&a))
    },
};

#[distributed_slice(COMMANDS)]
static FIT: CommandSpec = CommandSpec {
    name: "fit",
    place: 120,
    about:
        "Fit parameters so that the equilibrium matches a measured seed (weighted least squares)",
    args: <FitArgs as clap::Args>::augment_args,
    run: |m| {
        let a: FitArgs = typed(m)?;
        crate::sweep::in_pool(a.jobs, || fit(&a))
    },
};

#[cfg(test)]
mod tests {
    #[test]
    fn significant_digits() {
        use super::significant;
        assert_eq!(significant(0.20073024542055196, 6), "0.20073");
        assert_eq!(significant(0.3, 6), "0.3");
        assert_eq!(significant(123456.7, 6), "123457");
        assert_eq!(significant(-0.0, 6), "0");
        assert_eq!(significant(-1.5e-7, 3), "-0.00000015");
    }
}
