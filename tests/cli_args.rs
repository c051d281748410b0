//! The CLI's arguments, fuzzed (issue 14): for every command, argument vectors drawn from a
//! seeded generator — the command's flags and others', values of the right shape and of every
//! wrong one (empty, NaN, ±∞, denormal, 1e308, a 20-digit integer, text, too few or too many
//! commas), repeated flags, missing values, extra positionals — run against the built
//! `gpsnoise`. The property: it ends within the time limit, by itself (no signal), with status
//! 0, 1 or 2 and never a panic; status 2 ends with one line `gpsnoise: …` saying why.
//! libFuzzer does not fit here (the commands are a process each, and their coverage is in the
//! child), so this is a property test: `GPSNOISE_CLI_CASES` (default 24 per command) and
//! `GPSNOISE_CLI_SEED` widen it; docs/fuzzing.md has the longer runs.

use gpsnoise::fuzzing::Mix;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest a command may take on the small inputs below.
const LIMIT: Duration = Duration::from_secs(60);

/// Draws from the fuzz targets' seeded generator, so that a failure names the case that
/// reproduces it.
trait Draw {
    fn below(&mut self, n: usize) -> usize;
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str;
}

impl Draw for Mix {
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }
}

/// Numbers good and bad.
const NUMBERS: &[&str] = &["0", "1", "-1", "2.5", "0.01", "3600", "1e-320", "1e308", "-1e308", "nan", "inf", "-inf", "", "abc", "99999999999999999999", "0x10", "1,2", " 1", "1e"];

/// The kind of value a flag takes, and so the values tried for it besides `NUMBERS`.
fn values(flag: &str) -> &'static [&'static str] {
    match flag {
        "axis" => &["north", "east", "up", "vel-north", "vel-east", "vel-up", "speed", "NORTH"],
        "model" => &["gm1", "gm2", "auto", "gm3"],
        "method" => &["hybrid", "naive", "augmented", "bryson-henrikson", "psd", "ml", "hybrid,naive", "hybrid,"],
        "window" => &["hann", "rect", "rectangular", "boxcar"],
        "detrend" => &["constant", "linear", "none", "quadratic"],
        "taus" => &["octave", "decade", "all", "some"],
        "at" => &["largest", "zero", "peak", "smallest"],
        "reference" => &["37,-122,10", "91,0,0", "0,181,0", "1,2", "1,2,3,4", "nan,0,0", ",,"],
        "north" | "east" | "up" | "model-north" | "model-east" | "model-up" | "white" => {
            &["1,0.01", "1,0.01,0.5", "gm1:1,0.01", "gm2:1,0.5,0.7,0.1", "gm2:1,0.5,0.7", "0,0", "-1,0.01", "1,-0.01", "1,inf", "table2"]
        }
        "shared" => &["1:1,0.01", "1:gm2:1,0.5,0.7,0.1", "x:1,0.01", "1"],
        "start" | "from" | "to" => &["2024-03-10T12:00:00", "2024-03-10T12:00:00Z", "2024-02-30T00:00:00Z", "10", "-5", "9999-12-31T23:59:59Z"],
        "lever-arm" | "truth-outage" | "p0" | "x0" => &["0.5,0.1", "1,2,3", "-1,-1", "nan,1", "1"],
        "truth" => &["truth.gga", "missing.gga", "drive.nmea", "/bin/ls", "."],
        "series" | "input" => &["white.csv", "missing.csv", "/bin/ls", "."],
        "out" | "truth-out" | "errors-out" => &["out.txt", "/nonexistent/dir/out.txt", "."],
        _ => &[],
    }
}

/// Flags without a value.
const SWITCHES: &[&str] = &[
    "ignore-checksums", "include-estimated", "json", "csv", "jsonl", "no-ml", "no-smoother", "no-naive", "keep-offsets",
    "truth-ignore-checksums", "acf", "drive", "figure", "help", "version",
];

/// Flags with a value (every one the usage names).
const FLAGS: &[&str] = &[
    "a", "at", "axis", "b", "band-runs", "beta", "beta-accuracy", "bridge-gaps", "confidence", "d", "detrend", "dt", "dt-model", "east",
    "eps", "eps-b", "eps-r", "errors-out", "from", "gga-rate", "gst", "hours", "input", "lever-arm", "max-lag", "method", "model",
    "model-north", "model-east", "model-up", "monte-carlo", "north", "nperseg", "omega-max", "omega-n", "out", "overlap", "p0", "psi",
    "q", "rate", "reference", "seed", "segments", "series", "shared", "start", "steps", "taus", "time-constant", "to", "truth",
    "truth-outage", "truth-rate", "truth-time-offset", "up", "v", "vel-sigma-north", "white", "window", "x0", "zeta",
];

/// A scratch directory with the small inputs the cases name: a 15-minute static log, a short
/// drive with its truth, a series CSV, filter steps (z_pos,z_vel).
fn scratch() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("gpsnoise-cli-args-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let run = |args: &[&str]| assert!(Command::new(env!("CARGO_BIN_EXE_gpsnoise")).args(args).current_dir(&d).status().unwrap().success(), "{args:?}");
        run(&["simulate", "--hours", "0.25", "--seed", "3", "--out", "static.nmea"]);
        run(&["simulate", "--drive", "--hours", "0.05", "--seed", "4", "--truth-out", "truth.gga", "--out", "drive.nmea"]);
        std::fs::copy(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/series/white.csv"), d.join("white.csv")).unwrap();
        let steps: String = (0..600).map(|k| format!("{},{}\n", (k as f64 * 0.1).sin(), (k as f64 * 0.37).cos() * 0.1)).collect();
        std::fs::write(d.join("steps.csv"), format!("z_pos,z_vel\n{steps}")).unwrap();
        d
    })
    .clone()
}

/// The flags `command` takes, found by asking it (the rest it calls an invalid option).
fn own_flags(command: &str, dir: &Path) -> Vec<&'static str> {
    FLAGS
        .iter()
        .chain(SWITCHES)
        .copied()
        .filter(|f| {
            let out = Command::new(env!("CARGO_BIN_EXE_gpsnoise")).args([command, &format!("--{f}"), "1"]).current_dir(dir).stdin(Stdio::null()).output().unwrap();
            !String::from_utf8_lossy(&out.stderr).contains("invalid option")
        })
        .collect()
}

/// One argument vector for `command`: mostly its own flags (`own`), sometimes any.
fn case(command: &str, own: &[&'static str], mix: &mut Mix) -> Vec<String> {
    let mut args = vec![command.to_owned()];
    let logs: &[&str] = match command {
        "summary" | "series" | "psd" | "allan" | "fit" | "analyze" | "filter" | "plan" => &["static.nmea", "drive.nmea", "-", "missing.nmea"],
        "compare" => &["static.nmea static.nmea", "static.nmea drive.nmea", "static.nmea"],
        _ => &[""],
    };
    let positional = mix.pick(logs);
    if mix.below(6) != 0 {
        args.extend(positional.split_whitespace().map(str::to_owned));
    }
    // Commands that need several flags start, half the time, from a working set of them, so
    // that the flags drawn next reach the work and not only the parser.
    let working: &[&str] = match command {
        "kf" => &["--method", "hybrid", "--dt", "1", "--q", "0.01", "--d", "0.1", "--v", "0.5", "--psi", "0.99", "--input", "steps.csv"],
        "plan" => &["--model", "gm1", "--beta", "0.01", "--eps-b", "0.1", "--eps-r", "0.2"],
        "psd" | "allan" | "fit" => &["--series", "white.csv", "--dt", "1"],
        _ => &[],
    };
    if !working.is_empty() && mix.below(2) == 0 {
        args.extend(working.iter().map(|a| a.to_string()));
    }
    for _ in 0..mix.below(5) {
        if mix.below(4) == 0 {
            args.push(format!("--{}", mix.pick(SWITCHES)));
            continue;
        }
        let flag = if mix.below(5) != 0 && !own.is_empty() { mix.pick(own) } else { mix.pick(FLAGS) };
        if SWITCHES.contains(&flag) {
            args.push(format!("--{flag}"));
            continue;
        }
        args.push(format!("--{flag}"));
        let own = values(flag);
        match mix.below(8) {
            0 => {} // a missing value (or the next flag taken as one)
            1..=4 if !own.is_empty() => args.push(mix.pick(own).to_owned()),
            _ => args.push(mix.pick(NUMBERS).to_owned()),
        }
    }
    if mix.below(10) == 0 {
        args.push(mix.pick(&["extra", "static.nmea", "--", "-x", "---"]).to_owned());
    }
    args
}

/// Runs every case of `command` and asserts the property.
fn fuzz(command: &str) {
    let cases: usize = std::env::var("GPSNOISE_CLI_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(24);
    let seed: u64 = std::env::var("GPSNOISE_CLI_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(1);
    let dir = scratch();
    let own = own_flags(command, &dir);
    let mut mix = Mix::of(format!("{seed}:{command}").as_bytes());
    let mut tally = [0usize; 3];
    for i in 0..cases {
        let args = case(command, &own, &mut mix);
        let err_file = dir.join(format!("stderr-{command}-{i}"));
        let stdin = std::fs::File::open(dir.join("static.nmea")).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_gpsnoise"))
            .args(&args)
            .current_dir(&dir)
            .stdin(stdin)
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&err_file).unwrap())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if start.elapsed() > LIMIT {
                let _ = child.kill();
                panic!("case {i} (GPSNOISE_CLI_SEED={seed}): gpsnoise {} ran over {LIMIT:?}", args.join(" "));
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let err = std::fs::read_to_string(&err_file).unwrap_or_default();
        let _ = std::fs::remove_file(&err_file);
        let ctx = format!("case {i} (GPSNOISE_CLI_SEED={seed}): gpsnoise {:?}: status {:?}, stderr {err:?}", args, status.code());
        assert!(!err.contains("panicked"), "a panic: {ctx}");
        let code = status.code().unwrap_or_else(|| panic!("ended by a signal: {ctx}"));
        assert!(matches!(code, 0..=2), "{ctx}");
        tally[code as usize] += 1;
        if code == 2 {
            let last = err.lines().filter(|l| !l.starts_with("gpsnoise: warning")).last().unwrap_or_default();
            assert!(last.starts_with("gpsnoise: ") && last.len() > "gpsnoise: ".len(), "no reason given: {ctx}");
        }
    }
    // How deep the cases went: a run where every case is refused tests only the parser.
    eprintln!("{command}: {} own flags; {cases} cases, status 0: {}, 1: {}, 2: {}", own.len(), tally[0], tally[1], tally[2]);
}

macro_rules! commands {
    ($($name:ident => $command:literal),* $(,)?) => {
        $(#[test] fn $name() { fuzz($command); })*
    };
}

commands! {
    summary => "summary", series => "series", psd => "psd", allan => "allan", fit => "fit", analyze => "analyze",
    filter => "filter", plan => "plan", compare => "compare", kf => "kf", paper_sim => "paper-sim", simulate => "simulate",
}
