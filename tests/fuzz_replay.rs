//! Replays the fuzz corpora (fuzz/corpus/<target>/, docs/fuzzing.md) through the same properties
//! the fuzz targets assert (gpsnoise::fuzzing), as an ordinary test: CI does not fuzz, but every
//! input the fuzzer kept still passes. A crash, when one is found, becomes a named test of its
//! own (tests/fuzz_regressions.rs, its input in tests/data/fuzz/: docs/fuzzing.md).

use std::path::Path;

fn replay(target: &str, property: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())).map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(!files.is_empty(), "{}: an empty corpus", dir.display());
    for f in files {
        let data = std::fs::read(&f).unwrap();
        if std::panic::catch_unwind(|| property(&data)).is_err() {
            panic!("{target}: the property fails on {}", f.display());
        }
    }
}

#[test]
fn read_corpus() {
    replay("read", gpsnoise::fuzzing::read);
}

#[test]
fn series_corpus() {
    replay("series", gpsnoise::fuzzing::series);
}

#[test]
fn kalman_corpus() {
    replay("kalman", gpsnoise::fuzzing::kalman);
}

#[test]
fn options_corpus() {
    replay("options", gpsnoise::fuzzing::options);
}

#[test]
fn truth_corpus() {
    replay("truth", gpsnoise::fuzzing::truth);
}
