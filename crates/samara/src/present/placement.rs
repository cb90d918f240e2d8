//! Where a legend goes in a panel so that it hides no data: the sizes of
//! the legend and of the plot in pixels, known before a chart is built, and
//! the corners no segment of the data crosses. Uses plotters and
//! `polyline.rs` only, so that every figure module can use it.

use plotters::coord::Shift;
use plotters::element::MultiLineText;
use plotters::prelude::*;

/// The size in pixels of the legend `chart::legend` draws for `labels`: their
/// 12 px text, a 30 px swatch column and a 10 px margin all round.
pub(crate) fn legend_size(labels: &[&str]) -> (f64, f64) {
    let style: TextStyle = ("sans-serif", 12).into_font().into();
    let mut text = MultiLineText::<_, &str>::new((0, 0), &style);
    for l in labels {
        text.push_line(*l);
    }
    let (w, h) = text
        .estimate_dimension()
        .unwrap_or((8 * 12, 15 * labels.len() as i32));
    (f64::from(w) + 50.0, f64::from(h) + 20.0)
}

/// The size in pixels of the plotting area a [`ChartBuilder`] leaves in
/// `area`: less a caption of `caption_px` font (its height and a padding
/// of up to 5 px each side), the margins `(top, right, bottom, left)` and
/// the label areas. Known before the chart is built, so that the y range
/// can make room for a legend.
pub(crate) fn plot_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: Option<(&str, f64)>,
    (top, right, bottom, left): (u32, u32, u32, u32),
    (x_labels, y_labels): (u32, u32),
) -> (f64, f64) {
    let (w, h) = area.dim_in_pixel();
    let title = caption.map_or(0, |(text, size)| {
        let th = area
            .estimate_text_size(text, &("sans-serif", size).into_font().into())
            .map_or(size as u32, |d| d.1);
        th + 2 * (th / 2).min(5)
    });
    let w = f64::from(w) - f64::from(left + right + y_labels);
    let h = f64::from(h) - f64::from(top + bottom + x_labels + title);
    (w.max(1.0), h.max(1.0))
}

/// The first corner (upper right, upper left, lower right, lower left)
/// where a legend of `legend` pixels, 5 px in from the frame as plotters
/// places it, is crossed by no segment of `series`, in a plot of `plot`
/// pixels over `(x0, x1, y0, y1)`; `None` if every corner is.
pub(crate) fn free_corner(
    plot: (f64, f64),
    legend: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    series: &[&[(f64, f64)]],
) -> Option<SeriesLabelPosition> {
    let ((pw, ph), (lw, lh)) = (plot, legend);
    let px = |p: &(f64, f64)| ((p.0 - x0) / (x1 - x0) * pw, (y1 - p.1) / (y1 - y0) * ph);
    // 3 px of clearance beyond the legend's own border.
    let (left, right) = ((2.0, 8.0 + lw), (pw - 8.0 - lw, pw - 2.0));
    let (upper, lower) = ((2.0, 8.0 + lh), (ph - 8.0 - lh, ph - 2.0));
    let corners = [
        (SeriesLabelPosition::UpperRight, right, upper),
        (SeriesLabelPosition::UpperLeft, left, upper),
        (SeriesLabelPosition::LowerRight, right, lower),
        (SeriesLabelPosition::LowerLeft, left, lower),
    ];
    corners
        .into_iter()
        .find_map(|(corner, (bx0, bx1), (by0, by1))| {
            let crossed = series.iter().any(|s| {
                let p: Vec<(f64, f64)> = s
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .map(px)
                    .collect();
                match p.len() {
                    0 => false,
                    1 => p[0].0 > bx0 && p[0].0 < bx1 && p[0].1 > by0 && p[0].1 < by1,
                    _ => p
                        .windows(2)
                        .any(|w| segment_enters(w[0], w[1], (bx0, bx1, by0, by1))),
                }
            });
            (!crossed).then_some(corner)
        })
}

/// A segment from `a` to `b` passes through the open box `(x0, x1, y0,
/// y1)` (Liang–Barsky clipping).
pub(crate) fn segment_enters(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> bool {
    super::polyline::clip_interval(a, b, (x0, x1, y0, y1), true).is_some()
}

/// Where the legend of a panel goes so that it hides no data: a free
/// corner if there is one; otherwise the top of the y range is raised
/// until the data lie below a legend in the upper right corner, as a
/// researcher adds headroom. Returns the corner and the new top.
pub(crate) fn place_legend(
    plot: (f64, f64),
    labels: &[&str],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    series: &[&[(f64, f64)]],
) -> (SeriesLabelPosition, f64) {
    let legend = legend_size(labels);
    if let Some(c) = free_corner(plot, legend, (x0, x1, y0, y1), series) {
        return (c, y1);
    }
    let top = series
        .iter()
        .flat_map(|s| s.iter())
        .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1.is_finite() && p.1 <= y1)
        .map(|p| p.1)
        .fold(y0, f64::max);
    // The data's top sits `f` of the height below the frame: the legend's
    // height and its clearance.
    let f = ((legend.1 + 12.0) / plot.1).min(0.6);
    let raised = (top - f * y0) / (1.0 - f);
    (SeriesLabelPosition::UpperRight, y1.max(raised))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_corner_is_taken_and_headroom_made_when_none_is() {
        let plot = (800.0, 400.0);
        let labels = ["first line", "second"];
        // A line rising left to right: the upper left corner is free.
        let rising = [(0.0, 0.0), (1.0, 1.0)];
        let (c, top) = place_legend(plot, &labels, (0.0, 1.0, 0.0, 1.0), &[&rising]);
        assert!(matches!(c, SeriesLabelPosition::UpperLeft), "{c:?}");
        assert_eq!(top, 1.0);
        // A line along the top and one along the bottom, edge to edge:
        // every corner is crossed, so the top is raised until the data lie
        // below the legend's box and its clearance.
        let (high, low) = ([(0.0, 0.95), (1.0, 0.95)], [(0.0, 0.05), (1.0, 0.05)]);
        let series: [&[(f64, f64)]; 2] = [&high, &low];
        assert!(free_corner(plot, legend_size(&labels), (0.0, 1.0, 0.0, 1.0), &series).is_none());
        let (c, top) = place_legend(plot, &labels, (0.0, 1.0, 0.0, 1.0), &series);
        assert!(matches!(c, SeriesLabelPosition::UpperRight), "{c:?}");
        let legend_bottom_px = 5.0 + legend_size(&labels).1;
        let data_px = (top - 0.95) / top * plot.1;
        assert!(data_px > legend_bottom_px, "{data_px} px below the top");
        let found = free_corner(plot, legend_size(&labels), (0.0, 1.0, 0.0, top), &series);
        assert!(
            matches!(found, Some(SeriesLabelPosition::UpperRight)),
            "{found:?}"
        );
    }

    #[test]
    fn segments_enter_a_box_only_through_it() {
        let b = (0.0, 1.0, 0.0, 1.0);
        assert!(segment_enters((-1.0, 0.5), (2.0, 0.5), b));
        assert!(segment_enters((0.5, 0.5), (0.6, 0.6), b));
        assert!(!segment_enters((-1.0, 2.0), (2.0, 1.5), b));
        assert!(!segment_enters((-1.0, 0.5), (-0.1, 0.5), b));
        // Along an edge is not inside.
        assert!(!segment_enters((0.0, -1.0), (0.0, 2.0), b));
    }
}
