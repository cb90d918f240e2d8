//! `report.html` of a validation folder (`samara validate`): the physics
//! variants on the length-free groups, the seeds of known morphology, the
//! measured table, and every data set of measured flights case by case.

use super::{esc, figures_html, num, page, write};
use crate::error::Result;
use crate::present::FigureInfo;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A fraction as a percentage to one decimal (`–` when missing).
fn pct1(v: &serde_json::Value) -> String {
    v.as_f64()
        .filter(|x| x.is_finite())
        .map_or("–".to_string(), |x| format!("{:.1}", 100.0 * x))
}

/// Writes `report.html` for a validation folder (`samara validate`).
pub fn validation_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("validation.json"))?;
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
        esc(v["command"].as_str().unwrap_or(""))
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
    for j in v["variants"].as_array().cloned().unwrap_or_default() {
        let _ = write!(
            b,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
            esc(j["name"].as_str().unwrap_or("")),
            esc(j["outcome"].as_str().unwrap_or("")),
            num(&j["values"][0]),
            num(&j["values"][1])
        );
        for k in 0..4 {
            let val = &j["groups"][k];
            let miss = j["misses"][k].as_f64().unwrap_or(0.0);
            let cell = if val.is_null() {
                "–".to_string()
            } else if miss != 0.0 {
                format!("{} <small>({:+.3})</small>", num(val), miss)
            } else {
                num(val)
            };
            let _ = write!(b, "<td>{cell}</td>");
        }
        let _ = writeln!(
            b,
            "<td>{}</td><td>{}</td></tr>",
            esc(j["equilibrium"]["stability"].as_str().unwrap_or("none")),
            if j["in_envelope"].as_bool() == Some(true) {
                "yes"
            } else {
                "no"
            }
        );
    }
    let _ = writeln!(
        b,
        "</table><h2>Seeds of known morphology, predicted from it alone</h2>\
         <table><tr><th>seed</th><th>variant</th><th>outcome</th><th>w [m/s]</th>\
         <th>Ω [rad/s]</th><th>F</th><th>equilibrium (w [m/s], F)</th>\
         <th>measured w [m/s]</th><th>measured F</th><th>source</th></tr>"
    );
    for s in v["seeds"].as_array().cloned().unwrap_or_default() {
        for p in s["predictions"].as_array().cloned().unwrap_or_default() {
            let eq = &p["equilibrium"];
            let eqs = if eq.is_null() {
                "none".to_string()
            } else {
                format!(
                    "{} ({}, {})",
                    esc(eq[1].as_str().unwrap_or("")),
                    num(&eq[0]["w_m_s"]),
                    num(&eq[0]["descent_factor"])
                )
            };
            let _ = writeln!(
                b,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(s["seed"].as_str().unwrap_or("")),
                esc(p["variant"].as_str().unwrap_or("")),
                esc(p["outcome"].as_str().unwrap_or("")),
                num(&p["flight"]["w_m_s"]),
                num(&p["flight"]["omega_rad_s"]),
                num(&p["flight"]["descent_factor"]),
                eqs,
                num(&s["measured"]["w_m_s"]),
                num(&s["measured"]["descent_factor"]),
                esc(s["measured"]["source"].as_str().unwrap_or(""))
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
    for m in v["measured"].as_array().cloned().unwrap_or_default() {
        let _ = write!(
            b,
            "<tr><td>{}</td><td><i>{}</i></td><td>{}</td>",
            esc(m["source"].as_str().unwrap_or("")),
            esc(m["species"].as_str().unwrap_or("")),
            num(&m["re"])
        );
        for k in [
            "w_d",
            "omega",
            "lambda",
            "beta_deg",
            "theta_abs_deg",
            "w_d_omega",
            "r_t_over_c",
        ] {
            let _ = write!(b, "<td>{}</td>", num(&m[k]));
        }
        let _ = writeln!(b, "<td>{}</td></tr>", esc(m["how"].as_str().unwrap_or("")));
    }
    let _ = writeln!(b, "</table>");
    for d in v["datasets"].as_array().cloned().unwrap_or_default() {
        let name = d["name"].as_str().unwrap_or("");
        let _ = writeln!(
            b,
            "<h2>Data set {}: {}</h2><p>Every case predicted from its geometry with the \
             shipped calibration ({}); median |error| descent {} %, rotation {} %. Data: \
             <a href=\"dataset-{0}.csv\">dataset-{0}.csv</a>.</p>\
             <table><tr><th>case</th><th>descent measured [m/s]</th><th>model</th>\
             <th>error</th><th>rotation measured [Hz]</th><th>model</th><th>error</th></tr>",
            esc(name),
            esc(d["title"].as_str().unwrap_or("")),
            esc(&d["calibration"]["params"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .iter()
                .map(|p| format!(
                    "{} = {} ± {}",
                    p[0].as_str().unwrap_or(""),
                    num(&p[1]),
                    num(&p[2])
                ))
                .collect::<Vec<_>>()
                .join(", ")),
            pct1(&d["median_errors"][0]),
            pct1(&d["median_errors"][1])
        );
        for c in d["cases"].as_array().cloned().unwrap_or_default() {
            let case = c["values"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .iter()
                .map(|x| x.as_f64().map_or("–".into(), crate::table::fmt_f64))
                .collect::<Vec<_>>()
                .join(", ");
            let pct = |e: &serde_json::Value| {
                e.as_f64()
                    .filter(|x| x.is_finite())
                    .map_or("–".to_string(), |x| format!("{:+.1} %", 100.0 * x))
            };
            let _ = writeln!(
                b,
                "<tr><td>{case}</td><td>{} ± {}</td><td>{}</td><td>{}</td><td>{} ± {}</td>\
                 <td>{}</td><td>{}</td></tr>",
                num(&c["descent_measured"]),
                num(&c["descent_sd"]),
                num(&c["descent_predicted"]),
                pct(&c["descent_error"]),
                num(&c["rotation_measured"]),
                num(&c["rotation_sd"]),
                num(&c["rotation_predicted"]),
                pct(&c["rotation_error"])
            );
        }
        let _ = writeln!(b, "</table>");
    }
    let _ = writeln!(b, "<h2>Figures</h2>");
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara validate", &b))
}
