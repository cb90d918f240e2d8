//! The figure toolkit every figure uses: the embedded font, colours and
//! colour maps, panels, line panels, iso-lines of triangles, the SVG+PNG
//! writer (`render!`) and the `figures.json` record of what was drawn.
//! What axes and legends say (units, ticks, log axes, legend rows) is in
//! `axes.rs`; where a legend over data goes, in `placement.rs`.

use super::placement::{free_corner, legend_size, place_legend, plot_size};
use super::polyline::{pieces, thin};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::sync::Once;

/// Fill colour of a grid node that does not autorotate in a contour map.
pub const MASK_COLOR: RGBColor = RGBColor(0xD0, 0xD0, 0xD0);

/// Fill colour of a grid node whose configuration is invalid.
pub const INVALID_COLOR: RGBColor = RGBColor(0xEA, 0xDF, 0xCB);

/// Colour of the steady-average line in run figures.
pub const STEADY_COLOR: RGBColor = RGBColor(0xD6, 0x27, 0x28);

pub(crate) const BLUE_: RGBColor = RGBColor(0x1F, 0x77, 0xB4);

pub(crate) const ORANGE_: RGBColor = RGBColor(0xFF, 0x7F, 0x0E);

pub(crate) const GREEN_: RGBColor = RGBColor(0x2C, 0xA0, 0x2C);

pub(crate) const PURPLE_: RGBColor = RGBColor(0x94, 0x67, 0xBD);

pub(crate) const GREY_: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// Colours of the steady-value lines of one panel, in turn: two marks in a
/// panel (steady β and steady θ) never share a colour.
pub(crate) const MARK_COLORS: [RGBColor; 3] = [STEADY_COLOR, PURPLE_, GREEN_];

pub(crate) static FONTS: Once = Once::new();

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

pub(crate) type Draw<T> = std::result::Result<T, String>;

pub(crate) fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draws a figure into `<dir>/<name>.svg` and `.png`.
macro_rules! render {
    ($dir:expr, $name:expr, $size:expr, |$root:ident| $body:block) => {{
        init_fonts();
        let svg = $dir.join(format!("{}.svg", $name));
        let png = $dir.join(format!("{}.png", $name));
        // Drawn in memory and written whole, so a redrawn figure is
        // never left half-written.
        let mut text = String::new();
        let info = {
            let root = SVGBackend::with_string(&mut text, $size).into_drawing_area();
            let drawn = root.fill(&WHITE).map_err(de).and_then(|_| {
                (|$root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> { $body })(&root)
            });
            presented($name, &root, drawn)?
        };
        let (w, h) = $size;
        let mut pixels = $crate::present::pixels::take_pixels(3 * w as usize * h as usize);
        let drawn = {
            let root = BitMapBackend::with_buffer(&mut pixels, $size).into_drawing_area();
            let drawn = root.fill(&WHITE).map_err(de).and_then(|_| {
                (|$root: &DrawingArea<_, Shift>| -> Draw<FigureInfo> { $body })(&root)
            });
            presented($name, &root, drawn)
        };
        let written = drawn.and_then(|_| {
            $crate::folder::write_file(&svg, text)?;
            $crate::present::chart::write_png(&png, &pixels, w, h)
        });
        $crate::present::pixels::give_back_pixels(pixels);
        written?;
        info
    }};
}
pub(crate) use render;

/// Encodes RGB pixels as a PNG file, written whole.
pub(crate) fn write_png(path: &Path, rgb: &[u8], w: u32, h: u32) -> Result<()> {
    let mut bytes = Vec::with_capacity(rgb.len() / 8);
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // Figures are flat colour: the fast filter and compression keep
        // them small at a fraction of the default's time.
        enc.set_compression(png::Compression::Fast);
        let fail = |e: png::EncodingError| Error::Plot {
            name: path.display().to_string(),
            msg: e.to_string(),
        };
        let mut wr = enc.write_header().map_err(fail)?;
        wr.write_image_data(rgb).map_err(fail)?;
    }
    crate::folder::write_file(path, bytes)
}

/// Finishes one backend's drawing of figure `name`: the drawing's result,
/// once the backend has written its file.
pub(crate) fn presented<T, DB: DrawingBackend>(
    name: &str,
    root: &DrawingArea<DB, Shift>,
    drawn: Draw<T>,
) -> Result<T> {
    let fail = |msg: String| Error::Plot {
        name: name.to_string(),
        msg,
    };
    let value = drawn.map_err(fail)?;
    root.present().map_err(|e| fail(e.to_string()))?;
    Ok(value)
}

impl Panel {
    /// A panel without marks drawn in `px` (the chart's plotting area).
    pub(crate) fn at(
        title: &str,
        px: (std::ops::Range<i32>, std::ops::Range<i32>),
        x_range: [f64; 2],
        y_range: [f64; 2],
        log: bool,
        data_range: [f64; 2],
    ) -> Panel {
        let (xr, yr) = px;
        Panel {
            title: title.to_string(),
            area_px: [xr.start, xr.end, yr.start, yr.end],
            x_range,
            y_range,
            log,
            marks: Vec::new(),
            data_range,
        }
    }
}

/// The `(x, y)` of the items that `keep` selects.
pub(crate) fn points_where<T>(
    items: &[T],
    keep: impl Fn(&T) -> bool,
    xy: impl Fn(&T) -> (f64, f64),
) -> Vec<(f64, f64)> {
    items.iter().filter(|t| keep(t)).map(xy).collect()
}

/// Node spacing and the cell-centred axis ranges of a regular grid.
pub(crate) fn grid_cells(
    xs: &[f64],
    ys: &[f64],
) -> (f64, f64, std::ops::Range<f64>, std::ops::Range<f64>) {
    let (nx, ny) = (xs.len(), ys.len());
    let (dx, dy) = (
        (xs[nx - 1] - xs[0]) / (nx - 1) as f64,
        (ys[ny - 1] - ys[0]) / (ny - 1) as f64,
    );
    let xr = (xs[0] - dx / 2.0)..(xs[nx - 1] + dx / 2.0);
    let yr = (ys[0] - dy / 2.0)..(ys[ny - 1] + dy / 2.0);
    (dx, dy, xr, yr)
}

/// A chart over the cells of a regular grid, with the common caption and
/// label areas of every map.
pub(crate) fn map_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
) -> Draw<Chart2d<'a, 'a, DB>> {
    ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(xr, yr)
        .map_err(de)
}

pub(crate) fn pad(lo: f64, hi: f64) -> (f64, f64) {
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

pub(crate) fn range_of<'a>(
    series: impl IntoIterator<Item = &'a [(f64, f64)]>,
) -> (f64, f64, f64, f64) {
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

/// Draws the series legend of a chart in the common style.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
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

/// The outline of the `k`-th marker shape, in pixels about its point: a
/// square, a triangle, a diamond, a cross, in turn.
fn marker_shape(k: usize) -> Vec<(i32, i32)> {
    match k % 4 {
        0 => vec![(-3, -3), (3, -3), (3, 3), (-3, 3), (-3, -3)],
        1 => vec![(0, -4), (4, 3), (-4, 3), (0, -4)],
        2 => vec![(0, -4), (4, 0), (0, 4), (-4, 0), (0, -4)],
        _ => vec![(-3, -3), (3, 3), (0, 0), (3, -3), (-3, 3)],
    }
}

/// A line of a 2-D panel.
pub(crate) struct Line<'a> {
    pub(crate) label: &'a str,
    pub(crate) points: &'a [(f64, f64)],
    pub(crate) color: RGBColor,
}

/// What one line panel shows: its titles, lines, horizontal marks, crossed
/// points and the least x range it spans.
pub(crate) struct LinePanel<'a> {
    pub(crate) title: &'a str,
    pub(crate) x_desc: &'a str,
    pub(crate) y_desc: &'a str,
    pub(crate) lines: Vec<Line<'a>>,
    pub(crate) marks: Vec<(String, f64)>,
    pub(crate) markers: &'a [(f64, f64)],
    pub(crate) x_span: Option<(f64, f64)>,
    /// Words to label the x ticks 0, 1, 2, … with (a sweep over words).
    pub(crate) categories: Option<&'a [String]>,
}

impl<'a> LinePanel<'a> {
    /// A panel of `lines` with no marks.
    pub(crate) fn new(
        title: &'a str,
        x_desc: &'a str,
        y_desc: &'a str,
        lines: Vec<Line<'a>>,
    ) -> Self {
        LinePanel {
            title,
            x_desc,
            y_desc,
            lines,
            marks: Vec::new(),
            markers: &[],
            x_span: None,
            categories: None,
        }
    }

    /// The same panel with horizontal marks `(label, value)`.
    pub(crate) fn marks(mut self, marks: Vec<(String, f64)>) -> Self {
        self.marks = marks;
        self
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Draw<Panel> {
        line_panel(area, self)
    }
}

impl FigureInfo {
    /// A figure without masked or invalid nodes.
    pub(crate) fn new(name: &str, caption: &str, panels: Vec<Panel>) -> FigureInfo {
        FigureInfo {
            name: name.to_string(),
            caption: caption.to_string(),
            panels,
            masked: Vec::new(),
            invalid: Vec::new(),
        }
    }
}

/// Writes a figure of line panels stacked top to bottom (SVG and PNG).
pub(crate) fn line_figure(
    dir: &Path,
    name: &str,
    caption: &str,
    size: (u32, u32),
    panels: &[LinePanel],
) -> Result<FigureInfo> {
    Ok(render!(dir, name, size, |root| {
        let drawn = if panels.len() == 1 {
            vec![panels[0].draw(root)?]
        } else {
            let parts = root.split_evenly((panels.len(), 1));
            panels
                .iter()
                .zip(&parts)
                .map(|(p, a)| p.draw(a))
                .collect::<Draw<Vec<Panel>>>()?
        };
        Ok(FigureInfo::new(name, caption, drawn))
    }))
}

/// A panel of lines against a common x, with optional horizontal marks.
pub(crate) fn line_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    spec: &LinePanel,
) -> Draw<Panel> {
    let LinePanel {
        title,
        x_desc,
        y_desc,
        lines,
        marks,
        markers,
        x_span,
        categories,
    } = spec;
    let (title, x_desc, y_desc, markers, x_span) = (*title, *x_desc, *y_desc, *markers, *x_span);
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
    let drawn: Vec<Vec<(f64, f64)>> = lines.iter().map(|l| thin(l.points, 4000)).collect();
    let mark_lines: Vec<[(f64, f64); 2]> =
        marks.iter().map(|(_, v)| [(x0, *v), (x1, *v)]).collect();
    let series: Vec<&[(f64, f64)]> = drawn
        .iter()
        .map(Vec::as_slice)
        .chain(mark_lines.iter().map(|m| &m[..]))
        .chain(markers.iter().map(std::slice::from_ref))
        .collect();
    let mut labels: Vec<&str> = lines.iter().map(|l| l.label).collect();
    labels.extend(marks.iter().map(|(l, _)| l.as_str()));
    if !markers.is_empty() {
        labels.push("not autorotating");
    }
    let has_legend = lines.len() > 1 || !marks.is_empty() || !markers.is_empty();
    let (corner, y1) = if has_legend {
        let plot = plot_size(area, Some((title, 18.0)), (10, 25, 10, 10), (40, 70));
        place_legend(plot, &labels, (x0, x1, y0, y1), &series)
    } else {
        (SeriesLabelPosition::UpperRight, y1)
    };
    // The y ticks plotters will draw (it asks for at most 10): as many
    // decimals as their step (1, 2 or 5 times a power of ten) needs, so that
    // neighbouring ticks never read the same however small the range, and
    // room for the widest label (about 8 px a character at 13 px) beside
    // the axis name.
    let ticks = {
        use plotters::coord::ranged1d::Ranged;
        plotters::coord::types::RangedCoordf64::from(y0..y1).key_points(10usize)
    };
    let step = ticks
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let decimals = if step.is_finite() && step > 0.0 {
        ((-step.log10() - 1e-9).ceil().max(0.0) as usize).min(12)
    } else {
        2
    };
    let zero = if step.is_finite() { 1e-6 * step } else { 0.0 };
    let y_tick = |v: &f64| {
        let v = if v.abs() <= zero { 0.0 } else { *v };
        format!("{v:.decimals$}")
    };
    let widest = ticks.iter().map(|v| y_tick(v).len()).max().unwrap_or(0);
    let y_area = (widest as u32 * 8 + 30).max(70);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        // Room for the last x tick label, centred on the right edge.
        .margin_right(25)
        .x_label_area_size(40)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(de)?;
    let word = |v: &f64| {
        let k = v.round();
        match categories {
            Some(words) if (v - k).abs() < 1e-9 && k >= 0.0 => {
                words.get(k as usize).cloned().unwrap_or_default()
            }
            Some(_) => String::new(),
            None => format!("{v}"),
        }
    };

    let mut mesh = chart.configure_mesh();
    mesh.y_label_formatter(&y_tick);
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(WHITE.mix(0.0));
    let plain = |v: &f64| tick_label(*v);
    match categories {
        Some(words) => {
            mesh.x_labels(words.len() + 1).x_label_formatter(&word);
        }
        None => {
            mesh.x_label_formatter(&plain);
            // Whole-number data (a count of wings, of strips) gets ticks
            // at whole numbers only.
            let whole = lines
                .iter()
                .flat_map(|l| l.points.iter())
                .all(|p| p.0 == p.0.round());
            if whole && x1 - x0 < 10.0 {
                mesh.x_labels((x1 - x0).round() as usize + 1);
            }
        }
    }
    mesh.draw().map_err(de)?;
    // Lines of several colours (one per word: integrators, polars) may lie
    // on one another: each colour gets its own marker shape too, so that a
    // hidden line still shows.
    let mut colours: Vec<RGBColor> = Vec::new();
    for l in lines.iter() {
        if !colours.contains(&l.color) {
            colours.push(l.color);
        }
    }
    let shaped = colours.len() > 1;
    for (l, points) in lines.iter().zip(&drawn) {
        let color = l.color;
        let shape = marker_shape(colours.iter().position(|c| *c == color).unwrap_or(0));
        // Each piece inside the axes one path; the legend names the line once.
        for (k, piece) in pieces(points, (x0, x1, y0, y1)).into_iter().enumerate() {
            if shaped {
                let every = piece.len().div_ceil(40).max(1);
                let marks: Vec<(f64, f64)> = piece.iter().copied().step_by(every).collect();
                let sh = shape.clone();
                chart
                    .draw_series(marks.into_iter().map(move |p| {
                        EmptyElement::at(p) + PathElement::new(sh.clone(), color.stroke_width(2))
                    }))
                    .map_err(de)?;
            }
            let drawn = chart
                .draw_series(LineSeries::new(piece, color.stroke_width(2)))
                .map_err(de)?;
            if k == 0 {
                let sh: Vec<(i32, i32)> = if shaped {
                    shape.iter().map(|&(a, b)| (a + 9, b)).collect()
                } else {
                    Vec::new()
                };
                drawn.label(l.label).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (18, 0)], color.stroke_width(2))
                        + PathElement::new(sh.clone(), color.stroke_width(2))
                });
            }
        }
    }
    for (k, (label, v)) in marks.iter().enumerate() {
        let (v, color) = (*v, MARK_COLORS[k % MARK_COLORS.len()]);
        chart
            .draw_series(LineSeries::new(
                vec![(x0, v), (x1, v)],
                color.stroke_width(1),
            ))
            .map_err(de)?
            .label(label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(1))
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
    if has_legend {
        // The corner again on the plot as built (the first choice used an
        // estimate of its size).
        let (w, h) = chart.plotting_area().dim_in_pixel();
        let size = (f64::from(w), f64::from(h));
        let at = free_corner(size, legend_size(&labels), (x0, x1, y0, y1), &series);
        legend(&mut chart, at.unwrap_or(corner))?;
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

pub(crate) fn write_index(dir: &Path, figs: &[FigureInfo]) -> Result<()> {
    let path = dir.join("figures.json");
    let text = serde_json::to_string_pretty(figs).expect("figures serialise");
    crate::folder::write_file(&path, text + "\n")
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

/// The segment of a linear triangle where `v = level`, if it crosses.
pub(crate) fn iso_segment(tri: &[(f64, f64, f64); 3], level: f64) -> Option<[(f64, f64); 2]> {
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

pub(crate) type Chart2d<'a, 'b, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A tick value as a person writes it: `0.005`, `20`, `1e-7`.
pub(crate) fn tick_label(v: f64) -> String {
    let a = v.abs();
    // A tick at zero reads 0, never -0 or the 1e-17 of a rounded sum.
    if a < 1e-12 {
        return "0".into();
    }
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        // As many digits of the mantissa as it has, up to four: 1e-7, 2.5e6.
        let s = format!("{v:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        return format!("{m}e{e}");
    }
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tick_tests {
    use super::tick_label;

    #[test]
    fn tick_labels_read_as_written() {
        for (v, want) in [
            (200.0, "200"),
            (-0.0, "0"),
            (-2.7e-17, "0"),
            (0.15000000000000002, "0.15"),
            (-20.0, "-20"),
            (1e-7, "1e-7"),
            (2.5e6, "2.5e6"),
            (1.2e-4, "1.2e-4"),
            (1.3e-4, "1.3e-4"),
        ] {
            assert_eq!(tick_label(v), want, "{v}");
        }
    }
}
