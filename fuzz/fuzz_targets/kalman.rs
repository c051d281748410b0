#![no_main]
//! Target `kalman`: the property is `gpsnoise::fuzzing::kalman` (src/fuzzing.rs), replayed on the corpus by tests/fuzz_replay.rs.
libfuzzer_sys::fuzz_target!(|data: &[u8]| gpsnoise::fuzzing::kalman(data));
