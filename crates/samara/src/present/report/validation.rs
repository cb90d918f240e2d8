//! `report.html` of a validation folder (`samara validate`): the physics
//! variants on the length-free groups, the seeds of known morphology, the
//! measured table, and every data set of measured flights case by case.

use super::{esc, figures_html, number, page, write};
use crate::error::Result;
use crate::present::FigureInfo;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A fraction as a percentage to one decimal (`–` when missing).
fn pct1(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1}", 100.0 * x)
    } else {
        "–".to_string()
    }
}

/// A signed fraction as a percentage (`–` when missing).
fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1} %", 100.0 * x)
    } else {
        "–".to_string()
    }
}

/// Writes `report.html` for a validation folder (`samara validate`), from
/// the types that wrote its `validation.json`.
pub fn validation_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::studies::validation::read(dir)?;
    let n = |x: f64| number(Some(x));
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>samara validate: the model beside measured samaras, on a common basis</h1>\
         <p><code>{}</code></p>\
         <p>Steady flight from rest of each physics variant (docs/MODEL.md §11), judged on \
         the length-free groups λ, β, |θ| and w<sub>d</sub>Ω (§11.2) against the maples of \
         the thesis's Table 3.1. Their w<sub>d</sub> and Ω are shown but not judged: each \
         source used its own reference length (r<sub>t</sub>/c = λ w<sub>d</sub>/Ω in the last \
         table). A miss is the distance outside the maples' range (0 inside). Data: \
         <a href=\"validation.csv\">validation.csv</a>, \
         <a href=\"predictions.csv\">predictions.csv</a>.</p>",
        esc(&v.command)
    );
    let q = ["λ", "β [deg]", "|θ| [deg]", "w<sub>d</sub>Ω"];
    let _ = write!(
        b,
        "<table><tr><th>variant</th><th>outcome</th><th>w<sub>d</sub></th><th>Ω</th>"
    );
    for h in q {
        let _ = write!(b, "<th>{h}</th>");
    }
    let _ = writeln!(b, "<th>equilibrium</th><th>inside</th></tr>");
    for j in &v.variants {
        let _ = write!(
            b,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
            esc(&j.name),
            esc(&j.outcome),
            number(j.values.map(|x| x[0])),
            number(j.values.map(|x| x[1]))
        );
        for k in 0..4 {
            let miss = j.misses.map_or(0.0, |m| m[k]);
            let cell = match j.groups.map(|g| g[k]) {
                None => "–".to_string(),
                Some(g) if miss != 0.0 && !miss.is_nan() => {
                    format!("{} <small>({:+.3})</small>", n(g), miss)
                }
                Some(g) => n(g),
            };
            let _ = write!(b, "<td>{cell}</td>");
        }
        let _ = writeln!(
            b,
            "<td>{}</td><td>{}</td></tr>",
            esc(j.equilibrium.as_ref().map_or("none", |e| &e.stability)),
            if j.in_envelope { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        b,
        "</table><h2>Seeds of known morphology, predicted from it alone</h2>\
         <table><tr><th>seed</th><th>variant</th><th>outcome</th><th>w [m/s]</th>\
         <th>Ω [rad/s]</th><th>F</th><th>equilibrium (w [m/s], F)</th>\
         <th>measured w [m/s]</th><th>measured F</th><th>source</th></tr>"
    );
    for s in &v.seeds {
        for p in &s.predictions {
            let eqs = match &p.equilibrium {
                None => "none".to_string(),
                Some((e, stability)) => format!(
                    "{} ({}, {})",
                    esc(stability),
                    n(e.w_m_s),
                    n(e.descent_factor)
                ),
            };
            let m = s.measured.as_ref();
            let _ = writeln!(
                b,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&s.seed),
                esc(&p.variant),
                esc(&p.outcome),
                number(p.flight.map(|f| f.w_m_s)),
                number(p.flight.map(|f| f.omega_rad_s)),
                number(p.flight.map(|f| f.descent_factor)),
                eqs,
                number(m.and_then(|m| m.w_m_s)),
                number(m.and_then(|m| m.descent_factor)),
                esc(m.map_or("", |m| &m.source))
            );
        }
    }
    let _ = writeln!(
        b,
        "</table><h2>Measured</h2><table><tr><th>source</th><th>species</th><th>Re</th>\
         <th>w<sub>d</sub></th><th>Ω</th>"
    );
    for h in q {
        let _ = write!(b, "<th>{h}</th>");
    }
    let _ = writeln!(b, "<th>r<sub>t</sub>/c</th><th>how</th></tr>");
    for m in &v.measured {
        let (source, species, how) = m.about();
        let _ = write!(
            b,
            "<tr><td>{}</td><td><i>{}</i></td><td>{}</td>",
            esc(source),
            esc(species),
            number(m.re())
        );
        for x in m.values() {
            let _ = write!(b, "<td>{}</td>", number(x));
        }
        let _ = writeln!(b, "<td>{}</td></tr>", esc(how));
    }
    let _ = writeln!(b, "</table>");
    for d in &v.datasets {
        let _ = writeln!(
            b,
            "<h2>Data set {}: {}</h2><p>Every case predicted from its geometry with the \
             shipped calibration ({}); median |error| descent {} %, rotation {} %. Data: \
             <a href=\"dataset-{0}.csv\">dataset-{0}.csv</a>.</p>\
             <table><tr><th>case</th><th>descent measured [m/s]</th><th>model</th>\
             <th>error</th><th>rotation measured [Hz]</th><th>model</th><th>error</th></tr>",
            esc(&d.name),
            esc(&d.title),
            esc(&d
                .calibration
                .params
                .iter()
                .map(|(name, x, se)| format!("{name} = {} ± {}", n(*x), n(*se)))
                .collect::<Vec<_>>()
                .join(", ")),
            pct1(d.median_errors.0),
            pct1(d.median_errors.1)
        );
        for c in &d.cases {
            let case = c
                .values
                .iter()
                .map(|x| {
                    if x.is_finite() {
                        crate::table::fmt_f64(*x)
                    } else {
                        "–".into()
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(
                b,
                "<tr><td>{case}</td><td>{} ± {}</td><td>{}</td><td>{}</td><td>{} ± {}</td>\
                 <td>{}</td><td>{}</td></tr>",
                n(c.descent_measured),
                n(c.descent_sd),
                n(c.descent_predicted),
                pct(c.descent_error),
                n(c.rotation_measured),
                n(c.rotation_sd),
                n(c.rotation_predicted),
                pct(c.rotation_error)
            );
        }
        let _ = writeln!(b, "</table>");
    }
    let _ = writeln!(b, "<h2>Figures</h2>");
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara validate", &b))
}
