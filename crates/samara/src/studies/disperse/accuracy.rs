//! How accurately an ensemble's flights are integrated: the fast
//! settings, their measured error budget against the reference, and the
//! case's own values to fly a diverged flight again with.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::table::fmt_f64;

/// How accurately an ensemble's flights are integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Accuracy {
    /// [`FAST_SETTINGS`] on every key the case leaves at its default: the
    /// landings of the reference within [`FAST_BUDGET`] at a twentieth of
    /// the cost (a flight that diverges with them is flown again without).
    #[default]
    Fast,
    /// The case's own integrator and strips (by default those of
    /// `samara run`: AB4 at `dt = 0.01`, 100 midpoint strips).
    Reference,
}

/// What [`Accuracy::Fast`] sets, where the case keeps the default (the
/// strips only on the parametric seed): RK4 at the step [`fast_step`]
/// (written here at its largest), 8 strips of the Gauss rule (16 load
/// points, within 0.012 c of the converged strip integral on a flight
/// from 500 c). RK4 is
/// stable at steps where AB4 is not (AB4 diverges beyond `dt = 0.04` on
/// the thesis seed), and four right-hand sides a quarter of a time unit
/// apart cost less than AB4's twenty-five.
///
/// Once the seed has spun [`FAST_LATE_AFTER_REVOLUTIONS`] revolutions of
/// its steady spin, the step grows to [`fast_late_step`] (at most 0.3, at
/// least 6 steps a revolution): the flights' outcomes are settled in the
/// first revolutions after the release, where 0.3 throughout changes 16
/// in 10⁴ of them and 0.3 after the first 16 revolutions one
/// (`docs/PERFORMANCE.md`). A seed with no steady autorotation keeps `dt`.
pub const FAST_SETTINGS: &[(&str, &str)] = &[
    ("integrator.method", "\"rk4\""),
    ("integrator.dt", "0.25"),
    ("integrator.late_dt", "0.3"),
    // Written here as for the thesis seed; set from the case's own spin.
    ("integrator.late_from", "28.4"),
    ("aero.strip_rule", "\"gauss\""),
    ("aero.strips", "8"),
];

/// Largest step of the fast accuracy once the spin has settled.
pub const FAST_LATE_MAX_STEP: f64 = 0.3;

/// Fewest late steps a revolution of the steady spin.
pub const FAST_LATE_STEPS_PER_REVOLUTION: f64 = 6.0;

/// Revolutions of the steady spin after which the fast step grows.
pub const FAST_LATE_AFTER_REVOLUTIONS: f64 = 16.0;

/// The fast accuracy's late step and when it takes over, for a case
/// spinning at `omega` in its steady autorotation (the step rounded down
/// to a thousandth, the time up to a tenth); none without one.
pub fn fast_late_step(omega: Option<f64>) -> Option<(f64, f64)> {
    let w = omega.filter(|w| w.is_finite() && *w > 0.0)?;
    let period = std::f64::consts::TAU / w;
    let dt = FAST_LATE_MAX_STEP.min(period / FAST_LATE_STEPS_PER_REVOLUTION);
    Some((
        (dt * 1000.0).floor() / 1000.0,
        (FAST_LATE_AFTER_REVOLUTIONS * period * 10.0).ceil() / 10.0,
    ))
}

/// What the fast accuracy gives where seeds tumble (no steady
/// autorotation), measured flight by flight against the reference: the
/// median and 99th percentile of `|Δr|/r` on 300 flights of
/// `thesis-geometry` from 200 c in the log wind with gusts (`u* = 0.55`),
/// 1 in 300 with another outcome. A tumbling flight is chaotic, so no step
/// holds it to the budget of an autorotating one; the old fast accuracy
/// (AB4 at `dt = 0.04`, 16 Gauss strips) gave 1.7e-4 and 9.5e-3 there,
/// with 4 in 300 of another outcome.
pub const FAST_TUMBLING: [f64; 2] = [7.5e-4, 6.5e-2];

/// Largest step of the fast accuracy [sqrt(c/g)].
pub const FAST_MAX_STEP: f64 = 0.25;

/// Fewest fast steps a revolution of the case's steady spin.
pub const FAST_STEPS_PER_REVOLUTION: f64 = 7.0;

/// The fast step for a case spinning at `omega` in its steady
/// autorotation (none: [`FAST_MAX_STEP`]): at least
/// [`FAST_STEPS_PER_REVOLUTION`] a revolution, so that a seed spinning
/// faster than the thesis's (a revolution in 1.8) keeps its resolution.
pub fn fast_step(omega: Option<f64>) -> f64 {
    match omega.filter(|w| w.is_finite() && *w > 0.0) {
        Some(w) => FAST_MAX_STEP.min(std::f64::consts::TAU / (FAST_STEPS_PER_REVOLUTION * w)),
        None => FAST_MAX_STEP,
    }
}

/// The case's steady autorotation in still air (the wind and the release
/// take no part in it).
pub fn steady_in_still_air(cfg: &Config) -> Result<crate::stability::steady::Quantities> {
    let still = Config {
        wind: Default::default(),
        release: Default::default(),
        ..cfg.clone()
    };
    let seed = crate::model::seed::Seed::from_config(&still)?;
    let eq = crate::stability::steady::solve_case(&seed, &still, 30.0)?;
    Ok(eq.quantities(&seed))
}

/// The case's steady spin `Ω`, if it has a steady autorotation.
pub fn steady_spin(cfg: &Config) -> Option<f64> {
    steady_in_still_air(cfg).ok().map(|q| q.omega.abs())
}

/// The fast ensemble's measured agreement with the reference, flight by
/// flight on the same draws (`docs/PERFORMANCE.md`: twice 10 000 flights
/// from 500 c in a log wind, `u* = 0.55`, with Ornstein–Uhlenbeck gusts,
/// flights 0–9 999 and 10 000–19 999; the larger of the two of each): the
/// median and 99th percentile of `|Δr|/r`, the share of flights with
/// another outcome (7 of the 20 000), and the largest change of the mean,
/// 90th and 99th percentile distance.
pub const FAST_BUDGET: [f64; 4] = [
    FAST_BUDGET_MEDIAN,
    FAST_BUDGET_P99,
    3.5e-4,
    FAST_BUDGET_KERNEL,
];
const FAST_BUDGET_MEDIAN: f64 = 4.9e-4;
const FAST_BUDGET_P99: f64 = 3.3e-3;
const FAST_BUDGET_KERNEL: f64 = 4.8e-4;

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

    pub(super) fn reference() -> Accuracy {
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
        // The step from the case's spin; a case that keeps its own step
        // (or holds the fast settings already) is judged at that step.
        let (dt, late) = if step {
            let spin = steady_spin(cfg);
            (fast_step(spin), fast_late_step(spin))
        } else {
            let i = &cfg.integrator;
            (i.dt, (i.late_dt > 0.0).then_some((i.late_dt, i.late_from)))
        };
        let steps = FastSteps {
            dt: fmt_f64(dt),
            late: late.map(|(d, from)| (fmt_f64(d), fmt_f64(from))),
        };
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
            .filter_map(|(k, v)| steps.value(k, v))
            .collect();
        let flown = cfg.with_overrides(&sets)?;
        // A case that holds the fast settings already (an ensemble's own
        // record, planned again by `samara merge`) is flown at them too.
        let all: Vec<String> = FAST_SETTINGS
            .iter()
            .filter_map(|(k, v)| steps.value(k, v))
            .collect();
        if sets.is_empty() && cfg.with_overrides(&all)? == *cfg {
            return Ok((flown, all));
        }
        Ok((flown, sets))
    }
}

/// The steps the fast accuracy flies a case at, written as they are set.
struct FastSteps {
    dt: String,
    /// The late step and when it takes over (none: `dt` throughout).
    late: Option<(String, String)>,
}

impl FastSteps {
    /// `KEY=VALUE` of a fast setting at these steps; none for the late
    /// step of a case that keeps `dt` throughout.
    fn value(&self, key: &str, value: &str) -> Option<String> {
        Some(match key {
            "integrator.dt" => format!("{key}={}", self.dt),
            "integrator.late_dt" => format!("{key}={}", self.late.as_ref()?.0),
            "integrator.late_from" => format!("{key}={}", self.late.as_ref()?.1),
            _ => format!("{key}={value}"),
        })
    }
}

/// The values `cfg` has of the keys that `sets` (`KEY=VALUE`) change, as
/// `KEY=VALUE` to set them back.
pub(super) fn own_values(cfg: &Config, sets: &[String]) -> Vec<String> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_step_keeps_seven_steps_a_revolution() {
        assert_eq!(fast_step(None), FAST_MAX_STEP);
        assert_eq!(fast_step(Some(1.0)), FAST_MAX_STEP);
        assert_eq!(fast_step(Some(f64::NAN)), FAST_MAX_STEP);
        let w = 10.0;
        let dt = fast_step(Some(w));
        assert!(
            (std::f64::consts::TAU / (w * dt) - 7.0).abs() < 1e-12,
            "{dt}"
        );
    }

    #[test]
    fn the_late_step_keeps_six_steps_a_revolution_after_sixteen() {
        assert_eq!(fast_late_step(None), None);
        assert_eq!(fast_late_step(Some(0.0)), None);
        assert_eq!(fast_late_step(Some(f64::INFINITY)), None);
        for w in [0.5, 3.55, 10.0, 40.0] {
            let (dt, from) = fast_late_step(Some(w)).unwrap();
            let period = std::f64::consts::TAU / w;
            assert!(dt <= FAST_LATE_MAX_STEP && period / dt >= 6.0, "{w}: {dt}");
            assert!(
                dt > FAST_LATE_MAX_STEP.min(period / 6.0) - 1e-3,
                "{w}: {dt}"
            );
            assert!(
                from >= 16.0 * period && from < 16.0 * period + 0.1,
                "{w}: {from}"
            );
        }
        // Near the thesis seed's spin (a revolution in 1.77).
        assert_eq!(fast_late_step(Some(3.55)), Some((0.294, 28.4)));
    }
}
