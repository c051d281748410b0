//! Golden tests: the summary of real receiver logs against an independent implementation
//! (tests/reference/summary_ref.py: pynmea2 + pyproj + numpy) of docs/reading-nmea.md.

mod common;

#[test]
fn real_logs_match_the_independent_reference() {
    let diffs = common::check_all();
    assert!(diffs.is_empty(), "{} differences:\n{}", diffs.len(), diffs.join("\n"));
}

#[test]
fn chunked_reading_gives_the_same_summary() {
    // The page feeds 1 MiB chunks; any split must give the same result.
    let (name, bytes, _) = common::GOLDEN.iter().find(|g| g.0.contains("zed-f9p")).unwrap();
    let whole = gpsnoise::summarize_bytes(bytes, &Default::default()).0;
    for chunk in [1usize, 7, 4096, 65_537] {
        let mut r = gpsnoise::epochs::Reader::new(Default::default());
        for c in bytes.chunks(chunk) {
            r.feed(c);
        }
        let log = r.finish();
        let (s, _) = gpsnoise::series::summarize(&log, None);
        assert_eq!(s, whole, "{name} in chunks of {chunk}");
    }
}
