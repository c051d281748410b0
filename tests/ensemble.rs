//! Several logs of one receiver pooled (issue 13): twelve simulated sessions of one known GM1
//! model give σ and β within three standard errors of the truth, with the logs' segments summing
//! to the ensemble's, and their intervals cover β over seeds; a session of another model is
//! named by the homogeneity check; logs at two rates are refused (exit 2, each rate named); the
//! four SIM33 roof sessions of ../shared (skipped, saying so, when absent) are all held.

use gpsnoise::analyze::{self, AnalyzeOptions, FitSeriesOptions};
use gpsnoise::codes::WarningCode;
use gpsnoise::ensemble::{self, Member};
use gpsnoise::model::AxisModel;
use gpsnoise::series::{Series, Summary};
use gpsnoise::sim::{self, SimOptions};
use gpsnoise::{summarize_bytes, LogOptions};

/// The truth of the north axis in these tests: τ = 100 s, well inside 4 h sessions.
const SIGMA: f64 = 2.0;
const BETA: f64 = 0.01;

fn session(seed: u64, hours: f64, north: AxisModel) -> (Summary, Series) {
    let o = SimOptions { hours, seed, north, ..Default::default() };
    summarize_bytes(&sim::simulate(&o).0, &LogOptions::default())
}

fn members<'a>(names: &'a [String], logs: &'a [(Summary, Series)]) -> Vec<Member<'a>> {
    names.iter().zip(logs).map(|(file, (summary, series))| Member { file, summary, series }).collect()
}

#[test]
fn twelve_sessions_of_one_model_give_it_back() {
    let logs: Vec<(Summary, Series)> = (1..=12).map(|s| session(s, 4.0, AxisModel::gm1(SIGMA, BETA))).collect();
    let names: Vec<String> = (1..=12).map(|s| format!("s{s}.nmea")).collect();
    let m = members(&names, &logs);
    let a = ensemble::analyze_logs(&m, &AnalyzeOptions { ml: false, ..Default::default() }).unwrap();
    let north = &a.identification.fits["north"];
    let g = north.fit.gm1.as_ref().expect("a first-order fit");
    assert!((g.sigma_m - SIGMA).abs() < 3.0 * g.sigma_m_se, "σ = {} ± {}", g.sigma_m, g.sigma_m_se);
    assert!((g.beta_per_s - BETA).abs() < 3.0 * g.beta_per_s_se, "β = {} ± {}", g.beta_per_s, g.beta_per_s_se);
    // The segments of the logs, each counted alone at the ensemble's length, are the ensemble's.
    let e = &a.ensemble;
    let per_log: usize = e.per_log.iter().map(|p| p.n_segments["north"]).sum();
    assert_eq!(per_log, north.spectrum.n_segments);
    assert_eq!(e.n_segments["north"], north.spectrum.n_segments);
    assert!(e.per_log.iter().all(|p| p.n_segments["north"] >= 1));
    // One population: no log stands out on north, and the means (one antenna) agree.
    assert!(e.per_log.iter().all(|p| !p.homogeneity["north"].stands_out), "{:?}", e.warnings);
    let agree = &e.mean_agreement.as_ref().expect("means tested").axes["north"];
    assert!(agree.agree, "{agree:?}");
    // Each own mean biases σ² by the GM1 formula at the ensemble's β: about −2/(βT) here.
    let b = e.per_log[0].mean["north"].sigma2_bias.expect("own means");
    let bt = g.beta_per_s * 4.0 * 3600.0;
    assert!((b + 2.0 / bt).abs() < 0.1 * 2.0 / bt, "{b} vs {}", -2.0 / bt);
}

/// Coverage, cheaply: 40 ensembles of four 1 h series; the ±1.96 se interval of β should hold
/// the truth about 95 % of the time. With 40 draws, fewer than 30 hits (75 %) would be a
/// 4σ-unlikely event for a calibrated interval.
#[test]
fn the_intervals_of_beta_cover_it_over_seeds() {
    let m = AxisModel::gm1(SIGMA, BETA);
    let mut hits = 0;
    let runs = 40;
    for r in 0..runs {
        let x: Vec<Vec<f64>> = (0..4).map(|k| sim::series(m, 1.0, 3600, 1000 * r + k)).collect();
        let x: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
        let f = analyze::fit_records(&x, 1.0, &FitSeriesOptions { ml: false, ..Default::default() }).unwrap();
        let g = f.fit.gm1.unwrap();
        hits += usize::from((g.beta_per_s - BETA).abs() < 1.96 * g.beta_per_s_se);
    }
    assert!(hits >= 30, "{hits} of {runs}");
}

#[test]
fn a_session_of_another_model_stands_out() {
    let mut logs: Vec<(Summary, Series)> = (1..=8).map(|s| session(s, 4.0, AxisModel::gm1(SIGMA, BETA))).collect();
    logs.push(session(99, 4.0, AxisModel::gm1(3.0 * SIGMA, 0.2 * BETA)));
    let mut names: Vec<String> = (1..=8).map(|s| format!("s{s}.nmea")).collect();
    names.push("odd.nmea".into());
    let (p, e) = ensemble::psd_logs(&members(&names, &logs), gpsnoise::series::Axis::North, &Default::default()).unwrap();
    let flagged: Vec<&str> = e.per_log.iter().filter(|l| l.homogeneity["north"].stands_out).map(|l| l.file.as_str()).collect();
    assert_eq!(flagged, ["odd.nmea"]);
    let w: Vec<_> = e.warnings.iter().filter(|w| w.code == WarningCode::EnsembleLogStandsOut).collect();
    assert_eq!(w.len(), 1);
    assert!(w[0].message.starts_with("odd.nmea, north:"), "{}", w[0].message);
    assert_eq!(e.per_log.iter().map(|l| l.n_segments["north"]).sum::<usize>(), p.n_segments);
}

fn gpsnoise(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_gpsnoise")).args(args).output().unwrap()
}

#[test]
fn logs_at_two_rates_are_refused_naming_each() {
    let dir = std::env::temp_dir().join(format!("gpsnoise-ensemble-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, rate_hz: f64| {
        let path = dir.join(name);
        std::fs::write(&path, sim::simulate(&SimOptions { hours: 0.1, rate_hz, ..Default::default() }).0).unwrap();
        path.to_string_lossy().into_owned()
    };
    let (a, b) = (write("one.nmea", 1.0), write("two.nmea", 2.0));
    for cmd in ["psd", "allan", "fit", "analyze", "filter"] {
        let out = gpsnoise(&[cmd, &a, &b]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("not pooled") && err.contains(&format!("{a} 1 Hz (1 s)")) && err.contains(&format!("{b} 2 Hz (0.5 s)")), "{cmd}: {err}");
    }
    // Two logs at one rate are pooled: the JSON has the ensemble block beside the PSD's fields.
    let c = write("three.nmea", 1.0);
    let out = gpsnoise(&["psd", &a, &c, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["ensemble"]["logs"], 2);
    let sum: u64 = v["ensemble"]["per_log"].as_array().unwrap().iter().map(|l| l["n_segments"]["north"].as_u64().unwrap()).sum();
    assert_eq!(Some(sum), v["n_segments"].as_u64());
    assert_eq!(v["ensemble"]["per_log"][1]["file"], c.as_str());
    std::fs::remove_dir_all(&dir).ok();
}

/// The four SIM33 roof sessions of 2017-05-25 (../shared, no licence to commit them): every one
/// is held by the reader's rule, so pooled they stand out of each other and every fit says so;
/// docs/results-static.md says what that leaves.
#[test]
fn the_four_sim33_roof_sessions() {
    let root = std::env::var("GPSNOISE_SHARED").unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/nmea").into());
    let dir = format!("{root}/static");
    if !std::path::Path::new(&dir).is_dir() {
        eprintln!("SKIPPED: {dir} is absent (set GPSNOISE_SHARED)");
        return;
    }
    let names: Vec<String> = ["150420", "160435", "163439", "170933"].iter().map(|t| format!("sim33_roof_warm_20170525T{t}.txt")).collect();
    let logs: Vec<(Summary, Series)> = names.iter().map(|n| summarize_bytes(&std::fs::read(format!("{dir}/{n}")).unwrap(), &LogOptions::default())).collect();
    let a = ensemble::analyze_logs(&members(&names, &logs), &AnalyzeOptions::default()).unwrap();
    for (n, (s, _)) in names.iter().zip(&logs) {
        assert!(s.warnings.iter().any(|w| w.code == WarningCode::PositionHeld), "{n} is not held");
    }
    let north = &a.identification.fits["north"];
    assert_eq!(north.fit.warnings.iter().filter(|w| w.code == WarningCode::PositionHeld).count(), 4);
    assert!(north.fit.warnings.iter().any(|w| w.message.starts_with(names[0].as_str())));
    assert!(a.ensemble.warnings.iter().any(|w| w.code == WarningCode::EnsembleLogStandsOut));
    let per_log: usize = a.ensemble.per_log.iter().map(|p| p.n_segments["north"]).sum();
    assert_eq!(per_log, north.spectrum.n_segments);
}

/// Maximum likelihood over records: the first-order model of six 1 h series of one GM1 process
/// is found within three standard errors, and its log-likelihood is the sum of the records'
/// one-record likelihoods at the estimate (each record its own mean), which ml_ref.py checks
/// against a dense Gaussian.
#[test]
fn ml_over_records_sums_the_records_likelihoods() {
    use gpsnoise::fit::{Kind, ModelChoice};
    use gpsnoise::ml::{self, MlOptions, Order};
    let m = AxisModel::gm1(SIGMA, BETA);
    let x: Vec<Vec<f64>> = (0..6).map(|k| sim::series(m, 1.0, 3600, 500 + k)).collect();
    let x: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
    let o = MlOptions { model: ModelChoice::Only(gpsnoise::model::ModelKind::Gm1), white: Some(false), starts: vec![] };
    let f = ml::fit_ml_records(&x, 1.0, &o);
    let g = f.model(Kind::Gm1).expect("a GM1 fit");
    let Order::Gm1 { beta_per_s, beta_per_s_se } = g.order else { panic!("{:?}", g.order) };
    assert!((g.sigma_m - SIGMA).abs() < 3.0 * g.sigma_m_se, "σ = {} ± {}", g.sigma_m, g.sigma_m_se);
    assert!((beta_per_s - BETA).abs() < 3.0 * beta_per_s_se, "β = {beta_per_s} ± {beta_per_s_se}");
    assert_eq!(g.n_used, 6 * 3600);
    let sum: f64 = x.iter().map(|r| ml::log_likelihood(&g.axis_model(), r, 1.0).unwrap().log_likelihood).sum();
    assert!((g.log_likelihood - sum).abs() < 1e-8 * sum.abs(), "{} vs {sum}", g.log_likelihood);
}

/// Welch's default (8 segments) is the ensemble's, not each log's: the segment length is the
/// largest power of two that gives at least 8 half-overlapping segments over all the logs
/// together, within one log (never straddling two). Worked by hand, with step L/2 and
/// ⌊(N − L)/(L/2)⌋ + 1 segments per log of N samples:
/// - three 1 h logs (N = 3600): L = 2048 gives 1 each (3 < 8), L = 1024 gives 6 each (18):
///   L = 1024, where each log alone would take L = 512 (13 segments; 1024 gives 6 < 8);
/// - twelve 4 h logs (N = 14400): L = 16384 is longer than a log, L = 8192 gives 2 each (24):
///   L = 8192, where each log alone would take L = 2048 (13; 4096 gives 6 < 8).
/// Both are limited by the `record` (the logs without gaps), not by runs between gaps.
#[test]
fn welchs_default_segments_are_counted_over_the_ensemble() {
    use gpsnoise::psd::{self, PsdOptions, SegmentLimit};
    let m = AxisModel::gm1(SIGMA, BETA);
    for (logs, n, l_ensemble, each, l_alone, reason) in [(3, 3600, 1024, 6, 512, SegmentLimit::Record), (12, 14400, 8192, 2, 2048, SegmentLimit::Record)] {
        let x: Vec<Vec<f64>> = (0..logs).map(|k| sim::series(m, 1.0, n, 700 + k as u64)).collect();
        let x: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
        let p = psd::welch_records(&x, 1.0, &PsdOptions::default()).unwrap();
        assert_eq!((p.nperseg, p.n_segments), (l_ensemble, logs * each), "{logs} logs of {n}");
        assert_eq!(p.nperseg_limited_by, reason, "{logs} logs of {n}");
        let alone = psd::welch(x[0], 1.0, &PsdOptions::default()).unwrap();
        assert_eq!((alone.nperseg, alone.n_segments), (l_alone, 13), "one log of {n}");
    }
}

/// `gpsnoise plan LOG1 LOG2 LOG3` against the paper's planner worked by hand (eq. 4–6 and the
/// AR(1) Cramér–Rao bound, plan.rs's module docs) for three 1 h logs at 1 Hz and a given
/// β = 0.01 /s, ε_b = 0.01, ε_r = 0.2, accuracy 0.1: |SR(0)| = 2/β² = 20000 s² (larger than
/// the peak's 9/(8β²)), W = √(24 ε_b/|SR|), a segment of 2π/W ≈ 1814 s, so one whole segment in
/// each log, 3 in all (ε_r = 1/√3), n_d = ⌈1/ε_r²⌉ = 25 wanted, 22 segments missing; with
/// Ψ = e^{−β}, sd(β̂)/β ≥ √((1 − Ψ²)/N)/(Ψβ) for the N = 10800 samples, and the record for 0.1
/// is (1 − Ψ²)/(0.1Ψβ)² samples. Without --beta, the pooled fit's β is the truth within three
/// standard errors.
#[test]
fn plan_over_several_logs_is_the_papers_planner() {
    let dir = std::env::temp_dir().join(format!("gpsnoise-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files: Vec<String> = (1..=3)
        .map(|seed| {
            let path = dir.join(format!("s{seed}.nmea"));
            std::fs::write(&path, sim::simulate(&SimOptions { hours: 1.0, seed, north: AxisModel::gm1(SIGMA, BETA), ..Default::default() }).0).unwrap();
            path.to_string_lossy().into_owned()
        })
        .collect();
    let run = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["plan"];
        args.extend(files.iter().map(String::as_str));
        args.extend(extra);
        args.push("--json");
        let out = gpsnoise(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = run(&["--beta", "0.01", "--eps-b", "0.01", "--eps-r", "0.2", "--beta-accuracy", "0.1"]);
    let close = |key: &str, want: f64| {
        let got = v.pointer(key).and_then(|x| x.as_f64()).unwrap_or_else(|| panic!("{key} in {v}"));
        assert!((got - want).abs() <= 1e-9 * want.abs(), "{key}: {got} vs {want}");
    };
    let w = (24.0 * 0.01 / (2.0 / (BETA * BETA))).sqrt();
    let segment_s = 2.0 * std::f64::consts::PI / w;
    close("/psd/W_rad_s", w);
    close("/psd/segment_s", segment_s);
    let seg = segment_s.round();
    assert_eq!(v["segment_samples"].as_f64(), Some(seg));
    assert_eq!(v["psd"]["n_segments"], 25);
    assert_eq!(v["ensemble"]["logs"], 3);
    for r in v["per_record"].as_array().unwrap() {
        assert_eq!((r["n_present"].as_u64(), r["n_runs"].as_u64(), r["n_segments"].as_u64()), (Some(3600), Some(1), Some(1)));
    }
    assert_eq!(v["n_present"], 10800);
    assert_eq!(v["n_segments_log"], 3);
    close("/eps_r_log", 1.0 / 3f64.sqrt());
    close("/more_gap_free_s", 22.0 * seg);
    let psi = (-BETA).exp();
    close("/beta_rel_sd_bound", ((1.0 - psi * psi) / 10800.0).sqrt() / (psi * BETA));
    let need = (1.0 - psi * psi) / (0.1 * psi * BETA).powi(2);
    close("/beta/record_s", need);
    close("/beta_more_s", need - 10800.0);
    // β from the pooled fit.
    let v = run(&[]);
    let (b, se) = (v["beta_per_s"].as_f64().unwrap(), v["beta_per_s_se"].as_f64().expect("β determined"));
    assert_eq!(v["beta_source"], "fitted");
    assert!((b - BETA).abs() < 3.0 * se, "β = {b} ± {se}");
    std::fs::remove_dir_all(&dir).ok();
}
