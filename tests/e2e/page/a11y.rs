//! The accessibility audit: axe-core 4 (installed by scripts/setup.sh from the npm registry)
//! run on the page with every panel open. Any violation of serious or critical impact fails
//! the check, named with the elements it was found on; lesser ones are printed.

use std::path::PathBuf;

use serde_json::Value;

use super::Run;
use crate::say;
use crate::support::Step;

/// axe-core's version; scripts/tools.sh's `AXE_VERSION` must match.
const AXE_VERSION: &str = "4.10.3";

/// Where scripts/setup.sh puts axe.min.js: `HUMP_AXE_JS`, else scripts/tools.sh's default
/// under `HUMP_TOOLS_DIR` (or `$XDG_CACHE_HOME/hump-tools`, `$HOME/.cache/hump-tools`).
fn axe_js() -> PathBuf {
    if let Some(p) = std::env::var_os("HUMP_AXE_JS") {
        return PathBuf::from(p);
    }
    let tools = std::env::var_os("HUMP_TOOLS_DIR")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("XDG_CACHE_HOME").map(|c| PathBuf::from(c).join("hump-tools")))
        .or_else(|| {
            std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache").join("hump-tools"))
        })
        .unwrap_or_else(|| PathBuf::from(".cache/hump-tools"));
    tools
        .join(format!("axe-core-{AXE_VERSION}"))
        .join("node_modules/axe-core/axe.min.js")
}

impl Run<'_> {
    /// Opens every `<details>` panel, runs axe-core on the document, and fails on a serious
    /// or critical violation.
    pub(super) async fn accessibility(&self) -> Step {
        let path = axe_js();
        let source = std::fs::read_to_string(&path).map_err(|e| {
            format!(
                "axe-core {AXE_VERSION} not found at {} ({e}): run scripts/setup.sh, or set \
                 HUMP_AXE_JS to axe.min.js",
                path.display()
            )
        })?;
        // Every panel open, so that its content is audited (axe skips what is hidden).
        self.browser
            .js(
                "open every panel",
                "document.querySelectorAll('details').forEach(d => d.open = true); return true;",
                vec![],
            )
            .await?;
        self.browser.two_frames().await?;
        // A WebDriver script is not the page's own script: the page's CSP does not apply.
        self.browser
            .js(
                "load axe-core",
                &format!("{source}\n;return typeof window.axe;"),
                vec![],
            )
            .await?;
        // The audit must be able to fail here: a canary of grey on grey text and an empty
        // table header, audited on its own, must be found.
        let canary = self
            .browser
            .js_async(
                "axe-core finds a planted violation",
                r#"
                const done = arguments[arguments.length - 1];
                const d = document.createElement('div');
                d.id = 'axe-canary';
                // Styled through the CSSOM: the page's policy refuses style attributes.
                d.innerHTML = '<p>low contrast</p>'
                    + '<table><thead><tr><th></th><th>b</th></tr></thead>'
                    + '<tbody><tr><td>1</td><td>2</td></tr></tbody></table>';
                d.firstChild.style.color = '#777';
                d.firstChild.style.background = '#888';
                document.body.appendChild(d);
                window.axe.run('#axe-canary', { resultTypes: ['violations'] })
                    .then(r => { d.remove(); done(r.violations.map(v => v.id)); })
                    .catch(e => { d.remove(); done(['axe-error: ' + e]); });
                "#,
                vec![],
            )
            .await?;
        let ids: Vec<&str> = canary
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        if !ids.contains(&"color-contrast") || !ids.contains(&"empty-table-header") {
            return Err(format!(
                "axe-core did not find the planted low-contrast text and empty table header                  (found: {ids:?}): the audit cannot be trusted here"
            ));
        }
        let found = self
            .browser
            .js_async(
                "run axe-core",
                r#"
                const done = arguments[arguments.length - 1];
                window.axe.run(document, { resultTypes: ['violations'] }).then(r => done(
                    r.violations.map(v => ({
                        id: v.id,
                        impact: v.impact,
                        help: v.help,
                        nodes: v.nodes.length,
                        at: v.nodes.slice(0, 4).map(n =>
                            n.target.join(' ') + (n.failureSummary
                                ? ' (' + n.failureSummary.replace(/\s+/g, ' ').slice(0, 160) + ')'
                                : '')),
                    }))
                )).catch(e => done([{ id: 'axe-error', impact: 'critical', help: String(e),
                                      nodes: 0, at: [] }]));
                "#,
                vec![],
            )
            .await?;
        let list = found.as_array().cloned().unwrap_or_default();
        let mut serious = Vec::new();
        for v in &list {
            let impact = v["impact"].as_str().unwrap_or("unknown");
            let line = format!(
                "{} ({impact}, {} element(s)): {}; at {}",
                v["id"].as_str().unwrap_or("?"),
                v["nodes"],
                v["help"].as_str().unwrap_or(""),
                v["at"]
                    .as_array()
                    .map(|a| a
                        .iter()
                        .filter_map(Value::as_str)
                        .collect::<Vec<_>>()
                        .join(" | "))
                    .unwrap_or_default()
            );
            say(&format!("e2e:       axe: {line}"));
            if matches!(impact, "serious" | "critical") {
                serious.push(line);
            }
        }
        say(&format!(
            "e2e:       axe-core {AXE_VERSION}: {} violation(s), {} serious or critical",
            list.len(),
            serious.len()
        ));
        // Back to the page's own state of the panels.
        self.browser.reload().await?;
        if serious.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "axe-core finds {} serious or critical violation(s):\n  {}",
                serious.len(),
                serious.join("\n  ")
            ))
        }
    }
}
