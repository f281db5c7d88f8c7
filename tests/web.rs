//! Browser tests: the crate compiled to wasm32 and run in headless Chromium.
//!
//! `CHROMEDRIVER=/usr/bin/chromedriver cargo test --target wasm32-unknown-unknown --test web`
//! (scripts/test.sh does this; .cargo/config.toml names wasm-bindgen-test-runner as the runner
//! and webdriver.json holds Chromium's arguments). Natively this file compiles to nothing.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn unit_conversions_work_in_the_browser() {
    assert_eq!(hump::kmh_to_ms(36.0), 10.0);
    assert_eq!(hump::ms_to_kmh(10.0), 36.0);
}

#[wasm_bindgen_test]
fn standard_gravity_is_exact() {
    assert_eq!(hump::G, 9.80665);
}
