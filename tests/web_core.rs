//! The core compiled to wasm, in headless Chromium: the golden sweep equals the native result
//! stored in tests/data/sweep_golden.json (written and checked by tests/golden.rs).
#![cfg(target_arch = "wasm32")]

#[path = "shared/golden.rs"]
mod golden;

use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn wasm_sweep_equals_native() {
    let stored: serde_json::Value =
        serde_json::from_str(include_str!("data/sweep_golden.json")).unwrap();
    let now = golden::compute();
    let d = golden::max_rel_diff(&now, &stored).unwrap();
    assert!(
        d < 1e-9,
        "wasm sweep differs from the native one by {d:e} (relative)"
    );
}
