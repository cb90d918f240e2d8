//! `samara disperse`: an ensemble of flights from one release point, their
//! landing points and dispersal kernels.

use crate::progress::Progress;
use crate::CaseArgs;
use samara::error::Error;
use samara::studies::disperse::{self, Disperse, Vary};
use samara::studies::engine::{Axis, Sweep, SweepOptions};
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
    /// Output folder (default: out/disperse-<case>, -particle added).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Ignore flights already in the folder and start over.
    #[arg(long)]
    pub fresh: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Do not draw the figures and report.html.
    #[arg(long)]
    pub no_plots: bool,
    /// Seed of flight 0 (flight i draws from seed + i); default wind.seed.
    #[arg(long)]
    pub seed: Option<u64>,
}

/// Runs `samara disperse`.
pub fn disperse(args: &DisperseArgs) -> anyhow::Result<()> {
    let (mut cfg, _) = args.case.resolve()?;
    if let Some(s) = args.seed {
        cfg.wind.seed = s;
    }
    let varies = args
        .varies
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<samara::Result<Vec<_>>>()?;
    let h = cfg.release_height().ok_or_else(|| {
        Error::invalid(
            "release.height",
            "unset",
            "samara disperse needs a release height (--set release.height=H)",
        )
    })?;
    if args.n == 0 {
        return Err(Error::Request("--n 0: an ensemble needs at least one flight".into()).into());
    }
    if args.jobs == Some(0) {
        return Err(Error::Request("--jobs 0: need at least one thread".into()).into());
    }
    if let Some(b) = args.beyond.filter(|b| !(b.is_finite() && *b >= 0.0)) {
        return Err(Error::Request(format!("--beyond {b}: must be a distance >= 0")).into());
    }
    // Room to land: even a tumbling seed falls at more than 1/3 c per time.
    cfg.integrator.t_end = cfg.integrator.t_end.max(3.0 * h);
    let mut ev = Disperse {
        varies,
        particle: None,
    };
    // Every drawn key must name a number the configuration has.
    ev.drawn(&cfg)?;
    let settling = disperse::settling_speed(&cfg).ok();
    if args.particle {
        ev.particle = Some(settling.ok_or_else(|| {
            Error::Request(
                "--particle: the case has no steady autorotation to take the settling speed from \
                 (samara steady finds none)"
                    .into(),
            )
        })?);
    }
    let particle = ev.particle;
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!(
            "disperse-{}{}",
            cfg.case_name(),
            if args.particle { "-particle" } else { "" }
        ))
    });
    let seed0 = cfg.wind.seed as i64;
    let axis = Axis {
        key: "wind.seed".into(),
        values: (0..args.n as i64)
            .map(|i| toml::Value::Integer(seed0 + i))
            .collect(),
    };
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let sweep = Sweep {
        name: "disperse".into(),
        base: cfg.clone(),
        axes: vec![axis],
        command: command.clone(),
    };
    let bar = Progress::new(
        1,
        "{pos}/{len} flights [{bar:30}] {per_sec}, {eta} left",
        args.quiet,
    );
    let opts = SweepOptions {
        jobs: args.jobs,
        fresh: args.fresh,
    };
    let o = sweep.run(&ev, &dir, &opts, &|n, t| bar.set(n as u64, t as u64))?;
    bar.finish();
    let mut s = disperse::summarize(&o.table, &cfg, settling, args.beyond)?;
    if let (None, Some(f)) = (particle, settling) {
        s.particles = disperse::particle_twin(&cfg, f, args.n);
    }
    disperse::write(&dir, &o.table, &s, &command)?;
    let html = if args.no_plots {
        None
    } else {
        Some(samara::present::report::plot_and_report(&dir)?.1)
    };
    println!(
        "samara disperse: {} {} of `{}` from {h} c ({} landed; computed {} now in {:.1} s)",
        s.flights,
        if args.particle {
            "point particles"
        } else {
            "flights"
        },
        cfg.case_name(),
        s.landed,
        o.computed,
        o.wall_s
    );
    println!(
        "  distance: mean {:.3}, median {:.3}, 90 % {:.3}, 99 % {:.3} [c]; {:.1} % did not autorotate",
        s.mean,
        s.median,
        s.p90,
        s.p99,
        100.0 * s.not_autorotating
    );
    if let Some(u) = &cfg.units {
        let m = u.chord_m;
        println!(
            "  in SI (c = {m} m): mean {:.2} m, median {:.2} m, 90 % {:.2} m, 99 % {:.2} m from {:.1} m",
            s.mean * m,
            s.median * m,
            s.p90 * m,
            s.p99 * m,
            h * m
        );
    }
    if let Some((d, f)) = s.beyond {
        println!("  beyond {d} c: {:.2} %", 100.0 * f);
    }
    println!(
        "  fitted: WALD mu {:.4} lambda {:.4} (log L {:.2}); lognormal m {:.4} s {:.4} ({:.2}); 2Dt p {:.4} u {:.4} ({:.2})",
        s.wald.a, s.wald.b, s.wald.log_likelihood, s.lognormal.a, s.lognormal.b,
        s.lognormal.log_likelihood, s.two_dt.a, s.two_dt.b, s.two_dt.log_likelihood
    );
    if let Some(p) = &s.particles {
        println!(
            "  as point particles at w_d = {:.4} (same gusts): mean {:.3}, median {:.3}, 90 % {:.3}, 99 % {:.3} [c]",
            settling.unwrap_or(f64::NAN),
            p.mean,
            p.median,
            p.p90,
            p.p99
        );
    }
    match &s.predicted_wald {
        Some(p) => println!(
            "  predicted WALD from w_d = {:.4} and the wind: mu {:.4} lambda {:.4} (log L {:.2})",
            s.settling_speed.unwrap_or(f64::NAN),
            p.a,
            p.b,
            p.log_likelihood
        ),
        None => println!("  no WALD prediction (needs turbulence and a steady descent speed)"),
    }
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
