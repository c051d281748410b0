//! `gpsnoise summary FILE… --jsonl` (src/bin/gpsnoise/batch.rs): one line per file in input
//! order, an unreadable file reported in its place without stopping the rest, each summary equal
//! to what `gpsnoise summary FILE --json` prints for that file alone.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_gpsnoise");

fn files(test: &str) -> (tempdir::Dir, Vec<PathBuf>) {
    let dir = tempdir::Dir::new(test);
    let mut v: Vec<PathBuf> = ["gpsd_skytraq-dgps.log", "gpsd_garmin48.log", "sim_10hz_rmc_1hz_gga.nmea", "google_MTV_ublox-F9K_20200206.nmea"]
        .iter()
        .map(|f| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/logs").join(f))
        .collect();
    // Simulated logs of several lengths, so that the workers finish out of order.
    for (i, hours) in [0.5, 0.01, 0.2].iter().enumerate() {
        let o = gpsnoise::sim::SimOptions { hours: *hours, seed: i as u64 + 3, ..Default::default() };
        let p = dir.0.join(format!("sim{i}.nmea"));
        std::fs::write(&p, gpsnoise::sim::simulate(&o).0).unwrap();
        v.insert(2 * i, p);
    }
    (dir, v)
}

mod tempdir {
    pub struct Dir(pub std::path::PathBuf);
    impl Dir {
        pub fn new(name: &str) -> Dir {
            let p = std::env::temp_dir().join(format!("gpsnoise-test-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&p).unwrap();
            Dir(p)
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn lines(out: &[u8]) -> Vec<Value> {
    std::str::from_utf8(out).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

#[test]
fn lines_in_input_order_equal_one_at_a_time_summaries() {
    let (_dir, files) = files("order");
    let out = Command::new(BIN).arg("summary").args(&files).arg("--jsonl").output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let got = lines(&out.stdout);
    assert_eq!(got.len(), files.len());
    for (line, file) in got.iter().zip(&files) {
        assert_eq!(line["file"], file.to_string_lossy().as_ref());
        let alone = Command::new(BIN).arg("summary").arg(file).arg("--json").output().unwrap();
        let want: Value = serde_json::from_slice(&alone.stdout).unwrap();
        assert_eq!(line["summary"], want, "{}", file.display());
        assert!(line.get("error").is_none());
    }
}

#[test]
fn an_unreadable_file_in_the_middle_is_reported_in_its_place() {
    let (dir, mut files) = files("unreadable");
    let missing = dir.0.join("no such log.nmea");
    files.insert(3, missing.clone());
    let out = Command::new(BIN).arg("summary").args(&files).arg("--jsonl").output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let got = lines(&out.stdout);
    assert_eq!(got.iter().map(|l| l["file"].as_str().unwrap().to_owned()).collect::<Vec<_>>(), files.iter().map(|f| f.to_string_lossy().into_owned()).collect::<Vec<_>>());
    for (i, line) in got.iter().enumerate() {
        assert_eq!(line.get("error").is_some(), i == 3, "{line}");
        assert_eq!(line.get("summary").is_some(), i != 3);
    }
    assert!(got[3]["error"].as_str().unwrap().contains("no such log.nmea"));
}

#[test]
fn several_files_without_jsonl_are_refused() {
    let (_dir, files) = files("refused");
    let out = Command::new(BIN).arg("summary").args(&files[..2]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--jsonl"));
}
