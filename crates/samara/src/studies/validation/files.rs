//! The files of a validation folder: `validation.csv` and
//! `predictions.csv` (their columns and rows), each data set's
//! `dataset-<name>.csv`, and `validation.json` as one type
//! ([`ValidationFile`]) that [`write`] writes and [`read`] gives back to
//! the figures and the report page.

use super::judge::{relative_error, Judged, SeedComparison, SiDescent};
use crate::error::{Error, Result};
use crate::model::measured::{self, Envelope, Measured, GROUPS, QUANTITIES, SI_ROWS, TABLE_3_1};
use crate::table::json::Text;
use crate::table::{fmt_opt, Table};
use serde::{Deserialize, Serialize};
use std::path::Path;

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
