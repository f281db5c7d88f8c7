//! The page under hostile conditions (issue 14 section 3): a browser storage that refuses to
//! save, a link of a megabyte, a pasted file of 10 MB. Each time the page must keep working,
//! say what happened in `#message`, and lose no design.

use std::time::Instant;

use serde_json::json;

use super::Run;
use crate::say;
use crate::support::{Step, MAX_WAIT};

impl Run<'_> {
    /// localStorage that throws on every save (a full quota): the page says so once, keeps
    /// the design in the link (a reload shows it), and says when saving works again.
    pub(super) async fn storage_refuses(&self) -> Step {
        let b = self.browser;
        b.reload().await?;
        self.settle().await?;
        b.js(
            "make localStorage full",
            r#"
            window.__setItem = Storage.prototype.setItem;
            Storage.prototype.setItem = function () {
                throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
            };
            return true;
            "#,
            vec![],
        )
        .await?;
        let a1 = self.set_value("a1", "4.25", &["input", "change"]).await?;
        let msg = b
            .wait_until(
                "#message to say the design was not saved",
                "const m = document.getElementById('message').textContent;\
                 return m.includes('refused to save') ? m : false;",
                vec![],
                MAX_WAIT,
            )
            .await?;
        say(&format!("e2e:       storage full: {msg}"));
        if !msg
            .as_str()
            .unwrap_or_default()
            .contains("QuotaExceededError")
        {
            return Err(format!(
                "the message does not name the browser's error: {msg}"
            ));
        }
        // The link holds the design: a reload (storage still full) shows a1 = 4.25.
        b.reload().await?;
        self.settle().await?;
        let after = self.text_value("a1").await?;
        if after != "4.25" {
            return Err(format!(
                "after a reload with the storage full, a1 is {after} (set {a1})"
            ));
        }
        // Full again, then back: the next save says so.
        b.js(
            "make localStorage full again",
            "window.__setItem = Storage.prototype.setItem;\
             Storage.prototype.setItem = function () {\
               throw new DOMException('The quota has been exceeded.', 'QuotaExceededError'); };\
             return true;",
            vec![],
        )
        .await?;
        self.set_value("a1", "4.5", &["input", "change"]).await?;
        b.wait_until(
            "#message to say the design was not saved, again",
            "return document.getElementById('message').textContent.includes('refused to save');",
            vec![],
            MAX_WAIT,
        )
        .await?;
        b.js(
            "give localStorage back",
            "Storage.prototype.setItem = window.__setItem; return true;",
            vec![],
        )
        .await?;
        self.set_value("a1", "4.75", &["input", "change"]).await?;
        b.wait_until(
            "#message to say the design is saved again",
            "return document.getElementById('message').textContent.includes('saved in this browser again');",
            vec![],
            MAX_WAIT,
        )
        .await?;
        Ok(())
    }

    /// A link of a megabyte: garbage is refused with a message naming the link (the saved
    /// design shows instead); a valid design padded to a megabyte loads.
    pub(super) async fn megabyte_links(&self) -> Step {
        let b = self.browser;
        b.reload().await?;
        self.settle().await?;
        let saved = self.text_value("a1").await?;
        let own = b
            .js("read the page's link", "return location.hash;", vec![])
            .await?;
        if !own.as_str().is_some_and(|h| h.starts_with("#d=")) {
            return Err(format!("the page has no link of its design: {own}"));
        }
        let t0 = Instant::now();
        let garbage = format!("#d={}", "Zm9v".repeat(1 << 18)); // 1 MiB of base64 ("foo"…)
        b.open_with_hash(&garbage).await?;
        let msg = self.text("message").await?;
        let garbage_s = t0.elapsed().as_secs_f64();
        if !msg.contains("link") || !msg.contains("could not be read") {
            return Err(format!("a 1 MiB garbage link: #message says {msg:?}"));
        }
        if self.text_value("a1").await? != saved {
            return Err("a garbage link changed the design shown instead of the saved one".into());
        }
        // A valid design, padded with JSON whitespace to 1 MiB once encoded.
        let hash = b
            .js(
                "make a 1 MiB link of a design",
                r#"
                // The page's own link of its design, with a1 = 5.55 cm, padded.
                const code = arguments[0].slice(3).replace(/-/g, '+').replace(/_/g, '/');
                const d = JSON.parse(atob(code));
                d.profile = { kind: 'fourier', coefficients_m: [0.0555, 0.002], length_m: 4.2 };
                const json = JSON.stringify(d);
                const padded = json.slice(0, -1) + ' '.repeat(786432) + '}';
                const b64 = btoa(padded).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
                return '#d=' + b64;
                "#,
                vec![own],
            )
            .await?;
        let hash = hash.as_str().unwrap_or_default().to_string();
        let t1 = Instant::now();
        b.open_with_hash(&hash).await?;
        self.settle().await?;
        let valid_s = t1.elapsed().as_secs_f64();
        let a1 = self.text_value("a1").await?;
        let msg2 = self.text("message").await?;
        say(&format!(
            "e2e:       1 MiB links: garbage refused in {garbage_s:.1} s ({msg}); a valid one \
             ({} chars) loaded in {valid_s:.1} s, a1 = {a1}",
            hash.len()
        ));
        if a1 != "5.55" {
            return Err(format!(
                "a valid 1 MiB link: a1 is {a1}, the link says 5.55 (#message: {msg2:?})"
            ));
        }
        // Back to an ordinary address for the checks after this one.
        b.open_with_hash("").await?;
        Ok(())
    }

    /// A pasted file of 10 MB in the gauge readings: refused before the browser inserts it
    /// (laying out ten million characters in the box takes the browser over 30 s here), with
    /// a message naming the limit, the box and the design unchanged; 10 MB that got in by a
    /// script is taken out at once.
    pub(super) async fn ten_megabyte_paste(&self) -> Step {
        let b = self.browser;
        self.settle().await?;
        let before = (
            self.text_value("a1").await?,
            self.text("liftoff-car").await?,
        );
        let pasted = b
            .js(
                "paste 10 MB of readings",
                r#"
                const t = document.getElementById('gauge-text');
                t.value = '12.5\n13.0\n12.1';
                const dt = new DataTransfer();
                dt.setData('text/plain', '12.5\n'.repeat(2 * 1024 * 1024));
                const ev = new InputEvent('beforeinput', { inputType: 'insertFromPaste',
                    dataTransfer: dt, cancelable: true, bubbles: true });
                const t0 = performance.now();
                t.dispatchEvent(ev);
                return { refused: ev.defaultPrevented, kept: t.value,
                         ms: performance.now() - t0,
                         message: document.getElementById('message').textContent };
                "#,
                vec![],
            )
            .await?;
        say(&format!("e2e:       10 MB paste: {pasted}"));
        if pasted["refused"] != json!(true) || pasted["kept"] != json!("12.5\n13.0\n12.1") {
            return Err(format!(
                "the 10 MB paste was not refused, or the box changed: {pasted}"
            ));
        }
        let msg = pasted["message"].as_str().unwrap_or_default();
        if !msg.contains("nothing was pasted") || !msg.contains("20000") {
            return Err(format!("the message does not say what happened: {msg:?}"));
        }
        // In by a script: taken out before the browser lays it out.
        let scripted = b
            .js(
                "put 10 MB in the box by a script",
                r#"
                const t = document.getElementById('gauge-text');
                t.value = '12.5\n'.repeat(2 * 1024 * 1024);
                t.dispatchEvent(new Event('input', { bubbles: true }));
                const t0 = performance.now();
                document.body.offsetHeight; // lay out: a box still holding 10 MB takes > 30 s
                return { left: t.value.length, layout_ms: performance.now() - t0,
                         message: document.getElementById('message').textContent };
                "#,
                vec![],
            )
            .await?;
        say(&format!("e2e:       10 MB by a script: {scripted}"));
        if scripted["left"] != json!(0) {
            return Err(format!("the box still holds the 10 MB: {scripted}"));
        }
        let after = (
            self.text_value("a1").await?,
            self.text("liftoff-car").await?,
        );
        if after != before {
            return Err(format!(
                "the paste changed the design: {before:?} -> {after:?}"
            ));
        }
        Ok(())
    }

    /// The value of an input.
    async fn text_value(&self, id: &str) -> Step<String> {
        let v = self
            .browser
            .js(
                "read an input",
                "return document.getElementById(arguments[0]).value;",
                vec![json!(id)],
            )
            .await?;
        Ok(v.as_str().unwrap_or_default().to_string())
    }
}
