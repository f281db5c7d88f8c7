//! An event that arrives while the page is at work is not dropped: it runs when that work
//! ends. The page dispatches no such event itself today, so the check makes one: the canvas
//! context lookup (which every drawing does) is wrapped so that, once armed, it dispatches an
//! `input` event on `a1` from inside the page's drawing of a `length` input.

use serde_json::json;

use super::Run;
use crate::support::{Step, MAX_WAIT};

impl Run<'_> {
    pub(super) async fn reentrant_input_is_kept(&self) -> Step {
        let b = self.browser;
        b.reload().await?;
        let before = b
            .js(
                "arm the re-entrant a1 input",
                r#"
                const a1 = document.getElementById('a1');
                const target = (Number(a1.value) + 1.5).toFixed(2);
                const orig = HTMLCanvasElement.prototype.getContext;
                window.__reentered = 0;
                HTMLCanvasElement.prototype.getContext = function (...args) {
                    if (window.__reentry_armed) {
                        window.__reentry_armed = false;
                        a1.value = target;
                        a1.dispatchEvent(new Event('input', { bubbles: true }));
                        window.__reentered += 1;
                    }
                    return orig.apply(this, args);
                };
                window.__reentry_armed = true;
                const len = document.getElementById('length');
                len.value = (Number(len.value) + 0.1).toFixed(2);
                len.dispatchEvent(new Event('input', { bubbles: true }));
                return { target, reentered: window.__reentered,
                         num: document.getElementById('a1-num').value };
                "#,
                vec![],
            )
            .await?;
        let target = before["target"].as_str().unwrap_or_default().to_string();
        if before["reentered"] != json!(1) {
            return Err(format!(
                "the a1 input was not dispatched from inside the page's drawing: {before}"
            ));
        }
        // The queued a1 input ran when the length's work ended: a1's number box follows it.
        b.wait_until(
            "a1's number box to show the re-entrant input",
            "return document.getElementById('a1-num').value === arguments[0];",
            vec![json!(target)],
            MAX_WAIT,
        )
        .await
        .map_err(|e| format!("{e} (before: {before})"))?;
        let msg = b
            .js(
                "read #message",
                "return document.getElementById('message').textContent;",
                vec![],
            )
            .await?;
        if msg.as_str().is_some_and(|m| !m.is_empty()) {
            return Err(format!("#message says {msg} after the re-entrant input"));
        }
        b.reload().await
    }
}
