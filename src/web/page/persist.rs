//! Persisting: the design from the link or localStorage at start, and saving it after changes;
//! the input sections' fields (`design::workspace`), kept in localStorage only.

use super::*;
use crate::design::workspace::{Workspace, WORKSPACE_KEY};

/// The design of the link, else the saved one, else the default; with a note on what failed.
pub(super) fn initial_design() -> (Design, String) {
    let hash = dom::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default();
    let mut note = String::new();
    match Design::from_hash(&hash) {
        Ok(Some(d)) => return (d, note),
        Ok(None) => {}
        Err(e) => {
            note = format!("This link's design could not be read ({e}); showing the last saved design instead.");
        }
    }
    let stored = match read_storage() {
        Ok(text) => text,
        Err(e) => {
            let _ = write!(
                note,
                " This browser refuses its storage ({e}): the design is kept in the link only."
            );
            None
        }
    };
    if let Some(text) = stored {
        match Design::from_json(&text) {
            Ok(d) => return (d, note),
            Err(e) => {
                let _ = write!(
                    note,
                    " The saved design could not be read ({e}); starting from the default."
                );
            }
        }
    }
    (Design::default(), note.trim().to_string())
}

/// The saved design's text, if any; Err names why the browser's storage cannot be read
/// (storage switched off, or a sandboxed page: `localStorage` itself throws).
fn read_storage() -> Result<Option<String>, String> {
    read_key(STORAGE_KEY)
}

/// The browser's localStorage, or why there is none.
fn local_storage() -> Result<web_sys::Storage, String> {
    dom::window()
        .ok_or("no window")?
        .local_storage()
        .map_err(|e| js_error(&e))?
        .ok_or_else(|| "no localStorage".to_string())
}

/// The text stored under `key`, if any (none without a window); Err names why the storage
/// cannot be read.
fn read_key(key: &str) -> Result<Option<String>, String> {
    if dom::window().is_none() {
        return Ok(None);
    }
    local_storage()?.get_item(key).map_err(|e| js_error(&e))
}

/// Stores `text` under `key`; Err names why the browser refused.
fn write_key(key: &str, text: &str) -> Result<(), String> {
    local_storage()?
        .set_item(key, text)
        .map_err(|e| js_error(&e))
}

/// Says a save's outcome once per change of it: `refused` (given the error) when saving starts
/// failing, `again` when it works again; nothing while it stays as it was. `failed` holds the
/// last outcome.
fn say_once(
    failed: &mut bool,
    saved: Result<(), String>,
    again: &str,
    refused: impl FnOnce(&str) -> String,
) {
    match (saved, *failed) {
        (Ok(()), true) => {
            *failed = false;
            message(again);
        }
        (Err(e), false) => {
            *failed = true;
            message(&refused(&e));
        }
        _ => {}
    }
}

/// (Re)starts the 400 ms timer `timer` of the callback in `cb`: a burst of changes saves once.
fn debounce(timer: &mut Option<i32>, cb: &'static std::thread::LocalKey<TimerCallback>) {
    let Some(w) = dom::window() else { return };
    if let Some(t) = timer.take() {
        w.clear_timeout_with_handle(t);
    }
    cb.with(|c| {
        if let Some(cb) = c.borrow().as_ref() {
            *timer = w
                .set_timeout_with_callback_and_timeout_and_arguments_0(
                    cb.as_ref().unchecked_ref(),
                    400,
                )
                .ok();
        }
    });
}

/// A thrown JS value as a short text (a DOMException's name and message).
fn js_error(e: &JsValue) -> String {
    e.dyn_ref::<js_sys::Error>()
        .map(|x| format!("{}: {}", String::from(x.name()), String::from(x.message())))
        .or_else(|| e.as_string())
        .unwrap_or_else(|| format!("{e:?}"))
}

impl Page {
    pub(super) fn schedule_persist(&mut self) {
        debounce(&mut self.persist_timer, &PERSIST_CB);
    }

    pub(super) fn persist(&mut self) {
        let Some(w) = dom::window() else { return };
        // Serialised once for both the link and the storage.
        let json = self.design.to_compact_json();
        let hash = Design::hash_of_json(&json);
        if let Ok(h) = w.history() {
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&hash));
        }
        // Said once per failure, not at every save: the link still holds the design.
        say_once(
            &mut self.storage_failed,
            write_key(STORAGE_KEY, &json),
            "The design is saved in this browser again.",
            |e| {
                format!(
                    "This browser refused to save the design ({e}). It is kept in the link: \
                     copy the link (or export the JSON) to keep it."
                )
            },
        );
    }
}

// ---------- the input sections' fields (design::workspace) ----------

/// The text of a kept field: a text box's, an input's or a select's value.
fn field_value(id: &str) -> Option<String> {
    let e = by_id::<Element>(id)?;
    if let Some(t) = e.dyn_ref::<HtmlTextAreaElement>() {
        return Some(t.value());
    }
    if let Some(i) = e.dyn_ref::<HtmlInputElement>() {
        return Some(i.value());
    }
    e.dyn_ref::<HtmlSelectElement>()
        .map(HtmlSelectElement::value)
}

/// Puts a kept text back into its field. A select takes it only if it still offers that
/// value (it keeps its own otherwise); false when the field did not take it.
fn set_field(id: &str, value: &str) -> bool {
    let Some(e) = by_id::<Element>(id) else {
        return false;
    };
    if let Some(t) = e.dyn_ref::<HtmlTextAreaElement>() {
        t.set_value(value);
        return true;
    }
    if let Some(i) = e.dyn_ref::<HtmlInputElement>() {
        i.set_value(value);
        return true;
    }
    if let Some(s) = e.dyn_ref::<HtmlSelectElement>() {
        let was = s.value();
        s.set_value(value);
        if s.value() != value {
            s.set_value(&was);
            return false;
        }
        return true;
    }
    false
}

/// Saves the workspace 400 ms after an input or a change in its sections.
pub(super) fn wire_workspace() {
    for id in ids::WORKSPACE_SECTIONS {
        for event in ["input", "change"] {
            dom::listen_id(id, event, |_| on_app(|app| app.schedule_workspace_save()));
        }
    }
}

impl Page {
    /// Puts the kept fields back (at start, after the calibrate section's controls are built):
    /// the texts as they were typed, the lane's free parameters rebuilt and ticked as they
    /// were. Nothing is fitted or run; the status lines say what came back. Returns the note
    /// for the page's message (empty when all came back, or nothing was kept).
    pub(super) fn restore_workspace(&mut self) -> String {
        // A storage that cannot be read at all is said by the design's restore.
        let Ok(Some(text)) = read_key(WORKSPACE_KEY) else {
            return String::new();
        };
        let ws = match Workspace::from_json(&text) {
            Ok(ws) => ws,
            Err(e) => {
                return format!(
                    "The readings and the calibrate section's inputs of the last visit could not be read ({e}); they start empty."
                )
            }
        };
        let mut lost = Vec::new();
        for (id, name) in ids::WORKSPACE_FIELDS {
            if let Some(v) = ws.field(id) {
                if !set_field(id, v) {
                    lost.push(format!("{name} ({v:?})"));
                }
            }
            if id == ids::CAL_LANE {
                self.build_calibrate_free();
            }
        }
        self.tick_free(&ws.ticked);
        if ws
            .field(ids::CAL_TEXT)
            .is_some_and(|t| !t.trim().is_empty())
        {
            set_text(
                ids::CAL_STATUS,
                "The record and settings of the last visit are back; press Run.",
            );
        }
        if ws.field("gauge-text").is_some_and(|t| !t.trim().is_empty()) {
            set_text(
                "gauge-report",
                "The readings of the last visit are back; press \u{201c}Fit the readings\u{201d}.",
            );
        }
        if lost.is_empty() {
            String::new()
        } else {
            format!(
                "Inputs kept from the last visit that this page no longer offers were left out: {}.",
                lost.join(", ")
            )
        }
    }

    pub(super) fn schedule_workspace_save(&mut self) {
        debounce(&mut self.workspace_timer, &WORKSPACE_CB);
    }

    /// Writes the kept fields to localStorage; a failure (storage off or full) is said once.
    pub(super) fn save_workspace(&mut self) {
        let mut ws = Workspace::default();
        for (id, _) in ids::WORKSPACE_FIELDS {
            if let Some(v) = field_value(id) {
                ws.fields.insert(id.to_string(), v);
            }
        }
        ws.ticked = self.ticked_keys();
        say_once(
            &mut self.workspace_failed,
            write_key(WORKSPACE_KEY, &ws.to_json()),
            "The readings and the calibrate section's inputs are kept in this browser again.",
            |e| {
                format!(
                    "This browser refused to keep the readings and the calibrate section's inputs ({e}): \
                     they are lost on a reload. Save the record as a file to keep it."
                )
            },
        );
    }
}
