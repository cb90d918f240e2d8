//! `samara orbit`, `samara frontier`, `samara regime`, and the orbit part
//! of `samara continue --orbits`.

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use crate::progress::Progress;
use crate::CaseArgs;
use samara::stability::continuation::{Branch, PointKind};
use samara::stability::orbit::{self, OrbitOptions, SeedOrbit};
use samara::Error;
use std::path::{Path, PathBuf};

/// Options of `samara orbit`.
#[derive(clap::Args)]
pub struct OrbitArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Runs `samara orbit`: the periodic orbit the simulated flight settles on.
pub fn orbit(args: &OrbitArgs) -> anyhow::Result<()> {
    let (cfg, seed) = args.case.resolve()?;
    let spin = crate::progress::Spinner::new("flying and shooting", args.print.quiet);
    let sim = samara::flight::sim::simulate(&seed, &cfg, &mut samara::flight::sim::NoObserver)?;
    let sys = SeedOrbit::single(&seed);
    let clock = std::time::Instant::now();
    let found = if sim.summary.outcome == samara::flight::analysis::Outcome::Autorotating {
        orbit::seed_orbit_from_simulation(&sys, 0.0, &sim.final_state)
    } else {
        Err(Error::Numerical(format!(
            "the simulated flight does not autorotate ({})",
            sim.summary.reason.clone().unwrap_or_default()
        )))
    };
    let stats = found.map(|o| orbit::seed_orbit_stats(&sys, &o).map(|st| (o, st)));
    spin.finish();
    match stats {
        Ok(res) => {
            let (o, st) = res?;
            // Issue 24 item 8: a "periodic orbit" that does not move is the
            // steady equilibrium, which shooting also finds.
            let still = st.beta_amplitude_deg < 1e-3
                && st.theta_amplitude_deg < 1e-3
                && st.w_d_amplitude < 1e-5 * st.w_d_mean.abs()
                && st.omega_amplitude < 1e-5 * st.omega_mean.abs();
            if still {
                let reason = format!(
                    "no periodic orbit: the flight settles on the steady equilibrium (w_d {:.4}, \
                     Omega {:.4}, beta {:.2} deg, theta {:.2} deg; peak-to-peak below 1e-3 deg); \
                     its stability is what `samara steady` reports",
                    st.w_d_mean, st.omega_mean, st.beta_mean_deg, st.theta_mean_deg
                );
                if args.print.json {
                    let v = serde_json::json!({"found": false, "reason": reason, "steady": st});
                    println!("{}", serde_json::to_string_pretty(&v)?);
                } else {
                    println!("samara orbit: `{}`\n{reason}", cfg.case_name());
                }
                return Ok(());
            }
            let v = serde_json::json!({
                "found": true,
                "period": o.period,
                "residual": o.residual,
                "iterations": o.iterations,
                "stable": o.stable(),
                "verdict": o.verdict(),
                "multiplier_accuracy": o.multiplier_tol,
                "max_multiplier": o.max_multiplier(),
                "trivial_multiplier": o.trivial.re,
                "multipliers": o.multipliers.iter().map(|m| [m.re, m.im]).collect::<Vec<_>>(),
                "stats": st,
            });
            // The orbit's means in SI, with [units] (a measured seed always).
            let si = cfg.units.as_ref().map(|u| {
                let (v, w) = (u.velocity_m_s(), u.rate_rad_s());
                serde_json::json!({
                    "w_d_m_s": st.w_d_mean * v,
                    "omega_rad_s": st.omega_mean * w,
                    "period_s": o.period / w,
                })
            });
            let mut v = v;
            if let Some(si) = &si {
                v["si"] = si.clone();
            }
            if args.print.json {
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!("samara orbit: `{}`", cfg.case_name());
                println!(
                    "periodic orbit: period {:.5}, shooting residual {:.1e} after {} iterations ({:.0} ms)",
                    o.period,
                    o.residual,
                    o.iterations,
                    clock.elapsed().as_secs_f64() * 1e3
                );
                println!(
                    "  {}: largest non-trivial Floquet multiplier {:.4} (trivial {:.4}; multipliers good to about {:.0e})",
                    o.verdict(),
                    o.max_multiplier(),
                    o.trivial.re,
                    o.multiplier_tol
                );
                println!(
                    "  mean / peak-to-peak: w_d {:.4} / {:.4}, Omega {:.4} / {:.4}, beta {:.2} / {:.2} deg, theta {:.2} / {:.2} deg",
                    st.w_d_mean,
                    st.w_d_amplitude,
                    st.omega_mean,
                    st.omega_amplitude,
                    st.beta_mean_deg,
                    st.beta_amplitude_deg,
                    st.theta_mean_deg,
                    st.theta_amplitude_deg
                );
                if let Some(si) = &si {
                    println!(
                        "  SI: mean descent {:.3} m/s, mean spin {:.1} rad/s, period {:.4} s",
                        si["w_d_m_s"].as_f64().unwrap_or(f64::NAN),
                        si["omega_rad_s"].as_f64().unwrap_or(f64::NAN),
                        si["period_s"].as_f64().unwrap_or(f64::NAN)
                    );
                }
            }
        }
        Err(e) => {
            if args.print.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(
                        &serde_json::json!({"found": false, "reason": e.to_string()})
                    )?
                );
            } else {
                println!(
                    "samara orbit: `{}`\nno periodic orbit found: {e}",
                    cfg.case_name()
                );
            }
        }
    }
    Ok(())
}

/// The orbit branches born at the Hopf points of `branch`; rows for
/// `orbits.csv` and a JSON summary.
pub fn orbits_of_branch(
    param: samara::stability::continuation::Param,
    branch: &Branch,
    range: (f64, f64),
    quiet: bool,
) -> anyhow::Result<(Vec<Vec<String>>, Vec<serde_json::Value>)> {
    let sys = SeedOrbit::new(samara::stability::continuation::SeedProblem::new(param));
    let mut rows = Vec::new();
    let mut summary = Vec::new();
    let pts = &branch.points;
    let hopfs = pts.iter().filter(|p| p.kind == PointKind::Hopf).count() as u64;
    // Orbit continuation takes seconds per Hopf point: a ticker keeps the
    // bar (which appears after a second, on a terminal) moving meanwhile.
    let bar = Progress::new(
        hopfs,
        "{elapsed_precise} orbits from Hopf point {pos}/{len} [{bar:30}]",
        quiet,
    );
    let current = std::sync::atomic::AtomicU64::new(0);
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            while !done.load(std::sync::atomic::Ordering::Relaxed) {
                bar.set(current.load(std::sync::atomic::Ordering::Relaxed), hopfs);
                std::thread::sleep(std::time::Duration::from_millis(200));
            }
        });
        let result = orbit_rows_of_hopfs(&sys, pts, range, &mut rows, &mut summary, &current);
        done.store(true, std::sync::atomic::Ordering::Relaxed);
        result
    })?;
    bar.finish();
    Ok((rows, summary))
}

fn orbit_rows_of_hopfs(
    sys: &SeedOrbit,
    pts: &[samara::stability::continuation::BranchPoint],
    range: (f64, f64),
    rows: &mut Vec<Vec<String>>,
    summary: &mut Vec<serde_json::Value>,
    current: &std::sync::atomic::AtomicU64,
) -> anyhow::Result<()> {
    for (i, pt) in pts.iter().enumerate() {
        if pt.kind != PointKind::Hopf {
            continue;
        }
        current.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        // The side where the equilibrium is unstable: along the branch, the
        // side with more unstable eigenvalues.
        let before = pts[..i].iter().rev().find(|q| q.kind == PointKind::Regular);
        let after = pts[i + 1..].iter().find(|q| q.kind == PointKind::Regular);
        let side = match (before, after) {
            (Some(b), Some(a)) if a.unstable > b.unstable => (a.p - pt.p).signum(),
            (Some(b), Some(_)) => (b.p - pt.p).signum(),
            _ => 1.0,
        };
        let opts = OrbitOptions {
            h0: 0.01,
            h_max: 0.2,
            h_min: 1e-5,
            max_points: 150,
            p_range: (range.0.min(range.1), range.0.max(range.1)),
            p_scale: (range.1 - range.0).abs(),
        };
        match orbit::seed_orbits_from_hopf(sys, pt, side, &opts) {
            Ok(ob) => {
                let stable: Vec<f64> = ob
                    .points
                    .iter()
                    .filter(|p| p.orbit.verdict() == "stable")
                    .map(|p| p.orbit.p)
                    .collect();
                summary.push(serde_json::json!({
                    "hopf": pt.p,
                    "criticality": ob.criticality,
                    "points": ob.points.len(),
                    "stable_orbits": stable.len(),
                    "stable_from": stable.iter().copied().reduce(f64::min),
                    "stable_to": stable.iter().copied().reduce(f64::max),
                    "special": ob.points.iter().filter(|p| p.kind != "regular").map(|p| serde_json::json!({"type": p.kind, "p": p.orbit.p})).collect::<Vec<_>>(),
                    "end": ob.end_reason,
                }));
                rows.extend(orbit::orbit_rows(sys, summary.len() - 1, &ob));
            }
            Err(e) => summary.push(serde_json::json!({"hopf": pt.p, "error": e.to_string()})),
        }
    }
    Ok(())
}

/// Options of `samara frontier`.
#[derive(clap::Args)]
pub struct FrontierArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// The plane: twice KEY=START:STOP (default: the rod-position plane
    /// geometry.rod.dx=0:0.3, geometry.rod.dy=0:0.425).
    #[arg(long = "param", value_name = "KEY=START:STOP")]
    pub params: Vec<String>,
    /// Lines per direction.
    #[arg(long, default_value_t = 18)]
    pub lines: usize,
    /// A sweep folder over the same plane whose maps should show the
    /// frontier (default: out/study-rod-position-<case> when it exists).
    #[arg(long, value_name = "DIR")]
    pub sweep: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub output: crate::output_args::OutputArgs,
}

fn range_arg(spec: &str) -> anyhow::Result<(String, f64, f64)> {
    let bad =
        |why: &str| Error::Request(format!("--param {spec}: {why} (expected KEY=START:STOP)"));
    let (k, r) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
    let (a, b) = r.split_once(':').ok_or_else(|| bad("no `:`"))?;
    let a: f64 = a.trim().parse().map_err(|_| bad("START is not a number"))?;
    let b: f64 = b.trim().parse().map_err(|_| bad("STOP is not a number"))?;
    if k.trim().is_empty() {
        return Err(bad("empty key").into());
    }
    Ok((k.trim().to_string(), a, b))
}

/// Runs `samara frontier`.
pub fn frontier(args: &FrontierArgs) -> anyhow::Result<()> {
    let preset = args.case.preset.as_deref().or(args
        .case
        .config
        .is_none()
        .then_some("thesis-geometry"));
    let cfg = samara::config::resolve(preset, args.case.config.as_deref(), &args.case.sets)?;
    samara::Seed::from_config(&cfg)?;
    let (k1, a, b, k2, c, d) = match args.params.len() {
        0 => (
            "geometry.rod.dx".to_string(),
            0.0,
            0.3,
            "geometry.rod.dy".to_string(),
            0.0,
            0.425,
        ),
        2 => {
            let (k1, a, b) = range_arg(&args.params[0])?;
            let (k2, c, d) = range_arg(&args.params[1])?;
            samara::config::check_distinct("--param", &[&k1, &k2], "axis of the plane")?;
            for k in [&k1, &k2] {
                cfg.check_continuous(k).map_err(|e| match e {
                    Error::Request(m) => Error::Request(format!("--param {m}")),
                    other => other,
                })?;
            }
            (k1, a, b, k2, c, d)
        }
        n => {
            return Err(Error::Request(format!(
                "samara frontier takes two --param flags (or none), not {n}"
            ))
            .into())
        }
    };
    let short = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
    let dir = args.output.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!(
            "frontier-{}-{}-{}",
            short(&k1),
            short(&k2),
            cfg.case_name()
        ))
    });
    if args.jobs == Some(0) {
        return Err(Error::Request("--jobs 0: need at least one thread".into()).into());
    }
    // Locked and checked before the work, swapped in whole after it.
    let staged = samara::folder::Staged::folder(&dir, samara::folder::FolderKind::Frontier)?;
    crate::sweep::warn_above_cores(args.jobs);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| Error::Numerical(format!("--jobs: no thread pool ({e})")))?;
    let bar = Progress::new(
        1,
        "{pos}/{len} lines [{bar:30}] {eta} left",
        args.output.print.quiet,
    );
    let clock = std::time::Instant::now();
    let f = pool.install(|| {
        samara::stability::frontier::trace(&cfg, &k1, (a, b), &k2, (c, d), args.lines, &|n, t| {
            bar.set(n as u64, t as u64)
        })
    })?;
    bar.finish();
    let wall = clock.elapsed().as_secs_f64();
    let cmd = std::env::args().collect::<Vec<_>>().join(" ");
    samara::stability::frontier::write(staged.dir(), &f, &cmd, wall)?;
    if !args.output.no_plots {
        samara::present::report::plot_and_report(staged.dir())?;
    }
    staged.commit()?;
    let html = dir.join("report.html");
    // Draw it over the matching sweep's maps.
    let sweep = args.sweep.clone().or_else(|| {
        let p = PathBuf::from("out").join(format!("study-rod-position-{}", cfg.case_name()));
        (args.params.is_empty() && p.join("sweep.json").exists()).then_some(p)
    });
    let mut overlaid = None;
    if let Some(s) = sweep {
        if sweep_matches(&s, &k1, &k2) {
            for file in ["frontier.json", "frontier.csv"] {
                let bytes =
                    std::fs::read(dir.join(file)).map_err(|e| Error::io(dir.join(file), e))?;
                samara::folder::write_file(&s.join(file), bytes)?;
            }
            if !args.output.no_plots {
                samara::present::report::plot_and_report(&s)?;
            }
            overlaid = Some(s);
        } else {
            eprintln!(
                "note: {} is not a sweep over {k1} × {k2}; frontier not drawn on it",
                s.display()
            );
        }
    }
    if args.output.print.json {
        let text = std::fs::read_to_string(dir.join("frontier.json"))?;
        print!("{text}");
        return Ok(());
    }
    println!(
        "samara frontier: {k1} × {k2} on `{}` ({} lines per direction, {:.1} s)",
        cfg.case_name(),
        f.lines,
        wall
    );
    let stable = f.points.iter().filter(|p| p.bounds_stable).count();
    println!("  {} bifurcation points located ({stable} bound stable autorotation), tolerance {:.1e} / {:.1e}", f.points.len(), f.tolerance[0], f.tolerance[1]);
    for c in &f.curves {
        let (p0, p1) = (c.points[0], c.points[c.points.len() - 1]);
        println!(
            "  {:<5} curve, {}, from ({:.4}, {:.4}) to ({:.4}, {:.4})",
            c.kind.as_str(),
            samara::table::counted(c.points.len(), "point"),
            p0.0,
            p0.1,
            p1.0,
            p1.1
        );
    }
    if f.curves.is_empty() {
        println!("  no frontier of stable autorotation in this plane");
    }
    println!("output: {} ({})", dir.display(), html.display());
    if let Some(s) = overlaid {
        println!("drawn over the maps of {}", s.display());
    }
    Ok(())
}

fn sweep_matches(dir: &Path, k1: &str, k2: &str) -> bool {
    std::fs::read_to_string(dir.join("sweep.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["axes"][0]["key"] == k1 && v["axes"][1]["key"] == k2)
}

/// Where a regime map's frontier comes from.
enum Frontier {
    /// The folder whose `frontier.json` is drawn.
    Found(PathBuf),
    /// None: the folder `samara frontier` would have written it to.
    Missing(PathBuf),
}

/// The stability frontier of a sweep folder's plane and case: its own
/// `frontier.json`, or else the one `samara frontier` writes beside it
/// for the same keys and case (`frontier-<k1>-<k2>-<case>`), copied into
/// the sweep folder so that its maps draw it, whichever command ran first.
fn find_frontier(dir: &Path) -> anyhow::Result<Frontier> {
    if dir.join("frontier.json").exists() {
        return Ok(Frontier::Found(dir.to_path_buf()));
    }
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json"))?)?;
    let key = |i: usize| rec["axes"][i]["key"].as_str().unwrap_or("").to_string();
    let (k1, k2) = (key(0), key(1));
    let case = samara::Config::from_toml_str(rec["base_config"].as_str().unwrap_or(""), None)?
        .case_name()
        .to_string();
    let short = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let beside = parent.join(format!("frontier-{}-{}-{case}", short(&k1), short(&k2)));
    let same_plane = std::fs::read_to_string(beside.join("frontier.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["key1"] == k1.as_str() && v["key2"] == k2.as_str());
    if !same_plane || !beside.join("frontier.csv").is_file() {
        return Ok(Frontier::Missing(beside));
    }
    for file in ["frontier.json", "frontier.csv"] {
        let bytes =
            std::fs::read(beside.join(file)).map_err(|e| Error::io(beside.join(file), e))?;
        samara::folder::write_file(&dir.join(file), bytes)?;
    }
    Ok(Frontier::Found(beside))
}

/// Options of `samara regime`.
#[derive(clap::Args)]
pub struct RegimeArgs {
    /// A 2-D sweep folder (samara sweep or samara study rod-position).
    pub dir: PathBuf,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Runs `samara regime`.
pub fn regime(args: &RegimeArgs) -> anyhow::Result<()> {
    let bar = Progress::new(
        1,
        "{pos}/{len} points [{bar:30}] {eta} left",
        args.print.quiet,
    );
    let clock = std::time::Instant::now();
    let pts = samara::studies::regime::regime_map(&args.dir, &|n, t| bar.set(n as u64, t as u64))?;
    bar.finish();
    let frontier = find_frontier(&args.dir)?;
    samara::studies::regime::write_regime(&args.dir, &pts)?;
    let (_, html) = samara::present::report::plot_and_report(&args.dir)?;
    let count = |r: &str| pts.iter().filter(|p| p.regime == r).count();
    if args.print.json {
        let kinds = ["steady", "oscillating", "unresolved", "none", "invalid"];
        let counts: serde_json::Map<String, serde_json::Value> = kinds
            .iter()
            .map(|k| (k.to_string(), serde_json::json!(count(k))))
            .collect();
        let v = serde_json::json!({
            "points": pts.len(),
            "counts": counts,
            "outside_basin": pts.iter().filter(|p| p.outside_basin).count(),
            "frontier": match &frontier {
                Frontier::Found(from) => serde_json::json!(from.display().to_string()),
                Frontier::Missing(_) => serde_json::Value::Null,
            },
            "report": html,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "samara regime: {} in {:.1} s: {} steady, {} oscillating, {} unresolved, {} none, {} invalid",
        samara::table::counted(pts.len(), "point"),
        clock.elapsed().as_secs_f64(),
        count("steady"),
        count("oscillating"),
        count("unresolved"),
        count("none"),
        count("invalid")
    );
    match &frontier {
        Frontier::Found(from) if from == &args.dir => {
            println!("  frontier: drawn from this folder's frontier.json")
        }
        Frontier::Found(from) => println!("  frontier: drawn from {}", from.display()),
        Frontier::Missing(look) => println!(
            "  frontier: none found for this plane and case (samara frontier with the same \
             keys writes it to {}; run it, then regime again)",
            look.display()
        ),
    }
    let outside: Vec<&samara::studies::regime::RegimePoint> =
        pts.iter().filter(|p| p.outside_basin).collect();
    if !outside.is_empty() {
        println!(
            "  {} a stable state that the drop from rest did not reach (outside its basin of attraction)",
            match outside.len() {
                1 => "1 point has".to_string(),
                n => format!("{n} points have"),
            }
        );
    }
    let unexplained: Vec<String> = pts
        .iter()
        .filter(|p| p.simulation == "autorotating" && p.regime == "unresolved")
        .map(|p| format!("({}, {})", p.x, p.y))
        .collect();
    if unexplained.is_empty() {
        println!(
            "  every point where the simulation autorotates has a stable equilibrium or orbit"
        );
    } else {
        println!(
            "  autorotating in simulation without a stable equilibrium or periodic orbit (quasi-periodic wobble or slow transient, usually next to a frontier): {}",
            unexplained.join(" ")
        );
    }
    println!(
        "output: {}/regime.csv ({})",
        args.dir.display(),
        html.display()
    );
    Ok(())
}

#[distributed_slice(COMMANDS)]
static ORBIT: CommandSpec = CommandSpec {
    name: "orbit",
    place: 60,
    about: "Find the periodic (wobbling) autorotation the simulated flight settles on, with its Floquet multipliers",
    args: <OrbitArgs as clap::Args>::augment_args,
    run: |m| orbit(&typed(m)?),
};

#[distributed_slice(COMMANDS)]
static FRONTIER: CommandSpec = CommandSpec {
    name: "frontier",
    place: 70,
    about: "Trace the two-parameter frontier where steady autorotation stops being stable",
    args: <FrontierArgs as clap::Args>::augment_args,
    run: |m| frontier(&typed(m)?),
};

#[distributed_slice(COMMANDS)]
static REGIME: CommandSpec = CommandSpec {
    name: "regime",
    place: 80,
    about: "Classify every point of a 2-D sweep as steady, oscillating, unresolved or none (no --preset/--config/--set: the sweep folder holds its case)",
    args: <RegimeArgs as clap::Args>::augment_args,
    run: |m| regime(&typed(m)?),
};
