//! The variants and the library seeds judged: each physics variant flown
//! from rest and solved for its equilibrium, its length-free groups set
//! against the maples' range; every library seed predicted from its
//! morphology alone beside what was observed of it.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::flight::analysis::Outcome;
use crate::flight::sim::{simulate, NoObserver};
use crate::model::library::{LibrarySeed, Observed};
use crate::model::measured::{self, Envelope};
use crate::model::seed::Seed;
use crate::stability::steady;
use crate::table::json::Text;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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

/// The relative error of a prediction against a measurement.
pub fn relative_error(predicted: Option<f64>, measured: Option<f64>) -> Option<f64> {
    match (predicted, measured) {
        (Some(p), Some(m)) if m != 0.0 => Some(p / m - 1.0),
        _ => None,
    }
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
