//! End-to-end test of the release bundle: `dist/` (built by `trunk build --release --offline`)
//! served on 127.0.0.1 and driven in headless Chromium through chromedriver.
//!
//! Off unless `HUMP_E2E_DIST` names the bundle, so that a plain `cargo test` stays quick and
//! needs no browser; `scripts/test.sh` sets it after building the bundle:
//!
//! ```text
//! HUMP_E2E_DIST=dist cargo test --test e2e -- --nocapture
//! ```
//!
//! The page is driven only through the hooks it promises (element ids, `data-ready`); the
//! checks are in [`page`], the server/driver/session plumbing in [`support`].

// Native only: it drives a browser from outside (a `cargo test --target wasm32-unknown-unknown`
// finds nothing here, and the WebDriver client is a native-only dev-dependency).
#![cfg(not(target_arch = "wasm32"))]

mod page;
mod support;

use std::io::Write;

/// Writes straight to stderr, past the test harness's output capture, so that a skip or a
/// check's progress shows in `cargo test` output.
fn say(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

#[test]
fn release_bundle_in_chromium() {
    let dist = match support::dist_dir() {
        Ok(Some(dist)) => dist,
        Ok(None) => {
            say(&format!(
                "e2e: SKIPPED: set {}=dist (after `trunk build --release --offline`) to run the \
                 end-to-end test; scripts/test.sh does",
                support::DIST_ENV
            ));
            return;
        }
        Err(error) => panic!("e2e: {error}"),
    };
    say(&format!("e2e: bundle {}", dist.display()));
    let failures = support::runtime().block_on(page::run(&dist));
    assert!(
        failures.is_empty(),
        "{} end-to-end check(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
