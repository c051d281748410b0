#![no_main]
//! Target `read`: the property is `gpsnoise::fuzzing::read` (src/fuzzing.rs), replayed on the corpus by tests/fuzz_replay.rs.
libfuzzer_sys::fuzz_target!(|data: &[u8]| gpsnoise::fuzzing::read(data));
