//! `bridge_gaps_s`: short gaps filled by linear interpolation within 1 % of a segment (psd.rs,
//! "Bridged gaps"). The expected spectra are built here from the segments a reader of the rule
//! would form, each filled by this file's own interpolation and transformed alone, so the test
//! checks which samples were filled and which segments were formed, not only the counts; the
//! scipy comparison of the same rule is in spectra_checks (tests/reference/spectra_ref.py).

use gpsnoise::codes::WarningCode;
use gpsnoise::model::AxisModel;
use gpsnoise::psd::{self, Detrend, PsdOptions, SegmentLimit, Window};
use gpsnoise::sim;

/// `x` with the NaN runs starting at the given indices filled linearly between their
/// neighbours (written apart from the core: t from the neighbours' indices).
fn filled_at(x: &[f64], starts: &[usize]) -> Vec<f64> {
    let mut y = x.to_vec();
    for &s in starts {
        let b = (s..x.len()).find(|&i| x[i].is_finite()).unwrap();
        let a = s - 1;
        for i in s..b {
            let t = (i - a) as f64 / (b - a) as f64;
            y[i] = x[a] * (1.0 - t) + x[b] * t;
        }
    }
    y
}

fn cut(x: &mut [f64], gaps: &[(usize, usize)]) {
    for &(s, g) in gaps {
        x[s..s + g].iter_mut().for_each(|v| *v = f64::NAN);
    }
}

/// The mean of the single-segment PSDs of `segments` (start indices) of `y`.
fn mean_of_segments(y: &[f64], segments: &[usize], o: &PsdOptions) -> Vec<f64> {
    let l = o.nperseg.unwrap();
    let one = PsdOptions { bridge_gaps_s: None, noverlap: Some(0), ..o.clone() };
    let mut acc = vec![0.0; l / 2 + 1];
    for &a in segments {
        let p = psd::welch(&y[a..a + l], 1.0, &one).unwrap();
        assert_eq!(p.n_segments, 1);
        acc.iter_mut().zip(&p.psd).for_each(|(s, v)| *s += v / segments.len() as f64);
    }
    acc
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= 1e-12 * w.abs() + 1e-300, "{what} bin {k}: {g} vs {w}");
    }
}

/// The 1 % rule, counted on the segment that holds the bridges, with segments of 1000 samples
/// laid end to end (rectangular window, no overlap): at most 10 bridged samples a segment.
#[test]
fn the_one_percent_rule_and_the_length_limit_choose_the_gaps() {
    let mut x = sim::series(AxisModel::gm1(2.0, 0.01), 1.0, 6000, 7);
    // Segment [0, 1000): 4 + 4 = 8 bridged. Segment [1000, 2000): 4 + 3 = 7, then the gap at
    // 1900 would make 11: refused, a new run starts at 1904 (segment [1904, 2904)). The gap of
    // 20 at 3000 is longer than 6 s: a gap (segments [3020, 4020), [4020, 5020)).
    let gaps = [(300, 4), (600, 4), (1500, 4), (1700, 3), (1900, 4), (3000, 20)];
    cut(&mut x, &gaps);
    let o = PsdOptions { nperseg: Some(1000), noverlap: Some(0), window: Window::Rect, detrend: Detrend::None, bridge_gaps_s: Some(6.0), ..Default::default() };
    let p = psd::welch(&x, 1.0, &o).unwrap();
    let b = p.bridged.as_ref().unwrap();
    assert_eq!((b.gaps, b.samples, b.samples_in_segments, b.gaps_refused), (4, 15, 8, 1));
    assert_eq!(b.max_gap_s, 4.0);
    assert_eq!((b.max_segment_share, b.mean_segment_share), (0.008, 0.002));
    assert!((b.biased_above_rad_s - std::f64::consts::PI / 4.0).abs() < 1e-15);
    assert_eq!(b.note.as_ref().unwrap().code, WarningCode::GapsBridged);
    assert_eq!((p.n_runs, p.n_runs_used, p.n_segments), (3, 3, 4));
    // Measured samples only: the first segment's 8 bridged samples are not counted as used.
    assert_eq!(p.n_samples, 6000 - 39);
    assert_eq!(p.n_samples_used, 1000 - 8 + 1000 + 2000);
    assert_eq!(p.n_gap_samples, 39);
    let y = filled_at(&x, &[300, 600, 1500, 1700]);
    assert_close("psd", &p.psd, &mean_of_segments(&y, &[0, 1904, 3020, 4020], &o));
    // Without the option: the same gaps split the record and nothing is filled.
    let q = psd::welch(&x, 1.0, &PsdOptions { bridge_gaps_s: None, ..o.clone() }).unwrap();
    assert!(q.bridged.is_none());
    assert_close("unbridged", &q.psd, &mean_of_segments(&x, &[1904, 3020, 4020], &o));
}

/// A gap of exactly S seconds of missing time is bridged, one sample more is not (Δt = 0.5 s,
/// S = 2 s: 4 samples); with overlapping Hann segments every gap filled gives the PSD of the
/// series filled by hand.
#[test]
fn gaps_up_to_the_limit_are_filled_and_no_longer_one() {
    let dt = 0.5;
    let mut x = sim::series(AxisModel::Gm1 { sigma_m: 1.0, beta_per_s: 0.05, white_m: 0.1 }, dt, 8192, 3);
    let short = [(500, 4), (2100, 1), (3000, 3), (4711, 4), (6000, 2), (7500, 4)];
    cut(&mut x, &short);
    let o = PsdOptions { nperseg: Some(2048), bridge_gaps_s: Some(2.0), ..Default::default() };
    let p = psd::welch(&x, dt, &o).unwrap();
    let b = p.bridged.as_ref().unwrap();
    assert_eq!((b.gaps, b.samples, b.samples_in_segments, b.gaps_refused), (6, 18, 18, 0));
    assert_eq!((p.n_runs, p.n_segments), (1, 7));
    let y = filled_at(&x, &[500, 2100, 3000, 4711, 6000, 7500]);
    let whole = psd::welch(&y, dt, &PsdOptions { bridge_gaps_s: None, ..o.clone() }).unwrap();
    assert_close("filled", &p.psd, &whole.psd);
    assert_eq!(p.n_samples_used + b.samples_in_segments, whole.n_samples_used);
    // One more missing sample at 4711: 2.5 s, kept as a gap.
    x[4715] = f64::NAN;
    let p = psd::welch(&x, dt, &o).unwrap();
    let b = p.bridged.as_ref().unwrap();
    assert_eq!((b.gaps, b.samples, b.gaps_refused, p.n_runs), (5, 14, 0, 2));
}

/// Without the option, or with a limit shorter than every gap, nothing changes but the report.
#[test]
fn no_option_or_nothing_bridged_is_the_plain_spectrum() {
    let mut x = sim::series(AxisModel::gm1(1.0, 0.02), 1.0, 20000, 11);
    cut(&mut x, &[(4000, 3), (9000, 5), (15000, 2)]);
    let plain = psd::welch(&x, 1.0, &PsdOptions::default()).unwrap();
    assert!(plain.bridged.is_none());
    assert!(!serde_json::to_string(&plain).unwrap().contains("bridged"));
    let none = psd::welch(&x, 1.0, &PsdOptions { bridge_gaps_s: Some(1.0), ..Default::default() }).unwrap();
    let b = none.bridged.clone().unwrap();
    assert_eq!((b.gaps, b.samples, b.gaps_refused, b.max_gap_s, b.biased_above_rad_s), (0, 0, 0, 0.0, 0.0));
    assert!(b.note.is_none());
    assert_eq!(psd::Psd { bridged: None, ..none }, plain);
    assert_eq!(plain.nperseg_limited_by, SegmentLimit::RunsBetweenGaps);
}

/// What limited the segment length, in each case of the automatic choice.
#[test]
fn the_segment_length_says_what_limited_it() {
    let x = sim::series(AxisModel::gm1(1.0, 0.02), 1.0, 20000, 5);
    let auto = |x: &[f64], o: &PsdOptions| psd::welch(x, 1.0, o).unwrap();
    let d = PsdOptions::default();
    // 20000 samples: 2048 gives 18 segments at 50 % overlap, 4096 gives 8, 8192 gives 3.
    let p = auto(&x, &d);
    assert_eq!((p.nperseg, p.nperseg_limited_by), (4096, SegmentLimit::Record));
    let p = auto(&x, &PsdOptions { nperseg: Some(1000), ..d.clone() });
    assert_eq!(p.nperseg_limited_by, SegmentLimit::Nperseg);
    let p = auto(&x, &PsdOptions { n_segments: Some(4), ..d.clone() });
    assert_eq!(p.nperseg_limited_by, SegmentLimit::NSegments);
    // Gaps every 1500 samples: runs of 1497 hold one segment of 1024 and none of 2048.
    let mut g = x.clone();
    let gaps: Vec<(usize, usize)> = (1..13).map(|i| (i * 1500, 3)).collect();
    cut(&mut g, &gaps);
    let p = auto(&g, &d);
    assert_eq!((p.nperseg, p.nperseg_limited_by), (1024, SegmentLimit::RunsBetweenGaps));
    // Bridged (36 samples, at most 9 in a segment of 4096, under its 40): one run again.
    let p = auto(&g, &PsdOptions { bridge_gaps_s: Some(3.0), ..d.clone() });
    assert_eq!((p.nperseg, p.nperseg_limited_by, p.n_runs), (4096, SegmentLimit::Record, 1));
    assert_eq!(p.bridged.unwrap().samples, 36);
    // A record shorter than 16 samples.
    let p = auto(&x[..10], &d);
    assert_eq!((p.nperseg, p.nperseg_limited_by), (10, SegmentLimit::Record));
}

#[test]
fn a_bad_limit_is_refused() {
    let x = vec![1.0; 100];
    for s in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(psd::welch(&x, 1.0, &PsdOptions { bridge_gaps_s: Some(s), ..Default::default() }), Err(psd::PsdError::BadOption(_))), "{s}");
    }
}

/// The gap-riddled record of issue 15 (simulated: GM2 σ = 30 m, poles 0.0013 and 0.14 rad/s, 6 h
/// at 1 Hz, 48 outages of 2–6 s): what bridging up to 6 s does to the automatic segment length
/// and the lowest bins, against the sampled GM2 spectrum (`fit::gm2_sampled`). Printed with
/// `cargo test --release --test bridge -- --nocapture` (docs/spectra.md quotes it).
#[test]
fn a_gap_riddled_record_regains_its_low_frequencies() {
    let (p1, p2, sigma) = (0.0013f64, 0.14f64, 30.0f64);
    let omega_n = (p1 * p2).sqrt();
    let zeta = (p1 + p2) / (2.0 * omega_n);
    let b = (sigma * sigma * 4.0 * zeta * omega_n.powi(3)).sqrt();
    let n = 6 * 3600;
    let mut x = sim::series(AxisModel::Gm2 { a: 0.0, b, zeta, omega_n_rad_s: omega_n, white_m: 0.0 }, 1.0, n, 15);
    // 48 outages, 2–6 s, one every 450 s on average (a fixed jitter: k·450 + (k·137 mod 300)).
    let gaps: Vec<(usize, usize)> = (0..48).map(|k| (200 + k * 440 + (k * 137) % 300, 2 + (k * 7) % 5)).collect();
    cut(&mut x, &gaps);
    let plain = psd::welch(&x, 1.0, &PsdOptions::default()).unwrap();
    let bridged = psd::welch(&x, 1.0, &PsdOptions { bridge_gaps_s: Some(6.0), ..Default::default() }).unwrap();
    let truth = |p: &psd::Psd| gpsnoise::fit::gm2_sampled(0.0, b, zeta, omega_n, 1.0, &p.omega_rad_s[1..4]);
    for (name, p) in [("gaps kept", &plain), ("bridged ≤ 6 s", &bridged)] {
        let t = truth(p);
        println!(
            "{name}: nperseg {} ({:?}), {} segments in {} runs, lowest ω {:.3e} rad/s; S/S_true at ω1..3: {:.2} {:.2} {:.2}; {:?}",
            p.nperseg,
            p.nperseg_limited_by,
            p.n_segments,
            p.n_runs_used,
            p.omega_rad_s[1],
            p.psd[1] / t[0],
            p.psd[2] / t[1],
            p.psd[3] / t[2],
            p.bridged.as_ref().map(|b| (b.gaps, b.samples, b.samples_in_segments, b.gaps_refused, b.max_segment_share))
        );
    }
    // What the PSD fit (analyze's automatic segments) makes of each.
    for (name, bridge_gaps_s) in [("gaps kept", None), ("bridged ≤ 6 s", Some(6.0))] {
        let o = gpsnoise::analyze::FitSeriesOptions { psd: PsdOptions { bridge_gaps_s, ..Default::default() }, fit: Default::default(), ml: false };
        let r = gpsnoise::analyze::fit_series(&x, 1.0, &o).unwrap();
        let j = serde_json::to_value(&r).unwrap();
        let (s, f) = (&j["spectrum"], &j["fit"]);
        let codes: Vec<&str> = f["warnings"].as_array().map_or(vec![], |w| w.iter().filter_map(|w| w["code"].as_str()).collect());
        println!(
            "fit, {name}: nperseg {} ({}), selected {}, gm1 σ {:.1} m β {:.2e}, gm2 σ {:.1} m; warnings {codes:?}",
            s["nperseg"], s["nperseg_limited_by"], f["selected"], f["gm1"]["sigma_m"].as_f64().unwrap_or(f64::NAN),
            f["gm1"]["beta_per_s"].as_f64().unwrap_or(f64::NAN), f["gm2"]["sigma_m"].as_f64().unwrap_or(f64::NAN)
        );
    }
    assert_eq!(plain.nperseg_limited_by, SegmentLimit::RunsBetweenGaps);
    assert!(bridged.nperseg >= 4 * plain.nperseg, "bridging lengthens the segments: {} against {}", bridged.nperseg, plain.nperseg);
    let b = bridged.bridged.as_ref().unwrap();
    assert!(b.max_segment_share <= 0.01 && b.gaps > 0);
}

/// The stated cost of bridging: on white noise (flat S = σ²Δt) with 5-sample bridges filling
/// about 1 % of every segment, the bins above π/(g·Δt) lose the bridged share of their power,
/// weighted by the window: here every segment holds its bridges at offsets 0–4 and 512–516, so
/// the loss is Σ w_n² over those offsets / Σ w_n² (1.30 % for Hann, against a plain share of
/// 0.98 %: bridges at a segment's centre weigh up to 8/3 of their count, at its ends nothing).
#[test]
fn bridged_bins_above_the_cutoff_are_biased_low_by_the_bridged_share() {
    let n = 1024 * 1200;
    let mut x = sim::series(AxisModel::Gm1 { sigma_m: 1e-9, beta_per_s: 1.0, white_m: 1.0 }, 1.0, n, 21);
    let gaps: Vec<(usize, usize)> = (1..n / 512).map(|k| (k * 512, 5)).collect();
    cut(&mut x, &gaps);
    let p = psd::welch(&x, 1.0, &PsdOptions { nperseg: Some(1024), bridge_gaps_s: Some(5.0), ..Default::default() }).unwrap();
    let b = p.bridged.as_ref().unwrap();
    assert_eq!(b.gaps_refused, 0);
    let share = b.mean_segment_share;
    assert!(share > 0.009 && b.max_segment_share <= 0.01, "share {share}");
    let w: Vec<f64> = (0..1024).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / 1024.0).cos()).collect();
    let w2 = |r: std::ops::Range<usize>| r.map(|i| w[i] * w[i]).sum::<f64>();
    let weighted = (w2(0..5) + w2(512..517)) / w2(0..1024);
    let above: Vec<f64> = p.omega_rad_s.iter().zip(&p.psd).filter(|(w, _)| **w > b.biased_above_rad_s).map(|(_, s)| *s).collect();
    let loss = 1.0 - above.iter().sum::<f64>() / above.len() as f64;
    println!("white noise, bridged share {share:.4} (window-weighted {weighted:.4}): the {} bins above {:.3} rad/s lose {loss:.4} of their power", above.len(), b.biased_above_rad_s);
    // The mean of 410 bins × 2399 segments has a relative sd of about 0.001.
    assert!((loss - weighted).abs() < 0.003, "loss {loss} against the window-weighted share {weighted}");
}
