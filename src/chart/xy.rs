//! The line chart every chart of the designer is: series, markers, vertical lines, axes, and
//! [`draw_xy`], which draws one and returns its [`PlotFrame`]; [`decimate`] thins a line to
//! what the pixels can show.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stroke {
    /// Solid line of this width (px).
    Solid(u32),
    /// Dashed line of this width (px).
    Dashed(u32),
    /// Dots of this radius (px), no line.
    Points(u32),
}

/// One data series.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values (same length as `x`; non-finite values break the line).
    pub y: Vec<f64>,
    /// Colour.
    pub color: RGBColor,
    /// Line or points.
    pub stroke: Stroke,
}

/// A labelled point mark (lift-off, dip, the speed shown in the animation).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Position in data coordinates.
    pub x: f64,
    /// Position in data coordinates.
    pub y: f64,
    /// Text drawn beside it.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
}

/// A line chart: series, markers, vertical lines, axes with labels and units.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct XyChart {
    /// Caption on top.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Fixed x range (None: from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (None: from the data, with 8 % headroom).
    pub y_range: Option<(f64, f64)>,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Labelled marks, drawn last.
    pub markers: Vec<Marker>,
    /// Vertical lines (x, colour, label).
    pub vlines: Vec<(f64, RGBColor, String)>,
    /// The fine grid: plotters' unlabelled lines between the labelled ones (ten to a
    /// division, when the plotting area is at least 420 px wide). The time histories, six
    /// small panels, go without it: it was a third of their raster time in the page (about
    /// 660 rectangles a frame), and panels read better with the labelled grid only.
    pub fine_grid: bool,
}

/// Where the plotting area of a drawn chart is, to map pointer positions back to data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotFrame {
    /// Pixel range of the plotting area, x (left, right).
    pub px: (i32, i32),
    /// Pixel range of the plotting area, y (top, bottom).
    pub py: (i32, i32),
    /// Data range shown, x.
    pub x: (f64, f64),
    /// Data range shown, y.
    pub y: (f64, f64),
}

impl PlotFrame {
    /// Data coordinates of a pixel of the drawing (may lie outside the ranges).
    pub fn to_data(&self, px: f64, py: f64) -> (f64, f64) {
        let fx = (px - self.px.0 as f64) / f64::from((self.px.1 - self.px.0).max(1));
        let fy = (py - self.py.0 as f64) / f64::from((self.py.1 - self.py.0).max(1));
        (
            self.x.0 + fx * (self.x.1 - self.x.0),
            self.y.1 - fy * (self.y.1 - self.y.0),
        )
    }
}

pub(super) fn range_of<'a>(values: impl Iterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

pub(super) fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 {
        let d = lo.abs().max(1.0) * 0.1;
        (lo - d, hi + d)
    } else {
        (lo - frac * span, hi + frac * span)
    }
}

/// Draws `chart` filling `area`.
pub fn draw_xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &XyChart,
) -> Result<PlotFrame, ChartError> {
    area.fill(&WHITE).map_err(err)?;
    let (w, _) = area.dim_in_pixel();
    let fs = font_px(w);
    let x_range = chart
        .x_range
        .or_else(|| range_of(chart.series.iter().flat_map(|s| s.x.iter())))
        .map(|r| padded(r, 0.0))
        .unwrap_or((0.0, 1.0));
    let y_range = chart
        .y_range
        .or_else(|| {
            range_of(
                chart
                    .series
                    .iter()
                    .flat_map(|s| s.y.iter())
                    .chain(chart.markers.iter().map(|m| &m.y)),
            )
            .map(|r| padded(r, 0.08))
        })
        .unwrap_or((0.0, 1.0));
    let body = area.titled(&chart.title, (FONT, fs + 2)).map_err(err)?;
    // `below`: px kept under the axis for a legend that would hide data in every corner.
    let build = |below: u32| {
        ChartBuilder::on(&body)
            .margin(8)
            .margin_right(fs * 2)
            .margin_bottom(8 + below)
            .x_label_area_size(fs * 3)
            .y_label_area_size(fs * 4)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(err)
    };
    let mut ctx = build(0)?;
    // Each series cut at its non-finite values (gaps stay gaps) and thinned to what the plot's
    // columns can show, once: the legend, the labels and the drawing all use these pieces. A
    // legend below the plot changes its height only, so the columns stay.
    let (plot_w, _) = ctx.plotting_area().dim_in_pixel();
    let lines: Vec<DrawnLine> = chart
        .series
        .iter()
        .map(|s| (s.stroke, finite_pieces(s, x_range, plot_w as usize)))
        .collect();
    // The legend: one entry per labelled series that has a point to show.
    let legend: Vec<(&str, RGBColor, Stroke)> = chart
        .series
        .iter()
        .filter(|s| {
            !s.label.is_empty()
                && s.x
                    .iter()
                    .zip(&s.y)
                    .any(|(x, y)| x.is_finite() && y.is_finite())
        })
        .map(|s| (s.label.as_str(), s.color, s.stroke))
        .collect();
    let placement = if legend.is_empty() {
        None
    } else {
        let (px, py) = ctx.plotting_area().get_pixel_range();
        let ink = ink_of(&lines, &chart.markers, |x, y| {
            let (bx, by) = ctx.backend_coord(&(x, y));
            (bx - px.start, by - py.start)
        });
        let plot = ctx.plotting_area().strip_coord_spec();
        let boxed = legend_box(&plot, &legend, fs - 1)?;
        match best_corner(&plot, &boxed, &ink) {
            Some(at) => Some(Legend::Corner(boxed, at)),
            None => {
                let (bw, _) = body.dim_in_pixel();
                let row = legend_rows(&body, &legend, fs - 1, bw.saturating_sub(fs * 4 + 16))?;
                ctx = build(row.height)?;
                Some(Legend::Below(row))
            }
        }
    };
    // The fine grid is one canvas stroke per line; small panels read better without it.
    let light = if plot_w < 420 || !chart.fine_grid {
        RGBColor(0xee, 0xee, 0xee).mix(0.0)
    } else {
        RGBColor(0xee, 0xee, 0xee).mix(1.0)
    };
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((FONT, fs))
        .axis_desc_style((FONT, fs))
        .light_line_style(light)
        .bold_line_style(RGBColor(0xd4, 0xd4, 0xd4))
        .x_labels(8)
        .y_labels(6)
        .x_label_formatter(&|v| plain_number(*v))
        .y_label_formatter(&|v| plain_number(*v))
        .draw()
        .map_err(err)?;
    for (s, (_, pieces)) in chart.series.iter().zip(&lines) {
        let color = s.color;
        for seg in pieces {
            let seg = seg.iter().copied();
            match s.stroke {
                Stroke::Solid(wd) => ctx
                    .draw_series(LineSeries::new(seg, color.stroke_width(wd)))
                    .map_err(err)?,
                Stroke::Dashed(wd) => ctx
                    .draw_series(DashedLineSeries::new(seg, 8, 5, color.stroke_width(wd)))
                    .map_err(err)?,
                Stroke::Points(r) => ctx
                    .draw_series(seg.map(|p| Circle::new(p, r, color.filled()).into_dyn()))
                    .map_err(err)?,
            };
        }
    }
    for (x, color, label) in &chart.vlines {
        ctx.draw_series(DashedLineSeries::new(
            vec![(*x, y_range.0), (*x, y_range.1)],
            4,
            4,
            color.stroke_width(1),
        ))
        .map_err(err)?;
        if !label.is_empty() {
            ctx.draw_series(std::iter::once(Text::new(
                label.clone(),
                (*x, y_range.1),
                (FONT, fs - 1).into_font().color(color),
            )))
            .map_err(err)?;
        }
    }
    let (px, py) = ctx.plotting_area().get_pixel_range();
    let mut taken: Vec<LabelBox> = Vec::new();
    let ink = if chart.markers.iter().any(|m| !m.label.is_empty()) {
        ink_of(&lines, &chart.markers, |x, y| ctx.backend_coord(&(x, y)))
    } else {
        Vec::new()
    };
    for m in &chart.markers {
        let color = m.color;
        ctx.draw_series(std::iter::once(
            EmptyElement::at((m.x, m.y)) + Cross::new((0, 0), 7, color.stroke_width(3)),
        ))
        .map_err(err)?;
        if m.label.is_empty() {
            continue;
        }
        let font = (FONT, fs).into_font().color(&color);
        let (w, h) = area.estimate_text_size(&m.label, &font).map_err(err)?;
        let at = ctx.backend_coord(&(m.x, m.y));
        let b = place_label(
            at,
            (w as i32, h as i32),
            (px.start, px.end),
            (py.start, py.end),
            &taken,
            &ink,
        );
        // A pale ground under the text, so that it reads over the lines it crosses (`area`
        // draws relative to its own corner; the boxes are in canvas pixels).
        let (ox, oy) = area.get_base_pixel();
        area.draw(&Rectangle::new(
            [
                (b.x0 - 2 - ox, b.y0 - 1 - oy),
                (b.x1 + 2 - ox, b.y1 + 1 - oy),
            ],
            WHITE.mix(0.8).filled(),
        ))
        .map_err(err)?;
        area.draw(&Text::new(m.label.clone(), (b.x0 - ox, b.y0 - oy), font))
            .map_err(err)?;
        taken.push(b);
    }
    match placement {
        Some(Legend::Corner(boxed, at)) => {
            draw_legend_box(&ctx.plotting_area().strip_coord_spec(), &legend, &boxed, at)?
        }
        Some(Legend::Below(row)) => {
            // Under the axis title, from the plot's left edge.
            let (_, ah) = area.dim_in_pixel();
            draw_legend_rows(
                area,
                &legend,
                &row,
                px.start,
                ah as i32 - 6 - row.height as i32,
            )?
        }
        None => {}
    }
    area.present().map_err(err)?;
    Ok(PlotFrame {
        px: (px.start, px.end),
        py: (py.start, py.end),
        x: x_range,
        y: y_range,
    })
}

/// A marker label's box on the canvas, px (left, top, right, bottom).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LabelBox {
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge.
    pub x1: i32,
    /// Bottom edge.
    pub y1: i32,
}

impl LabelBox {
    /// Whether the two boxes come within `pad` px of each other.
    fn near(&self, o: &LabelBox, pad: i32) -> bool {
        self.x0 < o.x1 + pad && o.x0 < self.x1 + pad && self.y0 < o.y1 + pad && o.y0 < self.y1 + pad
    }

    fn holds(&self, p: (i32, i32)) -> bool {
        (self.x0..=self.x1).contains(&p.0) && (self.y0..=self.y1).contains(&p.1)
    }
}

/// Where the label (`size` px) of a marker at `at` goes. The places tried are beside the mark:
/// right and above it, left and above, right and below, left and below, then the same a line
/// further out. Of those inside the plotting area (`xs`, `ys`, px), the one that comes near no
/// label already placed (`taken`) and covers the fewest points of the data's `ink` wins, the
/// earlier on a tie; when none is inside, the first is moved into the area. So a mark near the
/// right edge is labelled to its left, two marks close together (a lift-off and a
/// comfort-limited speed) do not write over each other, and a label leaves a curve alone where
/// it can.
pub fn place_label(
    at: (i32, i32),
    size: (i32, i32),
    xs: (i32, i32),
    ys: (i32, i32),
    taken: &[LabelBox],
    ink: &[(i32, i32)],
) -> LabelBox {
    let (w, h) = size;
    let gap = 8;
    let boxed = |x0: i32, y0: i32| LabelBox {
        x0,
        y0,
        x1: x0 + w,
        y1: y0 + h,
    };
    let (right, left) = (at.0 + gap, at.0 - gap - w);
    let (above, below) = (at.1 - h - 2, at.1 + gap);
    let candidates = [
        boxed(right, above),
        boxed(left, above),
        boxed(right, below),
        boxed(left, below),
        boxed(right, above - h),
        boxed(left, above - h),
        boxed(right, below + h),
        boxed(left, below + h),
    ];
    let inside = |b: &LabelBox| b.x0 >= xs.0 && b.x1 <= xs.1 && b.y0 >= ys.0 && b.y1 <= ys.1;
    let cost = |b: &LabelBox| {
        let crowded = taken.iter().any(|t| t.near(b, 4));
        (crowded, ink.iter().filter(|&&p| b.holds(p)).count())
    };
    if let Some(b) = candidates
        .iter()
        .filter(|b| inside(b))
        .min_by_key(|b| cost(b))
    {
        return *b;
    }
    // Too close to a corner for any side: the first box shifted into the area (its left and
    // top edges win when the label is larger than the area).
    let b = candidates[0];
    let x0 = b.x0.min(xs.1 - w).max(xs.0);
    let y0 = b.y0.min(ys.1 - h).max(ys.0);
    boxed(x0, y0)
}

/// A series as drawn: its stroke and its finite pieces ([`finite_pieces`]).
pub(super) type DrawnLine = (Stroke, Vec<Vec<(f64, f64)>>);

/// A series' finite pieces (cut at its non-finite values, empty pieces left out), each line
/// thinned by [`decimate`] to `columns` columns over `x_range`; points stay as they are.
fn finite_pieces(s: &Series, x_range: (f64, f64), columns: usize) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&x, &y) in s.x.iter().zip(&s.y) {
        if x.is_finite() && y.is_finite() {
            if let Some(seg) = pieces.last_mut() {
                seg.push((x, y));
            }
        } else if pieces.last().is_some_and(|seg| !seg.is_empty()) {
            pieces.push(Vec::new());
        }
    }
    pieces.retain(|p| !p.is_empty());
    match s.stroke {
        Stroke::Points(_) => pieces,
        _ => pieces
            .into_iter()
            .map(|p| decimate(p, x_range, columns))
            .collect(),
    }
}

/// Thins a line to what `columns` pixel columns can show: in each column the first, the
/// lowest, the highest and the last point, in order (peaks survive). Lines with at most two
/// points per column are returned as they are.
pub fn decimate(points: Vec<(f64, f64)>, x_range: (f64, f64), columns: usize) -> Vec<(f64, f64)> {
    let columns = columns.max(1);
    if points.len() <= 2 * columns {
        return points;
    }
    let span = (x_range.1 - x_range.0).max(1e-300);
    let column = |x: f64| (((x - x_range.0) / span) * columns as f64).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut i = 0;
    // Each point's column is computed once: the one that ends a column starts the next.
    let mut c = column(points[0].0);
    while i < points.len() {
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        let mut next = None;
        while j + 1 < points.len() {
            let cj = column(points[j + 1].0);
            if cj != c {
                next = Some(cj);
                break;
            }
            j += 1;
            if points[j].1 < points[lo].1 {
                lo = j;
            }
            if points[j].1 > points[hi].1 {
                hi = j;
            }
        }
        let (a, b) = if lo < hi { (lo, hi) } else { (hi, lo) };
        for idx in [i, a, b, j] {
            if out.last() != Some(&points[idx]) {
                out.push(points[idx]);
            }
        }
        i = j + 1;
        if let Some(nc) = next {
            c = nc;
        }
    }
    out
}
