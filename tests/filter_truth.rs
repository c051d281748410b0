//! The filter of a vehicle against its truth (issue 12, `kalman::vehicle`) on simulated drives
//! whose injected errors are known: first-order Gauss–Markov positions, white velocities (the
//! paper's Table 2, given to the filter as they were injected), q from the truth's motion.

use gpsnoise::drive::{self, DriveOptions};
use gpsnoise::kalman::log::{FilterLog, FilterLogOptions, PerAxis, RmsAbout};
use gpsnoise::kalman::vehicle::{self, QSource};
use gpsnoise::model::{AxisModel, TABLE2};
use gpsnoise::sim::SimOptions;
use gpsnoise::truth::{self, TruthOptions};
use statrs::distribution::{ChiSquared, ContinuousCDF};

fn filtered(seed: u64, hours: f64, o: &FilterLogOptions) -> FilterLog {
    let d = drive::simulate(&DriveOptions { rover: SimOptions { hours, seed, ..SimOptions::default() }, ..DriveOptions::default() });
    let log = gpsnoise::epochs::read(&d.log, Default::default());
    let t = truth::read(&d.truth, TruthOptions::default());
    let (s, ser, a) = truth::summarize(&log, &t, "truth.nmea", &TruthOptions::default());
    vehicle::filter_truth(s, &ser, &a, o)
}

fn injected_models() -> FilterLogOptions {
    let g = |m: gpsnoise::model::Gm1| Some(AxisModel::gm1(m.sigma_m, m.beta_per_s));
    let [n, e, u] = TABLE2.axes();
    FilterLogOptions {
        models: PerAxis { north: g(n), east: g(e), up: g(u) },
        vel_sigma_mps: PerAxis { north: Some(TABLE2.vel_sigma_mps), east: Some(TABLE2.vel_sigma_mps), up: None },
        q_from_truth: true,
        ..FilterLogOptions::default()
    }
}

#[test]
fn the_filter_beats_raw_against_the_truth_and_its_nees_is_in_its_band_over_seeds() {
    let o = injected_models();
    // Pooled over seeds, per horizontal axis: squared errors of raw and filtered, and the NEES
    // sums with their effective counts.
    let (mut raw2, mut filt2, mut smooth2, mut n) = ([0.0; 2], [0.0; 2], [0.0; 2], [0usize; 2]);
    let (mut nees_sum, mut n_eff) = ([0.0; 2], [0.0; 2]);
    for seed in 1..=8 {
        let f = filtered(seed, 0.5, &o);
        assert!(f.truth.as_ref().is_some_and(|t| t.offsets_removed && t.matched == 1800), "{:?}", f.truth);
        for (i, name) in ["north", "east"].into_iter().enumerate() {
            let a = &f.axes[name];
            assert_eq!(a.rms.about, Some(RmsAbout::Truth));
            let at = a.truth.as_ref().expect("against the truth");
            assert_eq!(at.q_source, QSource::TruthMotion);
            // The filtered error column is the estimate minus the truth column.
            for k in (0..a.filtered_m.len()).step_by(97) {
                assert_eq!(a.filtered_truth_error_m[k], a.filtered_m[k] - a.truth_m[k]);
            }
            let m = at.nees_filtered.epochs;
            assert_eq!(m, 1800);
            raw2[i] += a.rms.raw_m.powi(2) * m as f64;
            filt2[i] += a.rms.filtered_m.powi(2) * m as f64;
            smooth2[i] += a.rms.smoothed_m.unwrap().powi(2) * m as f64;
            n[i] += m;
            nees_sum[i] += at.nees_filtered.mean * m as f64;
            n_eff[i] += at.nees_filtered.n_eff;
        }
    }
    for i in 0..2 {
        let rms = |s: f64| (s / n[i] as f64).sqrt();
        let (raw, filt, smooth) = (rms(raw2[i]), rms(filt2[i]), rms(smooth2[i]));
        // Measured: north 3.88 → 2.73 → 1.99 m, east 2.37 → 2.08 → 1.84 m (raw, filtered, smoothed);
        // mean NEES 0.81 and 0.82 (n_eff 32 and 19).
        eprintln!("axis {i}: raw {raw}, filtered {filt}, smoothed {smooth}");
        assert!(filt < 0.95 * raw && smooth < filt, "axis {i}: raw {raw}, filtered {filt}, smoothed {smooth}");
        // The pooled mean NEES: χ²(Σ n_eff)/Σ n_eff, 99 % band.
        let mean = nees_sum[i] / n[i] as f64;
        let c = ChiSquared::new(n_eff[i]).unwrap();
        let band = [c.inverse_cdf(0.005) / n_eff[i], c.inverse_cdf(0.995) / n_eff[i]];
        eprintln!("axis {i}: mean NEES {mean}, 99 % band {band:?} (n_eff {})", n_eff[i]);
        assert!(band[0] <= mean && mean <= band[1], "axis {i}: mean NEES {mean} outside {band:?} (n_eff {})", n_eff[i]);
    }
}

#[test]
fn q_from_the_truths_third_differences() {
    // A trajectory of white jerk of PSD q (constant jerk on a fine grid, integrated exactly),
    // sampled every h, gives q back within its sampling error.
    let h = 0.5;
    let q = 0.3;
    use rand_chacha::rand_core::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    // Jerk as white noise of PSD q on a fine grid (step h/50), integrated three times.
    let fine = 50;
    let dt = h / fine as f64;
    let (mut p, mut v, mut a) = (0.0f64, 0.0f64, 0.0f64);
    let mut t = Vec::new();
    for k in 0..20_000 * fine {
        if k % fine == 0 {
            t.push(p);
        }
        let u: f64 = StandardNormal.sample(&mut rng);
        let j = u * (q / dt).sqrt();
        p += v * dt + a * dt * dt / 2.0 + j * dt.powi(3) / 6.0;
        v += a * dt + j * dt * dt / 2.0;
        a += j * dt;
    }
    let (qh, m) = vehicle::q_from_motion(&t, h).unwrap();
    assert_eq!(m, t.len() - 3);
    // 20 000 third differences (correlated over 3 lags): a few per cent.
    assert!((qh / q - 1.0).abs() < 0.05, "q̂ {qh} for q {q}");
    assert!(vehicle::q_from_motion(&t[..12], h).is_none());
}

#[test]
fn without_q_from_the_truth_the_given_q_is_used_and_said() {
    let o = FilterLogOptions { q: 0.5, q_from_truth: false, ..injected_models() };
    let f = filtered(3, 0.1, &o);
    let a = &f.axes["north"];
    assert_eq!(a.truth.as_ref().unwrap().q_source, QSource::Given);
    assert_eq!(a.model.as_ref().unwrap().q_m2_s5, 0.5);
    let o = FilterLogOptions { q_from_truth: false, ..injected_models() };
    assert_eq!(filtered(3, 0.1, &o).axes["east"].truth.as_ref().unwrap().q_source, QSource::Default);
}
