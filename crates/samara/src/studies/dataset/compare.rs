//! A data set's measured cases beside the model's predictions: the
//! case-by-case errors `samara predict` and `samara validate` print, their
//! medians, and the optimum of the curve each series of cases traces (for
//! Rabault et al. 2019: the radius of curvature of slowest descent at each
//! loading).

use super::{predict_rows, Calibration, DataSet, MeasuredCase, Prediction, RowCase};
use crate::error::Result;
use crate::table::json::Text;
use serde::{Deserialize, Serialize};

/// A data set's shipped cases beside the model with its shipped
/// calibration: what `samara validate` shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InSample {
    /// The data set's name.
    pub name: Text,
    /// Its title.
    pub title: Text,
    /// Its case columns.
    pub columns: Vec<Text>,
    /// The column of the curves' optimum ([`DataSet::along`]).
    pub along: usize,
    /// The column of the series ([`DataSet::series`]).
    pub series: usize,
    /// The figure's abscissa label.
    pub x_label: Text,
    /// Each case's abscissa.
    #[serde(deserialize_with = "crate::table::json::numbers")]
    pub x: Vec<f64>,
    /// The cases.
    pub cases: Vec<CaseError>,
    /// The optimum of each series.
    pub optima: Vec<Optimum>,
    /// Median `|error|` of descent and of rotation.
    #[serde(deserialize_with = "crate::table::json::pair")]
    pub median_errors: (f64, f64),
    /// The calibration used.
    pub calibration: Calibration,
}

/// The shipped cases of `ds` beside their predictions.
pub fn in_sample(ds: &DataSet) -> Result<InSample> {
    let measured = super::measured_cases(ds)?;
    let cal = (ds.calibration)();
    let cases = case_errors(ds, &measured, &cal)?;
    Ok(InSample {
        name: ds.name.into(),
        title: ds.title.into(),
        columns: ds.columns.iter().map(|c| Text::from(*c)).collect(),
        along: ds.along,
        series: ds.series,
        x_label: ds.curve_x_label.into(),
        x: cases.iter().map(|c| (ds.curve_x)(&c.values)).collect(),
        optima: optima(&cases, ds.along),
        median_errors: median_errors(&cases),
        cases,
        calibration: cal,
    })
}

/// One measured case beside its prediction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseError {
    /// The case values, in the data set's column order.
    #[serde(deserialize_with = "crate::table::json::numbers")]
    pub values: Vec<f64>,
    /// Measured mean descent speed [m/s].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub descent_measured: f64,
    /// Its flights' standard deviation [m/s].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub descent_sd: f64,
    /// Predicted [m/s] (NaN: none).
    #[serde(deserialize_with = "crate::table::json::number")]
    pub descent_predicted: f64,
    /// `predicted / measured − 1`.
    #[serde(deserialize_with = "crate::table::json::number")]
    pub descent_error: f64,
    /// Measured mean rotation frequency [Hz].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub rotation_measured: f64,
    /// Its flights' standard deviation [Hz].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub rotation_sd: f64,
    /// Predicted [Hz].
    #[serde(deserialize_with = "crate::table::json::number")]
    pub rotation_predicted: f64,
    /// `predicted / measured − 1`.
    #[serde(deserialize_with = "crate::table::json::number")]
    pub rotation_error: f64,
    /// The prediction's outcome.
    pub outcome: Text,
}

/// The cases beside predictions already made (in the same order).
pub fn errors_of(cases: &[MeasuredCase], preds: Vec<Prediction>) -> Vec<CaseError> {
    cases
        .iter()
        .zip(preds)
        .map(|(c, p)| CaseError {
            values: c.values.clone(),
            descent_measured: c.descent.0,
            descent_sd: c.descent.1,
            descent_predicted: p.descent_m_s,
            descent_error: p.descent_m_s / c.descent.0 - 1.0,
            rotation_measured: c.rotation.0,
            rotation_sd: c.rotation.1,
            rotation_predicted: p.rotation_hz,
            rotation_error: p.rotation_hz / c.rotation.0 - 1.0,
            outcome: p.outcome.into(),
        })
        .collect()
}

/// Predicts the cases with `cal` and sets them beside their measurements.
pub fn case_errors(
    ds: &DataSet,
    cases: &[MeasuredCase],
    cal: &Calibration,
) -> Result<Vec<CaseError>> {
    let rows: Vec<RowCase> = cases
        .iter()
        .map(|c| RowCase {
            values: c.values.clone(),
            record: Vec::new(),
        })
        .collect();
    Ok(errors_of(cases, predict_rows(ds, &rows, cal)?))
}

/// The median of the finite values (NaN when there are none).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median `|error|` of descent and of rotation.
pub fn median_errors(cases: &[CaseError]) -> (f64, f64) {
    (
        median(cases.iter().map(|c| c.descent_error.abs()).collect()),
        median(cases.iter().map(|c| c.rotation_error.abs()).collect()),
    )
}

/// Where one series of cases (the same values but in `along`) descends
/// slowest, measured and predicted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Optimum {
    /// The case values with the `along` column set to NaN: the series.
    #[serde(deserialize_with = "crate::table::json::numbers")]
    pub series: Vec<f64>,
    /// The `along` value of the slowest measured mean descent.
    #[serde(deserialize_with = "crate::table::json::number")]
    pub measured: f64,
    /// The `along` value of the slowest predicted descent (NaN: no case of
    /// the series was predicted).
    #[serde(deserialize_with = "crate::table::json::number")]
    pub predicted: f64,
    /// How many steps of the series' sorted `along` values apart the two
    /// are.
    pub steps_apart: usize,
}

/// The slowest descent of every series of cases that differ only in the
/// column `along` (Rabault et al.: the radius of curvature, column 1).
pub fn optima(cases: &[CaseError], along: usize) -> Vec<Optimum> {
    let key = |c: &CaseError| {
        let mut v = c.values.clone();
        v[along] = f64::NAN;
        v
    };
    let same = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
    };
    let mut series: Vec<Vec<f64>> = Vec::new();
    for c in cases {
        let k = key(c);
        if !series.iter().any(|s| same(s, &k)) {
            series.push(k);
        }
    }
    series
        .into_iter()
        .map(|s| {
            let mut members: Vec<&CaseError> = cases.iter().filter(|c| same(&key(c), &s)).collect();
            members.sort_by(|a, b| a.values[along].total_cmp(&b.values[along]));
            let slowest = |f: &dyn Fn(&CaseError) -> f64| {
                members
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| f(c).is_finite())
                    .min_by(|a, b| f(a.1).total_cmp(&f(b.1)))
                    .map(|(i, _)| i)
            };
            let m = slowest(&|c| c.descent_measured);
            let p = slowest(&|c| c.descent_predicted);
            let at = |i: Option<usize>| i.map_or(f64::NAN, |i| members[i].values[along]);
            Optimum {
                series: s,
                measured: at(m),
                predicted: at(p),
                steps_apart: match (m, p) {
                    (Some(a), Some(b)) => a.abs_diff(b),
                    _ => usize::MAX,
                },
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(r: f64, load: f64, measured: f64, predicted: f64) -> CaseError {
        CaseError {
            values: vec![0.0, r, load],
            descent_measured: measured,
            descent_sd: 0.0,
            descent_predicted: predicted,
            descent_error: predicted / measured - 1.0,
            rotation_measured: 1.0,
            rotation_sd: 0.0,
            rotation_predicted: 1.0,
            rotation_error: 0.0,
            outcome: "autorotating".into(),
        }
    }

    #[test]
    fn each_series_finds_its_own_slowest_case_and_the_steps_between() {
        let cases = vec![
            case(35.0, 1.0, 0.12, 0.10),
            case(20.0, 1.0, 0.11, 0.13),
            case(26.0, 1.0, 0.10, 0.12),
            case(26.0, 2.0, 0.20, 0.21),
            case(65.0, 2.0, 0.22, 0.19),
            case(20.0, 2.0, 0.21, f64::NAN),
        ];
        let o = optima(&cases, 1);
        assert_eq!(o.len(), 2);
        assert_eq!(
            (o[0].measured, o[0].predicted, o[0].steps_apart),
            (26.0, 35.0, 1)
        );
        assert_eq!(
            (o[1].measured, o[1].predicted, o[1].steps_apart),
            (26.0, 65.0, 1)
        );
        assert_eq!(o[1].series[2], 2.0);
        assert_eq!(median(vec![3.0, f64::NAN, 1.0, 2.0, 10.0]), 2.5);
    }
}
