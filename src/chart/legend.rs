//! Legends measured through the backend: in a free corner of the plot, or in rows under it.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;

/// Where a chart's legend goes.
pub(super) enum Legend {
    /// In the plotting area, at this corner (area pixels).
    Corner(LegendBox, (i32, i32)),
    /// In rows under the plot (every corner would hide data).
    Below(LegendRows),
}

/// A legend laid out as plotters' own series labels are (30 px of sample, 10 px margins,
/// lines 1.25 font sizes apart), but measured through the backend: plotters' series labels
/// measure text through its font, which in the browser adds a `<span>` to the page and forces
/// a layout of the whole document per label.
pub(super) struct LegendBox {
    /// (entry, text, top offset, height) per line.
    pub(super) lines: Vec<(usize, String, i32, i32)>,
    pub(super) w: i32,
    pub(super) h: i32,
    pub(super) style: TextStyle<'static>,
}

pub(super) const LEGEND_SAMPLE: i32 = 30;
pub(super) const LEGEND_MARGIN: i32 = 10;
pub(super) const LEGEND_INSET: i32 = 5;

/// Every point a legend or a label should not hide: the points of the lines as drawn
/// (`lines`: each series' stroke and finite pieces, as [`finite_pieces`] cuts and thins them),
/// their lines followed every 8 px (a long straight piece has no points of its own), and the
/// markers, through `to_px`.
pub(super) fn ink_of(
    lines: &[DrawnLine],
    markers: &[Marker],
    to_px: impl Fn(f64, f64) -> (i32, i32),
) -> Vec<(i32, i32)> {
    let mut ink = Vec::new();
    for (stroke, pieces) in lines {
        for piece in pieces {
            let mut last: Option<(i32, i32)> = None;
            for &(x, y) in piece {
                let p = to_px(x, y);
                if let (Some(q), false) = (last, matches!(stroke, Stroke::Points(_))) {
                    let steps = ((p.0 - q.0).abs().max((p.1 - q.1).abs()) / 8).min(512);
                    for k in 1..steps {
                        let f = f64::from(k) / f64::from(steps);
                        ink.push((
                            q.0 + (f * f64::from(p.0 - q.0)) as i32,
                            q.1 + (f * f64::from(p.1 - q.1)) as i32,
                        ));
                    }
                }
                ink.push(p);
                last = Some(p);
            }
        }
    }
    for m in markers {
        ink.push(to_px(m.x, m.y));
    }
    ink
}

/// Lays the legend out for `area` (a label wider than the area wraps at spaces onto lines of
/// its own: a long design description on a narrow screen).
pub(super) fn legend_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, Stroke)],
    font_px: u32,
) -> Result<LegendBox, ChartError> {
    let style: TextStyle<'_> = (FONT, font_px).into_font().into();
    let max_w =
        (area.dim_in_pixel().0 as i32 - LEGEND_INSET - LEGEND_SAMPLE - 2 * LEGEND_MARGIN - 4)
            .max(40);
    let width = |t: &str| -> Result<i32, ChartError> {
        Ok(area.estimate_text_size(t, &style).map_err(err)?.0 as i32)
    };
    let mut lines: Vec<(usize, String, i32, i32)> = Vec::with_capacity(entries.len());
    let (mut w, mut h) = (0i32, 0i32);
    let mut row = 0usize;
    for (i, (label, _, _)) in entries.iter().enumerate() {
        let mut parts: Vec<String> = Vec::new();
        for word in label.split(' ') {
            match parts.last_mut() {
                Some(last) if width(&format!("{last} {word}"))? <= max_w => {
                    last.push(' ');
                    last.push_str(word);
                }
                _ => parts.push(word.to_string()),
            }
        }
        for text in parts {
            let (dx, dy) = area.estimate_text_size(&text, &style).map_err(err)?;
            let y = (row as f64 * f64::from(font_px) * 1.25).round() as i32;
            w = w.max(dx as i32);
            h = h.max(y + dy as i32);
            lines.push((i, text, y, dy as i32));
            row += 1;
        }
    }
    Ok(LegendBox {
        lines,
        w: w + LEGEND_SAMPLE + 2 * LEGEND_MARGIN,
        h: h + 2 * LEGEND_MARGIN,
        style,
    })
}

/// The corner of `area` where the legend hides none of `ink` (upper left first, then upper
/// right, lower left, lower right); None when it would hide data in every corner.
pub(super) fn best_corner<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    boxed: &LegendBox,
    ink: &[(i32, i32)],
) -> Option<(i32, i32)> {
    let (aw, ah) = area.dim_in_pixel();
    let far_x = (aw as i32 - LEGEND_INSET - boxed.w).max(LEGEND_INSET);
    let far_y = (ah as i32 - LEGEND_INSET - boxed.h).max(LEGEND_INSET);
    [
        (LEGEND_INSET, LEGEND_INSET),
        (far_x, LEGEND_INSET),
        (LEGEND_INSET, far_y),
        (far_x, far_y),
    ]
    .into_iter()
    .find(|&(x0, y0)| {
        !ink.iter()
            .any(|&(x, y)| x >= x0 && x <= x0 + boxed.w && y >= y0 && y <= y0 + boxed.h)
    })
}

/// Draws a laid-out legend box with its upper left corner at `at` of `area`.
pub(super) fn draw_legend_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, Stroke)],
    boxed: &LegendBox,
    at: (i32, i32),
) -> Result<(), ChartError> {
    let corners = [at, (at.0 + boxed.w, at.1 + boxed.h)];
    area.draw(&Rectangle::new(corners, WHITE.mix(0.85).filled()))
        .map_err(err)?;
    area.draw(&Rectangle::new(corners, RGBColor(0xbb, 0xbb, 0xbb)))
        .map_err(err)?;
    let mut previous = None;
    for (i, text, y, dy) in &boxed.lines {
        let (_, color, stroke) = entries[*i];
        let top = at.1 + LEGEND_MARGIN + y;
        area.draw(&Text::new(
            text.clone(),
            (at.0 + LEGEND_SAMPLE + LEGEND_MARGIN, top),
            boxed.style.clone(),
        ))
        .map_err(err)?;
        // The sample beside the first line of each entry.
        if previous == Some(*i) {
            continue;
        }
        previous = Some(*i);
        draw_sample(area, color, stroke, (at.0 + LEGEND_MARGIN, top + dy / 2))?;
    }
    Ok(())
}

/// A legend's line or dot sample, 18 px wide from `(x, y)` (its middle height).
pub(super) fn draw_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    color: RGBColor,
    stroke: Stroke,
    (x, y): (i32, i32),
) -> Result<(), ChartError> {
    match stroke {
        Stroke::Points(r) => area.draw(&Circle::new((x + 9, y), r.max(3), color.filled())),
        Stroke::Solid(wd) | Stroke::Dashed(wd) => area.draw(&PathElement::new(
            vec![(x, y), (x + 18, y)],
            color.stroke_width(wd.max(2)),
        )),
    }
    .map_err(err)
}

/// A legend in rows under the plot: entries side by side, wrapping at `max_w` px.
pub(super) struct LegendRows {
    /// (entry, x offset, row) per entry.
    pub(super) at: Vec<(usize, i32, i32)>,
    pub(super) line_h: i32,
    pub(super) height: u32,
    pub(super) style: TextStyle<'static>,
}

pub(super) fn legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, Stroke)],
    font_px: u32,
    max_w: u32,
) -> Result<LegendRows, ChartError> {
    const GAP: i32 = 18;
    let style: TextStyle<'_> = (FONT, font_px).into_font().into();
    let line_h = (f64::from(font_px) * 1.35).round() as i32;
    let (mut x, mut row) = (0i32, 0i32);
    let mut at = Vec::with_capacity(entries.len());
    for (i, (label, _, _)) in entries.iter().enumerate() {
        let w = 24 + area.estimate_text_size(label, &style).map_err(err)?.0 as i32;
        if x > 0 && x + w > max_w as i32 {
            (x, row) = (0, row + 1);
        }
        at.push((i, x, row));
        x += w + GAP;
    }
    Ok(LegendRows {
        at,
        line_h,
        height: ((row + 1) * line_h + 4) as u32,
        style,
    })
}

/// Draws legend rows with their top left at `(x0, y0)` of `area`.
pub(super) fn draw_legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor, Stroke)],
    rows: &LegendRows,
    x0: i32,
    y0: i32,
) -> Result<(), ChartError> {
    for &(i, x, row) in &rows.at {
        let (label, color, stroke) = entries[i];
        let top = y0 + row * rows.line_h;
        draw_sample(area, color, stroke, (x0 + x, top + rows.line_h / 2))?;
        area.draw(&Text::new(
            label.to_string(),
            (
                x0 + x + 24,
                top + (rows.line_h - rows.style.font.get_size() as i32) / 2,
            ),
            rows.style.clone(),
        ))
        .map_err(err)?;
    }
    Ok(())
}
