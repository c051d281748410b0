#![no_main]
//! Target `truth`: the property is `gpsnoise::fuzzing::truth` (src/fuzzing.rs), replayed on the corpus by tests/fuzz_replay.rs.
libfuzzer_sys::fuzz_target!(|data: &[u8]| gpsnoise::fuzzing::truth(data));
