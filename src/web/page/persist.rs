//! Persisting: the design from the link or localStorage at start, and saving it after changes.

use super::*;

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
    let Some(w) = dom::window() else {
        return Ok(None);
    };
    let storage = w
        .local_storage()
        .map_err(|e| js_error(&e))?
        .ok_or("no localStorage")?;
    storage.get_item(STORAGE_KEY).map_err(|e| js_error(&e))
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
        let Some(w) = dom::window() else { return };
        if let Some(t) = self.persist_timer.take() {
            w.clear_timeout_with_handle(t);
        }
        PERSIST_CB.with(|c| {
            if let Some(cb) = c.borrow().as_ref() {
                self.persist_timer = w
                    .set_timeout_with_callback_and_timeout_and_arguments_0(
                        cb.as_ref().unchecked_ref(),
                        400,
                    )
                    .ok();
            }
        });
    }

    pub(super) fn persist(&mut self) {
        let Some(w) = dom::window() else { return };
        let hash = self.design.to_hash();
        if let Ok(h) = w.history() {
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&hash));
        }
        let saved = w
            .local_storage()
            .map_err(|e| js_error(&e))
            .and_then(|s| s.ok_or_else(|| "no localStorage".to_string()))
            .and_then(|s| {
                let json = serde_json::to_string(&self.design).map_err(|e| e.to_string())?;
                s.set_item(STORAGE_KEY, &json).map_err(|e| js_error(&e))
            });
        // Said once per failure, not at every save: the link still holds the design.
        match (saved, self.storage_failed) {
            (Ok(()), true) => {
                self.storage_failed = false;
                message("The design is saved in this browser again.");
            }
            (Err(e), false) => {
                self.storage_failed = true;
                message(&format!(
                    "This browser refused to save the design ({e}). It is kept in the link: \
                     copy the link (or export the JSON) to keep it."
                ));
            }
            _ => {}
        }
    }
}
