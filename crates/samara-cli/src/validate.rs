//! `samara validate`: the model's physics variants beside measured samaras.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::progress::Progress;
use samara::folder::{FolderKind, Staged};
use samara::studies::dataset::compare;
use samara::studies::validation;
use std::path::PathBuf;

/// Options of `samara validate`.
#[derive(clap::Args)]
pub struct ValidateArgs {
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

fn cell(x: Option<f64>, miss: Option<f64>) -> String {
    match (x, miss) {
        (Some(v), Some(m)) if m != 0.0 => format!("{v:.2}{}", if m > 0.0 { "+" } else { "-" }),
        (Some(v), _) => format!("{v:.2} "),
        (None, _) => "- ".into(),
    }
}

fn plain(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.2}"))
}

/// Runs `samara validate`.
pub fn validate(args: &ValidateArgs) -> anyhow::Result<()> {
    let dir = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/validate"));
    // Locked and checked before the work, swapped in whole after it.
    let staged = Staged::folder(&dir, FolderKind::Validate)?;
    let vs = validation::variants()?;
    let seeds = &samara::model::library::SEEDS;
    let bar = Progress::new(
        vs.len() as u64,
        "{pos}/{len} variants [{bar:30}] {eta} left",
        args.output.print.quiet,
    );
    let clock = std::time::Instant::now();
    let judged = validation::judge_all(&vs, &|n, t| bar.set(n as u64, t as u64))?;
    let compared = validation::compare_library(seeds, &vs, &samara::model::library::OBSERVED)?;
    // Every data set of measured flights, with its shipped calibration.
    let datasets = samara::studies::dataset::DATASETS
        .iter()
        .map(compare::in_sample)
        .collect::<samara::error::Result<Vec<_>>>()?;
    bar.finish();
    let wall = clock.elapsed().as_secs_f64();
    let cmd = std::env::args().collect::<Vec<_>>().join(" ");
    validation::write(staged.dir(), &judged, &compared, &datasets, &cmd, wall)?;
    if !args.output.no_plots {
        samara::present::report::plot_and_report(staged.dir())?;
    }
    staged.commit()?;
    let html = (!args.output.no_plots).then(|| dir.join("report.html"));
    if args.output.print.json {
        print!("{}", std::fs::read_to_string(dir.join("validation.json"))?);
        return Ok(());
    }
    let env = samara::model::measured::Envelope::maples();
    println!(
        "samara validate: {} physics variants and {} seed(s) of known morphology, \
         on the length-free groups of MODEL 11.2 ({:.1} s)",
        judged.len(),
        seeds.len(),
        wall
    );
    let r = |k: usize| format!("{:.2}-{:.2}", env.ranges[k].0, env.ranges[k].1);
    println!(
        "  maples of Table 3.1: lambda {}, beta {} deg, |theta| {} deg, w_d*Omega {}",
        r(0),
        r(1),
        r(2),
        r(3)
    );
    let rt: Vec<f64> = samara::model::measured::TABLE_3_1
        .iter()
        .filter(|m| m.species != "model samara")
        .filter_map(samara::model::measured::tip_over_reference)
        .collect();
    println!(
        "  w_d and Omega are not judged: r_t/c = lambda w_d/Omega runs {:.2}-{:.2} over the \
         real seeds, so the sources' reference lengths differ",
        rt.iter().copied().fold(f64::INFINITY, f64::min),
        rt.iter().copied().fold(0.0, f64::max)
    );
    println!(
        "  {:<22} {:<17} {:>6} {:>6} {:>7} {:>7}  equilibrium",
        "variant", "outcome", "lambda", "beta", "|theta|", "w_d*Om"
    );
    for j in &judged {
        let v = |k: usize| cell(j.groups.map(|x| x[k]), j.misses.map(|m| m[k]));
        println!(
            "  {:<22} {:<17} {:>6} {:>6} {:>7} {:>7}  {}",
            j.name,
            j.outcome,
            v(0),
            v(1),
            v(2),
            v(3),
            match (&j.equilibrium, j.values) {
                (None, _) => "none".to_string(),
                (Some(e), Some(_)) => e.stability.to_string(),
                // Not reached from rest: say where it is.
                (Some(e), None) => format!(
                    "{} at lambda {:.2}, beta {:.1}, |theta| {:.1}",
                    e.stability, e.values[2], e.values[3], e.values[4]
                ),
            }
        );
    }
    let inside = judged.iter().filter(|j| j.in_envelope).count();
    println!(
        "  (+ above, - below the maples) {inside} of {} inside on all four groups",
        judged.len()
    );
    for c in &compared {
        let m = c.measured.as_ref();
        println!(
            "{} ({}), predicted from its morphology alone ({}); measured: {} m/s, F {} ({})",
            c.seed,
            c.species,
            c.morphology,
            plain(m.and_then(|m| m.w_m_s)),
            plain(m.and_then(|m| m.descent_factor)),
            m.map_or("nothing observed", |m| &m.source)
        );
        println!(
            "  {:<22} {:<17} {:>6} {:>7} {:>6} {:>6} {:>6} {:>7}  equilibrium",
            "variant", "outcome", "w m/s", "error", "rev/s", "F", "beta", "|theta|"
        );
        for p in &c.predictions {
            let f = p.flight;
            let err = validation::relative_error(f.map(|d| d.w_m_s), m.and_then(|m| m.w_m_s));
            println!(
                "  {:<22} {:<17} {:>6} {:>7} {:>6} {:>6} {:>6} {:>7}  {}",
                p.variant,
                p.outcome,
                plain(f.map(|d| d.w_m_s)),
                err.map_or("-".into(), |e| format!("{:+.0}%", 100.0 * e)),
                plain(f.map(|d| d.omega_rad_s / std::f64::consts::TAU)),
                plain(f.map(|d| d.descent_factor)),
                plain(f.map(|d| d.beta_deg)),
                plain(f.map(|d| d.theta_abs_deg)),
                match &p.equilibrium {
                    None => "none".to_string(),
                    Some((_, st)) if f.is_some() => st.to_string(),
                    Some((e, st)) => format!(
                        "{st} at {:.2} m/s, F {:.2}, beta {:.1}",
                        e.w_m_s, e.descent_factor, e.beta_deg
                    ),
                }
            );
        }
    }
    println!("  (F = w / sqrt(2 W / (rho pi L^2)), L the overall length, nut end to wing tip)");
    for d in &datasets {
        println!(
            "data set {}: {}, predicted from its geometry with the calibration {} \
             (dataset-{}.csv)",
            d.name,
            d.title,
            d.calibration
                .params
                .iter()
                .map(|p| format!("{} = {:.4} ± {:.4}", p.0, p.1, p.2))
                .collect::<Vec<_>>()
                .join(", "),
            d.name
        );
        let columns: Vec<&str> = d.columns.iter().map(|c| c.as_ref()).collect();
        print!("{}", crate::cases::table(&columns, &d.cases));
        print!("{}", crate::cases::optima_line(columns[d.along], &d.optima));
    }
    match html {
        Some(h) => println!("output: {} ({})", dir.display(), h.display()),
        None => println!("output: {}", dir.display()),
    }
    Ok(())
}

#[distributed_slice(COMMANDS)]
static VALIDATE: CommandSpec = CommandSpec {
    name: "validate",
    place: 130,
    about: "Judge the physics variants against measured samaras (docs/MODEL.md §11.7; no --preset/--config/--set: it flies every variant and every library seed)",
    args: <ValidateArgs as clap::Args>::augment_args,
    run: |m| {
        let a: ValidateArgs = typed(m)?;
        crate::sweep::in_pool(a.jobs, || validate(&a))
    },
};
