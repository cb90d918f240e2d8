//! The model judged against measured samaras on a common basis
//! (docs/MODEL.md §11.2): each physics variant is flown from rest and solved
//! for its equilibrium; its length-free groups `λ, β, |θ|, w_d Ω` are set
//! beside the maples of Table 3.1 (whose `w_d` and `Ω` rest on reference
//! lengths that differ from source to source, so are shown, not judged),
//! and every seed of the library is predicted from its morphology alone and
//! set beside what was observed of it, in SI and as the descent factor `F`.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::flight::analysis::Outcome;
use crate::flight::sim::{simulate, NoObserver};
use crate::model::library::{LibrarySeed, Observed};
use crate::model::measured::{self, Envelope, Measured, GROUPS, QUANTITIES, SI_ROWS, TABLE_3_1};
use crate::model::seed::Seed;
use crate::stability::steady;
use crate::table::json::Text;
use crate::table::{fmt_opt, Table};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One physics variant: a name, what it is, and the configuration.
#[derive(Debug, Clone)]
pub struct Variant {
    /// Short name.
    pub name: String,
    /// What differs from `thesis-geometry` (or the preset it is).
    pub about: String,
    /// The case.
    pub config: Config,
    /// The physics keys it sets on top of `thesis-geometry`, so that it can
    /// fly a measured seed too; `None` for a variant on the thesis's
    /// published inertia, which a measured seed does not have.
    pub physics: Option<Vec<String>>,
}

/// What `samara-plus` sets on top of `thesis-geometry`: every declared
/// term switch (`config::term_switches`) on, and the smooth polar.
fn plus() -> Vec<String> {
    crate::config::term_switches()
        .iter()
        .map(|t| t.set_on())
        .chain(std::iter::once(
            "aero.polar=\"dickinson1999-smooth\"".to_string(),
        ))
        .collect()
}

fn variant(name: &str, about: &str, preset: &str, sets: &[&str]) -> Result<Variant> {
    let mut o = vec![format!("preset={preset}")];
    o.extend(sets.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = o.iter().map(String::as_str).collect();
    let plus_sets = plus();
    let physics: Option<Vec<&str>> = match preset {
        "thesis-geometry" => Some(sets.to_vec()),
        "samara-plus" => Some(
            plus_sets
                .iter()
                .map(String::as_str)
                .chain(sets.iter().copied())
                .collect(),
        ),
        _ => None,
    };
    Ok(Variant {
        name: name.into(),
        about: about.into(),
        config: Config::default().with_overrides(&refs)?,
        physics: physics.map(|p| p.iter().map(|s| s.to_string()).collect()),
    })
}

/// The variants `samara validate` judges: the two thesis presets, each
/// optional term of MODEL §11 alone on the exact-inertia seed, all of them
/// (`samara-plus`, with and without tip loss), and the `samara-plus`
/// physics on the thesis's published inertia.
pub fn variants() -> Result<Vec<Variant>> {
    let mut v = vec![
        variant("thesis", "published inertia (Table 2.2)", "thesis", &[])?,
        variant("thesis-geometry", "exact inertia", "thesis-geometry", &[])?,
    ];
    // Each declared term alone on the exact-inertia seed.
    for t in crate::config::term_switches() {
        v.push(variant(
            &format!("+{}", t.name),
            &format!("thesis-geometry + {}", t.described()),
            "thesis-geometry",
            &[&t.set_on()],
        )?);
    }
    v.extend([
        variant(
            "+inflow, tip loss",
            "thesis-geometry + momentum inflow + aero.tip_loss",
            "thesis-geometry",
            &["aero.inflow=\"momentum\"", "aero.tip_loss=true"],
        )?,
        variant(
            "+smooth polar",
            "thesis-geometry + aero.polar = dickinson1999-smooth",
            "thesis-geometry",
            &["aero.polar=\"dickinson1999-smooth\""],
        )?,
        variant(
            "samara-plus",
            "all of the above but tip loss",
            "samara-plus",
            &[],
        )?,
        variant(
            "samara-plus, tip loss",
            "samara-plus + aero.tip_loss",
            "samara-plus",
            &["aero.tip_loss=true"],
        )?,
        variant(
            "thesis, full physics",
            "the samara-plus terms on the published inertia",
            "thesis",
            &plus().iter().map(String::as_str).collect::<Vec<_>>(),
        )?,
    ]);
    Ok(v)
}

/// The equilibrium of a variant.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EquilibriumVerdict {
    /// `"stable"` or `"unstable"`.
    pub stability: Text,
    /// `w_d, Ω, λ, β, |θ|` of the equilibrium.
    #[serde(deserialize_with = "crate::table::json::array")]
    pub values: [f64; 5],
}

/// How one variant flies.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Judged {
    /// Variant name.
    pub name: String,
    /// What it is.
    pub about: String,
    /// Outcome of the flight from rest.
    pub outcome: Text,
    /// Why not autorotating, when not.
    pub reason: Option<String>,
    /// Steady `w_d, Ω, λ, β, |θ|` of the flight, when autorotating.
    #[serde(deserialize_with = "crate::table::json::maybe_array")]
    pub values: Option<[f64; 5]>,
    /// Its length-free groups `λ, β, |θ|, w_d Ω` ([`GROUPS`]).
    #[serde(deserialize_with = "crate::table::json::maybe_array")]
    pub groups: Option<[f64; 4]>,
    /// Miss of each group from the maples' range (0 inside).
    #[serde(deserialize_with = "crate::table::json::maybe_array")]
    pub misses: Option<[f64; 4]>,
    /// Whether every group lies inside the maples' range.
    pub in_envelope: bool,
    /// The equilibrium near the flight's end, if one was found.
    pub equilibrium: Option<EquilibriumVerdict>,
}

struct Flown {
    outcome: &'static str,
    reason: Option<String>,
    values: Option<[f64; 5]>,
    equilibrium: Option<EquilibriumVerdict>,
}

/// Flies a case from rest and solves its equilibrium.
fn fly(cfg: &Config) -> Result<(Seed, Flown)> {
    let seed = Seed::from_config(cfg)?;
    let r = simulate(&seed, cfg, &mut NoObserver)?;
    let s = &r.summary;
    let values = match (s.outcome, &s.steady) {
        (Outcome::Autorotating, Some(st)) => {
            Some([st.w_d, st.omega, st.lambda, st.beta_deg, st.theta_deg.abs()])
        }
        _ => None,
    };
    let equilibrium = steady::solve_case(&seed, cfg, 30.0).ok().map(|eq| {
        let q = eq.quantities(&seed);
        let st = steady::stability(&seed, &eq);
        EquilibriumVerdict {
            stability: if st.stable { "stable" } else { "unstable" }.into(),
            values: [q.w_d, q.omega, q.lambda, q.beta_deg, q.theta_deg.abs()],
        }
    });
    let flown = Flown {
        outcome: s.outcome.as_str(),
        reason: s.reason.clone(),
        values,
        equilibrium,
    };
    Ok((seed, flown))
}

/// Flies and solves one variant.
pub fn judge(v: &Variant, env: &Envelope) -> Result<Judged> {
    let (_, f) = fly(&v.config)?;
    let groups = f
        .values
        .map(|x| measured::groups_of(&x.map(Some)).map(|g| g.unwrap_or(f64::NAN)));
    let misses = groups.map(|g| env.misses(&g.map(Some)).map(|m| m.unwrap_or(f64::NAN)));
    Ok(Judged {
        name: v.name.clone(),
        about: v.about.clone(),
        outcome: f.outcome.into(),
        reason: f.reason,
        values: f.values,
        groups,
        in_envelope: misses.is_some_and(|m| m.iter().all(|x| *x == 0.0)),
        misses,
        equilibrium: f.equilibrium,
    })
}

/// A steady descent of a library seed in SI with its descent factor.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct SiDescent {
    /// Descent speed [m/s].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub w_m_s: f64,
    /// Spin rate [rad/s].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub omega_rad_s: f64,
    /// Coning [deg].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub beta_deg: f64,
    /// Pitch magnitude [deg].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub theta_abs_deg: f64,
    /// Descent factor `F` with `L` the overall length, nut end to tip.
    #[serde(deserialize_with = "crate::table::json::number")]
    pub descent_factor: f64,
}

/// A library seed predicted under one physics variant, from its morphology
/// alone.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Prediction {
    /// Library seed.
    pub seed: String,
    /// Variant.
    pub variant: String,
    /// Outcome of the drop from rest.
    pub outcome: Text,
    /// Why not autorotating, when not.
    pub reason: Option<String>,
    /// The flight's steady descent, when it autorotates.
    pub flight: Option<SiDescent>,
    /// The equilibrium, when one was found, and its stability.
    pub equilibrium: Option<(SiDescent, Text)>,
}

fn si_of(seed: &Seed, cfg: &Config, v: &[f64; 5]) -> SiDescent {
    let u = cfg.units.clone().unwrap_or_default();
    SiDescent {
        w_m_s: v[0] * u.velocity_m_s(),
        omega_rad_s: v[1] * u.rate_rad_s(),
        beta_deg: v[3],
        theta_abs_deg: v[4],
        descent_factor: seed.descent_factor(v[0]),
    }
}

/// Predicts a library seed under a variant. It reads the seed's morphology
/// and nothing of what was observed of its flight.
pub fn predict(s: &LibrarySeed, v: &Variant) -> Result<Option<Prediction>> {
    let Some(physics) = &v.physics else {
        return Ok(None);
    };
    let cfg = s.config()?.with_overrides(physics)?;
    let (seed, f) = fly(&cfg)?;
    Ok(Some(Prediction {
        seed: s.name.into(),
        variant: v.name.clone(),
        outcome: f.outcome.into(),
        reason: f.reason,
        flight: f.values.map(|x| si_of(&seed, &cfg, &x)),
        equilibrium: f
            .equilibrium
            .map(|e| (si_of(&seed, &cfg, &e.values), e.stability)),
    }))
}

/// What was observed of a seed, with its descent factor.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Measurement {
    /// Source and how obtained.
    pub source: Text,
    /// Descent speed [m/s].
    pub w_m_s: Option<f64>,
    /// Spin rate [rad/s].
    pub omega_rad_s: Option<f64>,
    /// Coning [deg].
    pub beta_deg: Option<f64>,
    /// Pitch magnitude [deg].
    pub theta_deg: Option<f64>,
    /// `F` of the observed descent speed, with the seed's own `L` and weight.
    pub descent_factor: Option<f64>,
}

/// A library seed: its predictions under every variant that can fly it,
/// and what was observed, side by side.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SeedComparison {
    /// Library seed.
    pub seed: String,
    /// Species.
    pub species: String,
    /// What its morphology rests on.
    pub morphology: String,
    /// Observed, if anything was.
    pub measured: Option<Measurement>,
    /// One per variant that can fly a measured seed.
    pub predictions: Vec<Prediction>,
}

fn measurement(s: &LibrarySeed, o: &Observed) -> Result<Measurement> {
    let cfg = s.config()?;
    let seed = Seed::from_config(&cfg)?;
    let u = cfg.units.clone().unwrap_or_default();
    Ok(Measurement {
        source: o.source.into(),
        w_m_s: o.w_m_s,
        omega_rad_s: o.omega_rad_s,
        beta_deg: o.beta_deg,
        theta_deg: o.theta_deg,
        descent_factor: o.w_m_s.map(|w| seed.descent_factor(w / u.velocity_m_s())),
    })
}

/// Predicts every library seed under every variant that can fly it, in
/// parallel, and sets beside each what `observed` holds of it.
pub fn compare_library(
    seeds: &[LibrarySeed],
    vs: &[Variant],
    observed: &[Observed],
) -> Result<Vec<SeedComparison>> {
    seeds
        .iter()
        .map(|s| {
            let predictions: Vec<Prediction> = vs
                .par_iter()
                .map(|v| predict(s, v))
                .collect::<Result<Vec<_>>>()
                .map_err(|e| Error::Request(format!("seed {}: {e}", s.name)))?
                .into_iter()
                .flatten()
                .collect();
            let measured = observed
                .iter()
                .find(|o| o.seed == s.name)
                .map(|o| measurement(s, o))
                .transpose()?;
            Ok(SeedComparison {
                seed: s.name.into(),
                species: s.species.into(),
                morphology: s.morphology.into(),
                measured,
                predictions,
            })
        })
        .collect()
}

/// Judges every variant, in parallel; `progress(done, total)` after each.
pub fn judge_all(vs: &[Variant], progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Vec<Judged>> {
    let env = Envelope::maples();
    let done = std::sync::atomic::AtomicUsize::new(0);
    vs.par_iter()
        .map(|v| {
            let j = judge(v, &env).map_err(|e| Error::Request(format!("variant {}: {e}", v.name)));
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                vs.len(),
            );
            j
        })
        .collect()
}

/// Columns of `validation.csv`.
pub const VALIDATION_COLUMNS: &[&str] = &[
    "kind",
    "name",
    "source",
    "re",
    "w_d",
    "omega",
    "lambda",
    "beta_deg",
    "theta_abs_deg",
    "w_d_omega",
    "r_t_over_c",
    "outcome",
    "equilibrium",
    "in_envelope",
    "miss_lambda",
    "miss_beta_deg",
    "miss_theta_abs_deg",
    "miss_w_d_omega",
];

fn measured_row(m: &Measured, env: &Envelope) -> Vec<String> {
    let v = measured::values(m);
    let g = measured::groups(m);
    let miss = env.misses(&g);
    let mut row = vec![
        "measured".into(),
        m.species.to_string(),
        m.source.to_string(),
        fmt_opt(m.re),
    ];
    row.extend(v.iter().map(|x| fmt_opt(*x)));
    row.push(fmt_opt(g[3]));
    row.push(fmt_opt(measured::tip_over_reference(m)));
    row.push(String::new());
    row.push(String::new());
    row.push(miss.iter().all(|x| x.is_none_or(|d| d == 0.0)).to_string());
    row.extend(miss.iter().map(|x| fmt_opt(*x)));
    row
}

fn si_row(m: &measured::MeasuredSi, env: &Envelope) -> Vec<String> {
    let g = [
        None,
        Some(m.beta_deg),
        Some(m.theta_deg),
        Some(m.w_d_omega()),
    ];
    let miss = env.misses(&g);
    let mut row = vec![
        "measured".into(),
        m.species.to_string(),
        m.source.to_string(),
        String::new(),
        String::new(),
        String::new(),
        String::new(),
    ];
    row.extend([1, 2, 3].map(|k| fmt_opt(g[k])));
    row.extend([String::new(), String::new(), String::new()]);
    row.push(miss.iter().all(|x| x.is_none_or(|d| d == 0.0)).to_string());
    row.extend(miss.iter().map(|x| fmt_opt(*x)));
    row
}

fn judged_row(j: &Judged) -> Vec<String> {
    let mut row = vec![
        "model".into(),
        j.name.clone(),
        j.about.clone(),
        String::new(),
    ];
    let opt = |a: Option<[f64; 5]>, k: usize| fmt_opt(a.map(|x| x[k]));
    row.extend((0..5).map(|k| opt(j.values, k)));
    row.push(fmt_opt(j.groups.map(|g| g[3])));
    row.push(String::new());
    row.push(j.outcome.to_string());
    row.push(
        j.equilibrium
            .as_ref()
            .map_or("none", |e| &e.stability)
            .into(),
    );
    row.push(j.in_envelope.to_string());
    row.extend((0..4).map(|k| fmt_opt(j.misses.map(|m| m[k]))));
    row
}

/// Columns of `predictions.csv`.
pub const PREDICTION_COLUMNS: &[&str] = &[
    "seed",
    "variant",
    "outcome",
    "w_m_s",
    "omega_rad_s",
    "beta_deg",
    "theta_abs_deg",
    "descent_factor",
    "equilibrium",
    "eq_w_m_s",
    "eq_omega_rad_s",
    "eq_descent_factor",
    "measured_w_m_s",
    "measured_descent_factor",
    "error_w",
    "measured_source",
];

/// The relative error of a prediction against a measurement.
pub fn relative_error(predicted: Option<f64>, measured: Option<f64>) -> Option<f64> {
    match (predicted, measured) {
        (Some(p), Some(m)) if m != 0.0 => Some(p / m - 1.0),
        _ => None,
    }
}

fn prediction_rows(c: &SeedComparison) -> Vec<Vec<String>> {
    let mw = c.measured.as_ref().and_then(|m| m.w_m_s);
    let mf = c.measured.as_ref().and_then(|m| m.descent_factor);
    c.predictions
        .iter()
        .map(|p| {
            let f = |g: &dyn Fn(&SiDescent) -> f64| fmt_opt(p.flight.as_ref().map(g));
            let e =
                |g: &dyn Fn(&SiDescent) -> f64| fmt_opt(p.equilibrium.as_ref().map(|e| g(&e.0)));
            vec![
                c.seed.clone(),
                p.variant.clone(),
                p.outcome.to_string(),
                f(&|d| d.w_m_s),
                f(&|d| d.omega_rad_s),
                f(&|d| d.beta_deg),
                f(&|d| d.theta_abs_deg),
                f(&|d| d.descent_factor),
                p.equilibrium.as_ref().map_or("none", |e| &e.1).into(),
                e(&|d| d.w_m_s),
                e(&|d| d.omega_rad_s),
                e(&|d| d.descent_factor),
                fmt_opt(mw),
                fmt_opt(mf),
                fmt_opt(relative_error(p.flight.map(|d| d.w_m_s), mw)),
                c.measured.as_ref().map_or("", |m| &m.source).into(),
            ]
        })
        .collect()
}

/// `validation.json`, written by [`write`] and read back by the figures
/// and the report page ([`read`]): its fields are named here alone.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ValidationFile {
    /// The command that wrote it.
    pub command: String,
    /// What the variants are judged on.
    pub basis: Text,
    /// The steady quantities of a flight ([`QUANTITIES`]).
    pub quantities: Vec<Text>,
    /// The length-free groups judged ([`GROUPS`]).
    pub groups: Vec<Text>,
    /// The maples' range of each group.
    #[serde(deserialize_with = "crate::table::json::pairs")]
    pub envelope: Vec<(f64, f64)>,
    /// The measured samaras.
    pub measured: Vec<MeasuredRow>,
    /// The physics variants, flown and solved.
    pub variants: Vec<Judged>,
    /// The library seeds, predicted beside what was observed.
    pub seeds: Vec<SeedComparison>,
    /// The data sets of measured flights, case by case.
    pub datasets: Vec<crate::studies::dataset::compare::InSample>,
    /// Wall time [s].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub wall_s: f64,
}

/// Reads `validation.json` of the folder `dir`.
pub fn read(dir: &Path) -> Result<ValidationFile> {
    let path = dir.join("validation.json");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| {
        Error::Request(format!(
            "{}: {e}",
            crate::folder::public_paths(&path.display().to_string())
        ))
    })
}

/// A measured samara of `validation.json`: a row of the thesis's Table
/// 3.1 (in its source's own reference length), or one measured in SI.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum MeasuredRow {
    /// A row of Table 3.1.
    Table31 {
        /// Who measured it.
        source: Text,
        /// Species.
        species: Text,
        /// Reynolds number, when given.
        re: Option<f64>,
        /// `w_d` in the source's reference length.
        #[serde(deserialize_with = "crate::table::json::number")]
        w_d: f64,
        /// `Ω` in the same.
        #[serde(deserialize_with = "crate::table::json::number")]
        omega: f64,
        /// `λ`, when given.
        lambda: Option<f64>,
        /// Coning [deg].
        #[serde(deserialize_with = "crate::table::json::number")]
        beta_deg: f64,
        /// Pitch magnitude [deg], when given.
        theta_abs_deg: Option<f64>,
        /// `w_d Ω`.
        #[serde(deserialize_with = "crate::table::json::number")]
        w_d_omega: f64,
        /// `r_t/c = λ w_d/Ω`, when `λ` is given.
        r_t_over_c: Option<f64>,
        /// How it was obtained.
        how: Text,
        /// Whether it is a maple.
        maple: bool,
    },
    /// A samara measured in SI (no reference length).
    Si {
        /// Who measured it.
        source: Text,
        /// Species.
        species: Text,
        /// Descent speed [m/s].
        #[serde(deserialize_with = "crate::table::json::number")]
        w_m_s: f64,
        /// Spin rate [rad/s].
        #[serde(deserialize_with = "crate::table::json::number")]
        omega_rad_s: f64,
        /// Coning [deg].
        #[serde(deserialize_with = "crate::table::json::number")]
        beta_deg: f64,
        /// Pitch magnitude [deg].
        #[serde(deserialize_with = "crate::table::json::number")]
        theta_abs_deg: f64,
        /// `w Ω / g`.
        #[serde(deserialize_with = "crate::table::json::number")]
        w_d_omega: f64,
        /// How it was obtained.
        how: Text,
        /// Whether it is a maple.
        maple: bool,
    },
}

impl MeasuredRow {
    fn table_3_1(m: &Measured) -> MeasuredRow {
        MeasuredRow::Table31 {
            source: m.source.into(),
            species: m.species.into(),
            re: m.re,
            w_d: m.w_d,
            omega: m.omega,
            lambda: m.lambda,
            beta_deg: m.beta_deg,
            theta_abs_deg: m.theta_deg,
            w_d_omega: m.w_d * m.omega,
            r_t_over_c: measured::tip_over_reference(m),
            how: "Table 3.1 of the thesis (as printed there)".into(),
            maple: m.is_maple(),
        }
    }

    fn si(m: &measured::MeasuredSi) -> MeasuredRow {
        MeasuredRow::Si {
            source: m.source.into(),
            species: m.species.into(),
            w_m_s: m.w_m_s,
            omega_rad_s: m.omega_rad_s,
            beta_deg: m.beta_deg,
            theta_abs_deg: m.theta_deg,
            w_d_omega: m.w_d_omega(),
            how: "read from the source (SI; no reference length)".into(),
            maple: m.species.starts_with("Acer "),
        }
    }

    /// Who measured it, the species, and how it was obtained.
    pub fn about(&self) -> (&str, &str, &str) {
        match self {
            MeasuredRow::Table31 {
                source,
                species,
                how,
                ..
            }
            | MeasuredRow::Si {
                source,
                species,
                how,
                ..
            } => (source, species, how),
        }
    }

    /// Whether it is a maple.
    pub fn maple(&self) -> bool {
        match self {
            MeasuredRow::Table31 { maple, .. } | MeasuredRow::Si { maple, .. } => *maple,
        }
    }

    /// Its Reynolds number, when given.
    pub fn re(&self) -> Option<f64> {
        match self {
            MeasuredRow::Table31 { re, .. } => *re,
            MeasuredRow::Si { .. } => None,
        }
    }

    /// `w_d, Ω, λ, β, |θ|, w_d Ω, r_t/c`: `w_d`, `Ω` and `r_t/c` in the
    /// source's own reference length (none of them, nor `λ`, for a seed
    /// measured in SI).
    pub fn values(&self) -> [Option<f64>; 7] {
        match self {
            MeasuredRow::Table31 {
                w_d,
                omega,
                lambda,
                beta_deg,
                theta_abs_deg,
                w_d_omega,
                r_t_over_c,
                ..
            } => [
                Some(*w_d),
                Some(*omega),
                *lambda,
                Some(*beta_deg),
                *theta_abs_deg,
                Some(*w_d_omega),
                *r_t_over_c,
            ],
            MeasuredRow::Si {
                beta_deg,
                theta_abs_deg,
                w_d_omega,
                ..
            } => [
                None,
                None,
                None,
                Some(*beta_deg),
                Some(*theta_abs_deg),
                Some(*w_d_omega),
                None,
            ],
        }
    }
}

/// Writes `validation.csv`, `predictions.csv` and `validation.json` into
/// `dir`.
pub fn write(
    dir: &Path,
    judged: &[Judged],
    seeds: &[SeedComparison],
    datasets: &[crate::studies::dataset::compare::InSample],
    command: &str,
    wall_s: f64,
) -> Result<()> {
    for d in datasets {
        write_dataset(dir, d)?;
    }
    let env = Envelope::maples();
    let mut rows: Vec<Vec<String>> = TABLE_3_1.iter().map(|m| measured_row(m, &env)).collect();
    rows.extend(SI_ROWS.iter().map(|m| si_row(m, &env)));
    rows.extend(judged.iter().map(judged_row));
    Table {
        header: VALIDATION_COLUMNS.iter().map(|s| s.to_string()).collect(),
        rows,
    }
    .write(&dir.join("validation.csv"))?;
    Table {
        header: PREDICTION_COLUMNS.iter().map(|s| s.to_string()).collect(),
        rows: seeds.iter().flat_map(prediction_rows).collect(),
    }
    .write(&dir.join("predictions.csv"))?;
    let file = ValidationFile {
        command: command.to_string(),
        basis: "length-free groups (MODEL 11.2); w_d and omega are in each source's own reference length and are not judged".into(),
        quantities: QUANTITIES.iter().map(|q| Text::from(*q)).collect(),
        groups: GROUPS.iter().map(|g| Text::from(*g)).collect(),
        envelope: env.ranges.to_vec(),
        measured: TABLE_3_1
            .iter()
            .map(MeasuredRow::table_3_1)
            .chain(SI_ROWS.iter().map(MeasuredRow::si))
            .collect(),
        variants: judged.to_vec(),
        seeds: seeds.to_vec(),
        datasets: datasets.to_vec(),
        wall_s,
    };
    // Through a JSON value, whose keys are sorted: the file's layout.
    let v = serde_json::to_value(&file).expect("json");
    let path = dir.join("validation.json");
    crate::folder::write_file(
        &path,
        serde_json::to_string_pretty(&v).expect("json") + "\n",
    )
}

/// `dataset-<name>.csv`: a data set's cases, measured beside predicted.
fn write_dataset(dir: &Path, d: &crate::studies::dataset::compare::InSample) -> Result<()> {
    let num = |v: f64| {
        if v.is_finite() {
            crate::table::fmt_f64(v)
        } else {
            String::new()
        }
    };
    let mut header: Vec<String> = d.columns.iter().map(|c| c.to_string()).collect();
    header.extend(
        [
            "x",
            "descent_measured_m_s",
            "descent_sd_m_s",
            "descent_predicted_m_s",
            "descent_error",
            "rotation_measured_hz",
            "rotation_sd_hz",
            "rotation_predicted_hz",
            "rotation_error",
            "outcome",
        ]
        .map(String::from),
    );
    let rows = d
        .cases
        .iter()
        .zip(&d.x)
        .map(|(c, x)| {
            let mut r: Vec<String> = c.values.iter().map(|v| num(*v)).collect();
            r.extend(
                [
                    *x,
                    c.descent_measured,
                    c.descent_sd,
                    c.descent_predicted,
                    c.descent_error,
                    c.rotation_measured,
                    c.rotation_sd,
                    c.rotation_predicted,
                    c.rotation_error,
                ]
                .map(num),
            );
            r.push(c.outcome.to_string());
            r
        })
        .collect();
    Table { header, rows }.write(&dir.join(format!("dataset-{}.csv", d.name)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::library;

    #[test]
    fn a_prediction_does_not_read_what_was_observed() {
        // The check: the same predictions with the flight data
        // removed from the library.
        let vs: Vec<Variant> = variants()
            .unwrap()
            .into_iter()
            .filter(|v| v.name == "thesis-geometry")
            .collect();
        let with = compare_library(&library::SEEDS, &vs, &library::OBSERVED).unwrap();
        let without = compare_library(&library::SEEDS, &vs, &[]).unwrap();
        assert_eq!(with.len(), library::SEEDS.len());
        for (a, b) in with.iter().zip(&without) {
            assert_eq!(a.predictions, b.predictions);
            assert!(b.measured.is_none());
        }
        assert!(with[0].measured.is_some());
    }

    #[test]
    fn variants_on_the_published_inertia_do_not_fly_a_measured_seed() {
        let vs = variants().unwrap();
        let s = &library::SEEDS[0];
        for v in vs.iter().filter(|v| v.config.preset == "thesis") {
            assert!(v.physics.is_none(), "{}", v.name);
            assert!(predict(s, v).unwrap().is_none());
        }
        // samara-plus on a measured seed is its own physics keys.
        let plus = vs.iter().find(|v| v.name == "samara-plus").unwrap();
        let cfg = s
            .config()
            .unwrap()
            .with_overrides(plus.physics.as_ref().unwrap())
            .unwrap();
        let want = Config::preset("samara-plus").unwrap();
        assert_eq!(cfg.aero, want.aero);
        assert!(cfg.measured.is_some());
    }

    #[test]
    fn relative_errors_are_against_the_measurement() {
        assert_eq!(relative_error(Some(1.5), Some(1.0)), Some(0.5));
        assert_eq!(relative_error(None, Some(1.0)), None);
        assert_eq!(relative_error(Some(1.0), None), None);
    }
}
