//! A canvas [`DrawingBackend`] for the page's charts that does the same drawing as
//! `plotters_canvas::CanvasBackend` with far less work per frame:
//!
//! - **Text is measured without layout.** plotters' wasm font measures each string by adding a
//!   `<span>` to the page and reading its `offsetWidth`/`offsetHeight`, which forces a layout of
//!   the whole document every time (a quarter of the page's frame, measured). Here the width
//!   comes from the canvas's `measureText` and the height from one such span per font (it does
//!   not depend on the text), and both are remembered across frames.
//! - **No redundant state.** Stroke and fill colours, line width, font, alignment and baseline
//!   are set only when they change (each set is a string built in wasm and parsed by the
//!   browser).
//! - **One stroke per run of lines.** Consecutive opaque lines and paths of one style (the
//!   dashes of a dashed series) go into one canvas path, stroked once when the style changes or
//!   anything else is drawn, so the z-order is kept.
//! - **Only the vertices a line needs.** A path's points (whole pixels) go through
//!   [`crate::chart::polyline`]'s exact reduction: repeats and points that continue a straight
//!   segment are left out, so a history of thousands of samples is stroked as the same line
//!   with a fifth of the vertices (and of the calls into the browser).
//! - **A 2 px line is four hairlines.** An opaque line of width 2 (the charts' data series) is
//!   stroked as four 1 px lines offset by half a pixel each way, a 2 × 2 brush: the same line
//!   to the eye (in the same place; a slanted one carries up to a sixth more ink, tested in
//!   tests/web.rs), but a 1 px stroke takes the rasteriser's hairline path, and a software canvas
//!   spent 2.5 of the time histories' 4 ms of raster per frame on its 2 px strokes (measured in
//!   headless Chromium: 4.1 → 2.4 ms). Translucent lines keep the plain stroke (overlapping
//!   hairlines would darken them).
//! - **Grid lines are rectangles.** A horizontal or vertical line is filled as the rectangle
//!   its stroke covers: the same pixels, a fraction of the raster time in a software canvas.

use std::cell::RefCell;
use std::collections::HashMap;

use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlElement, Path2d};

use crate::chart::polyline;

/// Remembered text sizes: (CSS font, text) → (width, height) px. Cleared when it grows past
/// [`TEXT_CACHE_MAX`] entries (tick labels of changing ranges keep adding new strings).
type TextCache = HashMap<(String, String), (u32, u32)>;
const TEXT_CACHE_MAX: usize = 4096;

thread_local! {
    static TEXT_SIZES: RefCell<TextCache> = RefCell::new(HashMap::new());
    /// Line height of each CSS font, px, as plotters' own measurement gives it.
    static FONT_HEIGHTS: RefCell<HashMap<String, u32>> = RefCell::new(HashMap::new());
}

/// A drawing failed in the browser.
#[derive(Debug)]
pub struct CanvasError(String);

impl std::fmt::Display for CanvasError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "canvas: {}", self.0)
    }
}

impl std::error::Error for CanvasError {}

fn js_err(e: JsValue) -> DrawingErrorKind<CanvasError> {
    DrawingErrorKind::DrawingError(CanvasError(
        e.as_string().unwrap_or_else(|| format!("{e:?}")),
    ))
}

/// A colour as the canvas wants it, `rgba(r,g,b,a)`.
fn css(c: BackendColor) -> String {
    let (r, g, b) = c.rgb;
    format!("rgba({r},{g},{b},{})", c.alpha)
}

/// The CSS font of a text style (the same string plotters-canvas sets).
fn font_of<S: BackendTextStyle>(style: &S) -> String {
    format!(
        "{} {}px {}",
        style.style().as_str(),
        style.size(),
        style.family().as_str()
    )
}

/// The line height of `font` (whose parts are `style`), px: what plotters' wasm font would
/// measure, read once per font from a span outside the view.
fn font_height<S: BackendTextStyle>(font: &str, style: &S) -> u32 {
    if let Some(h) = FONT_HEIGHTS.with(|m| m.borrow().get(font).copied()) {
        return h;
    }
    let measured = (|| {
        let doc = web_sys::window()?.document()?;
        let body = doc.body()?;
        let span = doc
            .create_element("span")
            .ok()?
            .dyn_into::<web_sys::HtmlElement>()
            .ok()?;
        span.set_text_content(Some("Xg"));
        // Through the CSSOM, not a style attribute: the page's Content-Security-Policy refuses
        // inline style attributes (style-src 'self'), and the span would not be styled.
        span.style()
            .set_css_text(&format!(
                "display: inline-block; font-family:{}; font-style:{}; font-size: {}px; position: fixed; top: 100%",
                style.family().as_str(),
                style.style().as_str(),
                style.size()
            ));
        body.append_child(&span).ok()?;
        let h = span.dyn_ref::<HtmlElement>().map(|e| e.offset_height());
        span.remove();
        h.map(|h| h.max(0) as u32)
    })();
    let h = measured.unwrap_or_else(|| (style.size() * 1.15).round() as u32);
    FONT_HEIGHTS.with(|m| m.borrow_mut().insert(font.to_string(), h));
    h
}

/// Offsets (px) of the four 1 px strokes that draw an opaque 2 px line: a 2 × 2 brush.
const HAIRLINE_BRUSH: [(f64, f64); 4] = [(-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)];

/// The canvas state this backend has set (None: unknown, set it before use).
#[derive(Default)]
struct State {
    stroke: Option<String>,
    line_width: Option<u32>,
    fill: Option<String>,
    font: Option<String>,
    align: Option<&'static str>,
    baseline: Option<&'static str>,
}

/// The page's canvas backend (see the module docs).
pub struct FastCanvas {
    canvas: HtmlCanvasElement,
    ctx: CanvasRenderingContext2d,
    state: State,
    /// Style (CSS colour, width) and the path being collected, if one is open.
    open: Option<(String, u32, Path2d)>,
    /// The reduced points of the path or polygon being drawn (kept to reuse its allocation).
    points: Vec<BackendCoord>,
}

impl FastCanvas {
    /// The backend of `canvas`, or None when it has no 2D context.
    pub fn new(canvas: HtmlCanvasElement) -> Option<FastCanvas> {
        let ctx = canvas
            .get_context("2d")
            .ok()??
            .dyn_into::<CanvasRenderingContext2d>()
            .ok()?;
        Some(FastCanvas {
            canvas,
            ctx,
            state: State::default(),
            open: None,
            points: Vec::new(),
        })
    }

    fn set_stroke(&mut self, color: &str, width: u32) {
        if self.state.stroke.as_deref() != Some(color) {
            self.ctx.set_stroke_style_str(color);
            self.state.stroke = Some(color.to_string());
        }
        if self.state.line_width != Some(width) {
            self.ctx.set_line_width(f64::from(width));
            self.state.line_width = Some(width);
        }
    }

    fn set_fill(&mut self, color: &str) {
        if self.state.fill.as_deref() != Some(color) {
            self.ctx.set_fill_style_str(color);
            self.state.fill = Some(color.to_string());
        }
    }

    /// Strokes the collected path, if any: a 2 px one as the [`HAIRLINE_BRUSH`]'s four 1 px
    /// strokes (see the module docs), any other width as one stroke.
    fn flush(&mut self) {
        let Some((color, width, path)) = self.open.take() else {
            return;
        };
        if width == 2 {
            self.set_stroke(&color, 1);
            for (dx, dy) in HAIRLINE_BRUSH {
                // Offsets of ±0.5 undo exactly: the transform is the identity again after.
                let _ = self.ctx.translate(dx, dy);
                self.ctx.stroke_with_path(&path);
                let _ = self.ctx.translate(-dx, -dy);
            }
        } else {
            self.set_stroke(&color, width);
            self.ctx.stroke_with_path(&path);
        }
    }

    /// Puts the polyline `points` on the collected path of this style, or, for a translucent
    /// colour, strokes it on its own at once.
    fn stroke_points(&mut self, color: BackendColor, width: u32, points: &[BackendCoord]) {
        let trace = |path: &Path2d| {
            if let Some((start, rest)) = points.split_first() {
                path.move_to(f64::from(start.0), f64::from(start.1));
                for p in rest {
                    path.line_to(f64::from(p.0), f64::from(p.1));
                }
            }
        };
        if let Some(path) = self.join(color, width) {
            trace(path);
        } else if let Ok(path) = Path2d::new() {
            trace(&path);
            self.set_stroke(&css(color), width);
            self.ctx.stroke_with_path(&path);
        }
    }

    /// The collected path of this style, opened if need be (so that it goes on the current
    /// one); None for a translucent colour, which is drawn on its own (overlaps of translucent
    /// strokes in one path would not blend as before).
    fn join(&mut self, color: BackendColor, width: u32) -> Option<&Path2d> {
        if color.alpha < 1.0 {
            self.flush();
            return None;
        }
        let c = css(color);
        let same = self
            .open
            .as_ref()
            .is_some_and(|(oc, ow, _)| *oc == c && *ow == width);
        if !same {
            self.flush();
            // Path2D's constructor cannot fail in a browser that has it; without it, the line
            // is drawn on its own.
            let path = Path2d::new().ok()?;
            self.open = Some((c, width, path));
        }
        self.open.as_ref().map(|(_, _, p)| p)
    }
}

impl Drop for FastCanvas {
    fn drop(&mut self) {
        self.flush();
    }
}

impl DrawingBackend for FastCanvas {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        (self.canvas.width(), self.canvas.height())
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.flush();
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.flush();
        self.set_fill(&css(color));
        self.ctx
            .fill_rect(f64::from(point.0), f64::from(point.1), 1.0, 1.0);
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let width = style.stroke_width();
        if from.0 == to.0 || from.1 == to.1 {
            // A horizontal or vertical line is the rectangle its stroke would cover (on the
            // half pixel, as plotters-canvas strokes it, with butt caps): the same pixels, but
            // a rectangle fill is a plain blit in a software canvas where a stroked path is
            // scan-converted with antialiasing (grid lines were most of a chart's raster time).
            self.flush();
            self.set_fill(&css(color));
            let w = f64::from(width.max(1));
            let (x0, x1) = (from.0.min(to.0), from.0.max(to.0));
            let (y0, y1) = (from.1.min(to.1), from.1.max(to.1));
            if from.0 == to.0 {
                let x = f64::from(from.0) - 0.5 - 0.5 * w;
                self.ctx.fill_rect(x, f64::from(y0), w, f64::from(y1 - y0));
            } else {
                let y = f64::from(from.1) - 0.5 - 0.5 * w;
                self.ctx.fill_rect(f64::from(x0), y, f64::from(x1 - x0), w);
            }
            return Ok(());
        }
        self.stroke_points(color, width, &[from, to]);
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.flush();
        let (x, y) = (f64::from(upper_left.0), f64::from(upper_left.1));
        let (w, h) = (
            f64::from(bottom_right.0 - upper_left.0),
            f64::from(bottom_right.1 - upper_left.1),
        );
        if fill {
            self.set_fill(&css(color));
            self.ctx.fill_rect(x, y, w, h);
        } else {
            self.set_stroke(&css(color), style.stroke_width());
            self.ctx.stroke_rect(x, y, w, h);
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let mut points = std::mem::take(&mut self.points);
        points.clear();
        for p in path {
            polyline::push_reduced(&mut points, p);
        }
        if points.is_empty() {
            self.points = points;
            return Ok(());
        }
        let width = style.stroke_width();
        self.stroke_points(color, width, &points);
        self.points = points;
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.flush();
        let mut points = std::mem::take(&mut self.points);
        points.clear();
        for p in vert {
            polyline::push_reduced(&mut points, p);
        }
        self.ctx.begin_path();
        if let Some((start, rest)) = points.split_first() {
            self.set_fill(&css(color));
            self.ctx.move_to(f64::from(start.0), f64::from(start.1));
            for p in rest {
                self.ctx.line_to(f64::from(p.0), f64::from(p.1));
            }
            self.ctx.close_path();
        }
        self.points = points;
        self.ctx.fill();
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.flush();
        if fill {
            self.set_fill(&css(color));
        } else {
            self.set_stroke(&css(color), style.stroke_width());
        }
        self.ctx.begin_path();
        self.ctx
            .arc(
                f64::from(center.0),
                f64::from(center.1),
                f64::from(radius),
                0.0,
                std::f64::consts::TAU,
            )
            .map_err(js_err)?;
        if fill {
            self.ctx.fill();
        } else {
            self.ctx.stroke();
        }
        Ok(())
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        let font = font_of(style);
        let key = (font, text.to_string());
        if let Some(size) = TEXT_SIZES.with(|m| m.borrow().get(&key).copied()) {
            return Ok(size);
        }
        let height = font_height(&key.0, style);
        // measureText needs the font set; this changes only the font, which draw_text sets
        // again when it differs (State::font is left as it was, so set it back).
        self.ctx.set_font(&key.0);
        let width = self.ctx.measure_text(text).map_err(js_err)?.width();
        if let Some(f) = &self.state.font {
            if *f != key.0 {
                self.ctx.set_font(f);
            }
        }
        let size = (width.round().max(0.0) as u32, height);
        TEXT_SIZES.with(|m| {
            let mut m = m.borrow_mut();
            if m.len() >= TEXT_CACHE_MAX {
                m.clear();
            }
            m.insert(key, size);
        });
        Ok(size)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.flush();
        let baseline = match style.anchor().v_pos {
            VPos::Top => "top",
            VPos::Center => "middle",
            VPos::Bottom => "bottom",
        };
        if self.state.baseline != Some(baseline) {
            self.ctx.set_text_baseline(baseline);
            self.state.baseline = Some(baseline);
        }
        let align = match style.anchor().h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "center",
        };
        if self.state.align != Some(align) {
            self.ctx.set_text_align(align);
            self.state.align = Some(align);
        }
        self.set_fill(&css(color));
        let font = font_of(style);
        if self.state.font.as_deref() != Some(font.as_str()) {
            self.ctx.set_font(&font);
            self.state.font = Some(font);
        }
        let degree: f64 = match style.transform() {
            FontTransform::None => 0.0,
            FontTransform::Rotate90 => 90.0,
            FontTransform::Rotate180 => 180.0,
            FontTransform::Rotate270 => 270.0,
        };
        if degree == 0.0 {
            self.ctx
                .fill_text(text, f64::from(pos.0), f64::from(pos.1))
                .map_err(js_err)?;
        } else {
            // The styles are set before save(), so restore() leaves them as State says.
            self.ctx.save();
            self.ctx
                .translate(f64::from(pos.0), f64::from(pos.1))
                .map_err(js_err)?;
            self.ctx.rotate(degree.to_radians()).map_err(js_err)?;
            self.ctx.fill_text(text, 0.0, 0.0).map_err(js_err)?;
            self.ctx.restore();
        }
        Ok(())
    }
}
