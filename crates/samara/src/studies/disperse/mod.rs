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
use crate::flight::sim::{
    analysis_stride, simulate_landing, simulate_member, ENSEMBLE_ANALYSIS_SPACING,
};
use crate::model::seed::Seed;
use crate::model::wind::Wind;
use crate::studies::engine::Evaluator;
use crate::table::{fmt_f64, Table};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, LogNormal, Normal, Uniform};

mod accuracy;
mod summary;

use accuracy::own_values;
pub use accuracy::{Accuracy, FAST_BUDGET, FAST_SETTINGS, FAST_TUMBLING};
pub use summary::{summarize, write, AirProfile, DispersalSummary, Landings, ParticleComparison};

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

    /// A value the draws stay below but for one in a billion or so: the
    /// top of a uniform range, six standard deviations above a normal
    /// mean, `exp(μ + 6σ)` of a lognormal.
    pub fn practical_max(&self) -> f64 {
        match self.draw {
            Draw::Normal(m, s) => m + 6.0 * s,
            Draw::Uniform(_, b) => b,
            Draw::LogNormal(m, s) => (m + 6.0 * s).exp(),
        }
    }

    /// The distribution as it was written (`uniform(20,200)`).
    pub fn spec(&self) -> String {
        match self.draw {
            Draw::Normal(m, s) => format!("normal({},{})", fmt_f64(m), fmt_f64(s)),
            Draw::Uniform(a, b) => format!("uniform({},{})", fmt_f64(a), fmt_f64(b)),
            Draw::LogNormal(m, s) => format!("lognormal({},{})", fmt_f64(m), fmt_f64(s)),
        }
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
    /// Steps between two analysed samples of a flight (only its outcome
    /// and landing are kept): [`ENSEMBLE_ANALYSIS_SPACING`] apart at the
    /// fast accuracy, every step at the reference.
    pub stride: u64,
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
    "reason",
];

/// One flight's row of [`LANDING_COLUMNS`], typed: built here and nowhere
/// else, so that no cell is placed by position and no text stands in a
/// boolean column.
struct LandingRow<'a> {
    outcome: &'a str,
    /// `(x, y, time, release height)` of a flight that landed.
    landing: Option<(f64, f64, f64, f64)>,
    /// Why an invalid row is invalid; empty for a flight.
    reason: String,
}

impl LandingRow<'_> {
    fn cells(self) -> Vec<String> {
        let num = |v: Option<f64>| v.map_or(String::new(), fmt_f64);
        let l = self.landing;
        let row = vec![
            self.outcome.to_string(),
            l.is_some().to_string(),
            num(l.map(|l| l.0)),
            num(l.map(|l| l.1)),
            num(l.map(|l| l.0.hypot(l.1))),
            num(l.map(|l| l.2)),
            num(l.map(|l| l.3 / l.2)),
            self.reason.replace(['\n', ','], " "),
        ];
        debug_assert_eq!(row.len(), LANDING_COLUMNS.len());
        row
    }
}

impl Disperse {
    /// The configuration of flight `cfg.wind.seed` with its drawn values.
    pub fn drawn(&self, cfg: &Config) -> Result<(Config, Vec<f64>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.wind.seed);
        rng.set_stream(1 << 40);
        let vals: Vec<f64> = self.varies.iter().map(|v| v.sample(&mut rng)).collect();
        let flight = cfg.wind.seed;
        let mut drawn = cfg.clone();
        // One key at a time, so that a draw the case cannot take is named
        // with its key, its value and its flight.
        for (v, x) in self.varies.iter().zip(&vals) {
            let said = |why: String| {
                Error::Request(format!(
                    "--vary {}={}: flight {flight} drew {} = {}: {why}",
                    v.key,
                    v.spec(),
                    v.key,
                    if x.is_finite() {
                        fmt_f64(*x)
                    } else {
                        x.to_string()
                    }
                ))
            };
            if !x.is_finite() {
                return Err(said("not a finite number".into()));
            }
            drawn = drawn
                .with_overrides(&[format!("{}={}", v.key, fmt_f64(*x))])
                .map_err(|e| said(e.to_string()))?;
        }
        Ok((drawn, vals))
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
                let seed = seed_of(&cfg)?;
                let mut r = simulate_landing(&seed, &cfg, 0, self.stride)?;
                if r.outcome == Outcome::Diverged && !self.reference.is_empty() {
                    let cfg = cfg.with_overrides(&self.reference)?;
                    let seed = Seed::from_config(&cfg)?;
                    r = simulate_landing(&seed, &cfg, 0, 1)?;
                }
                let o = match r.outcome {
                    Outcome::Autorotating => "autorotating",
                    Outcome::NotAutorotating => "not_autorotating",
                    Outcome::Diverged => "diverged",
                };
                (o, r.landing.map(|l| (l.x, l.y, l.time)))
            }
        };
        row.extend(
            LandingRow {
                outcome,
                landing: landing.map(|(x, y, t)| (x, y, t, h)),
                reason: String::new(),
            }
            .cells(),
        );
        Ok(row)
    }
}

thread_local! {
    /// The seed of this thread's last flight, and the configuration it was
    /// built from.
    static LAST_SEED: std::cell::RefCell<Option<(Config, std::rc::Rc<Seed>)>> =
        const { std::cell::RefCell::new(None) };
}

/// The seed `cfg` flies. The flights of an ensemble that draws nothing of
/// the seed differ in `wind.seed` alone, and fly the one seed built for
/// the last of them, not one built anew each time.
fn seed_of(cfg: &Config) -> Result<std::rc::Rc<Seed>> {
    LAST_SEED.with(|last| {
        let mut last = last.borrow_mut();
        if let Some((built_from, seed)) = last.as_mut() {
            // No setting depends on `wind.seed`: compare all the others.
            built_from.wind.seed = cfg.wind.seed;
            if built_from == cfg {
                return Ok(seed.clone());
            }
        }
        let seed = std::rc::Rc::new(Seed::from_config(cfg)?);
        *last = Some((cfg.clone(), seed.clone()));
        Ok(seed)
    })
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
                r.extend(
                    LandingRow {
                        outcome: "invalid",
                        landing: None,
                        reason: e.to_string(),
                    }
                    .cells(),
                );
                r
            }
        }
    }
}

/// The steady descent speed `w_d` of a case, from its equilibrium (the
/// point particle's settling speed).
pub fn settling_speed(cfg: &Config) -> Result<f64> {
    Ok(accuracy::steady_in_still_air(cfg)?.w_d)
}

/// A point falling at `f` through the air of flight `cfg.wind.seed`, from
/// height `h`: `dx/dt = U_a(Z, t) + f ẑ_L`, by the midpoint rule on the
/// flights' step `integrator.dt`; the contact interpolated linearly in the
/// last step.
pub fn particle_landing(cfg: &Config, f: f64, h: f64) -> Option<(f64, f64, f64)> {
    let dt = cfg.integrator.dt;
    let t_end = cfg.integrator.t_end;
    let mut air = Air::new(Wind::of(cfg), Some(h), 0);
    let mut x = nalgebra::Vector3::zeros();
    let mut t = 0.0;
    while t < t_end {
        // A point settling at f through the air: its fall speed through
        // the air is f.
        let u_z = air.velocity(t, x.z).z + f;
        air.prepare(t, dt, x.z, u_z);
        let v = |t: f64, z: f64| air.velocity(t, z) + nalgebra::Vector3::new(0.0, 0.0, f);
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

/// Most flights of an ensemble flown again as its point-particle twin:
/// the first ones, a fixed sample whose statistics (a spread of a tenth
/// of the distance in the million-flight scenario) are known to about a
/// thousandth, while flying all 10⁶ would be 95 % of the work after the
/// flights.
pub const PARTICLE_TWIN_MAX: usize = 10_000;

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
    let positive = away_from_release(&r, h);
    Some(ParticleComparison {
        flights: n,
        landed: r.len(),
        mean: r.iter().sum::<f64>() / r.len() as f64,
        median: quantile(&r, 0.5),
        p90: quantile(&r, 0.9),
        p99: quantile(&r, 0.99),
        wald: fit_kernels(&positive).ok().map(|k| k.wald),
        kernel: kernel_bins(&r, n, 40)
            .iter()
            .filter(|b| b.3 > 0.0)
            .map(|b| [0.5 * (b.0 + b.1), b.3])
            .collect(),
    })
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
    /// The highest release height a drawn `release.height` reaches in
    /// practice (the release height when it is not drawn) [c].
    pub highest: f64,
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
        let keys: Vec<&str> = varies.iter().map(|v| v.key.as_str()).collect();
        crate::config::check_distinct("--vary", &keys, "drawn quantity of the ensemble")?;
        for k in &keys {
            cfg.check_continuous(k).map_err(|e| match e {
                Error::Request(m) => Error::Request(format!("--vary {m}")),
                other => other,
            })?;
        }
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
        // A drawn release height: room to land from the highest draw.
        let highest = varies
            .iter()
            .filter(|v| v.key == "release.height")
            .map(Vary::practical_max)
            .fold(h, f64::max);
        let t_end_raised_from = if highest > h {
            let mut top = cfg.with_number("release.height", highest)?;
            let raised = top.room_to_land().map_err(|e| {
                Error::Request(format!(
                    "--vary release.height reaches about {} c: {e}",
                    fmt_f64(highest)
                ))
            })?;
            cfg.integrator.t_end = top.integrator.t_end;
            raised
        } else {
            cfg.room_to_land()?
        };
        let (flown, accuracy_sets) = self.accuracy.apply(&cfg)?;
        let reference = own_values(&cfg, &accuracy_sets);
        let cfg = flown;
        let mut evaluator = Disperse {
            varies,
            particle: None,
            reference,
            stride: match self.accuracy {
                Accuracy::Fast => analysis_stride(ENSEMBLE_ANALYSIS_SPACING, cfg.integrator.dt),
                Accuracy::Reference => 1,
            },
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
            highest,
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
        // The air up to the highest release (of a drawn release height).
        s.air = AirProfile::of(&crate::model::wind::Wind::of(&self.cfg), self.highest);
        s.accuracy = self.request.accuracy.name().into();
        s.accuracy_sets = self.accuracy_sets.clone();
        if let (None, Some(f)) = (self.evaluator.particle, self.settling) {
            s.particles = particle_twin(&self.cfg, f, self.request.n.min(PARTICLE_TWIN_MAX));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flights_that_differ_in_their_wind_seed_alone_fly_one_seed() {
        let base = Config::preset("thesis").unwrap();
        let a = seed_of(&base.with_overrides(&["wind.seed=1"]).unwrap()).unwrap();
        let b = seed_of(&base.with_overrides(&["wind.seed=2"]).unwrap()).unwrap();
        assert!(std::rc::Rc::ptr_eq(&a, &b), "the seed built once");
        // Anything else is another seed, built from its own settings.
        let other = base.with_overrides(&["aero.strips=12"]).unwrap();
        let c = seed_of(&other).unwrap();
        assert!(!std::rc::Rc::ptr_eq(&a, &c));
        assert_eq!(
            c.aero.strips.n,
            Seed::from_config(&other).unwrap().aero.strips.n
        );
        assert_ne!(c.aero.strips.n, a.aero.strips.n);
        let d = seed_of(&base).unwrap();
        assert!(!std::rc::Rc::ptr_eq(&c, &d), "not the last one's");
        assert_eq!(d.aero.strips.n, a.aero.strips.n);
    }
}
