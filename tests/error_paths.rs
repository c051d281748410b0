//! Bad inputs of every `gpsnoise` command (issue 14): a missing file, a directory, bytes that are
//! not a log (/bin/ls), an empty input, a number out of range, a non-number, an unknown option
//! and a missing value each give one line `gpsnoise: …` on stderr and exit status 2, never a
//! panic. The binary is the one cargo built for this test.

use std::io::Write;
use std::process::{Command, Stdio};

const LOG: &str = "tests/data/logs/gpsd_ublox-lea-5h.log";
const SERIES: &str = "tests/data/series/white.csv";

/// Runs `gpsnoise ARGS` with `stdin` and asserts the failure: exit 2, one line on stderr that
/// begins "gpsnoise: " and contains `says`.
#[track_caller]
fn fails(args: &[&str], stdin: &[u8], says: &str) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gpsnoise"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    // The command may stop reading early (a bad option): a broken pipe here is not the test's.
    let _ = input.write_all(stdin);
    drop(input);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    let ctx = format!("gpsnoise {}: status {:?}, stderr {err:?}", args.join(" "), out.status.code());
    assert_eq!(out.status.code(), Some(2), "{ctx}");
    assert!(!err.contains("panicked"), "{ctx}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("gpsnoise: warning")).collect();
    assert_eq!(lines.len(), 1, "not one line: {ctx}");
    assert!(lines[0].starts_with("gpsnoise: "), "{ctx}");
    assert!(lines[0].contains(says), "{ctx}: does not say {says:?}");
}

/// An empty file in a fresh directory (for "empty input" and "a directory").
fn scratch() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("gpsnoise-error-paths-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("zero.nmea"), b"").unwrap();
    d
}

/// The bad files every command that reads one refuses, `args` before and after the file.
#[track_caller]
fn bad_files(before: &[&str], after: &[&str]) {
    let d = scratch();
    let (dir, empty) = (d.to_str().unwrap().to_owned(), d.join("zero.nmea").to_str().unwrap().to_owned());
    fn with<'a>(before: &[&'a str], f: &'a str, after: &[&'a str]) -> Vec<&'a str> {
        [before, &[f], after].concat()
    }
    fails(&with(before, "/nonexistent/log.nmea", after), b"", "No such file");
    fails(&with(before, &dir, after), b"", "Is a directory");
    fails(&with(before, "/bin/ls", after), b"", "");
    fails(&with(before, &empty, after), b"", "empty");
    fails(&with(before, "-", after), b"", "empty");
}

#[test]
fn no_command_or_an_unknown_one() {
    fails(&["frobnicate"], b"", "unknown command");
}

#[test]
fn summary() {
    bad_files(&["summary"], &[]);
    fails(&["summary"], b"", "FILE missing");
    fails(&["summary", LOG, "--reference", "95,0,0"], b"", "out of range");
    fails(&["summary", LOG, "--reference", "a,b,c"], b"", "not a number");
    fails(&["summary", LOG, "--from", "soon"], b"", "--from");
    fails(&["summary", LOG, "--bogus"], b"", "--bogus");
    fails(&["summary", LOG, "--reference"], b"", "missing argument");
}

#[test]
fn series() {
    bad_files(&["series"], &[]);
    fails(&["series", LOG, "--reference", "0,400,0"], b"", "out of range");
    fails(&["series", LOG, "--reference", "x"], b"", "LAT,LON,H");
    fails(&["series", LOG, "--bogus"], b"", "--bogus");
    fails(&["series", LOG, "--reference"], b"", "missing argument");
}

#[test]
fn simulate() {
    fails(&["simulate", "--hours", "-1"], b"", "hours");
    fails(&["simulate", "--rate", "0"], b"", "rate");
    fails(&["simulate", "--hours", "1e9"], b"", "epochs");
    fails(&["simulate", "--north", "1,-2"], b"", "--north");
    fails(&["simulate", "--start", "1900-01-01"], b"", "--start");
    fails(&["simulate", "--hours", "many"], b"", "not a number");
    fails(&["simulate", "--seed", "-3"], b"", "--seed");
    fails(&["simulate", "--bogus"], b"", "--bogus");
    fails(&["simulate", "--hours"], b"", "missing argument");
}

#[test]
fn psd() {
    bad_files(&["psd"], &[]);
    bad_files(&["psd", "--dt", "1", "--series"], &[]);
    fails(&["psd", "--series", SERIES], b"", "--dt");
    fails(&["psd", "--series", SERIES, "--dt", "0"], b"", "");
    fails(&["psd", "--series", SERIES, "--dt", "1", "--overlap", "1.5"], b"", "overlap");
    fails(&["psd", "--series", SERIES, "--dt", "1", "--confidence", "2"], b"", "confidence");
    fails(&["psd", "--series", SERIES, "--dt", "1", "--nperseg", "1"], b"", "nperseg");
    fails(&["psd", "--series", SERIES, "--dt", "one"], b"", "not a number");
    fails(&["psd", "--series", SERIES, "--dt", "1", "--nperseg", "-4"], b"", "--nperseg");
    fails(&["psd", LOG, "--axis", "sideways"], b"", "--axis");
    fails(&["psd", LOG, "--bogus"], b"", "--bogus");
    fails(&["psd", LOG, "--window"], b"", "missing argument");
}

#[test]
fn allan() {
    bad_files(&["allan"], &[]);
    bad_files(&["allan", "--dt", "1", "--series"], &[]);
    fails(&["allan", "--series", SERIES, "--dt", "-1"], b"", "");
    fails(&["allan", "--series", SERIES, "--dt", "1", "--taus", "some"], b"", "--taus");
    fails(&["allan", "--series", SERIES, "--dt", "1", "--acf", "--max-lag", "-5"], b"", "lag");
    fails(&["allan", "--series", SERIES, "--dt", "1", "--max-lag", "x"], b"", "not a number");
    fails(&["allan", LOG, "--bogus"], b"", "--bogus");
    fails(&["allan", LOG, "--taus"], b"", "missing argument");
}

#[test]
fn plan() {
    bad_files(&["plan"], &[]);
    fails(&["plan", "--model", "gm1", "--beta", "-1", "--eps-b", "0.01", "--eps-r", "0.2"], b"", "beta");
    fails(&["plan", "--model", "gm1", "--beta", "0.01", "--eps-b", "0.01", "--eps-r", "7"], b"", "eps");
    fails(&["plan", "--model", "gm2", "--zeta", "0.5", "--eps-b", "0.01", "--eps-r", "0.2"], b"", "omega");
    fails(&["plan", "--model", "gm3"], b"", "model");
    fails(&["plan", "--model", "gm1", "--beta", "fast"], b"", "not a number");
    fails(&["plan", "--bogus"], b"", "--bogus");
    fails(&["plan", "--model", "gm1", "--beta"], b"", "missing argument");
}

#[test]
fn fit() {
    bad_files(&["fit"], &["--axis", "north"]);
    bad_files(&["fit", "--dt", "1", "--series"], &[]);
    fails(&["fit", "--series", SERIES, "--dt", "0"], b"", "");
    fails(&["fit", "--series", SERIES, "--dt", "1", "--model", "gm7"], b"", "--model");
    fails(&["fit", "--series", SERIES, "--dt", "1", "--method", "guess"], b"", "--method");
    fails(&["fit", "--series", SERIES, "--dt", "1", "--omega-max", "-1"], b"", "omega");
    fails(&["fit", "--series", SERIES, "--dt", "1", "--dt-model", "nope"], b"", "not a number");
    fails(&["fit", "--series", SERIES, "--dt", "1", "--bogus"], b"", "--bogus");
    fails(&["fit", "--series", SERIES, "--dt"], b"", "missing argument");
}

#[test]
fn analyze() {
    bad_files(&["analyze"], &[]);
    fails(&["analyze", LOG, "--reference", "91,0,0"], b"", "out of range");
    fails(&["analyze", LOG, "--overlap", "-0.5"], b"", "overlap");
    fails(&["analyze", LOG, "--seed", "abc"], b"", "--seed");
    fails(&["analyze", LOG, "--bogus"], b"", "--bogus");
    fails(&["analyze", LOG, "--seed"], b"", "missing argument");
}

const KF: [&str; 12] = ["kf", "--method", "hybrid", "--dt", "0.05", "--q", "1e-6", "--d", "1e-4", "--v", "9e-4", "--psi"];

#[test]
fn kf() {
    fn kf<'a>(rest: &[&'a str]) -> Vec<&'a str> {
        [&KF[..], &["0.999925"], rest].concat()
    }
    bad_files(&kf(&["--input"]), &[]);
    fails(&kf(&["--input", "/bin/ls"]), b"", "UTF-8");
    fails(&kf(&[]), b"1,2\n3\n", "line 2");
    fails(&kf(&[]), b"1,x\n", "not a finite number");
    fails(&[&KF[..], &["1.5"]].concat(), b"", "psi");
    fails(&[&KF[..], &["near"]].concat(), b"", "not a number");
    fails(&kf(&["--p0", "1,-1,1"]), b"", "p0");
    fails(&kf(&["--method", "magic"]), b"", "method");
    fails(&["kf", "--dt", "1"], b"", "--method missing");
    fails(&kf(&["--bogus"]), b"", "--bogus");
    fails(&KF, b"", "missing argument");
}

#[test]
fn paper_sim() {
    fails(&["paper-sim", "--steps", "0"], b"", "steps");
    fails(&["paper-sim", "--psi", "2"], b"", "psi");
    fails(&["paper-sim", "--steps", "many"], b"", "--steps");
    fails(&["paper-sim", "--method", "best"], b"", "method");
    fails(&["paper-sim", "--bogus"], b"", "--bogus");
    fails(&["paper-sim", "--seed"], b"", "missing argument");
}

#[test]
fn filter() {
    bad_files(&["filter"], &[]);
    fails(&["filter", LOG, "--q", "-1"], b"", "q");
    fails(&["filter", LOG, "--model-north", "1,0"], b"", "--model-north");
    fails(&["filter", LOG, "--vel-sigma-up", "-0.1"], b"", "vel");
    fails(&["filter", LOG, "--p0", "1,2"], b"", "--p0");
    fails(&["filter", LOG, "--q", "lots"], b"", "not a number");
    fails(&["filter", LOG, "--bogus"], b"", "--bogus");
    fails(&["filter", LOG, "--q"], b"", "missing argument");
}

/// The truth flags (issue 12): the truth's own bad files, and a truth beside a reference or beside
/// several logs.
#[test]
fn truth() {
    let d = scratch();
    let (dir, empty) = (d.to_str().unwrap().to_owned(), d.join("zero.nmea").to_str().unwrap().to_owned());
    for cmd in ["summary", "series", "psd", "analyze", "filter"] {
        fails(&[cmd, LOG, "--truth", "/nonexistent/truth.pos"], b"", "No such file");
        fails(&[cmd, LOG, "--truth", &dir], b"", "Is a directory");
        fails(&[cmd, LOG, "--truth"], b"", "missing argument");
    }
    fails(&["summary", LOG, "--truth", "/bin/ls"], b"", "truth");
    fails(&["summary", LOG, "--truth", &empty], b"", "truth");
    fails(&["summary", LOG, "--truth", LOG, "--reference", "50,4,100"], b"", "--reference");
    fails(&["psd", LOG, LOG, "--truth", LOG], b"", "one log");
    fails(&["summary", LOG, LOG, "--jsonl", "--truth", LOG], b"", "--truth");
}

/// Several logs (issue 13): pooled commands, compare and the batch summary.
#[test]
fn several_logs() {
    fails(&["summary", LOG, LOG], b"", "--jsonl");
    fails(&["psd", "--series", SERIES, "--series", SERIES, "--dt", "1"], b"", "--series takes one file");
    fails(&["analyze", LOG, "/nonexistent/log.nmea"], b"", "No such file");
    fails(&["compare"], b"", "");
    fails(&["compare", LOG, "/nonexistent/log.nmea"], b"", "No such file");
    fails(&["compare", LOG, "/bin/ls"], b"", "");
    fails(&["compare", LOG, LOG, "--bogus"], b"", "--bogus");
    fails(&["compare", LOG, LOG, "--reference", "95,0,0"], b"", "out of range");
}

/// The simulated drive's flags (issue 12).
#[test]
fn simulate_drive() {
    fails(&["simulate", "--truth-out", "/tmp/x.nmea"], b"", "--drive");
    fails(&["simulate", "--drive", "--lever-arm", "1"], b"", "--lever-arm");
    fails(&["simulate", "--drive", "--truth-outage", "a,b"], b"", "--truth-outage");
    fails(&["simulate", "--drive", "--truth-rate", "0"], b"", "rate");
    fails(&["simulate", "--drive", "--hours", "-1"], b"", "hours");
}

/// `plan LOG1 LOG2 …` (issue 13): the pooled planner's bad inputs.
#[test]
fn plan_several_logs() {
    const TEN_HZ: &str = "tests/data/logs/sim_10hz_rmc_1hz_gga.nmea";
    fails(&["plan", LOG, "/nonexistent/log.nmea"], b"", "No such file");
    fails(&["plan", LOG, "/bin/ls"], b"", "");
    fails(&["plan", LOG, LOG, "--truth", LOG], b"", "--truth goes with one log");
    fails(&["plan", LOG, TEN_HZ], b"", "not pooled");
    fails(&["plan", LOG, LOG, "--eps-r", "7"], b"", "eps_r");
    fails(&["plan", LOG, LOG, "--axis", "vel-north"], b"", "--axis");
}
