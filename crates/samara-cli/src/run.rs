//! `samara run`: drop a seed and tell the user how it flies.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::progress::Progress;
use crate::CaseArgs;
use samara::flight::analysis::Outcome;
use samara::flight::output::{RunReport, RunWriter};
use samara::flight::sim::{self, Observer};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `samara run`.
#[derive(clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

struct WithProgress<'a> {
    writer: &'a mut RunWriter,
    bar: Progress,
}

impl Observer for WithProgress<'_> {
    fn sample(&mut self, f: &samara::flight::analysis::Flight) {
        self.writer.sample(f);
    }
    fn progress(&mut self, t: f64, t_end: f64) {
        self.bar
            .set((1000.0 * (t / t_end).clamp(0.0, 1.0)) as u64, 1000);
    }
}

/// Runs the case.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let (mut cfg, seed) = args.case.resolve()?;
    if args.output.no_plots {
        cfg.output.plots = false;
    }
    // As disperse does: a flight with a ground gets room to reach it.
    let raised = cfg.room_to_land()?;
    let dir = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("run-{}", cfg.case_name())));
    let mut writer = RunWriter::create(&dir, &cfg)?;
    let bar = Progress::new(
        1000,
        "{elapsed_precise} [{bar:40}] {percent}% of t_end, {eta} left",
        args.output.print.quiet,
    );
    let mut obs = WithProgress {
        writer: &mut writer,
        bar,
    };
    let result = sim::simulate(&seed, &cfg, &mut obs)?;
    obs.bar.finish();
    let (report, figures) = writer.finish_with(&cfg, &seed, &result, |staged, _| {
        Ok(if cfg.output.plots {
            let (figs, _) = samara::present::report::plot_and_report(staged)?;
            Some((figs, dir.join("report.html")))
        } else {
            None
        })
    })?;
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", table(&report));
        if let Some(t0) = raised {
            println!(
                "integrator.t_end raised from {} to 3 H = {} so that the seed has room to land",
                samara::table::fmt_sig(t0, 12),
                samara::table::fmt_sig(cfg.integrator.t_end, 12)
            );
        }
        match &figures {
            Some((figs, html)) => println!(
                "output: {} ({}, {})",
                dir.display(),
                crate::count(figs.len(), "figure"),
                html.display()
            ),
            None => println!("output: {}", dir.display()),
        }
    }
    if report.outcome == Outcome::Diverged {
        return Err(Diverged(format!(
            "the run diverged: {}; what it computed is in {} (exit status 3)",
            report.reason.as_deref().unwrap_or("non-finite state"),
            dir.display()
        ))
        .into());
    }
    Ok(())
}

/// A run that diverged: its folder is written (outcome `diverged`), and
/// the command exits with status 3 so that a script notices.
#[derive(Debug)]
pub struct Diverged(pub String);

impl std::fmt::Display for Diverged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Diverged {}

/// Picks one row of a comparison.
type Pick = fn(&samara::flight::output::Comparison) -> Option<&samara::flight::output::Compare>;

/// The printed summary.
pub fn table(r: &RunReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "samara run: `{}` (preset {})", r.case, r.preset);
    let outcome = match (r.outcome, r.regime) {
        (Outcome::Autorotating, Some(reg)) => format!("autorotating ({})", reg.as_str()),
        (o, _) => o.as_str().replace('_', " "),
    };
    let _ = writeln!(s, "outcome: {outcome}");
    if let Some(reason) = &r.reason {
        let _ = writeln!(s, "reason:  {reason}");
    }
    if let Some(e) = &r.early_stop {
        let _ = writeln!(s, "stopped early: {e}");
    }
    if let Some(l) = &r.landing {
        match (l.x, l.y, l.distance, l.time) {
            (Some(x), Some(y), Some(d), Some(t)) => {
                let _ = writeln!(
                    s,
                    "landing: {d:.3} c from the release point at (x, y) = ({x:.3}, {y:.3}), after t = {t:.3} (released {:.1} c up, mean descent {:.4}){}",
                    l.release_height,
                    l.mean_descent.unwrap_or(f64::NAN),
                    l.si.as_ref().map_or(String::new(), |v| format!(
                        "; {:.3} m after {:.3} s",
                        v["distance_m"].as_f64().unwrap_or(f64::NAN),
                        v["time_s"].as_f64().unwrap_or(f64::NAN)
                    ))
                );
            }
            _ => {
                let _ = writeln!(
                    s,
                    "landing: none: the seed had not reached the ground {:.1} c below by t = {:.2} (raise integrator.t_end)",
                    l.release_height, r.t_final
                );
            }
        }
    }
    let _ = writeln!(
        s,
        "flight:  t = {:.2}, {:.2} revolutions, {} steps of {} ({} right-hand sides), {:.1} ms wall with output",
        r.t_final,
        samara::table::zero_at(r.revolutions, 2),
        r.timing.steps,
        r.timing.method,
        r.timing.rhs_evals,
        r.timing.wall_s * 1e3
    );
    // MODEL §15.7: a slow spinner (a seed in water) may reach t_end after
    // a few revolutions; say how long a verdict over enough of them is.
    let periods = samara::flight::sim::FROM_REST_PERIODS;
    if let (Outcome::Autorotating, Some(st)) = (r.outcome, &r.steady) {
        if r.revolutions < 0.5 * periods && st.omega.abs() > 0.0 {
            let t = periods * std::f64::consts::TAU / st.omega.abs();
            let _ = writeln!(
                s,
                "note:    only {:.2} revolutions by t = {:.2}: the verdict rests on few of them; \
                 integrator.t_end = {} flies {periods} spin periods",
                r.revolutions,
                r.t_final,
                samara::table::fmt_sig(t, 3)
            );
        }
    }
    let _ = writeln!(s);
    match &r.steady {
        Some(st) => {
            let refs = &r.comparisons;
            let _ = write!(s, "  {:<22} {:>10}", "steady (last rev.)", "samara");
            for c in refs {
                let head = if c.source.starts_with("thesis") {
                    "thesis 3.1"
                } else {
                    "MODEL §8"
                };
                let _ = write!(s, " {head:>11} {:>9}", "diff");
            }
            let _ = writeln!(s);
            let rows: [(&str, f64, Pick); 6] = [
                ("w_d [sqrt(gc)]", st.w_d, |c| Some(&c.w_d)),
                ("Omega [sqrt(g/c)]", st.omega, |c| Some(&c.omega)),
                ("lambda", st.lambda, |c| Some(&c.lambda)),
                ("beta [deg]", st.beta_deg, |c| Some(&c.beta_deg)),
                ("theta [deg]", st.theta_deg, |c| Some(&c.theta_deg)),
                ("R_g [c]", st.r_gyration.unwrap_or(f64::NAN), |c| {
                    c.r_gyration.as_ref()
                }),
            ];
            for (name, v, pick) in rows {
                let mut line = format!("  {name:<22} {:>10}", fmt(v));
                for c in refs {
                    match pick(c) {
                        Some(x) => {
                            let _ =
                                write!(line, " {:>11} {:>+9.4}", fmt(x.reference), x.difference);
                        }
                        None => {
                            let _ = write!(line, " {:>11} {:>9}", "", "");
                        }
                    }
                }
                // A source without this quantity leaves no trailing blanks.
                let _ = writeln!(s, "{}", line.trim_end());
            }
            if let Some(a) = &r.amplitude {
                let _ = writeln!(
                    s,
                    "  peak-to-peak over the last {:.0} revolutions: w_d {:.4}, Omega {:.4}, beta {:.3} deg, theta {:.3} deg",
                    r.window.map_or(0.0, |w| w.revolutions.round()),
                    a.w_d,
                    a.omega,
                    a.beta_deg,
                    a.theta_deg
                );
            }
            if let Some(si) = r.si.as_ref().and_then(|x| x.steady.as_ref()) {
                let _ = writeln!(
                    s,
                    "  SI: descent {:.3} m/s, spin {:.1} rad/s ({:.2} rev/s)",
                    si.w_d_m_s, si.omega_rad_s, si.omega_rev_s
                );
            }
            if let Some(g) = &r.groups {
                let _ = writeln!(s, "  {}", length_free_line(g));
            }
        }
        None => {
            let _ = writeln!(
                s,
                "  no steady values: a seed that does not autorotate has no physical steady state in this model"
            );
            if let Some(w) = &r.window {
                let _ = writeln!(
                    s,
                    "  judged window t = {:.2}..{:.2}: max |beta| = {:.1} deg, {:.2} revolutions",
                    w.t_start,
                    w.t_end,
                    w.max_abs_beta_deg,
                    samara::table::zero_at(w.revolutions, 2)
                );
            }
        }
    }
    s
}

/// The steady state on the groups that need no reference length.
pub fn length_free_line(g: &samara::flight::output::LengthFree) -> String {
    format!(
        "length-free: lambda {:.3}, beta {:.2} deg, |theta| {:.2} deg, descent factor F {:.3} \
         (L = {:.3} c, nut end to tip), w_d Omega {:.3} g",
        g.lambda, g.beta_deg, g.theta_abs_deg, g.descent_factor, g.length, g.w_d_omega
    )
}

fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        "-".into()
    }
}

#[distributed_slice(COMMANDS)]
static RUN: CommandSpec = CommandSpec {
    name: "run",
    place: 10,
    about: "Simulate the descent of a seed (default: the thesis case) and write an output folder",
    args: <RunArgs as clap::Args>::augment_args,
    run: |m| run(&typed(m)?),
};
