//! Fuzz target `measured_record`: see `hump::fuzzing::measured_record`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hump::fuzzing::measured_record(data));
