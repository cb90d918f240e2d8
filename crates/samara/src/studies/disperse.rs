//! Dispersal ensembles (MODEL §12): many flights from one release point
//! through turbulent wind, each with its own gusts, release attitude and
//! drawn configuration values; the landing distances and the kernels fitted
//! to them.
//!
//! Flight `i` is the sweep point `wind.seed = seed + i`: its gusts, its
//! attitude and its drawn values all come from generators seeded by that
//! number alone, so an ensemble is the same with any number of threads and
//! after any interruption (the sweep engine resumes it).

use crate::config::Config;
use crate::error::{Error, Result};
use crate::flight::analysis::Outcome;
use crate::flight::dynamics::Air;
use crate::flight::sim::{simulate_member, NoObserver};
use crate::model::seed::Seed;
use crate::model::wind::Wind;
use crate::stability::steady;
use crate::studies::engine::Evaluator;
use crate::table::{fmt_f64, Table};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, LogNormal, Normal, Uniform};

/// A distribution a configuration key is drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Draw {
    /// `normal(mean, sd)`.
    Normal(f64, f64),
    /// `uniform(a, b)`.
    Uniform(f64, f64),
    /// `lognormal(mu, sigma)` of the logarithm.
    LogNormal(f64, f64),
}

/// One `--vary KEY=DIST(a,b)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key.
    pub key: String,
    /// Its distribution.
    pub draw: Draw,
}

impl Vary {
    /// Parses `KEY=normal(m,s)`, `KEY=uniform(a,b)` or
    /// `KEY=lognormal(mu,sigma)`.
    pub fn parse(spec: &str) -> Result<Vary> {
        let bad = |why: &str| {
            Error::Request(format!(
                "--vary {spec}: {why} (expected KEY=normal(mean,sd), KEY=uniform(a,b) or KEY=lognormal(mu,sigma))"
            ))
        };
        let (key, dist) = spec.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let dist = dist.trim();
        let (name, rest) = dist.split_once('(').ok_or_else(|| bad("no `(`"))?;
        let args = rest
            .strip_suffix(')')
            .ok_or_else(|| bad("no closing `)`"))?;
        let nums: Vec<f64> = args
            .split(',')
            .map(|a| a.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad("the parameters must be numbers"))?;
        let [a, b] = nums[..] else {
            return Err(bad("a distribution takes two parameters"));
        };
        if !(a.is_finite() && b.is_finite()) {
            return Err(bad("the parameters must be finite"));
        }
        let draw = match name.trim() {
            "normal" if b >= 0.0 => Draw::Normal(a, b),
            "uniform" if a < b => Draw::Uniform(a, b),
            "lognormal" if b >= 0.0 => Draw::LogNormal(a, b),
            "normal" | "lognormal" => return Err(bad("the spread must be >= 0")),
            "uniform" => return Err(bad("uniform(a,b) needs a < b")),
            other => return Err(bad(&format!("unknown distribution `{other}`"))),
        };
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        Ok(Vary {
            key: key.to_string(),
            draw,
        })
    }

    fn sample(&self, rng: &mut ChaCha8Rng) -> f64 {
        match self.draw {
            Draw::Normal(m, s) => Normal::new(m, s).expect("checked").sample(rng),
            Draw::Uniform(a, b) => Uniform::new(a, b).expect("checked").sample(rng),
            Draw::LogNormal(m, s) => LogNormal::new(m, s).expect("checked").sample(rng),
        }
    }
}

/// What one flight of an ensemble computes.
#[derive(Debug, Clone)]
pub struct Disperse {
    /// The drawn keys.
    pub varies: Vec<Vary>,
    /// Point-particle mode: settle at this constant speed instead of flying.
    pub particle: Option<f64>,
    /// The case's own settings of the keys a fast accuracy replaced
    /// (`KEY=VALUE`): a flight that diverges at the fast accuracy is flown
    /// again with them, so that a numerical blow-up of the larger step
    /// never becomes an outcome.
    pub reference: Vec<String>,
}

/// Columns of an ensemble's rows (after the drawn keys).
pub const LANDING_COLUMNS: &[&str] = &[
    "outcome",
    "landed",
    "x",
    "y",
    "distance",
    "time",
    "mean_descent",
];

impl Disperse {
    /// The configuration of flight `cfg.wind.seed` with its drawn values.
    pub fn drawn(&self, cfg: &Config) -> Result<(Config, Vec<f64>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.wind.seed);
        rng.set_stream(1 << 40);
        let vals: Vec<f64> = self.varies.iter().map(|v| v.sample(&mut rng)).collect();
        let sets: Vec<String> = self
            .varies
            .iter()
            .zip(&vals)
            .map(|(v, x)| format!("{}={}", v.key, fmt_f64(*x)))
            .collect();
        Ok((cfg.with_overrides(&sets)?, vals))
    }

    fn flight(&self, cfg: &Config) -> Result<Vec<String>> {
        let (cfg, vals) = self.drawn(cfg)?;
        let mut row: Vec<String> = vals.iter().map(|v| fmt_f64(*v)).collect();
        let h = cfg.release_height().ok_or_else(|| {
            Error::invalid(
                "release.height",
                "unset",
                "an ensemble needs a release height",
            )
        })?;
        let (outcome, landing) = match self.particle {
            Some(f) => ("particle", particle_landing(&cfg, f, h)),
            None => {
                let seed = Seed::from_config(&cfg)?;
                let mut r = simulate_member(&seed, &cfg, 0, &mut NoObserver)?;
                if r.summary.outcome == Outcome::Diverged && !self.reference.is_empty() {
                    let cfg = cfg.with_overrides(&self.reference)?;
                    let seed = Seed::from_config(&cfg)?;
                    r = simulate_member(&seed, &cfg, 0, &mut NoObserver)?;
                }
                let o = match r.summary.outcome {
                    Outcome::Autorotating => "autorotating",
                    Outcome::NotAutorotating => "not_autorotating",
                    Outcome::Diverged => "diverged",
                };
                (o, r.landing.map(|l| (l.x, l.y, l.time)))
            }
        };
        row.push(outcome.into());
        match landing {
            Some((x, y, t)) => {
                row.push("true".into());
                row.extend([x, y, x.hypot(y), t, h / t].iter().map(|v| fmt_f64(*v)));
            }
            None => {
                row.push("false".into());
                row.extend((0..5).map(|_| String::new()));
            }
        }
        Ok(row)
    }
}

impl Evaluator for Disperse {
    fn name(&self) -> String {
        if self.particle.is_some() {
            "disperse-particle".into()
        } else {
            "disperse".into()
        }
    }
    fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = self.varies.iter().map(|v| v.key.clone()).collect();
        c.extend(LANDING_COLUMNS.iter().map(|s| s.to_string()));
        c
    }
    fn evaluate(&self, cfg: Result<Config>) -> Vec<String> {
        match cfg.and_then(|c| self.flight(&c)) {
            Ok(r) => r,
            Err(e) => {
                let mut r: Vec<String> = self.varies.iter().map(|_| String::new()).collect();
                r.push("invalid".into());
                r.push(e.to_string().replace(['\n', ','], " "));
                r.extend((0..5).map(|_| String::new()));
                r
            }
        }
    }
}

/// The steady descent speed `w_d` of a case, from its equilibrium (the
/// point particle's settling speed).
pub fn settling_speed(cfg: &Config) -> Result<f64> {
    let seed = Seed::from_config(cfg)?;
    let still = Config {
        wind: Default::default(),
        release: Default::default(),
        ..cfg.clone()
    };
    let eq = steady::solve_case(&seed, &still, 30.0)?;
    Ok(eq.quantities(&seed).w_d)
}

/// A point falling at `f` through the air of flight `cfg.wind.seed`, from
/// height `h`: `dx/dt = U_a(Z, t) + f ẑ_L`, by the midpoint rule on the
/// flights' step `integrator.dt`; the contact interpolated linearly in the
/// last step.
pub fn particle_landing(cfg: &Config, f: f64, h: f64) -> Option<(f64, f64, f64)> {
    let dt = cfg.integrator.dt;
    let t_end = cfg.integrator.t_end;
    let air = Air::new(Wind::from_config(&cfg.wind), Some(h), 0);
    let v = |t: f64, z: f64| air.velocity(t, z) + nalgebra::Vector3::new(0.0, 0.0, f);
    let mut x = nalgebra::Vector3::zeros();
    let mut t = 0.0;
    while t < t_end {
        let mid = x + 0.5 * dt * v(t, x.z);
        let next = x + dt * v(t + 0.5 * dt, mid.z);
        if next.z >= h {
            let s = (h - x.z) / (next.z - x.z);
            let p = x + s * (next - x);
            return Some((p.x, p.y, t + s * dt));
        }
        x = next;
        t += dt;
    }
    None
}

/// What a summary needs of an ensemble's rows, gathered in one pass (from
/// a table in memory, or streamed from `results.csv`): 8 bytes per landed
/// flight, nothing per row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Landings {
    /// Rows (flights).
    pub flights: usize,
    /// Landing distances of the flights that landed, in flight order.
    pub distances: Vec<f64>,
    /// Flights that diverged.
    pub diverged: usize,
    /// Rows that are invalid points.
    pub invalid: usize,
    /// Flights that did not autorotate (diverged included).
    pub not_autorotating: usize,
    /// Why the first invalid row is invalid.
    pub first_invalid_reason: String,
}

impl Landings {
    fn push(&mut self, outcome: &str, landed: &str, distance: &str) {
        self.flights += 1;
        match outcome {
            "diverged" => {
                self.diverged += 1;
                self.not_autorotating += 1;
            }
            "not_autorotating" => self.not_autorotating += 1,
            "invalid" => {
                self.invalid += 1;
                // An invalid row keeps its error where a flight's `landed` would be.
                if self.first_invalid_reason.is_empty() {
                    self.first_invalid_reason = landed.chars().take(300).collect();
                }
            }
            _ => {}
        }
        if landed == "true" {
            if let Ok(d) = distance.parse::<f64>() {
                self.distances.push(d);
            }
        }
    }

    /// Of a table's rows.
    pub fn of_table(t: &Table) -> Landings {
        let mut l = Landings::default();
        let col = |n: &str| t.col(n);
        let (o, la, d) = (col("outcome"), col("landed"), col("distance"));
        let cell = |r: &Vec<String>, c: Option<usize>| -> String {
            c.and_then(|c| r.get(c)).cloned().unwrap_or_default()
        };
        for r in &t.rows {
            l.push(&cell(r, o), &cell(r, la), &cell(r, d));
        }
        l
    }

    /// Of an ensemble's `results.csv` (or `landings.csv`), streamed.
    pub fn read(path: &std::path::Path) -> Result<Landings> {
        let bad = |e: csv::Error| Error::Request(format!("{}: {e}", path.display()));
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(crate::table::BoundedLines::open(path)?);
        let header = rdr.headers().map_err(bad)?.clone();
        let col = |n: &str| {
            header
                .iter()
                .position(|h| h == n)
                .ok_or_else(|| Error::Request(format!("{}: no column `{n}`", path.display())))
        };
        let (o, la, d) = (col("outcome")?, col("landed")?, col("distance")?);
        let mut l = Landings::default();
        let mut rec = csv::StringRecord::new();
        while rdr.read_record(&mut rec).map_err(bad)? {
            if rec.len() == header.len() {
                l.push(&rec[o], &rec[la], &rec[d]);
            }
        }
        Ok(l)
    }
}

/// Why not one flight of an ensemble landed: every flight diverged, every
/// row was invalid, or the flights were still in the air at `t_end`.
fn none_landed(l: &Landings, cfg: &Config) -> Error {
    let n = l.flights;
    let reason = &l.first_invalid_reason;
    let (diverged, invalid) = (l.diverged, l.invalid);
    Error::Request(if n > 0 && diverged == n {
        format!(
            "all {n} flights diverged (the state grew without bound): check the wind speeds, \
             initial.omega0 and integrator.dt (= {}) against the seed's own scales",
            crate::table::fmt_f64(cfg.integrator.dt)
        )
    } else if n > 0 && invalid == n {
        format!("every one of the {n} flights is invalid: {reason}")
    } else if n > 0 && diverged + invalid == n {
        format!("none of the {n} flights landed: {diverged} diverged, {invalid} invalid ({reason})")
    } else {
        format!(
            "none of the {n} flights landed by integrator.t_end = {}: raise it, or check release.height",
            crate::table::fmt_f64(cfg.integrator.t_end)
        )
    })
}

/// Everything `samara disperse` reports about an ensemble.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DispersalSummary {
    /// Flights.
    pub flights: usize,
    /// Flights that reached the ground by `t_end`.
    pub landed: usize,
    /// Fraction of the flights that did not autorotate (seed mode).
    pub not_autorotating: f64,
    /// Release height [c].
    pub release_height: f64,
    /// Mean, median, 90th and 99th percentile distance [c].
    pub mean: f64,
    /// See `mean`.
    pub median: f64,
    /// See `mean`.
    pub p90: f64,
    /// See `mean`.
    pub p99: f64,
    /// `(distance, fraction of the flights landing beyond it)`, when asked.
    pub beyond: Option<(f64, f64)>,
    /// Maximum-likelihood WALD `(μ, λ)`, when a kernel can be fitted.
    pub wald: Option<crate::studies::kernels::Fit>,
    /// Maximum-likelihood lognormal `(m, s)`.
    pub lognormal: Option<crate::studies::kernels::Fit>,
    /// Maximum-likelihood 2Dt `(p, u)`.
    pub two_dt: Option<crate::studies::kernels::Fit>,
    /// Why no kernel was fitted, when none was.
    pub no_fit: Option<String>,
    /// The WALD kernel predicted, without fitting, from the steady descent
    /// speed `F` and the wind: `μ = H U/F`, `λ = U H²/(2 σ_w² T_L)`, with `U`
    /// the mean wind speed below the release height; its log-likelihood on
    /// the distances. `None` without turbulence or a steady state.
    pub predicted_wald: Option<crate::studies::kernels::Fit>,
    /// The settling speed `F` used for the prediction (and by particles).
    pub settling_speed: Option<f64>,
    /// Direction the mean wind blows toward [deg from `x_L`].
    pub wind_direction_deg: f64,
    /// Mean wind speed at the release height.
    pub wind_speed_at_release: f64,
    /// Length of `c` in metres, when the case has `[units]`.
    pub chord_m: Option<f64>,
    /// The flights' `integrator.t_end`.
    pub t_end: f64,
    /// The user's `t_end`, when `samara disperse` raised it to `3 H` (said
    /// on the terminal; not in `dispersal.json`, which a merge of shards,
    /// planned from the raised case, must write the same).
    #[serde(skip)]
    pub t_end_raised_from: Option<f64>,
    /// The accuracy the flights were integrated at (`fast` or
    /// `reference`), and what it laid over the case.
    pub accuracy: String,
    /// See `accuracy`.
    pub accuracy_sets: Vec<String>,
    /// The same flights as point particles settling at `settling_speed`
    /// (same gusts), when the ensemble flew seeds: what the seed's own
    /// dynamics change.
    pub particles: Option<ParticleComparison>,
}

/// The point-particle twin of a seed ensemble.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ParticleComparison {
    /// Particles that landed.
    pub landed: usize,
    /// Mean, median, 90th and 99th percentile distance [c].
    pub mean: f64,
    /// See `mean`.
    pub median: f64,
    /// See `mean`.
    pub p90: f64,
    /// See `mean`.
    pub p99: f64,
    /// Maximum-likelihood WALD of their distances, when it can be fitted.
    pub wald: Option<crate::studies::kernels::Fit>,
    /// Every landing distance, sorted (for the figure).
    pub distances: Vec<f64>,
}

/// Flies the `n` flights `wind.seed = seed0 + i` of `cfg` as point
/// particles settling at `f` (in parallel; the order does not matter).
pub fn particle_twin(cfg: &Config, f: f64, n: usize) -> Option<ParticleComparison> {
    use crate::studies::kernels::*;
    use rayon::prelude::*;
    let h = cfg.release_height()?;
    let seed0 = cfg.wind.seed;
    let mut r: Vec<f64> = (0..n as u64)
        .into_par_iter()
        .filter_map(|i| {
            let mut c = cfg.clone();
            c.wind.seed = seed0 + i;
            particle_landing(&c, f, h).map(|(x, y, _)| x.hypot(y))
        })
        .collect();
    if r.len() < 2 {
        return None;
    }
    r.sort_by(f64::total_cmp);
    let positive: Vec<f64> = r.iter().copied().filter(|x| *x > 0.0).collect();
    Some(ParticleComparison {
        landed: r.len(),
        mean: r.iter().sum::<f64>() / r.len() as f64,
        median: quantile(&r, 0.5),
        p90: quantile(&r, 0.9),
        p99: quantile(&r, 0.99),
        wald: fit_kernels(&positive).ok().map(|k| k.wald),
        distances: r,
    })
}

/// The summary of an ensemble's rows.
pub fn summarize(
    l: &Landings,
    cfg: &Config,
    settling: Option<f64>,
    beyond: Option<f64>,
) -> Result<DispersalSummary> {
    use crate::studies::kernels::*;
    let mut r = l.distances.clone();
    if r.is_empty() {
        return Err(none_landed(l, cfg));
    }
    r.sort_by(f64::total_cmp);
    let n = l.flights;
    let h = cfg.release_height().unwrap_or(f64::NAN);
    let not_auto = l.not_autorotating;
    let positive: Vec<f64> = r.iter().copied().filter(|x| *x > 0.0).collect();
    let fits = fit_kernels(&positive);
    let wind = Wind::from_config(&cfg.wind);
    let predicted = match (settling, &wind.turbulence) {
        (Some(f), Some(tb)) if tb.sigma[2] > 0.0 && f > 0.0 => {
            let u = wind.mean_speed_below(h);
            let k = tb.sigma[2] * tb.sigma[2] * tb.t_l;
            let (mu, lambda) = (h * u / f, u * h * h / (2.0 * k));
            (mu > 0.0).then(|| Fit {
                a: mu,
                b: lambda,
                log_likelihood: positive.iter().map(|&x| wald_ln_pdf(x, mu, lambda)).sum(),
                at_search_bound: false,
            })
        }
        _ => None,
    };
    Ok(DispersalSummary {
        flights: n,
        landed: r.len(),
        not_autorotating: not_auto as f64 / n as f64,
        release_height: h,
        mean: r.iter().sum::<f64>() / r.len() as f64,
        median: quantile(&r, 0.5),
        p90: quantile(&r, 0.9),
        p99: quantile(&r, 0.99),
        beyond: beyond.map(|d| (d, r.iter().filter(|&&x| x > d).count() as f64 / n as f64)),
        wald: fits.as_ref().ok().map(|k| k.wald),
        lognormal: fits.as_ref().ok().map(|k| k.lognormal),
        two_dt: fits.as_ref().ok().map(|k| k.two_dt),
        no_fit: fits.as_ref().err().cloned(),
        predicted_wald: predicted,
        settling_speed: settling,
        wind_direction_deg: cfg.wind.direction_deg,
        wind_speed_at_release: wind.speed_at(h),
        chord_m: cfg.units.as_ref().map(|u| u.chord_m),
        t_end: cfg.integrator.t_end,
        t_end_raised_from: None,
        accuracy: Accuracy::Reference.name().into(),
        accuracy_sets: Vec::new(),
        particles: None,
    })
}

/// Writes `landings.csv` (the ensemble's `results.csv` without its
/// timing column, streamed), `kernel.csv` and `dispersal.json` into `dir`.
pub fn write(
    dir: &std::path::Path,
    results: &std::path::Path,
    l: &Landings,
    s: &DispersalSummary,
    command: &str,
) -> Result<()> {
    copy_without_timing(results, &dir.join("landings.csv"))?;
    let bins = crate::studies::kernels::kernel_bins(&l.distances, l.flights, 40);
    Table {
        header: [
            "r_lo",
            "r_hi",
            "count",
            "density_per_distance",
            "density_per_area",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: bins
            .iter()
            .map(|b| {
                vec![
                    fmt_f64(b.0),
                    fmt_f64(b.1),
                    b.2.to_string(),
                    fmt_f64(b.3),
                    fmt_f64(b.4),
                ]
            })
            .collect(),
    }
    .write(&dir.join("kernel.csv"))?;
    let mut v = serde_json::to_value(s).expect("summary serialises");
    v["command"] = serde_json::json!(command);
    let path = dir.join("dispersal.json");
    crate::folder::write_file(
        &path,
        serde_json::to_string_pretty(&v).expect("json") + "\n",
    )
}

/// `from` without its `wall_s` column, written to `to` through a
/// temporary file, one row at a time.
fn copy_without_timing(from: &std::path::Path, to: &std::path::Path) -> Result<()> {
    let bad = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(e) => Error::io(to, e),
        other => Error::Request(format!("{}: {other:?}", from.display())),
    };
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(crate::table::BoundedLines::open(from)?);
    let header = rdr.headers().map_err(bad)?.clone();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| &header[i] != "wall_s")
        .collect();
    let mut file = crate::folder::AtomicFile::create(to)?;
    {
        let mut w = csv::Writer::from_writer(std::io::BufWriter::new(&mut file));
        w.write_record(keep.iter().map(|&i| &header[i]))
            .map_err(bad)?;
        let mut rec = csv::StringRecord::new();
        while rdr.read_record(&mut rec).map_err(bad)? {
            if rec.len() == header.len() {
                w.write_record(keep.iter().map(|&i| &rec[i])).map_err(bad)?;
            }
        }
        w.flush().map_err(|e| Error::io(to, e))?;
    }
    file.commit()
}

/// How accurately an ensemble's flights are integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Accuracy {
    /// [`FAST_SETTINGS`] on every key the case leaves at its default: the
    /// landings of the reference within [`FAST_BUDGET`] at a sixth of the
    /// cost (a flight that diverges with them is flown again without).
    #[default]
    Fast,
    /// The case's own integrator and strips (by default those of
    /// `samara run`: AB4 at `dt = 0.01`, 100 midpoint strips).
    Reference,
}

/// What [`Accuracy::Fast`] sets, where the case keeps the default (the
/// strips only on the parametric seed).
pub const FAST_SETTINGS: &[(&str, &str)] = &[
    ("integrator.dt", "0.04"),
    ("aero.strip_rule", "\"gauss\""),
    ("aero.strips", "16"),
];

/// The fast ensemble's measured agreement with the reference, flight by
/// flight on the same draws (`docs/PERFORMANCE.md`: 10 000 flights from
/// 500 c in a log wind, `u* = 0.55`, with Ornstein–Uhlenbeck gusts): the
/// median and 99th percentile of `|Δr|/r`, the share of flights with
/// another outcome, and the largest change of the mean, 90th and 99th
/// percentile distance.
pub const FAST_BUDGET: [f64; 4] = [2.2e-4, 1.9e-3, 0.0, 2.5e-4];

impl Accuracy {
    /// `fast` or `reference`.
    pub fn parse(s: &str) -> Result<Accuracy> {
        match s.trim() {
            "fast" => Ok(Accuracy::Fast),
            "reference" => Ok(Accuracy::Reference),
            other => Err(Error::Request(format!(
                "--accuracy {other}: expected `fast` or `reference`"
            ))),
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Accuracy::Fast => "fast",
            Accuracy::Reference => "reference",
        }
    }

    fn reference() -> Accuracy {
        Accuracy::Reference
    }

    /// The case flown at this accuracy, and the settings that were laid
    /// over it. A key the case sets itself (a step other than the
    /// default's, another method, another strip layout) is kept.
    pub fn apply(self, cfg: &Config) -> Result<(Config, Vec<String>)> {
        if self == Accuracy::Reference {
            return Ok((cfg.clone(), Vec::new()));
        }
        let d = Config::default();
        let step =
            cfg.integrator.method == d.integrator.method && cfg.integrator.dt == d.integrator.dt;
        // On a measured outline the Gauss rule is not yet better than 100
        // midpoint strips (the polygon's chord kinks at every vertex and
        // jumps at the nut's edge): such a seed keeps its strips.
        let strips = cfg.aero.strips == d.aero.strips
            && cfg.aero.strip_rule == d.aero.strip_rule
            && cfg.measured.is_none();
        let sets: Vec<String> = FAST_SETTINGS
            .iter()
            .filter(|(k, _)| {
                if k.starts_with("integrator") {
                    step
                } else {
                    strips
                }
            })
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let flown = cfg.with_overrides(&sets)?;
        // A case that holds the fast settings already (an ensemble's own
        // record, planned again by `samara merge`) is flown at them too.
        let all: Vec<String> = FAST_SETTINGS
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        if sets.is_empty() && cfg.with_overrides(&all)? == *cfg {
            return Ok((flown, all));
        }
        Ok((flown, sets))
    }
}

/// The values `cfg` has of the keys that `sets` (`KEY=VALUE`) change, as
/// `KEY=VALUE` to set them back.
fn own_values(cfg: &Config, sets: &[String]) -> Vec<String> {
    let table: toml::Table = cfg.to_toml_string().parse().unwrap_or_default();
    sets.iter()
        .filter_map(|s| s.split_once('='))
        .filter_map(|(key, _)| {
            let (section, k) = key.split_once('.')?;
            let v = table.get(section)?.get(k)?;
            Some(format!("{key}={v}"))
        })
        .collect()
}

/// An ensemble as `samara disperse` and the Python API ask for it: the
/// request beside the case, checked and planned by [`Ensemble::plan`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ensemble {
    /// Flights.
    pub n: usize,
    /// `KEY=DIST(a,b)` specifications of the drawn keys.
    pub varies: Vec<String>,
    /// Fly point particles at the case's steady descent speed instead.
    pub particle: bool,
    /// Seed of flight 0 (default: the case's `wind.seed`).
    pub seed: Option<u64>,
    /// Also report the fraction landing beyond this distance [c].
    pub beyond: Option<f64>,
    /// How accurately the flights are integrated (a record written before
    /// there was a choice flew the reference).
    #[serde(default = "Accuracy::reference")]
    pub accuracy: Accuracy,
}

/// A checked ensemble: the sweep over `wind.seed` and what each flight computes.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The case, with its seed and room to land.
    pub cfg: Config,
    /// The release height [c].
    pub height: f64,
    /// Flight `i` is point `i` of this sweep.
    pub sweep: crate::studies::engine::Sweep,
    /// What a flight computes.
    pub evaluator: Disperse,
    /// The case's steady descent speed, when it has one.
    pub settling: Option<f64>,
    /// The request.
    pub request: Ensemble,
    /// The user's `integrator.t_end`, when the plan raised it to give every
    /// seed room to land.
    pub t_end_raised_from: Option<f64>,
    /// What the accuracy laid over the case (`KEY=VALUE`).
    pub accuracy_sets: Vec<String>,
}

/// The `request` recorded in `sweep.json` of an ensemble (for `samara merge`).
pub const REQUEST_KIND: &str = "disperse";

impl Ensemble {
    /// Checks the request against the case (every input error before any
    /// flight) and plans it.
    pub fn plan(&self, cfg: &Config, command: &str) -> Result<Plan> {
        // Counts first, before anything is built per flight.
        let max = crate::studies::engine::MAX_POINTS;
        if self.n > max {
            return Err(Error::Request(format!(
                "--n {}: at most {max} flights an ensemble (shard a larger one with --shard K/N \
                 over several ensembles of different --seed)",
                self.n
            )));
        }
        let mut cfg = cfg.clone();
        if let Some(s) = self.seed {
            cfg.wind.seed = s;
        }
        // Flight i flies wind.seed + i, a TOML integer (below 2^63).
        let seed0 = cfg.wind.seed;
        if seed0
            .checked_add((self.n as u64).saturating_sub(1))
            .is_none_or(|last| last > i64::MAX as u64)
        {
            return Err(Error::Request(format!(
                "--seed {seed0}: the flights' seeds {seed0}..{seed0} + {} must stay below 2^63 = \
                 9223372036854775808",
                self.n.saturating_sub(1)
            )));
        }
        let varies = self
            .varies
            .iter()
            .map(|v| Vary::parse(v))
            .collect::<Result<Vec<_>>>()?;
        let h = cfg.release_height().ok_or_else(|| {
            Error::invalid(
                "release.height",
                "unset",
                "a dispersal ensemble needs a release height (--set release.height=H)",
            )
        })?;
        if self.n == 0 {
            return Err(Error::Request(
                "--n 0: an ensemble needs at least one flight".into(),
            ));
        }
        if let Some(b) = self.beyond.filter(|b| !(b.is_finite() && *b >= 0.0)) {
            return Err(Error::Request(format!(
                "--beyond {b}: must be a distance >= 0"
            )));
        }
        let t_end_raised_from = cfg.room_to_land()?;
        let (flown, accuracy_sets) = self.accuracy.apply(&cfg)?;
        let reference = own_values(&cfg, &accuracy_sets);
        let cfg = flown;
        let mut evaluator = Disperse {
            varies,
            particle: None,
            reference,
        };
        // Every drawn key must name a number the configuration has.
        evaluator.drawn(&cfg)?;
        let settling = settling_speed(&cfg).ok();
        if self.particle {
            evaluator.particle = Some(settling.ok_or_else(|| {
                Error::Request(
                    "--particle: the case has no steady autorotation to take the settling speed \
                     from (samara steady finds none)"
                        .into(),
                )
            })?);
        }
        // Never listed: nothing is built per flight before the first flies.
        let axis =
            crate::studies::engine::Axis::integers("wind.seed", cfg.wind.seed as i64, self.n);
        Ok(Plan {
            sweep: crate::studies::engine::Sweep {
                name: "disperse".into(),
                base: cfg.clone(),
                axes: vec![axis],
                command: command.to_string(),
            },
            cfg,
            height: h,
            evaluator,
            settling,
            request: self.clone(),
            t_end_raised_from,
            accuracy_sets,
        })
    }

    /// What `sweep.json` records of the request.
    pub fn to_request(&self) -> serde_json::Value {
        serde_json::json!({ "kind": REQUEST_KIND, "ensemble": self })
    }

    /// The request recorded in a `sweep.json`, if it is an ensemble's.
    pub fn from_request(record: &serde_json::Value) -> Option<Ensemble> {
        let r = record.get("request")?;
        (r.get("kind")?.as_str()? == REQUEST_KIND)
            .then(|| serde_json::from_value(r.get("ensemble")?.clone()).ok())
            .flatten()
    }
}

impl Plan {
    /// The summary of the ensemble's rows, with the point-particle twin of
    /// a flying ensemble.
    pub fn summarize(&self, l: &Landings) -> Result<DispersalSummary> {
        let mut s = summarize(l, &self.cfg, self.settling, self.request.beyond)?;
        s.t_end_raised_from = self.t_end_raised_from;
        s.accuracy = self.request.accuracy.name().into();
        s.accuracy_sets = self.accuracy_sets.clone();
        if let (None, Some(f)) = (self.evaluator.particle, self.settling) {
            s.particles = particle_twin(&self.cfg, f, self.request.n);
        }
        Ok(s)
    }
}

/// Flights whose whole path `paths.csv` keeps, for the viewer.
pub const SAMPLED_PATHS: usize = 5;

/// Collects a flight's CG path, thinned to at most about 600 points.
struct PathRecorder {
    stride: usize,
    k: usize,
    points: Vec<[f64; 4]>,
}

impl crate::flight::sim::Observer for PathRecorder {
    fn sample(&mut self, f: &crate::flight::analysis::Flight) {
        if self.k.is_multiple_of(self.stride) {
            let x = f.state.x_lab;
            self.points.push([f.t, x.x, x.y, x.z]);
        }
        self.k += 1;
    }
}

impl Plan {
    /// Flies the first [`SAMPLED_PATHS`] flights of the ensemble again
    /// (the same draws and gusts) and writes their CG paths to
    /// `dir/paths.csv` (`flight, t, x, y, z`), for the viewer. Point
    /// particles have no path worth drawing: nothing is written for them.
    pub fn write_paths(&self, dir: &std::path::Path) -> Result<()> {
        if self.evaluator.particle.is_some() {
            return Ok(());
        }
        use rayon::prelude::*;
        let n = SAMPLED_PATHS.min(self.request.n);
        let paths: Vec<Option<Vec<[f64; 4]>>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let values = self.sweep.point(i);
                let cfg = crate::studies::engine::point_config(
                    &self.sweep.base,
                    &self.sweep.axes,
                    &values,
                )
                .ok()?;
                let (cfg, _) = self.evaluator.drawn(&cfg).ok()?;
                let seed = Seed::from_config(&cfg).ok()?;
                let samples = cfg.integrator.t_end / cfg.integrator.dt;
                let mut rec = PathRecorder {
                    stride: (samples / 600.0).ceil().max(1.0) as usize,
                    k: 0,
                    points: Vec::new(),
                };
                simulate_member(&seed, &cfg, 0, &mut rec).ok()?;
                Some(rec.points)
            })
            .collect();
        let rows = paths
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.as_ref().map(|p| (i, p)))
            .flat_map(|(i, p)| {
                p.iter().map(move |q| {
                    let mut r = vec![i.to_string()];
                    r.extend(q.iter().map(|v| fmt_f64(*v)));
                    r
                })
            })
            .collect();
        Table {
            header: ["flight", "t", "x", "y", "z"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            rows,
        }
        .write(&dir.join("paths.csv"))
    }
}
