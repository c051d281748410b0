//! Checks of the spectra, Allan deviation, autocorrelation, planner and simulator against
//! independent results: scipy.signal.welch and allantools vectors (committed, made by
//! tests/reference/spectra_ref.py), Parseval, analytic spectra with Monte Carlo bounds, and
//! hand-derived planner values. Shared by the native tests (tests/spectra.rs) and the wasm
//! tests (tests/wasm_spectra.rs): each function panics with a message saying what disagreed.
#![allow(dead_code)]

use gpsnoise::allan::{self, AcfOptions, AllanOptions};
use gpsnoise::plan::{self, At, MonteCarloOptions, PlanOptions, Spectrum};
use gpsnoise::psd::{self, Detrend, PsdOptions, Window};
use gpsnoise::model::{self, AxisModel};
use gpsnoise::sim;
use serde_json::Value;

pub const REFERENCES: [(&str, &str, &str); 3] = [
    ("gm1_white", include_str!("../data/series/gm1_white.csv"), include_str!("../data/expected/spectra/gm1_white.json")),
    ("white", include_str!("../data/series/white.csv"), include_str!("../data/expected/spectra/white.json")),
    ("ramp_gm1", include_str!("../data/series/ramp_gm1.csv"), include_str!("../data/expected/spectra/ramp_gm1.json")),
];

pub fn read_csv(text: &str) -> Vec<f64> {
    text.lines().skip(1).filter(|l| !l.trim().is_empty()).map(|l| l.trim().parse().unwrap()).collect()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// |a − b| ≤ rel·|b| + floor·max|b| for every element.
fn close(what: &str, got: &[f64], want: &[f64], rel: f64, floor: f64) {
    assert_eq!(got.len(), want.len(), "{what}: {} values, reference has {}", got.len(), want.len());
    let big = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= rel * w.abs() + floor * big, "{what}[{k}]: {g} vs reference {w}");
    }
}

/// Bridged gaps (`bridge_gaps_s`): the PSD, segments, runs and bridged counts equal those of
/// spectra_ref.py's own statement of the rule (numpy interpolation, scipy.signal.welch per run,
/// runs averaged by segment count; its convention C7), for every case of gm1_gaps.json.
pub fn bridged_welch_matches_scipy() {
    let x = read_csv(include_str!("../data/series/gm1_gaps.csv"));
    let r: Value = serde_json::from_str(include_str!("../data/expected/spectra/gm1_gaps.json")).unwrap();
    let dt = r["dt_s"].as_f64().unwrap();
    assert_eq!(x.len(), r["n"].as_u64().unwrap() as usize);
    for case in r["bridged_welch"].as_array().unwrap() {
        let o = &case["options"];
        let opts = PsdOptions {
            nperseg: o["nperseg"].as_u64().map(|l| l as usize),
            overlap: o["overlap"].as_f64().unwrap(),
            window: serde_json::from_value(o["window"].clone()).unwrap(),
            detrend: serde_json::from_value(o["detrend"].clone()).unwrap(),
            bridge_gaps_s: o["bridge_gaps_s"].as_f64(),
            ..Default::default()
        };
        let p = psd::welch(&x, dt, &opts).unwrap();
        let b = p.bridged.as_ref().unwrap();
        let what = format!("gm1_gaps {o}");
        let got = [p.nperseg, p.noverlap, p.n_segments, p.n_runs, p.n_samples_used, b.gaps, b.samples, b.samples_in_segments, b.gaps_refused];
        let want = ["nperseg", "noverlap", "n_segments", "n_runs", "n_samples_used"]
            .map(|k| case[k].as_u64().unwrap() as usize)
            .into_iter()
            .chain(["gaps", "samples", "samples_in_segments", "gaps_refused"].map(|k| case["bridged"][k].as_u64().unwrap() as usize))
            .collect::<Vec<_>>();
        assert_eq!(got.to_vec(), want, "{what}: nperseg, noverlap, segments, runs, used, bridged gaps, samples, in segments, refused");
        close(&format!("{what} psd"), &p.psd, &floats(&case["psd"]), 1e-9, 1e-12);
        close(&format!("{what} one-sided"), &p.psd_one_sided_per_hz, &floats(&case["psd_one_sided_per_hz"]), 1e-9, 1e-12);
    }
}

/// Welch PSDs equal scipy.signal.welch's after the documented conversion, for every
/// window/segment/overlap/detrend case of the reference file.
pub fn welch_matches_scipy() {
    for (name, csv, json) in REFERENCES {
        let x = read_csv(csv);
        let r: Value = serde_json::from_str(json).unwrap();
        let dt = r["dt_s"].as_f64().unwrap();
        assert_eq!(x.len(), r["n"].as_u64().unwrap() as usize);
        for case in r["welch"].as_array().unwrap() {
            let o = &case["options"];
            let opts = PsdOptions {
                nperseg: Some(o["nperseg"].as_u64().unwrap() as usize),
                noverlap: Some(o["noverlap"].as_u64().unwrap() as usize),
                window: serde_json::from_value(o["window"].clone()).unwrap(),
                detrend: serde_json::from_value(o["detrend"].clone()).unwrap(),
                ..Default::default()
            };
            let p = psd::welch(&x, dt, &opts).unwrap();
            let what = format!("{name} {o}");
            assert_eq!(p.n_segments as u64, case["n_segments"].as_u64().unwrap(), "{what}: segments");
            close(&format!("{what} omega"), &p.omega_rad_s, &floats(&case["omega_rad_s"]), 1e-13, 0.0);
            close(&format!("{what} psd"), &p.psd, &floats(&case["psd"]), 1e-9, 1e-12);
            close(&format!("{what} one-sided"), &p.psd_one_sided_per_hz, &floats(&case["psd_one_sided_per_hz"]), 1e-9, 1e-12);
        }
    }
}

/// The same options as a fraction (`overlap`) and in samples give the same segments as scipy
/// (noverlap = ⌊overlap·L⌋).
pub fn overlap_fraction_rounds_like_scipy() {
    let (_, csv, json) = REFERENCES[0];
    let x = read_csv(csv);
    let r: Value = serde_json::from_str(json).unwrap();
    for case in r["welch"].as_array().unwrap() {
        let o = &case["options"];
        let opts = PsdOptions {
            nperseg: Some(o["nperseg"].as_u64().unwrap() as usize),
            overlap: o["overlap"].as_f64().unwrap(),
            window: serde_json::from_value(o["window"].clone()).unwrap(),
            detrend: serde_json::from_value(o["detrend"].clone()).unwrap(),
            ..Default::default()
        };
        let p = psd::welch(&x, 1.0, &opts).unwrap();
        assert_eq!(p.noverlap as u64, o["noverlap"].as_u64().unwrap(), "{o}");
        assert_eq!(p.n_segments as u64, case["n_segments"].as_u64().unwrap(), "{o}");
    }
}

/// Overlapping Allan deviation equals allantools' oadev (rate data, octave τ).
pub fn allan_matches_allantools() {
    for (name, csv, json) in REFERENCES {
        let x = read_csv(csv);
        let r: Value = serde_json::from_str(json).unwrap();
        let dt = r["dt_s"].as_f64().unwrap();
        let a = allan::allan(&x, dt, &AllanOptions::default()).unwrap();
        close(&format!("{name} tau"), &a.tau_s, &floats(&r["allan"]["tau_s"]), 1e-12, 0.0);
        close(&format!("{name} adev"), &a.adev, &floats(&r["allan"]["adev"]), 1e-9, 0.0);
        let n: Vec<f64> = a.n.iter().map(|&v| v as f64).collect();
        close(&format!("{name} n"), &n, &floats(&r["allan"]["n"]), 0.0, 0.0);
        // The interval brackets the estimate.
        for k in 0..a.adev.len() {
            assert!(a.ci_low[k] < a.adev[k] && a.adev[k] < a.ci_high[k], "{name} tau {}", a.tau_s[k]);
        }
    }
}

/// The FFT autocorrelation equals numpy's direct biased sum.
pub fn acf_matches_numpy() {
    for (name, csv, json) in REFERENCES {
        let x = read_csv(csv);
        let r: Value = serde_json::from_str(json).unwrap();
        let dt = r["dt_s"].as_f64().unwrap();
        let lags = floats(&r["acf"]["lag_s"]);
        let a = allan::acf(&x, dt, &AcfOptions { max_lag_s: Some(*lags.last().unwrap()) }).unwrap();
        close(&format!("{name} lag"), &a.lag_s, &lags, 1e-12, 0.0);
        close(&format!("{name} acf"), &a.acf, &floats(&r["acf"]["acf"]), 0.0, 1e-11);
    }
}

/// Parseval: with a rectangular window the PSD integrates exactly to the mean variance of the
/// detrended segments; with Hann, to the variance within sampling error for white noise.
pub fn psd_integrates_to_the_variance() {
    for (name, csv, json) in REFERENCES {
        let x = read_csv(csv);
        let dt = serde_json::from_str::<Value>(json).unwrap()["dt_s"].as_f64().unwrap();
        for detrend in [Detrend::Mean, Detrend::Linear, Detrend::None] {
            for l in [256, 1000, 999] {
                let p = psd::welch(&x, dt, &PsdOptions { nperseg: Some(l), overlap: 0.0, window: Window::Rect, detrend, ..Default::default() }).unwrap();
                let want = if detrend == Detrend::None {
                    // Without detrending the "variance" is the mean square about 0.
                    let k = p.n_segments;
                    (0..k).map(|j| x[j * l..(j + 1) * l].iter().map(|v| v * v).sum::<f64>() / l as f64).sum::<f64>() / k as f64
                } else {
                    p.variance
                };
                assert!((p.integral - want).abs() <= 1e-11 * want, "{name} L={l} {detrend:?}: ∫S = {} vs variance {want}", p.integral);
            }
        }
    }
    let (_, csv, _) = REFERENCES[1];
    let x = read_csv(csv);
    let p = psd::welch(&x, 0.2, &PsdOptions { nperseg: Some(512), ..Default::default() }).unwrap();
    let var = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
    assert!((p.integral / var - 1.0).abs() < 0.03, "white, Hann: ∫S = {} vs variance {var}", p.integral);
}

/// On simulated first-order series the averaged PSD lies inside its 95 % band of the analytic
/// sampled-process spectrum at about 95 % of the frequencies, and its scatter matches the
/// degrees of freedom (var(Ŝ/S) ≈ 2/ν).
pub fn confidence_bands_hold_on_simulated_gm1(seeds: u64) {
    let (sigma, beta, dt) = (2.0, 0.05, 1.0);
    let model = AxisModel::gm1(sigma, beta);
    for (window, overlap) in [(Window::Hann, 0.5), (Window::Rect, 0.0), (Window::Hann, 0.75)] {
        let (mut inside, mut total, mut s1, mut s2) = (0usize, 0usize, 0.0, 0.0);
        let mut nu = 0.0;
        for seed in 0..seeds {
            let x = sim::series(model, dt, 32_768, 100 + seed);
            let p = psd::welch(&x, dt, &PsdOptions { nperseg: Some(1024), overlap, window, ..Default::default() }).unwrap();
            nu = p.dof;
            // Skip DC (removed by the mean) and the two lowest bins (window leakage of the
            // removed mean).
            for k in 3..p.psd.len() - 1 {
                let s = psd::gm1_sampled_psd(sigma, beta, dt, p.omega_rad_s[k]);
                inside += (p.ci_low[k] <= s && s <= p.ci_high[k]) as usize;
                total += 1;
                let r = p.psd[k] / s;
                s1 += r;
                s2 += r * r;
            }
        }
        let frac = inside as f64 / total as f64;
        let mean = s1 / total as f64;
        let var = s2 / total as f64 - mean * mean;
        assert!((0.93..=0.97).contains(&frac), "{window:?} overlap {overlap}: {frac} of the bins inside the 95 % band");
        assert!((mean - 1.0).abs() < 0.02, "{window:?}: mean Ŝ/S = {mean}");
        assert!((var * nu / 2.0 - 1.0).abs() < 0.1, "{window:?}: var(Ŝ/S) = {var}, 2/ν = {}", 2.0 / nu);
    }
}

/// Segments never straddle a gap: the PSD of two runs separated by NaNs is the segment-count
/// weighted mean of the runs' PSDs, and every sample is accounted for.
pub fn gaps_split_runs() {
    let a = sim::series(AxisModel::gm1(1.0, 0.1), 1.0, 3000, 1);
    let b = sim::series(AxisModel::gm1(1.0, 0.1), 1.0, 2500, 2);
    let mut x = a.clone();
    x.extend(std::iter::repeat(f64::NAN).take(17));
    x.extend(&b);
    x.extend([f64::NAN, 0.5, 0.25]); // a run shorter than a segment
    let o = PsdOptions { nperseg: Some(512), ..Default::default() };
    let p = psd::welch(&x, 1.0, &o).unwrap();
    let pa = psd::welch(&a, 1.0, &o).unwrap();
    let pb = psd::welch(&b, 1.0, &o).unwrap();
    assert_eq!((p.n_runs, p.n_runs_used, p.n_gap_samples), (3, 2, 18));
    assert_eq!(p.n_segments, pa.n_segments + pb.n_segments);
    assert_eq!(p.n_samples, 5502);
    assert_eq!(p.n_samples_used, pa.n_samples_used + pb.n_samples_used);
    assert_eq!(p.n_samples_unused, 5502 - p.n_samples_used);
    let (ka, kb) = (pa.n_segments as f64, pb.n_segments as f64);
    for k in 0..p.psd.len() {
        let want = (ka * pa.psd[k] + kb * pb.psd[k]) / (ka + kb);
        assert!((p.psd[k] - want).abs() <= 1e-12 * want.abs().max(1e-300), "bin {k}");
    }
    // Degrees of freedom about add over independent runs (exactly when the runs' ν/K agree).
    assert!((p.dof - (pa.dof + pb.dof)).abs() < 1e-3 * p.dof, "dof {} vs {} + {}", p.dof, pa.dof, pb.dof);
    // Default options on a gapped series choose a segment that fits a run.
    let auto = psd::welch(&x, 1.0, &PsdOptions::default()).unwrap();
    assert!(auto.nperseg <= 3000 && auto.n_segments >= 8, "auto nperseg {} gave {} segments", auto.nperseg, auto.n_segments);
    let k8 = psd::welch(&x, 1.0, &PsdOptions { n_segments: Some(8), ..Default::default() }).unwrap();
    assert!(k8.n_segments >= 8);
    let longer = psd::welch(&x, 1.0, &PsdOptions { nperseg: Some(k8.nperseg + 1), ..Default::default() }).unwrap();
    assert!(longer.n_segments < 8, "n_segments = 8 should give the longest such segment");
}

/// The log-bin bias: E[ln Ŝ_bin] − ln S equals the reported log_bias = ψ(ν/2) − ln(ν/2) with
/// the bin's degrees of freedom (few segments, so the bias is large), over many seeds.
pub fn log_bins_bias_is_accounted_for(seeds: u64) {
    let sigma = 0.5;
    let dt = 0.5;
    let s_true = sigma * sigma * dt; // white noise: S = σ²Δt, two-sided per rad/s
    // No detrending: removing each segment's mean takes power from the lowest bins too (a
    // sixth of bin 1 with Hann), a different bias from the one tested here.
    let o = PsdOptions { nperseg: Some(256), overlap: 0.5, bins_per_decade: 5, detrend: Detrend::None, ..Default::default() };
    let mut sum: Vec<f64> = Vec::new();
    let mut bias = Vec::new();
    let mut dof = Vec::new();
    for seed in 0..seeds {
        let x = sim::series(AxisModel::Gm1 { sigma_m: 0.0, beta_per_s: 1.0, white_m: sigma }, dt, 512, 7000 + seed);
        let p = psd::welch(&x, dt, &o).unwrap();
        if sum.is_empty() {
            sum = vec![0.0; p.bins.psd.len()];
            bias = p.bins.log_bias.clone();
            dof = p.bins.dof.clone();
        }
        for (s, v) in sum.iter_mut().zip(&p.bins.psd) {
            *s += (v / s_true).ln();
        }
    }
    for k in 0..sum.len() {
        let mean = sum[k] / seeds as f64;
        // sd of ln(χ²_ν/ν) is √ψ'(ν/2) ≈ √(2/ν).
        let tol = 4.0 * (2.0 / dof[k]).sqrt() / (seeds as f64).sqrt() + 0.01;
        assert!((mean - bias[k]).abs() < tol, "bin {k} (dof {:.1}): mean ln(Ŝ/S) {mean:.4} vs log_bias {:.4}", dof[k], bias[k]);
    }
    assert!(bias[0] < -0.1, "the lowest bin should carry a visible bias, got {}", bias[0]);
}

/// Allan deviation of white noise is σ/√m and of a finely sampled GM1 the analytic curve.
pub fn allan_matches_analytic_curves() {
    let x = sim::series(AxisModel::Gm1 { sigma_m: 0.0, beta_per_s: 1.0, white_m: 2.0 }, 1.0, 100_000, 11);
    let a = allan::allan(&x, 1.0, &AllanOptions { confidence: 0.997, ..Default::default() }).unwrap();
    for k in 0..a.tau_s.len() {
        if a.tau_s[k] > 1000.0 {
            break;
        }
        let want = 2.0 / a.tau_s[k].sqrt();
        assert!(a.ci_low[k] <= want && want <= a.ci_high[k], "white τ {}: {} not in [{}, {}] around σ/√m {want}", a.tau_s[k], a.adev[k], a.ci_low[k], a.ci_high[k]);
    }
    let (sigma, beta, dt) = (1.0, 0.05, 0.1);
    let x = sim::series(AxisModel::gm1(sigma, beta), dt, 400_000, 12);
    let a = allan::allan(&x, dt, &AllanOptions::default()).unwrap();
    for k in 0..a.tau_s.len() {
        let t = a.tau_s[k];
        if !(1.0..=200.0).contains(&t) {
            continue;
        }
        let want = allan::gm1_adev(sigma, beta, t);
        // Sampling error grows with τ: about √(τ/T) relative for a record of T s.
        let tol = 0.03 + 3.0 * (t / (400_000.0 * dt)).sqrt();
        assert!((a.adev[k] / want - 1.0).abs() < tol, "GM1 τ {t}: {} vs analytic {want}", a.adev[k]);
    }
}

/// Planner values against hand derivations and the paper's claim.
pub fn planner_matches_hand_derivations() {
    for t in [10.0, 434.78, 1000.0] {
        let s = Spectrum::Gm1 { beta_per_s: 1.0 / t };
        let (w, v) = s.sr_peak();
        assert!((w - 15f64.sqrt() / (3.0 * t)).abs() < 1e-12 / t, "peak at {w}");
        assert!((v / (9.0 * t * t / 8.0) - 1.0).abs() < 1e-12, "peak value {v}");
        assert!((s.sr(0.0) / (-2.0 * t * t) - 1.0).abs() < 1e-12, "SR(0) {}", s.sr(0.0));
    }
    // SR against a finite-difference second derivative of the spectrum itself.
    let gm1 = |b: f64| move |w: f64| 2.0 * b / (w * w + b * b);
    let gm2 = |a: f64, b: f64, z: f64, wn: f64| move |w: f64| (a * a * w * w + b * b) / (w.powi(4) + 2.0 * wn * wn * (2.0 * z * z - 1.0) * w * w + wn.powi(4));
    let fd = |f: &dyn Fn(f64) -> f64, w: f64, h: f64| (f(w + h) - 2.0 * f(w) + f(w - h)) / (h * h) / f(w);
    for (spec, f, scale) in [
        (Spectrum::Gm1 { beta_per_s: 0.002 }, Box::new(gm1(0.002)) as Box<dyn Fn(f64) -> f64>, 0.002),
        (Spectrum::Gm2 { a: 0.6641, b: 0.2481, zeta: 12.75, omega_n_rad_s: 0.05095 }, Box::new(gm2(0.6641, 0.2481, 12.75, 0.05095)), 0.002),
        (Spectrum::Gm2 { a: 0.0, b: 1.0, zeta: 0.2, omega_n_rad_s: 1.0 }, Box::new(gm2(0.0, 1.0, 0.2, 1.0)), 1.0),
    ] {
        for m in [0.1, 0.7, 1.3, 3.0] {
            let w = m * scale;
            let want = fd(&*f, w, w * 1e-3);
            assert!((spec.sr(w) / want - 1.0).abs() < 1e-4, "{spec:?} at {w}: {} vs finite difference {want}", spec.sr(w));
        }
    }
    // A lightly damped second-order spectrum peaks near the resonance ω_n√(1−2ζ²) (the
    // corrected text); SR's positive maximum sits beside it.
    let (w, v) = (Spectrum::Gm2 { a: 0.0, b: 1.0, zeta: 0.05, omega_n_rad_s: 1.0 }).sr_peak();
    assert!(v > 0.0 && (w - (1.0f64 - 2.0 * 0.05 * 0.05).sqrt()).abs() < 0.1, "peak {w} {v}");
    // Eq. 4–6 for Table 2's Northing β at ω = 0.
    let p = match plan::plan(&PlanOptions { beta_per_s: Some(0.0023), eps_b: Some(0.01), eps_r: Some(0.2), ..Default::default() }).unwrap() {
        plan::Plan::Psd(p) => p,
        _ => unreachable!(),
    };
    let t: f64 = 1.0 / 0.0023;
    let w = (24.0 * 0.01 / (2.0 * t * t)).sqrt();
    assert!((p.w_rad_s / w - 1.0).abs() < 1e-12);
    assert!((p.segment_s / (2.0 * std::f64::consts::PI / w) - 1.0).abs() < 1e-12);
    assert_eq!(p.n_segments, 25);
    assert!((p.record_s / (25.0 * 2.0 * std::f64::consts::PI / w) - 1.0).abs() < 1e-12);
    // The paper's "n_d = 25, T_r = 45 min" does not follow: every axis of Table 2 and the
    // Easting second-order model need tens of hours, at ω = 0 or at the peak.
    for beta in [0.0023, 0.0020, 0.0016] {
        for at in [At::Zero, At::Peak] {
            let r = plan::psd_plan(&Spectrum::Gm1 { beta_per_s: beta }, 0.01, 0.2, at).record_s / 3600.0;
            assert!((35.0..100.0).contains(&r), "β {beta} {at:?}: {r} h");
        }
    }
    let r = plan::psd_plan(&Spectrum::Gm2 { a: 0.6641, b: 0.2481, zeta: 12.75, omega_n_rad_s: 0.05095 }, 0.01, 0.2, At::Peak).record_s / 3600.0;
    assert!(r > 10.0, "gm2 easting at the peak: {r} h, not 45 min");
}

/// `largest` takes SR where |SR| is larger, so the longer record: ω = 0 for the first order,
/// the peak for the underdamped second order of issue 11 (ζ 0.707, ω_n 0.051: 3.6 min at
/// ω = 0, 4.09 h at the peak).
pub fn planner_takes_the_larger_sr() {
    let g2 = Spectrum::Gm2 { a: 0.0, b: 1.0, zeta: 0.707, omega_n_rad_s: 0.051 };
    let zero = plan::psd_plan(&g2, 0.01, 0.2, At::Zero);
    let peak = plan::psd_plan(&g2, 0.01, 0.2, At::Peak);
    let largest = plan::psd_plan(&g2, 0.01, 0.2, At::Largest);
    assert!((zero.record_s / 60.0 - 3.6).abs() < 0.1 && (peak.record_s / 3600.0 - 4.09).abs() < 0.01, "{} s, {} s", zero.record_s, peak.record_s);
    assert_eq!((largest.at, largest.at_asked, largest.record_s), (At::Peak, At::Largest, peak.record_s));
    let g1 = plan::psd_plan(&Spectrum::Gm1 { beta_per_s: 0.002 }, 0.01, 0.2, At::Largest);
    assert_eq!((g1.at, g1.record_s), (At::Zero, plan::psd_plan(&Spectrum::Gm1 { beta_per_s: 0.002 }, 0.01, 0.2, At::Zero).record_s));
}

/// The planners from a record with gaps, against the hand count: for the first order at ω = 0
/// W = β√(12 ε_b), a segment 2π/W; runs of 4000, 1000 and 3700 samples hold 2 + 0 + 2 of them.
pub fn planner_from_a_record_counts_its_segments() {
    let (beta, dt) = (0.01, 1.0);
    let mut x = vec![0.5; 4000 + 3 + 1000 + 7 + 3700];
    for i in (4000..4003).chain(5003..5010) {
        x[i] = f64::NAN;
    }
    let o = plan::LogPlanOptions { beta_per_s: Some(beta), ..Default::default() };
    let r = plan::log_plan(&x, dt, &o).unwrap();
    let seg = 2.0 * std::f64::consts::PI / (beta * (12.0f64 * 0.01).sqrt());
    let l = (seg / dt).round();
    assert!((r.psd.segment_s / seg - 1.0).abs() < 1e-12);
    assert_eq!((r.n_present, r.n_runs, r.segment_samples), (8700, 3, l as usize));
    assert_eq!(r.n_segments_log, 2 + 0 + 2);
    assert!((r.eps_r_log - 0.5).abs() < 1e-15);
    assert!((r.more_gap_free_s - 21.0 * l * dt).abs() < 1e-9, "{}", r.more_gap_free_s);
    // sd(β̂)/β at the bound for 8 700 samples: √((1 − Ψ²)/N)/(Ψ β Δt).
    let psi = (-beta * dt).exp();
    assert!((r.beta_rel_sd_bound - ((1.0 - psi * psi) / 8700.0).sqrt() / (psi * beta * dt)).abs() < 1e-12);
    assert!((r.beta_more_s - (plan::beta_plan(beta, 0.1, dt).record_s - 8700.0)).abs() < 1e-6);
    assert_eq!(r.beta_source, plan::BetaSource::Given);
    // Without β: the record's own fit (a constant has none to give).
    assert!(plan::log_plan(&x, dt, &plan::LogPlanOptions::default()).is_err());
    let sim = sim::series(AxisModel::gm1(2.0, beta), dt, 86_400, 3);
    let f = plan::log_plan(&sim, dt, &plan::LogPlanOptions::default()).unwrap();
    assert_eq!(f.beta_source, plan::BetaSource::Fitted);
    assert!((f.beta_per_s / beta - 1.0).abs() < 3.0 * f.beta_per_s_se.unwrap() / beta, "β̂ {} ± {}", f.beta_per_s, f.beta_per_s_se.unwrap());
}

/// The β planner: its record gives the wanted sd of β̂ in a Monte Carlo of the core's
/// simulator, and its continuous limit is 2/(βF²).
pub fn beta_planner_agrees_with_monte_carlo(runs: usize) {
    let b = plan::beta_plan(0.01, 0.1, 1.0);
    assert!((b.record_s / b.record_s_continuous - 1.0).abs() < 0.02, "{} vs {}", b.record_s, b.record_s_continuous);
    let m = plan::monte_carlo_beta(&MonteCarloOptions { beta_per_s: 0.01, sigma_m: 3.0, dt_s: 1.0, record_s: b.record_s, runs, seed: 5 }).unwrap();
    assert_eq!(m.failed, 0);
    assert!((m.bound_rel_sd - 0.1).abs() < 1e-4, "bound {}", m.bound_rel_sd);
    assert!(m.rel_sd_ci_low <= 0.1 * 1.05 && 0.1 <= m.rel_sd_ci_high * 1.05, "Monte Carlo sd(β̂)/β {} [{}, {}] vs 0.1", m.rel_sd, m.rel_sd_ci_low, m.rel_sd_ci_high);
    assert!((m.beta_mean_per_s / 0.01 - 1.0).abs() < 0.05, "mean β̂ {}", m.beta_mean_per_s);
    // The paper's β ≈ 0.002 /s needs more than a day of static data for 10 %.
    assert!(plan::beta_plan(0.002, 0.1, 1.0).record_s > 86_400.0);
}

/// The second-order simulator has the analytic variance b²/(4ζω_n³) + a²/(4ζω_n) and, well
/// below Nyquist, the spectrum of eq. 10.
pub fn gm2_simulator_matches_eq_10() {
    for (a, b, zeta, wn, dt) in [(1.0, 1.0, 2.0, 0.5, 0.1), (0.0, 0.2, 0.3, 0.4, 0.1), (0.6641, 0.2481, 12.75, 0.05095, 1.0)] {
        let m = AxisModel::Gm2 { a, b, zeta, omega_n_rad_s: wn, white_m: 0.0 };
        let n = 400_000;
        let x = sim::series(m, dt, n, 3);
        let var_want = model::Gm2 { a, b, zeta, omega_n_rad_s: wn }.variance();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        // Correlation time of the slowest pole sets the sampling error of the variance.
        let slow = wn * (zeta - (zeta * zeta - 1.0).max(0.0).sqrt()).min(zeta);
        let neff = n as f64 * dt * slow / 2.0;
        assert!((var / var_want - 1.0).abs() < 5.0 * (2.0 / neff).sqrt() + 0.01, "gm2 {a} {b} {zeta} {wn}: variance {var} vs {var_want}");
        let p = psd::welch(&x, dt, &PsdOptions { nperseg: Some(4096), ..Default::default() }).unwrap();
        let nyq = std::f64::consts::PI / dt;
        let (mut inside, mut total) = (0, 0);
        for k in 3..p.psd.len() {
            let w = p.omega_rad_s[k];
            if w > 0.1 * nyq {
                break;
            }
            let s = (a * a * w * w + b * b) / (w.powi(4) + 2.0 * wn * wn * (2.0 * zeta * zeta - 1.0) * w * w + wn.powi(4));
            inside += (p.ci_low[k] <= s && s <= p.ci_high[k]) as usize;
            total += 1;
        }
        assert!(inside as f64 >= 0.88 * total as f64, "gm2 {a} {b} {zeta} {wn}: {inside} of {total} bins inside the band");
    }
}
