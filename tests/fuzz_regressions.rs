//! Every input the fuzzer ever crashed on (fuzz/regressions/TARGET/) and the committed seed
//! corpus (fuzz/corpus/TARGET/), replayed through the same entry function as the fuzz target
//! (`hump::fuzzing`), without libFuzzer: CI checks that each crash stays fixed on every
//! `cargo test`. The long runs and the smoke run are `scripts/fuzz.sh`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use hump::fuzzing::TARGETS;

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz")
}

fn entry(target: &str) -> hump::fuzzing::Entry {
    TARGETS
        .iter()
        .find(|(name, _)| *name == target)
        .map(|(_, f)| *f)
        .unwrap_or_else(|| panic!("no fuzz entry {target} in hump::fuzzing::TARGETS"))
}

/// The files of `dir` (none when it does not exist), sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    out.retain(|p| p.is_file() && p.file_name().is_some_and(|n| n != "README.md"));
    out.sort();
    out
}

/// Runs `target`'s entry on every file of its regressions and corpus directories; returns how
/// many it ran and fails naming every file that panicked.
fn replay(target: &str) -> usize {
    let f = entry(target);
    let mut failures = Vec::new();
    let mut n = 0;
    for kind in ["regressions", "corpus"] {
        for path in files(&fuzz_dir().join(kind).join(target)) {
            let data = std::fs::read(&path).expect("a readable file");
            n += 1;
            if catch_unwind(AssertUnwindSafe(|| f(&data))).is_err() {
                failures.push(path.display().to_string());
            }
        }
    }
    assert!(failures.is_empty(), "{target} panics on: {failures:#?}");
    n
}

macro_rules! replay_tests {
    ($($name:ident),+ $(,)?) => {
        $(
            #[test]
            fn $name() {
                let n = replay(stringify!($name));
                // The seed corpus is committed with every target.
                assert!(n > 0, "no inputs for {}", stringify!($name));
            }
        )+

        /// The tests above, the entries of `hump::fuzzing` and the fuzz targets name the same
        /// set: a new target cannot go unreplayed.
        #[test]
        fn every_target_is_replayed_and_has_a_fuzz_binary() {
            let here: Vec<&str> = vec![$(stringify!($name)),+];
            let entries: Vec<&str> = TARGETS.iter().map(|(n, _)| *n).collect();
            assert_eq!(here, entries);
            for name in &entries {
                let bin = fuzz_dir().join("fuzz_targets").join(format!("{name}.rs"));
                let text = std::fs::read_to_string(&bin)
                    .unwrap_or_else(|e| panic!("{}: {e}", bin.display()));
                assert!(
                    text.contains(&format!("hump::fuzzing::{name}(data)")),
                    "{} does not call hump::fuzzing::{name}",
                    bin.display()
                );
            }
        }
    };
}

replay_tests!(
    gauge_text,
    profile_json,
    vehicle_json,
    design_link,
    saved_run,
    optimizer_settings,
    parse_then_evaluate,
    measured_record,
);
