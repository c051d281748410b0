#![no_main]
//! Target `series`: the property is `gpsnoise::fuzzing::series` (src/fuzzing.rs), replayed on the corpus by tests/fuzz_replay.rs.
libfuzzer_sys::fuzz_target!(|data: &[u8]| gpsnoise::fuzzing::series(data));
