//! `samara disperse`: an ensemble of flights from one release point, their
//! landing points and dispersal kernels.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::progress::Progress;
use crate::CaseArgs;
use samara::error::Error;
use samara::studies::disperse::{self, Ensemble};
use samara::studies::engine::{Shard, SweepOptions};
use std::path::PathBuf;

/// Options of `samara disperse`.
#[derive(clap::Args)]
pub struct DisperseArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Number of flights.
    #[arg(long, default_value_t = 1000)]
    pub n: usize,
    /// Draw a key per flight: KEY=normal(mean,sd), KEY=uniform(a,b) or
    /// KEY=lognormal(mu,sigma) (repeatable).
    #[arg(long = "vary", value_name = "KEY=DIST(A,B)")]
    pub varies: Vec<String>,
    /// Replace the seed by a point settling at its steady descent speed.
    #[arg(long)]
    pub particle: bool,
    /// Also report the fraction of flights landing beyond this distance [c].
    #[arg(long, value_name = "DISTANCE")]
    pub beyond: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Ignore flights already in the folder and start over.
    #[arg(long)]
    pub fresh: bool,
    /// Seed of flight 0 (flight i draws from seed + i); default wind.seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// `fast` (default): RK4 at dt = 0.25 (at least 7 steps a revolution
    /// of the steady spin; after 16 revolutions up to 0.3, at least 6) on
    /// 8 strips of the Gauss rule, wherever the case keeps the default
    /// integrator and strips (a measured seed keeps its strips), measured
    /// to land within 0.049 % (median) of
    /// `reference`, the case's own integrator and strips (by default AB4
    /// at dt = 0.01 on 100 midpoint strips), at about a twentieth of the
    /// cost (README, "Accuracy and large ensembles").
    #[arg(long, default_value = "fast", value_name = "fast|reference")]
    pub accuracy: String,
    /// Fly only the K-th of N slices of the flights (0 <= K < N) into the
    /// folder; `samara merge` joins the N folders (a Slurm job array).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

/// Runs `samara disperse`.
pub fn disperse(args: &DisperseArgs) -> anyhow::Result<()> {
    let (cfg, _) = args.case.resolve()?;
    if args.jobs == Some(0) {
        return Err(Error::Request("--jobs 0: need at least one thread".into()).into());
    }
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let request = Ensemble {
        n: args.n,
        varies: args.varies.clone(),
        particle: args.particle,
        seed: args.seed,
        beyond: args.beyond,
        accuracy: disperse::Accuracy::parse(&args.accuracy)?,
    };
    let plan = request.plan(&cfg, &command)?;
    // Only for a request that will run: a bad one gets its error alone.
    crate::sweep::warn_above_cores(args.jobs);
    let cfg = &plan.cfg;
    let dir = args.output.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!(
            "disperse-{}{}{}",
            cfg.case_name(),
            if args.particle { "-particle" } else { "" },
            crate::sweep::shard_suffix(shard)
        ))
    });
    let bar = Progress::new(
        1,
        "{pos}/{len} flights [{bar:30}] {rate}, {eta} left",
        args.output.print.quiet,
    );
    let opts = SweepOptions {
        jobs: args.jobs,
        fresh: args.fresh,
        shard,
        request: Some(request.to_request()),
        ..Default::default()
    };
    let o = plan
        .sweep
        .run_to_file(&plan.evaluator, &dir, &opts, &|n, t| {
            bar.set(n as u64, t as u64)
        })?;
    bar.finish();
    if let (Some(sh), true) = (shard, args.output.print.json) {
        let v = serde_json::json!({
            "shard": format!("{}/{}", sh.index, sh.count),
            "flights": o.rows,
            "computed": o.computed,
            "results": o.results,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    if let Some(sh) = shard {
        println!(
            "samara disperse: shard {}/{} of {} flights: {} flights in {} (computed {} now in {:.1} s); \
             when every shard is done: samara merge --out DIR <the shard folders>",
            sh.index,
            sh.count,
            args.n,
            o.rows,
            dir.display(),
            o.computed,
            o.wall_s
        );
        return Ok(());
    }
    let landings = disperse::Landings::read(&o.results)?;
    let s = plan.summarize(&landings)?;
    disperse::write(&dir, &o.results, &landings, &s, &command)?;
    plan.write_paths(&dir)?;
    let html = if args.output.no_plots {
        None
    } else {
        Some(samara::present::report::plot_and_report(&dir)?.1)
    };
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    print!("{}", summary_text(&plan, &s, Some((o.computed, o.wall_s))));
    match html {
        Some(h) => println!(
            "output: {} (landings.csv, kernel.csv, dispersal.json, {})",
            dir.display(),
            h.display()
        ),
        None => println!(
            "output: {} (landings.csv, kernel.csv, dispersal.json)",
            dir.display()
        ),
    }
    Ok(())
}

/// A kernel parameter with five significant digits: in decimals from
/// 0.001 to 100 000, in powers of ten beyond (a 2Dt fit at the edge of
/// its search has `u` near 1e12, whose decimals mean nothing).
fn sig(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e5).contains(&x.abs()) {
        format!("{x:.4e}")
    } else {
        format!("{x:.4}")
    }
}

/// The printed summary of an ensemble.
pub fn summary_text(
    plan: &disperse::Plan,
    s: &disperse::DispersalSummary,
    timing: Option<(usize, f64)>,
) -> String {
    use std::fmt::Write as _;
    let cfg = &plan.cfg;
    let h = plan.height;
    let settling = plan.settling;
    let particle = plan.request.particle;
    let mut out = String::new();
    // Writing into a String cannot fail.
    macro_rules! say {
        ($($t:tt)*) => {{
            let _ = writeln!(out, $($t)*);
        }};
    }
    let from = match plan
        .evaluator
        .varies
        .iter()
        .find(|v| v.key == "release.height")
    {
        Some(v) => format!("from heights drawn from {}", v.spec()),
        None => format!("from {h} c"),
    };
    say!(
        "samara disperse: {} {} of `{}` {from} ({} landed; {})",
        s.flights,
        match (particle, s.flights == 1) {
            (true, true) => "point particle",
            (true, false) => "point particles",
            (false, true) => "flight",
            (false, false) => "flights",
        },
        cfg.case_name(),
        s.landed,
        match timing {
            Some((n, t)) => format!("computed {n} now in {t:.1} s"),
            None => "merged from shards".to_string(),
        }
    );
    // A point particle has no spin to lose.
    let tumbled = if particle {
        String::new()
    } else {
        format!("; {:.1} % did not autorotate", 100.0 * s.not_autorotating)
    };
    say!(
        "  distance: mean {:.3}, median {:.3}, 90 % {:.3}, 99 % {:.3} [c]{tumbled}",
        s.mean,
        s.median,
        s.p90,
        s.p99,
    );
    if let Some(u) = &cfg.units {
        let m = u.chord_m;
        say!(
            "  in SI (c = {m} m): mean {:.2} m, median {:.2} m, 90 % {:.2} m, 99 % {:.2} m from {:.1} m",
            s.mean * m,
            s.median * m,
            s.p90 * m,
            s.p99 * m,
            h * m
        );
    }
    if plan.request.particle {
        // A point particle has no strips, and its step is the case's.
    } else if plan.accuracy_sets.is_empty() {
        say!(
            "  accuracy: {} (the case's own integrator.dt = {} and {} strips)",
            s.accuracy,
            samara::table::fmt_f64(cfg.integrator.dt),
            cfg.aero.strips
        );
    } else {
        let [med, p99, other, stats] = disperse::FAST_BUDGET;
        say!(
            "  accuracy: fast ({}): measured against --accuracy reference, landings within {:.3} % \
             (median) and {:.2} % (99th percentile), {:.2} % of flights with another outcome, \
             kernel statistics within {:.3} %",
            plan.accuracy_sets.join(", ").replace('"', ""),
            100.0 * med,
            100.0 * p99,
            100.0 * other,
            100.0 * stats
        );
        if plan.settling.is_none() {
            let [med, p99] = disperse::FAST_TUMBLING;
            say!(
                "  that budget is of a seed that autorotates; this case has no steady autorotation, \
                 and where seeds tumble the landing of each flight depends on the step (measured on \
                 thesis-geometry: {:.3} % median, {:.1} % 99th percentile): use --accuracy reference \
                 for flight-by-flight landings",
                100.0 * med,
                100.0 * p99
            );
        }
    }
    if let Some(t0) = s.t_end_raised_from {
        say!(
            "  integrator.t_end raised from {} to 3 H = {} so that every seed has room to land",
            samara::table::fmt_sig(t0, 12),
            samara::table::fmt_sig(s.t_end, 12)
        );
    }
    if let Some((d, f)) = s.beyond {
        say!(
            "  beyond {} c: {:.2} %",
            samara::error::readable_numbers_in(&d.to_string()),
            100.0 * f
        );
    }
    match (&s.wald, &s.lognormal, &s.two_dt) {
        (Some(w), Some(l), Some(d)) => say!(
            "  fitted: WALD mu {} lambda {} (log L {:.2}); lognormal m {} s {} ({:.2}); 2Dt p {} u {} ({:.2}{})",
            sig(w.a), sig(w.b), w.log_likelihood, sig(l.a), sig(l.b), l.log_likelihood, sig(d.a), sig(d.b), d.log_likelihood,
            if d.at_search_bound {
                "; at the edge of its search: no 2Dt kernel is this narrow"
            } else {
                ""
            }
        ),
        _ => say!(
            "  {}",
            s.no_fit.as_deref().unwrap_or("no kernel fitted")
        ),
    }
    if let Some(p) = &s.particles {
        let sample = if p.flights < s.flights {
            format!("; the first {} of the {} flights", p.flights, s.flights)
        } else {
            String::new()
        };
        say!(
            "  as point particles at w_d = {:.4} (same gusts{sample}): mean {:.3}, median {:.3}, 90 % {:.3}, 99 % {:.3} [c]",
            settling.unwrap_or(f64::NAN),
            p.mean,
            p.median,
            p.p90,
            p.p99
        );
    }
    if let Some(a) = &s.air {
        say!("  wind: {}", a.wind);
        say!("  turbulence: {}", a.turbulence);
    }
    match &s.predicted_wald {
        Some(p) => say!(
            "  predicted WALD from w_d = {:.4} and the wind: mu {} lambda {} (log L {:.2})",
            s.settling_speed.unwrap_or(f64::NAN),
            sig(p.a),
            sig(p.b),
            p.log_likelihood
        ),
        None => say!("  no WALD prediction (needs turbulence and a steady descent speed)"),
    }
    if let (Some(a), Some(_)) = (&s.air, &s.predicted_wald) {
        say!("  ({})", a.wald_note);
    }
    out
}

#[distributed_slice(COMMANDS)]
static DISPERSE: CommandSpec = CommandSpec {
    name: "disperse",
    place: 90,
    about: "Fly an ensemble from a release height through wind and report where the seeds land",
    args: <DisperseArgs as clap::Args>::augment_args,
    run: |m| disperse(&typed(m)?),
};

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn kernel_parameters_print_with_the_digits_they_have() {
        assert_eq!(sig(1_636_471_160_317.75), "1.6365e12");
        assert_eq!(sig(1_000_000.5), "1.0000e6");
        assert_eq!(sig(24_620.773_6), "24620.7736");
        assert_eq!(sig(0.2031), "0.2031");
        assert_eq!(sig(0.0), "0.0000");
        assert_eq!(sig(-2.5e-5), "-2.5000e-5");
    }
}
