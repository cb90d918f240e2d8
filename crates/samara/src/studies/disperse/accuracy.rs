//! How accurately an ensemble's flights are integrated: the fast
//! settings, their measured error budget against the reference, and the
//! case's own values to fly a diverged flight again with.

use crate::config::Config;
use crate::error::{Error, Result};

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
