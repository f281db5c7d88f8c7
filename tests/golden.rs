//! The native build computes the golden sweep that the browser test (tests/web_core.rs)
//! compares against. Regenerate after a deliberate change of the physics with
//! `HUMP_BLESS=1 cargo test --test golden`.

#[path = "shared/golden.rs"]
mod golden;

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/sweep_golden.json");

#[test]
fn native_sweep_matches_the_golden_file() {
    let now = golden::compute();
    if std::env::var_os("HUMP_BLESS").is_some() {
        std::fs::write(FILE, serde_json::to_string_pretty(&now).unwrap()).unwrap();
    }
    let stored: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(FILE).unwrap()).unwrap();
    let d = golden::max_rel_diff(&now, &stored).unwrap();
    assert!(
        d < 1e-9,
        "native sweep differs from {FILE} by {d:e} (relative)"
    );
}
