//! The browser page (wasm32 only): the one place with JS-facing code.
//!
//! For now it only proves the module loads: [`start`] installs the panic hook, then marks the
//! page ready (`<body data-ready="true">`) and says so in `#status`. The designer's controls and
//! charts will be wired here, calling the core (`model`, `profile`, `sim`, `metrics`) and
//! nothing calling back.

use wasm_bindgen::prelude::*;

/// Entry point, run by the wasm-bindgen glue as soon as the module is instantiated.
///
/// Sets `console_error_panic_hook` first so that any later panic shows its message in the
/// browser console. Errors (a missing `document`, say) are returned to JS, never unwrapped.
#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    console_error_panic_hook::set_once();
    mark_ready()
}

/// Sets `document.body.dataset.ready = "true"` and writes "module loaded" into `#status`.
fn mark_ready() -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|window| window.document())
        .ok_or_else(|| JsValue::from_str("no window.document"))?;
    if let Some(status) = document.get_element_by_id("status") {
        status.set_text_content(Some("module loaded"));
    }
    let body = document
        .body()
        .ok_or_else(|| JsValue::from_str("document has no <body>"))?;
    body.dataset().set("ready", "true")
}
