//! The page under its Content-Security-Policy (index.html): no inline script at all, a policy
//! whose script-src allows no inline script, and nothing refused by it over the whole run
//! (www/boot-check.js keeps every `securitypolicyviolation` of the tab's session in
//! sessionStorage, across the run's reloads; the optimizer's worker runs under it too).

use super::Run;
use crate::support::Step;

impl Run<'_> {
    pub(super) async fn content_security_policy(&self) -> Step {
        let found = self
            .browser
            .js(
                "read the policy and the scripts",
                r#"
                const meta = document.querySelector('meta[http-equiv="Content-Security-Policy"]');
                const inline = [...document.querySelectorAll('script:not([src])')]
                    .map(s => s.textContent.trim().slice(0, 60));
                let refused;
                try { refused = JSON.parse(sessionStorage.getItem('hump-csp-violations') || '[]'); }
                catch (e) { refused = ['cannot read sessionStorage: ' + e]; }
                return { policy: meta ? meta.content : null, inline, refused,
                         ready: document.body.dataset.ready };
                "#,
                vec![],
            )
            .await?;
        let policy = found["policy"]
            .as_str()
            .ok_or("index.html has no CSP meta tag")?;
        let script_src = policy
            .split(';')
            .map(str::trim)
            .find(|d| d.starts_with("script-src"))
            .ok_or_else(|| format!("the policy has no script-src: {policy}"))?;
        if script_src.contains("'unsafe-inline'") || script_src.contains("'unsafe-eval'") {
            return Err(format!(
                "script-src allows inline script or eval: {script_src}"
            ));
        }
        if found["inline"].as_array().is_some_and(|a| !a.is_empty()) {
            return Err(format!("inline scripts in the page: {}", found["inline"]));
        }
        if found["refused"].as_array().is_some_and(|a| !a.is_empty()) {
            return Err(format!("the policy refused: {}", found["refused"]));
        }
        if found["ready"] != "true" {
            return Err(format!("the page is not ready under the policy: {found}"));
        }
        Ok(())
    }
}
