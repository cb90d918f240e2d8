//! What the axes and legends of a figure say: the unit of a key, tick
//! labels as a person writes them, log axes and their ticks, legend rows in
//! a strip of their own.

use super::chart::*;
use plotters::coord::Shift;
use plotters::prelude::*;

pub(crate) type LogAxis =
    plotters::coord::combinators::WithKeyPoints<plotters::coord::combinators::LogCoord<f64>>;
pub(crate) type LogChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogAxis, LogAxis>>;

/// Ticks of a log axis over `[lo, hi]`: labelled ones at 1, 2, 5 times a
/// power of ten (only the powers when that gives more than `max` and at
/// least two powers lie in the range), and
/// grid lines at every integer multiple of a power of ten.
pub(crate) fn log_ticks(lo: f64, hi: f64, max: usize) -> (Vec<f64>, Vec<f64>) {
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let within = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let at = |m: &[f64]| -> Vec<f64> {
        (k0..=k1)
            .flat_map(|k| m.iter().map(move |f| f * 10f64.powi(k)))
            .filter(within)
            .collect()
    };
    let mut bold = at(&[1.0, 2.0, 5.0]);
    let decades = at(&[1.0]);
    if bold.len() > max && decades.len() >= 2 {
        bold = decades;
    }
    let light = at(&[2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    (bold, light)
}

/// What a legend entry shows beside its text.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A filled square (a map's cells).
    Cell(RGBColor),
    /// A line of a width.
    Stroke(RGBColor, u32),
    /// A dashed line of a width (a curve drawn over another it may hide).
    Dashed(RGBColor, u32),
    /// An open circle (a marked point).
    Ring,
    /// A filled circle of a colour.
    Dot(RGBColor),
    /// A triangle marker of a colour.
    Triangle(RGBColor),
    /// A cross marker of a colour.
    Cross(RGBColor),
}

/// A legend drawn in rows in its own strip of the figure, so that it never
/// covers data; the text is 12 px DejaVu Sans. Returns the height of the
/// next free row.
pub(crate) fn legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    first: i32,
    items: &[(Swatch, String)],
) -> Draw<i32> {
    let font = ("sans-serif", 12).into_font();
    let width = area.dim_in_pixel().0 as i32;
    for ((swatch, text), (x, y)) in items.iter().zip(legend_places(width, first, items)) {
        match *swatch {
            Swatch::Cell(c) => area
                .draw(&Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()))
                .map_err(de)?,
            Swatch::Stroke(c, w) => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + 18, y)],
                    c.stroke_width(w),
                ))
                .map_err(de)?,
            Swatch::Dashed(c, w) => {
                for (a, b) in [(0, 5), (8, 13), (16, 18)] {
                    area.draw(&PathElement::new(
                        vec![(x + a, y), (x + b, y)],
                        c.stroke_width(w),
                    ))
                    .map_err(de)?;
                }
            }
            Swatch::Ring => area
                .draw(&Circle::new((x + 7, y), 5, BLACK.stroke_width(2)))
                .map_err(de)?,
            Swatch::Dot(c) => area
                .draw(&Circle::new((x + 7, y), 5, c.filled()))
                .map_err(de)?,
            Swatch::Triangle(c) => area
                .draw(&TriangleMarker::new((x + 7, y), 6, c.filled()))
                .map_err(de)?,
            Swatch::Cross(c) => area
                .draw(&Cross::new((x + 7, y), 5, c.stroke_width(2)))
                .map_err(de)?,
        }
        area.draw(&Text::new(text.clone(), (x + 24, y - 6), font.clone()))
            .map_err(de)?;
    }
    Ok(legend_height(width, first, items))
}

/// A horizontal colour bar of [`super::chart::colormap`] in a legend
/// strip: `title` on the left, then `lo`, the bar `width` px long from
/// dark to light, and `hi`; its middle at height `y`.
pub(crate) fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    y: i32,
    width: i32,
    title: &str,
    lo: &str,
    hi: &str,
) -> Draw<()> {
    let font = ("sans-serif", 12).into_font();
    let chars = |t: &str| (t.chars().count() as f64 * 0.56 * 12.0) as i32;
    let mut x = 20;
    area.draw(&Text::new(title.to_string(), (x, y - 6), font.clone()))
        .map_err(de)?;
    x += chars(title) + 12;
    area.draw(&Text::new(lo.to_string(), (x, y - 6), font.clone()))
        .map_err(de)?;
    x += chars(lo) + 6;
    let steps = 64;
    for i in 0..steps {
        let (a, b) = (x + width * i / steps, x + width * (i + 1) / steps);
        let c = super::chart::colormap((i as f64 + 0.5) / steps as f64);
        area.draw(&Rectangle::new([(a, y - 6), (b, y + 6)], c.filled()))
            .map_err(de)?;
    }
    area.draw(&Text::new(hi.to_string(), (x + width + 6, y - 6), font))
        .map_err(de)?;
    Ok(())
}

/// Where [`legend_row`] puts each entry in a strip `width` wide, its
/// first row at `first`: the swatch's left end and its row's middle.
fn legend_places(width: i32, first: i32, items: &[(Swatch, String)]) -> Vec<(i32, i32)> {
    let (mut x, mut y) = (20, first);
    items
        .iter()
        .map(|(_, text)| {
            // About 0.62 em a character, and a gap.
            let advance = 24 + (text.chars().count() as f64 * 0.62 * 12.0) as i32 + 22;
            if x > 20 && x + advance - 22 > width - 10 {
                x = 20;
                y += 17;
            }
            let at = (x, y);
            x += advance;
            at
        })
        .collect()
}

/// The height [`legend_row`] fills in a strip `width` wide from its first
/// row at `first`: the top of the next free row, so that a figure can give
/// its legend room for every row it wraps to.
pub(crate) fn legend_height(width: i32, first: i32, items: &[(Swatch, String)]) -> i32 {
    legend_places(width, first, items)
        .last()
        .map_or(first, |p| p.1)
        + 18
}

/// The unit of a configuration key or a steady quantity, in the notation
/// of the figures (`[-]` for ratios, counts and coefficients).
pub fn key_unit(key: &str) -> &'static str {
    let leaf = key.rsplit('.').next().unwrap_or(key);
    if key.starts_with("mass.principal.I_") || key.starts_with("mass.tensor.") {
        return "[rho_s c^5]";
    }
    match leaf {
        "gamma_deg" | "beta_deg" | "theta_deg" | "dihedral_deg" | "fold_deg" => "[deg]",
        // The steady quantities that optimize and fit work on.
        "w_d" => "[sqrt(g c)]",
        "omega" => "[sqrt(g/c)]",
        "r_gyration" => "[c]",
        "flight_time" => "[sqrt(c/g)]",
        "w_d_omega" => "[g]",
        "total" => "[rho_s c^3]",
        "omega0" => "[sqrt(g/c)]",
        "dt" | "t_end" => "[sqrt(c/g)]",
        "chord_m" => "[m]",
        "nut_radius" | "wing_thickness" | "diameter" | "dx" | "dy" | "cg_x" | "cg_y" => "[c]",
        _ => "[-]",
    }
}

/// An axis name for a configuration key: the key and its unit.
pub fn key_label(key: &str) -> String {
    format!("{key} {}", key_unit(key))
}

/// A log-log chart of relative errors over the data range `(x0, x1, y0,
/// y1)`, padded by a factor on each side.
pub(crate) fn log_error_chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    x_desc: &str,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Draw<LogChart<'a, DB>> {
    let (xa, xb, ya, yb) = (x0 * 0.8, x1 * 1.25, y0 * 0.3, y1 * 3.0);
    let axis = |lo: f64, hi: f64, max: usize, decades_only: bool| {
        let (bold, light) = log_ticks(lo, hi, if decades_only { 0 } else { max });
        (lo..hi)
            .log_scale()
            .with_key_points(bold)
            .with_light_points(light)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(axis(xa, xb, 8, false), axis(ya, yb, 0, true))
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("relative error [-]")
        .label_style(("sans-serif", 12))
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(BLACK.mix(0.06))
        .draw()
        .map_err(de)?;
    Ok(chart)
}

/// A line through `pts` with a dot at each, labelled in the legend.
pub(crate) fn dotted_line<DB: DrawingBackend>(
    chart: &mut LogChart<'_, DB>,
    pts: &[(f64, f64)],
    color: RGBColor,
    label: &str,
) -> Draw<()> {
    chart
        .draw_series(LineSeries::new(pts.to_vec(), color.stroke_width(2)))
        .map_err(de)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
        .map_err(de)?;
    Ok(())
}
