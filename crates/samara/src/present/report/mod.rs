//! `report.html`: one self-contained page per run or sweep folder — the
//! summary, the comparison with the thesis where it applies, and every
//! figure inlined as SVG. No network, no scripts, no external fonts.

use crate::error::{Error, Result};
use crate::present::FigureInfo;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

mod validation;
pub use validation::validation_report;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222}\
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 10px;text-align:right}\
th{background:#f4f4f4}td:first-child,th:first-child{text-align:left}\
figure{margin:1.5em 0}figure svg{max-width:100%;height:auto;border:1px solid #eee}\
figcaption{color:#555;font-size:.9em}pre{background:#f7f7f7;padding:1em;overflow:auto;font-size:.85em}\
.ok{color:#1a7f37}.bad{color:#b42318}";

fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{}</title><style>{STYLE}</style></head><body>\n{body}\n</body></html>\n",
        esc(title)
    )
}

fn inline_svg(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    // An XML declaration is not allowed inside HTML.
    let start = text.find("<svg").unwrap_or(0);
    Ok(text[start..].to_string())
}

fn figures_html(dir: &Path, figs: &[FigureInfo]) -> Result<String> {
    let mut s = String::new();
    for f in figs {
        let svg = inline_svg(&dir.join(format!("{}.svg", f.name)))?;
        let _ = writeln!(
            s,
            "<figure id=\"fig-{}\">{svg}<figcaption>{} (<a href=\"{}.png\">PNG</a>, <a href=\"{}.svg\">SVG</a>)</figcaption></figure>",
            esc(&f.name),
            esc(&f.caption),
            esc(&f.name),
            esc(&f.name)
        );
    }
    Ok(s)
}

fn num(v: &serde_json::Value) -> String {
    number(v.as_f64())
}

/// A number of a page: four decimals, or four significant figures in
/// scientific notation when large or small; `–` when missing (JSON's
/// `null`, or NaN as it is read back).
fn number(x: Option<f64>) -> String {
    match x.filter(|x| x.is_finite()) {
        Some(x) if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 1e-3) => format!("{x:.4e}"),
        Some(x) => format!("{x:.4}"),
        None => "–".into(),
    }
}

fn write(dir: &Path, html: &str) -> Result<PathBuf> {
    let path = dir.join("report.html");
    crate::folder::write_file(&path, html)?;
    Ok(path)
}

/// Writes `report.html` for a run folder.
pub fn run_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let sp = dir.join("summary.json");
    let text = std::fs::read_to_string(&sp).map_err(|e| Error::io(&sp, e))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::Request(format!("{}: {e}", sp.display())))?;
    let mut b = String::new();
    let case = v["case"].as_str().unwrap_or("run");
    let _ = writeln!(b, "<h1>samara run: {}</h1>", esc(case));
    if dir.join("flight.html").exists() {
        let _ = writeln!(
            b,
            "<p><a href=\"flight.html\"><b>Watch it fly</b></a>: the 3-D viewer of this run \
             (flight.html, opens offline).</p>"
        );
    }
    let outcome = v["outcome"].as_str().unwrap_or("?");
    let class = if outcome == "autorotating" {
        "ok"
    } else {
        "bad"
    };
    let regime = v["regime"]
        .as_str()
        .map(|r| format!(" ({r})"))
        .unwrap_or_default();
    let _ = writeln!(
        b,
        "<p>Preset <b>{}</b>. Outcome: <b class=\"{class}\">{}{}</b>.",
        esc(v["preset"].as_str().unwrap_or("")),
        esc(&outcome.replace('_', " ")),
        esc(&regime)
    );
    if let Some(r) = v["reason"].as_str() {
        let _ = write!(b, " {}.", esc(r));
    }
    if let Some(e) = v["early_stop"].as_str() {
        let _ = write!(b, " Stopped early: {}.", esc(e));
    }
    let _ = writeln!(
        b,
        " Simulated to t = {} ({} revolutions) with {} in {} s.</p>",
        num(&v["t_final"]),
        num(&v["revolutions"]),
        esc(v["timing"]["method"].as_str().unwrap_or("")),
        num(&v["timing"]["wall_s"])
    );
    let st = &v["steady"];
    if st.is_object() {
        let _ = writeln!(
            b,
            "<h2>Steady autorotation (average over the last revolution)</h2><table>"
        );
        let comps = v["comparisons"].as_array().cloned().unwrap_or_default();
        let _ = write!(b, "<tr><th>quantity</th><th>samara</th>");
        for c in &comps {
            let _ = write!(
                b,
                "<th>{}</th><th>difference</th>",
                esc(c["source"].as_str().unwrap_or(""))
            );
        }
        let _ = writeln!(b, "</tr>");
        for (k, label) in [
            ("w_d", "descent speed w_d [sqrt(g c)]"),
            ("omega", "spin Ω [sqrt(g/c)]"),
            ("lambda", "tip speed ratio λ"),
            ("beta_deg", "coning β [deg]"),
            ("theta_deg", "pitch θ [deg]"),
            ("r_gyration", "radius of gyration R_g [c]"),
        ] {
            let _ = write!(b, "<tr><td>{label}</td><td>{}</td>", num(&st[k]));
            for c in &comps {
                let _ = write!(
                    b,
                    "<td>{}</td><td>{}</td>",
                    num(&c[k]["reference"]),
                    num(&c[k]["difference"])
                );
            }
            let _ = writeln!(b, "</tr>");
        }
        let _ = writeln!(b, "</table>");
        let a = &v["amplitude"];
        let _ = writeln!(
            b,
            "<p>Peak-to-peak over the judged window: w_d {}, Ω {}, β {}°, θ {}°.</p>",
            num(&a["w_d"]),
            num(&a["omega"]),
            num(&a["beta_deg"]),
            num(&a["theta_deg"])
        );
        if let Some(si) = v["si"]["steady"].as_object() {
            let _ = writeln!(
                b,
                "<p>SI: descent {} m/s, spin {} rev/s.</p>",
                num(&si["w_d_m_s"]),
                num(&si["omega_rev_s"])
            );
        }
    } else {
        let _ = writeln!(
            b,
            "<p>No steady values: a seed that does not autorotate has no physical steady state in this model \
             (its descent speed in a span-vertical fall would not be physical).</p>"
        );
    }
    let m = &v["mass"];
    let _ = writeln!(
        b,
        "<h2>Mass properties</h2><table><tr><th>quantity</th><th>value</th></tr>"
    );
    for (label, val) in [
        ("total mass m_s [ρ_s c³]", &m["mass"]["total"]),
        ("rod mass [ρ_s c³]", &m["mass"]["rod"]),
        ("CG x_G [c]", &m["cg"][0]),
        ("CG y_G [c]", &m["cg"][1]),
        (
            "I_px (chordwise) [ρ_s c⁵]",
            &m["inertia"]["principal"]["I_px"],
        ),
        ("I_py (spanwise)", &m["inertia"]["principal"]["I_py"]),
        ("I_pz (normal)", &m["inertia"]["principal"]["I_pz"]),
        ("γ [deg]", &m["inertia"]["gamma_deg"]),
    ] {
        let _ = writeln!(b, "<tr><td>{label}</td><td>{}</td></tr>", num(val));
    }
    let _ = writeln!(
        b,
        "</table><p>Inertia source: {}.</p>",
        esc(m["inertia_source"].as_str().unwrap_or(""))
    );
    let _ = writeln!(b, "<h2>Figures</h2>");
    b += &figures_html(dir, figs)?;
    if let Ok(cfg) = std::fs::read_to_string(dir.join("config.toml")) {
        let _ = writeln!(
            b,
            "<h2>Configuration (config.toml)</h2><pre>{}</pre>",
            esc(&cfg)
        );
    }
    write(dir, &page(&format!("samara run: {case}"), &b))
}

/// Reads the JSON record of a folder (`sweep.json`, `continuation.json`).
/// The page heading: the command's kind and subject, and the command line
/// that made the folder.
fn heading(kind: &str, name: &str, record: &serde_json::Value) -> String {
    let mut b = String::new();
    let _ = writeln!(b, "<h1>samara {kind}: {}</h1>", esc(name));
    let _ = writeln!(
        b,
        "<p><code>{}</code></p>",
        esc(record["command"].as_str().unwrap_or(""))
    );
    b
}

/// Writes `report.html` for a sweep folder.
pub fn sweep_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("sweep.json"))?;
    let name = v["name"].as_str().unwrap_or("sweep");
    let mut b = heading("sweep", name, &v);
    let _ = writeln!(b, "<table><tr><th>axis</th><th>values</th></tr>");
    for a in v["axes"].as_array().cloned().unwrap_or_default() {
        let vals: Vec<String> = a["values"]
            .as_array()
            .cloned()
            .unwrap_or_default()
            .iter()
            .map(|x| {
                x.as_f64()
                    .map_or_else(|| x.as_str().unwrap_or("").to_string(), |f| format!("{f}"))
            })
            .collect();
        let shown = if vals.len() > 8 {
            format!(
                "{} … {} ({} values)",
                vals[..3].join(", "),
                vals[vals.len() - 1],
                vals.len()
            )
        } else {
            vals.join(", ")
        };
        let _ = writeln!(
            b,
            "<tr><td>{}</td><td>{}</td></tr>",
            esc(a["key"].as_str().unwrap_or("")),
            esc(&shown)
        );
    }
    let _ = writeln!(b, "</table>");
    if let Ok(summary) = std::fs::read_to_string(dir.join("summary.txt")) {
        let _ = writeln!(b, "<h2>Summary</h2><pre>{}</pre>", esc(&summary));
    }
    let _ = writeln!(
        b,
        "<p>Results: <a href=\"results.csv\">results.csv</a> ({} points), record: <a href=\"sweep.json\">sweep.json</a>.</p>",
        v["points"].as_u64().unwrap_or(0)
    );
    let _ = writeln!(b, "<h2>Figures</h2>");
    let flat = crate::table::Table::read(&dir.join("results.csv"))
        .map(|t| crate::present::flat_quantities(&t))
        .unwrap_or_default();
    if !flat.is_empty() {
        let _ = writeln!(
            b,
            "<p>Not drawn, the same at every point of the sweep: {}.</p>",
            esc(&flat.join(", "))
        );
    }
    b += &figures_html(dir, figs)?;
    if let Some(cfg) = v["base_config"].as_str() {
        let _ = writeln!(b, "<h2>Base configuration</h2><pre>{}</pre>", esc(cfg));
    }
    write(dir, &page(&format!("samara sweep: {name}"), &b))
}

/// Writes `report.html` for a continuation folder.
pub fn branch_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("continuation.json"))?;
    let name = v["parameter"].as_str().unwrap_or("p");
    let mut b = heading("continue", name, &v);
    let _ = writeln!(
        b,
        "<p>{} points; {}.</p><h2>Bifurcations</h2><table><tr><th>type</th><th>{}</th><th>w_d</th><th>Ω</th><th>β [deg]</th><th>θ [deg]</th><th>least-damped eigenvalue</th></tr>",
        v["points"].as_u64().unwrap_or(0),
        esc(v["end"].as_str().unwrap_or("")),
        esc(name)
    );
    for s in v["bifurcations"].as_array().cloned().unwrap_or_default() {
        let st = &s["steady"];
        let _ = writeln!(
            b,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} + {}i</td></tr>",
            esc(s["type"].as_str().unwrap_or("")),
            num(&s["p"]),
            num(&st["w_d"]),
            num(&st["omega"]),
            num(&st["beta_deg"]),
            num(&st["theta_deg"]),
            num(&s["lead_eigenvalue"][0]),
            num(&s["lead_eigenvalue"][1])
        );
    }
    let _ = writeln!(b, "</table><h2>Figures</h2>");
    b += &figures_html(dir, figs)?;
    write(dir, &page(&format!("samara continue: {name}"), &b))
}

/// Writes `report.html` for a frontier folder.
pub fn frontier_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let text = std::fs::read_to_string(dir.join("frontier.json"))
        .map_err(|e| Error::io(dir.join("frontier.json"), e))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::Request(format!("frontier.json: {e}")))?;
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>samara frontier: {} × {}</h1><p><code>{}</code></p><p>{} located points on {} lines per direction, tolerance {} / {} along the lines; <a href=\"frontier.csv\">frontier.csv</a>.</p>",
        esc(v["key1"].as_str().unwrap_or("")),
        esc(v["key2"].as_str().unwrap_or("")),
        esc(v["command"].as_str().unwrap_or("")),
        v["points"].as_u64().unwrap_or(0),
        v["lines"].as_u64().unwrap_or(0),
        num(&v["tolerance"][0]),
        num(&v["tolerance"][1])
    );
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara frontier", &b))
}

/// Writes `report.html` for an optimisation folder (`samara optimize`).
pub fn optimize_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("optimum.json"))?;
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>samara optimize: {}</h1><p><code>{}</code></p><p>{}. Data: \
         <a href=\"optimum.json\">optimum.json</a>, <a href=\"trace.csv\">trace.csv</a> \
         ({} evaluations).</p><table><tr><th>key</th><th>optimum</th></tr>",
        esc(v["objective"].as_str().unwrap_or("")),
        esc(v["command"].as_str().unwrap_or("")),
        if v["feasible"] == true {
            "The best stable design found".to_string()
        } else {
            format!(
                "<b>No feasible design</b>: the least infeasible point ({})",
                esc(v["note"].as_str().unwrap_or(""))
            )
        },
        v["evaluations"]
    );
    if let Some(d) = v["design"].as_object() {
        for (k, x) in d {
            let _ = writeln!(b, "<tr><td>{}</td><td>{x}</td></tr>", esc(k));
        }
    }
    let st = &v["steady"];
    let _ =
        writeln!(
        b,
        "</table><p>Steady: w_d = {}, Ω = {}, β = {} deg, θ = {} deg, stable: {}; max Re λ = {}. \
         From rest: {}.</p>",
        st["w_d"], st["omega"], st["beta_deg"], st["theta_deg"], st["stable"], v["max_re"],
        esc(v["verification"]["outcome"].as_str().unwrap_or("not flown"))
    );
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara optimize", &b))
}

/// Writes `report.html` for a calibration folder (`samara fit`).
pub fn fit_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("fit.json"))?;
    let mut b = String::new();
    let _ =
        writeln!(
        b,
        "<h1>samara fit: {}</h1><p><code>{}</code></p><p>Data: <a href=\"fit.json\">fit.json</a>. \
         χ² = {} with {} degrees of freedom; the fitted equilibrium is {}; from rest: {}.</p>\
         <table><tr><th>parameter</th><th>start</th><th>fitted</th><th>std. error</th></tr>",
        esc(v["measured"].as_str().unwrap_or("")),
        esc(v["command"].as_str().unwrap_or("")),
        v["chi2"],
        v["dof"],
        if v["stable"] == true { "stable" } else { "unstable" },
        esc(v["verification"]["outcome"].as_str().unwrap_or(""))
    );
    let keys = v["keys"].as_array().cloned().unwrap_or_default();
    for (i, k) in keys.iter().enumerate() {
        let _ = writeln!(
            b,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(k.as_str().unwrap_or("")),
            v["start"][i],
            v["values"][i],
            v["std_errors"][i]
        );
    }
    b += "</table>";
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara fit", &b))
}

/// Writes `report.html` for a measured seed (`samara seed`).
pub fn seed_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("seed.json"))?;
    let m = &v["morphology"];
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>samara seed: {}</h1><p><code>{}</code></p><p>Source: {}. The configuration every \
         command flies: <a href=\"seed.toml\">seed.toml</a>; data: <a href=\"seed.json\">seed.json</a>.</p><table>",
        esc(v["name"].as_str().unwrap_or("")),
        esc(v["command"].as_str().unwrap_or("")),
        esc(v["source"].as_str().unwrap_or("not given"))
    );
    let rows: [(&str, &str, &str); 14] = [
        ("length (nut end to tip)", "length_mm", "mm"),
        ("largest chord c", "chord_mm", "mm"),
        ("outline area", "outline_area_mm2", "mm²"),
        ("wing area", "wing_area_mm2", "mm²"),
        ("aspect ratio L²/A", "aspect_ratio", ""),
        ("mass", "mass_mg", "mg"),
        ("nut mass", "nut_mass_mg", "mg"),
        ("vein mass", "vein_mass_mg", "mg"),
        ("wing loading m g / A", "wing_loading_n_m2", "N/m²"),
        ("disk loading m g / (π L²)", "disk_loading_n_m2", "N/m²"),
        ("disk-loading speed", "disk_speed_m_s", "m/s"),
        ("mean density", "density_kg_m3", "kg/m³"),
        ("volume", "volume_mm3", "mm³"),
        ("principal angle γ", "gamma_deg", "deg"),
    ];
    for (label, key, unit) in rows {
        let _ = writeln!(
            b,
            "<tr><td>{label}</td><td>{}</td><td>{unit}</td></tr>",
            num(&m[key])
        );
    }
    b += "</table>";
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara seed", &b))
}

/// Writes `report.html` for a dispersal folder (`samara disperse`).
pub fn dispersal_report(dir: &Path, figs: &[FigureInfo]) -> Result<PathBuf> {
    let v = crate::present::read_json(&dir.join("dispersal.json"))?;
    let mut b = String::new();
    let _ = writeln!(
        b,
        "<h1>samara disperse</h1><p><code>{}</code></p><p>{} flights from {} c, {} landed. \
         Data: <a href=\"landings.csv\">landings.csv</a>, <a href=\"kernel.csv\">kernel.csv</a>, \
         <a href=\"dispersal.json\">dispersal.json</a>; in 3-D: <a href=\"flight.html\">flight.html</a>.</p><table>\
         <tr><th>mean</th><th>median</th><th>90 %</th><th>99 %</th><th>not autorotating</th></tr>\
         <tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr></table>\
         <table><tr><th>kernel</th><th>parameters</th><th>log-likelihood</th></tr>",
        esc(v["command"].as_str().unwrap_or("")),
        v["flights"],
        num(&v["release_height"]),
        v["landed"],
        num(&v["mean"]),
        num(&v["median"]),
        num(&v["p90"]),
        num(&v["p99"]),
        num(&v["not_autorotating"])
    );
    for (k, label) in [
        ("wald", "WALD (μ, λ)"),
        ("lognormal", "lognormal (m, s)"),
        ("two_dt", "2Dt (p, u)"),
        ("predicted_wald", "WALD predicted (μ, λ)"),
    ] {
        if v[k].is_object() {
            let _ = writeln!(
                b,
                "<tr><td>{label}</td><td>{}, {}{}</td><td>{}</td></tr>",
                num(&v[k]["a"]),
                num(&v[k]["b"]),
                if v[k]["at_search_bound"] == true {
                    " (at the edge of the search: no 2Dt kernel is this narrow)"
                } else {
                    ""
                },
                num(&v[k]["log_likelihood"])
            );
        }
    }
    let _ = writeln!(b, "</table>");
    if v["air"].is_object() {
        let _ = writeln!(
            b,
            "<h2>Air</h2><p>Wind: {}.</p><p>Turbulence: {}.</p><p>Note: {}.</p>",
            esc(v["air"]["wind"].as_str().unwrap_or("")),
            esc(v["air"]["turbulence"].as_str().unwrap_or("")),
            esc(v["air"]["wald_note"].as_str().unwrap_or(""))
        );
    }
    let _ = writeln!(b, "<h2>Figures</h2>");
    b += &figures_html(dir, figs)?;
    write(dir, &page("samara disperse", &b))
}

/// Draws the figures of a run, sweep or continuation folder and writes its
/// report.
pub fn plot_and_report(dir: &Path) -> Result<(Vec<FigureInfo>, PathBuf)> {
    // The viewer of a run with a time series, or of an ensemble, is made
    // while the figures are drawn, and written once they are.
    let viewer = dir.join("dispersal.json").exists()
        || (dir.join("summary.json").exists() && dir.join("timeseries.csv").exists());
    // A run's configuration is checked before any figure is drawn: the
    // viewer reads it beside the figures, and a refusal found there would
    // come after they had replaced the folder's old ones.
    if viewer && !dir.join("dispersal.json").exists() {
        crate::present::viewer::run_config(dir)?;
    }
    let (figs, page) = rayon::join(
        || crate::present::plot_dir(dir),
        || viewer.then(|| crate::present::viewer::viewer_page(dir)),
    );
    let figs = figs?;
    if let Some((path, text)) = page.transpose()? {
        crate::folder::write_file(&path, text)?;
    }
    use crate::present::Drawn;
    let path = match crate::present::drawn_kind(dir)? {
        Drawn::Dispersal => dispersal_report(dir, &figs)?,
        Drawn::Run => run_report(dir, &figs)?,
        Drawn::Sweep => sweep_report(dir, &figs)?,
        Drawn::Branch => branch_report(dir, &figs)?,
        Drawn::Optimize => optimize_report(dir, &figs)?,
        Drawn::Fit => fit_report(dir, &figs)?,
        Drawn::Validate => validation_report(dir, &figs)?,
        Drawn::Seed => seed_report(dir, &figs)?,
        Drawn::Frontier => frontier_report(dir, &figs)?,
    };
    Ok((figs, path))
}
