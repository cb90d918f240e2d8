//! `samara steady` and `samara continue`.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::CaseArgs;
use samara::folder::{FolderKind, Staged};
use samara::stability::continuation::{self, Options, Param, SeedProblem};
use samara::stability::steady::{self, SteadyReport};
use samara::table::zero_at;
use samara::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `samara steady`.
#[derive(clap::Args)]
pub struct SteadyArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Length of the simulation that provides the initial guess [sqrt(c/g)].
    #[arg(long, value_name = "T", default_value_t = 30.0)]
    pub guess_time: f64,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Options of `samara continue`.
#[derive(clap::Args)]
pub struct ContinueArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// The parameter and its range, e.g. geometry.rod.mass_fraction=0:0.5.
    #[arg(long, value_name = "KEY=START:STOP", conflicts_with = "homotopy")]
    pub param: Option<String>,
    /// A built-in homotopy: thesis-inertia (published → exact inertia).
    #[arg(long, value_name = "NAME")]
    pub homotopy: Option<String>,
    /// Most branch points.
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub max_points: usize,
    /// Largest step along the branch (the parameter range counts 1).
    #[arg(long, value_name = "H", default_value_t = 0.05)]
    pub max_step: f64,
    /// Also continue the periodic orbits born at every Hopf point (orbits.csv).
    #[arg(long)]
    pub orbits: bool,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

/// Runs `samara steady`.
pub fn steady(args: &SteadyArgs) -> anyhow::Result<()> {
    let (cfg, seed) = args.case.resolve()?;
    if !(args.guess_time.is_finite() && args.guess_time > 0.0) {
        return Err(
            Error::Request(format!("--guess-time {}: must be > 0", args.guess_time)).into(),
        );
    }
    let clock = std::time::Instant::now();
    let spin = crate::progress::Spinner::new("solving", args.print.quiet);
    let solved = steady::solve_case(&seed, &cfg, args.guess_time);
    match solved {
        Ok(eq) => {
            let r = SteadyReport::new(&seed, &eq);
            // Whether a drop from rest gets there: the equilibrium of a case
            // a seed never reaches is a state, not its flight.
            // Over enough spin periods of the equilibrium (MODEL §15.7).
            let (rest_cfg, _) = samara::flight::sim::from_rest_config(&cfg, r.steady.omega);
            let rest = samara::flight::sim::simulate(
                &seed,
                &rest_cfg,
                &mut samara::flight::sim::NoObserver,
            )?;
            // Cleared before anything is printed.
            spin.finish();
            let from_rest = rest.summary.outcome.as_str();
            let st = &r.steady;
            let groups = r.groups;
            // MODEL §15.4: the strips' chord Reynolds numbers at the
            // equilibrium, where the units give them.
            let reynolds = cfg
                .units
                .as_ref()
                .and_then(|u| steady::reynolds(&seed, &eq, u));
            let si = samara::flight::output::scales_of(&cfg)?.map(|sc| {
                let mut v = serde_json::json!({
                    "w_d_m_s": st.w_d * sc.velocity_m_s,
                    "omega_rad_s": st.omega * sc.rate_rad_s,
                    "omega_rev_s": st.omega * sc.rate_rad_s / std::f64::consts::TAU,
                });
                if let Some(re) = &reynolds {
                    v["reynolds"] = serde_json::json!(re);
                }
                v
            });
            if args.print.json {
                let mut v = serde_json::to_value(&r)?;
                v["found"] = serde_json::json!(true);
                v["from_rest"] = serde_json::json!(from_rest);
                if let Some(si) = &si {
                    v["si"] = si.clone();
                }
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                let mut text = table(cfg.case_name(), &r, clock.elapsed().as_secs_f64());
                let mut extra = String::new();
                if let Some(si) = &si {
                    let _ = writeln!(
                        extra,
                        "  SI: descent {:.3} m/s, spin {:.1} rad/s ({:.2} rev/s)",
                        si["w_d_m_s"].as_f64().unwrap_or(f64::NAN),
                        si["omega_rad_s"].as_f64().unwrap_or(f64::NAN),
                        si["omega_rev_s"].as_f64().unwrap_or(f64::NAN)
                    );
                }
                if let Some(re) = &reynolds {
                    let _ = writeln!(
                        extra,
                        "  Reynolds number |W| c/nu of the strips: {} to {} over 90 % of the \
                         wing's area, mean {} (nu = {:.2e} m^2/s)",
                        fmt_re(re.p5),
                        fmt_re(re.p95),
                        fmt_re(re.mean),
                        re.viscosity_m2_s
                    );
                }
                let _ = writeln!(extra, "  {}", crate::run::length_free_line(&groups));
                if from_rest != "autorotating" {
                    let _ = writeln!(
                        extra,
                        "  from rest: {from_rest}: a seed dropped from rest does not settle on \
                         this equilibrium"
                    );
                }
                // After the state, before the stability.
                let at = text.find("stability:").unwrap_or(text.len());
                text.insert_str(at, &extra);
                print!("{text}");
            }
        }
        Err(e) => {
            spin.finish();
            if args.print.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(
                        &serde_json::json!({"found": false, "reason": e.to_string()})
                    )?
                );
            } else {
                println!("samara steady: `{}`\n{e}", cfg.case_name());
            }
        }
    }
    Ok(())
}

fn table(case: &str, r: &SteadyReport, wall: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "samara steady: `{case}`");
    let _ = writeln!(
        s,
        "equilibrium: |residual| = {:.2e} after {} Newton iterations ({:.1} ms with the guess simulation)",
        r.residual,
        r.iterations,
        wall * 1e3
    );
    let _ = writeln!(
        s,
        "  w_d = {:.5}   Omega = {:.5}   lambda = {:.4}   beta = {:.3} deg   theta = {:.3} deg   R_g = {:.4}",
        r.steady.w_d, r.steady.omega, r.steady.lambda, r.steady.beta_deg, r.steady.theta_deg, r.steady.r_gyration
    );
    let _ = writeln!(
        s,
        "  u_B = ({:.5}, {:.5}, {:.5})",
        zero_at(r.steady.u_body[0], 5),
        zero_at(r.steady.u_body[1], 5),
        zero_at(r.steady.u_body[2], 5)
    );
    if !r.upright {
        let _ = writeln!(
            s,
            "  NOT UPRIGHT: {} — the mirrored state the flat-plate polar allows, not the \
             autorotation a seed falls in; no upright equilibrium was found from rest or from \
             the default guess",
            if r.steady.omega <= 0.0 {
                "it spins the wrong way (Omega < 0)"
            } else {
                "it flies upside down (|theta| > 90 deg)"
            }
        );
    }
    let _ = writeln!(
        s,
        "stability: {} ({} eigenvalue(s) with positive real part; trivial |g| mode removed, check {:.1e})",
        if r.stable { "stable" } else { "UNSTABLE" },
        r.eigenvalues.iter().filter(|e| e[0] > 0.0).count(),
        r.trivial_mode_check
    );
    let _ = writeln!(
        s,
        "  {:>12} {:>12} {:>10} {:>10}",
        "growth", "frequency", "damping", "period"
    );
    for m in &r.modes {
        let _ = writeln!(
            s,
            "  {:>12.5} {:>12.5} {:>10.4} {:>10}",
            m.re,
            m.im,
            m.damping_ratio,
            m.period.map_or("-".into(), |p| format!("{p:.3}"))
        );
    }
    let _ = write!(s, "  least-damped mode shape:");
    for c in &r.least_damped_shape {
        let _ = write!(s, " {} {:.2}∠{:.0}°", c.name, c.magnitude, c.phase_deg);
    }
    let _ = writeln!(s);
    s
}

/// Runs `samara continue`.
pub fn continue_(args: &ContinueArgs) -> anyhow::Result<()> {
    let (cfg, _) = args.case.resolve()?;
    let (param, start, stop, start_cfg) = match (&args.param, &args.homotopy) {
        (Some(spec), None) => {
            let bad = |why: &str| {
                Error::Request(format!("--param {spec}: {why} (expected KEY=START:STOP)"))
            };
            let (key, range) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
            let (a, b) = range.split_once(':').ok_or_else(|| bad("no `:`"))?;
            let start: f64 = a.trim().parse().map_err(|_| bad("START is not a number"))?;
            let stop: f64 = b.trim().parse().map_err(|_| bad("STOP is not a number"))?;
            if !start.is_finite() || !stop.is_finite() || start == stop {
                return Err(bad("START and STOP must be finite and different").into());
            }
            let key = key.trim().to_string();
            cfg.check_continuous(&key).map_err(|e| match e {
                Error::Request(m) => Error::Request(format!("--param {m}")),
                other => other,
            })?;
            let start_cfg = cfg.with_number(&key, start).map_err(|e| match e {
                Error::Config(m) => Error::Request(format!("--param {spec}: {m}")),
                other => other,
            })?;
            (
                Param::Key {
                    base: Box::new(cfg.clone()),
                    key,
                },
                start,
                stop,
                start_cfg,
            )
        }
        (None, Some(h)) if h == "thesis-inertia" => {
            (continuation::inertia_homotopy(&cfg)?, 0.0, 1.0, cfg.clone())
        }
        (None, Some(h)) => {
            return Err(Error::Request(format!(
                "--homotopy {h}: unknown homotopy (known: thesis-inertia)"
            ))
            .into())
        }
        _ => {
            return Err(Error::Request(
                "samara continue needs --param KEY=START:STOP or --homotopy thesis-inertia".into(),
            )
            .into())
        }
    };
    let clock = std::time::Instant::now();
    let orbit_param = param.clone();
    let prob = SeedProblem::new(param);
    let name = prob.param.name();
    let dir = args.output.out.clone().unwrap_or_else(|| {
        let short = if args.homotopy.is_some() {
            "thesis-inertia".to_string()
        } else {
            name.replace('.', "-")
        };
        PathBuf::from("out").join(format!("continue-{short}"))
    });
    // Locked and checked before the work, swapped in whole after it.
    let staged = Staged::folder(&dir, FolderKind::Branch)?;
    let mut opts = Options::new(start, stop);
    opts.max_points = args.max_points;
    opts.h_max = args.max_step;
    let branch = continuation::continue_range(&prob, &start_cfg, start, stop, &opts)?;
    let wall = clock.elapsed().as_secs_f64();
    let cmd = std::env::args().collect::<Vec<_>>().join(" ");
    let mut v = continuation::write_outputs(
        staged.dir(),
        &dir,
        &prob,
        &branch,
        (start, stop),
        wall,
        &cmd,
    )?;
    if args.orbits {
        let (rows, summary) = crate::orbit::orbits_of_branch(
            orbit_param,
            &branch,
            (start, stop),
            args.output.print.quiet,
        )?;
        samara::table::Table {
            header: samara::stability::orbit::ORBIT_COLUMNS
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows,
        }
        .write(&staged.dir().join("orbits.csv"))?;
        v["orbits"] = serde_json::json!(summary);
        samara::folder::write_file(
            &staged.dir().join("continuation.json"),
            serde_json::to_string_pretty(&v)? + "\n",
        )?;
    }
    let figures = if args.output.no_plots {
        None
    } else {
        Some(samara::present::report::plot_and_report(staged.dir())?)
    };
    staged.commit()?;
    if args.output.print.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "samara continue: {name} from {start} to {stop} ({} in {:.0} ms)",
        samara::table::counted(branch.points.len(), "point"),
        wall * 1e3
    );
    println!("  end: {}", branch.end_reason);
    let specials = v["bifurcations"].as_array().cloned().unwrap_or_default();
    if specials.is_empty() {
        println!("  no bifurcation on the branch");
    }
    for s in specials {
        let st = &s["steady"];
        println!(
            "  {:<12} {name} = {:.6}: w_d = {:.4}, Omega = {:.4}, beta = {:.2} deg, theta = {:.2} deg",
            s["type"].as_str().unwrap_or(""),
            s["p"].as_f64().unwrap_or(f64::NAN),
            st["w_d"].as_f64().unwrap_or(f64::NAN),
            st["omega"].as_f64().unwrap_or(f64::NAN),
            st["beta_deg"].as_f64().unwrap_or(f64::NAN),
            st["theta_deg"].as_f64().unwrap_or(f64::NAN)
        );
    }
    for seg in v["stability_segments"]
        .as_array()
        .cloned()
        .unwrap_or_default()
    {
        println!(
            "  {} from {name} = {:.6} to {:.6}",
            if seg["stable"].as_bool() == Some(true) {
                "stable  "
            } else {
                "unstable"
            },
            seg["from"].as_f64().unwrap_or(f64::NAN),
            seg["to"].as_f64().unwrap_or(f64::NAN)
        );
    }
    for o in v["orbits"].as_array().cloned().unwrap_or_default() {
        match o["error"].as_str() {
            Some(e) => println!(
                "  orbits from the Hopf point at {name} = {:.6}: {e}",
                o["hopf"].as_f64().unwrap_or(f64::NAN)
            ),
            None => println!(
                "  orbits from the Hopf point at {name} = {:.6}: {}, {} orbits ({} stable{}); {}",
                o["hopf"].as_f64().unwrap_or(f64::NAN),
                o["criticality"].as_str().unwrap_or(""),
                o["points"],
                o["stable_orbits"],
                match (o["stable_from"].as_f64(), o["stable_to"].as_f64()) {
                    (Some(a), Some(b)) => format!(", {name} {a:.5}..{b:.5}"),
                    _ => String::new(),
                },
                o["end"].as_str().unwrap_or("")
            ),
        }
    }
    match figures {
        Some(_) => println!(
            "output: {} ({})",
            dir.display(),
            dir.join("report.html").display()
        ),
        None => println!("output: {}", dir.display()),
    }
    Ok(())
}

/// A Reynolds number to three significant figures, without a trailing
/// `.0` at and above 100.
fn fmt_re(re: f64) -> String {
    let s = samara::table::fmt_sig(re, 3);
    match s.strip_suffix(".0") {
        Some(t) if re >= 100.0 => t.to_string(),
        _ => s,
    }
}

#[distributed_slice(COMMANDS)]
static STEADY: CommandSpec = CommandSpec {
    name: "steady",
    place: 40,
    about: "Solve the steady autorotation directly and report its stability eigenvalues",
    args: <SteadyArgs as clap::Args>::augment_args,
    run: |m| steady(&typed(m)?),
};

#[distributed_slice(COMMANDS)]
static CONTINUE: CommandSpec = CommandSpec {
    name: "continue",
    place: 50,
    about: "Follow the steady autorotation along a parameter, with fold and Hopf detection",
    args: <ContinueArgs as clap::Args>::augment_args,
    run: |m| continue_(&typed(m)?),
};
