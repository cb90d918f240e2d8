//! Figures and reports: every file exists and parses (SVG as XML, PNG
//! decoded), drawings sit where the data says (the steady line at the
//! summary value, the axis ranges covering the data), and contour masks
//! match the rows that do not autorotate.

use samara::config::Config;
use samara::flight::output::RunWriter;
use samara::flight::sim::simulate;
use samara::present::{FigureInfo, MASK_COLOR};
use samara::studies::engine::{Axis, Sweep, SweepOptions};
use samara::studies::evaluate::Simulate;
use samara::table::Table;
use samara::Seed;
use std::path::Path;

fn run_into(dir: &Path, cfg: &Config) {
    let seed = Seed::from_config(cfg).unwrap();
    let mut w = RunWriter::create(dir, cfg).unwrap();
    let r = simulate(&seed, cfg, &mut w).unwrap();
    w.finish(cfg, &seed, &r).unwrap();
}

fn figures(dir: &Path) -> Vec<FigureInfo> {
    let (figs, html) = samara::present::report::plot_and_report(dir).unwrap();
    assert!(html.exists());
    figs
}

fn check_files(dir: &Path, name: &str) -> roxmltree::Document<'static> {
    let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
    let svg: &'static str = Box::leak(svg.into_boxed_str());
    let doc =
        roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{name}.svg is not XML: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let file = std::fs::File::open(dir.join(format!("{name}.png"))).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(
        info.width >= 600 && info.height >= 400,
        "{name}.png is {}×{}",
        info.width,
        info.height
    );
    let px = &buf[..info.buffer_size()];
    let dark = px.chunks(3).filter(|c| c.iter().all(|&v| v < 128)).count();
    assert!(
        dark > 500,
        "{name}.png has almost no ink ({dark} dark pixels)"
    );
    doc
}

/// Pixel y of a marked horizontal line (a polyline of two points spanning
/// the panel) of the given colour.
fn hline_y(doc: &roxmltree::Document, color: &str, x0: i32, x1: i32) -> Vec<f64> {
    doc.descendants()
        .filter(|n| n.tag_name().name() == "polyline" && n.attribute("stroke") == Some(color))
        .filter_map(|n| {
            let pts: Vec<(f64, f64)> = n
                .attribute("points")?
                .split_whitespace()
                .filter_map(|p| {
                    let (a, b) = p.split_once(',')?;
                    Some((a.parse().ok()?, b.parse().ok()?))
                })
                .collect();
            (pts.len() == 2
                && (pts[0].0 - f64::from(x0)).abs() <= 1.0
                && (pts[1].0 - f64::from(x1)).abs() <= 2.0)
                .then_some(pts[0].1)
        })
        .collect()
}

fn column(t: &Table, name: &str) -> Vec<f64> {
    (0..t.rows.len()).filter_map(|r| t.num(r, name)).collect()
}

#[test]
fn run_figures_exist_parse_and_match_the_data() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Config::default();
    run_into(dir.path(), &cfg);
    let figs = figures(dir.path());
    let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
    for want in ["velocities", "angles", "gyration", "trajectory", "span"] {
        assert!(names.contains(&want), "missing figure {want}: {names:?}");
        check_files(dir.path(), want);
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let w_d = summary["steady"]["w_d"].as_f64().unwrap();
    let series = Table::read(&dir.path().join("timeseries.csv")).unwrap();

    // The steady w_d line sits at the summary value (to a pixel).
    let vel = figs.iter().find(|f| f.name == "velocities").unwrap();
    let p = &vel.panels[0];
    assert_eq!(p.marks[0].1, w_d);
    let doc = check_files(dir.path(), "velocities");
    let ys = hline_y(&doc, "#D62728", p.area_px[0], p.area_px[1]);
    assert!(!ys.is_empty(), "no steady line found");
    let per_px = (p.y_range[1] - p.y_range[0]) / f64::from(p.area_px[3] - p.area_px[2]);
    let value_at = |py: f64| p.y_range[1] - (py - f64::from(p.area_px[2])) * per_px;
    assert!(
        ys.iter()
            .any(|&y| (value_at(y) - w_d).abs() <= 1.5 * per_px),
        "steady line at {:?}, summary {w_d}",
        ys.iter().map(|&y| value_at(y)).collect::<Vec<_>>()
    );
    // The panel's data range is the range of u, v, w in the time series.
    let all: Vec<f64> = ["u", "v", "w"]
        .iter()
        .flat_map(|c| column(&series, c))
        .collect();
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    assert!((p.data_range[0] - lo).abs() < 1e-12 && (p.data_range[1] - hi).abs() < 1e-12);
    assert!(p.y_range[0] <= lo && p.y_range[1] >= hi.max(w_d));
    let t_end = column(&series, "t").last().copied().unwrap();
    assert_eq!(p.x_range, [0.0, t_end]);

    // Angles: both steady lines at the summary values.
    let ang = figs.iter().find(|f| f.name == "angles").unwrap();
    let marks: Vec<f64> = ang.panels[0].marks.iter().map(|m| m.1).collect();
    assert_eq!(
        marks,
        vec![
            summary["steady"]["beta_deg"].as_f64().unwrap(),
            summary["steady"]["theta_deg"].as_f64().unwrap()
        ]
    );
    // The span figure covers the strips.
    let span = figs.iter().find(|f| f.name == "span").unwrap();
    assert!(span.panels[0].x_range[1] > 2.1 && span.panels[0].data_range[0] > 0.0);

    // The report embeds every figure and reaches for nothing outside.
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), figs.len());
    for banned in ["<script", "<link", "@import", "@font-face", "https://"] {
        assert!(!html.contains(banned), "report uses {banned}");
    }
    assert!(
        is_svg_namespace(&html, "http://"),
        "the only URL is the SVG namespace"
    );
    assert!(html.contains("thesis Table 3.1"));
}

/// The only URL allowed in the page is the SVG namespace.
fn is_svg_namespace(html: &str, needle: &str) -> bool {
    html.match_indices(needle)
        .all(|(i, _)| html[i..].starts_with("http://www.w3.org/2000/svg"))
}

#[test]
fn a_tumbling_run_has_no_steady_line() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Config::preset("thesis-geometry").unwrap();
    run_into(dir.path(), &cfg);
    let figs = figures(dir.path());
    let vel = figs.iter().find(|f| f.name == "velocities").unwrap();
    assert!(vel.panels[0].marks.is_empty());
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.contains("No steady values"));
}

#[test]
fn contour_masks_match_the_rows_that_do_not_autorotate() {
    let base = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["analysis.stop_when_steady=true"])
        .unwrap();
    let sweep = Sweep {
        name: "mask".into(),
        base,
        axes: vec![
            Axis::numbers("geometry.rod.dx", [0.0, 0.015, 0.03, 0.2]),
            Axis::numbers("geometry.rod.dy", [0.0, 0.2, 0.3, 0.425]),
        ],
        command: "test".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let o = sweep
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    let figs = figures(dir.path());
    let t = &o.table;
    let not_auto: Vec<usize> = (0..t.rows.len())
        .filter(|&r| !matches!(t.text(r, "outcome"), Some("autorotating") | Some("invalid")))
        .collect();
    let invalid: Vec<usize> = (0..t.rows.len())
        .filter(|&r| t.text(r, "outcome") == Some("invalid"))
        .collect();
    assert!(!not_auto.is_empty() && !invalid.is_empty() && not_auto.len() + invalid.len() < 16);
    let mask_fill = format!(
        "#{:02X}{:02X}{:02X}",
        MASK_COLOR.0, MASK_COLOR.1, MASK_COLOR.2
    );
    for name in ["contour-w_d", "contour-lambda", "contour-beta_deg"] {
        let f = figs.iter().find(|f| f.name == name).unwrap();
        assert_eq!(f.masked, not_auto, "{name}");
        assert_eq!(f.invalid, invalid, "{name}");
        let doc = check_files(dir.path(), name);
        let rects = doc
            .descendants()
            .filter(|n| {
                n.tag_name().name() == "rect" && n.attribute("fill") == Some(mask_fill.as_str())
            })
            .count();
        assert_eq!(
            rects,
            not_auto.len() + 1,
            "{name}: one grey cell per masked node, plus the legend"
        );
    }
    // Mass properties are defined at every valid node: nothing masked there.
    let g = figs.iter().find(|f| f.name == "contour-gamma_deg").unwrap();
    assert!(g.masked.is_empty());
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), figs.len());
}

#[test]
fn one_dimensional_and_study_figures() {
    let base = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["analysis.stop_when_steady=true"])
        .unwrap();
    let sweep = Sweep {
        name: "line".into(),
        base,
        axes: vec![Axis::numbers(
            "geometry.rod.mass_fraction",
            [0.05, 0.1, 0.15, 0.2, 0.25, 0.4],
        )],
        command: "test".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let o = sweep
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    let figs = figures(dir.path());
    let f = figs.iter().find(|f| f.name == "line-w_d").unwrap();
    check_files(dir.path(), "line-w_d");
    let masked: Vec<usize> = (0..6)
        .filter(|&r| o.table.text(r, "outcome") != Some("autorotating"))
        .collect();
    assert_eq!(f.masked, masked);
    // The x axis spans the whole sweep, masked points included.
    assert!(f.panels[0].x_range[0] <= 0.05 && f.panels[0].x_range[1] >= 0.4);
}
