//! Figures of runs and sweeps, as SVG and PNG, drawn with plotters.
//!
//! Text is rendered with the DejaVu Sans font embedded in the binary, so
//! nothing depends on the fonts of the machine. Every figure is drawn from
//! the files of its folder (`timeseries.csv`, `span.csv`, `summary.json`,
//! `results.csv`, `sweep.json`), so `samara plot DIR` redraws any folder.
//! Next to the figures, `figures.json` records each panel's data ranges and
//! pixel area, and the values of its marked lines, so tests (and users) can
//! check a drawing against the data.

use crate::error::{Error, Result};
use crate::study::Table;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Fill colour of a grid node that does not autorotate in a contour map.
pub const MASK_COLOR: RGBColor = RGBColor(0xD0, 0xD0, 0xD0);
/// Fill colour of a grid node whose configuration is invalid.
pub const INVALID_COLOR: RGBColor = RGBColor(0xEA, 0xDF, 0xCB);
/// Colour of the steady-average line in run figures.
pub const STEADY_COLOR: RGBColor = RGBColor(0xD6, 0x27, 0x28);

const BLUE_: RGBColor = RGBColor(0x1F, 0x77, 0xB4);
const ORANGE_: RGBColor = RGBColor(0xFF, 0x7F, 0x0E);
const GREEN_: RGBColor = RGBColor(0x2C, 0xA0, 0x2C);
const PURPLE_: RGBColor = RGBColor(0x94, 0x67, 0xBD);
const GREY_: RGBColor = RGBColor(0x55, 0x55, 0x55);

static FONTS: Once = Once::new();

/// Registers the embedded font (once per process).
pub fn init_fonts() {
    FONTS.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// One panel of a figure: where it is drawn and what it shows.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// Pixel range of the plotting area: `[x0, x1, y0, y1]` (y grows down).
    pub area_px: [i32; 4],
    /// Data range on the x axis.
    pub x_range: [f64; 2],
    /// Data range on the y axis.
    pub y_range: [f64; 2],
    /// Whether the axes are logarithmic.
    pub log: bool,
    /// Horizontal marked lines: `(label, value)`.
    pub marks: Vec<(String, f64)>,
    /// Range of the data drawn (before padding).
    pub data_range: [f64; 2],
}

/// One figure and its files.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FigureInfo {
    /// Base name (`<name>.svg`, `<name>.png`).
    pub name: String,
    /// Caption.
    pub caption: String,
    /// Panels.
    pub panels: Vec<Panel>,
    /// Masked grid nodes (row indices of `results.csv`) for contour maps.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub masked: Vec<usize>,
    /// Invalid grid nodes for contour maps.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub invalid: Vec<usize>,
}

type Draw<T> = std::result::Result<T, String>;

fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draws a figure into `<dir>/<name>.svg` and `.png`.
macro_rules! render {
    ($dir:expr, $name:expr, $size:expr, $draw:expr) => {{
        init_fonts();
        let svg = $dir.join(format!("{}.svg", $name));
        let png = $dir.join(format!("{}.png", $name));
        let info = {
            let root = SVGBackend::new(&svg, $size).into_drawing_area();
            let info = ($draw)(&root).map_err(|msg| Error::Plot {
                name: $name.to_string(),
                msg,
            })?;
            root.present().map_err(|e| Error::Plot {
                name: $name.to_string(),
                msg: e.to_string(),
            })?;
            info
        };
        {
            let root = BitMapBackend::new(&png, $size).into_drawing_area();
            ($draw)(&root).map_err(|msg| Error::Plot {
                name: $name.to_string(),
                msg,
            })?;
            root.present().map_err(|e| Error::Plot {
                name: $name.to_string(),
                msg: e.to_string(),
            })?;
        }
        info
    }};
}

fn pad(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - d, hi + d)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    }
}

fn range_of<'a>(series: impl IntoIterator<Item = &'a [(f64, f64)]>) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in s {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    (x0, x1, y0, y1)
}

/// Keeps at most `n` points (uniform stride, last point kept).
fn thin(p: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    if p.len() <= n {
        return p.to_vec();
    }
    let step = p.len().div_ceil(n);
    let mut out: Vec<(f64, f64)> = p.iter().step_by(step).copied().collect();
    if let Some(&last) = p.last() {
        out.push(last);
    }
    out
}

/// Draws the series legend of a chart in the common style.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
) -> Draw<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 12))
        .position(pos)
        .draw()
        .map_err(de)
}

/// A line of a 2-D panel.
struct Line<'a> {
    label: &'a str,
    points: &'a [(f64, f64)],
    color: RGBColor,
}

/// A panel of lines against a common x, with optional horizontal marks.
#[allow(clippy::too_many_arguments)]
fn line_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    lines: &[Line],
    marks: &[(String, f64)],
    markers: &[(f64, f64)],
    x_span: Option<(f64, f64)>,
) -> Draw<Panel> {
    let (mut x0, mut x1, mut y0, mut y1) = range_of(lines.iter().map(|l| l.points));
    if let Some((a, b)) = x_span {
        x0 = x0.min(a);
        x1 = x1.max(b);
    }
    let (dy0, dy1) = (y0, y1);
    for (_, v) in marks {
        y0 = y0.min(*v);
        y1 = y1.max(*v);
    }
    let (x0, x1) = if x0.is_finite() {
        (x0, if x1 > x0 { x1 } else { x0 + 1.0 })
    } else {
        (0.0, 1.0)
    };
    let (y0, y1) = pad(y0, y1);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(de)?;
    for l in lines {
        let color = l.color;
        chart
            .draw_series(LineSeries::new(thin(l.points, 4000), color.stroke_width(2)))
            .map_err(de)?
            .label(l.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    for (label, v) in marks {
        let v = *v;
        chart
            .draw_series(LineSeries::new(
                vec![(x0, v), (x1, v)],
                STEADY_COLOR.stroke_width(1),
            ))
            .map_err(de)?
            .label(label.as_str())
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], STEADY_COLOR.stroke_width(1))
            });
    }
    if !markers.is_empty() {
        chart
            .draw_series(
                markers
                    .iter()
                    .map(|&(x, y)| Cross::new((x, y), 5, GREY_.stroke_width(2))),
            )
            .map_err(de)?
            .label("not autorotating")
            .legend(|(x, y)| Cross::new((x + 9, y), 5, GREY_.stroke_width(2)));
    }
    if lines.len() > 1 || !marks.is_empty() || !markers.is_empty() {
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Ok(Panel {
        title: title.to_string(),
        area_px: [xr.start, xr.end, yr.start, yr.end],
        x_range: [x0, x1],
        y_range: [y0, y1],
        log: false,
        marks: marks.to_vec(),
        data_range: [dy0, dy1],
    })
}

/// Unit labels and factors of a run's figures.
#[derive(Debug, Clone)]
struct Units {
    time: (f64, &'static str),
    length: (f64, &'static str),
    velocity: (f64, &'static str),
    rate: (f64, &'static str),
}

impl Units {
    fn of(summary: &serde_json::Value) -> Units {
        let sc = &summary["si"]["scales"];
        match (
            sc["time_s"].as_f64(),
            sc["length_m"].as_f64(),
            sc["velocity_m_s"].as_f64(),
            sc["rate_rad_s"].as_f64(),
        ) {
            (Some(t), Some(l), Some(v), Some(r)) => Units {
                time: (t, "t [s]"),
                length: (l, "[m]"),
                velocity: (v, "[m/s]"),
                rate: (r, "[rad/s]"),
            },
            _ => Units {
                time: (1.0, "t [sqrt(c/g)]"),
                length: (1.0, "[c]"),
                velocity: (1.0, "[sqrt(g c)]"),
                rate: (1.0, "[sqrt(g/c)]"),
            },
        }
    }
}

/// What the run figures are drawn from.
pub struct RunData {
    series: Option<Table>,
    span: Option<Table>,
    summary: serde_json::Value,
}

impl RunData {
    /// Reads a run folder.
    pub fn load(dir: &Path) -> Result<RunData> {
        let sp = dir.join("summary.json");
        let text = std::fs::read_to_string(&sp).map_err(|e| Error::io(&sp, e))?;
        let summary = serde_json::from_str(&text)
            .map_err(|e| Error::Request(format!("{}: not a samara summary: {e}", sp.display())))?;
        let ts = dir.join("timeseries.csv");
        let series = if ts.exists() {
            Some(Table::read(&ts)?)
        } else {
            None
        };
        let sc = dir.join("span.csv");
        let span = if sc.exists() {
            Some(Table::read(&sc)?)
        } else {
            None
        };
        Ok(RunData {
            series,
            span,
            summary,
        })
    }

    fn col(&self, name: &str, scale: f64) -> Vec<f64> {
        let Some(t) = &self.series else {
            return Vec::new();
        };
        let Some(c) = t.col(name) else {
            return Vec::new();
        };
        t.rows
            .iter()
            .map(|r| {
                r.get(c)
                    .and_then(|v| v.parse::<f64>().ok())
                    .map_or(f64::NAN, |v| v * scale)
            })
            .collect()
    }

    fn xy(&self, x: &str, sx: f64, y: &str, sy: f64) -> Vec<(f64, f64)> {
        self.col(x, sx)
            .into_iter()
            .zip(self.col(y, sy))
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect()
    }

    fn steady(&self, key: &str) -> Option<f64> {
        self.summary["steady"][key].as_f64()
    }
}

/// Draws every figure of a run folder; returns what was drawn.
pub fn run_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let data = RunData::load(dir)?;
    let u = Units::of(&data.summary);
    let mut out = Vec::new();
    let (tf, tl) = u.time;
    if data.series.is_some() {
        // Velocities and spin.
        let vel = |k: &str| data.xy("t", tf, k, u.velocity.0);
        let (uu, vv, ww) = (vel("u"), vel("v"), vel("w"));
        let om = data.xy("t", tf, "omega", u.rate.0);
        let wmark: Vec<(String, f64)> = data
            .steady("w_d")
            .map(|w| vec![("steady w_d".to_string(), w * u.velocity.0)])
            .unwrap_or_default();
        let omark: Vec<(String, f64)> = data
            .steady("omega")
            .map(|w| vec![("steady Omega".to_string(), w * u.rate.0)])
            .unwrap_or_default();
        let info = render!(
            dir,
            "velocities",
            (1000, 720),
            |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
                root.fill(&WHITE).map_err(de)?;
                let parts = root.split_evenly((2, 1));
                let p1 = line_panel(
                    &parts[0],
                    "CG velocity in the lab frame (z down)",
                    tl,
                    &format!("velocity {}", u.velocity.1),
                    &[
                        Line {
                            label: "u_G",
                            points: &uu,
                            color: BLUE_,
                        },
                        Line {
                            label: "v_G",
                            points: &vv,
                            color: ORANGE_,
                        },
                        Line {
                            label: "w_G (descent)",
                            points: &ww,
                            color: GREEN_,
                        },
                    ],
                    &wmark,
                    &[],
                    None,
                )?;
                let p2 = line_panel(
                    &parts[1],
                    "spin about the vertical",
                    tl,
                    &format!("Omega {}", u.rate.1),
                    &[Line {
                        label: "Omega",
                        points: &om,
                        color: PURPLE_,
                    }],
                    &omark,
                    &[],
                    None,
                )?;
                Ok(FigureInfo {
                name: "velocities".into(),
                caption: "Velocities u_G, v_G, w_G and spin Omega against time, with the steady averages".into(),
                panels: vec![p1, p2],
                masked: vec![],
                invalid: vec![],
            })
            }
        );
        out.push(info);

        // Flight angles.
        let beta = data.xy("t", tf, "beta_deg", 1.0);
        let theta = data.xy("t", tf, "theta_deg", 1.0);
        let mut marks = Vec::new();
        if let Some(b) = data.steady("beta_deg") {
            marks.push(("steady beta".to_string(), b));
        }
        if let Some(t) = data.steady("theta_deg") {
            marks.push(("steady theta".to_string(), t));
        }
        let info = render!(dir, "angles", (1000, 480), |root: &DrawingArea<
            _,
            Shift,
        >|
         -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let p = line_panel(
                root,
                "flight angles",
                tl,
                "angle [deg]",
                &[
                    Line {
                        label: "coning beta",
                        points: &beta,
                        color: BLUE_,
                    },
                    Line {
                        label: "pitch theta",
                        points: &theta,
                        color: ORANGE_,
                    },
                ],
                &marks,
                &[],
                None,
            )?;
            Ok(FigureInfo {
                name: "angles".into(),
                caption: "Coning beta (tip above root positive) and pitch theta (nose up positive) against time".into(),
                panels: vec![p],
                masked: vec![],
                invalid: vec![],
            })
        });
        out.push(info);

        // Radius of gyration.
        let rg = data.xy("t", tf, "r_gyration", u.length.0);
        let marks: Vec<(String, f64)> = data
            .steady("r_gyration")
            .map(|r| vec![("steady R_g".to_string(), r * u.length.0)])
            .unwrap_or_default();
        let info = render!(dir, "gyration", (1000, 420), |root: &DrawingArea<
            _,
            Shift,
        >|
         -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let p = line_panel(
                root,
                "radius of gyration |x_ICR|",
                tl,
                &format!("R_g {}", u.length.1),
                &[Line {
                    label: "R_g",
                    points: &rg,
                    color: GREEN_,
                }],
                &marks,
                &[],
                None,
            )?;
            Ok(FigureInfo {
                name: "gyration".into(),
                caption: "Distance from the CG to the instantaneous axis of rotation".into(),
                panels: vec![p],
                masked: vec![],
                invalid: vec![],
            })
        });
        out.push(info);

        // Trajectory in 3-D and from above.
        let lf = u.length.0;
        let cg: Vec<(f64, f64, f64)> = data
            .col("x", lf)
            .into_iter()
            .zip(data.col("y", lf))
            .zip(data.col("z", lf))
            .map(|((x, y), z)| (x, -z, y))
            .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
            .collect();
        let tip: Vec<(f64, f64, f64)> = data
            .col("tip_x", lf)
            .into_iter()
            .zip(data.col("tip_y", lf))
            .zip(data.col("tip_z", lf))
            .map(|((x, y), z)| (x, -z, y))
            .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
            .collect();
        let top_cg = data.xy("x", lf, "y", lf);
        let icr: Vec<(f64, f64)> = data
            .col("x", lf)
            .into_iter()
            .zip(data.col("icr_x", lf))
            .zip(data.col("y", lf).into_iter().zip(data.col("icr_y", lf)))
            .map(|((x, ix), (y, iy))| (x + ix, y + iy))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let ll = u.length.1;
        let info = render!(
            dir,
            "trajectory",
            (1200, 620),
            |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
                root.fill(&WHITE).map_err(de)?;
                let parts = root.split_evenly((1, 2));
                let p1 = trajectory_3d(&parts[0], &cg, &tip, ll)?;
                let p2 = top_view(&parts[1], &top_cg, &icr, ll)?;
                Ok(FigureInfo {
                name: "trajectory".into(),
                caption: "Left: CG path and wing-tip helix (oblique projection, altitude up). Right: top view of the CG path and the instantaneous centre of rotation".into(),
                panels: vec![p1, p2],
                masked: vec![],
                invalid: vec![],
            })
            }
        );
        out.push(info);
    }

    if let Some(span) = &data.span {
        let col = |k: &str| -> Vec<(f64, f64)> {
            (0..span.rows.len())
                .filter_map(|r| Some((span.num(r, "y")?, span.num(r, k)?)))
                .collect()
        };
        let (alpha, cl, cd) = (col("alpha_deg"), col("cl"), col("cd"));
        let info = render!(
            dir,
            "span",
            (1000, 720),
            |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
                root.fill(&WHITE).map_err(de)?;
                let parts = root.split_evenly((2, 1));
                let p1 = line_panel(
                    &parts[0],
                    "angle of attack along the span (end of run)",
                    "y [c]",
                    "alpha [deg]",
                    &[Line {
                        label: "alpha",
                        points: &alpha,
                        color: BLUE_,
                    }],
                    &[],
                    &[],
                    None,
                )?;
                let p2 = line_panel(
                    &parts[1],
                    "section coefficients along the span",
                    "y [c]",
                    "coefficient",
                    &[
                        Line {
                            label: "C_L",
                            points: &cl,
                            color: ORANGE_,
                        },
                        Line {
                            label: "C_D",
                            points: &cd,
                            color: GREEN_,
                        },
                    ],
                    &[],
                    &[],
                    None,
                )?;
                Ok(FigureInfo {
                name: "span".into(),
                caption: "Span distribution at the end of the run: angle of attack, C_L and C_D per strip".into(),
                panels: vec![p1, p2],
                masked: vec![],
                invalid: vec![],
            })
            }
        );
        out.push(info);
    }
    write_index(dir, &out)?;
    Ok(out)
}

fn trajectory_3d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cg: &[(f64, f64, f64)],
    tip: &[(f64, f64, f64)],
    unit: &str,
) -> Draw<Panel> {
    let all = cg.iter().chain(tip);
    let (mut x0, mut x1, mut y0, mut y1, mut z0, mut z1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y, z) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
        z0 = z0.min(z);
        z1 = z1.max(z);
    }
    // Same scale on the two horizontal axes.
    let h = (x1 - x0).max(z1 - z0).max(1e-6) / 2.0;
    let (xc, zc) = ((x0 + x1) / 2.0, (z0 + z1) / 2.0);
    let (x0, x1, z0, z1) = (xc - h, xc + h, zc - h, zc + h);
    let (y0, y1) = pad(y0, y1);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("trajectory (altitude up) {unit}"),
            ("sans-serif", 18),
        )
        .margin(10)
        .build_cartesian_3d(x0..x1, y0..y1, z0..z1)
        .map_err(de)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.25;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 11))
        .light_grid_style(BLACK.mix(0.08))
        .max_light_lines(3)
        .draw()
        .map_err(de)?;
    let stride = |p: &[(f64, f64, f64)]| -> Vec<(f64, f64, f64)> {
        let step = p.len().div_ceil(6000).max(1);
        p.iter().step_by(step).copied().collect()
    };
    chart
        .draw_series(LineSeries::new(
            stride(tip),
            ORANGE_.mix(0.8).stroke_width(1),
        ))
        .map_err(de)?
        .label("wing tip")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], ORANGE_.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(stride(cg), BLUE_.stroke_width(2)))
        .map_err(de)?
        .label("CG")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLUE_.stroke_width(2)));
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    let (xr, yr) = area.get_pixel_range();
    Ok(Panel {
        title: "trajectory".into(),
        area_px: [xr.start, xr.end, yr.start, yr.end],
        x_range: [x0, x1],
        y_range: [y0, y1],
        log: false,
        marks: vec![],
        data_range: [y0, y1],
    })
}

fn top_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cg: &[(f64, f64)],
    icr: &[(f64, f64)],
    unit: &str,
) -> Draw<Panel> {
    let (x0, x1, y0, y1) = range_of([cg, icr]);
    let (x0, x1, y0, y1) = if x0.is_finite() {
        (x0, x1, y0, y1)
    } else {
        (0.0, 1.0, 0.0, 1.0)
    };
    // Equal aspect: fit the larger span.
    let (w, hgt) = area.dim_in_pixel();
    let aspect = f64::from(w.max(1)) / f64::from(hgt.max(1));
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let half_y = ((y1 - y0) / 2.0).max((x1 - x0) / 2.0 / aspect).max(1e-6) * 1.08;
    let half_x = half_y * aspect;
    let mut chart = ChartBuilder::on(area)
        .caption("top view", ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((cx - half_x)..(cx + half_x), (cy - half_y)..(cy + half_y))
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(format!("x_L {unit}"))
        .y_desc(format!("y_L {unit}"))
        .label_style(("sans-serif", 12))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(de)?;
    chart
        .draw_series(LineSeries::new(
            thin(icr, 4000),
            GREEN_.mix(0.7).stroke_width(1),
        ))
        .map_err(de)?
        .label("ICR")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], GREEN_.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(thin(cg, 4000), BLUE_.stroke_width(2)))
        .map_err(de)?
        .label("CG")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLUE_.stroke_width(2)));
    if let Some(&p) = cg.first() {
        chart
            .draw_series(std::iter::once(Circle::new(p, 4, BLACK.filled())))
            .map_err(de)?
            .label("release")
            .legend(|(x, y)| Circle::new((x + 9, y), 4, BLACK.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Ok(Panel {
        title: "top view".into(),
        area_px: [xr.start, xr.end, yr.start, yr.end],
        x_range: [cx - half_x, cx + half_x],
        y_range: [cy - half_y, cy + half_y],
        log: false,
        marks: vec![],
        data_range: [y0, y1],
    })
}

fn write_index(dir: &Path, figs: &[FigureInfo]) -> Result<()> {
    let path = dir.join("figures.json");
    let text = serde_json::to_string_pretty(figs).expect("figures serialise");
    std::fs::write(&path, text + "\n").map_err(|e| Error::io(&path, e))
}

// ---------------------------------------------------------------- sweeps

/// A colour map (perceptually ordered, dark blue to yellow).
pub fn colormap(t: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 9] = [
        (68.0, 1.0, 84.0),
        (71.0, 44.0, 122.0),
        (59.0, 81.0, 139.0),
        (44.0, 113.0, 142.0),
        (33.0, 144.0, 141.0),
        (39.0, 173.0, 129.0),
        (92.0, 200.0, 99.0),
        (170.0, 220.0, 50.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (t.floor() as usize).min(ANCHORS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// What a sweep's figures are drawn from.
pub struct SweepData {
    /// `results.csv`.
    pub table: Table,
    /// Axis keys, from `sweep.json`.
    pub keys: Vec<String>,
    /// Axis values.
    pub values: Vec<Vec<f64>>,
    /// The evaluator's name (`simulate`, `timestep`, …).
    pub evaluator: String,
    /// Base configuration.
    pub base: Option<crate::config::Config>,
    /// Study summary text, if any.
    pub summary: Option<String>,
}

impl SweepData {
    /// Reads a sweep folder.
    pub fn load(dir: &Path) -> Result<SweepData> {
        let sj = dir.join("sweep.json");
        let text = std::fs::read_to_string(&sj).map_err(|e| Error::io(&sj, e))?;
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
            Error::Request(format!("{}: not a samara sweep record: {e}", sj.display()))
        })?;
        let mut keys = Vec::new();
        let mut values = Vec::new();
        for a in v["axes"].as_array().cloned().unwrap_or_default() {
            keys.push(a["key"].as_str().unwrap_or("").to_string());
            values.push(
                a["values"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default()
                    .iter()
                    .map(|x| x.as_f64().unwrap_or(f64::NAN))
                    .collect(),
            );
        }
        let base = v["base_config"]
            .as_str()
            .and_then(|t| crate::config::Config::from_toml_str(t, None).ok());
        Ok(SweepData {
            table: Table::read(&dir.join("results.csv"))?,
            keys,
            values,
            evaluator: v["evaluator"].as_str().unwrap_or("").to_string(),
            base,
            summary: std::fs::read_to_string(dir.join("summary.txt")).ok(),
        })
    }
}

/// Columns drawn as contour maps / line plots, with labels.
pub const SWEEP_QUANTITIES: &[(&str, &str)] = &[
    ("w_d", "descent speed w_d [sqrt(g c)]"),
    ("omega", "spin Omega [sqrt(g/c)]"),
    ("lambda", "tip speed ratio lambda"),
    ("r_gyration", "radius of gyration R_g [c]"),
    ("beta_deg", "coning beta [deg]"),
    ("theta_deg", "pitch theta [deg]"),
    ("gamma_deg", "principal angle gamma [deg]"),
    ("ixx_c", "I_xx about the nut centre (C) [rho_s c^5]"),
    ("iyy_c", "I_yy about the nut centre (C) [rho_s c^5]"),
    ("izz_c", "I_zz about the nut centre (C) [rho_s c^5]"),
    ("ixy_c", "I_xy about the nut centre (C) [rho_s c^5]"),
    ("cf_x", "force coefficient CF_x (B)"),
    ("cf_z", "force coefficient CF_z (B)"),
    ("cm_x", "moment coefficient CM_x (B)"),
    ("cm_z", "moment coefficient CM_z (B)"),
    ("cg_x", "CG x in C [c]"),
    ("cg_y", "CG y in C [c]"),
];

/// Quantities defined at every valid point (mass properties), not only where
/// the seed autorotates.
fn defined_everywhere(col: &str) -> bool {
    matches!(
        col,
        "gamma_deg" | "ixx_c" | "iyy_c" | "izz_c" | "ixy_c" | "cg_x" | "cg_y"
    )
}

/// Draws every figure of a sweep folder.
pub fn sweep_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let d = SweepData::load(dir)?;
    let mut out = Vec::new();
    match d.evaluator.as_str() {
        "timestep" => out.push(timestep_figure(dir, &d)?),
        _ if d.keys.len() == 1 && d.keys[0] == "aero.strips" => {
            out.push(strips_figure(dir, &d)?);
            out.extend(line_figures(dir, &d)?);
        }
        _ if d.keys.len() == 2 => {
            out.extend(contour_figures(dir, &d)?);
            if dir.join("regime.csv").exists() {
                out.push(regime_figure(dir)?);
            }
        }
        _ if d.keys.len() == 1 => out.extend(line_figures(dir, &d)?),
        _ => {}
    }
    write_index(dir, &out)?;
    Ok(out)
}

fn outcome(t: &Table, r: usize) -> &str {
    t.text(r, "outcome").unwrap_or("")
}

fn line_figures(dir: &Path, d: &SweepData) -> Result<Vec<FigureInfo>> {
    let t = &d.table;
    let key = &d.keys[0];
    let mut out = Vec::new();
    if d.values[0].iter().any(|v| !v.is_finite()) {
        // A list of words (methods, polars) has no numeric axis to draw on.
        return Ok(out);
    }
    for &(col, label) in SWEEP_QUANTITIES {
        if t.col(col).is_none() {
            continue;
        }
        let every = defined_everywhere(col);
        // Break the line where the seed does not autorotate.
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        let mut masked_pts = Vec::new();
        let mut masked = Vec::new();
        let mut invalid = Vec::new();
        for r in 0..t.rows.len() {
            let x = t.num(r, key).unwrap_or(f64::NAN);
            let ok = outcome(t, r) == "autorotating";
            if outcome(t, r) == "invalid" {
                invalid.push(r);
            } else if !ok {
                masked.push(r);
            }
            match t.num(r, col) {
                Some(y) if ok || every => segments.last_mut().expect("one segment").push((x, y)),
                _ => {
                    if !segments.last().is_some_and(Vec::is_empty) {
                        segments.push(Vec::new());
                    }
                }
            }
            if !ok && outcome(t, r) != "invalid" && !every {
                masked_pts.push(x);
            }
        }
        let segs: Vec<Vec<(f64, f64)>> = segments.into_iter().filter(|s| !s.is_empty()).collect();
        if segs.is_empty() {
            continue;
        }
        let name = format!("line-{col}");
        let (_, _, ylo, _) = range_of(segs.iter().map(Vec::as_slice));
        let markers: Vec<(f64, f64)> = masked_pts.iter().map(|&x| (x, ylo)).collect();
        let xs_all: Vec<f64> = (0..t.rows.len()).filter_map(|r| t.num(r, key)).collect();
        let x_span = xs_all
            .iter()
            .copied()
            .fold(None, |acc: Option<(f64, f64)>, x| {
                Some(acc.map_or((x, x), |(a, b)| (a.min(x), b.max(x))))
            });
        let lines: Vec<Line> = segs
            .iter()
            .enumerate()
            .map(|(i, s)| Line {
                label: if i == 0 { col } else { "" },
                points: s,
                color: BLUE_,
            })
            .collect();
        let info = render!(
            dir,
            name.as_str(),
            (900, 480),
            |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
                root.fill(&WHITE).map_err(de)?;
                let p = line_panel(root, label, key, col, &lines, &[], &markers, x_span)?;
                Ok(FigureInfo {
                    name: name.clone(),
                    caption: format!(
                        "{label} against {key}; crosses mark points that do not autorotate"
                    ),
                    panels: vec![p],
                    masked: masked.clone(),
                    invalid: invalid.clone(),
                })
            }
        );
        out.push(info);
    }
    Ok(out)
}

/// Filled contour maps of a 2-D sweep.
fn contour_figures(dir: &Path, d: &SweepData) -> Result<Vec<FigureInfo>> {
    let t = &d.table;
    let (kx, ky) = (&d.keys[0], &d.keys[1]);
    let (xs, ys) = (&d.values[0], &d.values[1]);
    let (nx, ny) = (xs.len(), ys.len());
    let increasing =
        |v: &[f64]| v.iter().all(|x| x.is_finite()) && v.windows(2).all(|w| w[1] > w[0]);
    // Maps need two numeric, increasing axes (a list of words, or values
    // given in falling order, get no map).
    if nx < 2 || ny < 2 || t.rows.len() != nx * ny || !increasing(xs) || !increasing(ys) {
        return Ok(Vec::new());
    }
    // Row of node (i, j): the first axis varies slowest.
    let row = |i: usize, j: usize| i * ny + j;
    let nominal = d
        .base
        .as_ref()
        .and_then(|b| Some((b.get_number(kx)?, b.get_number(ky)?)));
    let norberg: Option<Vec<f64>> = t.col("norberg").map(|_| {
        (0..t.rows.len())
            .map(|r| t.num(r, "norberg").unwrap_or(f64::NAN))
            .collect()
    });
    let frontier = frontier_curves(dir, kx, ky);
    let mut out = Vec::new();
    for &(col, label) in SWEEP_QUANTITIES {
        if t.col(col).is_none() {
            continue;
        }
        let every = defined_everywhere(col);
        let value: Vec<Option<f64>> = (0..t.rows.len())
            .map(|r| {
                let ok = outcome(t, r) == "autorotating" || (every && outcome(t, r) != "invalid");
                if ok {
                    t.num(r, col)
                } else {
                    None
                }
            })
            .collect();
        let vals: Vec<f64> = value.iter().flatten().copied().collect();
        if vals.is_empty() {
            continue;
        }
        let masked: Vec<usize> = (0..t.rows.len())
            .filter(|&r| value[r].is_none() && outcome(t, r) != "invalid")
            .collect();
        let invalid: Vec<usize> = (0..t.rows.len())
            .filter(|&r| outcome(t, r) == "invalid")
            .collect();
        let (lo, hi) = vals
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let name = format!("contour-{col}");
        let info = render!(
            dir,
            name.as_str(),
            (900, 680),
            |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
                root.fill(&WHITE).map_err(de)?;
                let (map, bar) = root.split_horizontally(760);
                let levels = 10usize;
                let span = if hi > lo { hi - lo } else { 1.0 };
                let band =
                    |v: f64| (((v - lo) / span * levels as f64).floor() as usize).min(levels - 1);
                let band_color = |k: usize| colormap((k as f64 + 0.5) / levels as f64);
                let (dx, dy) = (
                    (xs[nx - 1] - xs[0]) / (nx - 1) as f64,
                    (ys[ny - 1] - ys[0]) / (ny - 1) as f64,
                );
                let xr = (xs[0] - dx / 2.0)..(xs[nx - 1] + dx / 2.0);
                let yr = (ys[0] - dy / 2.0)..(ys[ny - 1] + dy / 2.0);
                let mut chart = ChartBuilder::on(&map)
                    .caption(label, ("sans-serif", 18))
                    .margin(12)
                    .x_label_area_size(45)
                    .y_label_area_size(65)
                    .build_cartesian_2d(xr.clone(), yr.clone())
                    .map_err(de)?;
                chart
                    .configure_mesh()
                    .x_desc(kx.as_str())
                    .y_desc(ky.as_str())
                    .label_style(("sans-serif", 13))
                    .axis_desc_style(("sans-serif", 14))
                    .disable_mesh()
                    .draw()
                    .map_err(de)?;
                // Every node's own cell first, in its band's colour (so a valid
                // node next to masked ones still shows), then the interpolation.
                let (hx, hy) = (dx / 2.0, dy / 2.0);
                chart
                    .draw_series((0..t.rows.len()).filter_map(|r| {
                        let v = value[r]?;
                        let (i, j) = (r / ny, r % ny);
                        Some(Rectangle::new(
                            [(xs[i] - hx, ys[j] - hy), (xs[i] + hx, ys[j] + hy)],
                            band_color(band(v)).filled(),
                        ))
                    }))
                    .map_err(de)?;
                // Filled bands: each grid cell as two triangles, each clipped
                // to every band it spans (piecewise-linear interpolation).
                let mut polys: Vec<(Vec<(f64, f64)>, RGBColor)> = Vec::new();
                let mut isolines: Vec<[(f64, f64); 2]> = Vec::new();
                for i in 0..nx - 1 {
                    for j in 0..ny - 1 {
                        let corner =
                            |a: usize, b: usize| value[row(a, b)].map(|v| (xs[a], ys[b], v));
                        let (Some(p00), Some(p10), Some(p11), Some(p01)) = (
                            corner(i, j),
                            corner(i + 1, j),
                            corner(i + 1, j + 1),
                            corner(i, j + 1),
                        ) else {
                            continue;
                        };
                        for tri in [[p00, p10, p11], [p00, p11, p01]] {
                            let tmin = tri.iter().map(|p| p.2).fold(f64::INFINITY, f64::min);
                            let tmax = tri.iter().map(|p| p.2).fold(f64::NEG_INFINITY, f64::max);
                            for k in band(tmin)..=band(tmax) {
                                let (a, b) = (
                                    lo + span * k as f64 / levels as f64,
                                    lo + span * (k + 1) as f64 / levels as f64,
                                );
                                let a = if k == 0 { f64::NEG_INFINITY } else { a };
                                let b = if k == levels - 1 { f64::INFINITY } else { b };
                                let poly = clip_band(&tri, a, b);
                                if poly.len() >= 3 {
                                    polys.push((poly, band_color(k)));
                                }
                            }
                            for k in 1..levels {
                                let l = lo + span * k as f64 / levels as f64;
                                if let Some(seg) = iso_segment(&tri, l) {
                                    isolines.push(seg);
                                }
                            }
                        }
                    }
                }
                chart
                    .draw_series(polys.into_iter().map(|(p, c)| Polygon::new(p, c.filled())))
                    .map_err(de)?;
                chart
                    .draw_series(
                        isolines
                            .into_iter()
                            .map(|s| PathElement::new(s.to_vec(), BLACK.mix(0.35).stroke_width(1))),
                    )
                    .map_err(de)?;
                // Masked and invalid nodes: a cell around each.
                let cell = |r: usize, color: RGBColor| {
                    let (i, j) = (r / ny, r % ny);
                    Rectangle::new(
                        [
                            (xs[i] - dx / 2.0, ys[j] - dy / 2.0),
                            (xs[i] + dx / 2.0, ys[j] + dy / 2.0),
                        ],
                        color.filled(),
                    )
                };
                chart
                    .draw_series(masked.iter().map(|&r| cell(r, MASK_COLOR)))
                    .map_err(de)?
                    .label("not autorotating")
                    .legend(|(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 14, y + 6)], MASK_COLOR.filled())
                    });
                chart
                    .draw_series(invalid.iter().map(|&r| cell(r, INVALID_COLOR)))
                    .map_err(de)?
                    .label("invalid (rod off the planform)")
                    .legend(|(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 14, y + 6)], INVALID_COLOR.filled())
                    });
                // The Norberg line: CG 30 % of the chord behind the leading edge.
                if let Some(nb) = &norberg {
                    let mut segs = Vec::new();
                    for i in 0..nx - 1 {
                        for j in 0..ny - 1 {
                            let c = |a: usize, b: usize| (xs[a], ys[b], nb[row(a, b)]);
                            let quad = [c(i, j), c(i + 1, j), c(i + 1, j + 1), c(i, j + 1)];
                            if quad.iter().any(|p| !p.2.is_finite()) {
                                continue;
                            }
                            for tri in [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]] {
                                if let Some(s) = iso_segment(&tri, 0.30) {
                                    segs.push(s);
                                }
                            }
                        }
                    }
                    if !segs.is_empty() {
                        chart
                            .draw_series(
                                segs.into_iter()
                                    .map(|s| PathElement::new(s.to_vec(), RED.stroke_width(3))),
                            )
                            .map_err(de)?
                            .label("Norberg line (x_G + r_n = 0.30 c)")
                            .legend(|(x, y)| {
                                PathElement::new(vec![(x, y), (x + 18, y)], RED.stroke_width(3))
                            });
                    }
                }
                draw_frontier(&mut chart, &frontier)?;
                if let Some((x, y)) = nominal {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            (x, y),
                            7,
                            BLACK.stroke_width(3),
                        )))
                        .map_err(de)?
                        .label("base case")
                        .legend(|(x, y)| Circle::new((x + 7, y), 5, BLACK.stroke_width(2)));
                }
                legend(&mut chart, SeriesLabelPosition::UpperRight)?;
                let (pxr, pyr) = chart.plotting_area().get_pixel_range();
                // Colour bar.
                let mut cb = ChartBuilder::on(&bar)
                    .margin_top(40)
                    .margin_bottom(57)
                    .margin_right(40)
                    .y_label_area_size(0)
                    .right_y_label_area_size(60)
                    .build_cartesian_2d(0.0..1.0, lo..(lo + span))
                    .map_err(de)?;
                cb.configure_mesh()
                    .disable_mesh()
                    .disable_x_axis()
                    .label_style(("sans-serif", 11))
                    .draw()
                    .map_err(de)?;
                cb.draw_series((0..levels).map(|k| {
                    let (a, b) = (
                        lo + span * k as f64 / levels as f64,
                        lo + span * (k + 1) as f64 / levels as f64,
                    );
                    Rectangle::new([(0.0, a), (1.0, b)], band_color(k).filled())
                }))
                .map_err(de)?;
                Ok(FigureInfo {
                name: name.clone(),
                caption: format!(
                    "{label} over {kx} × {ky}; grey: does not autorotate, light: invalid; circle: base case; red: Norberg line"
                ),
                panels: vec![Panel {
                    title: label.to_string(),
                    area_px: [pxr.start, pxr.end, pyr.start, pyr.end],
                    x_range: [xr.start, xr.end],
                    y_range: [yr.start, yr.end],
                    log: false,
                    marks: vec![],
                    data_range: [lo, hi],
                }],
                masked: masked.clone(),
                invalid: invalid.clone(),
            })
            }
        );
        out.push(info);
    }
    Ok(out)
}

/// Frontier curves recorded in a folder (`frontier.json`) for the plane of
/// `kx` × `ky`.
pub fn frontier_curves(dir: &Path, kx: &str, ky: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    let Ok(text) = std::fs::read_to_string(dir.join("frontier.json")) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    if v["key1"].as_str() != Some(kx) || v["key2"].as_str() != Some(ky) {
        return Vec::new();
    }
    v["curves"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|c| {
            let pts = c["points"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .iter()
                .filter_map(|p| Some((p[0].as_f64()?, p[1].as_f64()?)))
                .collect();
            (c["kind"].as_str().unwrap_or("").to_string(), pts)
        })
        .collect()
}

type Chart2d<'a, 'b, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws frontier curves: folds black, Hopf curves orange.
fn draw_frontier<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, '_, DB>,
    curves: &[(String, Vec<(f64, f64)>)],
) -> Draw<()> {
    let mut labelled = [false, false];
    for (kind, pts) in curves {
        let (color, k, label) = if kind == "hopf" {
            (ORANGE_, 1, "Hopf frontier")
        } else {
            (BLACK, 0, "fold frontier")
        };
        let series = if pts.len() > 1 {
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(3)))
                .map_err(de)?
        } else {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(de)?
        };
        if !labelled[k] {
            series.label(label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
            });
            labelled[k] = true;
        }
    }
    Ok(())
}

/// The regime map of a 2-D sweep folder (`regime.csv`): steady, oscillating,
/// none, invalid, with seeds outside the basin of their stable state marked,
/// and the frontier curves when the folder has them.
pub fn regime_figure(dir: &Path) -> Result<FigureInfo> {
    let d = SweepData::load(dir)?;
    let t = Table::read(&dir.join("regime.csv"))?;
    if d.keys.len() != 2 {
        return Err(Error::Request(format!(
            "{}: a regime map needs a 2-D sweep",
            dir.display()
        )));
    }
    let (kx, ky) = (d.keys[0].clone(), d.keys[1].clone());
    let (xs, ys) = (d.values[0].clone(), d.values[1].clone());
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 {
        return Err(Error::Request(format!(
            "{}: a regime map needs at least 2 × 2 points",
            dir.display()
        )));
    }
    let frontier = frontier_curves(dir, &kx, &ky);
    let cells: Vec<(f64, f64, String, bool)> = (0..t.rows.len())
        .filter_map(|r| {
            Some((
                t.num(r, "x")?,
                t.num(r, "y")?,
                t.text(r, "regime")?.to_string(),
                t.text(r, "outside_basin")? == "true",
            ))
        })
        .collect();
    let name = "regime";
    let info = render!(
        dir,
        name,
        (900, 680),
        |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let (dx, dy) = (
                (xs[nx - 1] - xs[0]) / (nx - 1) as f64,
                (ys[ny - 1] - ys[0]) / (ny - 1) as f64,
            );
            let xr = (xs[0] - dx / 2.0)..(xs[nx - 1] + dx / 2.0);
            let yr = (ys[0] - dy / 2.0)..(ys[ny - 1] + dy / 2.0);
            let mut chart = ChartBuilder::on(root)
                .caption("autorotation regime", ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(xr.clone(), yr.clone())
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_desc(kx.as_str())
                .y_desc(ky.as_str())
                .disable_mesh()
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(de)?;
            for (regime, color, label) in [
                ("steady", BLUE_, "steady (stable equilibrium)"),
                ("oscillating", ORANGE_, "oscillating (stable orbit)"),
                (
                    "unresolved",
                    PURPLE_,
                    "autorotating, no stable equilibrium or orbit (quasi-periodic?)",
                ),
                ("none", MASK_COLOR, "no stable autorotation"),
                ("invalid", INVALID_COLOR, "invalid"),
            ] {
                let sel: Vec<(f64, f64)> = cells
                    .iter()
                    .filter(|c| c.2 == regime)
                    .map(|c| (c.0, c.1))
                    .collect();
                if sel.is_empty() {
                    continue;
                }
                chart
                    .draw_series(sel.iter().map(|&(x, y)| {
                        Rectangle::new(
                            [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                            color.mix(0.85).filled(),
                        )
                    }))
                    .map_err(de)?
                    .label(label)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 14, y + 6)], color.filled())
                    });
            }
            let basin: Vec<(f64, f64)> = cells.iter().filter(|c| c.3).map(|c| (c.0, c.1)).collect();
            if !basin.is_empty() {
                chart
                    .draw_series(
                        basin
                            .iter()
                            .map(|&p| Cross::new(p, 6, BLACK.stroke_width(2))),
                    )
                    .map_err(de)?
                    .label("stable state exists, drop from rest tumbled (outside its basin)")
                    .legend(|(x, y)| Cross::new((x + 7, y), 5, BLACK.stroke_width(2)));
            }
            draw_frontier(&mut chart, &frontier)?;
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            Ok(FigureInfo {
            name: name.into(),
            caption: format!("Regime over {kx} × {ky} from the equilibrium and orbit solvers, with the stability frontier"),
            panels: vec![Panel {
                title: "regime".into(),
                area_px: [pxr.start, pxr.end, pyr.start, pyr.end],
                x_range: [xr.start, xr.end],
                y_range: [yr.start, yr.end],
                log: false,
                marks: vec![],
                data_range: [0.0, 0.0],
            }],
            masked: vec![],
            invalid: vec![],
        })
        }
    );
    Ok(info)
}

/// A standalone frontier figure (`frontier.json` in `dir`): the curves and
/// every located point.
pub fn frontier_figure(dir: &Path) -> Result<FigureInfo> {
    let text = std::fs::read_to_string(dir.join("frontier.json"))
        .map_err(|e| Error::io(dir.join("frontier.json"), e))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::Request(format!("frontier.json: {e}")))?;
    let (kx, ky) = (
        v["key1"].as_str().unwrap_or("").to_string(),
        v["key2"].as_str().unwrap_or("").to_string(),
    );
    let r = |k: &str, i: usize| v[k][i].as_f64().unwrap_or(f64::NAN);
    let (x0, x1, y0, y1) = (
        r("range1", 0),
        r("range1", 1),
        r("range2", 0),
        r("range2", 1),
    );
    let curves = frontier_curves(dir, &kx, &ky);
    let t = Table::read(&dir.join("frontier.csv"))?;
    let pts: Vec<(f64, f64, bool)> = (0..t.rows.len())
        .filter_map(|i| {
            Some((
                t.num(i, "p1")?,
                t.num(i, "p2")?,
                t.text(i, "bounds_stable")? == "true",
            ))
        })
        .collect();
    let name = "frontier";
    let info = render!(
        dir,
        name,
        (900, 680),
        |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let (xa, xb) = (x0.min(x1), x0.max(x1));
            let (ya, yb) = (y0.min(y1), y0.max(y1));
            let mut chart = ChartBuilder::on(root)
                .caption(
                    "stability frontier of steady autorotation",
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(xa..xb, ya..yb)
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_desc(kx.as_str())
                .y_desc(ky.as_str())
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(de)?;
            draw_frontier(&mut chart, &curves)?;
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| !p.2)
                        .map(|&(x, y, _)| Cross::new((x, y), 4, GREY_.stroke_width(1))),
                )
                .map_err(de)?
                .label("bifurcation among unstable states")
                .legend(|(x, y)| Cross::new((x + 7, y), 4, GREY_.stroke_width(1)));
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            Ok(FigureInfo {
            name: name.into(),
            caption: format!("Frontier of stable steady autorotation over {kx} × {ky}: fold (black) and Hopf (orange) curves"),
            panels: vec![Panel {
                title: "frontier".into(),
                area_px: [pxr.start, pxr.end, pyr.start, pyr.end],
                x_range: [xa, xb],
                y_range: [ya, yb],
                log: false,
                marks: vec![],
                data_range: [ya, yb],
            }],
            masked: vec![],
            invalid: vec![],
        })
        }
    );
    Ok(info)
}

/// The part of a linear triangle `(x, y, v)` where `a ≤ v ≤ b`.
fn clip_band(tri: &[(f64, f64, f64); 3], a: f64, b: f64) -> Vec<(f64, f64)> {
    let mut poly: Vec<(f64, f64, f64)> = tri.to_vec();
    for (level, keep_above) in [(a, true), (b, false)] {
        if !level.is_finite() {
            continue;
        }
        let inside = |p: &(f64, f64, f64)| {
            if keep_above {
                p.2 >= level
            } else {
                p.2 <= level
            }
        };
        let mut next = Vec::new();
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let (ip, iq) = (inside(&p), inside(&q));
            if ip {
                next.push(p);
            }
            if ip != iq {
                let f = (level - p.2) / (q.2 - p.2);
                next.push((p.0 + f * (q.0 - p.0), p.1 + f * (q.1 - p.1), level));
            }
        }
        poly = next;
        if poly.is_empty() {
            break;
        }
    }
    poly.into_iter().map(|p| (p.0, p.1)).collect()
}

/// The segment of a linear triangle where `v = level`, if it crosses.
fn iso_segment(tri: &[(f64, f64, f64); 3], level: f64) -> Option<[(f64, f64); 2]> {
    let mut pts = Vec::with_capacity(2);
    for k in 0..3 {
        let (p, q) = (tri[k], tri[(k + 1) % 3]);
        if (p.2 < level) != (q.2 < level) {
            let f = (level - p.2) / (q.2 - p.2);
            pts.push((p.0 + f * (q.0 - p.0), p.1 + f * (q.1 - p.1)));
        }
    }
    (pts.len() == 2).then(|| [pts[0], pts[1]])
}

type LogChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// A log-log chart of relative errors over the data range `(x0, x1, y0,
/// y1)`, padded by a factor on each side.
fn log_error_chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Draw<LogChart<'a, DB>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (x0 * 0.8..x1 * 1.25).log_scale(),
            (y0 * 0.3..y1 * 3.0).log_scale(),
        )
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("relative error")
        .label_style(("sans-serif", 12))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(de)?;
    Ok(chart)
}

/// Log-log error against time step, per method, with the fitted slopes.
fn timestep_figure(dir: &Path, d: &SweepData) -> Result<FigureInfo> {
    let t = &d.table;
    let methods: Vec<String> = {
        let mut m: Vec<String> = Vec::new();
        for r in 0..t.rows.len() {
            if let Some(x) = t.text(r, "integrator.method") {
                if !m.iter().any(|y| y == x) {
                    m.push(x.to_string());
                }
            }
        }
        m
    };
    let orders = crate::studies::timestep_orders(t);
    // Per method: (name, state errors, steady w_d errors) against dt.
    type Errors = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);
    let series: Vec<Errors> = methods
        .iter()
        .map(|m| {
            let pick = |col: &str| {
                (0..t.rows.len())
                    .filter(|&r| t.text(r, "integrator.method") == Some(m.as_str()))
                    .filter_map(|r| Some((t.num(r, "integrator.dt")?, t.num(r, col)?)))
                    .filter(|&(_, e)| e > 0.0)
                    .collect::<Vec<_>>()
            };
            (m.clone(), pick("err_state_t10"), pick("err_w_d"))
        })
        .collect();
    let name = "timestep-errors";
    let info = render!(
        dir,
        name,
        (1100, 560),
        |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let parts = root.split_evenly((1, 2));
            let mut panels = Vec::new();
            for (k, (title, which)) in [
                ("error of the state at t = 10", 1usize),
                ("error of the steady w_d", 2),
            ]
            .iter()
            .enumerate()
            {
                let all: Vec<(f64, f64)> = series
                    .iter()
                    .flat_map(|s| {
                        if *which == 1 {
                            s.1.clone()
                        } else {
                            s.2.clone()
                        }
                    })
                    .collect();
                let (x0, x1, y0, y1) = range_of([all.as_slice()]);
                if !x0.is_finite() {
                    continue;
                }
                let mut chart =
                    log_error_chart(&parts[k], title, "dt [sqrt(c/g)]", (x0, x1, y0, y1))?;
                for (n, (m, a, b)) in series.iter().enumerate() {
                    let pts = if *which == 1 { a } else { b };
                    let color = [BLUE_, ORANGE_, GREEN_, PURPLE_][n % 4];
                    let order = orders.iter().find(|o| &o.0 == m).and_then(|o| {
                        if *which == 1 {
                            o.1
                        } else {
                            o.2
                        }
                    });
                    let label = match order {
                        Some(o) => format!("{m} (slope {o:.2})"),
                        None => m.clone(),
                    };
                    chart
                        .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                        .map_err(de)?
                        .label(label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                        });
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                        .map_err(de)?;
                }
                legend(&mut chart, SeriesLabelPosition::LowerRight)?;
                let (xr, yr) = chart.plotting_area().get_pixel_range();
                panels.push(Panel {
                    title: title.to_string(),
                    area_px: [xr.start, xr.end, yr.start, yr.end],
                    x_range: [x0 * 0.8, x1 * 1.25],
                    y_range: [y0 * 0.3, y1 * 3.0],
                    log: true,
                    marks: vec![],
                    data_range: [y0, y1],
                });
            }
            Ok(FigureInfo {
            name: name.into(),
            caption: "Time-step study: errors against dt on log axes, per integrator, with fitted slopes (the order)".into(),
            panels,
            masked: vec![],
            invalid: vec![],
        })
        }
    );
    Ok(info)
}

/// Error against strip count (log-log) relative to the largest N.
fn strips_figure(dir: &Path, d: &SweepData) -> Result<FigureInfo> {
    let t = &d.table;
    let n = t.rows.len();
    let reference = (0..n).rev().find(|&r| outcome(t, r) == "autorotating");
    let series: Vec<(&str, Vec<(f64, f64)>)> = ["w_d", "omega", "lambda"]
        .iter()
        .map(|&k| {
            let pts = match reference {
                Some(rr) => {
                    let rv = t.num(rr, k).unwrap_or(f64::NAN);
                    (0..rr)
                        .filter(|&r| outcome(t, r) == "autorotating")
                        .filter_map(|r| {
                            Some((
                                t.num(r, "aero.strips")?,
                                (t.num(r, k)? - rv).abs() / rv.abs(),
                            ))
                        })
                        .filter(|&(_, e)| e > 0.0)
                        .collect()
                }
                None => Vec::new(),
            };
            (k, pts)
        })
        .collect();
    let name = "strips-errors";
    let info = render!(
        dir,
        name,
        (900, 520),
        |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.1.clone()).collect();
            let (x0, x1, y0, y1) = range_of([all.as_slice()]);
            let (x0, x1, y0, y1) = if x0.is_finite() {
                (x0, x1, y0, y1)
            } else {
                (1.0, 10.0, 1e-6, 1.0)
            };
            let mut chart = log_error_chart(
                root,
                "strip count: relative error against the largest N",
                "strips N",
                (x0, x1, y0, y1),
            )?;
            for (n, (k, pts)) in series.iter().enumerate() {
                let color = [BLUE_, ORANGE_, GREEN_][n % 3];
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                    .map_err(de)?
                    .label(*k)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(de)?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            let (xr, yr) = chart.plotting_area().get_pixel_range();
            Ok(FigureInfo {
            name: name.into(),
            caption: "Strip study: relative error of the steady w_d, Omega and lambda against the largest N".into(),
            panels: vec![Panel {
                title: "strips".into(),
                area_px: [xr.start, xr.end, yr.start, yr.end],
                x_range: [x0 * 0.8, x1 * 1.25],
                y_range: [y0 * 0.3, y1 * 3.0],
                log: true,
                marks: vec![],
                data_range: [y0, y1],
            }],
            masked: vec![],
            invalid: vec![],
        })
        }
    );
    Ok(info)
}

/// The branch of a continuation folder: `w_d` and `Ω` against the
/// parameter, stable parts blue, unstable red, special points marked.
pub fn branch_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let t = Table::read(&dir.join("branch.csv"))?;
    let cj = std::fs::read_to_string(dir.join("continuation.json")).unwrap_or_default();
    let meta: serde_json::Value = serde_json::from_str(&cj).unwrap_or_default();
    let pname = meta["parameter"].as_str().unwrap_or("p").to_string();
    let xlabel = if pname == "s" {
        "s: inertia homotopy (0 published, 1 exact)".to_string()
    } else {
        pname.clone()
    };
    let n = t.rows.len();
    let pts = |k: &str| -> Vec<(f64, f64, bool, String)> {
        (0..n)
            .filter_map(|r| {
                Some((
                    t.num(r, "p")?,
                    t.num(r, k)?,
                    t.text(r, "stable")? == "true",
                    t.text(r, "kind")?.to_string(),
                ))
            })
            .collect()
    };
    let (wd, om, be) = (pts("w_d"), pts("omega"), pts("beta_deg"));
    let name = "branch";
    let info = render!(
        dir,
        name,
        (1000, 900),
        |root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> {
            root.fill(&WHITE).map_err(de)?;
            let parts = root.split_evenly((3, 1));
            let mut panels = Vec::new();
            for (k, (data, ylabel)) in [
                (&wd, "w_d [sqrt(g c)]"),
                (&om, "Omega [sqrt(g/c)]"),
                (&be, "beta [deg]"),
            ]
            .iter()
            .enumerate()
            {
                let xy: Vec<(f64, f64)> = data.iter().map(|d| (d.0, d.1)).collect();
                let (x0, x1, y0, y1) = range_of([xy.as_slice()]);
                if !x0.is_finite() {
                    continue;
                }
                let (x0, x1) = pad(x0, x1);
                let (y0p, y1p) = pad(y0, y1);
                let mut chart = ChartBuilder::on(&parts[k])
                    .margin(8)
                    .x_label_area_size(35)
                    .y_label_area_size(65)
                    .build_cartesian_2d(x0..x1, y0p..y1p)
                    .map_err(de)?;
                chart
                    .configure_mesh()
                    .x_desc(xlabel.as_str())
                    .y_desc(*ylabel)
                    .label_style(("sans-serif", 12))
                    .light_line_style(WHITE.mix(0.0))
                    .draw()
                    .map_err(de)?;
                let mut first_s = true;
                let mut first_u = true;
                for w in data.windows(2) {
                    let stable = w[1].2 && w[0].2;
                    let color = if stable { BLUE_ } else { STEADY_COLOR };
                    let series = chart
                        .draw_series(LineSeries::new(
                            vec![(w[0].0, w[0].1), (w[1].0, w[1].1)],
                            color.stroke_width(2),
                        ))
                        .map_err(de)?;
                    if stable && first_s {
                        series.label("stable").legend(|(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], BLUE_.stroke_width(2))
                        });
                        first_s = false;
                    } else if !stable && first_u {
                        series.label("unstable").legend(|(x, y)| {
                            PathElement::new(
                                vec![(x, y), (x + 18, y)],
                                STEADY_COLOR.stroke_width(2),
                            )
                        });
                        first_u = false;
                    }
                }
                for (kind, color, label) in [
                    ("fold", BLACK, "fold"),
                    ("hopf", ORANGE_, "Hopf"),
                    ("branch_point", PURPLE_, "branch point"),
                ] {
                    let sp: Vec<(f64, f64)> = data
                        .iter()
                        .filter(|d| d.3 == kind)
                        .map(|d| (d.0, d.1))
                        .collect();
                    if sp.is_empty() {
                        continue;
                    }
                    chart
                        .draw_series(
                            sp.iter()
                                .map(|&p| TriangleMarker::new(p, 8, color.filled())),
                        )
                        .map_err(de)?
                        .label(label)
                        .legend(move |(x, y)| TriangleMarker::new((x + 9, y), 6, color.filled()));
                }
                legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
                let (xr, yr) = chart.plotting_area().get_pixel_range();
                panels.push(Panel {
                    title: ylabel.to_string(),
                    area_px: [xr.start, xr.end, yr.start, yr.end],
                    x_range: [x0, x1],
                    y_range: [y0p, y1p],
                    log: false,
                    marks: vec![],
                    data_range: [y0, y1],
                });
            }
            Ok(FigureInfo {
            name: name.into(),
            caption: format!(
                "Steady autorotation branch against {xlabel}: stable (blue) and unstable (red) parts, with the located bifurcations"
            ),
            panels,
            masked: vec![],
            invalid: vec![],
        })
        }
    );
    write_index(dir, std::slice::from_ref(&info))?;
    Ok(vec![info])
}

/// Draws whatever the folder holds (a run or a sweep). A failure inside
/// the drawing library (it panics on some degenerate inputs) becomes an
/// error instead of a crash.
pub fn plot_dir(dir: &Path) -> Result<Vec<FigureInfo>> {
    let guarded = |f: fn(&Path) -> Result<Vec<FigureInfo>>| {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(dir)));
        std::panic::set_hook(prev);
        r.unwrap_or_else(|p| {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "the plotting library failed".into());
            Err(Error::Plot {
                name: dir.display().to_string(),
                msg,
            })
        })
    };
    if dir.join("summary.json").exists() {
        guarded(run_figures)
    } else if dir.join("sweep.json").exists() {
        guarded(sweep_figures)
    } else if dir.join("branch.csv").exists() {
        guarded(branch_figures)
    } else if dir.join("frontier.json").exists() {
        guarded(|d| Ok(vec![frontier_figure(d)?]))
    } else {
        Err(Error::Request(format!(
            "{}: neither a run folder (summary.json), a sweep folder (sweep.json) nor a continuation folder (branch.csv)",
            dir.display()
        )))
    }
}

/// The figure files of a folder, for reports.
pub fn figure_files(dir: &Path, figs: &[FigureInfo]) -> Vec<(PathBuf, String)> {
    figs.iter()
        .map(|f| (dir.join(format!("{}.svg", f.name)), f.caption.clone()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_clipping_conserves_area() {
        let tri = [(0.0, 0.0, 0.0), (1.0, 0.0, 1.0), (0.0, 1.0, 2.0)];
        let area = |p: &[(f64, f64)]| {
            let mut s = 0.0;
            for k in 0..p.len() {
                let (a, b) = (p[k], p[(k + 1) % p.len()]);
                s += a.0 * b.1 - b.0 * a.1;
            }
            s.abs() / 2.0
        };
        let total: f64 = [(f64::NEG_INFINITY, 0.5), (0.5, 1.2), (1.2, f64::INFINITY)]
            .iter()
            .map(|&(a, b)| area(&clip_band(&tri, a, b)))
            .sum();
        assert!((total - 0.5).abs() < 1e-12, "{total}");
        let seg = iso_segment(&tri, 1.0).unwrap();
        // v = x + 2y = 1 crosses the edges at (1, 0) and (0, 0.5).
        let has = |p: (f64, f64)| {
            seg.iter()
                .any(|q| (q.0 - p.0).abs() < 1e-12 && (q.1 - p.1).abs() < 1e-12)
        };
        assert!(has((1.0, 0.0)) && has((0.0, 0.5)));
    }

    #[test]
    fn colormap_is_ordered_dark_to_light() {
        let lum = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let mut prev = -1.0;
        for k in 0..=20 {
            let l = lum(colormap(k as f64 / 20.0));
            assert!(l > prev);
            prev = l;
        }
    }
}
