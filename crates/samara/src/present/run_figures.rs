//! The figures of one run folder: velocities, angles, gyration, the span
//! loads and the 3-D trajectory, in SI units when the run has `[units]`.

use super::*;
use crate::error::{Error, Result};
use crate::table::{Columns, Table};
use plotters::coord::Shift;
use std::path::Path;

/// Unit labels and factors of a run's figures.
#[derive(Debug, Clone)]
pub(crate) struct Units {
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

/// Most samples of a time series a run's figures are drawn from (a longer
/// series is read with a stride): a line needs no more points than its
/// panel has pixels, and memory stays bounded whatever `t_end` was.
pub const MAX_FIGURE_ROWS: usize = 20_000;

/// What the run figures are drawn from.
pub struct RunData {
    series: Option<std::sync::Arc<Columns>>,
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
            Some(Columns::read_shared(&ts, MAX_FIGURE_ROWS)?)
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
        c.iter().map(|v| v * scale).collect()
    }

    fn xy(&self, x: &str, sx: f64, y: &str, sy: f64) -> Vec<(f64, f64)> {
        self.col(x, sx)
            .into_iter()
            .zip(self.col(y, sy))
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .collect()
    }

    /// Lab points `(x, altitude, y)` of three columns `x, y, z` (z down),
    /// as the oblique 3-D view draws them.
    fn altitude_up(&self, cols: [&str; 3], scale: f64) -> Vec<(f64, f64, f64)> {
        let [x, y, z] = cols.map(|c| self.col(c, scale));
        x.into_iter()
            .zip(y)
            .zip(z)
            .map(|((x, y), z)| (x, -z, y))
            .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
            .collect()
    }

    fn steady(&self, key: &str) -> Option<f64> {
        self.summary["steady"][key].as_f64()
    }
}

/// Draws every figure of a run folder, in parallel; returns what was drawn
/// (in a fixed order).
pub fn run_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    use rayon::prelude::*;
    let data = RunData::load(dir)?;
    let u = Units::of(&data.summary);
    type Job<'a> = Box<dyn Fn() -> Result<FigureInfo> + Sync + 'a>;
    // (place in the report, job), the longest first (the 3-D trajectory,
    // then the three velocity panels), so that the threads finish together.
    let mut jobs: Vec<(usize, Job)> = Vec::new();
    if data.series.is_some() {
        jobs.push((3, Box::new(|| trajectory_figure(dir, &data, &u))));
        jobs.push((0, Box::new(|| velocities_figure(dir, &data, &u))));
        jobs.push((2, Box::new(|| gyration_figure(dir, &data, &u))));
        jobs.push((1, Box::new(|| angles_figure(dir, &data, &u))));
    }
    if let Some(span) = &data.span {
        jobs.push((4, Box::new(move || span_figure(dir, span))));
    }
    let mut drawn: Vec<(usize, FigureInfo)> = jobs
        .par_iter()
        .with_max_len(1)
        .map(|(place, job)| Ok((*place, job()?)))
        .collect::<Result<_>>()?;
    drawn.sort_by_key(|d| d.0);
    let out: Vec<FigureInfo> = drawn.into_iter().map(|d| d.1).collect();
    write_index(dir, &out)?;
    Ok(out)
}

/// Velocities of the CG and the spin, with the steady averages.
fn velocities_figure(dir: &Path, data: &RunData, u: &Units) -> Result<FigureInfo> {
    let (tf, tl) = u.time;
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
    let vlabel = format!("velocity {}", u.velocity.1);
    let olabel = format!("Omega {}", u.rate.1);
    line_figure(
        dir,
        "velocities",
        "Velocities u_G, v_G, w_G and spin Omega against time, with the steady averages",
        (1000, 720),
        &[
            LinePanel::new(
                "CG velocity in the lab frame (z down)",
                tl,
                &vlabel,
                vec![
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
            )
            .marks(wmark),
            LinePanel::new(
                "spin about the vertical",
                tl,
                &olabel,
                vec![Line {
                    label: "Omega",
                    points: &om,
                    color: PURPLE_,
                }],
            )
            .marks(omark),
        ],
    )
}

/// Coning and pitch against time.
fn angles_figure(dir: &Path, data: &RunData, u: &Units) -> Result<FigureInfo> {
    let (tf, tl) = u.time;
    // Flight angles.
    // Angles wrap at ±180°: the line breaks there.
    let beta = break_wraps(&data.xy("t", tf, "beta_deg", 1.0), 360.0);
    let theta = break_wraps(&data.xy("t", tf, "theta_deg", 1.0), 360.0);
    let mut marks = Vec::new();
    if let Some(b) = data.steady("beta_deg") {
        marks.push(("steady beta".to_string(), b));
    }
    if let Some(t) = data.steady("theta_deg") {
        marks.push(("steady theta".to_string(), t));
    }
    line_figure(
        dir,
        "angles",
        "Coning beta (tip above root positive) and pitch theta (nose up positive) against time",
        (1000, 480),
        &[LinePanel::new(
            "flight angles",
            tl,
            "angle [deg]",
            vec![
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
        )
        .marks(marks)],
    )
}

/// The radius of gyration against time.
fn gyration_figure(dir: &Path, data: &RunData, u: &Units) -> Result<FigureInfo> {
    let (tf, tl) = u.time;
    // Radius of gyration.
    let rg = data.xy("t", tf, "r_gyration", u.length.0);
    let marks: Vec<(String, f64)> = data
        .steady("r_gyration")
        .map(|r| vec![("steady R_g".to_string(), r * u.length.0)])
        .unwrap_or_default();
    let rlabel = format!("R_g {}", u.length.1);
    line_figure(
        dir,
        "gyration",
        "Distance from the CG to the instantaneous axis of rotation",
        (1000, 420),
        &[LinePanel::new(
            "radius of gyration |x_ICR|",
            tl,
            &rlabel,
            vec![Line {
                label: "R_g",
                points: &rg,
                color: GREEN_,
            }],
        )
        .marks(marks)],
    )
}

/// The 3-D path of the CG and the wing tip, and the view from above.
fn trajectory_figure(dir: &Path, data: &RunData, u: &Units) -> Result<FigureInfo> {
    // Trajectory in 3-D and from above.
    let lf = u.length.0;
    let cg = data.altitude_up(["x", "y", "z"], lf);
    let tip = data.altitude_up(["tip_x", "tip_y", "tip_z"], lf);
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
    // The landing point (MODEL §12.3), in the figure's length unit.
    let l = &data.summary["landing"];
    let landing = match (l["x"].as_f64(), l["y"].as_f64()) {
        (Some(x), Some(y)) => Some((x * lf, y * lf)),
        _ => None,
    };
    let info = render!(dir, "trajectory", (1200, 620), |root| {
        let parts = root.split_evenly((1, 2));
        let p1 = trajectory_3d(&parts[0], &cg, &tip, ll)?;
        let p2 = top_view(&parts[1], &top_cg, &icr, ll, landing)?;
        Ok(FigureInfo {
            name: "trajectory".into(),
            caption: "Left: CG path and wing-tip helix (oblique projection, altitude up). Right: top view of the CG path and the instantaneous centre of rotation".into(),
            panels: vec![p1, p2],
            masked: vec![],
            invalid: vec![],
        })
    });
    Ok(info)
}

/// The span distribution at the end of the run.
fn span_figure(dir: &Path, span: &Table) -> Result<FigureInfo> {
    let col = |k: &str| -> Vec<(f64, f64)> {
        (0..span.rows.len())
            .filter_map(|r| Some((span.num(r, "y")?, span.num(r, k)?)))
            .collect()
    };
    let (alpha, cl, cd) = (col("alpha_deg"), col("cl"), col("cd"));
    line_figure(
        dir,
        "span",
        "Span distribution at the end of the run: angle of attack, C_L and C_D per strip",
        (1000, 720),
        &[
            LinePanel::new(
                "angle of attack along the span (end of run)",
                "y [c]",
                "alpha [deg]",
                vec![Line {
                    label: "alpha",
                    points: &alpha,
                    color: BLUE_,
                }],
            ),
            LinePanel::new(
                "section coefficients along the span",
                "y [c]",
                "coefficient [-]",
                vec![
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
            ),
        ],
    )
}

pub(crate) fn trajectory_3d<DB: DrawingBackend>(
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
        .margin_left(60)
        .margin_bottom(30)
        .build_cartesian_3d(x0..x1, y0..y1, z0..z1)
        .map_err(de)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.25;
        p.scale = 0.8;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .x_formatter(&|v| tick_label(*v))
        .y_formatter(&|v| tick_label(*v))
        .z_formatter(&|v| tick_label(*v))
        .label_style(("sans-serif", 11))
        .light_grid_style(BLACK.mix(0.08))
        .max_light_lines(3)
        .draw()
        .map_err(de)?;
    // plotters draws no axis names in 3-D: put them beside the axes.
    let base = area.get_base_pixel();
    let name = |at: (f64, f64, f64), text: String, (dx, dy): (i32, i32)| {
        let (px, py) = chart.as_coord_spec().translate(&at);
        area.draw(&Text::new(
            text,
            (px - base.0 + dx, py - base.1 + dy),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(de)
    };
    name(((x0 + x1) / 2.0, y0, z1), format!("x_L {unit}"), (-20, 30))?;
    name((x1, y0, (z0 + z1) / 2.0), format!("y_L {unit}"), (25, 18))?;
    name((x0, y1, z1), format!("altitude {unit}"), (-55, -22))?;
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
    Ok(Panel::at(
        "trajectory",
        (xr, yr),
        [x0, x1],
        [y0, y1],
        false,
        [y0, y1],
    ))
}

pub(crate) fn top_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cg: &[(f64, f64)],
    icr: &[(f64, f64)],
    unit: &str,
    landing: Option<(f64, f64)>,
) -> Draw<Panel> {
    let land: Vec<(f64, f64)> = landing.into_iter().collect();
    let (x0, x1, y0, y1) = range_of([cg, icr, &land]);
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
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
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
    if let Some(p) = landing {
        chart
            .draw_series(std::iter::once(Cross::new(p, 7, ORANGE_.stroke_width(3))))
            .map_err(de)?
            .label("landing")
            .legend(|(x, y)| Cross::new((x + 9, y), 5, ORANGE_.stroke_width(3)));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Ok(Panel::at(
        "top view",
        (xr, yr),
        [cx - half_x, cx + half_x],
        [cy - half_y, cy + half_y],
        false,
        [y0, y1],
    ))
}
