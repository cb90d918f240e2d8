//! A data set's cases, measured beside predicted, as text: shared by
//! `samara predict` and `samara validate`.

use samara::studies::dataset::compare::{self, CaseError, Optimum};
use std::fmt::Write as _;

/// The case-by-case table and the median errors.
pub fn table(columns: &[&str], cases: &[CaseError]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  the data set's own flights, case by case ({}):",
        columns.join(", ")
    );
    let _ = writeln!(
        s,
        "    {:>26}  {:>17} {:>8} {:>7}  {:>15} {:>7} {:>7}",
        "case", "descent m/s", "model", "error", "rotation Hz", "model", "error"
    );
    let pct = |e: f64| {
        if e.is_finite() {
            format!("{:+.1}%", 100.0 * e)
        } else {
            "-".into()
        }
    };
    let val = |v: f64| {
        if v.is_finite() {
            format!("{v:.4}")
        } else {
            "-".into()
        }
    };
    for c in cases {
        let case = c
            .values
            .iter()
            .map(|v| samara::table::fmt_f64(*v))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "    {case:>26}  {:.4} ± {:.4} {:>8} {:>7}  {:.3} ± {:.3} {:>7} {:>7}",
            c.descent_measured,
            c.descent_sd,
            val(c.descent_predicted),
            pct(c.descent_error),
            c.rotation_measured,
            c.rotation_sd,
            val(c.rotation_predicted),
            pct(c.rotation_error)
        );
    }
    let (md, mr) = compare::median_errors(cases);
    let _ = writeln!(
        s,
        "  median |error|: descent {:.1} %, rotation {:.1} % over {} cases",
        100.0 * md,
        100.0 * mr,
        cases.len()
    );
    s
}

/// Where each series descends slowest, measured and predicted, in one
/// line: `along` is the column whose value is the optimum.
pub fn optima_line(along: &str, optima: &[Optimum]) -> String {
    let n = optima.len();
    // Each distinct value with how many series have it.
    let counted = |values: Vec<f64>| {
        let mut out: Vec<(f64, usize)> = Vec::new();
        for v in values {
            match out
                .iter_mut()
                .find(|o| o.0 == v || (o.0.is_nan() && v.is_nan()))
            {
                Some(o) => o.1 += 1,
                None => out.push((v, 1)),
            }
        }
        out.iter()
            .map(|(v, k)| {
                let v = if v.is_finite() {
                    samara::table::fmt_f64(*v)
                } else {
                    "none".into()
                };
                format!("{v} for {k}")
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let same = optima.iter().filter(|o| o.steps_apart == 0).count();
    let near = optima.iter().filter(|o| o.steps_apart <= 1).count();
    format!(
        "  slowest descent of each of {n} series at {along}: measured {}; predicted {} \
         (the same for {same}, within one step for {near})\n",
        counted(optima.iter().map(|o| o.measured).collect()),
        counted(optima.iter().map(|o| o.predicted).collect()),
    )
}
