#![no_main]
//! Target `options`: the property is `gpsnoise::fuzzing::options` (src/fuzzing.rs), replayed on the corpus by tests/fuzz_replay.rs.
libfuzzer_sys::fuzz_target!(|data: &[u8]| gpsnoise::fuzzing::options(data));
