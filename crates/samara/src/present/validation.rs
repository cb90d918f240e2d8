//! The validation figure: the model's physics variants beside measured
//! samaras on two planes of length-free groups (MODEL §11.2), `(λ, w_d Ω)`
//! and `(β, |θ|)`, with the maples' range.

use super::*;
use crate::error::Result;
use plotters::coord::Shift;
use std::path::Path;

/// One colour per variant, in the order `samara validate` lists them.
pub(super) const PALETTE: [RGBColor; 11] = [
    RGBColor(0x1F, 0x77, 0xB4),
    RGBColor(0xFF, 0x7F, 0x0E),
    RGBColor(0x2C, 0xA0, 0x2C),
    RGBColor(0xD6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xBD),
    RGBColor(0x8C, 0x56, 0x4B),
    RGBColor(0xE3, 0x77, 0xC2),
    RGBColor(0x7F, 0x7F, 0x7F),
    RGBColor(0xBC, 0xBD, 0x22),
    RGBColor(0x17, 0xBE, 0xCF),
    RGBColor(0x00, 0x00, 0x00),
];
const ENVELOPE: RGBColor = RGBColor(0xDD, 0xEE, 0xD8);

struct Point {
    xy: [(f64, f64); 2],
}

/// Draws `validation.svg`/`.png` from `validation.json` in `dir`.
pub fn validation_figure(dir: &Path) -> Result<FigureInfo> {
    let v = crate::studies::validation::read(dir)?;
    // An open end of the maples' range (written as null) draws as 0.
    let env: Vec<(f64, f64)> = (0..4)
        .map(|k| {
            let (lo, hi) = v.envelope.get(k).copied().unwrap_or((0.0, 0.0));
            let or0 = |x: f64| if x.is_nan() { 0.0 } else { x };
            (or0(lo), or0(hi))
        })
        .collect();
    // Measured: (λ, w_d Ω) and (β, |θ|) (λ and |θ| may be missing).
    let mut maples = Vec::new();
    let mut others = Vec::new();
    for m in &v.measured {
        let x = m.values().map(|x| x.unwrap_or(f64::NAN));
        let p = Point {
            xy: [(x[2], x[5]), (x[3], x[4])],
        };
        if m.maple() {
            maples.push(p);
        } else {
            others.push(p);
        }
    }
    let mut variants = Vec::new();
    for (i, j) in v.variants.iter().enumerate() {
        let name = j.name.clone();
        let color = PALETTE[i % PALETTE.len()];
        let label = match &j.groups {
            Some(_) if j.in_envelope => format!("{name} (inside)"),
            _ => name.clone(),
        };
        let pt = j.groups.map(|x| Point {
            xy: [(x[0], x[3]), (x[1], x[2])],
        });
        variants.push((label, color, pt));
    }
    let all = |k: usize, c: usize| -> Vec<f64> {
        let pick = |p: &Point| if c == 0 { p.xy[k].0 } else { p.xy[k].1 };
        maples
            .iter()
            .chain(others.iter())
            .chain(variants.iter().filter_map(|v| v.2.as_ref()))
            .map(pick)
            .filter(|x| x.is_finite())
            .collect()
    };
    let range = |xs: Vec<f64>| {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min).min(0.0);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi * 1.08 + 1e-9)
    };
    let ranges = [
        [range(all(0, 0)), range(all(0, 1))],
        [range(all(1, 0)), range(all(1, 1))],
    ];
    let name = "validation";
    let titles = [
        (
            "tip speed ratio and w_d Omega",
            "lambda = r_t Omega / w_d",
            "w_d Omega = w Omega / g",
            (0usize, 3usize),
        ),
        ("coning and pitch", "beta [deg]", "|theta| [deg]", (1, 2)),
    ];
    let info = render!(dir, name, (1200, 640), |root| {
        let (top, bottom) = root.split_vertically(560);
        let halves = top.split_evenly((1, 2));
        let mut panels = Vec::new();
        for (k, area) in halves.iter().enumerate() {
            let (t, xd, yd, (ex, ey)) = titles[k];
            let [(x0, x1), (y0, y1)] = ranges[k];
            let mut chart = ChartBuilder::on(area)
                .caption(t, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(de)?;
            chart
                .configure_mesh()
                .light_line_style(TRANSPARENT)
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .x_desc(xd)
                .y_desc(yd)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(de)?;
            let (ax, bx) = env[ex];
            let (ay, by) = env[ey];
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(ax, ay), (bx, by)],
                    ENVELOPE.filled(),
                )))
                .map_err(de)?;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(ax, ay), (bx, by)],
                    GREEN_.stroke_width(1),
                )))
                .map_err(de)?;
            let ok = |p: (f64, f64)| p.0.is_finite() && p.1.is_finite();
            chart
                .draw_series(
                    maples
                        .iter()
                        .map(|p| p.xy[k])
                        .filter(|p| ok(*p))
                        .map(|p| TriangleMarker::new(p, 6, GREY_.filled())),
                )
                .map_err(de)?;
            chart
                .draw_series(
                    others
                        .iter()
                        .map(|p| p.xy[k])
                        .filter(|p| ok(*p))
                        .map(|p| Cross::new(p, 5, GREY_.stroke_width(2))),
                )
                .map_err(de)?;
            for (_, color, pt) in &variants {
                if let Some(p) = pt {
                    if ok(p.xy[k]) {
                        chart
                            .draw_series(std::iter::once(Circle::new(p.xy[k], 6, color.filled())))
                            .map_err(de)?;
                    }
                }
            }
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            panels.push(Panel::at(
                t,
                (pxr, pyr),
                [x0, x1],
                [y0, y1],
                false,
                [y0, y1],
            ));
        }
        let mut items = vec![
            (
                Swatch::Cell(ENVELOPE),
                "maple envelope (Table 3.1)".to_string(),
            ),
            (Swatch::Triangle(GREY_), "measured maples".to_string()),
            (
                Swatch::Cross(GREY_),
                "other samaras (mahogany, DNS)".to_string(),
            ),
        ];
        items.extend(
            variants
                .iter()
                .filter(|v| v.2.is_some())
                .map(|(l, c, _)| (Swatch::Dot(*c), l.clone())),
        );
        let y = legend_row(&bottom, 18, &items)?;
        let missing: Vec<&str> = variants
            .iter()
            .filter(|v| v.2.is_none())
            .map(|v| v.0.as_str())
            .collect();
        if !missing.is_empty() {
            // Wrapped by hand into lines that fit the strip.
            let mut lines = vec![String::from("no autorotation from rest (not drawn):")];
            for m in missing {
                let last = lines.last_mut().expect("a line");
                if last.chars().count() + m.chars().count() + 2 > 150 {
                    lines.push(format!("  {m};"));
                } else {
                    last.push_str(&format!(" {m};"));
                }
            }
            let font = ("sans-serif", 12).into_font();
            for (i, l) in lines.iter().enumerate() {
                bottom
                    .draw(&Text::new(
                        l.clone(),
                        (20, y + 17 * i as i32 - 6),
                        font.clone(),
                    ))
                    .map_err(de)?;
            }
        }
        Ok(FigureInfo::new(
            name,
            "The physics variants' steady flight from rest (dots) beside measured samaras (triangles: maples; crosses: others) and the maple envelope (green)",
            panels,
        ))
    });
    Ok(info)
}

/// Draws `polars.svg`/`.png`: `dickinson1999` and `dickinson1999-smooth`
/// over the whole circle, `C_L` and `C_D` (docs/MODEL.md §5.1, §11.6).
pub fn polar_figure(dir: &Path) -> Result<FigureInfo> {
    use crate::model::polar::{Dickinson1999, Polar};
    use crate::model::smooth_polar::Dickinson1999Smooth;
    let plain = Polar::Dickinson1999(Dickinson1999 { cm: -0.01 });
    let smooth = Polar::Dickinson1999Smooth(Dickinson1999Smooth::new(-0.01));
    // Sampled finely, and split where the plain fits jump so that the
    // jumps are drawn as jumps.
    let curve = |p: &Polar, k: usize| -> Vec<Vec<(f64, f64)>> {
        let mut parts = vec![Vec::new()];
        let mut prev: Option<f64> = None;
        for i in 0..=1440 {
            let a = -180.0 + 0.25 * i as f64;
            let v = p.at_alpha(a.to_radians())[k];
            if prev.is_some_and(|q| (v - q).abs() > 0.05) {
                parts.push(Vec::new());
            }
            parts.last_mut().expect("a part").push((a, v));
            prev = Some(v);
        }
        parts
    };
    let name = "polars";
    let info = render!(dir, name, (1200, 520), |root| {
        let (top, bottom) = root.split_vertically(470);
        let halves = top.split_evenly((1, 2));
        let mut panels = Vec::new();
        for (k, area) in halves.iter().enumerate() {
            let (title, yd, (y0, y1)) = if k == 0 {
                ("lift coefficient", "C_L [-]", (-2.2, 2.2))
            } else {
                ("drag coefficient", "C_D [-]", (0.0, 3.8))
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(-180.0..180.0, y0..y1)
                .map_err(de)?;
            chart
                .configure_mesh()
                .light_line_style(TRANSPARENT)
                .x_labels(9)
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .x_desc("angle of attack alpha [deg]")
                .y_desc(yd)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(de)?;
            for part in curve(&plain, k) {
                chart
                    .draw_series(LineSeries::new(part, GREY_.stroke_width(4)))
                    .map_err(de)?;
            }
            for part in curve(&smooth, k) {
                chart
                    .draw_series(LineSeries::new(part, ORANGE_.stroke_width(2)))
                    .map_err(de)?;
            }
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            panels.push(Panel::at(
                title,
                (pxr, pyr),
                [-180.0, 180.0],
                [y0, y1],
                false,
                [y0, y1],
            ));
        }
        legend_row(
            &bottom,
            20,
            &[
                (
                    Swatch::Stroke(GREY_, 4),
                    "dickinson1999 (the fits folded to the circle; jumps at 0, ±90, ±180 deg)"
                        .to_string(),
                ),
                (
                    Swatch::Stroke(ORANGE_, 2),
                    "dickinson1999-smooth (blended into a flat plate within 10 deg of them)"
                        .to_string(),
                ),
            ],
        )?;
        Ok(FigureInfo::new(
            name,
            "The default polar and its smooth version over the whole circle",
            panels,
        ))
    });
    Ok(info)
}
