//! Small DOM helpers: lookups by id, text, listeners, downloads. Nothing here unwraps a value
//! that comes from JS; a missing element is skipped.

use std::cell::RefCell;
use std::collections::HashMap;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{
    Document, Element, HtmlCanvasElement, HtmlElement, HtmlInputElement, HtmlSelectElement, Window,
};

thread_local! {
    /// Displayed widths of canvases by id (see [`client_width`]).
    static CANVAS_WIDTHS: RefCell<HashMap<String, i32>> = RefCell::new(HashMap::new());
}

/// The displayed width of a canvas (`clientWidth`, px), read once and then kept until
/// [`keep_client_width`] is told of a change (the page's ResizeObserver): a frame has changed
/// the DOM by the time it draws, so reading `clientWidth` there forces a layout of the page.
pub fn client_width(c: &HtmlCanvasElement) -> i32 {
    let id = c.id();
    if let Some(w) = CANVAS_WIDTHS.with(|m| m.borrow().get(&id).copied()) {
        return w;
    }
    let w = c.client_width();
    CANVAS_WIDTHS.with(|m| m.borrow_mut().insert(id, w));
    w
}

/// Sizes the canvas's drawing buffer to its displayed width `css_w` (CSS px) and a height of
/// `aspect` times that, at least `min_h`; touches the buffer only when a size changed (that
/// clears it). Nothing happens while the canvas is not displayed (`css_w` 0).
pub fn fit_canvas(c: &HtmlCanvasElement, css_w: i32, aspect: f64, min_h: u32) {
    if css_w > 0 {
        let w = css_w as u32;
        let h = ((f64::from(w) * aspect) as u32).max(min_h);
        if c.width() != w {
            c.set_width(w);
        }
        if c.height() != h {
            c.set_height(h);
        }
    }
}

/// Keeps `width` as the displayed width of the canvas `id`; returns the width kept before.
pub fn keep_client_width(id: &str, width: i32) -> Option<i32> {
    CANVAS_WIDTHS.with(|m| m.borrow_mut().insert(id.to_string(), width))
}

/// The window (present on every page this module runs in).
pub fn window() -> Option<Window> {
    web_sys::window()
}

/// The document.
pub fn document() -> Option<Document> {
    window().and_then(|w| w.document())
}

/// Element by id, cast to `T`.
pub fn by_id<T: JsCast>(id: &str) -> Option<T> {
    document()?.get_element_by_id(id)?.dyn_into::<T>().ok()
}

/// Sets the text of an element.
pub fn set_text(id: &str, text: &str) {
    if let Some(e) = by_id::<Element>(id) {
        // Unchanged text is left alone: replacing it would still invalidate the layout.
        if e.text_content().as_deref() != Some(text) {
            // A lone text node gets its data changed in place: `textContent` would remove it
            // and insert a new one, which the browser styles and lays out anew (about twenty
            // numbers a frame of a drag).
            match e.first_child() {
                Some(c)
                    if c.node_type() == web_sys::Node::TEXT_NODE && c.next_sibling().is_none() =>
                {
                    c.set_node_value(Some(text))
                }
                _ => e.set_text_content(Some(text)),
            }
        }
    }
}

/// Shows or hides an element.
pub fn set_hidden(id: &str, hidden: bool) {
    if let Some(e) = by_id::<HtmlElement>(id) {
        if e.hidden() != hidden {
            e.set_hidden(hidden);
        }
    }
}

/// The value of an input.
pub fn input_value(id: &str) -> Option<String> {
    by_id::<HtmlInputElement>(id).map(|i| i.value())
}

/// Sets the value of an input.
pub fn set_input(id: &str, value: &str) {
    if let Some(i) = by_id::<HtmlInputElement>(id) {
        if i.value() != value {
            i.set_value(value);
        }
    }
}

/// The value of a select.
pub fn select_value(id: &str) -> Option<String> {
    by_id::<HtmlSelectElement>(id).map(|s| s.value())
}

/// A number typed into an input, with a message naming `what` when it is not one.
pub fn number(id: &str, what: &str) -> Result<f64, String> {
    let text = input_value(id).unwrap_or_default();
    let v: f64 = text
        .trim()
        .replace(',', ".")
        .parse()
        .map_err(|_| format!("{what}: `{text}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{what}: must be finite"))
    }
}

/// Marks an input invalid (or valid) for assistive technology and the CSS.
pub fn mark_invalid(id: &str, invalid: bool) {
    if let Some(e) = by_id::<Element>(id) {
        let _ = if invalid {
            e.set_attribute("aria-invalid", "true")
        } else {
            e.remove_attribute("aria-invalid")
        };
    }
}

/// Adds a listener that lives as long as the page.
///
/// The handler is an `Fn`: an event dispatched from inside another handler (synchronously, as
/// a drawing or a `dispatchEvent` can) may call it again while it runs, which a `FnMut`
/// closure refuses with a JS exception (wasm-bindgen guards its `&mut`), dropping the event.
/// The page's handlers hand their work to `on_app`, which queues it while the page is busy.
pub fn listen(target: &web_sys::EventTarget, event: &str, f: impl Fn(web_sys::Event) + 'static) {
    let closure = Closure::<dyn Fn(web_sys::Event)>::new(f);
    let _ = target.add_event_listener_with_callback(event, closure.as_ref().unchecked_ref());
    closure.forget();
}

/// Adds a listener to the element with this id (no-op if it is missing).
pub fn listen_id(id: &str, event: &str, f: impl Fn(web_sys::Event) + 'static) {
    if let Some(e) = by_id::<web_sys::EventTarget>(id) {
        listen(&e, event, f);
    }
}

/// Holds the text box `id` to `limit` characters. A paste or drop that would exceed it is
/// refused in `beforeinput`, before the browser inserts it (laying out ten million characters
/// freezes the page for tens of seconds); text that got in another way (a script, a form
/// restore) is emptied in `input`. `refused(characters, what happened)` tells the user.
pub fn bound_text_box(id: &'static str, limit: crate::bounds::Bound, refused: fn(f64, &str)) {
    listen_id(id, "beforeinput", move |e| {
        let Some(ie) = e.dyn_ref::<web_sys::InputEvent>() else {
            return;
        };
        let incoming = ie
            .data()
            .map(|d| d.encode_utf16().count())
            .or_else(|| {
                ie.data_transfer()
                    .and_then(|dt| dt.get_data("text/plain").ok())
                    .map(|d| d.encode_utf16().count())
            })
            .unwrap_or(0);
        let current = by_id::<web_sys::HtmlTextAreaElement>(id).map_or(0, |t| t.text_length());
        let total = f64::from(current) + incoming as f64;
        if !limit.contains(total) {
            e.prevent_default();
            refused(total, "nothing was pasted; the box is as it was");
        }
    });
    listen_id(id, "input", move |_| {
        let Some(t) = by_id::<web_sys::HtmlTextAreaElement>(id) else {
            return;
        };
        let n = f64::from(t.text_length());
        if !limit.contains(n) {
            t.set_value("");
            refused(n, "the box was emptied");
        }
    });
}

/// Offers `data` as a file download.
pub fn download_text(name: &str, mime: &str, data: &str) -> Result<(), JsValue> {
    let parts = js_sys::Array::of1(&JsValue::from_str(data));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let r = download_url(name, &url);
    web_sys::Url::revoke_object_url(&url)?;
    r
}

/// Clicks a temporary download link to `url`.
pub fn download_url(name: &str, url: &str) -> Result<(), JsValue> {
    let doc = document().ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = doc.create_element("a")?.dyn_into()?;
    a.set_href(url);
    a.set_download(name);
    let body = doc.body().ok_or("no body")?;
    body.append_child(&a)?;
    a.click();
    body.remove_child(&a)?;
    Ok(())
}

/// `performance.now()` in ms (0 when unavailable).
pub fn now_ms() -> f64 {
    window()
        .and_then(|w| w.performance())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// Text made safe to put into HTML (`&`, `<`, `>`, `"` and `'` escaped).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}
